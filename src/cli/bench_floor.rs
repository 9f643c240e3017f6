//! `boomerang bench`'s floors: the cost of the work each model's physics needs, from the
//! cost of each piece timed alone (an evaluation of the blade-element kernel or of the
//! tables' splines, the integrator's own arithmetic per evaluation, Rapier's own step),
//! times how many of them the flight did; and each model's measured time as a ratio to it.
//! The goal is ≤ 1.5× for every model: what lies above the floor is overhead this program
//! adds (inflow balances, bookkeeping, rows), not physics.

use boomerang::math::ode::{Dopri5, Tolerance};
use boomerang::smoothed::tables::AeroTables;
use std::time::Instant;

/// The goal: a model's time within this factor of its floor.
pub const GOAL_RATIO: f64 = 1.5;

/// One model's measured time and the work it did.
pub struct Work {
    pub label: String,
    pub measured_s: f64,
    /// Evaluations of the model's right-hand side (kernel or table lookups).
    pub evals: u64,
    /// The cost of one evaluation's physics, timed alone (s).
    pub eval_cost_s: f64,
    /// What one evaluation is, for the printout.
    pub eval_what: &'static str,
    /// Rapier's steps and its own step's cost (s), for `rapier`.
    pub rapier_steps: Option<(u64, f64)>,
    /// One whole right-hand side (the equations around the evaluation), timed alone (s),
    /// where measured: what splits the time outside the floor.
    pub rhs_cost_s: Option<f64>,
    /// What else the time holds, beyond the right-hand sides, for the printout.
    pub rest_what: &'static str,
}

/// What a flight's time holds beyond its right-hand sides.
pub const DRIVER: &str =
    "the driver (steps, dense rows, landing, the switch search, the model's set-up)";

/// The integrator's own arithmetic per evaluation (s): Dormand–Prince 5(4) on an N-state
/// system of undamped oscillators at the spin's frequency (a right-hand side of N
/// multiply-adds), ten seconds at `rtol`.
pub fn integrator_per_eval_s<const N: usize>(rtol: f64) -> f64 {
    let omega_rad_s = 75.0;
    let mut rhs = |_t: f64, y: &[f64; N]| {
        let mut d = [0.0; N];
        for i in (0..N - 1).step_by(2) {
            d[i] = omega_rad_s * y[i + 1];
            d[i + 1] = -omega_rad_s * y[i];
        }
        d
    };
    let tol = Tolerance {
        rtol,
        atol: rtol,
        h_max: 0.05,
        h_init: 1e-4,
    };
    let t0 = Instant::now();
    let mut ode = Dopri5::new(0.0, std::hint::black_box([1.0; N]), tol, &mut rhs);
    while ode.t < 10.0 {
        if ode.step(&mut rhs, 10.0).is_err() {
            break;
        }
    }
    std::hint::black_box(ode.y);
    t0.elapsed().as_secs_f64() / ode.rhs_evals.max(1) as f64
}

/// One right-hand side of Hess's equations (`model`'s table lookup, frames, angle of
/// incidence, quaternion) at `launch`'s release state, timed alone (s).
pub fn smoothed_rhs_s(
    model: &boomerang::smoothed::hess::SmoothedModel,
    launch: &boomerang::flight::launch::Launch,
) -> f64 {
    let y = model.vector_initial_state(launch);
    per_call_s(|_| {
        std::hint::black_box(model.vector_rhs(std::hint::black_box(&y), launch));
    })
}

/// Calls per timing of one evaluation alone.
const CALLS: usize = 20_000;

/// The mean time of `f(k)` over `CALLS` calls, k = 0, 1, … (s).
fn per_call_s(mut f: impl FnMut(usize)) -> f64 {
    let t0 = Instant::now();
    for k in 0..CALLS {
        f(k);
    }
    t0.elapsed().as_secs_f64() / CALLS as f64
}

/// One right-hand side of the full body's equations (`rigid`'s, the kernel and the
/// dynamic inflow's rates included) at the release of `launch` under `cfg`, timed alone (s).
pub fn rigid_rhs_s(
    c: &boomerang::models::Compiled,
    launch: &boomerang::flight::launch::Launch,
    cfg: &boomerang::models::ModelConfig,
) -> f64 {
    let env = cfg.environment(&c.boomerang, launch);
    let rhs = boomerang::body::reference::release_rhs(&c.rigid, launch, &env);
    per_call_s(|_| {
        std::hint::black_box(rhs());
    })
}

/// One right-hand side of the periodic-motion tables' held equations (`stability`'s: the
/// kernel, Euler's equations, the hold's turn of the air, the inflow's rates) at the
/// periodic motion of a mid-mesh condition (α 10°, Ω 2), timed alone (s); `None` where
/// that condition has no periodic motion (the floor is then not split).
pub fn periodic_rhs_s(
    c: &boomerang::models::Compiled,
    settings: &boomerang::model::settings::AeroSettings,
    density_kg_m3: f64,
) -> Result<Option<f64>, boomerang::error::Error> {
    use boomerang::studies::{periodic_tables, stability};
    let env = periodic_tables::held_air(c, settings, density_kg_m3)?;
    let condition = stability::Condition {
        speed_m_s: boomerang::TABLE_REYNOLDS_SPEED_M_S,
        alpha_rad: 10f64.to_radians(),
        reduced_spin: 2.0,
    };
    let Ok(f) = stability::analyse(&c.rigid, &env, &condition, periodic_tables::HOLD) else {
        return Ok(None);
    };
    let rhs = stability::held_rhs(&c.rigid, &env, &f);
    Ok(Some(per_call_s(|_| {
        std::hint::black_box(rhs());
    })))
}

/// One evaluation of the tables (the six coefficients' splines) at a spread of points (s).
pub fn table_eval_s(t: &AeroTables) -> f64 {
    per_call_s(|k| {
        let f = k as f64 / CALLS as f64;
        std::hint::black_box(t.eval(
            std::hint::black_box(0.6 + 1.2 * f),
            std::hint::black_box(-0.1 + 0.4 * f),
        ));
    })
}

/// The floor of `w` (s): its evaluations at their physics' and the integrator's cost, and
/// Rapier's own steps.
pub fn floor_s(w: &Work, integrator_s: f64) -> f64 {
    let rapier_s = w.rapier_steps.map_or(0.0, |(n, s)| n as f64 * s);
    w.evals as f64 * (w.eval_cost_s + integrator_s) + rapier_s
}

/// Print each model's floor and its measured time's ratio to it.
pub fn print(work: &[Work], integrator_s: f64) {
    println!(
        "floors (the work the physics needs, each piece timed alone: evaluations × (one evaluation + the integrator's {:.3} µs of arithmetic per evaluation), plus Rapier's own steps; goal ≤ {GOAL_RATIO}×):",
        1e6 * integrator_s
    );
    for w in work {
        let floor_s = floor_s(w, integrator_s);
        let ratio = w.measured_s / floor_s;
        let rapier = w
            .rapier_steps
            .map(|(n, s)| format!(" + {n} Rapier steps × {:.2} µs", 1e6 * s))
            .unwrap_or_default();
        println!(
            "  {}: {:.2} ms against a floor of {:.2} ms ({} evaluations × ({:.3} µs {} + {:.3} µs){rapier}): {ratio:.2}×, {}",
            w.label,
            1e3 * w.measured_s,
            1e3 * floor_s,
            w.evals,
            1e6 * w.eval_cost_s,
            w.eval_what,
            1e6 * integrator_s,
            if ratio <= GOAL_RATIO { "met" } else { "missed" }
        );
    }
    let time_of = |prefix: &str| {
        work.iter()
            .find(|w| w.label.starts_with(prefix))
            .map(|w| w.measured_s)
    };
    if let (Some(p), Some(r)) = (time_of("smoothed-periodic"), time_of("rigid")) {
        println!(
            "smoothed-periodic goal (a flight, tables built, ≤ a tenth of rigid's): {:.2} ms against {:.2} ms, {:.4} of it, {}",
            1e3 * p,
            1e3 * r,
            p / r,
            if p <= 0.1 * r { "met" } else { "missed" }
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The floor is evaluations × (evaluation + integrator) plus Rapier's steps.
    #[test]
    fn the_floor_counts_every_piece_once() {
        let mut w = Work {
            label: "x".into(),
            measured_s: 1.0,
            evals: 1000,
            eval_cost_s: 2e-6,
            eval_what: "kernel",
            rapier_steps: None,
            rhs_cost_s: None,
            rest_what: DRIVER,
        };
        assert!((floor_s(&w, 1e-7) - 1000.0 * 2.1e-6).abs() < 1e-15);
        w.rapier_steps = Some((250, 1e-6));
        assert!((floor_s(&w, 1e-7) - (1000.0 * 2.1e-6 + 250e-6)).abs() < 1e-15);
    }
}
