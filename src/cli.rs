//! Command-line front end. Parses flags into the library's config types, runs, and maps
//! errors to exit codes: 2 for bad input, 1 for a failed simulation or I/O.

use boomerang::aero::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::flight::{horizontal_distance_m, Flight};
use boomerang::launch::{hess_default, AirFile, Launch, LaunchFile, WindFile};
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::rapier_model::{self, ForceApplication, GyroMode, RapierOptions};
use boomerang::rigid;
use boomerang::smoothed::{CoefficientSource, SmoothedModel};
use boomerang::tables::{AeroTables, DEFAULT_ALPHA_DEG, DEFAULT_REDUCED_SPIN};
use boomerang::vassberg::VassbergBlades;
use boomerang::{Boomerang, Error, InputError};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(
    name = "boomerang",
    version,
    about = "Boomerang flight dynamics: Hess's smoothed theory beside a full rigid body"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mass properties, radius, λ and blade elements of a boomerang file.
    Inspect {
        file: PathBuf,
        /// One JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Phase-averaged coefficient tables F0, T0 over (α, Ω), as CSV.
    Tables {
        file: PathBuf,
        /// Comma-separated angles of incidence (default Hess's −5,0,5,10,15,20,30,45).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        alpha_deg: Option<Vec<f64>>,
        /// Comma-separated reduced spins Ω = ωa/v (default 0.5,1,1.5,2,3,4).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        reduced_spin: Option<Vec<f64>>,
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        aero: AeroFlags,
    },
    /// Fly one launch and print a summary; the path goes to --out as CSV.
    Fly(FlyArgs),
    /// Fly one launch in several models, overlay the paths and print their differences.
    Compare(CompareArgs),
    /// Fly a grid of launches (and elbow angles) in parallel; one CSV row per run.
    Sweep(SweepCli),
    /// Find a launch near the given one that lands back at the thrower.
    Return(ReturnArgs),
    /// Benchmark figures: table build time, time and RHS evaluations per smoothed flight.
    Bench {
        #[arg(default_value = "boomerangs/hess-6402.toml")]
        file: PathBuf,
        #[arg(long, default_value_t = 200)]
        repeats: usize,
    },
    /// Run the validation experiments (validation/experiments/*.toml) and write REPORT.md.
    Validate {
        /// The quick subset (smaller grids; what `cargo test` runs).
        #[arg(long)]
        quick: bool,
        /// Only the experiment with this id.
        #[arg(long)]
        only: Option<String>,
        /// Store this run's CSVs as the blessed copies in validation/golden/.
        #[arg(long)]
        bless: bool,
        /// Repository root (holds boomerangs/ and validation/).
        #[arg(long, default_value = ".")]
        root: PathBuf,
        /// Output directory (default validation/out, or validation/out-quick with --quick).
        #[arg(long)]
        out_dir: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        no_progress: bool,
        /// Also write a PNG beside every SVG.
        #[arg(long)]
        png: bool,
    },
    /// Trim angle of incidence (Hess (5.2)/(5.7)/(5.8)), its stability (5.3), path radius (5.13).
    Trim {
        file: PathBuf,
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        reduced_spin: f64,
        #[arg(long, default_value_t = 90.0, allow_hyphen_values = true)]
        theta_deg: f64,
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        psi_deg: f64,
        /// Needed for the gravity term when θ ≠ 90°.
        #[arg(long, default_value_t = 28.0, allow_hyphen_values = true)]
        speed_m_s: f64,
        #[arg(long, value_parser = model_value(), default_value = "smoothed")]
        model: Model,
        #[arg(long)]
        tables: Option<PathBuf>,
        #[command(flatten)]
        aero: AeroFlags,
    },
}

/// Model names as the library spells them (clap lists them in --help).
use clap::builder::TypedValueParser as _;

fn model_value() -> impl clap::builder::TypedValueParser<Value = Model> {
    clap::builder::PossibleValuesParser::new(Model::ALL.map(|m| m.name()))
        .map(|s| s.parse::<Model>().expect("a listed model"))
}

fn inflow_value() -> impl clap::builder::TypedValueParser<Value = InflowModel> {
    clap::builder::PossibleValuesParser::new(InflowModel::ALL.map(|m| m.name()))
        .map(|s| s.parse::<InflowModel>().expect("a listed inflow model"))
}

fn reversed_load_value() -> impl clap::builder::TypedValueParser<Value = ReversedLoad> {
    clap::builder::PossibleValuesParser::new(ReversedLoad::ALL.map(|m| m.name()))
        .map(|s| s.parse::<ReversedLoad>().expect("a listed load point"))
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
enum GyroName {
    /// Rotation integrated accurately outside Rapier and fed to it (default).
    Accurate,
    /// Rapier's own gyroscopic step (to show its drift).
    Native,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
enum ForceName {
    Summed,
    PerElement,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
enum ContactShapesName {
    /// Only while the body is near the ground (faster; the same flight to first contact).
    NearGround,
    /// At every step.
    Always,
}

#[derive(Args)]
struct FlyArgs {
    file: PathBuf,
    /// Launch file (default: Hess's θ = 90°, ψ = −20° case).
    #[arg(long)]
    launch: Option<PathBuf>,
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    model: Model,
    /// Coefficient tables CSV (format of `boomerang tables`) instead of computing them.
    #[arg(long)]
    tables: Option<PathBuf>,
    #[arg(long)]
    out: Option<PathBuf>,
    /// Draw the flight: Hess's fig. 10.1 layout (three projections, one scale) to FILE
    /// (.svg or .png) and a time-series sheet to FILE-series.svg|png.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Relative and absolute tolerance of the adaptive integrator (smoothed, vassberg,
    /// rigid; defaults 1e-7 smoothed, 1e-9 rigid).
    #[arg(long)]
    rtol: Option<f64>,
    #[command(flatten)]
    launch_flags: LaunchFlags,
    #[command(flatten)]
    rapier: RapierFlags,
    #[command(flatten)]
    aero: AeroFlags,
}

/// The aerodynamic options shared by every command that flies or averages.
#[derive(Args, Default, Clone)]
struct AeroFlags {
    /// Induced velocity: none, uniform (Glauert), linear (+ fore–aft gradient
    /// k_x = 15π/32 tan(χ/2)), pitt-peters (quasi-steady), pitt-peters-dynamic (three states;
    /// the smoothed models use its quasi-steady limit). Default: the boomerang file's
    /// [aero] inflow, else the project default (README).
    #[arg(long, value_parser = inflow_value())]
    inflow: Option<InflowModel>,
    /// Where the load acts in reversed flow: upstream (quarter chord from the edge the air
    /// meets first) or leading (geometric quarter chord). Default: the file's [aero], else
    /// the project default.
    #[arg(long, value_parser = reversed_load_value())]
    reversed_load: Option<ReversedLoad>,
}

impl AeroFlags {
    fn settings(&self, b: &Boomerang) -> AeroSettings {
        b.aero_defaults.overridden(self.inflow, self.reversed_load)
    }
}

/// Options of `--model rapier`.
#[derive(Args, Default, Clone)]
struct RapierFlags {
    /// Rapier: how rotation is integrated.
    #[arg(long, value_enum)]
    rapier_gyro: Option<GyroName>,
    /// Rapier: physics time step in seconds (default 2.5e-4, chosen by measurement).
    #[arg(long, allow_hyphen_values = true)]
    dt_s: Option<f64>,
    /// Rapier: seconds simulated after the first ground contact (default 3; 0 stops there).
    #[arg(long, allow_hyphen_values = true)]
    after_landing_s: Option<f64>,
    /// Rapier: ground and body friction coefficient (default 0.5).
    #[arg(long, allow_hyphen_values = true)]
    friction: Option<f64>,
    /// Rapier: restitution (default 0).
    #[arg(long, allow_hyphen_values = true)]
    restitution: Option<f64>,
    /// Rapier: apply the blade-element forces summed or one per element.
    #[arg(long, value_enum)]
    force_application: Option<ForceName>,
    /// Rapier: continuous collision detection on (default off: the ground is a halfspace).
    #[arg(long)]
    ccd: bool,
    /// Rapier: when the body's contact shapes are in the world (default near-ground).
    #[arg(long, value_enum)]
    contact_shapes: Option<ContactShapesName>,
}

impl RapierFlags {
    fn any(&self) -> bool {
        self.rapier_gyro.is_some()
            || self.dt_s.is_some()
            || self.after_landing_s.is_some()
            || self.friction.is_some()
            || self.restitution.is_some()
            || self.force_application.is_some()
            || self.ccd
            || self.contact_shapes.is_some()
    }

    fn options(&self) -> Result<RapierOptions, Error> {
        let mut o = RapierOptions {
            ccd: self.ccd,
            ..RapierOptions::default()
        };
        if let Some(dt) = self.dt_s {
            if !(dt.is_finite() && dt > 0.0 && dt <= 0.01) {
                return Err(flag_error("--dt-s", "a time step in (0, 0.01] s", dt));
            }
            o.dt_s = dt;
        }
        if let Some(t) = self.after_landing_s {
            if !(t.is_finite() && t >= 0.0) {
                return Err(flag_error("--after-landing-s", "a time ≥ 0 s", t));
            }
            o.after_landing_s = t;
        }
        if let Some(f) = self.friction {
            if !(f.is_finite() && f >= 0.0) {
                return Err(flag_error("--friction", "a coefficient ≥ 0", f));
            }
            o.friction = f;
        }
        if let Some(r) = self.restitution {
            if !(0.0..=1.0).contains(&r) {
                return Err(flag_error("--restitution", "a coefficient in [0, 1]", r));
            }
            o.restitution = r;
        }
        if let Some(g) = self.rapier_gyro {
            o.gyro = match g {
                GyroName::Accurate => GyroMode::Accurate,
                GyroName::Native => GyroMode::Native,
            };
        }
        if let Some(c) = self.contact_shapes {
            o.cull_contact_shapes = c == ContactShapesName::NearGround;
        }
        if let Some(f) = self.force_application {
            o.force_application = match f {
                ForceName::Summed => ForceApplication::Summed,
                ForceName::PerElement => ForceApplication::PerElement,
            };
        }
        Ok(o)
    }
}

#[derive(Args)]
struct SweepCli {
    file: PathBuf,
    /// Base launch file (default: Hess's θ = 90°, ψ = −20° case); launch flags adjust it.
    #[arg(long)]
    launch: Option<PathBuf>,
    /// NAME=START:STOP:N; NAME is a launch key (spin_rev_s, speed_m_s, alpha_deg, theta_deg,
    /// phi_deg, psi_deg, z_m, wind.speed_m_s, wind.gradient_per_s, wind.direction_deg,
    /// air.density_kg_m3, air.gravity_m_s2) or elbow_angle_deg ([v_shape] files). Repeat.
    #[arg(long, required = true)]
    vary: Vec<String>,
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    model: Model,
    /// The sweep CSV; if it exists (same header) the runs in it are skipped.
    #[arg(long)]
    out: PathBuf,
    /// One variable: lines; two: a heat map of the distance from the thrower.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Run only the i-th of N disjoint parts (i from 1), e.g. for a job array.
    #[arg(long, default_value = "1/1")]
    shard: String,
    #[arg(long)]
    no_progress: bool,
    #[command(flatten)]
    aero: AeroFlags,
    #[command(flatten)]
    launch_flags: LaunchFlags,
}

#[derive(Args)]
struct ReturnArgs {
    file: PathBuf,
    /// Starting launch (default: Hess's θ = 90°, ψ = −20° case); launch flags adjust it.
    #[arg(long)]
    launch: Option<PathBuf>,
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    model: Model,
    /// Launch keys the search may change.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "spin_rev_s,speed_m_s,theta_deg,psi_deg"
    )]
    free: Vec<String>,
    /// Most flights to try.
    #[arg(long, default_value_t = 300)]
    max_flights: usize,
    /// Write the launch found as a launch file.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    aero: AeroFlags,
    #[command(flatten)]
    launch_flags: LaunchFlags,
}

#[derive(Args)]
struct CompareArgs {
    file: PathBuf,
    /// Launch file (default: Hess's θ = 90°, ψ = −20° case).
    #[arg(long)]
    launch: Option<PathBuf>,
    /// Comma-separated models.
    #[arg(
        long,
        value_parser = model_value(),
        value_delimiter = ',',
        default_value = "smoothed,rigid,rapier"
    )]
    models: Vec<Model>,
    /// Overlay the paths (Hess's fig. 10.1 layout) in FILE.svg|png, series in FILE-series.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The comparison table as CSV.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Relative and absolute tolerance of the adaptive integrators (defaults 1e-7
    /// smoothed, 1e-9 rigid).
    #[arg(long)]
    rtol: Option<f64>,
    #[command(flatten)]
    launch_flags: LaunchFlags,
    #[command(flatten)]
    rapier: RapierFlags,
    #[command(flatten)]
    aero: AeroFlags,
}

/// Every launch key as a flag of the same name.
#[derive(Args, Default)]
struct LaunchFlags {
    #[arg(long, allow_hyphen_values = true)]
    spin_rev_s: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    speed_m_s: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    alpha_deg: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    theta_deg: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    phi_deg: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    psi_deg: Option<f64>,
    /// x,y,z in metres.
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    position_m: Option<Vec<f64>>,
    #[arg(long, allow_hyphen_values = true)]
    t_max_s: Option<f64>,
    #[arg(long, allow_hyphen_values = true)]
    output_interval_s: Option<f64>,
    /// [wind] speed_m_s
    #[arg(long, allow_hyphen_values = true)]
    wind_speed_m_s: Option<f64>,
    /// [wind] gradient_per_s
    #[arg(long, allow_hyphen_values = true)]
    wind_gradient_per_s: Option<f64>,
    /// [wind] direction_deg
    #[arg(long, allow_hyphen_values = true)]
    wind_direction_deg: Option<f64>,
    /// [air] density_kg_m3
    #[arg(long, allow_hyphen_values = true)]
    density_kg_m3: Option<f64>,
    /// [air] gravity_m_s2
    #[arg(long, allow_hyphen_values = true)]
    gravity_m_s2: Option<f64>,
    /// Rigid models: body angular velocity at release, w1,w2,w3 in rad/s (principal axes).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    omega_body_rad_s: Option<Vec<f64>>,
    /// Rigid models: azimuth of the body 1-axis from ξ at release, degrees.
    #[arg(long, allow_hyphen_values = true)]
    spin_phase_deg: Option<f64>,
    /// Turn aerodynamics off (gravity only).
    #[arg(long)]
    no_aero: bool,
}

impl LaunchFlags {
    fn as_launch_file(&self) -> Result<LaunchFile, Error> {
        let triple = |name: &str, v: &Option<Vec<f64>>| -> Result<Option<[f64; 3]>, Error> {
            match v {
                None => Ok(None),
                Some(v) if v.len() == 3 => Ok(Some([v[0], v[1], v[2]])),
                Some(v) => Err(flag_error(
                    name,
                    "three comma-separated numbers",
                    format!("{} values", v.len()),
                )),
            }
        };
        Ok(LaunchFile {
            spin_rev_s: self.spin_rev_s,
            speed_m_s: self.speed_m_s,
            alpha_deg: self.alpha_deg,
            theta_deg: self.theta_deg,
            phi_deg: self.phi_deg,
            psi_deg: self.psi_deg,
            position_m: triple("--position-m", &self.position_m)?,
            t_max_s: self.t_max_s,
            output_interval_s: self.output_interval_s,
            omega_body_rad_s: triple("--omega-body-rad-s", &self.omega_body_rad_s)?,
            spin_phase_deg: self.spin_phase_deg,
            wind: Some(WindFile {
                speed_m_s: self.wind_speed_m_s,
                gradient_per_s: self.wind_gradient_per_s,
                direction_deg: self.wind_direction_deg,
            }),
            air: Some(AirFile {
                density_kg_m3: self.density_kg_m3,
                gravity_m_s2: self.gravity_m_s2,
            }),
        })
    }
}

pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match cli.command {
        Command::Inspect { file, json } => inspect(&file, json),
        Command::Tables {
            file,
            alpha_deg,
            reduced_spin,
            out,
            aero,
        } => tables(&file, alpha_deg, reduced_spin, out, &aero),
        Command::Fly(args) => fly(&args),
        Command::Compare(args) => compare(&args),
        Command::Sweep(args) => sweep(&args),
        Command::Return(args) => return_search(&args),
        Command::Bench { file, repeats } => bench(&file, repeats),
        Command::Validate {
            quick,
            only,
            bless,
            root,
            out_dir,
            no_progress,
            png,
        } => {
            let args = crate::validate::ValidateArgs {
                quick,
                only,
                bless,
                root,
                out_dir,
                progress: !no_progress,
                png,
            };
            return match crate::validate::run(&args) {
                Ok(true) => 0,
                Ok(false) => 1,
                Err(e) => {
                    eprintln!("error: {e}");
                    exit_code(&e)
                }
            };
        }
        Command::Trim {
            file,
            reduced_spin,
            theta_deg,
            psi_deg,
            speed_m_s,
            model,
            tables,
            aero,
        } => trim(
            &file,
            reduced_spin,
            theta_deg,
            psi_deg,
            speed_m_s,
            model,
            tables.as_deref(),
            &aero,
        ),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            exit_code(&e)
        }
    }
}

/// 2 for bad input, 1 for a failed simulation or I/O (README).
fn exit_code(e: &Error) -> i32 {
    match e {
        Error::Input(_) => 2,
        _ => 1,
    }
}

fn inspect(file: &PathBuf, json: bool) -> Result<(), Error> {
    let b = Boomerang::load(file)?;
    let i = b.inertia_principal_kg_m2;
    let ax = b.principal_axes_drawing;
    if json {
        let v = serde_json::json!({
            "name": b.name,
            "file": b.file.display().to_string(),
            "handedness": format!("{:?}", b.handedness).to_lowercase(),
            "arms": b.arm_count,
            "mass_kg": b.mass_kg,
            "density_kg_m3": b.density_kg_m3,
            "com_m": [b.com_drawing_m.x, b.com_drawing_m.y, b.com_drawing_m.z],
            "inertia_principal_kg_m2": [i.x, i.y, i.z],
            "principal_axes": [
                [ax[(0, 0)], ax[(1, 0)], ax[(2, 0)]],
                [ax[(0, 1)], ax[(1, 1)], ax[(2, 1)]],
                [ax[(0, 2)], ax[(1, 2)], ax[(2, 2)]],
            ],
            "radius_m": b.radius_m,
            "lambda": b.lambda(),
            "inertia_gap": b.inertia_gap(),
            "area_m2": b.area_m2,
            "elements": b.aero.elements.len(),
            "elements_per_arm": b.aero.elements.len() / b.arm_count,
            "mass_overridden": b.mass_overridden,
        });
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
        return Ok(());
    }
    println!("boomerang        {} ({})", b.name, b.file.display());
    if let Some(s) = &b.source {
        println!("source           {s}");
    }
    println!("handedness       {:?}, {} arms", b.handedness, b.arm_count);
    println!(
        "mass             {:.6} kg{}   (density {:.1} kg/m³)",
        b.mass_kg,
        if b.mass_overridden { " (override)" } else { "" },
        b.density_kg_m3
    );
    println!(
        "c.m. (drawing)   [{:.6}, {:.6}, {:.6}] m",
        b.com_drawing_m.x, b.com_drawing_m.y, b.com_drawing_m.z
    );
    println!(
        "I1, I2, I3       {:.6e}, {:.6e}, {:.6e} kg m²",
        i.x, i.y, i.z
    );
    for k in 0..3 {
        println!(
            "axis {}           [{:+.6}, {:+.6}, {:+.6}]",
            k + 1,
            ax[(0, k)],
            ax[(1, k)],
            ax[(2, k)]
        );
    }
    println!("radius a         {:.6} m", b.radius_m);
    println!("λ = I3/(m a²)    {:.6}", b.lambda());
    println!("(I3 − I2)/I3     {:.6}", b.inertia_gap());
    println!("planform area    {:.6e} m²", b.area_m2);
    println!(
        "blade elements   {} ({} per arm)",
        b.aero.elements.len(),
        b.aero.elements.len() / b.arm_count
    );
    Ok(())
}

fn flag_error(field: &str, expected: &str, got: impl std::fmt::Display) -> Error {
    Error::Input(InputError::Flag {
        source_name: "command line".into(),
        field: field.into(),
        expected: expected.into(),
        got: got.to_string(),
    })
}

fn check_mesh(field: &str, v: &[f64], positive: bool) -> Result<(), Error> {
    if v.len() < 2 {
        return Err(flag_error(field, "at least two values", v.len()));
    }
    for w in v.windows(2) {
        if !(w[1] > w[0]) {
            return Err(flag_error(
                field,
                "strictly increasing finite values",
                format!("{} then {}", w[0], w[1]),
            ));
        }
    }
    if v.iter().any(|x| !x.is_finite() || (positive && *x <= 0.0)) {
        return Err(flag_error(
            field,
            if positive {
                "finite values > 0"
            } else {
                "finite values"
            },
            format!("{v:?}"),
        ));
    }
    Ok(())
}

fn tables(
    file: &Path,
    alpha_deg: Option<Vec<f64>>,
    spin: Option<Vec<f64>>,
    out: Option<PathBuf>,
    aero: &AeroFlags,
) -> Result<(), Error> {
    let b = Boomerang::load(file)?;
    let alpha = alpha_deg.unwrap_or_else(|| DEFAULT_ALPHA_DEG.to_vec());
    let spin = spin.unwrap_or_else(|| DEFAULT_REDUCED_SPIN.to_vec());
    check_mesh("--alpha-deg", &alpha, false)?;
    if alpha.iter().any(|a| a.abs() >= 90.0) {
        return Err(flag_error(
            "--alpha-deg",
            "angles with |α| < 90°",
            format!("{alpha:?}"),
        ));
    }
    check_mesh("--reduced-spin", &spin, true)?;
    let a: Vec<f64> = alpha.iter().map(|d| d.to_radians()).collect();
    let settings = aero.settings(&b);
    let t = AeroTables::compute_with(&b, &a, &spin, &settings)?;
    let without = (settings.inflow != InflowModel::None)
        .then(|| {
            AeroTables::compute_with(
                &b,
                &a,
                &spin,
                &AeroSettings {
                    inflow: InflowModel::None,
                    ..settings
                },
            )
        })
        .transpose()?;
    write_output(out.as_deref(), |w| t.write_csv_beside(w, without.as_ref()))
}

/// Write to a file only once everything is computed (no partial output), or to stdout.
fn write_output(
    out: Option<&Path>,
    f: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    match out {
        None => f(&mut std::io::stdout().lock()).map_err(|e| Error::Io(e.to_string())),
        Some(p) => {
            let mut buf = Vec::new();
            f(&mut buf).map_err(|e| Error::Io(e.to_string()))?;
            std::fs::write(p, buf).map_err(|e| Error::Io(format!("{}: {e}", p.display())))
        }
    }
}

fn coefficient_source(
    c: &Compiled,
    model: Model,
    tables: Option<&Path>,
    aero: &AeroFlags,
) -> Result<CoefficientSource, Error> {
    let b = &c.boomerang;
    Ok(match (model, tables) {
        (Model::Vassberg, None) => {
            if let Some(i) = aero.inflow.filter(|i| *i != InflowModel::None) {
                return Err(flag_error(
                    "--inflow",
                    "none with --model vassberg (its closed forms have no induced velocity)",
                    i,
                ));
            }
            CoefficientSource::Vassberg(VassbergBlades::from_boomerang(b, None))
        }
        (Model::Vassberg, Some(_)) => {
            return Err(flag_error(
                "--tables",
                "no tables with --model vassberg (its coefficients are closed forms)",
                "a file",
            ))
        }
        (Model::Smoothed, Some(p)) => CoefficientSource::Tables(AeroTables::read_csv(p)?),
        (Model::Smoothed, None) => {
            CoefficientSource::Tables((*c.tables(&aero.settings(b))?).clone())
        }
        (Model::Rigid | Model::Rapier, _) => {
            return Err(flag_error(
                "--model",
                "smoothed or vassberg (trim and coefficient tables belong to the smoothed theory)",
                "a rigid model",
            ))
        }
    })
}

fn resolve_launch(launch: Option<&Path>, flags: &LaunchFlags) -> Result<Launch, Error> {
    let (base, source) = match launch {
        Some(p) => (LaunchFile::load(p)?, p.to_path_buf()),
        None => (
            hess_default(),
            PathBuf::from("(default launch + command line)"),
        ),
    };
    Ok(Launch::resolve(
        &base.overridden_by(&flags.as_launch_file()?),
        &source,
    )?)
}

fn fly(args: &FlyArgs) -> Result<(), Error> {
    let c = Compiled::load(&args.file)?;
    let b = &c.boomerang;
    let launch = resolve_launch(args.launch.as_deref(), &args.launch_flags)?;
    if let Some(p) = &args.plot {
        check_plot_path(p)?;
    }
    let flight = fly_model(&c, &launch, &ModelChoice::of(args))?;
    if let Some(out) = &args.out {
        write_output(Some(out), |w| flight.write_csv(w))?;
    }
    if let Some(p) = &args.plot {
        flight_plots(p, b, &launch, &[&flight])?;
    }
    print!("boomerang               {}\n{}", b.name, flight.summary());
    Ok(())
}

fn compare(args: &CompareArgs) -> Result<(), Error> {
    let c = Compiled::load(&args.file)?;
    let b = &c.boomerang;
    let mut launch = resolve_launch(args.launch.as_deref(), &args.launch_flags)?;
    // Rows at least every 10 ms, so that the largest nutation is seen.
    launch.output_interval_s = launch.output_interval_s.min(0.01);
    if let Some(p) = &args.plot {
        check_plot_path(p)?;
    }
    if args.models.is_empty() {
        return Err(flag_error("--models", "at least one model", "none"));
    }
    // Rapier stops at first contact here unless told otherwise: the landings compare.
    let rapier = RapierFlags {
        after_landing_s: args.rapier.after_landing_s.or(Some(0.0)),
        ..args.rapier.clone()
    };
    let no_rapier = RapierFlags::default();
    let mut flights = Vec::new();
    for &m in &args.models {
        let choice = ModelChoice {
            model: m,
            tables: None,
            rtol: if m == Model::Rapier { None } else { args.rtol },
            no_aero: args.launch_flags.no_aero,
            rapier: if m == Model::Rapier {
                &rapier
            } else {
                &no_rapier
            },
            aero: &args.aero,
        };
        flights.push(fly_model(&c, &launch, &choice)?);
    }
    let landing_xy = |f: &Flight| -> [f64; 3] { f.touchdown().1 };
    let landing_t = |f: &Flight| f.touchdown().0;
    let nut = |f: &Flight| f.max_nutation_deg().unwrap_or(f64::NAN);
    let mut csv = String::from("model,flight_time_s,landing_x_m,landing_y_m,distance_from_thrower_m,max_range_m,max_height_m,max_nutation_deg,landing_difference_m,flight_time_difference_s\n");
    println!("boomerang {}  ({})", b.name, launch_note(&b, &launch));
    println!(
        "{:10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} | vs {:<8} {:>9} {:>9}",
        "model",
        "time s",
        "land x m",
        "land y m",
        "dist m",
        "range m",
        "height m",
        "nut deg",
        flights[0].model,
        "Δland m",
        "Δtime s"
    );
    let (l0, t0) = (landing_xy(&flights[0]), landing_t(&flights[0]));
    for f in &flights {
        let (l, t) = (landing_xy(f), landing_t(f));
        let dist = horizontal_distance_m(&l, &launch.position_m);
        let dl = horizontal_distance_m(&l, &l0);
        let n = nut(f);
        let n_text = if n.is_nan() {
            "—".to_string()
        } else {
            format!("{n:.2}")
        };
        println!(
            "{:10} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9} | {:>20.3} {:>9.3}",
            f.model,
            t,
            l[0],
            l[1],
            dist,
            f.max_range_m(),
            f.max_height_m(),
            n_text,
            dl,
            t - t0
        );
        csv += &format!(
            "{},{t:.9e},{:.9e},{:.9e},{dist:.9e},{:.9e},{:.9e},{:.9e},{dl:.9e},{:.9e}\n",
            f.model,
            l[0],
            l[1],
            f.max_range_m(),
            f.max_height_m(),
            nut(f),
            t - t0
        );
    }
    println!("landing: smoothed = c.m. reaches z = 0; rigid and rapier = the lowest point of the body reaches z = 0 (c.m. position given)");
    if let Some(out) = &args.out {
        write_output(Some(out), |w| w.write_all(csv.as_bytes()))?;
    }
    if let Some(p) = &args.plot {
        let refs: Vec<&Flight> = flights.iter().collect();
        flight_plots(p, &b, &launch, &refs)?;
    }
    Ok(())
}

fn sweep(args: &SweepCli) -> Result<(), Error> {
    use crate::sweep;
    let (base, source) = match &args.launch {
        Some(p) => (LaunchFile::load(p)?, p.clone()),
        None => (
            hess_default(),
            PathBuf::from("(default launch + command line)"),
        ),
    };
    let base = base.overridden_by(&args.launch_flags.as_launch_file()?);
    if let Some(p) = &args.plot {
        check_plot_path(p)?;
    }
    let vary = args
        .vary
        .iter()
        .map(|v| sweep::parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    if args.plot.is_some() && vary.len() > 2 {
        return Err(flag_error(
            "--plot",
            "a sweep over one or two variables",
            vary.len(),
        ));
    }
    let mut config = ModelConfig::new(args.model);
    config.aero = !args.launch_flags.no_aero;
    config.inflow = args.aero.inflow;
    config.reversed_load = args.aero.reversed_load;
    config.rapier.after_landing_s = 0.0;
    sweep::run(&sweep::SweepArgs {
        file: args.file.clone(),
        base,
        base_source: source,
        vary,
        config,
        out: args.out.clone(),
        plot: args.plot.clone(),
        shard: sweep::parse_shard(&args.shard)?,
        progress: !args.no_progress,
    })
}

fn return_search(args: &ReturnArgs) -> Result<(), Error> {
    let c = Compiled::load(&args.file)?;
    let (base, source) = match &args.launch {
        Some(p) => (LaunchFile::load(p)?, p.clone()),
        None => (
            hess_default(),
            PathBuf::from("(default launch + command line)"),
        ),
    };
    let base =
        hess_default().overridden_by(&base.overridden_by(&args.launch_flags.as_launch_file()?));
    let mut config = ModelConfig::new(args.model);
    config.aero = !args.launch_flags.no_aero;
    config.inflow = args.aero.inflow;
    config.reversed_load = args.aero.reversed_load;
    config.rapier.after_landing_s = 0.0;
    let found = boomerang::returning::find_return(
        &c,
        &base,
        &source,
        &args.free,
        &config,
        args.max_flights,
    )?;
    let mut toml_text = String::from("# found by `boomerang return`\n");
    for (name, from, to) in &found.changes {
        toml_text += &format!("# free: {name} {from:.6} -> {to:.6}\n");
    }
    toml_text += &toml::to_string(&found.launch).map_err(|e| Error::Io(e.to_string()))?;
    println!(
        "boomerang {}, model {}; {} flights; search box: spin and speed ±50 %, angles ±45°",
        c.boomerang.name, args.model, found.flights
    );
    println!("start: miss distance {:.3} m", found.start_miss_m);
    print!("{toml_text}");
    println!("miss distance: {:.4} m", found.miss_m);
    if let Some(out) = &args.out {
        write_output(Some(out), |w| w.write_all(toml_text.as_bytes()))?;
    }
    Ok(())
}

fn check_plot_path(p: &Path) -> Result<(), Error> {
    match p.extension().and_then(|e| e.to_str()) {
        Some("svg" | "png") => Ok(()),
        _ => Err(flag_error(
            "--plot",
            "a file name ending in .svg or .png",
            p.display(),
        )),
    }
}

/// The projections sheet at `path` and the time-series sheet beside it.
fn flight_plots(path: &Path, b: &Boomerang, l: &Launch, flights: &[&Flight]) -> Result<(), Error> {
    use boomerang::plot::{self, Series};
    let note = launch_note(b, l);
    let paths: Vec<(String, Vec<[f64; 3]>)> = flights
        .iter()
        .map(|f| (f.model.clone(), f.rows.iter().map(|r| r.pos_m).collect()))
        .collect();
    plot::projections(
        path,
        &format!("{}: flight path", b.name),
        &[note.clone()],
        &paths,
    )?;
    let series = |name: &str,
                  get: &dyn Fn(&boomerang::flight::Row) -> Option<f64>|
     -> (String, Vec<Series>) {
        (
            name.to_string(),
            flights
                .iter()
                .map(|f| Series {
                    name: f.model.clone(),
                    points: f
                        .rows
                        .iter()
                        .filter_map(|r| get(r).map(|v| (r.t_s, v)))
                        .collect(),
                })
                .collect(),
        )
    };
    let mut panels = vec![
        series("speed (m/s)", &|r| Some(r.speed_m_s)),
        series("spin (rev/s)", &|r| Some(r.spin_rev_s)),
        series("reduced spin Ω = ωa/v", &|r| Some(r.reduced_spin)),
        series("α (deg)", &|r| Some(r.alpha_deg)),
        series("θ (deg)", &|r| Some(r.theta_deg)),
        series("nutation (deg)", &|r| r.rigid.map(|x| x.nutation_deg)),
        series("total energy (J)", &|r| Some(r.e_total_j())),
        series("rotational energy (J)", &|r| Some(r.e_rot_j)),
    ];
    panels.retain(|p| p.1.iter().any(|s| !s.points.is_empty()));
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("flight");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("svg");
    let series_path = path.with_file_name(format!("{stem}-series.{ext}"));
    plot::sheet(
        &series_path,
        &format!("{}: time series", b.name),
        &[note],
        "t (s)",
        &panels,
    )?;
    Ok(())
}

fn launch_note(b: &Boomerang, l: &Launch) -> String {
    l.describe(&b.name)
}

/// Which model and its settings, as the flags give them.
struct ModelChoice<'a> {
    model: Model,
    tables: Option<&'a Path>,
    rtol: Option<f64>,
    no_aero: bool,
    rapier: &'a RapierFlags,
    aero: &'a AeroFlags,
}

impl<'a> ModelChoice<'a> {
    fn of(args: &'a FlyArgs) -> Self {
        ModelChoice {
            model: args.model,
            tables: args.tables.as_deref(),
            rtol: args.rtol,
            no_aero: args.launch_flags.no_aero,
            rapier: &args.rapier,
            aero: &args.aero,
        }
    }

    /// The library's configuration (flag ranges checked here, the rest by the library).
    fn config(&self) -> Result<ModelConfig, Error> {
        if self.model != Model::Rapier && self.rapier.any() {
            return Err(flag_error(
                "--model",
                "rapier when Rapier options (--dt-s, --rapier-gyro, --after-landing-s, --friction, --restitution, --force-application, --ccd, --contact-shapes) are given",
                "another model",
            ));
        }
        let mut cfg = ModelConfig::new(self.model);
        cfg.aero = !self.no_aero;
        cfg.rtol = self.rtol;
        cfg.inflow = self.aero.inflow;
        cfg.reversed_load = self.aero.reversed_load;
        cfg.rapier = self.rapier.options()?;
        if let Some(p) = self.tables {
            if self.model != Model::Smoothed {
                return Err(flag_error(
                    "--tables",
                    "tables only with --model smoothed (vassberg has closed forms; the rigid models apply the blade elements at every step)",
                    "a file",
                ));
            }
            cfg.tables = Some(std::sync::Arc::new(AeroTables::read_csv(p)?));
        }
        Ok(cfg)
    }
}

/// One flight in the model the flags name.
fn fly_model(c: &Compiled, launch: &Launch, args: &ModelChoice) -> Result<Flight, Error> {
    models::fly(c, launch, &args.config()?)
}

fn trim(
    file: &Path,
    reduced_spin: f64,
    theta_deg: f64,
    psi_deg: f64,
    speed: f64,
    model: Model,
    tables: Option<&Path>,
    aero: &AeroFlags,
) -> Result<(), Error> {
    if !(reduced_spin.is_finite() && reduced_spin > 0.0) {
        return Err(flag_error(
            "--reduced-spin",
            "a reduced spin > 0",
            reduced_spin,
        ));
    }
    if !(speed.is_finite() && speed > 0.0) {
        return Err(flag_error("--speed-m-s", "a speed > 0 m/s", speed));
    }
    if !(0.0..=180.0).contains(&theta_deg) {
        return Err(flag_error("--theta-deg", "θ from 0° to 180°", theta_deg));
    }
    let c = Compiled::load(file)?;
    let b = &c.boomerang;
    let src = coefficient_source(&c, model, tables, aero)?;
    let vassberg = if let CoefficientSource::Vassberg(v) = &src {
        Some(*v)
    } else {
        None
    };
    let m = SmoothedModel::new(b, src);
    let (rho, g) = (boomerang::RHO_AIR_KG_M3, boomerang::G_M_S2);
    let condition = boomerang::trim::TrimCondition {
        reduced_spin,
        speed_m_s: speed,
        theta_rad: theta_deg.to_radians(),
        psi_rad: psi_deg.to_radians(),
        density_kg_m3: rho,
        gravity_m_s2: g,
    };
    let trims = boomerang::trim::find_trims(&m, &condition);
    println!("boomerang {}  Ω = {reduced_spin}  θ = {theta_deg}°  ψ = {psi_deg}°  v = {speed} m/s  λ = {:.4}", b.name, b.lambda());
    // (5.8): T0ξ/F0ζ = λΩ, gravity-free small-α form, for comparison.
    let lam_omega = b.lambda() * reduced_spin;
    println!("(5.8) target T0ξ/F0ζ = λΩ = {lam_omega:.5}");
    if trims.is_empty() {
        println!("no trim angle of incidence in −5° … 45°");
    }
    if let Some(v) = vassberg {
        // Vassberg's level flight (α = 0) at this reduced spin.
        let chi = reduced_spin * v.radius_m / b.radius_m;
        match boomerang::vassberg::level_flight(&v, b.mass_kg, b.i3(), chi, rho, g) {
            Some((theta, speed)) => {
                println!("level-flight inclination: {:.4} deg", theta.to_degrees());
                println!(
                    "  (α = 0, sin²θ = (m R²/I3) κ/χ; the turn's speed {speed:.3} m/s, spin {:.3} rev/s)",
                    chi * speed / v.radius_m / (2.0 * std::f64::consts::PI)
                );
            }
            None => println!(
                "level-flight inclination: none (sin²θ = (m R²/I3) κ/χ > 1 at χ = {chi:.4}: too little spin for level flight)"
            ),
        }
    }
    for t in &trims {
        let c = m.coeffs(reduced_spin, t.alpha_rad);
        println!(
            "trim α = {:.4}°  d(F1/mv)/dα = {:.5} /s  d(Tξ/I3ω)/dα = {:.5} /s  {}  T0ξ/F0ζ = {:.5}  radius (5.13) = {:.3} m",
            t.alpha_rad.to_degrees(),
            t.slope_force,
            t.slope_torque,
            if t.stable { "stable" } else { "unstable" },
            c[3] / c[2],
            t.radius_m
        );
        if let Some(v) = vassberg {
            let chi = reduced_spin * v.radius_m / b.radius_m;
            let (dk, ok) = v.stability(chi, t.alpha_rad);
            println!(
                "  Vassberg (35): ∂κ/∂α = {dk:.5} → {}",
                if ok { "stable" } else { "unstable" }
            );
        }
    }
    Ok(())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(file: &Path, repeats: usize) -> Result<(), Error> {
    use std::time::Instant;
    let c = Compiled::load(file)?;
    let b = &c.boomerang;
    let repeats = repeats.max(3);
    let defaults = b.aero_defaults;
    let plain = AeroSettings::PLAIN;
    let time_tables = |settings: &AeroSettings| -> Result<Vec<f64>, Error> {
        (0..repeats.min(21))
            .map(|_| {
                let t0 = Instant::now();
                std::hint::black_box(AeroTables::default_mesh_with(b, settings)?);
                Ok(t0.elapsed().as_secs_f64())
            })
            .collect()
    };
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::Io(e.to_string()))?;
    println!(
        "machine: {} logical cores, {} {}",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        std::env::consts::OS,
        std::env::consts::ARCH
    );
    println!(
        "boomerang {}: {} blade elements; default launch θ = 90°, ψ = −20°; default aerodynamics: {defaults}",
        b.name,
        b.aero.elements.len()
    );
    let launch = resolve_launch(None, &LaunchFlags::default())?;
    for (label, settings) in [("no inflow, load leading", plain), ("default", defaults)] {
        let build = time_tables(&settings)?;
        let build_one = one_thread.install(|| time_tables(&settings))?;
        println!(
            "default tables (8 × 6), {label}, median of {}: {:.3} ms on {} threads, {:.3} ms on one",
            build.len(),
            1e3 * median(build),
            rayon::current_num_threads(),
            1e3 * median(build_one)
        );
        let model = SmoothedModel::new(
            b,
            CoefficientSource::Tables((*c.tables(&settings)?).clone()),
        );
        let mut evals = 0;
        let fly: Vec<f64> = (0..repeats)
            .map(|_| {
                let t0 = Instant::now();
                let f = model.fly(&launch).expect("default flight");
                evals = f.rhs_evals_total;
                t0.elapsed().as_secs_f64()
            })
            .collect();
        let t_fly = median(fly);
        println!(
            "smoothed flight, {label}, median of {repeats}: {:.1} µs ({:.0} flights/s), {evals} RHS evaluations",
            1e6 * t_fly,
            1.0 / t_fly
        );
    }
    bench_rigid(&c, &launch)
}

/// Full-model figures: time per flight of the default launch for `rigid` and `rapier`,
/// steps, µs per step split into aerodynamics and the rest, heap allocations.
fn bench_rigid(c: &Compiled, launch: &Launch) -> Result<(), Error> {
    use boomerang::aero::blade_element_wrench;
    use std::sync::atomic::Ordering::Relaxed;
    use std::time::Instant;
    let b = &c.boomerang;
    let allocs = || crate::ALLOCATIONS.load(Relaxed);
    let rb = &c.rigid;
    // One blade-element evaluation (all elements), at the launch state: the packed
    // kernel the flights use, and the scalar one it is checked against.
    let s0 = rigid::initial_state(rb, launch);
    let n_eval = 20_000;
    let time_eval = |f: &dyn Fn(&nalgebra::Vector3<f64>) -> boomerang::aero::Wrench| {
        let t0 = Instant::now();
        for k in 0..n_eval {
            let w = nalgebra::Vector3::new(0.0, 0.0, 75.0 + 1e-9 * k as f64);
            std::hint::black_box(f(std::hint::black_box(&w)));
        }
        t0.elapsed().as_secs_f64() / n_eval as f64
    };
    let scalar_s = time_eval(&|w| blade_element_wrench(&rb.aero, &s0.vel_m_s, w, 1.2));
    let eval_s = time_eval(&|w| {
        rb.packed_aero
            .wrench(&s0.vel_m_s, w, 1.2, &boomerang::aero::Conditions::PLAIN)
    });
    println!(
        "blade-element wrench ({} elements): {:.2} µs per evaluation packed four wide ({:.2} µs scalar, {:.1}x)",
        rb.aero.elements.len(),
        1e6 * eval_s,
        1e6 * scalar_s,
        scalar_s / eval_s
    );
    let repeats = 5;
    let run = |name: &str, fly: &dyn Fn() -> Result<Flight, Error>| -> Result<(), Error> {
        let mut times = Vec::new();
        let mut last = None;
        let mut alloc_count = 0;
        for _ in 0..repeats {
            let a0 = allocs();
            let t0 = Instant::now();
            let f = fly()?;
            times.push(t0.elapsed().as_secs_f64());
            alloc_count = allocs() - a0;
            last = Some(f);
        }
        let f = last.expect("repeats > 0");
        let t = median(times);
        let flight_s = f.landing().t_s;
        let steps = f.impact.as_ref().map(|i| i.steps);
        let aero_s = f.rhs_evals_total as f64 * eval_s;
        println!(
            "{name}: {:.1} ms per flight of {:.2} s ({:.2} flights/s; {:.1} ms per 10 s of flight), {} RHS/wrench evaluations{}",
            1e3 * t,
            flight_s,
            1.0 / t,
            1e3 * t * 10.0 / flight_s,
            f.rhs_evals_total,
            steps.map(|n| format!(", {n} steps")).unwrap_or_default()
        );
        // The adaptive integrator's steps include rejected and cut ones: count per six
        // evaluations (one DOPRI5 attempt).
        let per = steps.unwrap_or(f.rhs_evals_total / 6).max(1) as f64;
        println!(
            "    per {}: {:.2} µs = {:.2} µs aerodynamics + {:.2} µs the rest; {} heap allocations in the flight ({} output rows)",
            if steps.is_some() { "step" } else { "6 evaluations (a DOPRI5 step)" },
            1e6 * t / per,
            1e6 * aero_s / per,
            1e6 * (t - aero_s) / per,
            alloc_count,
            f.rows.len()
        );
        Ok(())
    };
    let o = RapierOptions {
        after_landing_s: 0.0,
        ..RapierOptions::default()
    };
    let coarse = RapierOptions { dt_s: 1e-3, ..o };
    let plain = ModelConfig {
        inflow: Some(InflowModel::None),
        reversed_load: Some(ReversedLoad::Leading),
        ..ModelConfig::new(Model::Rigid)
    };
    let with_default = ModelConfig::new(Model::Rigid);
    for (label, base) in [
        ("no inflow, load leading", &plain),
        ("default aerodynamics", &with_default),
    ] {
        let rigid_cfg = base.clone();
        run(
            &format!("rigid (reference, DOPRI5 rtol 1e-9), {label}"),
            &|| models::fly(c, launch, &rigid_cfg),
        )?;
        for opts in [o, coarse] {
            let cfg = ModelConfig {
                model: Model::Rapier,
                rapier: opts,
                ..base.clone()
            };
            run(
                &format!("rapier (dt {:e} s, to first contact), {label}", opts.dt_s),
                &|| models::fly(c, launch, &cfg),
            )?;
        }
    }
    // Rapier's own step, high above the ground with no forces: the floor under any
    // `rapier` flight at a given dt.
    let mut high = rigid::initial_state(rb, launch);
    high.pos_m.z = 1000.0;
    let steps = 20_000;
    let step_us = |shapes: bool| {
        let mut w = rapier_model::RapierWorld::new(b, &high, launch.gravity_m_s2, &o);
        w.set_contact_shapes(shapes);
        let t0 = Instant::now();
        for _ in 0..steps {
            w.step();
        }
        1e6 * t0.elapsed().as_secs_f64() / steps as f64
    };
    let (with, without) = (step_us(true), step_us(false));
    println!(
        "Rapier's own step in flight: {with:.2} µs with the contact shapes, {without:.2} µs without; at dt {:e} s Rapier alone takes {:.0} ms per 10 s of flight",
        o.dt_s,
        1e-3 * without * 10.0 / o.dt_s
    );
    Ok(())
}
