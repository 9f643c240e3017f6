//! The phase average: Hess's coefficients F0 = F/(ρ v² a²), T0 = T/(ρ v² a³) in the
//! (ξ, η, ζ) frame, the blade-element kernel averaged exactly over one revolution at fixed
//! reduced spin Ω = |ω| a / v and angle of incidence α, optionally with an inflow held in
//! the frame, the frame rates Hess neglects ((4.3)), and the quasi-steady inflow balanced
//! against the averaged loads. Pure: the tables (`tables`) are this at every mesh point.
//!
//! With the frame rates neglected an element's chordwise air speed is
//! u_c(φ1) = v_ξ cos(φ1 + β) + B and its normal speed is constant, so every kink of the
//! profiles (stall, drag bucket, flow reversal) sits at an analytic φ1; Gauss–Legendre on
//! the smooth pieces between them converges to round-off.

use crate::aero::flow::{ChordAngle, PhaseFlow};
use crate::aero::inflow::{
    solve_quasi_steady_with_derivatives, Disk, InflowNotConverged, InflowState,
    LoadsWithDerivatives, RotorLoads,
};
use crate::aero::kernel_path::{self, KernelPath};
use crate::aero::lanes::{lane_sum, Lanes};
use crate::aero::packed::{ElementAtFour, LaneLoads};
use crate::aero::{element_wrench_in, Conditions, InflowField, Wrench};
use crate::model::boomerang::{AeroModel, BladeElement};
use crate::model::settings::{AeroSettings, InflowModel, ReversedLoad};
use crate::model::Boomerang;
use crate::model::Profile;
use nalgebra::{Rotation3, Vector3};
use std::f64::consts::PI;
use wide::f64x4;

/// Six dimensionless components [f_xi, f_eta, f_zeta, t_xi, t_eta, t_zeta].
pub type Coeffs = [f64; 6];

/// What the phase average spins: the blade elements, the disk radius a and the sense of
/// spin (+1 right-handed).
#[derive(Debug, Clone, Copy)]
pub struct Rotor<'a> {
    pub aero: &'a AeroModel,
    pub radius_m: f64,
    pub spin_sign: f64,
}

impl<'a> Rotor<'a> {
    pub fn new(aero: &'a AeroModel, radius_m: f64, spin_sign: f64) -> Self {
        Rotor {
            aero,
            radius_m,
            spin_sign,
        }
    }

    /// A boomerang's rotor.
    pub fn of(b: &'a Boomerang) -> Self {
        Rotor {
            aero: &b.aero,
            radius_m: b.radius_m,
            spin_sign: b.handedness.spin_sign(),
        }
    }
}

/// Where on the tables' mesh: reduced spin Ω = ωa/v and angle of incidence α.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPoint {
    pub reduced_spin: f64,
    pub alpha_rad: f64,
}

impl MeshPoint {
    pub fn new(reduced_spin: f64, alpha_rad: f64) -> Self {
        MeshPoint {
            reduced_spin,
            alpha_rad,
        }
    }
}

/// How one phase average is taken: its quadrature, where the load acts in reversed flow,
/// an inflow (ratios to v: the state at v = 1 m/s) held fixed in the (ξ, η, ζ) frame
/// while the body turns, and the frame rates Hess neglects ((4.3)): the disk axis turning
/// at (ω_ξ, ω_η) = `rate_hat` · v/a. For elements in the disk plane the rate adds
/// (Ω⊥ × r)_ζ = ω_ξ r_η − ω_η r_ξ to the normal flow only: a linear field held in the
/// frame, integrated exactly like the inflow's gradient (tests/ladder.rs checks it against
/// the rectangle rule with the full cross product).
#[derive(Debug, Clone, Copy)]
pub struct PhaseAverage<'a> {
    pub quadrature: &'a Quadrature,
    pub reversed_load: ReversedLoad,
    pub inflow: Option<&'a InflowState>,
    pub rate_hat: [f64; 2],
}

impl PhaseAverage<'_> {
    /// Hess's average: the default quadrature for these profiles, the load at the
    /// leading-edge quarter chord, no inflow, no frame rates.
    pub fn hess(profiles: &[Profile]) -> PhaseAverage<'static> {
        PhaseAverage {
            quadrature: Quadrature::for_profiles(profiles),
            reversed_load: ReversedLoad::Leading,
            inflow: None,
            rate_hat: [0.0; 2],
        }
    }

    /// The six coefficients at a mesh point.
    pub fn coefficients(&self, rotor: &Rotor, at: MeshPoint) -> Coeffs {
        self.sums(rotor, &ElementFixed::of(rotor), at, false)
            .coefficients()
    }

    /// The coefficients and the in-plane torque coefficients of the sections' own
    /// pitching moments (ξ, η), which Pitt–Peters' forcing leaves out; with
    /// `derivatives`, their derivatives in the inflow state too.
    fn sums(
        &self,
        rotor: &Rotor,
        fixed: &[ElementFixed],
        at: MeshPoint,
        derivatives: bool,
    ) -> PhaseSums {
        let (aero, radius_m, spin_sign) = (rotor.aero, rotor.radius_m, rotor.spin_sign);
        let (reduced_spin, alpha_rad) = (at.reduced_spin, at.alpha_rad);
        let (quadrature, reversed_load, inflow, rate_hat) = (
            self.quadrature,
            self.reversed_load,
            self.inflow,
            self.rate_hat,
        );
        let v = 1.0;
        let omega = spin_sign * reduced_spin * v / radius_m;
        let (v_xi, v_zeta) = (-v * alpha_rad.cos(), -v * alpha_rad.sin());
        let omega_body = Vector3::new(0.0, 0.0, omega);
        let mut total = [0.0; 8];
        let mut d_total = [[0.0; 8]; 3];
        let mut element_nodes = 0;
        let mut cuts = Vec::new();
        let mut nodes = Vec::new();
        // The disk in the frame: downstream is +ξ; the inflow field turns with the body.
        let disk_frame = Disk::new(&Vector3::new(v_xi, 0.0, v_zeta), spin_sign, radius_m);
        let (p, q) = (rate_hat[0] * v / radius_m, rate_hat[1] * v / radius_m);
        let rated = p != 0.0 || q != 0.0;
        let field_frame = match inflow.map(|s| s.field(&disk_frame)) {
            Some(f) if rated => Some(InflowField {
                v0_m_s: f.v0_m_s,
                gradient_per_s: f.gradient_per_s + Vector3::new(-q, p, 0.0),
            }),
            None if rated => Some(InflowField {
                v0_m_s: 0.0,
                gradient_per_s: Vector3::new(-q, p, 0.0),
            }),
            f => f,
        };
        // The fields of a unit change in v0, vs, vc (the inflow is linear in them).
        let d_fields = derivatives.then(|| {
            [0, 1, 2].map(|i| {
                let mut e = [0.0; 3];
                e[i] = 1.0;
                InflowState::from_array(e).field(&disk_frame)
            })
        });
        for (el, fixed) in aero.elements.iter().zip(fixed) {
            let flow = PhaseFlow::of_element_at(
                &el.pos_body_m,
                &el.chord_dir_body,
                &fixed.chord_angle,
                v_xi,
                v_zeta,
                &omega_body,
                field_frame.as_ref(),
            );
            element_cuts(&fixed.kink_lines, &flow, v_xi, quadrature, &mut cuts);
            let frame = Frame {
                v_xi,
                v_zeta,
                omega_body,
                field: field_frame,
                reversed_load,
                d_fields,
            };
            let sums = Sums {
                total: &mut total,
                d_state: &mut d_total,
            };
            quadrature_nodes(&cuts, quadrature, &mut nodes);
            element_nodes += nodes.len();
            let four = fixed.four.as_ref();
            integrate_element(el, &aero.profiles, four, &nodes, &frame, sums);
        }
        let scale_f = 1.0 / (2.0 * PI * v * v * radius_m * radius_m);
        let scale_t = scale_f / radius_m;
        let scaled = |t: [f64; 8]| {
            [0, 1, 2, 3, 4, 5, 6, 7].map(|k| t[k] * if k < 3 { scale_f } else { scale_t })
        };
        PhaseSums {
            coeffs: scaled(total),
            d_state: derivatives.then(|| d_total.map(scaled)),
            element_nodes,
        }
    }
}

/// Hess's phase average at a mesh point ([`PhaseAverage::hess`]).
pub fn phase_average(rotor: &Rotor, at: MeshPoint) -> Coeffs {
    PhaseAverage::hess(&rotor.aero.profiles).coefficients(rotor, at)
}

/// A phase average with the quasi-steady inflow of `settings` solved against the averaged
/// loads it produces (Glauert / Pitt–Peters momentum balance, see `aero::inflow`), the disk
/// turning at the dimensionless rates `rate_hat`.
#[derive(Debug, Clone, Copy)]
pub struct Balanced<'a> {
    pub quadrature: &'a Quadrature,
    pub settings: AeroSettings,
    pub rate_hat: [f64; 2],
}

impl Balanced<'_> {
    /// The coefficients and the inflow (as ratios to v) at a mesh point.
    pub fn at(
        &self,
        rotor: &Rotor,
        at: MeshPoint,
    ) -> Result<(Coeffs, InflowState), InflowNotConverged> {
        self.at_counted(rotor, at).map(|(r, _)| r)
    }

    /// [`Balanced::at`] and what it cost.
    pub fn at_counted(
        &self,
        rotor: &Rotor,
        at: MeshPoint,
    ) -> Result<((Coeffs, InflowState), AverageWork), InflowNotConverged> {
        let (radius_m, spin_sign, alpha_rad) = (rotor.radius_m, rotor.spin_sign, at.alpha_rad);
        let settings = &self.settings;
        let fixed = ElementFixed::of(rotor);
        let work = std::cell::Cell::new(AverageWork::default());
        let average = |inflow: Option<&InflowState>, derivatives: bool| {
            let sums = PhaseAverage {
                quadrature: self.quadrature,
                reversed_load: settings.reversed_load,
                inflow,
                rate_hat: self.rate_hat,
            }
            .sums(rotor, &fixed, at, derivatives);
            let mut w = work.get();
            w += AverageWork {
                averages: 1,
                with_derivatives: usize::from(derivatives),
                element_nodes: sums.element_nodes,
                kernel_evaluations: sums.element_nodes * if derivatives { 2 } else { 1 },
            };
            work.set(w);
            sums
        };
        let model = settings.inflow.averaged();
        if model == InflowModel::None {
            let c = average(None, false).coefficients();
            return Ok(((c, InflowState::default()), work.get()));
        }
        let disk = Disk::new(
            &Vector3::new(-alpha_rad.cos(), 0.0, -alpha_rad.sin()),
            spin_sign,
            radius_m,
        );
        let (a2, a3) = (radius_m * radius_m, radius_m * radius_m * radius_m);
        // Averages are at ρ = 1, v = 1: F = F0 a², T = T0 a³. `from_wrench` is linear, so it
        // maps the coefficients' derivatives to the loads'.
        let loads = |c: &[f64; 8]| {
            RotorLoads::from_wrench(
                &Wrench {
                    force_n: Vector3::new(c[0], c[1], c[2]) * a2,
                    torque_nm: Vector3::new(c[3], c[4], c[5]) * a3,
                    section_torque_nm: Vector3::new(c[6], c[7], 0.0) * a3,
                },
                &disk,
            )
        };
        // The solver's last evaluation is at the state it returns: kept, not averaged again.
        let mut last: Option<(InflowState, Coeffs)> = None;
        let state = solve_quasi_steady_with_derivatives(model, &disk, 1.0, |s, derivatives| {
            let sums = average(Some(s), derivatives);
            last = Some((*s, sums.coefficients()));
            LoadsWithDerivatives {
                loads: loads(&sums.coeffs),
                d_state: sums.d_state.map(|d| d.map(|c| loads(&c))),
            }
        })?;
        let result = match last {
            Some((s, c)) if s == state => (c, state),
            _ => (average(Some(&state), false).coefficients(), state),
        };
        Ok((result, work.get()))
    }

    /// ∂C/∂p̂ and ∂C/∂q̂ at a mesh point by central differences of the balanced average
    /// about `rate_hat` (the quasi-steady inflow re-balanced at each rate, so the
    /// derivative includes the inflow's answer to the tilting disk).
    pub fn rate_derivatives(
        &self,
        rotor: &Rotor,
        at: MeshPoint,
    ) -> Result<[Coeffs; 2], InflowNotConverged> {
        let [p, q] = self.rate_hat;
        let moved = |rate_hat: [f64; 2]| Balanced { rate_hat, ..*self }.at(rotor, at).map(|r| r.0);
        let h = RATE_STEP;
        let diff = |a: Coeffs, b: Coeffs| [0, 1, 2, 3, 4, 5].map(|k| (a[k] - b[k]) / (2.0 * h));
        Ok([
            diff(moved([p + h, q])?, moved([p - h, q])?),
            diff(moved([p, q + h])?, moved([p, q - h])?),
        ])
    }
}

/// Hess's average by the plain rectangle rule over `n` equal phases (a check).
pub fn phase_average_brute(rotor: &Rotor, at: MeshPoint, n: usize) -> Coeffs {
    let (radius_m, alpha_rad) = (rotor.radius_m, at.alpha_rad);
    let (f, t) = rectangle_phase_average(
        rotor.aero,
        &Vector3::new(-alpha_rad.cos(), 0.0, -alpha_rad.sin()),
        &Vector3::zeros(),
        rotor.spin_sign * at.reduced_spin / radius_m,
        1.0,
        &Conditions {
            reynolds_scale: crate::TABLE_REYNOLDS_SPEED_M_S * crate::RHO_AIR_KG_M3,
            ..Conditions::PLAIN
        },
        n,
    );
    let a2 = radius_m * radius_m;
    [
        f[0] / a2,
        f[1] / a2,
        f[2] / a2,
        t[0] / (a2 * radius_m),
        t[1] / (a2 * radius_m),
        t[2] / (a2 * radius_m),
    ]
}

/// Gauss–Legendre (node, weight) pairs on [−1, 1], 10 points (digits as tabulated).
#[allow(clippy::excessive_precision)]
const GL10: [(f64, f64); 10] = [
    (-0.973_906_528_517_171_7, 0.066_671_344_308_688_1),
    (-0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (-0.679_409_568_299_024_4, 0.219_086_362_515_982),
    (-0.433_395_394_129_247_2, 0.269_266_719_309_996_4),
    (-0.148_874_338_981_631_2, 0.295_524_224_714_752_9),
    (0.148_874_338_981_631_2, 0.295_524_224_714_752_9),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_4),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_1),
];

/// 5 points.
#[allow(clippy::excessive_precision)]
const GL5: [(f64, f64); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// How the phase φ1 is cut into pieces, each given one 10-point Gauss–Legendre rule.
#[derive(Debug, Clone, Copy)]
pub struct Quadrature {
    /// Widest smooth piece (rad).
    pub max_piece_rad: f64,
    /// First graded cut next to a flow reversal, in units of δ = |u_n|/|v_ξ|.
    pub grade_start: f64,
    /// Growth factor of the graded cuts.
    pub grade_ratio: f64,
    /// Pieces narrower than this (rad) get 5 Gauss–Legendre points instead of 10.
    pub narrow_piece_rad: f64,
}

impl Quadrature {
    /// Measured on five shipped Hess-profile boomerangs over α −5…80°, Ω 0.3…6, with no
    /// inflow and three inflow states: within 9.4e-11 of `FINE` (5.0e-11 on hess-6402;
    /// pieces of 1.6 rad: 4.2e-10). tests/smoothed.rs holds it to 1e-9 without inflow,
    /// 1e-10 with; `boomerang bench` prints its cost.
    pub const DEFAULT: Quadrature = Quadrature {
        max_piece_rad: 1.0,
        grade_start: 1.0,
        grade_ratio: 4.0,
        narrow_piece_rad: 0.3,
    };
    /// For section data: pieces of 0.05 rad, 5 points each. Measured over Hess's mesh
    /// (α −5…45°, Ω 0.5…4) against a 400,000-point rectangle rule: within 5.6e-7 of the
    /// largest component on naca4410-xfoil and 1.3e-6 on azuma-2004, about 1.1 ms per
    /// average. The error falls only as the square of the piece width: the interpolation
    /// in ln Re has kinks in α (`SectionPolar::kink_angles`) that these cuts do not place
    /// (cut there, 10-point pieces of 0.12 rad give 5.0e-7 and 1.1e-6 at the same cost;
    /// docs/modelling.md says why that is not the default yet).
    pub const SECTION: Quadrature = Quadrature {
        max_piece_rad: 0.05,
        ..Quadrature::DEFAULT
    };

    /// The default for these profiles: `SECTION` if any is section data.
    pub fn for_profiles(profiles: &[Profile]) -> &'static Quadrature {
        if profiles.iter().any(|p| matches!(p, Profile::Section(_))) {
            &Quadrature::SECTION
        } else {
            &Quadrature::DEFAULT
        }
    }

    /// A much finer cut, for convergence checks.
    pub const FINE: Quadrature = Quadrature {
        max_piece_rad: 0.05,
        grade_start: 0.25,
        grade_ratio: 1.5,
        narrow_piece_rad: 0.0,
    };
}

/// A phase average's six coefficients and the two in-plane torque coefficients of the
/// sections' own pitching moments (ξ, η), and optionally their derivatives in the inflow
/// state's components (v0, vs, vc) at v = 1.
struct PhaseSums {
    coeffs: [f64; 8],
    d_state: Option<[[f64; 8]; 3]>,
    /// Quadrature nodes summed over the elements (each one kernel evaluation per element,
    /// two with derivatives).
    element_nodes: usize,
}

/// What a balanced average cost: phase averages taken (of them with derivatives, which
/// evaluate the kernel twice at every node) and their element-nodes (an element at one
/// node: one kernel evaluation, two with derivatives). Counts, for `boomerang bench`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AverageWork {
    pub averages: usize,
    pub with_derivatives: usize,
    pub element_nodes: usize,
    /// Element-nodes times the kernel evaluations at each.
    pub kernel_evaluations: usize,
}

impl std::ops::AddAssign for AverageWork {
    fn add_assign(&mut self, o: Self) {
        self.averages += o.averages;
        self.with_derivatives += o.with_derivatives;
        self.element_nodes += o.element_nodes;
        self.kernel_evaluations += o.kernel_evaluations;
    }
}

impl PhaseSums {
    fn coefficients(&self) -> Coeffs {
        [0, 1, 2, 3, 4, 5].map(|k| self.coeffs[k])
    }
}

/// Where an element's integrals are added up.
struct Sums<'a> {
    total: &'a mut [f64; 8],
    d_state: &'a mut [[f64; 8]; 3],
}

/// The step in u_n (m/s at v = 1) of the derivatives' one-sided differences: the
/// Jacobian they give only steers Newton's steps, so 1e-7 of accuracy is plenty.
const NORMAL_FLOW_STEP: f64 = 1e-7;

/// What every average needs of an element and neither the mesh point nor the inflow
/// changes: its four-phase kernel block, its chord angle and its profiles' kink lines.
/// Built once per balance, not once per average (their bits are the same either way).
struct ElementFixed {
    four: Option<ElementAtFour>,
    chord_angle: ChordAngle,
    kink_lines: Vec<KinkLine>,
}

/// A profile's kink at θ = κ − α0 as a line in the flow: u_n = −t·own·u_c (t = tan θ),
/// reached where own·u_c has cos θ's sign (own = −1 for the reversed profile).
#[derive(Debug, Clone, Copy)]
struct KinkLine {
    own: f64,
    tan_theta: f64,
    cos_theta: f64,
}

impl ElementFixed {
    fn of(rotor: &Rotor) -> Vec<ElementFixed> {
        let profiles = &rotor.aero.profiles;
        let mut kinks = Vec::new();
        let lines = |el: &BladeElement, kinks: &mut Vec<f64>| {
            kinks.clear();
            profiles[el.profile].kink_angles(kinks);
            let n_normal = kinks.len();
            profiles[el.reversed_profile].kink_angles(kinks);
            // A profile is read at the angle atan2(−u_n, own·u_c): a polar over the whole
            // circle, a Hess profile on its own side of reversal only.
            let polar = profiles[el.profile].is_polar();
            let mut out = Vec::new();
            for (k, kappa) in kinks.iter().enumerate() {
                let normal_profile = k < n_normal;
                if polar && !normal_profile {
                    continue; // a polar covers reversed flow itself
                }
                let (twist, own) = if normal_profile {
                    (el.zero_lift_rad, 1.0)
                } else {
                    (el.reversed_zero_lift_rad, -1.0)
                };
                let theta = kappa - twist;
                let (t, cos_theta) = (theta.tan(), theta.cos());
                // θ = ±90° is the reversal itself (cut apart); a Hess profile never reads
                // |θ| > 90°.
                if !t.is_finite() || (!polar && cos_theta <= 0.0) {
                    continue;
                }
                out.push(KinkLine {
                    own,
                    tan_theta: t,
                    cos_theta,
                });
            }
            out
        };
        rotor
            .aero
            .elements
            .iter()
            .map(|el| ElementFixed {
                four: ElementAtFour::new(el, profiles),
                chord_angle: ChordAngle::of(&el.chord_dir_body),
                kink_lines: lines(el, &mut kinks),
            })
            .collect()
    }
}

/// The cut points in φ ∈ [0, 2π] of one element: where a coefficient has a kink (its
/// `kink_lines`) and flow reversal (u_c = 0), with graded cuts toward the reversals.
fn element_cuts(
    kink_lines: &[KinkLine],
    flow: &PhaseFlow,
    v_xi: f64,
    quadrature: &Quadrature,
    cuts: &mut Vec<f64>,
) {
    let (chordwise, normal) = (&flow.chordwise, &flow.normal);
    let (b, beta) = (chordwise.c, flow.chord_angle_rad);
    let constant_normal = normal.a == 0.0 && normal.b == 0.0;
    let u_n0 = normal.c;
    cuts.clear();
    cuts.push(0.0);
    cuts.push(2.0 * PI);
    // The phases where u_c = v_ξ cos(φ + β) + b takes the value uc.
    let roots = |uc: f64| -> Option<[f64; 2]> {
        if v_xi.abs() == 0.0 {
            return None;
        }
        let cosv = (uc - b) / v_xi;
        (cosv.abs() <= 1.0).then(|| {
            let x = cosv.acos();
            [
                (x - beta).rem_euclid(2.0 * PI),
                (-x - beta).rem_euclid(2.0 * PI),
            ]
        })
    };
    // Flow reversal (u_c = 0). Next to it the integrand has complex singularities at a
    // distance δ ≈ |u_n|/|v_ξ| from the real axis (where u_c = ±i u_n): grade the cuts
    // geometrically toward each reversal point so Gauss–Legendre stays at round-off.
    // At u_n = 0 (α = 0) the reversal is a plain kink: one cut, no grading.
    if let Some(rs) = roots(0.0) {
        for r in rs {
            let delta = if constant_normal {
                u_n0.abs() / v_xi.abs()
            } else {
                normal.at(r).abs() / v_xi.abs()
            };
            cuts.push(r);
            let mut d = if delta > 0.0 {
                quadrature.grade_start * delta
            } else {
                1.0
            };
            while d < 0.5 {
                cuts.push((r + d).rem_euclid(2.0 * PI));
                cuts.push((r - d).rem_euclid(2.0 * PI));
                d *= quadrature.grade_ratio;
            }
        }
    }
    // Each kink line's crossings: the roots of u_n + own·t·u_c, a sinusoid.
    for line in kink_lines {
        let (own, t, cos_theta) = (line.own, line.tan_theta, line.cos_theta);
        if let Some(rs) = normal.plus(chordwise, own * t).roots() {
            let reached = |r: &f64| own * chordwise.at(*r) * cos_theta > 0.0;
            cuts.extend(rs.into_iter().filter(reached));
        }
    }
    cuts.sort_by(f64::total_cmp);
}

/// The motion of the phase average, in the (ξ, η, ζ) frame.
struct Frame {
    v_xi: f64,
    v_zeta: f64,
    omega_body: Vector3<f64>,
    /// The inflow field in the frame (it turns under the body).
    field: Option<InflowField>,
    reversed_load: ReversedLoad,
    /// With derivatives: the fields of unit v0, vs, vc in the frame.
    d_fields: Option<[InflowField; 3]>,
}

impl Frame {
    /// The kernel's conditions without the inflow (which turns with the phase).
    fn conditions(&self) -> Conditions {
        Conditions {
            inflow: None,
            reversed_load: self.reversed_load,
            reynolds_scale: crate::TABLE_REYNOLDS_SPEED_M_S * crate::RHO_AIR_KG_M3,
        }
    }
}

/// Adds ∫ (element force, torque in the frame) dφ to `sums`, Gauss–Legendre on the
/// smooth pieces between an element's cuts (`nodes`): the nodes four at a time where the element packs
/// (`four`), else one by one with the scalar kernel. With the frame's `d_fields`, also
/// the integrals' derivatives in the inflow state: the kernel's ∂/∂u_n at each node
/// (a one-sided difference) times the node's ∂u_n/∂state (the inflow is linear).
fn integrate_element(
    el: &BladeElement,
    profiles: &[Profile],
    four: Option<&ElementAtFour>,
    nodes: &[(f64, f64)],
    frame: &Frame,
    sums: Sums,
) {
    if let Some(four) = four {
        return integrate_four(four, el, profiles, nodes, frame, sums);
    }
    let (v_xi, v_zeta) = (frame.v_xi, frame.v_zeta);
    let turned = |f: &InflowField, cos_p: f64, sin_p: f64| InflowField {
        v0_m_s: f.v0_m_s,
        // Frame → body: the gradient turned by −φ1 about ζ.
        gradient_per_s: Vector3::new(
            f.gradient_per_s.x * cos_p + f.gradient_per_s.y * sin_p,
            -f.gradient_per_s.x * sin_p + f.gradient_per_s.y * cos_p,
            f.gradient_per_s.z,
        ),
    };
    for &(phase, s) in nodes.iter() {
        let (sin_p, cos_p) = phase.sin_cos();
        // Frame → body is a rotation by −φ1 about ζ.
        let vel_body = Vector3::new(v_xi * cos_p, -v_xi * sin_p, v_zeta);
        let inflow = frame.field.map(|f| turned(&f, cos_p, sin_p));
        let wrench_at = |inflow: Option<InflowField>| {
            let conditions = Conditions {
                inflow,
                ..frame.conditions()
            };
            let wr =
                element_wrench_in(el, profiles, &vel_body, &frame.omega_body, 1.0, &conditions);
            let (f, t, p) = (wr.force_n, wr.torque_nm, wr.section_torque_nm);
            [
                s * (cos_p * f.x - sin_p * f.y),
                s * (sin_p * f.x + cos_p * f.y),
                s * f.z,
                s * (cos_p * t.x - sin_p * t.y),
                s * (sin_p * t.x + cos_p * t.y),
                s * t.z,
                s * (cos_p * p.x - sin_p * p.y),
                s * (sin_p * p.x + cos_p * p.y),
            ]
        };
        let w = wrench_at(inflow);
        for (t, x) in sums.total.iter_mut().zip(w) {
            *t += x;
        }
        let Some(d_fields) = &frame.d_fields else {
            continue;
        };
        let mut up = inflow.unwrap_or_default();
        up.v0_m_s += NORMAL_FLOW_STEP;
        let w_up = wrench_at(Some(up));
        for (i, f) in d_fields.iter().enumerate() {
            let du_n = turned(f, cos_p, sin_p).at(&el.pos_body_m);
            for k in 0..8 {
                sums.d_state[i][k] += du_n * (w_up[k] - w[k]) / NORMAL_FLOW_STEP;
            }
        }
    }
}

/// The (phase, weight) nodes of Gauss–Legendre on the pieces between `cuts`.
fn quadrature_nodes(cuts: &[f64], quadrature: &Quadrature, nodes: &mut Vec<(f64, f64)>) {
    nodes.clear();
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        if hi - lo < 1e-15 {
            continue;
        }
        // Between kinks the integrand is analytic; split wide pieces so each is at
        // most `max_piece_rad` (Gauss–Legendre's error falls geometrically with it).
        let n_sub = ((hi - lo) / quadrature.max_piece_rad).ceil().max(1.0) as usize;
        let width = (hi - lo) / n_sub as f64;
        // Narrow pieces (between close kinks) need fewer nodes for the same error.
        let rule: &[(f64, f64)] = if width < quadrature.narrow_piece_rad {
            &GL5
        } else {
            &GL10
        };
        let half = 0.5 * width;
        for sub in 0..n_sub {
            let mid = lo + width * (sub as f64 + 0.5);
            nodes.extend(rule.iter().map(|&(x, wt)| (mid + half * x, wt * half)));
        }
    }
}

/// [`integrate_four_on`] on the kernel's path: portable, or compiled again for AVX (the
/// same bits, `aero::kernel_path`).
fn integrate_four(
    four: &ElementAtFour,
    el: &BladeElement,
    profiles: &[Profile],
    nodes: &[(f64, f64)],
    frame: &Frame,
    sums: Sums,
) {
    #[cfg(target_arch = "x86_64")]
    if kernel_path::current() == KernelPath::Avx {
        // SAFETY: `current` is AVX only where the CPU has it (`kernel_path`).
        return unsafe { integrate_four_avx(four, el, profiles, nodes, frame, sums) };
    }
    integrate_four_on::<f64x4>(four, el, profiles, nodes, frame, sums)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn integrate_four_avx(
    four: &ElementAtFour,
    el: &BladeElement,
    profiles: &[Profile],
    nodes: &[(f64, f64)],
    frame: &Frame,
    sums: Sums,
) {
    integrate_four_on::<crate::aero::lanes::Avx4>(four, el, profiles, nodes, frame, sums)
}

/// [`integrate_element`]'s sums four nodes at a time (padding nodes weigh nothing).
#[inline(always)]
fn integrate_four_on<L: Lanes>(
    four: &ElementAtFour,
    el: &BladeElement,
    profiles: &[Profile],
    nodes: &[(f64, f64)],
    frame: &Frame,
    sums: Sums,
) {
    let conditions = frame.conditions();
    let (v_xi, v_zeta) = (L::splat(frame.v_xi), L::splat(frame.v_zeta));
    let pos = el.pos_body_m.map(L::splat);
    let mut total = [L::zero(); 8];
    let mut d_state = [[L::zero(); 8]; 3];
    for chunk in nodes.chunks(4) {
        let (mut phase, mut weight) = ([0.0; 4], [0.0; 4]);
        for (k, &(p, s)) in chunk.iter().enumerate() {
            (phase[k], weight[k]) = (p, s);
        }
        // `wide`'s sine and cosine on either path (their integer steps need no AVX).
        let (sin_p, cos_p) = crate::aero::sin_cos_four(f64x4::new(phase));
        let (sin_p, cos_p) = (L::from_wide(sin_p), L::from_wide(cos_p));
        let s = L::from_wide(f64x4::new(weight));
        // Frame → body is a rotation by −φ1 about ζ; so is the inflow's gradient.
        let vel_body = Vector3::new(v_xi * cos_p, -v_xi * sin_p, v_zeta);
        let turned = |f: &InflowField| {
            let g = f.gradient_per_s.map(L::splat);
            (
                L::splat(f.v0_m_s),
                Vector3::new(g.x * cos_p + g.y * sin_p, -g.x * sin_p + g.y * cos_p, g.z),
            )
        };
        let inflow = frame.field.as_ref().map(turned);
        let in_frame = |inflow: Option<&(L, Vector3<L>)>| {
            let l = four.loads(
                profiles,
                &vel_body,
                &frame.omega_body,
                1.0,
                &conditions,
                inflow,
            );
            weighted_in_frame(&l, s, cos_p, sin_p)
        };
        let w = in_frame(inflow.as_ref());
        for (t, x) in total.iter_mut().zip(w) {
            *t += x;
        }
        let Some(d_fields) = &frame.d_fields else {
            continue;
        };
        let (v0, g) = inflow.unwrap_or((L::zero(), Vector3::repeat(L::zero())));
        let w_up = in_frame(Some(&(v0 + L::splat(NORMAL_FLOW_STEP), g)));
        for (i, f) in d_fields.iter().enumerate() {
            let (dv0, dg) = turned(f);
            let du_n = dv0 + dg.x * pos.x + dg.y * pos.y + dg.z * pos.z;
            for k in 0..8 {
                d_state[i][k] += du_n * (w_up[k] - w[k]) / L::splat(NORMAL_FLOW_STEP);
            }
        }
    }
    for (t, x) in sums.total.iter_mut().zip(total) {
        *t += lane_sum(x);
    }
    for (d, x) in sums.d_state.iter_mut().zip(d_state) {
        for (t, y) in d.iter_mut().zip(x) {
            *t += lane_sum(y);
        }
    }
}

/// An element's loads at four phases turned into the frame and weighted: force, torque,
/// section torque (x, y). A function, not a closure, so that it always inlines (the AVX
/// build's intrinsics would otherwise be calls).
#[inline(always)]
fn weighted_in_frame<L: Lanes>(l: &LaneLoads<L>, s: L, cos_p: L, sin_p: L) -> [L; 8] {
    #[inline(always)]
    fn to_frame<L: Lanes>(a: [L; 3], s: L, cos_p: L, sin_p: L) -> [L; 3] {
        [
            s * (cos_p * a[0] - sin_p * a[1]),
            s * (sin_p * a[0] + cos_p * a[1]),
            s * a[2],
        ]
    }
    let [f, t, p] = [
        to_frame(l.force, s, cos_p, sin_p),
        to_frame(l.torque, s, cos_p, sin_p),
        to_frame([l.section[0], l.section[1], L::zero()], s, cos_p, sin_p),
    ];
    [f[0], f[1], f[2], t[0], t[1], t[2], p[0], p[1]]
}

/// Step of the central differences in p̂, q̂ for the rate derivatives (the rates of a
/// flight are a few hundredths; the average is smooth in them).
pub const RATE_STEP: f64 = 0.005;

/// The blade-element wrench (force, torque) averaged by the rectangle rule over `n` equal
/// spin phases, in a frame whose z axis is the spin axis: the body moves through the air
/// at `v_frame`, spins at `spin_rad_s` about z, and turns with the frame at `rate_frame`
/// (zero: the frame rates neglected, as in Hess (4.3)). Pure.
pub fn rectangle_phase_average(
    aero: &AeroModel,
    v_frame: &Vector3<f64>,
    rate_frame: &Vector3<f64>,
    spin_rad_s: f64,
    rho_kg_m3: f64,
    conditions: &Conditions,
    n: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
    for k in 0..n {
        let rot =
            Rotation3::from_axis_angle(&Vector3::z_axis(), 2.0 * PI * (k as f64 + 0.5) / n as f64);
        let omega_body = rot.inverse() * rate_frame + Vector3::new(0.0, 0.0, spin_rad_s);
        let w = crate::aero::blade_element_wrench_in(
            aero,
            &(rot.inverse() * v_frame),
            &omega_body,
            rho_kg_m3,
            conditions,
        );
        force += rot * w.force_n / n as f64;
        torque += rot * w.torque_nm / n as f64;
    }
    (force, torque)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The phase average's derivatives in the inflow state (the kernel differentiated at
    /// the nodes) are the central differences of the average itself: Hess profiles packed
    /// four wide, section data, and a model that mixes them (the scalar loop).
    #[test]
    fn the_averages_derivatives_in_the_inflow_are_its_differences() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
        let hess = Boomerang::load(&root.join("hess-6402.toml")).unwrap();
        let section = Boomerang::load(&root.join("naca4410-xfoil.toml")).unwrap();
        let mut mixed = hess.clone();
        mixed.aero.profiles.push(section.aero.profiles[0].clone());
        let polar = mixed.aero.profiles.len() - 1;
        for e in mixed.aero.elements.iter_mut().filter(|e| e.arm == 0) {
            e.reversed_profile = polar;
        }
        assert!(ElementAtFour::new(&mixed.aero.elements[0], &mixed.aero.profiles).is_none());
        let state = InflowState::from_array([0.05, 0.01, -0.02]);
        // Measured worst, relative to the largest derivative: 1.2e-7 on Hess's profiles,
        // 8.9e-5 with section data, whose C¹ interpolant differentiates into a C⁰
        // integrand that the nodes integrate less well (the Jacobian only steers Newton).
        for (name, b, bound) in [
            ("hess", &hess, 1e-6),
            ("section", &section, 3e-4),
            ("mixed", &mixed, 3e-4),
        ] {
            let q = Quadrature::for_profiles(&b.aero.profiles);
            for (alpha_deg, spin) in [(5.0, 1.5), (20.0, 0.6), (-3.0, 3.0)] {
                let rotor = Rotor {
                    spin_sign: 1.0,
                    ..Rotor::of(b)
                };
                let point = MeshPoint {
                    reduced_spin: spin,
                    alpha_rad: f64::to_radians(alpha_deg),
                };
                let at = |s: &InflowState, derivatives: bool| {
                    PhaseAverage {
                        quadrature: q,
                        reversed_load: ReversedLoad::Upstream,
                        inflow: Some(s),
                        rate_hat: [0.0; 2],
                    }
                    .sums(
                        &rotor,
                        &ElementFixed::of(&rotor),
                        point,
                        derivatives,
                    )
                };
                let d = at(&state, true).d_state.unwrap();
                let h = 1e-5;
                for i in 0..3 {
                    let moved = |sign: f64| {
                        let mut a = state.to_array();
                        a[i] += sign * h;
                        at(&InflowState::from_array(a), false).coeffs
                    };
                    let (up, down) = (moved(1.0), moved(-1.0));
                    let scale = d[i].iter().map(|x| x.abs()).fold(1e-6, f64::max);
                    for k in 0..8 {
                        let diff = (up[k] - down[k]) / (2.0 * h);
                        assert!(
                            (d[i][k] - diff).abs() <= bound * scale,
                            "{name} α {alpha_deg}° Ω {spin}: ∂c{k}/∂state{i} {} against {diff}",
                            d[i][k]
                        );
                    }
                }
            }
        }
    }
}
