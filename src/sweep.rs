//! `boomerang sweep`: a grid over launch keys and the elbow angle, flown in parallel with a
//! progress bar; one CSV row per run, appended as runs finish so that a killed sweep loses
//! nothing and a re-run skips the rows already there; `--shard i/N` for job arrays.

use boomerang::flight::Flight;
use boomerang::launch::{hess_default, Launch, LaunchFile, LAUNCH_KEYS};
use boomerang::model::boomerang::compile;
use boomerang::model::file::BoomerangFile;
use boomerang::models::{self, Compiled, ModelConfig};
use boomerang::{Boomerang, Error, InputError};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::Mutex;

/// The most runs one sweep may plan (its grid is planned before anything flies).
const MAX_RUNS: usize = 1_000_000;

/// Names a sweep can vary (launch-file keys, the start height, and the elbow angle).
pub fn variables() -> Vec<&'static str> {
    LAUNCH_KEYS
        .iter()
        .copied()
        .chain(["elbow_angle_deg"])
        .collect()
}

#[derive(Debug, Clone)]
pub struct Vary {
    pub name: String,
    pub values: Vec<f64>,
}

fn flag(field: &str, expected: &str, got: impl std::fmt::Display) -> Error {
    Error::Input(InputError::Flag {
        source_name: "command line".into(),
        field: field.into(),
        expected: expected.into(),
        got: got.to_string(),
    })
}

/// A sweep key as an axis name with its unit (the key itself if unknown).
pub fn axis_label(key: &str) -> String {
    match key {
        "spin_rev_s" => "spin at launch (rev/s)",
        "speed_m_s" => "speed at launch (m/s)",
        "alpha_deg" => "angle of incidence α (deg)",
        "theta_deg" => "inclination θ (deg)",
        "phi_deg" => "angle φ (deg)",
        "psi_deg" => "throw direction ψ (deg)",
        "z_m" => "launch height z (m)",
        "wind.speed_m_s" => "wind speed (m/s)",
        "wind.gradient_per_s" => "wind gradient (1/s)",
        "wind.direction_deg" => "wind direction (deg)",
        "air.density_kg_m3" => "air density (kg/m³)",
        "air.gravity_m_s2" => "gravity (m/s²)",
        "elbow_angle_deg" => "elbow angle (deg)",
        other => other,
    }
    .to_string()
}

/// NAME=START:STOP:N (N ≥ 1 values, evenly spaced, both ends included).
pub fn parse_vary(s: &str) -> Result<Vary, Error> {
    let bad = || flag("--vary", "NAME=START:STOP:N, e.g. spin_rev_s=8:16:5", s);
    let (name, range) = s.split_once('=').ok_or_else(bad)?;
    if !variables().contains(&name) {
        return Err(flag(
            "--vary",
            &format!("one of {}", variables().join(", ")),
            name,
        ));
    }
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let (a, b): (f64, f64) = (
        parts[0].parse().map_err(|_| bad())?,
        parts[1].parse().map_err(|_| bad())?,
    );
    let n: usize = parts[2].parse().map_err(|_| bad())?;
    if n == 0 || !a.is_finite() || !b.is_finite() {
        return Err(bad());
    }
    if n > MAX_RUNS {
        return Err(flag(
            "--vary",
            &format!("at most {MAX_RUNS} values of one variable (N counts points)"),
            s,
        ));
    }
    let values = (0..n)
        .map(|k| {
            if n == 1 {
                a
            } else {
                a + (b - a) * k as f64 / (n - 1) as f64
            }
        })
        .collect();
    Ok(Vary {
        name: name.into(),
        values,
    })
}

/// i/N with 1 ≤ i ≤ N.
pub fn parse_shard(s: &str) -> Result<(usize, usize), Error> {
    let bad = || flag("--shard", "i/N with 1 ≤ i ≤ N, e.g. 3/8", s);
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

pub struct SweepArgs {
    pub file: PathBuf,
    pub base: LaunchFile,
    pub base_source: PathBuf,
    pub vary: Vec<Vary>,
    /// The model and its options (Rapier stops at first contact in a sweep).
    pub config: ModelConfig,
    pub out: PathBuf,
    pub plot: Option<PathBuf>,
    pub shard: (usize, usize),
    pub progress: bool,
    /// Start over: remove the sweep file and its manifest first.
    pub restart: bool,
}

const SUMMARY: &str = "flight_time_s,landing_x_m,landing_y_m,distance_from_thrower_m,max_range_m,max_height_m,max_nutation_deg,stop,error";

/// The boomerang with a new elbow angle (a `[v_shape]` file only), compiled through the
/// file type.
fn with_elbow(parsed: &BoomerangFile, file: &Path, angle: f64) -> Result<Boomerang, String> {
    let mut f = parsed.clone();
    match f.v_shape.as_mut() {
        Some(v) => v.elbow_angle_deg = angle,
        None => {
            return Err(format!(
                "{}: elbow_angle_deg can only be varied for a [v_shape] boomerang",
                file.display()
            ))
        }
    }
    compile(&f, file).map_err(|e| e.to_string())
}

fn summary(f: &Result<Flight, String>) -> String {
    match f {
        Ok(f) => {
            let l = f.landing();
            let nut = f.max_nutation_deg().unwrap_or(f64::NAN);
            format!(
                "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{},",
                l.t_s,
                l.pos_m[0],
                l.pos_m[1],
                f.distance_from_thrower_m(),
                f.max_range_m(),
                f.max_height_m(),
                if nut.is_nan() {
                    String::new()
                } else {
                    format!("{nut:.9e}")
                },
                f.stop.to_string().replace(' ', "_")
            )
        }
        Err(e) => format!(",,,,,,,failed,\"{}\"", e.replace('"', "'")),
    }
}

pub fn run(a: &SweepArgs) -> Result<(), Error> {
    let text = std::fs::read_to_string(&a.file).map_err(|e| {
        Error::Input(InputError::Unreadable {
            file: a.file.clone(),
            reason: e.to_string(),
        })
    })?;
    let parsed = BoomerangFile::parse(&text, &a.file)?;
    let base = Arc::new(Compiled::new(compile(&parsed, &a.file)?));
    let jobs = plan_jobs(a, &parsed, &base)?;
    let names: Vec<String> = a.vary.iter().map(|v| v.name.replace('.', "_")).collect();
    let header = format!("run,{},{SUMMARY}", names.join(","));
    let manifest = manifest(a, &text);
    if a.restart {
        for p in [a.out.clone(), manifest_path(&a.out)] {
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| Error::Io(format!("{}: {e}", p.display())))?;
            }
        }
    }
    check_manifest(&a.out, &manifest)?;
    let done = resume_rows(&a.out, &header)?;
    let todo: Vec<_> = jobs.iter().filter(|j| !done.contains(&j.0)).collect();
    let pb = if a.progress {
        ProgressBar::new(todo.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    pb.set_style(
        ProgressStyle::with_template("[{bar:40}] {pos}/{len} runs, {per_sec}, ETA {eta}")
            .expect("template")
            .progress_chars("=> "),
    );
    if !done.is_empty() {
        pb.println(format!(
            "{}: {} of {} runs already done, skipped",
            a.out.display(),
            done.len(),
            jobs.len()
        ));
    }
    let out_file = std::fs::OpenOptions::new()
        .append(true)
        .open(&a.out)
        .map_err(|e| Error::Io(format!("{}: {e}", a.out.display())))?;
    // One sweep writes a file at a time (the lock goes with the process, so a killed
    // sweep can be resumed at once).
    out_file.try_lock().map_err(|_| {
        flag(
            "--out",
            "a sweep file no other sweep is writing",
            format!("{} (locked by another sweep)", a.out.display()),
        )
    })?;
    let file = Mutex::new(out_file);
    let failures = Mutex::new(0usize);
    let write_errors = Mutex::new(Vec::<String>::new());
    todo.par_iter().for_each(|(k, values, launch, c)| {
        let f = models::fly(c, launch, &a.config).map_err(|e| e.to_string());
        if f.is_err() {
            *failures.lock().expect("lock") += 1;
        }
        let vals: Vec<String> = values.iter().map(|x| format!("{x}")).collect();
        let line = format!("{k},{},{}\n", vals.join(","), summary(&f));
        let mut w = file.lock().expect("lock");
        // One write and flush per row: a killed sweep keeps every finished row.
        if let Err(e) = w.write_all(line.as_bytes()).and_then(|_| w.flush()) {
            write_errors.lock().expect("lock").push(e.to_string());
        }
        pb.inc(1);
    });
    pb.finish_and_clear();
    let write_errors = write_errors.into_inner().expect("lock");
    if let Some(e) = write_errors.first() {
        return Err(Error::Io(format!(
            "{}: {} rows could not be written ({e}); a re-run cuts off a partial last row and runs what is missing",
            a.out.display(),
            write_errors.len()
        )));
    }
    let failed = failures.into_inner().expect("lock");
    println!(
        "{}: {} runs in this shard ({} new, {} skipped), {} failed; {} boomerang(s) compiled",
        a.out.display(),
        jobs.len(),
        todo.len(),
        jobs.len() - todo.len(),
        failed,
        boomerang::model::boomerang::compilations()
    );
    if let Some(p) = &a.plot {
        plot_sweep(p, a, &base.boomerang)?;
    }
    Ok(())
}

/// One run of the grid: its row number, the varied values, the launch and the boomerang.
type Job = (usize, Vec<f64>, Launch, Arc<Compiled>);

/// This shard's runs, each launch resolved and checked against the model options before
/// anything flies; each boomerang (one per elbow angle) compiled once.
fn plan_jobs(
    a: &SweepArgs,
    parsed: &BoomerangFile,
    base: &Arc<Compiled>,
) -> Result<Vec<Job>, Error> {
    let mut seen = BTreeSet::new();
    for v in &a.vary {
        if !seen.insert(v.name.clone()) {
            return Err(flag("--vary", "each name once", &v.name));
        }
    }
    // The grid, row-major in the order given; each point checked before anything runs.
    let n_total = a
        .vary
        .iter()
        .try_fold(1usize, |n, v| n.checked_mul(v.values.len()))
        .filter(|n| *n <= MAX_RUNS)
        .ok_or_else(|| {
            flag(
                "--vary",
                &format!("a grid of at most {MAX_RUNS} runs"),
                "more",
            )
        })?;
    let point = |mut k: usize| -> Vec<f64> {
        let mut out = vec![0.0; a.vary.len()];
        for (i, v) in a.vary.iter().enumerate().rev() {
            out[i] = v.values[k % v.values.len()];
            k /= v.values.len();
        }
        out
    };
    let mut jobs = Vec::new();
    let mut compiled: std::collections::BTreeMap<u64, Arc<Compiled>> = Default::default();
    for k in (0..n_total).filter(|k| k % a.shard.1 == a.shard.0 - 1) {
        let values = point(k);
        let mut lf = a.base.clone();
        let mut elbow = None;
        for (v, x) in a.vary.iter().zip(&values) {
            if v.name == "elbow_angle_deg" {
                elbow = Some(*x);
            } else {
                lf.set(&v.name, *x);
            }
        }
        let launch = Launch::resolve(&hess_default().overridden_by(&lf), &a.base_source)?;
        // Each boomerang is compiled once, whatever the number of launches it flies.
        let c = match elbow {
            None => base.clone(),
            Some(e) => match compiled.get(&e.to_bits()) {
                Some(c) => Arc::clone(c),
                None => {
                    let b = with_elbow(parsed, &a.file, e).map_err(|why| {
                        flag(
                            "--vary elbow_angle_deg",
                            "a valid elbow angle for this boomerang",
                            why,
                        )
                    })?;
                    let c = Arc::new(Compiled::new(b));
                    compiled.insert(e.to_bits(), Arc::clone(&c));
                    c
                }
            },
        };
        a.config
            .validate(&c, &launch)
            .map_err(|e| flag("--vary", "launches every model option accepts", e))?;
        jobs.push((k, values, launch, c));
    }
    Ok(jobs)
}

/// The rows already in a sweep file (same header): not run again.
fn resume_rows(out: &Path, header: &str) -> Result<BTreeSet<usize>, Error> {
    let io = |e: std::io::Error| Error::Io(format!("{}: {e}", out.display()));
    let mut done = BTreeSet::new();
    if out.exists() {
        let mut old = std::fs::read_to_string(out).map_err(io)?;
        // A row cut short (a kill or a full disk mid-write) is cut off and run again.
        if !old.ends_with('\n') {
            let keep = old.rfind('\n').map(|i| i + 1).unwrap_or(0);
            old.truncate(keep);
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(out)
                .map_err(io)?;
            f.set_len(keep as u64).map_err(io)?;
        }
        let mut lines = old.lines();
        if lines.next() != Some(header) {
            return Err(flag(
                "--out",
                &format!("a new file, or a sweep file with the header {header}"),
                out.display(),
            ));
        }
        for l in lines {
            if let Some(k) = l.split(',').next().and_then(|x| x.parse::<usize>().ok()) {
                done.insert(k);
            }
        }
    } else {
        std::fs::write(out, format!("{header}\n")).map_err(io)?;
    }
    Ok(done)
}

/// The sidecar that says how a sweep file's rows were made.
fn manifest_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".manifest");
    out.with_file_name(name)
}

/// FNV-1a, 64 bits: a fingerprint of the boomerang file's text.
fn fingerprint(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Everything that determines a row: program version, boomerang file, model and options,
/// base launch, grid and shard.
fn manifest(a: &SweepArgs, boomerang_text: &str) -> Vec<(String, String)> {
    let c = &a.config;
    let vary: Vec<String> = a
        .vary
        .iter()
        .map(|v| format!("{}={:?}", v.name, v.values))
        .collect();
    vec![
        ("version".into(), env!("CARGO_PKG_VERSION").into()),
        (
            "boomerang".into(),
            format!(
                "{} {:016x}",
                a.file.file_name().unwrap_or_default().to_string_lossy(),
                fingerprint(boomerang_text)
            ),
        ),
        ("model".into(), c.model.to_string()),
        ("aero".into(), c.aero.to_string()),
        (
            "inflow".into(),
            format!("{:?} / {:?}", c.inflow, c.reversed_load),
        ),
        ("rapier".into(), format!("{:?}", c.rapier)),
        (
            "launch".into(),
            toml::to_string(&a.base)
                .unwrap_or_default()
                .replace('\n', "; "),
        ),
        ("vary".into(), vary.join(" ")),
        ("shard".into(), format!("{}/{}", a.shard.0, a.shard.1)),
    ]
}

/// A sweep file is resumed only by a sweep made the same way: a new file gets its manifest,
/// an existing one must match it (else the differences are named; `--restart` starts over).
fn check_manifest(out: &Path, manifest: &[(String, String)]) -> Result<(), Error> {
    let path = manifest_path(out);
    let text: String = manifest
        .iter()
        .map(|(k, v)| format!("{k}: {v}\n"))
        .collect();
    if !out.exists() {
        return boomerang::output::write_atomic(&path, text)
            .map_err(|e| Error::Io(format!("{}: {e}", path.display())));
    }
    let old = std::fs::read_to_string(&path).map_err(|_| {
        flag(
            "--out",
            "a sweep file with its manifest (or --restart)",
            format!("{} (no {})", out.display(), path.display()),
        )
    })?;
    let differs: Vec<String> = manifest
        .iter()
        .filter(|(k, v)| !old.lines().any(|l| l == format!("{k}: {v}")))
        .map(|(k, _)| k.clone())
        .collect();
    if differs.is_empty() {
        Ok(())
    } else {
        Err(flag(
            "--out",
            &format!(
                "a sweep made the same way as the rows in {} (or --restart to start over)",
                out.display()
            ),
            format!("a different {}", differs.join(", ")),
        ))
    }
}

fn plot_sweep(path: &Path, a: &SweepArgs, b: &Boomerang) -> Result<(), Error> {
    use boomerang::plot::{self, Series};
    let text = std::fs::read_to_string(&a.out).map_err(|e| Error::Io(e.to_string()))?;
    let mut rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    rows.sort_by_key(|r| r[0].parse::<usize>().unwrap_or(0));
    let nv = a.vary.len();
    let col = |r: &Vec<String>, name: &str| -> f64 {
        let idx = 1
            + nv
            + SUMMARY
                .split(',')
                .position(|c| c == name)
                .expect("summary column");
        r.get(idx).and_then(|x| x.parse().ok()).unwrap_or(f64::NAN)
    };
    let note = vec![format!(
        "boomerang {}; model {}; base launch {}",
        b.name,
        a.config.model.name(),
        a.base_source.display()
    )];
    match nv {
        1 => {
            let pts = |name: &str| -> Vec<(f64, f64)> {
                rows.iter()
                    .map(|r| (r[1].parse().unwrap_or(f64::NAN), col(r, name)))
                    .collect()
            };
            // Metres and seconds on separate panels; the flight time keeps its own look.
            let none = || Series {
                name: String::new(),
                points: Vec::new(),
            };
            plot::sheet(
                path,
                &format!("Sweep over {}", axis_label(&a.vary[0].name)),
                &note,
                &axis_label(&a.vary[0].name),
                &[
                    (
                        "distance (m)".into(),
                        vec![
                            Series {
                                name: "distance from the thrower at landing".into(),
                                points: pts("distance_from_thrower_m"),
                            },
                            Series {
                                name: "largest range".into(),
                                points: pts("max_range_m"),
                            },
                        ],
                    ),
                    (
                        "flight time (s)".into(),
                        vec![
                            none(),
                            none(),
                            Series {
                                name: "flight time".into(),
                                points: pts("flight_time_s"),
                            },
                        ],
                    ),
                ],
            )
            .map_err(Error::from)
        }
        2 => {
            let (xs, ys) = (&a.vary[1].values, &a.vary[0].values);
            let mut grid = vec![vec![f64::NAN; xs.len()]; ys.len()];
            for r in &rows {
                let k: usize = r[0].parse().unwrap_or(0);
                let (iy, ix) = (k / xs.len(), k % xs.len());
                if iy < ys.len() {
                    grid[iy][ix] = col(r, "distance_from_thrower_m");
                }
            }
            plot::heatmap(
                path,
                &format!(
                    "Distance from the thrower at landing over {} and {}",
                    axis_label(&a.vary[0].name),
                    axis_label(&a.vary[1].name)
                ),
                &note,
                &axis_label(&a.vary[1].name),
                &axis_label(&a.vary[0].name),
                xs,
                ys,
                &grid,
                2.0,
                "distance from the thrower (m)",
                &[],
                usize::MAX,
            )
            .map_err(Error::from)
        }
        _ => Err(flag(
            "--plot",
            "a sweep over one or two variables",
            format!("{nv} variables"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key a sweep can vary gets an axis name with its unit, not the raw key.
    #[test]
    fn every_sweep_key_has_an_axis_name_with_a_unit() {
        for key in LAUNCH_KEYS
            .iter()
            .chain(std::iter::once(&"elbow_angle_deg"))
        {
            let label = axis_label(key);
            assert_ne!(label, *key);
            assert!(label.ends_with(')'), "{key}: {label}");
        }
    }

    #[test]
    fn vary_and_shard_parse_and_refuse() {
        let v = parse_vary("spin_rev_s=8:16:5").unwrap();
        assert_eq!(v.values, vec![8.0, 10.0, 12.0, 14.0, 16.0]);
        assert_eq!(parse_vary("theta_deg=80:80:1").unwrap().values, vec![80.0]);
        for bad in [
            "spin=1:2:3",
            "spin_rev_s=1:2",
            "spin_rev_s=1:2:0",
            "spin_rev_s=a:2:3",
            "spin_rev_s",
        ] {
            assert!(parse_vary(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_shard("2/5").unwrap(), (2, 5));
        for bad in ["0/3", "4/3", "1/0", "x", "1-2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
