//! Stability along a flight: the Floquet analysis (`stability`) at the flight's own
//! condition, revolution by revolution. Each revolution of a full-body flight (rigid or
//! Rapier) is averaged into a held condition — speed, incidence relative to the angular
//! momentum L, reduced spin — with the flight's inflow model, and analysed there; the
//! release condition is only the first of them (at 8 rev/s the spin halves and the
//! incidence climbs before the body tumbles).

use crate::body::equations::RigidBoomerang;
use crate::flight::record::{Flight, Row};
use crate::studies::stability::{self, Condition, Floquet, Hold, NoPeriodicMotion};
use nalgebra::{UnitQuaternion, Vector3};

/// RK4 steps per period along a flight: a flight is tens of revolutions, each analysed.
/// Measured against the held analysis's 500 over 132 revolutions of five flights of the
/// classic-150 family (146°, 148°, 152° at 12 rev/s, 140° at 8 rev/s, 150° at 20 rev/s):
/// the largest growth within 0.36 %/rev (median 0.01), the first growing revolution the
/// same, at 2.6–3 times less work.
pub const STEPS_PER_REVOLUTION: usize = 200;

/// One revolution of a flight, averaged over its own period (trapezoid in time, the ends
/// interpolated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RevolutionState {
    /// 0 for the release (the state at t = 0, not averaged), then 1, 2, ….
    pub revolution: usize,
    pub t_start_s: f64,
    pub t_end_s: f64,
    pub speed_m_s: f64,
    /// The incidence of the c.m. velocity on the plane normal to L (velocity below it).
    pub alpha_l_rad: f64,
    pub spin_rad_s: f64,
    pub reduced_spin: f64,
    /// The largest angle between body axis and L in the revolution.
    pub max_nutation_deg: f64,
}

impl RevolutionState {
    pub fn condition(&self) -> Condition {
        Condition {
            speed_m_s: self.speed_m_s,
            alpha_rad: self.alpha_l_rad,
            reduced_spin: self.reduced_spin,
        }
    }
}

/// One revolution's analysis.
#[derive(Debug, Clone)]
pub struct AlongRevolution {
    pub state: RevolutionState,
    pub floquet: Result<Floquet, NoPeriodicMotion>,
}

impl AlongRevolution {
    pub fn grows(&self) -> bool {
        self.floquet.as_ref().is_ok_and(Floquet::wobble_grows)
    }
}

/// A flight analysed along its revolutions, up to the tumble or the touchdown.
#[derive(Debug, Clone)]
pub struct AlongFlight {
    pub hold: Hold,
    pub revolutions: Vec<AlongRevolution>,
    /// When the nutation first passed 90° (the spin axis turned over), if it did.
    pub tumble_s: Option<f64>,
    /// When the body first touched the ground (the end of the airborne rows).
    pub touchdown_s: f64,
}

impl AlongFlight {
    /// The first revolution whose wobble grows.
    pub fn first_growth(&self) -> Option<&AlongRevolution> {
        self.revolutions.iter().find(|r| r.grows())
    }
}

/// The spin side of L and the c.m. velocity of a full-body row, world frame. The velocity
/// comes back from Hess's variables (ξ opposite its in-plane part, α from its normal part).
pub fn momentum_and_velocity(b: &RigidBoomerang, r: &Row) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let x = r.rigid?;
    let [w, i, j, k] = x.attitude_wxyz;
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, i, j, k));
    let l = q * b
        .inertia_kg_m2
        .component_mul(&Vector3::from(x.omega_body_rad_s));
    let frame = crate::math::frames::euler_quaternion(
        r.phi_deg.to_radians(),
        r.theta_deg.to_radians(),
        r.psi_deg.to_radians(),
    );
    let a = r.alpha_deg.to_radians();
    let v = frame * Vector3::new(-a.cos(), 0.0, -a.sin()) * r.speed_m_s;
    Some((l * (b.spin_sign / l.norm()), v))
}

/// The incidence of the velocity on the plane normal to L at a row.
pub fn alpha_relative_to_l_rad(b: &RigidBoomerang, r: &Row) -> Option<f64> {
    let (h, v) = momentum_and_velocity(b, r)?;
    Some((-v.dot(&h) / v.norm()).clamp(-1.0, 1.0).asin())
}

/// The time mean of `f` over [t0, t1] from `rows` (sorted in time), by the trapezoid rule
/// with the ends interpolated linearly.
fn mean_over(rows: &[Row], t0: f64, t1: f64, f: &dyn Fn(&Row) -> f64) -> f64 {
    let at = |t: f64| {
        let k = rows
            .partition_point(|r| r.t_s <= t)
            .clamp(1, rows.len() - 1);
        let (a, b) = (&rows[k - 1], &rows[k]);
        let s = ((t - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0);
        f(a) + s * (f(b) - f(a))
    };
    let mut pts = vec![(t0, at(t0))];
    pts.extend(
        rows.iter()
            .filter(|r| r.t_s > t0 && r.t_s < t1)
            .map(|r| (r.t_s, f(r))),
    );
    pts.push((t1, at(t1)));
    let area: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum();
    area / (t1 - t0)
}

/// When a flight's nutation first passes 90° in the air, and when it first touches down.
pub fn tumble_and_touchdown_s(f: &Flight) -> (Option<f64>, f64) {
    let air = f.airborne();
    let tumble = air
        .iter()
        .find(|r| r.rigid.is_some_and(|x| x.nutation_deg > 90.0))
        .map(|r| r.t_s);
    (tumble, air.last().map_or(0.0, |r| r.t_s))
}

/// A full-body flight's release (revolution 0) and its revolutions (each one period of its
/// own spin long) before the tumble or the touchdown, averaged. Empty for a flight without
/// full-body rows.
pub fn revolution_states(b: &RigidBoomerang, f: &Flight) -> Vec<RevolutionState> {
    let (tumble, touchdown) = tumble_and_touchdown_s(f);
    let end = tumble.unwrap_or(touchdown);
    let rows: Vec<Row> = f
        .airborne()
        .iter()
        .filter(|r| r.rigid.is_some())
        .cloned()
        .collect();
    if rows.len() < 2 {
        return Vec::new();
    }
    let alpha = |r: &Row| alpha_relative_to_l_rad(b, r).unwrap_or(f64::NAN);
    let spin = |r: &Row| r.spin_rev_s * std::f64::consts::TAU;
    let r0 = &rows[0];
    // Revolution 0: the release itself (what a Floquet analysis at release holds).
    let mut out = vec![RevolutionState {
        revolution: 0,
        t_start_s: r0.t_s,
        t_end_s: r0.t_s,
        speed_m_s: r0.speed_m_s,
        alpha_l_rad: alpha(r0),
        spin_rad_s: spin(r0),
        reduced_spin: spin(r0) * b.radius_m / r0.speed_m_s,
        max_nutation_deg: r0.rigid.map_or(0.0, |x| x.nutation_deg),
    }];
    let mut t0 = r0.t_s;
    loop {
        let k = rows.partition_point(|r| r.t_s <= t0).clamp(1, rows.len());
        let w = spin(&rows[k - 1]);
        if w.is_nan() || w <= 0.0 {
            break;
        }
        let t1 = t0 + std::f64::consts::TAU / w;
        if t1 > end {
            break;
        }
        let speed = mean_over(&rows, t0, t1, &|r| r.speed_m_s);
        let spin_rad_s = mean_over(&rows, t0, t1, &spin);
        out.push(RevolutionState {
            revolution: out.len(),
            t_start_s: t0,
            t_end_s: t1,
            speed_m_s: speed,
            alpha_l_rad: mean_over(&rows, t0, t1, &alpha),
            spin_rad_s,
            reduced_spin: spin_rad_s * b.radius_m / speed,
            max_nutation_deg: rows
                .iter()
                .filter(|r| r.t_s >= t0 && r.t_s <= t1)
                .filter_map(|r| r.rigid.map(|x| x.nutation_deg))
                .fold(0.0, f64::max),
        });
        t0 = t1;
    }
    out
}

/// The Floquet analysis under `hold` at every revolution of `f` in the held surroundings
/// `env` (`stability::held_environment_of`, the launch's air density), each Newton search
/// starting from the previous revolution's periodic motion; `stop_at_growth` ends at the
/// first revolution whose wobble grows. Pure.
pub fn analyse_flight(
    b: &RigidBoomerang,
    env: &crate::body::equations::Environment,
    f: &Flight,
    hold: Hold,
    stop_at_growth: bool,
) -> AlongFlight {
    let (tumble_s, touchdown_s) = tumble_and_touchdown_s(f);
    let mut revolutions: Vec<AlongRevolution> = Vec::new();
    for state in revolution_states(b, f) {
        let guess = revolutions
            .iter()
            .rev()
            .find_map(|r| r.floquet.as_ref().ok());
        let floquet = stability::analyse_with(
            b,
            env,
            &state.condition(),
            hold,
            guess,
            STEPS_PER_REVOLUTION,
        );
        let r = AlongRevolution { state, floquet };
        let stop = stop_at_growth && r.grows();
        revolutions.push(r);
        if stop {
            break;
        }
    }
    AlongFlight {
        hold,
        revolutions,
        tumble_s,
        touchdown_s,
    }
}

/// The CSV columns of an along-flight analysis (one row per revolution; the Floquet
/// columns empty and `no_periodic_motion` the reason where the periodic solve failed).
pub const CSV_HEADER: &str = "revolution,t_start_s,t_end_s,speed_m_s,alpha_l_deg,spin_rev_s,reduced_spin,max_nutation_deg,hold,largest_growth_per_rev,largest_kind,largest_cycles_per_rev,periodic_wobble_deg,periodic_residual,no_periodic_motion";

/// The CSV of an along-flight analysis.
pub fn csv(a: &AlongFlight) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for r in &a.revolutions {
        let s = &r.state;
        let floquet = match &r.floquet {
            Ok(f) => {
                let m = f.largest();
                format!(
                    "{:.8},{},{:.6},{:.4},{:.3e},",
                    f.max_growth_per_rev(),
                    m.map_or("", |m| m.kind.name()),
                    m.map_or(f64::NAN, |m| m.cycles_per_rev),
                    f.periodic_wobble_deg,
                    f.periodic_residual
                )
            }
            Err(e) => format!(",,,,,\"{}\"", e.reason.replace('"', "'")),
        };
        out += &format!(
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4},{},{floquet}\n",
            s.revolution,
            s.t_start_s,
            s.t_end_s,
            s.speed_m_s,
            s.alpha_l_rad.to_degrees(),
            s.spin_rad_s / std::f64::consts::TAU,
            s.reduced_spin,
            s.max_nutation_deg,
            a.hold
        );
    }
    out
}

/// Fly `launch` in a full-body model and analyse it along its revolutions.
pub fn fly_and_analyse(
    c: &crate::models::Compiled,
    launch: &crate::flight::launch::Launch,
    cfg: &crate::models::ModelConfig,
    hold: Hold,
    stop_at_growth: bool,
) -> Result<(Flight, AlongFlight), crate::Error> {
    if !cfg.model.is_rigid() {
        return Err(crate::Error::Input(crate::InputError::flag(
            "--model",
            "a full-body model (rigid or rapier): the smoothed models have no wobble",
            cfg.model,
        )));
    }
    let flight = crate::models::fly(c, launch, cfg)?;
    let env = crate::body::equations::Environment {
        density_kg_m3: launch.density_kg_m3,
        ..stability::held_environment_of(c, cfg.flight_settings(&c.boomerang, launch))?
    };
    let a = analyse_flight(&c.rigid, &env, &flight, hold, stop_at_growth);
    Ok((flight, a))
}
