//! `boomerang validate`: experiments as data (validation/experiments/*.toml), run in
//! parallel over their flights with a progress bar, written to an output directory (CSV,
//! SVG, summary.md) and gathered into REPORT.md with pass/fail where a tolerance applies.
//! Blessed CSVs (validation/golden/{quick,full}/<id>/) are compared column by column.
//!
//! Application layer: this module (like `cli`) does I/O; the physics stays in the library.

mod inflow;

use boomerang::aero::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::closed_form::{measured_omega_period_s, torque_free_period_s};
use boomerang::flight::{horizontal_distance_m, Flight, Impact};
use boomerang::launch::{hess_default, AirFile, Launch, LaunchFile};
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::ode::Tolerance;
use boomerang::plot::{self, Series};
use boomerang::rapier_model::{GyroMode, RapierOptions};
use boomerang::rigid::{self, BodyState, RigidBoomerang, REFERENCE_TOLERANCE};
use boomerang::smoothed::{CoefficientSource, SmoothedModel};
use boomerang::tables::{phase_average, AeroTables};
use boomerang::trim::{find_trims, TrimCondition};
use boomerang::vassberg::{cl_bar, cm_bar, VassbergBlades};
use boomerang::{Boomerang, Error, InputError};
use indicatif::{ProgressBar, ProgressStyle};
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
    csvs: Vec<(String, String)>,
    findings: Vec<String>,
}

impl Outcome {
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

fn smoothed() -> ModelConfig {
    ModelConfig::new(Model::Smoothed)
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

fn path3(f: &Flight) -> Vec<[f64; 3]> {
    f.rows.iter().map(|r| r.pos_m).collect()
}

fn launch_note(b: &Boomerang, l: &Launch) -> String {
    l.describe(&b.name)
}

// ---------------------------------------------------------------- experiments

/// Torque-free body (LL §37) and fast-top precession, against Rapier's own gyroscopic step.
fn torque_free(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let periods = p.f("periods")?;
    let native_dts = p.fs("native_dt_s")?;
    let cases = [
        ("stable", [8.0, 0.0, 60.0], 0usize),
        ("flip", [0.3, 20.0, 0.3], 1usize),
    ];
    let mut rows = Vec::new();
    for (case, w0, axis) in cases {
        rows.extend(torque_free_case(
            r,
            &b,
            (case, w0, axis),
            periods,
            &native_dts,
            out,
            o,
        )?);
    }
    o.tables.push((
        "Torque-free body against Landau & Lifshitz §37".into(),
        cols(&[
            "case",
            "model",
            "dt (s)",
            "closed-form period (s)",
            "period error",
            "max energy drift",
            "nutation at start (deg)",
            "max nutation (deg)",
        ]),
        rows,
    ));

    fast_top(r, p, &native_dts, o)
}

/// One torque-free case (name, ω0 in body axes, the ω component whose period is measured)
/// in every rotation integrator: table rows, figures and the nutation plot.
fn torque_free_case(
    r: &Runner,
    b: &Arc<Compiled>,
    (case, w0, axis): (&str, [f64; 3], usize),
    periods: f64,
    native_dts: &[f64],
    out: &Path,
    o: &mut Outcome,
) -> Result<Vec<Vec<String>>, String> {
    let i = b.inertia_principal_kg_m2;
    let default_dt = RapierOptions::default().dt_s;
    let mut rows = Vec::new();
    let w = Vector3::from(w0);
    let exact = torque_free_period_s(&i, &w);
    let l = r.launch(LaunchFile {
        omega_body_rad_s: Some(w0),
        position_m: Some([0.0, 0.0, 1e4]),
        t_max_s: Some(periods * exact),
        output_interval_s: Some(exact / 400.0),
        air: Some(AirFile {
            gravity_m_s2: Some(0.0),
            density_kg_m3: None,
        }),
        ..Default::default()
    })?;
    let models = gyro_models(&native_dts);
    let specs: Vec<RunSpec> = models
        .iter()
        .map(|m| RunSpec {
            b: b.clone(),
            launch: Launch {
                output_interval_s: if m.model == Model::Rapier {
                    m.rapier.dt_s.max(exact / 400.0)
                } else {
                    exact / 400.0
                },
                ..l.clone()
            },
            model: m.clone(),
            aero: false,
            settings: None,
            extra_torque: None,
        })
        .collect();
    let flights = r.run(&specs);
    let mut nut = Vec::new();
    for (m, f) in models.iter().zip(&flights) {
        let f = ok(f)?;
        let period_err = (measured_omega_period_s(f, axis) / exact - 1.0).abs();
        let e0 = f.rows[0].e_rot_j;
        let drift = f
            .rows
            .iter()
            .map(|r| (r.e_rot_j / e0 - 1.0).abs())
            .fold(0.0, f64::max);
        let n0 = f.rows[0].rigid.unwrap().nutation_deg;
        let n_max = f
            .rows
            .iter()
            .map(|r| r.rigid.unwrap().nutation_deg)
            .fold(0.0, f64::max);
        let key = m.key();
        o.fig(format!("{case}_period_error_{key}"), period_err, "relative");
        o.fig(format!("{case}_energy_drift_{key}"), drift, "relative");
        let dt = if m.model == Model::Rapier {
            g(m.rapier.dt_s)
        } else {
            "adaptive".into()
        };
        rows.push(vec![
            case.into(),
            m.name(),
            dt,
            g(exact),
            g(period_err),
            g(drift),
            g(n0),
            g(n_max),
        ]);
        nut.push(Series {
            name: m.name(),
            points: f
                .rows
                .iter()
                .map(|r| (r.t_s, r.rigid.unwrap().nutation_deg))
                .collect(),
        });
    }
    let file = format!("nutation-{case}.svg");
    plot::lines(
        &out.join(&file),
        &format!("Torque-free {case} spin: nutation (the closed form is periodic and bounded)"),
        &[format!("boomerang {}, I = ({:.3e}, {:.3e}, {:.3e}) kg m², ω0 = {:?} rad/s, no gravity, no air; Rapier dt {default_dt:e} s unless named", b.name, i.x, i.y, i.z, w0)],
        "t (s)",
        "nutation (deg)",
        &nut,
        false,
        false,
    )?;
    o.plots.push((file, format!("Nutation of the torque-free {case} case; the closed form keeps the angle between L and the 3-axis periodic.")));
    Ok(rows)
}

/// Precession of a fast symmetric top under a constant torque ⊥ its axis: T/(I3 ω).
fn fast_top(r: &Runner, p: &Params, native_dts: &[f64], o: &mut Outcome) -> Result<(), String> {
    // Precession of a fast symmetric top under c (e_z × ζ).
    let top = r.boomerang(&p.s("top_boomerang")?)?;
    let rb = RigidBoomerang::new(&top);
    let spin = 75.0;
    let omega_p = TOP_TORQUE_NM / (rb.inertia_kg_m2.z * spin);
    let l0 = r.launch(LaunchFile {
        position_m: Some([0.0, 0.0, 1e4]),
        psi_deg: Some(0.0),
        t_max_s: Some(p.f("precession_t_s")?),
        output_interval_s: Some(0.01),
        air: Some(AirFile {
            gravity_m_s2: Some(0.0),
            density_kg_m3: None,
        }),
        ..Default::default()
    })?;
    let s0 = rigid::initial_state(&rb, &l0);
    let wb = Vector3::new(0.0, 0.0, spin) + s0.attitude.inverse() * (omega_p * Vector3::z());
    let l = Launch {
        omega_body_rad_s: Some([wb.x, wb.y, wb.z]),
        ..l0
    };
    let models = gyro_models(native_dts);
    let specs: Vec<RunSpec> = models
        .iter()
        .map(|m| RunSpec {
            b: top.clone(),
            launch: l.clone(),
            model: m.clone(),
            aero: false,
            settings: None,
            extra_torque: Some(top_torque),
        })
        .collect();
    let mut rows = Vec::new();
    for (m, f) in models.iter().zip(r.run(&specs)) {
        let f = f?;
        let (a, z) = (&f.rows[0], f.landing());
        let rate = (z.phi_deg - a.phi_deg).to_radians() / (z.t_s - a.t_s);
        let err = (rate / omega_p - 1.0).abs();
        let key = m.key();
        o.fig(format!("precession_error_{key}"), err, "relative");
        rows.push(vec![m.name(), g(omega_p), g(rate), g(err)]);
    }
    o.tables.push((
        format!("Fast symmetric top ({}, I1 = I2) under a constant torque {TOP_TORQUE_NM} N m ⊥ axis: precession T/(I3 ω)", top.name),
        cols(&["model", "T/(I3 ω) (rad/s)", "measured (rad/s)", "error"]),
        rows,
    ));
    Ok(())
}

/// The reference, the Rapier model, and Rapier's native gyroscopic step at each dt.
fn gyro_models(native_dts: &[f64]) -> Vec<ModelConfig> {
    let mut models = vec![rigid(REFERENCE_TOLERANCE), rapier(RapierOptions::default())];
    for &dt in native_dts {
        models.push(rapier(RapierOptions {
            gyro: GyroMode::Native,
            dt_s: dt,
            ..RapierOptions::default()
        }));
    }
    models
}

const TOP_TORQUE_NM: f64 = 0.05;
fn top_torque(s: &BodyState) -> Vector3<f64> {
    TOP_TORQUE_NM * Vector3::z().cross(&(s.attitude * Vector3::z()))
}

/// Rapier model against the reference as dt shrinks.
fn convergence(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let dts = p.fs("dt_s")?;
    let t_check = p.f("t_check_s")?;
    let l = r.launch(LaunchFile::default())?;
    let tight = Tolerance {
        rtol: 1e-12,
        atol: 1e-12,
        h_max: 0.01,
        h_init: 1e-5,
    };
    // The landing reference at the tight tolerance too: at REFERENCE_TOLERANCE (1e-9) its
    // own landing error is 0.4 mm (rtol 1e-12 against 1e-11: 0.4 µm), as large as the
    // finest dt's error, and round-off moved it by 0.3 mm.
    let mut specs = vec![
        RunSpec::new(b.clone(), l.clone(), rigid(tight)),
        RunSpec::new(
            b.clone(),
            Launch {
                t_max_s: t_check,
                ..l.clone()
            },
            rigid(tight),
        ),
    ];
    for &dt in &dts {
        let ro = RapierOptions {
            dt_s: dt,
            after_landing_s: 0.0,
            ..RapierOptions::default()
        };
        specs.push(RunSpec::new(b.clone(), l.clone(), rapier(ro)));
        specs.push(RunSpec::new(
            b.clone(),
            Launch {
                t_max_s: t_check,
                ..l.clone()
            },
            rapier(ro),
        ));
    }
    let timed = r.run_timed(&specs);
    let times: Vec<f64> = timed.iter().map(|t| t.1).collect();
    let flights: Vec<Result<Flight, String>> = timed.into_iter().map(|t| t.0).collect();
    let reference = ok(&flights[0])?;
    let ref_land = Vector3::from(reference.landing().pos_m);
    o.fig("reference_wall_time", times[0], "s");
    let ref_check = Vector3::from(ok(&flights[1])?.landing().pos_m);
    let mut rows = Vec::new();
    let (mut land_pts, mut check_pts) = (Vec::new(), Vec::new());
    let mut csv =
        String::from("dt_s,landing_error_m,position_error_at_check_m,landing_time_error_s,steps\n");
    for (k, &dt) in dts.iter().enumerate() {
        let f = ok(&flights[2 + 2 * k])?;
        let c = ok(&flights[3 + 2 * k])?;
        let cm = Vector3::from(f.touchdown().1);
        let e_land = (cm - ref_land).norm();
        let e_check = (Vector3::from(c.landing().pos_m) - ref_check).norm();
        let e_t = f.landing().t_s - reference.landing().t_s;
        let steps = f.impact.as_ref().map(|i| i.steps).unwrap_or(0);
        o.fig(format!("landing_error_dt_{dt:e}"), e_land, "m");
        o.fig(format!("check_error_dt_{dt:e}"), e_check, "m");
        land_pts.push((dt, e_land));
        check_pts.push((dt, e_check));
        rows.push(vec![
            g(dt),
            g(e_land),
            g(e_check),
            g(e_t),
            steps.to_string(),
            format!("{:.0}", 1e3 * times[2 + 2 * k]),
        ]);
        let _ = writeln!(csv, "{dt:e},{e_land:.6e},{e_check:.6e},{e_t:.6e},{steps}");
    }
    if check_pts.len() >= 2 {
        // Least-squares slope of log error against log dt (the errors scatter: the force
        // jumps at flow reversal fall at a different place in the step for each dt).
        o.fig("observed_order_at_check", log_log_slope(&check_pts), "");
    }
    let default_dt = RapierOptions::default().dt_s;
    if let Some(k) = dts.iter().position(|d| (*d - default_dt).abs() < 1e-15) {
        o.fig("landing_error_default_dt", land_pts[k].1, "m");
    }
    o.tables.push((
        format!("Rapier model against the reference (c.m. at first contact; position at t = {t_check} s against a 1e-12 reference)"),
        cols(&["dt (s)", "landing error (m)", "error at check time (m)", "landing time error (s)", "steps", "wall time (ms, 2 runs in parallel)"]),
        rows,
    ));
    o.csvs.push(("convergence.csv".into(), csv));
    plot_convergence(
        out,
        o,
        &launch_note(&b, &l),
        &dts,
        t_check,
        land_pts,
        check_pts,
    )
}

/// Least-squares slope of ln y against ln x.
fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points.iter().map(|(d, e)| (d.ln(), e.ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// Errors against dt on log axes, with slopes 1 and 2 for reference.
fn plot_convergence(
    out: &Path,
    o: &mut Outcome,
    note: &str,
    dts: &[f64],
    t_check: f64,
    land_pts: Vec<(f64, f64)>,
    check_pts: Vec<(f64, f64)>,
) -> Result<(), String> {
    let slope = |order: f64, k: f64| -> Series {
        Series {
            name: format!("slope {order}"),
            points: dts
                .iter()
                .map(|d| (*d, k * (d / dts[0]).powf(order)))
                .collect(),
        }
    };
    let file = "convergence.svg".to_string();
    plot::lines(
        &out.join(&file),
        "Rapier model: error against the reference integrator",
        &[note.to_string()],
        "dt (s)",
        "error (m)",
        &[
            Series {
                name: "landing point (c.m. at first contact)".into(),
                points: land_pts,
            },
            Series {
                name: format!("position at t = {t_check} s"),
                points: check_pts.clone(),
            },
            slope(1.0, check_pts[0].1),
            slope(2.0, check_pts[0].1),
        ],
        true,
        true,
    )?;
    o.plots.push((
        file,
        "Errors against dt on log axes, with slopes 1 and 2 for reference.".into(),
    ));
    Ok(())
}

/// Hess §4 scaling with a fixed (p = 0): density × f, v0 and ω0 × √f: path × f at √f t.
fn scaling(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let factors = p.fs("factors")?;
    let models: Vec<ModelConfig> = p
        .ss("models")?
        .iter()
        .map(|m| parse_model(m))
        .collect::<Result<_, _>>()?;
    let base = r.launch(LaunchFile {
        output_interval_s: Some(0.05),
        ..Default::default()
    })?;
    let mut specs = Vec::new();
    for m in &models {
        specs.push(RunSpec::new(b.clone(), base.clone(), m.clone()));
        for &f in &factors {
            let mut bs = (*b).clone();
            bs.mass_kg *= f;
            bs.density_kg_m3 *= f;
            bs.inertia_principal_kg_m2 *= f;
            let sf = f.sqrt();
            let l = Launch {
                speed_m_s: base.speed_m_s * sf,
                spin_rad_s: base.spin_rad_s * sf,
                position_m: base.position_m.map(|x| x * f),
                t_max_s: base.t_max_s * sf,
                output_interval_s: base.output_interval_s * sf,
                ..base.clone()
            };
            specs.push(RunSpec::new(Arc::new(Compiled::new(bs)), l, m.clone()));
        }
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut k = 0;
    let mut top = Vec::new();
    for m in &models {
        let f0 = ok(&flights[k])?;
        k += 1;
        let size = f0.max_range_m().max(1.0);
        for &f in &factors {
            let fs = ok(&flights[k])?;
            k += 1;
            // Rows at the same index are at t and √f t; the landing rows are left out (the
            // rigid landing is on the unscaled body's lowest point).
            let n = (f0.rows.len().min(fs.rows.len())).saturating_sub(1);
            let dev = (0..n)
                .map(|i| {
                    (Vector3::from(fs.rows[i].pos_m) / f - Vector3::from(f0.rows[i].pos_m)).norm()
                })
                .fold(0.0, f64::max)
                / size;
            let t_ratio = fs.landing().t_s / (f0.landing().t_s * f.sqrt());
            o.fig(
                format!("deviation_{}_f{f}", m.name()),
                dev,
                "of flight size",
            );
            rows.push(vec![m.name(), g(f), g(dev), g(t_ratio)]);
            if f == factors[factors.len() - 1] {
                top.push((format!("{} base", m.name()), path3(f0)));
                top.push((
                    format!("{} scaled f = {f}, ÷ f", m.name()),
                    fs.rows.iter().map(|r| r.pos_m.map(|x| x / f)).collect(),
                ));
            }
        }
    }
    o.tables.push((
        "Scaled flights (density × f, v0 and ω0 × √f) against f × the base path at √f t".into(),
        cols(&[
            "model",
            "f",
            "largest deviation / max range",
            "landing time / (√f × base)",
        ]),
        rows,
    ));
    let file = "scaling-paths.svg".to_string();
    plot::projections(
        &out.join(&file),
        "Scaling law: base paths and the largest scaled paths divided by f",
        &[launch_note(&b, &base)],
        &top,
    )?;
    o.plots.push((
        file,
        "The base flight and the largest scaled flight divided by f, three projections at one scale.".into(),
    ));
    o.findings.push("In the smoothed model the law is exact (Ω, α and the path shape are invariant). The full rigid body keeps Ω = ωa/v but turns f times as many revolutions per flight, so its wobble (and everything that depends on the spin phase) does not scale: the deviation measures that.".into());
    Ok(())
}

/// BET phase average against Vassberg's closed forms; trims and stability from both sources.
fn vassberg(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let (rad, c, a0, slope) = (0.3, 0.05, 0.05, 2.0 * PI);
    let aero = boomerang::vassberg::straight_blades(p.f("elements")? as usize, c, rad, a0, slope);
    let norm = 2.0 * c / (2.0 * rad);
    let chis = p.fs("chi")?;
    let (mut e_cl, mut e_cm) = (0.0f64, 0.0f64);
    let mut rows = Vec::new();
    let (mut bet_cl, mut v_cl, mut bet_cm, mut v_cm) = (vec![], vec![], vec![], vec![]);
    for &chi in &chis {
        for alpha_deg in [0.0, 5.0] {
            let al = f64::to_radians(alpha_deg);
            let f = phase_average(&aero, rad, 1.0, chi, al);
            let (cl, cm) = (f[2] / norm, f[3] / norm);
            let (clv, cmv) = (
                cl_bar(chi, al, slope * a0, slope),
                cm_bar(chi, al, slope * a0, slope),
            );
            // Vassberg linearises in α: compare at α = 0; α = 5° rows show the nonlinearity.
            if alpha_deg == 0.0 {
                e_cl = e_cl.max(((cl - clv) / clv).abs());
                e_cm = e_cm.max(((cm - cmv) / cmv).abs());
            } else {
                o.fig(
                    format!("alpha5_difference_cm_chi{chi}"),
                    (cm - cmv) / cmv,
                    "relative",
                );
            }
            rows.push(vec![
                g(chi),
                g(alpha_deg),
                g(cl),
                g(clv),
                g(cm),
                g(cmv),
                g(f[4] / norm),
            ]);
            if alpha_deg == 0.0 {
                bet_cl.push((chi, cl));
                v_cl.push((chi, clv));
                bet_cm.push((chi, cm));
                v_cm.push((chi, cmv));
            }
        }
    }
    o.fig("max_relative_error_cl", e_cl, "relative");
    o.fig("max_relative_error_cm", e_cm, "relative");
    o.tables.push((
        "Phase-averaged blade elements (straight radial blades, constant chord, linear lift, no drag) against Vassberg's C̄L, C̄M".into(),
        cols(&["χ = ωR/V", "α (deg)", "C̄L BET", "C̄L Vassberg", "C̄M BET", "C̄M Vassberg", "C̄P BET"]),
        rows,
    ));
    let file = "vassberg-coefficients.svg".to_string();
    plot::lines(
        &out.join(&file),
        "Vassberg's closed forms against the phase-averaged blade elements (α = 0)",
        &[format!(
            "two blades, R = {rad} m, C = {c} m, C_l = 2π (α + {a0}), no drag, no stall"
        )],
        "χ = ωR/V",
        "coefficient",
        &[
            Series {
                name: "C̄L blade elements".into(),
                points: bet_cl,
            },
            Series {
                name: "C̄L Vassberg".into(),
                points: v_cl,
            },
            Series {
                name: "C̄M blade elements".into(),
                points: bet_cm,
            },
            Series {
                name: "C̄M Vassberg".into(),
                points: v_cm,
            },
        ],
        false,
        false,
    )?;
    o.plots.push((
        file,
        "Lift and rolling-moment coefficients against the advance ratio.".into(),
    ));

    vassberg_trims(r, p, o)
}

/// Trims of a real boomerang from both sources: its phase-averaged blade elements (no
/// inflow, as Vassberg's forms have none) and Vassberg's coefficients.
fn vassberg_trims(r: &Runner, p: &Params, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let tables = SmoothedModel::new(&b, CoefficientSource::Tables(AeroTables::default_mesh(&b)));
    let vb = VassbergBlades::from_boomerang(&b, None);
    let vas = SmoothedModel::new(&b, CoefficientSource::Vassberg(vb));
    let mut rows = Vec::new();
    for &om in &p.fs("reduced_spin")? {
        let cond = TrimCondition {
            reduced_spin: om,
            speed_m_s: 28.0,
            theta_rad: PI / 2.0,
            psi_rad: 0.0,
            density_kg_m3: 1.2,
            gravity_m_s2: 9.8,
        };
        let show = |m: &SmoothedModel| -> String {
            let t = find_trims(m, &cond);
            if t.is_empty() {
                "none in −5…45°".into()
            } else {
                t.iter()
                    .map(|t| {
                        format!(
                            "{:.2}° ({})",
                            t.alpha_rad.to_degrees(),
                            if t.stable { "stable" } else { "unstable" }
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        };
        let vt = find_trims(&vas, &cond);
        let chi = om * vb.radius_m / b.radius_m;
        let v35 = vt
            .first()
            .map(|t| {
                let (dk, st) = vb.stability(chi, t.alpha_rad);
                format!(
                    "dκ/dα = {dk:.3} ({})",
                    if st { "stable" } else { "unstable" }
                )
            })
            .unwrap_or_else(|| "—".into());
        rows.push(vec![g(om), show(&tables), show(&vas), v35]);
    }
    o.tables.push((
        format!("Trim angle of incidence of {} at θ = 90° (Hess (5.2)/(5.4)): tables against Vassberg's coefficients, and Vassberg's stability (35)", b.name),
        cols(&["Ω", "tables (BET average)", "Vassberg", "Vassberg (35)"]),
        rows,
    ));
    Ok(())
}

fn hess_launch_files(r: &Runner, names: &[String]) -> Result<Vec<(String, Launch)>, String> {
    names
        .iter()
        .map(|n| {
            let p = r.root.join("boomerangs/launches").join(format!("{n}.toml"));
            let f = LaunchFile::load(&p).map_err(|e| e.to_string())?;
            let l = Launch::resolve(&hess_default().overridden_by(&f), &p)
                .map_err(|e| e.to_string())?;
            Ok((n.clone(), l))
        })
        .collect()
}

/// Hess's table 10.1 launches in all three models.
fn hess_launches(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let models: Vec<ModelConfig> = p
        .ss("models")?
        .iter()
        .map(|m| parse_model(m))
        .collect::<Result<_, _>>()?;
    let launches = hess_launch_files(r, &p.ss("launches")?)?;
    let mut specs = Vec::new();
    for (_, l) in &launches {
        for m in &models {
            specs.push(RunSpec::new(
                b.clone(),
                Launch {
                    output_interval_s: 0.02,
                    ..l.clone()
                },
                m.clone(),
            ));
        }
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut csv = String::from("launch,model,flight_time_s,landing_x_m,landing_y_m,distance_from_thrower_m,max_range_m,max_height_m,max_alpha_deg,max_nutation_deg\n");
    let mut diffs = Vec::new();
    let mut worst = 0.0f64;
    for (li, (name, l)) in launches.iter().enumerate() {
        let mine = &flights[li * models.len()..(li + 1) * models.len()];
        let t = HessTables {
            rows: &mut rows,
            csv: &mut csv,
            diffs: &mut diffs,
            worst_rapier_rigid: &mut worst,
        };
        hess_launch(&b, (li, name, l), &models, mine, t, out, o)?;
    }
    o.tables.push((
        "Landing and extent of each flight (smoothed: c.m. reaches z = 0; rigid models: lowest point reaches z = 0)".into(),
        cols(&["launch", "model", "flight time (s)", "landing x (m)", "landing y (m)", "distance from thrower (m)", "max range (m)", "max height (m)", "max α (deg)", "max nutation (deg)"]),
        rows,
    ));
    o.tables.push((
        "Differences between models".into(),
        cols(&[
            "launch",
            "models",
            "landing-point distance (m)",
            "flight-time difference (s)",
        ]),
        diffs,
    ));
    o.fig("max_landing_distance_rapier_vs_rigid", worst, "m");
    o.csvs.push(("landings.csv".into(), csv));
    Ok(())
}

/// Where `hess_launch` appends its rows.
struct HessTables<'a> {
    rows: &'a mut Vec<Vec<String>>,
    csv: &'a mut String,
    diffs: &'a mut Vec<Vec<String>>,
    /// The largest landing-point distance between rapier and rigid so far.
    worst_rapier_rigid: &'a mut f64,
}

/// One launch in every model: landing rows, differences between models, the paths plot
/// (and for the first launch the α history).
fn hess_launch(
    b: &Arc<Compiled>,
    (li, name, l): (usize, &String, &Launch),
    models: &[ModelConfig],
    flights: &[Result<Flight, String>],
    t: HessTables,
    out: &Path,
    o: &mut Outcome,
) -> Result<(), String> {
    let mut paths = Vec::new();
    let mut alphas = Vec::new();
    let mut per_model: Vec<(String, [f64; 2], f64)> = Vec::new();
    for (mi, m) in models.iter().enumerate() {
        let f = ok(&flights[mi])?;
        let land = f.landing();
        let max_alpha = f.rows.iter().map(|r| r.alpha_deg).fold(f64::MIN, f64::max);
        let max_nut = f.max_nutation_deg().unwrap_or(0.0).max(0.0);
        t.rows.push(vec![
            name.clone(),
            m.name(),
            g(land.t_s),
            g(land.pos_m[0]),
            g(land.pos_m[1]),
            g(f.distance_from_thrower_m()),
            g(f.max_range_m()),
            g(f.max_height_m()),
            g(max_alpha),
            g(max_nut),
        ]);
        let _ = writeln!(
            t.csv,
            "{name},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            m.name(),
            land.t_s,
            land.pos_m[0],
            land.pos_m[1],
            f.distance_from_thrower_m(),
            f.max_range_m(),
            f.max_height_m(),
            max_alpha,
            max_nut
        );
        paths.push((m.name(), path3(f)));
        alphas.push(Series {
            name: m.name(),
            points: f.rows.iter().map(|r| (r.t_s, r.alpha_deg)).collect(),
        });
        per_model.push((m.name(), [land.pos_m[0], land.pos_m[1]], land.t_s));
    }
    let mut diff = |a: &(String, [f64; 2], f64), b2: &(String, [f64; 2], f64)| {
        let d = (a.1[0] - b2.1[0]).hypot(a.1[1] - b2.1[1]);
        t.diffs.push(vec![
            name.clone(),
            format!("{} − {}", b2.0, a.0),
            g(d),
            g(b2.2 - a.2),
        ]);
        if a.0 == "rigid" && b2.0 == "rapier" {
            *t.worst_rapier_rigid = t.worst_rapier_rigid.max(d);
        }
    };
    for k in 1..per_model.len() {
        diff(&per_model[0], &per_model[k]);
    }
    if per_model.len() >= 3 {
        diff(&per_model[1], &per_model[2]);
    }
    let file = format!("paths-{}.svg", name.replace('/', "-"));
    plot::projections(
        &out.join(&file),
        &format!("Hess 1973 launch {name}: paths in each model"),
        &[launch_note(&b, l)],
        &paths,
    )?;
    o.plots.push((
        file,
        format!("{name}: three orthogonal projections, one scale (Hess's fig. 10.1 layout)."),
    ));
    if li == 0 {
        let file = format!("alpha-{}.svg", name.replace('/', "-"));
        plot::lines(
            &out.join(&file),
            &format!("Angle of incidence, launch {name}"),
            &[launch_note(&b, l)],
            "t (s)",
            "α (deg)",
            &alphas,
            false,
            false,
        )?;
        o.plots.push((
            file,
            "α history in each model (the rigid models' α oscillates with the wobble).".into(),
        ));
    }
    Ok(())
}

/// Divergence of the full model from the smoothed one over spin ratio and elbow angle.
fn smoothing_map(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let family = p.ss("boomerangs")?;
    let control = p.s("control")?;
    let chis = p.fs("chi0")?;
    let speed = 28.0;
    let mut names = family.clone();
    names.push(control.clone());
    let mut specs = Vec::new();
    for n in &names {
        let b = r.boomerang(n)?;
        for &chi in &chis {
            let spin = chi * speed / (2.0 * PI * b.radius_m);
            let l = r.launch(LaunchFile {
                spin_rev_s: Some(spin),
                output_interval_s: Some(0.01),
                ..Default::default()
            })?;
            for m in [smoothed(), rigid(REFERENCE_TOLERANCE)] {
                specs.push(RunSpec::new(b.clone(), l.clone(), m));
            }
        }
    }
    let flights = r.run(&specs);
    let mut grid = vec![vec![f64::NAN; chis.len()]; names.len()];
    let mut rows = Vec::new();
    let mut csv = String::from("boomerang,elbow_or_arms,inertia_gap,chi0,divergence,landing_difference_m,max_nutation_deg,t_smoothed_s,t_rigid_s\n");
    let mut k = 0;
    for (ni, n) in names.iter().enumerate() {
        let b = r.boomerang(n)?;
        for (ci, &chi) in chis.iter().enumerate() {
            let (fs, fr) = (ok(&flights[k])?, ok(&flights[k + 1])?);
            k += 2;
            let n_common = fs.rows.len().min(fr.rows.len()).saturating_sub(1);
            let size = fs.max_range_m().max(fr.max_range_m()).max(1.0);
            let div = (0..n_common)
                .map(|i| (Vector3::from(fs.rows[i].pos_m) - Vector3::from(fr.rows[i].pos_m)).norm())
                .fold(0.0, f64::max)
                / size;
            let (ls, lr) = (fs.landing().pos_m, fr.landing().pos_m);
            let dland = horizontal_distance_m(&ls, &lr);
            let nut = fr.max_nutation_deg().unwrap_or(0.0).max(0.0);
            grid[ni][ci] = div;
            let label = match b.elbow_angle_deg {
                Some(e) if *n != control => format!("{e:03}"),
                _ => format!("{} arms", b.arm_count),
            };
            rows.push(vec![
                n.clone(),
                g(b.inertia_gap()),
                g(chi),
                g(div),
                g(dland),
                g(nut),
            ]);
            let _ = writeln!(
                csv,
                "{n},{label},{:.6},{chi},{div:.6},{dland:.6},{nut:.6},{:.6},{:.6}",
                b.inertia_gap(),
                fs.landing().t_s,
                fr.landing().t_s
            );
        }
    }
    let ys: Vec<f64> = (0..names.len()).map(|i| i as f64).collect();
    let file = "divergence-map.svg".to_string();
    plot::heatmap(
        &out.join(&file),
        "Where smoothing breaks down: divergence of the rigid body from the smoothed model",
        &[
            "launch: Hess's θ = 90°, ψ = −20°, 28 m/s, from 2 m; spin set by χ0 = ω a / v; classic-NNN: elbow angle NNN°, tri-blade: I1 = I2 control".into(),
        ],
        "initial spin ratio χ0 = ω a / v",
        "boomerang",
        &chis,
        &ys,
        &grid,
        0.1,
        "largest position difference / flight size",
        &names,
        family.len(),
    )?;
    o.plots.push((file, "Divergence (largest position difference over the common flight time, divided by the larger maximum range); black line: 10 %.".into()));
    let fam_min = grid[..family.len()]
        .iter()
        .flatten()
        .copied()
        .fold(f64::MAX, f64::min);
    let ctrl_max = grid[family.len()].iter().copied().fold(0.0, f64::max);
    o.fig("min_divergence_two_arm_family", fam_min, "of flight size");
    o.fig("max_divergence_control", ctrl_max, "of flight size");
    o.tables.push((
        "Divergence, landing-point difference and largest nutation of the rigid body".into(),
        cols(&[
            "boomerang",
            "(I3 − I2)/I3",
            "χ0",
            "divergence",
            "landing difference (m)",
            "max nutation (deg)",
        ]),
        rows,
    ));
    o.csvs.push(("divergence.csv".into(), csv));
    Ok(())
}

/// Nutation against elbow angle and spin, rigid and rapier.
fn instability(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let names = p.ss("boomerangs")?;
    let spins = p.fs("spin_rev_s")?;
    let t_obs = p.f("t_observe_s")?;
    let models = [
        rigid(REFERENCE_TOLERANCE),
        rapier(RapierOptions {
            after_landing_s: 0.0,
            ..RapierOptions::default()
        }),
    ];
    let mut specs = Vec::new();
    for n in &names {
        let b = r.boomerang(n)?;
        for &s in &spins {
            let l = r.launch(LaunchFile {
                spin_rev_s: Some(s),
                t_max_s: Some(t_obs),
                output_interval_s: Some(0.002),
                ..Default::default()
            })?;
            for m in &models {
                specs.push(RunSpec::new(b.clone(), l.clone(), m.clone()));
            }
        }
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut series: Vec<Series> = spins
        .iter()
        .map(|s| Series {
            name: format!("rigid, {s} rev/s"),
            points: vec![],
        })
        .collect();
    let mut growth_series: Vec<Series> = spins
        .iter()
        .map(|s| Series {
            name: format!("rigid, {s} rev/s"),
            points: vec![],
        })
        .collect();
    let mut worst_disagreement = 0.0f64;
    let mut csv =
        String::from("boomerang,inertia_gap,spin_rev_s,model,max_nutation_deg,growth_rate_per_s\n");
    let mut k = 0;
    for n in &names {
        let b = r.boomerang(n)?;
        for (si, &s) in spins.iter().enumerate() {
            let mut vals = Vec::new();
            for m in &models {
                let f = ok(&flights[k])?;
                k += 1;
                let (peak, growth) = f.nutation_growth(t_obs);
                let _ = writeln!(
                    csv,
                    "{n},{:.6},{s},{},{peak:.6},{growth:.6}",
                    b.inertia_gap(),
                    m.name()
                );
                vals.push((peak, growth));
            }
            worst_disagreement = worst_disagreement.max((vals[0].0 - vals[1].0).abs());
            series[si].points.push((b.inertia_gap(), vals[0].0));
            growth_series[si].points.push((b.inertia_gap(), vals[0].1));
            rows.push(vec![
                n.clone(),
                g(b.inertia_gap()),
                g(s),
                g(vals[0].0),
                g(vals[1].0),
                g(vals[0].1),
                g(vals[1].1),
            ]);
        }
    }
    o.fig(
        "max_peak_nutation_difference_rigid_vs_rapier",
        worst_disagreement,
        "deg",
    );
    first_tumbling(r, &names, &spins, &series, t_obs, o);
    o.tables.push((
        format!("Nutation in the first {t_obs} s of Hess's default launch (growth rate: ln(peak in the last 30 % / peak in the first 10 %) / (0.8 t))"),
        cols(&["boomerang", "(I3 − I2)/I3", "spin (rev/s)", "peak nutation rigid (deg)", "peak nutation rapier (deg)", "growth rigid (1/s)", "growth rapier (1/s)"]),
        rows,
    ));
    for (file, s, yl) in [
        ("nutation-vs-gap.svg", series, "peak nutation (deg)"),
        (
            "growth-vs-gap.svg",
            growth_series,
            "nutation growth rate (1/s)",
        ),
    ] {
        plot::lines(&out.join(file), &format!("Obtuse-angle family: {yl} against (I3 − I2)/I3"), &[format!("classic-090 … classic-170 (elbow angle rising to the left); Hess's default launch, first {t_obs} s; reference integrator")], "(I3 − I2)/I3", yl, &s, false, false)?;
        o.plots.push((
            file.into(),
            format!("{yl} against the inertia gap (obtuse elbows on the left)."),
        ));
    }
    o.csvs.push(("nutation.csv".into(), csv));
    Ok(())
}

/// The ground-impact cases of the full-model issue.
/// The first elbow angle (of the [v_shape]) at which the body tumbles at each spin: peak
/// nutation beyond 90°, the spin axis turned over.
fn first_tumbling(
    r: &Runner,
    names: &[String],
    spins: &[f64],
    series: &[Series],
    t_obs: f64,
    o: &mut Outcome,
) {
    for (si, s) in spins.iter().enumerate() {
        let first = names
            .iter()
            .zip(&series[si].points)
            .find(|(_, p)| p.1 > 90.0)
            .and_then(|(n, _)| r.boomerang(n).ok()?.elbow_angle_deg);
        match first {
            Some(e) => {
                o.fig(format!("first_tumbling_elbow_deg_spin{s}"), e, "deg");
                o.findings.push(format!(
                    "At {s} rev/s the body first tumbles (peak nutation > 90°) at an elbow angle of {e}°."
                ));
            }
            None => o.findings.push(format!(
                "At {s} rev/s no member of the family tumbled within {t_obs} s."
            )),
        }
    }
}

/// The ground-impact launch files of boomerangs/launches/impact, by name.
fn impact_cases(r: &Runner) -> Result<Vec<(String, LaunchFile)>, String> {
    let dir = r.root.join("boomerangs/launches/impact");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let name = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            LaunchFile::load(p)
                .map(|f| (name, f))
                .map_err(|e| e.to_string())
        })
        .collect()
}

/// Each impact case without air in the reference integrator and in Rapier (5 s after the
/// first contact).
fn impact_specs(
    r: &Runner,
    b: &Arc<Compiled>,
    cases: &[(String, LaunchFile)],
) -> Result<Vec<RunSpec>, String> {
    let mut specs = Vec::new();
    for (_, lf) in cases {
        let l = r.launch(LaunchFile {
            t_max_s: Some(10.0),
            ..lf.clone()
        })?;
        specs.push(RunSpec {
            b: b.clone(),
            launch: l.clone(),
            model: rigid(REFERENCE_TOLERANCE),
            aero: false,
            settings: None,
            extra_torque: None,
        });
        specs.push(RunSpec {
            b: b.clone(),
            launch: l,
            model: rapier(RapierOptions {
                after_landing_s: 5.0,
                ..RapierOptions::default()
            }),
            aero: false,
            settings: None,
            extra_torque: None,
        });
    }
    Ok(specs)
}

fn ground_impact(r: &Runner, p: &Params, _out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let cases = impact_cases(r)?;
    let mut specs = impact_specs(r, &b, &cases)?;
    // Hess's default flight with air through landing to rest, twice: the contact shapes
    // always in the world, and (the default) only near the ground. The flights are the same
    // to the first contact; Rapier then meets the contact pairs in another order.
    let hess = r.launch(LaunchFile::default())?;
    for cull_contact_shapes in [false, true] {
        specs.push(RunSpec::new(
            b.clone(),
            hess.clone(),
            rapier(RapierOptions {
                after_landing_s: 5.0,
                cull_contact_shapes,
                ..RapierOptions::default()
            }),
        ));
    }
    let flights = r.run(&specs);
    let (always, culled) = (
        ok(&flights[specs.len() - 2])?,
        ok(&flights[specs.len() - 1])?,
    );
    let (ia, ic) = (
        always.impact.clone().unwrap_or_default(),
        culled.impact.clone().unwrap_or_default(),
    );
    let rest =
        |i: &Impact, f: &Flight| Vector3::from(i.rest_position_m.unwrap_or(f.landing().pos_m));
    let first_contact_shift = (Vector3::from(ia.first_contact_cm_m.unwrap_or_default())
        - Vector3::from(ic.first_contact_cm_m.unwrap_or_default()))
    .norm();
    let rest_shift = (rest(&ia, always) - rest(&ic, culled)).norm();
    let mut rows = Vec::new();
    let (mut pen, mut gain, mut dt_contact) = (0.0f64, f64::MIN, 0.0f64);
    for (k, (name, _)) in cases.iter().enumerate() {
        let (fr, fp) = (ok(&flights[2 * k])?, ok(&flights[2 * k + 1])?);
        let i = fp.impact.clone().unwrap_or_default();
        let t_ref = fr.landing().t_s;
        let t_hit = i.first_contact_t_s.unwrap_or(f64::NAN);
        pen = pen.max(i.max_penetration_m);
        gain = gain.max(i.max_energy_gain_in_contact_j / fp.rows[0].e_total_j().abs().max(1e-9));
        dt_contact = dt_contact.max((t_hit - t_ref).abs());
        rows.push(vec![
            name.clone(),
            g(t_ref),
            g(t_hit),
            i.contacts.to_string(),
            g(1e3 * i.max_penetration_m),
            g(i.max_energy_gain_in_contact_j),
            g(i.position_correction_j),
            i.rest_t_s.map(g).unwrap_or("—".into()),
            format!("{}", fp.stop),
            g(fp.rows[0].e_total_j()),
            g(fp.landing().e_total_j()),
        ]);
    }
    o.fig("max_penetration", pen, "m");
    o.fig("max_impulse_energy_gain", gain, "of initial energy");
    o.fig("max_first_contact_time_difference", dt_contact, "s");
    o.fig(
        "contact_order_first_contact_shift",
        first_contact_shift,
        "m",
    );
    o.fig("contact_order_rest_shift", rest_shift, "m");
    o.tables.push((
        format!("Ground impacts of {} (no aerodynamics, so that only the contact can change the energy); friction 0.5, restitution 0, dt {:e} s", b.name, RapierOptions::default().dt_s),
        cols(&["case", "reference landing (s)", "first contact (s)", "contacts", "max penetration (mm)", "max energy change of an impulse (J)", "push-out energy (J)", "at rest (s)", "stopped", "E start (J)", "E end (J)"]),
        rows,
    ));
    o.findings.push("An impulse never adds kinetic energy (the figure is ≤ 0 up to round-off). Rapier does push penetrations out by moving the body without a velocity; the potential energy this adds is listed separately (push-out energy) and is of the order m g × penetration.".into());
    o.findings.push(format!(
        "Where the body comes to rest after landing is partly a solver artefact. Hess's default flight (with air) run with the contact shapes always in Rapier's world and with them added only near the ground (the default, for speed) is the same flight to the bit up to the first contact ({first_contact_shift:.1e} m apart there); Rapier then meets the same contact pairs in another order and shares the first impulse differently (the body angular velocity differs by 0.8 rad/s after that step; 4 or 16 PGS iterations per step instead of 1 leave the difference as it is, so it is not under-convergence), and the rest point moves by {rest_shift:.3} m ({} against {} separate contacts, at rest after {} against {} s). First contact, penetration and the energy balance are not affected; trust the slide after landing to decimetres only.",
        ia.contacts,
        ic.contacts,
        ia.rest_t_s.map(g).unwrap_or("—".into()),
        ic.rest_t_s.map(g).unwrap_or("—".into()),
    ));
    Ok(())
}

/// Hess's wind case against still air.
fn wind(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let models: Vec<ModelConfig> = p
        .ss("models")?
        .iter()
        .map(|m| parse_model(m))
        .collect::<Result<_, _>>()?;
    let (_, windy) = hess_launch_files(r, &[p.s("launch")?])?.remove(0);
    let still = Launch {
        wind: boomerang::launch::Wind {
            speed_m_s: 0.0,
            gradient_per_s: 0.0,
            direction_rad: 0.0,
        },
        ..windy.clone()
    };
    let mut specs = Vec::new();
    for m in &models {
        for l in [&still, &windy] {
            specs.push(RunSpec::new(
                b.clone(),
                Launch {
                    output_interval_s: 0.02,
                    ..l.clone()
                },
                m.clone(),
            ));
        }
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut paths = Vec::new();
    for (k, m) in models.iter().enumerate() {
        let (fs, fw) = (ok(&flights[2 * k])?, ok(&flights[2 * k + 1])?);
        let (a, c) = (fs.landing().pos_m, fw.landing().pos_m);
        let drift = horizontal_distance_m(&c, &a);
        o.fig(format!("landing_shift_{}", m.name()), drift, "m");
        rows.push(vec![
            m.name(),
            g(fs.landing().t_s),
            g(fw.landing().t_s),
            g(a[0]),
            g(a[1]),
            g(c[0]),
            g(c[1]),
            g(drift),
        ]);
        paths.push((format!("{} still", m.name()), path3(fs)));
        paths.push((format!("{} wind", m.name()), path3(fw)));
    }
    o.tables.push((
        "Wind (w0 = 1 m/s, w1 = 0.1 /s, β = 45°) against still air".into(),
        cols(&[
            "model",
            "flight time still (s)",
            "flight time wind (s)",
            "landing x still",
            "landing y still",
            "landing x wind",
            "landing y wind",
            "landing shift (m)",
        ]),
        rows,
    ));
    let file = "wind-paths.svg".to_string();
    plot::projections(
        &out.join(&file),
        "Hess's wind case against still air",
        &[launch_note(&b, &windy)],
        &paths,
    )?;
    o.plots
        .push((file, "Paths with and without wind in each model.".into()));
    Ok(())
}

/// Hess (5.8)/(5.2) trim angle against the mean α of the near-horizontal part of flights.
fn trim(r: &Runner, p: &Params, _out: &Path, o: &mut Outcome) -> Result<(), String> {
    let b = r.boomerang(&p.s("boomerang")?)?;
    let models: Vec<ModelConfig> = p
        .ss("models")?
        .iter()
        .map(|m| parse_model(m))
        .collect::<Result<_, _>>()?;
    let spins = p.fs("spin_rev_s")?;
    let sm = SmoothedModel::new(&b, CoefficientSource::Tables(AeroTables::default_mesh(&b)));
    let mut specs = Vec::new();
    for &s in &spins {
        let l = r.launch(LaunchFile {
            spin_rev_s: Some(s),
            output_interval_s: Some(0.005),
            ..Default::default()
        })?;
        for m in &models {
            specs.push(RunSpec::new(b.clone(), l.clone(), m.clone()));
        }
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut worst = f64::NAN;
    for (si, &s) in spins.iter().enumerate() {
        for (mi, m) in models.iter().enumerate() {
            let f = ok(&flights[si * models.len() + mi])?;
            // Near-horizontal: |v_z| < 0.1 v, between rows.
            let mut sel = Vec::new();
            for w in f.rows.windows(2) {
                let vz = (w[1].pos_m[2] - w[0].pos_m[2]) / (w[1].t_s - w[0].t_s);
                if vz.abs() < 0.1 * w[0].speed_m_s {
                    sel.push(&w[0]);
                }
            }
            if sel.is_empty() {
                rows.push(vec![
                    g(s),
                    m.name(),
                    "no near-horizontal part".into(),
                    "".into(),
                    "".into(),
                    "".into(),
                ]);
                continue;
            }
            let n = sel.len() as f64;
            let mean = |f: &dyn Fn(&boomerang::flight::Row) -> f64| {
                sel.iter().map(|r| f(r)).sum::<f64>() / n
            };
            let (al, om, v, th, ps) = (
                mean(&|r| r.alpha_deg),
                mean(&|r| r.reduced_spin),
                mean(&|r| r.speed_m_s),
                mean(&|r| r.theta_deg),
                mean(&|r| r.psi_deg),
            );
            let cond = TrimCondition {
                reduced_spin: om,
                speed_m_s: v,
                theta_rad: th.to_radians(),
                psi_rad: ps.to_radians(),
                density_kg_m3: 1.2,
                gravity_m_s2: 9.8,
            };
            let trims = find_trims(&sm, &cond);
            let t = trims
                .iter()
                .map(|t| t.alpha_rad.to_degrees())
                .min_by(|a, b2| (a - al).abs().total_cmp(&(b2 - al).abs()));
            if let (Some(t), Model::Smoothed) = (t, m.model) {
                worst = (t - al).abs().max(if worst.is_nan() { 0.0 } else { worst });
            }
            rows.push(vec![
                g(s),
                m.name(),
                format!("{} rows over {:.2} s", sel.len(), n * 0.005),
                g(al),
                t.map(g).unwrap_or("none".into()),
                g(om),
            ]);
        }
    }
    o.fig("max_difference_smoothed_mean_alpha_vs_trim", worst, "deg");
    o.tables.push((
        format!("Trim α (Hess (5.2)/(5.4) at the mean Ω, v, θ, ψ of the part) against the mean α of the near-horizontal part of {} flights", b.name),
        cols(&["spin (rev/s)", "model", "near-horizontal part", "mean α (deg)", "trim α (deg)", "mean Ω"]),
        rows,
    ));
    o.findings.push("Near-horizontal = |dz/dt| < 0.1 v. The trim is sought at the part's own mean Ω, v, θ and ψ (gravity enters (5.4) through θ and ψ). A flight passes through trim rather than sits in it, so the mean α of a short part need not equal the trim value; the table shows how far it is. The rigid body's α oscillates with its wobble.".into());
    Ok(())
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
        "smoothing_map" => smoothing_map,
        "instability" => instability,
        "ground_impact" => ground_impact,
        "wind" => wind,
        "trim" => trim,
        "inflow" => inflow::inflow,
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

/// Compare a CSV with its blessed copy: same header and rows; listed columns within their
/// absolute tolerance, other columns equal as text.
fn compare_golden(new: &str, old: &str, tol: &BTreeMap<String, f64>) -> Result<(), String> {
    let (n, o): (Vec<&str>, Vec<&str>) = (new.lines().collect(), old.lines().collect());
    if n.first() != o.first() {
        return Err(format!(
            "header changed: {:?} vs blessed {:?}",
            n.first(),
            o.first()
        ));
    }
    if n.len() != o.len() {
        return Err(format!("{} rows vs {} blessed", n.len() - 1, o.len() - 1));
    }
    let header: Vec<&str> = n[0].split(',').collect();
    for (k, (a, b)) in n.iter().zip(&o).enumerate().skip(1) {
        for ((col, x), y) in header.iter().zip(a.split(',')).zip(b.split(',')) {
            match tol.get(*col) {
                // The same text matches whatever it is (e.g. "—" where a model has no value).
                Some(_) if x == y => {}
                Some(t) => {
                    let (xv, yv): (f64, f64) =
                        (x.parse().unwrap_or(f64::NAN), y.parse().unwrap_or(f64::NAN));
                    if !((xv - yv).abs() <= *t) {
                        return Err(format!(
                            "row {k}, {col}: {x} vs blessed {y} (tolerance {t})"
                        ));
                    }
                }
                None if x != y => return Err(format!("row {k}, {col}: {x} vs blessed {y}")),
                None => {}
            }
        }
    }
    Ok(())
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
    pb.set_style(
        ProgressStyle::with_template(
            "{msg:20} [{bar:30}] {pos}/{len} flights, {per_sec}, ETA {eta}",
        )
        .expect("template")
        .progress_chars("=> "),
    );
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
        let out = out_root.join(&e.id);
        // Start clean so that no stale figure survives a changed experiment.
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&out)
            .map_err(|err| Error::Io(format!("{}: {err}", out.display())))?;
        let mut params = e.params.clone();
        if args.quick {
            for (k, v) in &e.quick_params {
                params.insert(k.clone(), v.clone());
            }
        }
        *runner.aero.lock().expect("aero") = aero_keys(&e).expect("checked when read");
        let t0 = std::time::Instant::now();
        let mut o = Outcome::default();
        let outcome =
            kind(&e.kind).expect("checked")(&runner, &Params(params), &out, &mut o).map(|_| o);
        let seconds = t0.elapsed().as_secs_f64();
        let mut checks = Vec::new();
        let mut golden = Vec::new();
        if let Ok(o) = &outcome {
            checks = evaluate_checks(&e, o);
            for (file, content) in &o.csvs {
                std::fs::write(out.join(file), content)
                    .map_err(|err| Error::Io(format!("{}: {err}", out.join(file).display())))?;
            }
            golden = compare_goldens(args, mode, &e, o)?;
            std::fs::write(
                out.join("summary.md"),
                experiment_md(&e, o, &checks, &golden, seconds, ""),
            )
            .map_err(|err| Error::Io(format!("{}: {err}", out.join("summary.md").display())))?;
        }
        results.push(Result1 {
            e,
            outcome,
            checks,
            golden,
            seconds,
        });
    }
    pb.finish_and_clear();
    let all_pass = results
        .iter()
        .all(|r| r.outcome.is_ok() && r.checks.iter().all(|c| c.3) && r.golden.iter().all(|g| g.1));
    let report = report_md(
        &results,
        mode,
        started.elapsed().as_secs_f64(),
        &out_root,
        &args.root,
    );
    let report_path = if args.quick || args.out_dir.is_some() || args.only.is_some() {
        out_root.join("REPORT.md")
    } else {
        args.root.join("validation/REPORT.md")
    };
    std::fs::write(&report_path, report)
        .map_err(|e| Error::Io(format!("{}: {e}", report_path.display())))?;
    print_results(&results);
    println!("report: {}", report_path.display());
    Ok(all_pass)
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
                "one of torque_free, convergence, scaling, vassberg, hess_launches, smoothing_map, instability, ground_impact, wind, trim, inflow",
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
            std::fs::write(&gpath, &new)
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

fn table_md(title: &str, header: &[String], rows: &[Vec<String>]) -> String {
    let mut s = format!(
        "**{title}**\n\n| {} |\n|{}|\n",
        header.join(" | "),
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for r in rows {
        let _ = writeln!(s, "| {} |", r.join(" | "));
    }
    s.push('\n');
    s
}

fn experiment_md(
    e: &ExperimentFile,
    o: &Outcome,
    checks: &[(String, f64, String, bool, String)],
    golden: &[(String, bool, String)],
    seconds: f64,
    plot_prefix: &str,
) -> String {
    let mut s = format!(
        "## {} (`{}`)\n\n**Question.** {}\n\n**Method.** {}\n\n",
        e.title,
        e.id,
        e.question.trim(),
        e.method.trim()
    );
    if !checks.is_empty() {
        let rows: Vec<Vec<String>> = checks
            .iter()
            .map(|c| {
                vec![
                    c.0.clone(),
                    g(c.1),
                    c.2.clone(),
                    if c.3 {
                        "pass".into()
                    } else {
                        "**FAIL**".into()
                    },
                    c.4.clone(),
                ]
            })
            .collect();
        s += &table_md(
            "Checks",
            &cols(&["figure", "value", "required", "result", "why"]),
            &rows,
        );
    }
    for (t, h, r) in &o.tables {
        s += &table_md(t, h, r);
    }
    let others: Vec<Vec<String>> = o
        .figures
        .iter()
        .filter(|f| !checks.iter().any(|c| c.0 == f.0))
        .map(|f| vec![f.0.clone(), g(f.1), f.2.clone()])
        .collect();
    if !others.is_empty() {
        s += &table_md(
            "Other figures",
            &cols(&["figure", "value", "unit"]),
            &others,
        );
    }
    for (file, caption) in &o.plots {
        let _ = write!(s, "![{caption}]({plot_prefix}{file})\n\n*{caption}*\n\n");
    }
    for f in &o.findings {
        let _ = write!(s, "> {f}\n\n");
    }
    for gl in golden {
        let _ = writeln!(
            s,
            "Golden `{}`: {} — {}\n",
            gl.0,
            if gl.1 { "ok" } else { "**MISMATCH**" },
            gl.2
        );
    }
    let _ = writeln!(s, "*{seconds:.1} s.*\n");
    s
}

fn report_md(
    results: &[Result1],
    mode: &str,
    seconds: f64,
    out_root: &Path,
    root: &Path,
) -> String {
    let rel = out_root
        .strip_prefix(root.join("validation"))
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|_| out_root.to_path_buf());
    let mut s = format!(
        "# Validation report\n\nRegenerated by `boomerang validate{}` ({} run, {:.0} s on {} threads). Each section: the question, the method, the figures with pass/fail where a right answer is known, and the plots. Nothing here is edited by hand.\n\n| experiment | result | time (s) |\n|---|---|---|\n",
        if mode == "quick" { " --quick" } else { "" },
        mode,
        seconds,
        rayon::current_num_threads()
    );
    for r in results {
        let res = match &r.outcome {
            Err(e) => format!("error: {e}"),
            Ok(_) => {
                let failed = r.checks.iter().filter(|c| !c.3).count()
                    + r.golden.iter().filter(|g| !g.1).count();
                if failed == 0 {
                    format!("pass ({} checks)", r.checks.len() + r.golden.len())
                } else {
                    format!("**{failed} failed**")
                }
            }
        };
        let _ = writeln!(
            s,
            "| [{}](#{}) | {res} | {:.1} |",
            r.e.title,
            anchor(&r.e.title, &r.e.id),
            r.seconds
        );
    }
    s.push('\n');
    for r in results {
        match &r.outcome {
            Ok(o) => {
                s += &experiment_md(
                    &r.e,
                    o,
                    &r.checks,
                    &r.golden,
                    r.seconds,
                    &format!("{}/{}/", rel.display(), r.e.id),
                )
            }
            Err(e) => {
                let _ = write!(s, "## {} (`{}`)\n\n**Error:** {e}\n\n", r.e.title, r.e.id);
            }
        }
    }
    s
}

fn anchor(title: &str, id: &str) -> String {
    let t = format!("{title} ({id})").to_lowercase();
    t.chars()
        .filter_map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                Some(c)
            } else if c == ' ' {
                Some('-')
            } else {
                None
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tol(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    #[test]
    fn golden_comparison_catches_what_it_should() {
        let old = "model,x_m\nrigid,1.000\nrapier,2.000\n";
        let t = tol(&[("x_m", 0.01)]);
        assert!(compare_golden("model,x_m\nrigid,1.005\nrapier,2.000\n", old, &t).is_ok());
        let e = compare_golden("model,x_m\nrigid,1.020\nrapier,2.000\n", old, &t).unwrap_err();
        assert!(e.contains("row 1") && e.contains("x_m"), "{e}");
        // Text columns must match; so must the header and the number of rows.
        assert!(compare_golden("model,x_m\nsmoothed,1.0\nrapier,2.0\n", old, &t).is_err());
        assert!(compare_golden("model,y_m\nrigid,1.0\nrapier,2.0\n", old, &t).is_err());
        assert!(compare_golden("model,x_m\nrigid,1.0\n", old, &t).is_err());
        // A number that no longer parses fails instead of passing as NaN.
        assert!(compare_golden("model,x_m\nrigid,nan\nrapier,2.0\n", old, &t).is_err());
    }
}
