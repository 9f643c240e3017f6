//! Boomerang flight dynamics: Hess's smoothed theory (1973), Vassberg's closed forms (2012),
//! and a full rigid body with per-blade-element aerodynamics, on one boomerang description.
//!
//! Data flow: file (`model::file`) → compiled, immutable `model::Boomerang` → models that
//! advance a separate state (`smoothed`, `rigid`, `rapier_model`) using the one pure
//! aerodynamic kernel (`aero`). See ARCHITECTURE.md.

pub mod aero;
pub mod analysis;
pub mod averaged_top;
pub mod body;
pub mod closed_form;
pub mod contact_cases;
pub mod divergence;
pub mod ensemble;
pub mod error;
pub mod flight;
pub mod frames;
pub mod input;
pub mod ladder;
pub mod launch;
pub mod model;
pub mod models;
pub mod ode;
pub mod output;
pub mod plot;
pub mod rapier_model;
pub mod returning;
pub mod rigid;
pub mod search;
pub mod smoothed;
pub mod spline;
pub mod stability;
pub mod sweep_grid;
pub mod table_cache;
pub mod tables;
pub mod torque_split;
pub mod trim;
pub mod vassberg;
pub mod view;

pub use error::{Error, InputError, Result, SimError};
pub use model::Boomerang;

/// Hess §10 (10.2): air density.
pub const RHO_AIR_KG_M3: f64 = 1.20;
/// Hess §10 (10.2): gravity.
pub const G_M_S2: f64 = 9.80;
/// Dynamic viscosity of air at 20 °C (the temperature of Hess's 1.20 kg/m³ at sea level):
/// Sutherland's law with the ICAO Standard Atmosphere's constants (ICAO Doc 7488),
/// μ = 1.458e-6 T^1.5 / (T + 110.4) at T = 293.15 K. Sets an element's Reynolds number
/// ρ q c / μ for Reynolds-dependent section data.
pub const MU_AIR_PA_S: f64 = 1.8134e-5;
/// The smoothed models' tables are dimensionless (per unit speed), so Reynolds-dependent
/// section data enter them at one flight speed: Hess's launch speed, 28 m/s (10.1).
pub const TABLE_REYNOLDS_SPEED_M_S: f64 = 28.0;
