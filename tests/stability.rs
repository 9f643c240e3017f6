//! The Floquet analysis of the wobble (`boomerang::studies::stability`) against closed
//! forms, the smoothed theory's linearisation and the simulated motion it linearises.

mod common;
use boomerang::body::equations::{Environment, RigidBoomerang};
use boomerang::model::settings::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::studies::stability::{self, Condition, Hold, Layout, ModeKind};
use common::{bin, shipped, text};
use nalgebra::{Complex, DMatrix};

fn env(aero: bool, inflow: InflowModel) -> Environment {
    Environment {
        aero,
        ..stability::held_environment(AeroSettings {
            inflow,
            reversed_load: ReversedLoad::Upstream,
        })
    }
}

fn condition(reduced_spin: f64, alpha_deg: f64) -> Condition {
    Condition {
        speed_m_s: 28.0,
        alpha_rad: alpha_deg.to_radians(),
        reduced_spin,
    }
}

/// No air: Euler's equations about a steady spin, under every hold. The nutation pair is
/// e^{±2πi r} with r = √((I3 − I1)(I3 − I2)/(I1 I2)), to 1e-8; no multiplier moves off the
/// unit circle; the phase's is 1; the right-hand sides counted are the flows' it needs.
#[test]
fn torque_free_multipliers_are_eulers() {
    for file in ["hess-6402.toml", "classic-160.toml", "tri-blade.toml"] {
        let rb = RigidBoomerang::new(&shipped(file));
        for hold in Hold::ALL {
            let e = env(false, InflowModel::None);
            let f = stability::analyse(&rb, &e, &condition(1.0, 5.0), hold).unwrap();
            let r = stability::torque_free_nutation_per_rev(&rb.inertia_kg_m2);
            let expected = Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * r);
            let closest = |z: Complex<f64>| {
                f.modes
                    .iter()
                    .map(|m| (m.multiplier - z).norm())
                    .fold(f64::INFINITY, f64::min)
            };
            assert!(closest(expected) < 1e-8, "{file} {hold}: {:?}", f.modes);
            assert!(
                closest(expected.conj()) < 1e-8,
                "{file} {hold}: {:?}",
                f.modes
            );
            for m in &f.modes {
                assert!(m.growth_per_rev.abs() < 1e-6, "{file} {hold}: {m:?}");
            }
            assert!(
                (f.phase_multiplier - 1.0).abs() < 1e-8,
                "{file} {hold}: {f:?}"
            );
            // Counted: at least one flow of a period for the residual and a monodromy's
            // reference and two per coordinate (RK4's four stages a step); beyond whole
            // flows only the phase rate's few one-step flows forward and back (8 each).
            let flow = 4 * f.steps_per_revolution;
            let (whole, rest) = (f.rhs_evaluations / flow, f.rhs_evaluations % flow);
            assert!(
                whole >= 2 + 2 * f.monodromy.nrows() && rest % 8 == 0 && rest / 8 <= 4,
                "{file} {hold}: {} evaluations counted",
                f.rhs_evaluations
            );
        }
    }
}

/// The mode set is never thinned by label: a synthetic monodromy in the layout of the
/// angular-momentum hold (phase, ω1, ω2, three inflow states) whose growing mode (1.3 per
/// revolution) moves mostly the phase coordinate — what the former classifier called
/// "attitude" and dropped — is reported as the largest growth, and only the multiplier
/// along the flow direction (1) is set aside.
#[test]
fn a_growing_mode_that_moves_the_phase_is_counted() {
    let flow = [1.0, 0.1, -0.05, 0.0, 0.0, 0.0];
    let growing = [0.9, 0.3, 0.2, 0.05, 0.0, 0.0];
    let mut v = DMatrix::<f64>::identity(6, 6);
    v.set_column(0, &nalgebra::DVector::from_column_slice(&flow));
    v.set_column(1, &nalgebra::DVector::from_column_slice(&growing));
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[
        1.0, 1.3, 0.4, 1e-3, 2e-3, 3e-3,
    ]));
    let m = &v * d * v.clone().try_inverse().unwrap();
    let layout = Layout {
        phase: 0,
        incidence: None,
        nutation: [1, 2],
        inflow: 3..6,
        scale: vec![1.0; 6],
    };
    let (modes, phase, along) = stability::counted_modes(&m, &flow, &layout);
    assert_eq!(modes.len(), 5, "{modes:?}");
    assert!((phase - 1.0).abs() < 1e-9 && (along - 1.0).abs() < 1e-9);
    let top = modes
        .iter()
        .max_by(|a, b| a.growth_per_rev.total_cmp(&b.growth_per_rev))
        .unwrap();
    assert!((top.growth_per_rev - 0.3).abs() < 1e-9, "{modes:?}");
}

/// Hess (1973): arms opened to about 150° or more make the boomerang unstable. At Hess's
/// launch spin (12 rev/s) and speed, α = 0, with the default hold and inflow, classic-150's
/// wobble grows every revolution and classic-140's decays; the command says so.
#[test]
fn classic_150_grows_and_140_decays_at_hess_launch() {
    for (file, grows) in [("classic-150", true), ("classic-140", false)] {
        let path = format!("boomerangs/{file}.toml");
        let csv = tempfile::NamedTempFile::new().unwrap();
        let o = bin(&[
            "stability",
            &path,
            "--spin-rev-s",
            "12",
            "--alpha-deg",
            "0",
            "--out",
            csv.path().to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        assert!(text(&o).contains("hold angular-momentum"), "{}", text(&o));
        let rows = std::fs::read_to_string(csv.path()).unwrap();
        let top = rows
            .lines()
            .skip(1)
            .filter(|l| l.ends_with(",true"))
            .map(|l| l.split(',').nth(9).unwrap().parse::<f64>().unwrap())
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(
            top > stability::NEUTRAL_GROWTH_PER_REV,
            grows,
            "{file}: {top}\n{rows}"
        );
    }
}

/// The command prints every mode and the hold, names what it sets aside, writes the CSV,
/// and rejects a bad flag with exit 2.
#[test]
fn the_command_prints_and_writes_the_modes() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("s.csv");
    let o = bin(&[
        "stability",
        "boomerangs/hess-6402.toml",
        "--reduced-spin",
        "0.8,1.2",
        "--alpha-deg",
        "0,4",
        "--hold",
        "body-axis",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(rows.starts_with(stability::CSV_HEADER));
    // 4 conditions × (5 counted modes (phase and attitude set aside: ω1, ω2 and the three
    // inflow states of the dynamic inflow) + the phase's row).
    assert_eq!(rows.lines().count(), 1 + 4 * 6, "{rows}");
    assert_eq!(rows.lines().filter(|l| l.contains(",phase,")).count(), 4);
    assert!(rows.lines().skip(1).all(|l| l.contains(",body-axis,")));
    for s in [
        "largest growth",
        "forced wobble",
        "hold body-axis",
        "set aside",
    ] {
        assert!(text(&o).contains(s), "{s}: {}", text(&o));
    }
    let o = bin(&[
        "stability",
        "boomerangs/hess-6402.toml",
        "--reduced-spin",
        "-1",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--reduced-spin"));
}

/// A periodic solve that cannot start is an error naming the condition, never a verdict.
#[test]
fn a_failed_solve_names_the_condition() {
    let rb = RigidBoomerang::new(&shipped("classic-150.toml"));
    let e = env(true, InflowModel::None);
    let c = Condition {
        speed_m_s: 28.0,
        alpha_rad: 0.0,
        reduced_spin: 0.0,
    };
    let err = stability::analyse(&rb, &e, &c, Hold::AngularMomentum).unwrap_err();
    let said = err.to_string();
    assert!(
        said.contains("Ω = 0.000") && said.contains("angular-momentum"),
        "{said}"
    );
}

/// The forced wobble of the periodic motion: none without air (the steady spin is the
/// periodic motion), and at the same condition under the body-axis hold it grows as the
/// elbow opens and (I3 − I2)/I3 falls (classic-110 < classic-140 < classic-160), while the
/// torque-free nutation of these flat bodies stays near one cycle per revolution in the
/// body.
#[test]
fn the_forced_wobble_grows_as_the_elbow_opens() {
    let free = stability::analyse(
        &RigidBoomerang::new(&shipped("classic-160.toml")),
        &env(false, InflowModel::None),
        &condition(0.8, 0.0),
        Hold::AngularMomentum,
    )
    .unwrap();
    assert!(
        free.periodic_wobble_deg < 1e-9,
        "{}",
        free.periodic_wobble_deg
    );
    assert!(!free.wobble_grows());
    let e = env(true, InflowModel::None);
    let wobble: Vec<f64> = ["classic-110.toml", "classic-140.toml", "classic-160.toml"]
        .iter()
        .map(|file| {
            let rb = RigidBoomerang::new(&shipped(file));
            let r = stability::torque_free_nutation_per_rev(&rb.inertia_kg_m2);
            assert!((r - 1.0).abs() < 0.05, "{file}: {r} cycles/rev");
            stability::analyse(&rb, &e, &condition(0.8, 0.0), Hold::BodyAxis)
                .unwrap()
                .periodic_wobble_deg
        })
        .collect();
    assert!(
        wobble[0] > 1.0 && wobble[0] < wobble[1] && wobble[1] < wobble[2],
        "{wobble:?}"
    );
}

/// The multipliers predict the motion they linearise: a small disturbance of classic-150's
/// periodic motion (Ω 0.8, α 0, no inflow, the default hold), flown on nonlinear in the
/// same held equations, grows along the fastest mode (its component along the mode's left
/// eigenvector) by the multiplier's modulus every revolution, within 1 %, whichever state
/// it disturbs. The attitude is not a state of the held problem, so the map is the same
/// every revolution.
#[test]
fn a_small_nutation_grows_as_the_largest_multiplier_says() {
    let rb = RigidBoomerang::new(&shipped("classic-150.toml"));
    let e = env(true, InflowModel::None);
    let f = stability::analyse(&rb, &e, &condition(0.8, 0.0), Hold::AngularMomentum).unwrap();
    let top = *f.largest().unwrap();
    assert!(top.growth_per_rev > 0.01, "{:?}", f.modes);
    // Left eigenvector: Mᵀ w = μ̄ w, the null vector of Mᵀ − μ̄ I.
    let n = f.monodromy.nrows();
    let m: DMatrix<Complex<f64>> = f.monodromy.transpose().map(|x| Complex::new(x, 0.0));
    let svd = (m - DMatrix::identity(n, n) * top.multiplier.conj()).svd(false, true);
    let k = (0..n)
        .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
        .unwrap();
    let v_t = svd.v_t.unwrap();
    let w: Vec<Complex<f64>> = (0..n).map(|i| v_t[(k, i)].conj()).collect();
    let along = |d: &[f64]| -> f64 {
        d.iter()
            .zip(&w)
            .map(|(x, wi)| wi.conj() * *x)
            .sum::<Complex<f64>>()
            .norm()
    };
    for c in 0..n {
        let mut d = vec![0.0; n];
        d[c] = if c == 0 { 1e-6 } else { 1e-6 * f.spin_rad_s };
        for revolutions in [1, 4] {
            let before = along(&stability::flown_deviation(
                &rb,
                &e,
                &f,
                &d,
                revolutions - 1,
            ));
            let after = along(&stability::flown_deviation(&rb, &e, &f, &d, revolutions));
            let simulated = after / before;
            assert!(
                (simulated / top.multiplier.norm() - 1.0).abs() < 0.01,
                "coordinate {c}, revolution {revolutions}: simulated {simulated} against |μ| {}",
                top.multiplier.norm()
            );
        }
    }
}

/// I1 = I2 and no 2/rev loads (tri-blade's three arms): under each hold the Floquet
/// nutation pair grows per revolution as the smoothed theory's linearisation of that hold
/// says (the symmetric top under the phase-averaged loads, with the incidence feedback of
/// the air held to L for the angular-momentum hold), within 1 % of the growth; the two
/// holds differ by the feedback the linearisation predicts, and without air they agree.
#[test]
fn three_arms_wobble_as_the_smoothed_linearisation_says() {
    let b = shipped("tri-blade.toml");
    let rigid = RigidBoomerang::new(&b);
    let e = env(true, InflowModel::None);
    for reduced_spin in [0.8, 1.0, 1.25] {
        let c = condition(reduced_spin, 3.0);
        let mut pair = Vec::new();
        for hold in [Hold::AngularMomentum, Hold::BodyAxis] {
            let f = stability::analyse(&rigid, &e, &c, hold).unwrap();
            let smoothed =
                stability::averaged_modes(&b, &e.settings, e.density_kg_m3, &c, hold).unwrap();
            let nutation: Vec<_> = f
                .modes
                .iter()
                .filter(|m| m.kind == ModeKind::Nutation)
                .collect();
            assert_eq!(nutation.len(), 2, "Ω {reduced_spin} {hold}: {:?}", f.modes);
            let expected = smoothed.nutation_growth_per_rev;
            assert!(expected < -0.01, "a measurable damping: {smoothed:?}");
            println!(
                "Ω {reduced_spin} {hold}: nutation growth per rev, Floquet {} / smoothed {expected}",
                nutation[0].growth_per_rev
            );
            for m in &nutation {
                let rel = (m.growth_per_rev - expected).abs() / expected.abs();
                assert!(
                    rel < 0.01,
                    "Ω {reduced_spin} {hold}: Floquet {} against the smoothed {expected} ({rel})",
                    m.growth_per_rev
                );
            }
            pair.push((nutation[0].growth_per_rev, expected));
        }
        let (floquet, smoothed) = (pair[0].0 - pair[1].0, pair[0].1 - pair[1].1);
        assert!(smoothed.abs() > 0.01, "the holds differ: {pair:?}");
        assert!(
            (floquet - smoothed).abs() < 0.05 * smoothed.abs(),
            "Ω {reduced_spin}: the holds differ by {floquet} (Floquet) against {smoothed}"
        );
        // In space the smoothed nutation turns at about I3/I_t per revolution.
        let i = b.inertia_principal_kg_m2;
        let s = stability::averaged_modes(&b, &e.settings, e.density_kg_m3, &c, Hold::BodyAxis)
            .unwrap();
        assert!((s.nutation_cycles_per_rev - 2.0 * i.z / (i.x + i.y)).abs() < 0.05);
    }
    let free = env(false, InflowModel::None);
    let [a, b] = [Hold::AngularMomentum, Hold::BodyAxis]
        .map(|h| stability::analyse(&rigid, &free, &condition(1.0, 3.0), h).unwrap());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert!((x.multiplier - y.multiplier).norm() < 1e-9, "{a:?} {b:?}");
    }
}

/// The torque split takes the revolution mean in space, not in the body: a torque steady in
/// space (no air, a constant world torque) is all mean and no within-revolution part, and
/// about the body's in-plane axes its RMS is the in-plane part of the torque (each axis
/// sees it at 1/rev). Taken in the body, the mean of a torque steady in space would be 0.
#[test]
fn a_torque_steady_in_space_is_all_mean_in_the_split() {
    use boomerang::flight::launch::LaunchFile;
    use nalgebra::Vector3;
    fn steady(_: &boomerang::body::equations::BodyState) -> Vector3<f64> {
        Vector3::new(0.01, 0.0, 0.0)
    }
    let b = shipped("classic-150.toml");
    let rb = RigidBoomerang::new(&b);
    let l = common::launch(LaunchFile {
        spin_rev_s: Some(12.0),
        ..Default::default()
    });
    let e = Environment {
        extra_torque_world: Some(steady),
        ..Environment::from_launch(&l, false)
    };
    let split = boomerang::studies::torque_split::torque_split(&rb, &l, &e, 4, 256).unwrap();
    assert!(split.windows.len() >= 3, "{split:?}");
    let axis = boomerang::body::equations::initial_state(&rb, &l).attitude * Vector3::z();
    let t = steady(&boomerang::body::equations::initial_state(&rb, &l));
    let in_plane = (t - axis * t.dot(&axis)).norm();
    for w in &split.windows {
        let m = w.aero_mean_rms_nm;
        assert!(w.aero_periodic_rms_nm.iter().all(|p| *p < 1e-9), "{w:?}");
        assert!(
            ((m[0].hypot(m[1]) / in_plane) - 1.0).abs() < 0.01,
            "{w:?} against {in_plane}"
        );
        assert!((w.aero_total_rms_nm[0] - m[0]).abs() < 1e-9, "{w:?}");
    }
}
