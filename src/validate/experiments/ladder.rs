//! Experiment kind `ladder`: the difference between Hess's smoothed model and the full
//! body as a factorial — loads (space-mean / blade elements) × inertia (gyroscopic,
//! I1 = I2, real) × frame rates — over a thrower's ensemble (`boomerang::studies::ladder`).

use super::ladder_corrected::{corrected_theory, Flown};
use crate::validate::harness::{cols, g, Outcome, Params, Runner};
use boomerang::flight::launch::LaunchFile;
use boomerang::model::settings::AeroSettings;
use boomerang::models::Model;
use boomerang::output::plot::Series;
use boomerang::studies::ladder::{
    cell_cost, fly_factorial, Cell, CellCost, DIRECTION_WINDOW_S, FACTORIAL,
};
use boomerang::studies::thrower::{LaunchSpread, Members, Scatter};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// One case: a boomerang, its launch (a file under boomerangs/launches, or Hess's with a
/// spin: 0 keeps his), and an inflow setting.
struct Case {
    boomerang: String,
    launch: String,
    spin_rev_s: f64,
    inflow: String,
}

fn cases(p: &Params) -> Result<Vec<Case>, String> {
    let (b, l, s, i) = (
        p.ss("boomerangs")?,
        p.ss("launches")?,
        p.fs("spin_rev_s")?,
        p.ss("inflows")?,
    );
    if b.len() != s.len() || b.len() != l.len() {
        return Err("params.launches, params.spin_rev_s: one per boomerang".into());
    }
    Ok((0..b.len())
        .flat_map(|k| {
            let (b, l, s) = (b[k].clone(), l[k].clone(), s[k]);
            i.iter().map(move |i| Case {
                boomerang: b.clone(),
                launch: l.clone(),
                spin_rev_s: s,
                inflow: i.clone(),
            })
        })
        .collect())
}

fn settings(r: &Runner, c: &Case) -> Result<AeroSettings, String> {
    crate::validate::harness::settings_named(&*r.boomerang(&c.boomerang)?, &c.inflow)
}

fn label(c: &Case, s: &AeroSettings) -> String {
    let launch = match (c.launch.as_str(), c.spin_rev_s > 0.0) {
        ("hess", false) => "Hess's launch".to_string(),
        ("hess", true) => format!("Hess's launch at {} rev/s", c.spin_rev_s),
        (l, _) => format!("launch {l}"),
    };
    format!("{}, {launch}, inflow {}", c.boomerang, s.inflow)
}

fn launch_of(r: &Runner, c: &Case) -> Result<boomerang::flight::launch::Launch, String> {
    if c.launch == "hess" {
        return r.launch(LaunchFile {
            spin_rev_s: (c.spin_rev_s > 0.0).then_some(c.spin_rev_s),
            ..Default::default()
        });
    }
    let path = r.root.join("boomerangs/launches").join(&c.launch);
    let lf = LaunchFile::load(&path).map_err(|e| e.to_string())?;
    r.launch(lf)
}

/// A case's label as a CSV field: its commas turned to semicolons (the label is
/// "boomerang, launch, inflow").
pub(crate) fn csv_case(label: &str) -> String {
    label.replace(',', ";")
}

/// A case ready to fly: the boomerang, its launch and its aerodynamic settings.
type Run = (
    std::sync::Arc<boomerang::models::Compiled>,
    boomerang::flight::launch::Launch,
    AeroSettings,
);

/// Half a revolution at release: the averaging window of the axis's motion.
fn half_period_s(l: &boomerang::flight::launch::Launch) -> f64 {
    std::f64::consts::PI / l.spin_rad_s
}

pub(crate) fn ladder(r: &Runner, p: &Params, out: &Path, o: &mut Outcome) -> Result<(), String> {
    let cases = cases(p)?;
    let members = p.f("members")? as usize;
    let spread = LaunchSpread::DEFAULT;
    let mut runs = Vec::new();
    for c in &cases {
        runs.push((
            r.boomerang(&c.boomerang)?,
            launch_of(r, c)?,
            settings(r, c)?,
        ));
    }
    let per_case = (FACTORIAL.len() * members) as u64;
    r.pb.inc_length(cases.len() as u64 * per_case);
    let flown: Vec<Result<Vec<Members>, String>> = runs
        .par_iter()
        .map(|(b, l, s)| {
            let x = fly_factorial(b, l, *s, &spread, members).map_err(|e| e.to_string());
            r.pb.inc(per_case);
            x
        })
        .collect();
    let mut csv = String::from("case,cell,model,loads,inertia,frame_rates,members,path_p05_m,path_median_m,path_p95_m,direction_p05_deg,direction_median_deg,direction_p95_deg,landing_median_m,full_body_path_spread_m,full_body_r90_m\n");
    let (mut cost_rows, mut effect_rows, mut series) = (Vec::new(), Vec::new(), Vec::new());
    let (mut names, mut holds, mut effect_values) = (Vec::new(), Vec::new(), Vec::new());
    for ((c, (_, l, s)), cells) in cases.iter().zip(&runs).zip(&flown) {
        let cells = cells
            .as_ref()
            .map_err(|e| format!("{}: {e}", c.boomerang))?;
        let name = label(c, s);
        let full = &cells[FACTORIAL.len() - 1].flights;
        let scatter = Scatter::of(full);
        let costs: Vec<CellCost> = cells
            .iter()
            .map(|m| cell_cost(&m.flights, full, half_period_s(l)))
            .collect();
        let mut row = vec![name.clone()];
        let mut points = Vec::new();
        for (k, (cell, cost)) in FACTORIAL.iter().zip(&costs).enumerate() {
            let (pth, dir) = (cost.path_m, cost.direction_deg);
            write_cell_row(&mut csv, &name, k + 1, cell, cost, &scatter, members);
            if k + 1 < FACTORIAL.len() {
                row.push(format!(
                    "{} m [{}–{}]; {}°",
                    g(pth.median),
                    g(pth.p05),
                    g(pth.p95),
                    g(dir.median)
                ));
            }
            points.push(((k + 1) as f64, pth.median / scatter.path_spread_m));
        }
        row.push(format!(
            "{} m / {} m",
            g(scatter.path_spread_m),
            g(scatter.r90_m)
        ));
        cost_rows.push(row);
        let (row, values) = effects(&name, cells, half_period_s(l));
        effect_rows.push(row);
        effect_values.push(values);
        holds.push(costs[0].path_m.median <= scatter.path_spread_m);
        names.push(name.clone());
        series.push(Series {
            name: name.clone(),
            points,
        });
        record_figures(o, c, s, cells, &costs, &scatter, half_period_s(l));
    }
    o.headlines
        .push(factorial_paragraph(&names, &holds, &effect_values));
    let headline = corrected_section(&cases, &runs, &flown, &spread, members, o);
    o.headlines.push(headline);
    transient(r, &cases, &runs, o)?;
    let mut header = vec!["case".to_string()];
    header.extend(FACTORIAL[..FACTORIAL.len() - 1].iter().map(|c| c.name()));
    header.push("the full body's path spread / 90 % region".into());
    o.tables.push((
        format!("Each cell of the factorial against the full body, member by member over a thrower's ensemble of {members} (default spread): whole-path RMS distance, median [90 % interval]; precession-direction error over the first {DIRECTION_WINDOW_S} s, median"),
        header,
        cost_rows,
    ));
    o.tables.push((
        "The factorial's effects, each the distance between two cells that differ in one factor (median whole-path RMS over the members; precession-direction difference over the first 0.5 s)".into(),
        cols(&["case", "loads (space-mean → blade elements) at I1 = I2", "loads at the real I", "inertia (I1 = I2 → real) under space-mean loads", "inertia under blade elements", "frame rates (averaged top)", "frame rates (averaged body)"]),
        effect_rows,
    ));
    plot_cells(out, members, series, o)?;
    o.csvs.push(("ladder.csv".into(), csv));
    Ok(())
}

/// One cell of one case as a row of ladder.csv.
fn write_cell_row(
    csv: &mut String,
    name: &str,
    number: usize,
    cell: &Cell,
    cost: &CellCost,
    scatter: &Scatter,
    members: usize,
) {
    let (pth, dir) = (cost.path_m, cost.direction_deg);
    let _ = writeln!(
        csv,
        "{},{number},{},{:?},{:?},{},{members},{:.6},{:.6},{:.6},{:.4},{:.4},{:.4},{:.6},{:.6},{:.6}",
        csv_case(name),
        cell.model,
        cell.loads,
        cell.inertia,
        cell.frame_rates,
        pth.p05,
        pth.median,
        pth.p95,
        dir.p05,
        dir.median,
        dir.p95,
        cost.landing_m.median,
        scatter.path_spread_m,
        scatter.r90_m
    );
}

/// The corrected smoothed theory flown on every case, against each case's full body and
/// Hess's cell (`ladder_corrected`); its headline.
fn corrected_section(
    cases: &[Case],
    runs: &[Run],
    flown: &[Result<Vec<Members>, String>],
    spread: &LaunchSpread,
    members: usize,
    o: &mut Outcome,
) -> String {
    let corrected: Vec<Flown> = cases
        .iter()
        .zip(runs)
        .zip(flown)
        .filter_map(|((c, run), cells)| {
            let cells = cells.as_ref().ok()?;
            Some(Flown {
                label: label(c, &run.2),
                run,
                full: &cells[FACTORIAL.len() - 1],
                hess: &cells[0],
            })
        })
        .collect();
    corrected_theory(&corrected, spread, members, o)
}

/// The ladder's figure: each cell's median path distance in the full body's path spread.
fn plot_cells(
    out: &Path,
    members: usize,
    mut series: Vec<Series>,
    o: &mut Outcome,
) -> Result<(), String> {
    series.push(Series {
        name: "1: the full body's own path spread over the thrower's ensemble".into(),
        points: vec![(1.0, 1.0), (8.0, 1.0)],
    });
    boomerang::output::plot::lines(
        &out.join("ladder.svg"),
        "Each cell of the factorial against the full body, in the full body's own path spread",
        &[format!("median over a thrower's ensemble of {members}; 1 = as far from the full body as its own members are from each other")],
        "cell: 1 Hess, 2 + frame rates, 3–4 averaged top (I1 = I2), 5–6 averaged body (real I), 7 blade elements I1 = I2, 8 full body",
        "median RMS path distance from the full body / its path spread",
        &series,
        false,
        true,
    )?;
    o.plots.push(("ladder.svg".into(), "Each cell's median whole-path distance from the full body (log scale) in units of the full body's own path spread over the thrower's ensemble; the full body (cell 8) sits at 0, off the log axis.".into()));
    Ok(())
}

/// One case's effects: the cells paired so that one factor changes; the row and each
/// effect's median path distance (m).
fn effects(name: &str, cells: &[Members], half_period_s: f64) -> (Vec<String>, Vec<f64>) {
    let cell = |m: Model, fr: bool| {
        FACTORIAL
            .iter()
            .position(|c| c.model == m && c.frame_rates == fr)
            .expect("a cell of the factorial")
    };
    let pairs = [
        (
            cell(Model::AveragedTop, true),
            cell(Model::RigidSymmetric, true),
        ),
        (cell(Model::AveragedBody, true), cell(Model::Rigid, true)),
        (
            cell(Model::AveragedTop, true),
            cell(Model::AveragedBody, true),
        ),
        (cell(Model::RigidSymmetric, true), cell(Model::Rigid, true)),
        (
            cell(Model::AveragedTop, false),
            cell(Model::AveragedTop, true),
        ),
        (
            cell(Model::AveragedBody, false),
            cell(Model::AveragedBody, true),
        ),
    ];
    let mut row = vec![name.to_string()];
    let mut medians = Vec::new();
    for (a, b) in pairs {
        let c = cell_cost(&cells[a].flights, &cells[b].flights, half_period_s);
        row.push(format!(
            "{} m; {}°",
            g(c.path_m.median),
            g(c.direction_deg.median)
        ));
        medians.push(c.path_m.median);
    }
    (row, medians)
}

/// The paragraph over every case: where Hess holds against the thrower's ensemble and
/// which factor costs most (medians over the cases).
fn factorial_paragraph(names: &[String], holds: &[bool], effects: &[Vec<f64>]) -> String {
    let med =
        |k: usize| boomerang::studies::divergence::median(effects.iter().map(|e| e[k]).collect());
    let held: Vec<&str> = names
        .iter()
        .zip(holds)
        .filter(|(_, h)| **h)
        .map(|(n, _)| n.as_str())
        .collect();
    format!(
        "Over {} cases, Hess's smoothed model flies within the full body's own path spread over a thrower's ensemble in {}{}. Median over the cases, the loads factor (space-mean → blade elements) costs {} m at the real moments but {} m at I1 = I2, and the inertia factor (I1 = I2 → real) {} m under the space-mean loads but {} m under the blade elements: the two interact, so no chain of rungs through the symmetric full body decomposes the error; the frame rates cost {} m (averaged top) and {} m (averaged body).",
        names.len(),
        if held.is_empty() { "none".to_string() } else { held.len().to_string() },
        if held.is_empty() { String::new() } else { format!(" ({})", held.join("; ")) },
        g(med(1)),
        g(med(0)),
        g(med(2)),
        g(med(3)),
        g(med(4)),
        g(med(5)),
    )
}

/// Figures for the checks and the generated findings of one case.
fn record_figures(
    o: &mut Outcome,
    c: &Case,
    s: &AeroSettings,
    cells: &[Members],
    costs: &[CellCost],
    full: &Scatter,
    half_period_s: f64,
) {
    let key = format!(
        "{}_{}_{}",
        c.boomerang,
        c.launch.replace(".toml", ""),
        s.inflow
    );
    let at = |m: Model, fr: bool| {
        FACTORIAL
            .iter()
            .position(|x| x.model == m && x.frame_rates == fr)
            .expect("a cell")
    };
    let (hess, body, top) = (
        costs[at(Model::Smoothed, false)],
        costs[at(Model::AveragedBody, true)],
        costs[at(Model::AveragedTop, true)],
    );
    let inertia_mean = cell_cost(
        &cells[at(Model::AveragedTop, true)].flights,
        &cells[at(Model::AveragedBody, true)].flights,
        half_period_s,
    );
    o.fig(format!("hess_path_{key}"), hess.path_m.median, "m");
    o.fig(
        format!("hess_direction_{key}"),
        hess.direction_deg.median,
        "°",
    );
    o.fig(
        format!("rates_direction_{key}"),
        costs[at(Model::SmoothedRates, true)].direction_deg.median,
        "°",
    );
    o.fig(format!("averaged_body_path_{key}"), body.path_m.median, "m");
    o.fig(
        format!("inertia_effect_space_mean_{key}"),
        inertia_mean.path_m.median,
        "m",
    );
    o.fig(
        format!("full_body_path_spread_{key}"),
        full.path_spread_m,
        "m",
    );
    let verdict = |x: f64| {
        if x <= full.path_spread_m {
            "inside the full body's own path spread"
        } else {
            "outside the full body's own path spread"
        }
    };
    o.findings.push(format!(
        "{}: Hess's smoothed model flies {} m RMS from the full body member by member (90 %: {}–{} m; {}, {} m), its precession {}° off over the first 0.5 s; the real body's unequal moments under the same space-mean loads (averaged-body) fly {} m from it ({}) where the symmetric top flies {} m.",
        label(c, s),
        g(hess.path_m.median),
        g(hess.path_m.p05),
        g(hess.path_m.p95),
        verdict(hess.path_m.median),
        g(full.path_spread_m),
        g(hess.direction_deg.median),
        g(body.path_m.median),
        verdict(body.path_m.median),
        g(top.path_m.median),
    ));
}

/// The release transient: each averaged rung restarted from the full body's state averaged
/// over its k-th revolution, against the full body from then on.
fn transient(_r: &Runner, cases: &[Case], runs: &[Run], o: &mut Outcome) -> Result<(), String> {
    let ks = [1usize, 2, 4];
    let jobs: Vec<(usize, Model)> = (0..cases.len())
        .flat_map(|i| [Model::Smoothed, Model::SmoothedRates].map(move |m| (i, m)))
        .collect();
    let results: Vec<Result<Vec<(f64, f64, f64)>, String>> = jobs
        .par_iter()
        .map(|&(i, m)| {
            let (b, l, s) = &runs[i];
            boomerang::studies::ladder::launch_transient(b, l, *s, m, &ks)
                .map_err(|e| e.to_string())
        })
        .collect();
    let mut rows = Vec::new();
    for ((i, m), res) in jobs.iter().zip(results) {
        let res = res?;
        let mut row = vec![label(&cases[*i], &runs[*i].2), m.to_string()];
        for (k, (t, restarted, released)) in ks.iter().zip(&res) {
            row.push(format!(
                "{} / {} m (from {} s)",
                g(*restarted),
                g(*released),
                g(*t)
            ));
            if *k == 1 {
                o.fig(
                    format!(
                        "transient_ratio_{}_{}_{}",
                        cases[*i].boomerang, runs[*i].2.inflow, m
                    ),
                    restarted / released,
                    "",
                );
            }
        }
        if let (Some(first), Some(last)) = (res.first(), res.last()) {
            o.findings.push(format!(
                "Release transient, {} ({}): started from the full body's state averaged over its first revolution the rung's RMS path distance from the full body is {} m against {} m from release; after {} revolutions {} m against {} m.",
                label(&cases[*i], &runs[*i].2),
                m,
                g(first.1),
                g(first.2),
                ks.last().unwrap_or(&4),
                g(last.1),
                g(last.2)
            ));
        }
        rows.push(row);
    }
    o.tables.push((
        "The release transient: RMS path distance from the full body over the rest of the flight, for the averaged rung started from the full body's state averaged over its k-th revolution / started at release".into(),
        cols(&["case", "rung", "k = 1", "k = 2", "k = 4"]),
        rows,
    ));
    Ok(())
}
