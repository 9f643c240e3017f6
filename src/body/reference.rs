//! The reference integrator (`--model rigid`): DOPRI5 on the full body's equations
//! (`body`), all 13 states (16 with the dynamic inflow), with the landing (lowest point at
//! z = 0) found on the dense output and the steps cut where an element's flow reverses.

use crate::aero::inflow::InflowState;
use crate::aero::{FlowModes, PackedAero};
use crate::body::equations::{
    air_velocity_body, balance_error, initial_inflow, initial_state, nutation_rad, pack_n,
    physical_launch, quasi_steady_inflow, rhs_in_modes, row, unpack, BodyState, Environment,
    RigidBoomerang,
};
use crate::error::SimError;
use crate::flight::driver::{self, Drive, Equations};
use crate::flight::launch::Launch;
use crate::flight::record::{Flight, Row, StepExtremes};
use crate::math::ode::{locate_root, Step, Tolerance, MAX_RHS_EVALS};
use crate::model::settings::InflowModel;

/// The first element whose flow reverses inside `step` (time, element), u_c sampled along
/// the dense output, not only at the step's end, because an element can reverse and come
/// back within one step (seen at the tips).
fn first_switch<const N: usize>(
    b: &RigidBoomerang,
    env: &Environment,
    m: &FlowModes,
    step: &Step<N>,
) -> Option<(f64, usize)> {
    let mut switch: Option<(f64, usize)> = None;
    let chordwise = |e: usize, t: f64| {
        let s = unpack(&step.dense(t));
        b.packed_aero
            .element_chordwise_flow(e, &air_velocity_body(&s, env), &s.omega_body_rad_s)
    };
    let (t0, t1) = (step.t0, step.t1());
    for k in 1..=SWITCH_SAMPLES {
        let (ta, tb) = (
            t0 + (t1 - t0) * (k - 1) as f64 / SWITCH_SAMPLES as f64,
            t0 + (t1 - t0) * k as f64 / SWITCH_SAMPLES as f64,
        );
        let s = unpack(&step.dense(tb));
        let (v, omega) = (air_velocity_body(&s, env), s.omega_body_rad_s);
        b.packed_aero.for_each_switched(m, &v, &omega, |e| {
            // Held side's sign at ta, the other at tb: a root in between.
            let side = chordwise(e, ta).signum();
            let t_e = locate_root(
                ta,
                tb,
                side * chordwise(e, ta),
                side * chordwise(e, tb),
                |t| side * chordwise(e, t),
            );
            if switch.is_none_or(|(t, _)| t_e < t) {
                switch = Some((t_e, e));
            }
        });
        if switch.is_some() {
            break;
        }
    }
    switch
}

/// Why a step of the reference integrator failed: a non-finite derivative (with the
/// quasi-steady inflow: a momentum balance without solution), else step-size underflow.
fn step_error(env: &Environment, bad: Option<(f64, usize)>, t_s: f64, h_s: f64) -> SimError {
    match bad {
        Some((t, i)) if quasi_steady_inflow(env) => {
            balance_error(env, t, &format!("state component {i} non-finite"))
        }
        Some((t, i)) => SimError::NonFinite {
            t_s: t,
            what: format!(
                "the equations of motion gave a non-finite derivative (state component {i}): check the forces and torques"
            ),
        },
        None => SimError::StepUnderflow {
            t_s,
            h_s,
            what: "the rigid-body equations could not be integrated further".into(),
        },
    }
}

/// Default tolerance of the reference integrator. Measured: the landing point of Hess's
/// default launch within 6 µm of a 1e-12 run (0.43 mm before the steps were cut at flow
/// reversal); tests/rigid.rs holds 0.1 mm on five boomerang/launch pairs.
pub const REFERENCE_TOLERANCE: Tolerance = Tolerance {
    rtol: 1e-9,
    atol: 1e-9,
    h_max: 0.01,
    h_init: 1e-4,
};

/// Points per step at which the reference integrator checks for flow reversal.
const SWITCH_SAMPLES: usize = 8;

/// The reference integrator: fly until the lowest point of the body reaches z = 0 or t_max.
pub fn fly_reference(
    b: &RigidBoomerang,
    launch: &Launch,
    env: &Environment,
    tol: Tolerance,
) -> Result<Flight, SimError> {
    fly_reference_with(b, launch, env, tol, true)
}

/// As [`fly_reference`]; `cut_at_reversal = false` steps straight across the force jumps
/// at flow reversal (the error control then has to find them: many rejected steps, lower
/// accuracy). Kept to check one integration against the other.
pub fn fly_reference_with(
    b: &RigidBoomerang,
    launch: &Launch,
    env: &Environment,
    tol: Tolerance,
    cut_at_reversal: bool,
) -> Result<Flight, SimError> {
    if env.aero && env.settings.inflow == InflowModel::PittPetersDynamic {
        fly_reference_n::<16>(b, launch, env, tol, cut_at_reversal)
    } else {
        fly_reference_n::<13>(b, launch, env, tol, cut_at_reversal)
    }
}

/// Each element's side of flow reversal at the start. Flow reversal makes the blade force
/// jump (Hess's profile keeps C_L up to ±90°): each side is held over a step and the step
/// is cut where its u_c changes sign, so that every step sees a smooth right-hand side (no
/// rejected-step storms, full order). `None` without air or with polar profiles (nothing
/// jumps), or when not cutting.
fn initial_modes(
    b: &RigidBoomerang,
    env: &Environment,
    s0: &BodyState,
    cut_at_reversal: bool,
) -> Option<FlowModes> {
    (env.aero && cut_at_reversal)
        .then(|| {
            b.packed_aero.flow_modes(
                &air_velocity_body(s0, env),
                &s0.omega_body_rad_s,
                env.settings.reversed_load,
            )
        })
        .flatten()
}

/// The dynamic inflow's starting states on 16 states; none on 13.
fn initial_inflow_n<const N: usize>(
    b: &RigidBoomerang,
    s0: &BodyState,
    env: &Environment,
) -> InflowState {
    if N == 16 {
        initial_inflow(b, s0, env)
    } else {
        InflowState::default()
    }
}

/// One evaluation of the reference integrator's right-hand side at `launch`'s release (13
/// states, or 16 with the dynamic inflow; the flow modes as a flight starts), as a closure
/// returning the derivatives' sum: what `boomerang bench` times as one evaluation in a
/// flight, the equations around the kernel included.
pub fn release_rhs<'a>(
    b: &'a RigidBoomerang,
    launch: &Launch,
    env: &'a Environment,
) -> Box<dyn Fn() -> f64 + 'a> {
    fn on<'a, const N: usize>(
        b: &'a RigidBoomerang,
        launch: &Launch,
        env: &'a Environment,
    ) -> Box<dyn Fn() -> f64 + 'a> {
        let l = physical_launch(b, launch);
        let s0 = initial_state(b, &l);
        let y0 = pack_n::<N>(&s0, &initial_inflow_n::<N>(b, &s0, env));
        let modes = initial_modes(b, env, &s0, true);
        Box::new(move || {
            let y = std::hint::black_box(y0);
            rhs_in_modes(b, &y, env, modes.as_ref()).iter().sum()
        })
    }
    if env.aero && env.settings.inflow == InflowModel::PittPetersDynamic {
        on::<16>(b, launch, env)
    } else {
        on::<13>(b, launch, env)
    }
}

/// The reference integrator ran out of evaluations.
fn budget_error(t_s: f64, evals: u64) -> SimError {
    SimError::Budget {
        t_s,
        evals,
        what: "the launch is far outside what the models were validated for, or `t_max_s` is far beyond a flight".into(),
    }
}

/// The reference integration on 13 states, or 16 with the dynamic inflow states.
fn fly_reference_n<const N: usize>(
    b: &RigidBoomerang,
    launch: &Launch,
    env: &Environment,
    tol: Tolerance,
    cut_at_reversal: bool,
) -> Result<Flight, SimError> {
    let _warm = crate::aero::inflow::WarmScope::open();
    let l = physical_launch(b, launch);
    let s0 = initial_state(b, &l);
    let y0 = pack_n::<N>(&s0, &initial_inflow_n::<N>(b, &s0, env));
    let drive = Drive {
        tolerance: tol,
        max_rhs_evals: MAX_RHS_EVALS,
        t_max_s: l.t_max_s,
        output_interval_s: l.output_interval_for(true),
        start_m: l.position_m,
        model: "rigid",
        landing_rule: Default::default(),
    };
    let mut eq = BodyFlight {
        b,
        env,
        start_m: l.position_m,
        modes: initial_modes(b, env, &s0, cut_at_reversal),
        bad: std::cell::Cell::new(None),
    };
    driver::fly(&mut eq, y0, &drive)
}

/// One flight of the full body's equations, each element held on its side of flow
/// reversal between cuts.
struct BodyFlight<'a> {
    b: &'a RigidBoomerang,
    env: &'a Environment,
    start_m: [f64; 3],
    modes: Option<FlowModes>,
    /// The first non-finite derivative (its time and component), so that a failing step
    /// reports why rather than a step-size underflow.
    bad: std::cell::Cell<Option<(f64, usize)>>,
}

impl<const N: usize> Equations<N> for BodyFlight<'_> {
    fn rhs(&self, t_s: f64, y: &[f64; N]) -> [f64; N] {
        let d = rhs_in_modes(self.b, y, self.env, self.modes.as_ref());
        if self.bad.get().is_none() {
            if let Some(i) = d.iter().position(|x| !x.is_finite()) {
                self.bad.set(Some((t_s, i)));
            }
        }
        d
    }
    fn lowest_z_m(&self, y: &[f64; N]) -> f64 {
        let s = unpack(y);
        self.b.lowest_point(&s.pos_m, &s.attitude).z
    }
    fn row(&self, t_s: f64, y: &[f64; N], prev: Option<&Row>, _evals: u64) -> Row {
        row(
            self.b,
            t_s,
            &unpack(y),
            self.env,
            &self.start_m,
            prev,
            false,
        )
    }
    fn landing_row(&self, t_s: f64, y: &[f64; N], prev: Option<&Row>, _evals: u64) -> Row {
        row(self.b, t_s, &unpack(y), self.env, &self.start_m, prev, true)
    }
    fn observe(&self, y: &[f64; N], extremes: &mut StepExtremes) {
        let s = unpack(y);
        extremes.see(&s.pos_m.into(), &self.start_m);
        extremes.see_nutation(nutation_rad(self.b, &s.omega_body_rad_s).to_degrees());
    }
    fn check(&self, t_s: f64, y: &[f64; N]) -> Result<(), SimError> {
        match y.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(SimError::NonFinite {
                t_s,
                what: format!("rigid-body state component {i} is {}", y[i]),
            }),
            None => Ok(()),
        }
    }
    fn step_failed(&self, t_s: f64, h_s: f64, exhausted: bool, evals: u64) -> SimError {
        match exhausted {
            true => budget_error(t_s, evals),
            false => step_error(self.env, self.bad.get(), t_s, h_s),
        }
    }
    /// The first flow reversal inside the step, if any: the step is cut there.
    fn first_switch(&self, step: &Step<N>) -> Option<(f64, usize)> {
        let m = self.modes.as_ref()?;
        first_switch(self.b, self.env, m, step)
    }
    fn switch(&mut self, element: usize) {
        if let Some(m) = self.modes.as_mut() {
            PackedAero::flip(m, element);
        }
    }
}
