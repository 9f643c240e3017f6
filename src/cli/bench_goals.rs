//! `boomerang bench --speed-goals`: issue 47's goals as one table, from what `bench` just
//! measured plus what only they need (section-data tables, the rigid tolerance ladder, the
//! SciPy peer). Speeds are judged here and only here, never in tests.

use super::args::LaunchFlags;
use super::bench::{self, median, Figures};
use super::bench_floor::{self, Work};
use super::commands::resolve_launch;
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::smoothed::tables::AeroTables;
use boomerang::Error;
use std::path::Path;

/// One goal's row.
struct Row {
    goal: String,
    measured: String,
    target: String,
    verdict: Verdict,
}

enum Verdict {
    Met,
    /// Measured over target, and why.
    Missed(f64, String),
    NotMeasured(String),
}

/// A goal `measured ≤ target` (or `≥` with `at_least`), in `unit` scaled by `scale`.
fn judged(
    goal: &str,
    measured: f64,
    target: f64,
    at_least: bool,
    unit: (&str, f64),
    why: &str,
) -> Row {
    let (name, scale) = unit;
    let met = if at_least {
        measured >= target
    } else {
        measured <= target
    };
    let ratio = measured / target;
    Row {
        goal: goal.to_string(),
        measured: format!("{} {name}", significant(measured * scale)),
        target: format!(
            "{} {} {name}",
            if at_least { "≥" } else { "≤" },
            significant(target * scale)
        ),
        verdict: if met {
            Verdict::Met
        } else {
            Verdict::Missed(ratio, why.to_string())
        },
    }
}

/// Three significant figures (a ratio of 0.0009 stays readable).
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor().clamp(-10.0, 10.0) as i32).clamp(0, 8) as usize;
    format!("{x:.digits$}")
}

fn not_measured(goal: &str, target: &str, why: String) -> Row {
    Row {
        goal: goal.to_string(),
        measured: "—".to_string(),
        target: target.to_string(),
        verdict: Verdict::NotMeasured(why),
    }
}

/// The goals' table after `bench FILE`'s figures.
pub(super) fn print(file: &Path, f: &Figures, peer_python: &Path) -> Result<(), Error> {
    let dir = file.parent().unwrap_or(Path::new("."));
    let mut rows = vec![match f.kernel.avx_s {
        Some(s) => judged(
            "kernel per element, AVX path",
            f.kernel.ns_per_element(s),
            12.0,
            false,
            ("ns", 1.0),
            "atan2's divisions and the lane selects per element",
        ),
        None => not_measured(
            "kernel per element, AVX path",
            "≤ 12.0 ns",
            "this CPU has no AVX".into(),
        ),
    }];
    for (name, goal_s) in [("hess-6402", 20e-3), ("naca4410-xfoil", 150e-3)] {
        let path = dir.join(format!("{name}.toml"));
        let one_core_s = if same_file(&path, file) {
            f.tables_one_s
        } else {
            tables_one_core(&path)?
        };
        rows.push(judged(
            &format!("tables with inflow, {name}, one core"),
            one_core_s,
            goal_s,
            false,
            ("ms", 1e3),
            &tables_work(
                &path,
                (one_core_s, goal_s),
                f.kernel.ns_per_element(f.kernel.used_s()),
            )?,
        ));
    }
    for name in ["hess-6402", "naca4410-xfoil"] {
        rows.push(peer_row(
            &dir.join(format!("{name}.toml")),
            name,
            peer_python,
        )?);
    }
    rows.extend(floor_rows(f));
    rows.push(rigid_row(file)?);
    rows.push(periodic_row(&f.floors));
    print_table(&rows);
    Ok(())
}

fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// The default tables (default aerodynamics) built once on one core (s).
fn tables_one_core(path: &Path) -> Result<f64, Error> {
    let c = Compiled::load(path)?;
    let b = &c.boomerang;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::Io(e.to_string()))?;
    one.install(|| {
        let t0 = std::time::Instant::now();
        std::hint::black_box(AeroTables::default_mesh_with(b, &b.aero_defaults)?);
        Ok(t0.elapsed().as_secs_f64())
    })
}

/// What the default tables' build did, counted: its balances' phase averages per mesh
/// point and their kernel evaluations, and the build's time (`one_core_s`) per evaluation
/// against FILE's packed kernel per element in a flight (`flight_kernel_ns`) and against
/// what the goal (`goal_s`) leaves each at this count.
fn tables_work(
    path: &Path,
    (one_core_s, goal_s): (f64, f64),
    flight_kernel_ns: f64,
) -> Result<String, Error> {
    let c = Compiled::load(path)?;
    let b = &c.boomerang;
    let (alpha, spin) = boomerang::smoothed::tables::default_mesh_nodes();
    let w = AeroTables::work_with(b, &alpha, &spin, &b.aero_defaults)?;
    let points = (alpha.len() * spin.len()) as f64;
    let per_average = w.element_nodes as f64 / (w.averages * b.aero.elements.len()) as f64;
    Ok(format!(
        "{:.2} phase averages per mesh point ({:.2} with derivatives, which evaluate twice), {per_average:.0} nodes per element and average: {} kernel evaluations, {:.1} ns each, where the goal leaves {:.1} ns at this count (the packed kernel per element in a flight of the bench's file: {flight_kernel_ns:.1} ns; the tables' own include each node's phase and frame turn, and for section data the section lookup)",
        w.averages as f64 / points,
        w.with_derivatives as f64 / points,
        w.kernel_evaluations,
        1e9 * one_core_s / w.kernel_evaluations as f64,
        1e9 * goal_s / w.kernel_evaluations as f64
    ))
}

/// Cold `fly --model smoothed` against the SciPy peer's solver alone.
fn peer_row(path: &Path, name: &str, python: &Path) -> Result<Row, Error> {
    let goal = format!("cold `fly --model smoothed` whole process against SciPy, {name}");
    Ok(match super::bench_process::peer_ratio(path, python)? {
        Ok(ratio) => judged(
            &goal,
            ratio,
            10.0,
            true,
            ("×", 1.0),
            "the tables are computed in the cold process",
        ),
        Err(why) => not_measured(&goal, "≥ 10.0 ×", format!("no SciPy peer: {why}")),
    })
}

/// Each model against its floor, and `rapier` as the full body's own goal.
fn floor_rows(f: &Figures) -> Vec<Row> {
    let ratio = |w: &Work| w.measured_s / bench_floor::floor_s(w, f.integrator_s);
    // What the floor counts is measured; where a whole right-hand side was timed alone,
    // the rest splits into the equations' own arithmetic and the driver's.
    let unsplit = "the time outside the kernel evaluations, table lookups, integrator arithmetic and Rapier steps the floor counts (not split further for this model)";
    let why = |w: &Work| match w.rhs_cost_s {
        Some(rhs_s) => {
            let floor_s = bench_floor::floor_s(w, f.integrator_s);
            let equations = w.evals as f64 * (rhs_s - w.eval_cost_s).max(0.0) / floor_s;
            format!(
                "a right-hand side alone costs {:.3} µs against its {:.3} µs {}: the equations' own arithmetic around it makes {equations:.2}× the floor, {} the other {:.2}×",
                1e6 * rhs_s,
                1e6 * w.eval_cost_s,
                w.eval_what,
                w.rest_what,
                (ratio(w) - 1.0 - equations).max(0.0)
            )
        }
        None => unsplit.to_string(),
    };
    let mut rows: Vec<Row> = f
        .floors
        .iter()
        .map(|w| {
            judged(
                &format!("{} against its floor", w.label),
                ratio(w),
                bench_floor::GOAL_RATIO,
                false,
                ("×", 1.0),
                &why(w),
            )
        })
        .collect();
    if let Some(w) = f.floors.iter().find(|w| w.label.starts_with("rapier")) {
        rows.push(judged(
            "rapier within its floor (full body)",
            ratio(w),
            bench_floor::GOAL_RATIO,
            false,
            ("×", 1.0),
            &why(w),
        ));
    }
    rows
}

/// `rigid`'s loosest tolerance within 1 mm of its rtol-1e-12 landing, per 10 s of flight,
/// on FILE's default launch, one core.
fn rigid_row(file: &Path) -> Result<Row, Error> {
    let c = Compiled::load(file)?;
    let launch = resolve_launch(None, &LaunchFlags::default())?;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::Io(e.to_string()))?;
    let rigid_at = |rtol: f64| ModelConfig {
        rtol: Some(rtol),
        ..ModelConfig::new(Model::Rigid)
    };
    let timed = |rtol: f64| {
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..3 {
            let t0 = std::time::Instant::now();
            last = Some(one.install(|| models::fly(&c, &launch, &rigid_at(rtol)))?);
            times.push(t0.elapsed().as_secs_f64());
        }
        let f = last.expect("three runs");
        let per10 = median(times) * 10.0 / f.touchdown().0;
        Ok((f, per10))
    };
    let reference = models::fly(&c, &launch, &rigid_at(1e-12))?;
    println!(
        "rigid tolerances on {} (default launch, one core):",
        file.display()
    );
    let goal = "rigid per 10 s of flight within 1 mm";
    Ok(match bench::rigid_tolerances(&timed, &reference)? {
        Some((rtol, per10)) => judged(
            goal,
            per10,
            30e-3,
            false,
            ("ms", 1e3),
            &what_sets_rigid_steps(&c, &launch, (rtol, per10), &reference)?,
        ),
        None => not_measured(
            goal,
            "≤ 30.0 ms",
            "no tolerance tried lands within 1 mm".into(),
        ),
    })
}

/// The smoothed-periodic flight (tables built) against rigid's.
fn periodic_row(floors: &[Work]) -> Row {
    let time_of = |p: &str| {
        floors
            .iter()
            .find(|w| w.label.starts_with(p))
            .map(|w| w.measured_s)
    };
    let goal = "smoothed-periodic flight against rigid's";
    match (time_of("smoothed-periodic"), time_of("rigid")) {
        (Some(p), Some(r)) => judged(
            goal,
            p / r,
            0.1,
            false,
            ("of rigid", 1.0),
            "its flight's evaluations",
        ),
        _ => not_measured(goal, "≤ 0.100 of rigid", "a flight was not timed".into()),
    }
}

fn print_table(rows: &[Row]) {
    println!("speed goals (issue 47): goal | measured | target | verdict");
    for r in rows {
        let verdict = match &r.verdict {
            Verdict::Met => "met".to_string(),
            Verdict::Missed(ratio, why) => {
                format!("missed, {}× the target: {why}", significant(*ratio))
            }
            Verdict::NotMeasured(why) => format!("not measured: {why}"),
        };
        println!("  {} | {} | {} | {verdict}", r.goal, r.measured, r.target);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_keep_three_significant_digits() {
        assert_eq!(significant(13.97), "14.0");
        assert_eq!(significant(0.000_876), "0.000876");
        assert_eq!(significant(481.35), "481");
        assert_eq!(significant(0.0), "0");
    }

    #[test]
    fn an_at_least_goal_is_met_at_or_above_its_target() {
        let row = |m| judged("g", m, 10.0, true, ("×", 1.0), "why").verdict;
        assert!(matches!(row(10.0), Verdict::Met));
        assert!(matches!(row(2.0), Verdict::Missed(r, _) if r == 0.2));
        let row = |m| judged("g", m, 10.0, false, ("×", 1.0), "why").verdict;
        assert!(matches!(row(10.0), Verdict::Met));
        assert!(matches!(row(20.0), Verdict::Missed(r, _) if r == 2.0));
    }
}

/// What sets rigid's steps, measured at `rtol`: the steps cut at flow reversal, its
/// evaluations per second of flight with the file's inflow and without any, and what
/// stepping across the reversals instead costs and misses (against `reference`).
fn what_sets_rigid_steps(
    c: &Compiled,
    launch: &boomerang::flight::launch::Launch,
    (rtol, per10_s): (f64, f64),
    reference: &boomerang::flight::record::Flight,
) -> Result<String, Error> {
    use boomerang::body::reference::{fly_reference_with, REFERENCE_TOLERANCE};
    let config = |inflow| ModelConfig {
        rtol: Some(rtol),
        inflow,
        ..ModelConfig::new(Model::Rigid)
    };
    let per_s = |f: &boomerang::flight::record::Flight, n: u64| n as f64 / f.touchdown().0;
    let with = models::fly(c, launch, &config(None))?;
    let without = models::fly(
        c,
        launch,
        &config(Some(boomerang::model::settings::InflowModel::None)),
    )?;
    let tolerance = boomerang::math::ode::Tolerance {
        rtol,
        atol: rtol,
        ..REFERENCE_TOLERANCE
    };
    let env = config(None).environment(&c.boomerang, launch);
    let across = fly_reference_with(&c.rigid, launch, &env, tolerance, false)?;
    let across_off_m = bench::apart(bench::land(&across), bench::land(reference));
    // Each piece between two cuts takes at least one step of six new evaluations; at
    // this tolerance's measured cost per evaluation that bounds the time from below.
    let per_eval_s = per10_s / (10.0 * per_s(&with, with.rhs_evals_total));
    let least_per10_s = 10.0 * 6.0 * per_s(&with, with.step_cuts) * per_eval_s;
    Ok(format!(
        "DOPRI5's steps at rtol {rtol:e} are cut at {} flow reversals ({:.0} per second of flight), which set their number: {:.0} evaluations per second of flight with the file's inflow, {:.0} without any; one step of six evaluations per piece between cuts would still take {:.1} ms per 10 s at this run's {:.2} µs per evaluation, so no tolerance meets the goal while the steps are cut there; stepping across the reversals takes {:.0} per second but lands {:.1} mm off",
        with.step_cuts,
        per_s(&with, with.step_cuts),
        per_s(&with, with.rhs_evals_total),
        per_s(&without, without.rhs_evals_total),
        1e3 * least_per10_s,
        1e6 * per_eval_s,
        per_s(&across, across.rhs_evals_total),
        1e3 * across_off_m
    ))
}
