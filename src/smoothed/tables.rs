//! Hess's dimensionless coefficient tables F0 = F/(ρ v² a²), T0 = T/(ρ v² a³) in the
//! (ξ, η, ζ) frame: the phase average (`phase_average`) at every point of a mesh over
//! reduced spin Ω = |ω| a / v and angle of incidence α, in parallel; their splines and CSV.
//!
//! Edge policy (JSBSim habit): outside the mesh the splines extrapolate linearly (Hess §8).

use crate::aero::inflow::{InflowNotConverged, InflowState};
use crate::error::InputError;
use crate::error::SimError;
use crate::math::spline::DoublyCubicSpline;
use crate::model::settings::{AeroSettings, InflowModel};
use crate::model::Boomerang;
use crate::smoothed::phase_average::{AverageWork, Balanced, Coeffs, MeshPoint, Quadrature, Rotor};
use std::path::Path;

pub const CSV_HEADER: &str = "alpha_deg,reduced_spin,f_xi,f_eta,f_zeta,t_xi,t_eta,t_zeta";
/// Written after `CSV_HEADER` by tables with inflow (ignored when a table is read back).
pub const CSV_INFLOW_COLUMNS: &str = "v0_over_v,vs_over_v,vc_over_v,t_eta_without_inflow";
pub const DEFAULT_ALPHA_DEG: [f64; 8] = [-5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0];
pub const DEFAULT_REDUCED_SPIN: [f64; 6] = [0.5, 1.0, 1.5, 2.0, 3.0, 4.0];

/// `f` at every mesh point (α outer, Ω inner): the α rows spread over rayon's pool, each
/// row's points in order on one thread with the quasi-steady balances warm-started from
/// the previous point's (`inflow::WarmScope`; a warm start that fails is retried cold, and
/// the balance is the same to its tolerance). Collected in order; the first failure ends
/// its row and the result (bounded time).
fn over_mesh<T: Send>(
    alpha_rad: &[f64],
    reduced_spin: &[f64],
    f: impl Fn(f64, f64) -> Result<T, SimError> + Sync,
) -> Result<Vec<T>, SimError> {
    use rayon::prelude::*;
    let rows: Vec<Vec<T>> = alpha_rad
        .par_iter()
        .map(|&a| {
            let _warm = crate::aero::inflow::WarmScope::open();
            reduced_spin
                .iter()
                .map(|&s| {
                    crate::interrupt::check(0.0)?;
                    f(a, s)
                })
                .collect()
        })
        .collect::<Result<_, _>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// The error of a mesh point whose inflow balance failed, naming the boomerang's section
/// data files when it has any (their loads may be what no balance carries).
fn balance_failure(
    b: &Boomerang,
    settings: &AeroSettings,
    e: &InflowNotConverged,
    what: &str,
    alpha_rad: f64,
    reduced_spin: f64,
) -> SimError {
    let files = if b.inputs.is_empty() {
        String::new()
    } else {
        format!(
            "; the section data of {} may give loads no momentum balance carries (try `inflow` none to see them)",
            b.inputs
                .iter()
                .map(|i| i.path.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    SimError::Inflow {
        at: format!(
            "{what} at α = {}°, Ω = {reduced_spin}",
            (alpha_rad.to_degrees() * 1e9).round() / 1e9
        ),
        what: format!(
            "{} after {} iterations (residual {:e} m²/s² at v = 1 m/s){files}",
            settings.inflow, e.iterations, e.residual_m2_s2
        ),
    }
}

/// The balanced average of the tables: the default quadrature for `b`'s profiles, no frame
/// rates.
fn balanced(b: &Boomerang, settings: AeroSettings) -> Balanced<'static> {
    Balanced {
        quadrature: Quadrature::for_profiles(&b.aero.profiles),
        settings,
        rate_hat: [0.0; 2],
    }
}

/// The mesh point at α (rad) and reduced spin.
fn mesh_point(alpha_rad: f64, reduced_spin: f64) -> MeshPoint {
    MeshPoint {
        reduced_spin,
        alpha_rad,
    }
}

/// The default mesh: (α in radians, reduced spin).
pub fn default_mesh_nodes() -> (Vec<f64>, Vec<f64>) {
    let a = DEFAULT_ALPHA_DEG.iter().map(|d| d.to_radians()).collect();
    (a, DEFAULT_REDUCED_SPIN.to_vec())
}

/// The reduced spins Ω = ωa/v an analysis at frozen conditions takes (`trim`,
/// `stability`): thrown boomerangs fly at about 0.5–2 and Hess's tables span 0.5–4; below
/// 0.05 a revolution lasts longer than the flight conditions hold (measured on hess-6402:
/// the Floquet multipliers underflow at Ω = 0.01, "growth −inf %"), and at 1e300 the
/// trims were NaN.
pub const REDUCED_SPIN_RANGE: (f64, f64) = (0.05, 10.0);
/// The most values of one axis of a table an analysis computes (`tables`), and of its mesh
/// points in all: each point is a phase average with its inflow balance (1000 points of
/// hess-6402 with the default inflow took 3.0 s on two loaded cores, 40 × 25 `tables`), so
/// the bound keeps a table within a minute; 100,000 angles used to run for many minutes.
pub const MAX_AXIS_VALUES: usize = 200;
pub const MAX_MESH_POINTS: usize = 10_000;

/// A rectangular table of the six coefficients over (α, Ω), with its splines.
#[derive(Debug, Clone)]
pub struct AeroTables {
    pub alpha_rad: Vec<f64>,
    pub reduced_spin: Vec<f64>,
    /// values[i * n_spin + j] = coefficients at (alpha[i], spin[j]).
    pub values: Vec<Coeffs>,
    /// What the values were averaged with (PLAIN for tables read from a file).
    pub settings: AeroSettings,
    /// The quasi-steady inflow at each mesh point, as ratios to v (zero without inflow).
    pub inflow: Vec<InflowState>,
    splines: Vec<DoublyCubicSpline>,
    /// ∂C/∂p̂, ∂C/∂q̂ at each mesh point, when the frame rates are kept (`smoothed-rates`,
    /// `averaged-top`).
    pub rate_derivatives: Option<RateDerivatives>,
    /// Splines of `inflow`'s three ratios, built on first use (`inflow_at`).
    inflow_splines: std::sync::OnceLock<Vec<DoublyCubicSpline>>,
    /// Mesh points whose values do not exist, with the reason (empty: every point has its
    /// values). Tables averaged over the real body's periodic motion have none where no
    /// periodic motion exists; their values there are fillers for the splines, and a
    /// flight entering a mesh cell with such a corner stops (`missing_at`).
    pub missing: Vec<Option<String>>,
}

impl crate::aero::inflow::AveragedInflow for AeroTables {
    fn ratios_at(&self, reduced_spin: f64, alpha_rad: f64) -> InflowState {
        self.inflow_at(reduced_spin, alpha_rad)
    }
}

/// The derivatives of the six coefficients with respect to the dimensionless frame rates
/// p̂ = ω_ξ a/v and q̂ = ω_η a/v, on the tables' mesh, with their splines.
#[derive(Debug, Clone)]
pub struct RateDerivatives {
    /// values[i * n_spin + j] = [∂C/∂p̂, ∂C/∂q̂] at (alpha[i], spin[j]).
    pub values: Vec<[Coeffs; 2]>,
    splines: Vec<DoublyCubicSpline>,
}

impl AeroTables {
    pub fn new(alpha_rad: Vec<f64>, reduced_spin: Vec<f64>, values: Vec<Coeffs>) -> Self {
        let splines = (0..6)
            .map(|c| {
                let f: Vec<f64> = values.iter().map(|v| v[c]).collect();
                DoublyCubicSpline::new(&alpha_rad, &reduced_spin, &f)
            })
            .collect();
        let inflow = vec![InflowState::default(); values.len()];
        Self {
            alpha_rad,
            reduced_spin,
            values,
            settings: AeroSettings::PLAIN,
            inflow,
            splines,
            rate_derivatives: None,
            inflow_splines: std::sync::OnceLock::new(),
            missing: Vec::new(),
        }
    }

    /// The reason of a missing corner of the mesh cell holding (Ω, α) (the edge cell
    /// beyond the mesh), if any: where these tables have no values. Allocation-free.
    pub fn missing_at(&self, reduced_spin: f64, alpha_rad: f64) -> Option<&str> {
        if self.missing.is_empty() {
            return None;
        }
        let cell = |nodes: &[f64], x: f64| {
            let k = nodes.partition_point(|n| *n <= x);
            k.clamp(1, nodes.len() - 1) - 1
        };
        let (i, j) = (
            cell(&self.alpha_rad, alpha_rad),
            cell(&self.reduced_spin, reduced_spin),
        );
        let n = self.reduced_spin.len();
        [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
            .iter()
            .find_map(|&(a, s)| self.missing.get(a * n + s)?.as_deref())
    }

    /// The balanced inflow at (Ω, α) as ratios to v (v0, vs, vc over v), Hess's doubly
    /// cubic spline through the mesh's balances (linear beyond it, as the coefficients):
    /// what the full body's `pitt-peters-averaged` inflow reads. Allocation-free after the
    /// first call.
    #[inline]
    pub fn inflow_at(&self, reduced_spin: f64, alpha_rad: f64) -> InflowState {
        let s = self.inflow_splines.get_or_init(|| {
            (0..3)
                .map(|c| {
                    let f: Vec<f64> = self.inflow.iter().map(|v| v.to_array()[c]).collect();
                    DoublyCubicSpline::new(&self.alpha_rad, &self.reduced_spin, &f)
                })
                .collect()
        });
        InflowState::from_array([0, 1, 2].map(|c| s[c].eval(alpha_rad, reduced_spin)))
    }

    /// These tables with the rate derivatives of `b` under the same settings added.
    pub fn with_rate_derivatives(mut self, b: &Boomerang) -> Result<Self, SimError> {
        let settings = self.settings;
        let values = over_mesh(&self.alpha_rad, &self.reduced_spin, |a, s| {
            balanced(b, settings)
                .rate_derivatives(&Rotor::of(b), mesh_point(a, s))
                .map_err(|e| balance_failure(b, &settings, &e, "in the rate derivatives", a, s))
        })?;
        let splines = (0..12)
            .map(|c| {
                let f: Vec<f64> = values.iter().map(|v| v[c / 6][c % 6]).collect();
                DoublyCubicSpline::new(&self.alpha_rad, &self.reduced_spin, &f)
            })
            .collect();
        self.rate_derivatives = Some(RateDerivatives { values, splines });
        Ok(self)
    }

    /// [∂C/∂p̂, ∂C/∂q̂] at (Ω, α); zeros without rate derivatives. Allocation-free.
    #[inline]
    pub fn eval_rate_derivatives(&self, reduced_spin: f64, alpha_rad: f64) -> [Coeffs; 2] {
        let mut out = [[0.0; 6]; 2];
        if let Some(r) = &self.rate_derivatives {
            for (c, s) in r.splines.iter().enumerate() {
                out[c / 6][c % 6] = s.eval(alpha_rad, reduced_spin);
            }
        }
        out
    }

    /// Phase-averaged tables of a boomerang on the given mesh, without inflow.
    pub fn compute(b: &Boomerang, alpha_rad: &[f64], reduced_spin: &[f64]) -> Self {
        Self::compute_with(b, alpha_rad, reduced_spin, &AeroSettings::PLAIN)
            .expect("no inflow balance to fail without inflow")
    }

    /// Phase-averaged tables with the inflow of `settings` solved at each mesh point.
    pub fn compute_with(
        b: &Boomerang,
        alpha_rad: &[f64],
        reduced_spin: &[f64],
        settings: &AeroSettings,
    ) -> Result<Self, SimError> {
        Self::compute_counted(b, alpha_rad, reduced_spin, settings).map(|(t, _)| t)
    }

    /// What [`AeroTables::compute_with`] costs on this mesh, counted (the same balances in
    /// the same order, so the same warm starts), for `boomerang bench`.
    pub fn work_with(
        b: &Boomerang,
        alpha_rad: &[f64],
        reduced_spin: &[f64],
        settings: &AeroSettings,
    ) -> Result<AverageWork, SimError> {
        Self::compute_counted(b, alpha_rad, reduced_spin, settings).map(|(_, w)| w)
    }

    /// [`AeroTables::compute_with`] and its work, summed over the mesh.
    fn compute_counted(
        b: &Boomerang,
        alpha_rad: &[f64],
        reduced_spin: &[f64],
        settings: &AeroSettings,
    ) -> Result<(Self, AverageWork), SimError> {
        let results = over_mesh(alpha_rad, reduced_spin, |a, s| {
            balanced(b, *settings)
                .at_counted(&Rotor::of(b), mesh_point(a, s))
                .map_err(|e| balance_failure(b, settings, &e, "in the tables", a, s))
        })?;
        let mut work = AverageWork::default();
        let mut values = Vec::with_capacity(results.len());
        let mut inflow = Vec::with_capacity(results.len());
        for ((c, state), w) in results {
            values.push(c);
            inflow.push(state);
            work += w;
        }
        let mut t = Self::new(alpha_rad.to_vec(), reduced_spin.to_vec(), values);
        t.settings = *settings;
        t.inflow = inflow;
        Ok((t, work))
    }

    pub fn default_mesh(b: &Boomerang) -> Self {
        let (a, spin) = default_mesh_nodes();
        Self::compute(b, &a, &spin)
    }

    /// The default mesh with the inflow and load point of `settings`.
    pub fn default_mesh_with(b: &Boomerang, settings: &AeroSettings) -> Result<Self, SimError> {
        let (a, spin) = default_mesh_nodes();
        Self::compute_with(b, &a, &spin, settings)
    }

    /// Interpolated F0, T0 at (Ω, α). Allocation-free.
    #[inline]
    pub fn eval(&self, reduced_spin: f64, alpha_rad: f64) -> Coeffs {
        let mut out = [0.0; 6];
        for (o, s) in out.iter_mut().zip(&self.splines) {
            *o = s.eval(alpha_rad, reduced_spin);
        }
        out
    }

    pub fn write_csv(&self, w: impl std::io::Write) -> std::io::Result<()> {
        self.write_csv_beside(w, None)
    }

    /// The table CSV; with inflow, four more columns: the inflow ratios at each point and
    /// T0η of `without` (the same mesh without inflow) for comparison.
    pub fn write_csv_beside(
        &self,
        w: impl std::io::Write,
        without: Option<&AeroTables>,
    ) -> std::io::Result<()> {
        use std::io::Write;
        let mut w = std::io::BufWriter::new(w);
        let extras = self.settings.inflow != InflowModel::None;
        if extras {
            writeln!(w, "{CSV_HEADER},{CSV_INFLOW_COLUMNS}")?;
        } else {
            writeln!(w, "{CSV_HEADER}")?;
        }
        for (i, a) in self.alpha_rad.iter().enumerate() {
            for (j, s) in self.reduced_spin.iter().enumerate() {
                let k = i * self.reduced_spin.len() + j;
                let v = self.values[k];
                write!(
                    w,
                    "{},{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e}",
                    (a.to_degrees() * 1e9).round() / 1e9,
                    s,
                    v[0],
                    v[1],
                    v[2],
                    v[3],
                    v[4],
                    v[5]
                )?;
                if extras {
                    let f = self.inflow[k];
                    let t_eta_plain = without.map(|t| t.values[k][4]).unwrap_or(f64::NAN);
                    write!(
                        w,
                        ",{:.12e},{:.12e},{:.12e},{:.12e}",
                        f.v0_m_s, f.vs_m_s, f.vc_m_s, t_eta_plain
                    )?;
                }
                writeln!(w)?;
            }
        }
        w.flush()
    }

    /// Read a table CSV (the format `boomerang tables` writes): a full rectangular mesh.
    pub fn read_csv(path: &Path) -> Result<Self, InputError> {
        let err = |field: &str, expected: &str, got: String| {
            InputError::field(path, field, expected, got)
        };
        // A bounded regular file: `/dev/zero` or a FIFO given as the tables is refused.
        let text =
            crate::files::read::read_text(path).map_err(|reason| InputError::Unreadable {
                file: path.to_path_buf(),
                reason,
            })?;
        let mut rdr = csv::Reader::from_reader(text.as_bytes());
        let header = rdr
            .headers()
            .map_err(|e| err("header", CSV_HEADER, e.to_string()))?
            .clone();
        let got: Vec<&str> = header.iter().collect();
        let joined = got.join(",");
        let with_inflow = format!("{CSV_HEADER},{CSV_INFLOW_COLUMNS}");
        if joined != CSV_HEADER && joined != with_inflow {
            return Err(err(
                "header",
                &format!("{CSV_HEADER} (optionally followed by ,{CSV_INFLOW_COLUMNS})"),
                joined,
            ));
        }
        let mut rows: Vec<[f64; 8]> = Vec::new();
        for (n, rec) in rdr.records().enumerate() {
            let rec =
                rec.map_err(|e| err(&format!("row {}", n + 2), "8 numbers", e.to_string()))?;
            let mut row = [0.0; 8];
            // Every column the header names is a finite number, the inflow columns too
            // (they are not used, but a table that says it has them must hold them).
            for (k, name) in header.iter().enumerate() {
                let s = rec.get(k).unwrap_or("");
                let x = s
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        err(
                            &format!("row {} column {name}", n + 2),
                            "a finite number",
                            format!("\"{s}\""),
                        )
                    })?;
                if k < 8 {
                    row[k] = x;
                }
            }
            if row[0].abs() >= 90.0 || row[1] <= 0.0 {
                return Err(err(
                    &format!("row {}", n + 2),
                    "alpha_deg with |α| < 90° and reduced_spin > 0",
                    format!("{}, {}", row[0], row[1]),
                ));
            }
            rows.push(row);
        }
        let mut alphas: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let mut spins: Vec<f64> = rows.iter().map(|r| r[1]).collect();
        for v in [&mut alphas, &mut spins] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        if alphas.len() < 2 || spins.len() < 2 || rows.len() != alphas.len() * spins.len() {
            return Err(err(
                "rows",
                "one row for every (alpha_deg, reduced_spin) of a rectangular mesh of at least 2 × 2",
                format!("{} rows for {} angles × {} spins", rows.len(), alphas.len(), spins.len()),
            ));
        }
        let mut values = vec![[f64::NAN; 6]; rows.len()];
        for r in &rows {
            let i = alphas.iter().position(|a| *a == r[0]).unwrap();
            let j = spins.iter().position(|s| *s == r[1]).unwrap();
            values[i * spins.len() + j].copy_from_slice(&r[2..8]);
        }
        if values.iter().any(|v| v[0].is_nan()) {
            return Err(err(
                "rows",
                "each mesh point exactly once",
                "a repeated point".into(),
            ));
        }
        Ok(Self::new(
            alphas.iter().map(|a| a.to_radians()).collect(),
            spins,
            values,
        ))
    }
}
