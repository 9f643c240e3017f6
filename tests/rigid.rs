//! Issue 4: the full rigid body — reference integrator (`rigid`) and Rapier model (`rapier`).

mod common;
use common::{launch, shipped};

use boomerang::body::closed_form::{measured_omega_period_s, torque_free_period_s};
use boomerang::body::equations::{initial_state, BodyState, Environment, RigidBoomerang};
use boomerang::body::rapier::{self, ForceApplication, GyroMode, RapierOptions, RapierWorld};
use boomerang::body::reference::{fly_reference, REFERENCE_TOLERANCE};
use boomerang::flight::launch::{AirFile, Launch, LaunchFile};
use boomerang::flight::record::{Flight, StopReason};
use boomerang::math::ode::Tolerance;
use boomerang::Boomerang;
use nalgebra::Vector3;
use std::path::Path;
use std::process::Command;

/// No gravity, no ground in reach, body angular velocity given.
fn free_launch(omega: [f64; 3], t_max: f64, dt_out: f64) -> Launch {
    launch(LaunchFile {
        omega_body_rad_s: Some(omega),
        position_m: Some([0.0, 0.0, 1000.0]),
        t_max_s: Some(t_max),
        output_interval_s: Some(dt_out),
        air: Some(AirFile {
            gravity_m_s2: Some(0.0),
            density_kg_m3: None,
        }),
        ..Default::default()
    })
}
fn no_aero(l: &Launch) -> Environment {
    Environment::from_launch(l, false)
}
fn rapier(b: &Boomerang, l: &Launch, env: &Environment, o: RapierOptions) -> Flight {
    rapier::fly(b, l, env, &o).unwrap()
}
const TIGHT: Tolerance = Tolerance {
    rtol: 1e-12,
    atol: 1e-12,
    h_max: 0.01,
    h_init: 1e-5,
};

// ---------- torque-free body: Landau & Lifshitz, Mechanics §37 ----------

/// Mean upward-crossing period of ω_k; fails the test if it cannot be measured.
fn measured_period(f: &Flight, k: usize) -> f64 {
    let p = measured_omega_period_s(f, k);
    assert!(
        p.is_finite(),
        "{}: too few zero crossings of ω{}",
        f.model,
        k + 1
    );
    p
}

/// Stable spin near the 3-axis (period of ω) and a spin near the intermediate axis (the
/// flip: ω2 changes sign every half period).
#[test]
fn torque_free_periods_match_landau_lifshitz() {
    let b = shipped("hess-6402.toml");
    let i = b.inertia_principal_kg_m2;
    let cases = [([8.0, 0.0, 60.0], 0usize), ([0.3, 20.0, 0.3], 1usize)];
    for (omega, axis) in cases {
        let w = Vector3::from(omega);
        let exact = torque_free_period_s(&i, &w);
        let l = free_launch(omega, 20.0 * exact, exact / 400.0);
        let env = no_aero(&l);
        let rb = RigidBoomerang::new(&b);
        let rigid = fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap();
        let err = (measured_period(&rigid, axis) / exact - 1.0).abs();
        assert!(
            err < 1e-6,
            "rigid, ω0 {omega:?}: relative period error {err:e}"
        );

        let o = RapierOptions::default();
        let l_rapier = Launch {
            output_interval_s: Some(o.dt_s),
            ..l.clone()
        };
        let accurate = rapier(&b, &l_rapier, &env, o);
        let err = (measured_period(&accurate, axis) / exact - 1.0).abs();
        assert!(
            err < 1e-4,
            "rapier, ω0 {omega:?}: relative period error {err:e}"
        );

        // Rapier's own gyroscopic step at the same dt: the check must see it miss.
        let native = rapier(
            &b,
            &l_rapier,
            &env,
            RapierOptions {
                gyro: GyroMode::Native,
                ..o
            },
        );
        let err = (measured_period(&native, axis) / exact - 1.0).abs();
        assert!(err > 1e-4, "native gyro unexpectedly exact: {err:e}");
    }
}

/// Angular momentum and energy with aerodynamics and gravity off, over 10 s.
#[test]
fn torque_free_invariants_are_kept() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    let l = free_launch([3.0, 2.0, 75.0], 10.0, 0.01);
    let env = no_aero(&l);
    let invariants = |f: &Flight| -> (f64, f64) {
        let (mut de, mut dl) = (0.0f64, 0.0f64);
        let e0 = f.rows[0].e_rot_j;
        let l0 = momentum_norm(&rb, &f.rows[0]);
        for r in &f.rows {
            de = de.max((r.e_rot_j / e0 - 1.0).abs());
            dl = dl.max((momentum_norm(&rb, r) / l0 - 1.0).abs());
        }
        (de, dl)
    };
    let (de, dl) = invariants(&fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap());
    assert!(
        de < 1e-8 && dl < 1e-8,
        "rigid: energy {de:e}, momentum {dl:e}"
    );
    let (de, dl) = invariants(&rapier(&b, &l, &env, RapierOptions::default()));
    assert!(
        de < 1e-6 && dl < 1e-6,
        "rapier: energy {de:e}, momentum {dl:e}"
    );
}

/// |L| from a row (the body-frame norm equals the world one).
fn momentum_norm(rb: &RigidBoomerang, r: &boomerang::flight::record::Row) -> f64 {
    let w = Vector3::from(r.rigid.unwrap().omega_body_rad_s);
    rb.inertia_kg_m2.component_mul(&w).norm()
}

// ---------- constant torque: precession of a fast symmetric top ----------

const TOP_TORQUE_NM: f64 = 0.05;
/// c (e_z × ζ): horizontal, perpendicular to the spin axis (a heavy top's torque).
fn top_torque(s: &BodyState) -> Vector3<f64> {
    let zeta = s.attitude * Vector3::z();
    TOP_TORQUE_NM * Vector3::z().cross(&zeta)
}

#[test]
fn fast_symmetric_top_precesses_at_torque_over_i3_omega() {
    let b = shipped("tri-blade.toml");
    let rb = RigidBoomerang::new(&b);
    let i = rb.inertia_kg_m2;
    assert!(
        (i.x - i.y).abs() < 1e-9 * i.z,
        "tri-blade is a symmetric top"
    );
    let spin = 75.0;
    let precession = TOP_TORQUE_NM / (i.z * spin);
    // Start in steady precession: ω = spin ζ + Ω_p e_z (exact for I1 = I2 at θ = 90°).
    let l0 = launch(LaunchFile {
        position_m: Some([0.0, 0.0, 1000.0]),
        theta_deg: Some(90.0),
        psi_deg: Some(0.0),
        t_max_s: Some(3.0),
        output_interval_s: Some(0.01),
        air: Some(AirFile {
            gravity_m_s2: Some(0.0),
            density_kg_m3: None,
        }),
        ..Default::default()
    });
    let s0 = initial_state(&rb, &l0);
    let w_body = Vector3::new(0.0, 0.0, spin) + s0.attitude.inverse() * (precession * Vector3::z());
    let l = Launch {
        omega_body_rad_s: Some([w_body.x, w_body.y, w_body.z]),
        ..l0
    };
    let env = Environment {
        extra_torque_world: Some(top_torque),
        ..no_aero(&l)
    };
    let rate = |f: &Flight| {
        // Azimuth of ζ is Hess's φ (θ stays at 90°); its rate over the flight.
        let (a, z) = (&f.rows[0], f.landing());
        (z.phi_deg - a.phi_deg).to_radians() / (z.t_s - a.t_s)
    };
    let exact = precession;
    let r = rate(&fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap());
    assert!((r / exact - 1.0).abs() < 1e-6, "rigid {r} vs {exact}");
    let r = rate(&rapier(&b, &l, &env, RapierOptions::default()));
    assert!((r / exact - 1.0).abs() < 1e-4, "rapier {r} vs {exact}");
}

// ---------- gravity only, force application, convergence ----------

#[test]
fn gravity_only_is_an_exact_parabola() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    let l = launch(LaunchFile {
        position_m: Some([0.0, 0.0, 30.0]),
        t_max_s: Some(1.5),
        ..Default::default()
    });
    let env = no_aero(&l);
    let s0 = initial_state(&rb, &boomerang::body::equations::physical_launch(&rb, &l));
    let check = |f: &Flight, tol: f64| {
        let e0 = f.rows[0].e_total_j();
        for r in &f.rows {
            let t = r.t_s;
            let p =
                s0.pos_m + s0.vel_m_s * t - Vector3::new(0.0, 0.0, 0.5 * l.gravity_m_s2 * t * t);
            let d = (Vector3::from(r.pos_m) - p).norm();
            assert!(d < tol, "{}: t {t}: {d:e} m off the parabola", f.model);
            assert!(
                (r.e_total_j() / e0 - 1.0).abs() < tol,
                "{}: energy",
                f.model
            );
        }
    };
    check(
        &fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap(),
        1e-9,
    );
    check(&rapier(&b, &l, &env, RapierOptions::default()), 1e-9);
}

/// One force path: element by element or summed, the same flight under every inflow model
/// and reversed-flow load point (the per-element path once dropped the upstream load
/// point's offset and the pitching moments: hess-6402 touched down 2 s early).
#[test]
fn per_element_and_summed_forces_agree() {
    use boomerang::model::settings::{AeroSettings, InflowModel, ReversedLoad};
    let b = shipped("hess-6402.toml");
    let l = launch(LaunchFile {
        t_max_s: Some(1.0),
        ..Default::default()
    });
    // `pitt-peters-averaged` reads the tables' balance (models::fly sets it).
    let c = boomerang::models::Compiled::new(b.clone());
    let tables = c.tables(&b.aero_defaults).unwrap();
    for inflow in InflowModel::ALL {
        for reversed_load in [ReversedLoad::Leading, ReversedLoad::Upstream] {
            let averaged: std::sync::Arc<dyn boomerang::aero::inflow::AveragedInflow> =
                tables.clone();
            let env = Environment {
                settings: AeroSettings {
                    inflow,
                    reversed_load,
                },
                averaged_inflow: Some(averaged),
                ..Environment::from_launch(&l, true)
            };
            for gyro in [GyroMode::Accurate, GyroMode::Native] {
                let o = RapierOptions {
                    gyro,
                    ..Default::default()
                };
                let summed = rapier(&b, &l, &env, o);
                let each = rapier(
                    &b,
                    &l,
                    &env,
                    RapierOptions {
                        force_application: ForceApplication::PerElement,
                        ..o
                    },
                );
                assert_eq!(summed.rows.len(), each.rows.len());
                for (a, c) in summed.rows.iter().zip(&each.rows) {
                    let d = (Vector3::from(a.pos_m) - Vector3::from(c.pos_m)).norm();
                    let w = (Vector3::from(a.rigid.unwrap().omega_body_rad_s)
                        - Vector3::from(c.rigid.unwrap().omega_body_rad_s))
                    .norm();
                    assert!(
                        d < 1e-6 && w < 1e-6,
                        "{inflow:?}, {reversed_load:?}, {gyro:?}, t {}: {d:e} m, {w:e} rad/s",
                        a.t_s
                    );
                }
            }
        }
    }
}

/// The contact shapes are switched off far above the ground (for speed): up to the first
/// contact the flight is the one with them always on, to the bit. (After it Rapier meets
/// the contact pairs in another order and the slide differs: validate's ground-impact.)
#[test]
fn culling_contact_shapes_far_from_the_ground_keeps_the_flight() {
    let b = shipped("hess-6402.toml");
    let l = launch(LaunchFile::default());
    let env = Environment::from_launch(&l, true);
    let o = RapierOptions {
        after_landing_s: 0.0,
        ..Default::default()
    };
    assert!(o.cull_contact_shapes);
    let culled = rapier(&b, &l, &env, o);
    let always = rapier(
        &b,
        &l,
        &env,
        RapierOptions {
            cull_contact_shapes: false,
            ..o
        },
    );
    assert_eq!(culled.rows.len(), always.rows.len());
    for (a, c) in culled.rows.iter().zip(&always.rows) {
        assert_eq!(a.pos_m, c.pos_m, "t {}", a.t_s);
        assert_eq!(
            a.rigid.unwrap().omega_body_rad_s,
            c.rigid.unwrap().omega_body_rad_s
        );
    }
    let (i, j) = (culled.impact.unwrap(), always.impact.unwrap());
    assert_eq!(i.first_contact_t_s, j.first_contact_t_s);
    assert_eq!(i.first_contact_cm_m, j.first_contact_cm_m);
    assert_eq!(i.steps, j.steps);
}

/// Position at t = 0.5 s of Hess's default flight against the reference, dt halving.
/// Measured order ≈ 1.5, not the scheme's 2 (without aerodynamics the rotation converges at
/// order 4 and the translation is exact): the blade force jumps where an element's flow
/// reverses (Hess's profile keeps C_L beyond stall, so lift does not vanish at α* = ±90°),
/// and a fixed step that straddles a jump loses order.
#[test]
fn rapier_converges_to_the_reference() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    let l = launch(LaunchFile {
        t_max_s: Some(0.5),
        ..Default::default()
    });
    let env = Environment::from_launch(&l, true);
    let reference = Vector3::from(fly_reference(&rb, &l, &env, TIGHT).unwrap().landing().pos_m);
    let dts = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let f = rapier(
                &b,
                &l,
                &env,
                RapierOptions {
                    dt_s: dt,
                    ..Default::default()
                },
            );
            (Vector3::from(f.landing().pos_m) - reference).norm()
        })
        .collect();
    // Not monotone step by step: where a fixed step meets a jump decides its error (seen
    // on hess-6402: 41 µm at 2.5e-4 s and 42 µm at 1.25e-4 s). The least-squares order
    // over six halvings is the measure (as in `validate`, convergence).
    let (x, y): (Vec<f64>, Vec<f64>) = dts
        .iter()
        .zip(&errors)
        .map(|(d, e)| (d.log2(), e.log2()))
        .unzip();
    let (mx, my) = (x.iter().sum::<f64>() / 6.0, y.iter().sum::<f64>() / 6.0);
    let order = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / x.iter().map(|a| (a - mx).powi(2)).sum::<f64>();
    assert!(order > 1.2, "observed order {order:.2}, errors {errors:?}");
    assert!(errors[3] < 1e-4, "errors {errors:?}");
    assert!(errors[5] < errors[0] / 10.0, "errors {errors:?}");
}

/// Cutting the steps at flow reversal (the default) and stepping across the force jumps
/// integrate the same equations: at a tight tolerance both land at the same point; at the
/// default tolerance the cut integration is within 0.1 mm of that point, and cheaper.
#[test]
fn cutting_steps_at_flow_reversal_integrates_the_same_equations() {
    let cases = [
        ("hess-6402.toml", LaunchFile::default()),
        (
            "hess-6402.toml",
            LaunchFile {
                theta_deg: Some(80.0),
                psi_deg: Some(-30.0),
                ..Default::default()
            },
        ),
        ("classic-150.toml", LaunchFile::default()),
        ("tri-blade.toml", LaunchFile::default()),
        ("lefty-110.toml", LaunchFile::default()),
    ];
    for (name, file) in cases {
        let rb = RigidBoomerang::new(&shipped(name));
        let l = launch(LaunchFile {
            t_max_s: Some(2.0),
            ..file
        });
        let env = Environment::from_launch(&l, true);
        let fly = |tol, cut| {
            boomerang::body::reference::fly_reference_with(&rb, &l, &env, tol, cut).unwrap()
        };
        let end = |f: &Flight| Vector3::from(f.landing().pos_m);
        let (cut_tight, across_tight) = (fly(TIGHT, true), fly(TIGHT, false));
        let (cut, across) = (
            fly(REFERENCE_TOLERANCE, true),
            fly(REFERENCE_TOLERANCE, false),
        );
        let d_tight = (end(&cut_tight) - end(&across_tight)).norm();
        let d_default = (end(&cut) - end(&cut_tight)).norm();
        eprintln!(
            "{name}: tight {d_tight:e} m, default {d_default:e} m, evals {} vs {}",
            cut.rhs_evals_total, across.rhs_evals_total
        );
        assert!(
            d_tight < 1e-5,
            "{name}: {d_tight} m between the tight integrations"
        );
        // The cuts are the flight's reversals, not the integrator's: as many at either
        // tolerance (the same flight), and none when stepping across.
        assert!(cut.step_cuts > 0, "{name}: no cut");
        assert!(
            cut.step_cuts.abs_diff(cut_tight.step_cuts) <= 2,
            "{name}: {} cuts at the default tolerance, {} tight",
            cut.step_cuts,
            cut_tight.step_cuts
        );
        assert_eq!(across.step_cuts + across_tight.step_cuts, 0, "{name}");
        assert!(
            d_default < 1e-4,
            "{name}: default tolerance {d_default} m off"
        );
        assert!(
            cut.rhs_evals_total < across.rhs_evals_total,
            "{name}: {} evaluations cut, {} across",
            cut.rhs_evals_total,
            across.rhs_evals_total
        );
    }
}

/// The default dt meets its goal: Hess's θ = 90°, ψ = −20° launch lands within 1 cm of the
/// reference (c.m. at first contact).
#[test]
fn default_dt_lands_within_a_centimetre_of_the_reference() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    let l = launch(LaunchFile::default());
    let env = Environment::from_launch(&l, true);
    let reference = fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap();
    let f = rapier(
        &b,
        &l,
        &env,
        RapierOptions {
            after_landing_s: 0.0,
            ..Default::default()
        },
    );
    assert_eq!(f.stop, StopReason::Landed);
    let cm = Vector3::from(f.impact.as_ref().unwrap().first_contact_cm_m.unwrap());
    let d = (cm - Vector3::from(reference.landing().pos_m)).norm();
    assert!(d < 0.01, "landing {d} m from the reference");
    let dt = (f.landing().t_s - reference.landing().t_s).abs();
    assert!(dt < 2e-3, "landing time differs by {dt} s");
}

#[test]
fn rapier_mass_properties_equal_the_model() {
    for name in ["hess-6402.toml", "hess-9102.toml", "classic-150.toml"] {
        let b = shipped(name);
        let rb = RigidBoomerang::new(&b);
        let s = initial_state(&rb, &launch(LaunchFile::default()));
        let w = RapierWorld::new(&b, &s, 9.8, &RapierOptions::default());
        let (m, i) = w.mass_properties();
        assert!((m / b.mass_kg - 1.0).abs() < 1e-12, "{name}: mass");
        let d = (i - b.inertia_principal_kg_m2).norm() / b.inertia_principal_kg_m2.z;
        assert!(d < 1e-12, "{name}: inertia {i:?}");
    }
}

// ---------- launch mapping and symmetry ----------

#[test]
fn launch_maps_to_the_body_state() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    let l = launch(LaunchFile {
        alpha_deg: Some(10.0),
        theta_deg: Some(60.0),
        phi_deg: Some(30.0),
        psi_deg: Some(-20.0),
        spin_phase_deg: Some(40.0),
        ..Default::default()
    });
    let s = initial_state(&rb, &l);
    let env = Environment::from_launch(&l, true);
    let r = boomerang::body::equations::row(&rb, 0.0, &s, &env, &l.position_m, None, false);
    assert!((r.alpha_deg - 10.0).abs() < 1e-9);
    assert!((r.theta_deg - 60.0).abs() < 1e-9);
    assert!((r.phi_deg - 30.0).abs() < 1e-9);
    assert!((r.psi_deg + 20.0).abs() < 1e-9);
    assert!((r.speed_m_s - 28.0).abs() < 1e-12 && (r.spin_rev_s - 12.0).abs() < 1e-12);
    assert!(r.rigid.unwrap().nutation_deg < 1e-9);
    // The spin phase turns the arms about ζ and nothing else.
    let s0 = initial_state(
        &rb,
        &Launch {
            spin_phase_rad: 0.0,
            ..l.clone()
        },
    );
    let x_body = s.attitude.inverse() * (s0.attitude * Vector3::x());
    assert!((x_body.y.atan2(x_body.x).to_degrees() + 40.0).abs() < 1e-9);
}

#[test]
fn left_handed_rigid_flight_is_the_mirror_image() {
    let (right, left) = (shipped("classic-110.toml"), shipped("lefty-110.toml"));
    let l = launch(LaunchFile {
        t_max_s: Some(0.8),
        spin_phase_deg: Some(25.0),
        ..Default::default()
    });
    let env = Environment::from_launch(&l, true);
    // Tight tolerance: the two step sequences differ by rounding only.
    let fr = fly_reference(&RigidBoomerang::new(&right), &l, &env, TIGHT).unwrap();
    let fl = fly_reference(&RigidBoomerang::new(&left), &l, &env, TIGHT).unwrap();
    for (a, c) in fr.rows.iter().zip(&fl.rows) {
        let d = (a.pos_m[0] - c.pos_m[0]).abs()
            + (a.pos_m[1] + c.pos_m[1]).abs()
            + (a.pos_m[2] - c.pos_m[2]).abs();
        assert!(d < 1e-6, "t {}: {d:e}", a.t_s);
        assert!(
            (a.spin_rev_s - c.spin_rev_s).abs() < 1e-6,
            "{} vs {}",
            a.spin_rev_s,
            c.spin_rev_s
        );
        assert!((a.rigid.unwrap().nutation_deg - c.rigid.unwrap().nutation_deg).abs() < 1e-6);
    }
}

// ---------- ground impact ----------

/// The shipped impact launches (boomerangs/launches/impact/*.toml), in name order.
fn impact_cases() -> Vec<(String, LaunchFile)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/launches/impact");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 4, "the four cases of issue 4");
    files
        .iter()
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                LaunchFile::load(p).unwrap(),
            )
        })
        .collect()
}

/// No tunnelling, penetration ≤ 2 mm, mechanical energy never grows through a contact step
/// (aerodynamics off, so nothing else can add energy), first contact where the reference
/// lands, and the body comes to rest.
#[test]
fn ground_impacts_are_physical() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    for (name, file) in impact_cases() {
        let l = launch(file);
        let env = no_aero(&l);
        let reference = fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap();
        assert_eq!(reference.stop, StopReason::Landed, "{name}");
        let o = RapierOptions {
            after_landing_s: 5.0,
            ..Default::default()
        };
        let f = rapier(&b, &l, &env, o);
        let i = f.impact.clone().unwrap();
        assert!(
            i.max_penetration_m <= 2e-3,
            "{name}: penetration {}",
            i.max_penetration_m
        );
        assert!(
            f.rows.iter().all(|r| r.pos_m[2] > -0.01),
            "{name}: tunnelled"
        );
        let e_scale = f.rows[0]
            .e_total_j()
            .abs()
            .max(f.rows[0].e_trans_j + f.rows[0].e_rot_j);
        assert!(
            i.max_energy_gain_in_contact_j <= 1e-9 * e_scale,
            "{name}: energy grew by {} J in a contact step",
            i.max_energy_gain_in_contact_j
        );
        let t_ref = reference.landing().t_s;
        let t_hit = i.first_contact_t_s.unwrap();
        assert!(
            (t_hit - t_ref).abs() < o.dt_s,
            "{name}: first contact {t_hit} vs {t_ref}"
        );
        assert!(i.contacts >= 1);
        assert_eq!(f.stop, StopReason::AtRest, "{name}: did not come to rest");
        let rest = i.rest_position_m.unwrap();
        assert!(
            rest[2] > 0.0 && rest[2] < 0.02,
            "{name}: rest height {}",
            rest[2]
        );
    }
}

// ---------- failures ----------

fn nan_below_10_m(s: &BodyState) -> Vector3<f64> {
    if s.pos_m.z < 10.0 {
        Vector3::new(f64::NAN, 0.0, 0.0)
    } else {
        Vector3::zeros()
    }
}

#[test]
fn a_non_finite_torque_stops_the_flight_with_the_time() {
    let b = shipped("hess-6402.toml");
    let rb = RigidBoomerang::new(&b);
    // Falls from 15 m: z = 10 m at t = √(2·5/9.8) ≈ 1.01 s.
    let l = launch(LaunchFile {
        position_m: Some([0.0, 0.0, 15.0]),
        speed_m_s: Some(1e-3),
        ..Default::default()
    });
    let env = Environment {
        extra_torque_world: Some(nan_below_10_m),
        ..no_aero(&l)
    };
    let t_expected = (2.0 * 5.0 / l.gravity_m_s2).sqrt();
    for err in [
        fly_reference(&rb, &l, &env, REFERENCE_TOLERANCE).unwrap_err(),
        rapier::fly(&b, &l, &env, &RapierOptions::default()).unwrap_err(),
    ] {
        let msg = err.to_string();
        let t: f64 = msg
            .split("t = ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no time in {msg}"));
        assert!((t - t_expected).abs() < 0.02, "{msg}");
        assert!(msg.contains("non-finite"), "{msg}");
    }
}

// ---------- command line ----------

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_boomerang"))
}

#[test]
fn cli_rigid_models_write_the_extra_columns_and_refuse_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/hess-6402.toml");
    for model in ["rigid", "rapier"] {
        let out = dir.path().join(format!("{model}.csv"));
        let o = bin()
            .args([
                "fly",
                file.to_str().unwrap(),
                "--model",
                model,
                "--t-max-s",
                "0.3",
            ])
            .args(["--omega-body-rad-s", "1,2,75", "--spin-phase-deg", "30"])
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&out).unwrap();
        let header = text.lines().next().unwrap();
        assert!(header.starts_with(boomerang::flight::record::CSV_COLUMNS));
        assert!(header.ends_with(
            ",omega1_rad_s,omega2_rad_s,omega3_rad_s,nutation_deg,contact,lowest_point_z_m"
        ));
        let first: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let n = first.len();
        assert_eq!(&first[n - 6..n - 3], &[1.0, 2.0, 75.0]);
    }
    let bad: [&[&str]; 4] = [
        &["--model", "rigid", "--position-m", "0,0,0.05"],
        &["--model", "smoothed", "--omega-body-rad-s", "0,0,70"],
        &["--model", "rigid", "--dt-s", "1e-3"],
        &["--model", "rapier", "--dt-s", "-1"],
    ];
    for args in bad {
        let out = dir.path().join("bad.csv");
        let o = bin()
            .args(["fly", file.to_str().unwrap()])
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!out.exists(), "{args:?} wrote output");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("field"), "{args:?}: {err}");
    }
}

/// Summary figures come from every step, not from the output rows: a coarse output interval
/// (which aliases the nutation) gives the same maxima as a fine one.
#[test]
fn summary_maxima_do_not_depend_on_the_output_interval() {
    use boomerang::models::{self, Compiled, Model, ModelConfig};
    let c = Compiled::new(shipped("hess-6402.toml"));
    for model in [Model::Rigid, Model::Rapier] {
        let cfg = ModelConfig::new(model);
        let fly = |dt_out: f64| {
            let l = launch(LaunchFile {
                t_max_s: Some(2.0),
                output_interval_s: Some(dt_out),
                ..Default::default()
            });
            models::fly(&c, &l, &cfg).unwrap()
        };
        let (coarse, fine) = (fly(0.1), fly(0.001));
        let rows_only = |f: &Flight| {
            f.rows
                .iter()
                .filter_map(|r| r.rigid.map(|x| x.nutation_deg))
                .fold(0.0, f64::max)
        };
        eprintln!(
            "{model}: height {} vs {}, range {} vs {}, nutation {:?} vs {:?} (rows only {} vs {})",
            coarse.max_height_m(),
            fine.max_height_m(),
            coarse.max_range_m(),
            fine.max_range_m(),
            coarse.max_nutation_deg(),
            fine.max_nutation_deg(),
            rows_only(&coarse),
            rows_only(&fine)
        );
        assert!((coarse.max_height_m() - fine.max_height_m()).abs() < 1e-3);
        assert!((coarse.max_range_m() - fine.max_range_m()).abs() < 1e-3);
        let (a, b) = (
            coarse.max_nutation_deg().unwrap(),
            fine.max_nutation_deg().unwrap(),
        );
        assert!((a - b).abs() < 0.05, "{model}: {a} vs {b}");
    }
}

/// Without an output interval the full-body models write 20 rows per revolution, so the rows
/// show the wobble (the largest nutation read off the rows is near the per-step one); the
/// smoothed model keeps 0.1 s, and an interval that is given is kept by every model.
#[test]
fn default_output_interval_resolves_the_spin() {
    use boomerang::flight::launch::{ROWS_PER_REVOLUTION, SMOOTHED_OUTPUT_INTERVAL_S};
    use boomerang::models::{self, Compiled, Model, ModelConfig};
    let c = Compiled::new(shipped("hess-6402.toml"));
    let l = launch(LaunchFile {
        t_max_s: Some(2.0),
        ..Default::default()
    });
    let revolution_s = 2.0 * std::f64::consts::PI / l.spin_rad_s;
    let spacing = |f: &Flight| f.rows[2].t_s - f.rows[1].t_s;
    for model in [Model::Rigid, Model::Rapier] {
        let f = models::fly(&c, &l, &ModelConfig::new(model)).unwrap();
        let dt = spacing(&f);
        // Rapier's rows fall on its fixed steps, so at most one revolution / 20 apart.
        let want = revolution_s / ROWS_PER_REVOLUTION;
        assert!(
            dt <= want + 1e-9 && dt > 0.5 * want,
            "{model}: rows {dt} s apart, want {want}"
        );
        let rows_max = f
            .rows
            .iter()
            .filter_map(|r| r.rigid.map(|x| x.nutation_deg))
            .fold(0.0, f64::max);
        let step_max = f.max_nutation_deg().unwrap();
        eprintln!("{model}: rows {dt} s, nutation rows {rows_max} vs steps {step_max}");
        assert!(
            rows_max > 0.9 * step_max,
            "{model}: {rows_max} vs {step_max}"
        );
    }
    let s = models::fly(&c, &l, &ModelConfig::new(Model::Smoothed)).unwrap();
    assert!((spacing(&s) - SMOOTHED_OUTPUT_INTERVAL_S).abs() < 1e-9);
    let given = Launch {
        output_interval_s: Some(0.05),
        ..l
    };
    let f = models::fly(&c, &given, &ModelConfig::new(Model::Rigid)).unwrap();
    assert!((spacing(&f) - 0.05).abs() < 1e-9);
}

/// `--free-flight rk4`: far from the ground the adapter steps the full equations by RK4,
/// and Rapier takes over a step before the ground. On a continuous force (hess-6402-
/// continuous) at dt 2e-3 s this lands far closer to the reference than Rapier's leapfrog,
/// and the hand-over still finds the first contact and the rest after it.
#[test]
fn rapier_free_flight_rk4_lands_closer_than_the_leapfrog() {
    use boomerang::models::{self, Compiled, Model, ModelConfig};
    let c = Compiled::new(shipped("hess-6402-continuous.toml"));
    let l = launch(LaunchFile::default());
    let reference = models::fly(
        &c,
        &l,
        &ModelConfig {
            rtol: Some(1e-11),
            ..ModelConfig::new(Model::Rigid)
        },
    )
    .unwrap();
    let fly = |rk4: bool, after_landing_s: f64| {
        let cfg = ModelConfig {
            rapier: RapierOptions {
                dt_s: 2e-3,
                after_landing_s,
                free_flight_rk4: rk4,
                ..RapierOptions::default()
            },
            ..ModelConfig::new(Model::Rapier)
        };
        models::fly(&c, &l, &cfg).unwrap()
    };
    let miss = |f: &Flight| {
        let (a, b) = (f.touchdown().1, reference.touchdown().1);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    };
    let (leapfrog, rk4) = (fly(false, 0.0), fly(true, 0.0));
    eprintln!(
        "landing miss: leapfrog {} m, rk4 {} m",
        miss(&leapfrog),
        miss(&rk4)
    );
    assert!(miss(&rk4) < 0.003, "{}", miss(&rk4));
    assert!(miss(&rk4) < 0.25 * miss(&leapfrog));
    assert!((rk4.touchdown().0 - reference.touchdown().0).abs() < 1e-3);
    // Through the landing to rest: Rapier's contact after the hand-over.
    let rest = fly(true, 3.0);
    let i = rest.impact.as_ref().unwrap();
    let first = i.first_contact_t_s.unwrap();
    assert!(i.contacts > 0);
    assert!(matches!(
        rest.stop,
        StopReason::AtRest | StopReason::AfterLandingLimit
    ));
    assert!(
        rest.rows.last().unwrap().t_s > first + 0.5,
        "Rapier went on after the contact"
    );
}

/// The dynamic inflow's fastest rate predicts Rapier's step limit: with rate × dt below
/// RK4's real-axis limit (2.785) the flight is finite, above it the states blow up (the
/// check `ModelConfig::validate` makes, bypassed here by flying Rapier directly).
#[test]
fn the_inflow_rate_predicts_the_unstable_step() {
    use boomerang::model::settings::{AeroSettings, InflowModel, ReversedLoad};
    use boomerang::models::RK4_STEP_LIMIT;
    let b = shipped("hess-6402.toml");
    let l = launch(LaunchFile {
        t_max_s: Some(0.5),
        ..Default::default()
    });
    let env = Environment {
        settings: AeroSettings {
            inflow: InflowModel::PittPetersDynamic,
            reversed_load: ReversedLoad::Upstream,
        },
        ..Environment::from_launch(&l, true)
    };
    let rb = RigidBoomerang::new(&b);
    let s = boomerang::body::equations::initial_state(
        &rb,
        &boomerang::body::equations::physical_launch(&rb, &l),
    );
    let rate = boomerang::body::equations::dynamic_inflow_rate_per_s(&rb, &s, &env);
    let limit_s = RK4_STEP_LIMIT / rate;
    for (factor, finite) in [(0.85, true), (1.15, false)] {
        let o = RapierOptions {
            dt_s: factor * limit_s,
            ..Default::default()
        };
        let flown = rapier::fly(&b, &l, &env, &o);
        assert_eq!(
            flown.is_ok(),
            finite,
            "dt {:e} s = {factor} × the predicted limit {limit_s:e} s (rate {rate} /s): {:?}",
            o.dt_s,
            flown.err()
        );
    }
}
