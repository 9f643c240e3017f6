//! Blade-element aerodynamics: one pure, allocation-free kernel used by every model.
//!
//! * `flow`: an element's local flow (the one definition).
//! * `kernel`: the scalar sum, the reference definition.
//! * `packed`: the same sum four elements at a time (what the step loops evaluate).
//! * `inflow`: the induced velocity through the disk and its momentum balance.

pub mod flow;
pub mod inflow;
pub mod kernel;
pub mod lane_trig;
pub mod packed;

pub use inflow::{InflowField, InflowModel, ReversedLoad};
pub use kernel::{
    blade_element_wrench, blade_element_wrench_in, element_wrench, element_wrench_in,
};
pub use packed::{FlowModes, PackedAero};

use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_n: Vector3<f64>,
    /// About the c.m.
    pub torque_nm: Vector3<f64>,
    /// The part of `torque_nm` from the sections' own pitching moments (C_m): not a
    /// moment of the thrust, so not part of Pitt–Peters' forcing.
    pub section_torque_nm: Vector3<f64>,
}

/// What the kernel needs beyond the motion: the induced-velocity field, where the load
/// acts in reversed flow, and the scale of the Reynolds number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    pub inflow: Option<InflowField>,
    pub reversed_load: ReversedLoad,
    /// An element's Reynolds number is `reynolds_scale` × ρ q c / μ: 1 for dimensional
    /// flights; the tables, computed per unit speed and density, pass speed × density.
    pub reynolds_scale: f64,
}

impl Conditions {
    /// No inflow, the load at the leading-edge quarter chord (the kernel before inflow).
    pub const PLAIN: Conditions = Conditions {
        inflow: None,
        reversed_load: ReversedLoad::Leading,
        reynolds_scale: 1.0,
    };
}

/// The aerodynamic options of a flight: which inflow model and where the load acts in
/// reversed flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AeroSettings {
    pub inflow: InflowModel,
    pub reversed_load: ReversedLoad,
}

impl AeroSettings {
    /// These settings with each option given replacing its default.
    pub fn overridden(
        self,
        inflow: Option<InflowModel>,
        reversed_load: Option<ReversedLoad>,
    ) -> Self {
        AeroSettings {
            inflow: inflow.unwrap_or(self.inflow),
            reversed_load: reversed_load.unwrap_or(self.reversed_load),
        }
    }

    /// The kernel before inflow: none, the load at the leading-edge quarter chord.
    pub const PLAIN: AeroSettings = AeroSettings {
        inflow: InflowModel::None,
        reversed_load: ReversedLoad::Leading,
    };
}

/// The project default when neither a flag nor the boomerang file says otherwise: Pitt–Peters
/// inflow (dynamic in the full body, its quasi-steady limit in the smoothed models) and the
/// load at the upstream quarter chord. Chosen by measurement on Hess's launches (README,
/// "Aerodynamic defaults"; validation experiment `inflow`).
pub const DEFAULT_SETTINGS: AeroSettings = AeroSettings {
    inflow: InflowModel::PittPetersDynamic,
    reversed_load: ReversedLoad::Upstream,
};

impl std::fmt::Display for AeroSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "inflow {}, reversed-flow load {}",
            self.inflow, self.reversed_load
        )
    }
}
