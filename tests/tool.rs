//! Issue 6: compare, plots, sweeps (resume, shards), return search, through the binary.

mod common;
use common::{bin, text};

use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn compare_prints_the_models_and_draws_both_sheets() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("paths.svg");
    let table = dir.path().join("compare.csv");
    let o = bin(&[
        "compare",
        "boomerangs/hess-6402.toml",
        "--models",
        "smoothed,rigid",
        "--t-max-s",
        "0.5",
        "--plot",
        s(&plot),
        "--out",
        s(&table),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("smoothed") && out.contains("rigid"), "{out}");
    for f in [plot.clone(), dir.path().join("paths-series.svg")] {
        let svg = std::fs::read_to_string(&f).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("hess-6402"),
            "{}",
            f.display()
        );
    }
    let csv = std::fs::read_to_string(&table).unwrap();
    assert!(csv.starts_with("model,flight_time_s,landing_x_m"));
    assert_eq!(csv.lines().count(), 3);
    // The smoothed row is the reference: its own differences are zero.
    let first: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(first[0], "smoothed");
    assert_eq!(first[8].parse::<f64>().unwrap(), 0.0);
    // The smoothed disk has no nutation: an empty field, as in sweep CSVs (not NaN).
    assert_eq!(first[7], "", "{csv}");
    let second: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert!(second[7].parse::<f64>().unwrap() >= 0.0, "{csv}");
}

#[test]
fn fly_plot_writes_png_and_refuses_other_extensions() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("f.png");
    let o = bin(&["fly", "boomerangs/hess-6402.toml", "--plot", s(&png)]);
    assert!(o.status.success(), "{}", text(&o));
    for f in [png.clone(), dir.path().join("f-series.png")] {
        let bytes = std::fs::read(&f).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{}", f.display());
    }
    let bad = dir.path().join("f.jpg");
    let o = bin(&["fly", "boomerangs/hess-6402.toml", "--plot", s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--plot") && !bad.exists());
}

fn rows(p: &PathBuf) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect()
}

#[test]
fn sweep_resumes_and_shards_are_disjoint() {
    let dir = tempfile::tempdir().unwrap();
    let args = |out: &Path, extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "boomerangs/classic-110.toml",
            "--vary",
            "spin_rev_s=8:16:3",
            "--vary",
            "elbow_angle_deg=100:140:2",
            "--no-progress",
            "--out",
        ];
        a.push(s(out));
        a.extend_from_slice(extra);
        a.iter().map(|x| x.to_string()).collect::<Vec<_>>()
    };
    let full = dir.path().join("full.csv");
    let o = bin(&args(&full, &[])
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert!(o.status.success(), "{}", text(&o));
    // Each boomerang compiled once: the file as given and one per elbow angle.
    assert!(text(&o).contains("boomerangs compiled: 3 "), "{}", text(&o));
    let all = rows(&full);
    assert_eq!(all.len(), 6);
    let header = std::fs::read_to_string(&full)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    assert!(
        header.starts_with("run,spin_rev_s,elbow_angle_deg,flight_time_s,"),
        "{header}"
    );
    // A re-run skips everything and leaves the file as it was.
    let o = bin(&args(&full, &[])
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert!(text(&o).contains("0 new, 6 skipped"), "{}", text(&o));
    assert_eq!(rows(&full).len(), 6);
    // A killed sweep: keep two rows, re-run, the rest is filled in with the same values.
    let partial = dir.path().join("partial.csv");
    let mut kept = vec![header.clone()];
    kept.extend(all.iter().take(2).cloned());
    // A killed sweep leaves its manifest beside the rows; its last row may be cut short.
    let half = &all[2][..all[2].len() / 2];
    std::fs::write(&partial, kept.join("\n") + "\n" + half).unwrap();
    std::fs::copy(
        dir.path().join("full.csv.manifest"),
        dir.path().join("partial.csv.manifest"),
    )
    .unwrap();
    let o = bin(&args(&partial, &[])
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert!(text(&o).contains("4 new, 2 skipped"), "{}", text(&o));
    // Once every run is in, the rows are in run order, resumed or not.
    let run_order = |rs: &[String]| -> Vec<usize> {
        rs.iter()
            .map(|r| r.split(',').next().unwrap().parse().unwrap())
            .collect()
    };
    assert_eq!(run_order(&all), (0..6).collect::<Vec<_>>());
    assert_eq!(run_order(&rows(&partial)), (0..6).collect::<Vec<_>>());
    let mut a = all.clone();
    let mut b = rows(&partial);
    a.sort();
    b.sort();
    assert_eq!(a, b);
    // Rows made another way are not reused: another model is refused, naming it, and
    // --restart starts over.
    let o = bin(&args(&full, &["--model", "vassberg"])
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("a different model"), "{}", text(&o));
    assert_eq!(rows(&full).len(), 6);
    let o = bin(&args(&full, &["--model", "vassberg", "--restart"])
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert!(text(&o).contains("6 new, 0 skipped"), "{}", text(&o));
    // Three shards: disjoint, and together the whole sweep.
    let mut union = Vec::new();
    for i in 1..=3 {
        let p = dir.path().join(format!("shard{i}.csv"));
        let shard = format!("{i}/3");
        let o = bin(&args(&p, &["--shard", &shard])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>());
        assert!(o.status.success(), "{}", text(&o));
        union.extend(rows(&p));
    }
    union.sort();
    assert_eq!(union, a);
}

#[test]
fn sweep_refuses_bad_arguments_without_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    for bad in [
        vec!["--vary", "spin=1:2:3"],
        vec!["--vary", "spin_rev_s=1:2"],
        vec!["--vary", "spin_rev_s=-1:2:3"],
        vec!["--vary", "spin_rev_s=8:9:2", "--shard", "4/3"],
        vec!["--vary", "elbow_angle_deg=90:100:2"],
    ] {
        let mut a = vec![
            "sweep",
            "boomerangs/hess-6402.toml",
            "--out",
            s(&out),
            "--no-progress",
        ];
        a.extend(bad.iter());
        let o = bin(&a);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", text(&o));
        assert!(!out.exists(), "{bad:?} wrote output");
        assert!(text(&o).contains("field"), "{bad:?}: {}", text(&o));
    }
}

#[test]
fn return_search_reduces_the_miss_distance() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("found.toml");
    let o = bin(&[
        "return",
        "boomerangs/hess-6402.toml",
        "--free",
        "theta_deg,psi_deg",
        "--max-flights",
        "60",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let t = String::from_utf8_lossy(&o.stdout);
    let num = |key: &str| -> f64 {
        let line = t
            .lines()
            .find(|l| l.contains(key))
            .unwrap_or_else(|| panic!("{key} in {t}"));
        line.split_whitespace()
            .find_map(|w| w.parse::<f64>().ok())
            .unwrap()
    };
    let (start, found) = (num("start: miss distance"), num("miss distance:"));
    assert!(found < start, "{found} vs {start}");
    // A miss beyond arm's reach is called what it is.
    assert_eq!(t.contains("no return found"), found > 1.0, "{t}");
    // A disk tilted past vertical is said to be; the file says how it was found.
    let written = std::fs::read_to_string(&out).unwrap();
    let theta: f64 = written
        .lines()
        .find_map(|l| l.strip_prefix("theta_deg = "))
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert_eq!(t.contains("past vertical"), theta > 90.0, "{t}");
    assert_eq!(written.contains("past vertical"), theta > 90.0, "{written}");
    assert!(
        written.starts_with(
            "# found by `boomerang return boomerangs/hess-6402.toml --model smoothed`"
        ),
        "{written}"
    );
    // The launch written flies to that miss distance.
    let o = bin(&["fly", "boomerangs/hess-6402.toml", "--launch", s(&out)]);
    let d = String::from_utf8_lossy(&o.stdout);
    let dist: f64 = d
        .lines()
        .find(|l| l.starts_with("distance from thrower"))
        .and_then(|l| l.split_whitespace().nth(3))
        .and_then(|x| x.parse().ok())
        .unwrap();
    assert!((dist - found).abs() < 1e-3, "{dist} vs {found}");
}

/// Outputs are checked before anything flies, and written whole: `fly --out p.csv --plot
/// nodir/p.svg` refuses at once and writes no CSV; a good run leaves no temporary files.
#[test]
fn outputs_are_checked_first_and_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let svg = dir.path().join("nodir").join("p.svg");
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--t-max-s",
        "0.2",
        "--out",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("nodir"), "{}", text(&o));
    assert!(!csv.exists());
    let svg = dir.path().join("p.svg");
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--t-max-s",
        "0.2",
        "--out",
        s(&csv),
        "--plot",
        s(&svg),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["p-series.svg", "p.csv", "p.svg"]);
}

/// Every run ends in bounded time and memory (each of these hung or aborted before): limits
/// checked up front with exit 2, an evaluation budget in the adaptive integrators with exit 1
/// saying when and why.
#[test]
fn absurd_inputs_end_quickly_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let cases: [(&[&str], i32, &str); 5] = [
        (
            &[
                "fly",
                "boomerangs/hess-6402.toml",
                "--spin-rev-s",
                "123456789",
            ],
            // Once a failure after the evaluation bound; blade tips past the speed of
            // sound are refused up front now.
            2,
            "speed of sound",
        ),
        (
            &[
                "fly",
                "boomerangs/hess-6402.toml",
                "--model",
                "rigid",
                "--gravity-m-s2",
                "0",
                "--t-max-s",
                "1e9",
            ],
            2,
            "t_max_s",
        ),
        (
            &[
                "fly",
                "boomerangs/hess-6402.toml",
                "--model",
                "rapier",
                "--dt-s",
                "1e-9",
            ],
            2,
            "--dt-s",
        ),
        (
            &[
                "fly",
                "boomerangs/hess-6402.toml",
                "--output-interval-s",
                "1e-9",
            ],
            2,
            "output_interval_s",
        ),
        (
            &[
                "sweep",
                "boomerangs/hess-6402.toml",
                "--vary",
                "spin_rev_s=8:16:1000000000",
                "--out",
                s(&out),
            ],
            2,
            "--vary",
        ),
    ];
    for (args, code, field) in cases {
        let o = bin(args);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(field), "{args:?}: {}", text(&o));
        assert!(o.stdout.is_empty(), "{args:?}: no partial output");
    }
    assert!(!out.exists());
}

/// Strict input: extra coordinates are refused in files as the flags refuse them, values
/// are printed as written, `return` needs a flight, `--out -` is standard output, and
/// `inspect` spells the handedness as the file does.
#[test]
fn strict_input_and_plain_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let launch = dir.path().join("l.toml");
    for (content, what) in [
        ("position_m = [0.0, 0.0, 2.0, 9.0]\n", "expected 3 numbers"),
        (
            "omega_body_rad_s = [1.0, 2.0, 70.0, 1.0]\n",
            "expected 3 numbers",
        ),
    ] {
        std::fs::write(&launch, content).unwrap();
        let o = bin(&[
            "fly",
            "boomerangs/hess-6402.toml",
            "--launch",
            s(&launch),
            "--model",
            "rigid",
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(
            text(&o).contains(what) && text(&o).contains(s(&launch)),
            "{}",
            text(&o)
        );
    }
    let base = std::fs::read_to_string("boomerangs/hess-6402.toml").unwrap();
    let bad = dir.path().join("b.toml");
    std::fs::write(
        &bad,
        base.replace(
            "position_m = [-0.0130, 0.0636]",
            "position_m = [-0.0130, 0.0636, 1.0]",
        ),
    )
    .unwrap();
    let o = bin(&["inspect", s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("expected 2 numbers"), "{}", text(&o));
    std::fs::write(&bad, base.replace("mass_kg = 0.175", "mass_kg = 1e-30")).unwrap();
    let o = bin(&["inspect", s(&bad)]);
    assert!(text(&o).contains("got 1e-30"), "{}", text(&o));
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--output-interval-s",
        "1e-9",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("got 1e-9"), "{}", text(&o));
    let o = bin(&["return", "boomerangs/hess-6402.toml", "--max-flights", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--max-flights"), "{}", text(&o));
    // One flight cannot find the return the default launch misses by metres: said plainly,
    // and the search announces itself before it starts.
    // No return is exit status 1 (issue 40).
    let o = bin(&["return", "boomerangs/hess-6402.toml", "--max-flights", "1"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("error: no return found"),
        "{}",
        text(&o)
    );
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("searching for a return"),
        "{}",
        text(&o)
    );
    let o = bin(&[
        "tables",
        "boomerangs/hess-6402.toml",
        "--alpha-deg",
        "0,5",
        "--reduced-spin",
        "1,2",
        "--out",
        "-",
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("alpha_deg,reduced_spin,"));
    assert!(!Path::new("-").exists());
    // One reduced spin is a fair request: the rows are the same as on a wider mesh.
    let o1 = bin(&[
        "tables",
        "boomerangs/hess-6402.toml",
        "--alpha-deg",
        "0,5",
        "--reduced-spin",
        "1",
    ]);
    assert!(o1.status.success(), "{}", text(&o1));
    let rows = |o: &std::process::Output| -> Vec<String> {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip(1)
            .filter(|l| l.split(',').nth(1) == Some("1"))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(rows(&o1).len(), 2, "{}", text(&o1));
    assert_eq!(rows(&o1), rows(&o));
    let o = bin(&["inspect", "boomerangs/lefty-110.toml"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("handedness       left,"));
}

/// Summaries say what the last row is: a landing, a rest, or where the time ran out.
#[test]
fn summaries_name_how_the_flight_ended() {
    let o = bin(&["fly", "boomerangs/hess-6402.toml", "--t-max-s", "0.5"]);
    let t = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        t.contains("c.m. at the time limit") && !t.contains("landing point"),
        "{t}"
    );
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--model",
        "rapier",
        "--no-aero",
        "--launch",
        "boomerangs/launches/impact/1-flat-drop.toml",
    ]);
    let t = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        t.contains("rest point (c.m.)") && !t.contains("landing point"),
        "{t}"
    );
    // A drop without air: no warning about the aerodynamics' speed range.
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!err.contains("warning"), "{err}");
    assert!(!t.contains("none at none"), "{t}");
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--model",
        "rapier",
        "--t-max-s",
        "0.5",
    ]);
    let t = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        t.contains("first contact           none (no contact with the ground)"),
        "{t}"
    );
}

/// A launch file given as the boomerang gets a hint; absurd but finite launches a warning;
/// every file written is announced.
#[test]
fn hints_warnings_and_announcements() {
    let o = bin(&["inspect", "boomerangs/launches/hess-default.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("this looks like a launch file"),
        "{}",
        text(&o)
    );
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("f.csv");
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--spin-rev-s",
        "100",
        "--t-max-s",
        "0.1",
        "--out",
        s(&csv),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning: spin 100 rev/s"), "{err}");
    assert!(err.contains(&format!("wrote {}", csv.display())), "{err}");
}

/// `return` reports every flight as it goes (its progress bar): one report per flight, in
/// order, with the best miss so far never rising and ending at the miss it reports.
#[test]
fn return_search_reports_each_flight() {
    use boomerang::flight::launch::hess_default;
    use boomerang::models::{Compiled, Model, ModelConfig};
    let c = Compiled::load(std::path::Path::new("boomerangs/hess-6402.toml")).unwrap();
    let mut seen = Vec::new();
    let found = boomerang::studies::returning::find_return(
        &c,
        &hess_default(),
        std::path::Path::new("test"),
        &ModelConfig::new(Model::Smoothed),
        &boomerang::studies::returning::Search {
            free: (&["theta_deg".to_string(), "psi_deg".to_string()]).to_vec(),
            max_flights: 12,
            min_range_m: 0.0,
            release_phases: 1,
        },
        &mut |p| seen.push(p),
    )
    .unwrap();
    assert_eq!(seen.len(), 12, "one report per flight, the budget kept");
    assert_eq!(found.flights, 12);
    for (k, p) in seen.iter().enumerate() {
        assert_eq!(p.flights, k + 1);
    }
    assert!(seen
        .windows(2)
        .all(|w| w[1].best_miss_m <= w[0].best_miss_m));
    assert!((seen.last().unwrap().best_miss_m - found.miss_m).abs() < 1e-9);
    assert!((seen[0].best_miss_m - found.start_miss_m).abs() < 1e-12);
}

/// `--free-flight rk4` needs the accurate rotation (native leaves everything to Rapier).
#[test]
fn free_flight_rk4_is_refused_with_native_gyro() {
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--model",
        "rapier",
        "--free-flight",
        "rk4",
        "--rapier-gyro",
        "native",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--free-flight"), "{}", text(&o));
}

/// `--min-range-m`: from a throw into the ground near the feet, a search that requires
/// nothing (the default) settles for a drop at the feet and says how far it went; one that
/// requires the competition's 20 m never reports such a drop as a return (measured: 0.70 m
/// out and back without; the start, 8.4 m out and flagged, with 20).
#[test]
fn return_search_needs_the_boomerang_to_go_out() {
    let run = |min: &str| {
        let o = bin(&[
            "return",
            "boomerangs/hess-6402.toml",
            "--no-progress",
            "--speed-m-s",
            "12",
            "--alpha-deg",
            "-40",
            "--free",
            "spin_rev_s,speed_m_s,theta_deg,psi_deg,alpha_deg",
            "--max-flights",
            "150",
            "--min-range-m",
            min,
        ]);
        // A search without a return says so and exits 1 (issue 40).
        let none = text(&o).contains("error: no return found");
        assert_eq!(
            o.status.code(),
            Some(if none { 1 } else { 0 }),
            "{}",
            text(&o)
        );
        let out = text(&o);
        let value = |key: &str| -> f64 {
            let line = out.lines().find(|l| l.starts_with(key)).unwrap();
            line[key.len()..]
                .trim()
                .trim_end_matches(" m")
                .parse()
                .unwrap()
        };
        (value("miss distance:"), value("maximum range:"), out)
    };
    let (miss, range, _) = run("0");
    assert!(
        miss < 1.0 && range < 5.0,
        "a drop at the feet: {miss} m, {range} m out"
    );
    let (_, range, out) = run("20");
    assert!(range >= 20.0 || out.contains("no return found"), "{out}");
}

/// `bench --launch` belongs to `--speed-goals` (as before issue 47) or `--full-body-levers`,
/// and a launch file that cannot be read stops the benchmark before any flight, naming the
/// file, under either.
#[test]
fn bench_launch_needs_speed_goals_and_a_readable_file() {
    let o = bin(&["bench", "--launch", "boomerangs/launches/hess-default.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--speed-goals"), "{}", text(&o));
    assert!(text(&o).contains("--full-body-levers"), "{}", text(&o));
    let o = bin(&[
        "bench",
        "boomerangs/naca4410-xfoil.toml",
        "--speed-goals",
        "--launch",
        "no-such-launch.toml",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no-such-launch.toml"), "{}", text(&o));
    let o = bin(&[
        "bench",
        "boomerangs/naca4410-xfoil.toml",
        "--full-body-levers",
        "--launch",
        "no-such-launch.toml",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no-such-launch.toml"), "{}", text(&o));
    assert!(o.stdout.is_empty(), "no figures before the launch is read");
}

/// The catch comes first: `fly --model rapier` opens with the closest pass to the thrower
/// after the farthest point (and its height), then the first contact with its distance from
/// the thrower, before the rest point; `compare --out` carries the same figures, equal to the
/// library's, per model.
#[test]
fn summaries_put_the_catch_and_the_first_contact_first() {
    let o = bin(&[
        "fly",
        "boomerangs/hess-6402.toml",
        "--model",
        "rapier",
        "--after-landing-s",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    let at = |p: &str| {
        lines
            .iter()
            .position(|l| l.starts_with(p))
            .unwrap_or(usize::MAX)
    };
    assert!(at("closest return") < at("first contact (c.m.)"), "{out}");
    assert!(
        at("first contact (c.m.)") < at("rest point")
            || at("first contact (c.m.)") < at("c.m. at the end"),
        "{out}"
    );
    assert!(
        lines[at("first contact (c.m.)")].contains("from the thrower"),
        "{out}"
    );
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("c.csv");
    let o = bin(&[
        "compare",
        "boomerangs/hess-6402.toml",
        "--models",
        "smoothed,rigid",
        "--out",
        s(&table),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(&table).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for name in boomerang::flight::record::CATCH_COLUMNS.split(',') {
        col(name);
    }
    let rigid: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    let b = boomerang::models::Compiled::load(std::path::Path::new("boomerangs/hess-6402.toml"))
        .unwrap();
    let l = boomerang::flight::launch::Launch::resolve(
        &boomerang::flight::launch::hess_default(),
        std::path::Path::new("x"),
    )
    .unwrap();
    let f = boomerang::models::fly(
        &b,
        &l,
        &boomerang::models::ModelConfig::new(boomerang::models::Model::Rigid),
    )
    .unwrap();
    let (_, d, z) = f.closest_return();
    let got = |name: &str| rigid[col(name)].parse::<f64>().unwrap();
    assert!(
        (got("closest_return_m") - d).abs() < 1e-6
            && (got("closest_return_height_m") - z).abs() < 1e-6,
        "{csv}"
    );
    assert!(
        (got("first_contact_t_s") - f.first_contact().unwrap().0).abs() < 1e-9,
        "{csv}"
    );
}

/// The tables cache (issue 25): a second run reads the tables the first stored and flies
/// the same flight; editing a polar file the boomerang reads gives new tables, the same as
/// computed afresh with --no-cache, which leaves the cache alone.
#[test]
fn the_tables_cache_never_returns_another_boomerangs_tables() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
    std::fs::create_dir(dir.path().join("polars")).unwrap();
    std::fs::copy(root.join("naca4410-xfoil.toml"), dir.path().join("b.toml")).unwrap();
    for re in ["50000", "100000", "200000"] {
        let name = format!("polars/naca4410-re{re}.pol");
        std::fs::copy(root.join(&name), dir.path().join(&name)).unwrap();
    }
    let fly = |name: &str, extra: &[&str]| -> String {
        let out = dir.path().join(name);
        let mut args = vec!["fly".to_string(), s(&dir.path().join("b.toml")).to_string()];
        let out_s = s(&out).to_string();
        args.extend(["--t-max-s", "3", "--out"].map(String::from));
        args.push(out_s);
        args.extend(extra.iter().map(|x| x.to_string()));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_boomerang"))
            .env("XDG_CACHE_HOME", &cache)
            .args(&args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        std::fs::read_to_string(out).unwrap()
    };
    let entries = || {
        std::fs::read_dir(cache.join("boomerang/tables"))
            .unwrap()
            .count()
    };
    let first = fly("a.csv", &[]);
    assert_eq!(entries(), 1);
    assert_eq!(
        fly("b.csv", &[]),
        first,
        "a cached table flies the same flight"
    );
    assert_eq!(entries(), 1);
    // One C_l of one polar file 0.05 higher.
    let pol = dir.path().join("polars/naca4410-re100000.pol");
    let text_pol = std::fs::read_to_string(&pol).unwrap();
    assert!(text_pol.contains("   5.000   0.9979"));
    std::fs::write(
        &pol,
        text_pol.replace("   5.000   0.9979", "   5.000   1.0479"),
    )
    .unwrap();
    let edited = fly("c.csv", &[]);
    assert_ne!(edited, first, "the edited polar must give new tables");
    assert_eq!(entries(), 2);
    assert_eq!(fly("d.csv", &["--no-cache"]), edited);
    assert_eq!(entries(), 2, "--no-cache leaves the cache alone");
}

/// Every shipped NAME-return.toml comes back within arm's reach in the model its comments
/// say found it, and `fly` on the default launch names it when the flight does not.
#[test]
fn every_shipped_return_launch_comes_back() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/launches");
    let mut checked = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let Some(stem) = name.strip_suffix("-return.toml") else {
            continue;
        };
        let text_l = std::fs::read_to_string(&p).unwrap();
        // The model the search ran in, from the file's own comment.
        let found_by = text_l.lines().take(3).collect::<String>();
        let model = if found_by.contains("--model rigid") {
            "rigid"
        } else {
            "smoothed"
        };
        let boomerang = format!("boomerangs/{stem}.toml");
        let launch = format!("boomerangs/launches/{name}");
        let o = bin(&["fly", &boomerang, "--model", model, "--launch", &launch]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        let back: f64 = out
            .lines()
            .find_map(|l| l.strip_prefix("closest return"))
            .and_then(|l| l.split_whitespace().next())
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{name}: {out}"));
        assert!(back <= 1.0, "{name} in {model}: back to {back} m");
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} return launches");
    let o = bin(&["fly", "boomerangs/classic-110.toml"]);
    assert!(
        String::from_utf8_lossy(&o.stdout)
            .contains("--launch boomerangs/launches/classic-110-return.toml"),
        "{}",
        text(&o)
    );
}

/// `bench --speed-goals` prints every goal of issue 47 as a row: goal, measured, target,
/// and met, missed (with its ratio and a reason) or not measured (with why), then the full
/// body's levers as it did before. Speeds are not asserted: they are the bench's to print.
#[test]
fn bench_speed_goals_prints_every_goal_with_a_verdict() {
    let o = bin(&["bench", "--speed-goals", "--repeats", "3"]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let table = out
        .split("speed goals (issue 47): goal | measured | target | verdict\n")
        .nth(1)
        .unwrap_or_else(|| panic!("no goals table: {out}"));
    let goals = [
        "kernel per element, AVX path",
        "tables with inflow, hess-6402, one core",
        "tables with inflow, naca4410-xfoil, one core",
        "cold `fly --model smoothed` whole process against SciPy, hess-6402",
        "cold `fly --model smoothed` whole process against SciPy, naca4410-xfoil",
        "smoothed, default aerodynamics against its floor",
        "smoothed-periodic (tables built), default aerodynamics against its floor",
        "periodic-motion tables (one build on one core, 48 mesh points), default aerodynamics against its floor",
        "rigid (rtol 1e-9), default aerodynamics against its floor",
        "rapier (dt 1e-3 s, to first contact), default aerodynamics against its floor",
        "rapier within its floor (full body)",
        "rigid per 10 s of flight within 1 mm",
        "smoothed-periodic flight against rigid's",
    ];
    // The full body's levers (what --speed-goals printed before issue 47) follow it.
    assert!(table.contains("full-body levers on"), "{table}");
    let rows: Vec<&str> = table.lines().take_while(|l| l.contains(" | ")).collect();
    assert_eq!(rows.len(), goals.len(), "{table}");
    for (goal, row) in goals.iter().zip(&rows) {
        let fields: Vec<&str> = row.trim_start().split(" | ").collect();
        assert_eq!(fields.len(), 4, "{row}");
        assert_eq!(fields[0], *goal, "{row}");
        let verdict = fields[3];
        let judged = verdict == "met"
            || (verdict.starts_with("missed, ") && verdict.contains("× the target: "))
            || (verdict.starts_with("not measured: ") && fields[1] == "—");
        assert!(judged, "{row}");
    }
}
