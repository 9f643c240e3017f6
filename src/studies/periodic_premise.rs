//! Whether a full-body flight keeps the corrected smoothed theory's premise.
//!
//! `smoothed-periodic` flies on loads averaged over the periodic motion at each held
//! (Ω, α) (`periodic_tables`). A real flight has that motion's loads only if (1) a periodic
//! motion exists along it and attracts (no flip boundary, no growing wobble), (2) the
//! release's transient has died within a small part of the flight, and (3) the flight's
//! condition changes little while it dies. Each is measured here on the full body's own
//! flight, revolution by revolution (`stability_along`, the hold about L), and the first
//! that fails names the reason.

use crate::body::equations::{Environment, RigidBoomerang};
use crate::flight::record::Flight;
use crate::studies::stability::Hold;
use crate::studies::stability_along::{analyse_flight, AlongFlight};

/// Of the flight's revolutions, the share within which the release's transient must die
/// (to 1/e) for the premise to hold: a quarter, so that most of the flight is settled.
pub const SETTLE_SHARE: f64 = 0.25;
/// The largest relative change of the condition over one settling time (1/e) for the
/// premise to hold: the motion follows the condition adiabatically.
pub const DRIFT_PER_SETTLE: f64 = 0.1;

/// What the premise's measures found on one flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Premise {
    /// The revolutions analysed (release excluded), up to the tumble or touchdown.
    pub revolutions: usize,
    /// Revolutions without a periodic motion (the solve's reason in `stability_along`).
    pub without_periodic: usize,
    /// Revolutions whose periodic motion's wobble grows.
    pub growing: usize,
    /// The least-damped mode's e-folding time at the release, in revolutions (∞ when it
    /// does not decay).
    pub settle_revolutions: f64,
    /// The median over revolutions of |ΔΩ|/Ω + |Δα_L| (rad) per revolution.
    pub drift_per_revolution: f64,
    /// The flight's largest nutation in its first revolution over the periodic motion's
    /// (deg each): how far from the periodic motion the release starts.
    pub first_nutation_deg: f64,
    pub first_periodic_wobble_deg: f64,
}

/// Which of the premise's conditions fails first, if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    FlipBoundary,
    WobbleGrows,
    NotSettled,
    DriftsFasterThanItSettles,
    Holds,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::FlipBoundary => "flip-boundary",
            Verdict::WobbleGrows => "wobble-grows",
            Verdict::NotSettled => "not-settled",
            Verdict::DriftsFasterThanItSettles => "drifts-faster-than-it-settles",
            Verdict::Holds => "holds",
        }
    }
}

impl Premise {
    /// The measures of an along-flight analysis (hold about L). Pure.
    pub fn of(a: &AlongFlight) -> Premise {
        let after: Vec<_> = a.revolutions.iter().skip(1).collect();
        let growth = a
            .revolutions
            .first()
            .and_then(|r| r.floquet.as_ref().ok())
            .map_or(f64::NAN, |f| f.max_growth_per_rev());
        let settle_revolutions = if growth < 0.0 {
            -1.0 / (1.0 + growth).ln()
        } else {
            f64::INFINITY
        };
        let drifts: Vec<f64> = after
            .windows(2)
            .map(|w| {
                let (s0, s1) = (&w[0].state, &w[1].state);
                ((s1.reduced_spin - s0.reduced_spin) / s0.reduced_spin).abs()
                    + (s1.alpha_l_rad - s0.alpha_l_rad).abs()
            })
            .filter(|d| d.is_finite())
            .collect();
        let first = after.first();
        Premise {
            revolutions: after.len(),
            without_periodic: after.iter().filter(|r| r.floquet.is_err()).count(),
            growing: after.iter().filter(|r| r.grows()).count(),
            settle_revolutions,
            drift_per_revolution: crate::studies::divergence::median(drifts),
            first_nutation_deg: first.map_or(f64::NAN, |r| r.state.max_nutation_deg),
            first_periodic_wobble_deg: first
                .and_then(|r| r.floquet.as_ref().ok())
                .map_or(f64::NAN, |f| f.periodic_wobble_deg),
        }
    }

    /// The relative change of the condition over one settling time.
    pub fn drift_per_settle(&self) -> f64 {
        self.drift_per_revolution * self.settle_revolutions
    }

    /// The first condition that fails, in the order of the module's list.
    pub fn verdict(&self) -> Verdict {
        // Written so that a NaN measure fails its condition.
        let settled = self.settle_revolutions <= SETTLE_SHARE * self.revolutions as f64;
        let slow = self.drift_per_settle() <= DRIFT_PER_SETTLE;
        if self.without_periodic > 0 {
            Verdict::FlipBoundary
        } else if self.growing > 0 {
            Verdict::WobbleGrows
        } else if !settled {
            Verdict::NotSettled
        } else if !slow {
            Verdict::DriftsFasterThanItSettles
        } else {
            Verdict::Holds
        }
    }
}

/// The premise's measures on a full-body flight `f` of `b` in the held air `env`
/// (`stability::held_environment_of` at the launch's density). Pure.
pub fn measure(b: &RigidBoomerang, env: &Environment, f: &Flight) -> Premise {
    Premise::of(&analyse_flight(b, env, f, Hold::AngularMomentum, false))
}

/// The full body's own loads over its revolutions against the periodic tables' at each
/// revolution's condition: whether the tables, not the equations flown on them, are
/// where the corrected theory departs from the body.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCheck {
    /// Revolutions compared (those inside the tables' mesh, with a periodic motion).
    pub revolutions: usize,
    /// Medians over them of |ΔT0⊥|/|T0⊥| (the in-plane torque, which turns the disk) and
    /// |ΔF0ζ|/|F0ζ| (the lift), the flight's revolution mean against the tables'.
    pub torque_in_plane_rel: f64,
    pub lift_rel: f64,
    /// The same against the periodic motion solved at each revolution's own condition
    /// (no table between): what the premise itself misses.
    pub exact_torque_in_plane_rel: f64,
    pub exact_lift_rel: f64,
    /// The tables against that solve: what they miss, split into the solve at the tables'
    /// own (Reynolds) speed against the revolution's (the section data's speed dependence)
    /// and the tables against the solve at their speed (the interpolation).
    pub tables_torque_in_plane_rel: f64,
    pub speed_torque_in_plane_rel: f64,
    pub interpolation_torque_in_plane_rel: f64,
}

/// |Δ in-plane torque| / |in-plane torque of `b`| and |Δ lift| / |lift of `b`|.
fn differences(a: &[f64; 6], b: &[f64; 6]) -> (f64, f64) {
    (
        (a[3] - b[3]).hypot(a[4] - b[4]) / b[3].hypot(b[4]),
        ((a[2] - b[2]) / b[2]).abs(),
    )
}

/// The loads' coefficients at one row of a full-body flight, in the frame of the periodic
/// tables (ζ along L's spin side, ξ the air's direction in L's plane), or `None` without
/// rigid extras.
fn row_coefficients(
    b: &RigidBoomerang,
    env: &Environment,
    r: &crate::flight::record::Row,
) -> Option<[f64; 6]> {
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    let x = r.rigid?;
    let (h_world, v_world) = crate::studies::stability_along::momentum_and_velocity(b, r)?;
    let [w, i, j, k] = x.attitude_wxyz;
    let attitude = UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k));
    let s = crate::body::equations::BodyState {
        pos_m: Vector3::new(0.0, 0.0, 100.0),
        vel_m_s: v_world,
        attitude,
        omega_body_rad_s: Vector3::from(x.omega_body_rad_s),
    };
    let wrench = crate::body::equations::aero_eval(b, &s, env, None, None).wrench;
    let (h, v) = (
        attitude.inverse_transform_vector(&h_world),
        attitude.inverse_transform_vector(&v_world),
    );
    let xi = -(v - h * h.dot(&v)).normalize();
    let frame = [xi, h.cross(&xi), h];
    let q = env.density_kg_m3 * v.norm_squared() * b.radius_m * b.radius_m;
    Some([0, 1, 2, 3, 4, 5].map(|k| {
        if k < 3 {
            wrench.force_n.dot(&frame[k]) / q
        } else {
            wrench.torque_nm.dot(&frame[k - 3]) / (q * b.radius_m)
        }
    }))
}

/// [`LoadCheck`] of flight `f` of `b` (rows a few tens per revolution; no inflow, which
/// the rows do not carry) against `tables` in the held air `env`. Pure.
pub fn load_check(
    b: &RigidBoomerang,
    env: &Environment,
    f: &Flight,
    tables: &crate::smoothed::tables::AeroTables,
) -> LoadCheck {
    let rows = f.airborne();
    let inside = |x: f64, nodes: &[f64]| nodes.first() <= Some(&x) && Some(&x) <= nodes.last();
    let mut d: [Vec<f64>; 7] = Default::default();
    let (mut guess, mut guess_at_tables) = (None, None);
    let states = crate::studies::stability_along::revolution_states(b, f);
    // At most LOAD_CHECK_REVOLUTIONS of them, evenly over the flight: two periodic solves
    // each.
    let stride = states.len().div_ceil(LOAD_CHECK_REVOLUTIONS).max(1);
    for s in states.iter().skip(1).step_by(stride) {
        let (alpha, reduced) = (s.alpha_l_rad, s.reduced_spin);
        if !inside(alpha, &tables.alpha_rad)
            || !inside(reduced, &tables.reduced_spin)
            || tables.missing_at(reduced, alpha).is_some()
        {
            continue;
        }
        let window: Vec<[f64; 6]> = rows
            .iter()
            .filter(|r| r.t_s >= s.t_start_s && r.t_s < s.t_end_s)
            .filter_map(|r| row_coefficients(b, env, r))
            .collect();
        if window.len() < 8 {
            continue;
        }
        let mean = [0, 1, 2, 3, 4, 5]
            .map(|k| window.iter().map(|c| c[k]).sum::<f64>() / window.len() as f64);
        let t = tables.eval(reduced, alpha);
        let Some((exact, found)) = solved_mean(b, env, &s.condition(), guess.as_ref()) else {
            continue;
        };
        guess = Some(found);
        let at_tables = crate::studies::stability::Condition {
            speed_m_s: crate::TABLE_REYNOLDS_SPEED_M_S,
            ..s.condition()
        };
        let Some((reference, found)) = solved_mean(b, env, &at_tables, guess_at_tables.as_ref())
        else {
            continue;
        };
        guess_at_tables = Some(found);
        let ((t_rel, l_rel), (te, le)) = (differences(&mean, &t), differences(&mean, &exact));
        let split = [
            differences(&t, &exact).0,
            differences(&reference, &exact).0,
            differences(&t, &reference).0,
        ];
        for (v, x) in d
            .iter_mut()
            .zip([t_rel, l_rel, te, le].into_iter().chain(split))
        {
            v.push(x);
        }
    }
    let compared = d[0].len();
    let [torque, lift, exact_torque, exact_lift, tables_torque, speed, interpolation] =
        d.map(crate::studies::divergence::median);
    LoadCheck {
        revolutions: compared,
        torque_in_plane_rel: torque,
        lift_rel: lift,
        exact_torque_in_plane_rel: exact_torque,
        exact_lift_rel: exact_lift,
        tables_torque_in_plane_rel: tables_torque,
        speed_torque_in_plane_rel: speed,
        interpolation_torque_in_plane_rel: interpolation,
    }
}

/// The periodic motion's mean coefficients at `c` (hold about L, the along-flight steps),
/// and the motion for the next warm start.
fn solved_mean(
    b: &RigidBoomerang,
    env: &Environment,
    c: &crate::studies::stability::Condition,
    guess: Option<&crate::studies::stability::Floquet>,
) -> Option<([f64; 6], crate::studies::stability::Floquet)> {
    use crate::studies::stability;
    let steps = crate::studies::stability_along::STEPS_PER_REVOLUTION;
    let f = stability::analyse_with(b, env, c, Hold::AngularMomentum, guess, steps).ok()?;
    Some((stability::periodic_mean_coefficients(b, env, &f)?, f))
}

/// The most revolutions a [`LoadCheck`] compares (evenly spaced over the flight).
pub const LOAD_CHECK_REVOLUTIONS: usize = 24;

/// Rows per revolution of the flight a [`LoadCheck`] averages (the loads' 2/rev part
/// resolved tenfold over).
pub const LOAD_CHECK_ROWS_PER_REVOLUTION: f64 = 40.0;

/// [`load_check`] of `launch` flown in `rigid` without inflow against the
/// `smoothed-periodic` tables of the same settings (no inflow: the rows carry no inflow
/// state to evaluate the loads with).
pub fn check_launch(
    c: &crate::models::Compiled,
    launch: &crate::flight::launch::Launch,
    reversed_load: crate::model::settings::ReversedLoad,
) -> Result<LoadCheck, crate::Error> {
    use crate::model::settings::InflowModel;
    use crate::models::{Model, ModelConfig};
    let mut l = launch.clone();
    l.output_interval_s =
        Some(std::f64::consts::TAU / l.spin_rad_s / LOAD_CHECK_ROWS_PER_REVOLUTION);
    let config = |model| ModelConfig {
        inflow: Some(InflowModel::None),
        reversed_load: Some(reversed_load),
        ..ModelConfig::new(model)
    };
    let rigid = config(Model::Rigid);
    let flight = crate::models::fly(c, &l, &rigid)?;
    let env = Environment {
        density_kg_m3: l.density_kg_m3,
        ..crate::studies::stability::held_environment_of(
            c,
            rigid.flight_settings(&c.boomerang, &l),
        )?
    };
    let periodic =
        crate::studies::periodic_tables::prepare(c, &l, &config(Model::SmoothedPeriodic))?;
    let tables = periodic
        .tables
        .expect("prepare gives smoothed-periodic its tables");
    Ok(load_check(&c.rigid, &env, &flight, &tables))
}
