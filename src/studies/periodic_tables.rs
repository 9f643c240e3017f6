//! Hess's tables averaged over the real body's periodic motion (the corrected smoothed
//! theory, `smoothed-periodic`).
//!
//! Hess averages the blade loads over one revolution of an ideal top spinning steadily
//! about its axis. A flat body with I1 ≠ I2 does not spin so: at a held flight condition
//! its angular velocity settles on a periodic motion (the stability analysis's,
//! `stability::analyse`, the hold about the angular momentum L) whose wobble changes what
//! the blades meet. These tables hold, at each (Ω, α) of the ordinary mesh, the loads
//! averaged over that periodic motion in the frame where they are steady (ζ along L, ξ the
//! air's in-plane direction): the same coefficients F0 = F/(ρ v² a²), T0 = T/(ρ v² a³).
//!
//! The held motion turns L at the rate its own mean torque gives, the air carried with it,
//! as Hess's equations turn the axis (ζ̇ = T⊥/(I3 ω), the same g = ρ v a⁴/(I3 ω) at the
//! same Ω): the frame rates are in the averages already, at the self-consistent precession
//! that `smoothed-rates` solves from its rate derivatives, so these tables carry none.
//! Dimensionless in Ω and α as Hess's are (torque over gyroscopic stiffness is ρ a⁵ C/(I Ω²),
//! free of v), they are built at the tables' Reynolds speed and at one air density (part of
//! the key). Where no periodic motion is found the point is missing with the solve's
//! reason; its values are the ordinary tables' (fillers for the splines) and a flight
//! entering a cell with it stops there (`AeroTables::missing_at`).

use crate::body::equations::{Environment, RigidBoomerang};
use crate::error::{Error, SimError};
use crate::flight::launch::Launch;
use crate::model::settings::AeroSettings;
use crate::models::{Compiled, Model, ModelConfig};
use crate::smoothed::phase_average::Coeffs;
use crate::smoothed::tables::AeroTables;
use crate::studies::stability::{self, Condition, Floquet, Hold};

/// The hold the tables are built under: speed and incidence relative to L.
pub const HOLD: Hold = Hold::AngularMomentum;

/// What the solve found at one mesh point.
#[derive(Debug, Clone)]
pub struct PeriodicPoint {
    pub alpha_rad: f64,
    pub reduced_spin: f64,
    /// The averaged coefficients; `None` where no periodic motion was found.
    pub coeffs: Option<Coeffs>,
    /// Why there is none.
    pub reason: Option<String>,
    /// The forced wobble (largest angle between the 3-axis and L, deg) and the largest
    /// counted mode's growth per revolution (NaN where none was found).
    pub wobble_deg: f64,
    pub growth_per_rev: f64,
    pub periodic_residual: f64,
    /// Right-hand sides of the held equations (and wrenches) evaluated here, counted.
    pub rhs_evaluations: usize,
}

/// The periodic motion and its averaged loads at one condition (Newton from `guess`).
fn point(
    b: &RigidBoomerang,
    env: &Environment,
    c: &Condition,
    hold: Hold,
    guess: Option<&Floquet>,
) -> (PeriodicPoint, Option<Floquet>) {
    let mut out = PeriodicPoint {
        alpha_rad: c.alpha_rad,
        reduced_spin: c.reduced_spin,
        coeffs: None,
        reason: None,
        wobble_deg: f64::NAN,
        growth_per_rev: f64::NAN,
        periodic_residual: f64::NAN,
        rhs_evaluations: 0,
    };
    if crate::interrupt::requested() {
        out.reason = Some("a stop was requested (Ctrl-C)".into());
        return (out, None);
    }
    match stability::analyse_from(b, env, c, hold, guess) {
        Ok(f) => {
            let mean = stability::periodic_mean_coefficients_counted(b, env, &f);
            out.coeffs = mean.map(|(c, _)| c);
            out.rhs_evaluations = f.rhs_evaluations + mean.map_or(0, |(_, n)| n);
            out.wobble_deg = f.periodic_wobble_deg;
            out.growth_per_rev = f.max_growth_per_rev();
            out.periodic_residual = f.periodic_residual;
            (out, Some(f))
        }
        Err(e) => {
            out.reason = Some(e.to_string());
            out.rhs_evaluations = e.rhs_evaluations;
            (out, None)
        }
    }
}

/// The periodic-motion averages of `rigid` on the mesh of `ordinary` in `env` (the held
/// air; its density is the tables'): α rows in parallel, each row from the largest Ω down,
/// every solve warm-started from the last one found. Row-major as the tables (α outer).
pub fn survey(
    rigid: &RigidBoomerang,
    env: &Environment,
    ordinary: &AeroTables,
) -> Vec<PeriodicPoint> {
    survey_under(rigid, env, ordinary, HOLD)
}

/// [`survey`] under `hold` (the tables' is [`HOLD`]; the body-axis hold is the frame-rate
/// theory's, which tests compare with).
pub fn survey_under(
    rigid: &RigidBoomerang,
    env: &Environment,
    ordinary: &AeroTables,
    hold: Hold,
) -> Vec<PeriodicPoint> {
    use rayon::prelude::*;
    let rows: Vec<Vec<PeriodicPoint>> = ordinary
        .alpha_rad
        .par_iter()
        .map(|&alpha_rad| {
            let mut guess: Option<Floquet> = None;
            let mut row: Vec<PeriodicPoint> = ordinary
                .reduced_spin
                .iter()
                .rev()
                .map(|&reduced_spin| {
                    let c = Condition {
                        speed_m_s: crate::TABLE_REYNOLDS_SPEED_M_S,
                        alpha_rad,
                        reduced_spin,
                    };
                    let (p, f) = point(rigid, env, &c, hold, guess.as_ref());
                    if f.is_some() {
                        guess = f;
                    }
                    p
                })
                .collect();
            row.reverse();
            row
        })
        .collect();
    rows.into_iter().flatten().collect()
}

/// Tables from a survey on `ordinary`'s mesh: the averaged values where found, the ordinary
/// ones as fillers (flagged missing) where not; the ordinary tables' settings and inflow
/// ratios; no rate derivatives (the frame rates are in the averages).
pub fn tables_from(ordinary: &AeroTables, points: &[PeriodicPoint]) -> AeroTables {
    let values = points
        .iter()
        .zip(&ordinary.values)
        .map(|(p, o)| p.coeffs.unwrap_or(*o))
        .collect();
    let mut t = AeroTables::new(
        ordinary.alpha_rad.clone(),
        ordinary.reduced_spin.clone(),
        values,
    );
    t.settings = ordinary.settings;
    t.inflow = ordinary.inflow.clone();
    if points.iter().any(|p| p.coeffs.is_none()) {
        t.missing = points.iter().map(|p| p.reason.clone()).collect();
    }
    t
}

/// The held air of the tables: `c`'s held environment (its tables' balance with
/// `pitt-peters-averaged`) at `density_kg_m3`.
pub fn held_air(
    c: &Compiled,
    settings: &AeroSettings,
    density_kg_m3: f64,
) -> Result<Environment, SimError> {
    let mut env = stability::held_environment_of(c, *settings)?;
    env.density_kg_m3 = density_kg_m3;
    Ok(env)
}

/// Everything the periodic tables are made from beyond the ordinary tables' key.
fn cache_key(c: &Compiled, settings: &AeroSettings, density_kg_m3: f64) -> String {
    let (alpha, spin) = crate::smoothed::tables::default_mesh_nodes();
    let r = &c.rigid;
    format!(
        "{}periodic hold {HOLD} steps {} speed_m_s {:?} density_kg_m3 {density_kg_m3:?} mass_kg {:?} inertia_kg_m2 {:?} rigid_aero {:?}\n",
        crate::smoothed::cache::key(&c.boomerang, settings, &alpha, &spin),
        stability::STEPS_PER_REVOLUTION,
        crate::TABLE_REYNOLDS_SPEED_M_S,
        r.mass_kg,
        r.inertia_kg_m2,
        r.aero,
    )
}

/// The default-mesh periodic tables of `c` under `settings` at `density_kg_m3`, built
/// (no cache; `bench` times this).
pub fn build(
    c: &Compiled,
    settings: &AeroSettings,
    density_kg_m3: f64,
) -> Result<AeroTables, SimError> {
    build_counted(c, settings, density_kg_m3).map(|(t, _)| t)
}

/// [`build`] and the right-hand sides of the held equations its periodic solves evaluated
/// (the ordinary tables' build not included), counted.
pub fn build_counted(
    c: &Compiled,
    settings: &AeroSettings,
    density_kg_m3: f64,
) -> Result<(AeroTables, usize), SimError> {
    let ordinary = c.tables(settings)?;
    let env = held_air(c, settings, density_kg_m3)?;
    let points = survey(&c.rigid, &env, &ordinary);
    let evaluations = points.iter().map(|p| p.rhs_evaluations).sum();
    let mut t = tables_from(&ordinary, &points);
    // Points skipped on a stop request are not missing: nothing of this build is kept.
    crate::interrupt::check(0.0)?;
    // Stamped with the settings the periodic motion was solved in (the ordinary tables
    // carry the quasi-steady balance's name for the revolution-averaged one), as the
    // cache stamps what it reads back.
    t.settings = *settings;
    Ok((t, evaluations))
}

/// The default-mesh periodic tables of `c` under `settings` at `density_kg_m3`: from the
/// table cache when it holds them (keyed on everything they are made from), else built
/// (and stored when there is a cache).
pub fn default_mesh(
    c: &Compiled,
    settings: &AeroSettings,
    density_kg_m3: f64,
) -> Result<AeroTables, SimError> {
    let key = cache_key(c, settings, density_kg_m3);
    let (alpha, spin) = crate::smoothed::tables::default_mesh_nodes();
    let dir = crate::smoothed::cache::dir();
    if let Some(t) = dir
        .as_deref()
        .and_then(|d| crate::smoothed::cache::load(d, &key, &alpha, &spin, settings))
    {
        return Ok(t);
    }
    let t = build(c, settings, density_kg_m3)?;
    if let Some(d) = dir {
        // A cache that cannot be written only costs the next run the build again.
        let _ = crate::smoothed::cache::store(&d, &key, &t);
    }
    Ok(t)
}

/// `cfg` ready to fly `launch`: for `smoothed-periodic` without tables, the default-mesh
/// periodic tables at the launch's air density and the flight's settings added (built
/// once per boomerang, setting and density, then kept in `c`) (in a
/// vacuum or without aerodynamics, the ordinary tables: no loads to average). Other
/// models: `cfg` as it is.
pub fn prepare(c: &Compiled, launch: &Launch, cfg: &ModelConfig) -> Result<ModelConfig, Error> {
    let mut cfg = cfg.clone();
    if cfg.model != Model::SmoothedPeriodic || cfg.tables.is_some() {
        return Ok(cfg);
    }
    let settings = cfg.flight_settings(&c.boomerang, launch);
    let tables = if cfg.aero && launch.density_kg_m3 > 0.0 {
        c.kept_tables(&settings, launch.density_kg_m3, || {
            default_mesh(c, &settings, launch.density_kg_m3)
        })?
    } else {
        c.tables(&settings)?
    };
    cfg.tables = Some(tables);
    Ok(cfg)
}

/// [`models::fly`](crate::models::fly) after [`prepare`]: any model, `smoothed-periodic`
/// on its periodic-motion tables (built, or read from the cache).
pub fn fly(
    c: &Compiled,
    launch: &Launch,
    cfg: &ModelConfig,
) -> Result<crate::flight::record::Flight, Error> {
    crate::models::fly(c, launch, &prepare(c, launch, cfg)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::record::{StopReason, TheoryLimit};
    use crate::model::settings::InflowModel;
    use crate::smoothed::hess::precession_rates;
    use crate::Boomerang;
    use std::sync::Arc;

    fn load(name: &str) -> Boomerang {
        Boomerang::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("boomerangs/{name}")),
        )
        .unwrap()
    }

    /// The largest difference between two coefficient sets over the largest coefficient.
    fn relative(a: &Coeffs, b: &Coeffs) -> f64 {
        let size = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
            / size
    }

    /// A small mesh (Ω 1, 2; α 0, 10°) of Hess's tables of `b`, no inflow.
    fn small_mesh(b: &Boomerang) -> AeroTables {
        AeroTables::compute(b, &[0.0, 10f64.to_radians()], &[1.0, 2.0])
    }

    /// Hess's coefficients with the frame rates solved in (`smoothed-rates`'s) for a body
    /// of spin moment `i3_kg_m2` at sea level, at every mesh point of `rated`.
    fn with_frame_rates(rated: &AeroTables, i3_kg_m2: f64, radius_m: f64) -> Vec<Coeffs> {
        let mut out = Vec::new();
        for &alpha in &rated.alpha_rad {
            for &reduced in &rated.reduced_spin {
                let c = rated.eval(reduced, alpha);
                let [dp, dq] = rated.eval_rate_derivatives(reduced, alpha);
                // g = ρ v a⁴/(I3 ω) = ρ a⁵/(I3 Ω): free of the speed.
                let g = crate::RHO_AIR_KG_M3 * radius_m.powi(5) / (i3_kg_m2 * reduced);
                let x = precession_rates(&c, &dp, &dq, g);
                out.push([0, 1, 2, 3, 4, 5].map(|k| c[k] + dp[k] * x[0] + dq[k] * x[1]));
            }
        }
        out
    }

    /// The largest relative difference of the periodic tables of `b` (moments × `stiffness`)
    /// from Hess's and from the frame-rate tables over the small mesh.
    fn differences(b: &Boomerang, stiffness: f64) -> (f64, f64) {
        let mut rigid = RigidBoomerang::new(b);
        rigid.inertia_kg_m2 *= stiffness;
        let hess = small_mesh(b);
        let env = stability::held_environment(AeroSettings::PLAIN);
        let points = survey(&rigid, &env, &hess);
        let rated = hess.clone().with_rate_derivatives(b).unwrap();
        let rates = with_frame_rates(&rated, rigid.inertia_kg_m2.z, b.radius_m);
        let (mut vs_hess, mut vs_rated) = (0.0_f64, 0.0_f64);
        for ((p, h), r) in points.iter().zip(&hess.values).zip(&rates) {
            let c = p.coeffs.expect("a periodic motion at every point");
            vs_hess = vs_hess.max(relative(&c, h));
            vs_rated = vs_rated.max(relative(&c, r));
        }
        (vs_hess, vs_rated)
    }

    /// A symmetric top (I1 = I2, spin moment `i3_kg_m2`) in steady precession at incidence
    /// `alpha_b_rad` to its axis, no inflow: the frame rates x = (p̂, q̂) its own mean torque
    /// gives and Hess's coefficients at them, in the axis's frame. For I1 = I2 the balance
    /// is exact: L = I1 ω⊥ + I3 ω3 e3 is steady in the frame turning at ω⊥, so
    /// T⊥ = ω⊥ × L = I3 ω3 ω⊥ × e3 (the relation `precession_rates` solves, linearised
    /// about each iterate here). A second route to the periodic tables, by the phase average.
    fn steady_top(
        b: &Boomerang,
        i3_kg_m2: f64,
        alpha_b_rad: f64,
        reduced: f64,
    ) -> ([f64; 2], Coeffs) {
        use crate::smoothed::phase_average::{Balanced, MeshPoint, Quadrature, Rotor};
        let rotor = Rotor::of(b);
        let at = MeshPoint {
            reduced_spin: reduced,
            alpha_rad: alpha_b_rad,
        };
        let balanced = |rate_hat| Balanced {
            quadrature: Quadrature::for_profiles(&b.aero.profiles),
            settings: AeroSettings::PLAIN,
            rate_hat,
        };
        let g = crate::RHO_AIR_KG_M3 * b.radius_m.powi(5) / (i3_kg_m2 * reduced);
        let mut x = [0.0; 2];
        for _ in 0..30 {
            let c = balanced(x).at(&rotor, at).unwrap().0;
            let [dp, dq] = balanced(x).rate_derivatives(&rotor, at).unwrap();
            let about_zero = [0, 1, 2, 3, 4, 5].map(|k| c[k] - dp[k] * x[0] - dq[k] * x[1]);
            let next = precession_rates(&about_zero, &dp, &dq, g);
            let step = (next[0] - x[0]).hypot(next[1] - x[1]);
            x = next;
            if step < 1e-14 {
                break;
            }
        }
        (x, balanced(x).at(&rotor, at).unwrap().0)
    }

    /// The same top held at incidence `alpha_l_rad` to its angular momentum (tilted from
    /// the axis by (I1/I3) x/Ω) and its coefficients in L's frame (ζ along L, ξ the air's
    /// direction in L's plane), as the periodic tables hold them.
    fn top_about_l(
        b: &Boomerang,
        inertia: &nalgebra::Vector3<f64>,
        alpha_l_rad: f64,
        reduced: f64,
    ) -> Coeffs {
        use nalgebra::Vector3;
        let mut alpha_b = alpha_l_rad;
        for _ in 0..30 {
            let (x, c) = steady_top(b, inertia.z, alpha_b, reduced);
            let zeta =
                Vector3::new(inertia.x * x[0], inertia.y * x[1], inertia.z * reduced).normalize();
            // The body moves along −(ξ cos α + ζ sin α) v in either frame.
            let air = Vector3::new(alpha_b.cos(), 0.0, alpha_b.sin());
            let alpha_now = air.dot(&zeta).asin();
            if (alpha_now - alpha_l_rad).abs() < 1e-13 {
                let xi = (air - zeta * air.dot(&zeta)).normalize();
                let frame = [xi, zeta.cross(&xi), zeta];
                let force = Vector3::new(c[0], c[1], c[2]);
                let torque = Vector3::new(c[3], c[4], c[5]);
                return [0, 1, 2, 3, 4, 5].map(|k| {
                    if k < 3 {
                        force.dot(&frame[k])
                    } else {
                        torque.dot(&frame[k - 3])
                    }
                });
            }
            alpha_b += alpha_l_rad - alpha_now;
        }
        panic!("no body-axis incidence gives {alpha_l_rad} rad to L");
    }

    /// In the stiff limit (moments × 1000, × 10 000) the wobble and the frame rates vanish
    /// and the tables tend to Hess's, the difference falling as 1/moments: measured, for
    /// hess-6402 3.7e-2 and 3.9e-3, for tri-blade 5.1e-5 and 5.1e-6 (its floor, 4e-6 at
    /// × 100 000, is the two averages' quadratures).
    #[test]
    fn in_the_stiff_limit_the_tables_tend_to_hess() {
        for name in ["hess-6402.toml", "tri-blade.toml"] {
            let b = load(name);
            let (thousand, _) = differences(&b, 1e3);
            let (ten_thousand, _) = differences(&b, 1e4);
            println!("{name}: ×1e3 {thousand:.2e}, ×1e4 {ten_thousand:.2e}");
            assert!(ten_thousand < 5e-3, "{name}: {ten_thousand}");
            let ratio = thousand / ten_thousand;
            assert!(
                (5.0..20.0).contains(&ratio),
                "{name}: falls {ratio}× for 10×"
            );
        }
    }

    /// The largest, over the small mesh, of the periodic tables' distance from the steady
    /// top's (under `hold`, each as a fraction of that top's own distance from Hess's, the
    /// frame rates' effect): `rigid` the body flown, `b` its blades.
    fn fraction_from_the_top(b: &Boomerang, rigid: &RigidBoomerang, hold: Hold) -> Vec<f64> {
        let hess = small_mesh(b);
        let env = stability::held_environment(AeroSettings::PLAIN);
        let points = survey_under(rigid, &env, &hess, hold);
        points
            .iter()
            .zip(&hess.values)
            .map(|(p, h)| {
                let (alpha, reduced) = (p.alpha_rad, p.reduced_spin);
                let top = if hold == Hold::BodyAxis {
                    steady_top(b, rigid.inertia_kg_m2.z, alpha, reduced).1
                } else {
                    top_about_l(b, &rigid.inertia_kg_m2, alpha, reduced)
                };
                relative(&p.coeffs.expect("a periodic motion"), &top) / relative(&top, h)
            })
            .collect()
    }

    /// A four-armed body (I1 = I2) is a symmetric top in steady precession: its periodic
    /// tables are the frame-rate tables (the rates solved exactly, and under the tables'
    /// hold turned into L's frame, tilted (I1/I3) x/Ω from the axis) to within 1 % of the
    /// frame rates' effect (measured: at most 0.0096 under the body-axis hold, 0.0063 under
    /// L's; the rest is its 4/rev loads' forced wobble, see the three-armed body). The
    /// frame-rate tables as `smoothed-rates` flies them (linearised, in the axis's frame)
    /// are printed against the top seen from L (measured 0.17–0.81 of the effect). The
    /// two-armed body's wobble is far from its top.
    #[test]
    fn four_arms_give_the_frame_rate_tables() {
        let quad = load("quad-blade.toml");
        let rigid = RigidBoomerang::new(&quad);
        assert!((rigid.inertia_kg_m2.x / rigid.inertia_kg_m2.y - 1.0).abs() < 1e-12);
        for hold in [Hold::BodyAxis, HOLD] {
            let fractions = fraction_from_the_top(&quad, &rigid, hold);
            println!("quad-blade {hold}: {fractions:.4?} of the frame rates' effect");
            assert!(
                fractions.iter().all(|f| *f < 0.015),
                "{hold}: {fractions:?}"
            );
        }
        let mesh = small_mesh(&quad);
        let rated = mesh.clone().with_rate_derivatives(&quad).unwrap();
        let linear = with_frame_rates(&rated, rigid.inertia_kg_m2.z, quad.radius_m);
        let mut k = 0;
        let mut unturned = Vec::new();
        for &alpha in &mesh.alpha_rad {
            for &reduced in &mesh.reduced_spin {
                let top = top_about_l(&quad, &rigid.inertia_kg_m2, alpha, reduced);
                unturned.push(relative(&linear[k], &top) / relative(&top, &mesh.values[k]));
                k += 1;
            }
        }
        println!("quad-blade, smoothed-rates' tables from the top seen from L: {unturned:.2?} of the effect");
        let hess = load("hess-6402.toml");
        let fractions = fraction_from_the_top(&hess, &RigidBoomerang::new(&hess), HOLD);
        println!("hess-6402: {fractions:.3?} of the frame rates' effect");
        assert!(fractions.iter().any(|f| *f > 0.5), "{fractions:?}");
    }

    /// A three-armed body's periodic tables are not its top's: its loads have a 3/rev part
    /// (almost all from each arm's second harmonic), which forces a wobble near the flat top's
    /// nutation (I3/I1 = 2 per revolution in space), a mean-load change first order in
    /// 1/moments like the frame rates' own (0.36–0.42 of it at Ω = 1, 0.08–0.12 at Ω = 2
    /// on the real body). It is that forced response: with the moments × 10 and I1 = I3/n,
    /// the change times 3/n − 1 (the resonance's distance) is the same for n = 1.5, 2 and
    /// 2.5 within 1 % (measured 0.2043, 0.2042, 0.2036 at α = 0, Ω = 1; n > 2 is no flat body,
    /// only a probe of the resonance).
    #[test]
    fn three_arms_resonate_with_their_three_per_rev_loads() {
        let tri = load("tri-blade.toml");
        let real = fraction_from_the_top(&tri, &RigidBoomerang::new(&tri), HOLD);
        println!("tri-blade: {real:.4?} of the frame rates' effect");
        // Mesh order: (α 0: Ω 1, 2), (α 10°: Ω 1, 2); the advance ratio 1/Ω falls.
        assert!(real[0] > 0.3 && real[2] > 0.3, "{real:?}");
        assert!(
            real[1] < 0.5 * real[0] && real[3] < 0.5 * real[2],
            "{real:?}"
        );
        let mut scaled: Vec<Vec<f64>> = Vec::new();
        for n in [1.5, 2.0, 2.5] {
            let mut rigid = RigidBoomerang::new(&tri);
            rigid.inertia_kg_m2 *= 10.0;
            rigid.inertia_kg_m2.x = rigid.inertia_kg_m2.z / n;
            rigid.inertia_kg_m2.y = rigid.inertia_kg_m2.z / n;
            let f = fraction_from_the_top(&tri, &rigid, Hold::BodyAxis);
            scaled.push(f.iter().map(|f| f * (3.0 / n - 1.0)).collect());
        }
        println!("tri-blade ×10, fraction × (3/n − 1) for n = 1.5, 2, 2.5: {scaled:.4?}");
        for k in 0..4 {
            let spread = scaled.iter().map(|s| s[k] / scaled[1][k] - 1.0);
            assert!(spread.clone().all(|d| d.abs() < 0.03), "{scaled:?}");
        }
    }

    /// Without air the periodic motion is the steady spin and there is nothing to average.
    #[test]
    fn without_air_the_periodic_motion_is_the_steady_spin() {
        let rigid = RigidBoomerang::new(&load("hess-6402.toml"));
        let mut env = stability::held_environment(AeroSettings::PLAIN);
        env.aero = false;
        let c = Condition {
            speed_m_s: crate::TABLE_REYNOLDS_SPEED_M_S,
            alpha_rad: 0.2,
            reduced_spin: 1.5,
        };
        let f = stability::analyse(&rigid, &env, &c, HOLD).unwrap();
        let omega = f.periodic.omega_body_rad_s();
        assert!(omega.xy().norm() < 1e-9 * omega.z.abs(), "{omega}");
        assert!(f.periodic_wobble_deg < 1e-6);
        assert_eq!(
            stability::periodic_mean_coefficients(&rigid, &env, &f),
            Some([0.0; 6])
        );
    }

    fn plain_config() -> ModelConfig {
        let mut cfg = ModelConfig::new(Model::SmoothedPeriodic);
        cfg.inflow = Some(InflowModel::None);
        cfg
    }

    /// `smoothed-periodic` flies hess-6402 on Hess's launch to the ground, on tables with a
    /// periodic motion at every mesh point, and lands elsewhere than `smoothed`.
    #[test]
    fn smoothed_periodic_flies_hess_launch_to_the_ground() {
        let c = Compiled::new(load("hess-6402.toml"));
        let launch = Launch::resolve(
            &crate::flight::launch::hess_default(),
            std::path::Path::new("test"),
        )
        .unwrap();
        let cfg = prepare(&c, &launch, &plain_config()).unwrap();
        assert!(cfg.tables.as_ref().unwrap().missing.is_empty());
        // Built once per setting and air: a second flight's tables are the kept ones.
        let again = prepare(&c, &launch, &plain_config()).unwrap();
        assert!(Arc::ptr_eq(
            cfg.tables.as_ref().unwrap(),
            again.tables.as_ref().unwrap()
        ));
        let f = crate::models::fly(&c, &launch, &cfg).unwrap();
        assert_eq!(f.stop, StopReason::Landed);
        assert_eq!(f.model, "smoothed-periodic");
        let mut hess = plain_config();
        hess.model = Model::Smoothed;
        let h = crate::models::fly(&c, &launch, &hess).unwrap();
        let (a, b) = (f.touchdown().1, h.touchdown().1);
        assert!(f.max_range_m() > 10.0 && (a[0] - b[0]).hypot(a[1] - b[1]) > 0.5);
        // The revolution-averaged inflow is the tables' own balance: its tables are the
        // quasi-steady Pitt–Peters ones, and the model flies on them (it refused them).
        let mut averaged = plain_config();
        averaged.inflow = Some(InflowModel::PittPetersAveraged);
        let f = fly(&c, &launch, &averaged).unwrap();
        assert_eq!(f.stop, StopReason::Landed);
    }

    /// Where the tables have no periodic motion the flight stops with that reason and the
    /// summary names Ω and α; without tables the model is refused.
    #[test]
    fn a_missing_point_ends_the_theory() {
        let c = Compiled::new(load("hess-6402.toml"));
        let launch = Launch::resolve(
            &crate::flight::launch::hess_default(),
            std::path::Path::new("test"),
        )
        .unwrap();
        let mut cfg = plain_config();
        assert!(crate::models::fly(&c, &launch, &cfg).is_err());
        let settings = cfg.flight_settings(&c.boomerang, &launch);
        let mut t = (*c.tables(&settings).unwrap()).clone();
        // Every point missing: the release itself is outside, an error naming why.
        let mut all = t.clone();
        all.missing = vec![Some("none found".into()); t.values.len()];
        cfg.tables = Some(Arc::new(all));
        let err = crate::models::fly(&c, &launch, &cfg)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("no periodic motion") && err.contains("from the release"),
            "{err}"
        );
        // Missing from α = 10° up: the release (α 0) flies, and the flight ends on entering.
        let n_spin = t.reduced_spin.len();
        t.missing = (0..t.values.len())
            .map(|k| (t.alpha_rad[k / n_spin] >= 10f64.to_radians()).then(|| "none found".into()))
            .collect();
        cfg.tables = Some(Arc::new(t));
        let f = crate::models::fly(&c, &launch, &cfg).unwrap();
        assert_eq!(
            f.stop,
            StopReason::LeftTheory(TheoryLimit::NoPeriodicMotion)
        );
        let summary = f.summary();
        assert!(
            summary.contains("no periodic motion") && summary.contains("Ω = "),
            "{summary}"
        );
    }
}
