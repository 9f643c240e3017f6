//! Induced velocity (inflow) through the boomerang's disk of radius R (Hess's a), A = πR².
//!
//! v_i(r, ψ) = v0 + vs (r/R) sin ψ + vc (r/R) cos ψ along the body 3-axis, against the
//! thrust (the air is pushed away from the lift side); ψ is the element's azimuth from
//! downstream, counted in the sense of the spin (ψ = 90° is the advancing side).
//!
//! Models, all dimensional forms of Pitt & Peters' equations (Pitt & Peters 1981; for a
//! boomerang Battipede et al., J. Aircraft 36(4), 1999), written with the tip-speed
//! normalisation multiplied out so that the spin does not appear:
//! * `uniform`: Glauert's momentum balance T = 2ρA v0 V_T, V_T² = u_p² + (u_n + v0)²
//!   (Azuma et al., JGCD 27(4), 2004; XBOOM), defined down to hover (v0 = √(T/2ρA)).
//! * `uniform-printed`: the same balance with the sign Azuma et al. print (their υ = (0, 0,
//!   −v̄) in w = T(−v − υ)): the air moves toward the lift side, an upwash; a reading.
//! * `uniform-averaged`, `uniform-printed-averaged`: either balance against the thrust
//!   averaged over a revolution (Azuma's v̄): the smoothed tables' own; the full body reads
//!   it from them (as `pitt-peters-averaged`).
//! * `linear`: uniform plus vc = k_x v0, k_x = (15π/32) tan(χ/2) (Pitt–Peters' quasi-steady
//!   value; Drees's k_x turns negative above μ ≈ 0.75).
//! * `pitt-peters`: v = L diag(1/V_T, 1/V_m, 1/V_m) (T/ρA, M_s/ρAR, M_c/ρAR), quasi-steady.
//! * `pitt-peters-dynamic`: M R v̇ = f − diag(V_T, V_m, V_m) L⁻¹ v with the apparent mass
//!   M = diag(8/3π, 16/45π, 16/45π), driven by the instantaneous loads.
//!
//! L = [[1/2, 0, −(15π/64)X], [0, 4/(1+cos χ), 0], [(15π/64)X, 0, 4 cos χ/(1+cos χ)]],
//! X = tan(χ/2) ≤ 1 (OpenFAST's clip beyond 90°), cos χ = λ/V_T with λ = u_n + v0 the
//! through-flow; its antisymmetric off-diagonal keeps the inflow modes stable up to
//! χ = 90° (a symmetric one has an unstable mode above χ ≈ 78°).
//! M_s, M_c: first moments of the thrust about the disk centre along the advancing and
//! downstream directions (Σ F_z (r·ŝ), Σ F_z (r·d̂)).

use super::wrench::Wrench;
use crate::model::settings::InflowModel;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// A revolution-averaged inflow balance over (Ω, α): the inflow as ratios to the speed
/// (what the smoothed theory's tables hold), for a full body that flies the same inflow.
pub trait AveragedInflow: std::fmt::Debug + Send + Sync {
    /// (v0, vs, vc) over v at reduced spin Ω = ωa/v and angle of incidence α (rad).
    fn ratios_at(&self, reduced_spin: f64, alpha_rad: f64) -> InflowState;
}

/// The three inflow components (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowState {
    pub v0_m_s: f64,
    pub vs_m_s: f64,
    pub vc_m_s: f64,
}

impl InflowState {
    pub fn to_array(self) -> [f64; 3] {
        [self.v0_m_s, self.vs_m_s, self.vc_m_s]
    }
    pub fn from_array(a: [f64; 3]) -> Self {
        InflowState {
            v0_m_s: a[0],
            vs_m_s: a[1],
            vc_m_s: a[2],
        }
    }
    fn vec(self) -> Vector3<f64> {
        Vector3::new(self.v0_m_s, self.vs_m_s, self.vc_m_s)
    }

    /// The field the kernel reads: v_i(r) = v0 + g·r.
    pub fn field(&self, disk: &Disk) -> InflowField {
        InflowField {
            v0_m_s: self.v0_m_s,
            gradient_per_s: (disk.advancing * self.vs_m_s + disk.downstream * self.vc_m_s)
                / disk.radius_m,
        }
    }
}

/// The induced velocity as the kernel reads it at an element position r (body frame):
/// v_i = v0 + g·r, added to the element's normal velocity u_n.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowField {
    pub v0_m_s: f64,
    pub gradient_per_s: Vector3<f64>,
}

impl InflowField {
    #[inline(always)]
    pub fn at(&self, pos_body_m: &Vector3<f64>) -> f64 {
        self.v0_m_s + self.gradient_per_s.dot(pos_body_m)
    }
}

/// The disk's axes and the c.m. flow through it at one motion (body frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// Unit, in the disk plane, the way the air leaves (−in-plane c.m. velocity).
    pub downstream: Vector3<f64>,
    /// Unit, in the disk plane, 90° from downstream in the sense of the spin.
    pub advancing: Vector3<f64>,
    /// In-plane speed of the c.m. relative to the air.
    pub in_plane_m_s: f64,
    /// c.m. velocity relative to the air along the body 3-axis (the lift side).
    pub normal_m_s: f64,
    pub radius_m: f64,
}

impl Disk {
    /// `spin_sign`: the sign of the spin about the body 3-axis (+1 right-handed).
    pub fn new(vel_air_body_m_s: &Vector3<f64>, spin_sign: f64, radius_m: f64) -> Self {
        let in_plane = Vector3::new(vel_air_body_m_s.x, vel_air_body_m_s.y, 0.0);
        let speed = in_plane.norm();
        let downstream = if speed > 0.0 {
            -in_plane / speed
        } else {
            Vector3::x()
        };
        let sign = if spin_sign < 0.0 { -1.0 } else { 1.0 };
        Disk {
            downstream,
            advancing: Vector3::z().cross(&downstream) * sign,
            in_plane_m_s: speed,
            normal_m_s: vel_air_body_m_s.z,
            radius_m,
        }
    }
    pub fn area_m2(&self) -> f64 {
        PI * self.radius_m * self.radius_m
    }
}

/// The loads that drive the inflow: thrust along the body 3-axis and its first moments.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorLoads {
    pub thrust_n: f64,
    /// Σ F_z (r·ŝ), ŝ the advancing direction.
    pub moment_s_nm: f64,
    /// Σ F_z (r·d̂), d̂ downstream.
    pub moment_c_nm: f64,
}

impl RotorLoads {
    /// From the total wrench of in-plane elements: τ = Σ r × F_z ẑ gives
    /// Σ F_z (r·ŝ) = sgn τ·d̂ and Σ F_z (r·d̂) = −τ·(ẑ × d̂). The sections' own pitching
    /// moments are left out: Pitt–Peters' forcing is the thrust's first moments alone.
    pub fn from_wrench(w: &Wrench, disk: &Disk) -> Self {
        let z_cross_d = Vector3::z().cross(&disk.downstream);
        let sign = disk.advancing.dot(&z_cross_d);
        let thrust_torque = w.torque_nm - w.section_torque_nm;
        RotorLoads {
            thrust_n: w.force_n.z,
            moment_s_nm: sign * thrust_torque.dot(&disk.downstream),
            moment_c_nm: -thrust_torque.dot(&z_cross_d),
        }
    }
}

/// Leishman's fit of the measured axial induced velocity through the vortex-ring and
/// turbulent-wake states (J. G. Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed.,
/// Cambridge University Press 2006, ch. 2): v/v_h = κ + k1 x + k2 x² + k3 x³ + k4 x⁴ on
/// −2 ≤ x = V_c/v_h ≤ 0 (V_c the climb speed along the thrust), k2 = −1.372, k3 = −1.718,
/// k4 = −0.655. κ = 1, so that it meets momentum theory's hover; k1 = −1.112 in place of
/// his −1.125, which removes the fit's residual at x = −2 (0.026 v_h against the windmill
/// brake's v_h) linearly, so that it meets the windmill branch there too.
pub const VORTEX_RING_FIT: [f64; 5] = [1.0, -1.112, -1.372, -1.718, -0.655];

/// Leishman's v/v_h at x = V_c/v_h (meant for −2 ≤ x ≤ 0).
pub fn vortex_ring_ratio(x: f64) -> f64 {
    VORTEX_RING_FIT.iter().rev().fold(0.0, |acc, k| acc * x + k)
}

/// The vortex-ring correction fades with the edgewise speed and is gone at μ = v_h: the
/// edgewise flow clears the wake, and the state's published boundaries lie below about
/// that speed (Leishman 2006, ch. 2). The shape (1 − (μ/v_h)²)² is our choice (C¹ at its
/// end).
fn vortex_ring_weight(mu_m_s: f64, vh_m_s: f64) -> f64 {
    let r = mu_m_s / vh_m_s;
    if r < 1.0 {
        (1.0 - r * r).powi(2)
    } else {
        0.0
    }
}

/// The axial velocity through the disk that the momentum balance's mass flow sees, given
/// the inflow v0 and the forcing T/(ρA) = 2 v_h² (signed): Glauert's λ = u_n + v0, but in
/// axial descent at −2 ≤ x = u_n/v_h ≤ 0 (thrust sense) the flow that makes v0 Leishman's
/// v_h g(x) at μ = 0: λ* = v_h/g + (1 + x)/g² (v0 − v_h g). λ* is λ's magnitude at both
/// ends of the range (x = 0: v0; x = −2: the windmill brake's −(u_n + v0)) whatever v0 and
/// μ, so the balance is continuous into momentum theory; the slope (1 + x)/g² > −1/g²
/// keeps v0 λ* increasing through the root inside (a slope linear in x made it a double
/// root at x = −1.25); between the ends the correction fades with μ/v_h.
fn mass_flow_lambda(disk: &Disk, v0: f64, thrust_over_rho_a: f64) -> f64 {
    let lambda = disk.normal_m_s + v0;
    let vh = (0.5 * thrust_over_rho_a.abs()).sqrt();
    if !(vh > 0.0) {
        return lambda;
    }
    let sign = thrust_over_rho_a.signum();
    let x = sign * disk.normal_m_s / vh;
    let w = vortex_ring_weight(disk.in_plane_m_s, vh);
    if !(-2.0..=0.0).contains(&x) || w == 0.0 {
        return lambda;
    }
    let g = vortex_ring_ratio(x);
    // Magnitudes (the mass flow sees only those): at x = −2, |λ*| = |u_n + v0| for every v0.
    let ring = (vh / g + (1.0 + x) / (g * g) * (sign * v0 - vh * g)).abs();
    w * ring + (1.0 - w) * lambda.abs()
}

/// Pitt–Peters' flow parameters at inflow v0 under the forcing T/(ρA): (V_T, V_m, cos χ).
/// V_T = √(μ² + λ*²) with the vortex-ring state's λ* ([`mass_flow_lambda`]); V_m's
/// expression (μ² + λ(λ + v0))/V_T, derived for the normal working state, falls to zero and
/// below while the flow through the disk is reversed but slower than v0: it is held at
/// V_T/2 or more (our floor: it keeps the moment states damped and leaves edgewise flight,
/// where V_m ≈ V_T, and hover, where V_m = 2 V_T, as they are). cos χ from Glauert's λ.
fn flow_parameters(disk: &Disk, v0: f64, thrust_over_rho_a: f64) -> (f64, f64, f64) {
    let lambda = disk.normal_m_s + v0;
    let mu2 = disk.in_plane_m_s * disk.in_plane_m_s;
    let lambda_mass = mass_flow_lambda(disk, v0, thrust_over_rho_a);
    let v_t = (mu2 + lambda_mass * lambda_mass).sqrt();
    if v_t == 0.0 {
        return (0.0, 0.0, 1.0);
    }
    let v_m = ((mu2 + lambda * (lambda + v0)) / v_t).max(0.5 * v_t);
    (v_t, v_m, skew_cos(disk, v0))
}

/// cos χ of the wake skew at inflow v0 (Glauert's λ), in [0, 1].
fn skew_cos(disk: &Disk, v0: f64) -> f64 {
    let lambda = disk.normal_m_s + v0;
    let v = disk.in_plane_m_s.hypot(lambda);
    if v == 0.0 {
        1.0
    } else {
        (lambda / v).clamp(0.0, 1.0)
    }
}

/// Pitt–Peters' L(χ) for cos χ (χ clipped to [0, 90°]).
pub fn l_matrix(cos_chi: f64) -> Matrix3<f64> {
    let c = cos_chi.clamp(0.0, 1.0);
    let sin_chi = (1.0 - c * c).sqrt();
    // tan(χ/2) = sin χ / (1 + cos χ) ≤ 1 on [0, 90°].
    let x = sin_chi / (1.0 + c);
    let k = 15.0 * PI / 64.0 * x;
    Matrix3::new(
        0.5,
        0.0,
        -k,
        0.0,
        4.0 / (1.0 + c),
        0.0,
        k,
        0.0,
        4.0 * c / (1.0 + c),
    )
}

/// Pitt–Peters' quasi-steady fore–aft gradient k_x = (15π/32) tan(χ/2).
pub fn k_x(cos_chi: f64) -> f64 {
    let c = cos_chi.clamp(0.0, 1.0);
    15.0 * PI / 32.0 * (1.0 - c * c).sqrt() / (1.0 + c)
}

/// The apparent-mass diagonal M (Pitt & Peters).
pub const APPARENT_MASS: [f64; 3] = [8.0 / (3.0 * PI), 16.0 / (45.0 * PI), 16.0 / (45.0 * PI)];

/// The forcing f = (T/ρA, M_s/ρAR, M_c/ρAR) (m²/s²) that `model` balances. Azuma's printed
/// sign (`uniform-printed`) is momentum theory with the thrust's sign turned: v̄ V′ = T/2ρS
/// with the air moving along the thrust, i.e. v0 V_T = −T/2ρA in this module's v0 (the
/// velocity added to u_n), V_T = √(μ² + (u_n + v0)²) = Azuma's √(u_x² + (u_z − v̄)²).
fn forcing(model: InflowModel, disk: &Disk, loads: &RotorLoads, rho_kg_m3: f64) -> Vector3<f64> {
    let rho_a = rho_kg_m3 * disk.area_m2();
    let thrust_sign = if model.printed_sign() { -1.0 } else { 1.0 };
    Vector3::new(
        thrust_sign * loads.thrust_n / rho_a,
        loads.moment_s_nm / (rho_a * disk.radius_m),
        loads.moment_c_nm / (rho_a * disk.radius_m),
    )
}

/// The momentum-balance residual of `model` at inflow `v` under `loads` (m²/s²): zero
/// where v is the model's quasi-steady inflow. Written without divisions so that it is
/// defined at hover.
pub fn residual(
    model: InflowModel,
    disk: &Disk,
    loads: &RotorLoads,
    v: &InflowState,
    rho_kg_m3: f64,
) -> Vector3<f64> {
    let f = forcing(model, disk, loads, rho_kg_m3);
    let (v_t, v_m, cos_chi) = flow_parameters(disk, v.v0_m_s, f.x);
    match model {
        InflowModel::None => v.vec(),
        InflowModel::Uniform
        | InflowModel::UniformPrinted
        | InflowModel::UniformAveraged
        | InflowModel::UniformPrintedAveraged
        | InflowModel::Linear => Vector3::new(2.0 * v_t * v.v0_m_s - f.x, 0.0, 0.0),
        InflowModel::PittPeters
        | InflowModel::PittPetersDynamic
        | InflowModel::PittPetersAveraged => {
            let l_inv = l_matrix(cos_chi).try_inverse().expect(
                "L is invertible: det = (1/2)(4/(1+cos χ))(4 cos χ/(1+cos χ)) + k²·4/(1+cos χ) > 0",
            );
            Vector3::new(v_t, v_m, v_m).component_mul(&(l_inv * v.vec())) - f
        }
    }
}

/// The unknowns of a quasi-steady model (1 or 3) and the state they stand for.
fn expand(model: InflowModel, disk: &Disk, x: &[f64; 3]) -> InflowState {
    match model {
        InflowModel::None => InflowState::default(),
        InflowModel::Uniform
        | InflowModel::UniformPrinted
        | InflowModel::UniformAveraged
        | InflowModel::UniformPrintedAveraged => InflowState {
            v0_m_s: x[0],
            ..Default::default()
        },
        InflowModel::Linear => {
            let cos_chi = skew_cos(disk, x[0]);
            InflowState {
                v0_m_s: x[0],
                vs_m_s: 0.0,
                vc_m_s: k_x(cos_chi) * x[0],
            }
        }
        InflowModel::PittPeters
        | InflowModel::PittPetersDynamic
        | InflowModel::PittPetersAveraged => InflowState::from_array(*x),
    }
}

/// Glauert's v0 for a fixed thrust: v0 V_T(v0) = T/(2ρA), by Newton from the larger of the
/// hover and high-speed values (the left side is increasing in v0 ≥ −u_n there); in slow
/// axial descent the physical branch's axial value (a balance's cold start).
fn glauert_fixed_thrust(disk: &Disk, thrust_over_rho_a: f64) -> f64 {
    let target = 0.5 * thrust_over_rho_a;
    let sign = target.signum();
    let t = target.abs();
    let hover = t.sqrt();
    // In slow axial descent start on the physical branch: Leishman's curve through the
    // vortex-ring state, the windmill brake below it (Newton from the normal branch's
    // estimate would find momentum theory's other, unphysical, root there).
    let x = sign * disk.normal_m_s / hover;
    if hover > 0.0 && disk.in_plane_m_s < hover && x <= 0.0 {
        return sign
            * hover
            * if x >= -2.0 {
                vortex_ring_ratio(x)
            } else {
                -0.5 * x - (0.25 * x * x - 1.0).sqrt()
            };
    }
    let speed = disk.in_plane_m_s.hypot(disk.normal_m_s);
    let mut v = if speed > 0.0 {
        (t / speed).max(hover)
    } else {
        hover
    };
    // The magnitude of v0 for |T| with the through-flow taken along the thrust's sign.
    let un = sign * disk.normal_m_s;
    for _ in 0..60 {
        let lam = un + v;
        let vt = (disk.in_plane_m_s * disk.in_plane_m_s + lam * lam).sqrt();
        let g = v * vt - t;
        let dg = vt + if vt > 0.0 { v * lam / vt } else { 0.0 };
        if dg <= 0.0 {
            break;
        }
        let step = g / dg;
        v -= step;
        if step.abs() <= 1e-15 * v.abs().max(1e-300) {
            break;
        }
    }
    sign * v
}

/// Why a quasi-steady inflow could not be found.
#[derive(Debug, Clone, PartialEq)]
pub struct InflowNotConverged {
    pub iterations: usize,
    pub residual_m2_s2: f64,
}

/// The quasi-steady inflow of `model` under loads that depend on it (`loads_at`: the
/// phase-averaged or the instantaneous loads with that inflow), by Newton's method with a
/// finite-difference Jacobian refreshed by Broyden updates. Starts from Glauert's v0 under
/// the loads without inflow, or, inside a [`WarmScope`], from the last balance found on
/// this thread (its unknowns and Jacobian): the same tolerance either way, so the two
/// agree to it; a warm start that does not converge is retried cold.
pub fn solve_quasi_steady(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: impl FnMut(&InflowState) -> RotorLoads,
) -> Result<InflowState, InflowNotConverged> {
    solve_in(model, disk, rho_kg_m3, loads_at, false)
}

/// [`solve_quasi_steady`] with a bracketing fallback where Newton fails (the full body's
/// instantaneous balances through the hover-down at the end of a flight). Bounded, but
/// costlier than Newton: not for the tables' phase-averaged loads.
pub fn solve_quasi_steady_bracketed(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: impl FnMut(&InflowState) -> RotorLoads,
) -> Result<InflowState, InflowNotConverged> {
    solve_in(model, disk, rho_kg_m3, loads_at, true)
}

/// The loads at an inflow state and, when asked for, their derivatives with respect to the
/// state's three components (v0, vs, vc): `d_state[i]` = ∂loads/∂state_i.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadsWithDerivatives {
    pub loads: RotorLoads,
    pub d_state: Option<[RotorLoads; 3]>,
}

/// [`solve_quasi_steady`] for loads that come with their derivatives in the inflow
/// (`loads_at(state, want_derivatives)`; the tables' phase average differentiates the
/// kernel at its nodes): Newton's method started with that Jacobian, which Broyden's
/// updates then carry (derivatives cost a second kernel evaluation per node; on the
/// tables a balance takes one average with them and about five without, where Broyden
/// from a neighbour's Jacobian took 8.75). The same stop, so the two agree to it; where
/// Newton does not converge, Broyden's solve from the cold start.
pub fn solve_quasi_steady_with_derivatives(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    mut loads_at: impl FnMut(&InflowState, bool) -> LoadsWithDerivatives,
) -> Result<InflowState, InflowNotConverged> {
    if model == InflowModel::None {
        return Ok(InflowState::default());
    }
    let warm = warm_start(model);
    let found = match newton(model, disk, rho_kg_m3, &mut loads_at, warm) {
        Some(x) => Ok(x),
        None => balance(
            model,
            disk,
            rho_kg_m3,
            &mut |s| loads_at(s, false).loads,
            None,
        ),
    };
    remembered(model, disk, found)
}

/// Newton iterations on the unknowns, the Jacobian of the residual from the loads' own
/// derivatives (the residual's direct dependence on the state by differences, which cost
/// no loads) at the start, then carried by Broyden's updates while they converge fast
/// (each step at least a factor `FAST` down); a slower step asks for derivatives again.
/// `None` if they do not reach the stop within the bounds.
fn newton(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: &mut dyn FnMut(&InflowState, bool) -> LoadsWithDerivatives,
    warm: Option<Balance>,
) -> Option<Balance> {
    let n = unknowns(model);
    let (mut x, f0) = match warm {
        Some(w) => (w.unknowns, None),
        None => {
            let f0 = forcing(
                model,
                disk,
                &loads_at(&InflowState::default(), false).loads,
                rho_kg_m3,
            );
            (cold_start(disk, &f0, n).0, Some(f0))
        }
    };
    let norm = |r: &Vector3<f64>| r.rows(0, n).norm();
    let mut evaluate = |x: &[f64; 3], derivatives: bool| {
        let s = expand(model, disk, x);
        let l = loads_at(&s, derivatives);
        (s, l, residual(model, disk, &l.loads, &s, rho_kg_m3))
    };
    let (s, l, mut r) = evaluate(&x, true);
    let f0 = f0.unwrap_or_else(|| forcing(model, disk, &l.loads, rho_kg_m3));
    let (speed, h) = speed_and_step(disk, x[0]);
    let stop = balance_stop(speed, &f0);
    let mut jacobian = residual_jacobian(model, disk, rho_kg_m3, &x, &s, &l, &r, h, n)?;
    let mut want = false;
    for _ in 0..MAX_NEWTON {
        let rn = norm(&r);
        if rn <= stop {
            return Some(Balance {
                model,
                unknowns: x,
                jacobian,
            });
        }
        let dx = jacobian.lu().solve(&r)?;
        // Backtracking as in `balance`; a step back asks for derivatives too.
        let mut t = 1.0;
        loop {
            let mut x_try = x;
            for i in 0..n {
                x_try[i] -= t * dx[i];
            }
            let (s_try, l_try, r_try) = evaluate(&x_try, want || t < 1.0);
            if norm(&r_try) < rn {
                let step = Vector3::from(x_try) - Vector3::from(x);
                let exact =
                    residual_jacobian(model, disk, rho_kg_m3, &x_try, &s_try, &l_try, &r_try, h, n);
                jacobian = exact.unwrap_or_else(|| {
                    jacobian
                        + (r_try - r - jacobian * step) / step.norm_squared() * step.transpose()
                });
                want = norm(&r_try) > FAST * rn;
                (x, r) = (x_try, r_try);
                break;
            }
            t *= 0.5;
            if t < 1e-3 {
                return None;
            }
        }
    }
    None
}

/// The reduction per step below which [`newton`] keeps Broyden's Jacobian.
const FAST: f64 = 0.1;

/// Bound on [`newton`]'s iterations (about five from a neighbour's balance on the tables).
const MAX_NEWTON: usize = 12;

/// ∂residual/∂unknowns at `x` (state `s`, loads `l`, residual `r`): each unknown moved by
/// `h`, the loads carried along their derivatives. `None` without derivatives.
#[allow(clippy::too_many_arguments)]
fn residual_jacobian(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    x: &[f64; 3],
    s: &InflowState,
    l: &LoadsWithDerivatives,
    r: &Vector3<f64>,
    h: f64,
    n: usize,
) -> Option<Matrix3<f64>> {
    let d = l.d_state?;
    let mut jacobian = Matrix3::identity();
    for j in 0..n {
        let mut xp = *x;
        xp[j] += h;
        let sp = expand(model, disk, &xp);
        let ds = sp.vec() - s.vec();
        let moved =
            |f: fn(&RotorLoads) -> f64| f(&l.loads) + (0..3).map(|i| f(&d[i]) * ds[i]).sum::<f64>();
        let lp = RotorLoads {
            thrust_n: moved(|x| x.thrust_n),
            moment_s_nm: moved(|x| x.moment_s_nm),
            moment_c_nm: moved(|x| x.moment_c_nm),
        };
        let rp = residual(model, disk, &lp, &sp, rho_kg_m3);
        for i in 0..n {
            jacobian[(i, j)] = (rp[i] - r[i]) / h;
        }
    }
    Some(jacobian)
}

fn solve_in(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    mut loads_at: impl FnMut(&InflowState) -> RotorLoads,
    fallback: bool,
) -> Result<InflowState, InflowNotConverged> {
    if model == InflowModel::None {
        return Ok(InflowState::default());
    }
    let warm = warm_start(model);
    let found = match warm.map(|x| balance(model, disk, rho_kg_m3, &mut loads_at, Some(x))) {
        Some(Ok(x)) => Ok(x),
        _ => balance(model, disk, rho_kg_m3, &mut loads_at, None),
    }
    .or_else(|e| match fallback {
        true => bracketed(model, disk, rho_kg_m3, &mut loads_at).ok_or(e),
        false => Err(e),
    });
    remembered(model, disk, found)
}

/// Inside a [`WarmScope`], the last balance found on this thread for `model`.
fn warm_start(model: InflowModel) -> Option<Balance> {
    WARM.with(|w| match &*w.borrow() {
        Some(Some(x)) if x.model == model => Some(*x),
        _ => None,
    })
}

/// A solve's result, kept for the next warm start (inside a [`WarmScope`]) and expanded
/// to the state it stands for.
fn remembered(
    model: InflowModel,
    disk: &Disk,
    found: Result<Balance, InflowNotConverged>,
) -> Result<InflowState, InflowNotConverged> {
    WARM.with(|w| {
        let mut w = w.borrow_mut();
        if let (Some(slot), Ok(x)) = (w.as_mut(), &found) {
            *slot = Some(*x);
        }
    });
    found.map(|x| expand(model, disk, &x.unknowns))
}

/// A balance found: the model, its unknowns and the Jacobian of its residual there (the
/// next nearby balance's start).
#[derive(Debug, Clone, Copy)]
struct Balance {
    model: InflowModel,
    unknowns: [f64; 3],
    jacobian: Matrix3<f64>,
}

thread_local! {
    /// `None` outside a [`WarmScope`]; inside, the last balance found (if any).
    static WARM: std::cell::RefCell<Option<Option<Balance>>> = const { std::cell::RefCell::new(None) };
}

/// The library's one piece of hidden state, kept on purpose and in a box.
/// While alive, quasi-steady balances on this thread start from the previous one: a flight
/// solves one per right-hand side at nearby states, and a warm start needs one or two
/// Newton steps where a cold one needs a Jacobian and four. Opened by a flight's step loop
/// (and by each row of a table's mesh) and dropped with it, so that what a flight computes
/// depends on nothing before it (tests/inflow.rs, `a_flight_depends_on_nothing_flown_before_it`);
/// a scope opened inside another restores it when dropped. Passing the start explicitly
/// would thread mutable state through every right-hand side the integrators call.
pub struct WarmScope(Option<Option<Balance>>);

impl WarmScope {
    pub fn open() -> Self {
        WarmScope(WARM.with(|w| w.borrow_mut().replace(None)))
    }
}

impl Drop for WarmScope {
    fn drop(&mut self) {
        let outer = self.0.take();
        WARM.with(|w| *w.borrow_mut() = outer);
    }
}

/// The cold start: Glauert's v0 under the loads without inflow (forcing `f0`), and for
/// Pitt–Peters the state at those loads with the flow parameters at v0.
fn cold_start(disk: &Disk, f0: &Vector3<f64>, n: usize) -> ([f64; 3], f64) {
    let v0 = glauert_fixed_thrust(disk, f0.x);
    let mut x = [v0, 0.0, 0.0];
    if n == 3 {
        let (v_t, v_m, cos_chi) = flow_parameters(disk, v0, f0.x);
        if v_t > 0.0 && v_m > 0.0 {
            let g = l_matrix(cos_chi) * f0.component_div(&Vector3::new(v_t, v_m, v_m));
            x = [g.x, g.y, g.z];
        }
    }
    (x, v0)
}

/// The unknowns of a quasi-steady model's balance: v0 alone, or Pitt–Peters' three states.
fn unknowns(model: InflowModel) -> usize {
    match model {
        InflowModel::Uniform
        | InflowModel::UniformPrinted
        | InflowModel::UniformAveraged
        | InflowModel::UniformPrintedAveraged
        | InflowModel::Linear => 1,
        _ => 3,
    }
}

/// The speed scale of a balance at inflow v0, and its finite-difference step.
fn speed_and_step(disk: &Disk, v0: f64) -> (f64, f64) {
    let speed = disk.in_plane_m_s.hypot(disk.normal_m_s) + v0.abs();
    (speed, 1e-7 * (speed + 1e-3))
}

/// The residual at which a balance stops: 1e-13 of the flow's scale (speed² and the
/// forcing). Broyden's and Newton's solves share it, so their balances agree to it.
fn balance_stop(speed: f64, forcing: &Vector3<f64>) -> f64 {
    1e-13 * (speed * speed + forcing.norm() + 1e-300)
}

/// Bounds on a balance's Newton iterations and load evaluations.
const MAX_ITERATIONS: usize = 60;
const MAX_EVALUATIONS: usize = 150;

fn balance(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: &mut dyn FnMut(&InflowState) -> RotorLoads,
    warm: Option<Balance>,
) -> Result<Balance, InflowNotConverged> {
    let n = unknowns(model);
    // A bound on the loads evaluated, so that loads no balance can carry (bad section data)
    // fail in bounded time; no golden of the validation experiments moved with it.
    let evaluations = std::cell::Cell::new(0usize);
    let mut res = |x: &[f64; 3]| {
        evaluations.set(evaluations.get() + 1);
        let s = expand(model, disk, x);
        let loads = loads_at(&s);
        (
            residual(model, disk, &loads, &s, rho_kg_m3),
            forcing(model, disk, &loads, rho_kg_m3),
        )
    };
    let (mut x, mut r, f0, mut jac, v0) = match warm {
        Some(w) => {
            let (r, f) = res(&w.unknowns);
            (w.unknowns, r, f, w.jacobian, w.unknowns[0])
        }
        None => {
            let (_, f0) = res(&[0.0; 3]);
            let (x, v0) = cold_start(disk, &f0, n);
            let (r, _) = res(&x);
            (x, r, f0, Matrix3::identity(), v0)
        }
    };
    let (speed, h) = speed_and_step(disk, v0);
    let stop = balance_stop(speed, &f0);
    if warm.is_none() {
        fd_jacobian(&mut jac, &x, &r, h, n, &mut |x| res(x).0);
    }
    let norm = |r: &Vector3<f64>| r.rows(0, n).norm();
    for it in 0..MAX_ITERATIONS {
        let rn = norm(&r);
        if rn <= stop {
            return Ok(Balance {
                model,
                unknowns: x,
                jacobian: jac,
            });
        }
        if evaluations.get() > MAX_EVALUATIONS {
            return Err(InflowNotConverged {
                iterations: it,
                residual_m2_s2: rn,
            });
        }
        // The full 3 × 3 system (on the stack): with one unknown the other rows stay the
        // identity against a zero residual.
        let Some(dx) = jac.lu().solve(&r) else {
            return Err(InflowNotConverged {
                iterations: it,
                residual_m2_s2: rn,
            });
        };
        // Backtracking: halve the step until the residual falls (near stall or hover the
        // loads are far from linear in the inflow).
        let mut t = 1.0;
        let (x_new, r_new) = loop {
            let mut x_try = x;
            for i in 0..n {
                x_try[i] -= t * dx[i];
            }
            let r_try = res(&x_try).0;
            if norm(&r_try) < rn || t < 1e-3 {
                break (x_try, r_try);
            }
            t *= 0.5;
        };
        let step = Vector3::from(x_new) - Vector3::from(x);
        if t < 1e-3 || step == Vector3::zeros() {
            // No descent along the Broyden direction: a fresh finite-difference Jacobian.
            fd_jacobian(&mut jac, &x, &r, h, n, &mut |x| res(x).0);
            if norm(&r_new) >= rn {
                continue;
            }
        } else {
            // Broyden's good update: J += (Δr − J Δx) Δxᵀ / |Δx|².
            let u = (r_new - r - jac * step) / step.norm_squared();
            jac += u * step.transpose();
        }
        x = x_new;
        r = r_new;
    }
    Err(InflowNotConverged {
        iterations: MAX_ITERATIONS,
        residual_m2_s2: norm(&r),
    })
}

/// Samples of v0 in the fallback's scan (each sign), its bisections, and the Newton
/// iterations of the moment states at each v0 (from the previous v0's, so few are needed).
const SCAN_SAMPLES: usize = 96;
const BISECTIONS: usize = 60;
const MOMENT_ITERATIONS: usize = 4;

/// The fallback of [`solve_quasi_steady_bracketed`] where Newton fails (near the windmill
/// brake the loads fall with v0 as fast as the momentum balance rises, and the residual
/// has a near-double root): v0 alone bracketed by a scan over ±(|u_n| + 3 v_h) (the hover
/// v_h of the loads without inflow; both signs, as near rest the loads can change sign with
/// the inflow) and bisected, with Pitt–Peters' moment states solved at each v0 by Newton;
/// the root nearest the cold start is taken. Bounded: 2 SCAN_SAMPLES + BISECTIONS outer
/// steps of at most 1 + 3 MOMENT_ITERATIONS loads.
fn bracketed(
    model: InflowModel,
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: &mut dyn FnMut(&InflowState) -> RotorLoads,
) -> Option<Balance> {
    let f0 = forcing(model, disk, &loads_at(&InflowState::default()), rho_kg_m3);
    let (_, start) = cold_start(disk, &f0, 1);
    let top = disk.normal_m_s.abs() + 3.0 * (0.5 * f0.x.abs()).sqrt();
    let n = unknowns(model);
    let mut first = |v0: f64, moments: &mut [f64; 2], iterations: usize| -> Option<f64> {
        if n == 3 {
            *moments = moment_states(disk, rho_kg_m3, loads_at, v0, *moments, iterations);
        }
        let s = expand(model, disk, &[v0, moments[0], moments[1]]);
        let r = residual(model, disk, &loads_at(&s), &s, rho_kg_m3).x;
        r.is_finite().then_some(r)
    };
    let mut moments = [0.0; 2];
    let mut best: Option<((f64, f64), [f64; 2])> = None;
    let mut prev = (-top, first(-top, &mut moments, MOMENT_ITERATIONS)?);
    for k in 1..=2 * SCAN_SAMPLES {
        let v = top * (k as f64 / SCAN_SAMPLES as f64 - 1.0);
        let r = first(v, &mut moments, MOMENT_ITERATIONS)?;
        if r.signum() != prev.1.signum() {
            let mid = 0.5 * (v + prev.0);
            let nearer = |((a, b), _): &((f64, f64), [f64; 2])| {
                (mid - start).abs() < (0.5 * (a + b) - start).abs()
            };
            if best.as_ref().is_none_or(nearer) {
                best = Some(((prev.0, v), moments));
            }
        }
        prev = (v, r);
    }
    let ((mut lo, mut hi), mut moments) = best?;
    let r_lo = first(lo, &mut moments, MOMENT_ITERATIONS)?;
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if first(mid, &mut moments, MOMENT_ITERATIONS)?.signum() == r_lo.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v0 = 0.5 * (lo + hi);
    first(v0, &mut moments, 20)?;
    // The Jacobian there, for the next balance's warm start (an identity would send it
    // back here).
    let x = [v0, moments[0], moments[1]];
    let mut res = |x: &[f64; 3]| {
        let s = expand(model, disk, x);
        residual(model, disk, &loads_at(&s), &s, rho_kg_m3)
    };
    let r = res(&x);
    let mut jacobian = Matrix3::identity();
    let (_, h) = speed_and_step(disk, v0);
    fd_jacobian(&mut jacobian, &x, &r, h, n, &mut res);
    Some(Balance {
        model,
        unknowns: x,
        jacobian,
    })
}

/// Pitt–Peters' moment states (vs, vc) balanced at a fixed v0, by at most `iterations`
/// Newton steps with a finite-difference Jacobian from `guess`.
fn moment_states(
    disk: &Disk,
    rho_kg_m3: f64,
    loads_at: &mut dyn FnMut(&InflowState) -> RotorLoads,
    v0: f64,
    guess: [f64; 2],
    iterations: usize,
) -> [f64; 2] {
    let mut res = |m: [f64; 2]| {
        let s = InflowState::from_array([v0, m[0], m[1]]);
        let r = residual(InflowModel::PittPeters, disk, &loads_at(&s), &s, rho_kg_m3);
        nalgebra::Vector2::new(r.y, r.z)
    };
    let mut m = guess;
    let (speed, h) = speed_and_step(disk, v0);
    for _ in 0..iterations {
        let r = res(m);
        if !(r.x.is_finite() && r.y.is_finite()) || r.norm() <= 1e-13 * (speed * speed + 1e-300) {
            break;
        }
        let mut jac = nalgebra::Matrix2::zeros();
        for j in 0..2 {
            let mut mp = m;
            mp[j] += h;
            jac.set_column(j, &((res(mp) - r) / h));
        }
        // Moment states that do not move the residual (no flow through the disk) stay.
        let Some(dx) = jac.lu().solve(&r) else {
            break;
        };
        m = [m[0] - dx.x, m[1] - dx.y];
    }
    m
}

/// Forward-difference Jacobian of `res` at `x` (residual `r`) in the first `n` unknowns.
fn fd_jacobian(
    jac: &mut Matrix3<f64>,
    x: &[f64; 3],
    r: &Vector3<f64>,
    h: f64,
    n: usize,
    res: &mut dyn FnMut(&[f64; 3]) -> Vector3<f64>,
) {
    for j in 0..n {
        let mut xp = *x;
        xp[j] += h;
        let rp = res(&xp);
        for i in 0..n {
            jac[(i, j)] = (rp[i] - r[i]) / h;
        }
    }
}

/// Pitt–Peters' dynamic inflow: dv/dt = (M R)⁻¹ diag(V_T, V_m, V_m) L⁻¹ (v_qs − v), where
/// v_qs = L diag(1/V_T, 1/V_m, 1/V_m) f is the quasi-steady inflow under the same loads.
/// At hover with no inflow yet (V_T = 0) the states are driven by f directly.
pub fn dynamic_rate(
    disk: &Disk,
    loads: &RotorLoads,
    v: &InflowState,
    rho_kg_m3: f64,
) -> InflowState {
    let r = residual(InflowModel::PittPeters, disk, loads, v, rho_kg_m3);
    let m = Vector3::from(APPARENT_MASS) * disk.radius_m;
    InflowState::from_array((-r.component_div(&m)).into())
}

/// The linear system matrix of the dynamic inflow about a state with flow parameters
/// (V_T, V_m, cos χ): dv/dt = A v + forcing. Its eigenvalues must lie in the left half plane.
pub fn dynamic_matrix(v_t: f64, v_m: f64, cos_chi: f64, radius_m: f64) -> Matrix3<f64> {
    let l_inv = l_matrix(cos_chi).try_inverse().expect("invertible");
    let m = Vector3::from(APPARENT_MASS) * radius_m;
    -Matrix3::from_diagonal(&Vector3::new(v_t / m.x, v_m / m.y, v_m / m.z)) * l_inv
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk(u_p: f64, u_n: f64) -> Disk {
        Disk::new(&Vector3::new(-u_p, 0.0, u_n), 1.0, 0.3)
    }

    /// A disk descending axially from hover to 3 v_h under a fixed thrust: the uniform
    /// inflow is Leishman's curve through the vortex-ring state (its own points at
    /// x = −0.5, −1, −1.5: 1.387, 1.803, 2.063 v_h; within 0.013|x| v_h of his published
    /// k1 = −1.125), the windmill brake below x = −2 and Glauert's climb above 0, continuous
    /// at both joins; Pitt–Peters' balance exists all the way and its dynamic form stays
    /// damped (V_m ≥ V_T/2 > 0).
    #[test]
    fn an_axial_descent_follows_the_vortex_ring_curve_into_the_windmill_brake() {
        let (t, rho) = (2.0, 1.2);
        let d0 = disk(0.0, 0.0);
        let vh = (t / (2.0 * rho * d0.area_m2())).sqrt();
        let loads = RotorLoads {
            thrust_n: t,
            ..Default::default()
        };
        let v0_at = |x: f64, model: InflowModel| {
            solve_quasi_steady(model, &disk(0.0, x * vh), rho, |_| loads)
                .unwrap_or_else(|e| panic!("{model} at x = {x}: {e:?}"))
                .v0_m_s
                / vh
        };
        for (x, want) in [(-0.5, 1.3868125), (-1.0, 1.803), (-1.5, 2.0633125)] {
            let got = v0_at(x, InflowModel::Uniform);
            assert!((got - want).abs() < 1e-9, "x = {x}: {got} against {want}");
            let published = 1.0 - 1.125 * x - 1.372 * x * x - 1.718 * x.powi(3) - 0.655 * x.powi(4);
            assert!((got - published).abs() <= 0.013 * x.abs() + 1e-12);
        }
        for x in [-2.5f64, -3.0] {
            let windmill = -0.5 * x - (0.25 * x * x - 1.0).sqrt();
            assert!(
                (v0_at(x, InflowModel::Uniform) - windmill).abs() < 1e-9,
                "x = {x}"
            );
        }
        let climb = -0.5 + (0.25f64 + 1.0).sqrt();
        assert!((v0_at(1.0, InflowModel::Uniform) - climb).abs() < 1e-9);
        for (x, eps) in [(0.0, 1e-9), (-2.0, 1e-7)] {
            let jump =
                (v0_at(x + eps, InflowModel::Uniform) - v0_at(x - eps, InflowModel::Uniform)).abs();
            assert!(jump < 1e-3, "x = {x}: a jump of {jump} v_h");
        }
        let mut previous = v0_at(0.0, InflowModel::Uniform);
        for k in 1..=300 {
            let x = -0.01 * k as f64;
            let v = v0_at(x, InflowModel::PittPeters);
            assert!((v - v0_at(x, InflowModel::Uniform)).abs() < 1e-9, "x = {x}");
            // Steps of 0.01 within the curves' own slopes (Leishman's reaches 4.7 at x = −2;
            // the windmill branch's is infinite there, a √ of the distance).
            let bound = if (-2.02..=-1.99).contains(&x) {
                0.15
            } else {
                0.05
            };
            assert!((v - previous).abs() < bound, "x = {x}: {previous} → {v}");
            previous = v;
            let d = disk(0.0, x * vh);
            let (v_t, v_m, cos_chi) = flow_parameters(&d, v * vh, t / (rho * d.area_m2()));
            assert!(
                v_t > 0.0 && v_m >= 0.5 * v_t,
                "x = {x}: V_T {v_t}, V_m {v_m}"
            );
            let a = dynamic_matrix(v_t, v_m, cos_chi, d.radius_m);
            assert!(
                a.complex_eigenvalues().iter().all(|l| l.re < 0.0),
                "x = {x}"
            );
        }
    }

    /// Azuma's printed sign is momentum theory mirrored: at (u_n, T) its v0 is minus the
    /// uniform balance's at (−u_n, T), through the vortex-ring state too; at hover an
    /// upwash of the hover speed (v0 = −√(T/2ρA): the air moves toward the lift side).
    #[test]
    fn the_printed_sign_is_the_uniform_balance_mirrored() {
        let (t, rho) = (2.0, 1.2);
        let loads = RotorLoads {
            thrust_n: t,
            ..Default::default()
        };
        let v0 = |model, d: &Disk| solve_quasi_steady(model, d, rho, |_| loads).unwrap().v0_m_s;
        for (u_p, u_n) in [
            (0.0, 0.0),
            (25.0, 0.0),
            (20.0, -2.0),
            (1.0, 0.5),
            (0.0, 1.5),
        ] {
            let printed = v0(InflowModel::UniformPrinted, &disk(u_p, u_n));
            let mirrored = v0(InflowModel::Uniform, &disk(u_p, -u_n));
            assert!(
                (printed + mirrored).abs() < 1e-12 * mirrored.abs(),
                "{u_p} {u_n}: {printed} against {mirrored}"
            );
            assert!(printed < 0.0, "{u_p} {u_n}: {printed}");
        }
        let d = disk(0.0, 0.0);
        let hover = (t / (2.0 * rho * d.area_m2())).sqrt();
        assert!((v0(InflowModel::UniformPrinted, &d) + hover).abs() < 1e-12 * hover);
    }

    #[test]
    fn uniform_inflow_is_glauert_at_a_fixed_thrust() {
        for (u_p, u_n, t) in [
            (25.0, 0.0, 3.0),
            (20.0, -2.0, 1.5),
            (0.0, 0.0, 2.0),
            (1.0, 0.5, 0.2),
        ] {
            let d = disk(u_p, u_n);
            let loads = RotorLoads {
                thrust_n: t,
                ..Default::default()
            };
            let v = solve_quasi_steady(InflowModel::Uniform, &d, 1.2, |_| loads).unwrap();
            let v_t = (u_p * u_p + (u_n + v.v0_m_s).powi(2)).sqrt();
            let want = t / (2.0 * 1.2 * d.area_m2() * v_t);
            assert!(
                (v.v0_m_s - want).abs() < 1e-12 * want,
                "{u_p} {u_n}: {v:?} vs {want}"
            );
            if u_p == 0.0 && u_n == 0.0 {
                let hover = (t / (2.0 * 1.2 * d.area_m2())).sqrt();
                assert!((v.v0_m_s - hover).abs() < 1e-12 * hover);
            }
        }
    }

    #[test]
    fn pitt_peters_without_moments_is_linear_inflow() {
        let d = disk(25.0, -1.0);
        let loads = RotorLoads {
            thrust_n: 2.0,
            ..Default::default()
        };
        let lin = solve_quasi_steady(InflowModel::Linear, &d, 1.2, |_| loads).unwrap();
        let pp = solve_quasi_steady(InflowModel::PittPeters, &d, 1.2, |_| loads).unwrap();
        assert!((lin.v0_m_s - pp.v0_m_s).abs() < 1e-12);
        assert!((lin.vc_m_s - pp.vc_m_s).abs() < 1e-12);
        assert_eq!(pp.vs_m_s, 0.0);
        // k_x at 90° is 15π/32 ≈ 1.47.
        assert!((k_x(0.0) - 15.0 * PI / 32.0).abs() < 1e-15);
        assert!(lin.vc_m_s > 0.0, "more inflow downstream");
    }

    /// Loads that fall with the inflow, as a blade element's do (thrust ∝ the angle of
    /// attack, which the induced velocity reduces), with first moments from vs and vc.
    fn falling_loads(s: &InflowState) -> RotorLoads {
        RotorLoads {
            thrust_n: 2.0 - 0.3 * s.v0_m_s,
            moment_s_nm: 0.05 - 0.02 * s.vs_m_s,
            moment_c_nm: -0.03 - 0.02 * s.vc_m_s,
        }
    }

    #[test]
    fn a_warm_start_finds_the_cold_balance_in_fewer_loads() {
        let count = |d: &Disk| {
            let mut n = 0;
            let st = solve_quasi_steady(InflowModel::PittPeters, d, 1.2, |s| {
                n += 1;
                falling_loads(s)
            })
            .unwrap();
            (st.to_array(), n)
        };
        let (a, b) = (disk(25.0, -1.0), disk(24.9, -1.05));
        let (cold_b, cold_n) = count(&b);
        let scope = WarmScope::open();
        let _ = count(&a);
        let (warm_b, warm_n) = count(&b);
        drop(scope);
        for (w, c) in warm_b.iter().zip(&cold_b) {
            assert!(
                (w - c).abs() <= 1e-11 * (1.0 + c.abs()),
                "{warm_b:?} vs {cold_b:?}"
            );
        }
        assert!(warm_n < cold_n, "warm {warm_n} vs cold {cold_n} loads");
        // Out of the scope the next balance starts cold again.
        assert_eq!(count(&b), (cold_b, cold_n));
    }

    /// Loads that fall with the inflow, nonlinearly (so that Newton has work to do), with
    /// their exact derivatives.
    fn curved_loads(s: &InflowState, derivatives: bool) -> LoadsWithDerivatives {
        let (v0, vs, vc) = (s.v0_m_s, s.vs_m_s, s.vc_m_s);
        LoadsWithDerivatives {
            loads: RotorLoads {
                thrust_n: 2.0 - 0.3 * v0 - 0.05 * v0 * v0 + 0.01 * vs * vc,
                moment_s_nm: 0.05 - 0.02 * vs + 0.01 * v0 * vs,
                moment_c_nm: -0.03 - 0.02 * vc - 0.004 * vc * vc * v0,
            },
            d_state: derivatives.then(|| {
                let l = |t: f64, s: f64, c: f64| RotorLoads {
                    thrust_n: t,
                    moment_s_nm: s,
                    moment_c_nm: c,
                };
                [
                    l(-0.3 - 0.1 * v0, 0.01 * vs, -0.004 * vc * vc),
                    l(0.01 * vc, -0.02 + 0.01 * v0, 0.0),
                    l(0.01 * vs, 0.0, -0.02 - 0.008 * vc * v0),
                ]
            }),
        }
    }

    /// Newton with the loads' own derivatives finds Broyden's balance, for every model
    /// and from both starts, in fewer loads than Broyden needs.
    #[test]
    fn the_balance_with_derivatives_is_broydens_balance_in_fewer_loads() {
        for model in [
            InflowModel::Uniform,
            InflowModel::Linear,
            InflowModel::PittPeters,
        ] {
            for d in [disk(25.0, -1.0), disk(8.0, -2.0), disk(0.5, -0.2)] {
                let mut broyden_n = 0;
                let broyden = solve_quasi_steady(model, &d, 1.2, |s| {
                    broyden_n += 1;
                    curved_loads(s, false).loads
                })
                .unwrap();
                let mut newton_n = 0;
                let newton = solve_quasi_steady_with_derivatives(model, &d, 1.2, |s, want| {
                    newton_n += 1;
                    curved_loads(s, want)
                })
                .unwrap();
                for (a, b) in newton.to_array().iter().zip(broyden.to_array()) {
                    assert!(
                        (a - b).abs() <= 1e-11 * (1.0 + b.abs()),
                        "{model}: {newton:?} vs {broyden:?}"
                    );
                }
                let r = residual(model, &d, &curved_loads(&newton, false).loads, &newton, 1.2);
                assert!(r.norm() < 1e-10, "{model}: residual {r:?}");
                assert!(
                    newton_n < broyden_n,
                    "{model}: {newton_n} loads against Broyden's {broyden_n}"
                );
            }
        }
    }

    /// A scope opened inside another (a table built during a flight) hands the outer one
    /// back as it was when dropped.
    #[test]
    fn a_nested_warm_scope_restores_the_outer_one() {
        let count = |d: &Disk| {
            let mut n = 0;
            solve_quasi_steady(InflowModel::PittPeters, d, 1.2, |s| {
                n += 1;
                falling_loads(s)
            })
            .unwrap();
            n
        };
        let (a, b) = (disk(25.0, -1.0), disk(24.9, -1.05));
        let cold = count(&b);
        let outer = WarmScope::open();
        let _ = count(&a);
        let warm = count(&b);
        {
            let _inner = WarmScope::open();
            assert_eq!(
                count(&b),
                cold,
                "inside the inner scope the first balance is cold"
            );
        }
        let _ = count(&a);
        assert_eq!(
            count(&b),
            warm,
            "the outer scope warm again after the inner one"
        );
        drop(outer);
        assert_eq!(count(&b), cold);
    }

    #[test]
    fn dynamic_inflow_is_stable_from_axial_to_edgewise_flow() {
        for k in 0..=90 {
            let chi = (k as f64).to_radians();
            let a = dynamic_matrix(10.0, 12.0, chi.cos(), 0.3);
            for e in a.complex_eigenvalues().iter() {
                assert!(e.re < 0.0, "χ {k}°: eigenvalue {e}");
            }
            // A symmetric L would not be: check the test can fail.
            let mut l = l_matrix(chi.cos());
            l[(0, 2)] = l[(2, 0)];
            let bad =
                -Matrix3::from_diagonal(&Vector3::new(10.0 / 0.08, 12.0 / 0.034, 12.0 / 0.034))
                    * l.try_inverse().unwrap();
            if k >= 80 {
                assert!(
                    bad.complex_eigenvalues().iter().any(|e| e.re > 0.0),
                    "χ {k}°"
                );
            }
        }
    }

    #[test]
    fn loads_from_wrench_are_first_moments_of_thrust() {
        let d = Disk::new(&Vector3::new(-20.0, -5.0, 0.3), -1.0, 0.3);
        // One point force F_z at r.
        let r = Vector3::new(0.1, -0.2, 0.0);
        let f = Vector3::new(0.0, 0.0, 1.7);
        let w = Wrench {
            force_n: f,
            torque_nm: r.cross(&f),
            ..Default::default()
        };
        let l = RotorLoads::from_wrench(&w, &d);
        assert!((l.moment_s_nm - 1.7 * r.dot(&d.advancing)).abs() < 1e-14);
        assert!((l.moment_c_nm - 1.7 * r.dot(&d.downstream)).abs() < 1e-14);
    }
}
