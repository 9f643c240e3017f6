//! Issue 15: real section data (polar files, Viterna–Corrigan to ±180°, Reynolds number,
//! C_m) and the `polar` command.

mod common;
use common::shipped;

use boomerang::aero::{blade_element_wrench_in, Conditions};
use boomerang::model::section::SectionPolar;
use boomerang::model::settings::ReversedLoad;
use boomerang::model::Profile;
use boomerang::smoothed::phase_average::{phase_average, phase_average_brute, MeshPoint, Rotor};
use nalgebra::Vector3;
use std::path::Path;
use std::process::{Command, Output};

fn bin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boomerang"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

fn polar_rows(args: &[&str]) -> Vec<[f64; 4]> {
    let o = bin(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("alpha_deg,cl,cd,cm"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

/// The published table comes through exactly at its own angles (Sheldahl & Klimas 1981,
/// NACA 0015 at Re 160,000: C_L 0.8322 and C_D 0.0233 at 10°, C_D 1.80 at 90°), mirrored
/// for the symmetric section, and `polar` lists every degree from −180 to 180.
#[test]
fn published_polar_comes_through_at_its_angles() {
    let rows = polar_rows(&[
        "polar",
        "boomerangs/naca0015-sheldahl.toml",
        "--profile",
        "naca0015",
    ]);
    assert_eq!(rows.len(), 361);
    assert_eq!((rows[0][0], rows[360][0]), (-180.0, 180.0));
    let at = |deg: f64| rows.iter().find(|r| r[0] == deg).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    assert!(close(at(10.0)[1], 0.8322) && close(at(10.0)[2], 0.0233));
    assert!(close(at(-10.0)[1], -0.8322) && close(at(-10.0)[2], 0.0233));
    assert!(close(at(90.0)[1], 0.09) && close(at(90.0)[2], 1.80));
    assert!(close(at(180.0)[1], 0.0) && close(at(0.0)[1], 0.0));
    assert!(
        rows.iter().all(|r| r[3] == 0.0),
        "no C_m in the table, none made up"
    );
}

/// XFOIL's files: the data at their angles and Reynolds numbers; in between a monotone
/// cubic in ln Re (within the two files' values, continuous across a file's Re), and the
/// extension to ±180° with zero lift there.
#[test]
fn xfoil_polars_interpolate_in_reynolds_number() {
    let file = "boomerangs/naca4410-xfoil.toml";
    let at = |re: &str| polar_rows(&["polar", file, "--profile", "naca4410", "--reynolds", re]);
    let (lo, hi, mid) = (
        at("5e4"),
        at("1e5"),
        at(&format!("{}", (5e4f64 * 1e5).sqrt())),
    );
    let (below, above) = (at("99990"), at("100010"));
    // Re 1e5, α = 4°: the row XFOIL wrote (CL 0.8937, CD 0.01818, CM −0.1046).
    let r = hi.iter().find(|r| r[0] == 4.0).unwrap();
    assert!(
        (r[1] - 0.8937).abs() < 1e-9
            && (r[2] - 0.01818).abs() < 1e-9
            && (r[3] + 0.1046).abs() < 1e-9
    );
    for k in 0..361 {
        for c in 1..4 {
            let (a, b) = (lo[k][c].min(hi[k][c]), lo[k][c].max(hi[k][c]));
            assert!(
                mid[k][c] >= a - 1e-12 && mid[k][c] <= b + 1e-12,
                "α {} col {c}",
                mid[k][0]
            );
            assert!(
                (below[k][c] - above[k][c]).abs() < 1e-3,
                "α {} col {c}: a jump at 1e5",
                mid[k][0]
            );
        }
    }
    assert!(hi[0][1].abs() < 1e-9 && hi[360][1].abs() < 1e-9);
    // Flat-plate drag near 90°: C_D,max = 1.11 + 0.018 × 6.7.
    let d90 = hi.iter().find(|r| r[0] == 90.0).unwrap()[2];
    assert!((d90 - (1.11 + 0.018 * 6.7)).abs() < 1e-9, "{d90}");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

const BOOMERANG: &str = r#"
name = "t"
handedness = "right"
thickness_m = 0.006
density_kg_m3 = 700.0
[profiles.p]
kind = "polar-file"
PROFILE
[v_shape]
arm_length_m = 0.3
elbow_angle_deg = 110.0
root_chord_m = 0.05
tip_chord_m = 0.04
root_zero_lift_deg = 4.0
tip_zero_lift_deg = 2.0
profile = "p"
"#;

/// Bad section data are refused with the polar file, the line and what was expected (or
/// the boomerang file's field), exit 2, before anything flies.
#[test]
fn bad_polar_files_are_refused_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let xfoil = std::fs::read_to_string("boomerangs/polars/naca4410-re100000.pol").unwrap();
    write(dir.path(), "good.pol", &xfoil);
    let first_row = xfoil
        .lines()
        .position(|l| l.trim_start().starts_with("0.000"))
        .unwrap();
    let mut dup: Vec<&str> = xfoil.lines().collect();
    dup.push(dup[first_row]);
    write(dir.path(), "dup.pol", &dup.join("\n"));
    write(
        dir.path(),
        "nan.csv",
        "alpha_deg,cl,cd\n0,0.1,0.01\n5,NaN,0.02\n10,0.9,0.03\n",
    );
    write(
        dir.path(),
        "narrow.csv",
        "alpha_deg,cl,cd\n0,0.1,0.01\n2,0.3,0.01\n4,0.5,0.02\n",
    );
    let dup_line = format!(":{}", dup.len());
    let cases: [(&str, &str, Vec<&str>); 8] = [
        (
            "path = \"missing.pol\"\naspect_ratio = 6",
            "missing.pol",
            vec!["readable"],
        ),
        (
            "path = \"dup.pol\"\naspect_ratio = 6",
            "dup.pol",
            vec![&dup_line, "each angle once"],
        ),
        (
            "path = \"nan.csv\"\naspect_ratio = 6",
            "nan.csv:3",
            vec!["finite CL"],
        ),
        (
            "path = \"narrow.csv\"\naspect_ratio = 6",
            "narrow.csv",
            vec!["at least 10°"],
        ),
        (
            "path = \"good.pol\"",
            "profiles.p.aspect_ratio",
            vec!["cd_max"],
        ),
        (
            "path = \"good.pol\"\naspect_ratio = 6\ncd_max = 1.3",
            "profiles.p.cd_max",
            vec!["not both"],
        ),
        (
            "path = [\"good.pol\", \"good.pol\"]\nreynolds = [1e5]\naspect_ratio = 6",
            "profiles.p.reynolds",
            vec!["one Reynolds number per file"],
        ),
        (
            "path = \"good.pol\"\nreynolds = [3e5]\naspect_ratio = 6",
            "profiles.p.reynolds[0]",
            vec!["states"],
        ),
    ];
    for (profile, names, wants) in cases {
        let toml = dir.path().join("b.toml");
        std::fs::write(&toml, BOOMERANG.replace("PROFILE", profile)).unwrap();
        let out = dir.path().join("f.csv");
        let o = bin(&[
            "fly",
            toml.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{profile}: {err}");
        assert!(err.contains(names), "{profile}: wants {names} in {err}");
        for w in wants {
            assert!(err.contains(w), "{profile}: wants {w} in {err}");
        }
        assert!(!out.exists(), "no partial output");
    }
}

/// C_m acts about the quarter chord, nose up about chord × normal: the torque differs from
/// the same polar without C_m by exactly ½ρq²c²s C_m(α) (chord × z) summed over elements,
/// and no force changes.
#[test]
fn pitching_moment_is_applied_about_the_quarter_chord() {
    let b = shipped("naca4410-xfoil.toml");
    let mut without = b.aero.clone();
    let Profile::Section(s) = &without.profiles[0] else {
        panic!("section data")
    };
    let mut polars = s.polars().to_vec();
    for g in &mut polars {
        for n in &mut g.nodes {
            n[4] = 0.0;
            n[5] = 0.0;
        }
    }
    without.profiles[0] = Profile::Section(SectionPolar::new(s.reynolds().to_vec(), polars, false));
    let (v, w) = (Vector3::new(-20.0, 3.0, -2.0), Vector3::new(0.0, 0.0, 70.0));
    let (rho, c) = (1.2, &Conditions::PLAIN);
    let with = blade_element_wrench_in(&b.aero, &v, &w, rho, c);
    let bare = blade_element_wrench_in(&without, &v, &w, rho, c);
    assert!((with.force_n - bare.force_n).norm() < 1e-12);
    let mut expected = Vector3::zeros();
    for el in &b.aero.elements {
        let u = v + w.cross(&el.pos_body_m);
        let (u_c, u_n) = (u.dot(&el.chord_dir_body), u.z);
        let q2 = u_c * u_c + u_n * u_n;
        let re = rho * q2.sqrt() * el.chord_m / boomerang::MU_AIR_PA_S;
        let alpha = (-u_n).atan2(u_c) + el.zero_lift_rad;
        let (_, _, cm) = b.aero.profiles[0].coefficients_at(alpha, re);
        expected += el.chord_dir_body.cross(&Vector3::z())
            * (0.5 * rho * q2 * el.chord_m * el.chord_m * el.span_m * cm);
    }
    let got = with.torque_nm - bare.torque_nm;
    assert!(
        (got - expected).norm() < 1e-12 * (1.0 + expected.norm()),
        "{got} vs {expected}"
    );
    assert!(expected.norm() > 1e-4, "the test sees a moment: {expected}");
}

/// Reversed flow: a polar with C_m keeps its load at the quarter chord (the moment holds
/// the centre of pressure's move), one without moves it as `--reversed-load` says.
#[test]
fn reversed_load_point_applies_only_without_a_moment() {
    let (v, w) = (Vector3::new(40.0, 5.0, -2.0), Vector3::new(0.0, 0.0, 40.0));
    let at = |b: &boomerang::Boomerang, load| {
        let c = Conditions {
            reversed_load: load,
            ..Conditions::PLAIN
        };
        blade_element_wrench_in(&b.aero, &v, &w, 1.2, &c).torque_nm
    };
    let cm = shipped("naca4410-xfoil.toml");
    assert_eq!(
        at(&cm, ReversedLoad::Upstream),
        at(&cm, ReversedLoad::Leading)
    );
    let plain = shipped("naca0015-sheldahl.toml");
    assert!((at(&plain, ReversedLoad::Upstream) - at(&plain, ReversedLoad::Leading)).norm() > 1e-4);
}

/// The Reynolds number is each element's own: with one polar, loads scale exactly with
/// density; with polars at several Reynolds numbers, doubling the density (doubling every
/// element's Re) changes the coefficients too.
#[test]
fn loads_follow_each_elements_reynolds_number() {
    let (v, w) = (Vector3::new(-20.0, 3.0, -2.0), Vector3::new(0.0, 0.0, 70.0));
    let f = |b: &boomerang::Boomerang, rho: f64| {
        blade_element_wrench_in(&b.aero, &v, &w, rho, &Conditions::PLAIN).force_n
    };
    let single = shipped("naca0015-sheldahl.toml");
    assert!((f(&single, 2.4) - 2.0 * f(&single, 1.2)).norm() < 1e-12 * f(&single, 2.4).norm());
    let multi = shipped("naca4410-xfoil.toml");
    let ratio = (f(&multi, 2.4) - 2.0 * f(&multi, 1.2)).norm() / f(&multi, 2.4).norm();
    assert!(ratio > 1e-3, "{ratio}");
}

/// The smoothed tables' exact phase average against the plain rectangle rule on section
/// data (C¹ but not analytic: the tables cut them into 0.05-rad pieces), to 2e-6 of the
/// largest component as on Hess's profile.
#[test]
fn phase_average_of_section_data_agrees_with_brute_force() {
    for name in ["naca0015-sheldahl.toml", "naca4410-xfoil.toml"] {
        let b = shipped(name);
        for (spin, alpha_deg) in [(0.8, 0.0), (0.8, 10.0), (1.5, 5.0), (3.0, 20.0)] {
            let a = f64::to_radians(alpha_deg);
            let exact = phase_average(
                &Rotor::new(&b.aero, b.radius_m, 1.0),
                MeshPoint::new(spin, a),
            );
            let brute = phase_average_brute(
                &Rotor::new(&b.aero, b.radius_m, 1.0),
                MeshPoint::new(spin, a),
                100_000,
            );
            let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for k in 0..6 {
                assert!(
                    (exact[k] - brute[k]).abs() < 2e-6 * scale,
                    "{name} Ω {spin} α {alpha_deg} comp {k}: {} vs {}",
                    exact[k],
                    brute[k]
                );
            }
        }
    }
}

/// The section's kinks in α are where it says: each named angle is one where some
/// coefficient's slope in α jumps at a Reynolds number between the files (the ln Re
/// interpolation's limiter), and midway between two named angles in the data's range no
/// slope jumps.
#[test]
fn section_kinks_are_where_the_slopes_jump() {
    let b = shipped("naca4410-xfoil.toml");
    let Profile::Section(p) = &b.aero.profiles[0] else {
        panic!("naca4410-xfoil has section data");
    };
    let re = p.reynolds();
    let between: Vec<f64> = re.windows(2).map(|w| (w[0] * w[1]).sqrt()).collect();
    // The largest change of one-sided slope across α over δ: a kink's stays as δ shrinks,
    // a smooth curve's shrinks with δ.
    let jump = |alpha: f64, delta: f64| {
        let mut worst = 0.0f64;
        for &r in &between {
            let at = |a: f64| {
                let (l, d, m) = p.at(a, r);
                [l, d, m]
            };
            let (lo, mid, hi) = (at(alpha - delta), at(alpha), at(alpha + delta));
            for c in 0..3 {
                let (left, right) = ((mid[c] - lo[c]) / delta, (hi[c] - mid[c]) / delta);
                worst = worst.max((right - left).abs());
            }
        }
        worst
    };
    let range = f64::to_radians(-20.0)..f64::to_radians(20.0);
    let kinks: Vec<f64> = p
        .kink_angles()
        .iter()
        .copied()
        .filter(|a| range.contains(a))
        .collect();
    assert!(kinks.len() >= 10, "{} kinks in ±20°", kinks.len());
    for &k in &kinks {
        let (wide, narrow) = (jump(k, 1e-5), jump(k, 1e-6));
        assert!(
            narrow > 1e-3 && narrow > 0.5 * wide,
            "no kink at {}°: {narrow} over 1e-6 rad, {wide} over 1e-5",
            k.to_degrees()
        );
    }
    for w in kinks.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let (wide, narrow) = (jump(mid, 1e-5), jump(mid, 1e-6));
        assert!(
            narrow < 0.2 * wide + 1e-7,
            "a kink at {}°: {narrow} over 1e-6 rad, {wide} over 1e-5",
            mid.to_degrees()
        );
    }
}

/// Gauss–Legendre stations: exact for spanwise loads polynomial to degree 2n − 1, and a
/// file asking for them gets elements whose spans add up to the arm's length.
#[test]
fn gauss_legendre_stations_integrate_polynomials_exactly() {
    use boomerang::model::boomerang::gauss_legendre_stations;
    for n in [1, 2, 4, 6, 8, 12, 24] {
        let st = gauss_legendre_stations(n);
        assert_eq!(st.len(), n);
        for k in 0..2 * n {
            let sum: f64 = st.iter().map(|(t, w)| w * t.powi(k as i32)).sum();
            assert!(
                (sum - 1.0 / (k as f64 + 1.0)).abs() < 1e-13,
                "n {n} degree {k}: {sum}"
            );
        }
        assert!(st.iter().all(|(t, _)| *t > 0.0 && *t < 1.0));
        // The midpoint rule is not: degree 2 already misses by 1/(12 n²).
        let mid: f64 = (0..n)
            .map(|k| ((k as f64 + 0.5) / n as f64).powi(2) / n as f64)
            .sum();
        assert!((mid - 1.0 / 3.0 + 1.0 / (12.0 * (n * n) as f64)).abs() < 1e-13);
    }
    let text = std::fs::read_to_string("boomerangs/naca4410-xfoil.toml").unwrap();
    let gl = text.replace("elements_per_arm = 16", "elements_per_arm = 6");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
    let b = boomerang::Boomerang::from_toml_str(&gl, &dir.join("gl.toml")).unwrap();
    assert_eq!(b.aero.elements.len(), 12);
    let span: f64 = b.aero.elements.iter().map(|e| e.span_m).sum();
    assert!((span - 0.6).abs() < 1e-12, "{span}");
    let bad = text.replace(
        "element_stations = \"gauss-legendre\"",
        "element_stations = \"gauss\"",
    );
    let e = boomerang::Boomerang::from_toml_str(&bad, &dir.join("bad.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("element_stations") && e.contains("gauss-legendre"),
        "{e}"
    );
}

/// The shipped section boomerangs' element layout is converged where 24 equal strips per
/// arm are not: on naca0015-sheldahl's flight (rigid, rtol 1e-10) its 16 Gauss–Legendre
/// stations per arm land within 2 mm of 32 stations (measured 0.4 mm), 24 equal strips
/// more than 1 cm away (measured 26 mm).
#[test]
fn shipped_section_layout_is_converged_in_element_count() {
    use boomerang::models::{self, Compiled, Model, ModelConfig};
    let text = std::fs::read_to_string("boomerangs/naca0015-sheldahl.toml").unwrap();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
    let landing = |text: &str| {
        let b = boomerang::Boomerang::from_toml_str(text, &dir.join("layout.toml")).unwrap();
        let cfg = ModelConfig {
            rtol: Some(1e-10),
            ..ModelConfig::new(Model::Rigid)
        };
        let f = models::fly(&Compiled::new(b), &common::launch(Default::default()), &cfg).unwrap();
        let p = f.touchdown().1;
        Vector3::new(p[0], p[1], 0.0)
    };
    let shipped = landing(&text);
    let finer = landing(&text.replace("elements_per_arm = 16", "elements_per_arm = 32"));
    let equal = landing(
        &text
            .replace(
                "element_stations = \"gauss-legendre\"",
                "element_stations = \"equal\"",
            )
            .replace("elements_per_arm = 16", "elements_per_arm = 24"),
    );
    let (off, equal_off) = ((shipped - finer).norm(), (equal - finer).norm());
    eprintln!("16 Gauss–Legendre stations {off:.5} m from 32; 24 equal strips {equal_off:.5} m");
    assert!(off < 2e-3, "{off}");
    assert!(equal_off > 1e-2, "{equal_off}");
}

/// The shipped return launches of the section boomerangs come back in the full body, as
/// their files say: out beyond the competition's 20 m and down within arm's reach (1 m)
/// of the thrower (measured 3 mm and 1 mm).
#[test]
fn shipped_return_launches_come_back() {
    use boomerang::flight::launch::{Launch, LaunchFile};
    use boomerang::models::{self, Compiled, Model, ModelConfig};
    for (b, l) in [
        ("naca0015-sheldahl.toml", "naca0015-sheldahl-return.toml"),
        ("naca4410-xfoil.toml", "naca4410-xfoil-return.toml"),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("boomerangs/launches")
            .join(l);
        let launch = Launch::resolve(&LaunchFile::load(&path).unwrap(), &path).unwrap();
        let f = models::fly(
            &Compiled::new(shipped(b)),
            &launch,
            &ModelConfig::new(Model::Rigid),
        )
        .unwrap();
        let p = f.touchdown().1;
        let miss = (p[0] - launch.position_m[0]).hypot(p[1] - launch.position_m[1]);
        eprintln!(
            "{b} on {l}: out {:.2} m, lands {miss:.4} m from the thrower",
            f.max_range_m()
        );
        assert!(f.max_range_m() > 20.0, "{b}: {}", f.max_range_m());
        assert!(miss < 1.0, "{b}: {miss}");
    }
}

/// Azuma et al. 2004's Fig. 5, merged from the three digitised curves into one polar file:
/// the merged file passes through every digitised point of each curve (linear between its
/// rows, as the paper's piecewise-linear model is), but for Cd.csv's rows at ±180° (0, the
/// digitisation's end points), which read the periodic interpolation of their neighbours.
#[test]
fn azumas_polar_passes_through_every_digitised_point() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/polars");
    let read = |p: &Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with("alpha"))
            .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
            .collect()
    };
    let merged = read(&dir.join("azuma-2004-fig5.csv"));
    let at = |col: usize, a: f64| -> f64 {
        let k = merged.iter().position(|r| r[0] >= a - 1e-9).unwrap();
        if (merged[k][0] - a).abs() < 1e-6 || k == 0 {
            return merged[k][col];
        }
        let (p, q) = (&merged[k - 1], &merged[k]);
        p[col] + (a - p[0]) / (q[0] - p[0]) * (q[col] - p[col])
    };
    let mut checked = 0;
    for (file, col) in [("Cl.csv", 1), ("Cd.csv", 2), ("Cm.csv", 3)] {
        for row in read(&dir.join("azuma-2004-fig5").join(file)) {
            if file == "Cd.csv" && row[0].abs() == 180.0 {
                assert!((at(col, row[0]) - 0.0201).abs() < 1e-4, "C_d at {}", row[0]);
                continue;
            }
            assert!(
                (at(col, row[0]) - row[1]).abs() < 1e-8,
                "{file} at {}°: merged {} against {}",
                row[0],
                at(col, row[0]),
                row[1]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 22 + 92 + 65);
    // The file the boomerang flies on is this one, with its C_m.
    let b = shipped("azuma-2004.toml");
    assert!(b.aero.profiles[0].carries_moment());
}
