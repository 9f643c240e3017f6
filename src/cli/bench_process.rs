//! `boomerang bench --whole-process`: `fly --model smoothed` timed as a user runs it, a
//! child process per run, for every boomerang in a folder: cold (an empty table cache:
//! the tables computed) and warm (the cache the run before filled).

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

pub(super) fn whole_process(dir: &Path) -> Result<(), Error> {
    let exe = std::env::current_exe().map_err(|e| Error::Io(e.to_string()))?;
    let tmp = std::env::temp_dir().join(format!("boomerang-bench-process-{}", std::process::id()));
    let result = time_all(&exe, dir, &tmp);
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
