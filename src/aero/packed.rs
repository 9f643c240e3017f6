//! The blade-element sum four elements at a time (`wide::f64x4`): the same physics as the
//! scalar kernel, for Hess profiles without branches (flow reversal and stall are lane
//! selects), for polar tables with a lookup per lane. A model that mixes the two keeps the
//! scalar loop. Tested equal to the scalar kernel (module tests).

use super::flow::chord_normal;
use super::kernel::blade_element_wrench_in;
use super::kernel::Conditions;
use super::kernel_path::{self, KernelPath};
use super::lane_trig;
#[cfg(target_arch = "x86_64")]
use super::lanes::Avx4;
use super::lanes::{lane_sum, Lanes};
use super::wrench::Wrench;
use crate::model::boomerang::{AeroModel, BladeElement};
use crate::model::profile::HessProfile;
use crate::model::settings::ReversedLoad;
use crate::model::Profile;
use nalgebra::Vector3;
use wide::f64x4;

/// One Hess profile's parameters, four elements wide.
#[derive(Debug, Clone, Copy)]
struct HessLanes {
    zero_lift_rad: f64x4,
    lift_slope_per_rad: f64x4,
    cl1: f64x4,
    cl2: f64x4,
    /// Effective angles where the drag starts to rise (CL3/slope, CL4/slope).
    alpha3_rad: f64x4,
    alpha4_rad: f64x4,
    cd_min: f64x4,
    drag_slope_per_rad: f64x4,
}

/// Four blade elements as structure of arrays.
#[derive(Debug, Clone, Copy)]
struct ElementLanes {
    pos: [f64x4; 3],
    chord_dir: [f64x4; 3],
    /// The span direction, times 1 where the dynamic pressure takes the spanwise flow
    /// too, else 0 (then w² = q²).
    span_in_q: [f64x4; 3],
    /// ½ chord × span; 0 in padding lanes.
    half_area_m2: f64x4,
    /// ½ chord: how far the reversed-flow load point lies behind the element point (0 for
    /// section data, which carry their C_m instead).
    half_chord_m: f64x4,
    chord_m: f64x4,
    /// All bits set in the lanes that hold an element, 0 in padding lanes.
    real_lane: f64x4,
    normal: HessLanes,
    reversed: HessLanes,
}

/// The blade elements compiled for speed: the same physics as [`blade_element_wrench_in`]
/// evaluated four elements at a time, for Hess profiles without branches (flow reversal
/// and stall are lane selects), for polar tables with a lookup per lane. A model that
/// mixes the two keeps the scalar loop.
#[derive(Debug, Clone)]
pub struct PackedAero(Packing);

#[derive(Debug, Clone)]
enum Packing {
    Hess(Vec<ElementLanes>),
    /// Every element on a polar table: the geometry packed, the table looked up per lane.
    Polar {
        blocks: Vec<ElementLanes>,
        /// Each lane's profile, an index into `profiles`.
        tables: Vec<[Option<usize>; 4]>,
        profiles: Vec<Profile>,
        /// Some element moves its load in reversed flow (a polar without C_m): with the
        /// upstream load point its torque jumps at u_c = 0.
        moves_load: bool,
    },
    /// A mix of Hess profiles and polars.
    Scalar(AeroModel),
}

/// Which elements have reversed flow (trailing edge first): lane masks, four per block.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowModes(Vec<f64x4>);

#[inline(always)]
fn splat3<L: Lanes>(v: &Vector3<f64>, w: &Vector3<f64>) -> (Vector3<L>, Vector3<L>) {
    (v.map(L::splat), w.map(L::splat))
}

/// Three stored lanes in the kernel's lane type.
#[inline(always)]
fn load3<L: Lanes>(a: &[f64x4; 3]) -> [L; 3] {
    a.map(L::from_wide)
}

/// (u_c, u_n) for four elements (without inflow).
#[inline(always)]
fn lane_flow<L: Lanes>(b: &ElementLanes, v: &Vector3<L>, w: &Vector3<L>) -> (L, L) {
    chord_normal(
        &load3(&b.pos),
        &load3(&b.chord_dir),
        &[v.x, v.y, v.z],
        &[w.x, w.y, w.z],
    )
}

/// (v + ω × r)·ŝ for four elements where the dynamic pressure takes it, else 0.
#[inline(always)]
fn spanwise_flow<L: Lanes>(b: &ElementLanes, v: &Vector3<L>, w: &Vector3<L>) -> L {
    let [rx, ry, rz] = load3::<L>(&b.pos);
    let [sx, sy, sz] = load3::<L>(&b.span_in_q);
    let ux = v.x + w.y * rz - w.z * ry;
    let uy = v.y + w.z * rx - w.x * rz;
    let uz = v.z + w.x * ry - w.y * rx;
    ux * sx + uy * sy + uz * sz
}

/// u_c = (v + ω × r)·ĉ for four elements.
#[inline(always)]
fn chordwise_flow(b: &ElementLanes, v: &Vector3<f64x4>, w: &Vector3<f64x4>) -> f64x4 {
    lane_flow(b, v, w).0
}

impl PackedAero {
    pub fn new(aero: &AeroModel) -> Self {
        let hess = |i: usize| match &aero.profiles[i] {
            Profile::Hess(p) => Some(p.clone()),
            Profile::Polar(_) | Profile::Section(_) => None,
        };
        let all_hess = aero
            .elements
            .iter()
            .all(|e| hess(e.profile).is_some() && hess(e.reversed_profile).is_some());
        let all_polar = aero
            .elements
            .iter()
            .all(|e| aero.profiles[e.profile].is_polar());
        if !all_hess && !all_polar {
            return PackedAero(Packing::Scalar(aero.clone()));
        }
        let blocks = aero
            .elements
            .chunks(4)
            .map(|c| element_lanes(&aero.profiles, c))
            .collect();
        if all_hess {
            return PackedAero(Packing::Hess(blocks));
        }
        let tables = aero
            .elements
            .chunks(4)
            .map(|c| {
                let mut t: [Option<usize>; 4] = Default::default();
                for (k, e) in c.iter().enumerate() {
                    t[k] = Some(e.profile);
                }
                t
            })
            .collect();
        let moves_load = aero
            .elements
            .iter()
            .any(|e| !aero.profiles[e.profile].carries_moment());
        PackedAero(Packing::Polar {
            blocks,
            tables,
            profiles: aero.profiles.clone(),
            moves_load,
        })
    }

    /// Total force and torque (about the c.m.), body coordinates; as
    /// [`blade_element_wrench_in`] under `conditions`.
    #[inline]
    pub fn wrench(
        &self,
        vel_air_body_m_s: &Vector3<f64>,
        omega_body_rad_s: &Vector3<f64>,
        rho_kg_m3: f64,
        conditions: &Conditions,
    ) -> Wrench {
        kernel(
            self,
            vel_air_body_m_s,
            omega_body_rad_s,
            rho_kg_m3,
            conditions,
            None,
        )
    }

    /// The same sum with each element's side of flow reversal held at `modes` instead of
    /// read from the sign of its chordwise flow u_c. Past u_c = 0 an element then keeps its
    /// profile, smoothly continued (α* beyond ±90°), and its load point: integrated this
    /// way, a step has a smooth right-hand side, and the integrator cuts it where u_c
    /// changes sign.
    #[inline]
    pub fn wrench_in_modes(
        &self,
        vel_air_body_m_s: &Vector3<f64>,
        omega_body_rad_s: &Vector3<f64>,
        rho_kg_m3: f64,
        conditions: &Conditions,
        modes: &FlowModes,
    ) -> Wrench {
        kernel(
            self,
            vel_air_body_m_s,
            omega_body_rad_s,
            rho_kg_m3,
            conditions,
            Some(modes),
        )
    }

    /// Each element's side of flow reversal at this motion; `None` where nothing jumps at
    /// u_c = 0: polar tables (their α runs round the whole circle) with the load kept at
    /// the leading-edge quarter chord or carrying their own C_m, and mixed models (the
    /// scalar loop).
    pub fn flow_modes(
        &self,
        vel_air_body_m_s: &Vector3<f64>,
        omega_body_rad_s: &Vector3<f64>,
        reversed_load: ReversedLoad,
    ) -> Option<FlowModes> {
        let blocks = match &self.0 {
            Packing::Hess(blocks) => blocks,
            Packing::Polar {
                blocks,
                moves_load: true,
                ..
            } if reversed_load == ReversedLoad::Upstream => blocks,
            _ => return None,
        };
        let (v, w) = splat3(vel_air_body_m_s, omega_body_rad_s);
        Some(FlowModes(
            blocks
                .iter()
                .map(|b| chordwise_flow(b, &v, &w).simd_lt(f64x4::ZERO))
                .collect(),
        ))
    }

    /// Calls `f(element)` for every element whose flow side at this motion is not the one
    /// in `modes` (u_c changed sign since).
    pub fn for_each_switched(
        &self,
        modes: &FlowModes,
        vel_air_body_m_s: &Vector3<f64>,
        omega_body_rad_s: &Vector3<f64>,
        mut f: impl FnMut(usize),
    ) {
        let (Packing::Hess(blocks) | Packing::Polar { blocks, .. }) = &self.0 else {
            return;
        };
        let (v, w) = splat3(vel_air_body_m_s, omega_body_rad_s);
        for (i, (b, m)) in blocks.iter().zip(&modes.0).enumerate() {
            let now = chordwise_flow(b, &v, &w).simd_lt(f64x4::ZERO);
            let differs = (now ^ *m) & b.real_lane;
            if differs.any() {
                for (lane, d) in differs.to_array().iter().enumerate() {
                    if d.to_bits() != 0 {
                        f(4 * i + lane);
                    }
                }
            }
        }
    }

    /// The chordwise flow u_c of one element (the switching function of its reversal).
    pub fn element_chordwise_flow(
        &self,
        element: usize,
        vel_air_body_m_s: &Vector3<f64>,
        omega_body_rad_s: &Vector3<f64>,
    ) -> f64 {
        match &self.0 {
            Packing::Hess(blocks) | Packing::Polar { blocks, .. } => {
                let (v, w) = splat3(vel_air_body_m_s, omega_body_rad_s);
                chordwise_flow(&blocks[element / 4], &v, &w).to_array()[element % 4]
            }
            Packing::Scalar(aero) => {
                let el = &aero.elements[element];
                chord_normal(
                    &el.pos_body_m.into(),
                    &el.chord_dir_body.into(),
                    &(*vel_air_body_m_s).into(),
                    &(*omega_body_rad_s).into(),
                )
                .0
            }
        }
    }

    /// Put `element` on the other side of flow reversal.
    pub fn flip(modes: &mut FlowModes, element: usize) {
        let m = &mut modes.0[element / 4];
        let mut a = m.to_array();
        a[element % 4] = f64::from_bits(!a[element % 4].to_bits());
        *m = f64x4::new(a);
    }
}

/// The four-wide sum (see [`PackedAero::wrench_in_modes`]), or the scalar loop for a mix.
#[inline(always)]
fn kernel_body<L: Lanes>(
    p: &PackedAero,
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
    conditions: &Conditions,
    modes: Option<&FlowModes>,
) -> Wrench {
    let (v, w) = (vel_air_body_m_s, omega_body_rad_s);
    match &p.0 {
        Packing::Scalar(aero) => blade_element_wrench_in(aero, v, w, rho_kg_m3, conditions),
        Packing::Hess(blocks) => {
            sum_blocks::<L>(blocks, v, w, rho_kg_m3, conditions, modes, &HessProfiles)
        }
        Packing::Polar {
            blocks,
            tables,
            profiles,
            ..
        } => {
            let polar = PolarTables {
                tables,
                profiles,
                reynolds_per_speed: conditions.reynolds_scale * rho_kg_m3 / crate::MU_AIR_PA_S,
            };
            sum_blocks::<L>(blocks, v, w, rho_kg_m3, conditions, modes, &polar)
        }
    }
}

/// [`kernel_body`] on the kernel's path: portable, or compiled again for AVX (the same
/// bits, `kernel_path`).
#[inline]
fn kernel(
    p: &PackedAero,
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
    conditions: &Conditions,
    modes: Option<&FlowModes>,
) -> Wrench {
    let (v, w, rho) = (vel_air_body_m_s, omega_body_rad_s, rho_kg_m3);
    #[cfg(target_arch = "x86_64")]
    if kernel_path::current() == KernelPath::Avx {
        // SAFETY: `current` is AVX only where the CPU has it (`kernel_path`).
        return unsafe { kernel_avx(p, v, w, rho, conditions, modes) };
    }
    kernel_body::<f64x4>(p, v, w, rho, conditions, modes)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn kernel_avx(
    p: &PackedAero,
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
    conditions: &Conditions,
    modes: Option<&FlowModes>,
) -> Wrench {
    let (v, w, rho) = (vel_air_body_m_s, omega_body_rad_s, rho_kg_m3);
    kernel_body::<Avx4>(p, v, w, rho, conditions, modes)
}

/// Up to four elements as lanes (padding lanes: no area, a harmless profile).
fn element_lanes(profiles: &[Profile], c: &[BladeElement]) -> ElementLanes {
    let hess = |i: usize| match &profiles[i] {
        Profile::Hess(p) => Some(p.clone()),
        Profile::Polar(_) | Profile::Section(_) => None,
    };
    let lanes = |f: &dyn Fn(&BladeElement) -> f64, chunk: &[BladeElement], pad: f64| {
        let mut a = [pad; 4];
        for (k, e) in chunk.iter().enumerate() {
            a[k] = f(e);
        }
        f64x4::new(a)
    };
    let profile_lanes = |chunk: &[BladeElement], reversed: bool| {
        // Polar elements get placeholder Hess lanes (only zero_lift_rad is read).
        let p = |e: &BladeElement| {
            hess(if reversed {
                e.reversed_profile
            } else {
                e.profile
            })
            .unwrap_or(HessProfile {
                lift_slope_per_rad: 1.0,
                cl1: -1.0,
                cl2: 1.0,
                cl3: 0.0,
                cl4: 0.0,
                cd_min: 0.0,
                drag_slope_per_rad: 0.0,
            })
        };
        // Padding lanes get a harmless profile (slope 1); their area is 0.
        HessLanes {
            zero_lift_rad: lanes(
                &|e| {
                    if reversed {
                        e.reversed_zero_lift_rad
                    } else {
                        e.zero_lift_rad
                    }
                },
                chunk,
                0.0,
            ),
            lift_slope_per_rad: lanes(&|e| p(e).lift_slope_per_rad, chunk, 1.0),
            cl1: lanes(&|e| p(e).cl1, chunk, -1.0),
            cl2: lanes(&|e| p(e).cl2, chunk, 1.0),
            alpha3_rad: lanes(&|e| p(e).cl3 / p(e).lift_slope_per_rad, chunk, 0.0),
            alpha4_rad: lanes(&|e| p(e).cl4 / p(e).lift_slope_per_rad, chunk, 0.0),
            cd_min: lanes(&|e| p(e).cd_min, chunk, 0.0),
            drag_slope_per_rad: lanes(&|e| p(e).drag_slope_per_rad, chunk, 0.0),
        }
    };
    ElementLanes {
        pos: [
            lanes(&|e| e.pos_body_m.x, c, 0.0),
            lanes(&|e| e.pos_body_m.y, c, 0.0),
            lanes(&|e| e.pos_body_m.z, c, 0.0),
        ],
        chord_dir: [
            lanes(&|e| e.chord_dir_body.x, c, 1.0),
            lanes(&|e| e.chord_dir_body.y, c, 0.0),
            lanes(&|e| e.chord_dir_body.z, c, 0.0),
        ],
        span_in_q: [0, 1, 2].map(|k| {
            lanes(
                &|e| {
                    if e.spanwise_in_dynamic_pressure {
                        e.span_dir_body[k]
                    } else {
                        0.0
                    }
                },
                c,
                0.0,
            )
        }),
        half_area_m2: lanes(&|e| 0.5 * e.chord_m * e.span_m, c, 0.0),
        half_chord_m: lanes(
            &|e| {
                if profiles[e.profile].carries_moment() {
                    0.0
                } else {
                    0.5 * e.chord_m
                }
            },
            c,
            0.0,
        ),
        chord_m: lanes(&|e| e.chord_m, c, 0.0),
        real_lane: lanes(&|_| f64::from_bits(u64::MAX), c, 0.0),
        normal: profile_lanes(c, false),
        reversed: profile_lanes(c, true),
    }
}

/// Polar-table coefficients (C_L, C_D, C_m) for four lanes, lane k on `tables[k]`
/// (none: zeros). The polar covers the whole circle: α from the signed u_c.
#[inline(always)]
fn polar_coefficients<L: Lanes>(
    b: &ElementLanes,
    tables: &[Option<usize>; 4],
    profiles: &[Profile],
    reynolds_per_speed: f64,
    u_c: L,
    u_n: L,
    q: L,
) -> (L, L, L) {
    let alpha_e = lane_trig::atan2(-u_n, u_c + L::zero()) + L::from_wide(b.normal.zero_lift_rad);
    let re = q * L::from_wide(b.chord_m) * L::splat(reynolds_per_speed);
    let (a, re) = (alpha_e.to_array(), re.to_array());
    let (mut cl, mut cd, mut cm) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    for (k, t) in tables.iter().enumerate() {
        if let Some(t) = t {
            (cl[k], cd[k], cm[k]) = profiles[*t].coefficients_at(a[k], re[k]);
        }
    }
    let lanes = |a: [f64; 4]| L::from_wide(f64x4::new(a));
    (lanes(cl), lanes(cd), lanes(cm))
}

/// One blade element in all four lanes: the element at four motions at once (the tables'
/// phase average evaluates four phases of a revolution together). The same physics as
/// [`element_wrench_in`](super::element_wrench_in) (tested equal in the module tests).
#[derive(Debug, Clone)]
pub struct ElementAtFour {
    block: ElementLanes,
    /// The element's polar table (None: Hess profiles on both sides of flow reversal).
    polar: Option<usize>,
}

impl ElementAtFour {
    /// `None` for an element on a Hess profile with a polar for reversed flow (the scalar
    /// kernel's case).
    pub fn new(el: &BladeElement, profiles: &[Profile]) -> Option<Self> {
        let polar = profiles[el.profile].is_polar();
        if !polar && profiles[el.reversed_profile].is_polar() {
            return None;
        }
        let four = [el.clone(), el.clone(), el.clone(), el.clone()];
        Some(ElementAtFour {
            block: element_lanes(profiles, &four),
            polar: polar.then_some(el.profile),
        })
    }

    /// The element's loads at four motions (lane velocities `vel_air_body_m_s`, one spin
    /// `omega_body_rad_s`) under `conditions`, with the inflow (v0, gradient) of each lane
    /// in place of `conditions.inflow`.
    #[inline(always)]
    pub fn loads<L: Lanes>(
        &self,
        profiles: &[Profile],
        vel_air_body_m_s: &Vector3<L>,
        omega_body_rad_s: &Vector3<f64>,
        rho_kg_m3: f64,
        conditions: &Conditions,
        inflow: Option<&(L, Vector3<L>)>,
    ) -> LaneLoads<L> {
        let w = omega_body_rad_s.map(L::splat);
        let upstream = conditions.reversed_load == ReversedLoad::Upstream;
        let (v, block) = (vel_air_body_m_s, &self.block);
        match self.polar {
            None => block_loads(
                block,
                v,
                &w,
                rho_kg_m3,
                upstream,
                inflow,
                None,
                &HessProfiles,
                0,
            ),
            Some(t) => {
                let polar = PolarTables {
                    tables: &[[Some(t); 4]],
                    profiles,
                    reynolds_per_speed: conditions.reynolds_scale * rho_kg_m3 / crate::MU_AIR_PA_S,
                };
                block_loads(block, v, &w, rho_kg_m3, upstream, inflow, None, &polar, 0)
            }
        }
    }
}

/// Block `i`'s coefficients (C_L with the sign of the lift direction, C_D, C_m) at its
/// flow. A trait, not a closure, so that it always inlines: a closure left out of line
/// would run without AVX inside the AVX build, its intrinsics as calls.
trait Coefficients {
    #[allow(clippy::too_many_arguments)]
    fn at<L: Lanes>(&self, i: usize, b: &ElementLanes, rev: L, u_c: L, u_n: L, q: L) -> (L, L, L);
}

/// Hess's profiles on both sides of flow reversal.
struct HessProfiles;

impl Coefficients for HessProfiles {
    #[inline(always)]
    fn at<L: Lanes>(&self, _: usize, b: &ElementLanes, rev: L, u_c: L, u_n: L, _: L) -> (L, L, L) {
        let (cl, cd) = hess_coefficients(b, rev, u_c, u_n);
        (cl, cd, L::zero())
    }
}

/// Polar tables, block i's lanes on `tables[i]`.
struct PolarTables<'a> {
    tables: &'a [[Option<usize>; 4]],
    profiles: &'a [Profile],
    reynolds_per_speed: f64,
}

impl Coefficients for PolarTables<'_> {
    #[inline(always)]
    fn at<L: Lanes>(&self, i: usize, b: &ElementLanes, _: L, u_c: L, u_n: L, q: L) -> (L, L, L) {
        let t = &self.tables[i];
        polar_coefficients(b, t, self.profiles, self.reynolds_per_speed, u_c, u_n, q)
    }
}

/// Hess's profile (9.4)/(9.5) for four elements, each on its side of flow reversal:
/// (C_L with the sign of the lift direction, C_D).
#[inline(always)]
fn hess_coefficients<L: Lanes>(b: &ElementLanes, reversed: L, u_c: L, u_n: L) -> (L, L) {
    let pick_l = |n: L, r: L| reversed.select(r, n);
    let pick = |n: f64x4, r: f64x4| pick_l(L::from_wide(n), L::from_wide(r));
    let (nl, rl) = (&b.normal, &b.reversed);
    // |u_c| on the element's own side; + 0 turns −0 into +0 for atan2.
    let u_c_own = pick_l(u_c, -u_c) + L::zero();
    let alpha_star = lane_trig::atan2(-u_n, u_c_own);
    let alpha_e = alpha_star + pick(nl.zero_lift_rad, rl.zero_lift_rad);
    let cl = (alpha_e * pick(nl.lift_slope_per_rad, rl.lift_slope_per_rad))
        .max(pick(nl.cl1, rl.cl1))
        .min(pick(nl.cl2, rl.cl2));
    let excess = (alpha_e - pick(nl.alpha4_rad, rl.alpha4_rad))
        .max(pick(nl.alpha3_rad, rl.alpha3_rad) - alpha_e)
        .max(L::zero());
    let cd =
        pick(nl.cd_min, rl.cd_min) + pick(nl.drag_slope_per_rad, rl.drag_slope_per_rad) * excess;
    // The lift direction turns with the flow: reversed flow lifts the other way round.
    (pick_l(cl, -cl), cd)
}

/// Four elements' force, torque and section torque, each lane on its own: lanes are four
/// elements at one motion (`sum_blocks`) or one element at four phases (the tables).
#[derive(Debug, Clone, Copy)]
pub struct LaneLoads<L = f64x4> {
    pub force: [L; 3],
    pub torque: [L; 3],
    pub section: [L; 2],
}

/// The loads of one block at lane velocities `v`, `w` with an inflow (v0, gradient) per
/// lane: its reversed lanes `held` (flow modes), or where None from the sign of u_c; its
/// coefficients from `coefficients` as block `i`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn block_loads<L: Lanes>(
    b: &ElementLanes,
    v: &Vector3<L>,
    w: &Vector3<L>,
    rho_kg_m3: f64,
    upstream: bool,
    inflow: Option<&(L, Vector3<L>)>,
    held: Option<f64x4>,
    coefficients: &impl Coefficients,
    i: usize,
) -> LaneLoads<L> {
    let zero = L::zero();
    let [mut rx, mut ry, mut rz] = load3::<L>(&b.pos);
    let [cx, cy, cz] = load3::<L>(&b.chord_dir);
    let (u_c, mut u_n) = lane_flow(b, v, w);
    if let Some((v0, g)) = inflow {
        u_n += *v0 + g.x * rx + g.y * ry + g.z * rz;
    }
    let q2 = u_c * u_c + u_n * u_n;
    let q = q2.sqrt();
    let reversed = match held {
        Some(m) => L::from_wide(m),
        None => u_c.simd_lt(zero),
    };
    let (signed_cl, cd, cm) = coefficients.at(i, b, reversed, u_c, u_n, q);
    // Lift ⟂ the flow in the chord-normal plane, drag along it:
    // f = ½ρ c s q (±cl (−u_n, u_c) − cd (u_c, u_n)).
    // w²/q: q, or with the spanwise flow in the dynamic pressure (w² = q² + u_s²).
    let u_s = spanwise_flow(b, v, w);
    // (As q + u_s²/q, so that without it k is q's bits exactly.)
    let w2_over_q = q + u_s * u_s / q;
    let k = L::from_wide(b.half_area_m2) * L::splat(rho_kg_m3) * w2_over_q;
    // q = 0: keep the scalar kernel's exact zero (atan2(0, 0) is 0 here).
    let k = q2.simd_eq(zero).select(zero, k);
    let f_c = k * (-(signed_cl * u_n) - cd * u_c);
    let f_n = k * (signed_cl * u_c - cd * u_n);
    let fx = cx * f_c;
    let fy = cy * f_c;
    let fz = cz * f_c + f_n;
    if upstream {
        // Reversed flow: the load half a chord behind the element point.
        let back = reversed.select(L::from_wide(b.half_chord_m), zero);
        rx -= back * cx;
        ry -= back * cy;
        rz -= back * cz;
    }
    // Pitching moment ½ρ q² c² s C_m about chord × normal = (c_y, −c_x, 0).
    let pitch = k * q * L::from_wide(b.chord_m) * cm;
    LaneLoads {
        force: [fx, fy, fz],
        torque: [
            ry * fz - rz * fy + cy * pitch,
            rz * fx - rx * fz - cx * pitch,
            rx * fy - ry * fx,
        ],
        section: [cy * pitch, -(cx * pitch)],
    }
}

/// Σ over the blocks of the element forces and their torques under `conditions`: block i's
/// reversed lanes from `modes` (None: the sign of u_c), its coefficients from
/// `coefficients`.
#[inline(always)]
fn sum_blocks<L: Lanes>(
    blocks: &[ElementLanes],
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
    conditions: &Conditions,
    modes: Option<&FlowModes>,
    coefficients: &impl Coefficients,
) -> Wrench {
    let (v, w) = splat3::<L>(vel_air_body_m_s, omega_body_rad_s);
    let zero = L::zero();
    let upstream = conditions.reversed_load == ReversedLoad::Upstream;
    let inflow = conditions
        .inflow
        .map(|f| (L::splat(f.v0_m_s), f.gradient_per_s.map(L::splat)));
    let mut f_sum = [zero; 3];
    let mut t_sum = [zero; 3];
    let mut p_sum = [zero; 2];
    for (i, b) in blocks.iter().enumerate() {
        let l = block_loads(
            b,
            &v,
            &w,
            rho_kg_m3,
            upstream,
            inflow.as_ref(),
            modes.map(|m| m.0[i]),
            coefficients,
            i,
        );
        for (sum, f) in f_sum.iter_mut().zip(l.force) {
            *sum += f;
        }
        t_sum[0] += l.torque[0];
        t_sum[1] += l.torque[1];
        p_sum[0] += l.section[0];
        p_sum[1] += l.section[1];
        t_sum[2] += l.torque[2];
    }
    let sum = |a: [L; 3]| Vector3::new(lane_sum(a[0]), lane_sum(a[1]), lane_sum(a[2]));
    Wrench {
        force_n: sum(f_sum),
        torque_nm: sum(t_sum),
        section_torque_nm: Vector3::new(lane_sum(p_sum[0]), lane_sum(p_sum[1]), 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::kernel::element_wrench_in;
    use crate::aero::{blade_element_wrench, InflowField};
    use crate::model::Boomerang;
    use std::path::Path;

    /// xorshift64*: a reproducible sample without a dependency.
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// The packed kernel is the scalar kernel: every shipped boomerang, states across flow
    /// reversal, stall and hover, and the degenerate all-at-rest and purely normal flows.
    #[test]
    fn packed_kernel_equals_scalar_kernel() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        assert!(files.len() >= 10);
        let mut seed = 0x9E37_79B9_7F4A_7C15;
        for f in files {
            let b = Boomerang::load(&f).unwrap();
            // Each file as it is and with the spanwise flow in the dynamic pressure.
            let mut full = b.clone();
            for e in &mut full.aero.elements {
                e.spanwise_in_dynamic_pressure = !e.spanwise_in_dynamic_pressure;
            }
            for b in [b, full] {
                let packed = PackedAero::new(&b.aero);
                let hess = b.aero.profiles.iter().all(|p| !p.is_polar());
                match packed.0 {
                    Packing::Hess(_) => assert!(hess, "{}", f.display()),
                    Packing::Polar { .. } => assert!(!hess, "{}", f.display()),
                    Packing::Scalar(_) => panic!("{}: a shipped file mixes profiles", f.display()),
                }
                assert_eq!(
                    matches!(packed.0, Packing::Hess(_)),
                    hess,
                    "{}",
                    f.display()
                );
                let mut cases = vec![
                    (Vector3::zeros(), Vector3::zeros()),
                    (Vector3::new(0.0, 0.0, -7.0), Vector3::zeros()),
                    (Vector3::new(25.0, 0.0, 0.0), Vector3::zeros()),
                ];
                for _ in 0..400 {
                    let mut r = || uniform(&mut seed);
                    cases.push((
                        Vector3::new(30.0 * r(), 30.0 * r(), 10.0 * r()),
                        Vector3::new(20.0 * r(), 20.0 * r(), 120.0 * r()),
                    ));
                }
                let conditions = [
                    Conditions::PLAIN,
                    Conditions {
                        inflow: Some(InflowField {
                            v0_m_s: 0.8,
                            gradient_per_s: Vector3::new(3.0, -2.0, 0.0),
                        }),
                        reversed_load: ReversedLoad::Upstream,
                        reynolds_scale: 1.0,
                    },
                ];
                for ((v, w), c) in cases
                    .iter()
                    .flat_map(|vw| conditions.iter().map(move |c| (*vw, *c)))
                {
                    let scalar = blade_element_wrench_in(&b.aero, &v, &w, 1.2, &c);
                    let fast = packed.wrench(&v, &w, 1.2, &c);
                    // Scale: the sum of the element magnitudes (rounding grows with it).
                    let (mut f_scale, mut t_scale) = (1e-300, 1e-300);
                    for el in &b.aero.elements {
                        let e = element_wrench_in(el, &b.aero.profiles, &v, &w, 1.2, &c);
                        f_scale += e.force_n.norm();
                        t_scale += e.torque_nm.norm();
                    }
                    let df = (fast.force_n - scalar.force_n).norm() / f_scale;
                    let dt = (fast.torque_nm - scalar.torque_nm).norm() / t_scale;
                    assert!(
                        df < 1e-13 && dt < 1e-13,
                        "{}: v {v:?} ω {w:?}: {df:e} {dt:e}",
                        f.display()
                    );
                    if v == Vector3::zeros() && w == Vector3::zeros() && c.inflow.is_none() {
                        assert_eq!(fast, Wrench::default());
                    }
                }
            }
        }
    }

    /// One element at four motions is the scalar kernel at each: every element of a Hess
    /// and a section-data boomerang, lanes with their own velocity and inflow gradient.
    #[test]
    fn an_element_at_four_motions_is_the_scalar_kernel_at_each() {
        let mut seed = 0x2545_F491_4F6C_DD1D;
        for name in ["hess-6402", "naca4410-xfoil"] {
            let b = Boomerang::load(
                &Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("boomerangs/{name}.toml")),
            )
            .unwrap();
            let c = Conditions {
                inflow: None,
                reversed_load: ReversedLoad::Upstream,
                reynolds_scale: 1.0,
            };
            for el in &b.aero.elements {
                let four = ElementAtFour::new(el, &b.aero.profiles).unwrap();
                let mut r = || uniform(&mut seed);
                let w = Vector3::new(3.0 * r(), 3.0 * r(), 80.0 * r());
                let vel: [Vector3<f64>; 4] =
                    std::array::from_fn(|_| Vector3::new(25.0 * r(), 25.0 * r(), 8.0 * r()));
                let grad: [Vector3<f64>; 4] =
                    std::array::from_fn(|_| Vector3::new(4.0 * r(), 4.0 * r(), 0.0));
                let lane = |f: &dyn Fn(&Vector3<f64>) -> f64, a: &[Vector3<f64>; 4]| {
                    f64x4::new([f(&a[0]), f(&a[1]), f(&a[2]), f(&a[3])])
                };
                let v4 = Vector3::new(
                    lane(&|v| v.x, &vel),
                    lane(&|v| v.y, &vel),
                    lane(&|v| v.z, &vel),
                );
                let g4 = Vector3::new(lane(&|g| g.x, &grad), lane(&|g| g.y, &grad), f64x4::ZERO);
                let got = four.loads(
                    &b.aero.profiles,
                    &v4,
                    &w,
                    1.2,
                    &c,
                    Some(&(f64x4::splat(0.7), g4)),
                );
                for k in 0..4 {
                    let with = Conditions {
                        inflow: Some(InflowField {
                            v0_m_s: 0.7,
                            gradient_per_s: grad[k],
                        }),
                        ..c
                    };
                    let want = element_wrench_in(el, &b.aero.profiles, &vel[k], &w, 1.2, &with);
                    let at = |a: &[f64x4]| {
                        Vector3::new(
                            a[0].to_array()[k],
                            a[1].to_array()[k],
                            a.get(2).map_or(0.0, |x| x.to_array()[k]),
                        )
                    };
                    let scale = want.force_n.norm() + want.torque_nm.norm() + 1e-300;
                    let d = (at(&got.force) - want.force_n).norm()
                        + (at(&got.torque) - want.torque_nm).norm()
                        + (at(&got.section) - want.section_torque_nm).norm();
                    assert!(d <= 1e-13 * scale, "{name}: lane {k}: {d:e} of {scale:e}");
                }
            }
        }
    }

    #[test]
    fn polar_and_mixed_models_pack_as_they_should_and_agree() {
        let mut aero = Boomerang::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/hess-6402.toml"),
        )
        .unwrap()
        .aero;
        aero.profiles
            .push(Profile::Polar(crate::model::profile::PolarTable {
                alpha_rad: vec![-std::f64::consts::PI, 0.0, std::f64::consts::PI],
                cl: vec![0.0, 1.0, 0.0],
                cd: vec![1.0, 0.1, 1.0],
            }));
        let polar = aero.profiles.len() - 1;
        let (v, w) = (Vector3::new(20.0, 3.0, -1.0), Vector3::new(1.0, 2.0, 70.0));
        // One arm on the polar, the other on Hess's profiles: the scalar loop.
        let mut mixed = aero.clone();
        for e in mixed.elements.iter_mut().filter(|e| e.arm == 0) {
            (e.profile, e.reversed_profile) = (polar, polar);
        }
        let packed = PackedAero::new(&mixed);
        assert!(matches!(packed.0, Packing::Scalar(_)));
        assert_eq!(
            packed.wrench(&v, &w, 1.2, &Conditions::PLAIN),
            blade_element_wrench(&mixed, &v, &w, 1.2)
        );
        // All on the polar: packed, equal to the scalar kernel up to rounding.
        let mut all = aero.clone();
        for e in all.elements.iter_mut() {
            (e.profile, e.reversed_profile) = (polar, polar);
        }
        let packed = PackedAero::new(&all);
        assert!(matches!(packed.0, Packing::Polar { .. }));
        let (a, b) = (
            packed.wrench(&v, &w, 1.2, &Conditions::PLAIN),
            blade_element_wrench(&all, &v, &w, 1.2),
        );
        assert!((a.force_n - b.force_n).norm() < 1e-12 * b.force_n.norm());
        assert!((a.torque_nm - b.torque_nm).norm() < 1e-12 * b.torque_nm.norm());
    }
}
