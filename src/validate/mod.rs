//! `boomerang validate`: experiments as data (validation/experiments/*.toml), run in
//! parallel over their flights with a progress bar, written to an output directory (CSV,
//! SVG, summary.md) and gathered into REPORT.md with pass/fail where a tolerance applies.
//! Blessed CSVs (validation/golden/{quick,full}/<id>/) are compared column by column.
//!
//! Application layer: this module (like `cli`) does I/O; the physics stays in the library.

mod contact;
mod flights;
mod golden;
mod inflow;
mod ladder;
mod published;
mod report;
mod rigid_body;
mod smoothed_theory;
mod smoothing_map;
mod stability;
mod tumble;
mod wobble;

use flights::*;
use golden::*;
use report::*;
use rigid_body::*;
use smoothed_theory::*;

use boomerang::aero::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::closed_form::{measured_omega_period_s, torque_free_period_s};
use boomerang::flight::{horizontal_distance_m, Flight, Impact};
use boomerang::launch::{hess_default, AirFile, Launch, LaunchFile};
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::ode::Tolerance;
use boomerang::plot::{self, Path3, Series};
use boomerang::rapier_model::{GyroMode, RapierOptions};
use boomerang::rigid::{self, BodyState, RigidBoomerang, REFERENCE_TOLERANCE};
use boomerang::smoothed::{CoefficientSource, SmoothedModel};
use boomerang::tables::{phase_average, AeroTables};
use boomerang::trim::{find_trims, TrimCondition};
use boomerang::vassberg::{cl_bar, cm_bar, VassbergBlades};
use boomerang::{Boomerang, Error, InputError};
use indicatif::ProgressBar;
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub struct ValidateArgs {
    pub quick: bool,
    pub only: Option<String>,
    pub bless: bool,
    pub root: PathBuf,
    pub out_dir: Option<PathBuf>,
    pub progress: bool,
    pub png: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    id: String,
    title: String,
    question: String,
    method: String,
    kind: String,
    #[serde(default)]
    params: toml::Table,
    /// Entries that replace `params` in `--quick` runs.
    #[serde(default)]
    quick_params: toml::Table,
    /// Figure name → bounds; a figure outside them fails the experiment.
    #[serde(default)]
    checks: BTreeMap<String, Check>,
    /// CSV file written by the experiment → column → absolute tolerance against the blessed
    /// copy (columns not listed must match as text).
    #[serde(default)]
    golden: BTreeMap<String, BTreeMap<String, f64>>,
    /// Aerodynamic options for every flight of the experiment that does not set its own
    /// (default: each boomerang's defaults).
    #[serde(default)]
    aero: Option<AeroKeys>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroKeys {
    inflow: Option<String>,
    reversed_load: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Check {
    min: Option<f64>,
    max: Option<f64>,
    /// Why this bound (quoted in the report).
    why: String,
}

struct Params(toml::Table);

impl Params {
    fn b(&self, k: &str) -> Result<bool, String> {
        match self.0.get(k) {
            Some(toml::Value::Boolean(x)) => Ok(*x),
            _ => Err(format!("params.{k}: expected true or false")),
        }
    }
    fn f(&self, k: &str) -> Result<f64, String> {
        match self.0.get(k) {
            Some(toml::Value::Float(x)) => Ok(*x),
            Some(toml::Value::Integer(x)) => Ok(*x as f64),
            _ => Err(format!("params.{k}: expected a number")),
        }
    }
    fn s(&self, k: &str) -> Result<String, String> {
        match self.0.get(k) {
            Some(toml::Value::String(x)) => Ok(x.clone()),
            _ => Err(format!("params.{k}: expected a string")),
        }
    }
    fn fs(&self, k: &str) -> Result<Vec<f64>, String> {
        match self.0.get(k) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| match v {
                    toml::Value::Float(x) => Ok(*x),
                    toml::Value::Integer(x) => Ok(*x as f64),
                    _ => Err(format!("params.{k}: expected numbers")),
                })
                .collect(),
            _ => Err(format!("params.{k}: expected an array of numbers")),
        }
    }
    fn ss(&self, k: &str) -> Result<Vec<String>, String> {
        match self.0.get(k) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(str::to_string)
                        .ok_or(format!("params.{k}: expected strings"))
                })
                .collect(),
            _ => Err(format!("params.{k}: expected an array of strings")),
        }
    }
}

#[derive(Default)]
struct Outcome {
    figures: Vec<(String, f64, String)>,
    tables: Vec<(String, Vec<String>, Vec<Vec<String>>)>,
    plots: Vec<(String, String)>,
    /// 3-D playback pages written (file, caption), linked from the report.
    pages: Vec<(String, String)>,
    csvs: Vec<(String, String)>,
    findings: Vec<String>,
    /// Sentences for the report's opening Findings (generated from the run's numbers).
    headlines: Vec<String>,
    /// Wall times (what, s): written to the untracked timings.md only, so that a re-run
    /// changes no tracked file when nothing else changed.
    timings: Vec<(String, f64)>,
}

impl Outcome {
    /// Write a playback page of `flights` into `out` and link it from the report.
    #[allow(clippy::too_many_arguments)]
    fn page(
        &mut self,
        out: &Path,
        file: &str,
        b: &Boomerang,
        title: &str,
        l: &Launch,
        flights: &[&Flight],
        caption: String,
    ) -> Result<(), String> {
        let tracks: Vec<_> = flights.iter().map(|f| boomerang::view::track(f)).collect();
        let html = boomerang::view::page_html(b, title, &launch_note(b, l), l.position_m, &tracks);
        boomerang::output::write_atomic(out.join(file), html.as_bytes())
            .map_err(|e| format!("{}: {e}", out.join(file).display()))?;
        self.pages.push((file.to_string(), caption));
        Ok(())
    }

    /// A line chart on linear axes written into `out` as `file`, listed with its caption.
    #[allow(clippy::too_many_arguments)]
    fn line_chart(
        &mut self,
        out: &Path,
        file: &str,
        title: &str,
        note: String,
        (x_label, y_label): (&str, &str),
        series: &[Series],
        caption: impl Into<String>,
    ) -> Result<(), String> {
        plot::lines(
            &out.join(file),
            title,
            &[note],
            x_label,
            y_label,
            series,
            false,
            false,
        )?;
        self.plots.push((file.to_string(), caption.into()));
        Ok(())
    }

    fn fig(&mut self, name: impl Into<String>, value: f64, unit: &str) {
        self.figures.push((name.into(), value, unit.into()));
    }
}

/// Validation's names for model configurations (a Rapier run with its own gyroscopic step
/// is named by its dt).
trait SpecName {
    fn name(&self) -> String;
    /// A name usable in figure names: the model, or `native_<dt>` for Rapier's own step.
    fn key(&self) -> String;
}

impl SpecName for ModelConfig {
    fn name(&self) -> String {
        match (self.model, self.rapier.gyro) {
            (Model::Rapier, GyroMode::Native) => format!("rapier-native dt {:e}", self.rapier.dt_s),
            (m, _) => m.to_string(),
        }
    }
    fn key(&self) -> String {
        match (self.model, self.rapier.gyro) {
            (Model::Rapier, GyroMode::Native) => format!("native_{:e}", self.rapier.dt_s),
            _ => self.name(),
        }
    }
}

fn rigid(tolerance: Tolerance) -> ModelConfig {
    ModelConfig {
        tolerance: Some(tolerance),
        ..ModelConfig::new(Model::Rigid)
    }
}

fn rapier(options: RapierOptions) -> ModelConfig {
    ModelConfig {
        rapier: options,
        ..ModelConfig::new(Model::Rapier)
    }
}

/// A model named in an experiment file (Rapier stops at the first contact).
fn parse_model(s: &str) -> Result<ModelConfig, String> {
    let model = s
        .parse::<Model>()
        .map_err(|e| format!("model {s}: expected {e}"))?;
    let mut c = ModelConfig::new(model);
    c.rapier.after_landing_s = 0.0;
    if model == Model::Rigid {
        c.tolerance = Some(REFERENCE_TOLERANCE);
    }
    Ok(c)
}

#[derive(Clone)]
struct RunSpec {
    b: Arc<Compiled>,
    launch: Launch,
    model: ModelConfig,
    aero: bool,
    /// Inflow and load point; `None`: the boomerang's defaults.
    settings: Option<AeroSettings>,
    extra_torque: Option<fn(&BodyState) -> Vector3<f64>>,
}

impl RunSpec {
    /// A flight with aerodynamics and no extra torque (most experiments).
    fn new(b: Arc<Compiled>, launch: Launch, model: ModelConfig) -> Self {
        RunSpec {
            b,
            launch,
            model,
            aero: true,
            settings: None,
            extra_torque: None,
        }
    }

    fn with_settings(mut self, settings: AeroSettings) -> Self {
        self.settings = Some(settings);
        self
    }

    fn config(&self) -> ModelConfig {
        let mut c = self.model.clone();
        c.aero = self.aero;
        c.extra_torque_world = self.extra_torque;
        if let Some(s) = self.settings {
            c.inflow = Some(s.inflow);
            c.reversed_load = Some(s.reversed_load);
        }
        c
    }
}

fn fly_spec(r: &RunSpec) -> Result<Flight, String> {
    models::fly(&r.b, &r.launch, &r.config()).map_err(|e| e.to_string())
}

struct Runner {
    pb: ProgressBar,
    root: PathBuf,
    cache: std::sync::Mutex<BTreeMap<String, Arc<Compiled>>>,
    /// The running experiment's `[aero]` keys: (inflow, reversed load), each optional.
    aero: std::sync::Mutex<(Option<InflowModel>, Option<ReversedLoad>)>,
}

impl Runner {
    /// The boomerang `name` of boomerangs/, compiled once per validation run.
    fn boomerang(&self, name: &str) -> Result<Arc<Compiled>, String> {
        let mut c = self.cache.lock().expect("cache");
        if let Some(b) = c.get(name) {
            return Ok(b.clone());
        }
        let p = self.root.join("boomerangs").join(format!("{name}.toml"));
        let b = Arc::new(Compiled::load(&p).map_err(|e| e.to_string())?);
        c.insert(name.into(), b.clone());
        Ok(b)
    }

    /// All flights in parallel (rayon), each counted on the progress bar.
    fn run(&self, specs: &[RunSpec]) -> Vec<Result<Flight, String>> {
        self.run_timed(specs).into_iter().map(|r| r.0).collect()
    }

    /// As `run`, with the wall time of each flight (s).
    fn run_timed(&self, specs: &[RunSpec]) -> Vec<(Result<Flight, String>, f64)> {
        self.pb.inc_length(specs.len() as u64);
        let (inflow, reversed_load) = *self.aero.lock().expect("aero");
        let specs: Vec<RunSpec> = specs
            .iter()
            .map(|s| match s.settings {
                Some(_) => s.clone(),
                None if inflow.is_none() && reversed_load.is_none() => s.clone(),
                None => s
                    .clone()
                    .with_settings(s.b.aero_defaults.overridden(inflow, reversed_load)),
            })
            .collect();
        specs
            .par_iter()
            .map(|s| {
                let t0 = std::time::Instant::now();
                let f = fly_spec(s);
                self.pb.inc(1);
                (f, t0.elapsed().as_secs_f64())
            })
            .collect()
    }

    fn launch(&self, f: LaunchFile) -> Result<Launch, String> {
        Launch::resolve(&hess_default().overridden_by(&f), Path::new("experiment"))
            .map_err(|e| e.to_string())
    }
}

/// An experiment's inflow setting: "default" (the boomerang's own) or an inflow model.
fn settings_named(b: &Compiled, name: &str) -> Result<AeroSettings, String> {
    Ok(match name {
        "default" => b.aero_defaults,
        other => AeroSettings {
            inflow: other
                .parse::<InflowModel>()
                .map_err(|e| format!("params.inflows: {other}: {e}"))?,
            ..b.aero_defaults
        },
    })
}

/// A table header.
fn cols(names: &[&str]) -> Vec<String> {
    names.iter().map(|n| n.to_string()).collect()
}

fn ok(f: &Result<Flight, String>) -> Result<&Flight, String> {
    f.as_ref().map_err(|e| e.clone())
}

fn g(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

fn launch_note(b: &Boomerang, l: &Launch) -> String {
    l.describe(&b.name)
}

// ---------------------------------------------------------------- runner and report

/// An experiment's `[aero]` keys, checked.
fn aero_keys(e: &ExperimentFile) -> Result<(Option<InflowModel>, Option<ReversedLoad>), String> {
    let Some(a) = &e.aero else {
        return Ok((None, None));
    };
    let inflow = a
        .inflow
        .as_ref()
        .map(|s| {
            s.parse::<InflowModel>()
                .map_err(|x| format!("field `aero.inflow`: expected {x}, got \"{s}\""))
        })
        .transpose()?;
    let reversed_load = a
        .reversed_load
        .as_ref()
        .map(|s| {
            s.parse::<ReversedLoad>()
                .map_err(|x| format!("field `aero.reversed_load`: expected {x}, got \"{s}\""))
        })
        .transpose()?;
    Ok((inflow, reversed_load))
}

type Kind = fn(&Runner, &Params, &Path, &mut Outcome) -> Result<(), String>;

fn kind(name: &str) -> Option<Kind> {
    Some(match name {
        "torque_free" => torque_free,
        "convergence" => convergence,
        "scaling" => scaling,
        "vassberg" => vassberg,
        "hess_launches" => hess_launches,
        "smoothing_map" => smoothing_map::smoothing_map,
        "instability" => instability,
        "ground_impact" => ground_impact,
        "wind" => wind,
        "trim" => trim,
        "inflow" => inflow::inflow,
        "wobble_torque" => wobble::wobble_torque,
        "ladder" => ladder::ladder,
        "stability" => stability::stability_kind,
        "contact" => contact::contact,
        "published" => published::published,
        _ => return None,
    })
}

struct Result1 {
    e: ExperimentFile,
    outcome: Result<Outcome, String>,
    checks: Vec<(String, f64, String, bool, String)>,
    golden: Vec<(String, bool, String)>,
    seconds: f64,
}

pub fn run(args: &ValidateArgs) -> Result<bool, Error> {
    let exps = load_experiments(args)?;
    let mode = if args.quick { "quick" } else { "full" };
    plot::set_also_png(args.png);
    let out_root = args.out_dir.clone().unwrap_or_else(|| {
        args.root.join(if args.quick {
            "validation/out-quick"
        } else {
            "validation/out"
        })
    });
    let pb = if args.progress {
        ProgressBar::new(0)
    } else {
        ProgressBar::hidden()
    };
    pb.set_style(crate::progress::style(
        "{msg:20} [{bar:30}] {pos}/{len} flights, {rate}, ETA {eta}",
    ));
    let runner = Runner {
        pb: pb.clone(),
        root: args.root.clone(),
        cache: Default::default(),
        aero: Default::default(),
    };
    let started = std::time::Instant::now();
    let mut results = Vec::new();
    for e in exps {
        pb.set_message(e.id.clone());
        results.push(run_one(&runner, args, mode, e, &out_root)?);
    }
    pb.finish_and_clear();
    let all_pass = results
        .iter()
        .all(|r| r.outcome.is_ok() && r.checks.iter().all(|c| c.3) && r.golden.iter().all(|g| g.1));
    let report_path = if args.quick || args.out_dir.is_some() || args.only.is_some() {
        out_root.join("REPORT.md")
    } else {
        args.root.join("validation/REPORT.md")
    };
    let report = report_md(
        &results,
        mode,
        started.elapsed().as_secs_f64(),
        &out_root,
        report_path.parent().unwrap_or(Path::new(".")),
    );
    let timings = timings_md(args.quick, &results, started.elapsed().as_secs_f64());
    let timings_path = out_root.join("timings.md");
    boomerang::output::write_atomic(&timings_path, timings)
        .map_err(|e| Error::Io(format!("{}: {e}", timings_path.display())))?;
    boomerang::output::write_atomic(&report_path, &report)
        .map_err(|e| Error::Io(format!("{}: {e}", report_path.display())))?;
    // A full run of every experiment into the repository also renews README's copy of the
    // Findings (tests/validate.rs holds the two equal).
    if report_path == args.root.join("validation/REPORT.md") {
        let readme_path = args.root.join("README.md");
        if let Ok(readme) = std::fs::read_to_string(&readme_path) {
            if let Some(new) = readme_with_findings(&readme, &findings_md(&results)) {
                boomerang::output::write_atomic(&readme_path, new)
                    .map_err(|e| Error::Io(format!("{}: {e}", readme_path.display())))?;
            }
        }
    }
    print_results(&results);
    println!("report: {}", report_path.display());
    Ok(all_pass)
}

/// One experiment: run into `out_root`/its id (cleaned first), its checks and goldens
/// evaluated, its CSVs and summary written.
fn run_one(
    runner: &Runner,
    args: &ValidateArgs,
    mode: &str,
    e: ExperimentFile,
    out_root: &Path,
) -> Result<Result1, Error> {
    let out = out_root.join(&e.id);
    // Start clean so that no stale figure survives a changed experiment.
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).map_err(|err| Error::Io(format!("{}: {err}", out.display())))?;
    let mut params = e.params.clone();
    if args.quick {
        for (k, v) in &e.quick_params {
            params.insert(k.clone(), v.clone());
        }
    }
    *runner.aero.lock().expect("aero") = aero_keys(&e).expect("checked when read");
    let t0 = std::time::Instant::now();
    let mut o = Outcome::default();
    let outcome = kind(&e.kind).expect("checked")(runner, &Params(params), &out, &mut o).map(|_| o);
    let seconds = t0.elapsed().as_secs_f64();
    let mut checks = Vec::new();
    let mut golden = Vec::new();
    if let Ok(o) = &outcome {
        checks = evaluate_checks(&e, o);
        for (file, content) in &o.csvs {
            boomerang::output::write_atomic(out.join(file), content)
                .map_err(|err| Error::Io(format!("{}: {err}", out.join(file).display())))?;
        }
        golden = compare_goldens(args, mode, &e, o)?;
        boomerang::output::write_atomic(
            out.join("summary.md"),
            experiment_md(&e, o, &checks, &golden, seconds, ""),
        )
        .map_err(|err| Error::Io(format!("{}: {err}", out.join("summary.md").display())))?;
    }
    Ok(Result1 {
        e,
        outcome,
        checks,
        golden,
        seconds,
    })
}

/// timings.md: each experiment's wall time and the timings it measured.
fn timings_md(quick: bool, results: &[Result1], elapsed_s: f64) -> String {
    let mut timings = format!(
        "# Wall times of the last `boomerang validate{}` run\n\n{:.1} s on {} threads.\n\n| experiment | what | s |\n|---|---|---|\n",
        if quick { " --quick" } else { "" },
        elapsed_s,
        rayon::current_num_threads()
    );
    for r in results {
        let _ = writeln!(
            timings,
            "| {} | whole experiment | {:.2} |",
            r.e.id, r.seconds
        );
        if let Ok(o) = &r.outcome {
            for (what, t) in &o.timings {
                let _ = writeln!(timings, "| {} | {what} | {t:.3} |", r.e.id);
            }
        }
    }
    timings
}

/// Every experiment file (checked: syntax, kind, [aero]), or the one `--only` names.
fn load_experiments(args: &ValidateArgs) -> Result<Vec<ExperimentFile>, Error> {
    let dir = args.root.join("validation/experiments");
    let unreadable = |file: &Path, reason: String| {
        Error::Input(InputError::Unreadable {
            file: file.to_path_buf(),
            reason,
        })
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| {
            unreadable(
                &dir,
                format!("{e} (run from the repository root, or give --root)"),
            )
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut exps = Vec::new();
    let mut ids = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).map_err(|e| unreadable(f, e.to_string()))?;
        let e: ExperimentFile = toml::from_str(&text).map_err(|e| {
            Error::Input(InputError::Syntax {
                file: f.clone(),
                reason: e.to_string().trim().to_string(),
            })
        })?;
        if kind(&e.kind).is_none() {
            return Err(Error::Input(InputError::field(
                f,
                "kind",
                "one of torque_free, convergence, scaling, vassberg, hess_launches, smoothing_map, instability, ground_impact, wind, trim, inflow, wobble_torque, ladder",
                &e.kind,
            )));
        }
        aero_keys(&e).map_err(|why| {
            Error::Input(InputError::Syntax {
                file: f.clone(),
                reason: why,
            })
        })?;
        // An id may be given with or without its file's number (09-wind or wind).
        let numbered = f
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        ids.push(e.id.clone());
        if args
            .only
            .as_ref()
            .is_none_or(|o| *o == e.id || *o == numbered)
        {
            exps.push(e);
        }
    }
    if exps.is_empty() {
        return Err(Error::Input(InputError::Flag {
            source_name: "command line".into(),
            field: "--only".into(),
            expected: format!("an experiment id of {}: {}", dir.display(), ids.join(", ")),
            got: args.only.clone().unwrap_or_default(),
        }));
    }
    Ok(exps)
}

/// The experiment's checks against its figures: (figure, value, bound, pass, why).
fn evaluate_checks(e: &ExperimentFile, o: &Outcome) -> Vec<(String, f64, String, bool, String)> {
    let mut checks = Vec::new();
    for (name, c) in &e.checks {
        match o.figures.iter().find(|f| f.0 == *name) {
            Some((_, v, unit)) => {
                let pass = c.min.is_none_or(|m| *v >= m) && c.max.is_none_or(|m| *v <= m);
                let bound = match (c.min, c.max) {
                    (Some(a), Some(b)) => format!("{} … {}", g(a), g(b)),
                    (Some(a), None) => format!("≥ {}", g(a)),
                    (None, Some(b)) => format!("≤ {}", g(b)),
                    _ => "—".into(),
                };
                checks.push((
                    name.clone(),
                    *v,
                    format!("{bound} {unit}"),
                    pass,
                    c.why.clone(),
                ));
            }
            None => checks.push((
                name.clone(),
                f64::NAN,
                "figure missing".into(),
                false,
                c.why.clone(),
            )),
        }
    }
    checks
}

/// Each golden CSV of the experiment against its blessed copy (or blessed now):
/// (file, pass, what).
fn compare_goldens(
    args: &ValidateArgs,
    mode: &str,
    e: &ExperimentFile,
    o: &Outcome,
) -> Result<Vec<(String, bool, String)>, Error> {
    let mut golden = Vec::new();
    for (file, tol) in &e.golden {
        let new = o
            .csvs
            .iter()
            .find(|c| c.0 == *file)
            .map(|c| c.1.clone())
            .unwrap_or_default();
        let gpath = args
            .root
            .join("validation/golden")
            .join(mode)
            .join(&e.id)
            .join(file);
        if args.bless {
            std::fs::create_dir_all(gpath.parent().expect("parent"))
                .map_err(|err| Error::Io(format!("{}: {err}", gpath.display())))?;
            boomerang::output::write_atomic(&gpath, &new)
                .map_err(|err| Error::Io(format!("{}: {err}", gpath.display())))?;
            golden.push((file.clone(), true, "blessed".into()));
        } else {
            match std::fs::read_to_string(&gpath) {
                Ok(old) => match compare_golden(&new, &old, tol) {
                    Ok(()) => golden.push((
                        file.clone(),
                        true,
                        format!(
                            "matches {}",
                            gpath.strip_prefix(&args.root).unwrap_or(&gpath).display()
                        ),
                    )),
                    Err(why) => golden.push((file.clone(), false, why)),
                },
                Err(_) => golden.push((
                    file.clone(),
                    false,
                    format!("no blessed copy at {} (run with --bless)", gpath.display()),
                )),
            }
        }
    }
    Ok(golden)
}

/// One line an experiment, with what failed.
fn print_results(results: &[Result1]) {
    for r in results {
        let status = match &r.outcome {
            Err(e) => format!("ERROR {e}"),
            Ok(_) if r.checks.iter().all(|c| c.3) && r.golden.iter().all(|g| g.1) => "pass".into(),
            Ok(_) => "FAIL".into(),
        };
        println!("{:24} {:>7.1} s  {status}", r.e.id, r.seconds);
        for c in r.checks.iter().filter(|c| !c.3) {
            println!("    {}: {} outside {}", c.0, g(c.1), c.2);
        }
        for gl in r.golden.iter().filter(|g| !g.1) {
            println!("    golden {}: {}", gl.0, gl.2);
        }
    }
}
