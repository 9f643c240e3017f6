//! The one DOPRI5 flight driver: integrate a model's equations from release until the
//! lowest point reaches z = 0 (found on the dense output) or the time limit, with rows at
//! the output interval, the per-step extremes, a bound on evaluations and the reason a
//! step failed. The smoothed model, the averaged top and the reference integrator give it
//! their equations ([`Equations`]); what differs between them stays in their modules.

use crate::error::SimError;
use crate::flight::record::{
    Flight, LandingRule, OutputClock, Row, StepExtremes, StopReason, TheoryLimit,
};
use crate::math::ode::{locate_event, Dopri5, Step, Tolerance};

/// What a model gives the driver: its right-hand side on N states and how to read them.
pub trait Equations<const N: usize> {
    /// The derivative of the state.
    fn rhs(&self, t_s: f64, y: &[f64; N]) -> [f64; N];
    /// Height of the lowest point (the disk's rim or the body's lowest vertex), m.
    fn lowest_z_m(&self, y: &[f64; N]) -> f64;
    /// The output row at a state; `evals` is the number of evaluations since the last
    /// row (a model that reports them per row keeps it).
    fn row(&self, t_s: f64, y: &[f64; N], prev: Option<&Row>, evals: u64) -> Row;
    /// The row at touchdown: by default the row with its lowest point set on the ground.
    fn landing_row(&self, t_s: f64, y: &[f64; N], prev: Option<&Row>, evals: u64) -> Row {
        let mut r = self.row(t_s, y, prev, evals);
        r.lowest_z_m = 0.0;
        r
    }
    /// Fold the state at a step's end into the extremes (position, nutation).
    fn observe(&self, y: &[f64; N], extremes: &mut StepExtremes);
    /// The state at a step's end is usable (finite).
    fn check(&self, t_s: f64, y: &[f64; N]) -> Result<(), SimError>;
    /// Where a state lies outside the theory's physics, which limit it passed: the flight
    /// ends at the last state inside (by default every state is inside).
    fn theory_limit(&self, _y: &[f64; N]) -> Option<TheoryLimit> {
        None
    }
    /// Why a step could not be taken: `h_s` the step that underflowed, or the budget ran
    /// out (`exhausted`, after `evals` evaluations).
    fn step_failed(&self, t_s: f64, h_s: f64, exhausted: bool, evals: u64) -> SimError;
    /// Where inside `step` the right-hand side first changes form (time, which part), if
    /// anywhere: the step is cut there and [`Equations::switch`] called before going on.
    fn first_switch(&self, _step: &Step<N>) -> Option<(f64, usize)> {
        None
    }
    /// The right-hand side changes form at a switch found by [`Equations::first_switch`].
    fn switch(&mut self, _which: usize) {}
}

/// How the driver runs: everything but the equations and the initial state.
#[derive(Debug, Clone, Copy)]
pub struct Drive {
    pub tolerance: Tolerance,
    /// The bound on one flight's evaluations (a run always ends in bounded time).
    pub max_rhs_evals: u64,
    pub t_max_s: f64,
    pub output_interval_s: f64,
    /// The thrower's position: distances in the extremes are measured from it.
    pub start_m: [f64; 3],
    pub model: &'static str,
    pub landing_rule: LandingRule,
}

/// Fly `eq` from `y0` at t = 0 to touchdown or the time limit.
pub fn fly<const N: usize, E: Equations<N>>(
    eq: &mut E,
    y0: [f64; N],
    drive: &Drive,
) -> Result<Flight, SimError> {
    let mut ode = Dopri5::new(0.0, y0, drive.tolerance, &mut |t, y| eq.rhs(t, y));
    ode.max_rhs_evals = drive.max_rhs_evals;
    let mut rows = vec![eq.row(0.0, &y0, None, 0)];
    let mut clock = OutputClock::new(drive.output_interval_s);
    let mut evals_at_last_row = ode.rhs_evals;
    let mut extremes = StepExtremes::default();
    let mut step_cuts = 0;
    let stop = loop {
        crate::interrupt::check(ode.t)?;
        let mut step = ode
            .step(&mut |t, y| eq.rhs(t, y), drive.t_max_s)
            .map_err(|h| eq.step_failed(ode.t, h, ode.exhausted(), ode.rhs_evals))?;
        eq.check(step.t1(), &step.y1)?;
        if let Some(limit) = eq.theory_limit(&step.y1) {
            if step.t0 == 0.0 {
                // Outside from the release: no flight of this theory to keep.
                return Err(SimError::Domain {
                    t_s: 0.0,
                    what: format!(
                        "{} from the release; the full-body models (rigid, rapier) fly this launch",
                        limit.describe()
                    ),
                });
            }
            // The step's start was inside: the flight ends there.
            if rows.last().map(|r| r.t_s) != Some(step.t0) {
                let evals =
                    ode.rhs_evals - std::mem::replace(&mut evals_at_last_row, ode.rhs_evals);
                let r = eq.row(step.t0, &step.y0, rows.last(), evals);
                rows.push(r);
            }
            break StopReason::LeftTheory(limit);
        }
        let switch = eq.first_switch(&step);
        if let Some((t_switch, _)) = switch {
            step.truncate(t_switch);
        }
        let landed = eq.lowest_z_m(&step.y1) <= 0.0 && eq.lowest_z_m(&step.y0) > 0.0;
        if !landed {
            eq.observe(&step.y1, &mut extremes);
        }
        let t_land = if landed {
            locate_event(&step, |y| eq.lowest_z_m(y))
        } else {
            f64::INFINITY
        };
        let mut evals_since = |evals: u64| std::mem::replace(&mut evals_at_last_row, evals);
        clock.dense_rows(step.t1(), t_land, &mut rows, |t, last| {
            let evals = ode.rhs_evals - evals_since(ode.rhs_evals);
            eq.row(t, &step.dense(t.min(step.t1())), last, evals)
        });
        if landed {
            let evals = ode.rhs_evals - evals_since(ode.rhs_evals);
            let r = eq.landing_row(t_land, &step.dense(t_land), rows.last(), evals);
            rows.push(r);
            break StopReason::Landed;
        }
        if step.t1() >= drive.t_max_s {
            if rows.last().map(|r| r.t_s) != Some(step.t1()) {
                let evals = ode.rhs_evals - evals_since(ode.rhs_evals);
                let r = eq.row(step.t1(), &step.y1, rows.last(), evals);
                rows.push(r);
            }
            break StopReason::TimeLimit;
        }
        if let Some((t_switch, which)) = switch {
            step_cuts += 1;
            eq.switch(which);
            ode.restart(t_switch, step.y1, &mut |t, y| eq.rhs(t, y));
        }
    };
    Ok(Flight {
        model: drive.model.into(),
        rows,
        stop,
        rhs_evals_total: ode.rhs_evals,
        step_cuts,
        start_m: drive.start_m,
        impact: None,
        step_extremes: extremes,
        landing_rule: drive.landing_rule,
    })
}
