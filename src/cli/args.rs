//! The command line as clap types, and their translation into the library's types.

use boomerang::body::rapier::{ForceApplication, GyroMode, RapierOptions};
use boomerang::flight::launch::{AirFile, LaunchFile, WindFile};
use boomerang::model::settings::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::models::Model;
use boomerang::studies::thrower::LaunchSpread;
use boomerang::{Boomerang, Error, InputError};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "boomerang",
    version,
    about = "Boomerang flight dynamics: Hess's smoothed theory beside a full rigid body"
)]
pub(super) struct Cli {
    #[command(subcommand)]
    pub(super) command: Command,
    /// Compute the smoothed models' tables afresh and leave the tables cache alone (by
    /// default they are kept in $XDG_CACHE_HOME/boomerang/tables, else ~/.cache/…, keyed by
    /// everything they are computed from).
    #[arg(long, global = true)]
    pub(super) no_cache: bool,
}

#[derive(Subcommand)]
pub(super) enum Command {
    /// Mass properties, radius, λ and blade elements of a boomerang file.
    Inspect {
        /// Boomerang description file (TOML, e.g. boomerangs/hess-6402.toml).
        file: PathBuf,
        /// One JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Floquet analysis of the wobble: the multipliers of the spinning body's attitude
    /// motion over one revolution at frozen flight conditions (growth per revolution and
    /// frequency of each mode).
    Stability(StabilityArgs),
    /// A section profile exactly as the models use it: CL, CD, CM every degree from −180°
    /// to 180° (CSV alpha_deg,cl,cd,cm).
    Polar {
        /// Boomerang description file (TOML).
        file: PathBuf,
        /// The profile's name under [profiles] in the file (without it: the names).
        #[arg(long)]
        profile: Option<String>,
        /// Reynolds number for section data given at several (default: the lowest
        /// file's; the models use each element's own).
        #[arg(long, allow_hyphen_values = true)]
        reynolds: Option<f64>,
        /// Write the CSV here (`-` is standard output, the default).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Plot CL, CD, CM against α (.svg or .png).
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Phase-averaged coefficient tables F0, T0 over (α, Ω), as CSV.
    Tables {
        /// Boomerang description file (TOML).
        file: PathBuf,
        /// Comma-separated angles of incidence (default Hess's −5,0,5,10,15,20,30,45).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        alpha_deg: Option<Vec<f64>>,
        /// Comma-separated reduced spins Ω = ωa/v (default 0.5,1,1.5,2,3,4).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        reduced_spin: Option<Vec<f64>>,
        /// Write the CSV here instead of standard output (`-` is standard output).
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
    /// Benchmark figures: the smoothed model's table build and flights (time, RHS
    /// evaluations), then the full models' cost per flight and per step.
    Bench(BenchArgs),
    /// Run the validation experiments (validation/experiments/*.toml) and write REPORT.md.
    Validate {
        /// The quick subset (smaller grids; what `cargo test` runs).
        #[arg(long)]
        quick: bool,
        /// Only the experiment with this id (with or without its number, e.g. wind or
        /// 09-wind); a wrong id lists the valid ones.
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
        /// Boomerang description file (TOML).
        file: PathBuf,
        /// Reduced spin Ω = ωa/v (tip speed over flight speed) at which to trim.
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        reduced_spin: f64,
        /// Hess's θ: tilt of the disk axis from the vertical, degrees (90 = disk vertical).
        #[arg(long, default_value_t = 90.0, allow_hyphen_values = true)]
        theta_deg: f64,
        /// Hess's ψ: direction of flight within the disk plane, degrees.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        psi_deg: f64,
        /// Needed for the gravity term when θ ≠ 90°.
        #[arg(long, default_value_t = 28.0, allow_hyphen_values = true)]
        speed_m_s: f64,
        /// smoothed (Hess's tables) or vassberg (closed-form averaged coefficients).
        #[arg(long, value_parser = model_value(), default_value = "smoothed")]
        model: Model,
        /// Coefficient tables CSV (format of `boomerang tables`) instead of computing them.
        #[arg(long)]
        tables: Option<PathBuf>,
        #[command(flatten)]
        aero: AeroFlags,
    },
}

/// Model names as the library spells them (clap lists them in --help).
use clap::builder::TypedValueParser as _;

pub(super) fn model_value() -> impl clap::builder::TypedValueParser<Value = Model> {
    clap::builder::PossibleValuesParser::new(Model::ALL.map(|m| m.name()))
        .map(|s| s.parse::<Model>().expect("a listed model"))
}

pub(super) fn inflow_value() -> impl clap::builder::TypedValueParser<Value = InflowModel> {
    clap::builder::PossibleValuesParser::new(InflowModel::ALL.map(|m| m.name()))
        .map(|s| s.parse::<InflowModel>().expect("a listed inflow model"))
}

pub(super) fn reversed_load_value() -> impl clap::builder::TypedValueParser<Value = ReversedLoad> {
    clap::builder::PossibleValuesParser::new(ReversedLoad::ALL.map(|m| m.name()))
        .map(|s| s.parse::<ReversedLoad>().expect("a listed load point"))
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
pub(super) enum GyroName {
    /// Rotation integrated accurately outside Rapier and fed to it (default).
    Accurate,
    /// Rapier's own gyroscopic step (to show its drift).
    Native,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
pub(super) enum ForceName {
    /// One force and torque at the centre of mass (default; fewer Rapier calls).
    Summed,
    /// Each blade element's force at its own point (Rapier does the summing).
    PerElement,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
pub(super) enum FreeFlightName {
    /// Rapier steps the body in flight too (the default: Rapier is checked in flight).
    Rapier,
    /// Far from the ground the adapter steps the full equations by RK4 itself (fourth
    /// order; Rapier takes over near the ground).
    Rk4,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum, Debug)]
pub(super) enum ContactShapesName {
    /// Only while the body is near the ground (faster; the same flight to first contact).
    NearGround,
    /// At every step.
    Always,
}

#[derive(Args)]
pub(super) struct FlyArgs {
    /// Boomerang description file (TOML, e.g. boomerangs/hess-6402.toml).
    pub(super) file: PathBuf,
    /// Launch file (default: Hess's θ = 90°, ψ = −20° case).
    #[arg(long)]
    pub(super) launch: Option<PathBuf>,
    /// Which model flies: smoothed (Hess's averaged tables), vassberg (closed-form averaged
    /// coefficients), rigid (full body, reference integrator), rapier (full body in Rapier,
    /// with ground contact).
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    pub(super) model: Model,
    /// Coefficient tables CSV (format of `boomerang tables`) instead of computing them.
    #[arg(long)]
    pub(super) tables: Option<PathBuf>,
    /// The flight path as CSV, one row per output interval (`-` is standard output).
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    /// Draw the flight: Hess's fig. 10.1 layout (three projections, one scale) to FILE
    /// (.svg or .png) and a time-series sheet to FILE-series.svg|png.
    #[arg(long)]
    pub(super) plot: Option<PathBuf>,
    /// Write a 3-D playback page (one self-contained .html file; open it in a browser,
    /// FILE.html#t=2.5 opens paused at t = 2.5 s).
    #[arg(long)]
    pub(super) view: Option<PathBuf>,
    /// Write the flight as an animated glTF 2.0 binary (.glb: the boomerang's mesh with
    /// translation and rotation keyframes; full-body models only).
    #[arg(long)]
    pub(super) gltf: Option<PathBuf>,
    /// Relative and absolute tolerance of the adaptive integrator (smoothed, vassberg,
    /// rigid; defaults 1e-7 smoothed, 1e-9 rigid).
    #[arg(long)]
    pub(super) rtol: Option<f64>,
    /// Also fly the full body at N spin phases evenly over its symmetry period (a V: the
    /// whole revolution; n identical arms: 360°/n) and report the landing cloud (centroid,
    /// diameter, flight times): the scatter the smoothed theory cannot have.
    #[arg(long)]
    pub(super) release_phases: Option<usize>,
    #[command(flatten)]
    pub(super) spread: SpreadFlags,
    #[command(flatten)]
    pub(super) launch_flags: LaunchFlags,
    #[command(flatten)]
    pub(super) rapier: RapierFlags,
    #[command(flatten)]
    pub(super) aero: AeroFlags,
}

/// The aerodynamic options shared by every command that flies or averages.
#[derive(Args, Default, Clone)]
pub(super) struct AeroFlags {
    /// Induced velocity: none, uniform (Glauert), linear (+ fore–aft gradient
    /// k_x = 15π/32 tan(χ/2)), pitt-peters (quasi-steady), pitt-peters-dynamic (three states;
    /// the smoothed models use its quasi-steady limit). Default: the boomerang file's
    /// [aero] inflow, else the project default (README).
    #[arg(long, value_parser = inflow_value())]
    pub(super) inflow: Option<InflowModel>,
    /// Where the load acts in reversed flow: upstream (quarter chord from the edge the air
    /// meets first) or leading (geometric quarter chord). Default: the file's [aero], else
    /// the project default.
    #[arg(long, value_parser = reversed_load_value())]
    pub(super) reversed_load: Option<ReversedLoad>,
}

impl AeroFlags {
    pub(super) fn settings(&self, b: &Boomerang) -> AeroSettings {
        b.aero_settings(self.inflow, self.reversed_load)
    }
}

/// A thrower's ensemble: `--launch-spread FILE|default [--members N]`.
#[derive(Args, Clone, Debug, Default)]
pub(super) struct SpreadFlags {
    /// Fly a thrower's ensemble: the launch scattered by a thrower's standard deviations
    /// (FILE: a TOML file of speed_m_s, spin_rev_s, theta_deg, psi_deg, alpha_deg,
    /// hand_rate_rad_s; `default`: 1 m/s, 0.5 rev/s, 2°, 2°, 2°, 1 rad/s) and the release
    /// phase uniform; every model flies the same members, each measured against the
    /// full body's.
    #[arg(long)]
    pub(super) launch_spread: Option<String>,
    /// Members of the thrower's ensemble (default 32, at most 1024).
    #[arg(long)]
    pub(super) members: Option<usize>,
}

impl SpreadFlags {
    /// The spread and the number of members, if a spread is given.
    pub(super) fn resolve(&self) -> Result<Option<(LaunchSpread, usize)>, Error> {
        match (&self.launch_spread, self.members) {
            (None, None) => Ok(None),
            (None, Some(_)) => Err(flag_error(
                "--members",
                "--launch-spread as well (the members are a thrower's ensemble)",
                "--members alone",
            )),
            (Some(s), n) => {
                let spread = LaunchSpread::from_arg(s)?;
                let n = n.unwrap_or(DEFAULT_MEMBERS);
                boomerang::studies::thrower::check_members(n)?;
                Ok(Some((spread, n)))
            }
        }
    }
}

/// Members of a thrower's ensemble when `--members` is not given.
pub(super) const DEFAULT_MEMBERS: usize = 32;

/// `boomerang stability`.
#[derive(Args)]
pub(super) struct StabilityArgs {
    /// Boomerang description file (TOML).
    pub(super) file: PathBuf,
    /// Reduced spins Ω = ωa/v, comma-separated (default 1; not with --along-flight, where
    /// the flight sets it).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub(super) reduced_spin: Vec<f64>,
    /// Angles of incidence, degrees, comma-separated (default: the trim angle of
    /// Vassberg's closed forms at each Ω, else 0). With --along-flight: the launch's α.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub(super) alpha_deg: Vec<f64>,
    /// Air speed, m/s (default 28, Hess's launch). With --along-flight: the launch speed.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) speed_m_s: Option<f64>,
    /// What the incidence is held to: angular-momentum (the default: the body axis nutates
    /// through the air, as in a flight), body-axis (no incidence feedback from the
    /// nutation), translation (the c.m. velocity turned by the blades' force, speed held:
    /// the steady turn, its α found).
    #[arg(long, value_parser = hold_value(), default_value = "angular-momentum")]
    pub(super) hold: boomerang::studies::stability::Hold,
    /// Fly the launch (Hess's default unless --launch and the launch flags say otherwise)
    /// in a full-body model and analyse it at every revolution's averaged state (speed, α
    /// relative to L, Ω, the flight's inflow) up to the tumble or the touchdown.
    #[arg(long)]
    pub(super) along_flight: bool,
    /// With --along-flight: which full-body model flies (rigid or rapier).
    #[arg(long, value_parser = model_value(), default_value = "rigid")]
    pub(super) model: Model,
    /// With --along-flight: launch file (default Hess's θ = 90°, ψ = −20° case).
    #[arg(long)]
    pub(super) launch: Option<PathBuf>,
    #[command(flatten)]
    pub(super) along: AlongFlightFlags,
    /// Write every mode as CSV here (with --along-flight: one row per revolution).
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    /// Plot the largest growth per revolution against Ω, one line per α (with
    /// --along-flight: against time, the tumble or touchdown marked) (.svg or .png).
    #[arg(long)]
    pub(super) plot: Option<PathBuf>,
    #[command(flatten)]
    pub(super) rapier: RapierFlags,
    #[command(flatten)]
    pub(super) aero: AeroFlags,
}

/// The launch keys of `stability --along-flight` (speed and α are the command's own flags).
#[derive(Args, Default, Clone)]
pub(super) struct AlongFlightFlags {
    /// Spin, rev/s: at release with --along-flight; at a held condition, instead of
    /// --reduced-spin (Ω = 2π spin a / v).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) spin_rev_s: Option<f64>,
    /// With --along-flight: Hess's θ at release, degrees (90 = disk vertical).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) theta_deg: Option<f64>,
    /// With --along-flight: Hess's φ at release, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) phi_deg: Option<f64>,
    /// With --along-flight: Hess's ψ at release, degrees (−20 = 20° up).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) psi_deg: Option<f64>,
    /// With --along-flight: azimuth of the body 1-axis from ξ at release, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) spin_phase_deg: Option<f64>,
    /// With --along-flight: time limit of the flight, s.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) t_max_s: Option<f64>,
}

impl AlongFlightFlags {
    /// Any launch key but the spin.
    pub(super) fn any_but_spin(&self) -> bool {
        self.theta_deg.is_some()
            || self.phi_deg.is_some()
            || self.psi_deg.is_some()
            || self.spin_phase_deg.is_some()
            || self.t_max_s.is_some()
    }
}

pub(super) fn hold_value(
) -> impl clap::builder::TypedValueParser<Value = boomerang::studies::stability::Hold> {
    use boomerang::studies::stability::Hold;
    clap::builder::PossibleValuesParser::new(Hold::ALL.map(|h| h.name()))
        .map(|s| Hold::from_name(&s).expect("a listed hold"))
}

/// Options of `--model rapier`.
#[derive(Args, Default, Clone)]
pub(super) struct RapierFlags {
    /// Rapier: how rotation is integrated.
    #[arg(long, value_enum)]
    pub(super) rapier_gyro: Option<GyroName>,
    /// Rapier: physics time step in seconds (default 2.5e-4, chosen by measurement).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) dt_s: Option<f64>,
    /// Rapier: seconds simulated after the first ground contact (default 3; 0 stops there).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) after_landing_s: Option<f64>,
    /// Rapier: ground and body friction coefficient (default 0.5).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) friction: Option<f64>,
    /// Rapier: restitution (default 0).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) restitution: Option<f64>,
    /// Rapier: solver and relaxation iterations per step while in contact (default 8,
    /// chosen against closed-form contact cases; Rapier's own default is 1).
    #[arg(long)]
    pub(super) contact_iterations: Option<usize>,
    /// Rapier: apply the blade-element forces summed or one per element.
    #[arg(long, value_enum)]
    pub(super) force_application: Option<ForceName>,
    /// Rapier: continuous collision detection on (default off: the ground is a halfspace).
    #[arg(long)]
    pub(super) ccd: bool,
    /// Rapier: when the body's contact shapes are in the world (default near-ground).
    #[arg(long, value_enum)]
    pub(super) contact_shapes: Option<ContactShapesName>,
    /// Rapier: who steps the body far from the ground (default rapier).
    #[arg(long, value_enum)]
    pub(super) free_flight: Option<FreeFlightName>,
}

impl RapierFlags {
    pub(super) fn any(&self) -> bool {
        self.rapier_gyro.is_some()
            || self.dt_s.is_some()
            || self.after_landing_s.is_some()
            || self.friction.is_some()
            || self.restitution.is_some()
            || self.force_application.is_some()
            || self.ccd
            || self.contact_shapes.is_some()
            || self.free_flight.is_some()
    }

    pub(super) fn options(&self) -> Result<RapierOptions, Error> {
        let o = RapierOptions {
            ccd: self.ccd,
            ..RapierOptions::default()
        };
        let values = boomerang::body::rapier::RapierValues {
            dt_s: self.dt_s,
            after_landing_s: self.after_landing_s,
            friction: self.friction,
            restitution: self.restitution,
            contact_iterations: self.contact_iterations,
        };
        let mut o = o.with_values(&values)?;
        if let Some(g) = self.rapier_gyro {
            o.gyro = match g {
                GyroName::Accurate => GyroMode::Accurate,
                GyroName::Native => GyroMode::Native,
            };
        }
        if let Some(c) = self.contact_shapes {
            o.cull_contact_shapes = c == ContactShapesName::NearGround;
        }
        if self.free_flight == Some(FreeFlightName::Rk4) {
            if o.gyro == GyroMode::Native {
                return Err(flag_error(
                    "--free-flight",
                    "rk4 only with --rapier-gyro accurate (native leaves everything to Rapier)",
                    "rk4 with native",
                ));
            }
            o.free_flight_rk4 = true;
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
pub(super) struct SweepCli {
    /// Boomerang description file (TOML); with elbow_angle_deg, a [v_shape] file.
    pub(super) file: PathBuf,
    /// Base launch file (default: Hess's θ = 90°, ψ = −20° case); launch flags adjust it.
    #[arg(long)]
    pub(super) launch: Option<PathBuf>,
    /// NAME=START:STOP:N, N evenly spaced values from START to STOP inclusive (N is a count
    /// of points, not a step: 8:16:5 is 8,10,12,14,16). NAME is a launch key (spin_rev_s, speed_m_s, alpha_deg, theta_deg,
    /// phi_deg, psi_deg, z_m, wind.speed_m_s, wind.gradient_per_s, wind.direction_deg,
    /// air.density_kg_m3, air.gravity_m_s2) or elbow_angle_deg ([v_shape] files). Repeat.
    #[arg(long, required = true)]
    pub(super) vary: Vec<String>,
    /// Which model flies: smoothed (Hess's averaged tables), vassberg (closed-form averaged
    /// coefficients), rigid (full body, reference integrator), rapier (full body in Rapier,
    /// with ground contact).
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    pub(super) model: Model,
    /// The sweep CSV; if it exists (same header) the runs in it are skipped.
    #[arg(long)]
    pub(super) out: PathBuf,
    /// One variable: lines; two: a heat map of the distance from the thrower.
    #[arg(long)]
    pub(super) plot: Option<PathBuf>,
    /// Run only the i-th of N disjoint parts (i from 1), e.g. for a job array.
    #[arg(long, default_value = "1/1")]
    pub(super) shard: String,
    /// Start over: remove the sweep file and its manifest first (a resume must match how
    /// the rows were made: program version, boomerang file, model and options, launch,
    /// grid, shard).
    #[arg(long)]
    pub(super) restart: bool,
    /// Fly every run of a full-body model at N spin phases evenly over the body's symmetry
    /// period; rows gain the landing cloud's columns (ensemble_size, landing_spread_m,
    /// centroid_x_m, centroid_y_m, flight_time_min_s, flight_time_max_s, path_spread_m).
    /// The other columns stay those of the launch's own phase.
    #[arg(long)]
    pub(super) release_phases: Option<usize>,
    #[command(flatten)]
    pub(super) spread: SpreadFlags,
    /// No progress bar.
    #[arg(long)]
    pub(super) no_progress: bool,
    #[command(flatten)]
    pub(super) aero: AeroFlags,
    #[command(flatten)]
    pub(super) launch_flags: LaunchFlags,
}

#[derive(Args)]
pub(super) struct ReturnArgs {
    /// Boomerang description file (TOML).
    pub(super) file: PathBuf,
    /// Starting launch (default: Hess's θ = 90°, ψ = −20° case); launch flags adjust it.
    #[arg(long)]
    pub(super) launch: Option<PathBuf>,
    /// Which model flies: smoothed (Hess's averaged tables), vassberg (closed-form averaged
    /// coefficients), rigid (full body, reference integrator), rapier (full body in Rapier,
    /// with ground contact).
    #[arg(long, value_parser = model_value(), default_value = "smoothed")]
    pub(super) model: Model,
    /// Launch keys the search may change.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "spin_rev_s,speed_m_s,theta_deg,psi_deg"
    )]
    pub(super) free: Vec<String>,
    /// Most flights to try.
    #[arg(long, default_value_t = 300)]
    pub(super) max_flights: usize,
    /// Write the launch found as a launch file.
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    /// A return counts only after the boomerang went at least this far out, m (20: the
    /// competition rule). The default 0 accepts any flight, a throw into the ground at the
    /// feet too; the maximum range found is always printed.
    #[arg(long, default_value_t = 0.0)]
    pub(super) min_range_m: f64,
    /// Release phases each candidate flies at (rigid, rapier; default 4): the miss is the
    /// members' centroid path's closest pass, so a return does not hang on the spin phase
    /// at release. 1 flies the launch alone and scores its touchdown (the smoothed models
    /// take only 1).
    #[arg(long)]
    pub(super) release_phases: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub(super) no_progress: bool,
    #[command(flatten)]
    pub(super) aero: AeroFlags,
    #[command(flatten)]
    pub(super) launch_flags: LaunchFlags,
}

#[derive(Args)]
pub(super) struct CompareArgs {
    /// Boomerang description file (TOML).
    pub(super) file: PathBuf,
    /// Launch file (default: Hess's θ = 90°, ψ = −20° case).
    #[arg(long)]
    pub(super) launch: Option<PathBuf>,
    /// Comma-separated models.
    #[arg(
        long,
        value_parser = model_value(),
        value_delimiter = ',',
        default_value = "smoothed,rigid,rapier"
    )]
    pub(super) models: Vec<Model>,
    /// Overlay the paths (Hess's fig. 10.1 layout) in FILE.svg|png, series in FILE-series.
    #[arg(long)]
    pub(super) plot: Option<PathBuf>,
    /// Write a 3-D playback page of every model at once (one self-contained .html file;
    /// FILE.html#t=2.5 opens paused at t = 2.5 s).
    #[arg(long)]
    pub(super) view: Option<PathBuf>,
    /// The comparison table as CSV.
    #[arg(long)]
    pub(super) out: Option<PathBuf>,
    /// Relative and absolute tolerance of the adaptive integrators (defaults 1e-7
    /// smoothed, 1e-9 rigid).
    #[arg(long)]
    pub(super) rtol: Option<f64>,
    /// Fly each full-body model at N spin phases evenly over the body's symmetry period
    /// and measure every model against the first one's landing cloud and path scatter
    /// (README: "divergence over spread").
    #[arg(long)]
    pub(super) release_phases: Option<usize>,
    #[command(flatten)]
    pub(super) spread: SpreadFlags,
    #[command(flatten)]
    pub(super) launch_flags: LaunchFlags,
    #[command(flatten)]
    pub(super) rapier: RapierFlags,
    #[command(flatten)]
    pub(super) aero: AeroFlags,
}

/// Every launch key as a flag of the same name.
#[derive(Args, Default)]
pub(super) struct LaunchFlags {
    /// Spin at release, rev/s (launch file key spin_rev_s).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) spin_rev_s: Option<f64>,
    /// Speed of the centre of mass at release, m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) speed_m_s: Option<f64>,
    /// Angle of incidence at release, degrees (velocity below the disk plane).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) alpha_deg: Option<f64>,
    /// Hess's θ: tilt of the disk axis from the vertical, degrees (90 = disk vertical).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) theta_deg: Option<f64>,
    /// Hess's φ: turn of the disk axis about the vertical z, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) phi_deg: Option<f64>,
    /// Hess's ψ: direction of the throw within the disk plane, degrees (−20 = 20° up).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) psi_deg: Option<f64>,
    /// Launch point x,y,z in metres (default 0,0,2).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub(super) position_m: Option<Vec<f64>>,
    /// Time limit of the flight, s (default 30, at most 3600).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) t_max_s: Option<f64>,
    /// Time between output rows, s (default: 0.1 s for the smoothed models, 20 rows per
    /// revolution for rigid and rapier; at most a million rows).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) output_interval_s: Option<f64>,
    /// Wind speed at z = 0, m/s (launch file [wind] speed_m_s).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) wind_speed_m_s: Option<f64>,
    /// Wind speed gain with height, (m/s)/m (launch file [wind] gradient_per_s).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) wind_gradient_per_s: Option<f64>,
    /// Direction the wind blows toward, degrees from the x axis ([wind] direction_deg).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) wind_direction_deg: Option<f64>,
    /// Air density, kg/m³ (launch file [air] density_kg_m3).
    #[arg(long, allow_hyphen_values = true)]
    density_kg_m3: Option<f64>,
    /// Gravitational acceleration, m/s² (launch file [air] gravity_m_s2).
    #[arg(long, allow_hyphen_values = true)]
    gravity_m_s2: Option<f64>,
    /// Rigid models: body angular velocity at release, w1,w2,w3 in rad/s (principal axes).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub(super) omega_body_rad_s: Option<Vec<f64>>,
    /// Rigid models: azimuth of the body 1-axis from ξ at release, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub(super) spin_phase_deg: Option<f64>,
    /// Full-body models and the averaged top: the disk axis's turning rate at release (the
    /// thrower's wrist), about ξ and η, p,q in rad/s (at most 10 each).
    #[arg(long, value_delimiter = ',', num_args = 1, allow_hyphen_values = true)]
    pub(super) hand_rate_rad_s: Option<Vec<f64>>,
    /// Turn aerodynamics off (gravity only).
    #[arg(long)]
    pub(super) no_aero: bool,
}

impl LaunchFlags {
    pub(super) fn as_launch_file(&self) -> Result<LaunchFile, Error> {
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
            hand_rate_rad_s: match &self.hand_rate_rad_s {
                None => None,
                Some(v) if v.len() == 2 => Some([v[0], v[1]]),
                Some(v) => {
                    return Err(flag_error(
                        "--hand-rate-rad-s",
                        "two comma-separated numbers",
                        format!("{} values", v.len()),
                    ))
                }
            },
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

pub(super) fn flag_error(field: &str, expected: &str, got: impl std::fmt::Display) -> Error {
    Error::Input(InputError::flag(field, expected, got))
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    fn missing_help(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
        for arg in cmd.get_arguments() {
            let id = arg.get_id().as_str();
            if id == "help" || id == "version" {
                continue;
            }
            if arg.get_help().is_none() && arg.get_long_help().is_none() {
                missing.push(format!("{path} {id}"));
            }
        }
        for sub in cmd.get_subcommands() {
            missing_help(sub, &format!("{path} {}", sub.get_name()), missing);
        }
    }

    #[test]
    fn every_flag_and_argument_has_help_text() {
        let cmd = Cli::command();
        let mut missing = Vec::new();
        missing_help(&cmd, "boomerang", &mut missing);
        assert!(missing.is_empty(), "no help text: {missing:?}");
    }

    #[test]
    fn the_command_line_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}

/// `boomerang bench`'s arguments.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("full_body_study").args(["speed_goals", "full_body_levers"])))]
pub struct BenchArgs {
    /// Boomerang description file to time.
    #[arg(default_value = "boomerangs/hess-6402.toml")]
    pub file: PathBuf,
    /// Smoothed flights per timing (more: steadier figures, longer run).
    #[arg(long, default_value_t = 200)]
    pub repeats: usize,
    /// The speed goals: after the figures, every goal of issue 47 as a table (goal,
    /// measured, target, met or missed, and for a missed goal its ratio and why), then as
    /// before the full body's speed goals where the force is continuous (the
    /// --full-body-levers study, on --launch).
    #[arg(long)]
    pub speed_goals: bool,
    /// Instead: only the full body where the force is continuous (section data): landing
    /// error against cost for rigid tolerances, Rapier steps and blade element layouts,
    /// on one core.
    #[arg(long, conflicts_with = "speed_goals")]
    pub full_body_levers: bool,
    /// With --speed-goals or --full-body-levers: the launch the full body's study flies
    /// (default: Hess's θ = 90°, ψ = −20° case).
    #[arg(long, requires = "full_body_study")]
    pub launch: Option<PathBuf>,
    /// Instead: only the packed kernel timed, on each path this CPU has, and which one
    /// flights use.
    #[arg(long, conflicts_with_all = ["speed_goals", "full_body_levers"])]
    pub kernel_only: bool,
    /// Instead: `fly --model smoothed` timed as whole processes, cold (empty table
    /// cache) and warm, for every boomerang in FILE's folder.
    #[arg(long, conflicts_with_all = ["speed_goals", "full_body_levers", "kernel_only"])]
    pub whole_process: bool,
    /// Instead: only FILE's default smoothed flight against the SciPy peer (also the
    /// end of --whole-process): solver times and how far apart the two flights end.
    #[arg(long, conflicts_with_all = ["speed_goals", "full_body_levers", "kernel_only", "whole_process"])]
    pub scipy_peer: bool,
    /// The Python (with numpy and scipy) that runs the SciPy peer
    /// (validation/peers/smoothed_scipy.py).
    #[arg(long, default_value = "python3")]
    pub peer_python: PathBuf,
}
