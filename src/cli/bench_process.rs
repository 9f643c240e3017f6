//! `boomerang bench --whole-process`: `fly --model smoothed` timed as a user runs it, a
//! child process per run, for every boomerang in a folder: cold (an empty table cache:
//! the tables computed) and warm (the cache the run before filled); then FILE's default
//! flight against a SciPy peer of the same equations from the same tables.

use boomerang::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Issue 25's goal for the smoothed model's whole process.
const GOAL_S: f64 = 50e-3;
const RUNS: usize = 3;

fn io(what: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io(format!("{}: {e}", what.display()))
}

/// Wall-clock seconds of one `fly FILE --model smoothed` with its table cache in `cache`.
fn fly_once(exe: &Path, file: &Path, cache: &Path, out: &Path) -> Result<f64, Error> {
    let t0 = Instant::now();
    let status = std::process::Command::new(exe)
        .args(["fly", "--model", "smoothed", "--out"])
        .arg(out)
        .arg(file)
        .env("XDG_CACHE_HOME", cache)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map_err(|e| io(exe, e))?;
    let s = t0.elapsed().as_secs_f64();
    if !status.success() {
        return Err(Error::Io(format!(
            "{}: `fly --model smoothed` failed ({status})",
            file.display()
        )));
    }
    Ok(s)
}

/// The shipped boomerangs in `dir` (its *.toml files), sorted.
fn boomerang_files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

pub(super) fn whole_process(file: &Path, peer_python: &Path) -> Result<(), Error> {
    let exe = std::env::current_exe().map_err(|e| Error::Io(e.to_string()))?;
    let tmp = std::env::temp_dir().join(format!("boomerang-bench-process-{}", std::process::id()));
    let dir = file.parent().unwrap_or(Path::new("."));
    let result = time_all(&exe, dir, &tmp)
        .and_then(|()| against_peer(&exe, file, peer_python, &tmp.join("peer")).map(|_| ()));
    let _ = std::fs::remove_dir_all(&tmp);
    result
}

/// `bench FILE --scipy-peer`: only the peer's comparison.
pub(super) fn scipy_peer(file: &Path, peer_python: &Path) -> Result<(), Error> {
    peer_ratio(file, peer_python).map(|_| ())
}

/// FILE against the peer, printed; the cold whole process's ratio to the peer's solver, or
/// why the peer did not run.
pub(super) fn peer_ratio(file: &Path, peer_python: &Path) -> Result<Result<f64, String>, Error> {
    let exe = std::env::current_exe().map_err(|e| Error::Io(e.to_string()))?;
    let tmp = std::env::temp_dir().join(format!("boomerang-bench-peer-{}", std::process::id()));
    let result = against_peer(&exe, file, peer_python, &tmp);
    let _ = std::fs::remove_dir_all(&tmp);
    result
}

fn time_all(exe: &Path, dir: &Path, tmp: &Path) -> Result<(), Error> {
    let files = boomerang_files(dir)?;
    println!(
        "`fly --model smoothed` whole process (median of {RUNS} child processes, {} threads), goal ≤ {:.0} ms cold",
        rayon::current_num_threads(),
        1e3 * GOAL_S
    );
    let (mut cold_met, mut warm_met) = (0, 0);
    let out = tmp.join("flight.csv");
    for f in &files {
        let mut cold = Vec::new();
        for i in 0..RUNS {
            let cache = tmp.join(format!("cold-{i}"));
            std::fs::create_dir_all(&cache).map_err(|e| io(&cache, e))?;
            cold.push(fly_once(exe, f, &cache, &out)?);
        }
        let cache = tmp.join("cold-0");
        let warm: Vec<f64> = (0..RUNS)
            .map(|_| fly_once(exe, f, &cache, &out))
            .collect::<Result<_, _>>()?;
        let (c, w) = (super::bench::median(cold), super::bench::median(warm));
        cold_met += usize::from(c <= GOAL_S);
        warm_met += usize::from(w <= GOAL_S);
        println!(
            "  {:<36} cold {:>7.1} ms, warm (tables from the cache) {:>6.1} ms",
            f.file_stem().unwrap_or_default().to_string_lossy(),
            1e3 * c,
            1e3 * w
        );
        for i in 0..RUNS {
            let _ = std::fs::remove_dir_all(tmp.join(format!("cold-{i}")));
        }
    }
    println!(
        "whole-process goal (≤ {:.0} ms cold): met cold on {cold_met} of {n} boomerangs (the tables are computed: `bench` gives their cost), and with the tables cached on {warm_met} of {n}",
        1e3 * GOAL_S,
        n = files.len()
    );
    Ok(())
}

/// The SciPy peer, carried in the binary so that `bench` runs from anywhere.
const PEER_SCRIPT: &str = include_str!("../../validation/peers/smoothed_scipy.py");

/// What the peer prints: its solver's time, its evaluations and where the flight ended.
#[derive(serde::Deserialize)]
struct PeerRun {
    solver_s: f64,
    rhs_evals: u64,
    landed: bool,
    t_end_s: f64,
    end_m: [f64; 3],
}

/// Issue 25's peer goal: the whole process at least this many times faster than the peer's
/// solver alone.
const PEER_GOAL_RATIO: f64 = 20.0;

/// FILE's default smoothed flight (default aerodynamics, default launch) against the SciPy
/// peer given the same tables, constants and initial state: the solvers' times, the whole
/// processes' (ours cold and warm), and how far apart the two flights end.
fn against_peer(
    exe: &Path,
    file: &Path,
    python: &Path,
    tmp: &Path,
) -> Result<Result<f64, String>, Error> {
    use boomerang::models::Compiled;
    use boomerang::smoothed::hess::{CoefficientSource, SmoothedModel};
    std::fs::create_dir_all(tmp).map_err(|e| io(tmp, e))?;
    let c = Compiled::load(file)?;
    let b = &c.boomerang;
    let tables = c.tables(&b.aero_defaults)?;
    let tables_csv = tmp.join("tables.csv");
    let mut buf = Vec::new();
    tables.write_csv(&mut buf).map_err(|e| io(&tables_csv, e))?;
    std::fs::write(&tables_csv, &buf).map_err(|e| io(&tables_csv, e))?;
    let launch = super::commands::resolve_launch(None, &Default::default())?;
    let model = SmoothedModel::new(b, CoefficientSource::Tables((*tables).clone()));
    let l = if model.spin_sign < 0.0 {
        launch.mirrored()
    } else {
        launch.clone()
    };
    let tol = model.tolerance;
    let input = serde_json::json!({
        "tables_csv": tables_csv, "mass_kg": model.mass_kg, "i3_kg_m2": model.i3_kg_m2,
        "radius_m": model.radius_m, "rho_kg_m3": l.density_kg_m3, "gravity_m_s2": l.gravity_m_s2,
        "y0": model.initial_state(&l), "t_max_s": l.t_max_s, "rtol": tol.rtol,
        "atol": tol.atol, "h_max_s": tol.h_max, "h_init_s": tol.h_init,
    });
    let (input_json, script) = (tmp.join("input.json"), tmp.join("smoothed_scipy.py"));
    std::fs::write(&input_json, input.to_string()).map_err(|e| io(&input_json, e))?;
    std::fs::write(&script, PEER_SCRIPT).map_err(|e| io(&script, e))?;
    let run_peer = || -> Result<(PeerRun, f64), String> {
        let t0 = Instant::now();
        let out = std::process::Command::new(python)
            .arg(&script)
            .arg(&input_json)
            .output()
            .map_err(|e| e.to_string())?;
        let process_s = t0.elapsed().as_secs_f64();
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).trim().to_string());
        }
        let run = serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())?;
        Ok((run, process_s))
    };
    let runs: Vec<(PeerRun, f64)> = match (0..RUNS).map(|_| run_peer()).collect() {
        Ok(r) => r,
        Err(why) => {
            let why = why.lines().last().unwrap_or("").to_string();
            println!("SciPy peer: not run ({} failed: {why}; give a Python with numpy and scipy by --peer-python)", python.display());
            return Ok(Err(format!("{} failed: {why}", python.display())));
        }
    };
    print_peer(exe, file, &model, &launch, &runs, tmp).map(Ok)
}

/// The peer's figures beside ours (medians of `RUNS`), and the goal's verdict.
fn print_peer(
    exe: &Path,
    file: &Path,
    model: &boomerang::smoothed::hess::SmoothedModel,
    launch: &boomerang::flight::launch::Launch,
    runs: &[(PeerRun, f64)],
    tmp: &Path,
) -> Result<f64, Error> {
    let ours: Vec<(f64, boomerang::flight::record::Flight)> = (0..RUNS)
        .map(|_| {
            let t0 = Instant::now();
            let f = model.fly(launch)?;
            Ok((t0.elapsed().as_secs_f64(), f))
        })
        .collect::<Result<_, Error>>()?;
    let flight = &ours[0].1;
    let end = flight.rows.last().map(|r| r.pos_m).unwrap_or_default();
    let out = tmp.join("flight.csv");
    // Ours as a user runs it: an empty table cache each time (cold), then the cache the
    // first cold run filled (warm).
    let times = |cache_of: &dyn Fn(usize) -> PathBuf| -> Result<f64, Error> {
        let runs: Vec<f64> = (0..RUNS)
            .map(|i| {
                let cache = cache_of(i);
                std::fs::create_dir_all(&cache).map_err(|e| io(&cache, e))?;
                fly_once(exe, file, &cache, &out)
            })
            .collect::<Result<_, _>>()?;
        Ok(super::bench::median(runs))
    };
    let cold_s = times(&|i| tmp.join(format!("cold-{i}")))?;
    let warm_s = times(&|_| tmp.join("cold-0"))?;
    let median =
        |f: &dyn Fn(&(PeerRun, f64)) -> f64| super::bench::median(runs.iter().map(f).collect());
    let (peer_solver_s, peer_process_s) = (median(&|r| r.0.solver_s), median(&|r| r.1));
    let ours_solver_s = super::bench::median(ours.iter().map(|o| o.0).collect());
    let peer = &runs[0].0;
    let apart_m = ((end[0] - peer.end_m[0]).powi(2) + (end[1] - peer.end_m[1]).powi(2)).sqrt();
    println!(
        "SciPy peer (validation/peers/smoothed_scipy.py: RK45 at the same tolerances, the same tables, {}'s default launch; median of {RUNS}):",
        model.name
    );
    println!(
        "  solver alone: peer {:.1} ms ({} evaluations), ours {:.2} ms ({} evaluations): {:.0}×",
        1e3 * peer_solver_s,
        peer.rhs_evals,
        1e3 * ours_solver_s,
        flight.rhs_evals_total,
        peer_solver_s / ours_solver_s
    );
    println!(
        "  whole process: peer {:.0} ms (Python start, imports, tables read); ours cold {:.1} ms, warm {:.1} ms",
        1e3 * peer_process_s,
        1e3 * cold_s,
        1e3 * warm_s
    );
    println!(
        "  the flights end {:.2e} m apart (peer {} at t = {:.4} s, ours {} at t = {:.4} s)",
        apart_m,
        if peer.landed { "landed" } else { "stopped" },
        peer.t_end_s,
        if flight.stop == boomerang::flight::record::StopReason::Landed {
            "landed"
        } else {
            "stopped"
        },
        flight.rows.last().map(|r| r.t_s).unwrap_or(0.0)
    );
    let verdict = |s: f64| {
        if peer_solver_s / s >= PEER_GOAL_RATIO {
            "met"
        } else {
            "missed"
        }
    };
    println!(
        "peer goal of issue 25 (our whole process ≥ {PEER_GOAL_RATIO:.0}× the peer's solver; issue 47 asks 10× cold, in the goals' table): cold {:.1}×, {}; warm {:.1}×, {}",
        peer_solver_s / cold_s,
        verdict(cold_s),
        peer_solver_s / warm_s,
        verdict(warm_s)
    );
    Ok(peer_solver_s / cold_s)
}
