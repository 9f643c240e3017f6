//! Floquet analysis of the spinning body's fast motion (the wobble) at a held flight
//! condition.
//!
//! Hess and Vassberg freeze the slow variables (speed, angle of incidence, spin) to study
//! the attitude; so does this. The body's angular velocity (with the dynamic inflow states
//! when they are on) follows Euler's equations under the blade-element loads, which are
//! periodic in the spin phase; the spin ω3 is held. What is held about the air is the
//! [`Hold`]: by default the incidence relative to the angular momentum L (the nutation cones
//! the body axis about L at about 2/rev while the path turns a few degrees a revolution,
//! so in a flight the incidence the blades see oscillates with the nutation), or relative
//! to the body axis (which deletes that feedback), or not at all (the c.m. velocity a state:
//! the path turns under the blades' force, the speed held).
//!
//! The air's direction within the disk is carried with the axis it is held to (parallel
//! transport, as a path turning with the axis carries it), so the held equations do not
//! depend on where the body points: the attitude in space is not a state, and its three
//! multipliers are exactly 1. The periodic motion (period free) is found by Newton; the
//! monodromy matrix maps a small change of the state over one period (central differences
//! of fixed-step RK4 flows); its eigenvalues, the Floquet multipliers, give each mode's
//! growth per revolution. Only the multipliers that are 1 analytically are set aside
//! ([`NEUTRAL`]); every other mode counts, whatever it moves.

use crate::aero::packed::FlowModes;
use crate::body::equations::{self, BodyState, Environment, RigidBoomerang};
use crate::model::settings::InflowModel;
use nalgebra::{Complex, DMatrix, DVector, UnitQuaternion, Vector3};
use std::cell::Cell;
use std::rc::Rc;

/// RK4 steps per period: the torque-free nutation multiplier to about 1e-9 (1000 steps:
/// 1e-10, at twice the cost).
pub const STEPS_PER_REVOLUTION: usize = 500;
/// Relative size of the finite-difference perturbations.
const PERTURBATION: f64 = 1e-6;

/// What the held condition holds the air to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// Speed and incidence relative to the angular momentum's direction, the air's
    /// direction carried with it: the body axis nutates through the air (the default).
    AngularMomentum,
    /// Speed and incidence relative to the body's 3-axis, carried with it: no incidence
    /// feedback from the nutation (how the analysis held it before).
    BodyAxis,
    /// The c.m. velocity a state turned by the blades' force (no gravity), its magnitude
    /// held: the periodic motion is the steady turn, whose incidence is found with it.
    Translation,
}

impl Hold {
    pub const ALL: [Hold; 3] = [Hold::AngularMomentum, Hold::BodyAxis, Hold::Translation];

    pub fn name(self) -> &'static str {
        match self {
            Hold::AngularMomentum => "angular-momentum",
            Hold::BodyAxis => "body-axis",
            Hold::Translation => "translation",
        }
    }

    pub fn from_name(s: &str) -> Option<Hold> {
        Hold::ALL.into_iter().find(|h| h.name() == s)
    }

    /// One line for the outputs.
    pub fn describe(self) -> &'static str {
        match self {
            Hold::AngularMomentum => "speed, incidence and spin held, the incidence relative to the angular momentum (the body axis nutates through the air)",
            Hold::BodyAxis => "speed, incidence and spin held, the incidence relative to the body axis (no incidence feedback from the nutation)",
            Hold::Translation => "speed and spin held, the c.m. velocity turned by the blades' force (no gravity): the steady turn, its incidence found",
        }
    }
}

impl std::fmt::Display for Hold {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A held flight condition: the air's speed and angle of incidence (velocity below the
/// disk plane), and the reduced spin Ω = ω a / v. Under [`Hold::Translation`] α is only
/// the start of the search for the steady turn's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    pub speed_m_s: f64,
    pub alpha_rad: f64,
    pub reduced_spin: f64,
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "Ω = {:.3}, α = {:.2}°, v = {} m/s",
            self.reduced_spin,
            self.alpha_rad.to_degrees(),
            crate::error::number_short(self.speed_m_s)
        )
    }
}

/// What a mode mostly moves (from its eigenvector; a description, never a reason to set a
/// mode aside).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// The transverse angular velocity: the body axis wobbling about the momentum.
    Nutation,
    /// The incidence of the path on the disk ([`Hold::Translation`] only).
    Incidence,
    /// The dynamic inflow states.
    Inflow,
}

impl ModeKind {
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Nutation => "nutation",
            ModeKind::Incidence => "incidence",
            ModeKind::Inflow => "inflow",
        }
    }
}

/// One Floquet multiplier.
#[derive(Debug, Clone, Copy)]
pub struct Mode {
    pub multiplier: Complex<f64>,
    /// |μ| − 1: the fraction the mode grows by in one revolution.
    pub growth_per_rev: f64,
    /// arg μ / 2π in [0, 0.5]: the mode's frequency in cycles per revolution, modulo 1.
    pub cycles_per_rev: f64,
    pub kind: ModeKind,
}

/// The multipliers that are 1 analytically, set aside with the reason (every other one
/// counts): (what, how many, why).
pub const NEUTRAL: [(&str, &str, &str); 3] = [
    ("attitude in space", "3", "the held equations are the same whichever way the body points (the air is carried with the axis), so a turn of the whole motion stays a motion: not a state of the problem"),
    ("spin ω3", "1", "held (Hess's slow variable): not a state of the problem"),
    ("phase along the periodic motion", "1", "the held equations do not depend on time, so a shift along the periodic motion returns shifted: the multiplier whose eigenvector lies along the flow, reported as measured"),
];

/// The periodic motion: the held state at phase 0 ([air direction or velocity in the body
/// (3), body angular velocity (3), inflow states (3, dynamic inflow only)]) and its period.
#[derive(Debug, Clone, PartialEq)]
pub struct Periodic {
    pub state: Vec<f64>,
    pub period_s: f64,
}

impl Periodic {
    pub fn omega_body_rad_s(&self) -> Vector3<f64> {
        Vector3::new(self.state[3], self.state[4], self.state[5])
    }
}

/// The analysis at one condition.
#[derive(Debug, Clone)]
pub struct Floquet {
    pub hold: Hold,
    /// The condition analysed (under [`Hold::Translation`], with the steady turn's α).
    pub condition: Condition,
    pub period_s: f64,
    pub spin_rad_s: f64,
    /// RK4 steps per period of the flows.
    pub steps_per_revolution: usize,
    /// Every multiplier but the [`NEUTRAL`] ones.
    pub modes: Vec<Mode>,
    /// The phase's multiplier as measured (1 analytically) and the |cos| of its
    /// eigenvector with the flow direction at the start (1 analytically): the numerics'
    /// own check.
    pub phase_multiplier: f64,
    pub phase_alignment: f64,
    /// In the coordinates [phase (rad), (incidence (rad),) ω1, ω2 (rad/s), inflow (m/s)].
    pub monodromy: DMatrix<f64>,
    pub periodic: Periodic,
    /// How far from periodic the motion is: the largest change over the period, relative
    /// (angles in rad, rates over the spin, inflow over its size).
    pub periodic_residual: f64,
    /// The forced wobble: the largest angle, over the periodic motion, between the body's
    /// 3-axis and its angular momentum (deg).
    pub periodic_wobble_deg: f64,
    /// The right-hand sides of the held equations the analysis evaluated, counted (its
    /// failed starts and continuation included): the work `bench` weighs.
    pub rhs_evaluations: usize,
}

/// Growth per revolution below which a counted mode is taken as neutral in a verdict:
/// 0.1 % per revolution doubles in about 700 revolutions, longer than any flight (a 10-s
/// flight at 12 rev/s is 120); every mode is still reported with its own growth.
pub const NEUTRAL_GROWTH_PER_REV: f64 = 1e-3;

/// The largest relative residual at which the motion counts as periodic (Newton stops at
/// 1e-10 where the loads are smooth; flow reversals make the map rough near 1e-5).
pub const PERIODIC_RESIDUAL: f64 = 1e-3;

impl Floquet {
    /// The fastest-growing mode of all counted ones.
    pub fn largest(&self) -> Option<&Mode> {
        self.modes
            .iter()
            .max_by(|a, b| a.growth_per_rev.total_cmp(&b.growth_per_rev))
    }

    /// The largest growth per revolution over every counted mode.
    pub fn max_growth_per_rev(&self) -> f64 {
        self.largest().map_or(f64::NAN, |m| m.growth_per_rev)
    }

    /// Whether the wobble grows: some counted mode beyond [`NEUTRAL_GROWTH_PER_REV`].
    pub fn wobble_grows(&self) -> bool {
        self.max_growth_per_rev() > NEUTRAL_GROWTH_PER_REV
    }
}

/// A periodic solve that failed: the condition and why. Never a verdict on stability.
#[derive(Debug, Clone, PartialEq)]
pub struct NoPeriodicMotion {
    pub condition: Condition,
    pub hold: Hold,
    pub reason: String,
    /// The right-hand sides evaluated before it failed, counted.
    pub rhs_evaluations: usize,
}

impl std::fmt::Display for NoPeriodicMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "no periodic motion found at {} (hold {}): {}",
            self.condition, self.hold, self.reason
        )
    }
}

impl std::error::Error for NoPeriodicMotion {}

/// The surroundings of the analysis: sea-level air with `settings`, no wind; gravity 0
/// (the translation is held, or turns the path with no weight to carry). With
/// `pitt-peters-averaged` the caller gives it the tables' balance (`averaged_inflow`), as
/// `models::fly` does.
pub fn held_environment(settings: crate::model::settings::AeroSettings) -> Environment {
    Environment {
        gravity_m_s2: 0.0,
        density_kg_m3: crate::RHO_AIR_KG_M3,
        wind: crate::flight::launch::Wind {
            speed_m_s: 0.0,
            gradient_per_s: 0.0,
            direction_rad: 0.0,
        },
        aero: true,
        settings,
        extra_torque_world: None,
        averaged_inflow: None,
    }
}

/// [`held_environment`] for a compiled boomerang: with `pitt-peters-averaged`, its tables'
/// balance (built or read from the cache).
pub fn held_environment_of(
    c: &crate::models::Compiled,
    settings: crate::model::settings::AeroSettings,
) -> Result<Environment, crate::error::SimError> {
    let mut env = held_environment(settings);
    if settings.inflow.reads_tables() {
        let tables: std::sync::Arc<dyn crate::aero::inflow::AveragedInflow> =
            c.tables(&settings)?;
        env.averaged_inflow = Some(tables);
    }
    Ok(env)
}

/// The torque-free nutation frequency seen in the body, in cycles per revolution of the
/// spin: √((I3 − I1)(I3 − I2)/(I1 I2)) (Euler's equations linearised about a steady spin).
pub fn torque_free_nutation_per_rev(inertia_kg_m2: &Vector3<f64>) -> f64 {
    let i = inertia_kg_m2;
    ((i.z - i.x) * (i.z - i.y) / (i.x * i.y)).sqrt()
}

/// One held problem: the body, its air, the condition and the hold.
#[derive(Clone)]
struct Problem<'a> {
    b: &'a RigidBoomerang,
    env: Environment,
    c: Condition,
    hold: Hold,
    /// The held spin ω3 (signed as the body spins).
    spin: f64,
    /// RK4 steps per period.
    steps: usize,
    /// Right-hand sides evaluated so far, shared by the problems made from this one (a
    /// count for `bench`, which no result reads).
    evaluations: Rc<Cell<usize>>,
}

impl Problem<'_> {
    /// The perturbation coordinates: the phase (rad), the incidence (rad, translation
    /// only), ω1, ω2 (rad/s), the inflow states (m/s).
    fn dim<const N: usize>(&self) -> usize {
        self.first_rate() + 2 + (N - 6)
    }
    /// The coordinate index of ω1.
    fn first_rate(&self) -> usize {
        if self.hold == Hold::Translation {
            2
        } else {
            1
        }
    }
    /// The direction the incidence is held to, in the body (the spin side of L for the
    /// angular-momentum hold).
    fn axis(&self, omega: &Vector3<f64>) -> Vector3<f64> {
        match self.hold {
            Hold::AngularMomentum => {
                let l = self.b.inertia_kg_m2.component_mul(omega);
                l * (self.b.spin_sign / l.norm())
            }
            _ => Vector3::z(),
        }
    }
    /// The air's velocity in the body (the body's, no wind).
    fn air<const N: usize>(&self, y: &[f64; N]) -> Vector3<f64> {
        let first = Vector3::new(y[0], y[1], y[2]);
        if self.hold == Hold::Translation {
            return first;
        }
        let h = self.axis(&Vector3::new(y[3], y[4], y[5]));
        -(first * self.c.alpha_rad.cos() + h * self.c.alpha_rad.sin()) * self.c.speed_m_s
    }
}

fn vec3<const N: usize>(y: &[f64; N], at: usize) -> Vector3<f64> {
    Vector3::new(y[at], y[at + 1], y[at + 2])
}

/// The held equations. The air's in-plane direction u (or the velocity v) lives in the
/// body: u̇ = −(u · ḣ) h − ω × u carries it with the held axis h (ḣ its rate in space, in
/// body axes), keeping u ⊥ h; v̇ = F⊥/m − ω × v turns the path by the force across it.
fn rhs<const N: usize>(p: &Problem, y: &[f64; N], modes: Option<&FlowModes>) -> [f64; N] {
    let omega = vec3(y, 3);
    let v = p.air(y);
    let s = BodyState {
        pos_m: Vector3::new(0.0, 0.0, 100.0),
        vel_m_s: v,
        attitude: UnitQuaternion::identity(),
        omega_body_rad_s: omega,
    };
    let inflow = (N == 9).then(|| crate::aero::inflow::InflowState::from_array([y[6], y[7], y[8]]));
    let e = equations::aero_eval(p.b, &s, &p.env, modes, inflow.as_ref());
    let mut wdot = equations::omega_dot(&p.b.inertia_kg_m2, &omega, &e.wrench.torque_nm);
    // The spin is held (Hess's slow variable): the loads stay periodic.
    wdot.z = 0.0;
    let first = match p.hold {
        Hold::Translation => {
            let a = e.wrench.force_n / p.b.mass_kg - omega.cross(&v);
            let n = v.normalize();
            a - n * n.dot(&a)
        }
        hold => {
            let u = vec3(y, 0);
            let h = p.axis(&omega);
            let h_rate_in_space = omega.cross(&h)
                + if hold == Hold::AngularMomentum {
                    let i = p.b.inertia_kg_m2;
                    let l = i.component_mul(&omega);
                    let ldot = i.component_mul(&wdot);
                    (ldot - l * (l.dot(&ldot) / l.norm_squared())) * (p.b.spin_sign / l.norm())
                } else {
                    Vector3::zeros()
                };
            -h * u.dot(&h_rate_in_space) - omega.cross(&u)
        }
    };
    let mut d = [0.0; N];
    d[..3].copy_from_slice(first.as_slice());
    d[3..6].copy_from_slice(wdot.as_slice());
    if N == 9 {
        d[6..9].copy_from_slice(&e.inflow_rate.to_array());
    }
    d
}

/// Back onto the constraint after a step: u unit and ⊥ h, |v| the held speed.
fn renormalise<const N: usize>(p: &Problem, y: &mut [f64; N]) {
    let first = vec3(y, 0);
    let fixed = if p.hold == Hold::Translation {
        first * (p.c.speed_m_s / first.norm())
    } else {
        let h = p.axis(&vec3(y, 3));
        (first - h * h.dot(&first)).normalize()
    };
    y[..3].copy_from_slice(fixed.as_slice());
}

/// Where a flow's stages take the elements' flow-reversal sides from. The loads jump where
/// an element's flow reverses; the perturbed flows of the finite differences keep the
/// reference flow's sides stage by stage, so that the map they difference is smooth (a
/// perturbation moves a jump by O(perturbation), which changes the flow by as much).
enum Sides<'a> {
    Own,
    Record(Vec<Option<FlowModes>>),
    /// The recorded sides, read in order (borrowed: a flow's thousands of stages copy none).
    Replay(&'a [Option<FlowModes>], usize),
}

/// The flow over `t_s` by `steps` fixed RK4 steps; the largest nutation seen goes to
/// `wobble_rad`.
fn flow_in<const N: usize>(
    p: &Problem,
    y0: &[f64; N],
    (t_s, steps): (f64, usize),
    sides: &mut Sides,
    mut wobble_rad: Option<&mut f64>,
) -> [f64; N] {
    let h = t_s / steps as f64;
    let mut f = |y: &[f64; N]| match sides {
        Sides::Own => rhs(p, y, None),
        Sides::Record(list) => {
            let m =
                p.b.packed_aero
                    .flow_modes(&p.air(y), &vec3(y, 3), p.env.settings.reversed_load);
            let d = rhs(p, y, m.as_ref());
            list.push(m);
            d
        }
        Sides::Replay(list, k) => {
            *k += 1;
            rhs(p, y, list[*k - 1].as_ref())
        }
    };
    let mut y = *y0;
    p.count(4 * steps);
    for _ in 0..steps {
        y = crate::math::ode::rk4_step(&mut f, &y, h);
        renormalise(p, &mut y);
        if let Some(w) = wobble_rad.as_deref_mut() {
            *w = w.max(equations::nutation_rad(p.b, &vec3(&y, 3)));
        }
    }
    y
}

/// One period's flow with the flow-reversal sides of the state itself.
fn period_flow<const N: usize>(p: &Problem, y0: &[f64; N], period_s: f64) -> [f64; N] {
    flow_in(p, y0, (period_s, p.steps), &mut Sides::Own, None)
}

/// Rotate `v` about the unit axis `k` by `angle` (Rodrigues).
fn rotated(v: &Vector3<f64>, k: &Vector3<f64>, angle: f64) -> Vector3<f64> {
    let (s, c) = angle.sin_cos();
    v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c))
}

fn wrap_pi(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// The perturbation coordinates of `y` about `r` (inverse of [`perturbed`] to first
/// order): the phase is the turn of the air's direction about the held axis (translation:
/// the velocity's azimuth about the body axis, then its elevation).
fn coordinates<const N: usize>(p: &Problem, r: &[f64; N], y: &[f64; N]) -> Vec<f64> {
    let (fr, fy) = (vec3(r, 0), vec3(y, 0));
    let mut out = if p.hold == Hold::Translation {
        let elevation = |v: &Vector3<f64>| (v.z / v.norm()).clamp(-1.0, 1.0).asin();
        vec![
            wrap_pi(fy.y.atan2(fy.x) - fr.y.atan2(fr.x)),
            elevation(&fy) - elevation(&fr),
        ]
    } else {
        let h = p.axis(&vec3(r, 3));
        let proj = fy - h * h.dot(&fy);
        vec![h.dot(&fr.cross(&proj)).atan2(fr.dot(&proj))]
    };
    out.extend([y[3] - r[3], y[4] - r[4]]);
    out.extend((6..N).map(|i| y[i] - r[i]));
    out
}

/// The state `y` with its k-th perturbation coordinate moved by `d`.
fn perturbed<const N: usize>(p: &Problem, y: &[f64; N], k: usize, d: f64) -> [f64; N] {
    let mut out = *y;
    let first = vec3(y, 0);
    let rate = p.first_rate();
    let moved = if k == 0 && p.hold == Hold::Translation {
        rotated(&first, &Vector3::z(), d)
    } else if k == 0 {
        rotated(&first, &p.axis(&vec3(y, 3)), d)
    } else if k == 1 && p.hold == Hold::Translation {
        let side = Vector3::z().cross(&first).normalize();
        rotated(&first, &side, -d)
    } else {
        if k < rate + 2 {
            out[3 + k - rate] += d;
        } else {
            out[6 + k - rate - 2] += d;
        }
        first
    };
    out[..3].copy_from_slice(moved.as_slice());
    renormalise(p, &mut out);
    out
}

/// The coordinates' scales: angles 1 rad, rates the spin, inflow its size (≥ 1 m/s).
fn scales<const N: usize>(p: &Problem, y0: &[f64; N]) -> Vec<f64> {
    let rate = p.first_rate();
    let inflow = (6..N).fold(1.0_f64, |m, i| m.max(y0[i].abs()));
    (0..p.dim::<N>())
        .map(|k| match k {
            k if k < rate => 1.0,
            k if k < rate + 2 => p.spin.abs(),
            _ => inflow,
        })
        .collect()
}

/// The rate of the coordinates along the flow at `y` (central difference over one RK4
/// step each way): the flow direction f, and ∂(end)/∂(period) for Newton.
fn coordinate_rate<const N: usize>(p: &Problem, y: &[f64; N], period_s: f64) -> Vec<f64> {
    let h = period_s / p.steps as f64;
    let ahead = flow_in(p, y, (h, 1), &mut Sides::Own, None);
    let behind = flow_in(p, y, (-h, 1), &mut Sides::Own, None);
    let (a, b) = (coordinates(p, y, &ahead), coordinates(p, y, &behind));
    a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect()
}

/// The monodromy matrix about the period from `y0`, the state at its end, and the largest
/// nutation along it (the forced wobble, rad).
struct Monodromy<const N: usize> {
    end: [f64; N],
    m: DMatrix<f64>,
    wobble_rad: f64,
}

fn monodromy<const N: usize>(
    p: &Problem,
    y0: &[f64; N],
    period_s: f64,
    scale: &[f64],
) -> Monodromy<N> {
    let dim = scale.len();
    let span = (period_s, p.steps);
    let mut recorded = Sides::Record(Vec::new());
    let mut wobble_rad = equations::nutation_rad(p.b, &vec3(y0, 3));
    let reference = flow_in(p, y0, span, &mut recorded, Some(&mut wobble_rad));
    let Sides::Record(sides) = recorded else {
        unreachable!()
    };
    let replayed = |y: &[f64; N]| flow_in(p, y, span, &mut Sides::Replay(&sides, 0), None);
    let mut m = DMatrix::zeros(dim, dim);
    for k in 0..dim {
        let h = PERTURBATION * scale[k];
        let up = coordinates(p, &reference, &replayed(&perturbed(p, y0, k, h)));
        let down = coordinates(p, &reference, &replayed(&perturbed(p, y0, k, -h)));
        for i in 0..dim {
            m[(i, k)] = (up[i] - down[i]) / (2.0 * h);
        }
    }
    Monodromy {
        end: reference,
        m,
        wobble_rad,
    }
}

/// The periodic residual of `y0` over `period_s`: the change of every coordinate, its
/// largest scaled size (∞ if not finite), and the state at the end.
fn residual<const N: usize>(
    p: &Problem,
    y0: &[f64; N],
    period_s: f64,
    scale: &[f64],
) -> (Vec<f64>, f64, [f64; N]) {
    let end = period_flow(p, y0, period_s);
    let r = coordinates(p, y0, &end);
    let size = r.iter().zip(scale).fold(0.0_f64, |m, (x, s)| {
        let x = (x / s).abs();
        if x.is_finite() {
            m.max(x)
        } else {
            f64::INFINITY
        }
    });
    (r, size, end)
}

/// Newton iterations onto the periodic motion (most converge in 3–5).
const MAX_NEWTON: usize = 12;
/// Where Newton stops: the multipliers then move by about as much (1e-10), far below any
/// growth reported.
const NEWTON_STOP: f64 = 1e-10;
/// Monodromies rebuilt in one Newton search before it gives up (each is 2·dim + 1 flows;
/// a search that needs more is not converging).
const MAX_REBUILDS: usize = 4;
/// What a chord step must cut the residual by to keep the Jacobian.
const CHORD_CUT: f64 = 0.5;
/// The continuation in the air's density: its smallest step, before it reports the motion
/// lost.
const MIN_DENSITY_STEP: f64 = 1.0 / 32.0;

/// A periodic motion found: start, period, residual, and the monodromy there.
struct Found<const N: usize> {
    y0: [f64; N],
    period_s: f64,
    residual: f64,
    monodromy: DMatrix<f64>,
    wobble_rad: f64,
}

/// Newton (chord steps: the Jacobian of the last monodromy — or of a nearby condition's,
/// `jacobian` — is kept while each step cuts the residual fivefold, else rebuilt at the
/// last accepted point) on every coordinate but the phase, and the period, so that every
/// coordinate returns.
fn solve<const N: usize>(
    p: &Problem,
    start: [f64; N],
    period0_s: f64,
    jacobian: Option<&DMatrix<f64>>,
    max_rebuilds: usize,
) -> Result<Found<N>, String> {
    let scale = scales(p, &start);
    let dim = scale.len();
    let revolution_s = std::f64::consts::TAU / p.spin.abs();
    let (mut y0, mut period_s) = (start, period0_s);
    let (mut r, mut size, end) = residual(p, &y0, period_s, &scale);
    let mut dt = coordinate_rate(p, &end, period_s);
    let (mut wobble_rad, mut rebuilds) = (f64::NAN, 0);
    let (mut m, mut fresh) = match jacobian.filter(|j| j.nrows() == dim) {
        Some(j) => (j.clone(), false),
        None => {
            let d = monodromy(p, &y0, period_s, &scale);
            wobble_rad = d.wobble_rad;
            (d.m, true)
        }
    };
    for _ in 0..4 * MAX_NEWTON {
        if !(size >= NEWTON_STOP && size.is_finite()) {
            break;
        }
        let jac = DMatrix::from_fn(dim, dim, |i, j| {
            if j + 1 < dim {
                m[(i, j + 1)] - if i == j + 1 { 1.0 } else { 0.0 }
            } else {
                dt[i]
            }
        });
        let step = jac.lu().solve(&DVector::from_vec(r.clone()));
        // A fresh Jacobian's step is damped until it helps; a kept one's must cut the
        // residual by CHORD_CUT (a flow) or the Jacobian is rebuilt (2·dim + 1 flows).
        let damping: &[f64] = if fresh {
            &[1.0, 0.5, 0.25, 0.125]
        } else {
            &[1.0]
        };
        let need = if fresh { 1.0 } else { CHORD_CUT };
        let tried = step.and_then(|step| {
            damping.iter().find_map(|&l| {
                let mut y = y0;
                for j in 1..dim {
                    y = perturbed(p, &y, j, -l * step[j - 1]);
                }
                let t = period_s - l * step[dim - 1];
                // One revolution of the air about the body, not a vanishing period.
                if !(t > 0.5 * revolution_s && t < 1.5 * revolution_s) {
                    return None;
                }
                let (r_new, size_new, end) = residual(p, &y, t, &scale);
                (size_new < need * size).then_some((y, t, r_new, size_new, end))
            })
        });
        let accepted = tried.is_some();
        match tried {
            Some((y, t, r_new, size_new, end)) => {
                (y0, period_s, r, size) = (y, t, r_new, size_new);
                dt = coordinate_rate(p, &end, period_s);
            }
            None if fresh => break,
            None => {}
        }
        fresh = !accepted;
        if fresh {
            rebuilds += 1;
            if rebuilds > max_rebuilds {
                break;
            }
            let d = monodromy(p, &y0, period_s, &scale);
            (m, dt, wobble_rad) = (d.m, coordinate_rate(p, &d.end, period_s), d.wobble_rad);
        }
    }
    if size.is_nan() || size >= PERIODIC_RESIDUAL {
        return Err(format!("Newton's residual stays at {size:.1e} (at most {PERIODIC_RESIDUAL:.0e} to count as periodic)"));
    }
    if !fresh {
        let d = monodromy(p, &y0, period_s, &scale);
        (m, wobble_rad) = (d.m, d.wobble_rad);
    }
    if !m.iter().all(|x| x.is_finite()) {
        return Err("the monodromy matrix is not finite".into());
    }
    Ok(Found {
        y0,
        period_s,
        residual: size,
        monodromy: m,
        wobble_rad,
    })
}

/// Which coordinates of a monodromy are what, for the modes' description: the phase, the
/// incidence (if any), the two transverse rates, the inflow states; and each one's scale.
#[derive(Debug, Clone)]
pub struct Layout {
    pub phase: usize,
    pub incidence: Option<usize>,
    pub nutation: [usize; 2],
    pub inflow: std::ops::Range<usize>,
    pub scale: Vec<f64>,
}

/// The counted modes of a monodromy `m` whose flow direction at the start is `f` (an
/// eigenvector of multiplier 1 where the motion is periodic): every multiplier but the
/// phase's, the one whose eigenvector lies along `f` (|cos| largest, in the scaled
/// coordinates; the flow-reversal sides are held along the reference in the differences,
/// which moves it off 1 where loads jump). Returns the modes, the phase's multiplier
/// as measured and the |cos| of its eigenvector with `f`. Pure.
pub fn counted_modes(m: &DMatrix<f64>, f: &[f64], layout: &Layout) -> (Vec<Mode>, f64, f64) {
    let dim = m.nrows();
    if !m.iter().all(|x| x.is_finite()) || !f.iter().all(|x| x.is_finite()) {
        // (An eigen-solver on non-finite entries need not end.)
        return (Vec::new(), f64::NAN, f64::NAN);
    }
    let s = &layout.scale;
    // Scaled coordinates: every entry O(1).
    let ms = DMatrix::from_fn(dim, dim, |i, j| m[(i, j)] * s[j] / s[i]);
    let fs: Vec<f64> = (0..dim).map(|i| f[i] / s[i]).collect();
    let f_norm = fs.iter().map(|x| x * x).sum::<f64>().sqrt();
    let cm = ms.map(|x| Complex::new(x, 0.0));
    let modes: Vec<(Complex<f64>, Vec<Complex<f64>>)> = ms
        .complex_eigenvalues()
        .iter()
        .map(|&mu| (mu, null_vector(&cm, mu)))
        .collect();
    let along_f = |v: &[Complex<f64>]| {
        let dot: Complex<f64> = v.iter().zip(&fs).map(|(a, b)| a.conj() * *b).sum();
        dot.norm() / f_norm
    };
    let phase = (0..modes.len())
        .max_by(|&a, &b| along_f(&modes[a].1).total_cmp(&along_f(&modes[b].1)))
        .unwrap_or(0);
    let counted = modes
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != phase)
        .map(|(_, (mu, v))| {
            let part = |ks: &mut dyn Iterator<Item = usize>| {
                ks.map(|k| v[k].norm_sqr()).sum::<f64>().sqrt()
            };
            let nutation = part(&mut layout.nutation.into_iter());
            let incidence = part(&mut layout.incidence.into_iter());
            let inflow = part(&mut layout.inflow.clone());
            // The inflow states' own modes decay within the revolution; a slower mode that
            // moves them moves them with the body.
            let kind = if mu.norm() < 1e-2 && inflow > nutation.max(incidence) {
                ModeKind::Inflow
            } else if incidence > nutation {
                ModeKind::Incidence
            } else {
                ModeKind::Nutation
            };
            Mode {
                multiplier: *mu,
                growth_per_rev: mu.norm() - 1.0,
                cycles_per_rev: mu.arg().abs() / std::f64::consts::TAU,
                kind,
            }
        })
        .collect();
    let (mu, v) = &modes[phase];
    (counted, mu.re, along_f(v))
}

/// A unit vector v with (M − μ) v ≈ 0: the right singular vector of the smallest singular
/// value.
fn null_vector(m: &DMatrix<Complex<f64>>, mu: Complex<f64>) -> Vec<Complex<f64>> {
    let n = m.nrows();
    let a = m - DMatrix::identity(n, n) * mu;
    let svd = a.svd(false, true);
    let v_t = svd.v_t.expect("asked for V^T");
    let k = (0..n)
        .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
        .unwrap_or(0);
    (0..n).map(|i| v_t[(k, i)].conj()).collect()
}

impl Problem<'_> {
    fn layout<const N: usize>(&self, scale: Vec<f64>) -> Layout {
        let rate = self.first_rate();
        Layout {
            phase: 0,
            incidence: (self.hold == Hold::Translation).then_some(1),
            nutation: [rate, rate + 1],
            inflow: rate + 2..self.dim::<N>(),
            scale,
        }
    }

    /// The steady spin at the condition: where the search starts (and, without air, the
    /// periodic motion itself).
    fn steady<const N: usize>(&self) -> [f64; N] {
        let (a, v) = (self.c.alpha_rad, self.c.speed_m_s);
        let first = if self.hold == Hold::Translation {
            -Vector3::new(a.cos(), 0.0, a.sin()) * v
        } else {
            Vector3::x()
        };
        let mut y = [0.0; N];
        y[..3].copy_from_slice(first.as_slice());
        y[5] = self.spin;
        if N == 9 {
            let s = BodyState {
                pos_m: Vector3::new(0.0, 0.0, 100.0),
                vel_m_s: self.air(&y),
                attitude: UnitQuaternion::identity(),
                omega_body_rad_s: vec3(&y, 3),
            };
            y[6..9].copy_from_slice(&equations::initial_inflow(self.b, &s, &self.env).to_array());
        }
        y
    }

    /// The problem `f` was solved in, about its periodic motion (a fresh count).
    fn of_periodic<'a>(b: &'a RigidBoomerang, env: &Environment, f: &Floquet) -> Problem<'a> {
        Problem {
            b,
            env: env.clone(),
            c: f.condition,
            hold: f.hold,
            spin: f.periodic.state[5],
            steps: f.steps_per_revolution,
            evaluations: Rc::default(),
        }
    }

    fn count(&self, evaluations: usize) {
        self.evaluations.set(self.evaluations.get() + evaluations);
    }

    fn with_density(&self, fraction: f64) -> Self {
        let mut p = self.clone();
        p.env.density_kg_m3 *= fraction;
        p
    }
}

/// The Floquet multipliers at a condition under a hold, for the aerodynamics of `env` (no
/// air: `env.aero = false`). Pure.
pub fn analyse(
    b: &RigidBoomerang,
    env: &Environment,
    c: &Condition,
    hold: Hold,
) -> Result<Floquet, NoPeriodicMotion> {
    analyse_from(b, env, c, hold, None)
}

/// As [`analyse`], Newton starting from `guess` (a nearby condition's analysis under the
/// same hold: its periodic motion, its monodromy as the first Jacobian), else from the
/// steady spin; where Newton fails, the periodic motion is followed from a
/// fraction of the air's density up to all of it.
pub fn analyse_from(
    b: &RigidBoomerang,
    env: &Environment,
    c: &Condition,
    hold: Hold,
    guess: Option<&Floquet>,
) -> Result<Floquet, NoPeriodicMotion> {
    analyse_with(b, env, c, hold, guess, STEPS_PER_REVOLUTION)
}

/// As [`analyse_from`] with `steps` RK4 steps per period.
pub fn analyse_with(
    b: &RigidBoomerang,
    env: &Environment,
    c: &Condition,
    hold: Hold,
    guess: Option<&Floquet>,
    steps: usize,
) -> Result<Floquet, NoPeriodicMotion> {
    let p = Problem {
        b,
        env: env.clone(),
        c: *c,
        hold,
        spin: b.spin_sign * c.reduced_spin * c.speed_m_s / b.radius_m,
        steps: steps.max(16),
        evaluations: Rc::default(),
    };
    let fail = |reason: String| NoPeriodicMotion {
        condition: *c,
        hold,
        reason,
        rhs_evaluations: p.evaluations.get(),
    };
    if !(p.spin.is_finite() && p.spin != 0.0 && c.speed_m_s > 0.0) {
        return Err(fail(
            "the spin and speed must be finite and non-zero".into(),
        ));
    }
    // The count is the Floquet's (`floquet_of`, after every flow) or the failure's.
    if env.aero && env.settings.inflow == InflowModel::PittPetersDynamic {
        analyse_n::<9>(&p, guess).map_err(fail)
    } else {
        analyse_n::<6>(&p, guess).map_err(fail)
    }
}

fn analyse_n<const N: usize>(p: &Problem, guess: Option<&Floquet>) -> Result<Floquet, String> {
    let period0 = std::f64::consts::TAU / p.spin.abs();
    let warm = guess
        .filter(|g| g.periodic.state.len() == N && g.hold == p.hold)
        .map(|f| {
            let g = &f.periodic;
            let mut y = [0.0; N];
            y.copy_from_slice(&g.state);
            let ratio = p.spin / y[5];
            // The guess's rates at this spin; its speed and incidence are this condition's.
            y[3] *= ratio;
            y[4] *= ratio;
            y[5] = p.spin;
            if p.hold == Hold::Translation {
                let v = vec3(&y, 0).normalize() * p.c.speed_m_s;
                y[..3].copy_from_slice(v.as_slice());
            }
            renormalise(p, &mut y);
            (y, g.period_s / ratio.abs(), Some(&f.monodromy))
        });
    // Newton alone is given little rope: where it needs more, the continuation is cheaper.
    let cold = || solve(p, p.steady::<N>(), period0, None, 1);
    let found = match warm {
        Some((y, t, j)) => solve(p, y, t, j, 1).or_else(|_| cold()),
        None => cold(),
    };
    let found = match found {
        Ok(f) => f,
        Err(e) => continued::<N>(p, e)?,
    };
    Ok(floquet_of(p, found))
}

/// Follow the periodic motion from 1/8 of the air's density to all of it (the loads scale
/// with it; at no air the steady spin is the periodic motion), halving the step where
/// Newton fails. Says where it is lost, and whether a multiplier there is near +1 (a fold:
/// the periodic motion turns back, none exists beyond) or not (Newton lost it).
fn continued<const N: usize>(p: &Problem, direct: String) -> Result<Found<N>, String> {
    let period0 = std::f64::consts::TAU / p.spin.abs();
    let (mut s, mut ds) = (0.125, 0.125);
    let first = p.with_density(s);
    let mut last = solve(&first, first.steady::<N>(), period0, None, MAX_REBUILDS)
        .map_err(|e| format!("{direct}; nor at 1/8 of the air's density ({e})"))?;
    // The motion before `last` and its density: the secant's other end.
    let mut before: Option<([f64; N], f64, f64)> = None;
    while s < 1.0 {
        let next = (s + ds).min(1.0);
        // Start on the secant through the last two motions found (else at the last).
        let (mut y, mut t) = (last.y0, last.period_s);
        if let Some((yb, tb, sb)) = before {
            let k = (next - s) / (s - sb);
            y.iter_mut().zip(&yb).for_each(|(a, b)| *a += k * (*a - b));
            t += k * (t - tb);
            renormalise(p, &mut y);
        }
        match solve(
            &p.with_density(next),
            y,
            t,
            Some(&last.monodromy),
            MAX_REBUILDS,
        ) {
            Ok(f) => {
                before = Some((last.y0, last.period_s, s));
                (last, s) = (f, next);
                ds = (2.0 * ds).min(0.25);
            }
            Err(_) if ds > MIN_DENSITY_STEP => ds *= 0.5,
            Err(e) => {
                let q = p.with_density(s);
                let f = floquet_of(&q, last);
                let near_one = f
                    .modes
                    .iter()
                    .map(|m| (m.multiplier - Complex::new(1.0, 0.0)).norm())
                    .fold(f64::INFINITY, f64::min);
                let why = if near_one < 0.05 {
                    format!("a multiplier there is within {near_one:.3} of +1: the periodic motion turns back (a fold), so none exists with more air")
                } else {
                    format!("no multiplier there is near +1 (the nearest {near_one:.2} away; largest growth {:+.1} %/rev), so Newton lost it rather than it ceasing to exist", 100.0 * f.max_growth_per_rev())
                };
                return Err(format!("{direct}; followed from 1/8 of the air's density, it is lost beyond {s:.3} of it ({e}); {why}"));
            }
        }
    }
    Ok(last)
}

/// The modes, the phase's check and the forced wobble of a periodic motion found.
fn floquet_of<const N: usize>(p: &Problem, found: Found<N>) -> Floquet {
    let scale = scales(p, &found.y0);
    let f = coordinate_rate(p, &found.y0, found.period_s);
    let (modes, phase_multiplier, phase_alignment) =
        counted_modes(&found.monodromy, &f, &p.layout::<N>(scale));
    let omega0 = vec3(&found.y0, 3);
    let mut condition = p.c;
    if p.hold == Hold::Translation {
        // The steady turn's incidence, relative to L at phase 0.
        let (v, h) = (vec3(&found.y0, 0), p.axis_of_momentum(&omega0));
        condition.alpha_rad = (-v.dot(&h) / v.norm()).clamp(-1.0, 1.0).asin();
    }
    Floquet {
        hold: p.hold,
        condition,
        period_s: found.period_s,
        spin_rad_s: p.spin.abs(),
        steps_per_revolution: p.steps,
        modes,
        phase_multiplier,
        phase_alignment,
        monodromy: found.monodromy,
        periodic: Periodic {
            state: found.y0.to_vec(),
            period_s: found.period_s,
        },
        periodic_residual: found.residual,
        periodic_wobble_deg: found.wobble_rad.to_degrees(),
        rhs_evaluations: p.evaluations.get(),
    }
}

impl Problem<'_> {
    fn axis_of_momentum(&self, omega: &Vector3<f64>) -> Vector3<f64> {
        let l = self.b.inertia_kg_m2.component_mul(omega);
        l * (self.b.spin_sign / l.norm())
    }
}

/// The held state `revolutions` periods after the periodic motion perturbed by
/// `deviation` (in the monodromy's coordinates), and its coordinates about the periodic
/// motion then: the nonlinear map the multipliers linearise. Pure.
pub fn flown_deviation(
    b: &RigidBoomerang,
    env: &Environment,
    f: &Floquet,
    deviation: &[f64],
    revolutions: usize,
) -> Vec<f64> {
    let p = Problem::of_periodic(b, env, f);
    if f.periodic.state.len() == 9 {
        flown_n::<9>(&p, f, deviation, revolutions)
    } else {
        flown_n::<6>(&p, f, deviation, revolutions)
    }
}

fn flown_n<const N: usize>(p: &Problem, f: &Floquet, d: &[f64], revolutions: usize) -> Vec<f64> {
    let mut y0 = [0.0; N];
    y0.copy_from_slice(&f.periodic.state);
    let mut y = y0;
    for (k, x) in d.iter().enumerate() {
        y = perturbed(p, &y, k, *x);
    }
    let (mut reference, mut moved) = (y0, y);
    for _ in 0..revolutions {
        reference = period_flow(p, &reference, f.period_s);
        moved = period_flow(p, &moved, f.period_s);
    }
    coordinates(p, &reference, &moved)
}

/// The held equations' right-hand side at the start of `f`'s periodic motion (each
/// element on its own side of flow reversal), as a call that sums it: for `bench`, which
/// times one alone.
pub fn held_rhs<'a>(
    b: &'a RigidBoomerang,
    env: &'a Environment,
    f: &Floquet,
) -> Box<dyn Fn() -> f64 + 'a> {
    fn on<'a, const N: usize>(p: Problem<'a>, state: &[f64]) -> Box<dyn Fn() -> f64 + 'a> {
        let mut y0 = [0.0; N];
        y0.copy_from_slice(state);
        Box::new(move || rhs(&p, &std::hint::black_box(y0), None).iter().sum())
    }
    let p = Problem::of_periodic(b, env, f);
    if f.periodic.state.len() == 9 {
        on::<9>(p, &f.periodic.state)
    } else {
        on::<6>(p, &f.periodic.state)
    }
}

/// The loads of the periodic motion averaged over its period, as Hess's coefficients
/// [F/(ρ v² a²) (3), T/(ρ v² a³) (3)] in the frame where the smoothed theory's loads are
/// steady: ζ the held axis h (the angular momentum's direction under the default hold), ξ
/// the air's in-plane direction u (the body moves along −(u cos α + h sin α) v, as the
/// tables' (ξ, η, ζ) frame has it), η = ζ × ξ. The average is the rectangle rule over the
/// period's RK4 nodes (spectral for a smooth periodic load; the flow reversals' kinks make
/// it second order). Not for [`Hold::Translation`] (no held axis): `None`. Pure.
pub fn periodic_mean_coefficients(
    b: &RigidBoomerang,
    env: &Environment,
    f: &Floquet,
) -> Option<[f64; 6]> {
    periodic_mean_coefficients_counted(b, env, f).map(|(c, _)| c)
}

/// [`periodic_mean_coefficients`] and the right-hand sides and wrenches it evaluated.
pub fn periodic_mean_coefficients_counted(
    b: &RigidBoomerang,
    env: &Environment,
    f: &Floquet,
) -> Option<([f64; 6], usize)> {
    if f.hold == Hold::Translation {
        return None;
    }
    let p = Problem::of_periodic(b, env, f);
    let c = if f.periodic.state.len() == 9 {
        mean_coefficients_n::<9>(&p, &f.periodic)
    } else {
        mean_coefficients_n::<6>(&p, &f.periodic)
    };
    Some((c, p.evaluations.get()))
}

fn mean_coefficients_n<const N: usize>(p: &Problem, periodic: &Periodic) -> [f64; 6] {
    let mut y = [0.0; N];
    y.copy_from_slice(&periodic.state);
    let h_s = periodic.period_s / p.steps as f64;
    // Each step: the wrench at its start, then RK4's four right-hand sides.
    p.count(5 * p.steps);
    let mut sum = [0.0; 6];
    for _ in 0..p.steps {
        let omega = vec3(&y, 3);
        let s = BodyState {
            pos_m: Vector3::new(0.0, 0.0, 100.0),
            vel_m_s: p.air(&y),
            attitude: UnitQuaternion::identity(),
            omega_body_rad_s: omega,
        };
        let inflow =
            (N == 9).then(|| crate::aero::inflow::InflowState::from_array([y[6], y[7], y[8]]));
        let w = equations::aero_eval(p.b, &s, &p.env, None, inflow.as_ref()).wrench;
        let (xi, zeta) = (vec3(&y, 0), p.axis(&omega));
        let frame = [xi, zeta.cross(&xi), zeta];
        for k in 0..3 {
            sum[k] += w.force_n.dot(&frame[k]);
            sum[k + 3] += w.torque_nm.dot(&frame[k]);
        }
        y = crate::math::ode::rk4_step(&mut |y: &[f64; N]| rhs(p, y, None), &y, h_s);
        renormalise(p, &mut y);
    }
    let (v, a) = (p.c.speed_m_s, p.b.radius_m);
    let force = p.env.density_kg_m3 * v * v * a * a * p.steps as f64;
    [0, 1, 2, 3, 4, 5].map(|k| sum[k] / if k < 3 { force } else { force * a })
}

/// The trim angle of incidence at a reduced spin from Vassberg's closed-form averaged
/// coefficients (cheap; the first stable trim in −5…45°, at θ = 90° and `speed_m_s`),
/// or `None` when there is none.
pub fn vassberg_trim_alpha_rad(
    b: &crate::model::Boomerang,
    reduced_spin: f64,
    speed_m_s: f64,
) -> Option<f64> {
    use crate::smoothed::hess::{CoefficientSource, SmoothedModel};
    let v = crate::smoothed::vassberg::VassbergBlades::from_boomerang(b, None);
    let m = SmoothedModel::new(b, CoefficientSource::Vassberg(v));
    let c = crate::smoothed::trim::TrimCondition {
        reduced_spin,
        speed_m_s,
        theta_rad: std::f64::consts::FRAC_PI_2,
        psi_rad: 0.0,
        density_kg_m3: crate::RHO_AIR_KG_M3,
        gravity_m_s2: crate::G_M_S2,
    };
    let trims = crate::smoothed::trim::find_trims(&m, &c);
    trims
        .iter()
        .find(|t| t.stable)
        .or(trims.first())
        .map(|t| t.alpha_rad)
}

/// The smoothed theory's linearisation at a condition: what a symmetric top (I_t =
/// (I1 + I2)/2, I3) does under the loads averaged over the spin phase.
#[derive(Debug, Clone, Copy)]
pub struct AveragedModes {
    /// The nutation's growth per revolution, e^{Re λ · 2π/ω3} − 1.
    pub nutation_growth_per_rev: f64,
    /// Its frequency in space, Im λ / ω3 cycles per revolution (≈ I3/I_t).
    pub nutation_cycles_per_rev: f64,
}

/// The averaged loads' derivatives in the frame rates (ω1, ω2) come from the same phase
/// average (`Balanced::rate_derivatives`). In the frame that follows the axis without
/// spinning (the averaged top's equations), I_t ω̇1 = T1 − ω2 I3 ω3 and
/// I_t ω̇2 = T2 + ω1 I3 ω3, so a small nutation grows as e^{λt}, λ the eigenvalues of
///     (1/I_t) [[D11, D12 − h], [D21 + h, D22]] (+ K),  D = ∂T⊥/∂ω⊥,  h = I3 ω3.
/// Under the angular-momentum hold the air is held to L, which the nutation tilts off the
/// axis by δ = I_t ω⊥ / h: the disk meets the air at α − δ1 and from an azimuth turned by
/// δ2 tan α, so K = (I_t/h) [−∂T⊥/∂α, tan α ζ × T⊥] (columns: δ1, δ2). Under the body-axis
/// hold K = 0. Where the body has I1 = I2 and no 2/rev loads (three or more arms) the
/// Floquet nutation pair must agree with it under each hold.
pub fn averaged_modes(
    b: &crate::model::Boomerang,
    settings: &crate::model::settings::AeroSettings,
    density_kg_m3: f64,
    c: &Condition,
    hold: Hold,
) -> Result<AveragedModes, crate::aero::inflow::InflowNotConverged> {
    use crate::smoothed::phase_average::{Balanced, MeshPoint, Quadrature, Rotor};
    let (a, sign) = (b.radius_m, b.handedness.spin_sign());
    let balanced = Balanced {
        quadrature: Quadrature::for_profiles(&b.aero.profiles),
        settings: *settings,
        rate_hat: [0.0; 2],
    };
    let (rotor, alpha) = (Rotor::of(b), c.alpha_rad);
    let point = |alpha_rad: f64| MeshPoint {
        reduced_spin: c.reduced_spin,
        alpha_rad,
    };
    let [dp, dq] = balanced.rate_derivatives(&rotor, point(alpha))?;
    // ∂T/∂ω = ∂C/∂(ω a / v) · ρ v² a³ · a / v.
    let k = density_kg_m3 * c.speed_m_s * a.powi(4);
    let d = nalgebra::Matrix2::new(dp[3] * k, dq[3] * k, dp[4] * k, dq[4] * k);
    let i = b.inertia_principal_kg_m2;
    let i_t = 0.5 * (i.x + i.y);
    let omega3 = sign * c.reduced_spin * c.speed_m_s / a;
    let h = i.z * omega3;
    let mut m = nalgebra::Matrix2::new(d[(0, 0)], d[(0, 1)] - h, d[(1, 0)] + h, d[(1, 1)]);
    if hold == Hold::AngularMomentum {
        let torque = density_kg_m3 * c.speed_m_s.powi(2) * a.powi(3);
        let at = |al: f64| balanced.at(&rotor, point(al));
        let e = 1e-4;
        let (up, down, mid) = (at(alpha + e)?.0, at(alpha - e)?.0, at(alpha)?.0);
        let dt = |k: usize| (up[k] - down[k]) / (2.0 * e) * torque;
        let (t1, t2) = (mid[3] * torque, mid[4] * torque);
        let g = i_t / h;
        m += nalgebra::Matrix2::new(-dt(3), -alpha.tan() * t2, -dt(4), alpha.tan() * t1) * g;
    }
    let m = m / i_t;
    let (tr, det) = (m.trace(), m.determinant());
    let im = (det - 0.25 * tr * tr).max(0.0).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega3.abs();
    Ok(AveragedModes {
        nutation_growth_per_rev: (0.5 * tr * period).exp() - 1.0,
        nutation_cycles_per_rev: im / omega3.abs(),
    })
}

/// The CSV columns of a survey (one row per mode; the phase's measured multiplier is a
/// row of kind `phase`, `counted` false; the other neutral multipliers are not states).
pub const CSV_HEADER: &str = "reduced_spin,alpha_deg,speed_m_s,spin_rev_s,mode,kind,multiplier_re,multiplier_im,modulus,growth_per_rev,cycles_per_rev,periodic_wobble_deg,periodic_residual,hold,counted";

/// A survey's CSV rows.
pub fn csv(results: &[Floquet]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for f in results {
        let c = &f.condition;
        let phase = Mode {
            multiplier: Complex::new(f.phase_multiplier, 0.0),
            growth_per_rev: f.phase_multiplier.abs() - 1.0,
            cycles_per_rev: 0.0,
            kind: ModeKind::Nutation,
        };
        let rows = f.modes.iter().map(|m| (m, m.kind.name(), true));
        for (k, (m, kind, counted)) in rows.chain([(&phase, "phase", false)]).enumerate() {
            out += &format!(
                "{},{:.6},{},{:.6},{k},{kind},{:.10},{:.10},{:.10},{:.10},{:.6},{:.4},{:.3e},{},{counted}\n",
                c.reduced_spin,
                c.alpha_rad.to_degrees(),
                c.speed_m_s,
                f.spin_rad_s / std::f64::consts::TAU,
                m.multiplier.re,
                m.multiplier.im,
                m.multiplier.norm(),
                m.growth_per_rev,
                m.cycles_per_rev,
                f.periodic_wobble_deg,
                f.periodic_residual,
                f.hold
            );
        }
    }
    out
}

/// The most conditions one survey analyses: each takes 0.1–2 s (hess-6402, measured), so
/// 100 are at most a few minutes on two cores; 1,000 spins or angles ran for many minutes.
pub const MAX_CONDITIONS: usize = 100;

/// The conditions of a survey (`stability`): the air speed, the reduced spins, and the
/// angles of incidence (none: one per spin, found by the caller), each checked, with at
/// most `MAX_CONDITIONS` in all.
pub fn check_survey(
    speed_m_s: f64,
    reduced_spins: &[f64],
    alphas_deg: &[f64],
) -> Result<(), crate::Error> {
    use crate::error::Setting;
    use crate::studies::analysis::{check_reduced_spin, check_speed};
    check_speed(speed_m_s)?;
    if reduced_spins.is_empty() {
        return Err(
            crate::InputError::setting(Setting::ReducedSpin, "at least one value", "none").into(),
        );
    }
    for o in reduced_spins {
        check_reduced_spin(*o)?;
    }
    if let Some(a) = alphas_deg
        .iter()
        .find(|a| !(a.is_finite() && a.abs() < 90.0))
    {
        return Err(
            crate::InputError::setting(Setting::AlphaDeg, "angles with |α| < 90°", a).into(),
        );
    }
    let n = reduced_spins.len() * alphas_deg.len().max(1);
    if n > MAX_CONDITIONS {
        return Err(crate::InputError::setting(
            if alphas_deg.len() > reduced_spins.len() {
                Setting::AlphaDeg
            } else {
                Setting::ReducedSpin
            },
            &format!("at most {MAX_CONDITIONS} conditions (reduced spins × angles; each is a Floquet analysis of 0.1–2 s)"),
            format!(
                "{} reduced spins × {} angles",
                reduced_spins.len(),
                alphas_deg.len().max(1)
            ),
        )
        .into());
    }
    Ok(())
}

/// A survey's held conditions: each reduced spin at each angle of incidence (none given:
/// Vassberg's trim at that spin, 0 where there is none), at `speed_m_s`; checked as
/// [`check_survey`] does, and the blade tips, v (1 + Ω), below the speed of sound.
pub fn survey_conditions(
    b: &crate::Boomerang,
    speed_m_s: f64,
    reduced_spins: &[f64],
    alphas_deg: &[f64],
) -> Result<Vec<Condition>, crate::Error> {
    check_survey(speed_m_s, reduced_spins, alphas_deg)?;
    let tip = speed_m_s * (1.0 + reduced_spins.iter().fold(0.0_f64, |m, o| m.max(*o)));
    if tip >= crate::models::SPEED_OF_SOUND_M_S {
        return Err(crate::InputError::setting(
            crate::error::Setting::ReducedSpin,
            "blade tips below the speed of sound (v (1 + Ω) < 340 m/s)",
            tip,
        )
        .into());
    }
    let mut conditions = Vec::new();
    for &o in reduced_spins {
        let alphas: Vec<f64> = if alphas_deg.is_empty() {
            vec![vassberg_trim_alpha_rad(b, o, speed_m_s).unwrap_or(0.0)]
        } else {
            alphas_deg.iter().map(|a| a.to_radians()).collect()
        };
        conditions.extend(alphas.into_iter().map(|alpha_rad| Condition {
            speed_m_s,
            alpha_rad,
            reduced_spin: o,
        }));
    }
    Ok(conditions)
}

/// Every condition analysed under `hold` with the boomerang's aerodynamics `settings`; a
/// failed periodic solve is an error naming the condition.
pub fn analyse_survey(
    c: &crate::models::Compiled,
    settings: crate::model::settings::AeroSettings,
    conditions: &[Condition],
    hold: Hold,
) -> Result<Vec<Floquet>, crate::Error> {
    let env = held_environment_of(c, settings)?;
    survey(&c.rigid, &env, conditions, hold)
        .into_iter()
        .collect::<Result<_, _>>()
        .map_err(|e| crate::Error::Sim(crate::SimError::NoPeriodicMotion(e.to_string())))
}

/// Every condition analysed, in parallel (the order kept).
pub fn survey(
    b: &RigidBoomerang,
    env: &Environment,
    conditions: &[Condition],
    hold: Hold,
) -> Vec<Result<Floquet, NoPeriodicMotion>> {
    use rayon::prelude::*;
    conditions
        .par_iter()
        .map(|c| {
            if crate::interrupt::requested() {
                return Err(NoPeriodicMotion {
                    condition: *c,
                    hold,
                    reason: "a stop was requested (Ctrl-C)".into(),
                    rhs_evaluations: 0,
                });
            }
            analyse(b, env, c, hold)
        })
        .collect()
}
