//! The ladder's cases flown once more in the corrected smoothed theory (`smoothed-periodic`:
//! Hess's equations on tables averaged over the real body's periodic wobble), measured
//! against the full body's members as Hess's model is (docs/corrected-smoothed-theory.md).

use crate::validate::harness::{cols, g, Outcome};
use boomerang::flight::launch::Launch;
use boomerang::model::settings::AeroSettings;
use boomerang::models::{Compiled, Model, ModelConfig};
use boomerang::studies::periodic_premise::{self, LoadCheck, Premise, Verdict};
use boomerang::studies::thrower::{
    breakdown, fly_members, Breakdown, LaunchSpread, Members, Scatter,
};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::sync::Arc;

/// One case as the ladder flew it: its label, what it flew, the full body's and Hess's
/// members.
pub(crate) struct Flown<'a> {
    pub label: String,
    pub run: &'a (Arc<Compiled>, Launch, AeroSettings),
    pub full: &'a Members,
    pub hess: &'a Members,
}

/// `smoothed-periodic` over each case's members (the same thrower's members as the
/// factorial's cells), against the full body beside Hess's model: a table, a CSV, one
/// finding a case and the headline sentence.
pub(crate) fn corrected_theory(
    flown: &[Flown<'_>],
    spread: &LaunchSpread,
    members: usize,
    o: &mut Outcome,
) -> String {
    let periodic: Vec<Result<Members, String>> = flown
        .par_iter()
        .map(|Flown { run: (c, l, s), .. }| {
            let cfg = ModelConfig {
                inflow: Some(s.inflow),
                reversed_load: Some(s.reversed_load),
                ..ModelConfig::new(Model::SmoothedPeriodic)
            };
            let base = boomerang::studies::ensemble::dense_rows(l);
            fly_members(c, &base, &cfg, spread, members).map_err(|e| e.to_string())
        })
        .collect();
    let mut csv = String::from("case,model,members,landing_p05_m,landing_median_m,landing_p95_m,path_p05_m,path_median_m,path_p95_m,inside_r90_share,full_body_r90_m,full_body_path_spread_m,holds\n");
    let (mut rows, mut held, mut landings) = (Vec::new(), Vec::new(), (Vec::new(), Vec::new()));
    for (case, p) in flown.iter().zip(&periodic) {
        let scatter = Scatter::of(&case.full.flights);
        let hess = breakdown(&case.hess.flights, &case.full.flights);
        let mut row = vec![case.label.clone(), cell(&hess, &scatter)];
        write_row(&mut csv, &case.label, "smoothed", members, &hess, &scatter);
        match p {
            Ok(p) => {
                let b = breakdown(&p.flights, &case.full.flights);
                write_row(
                    &mut csv,
                    &case.label,
                    "smoothed-periodic",
                    members,
                    &b,
                    &scatter,
                );
                row.push(cell(&b, &scatter));
                o.findings.push(finding(&case.label, &b, &hess, &scatter));
                if b.holds(&scatter) {
                    held.push(case.label.clone());
                }
                landings.0.push(b.landing_m.median);
                landings.1.push(hess.landing_m.median);
            }
            Err(e) => row.push(format!("not flown: {e}")),
        }
        row.push(format!(
            "{} m / {} m",
            g(scatter.r90_m),
            g(scatter.path_spread_m)
        ));
        rows.push(row);
    }
    let premises = premises(flown);
    for (row, p) in rows.iter_mut().zip(&premises) {
        row.push(premise_cell(p));
    }
    o.csvs
        .push(("premise.csv".into(), premise_csv(flown, &premises)));
    let departure = why_it_departs(flown, &premises, &held, o);
    o.tables.push((
        format!("The corrected smoothed theory (smoothed-periodic) beside Hess's smoothed model, each against the full body member by member over the same thrower's {members} members: landing distance and whole-path RMS distance, median [90 % interval]; the share of its landings inside the full body's 90 % region; holds when its median landing lies within that region and its median path within the full body's own path spread"),
        cols(&["case", "Hess's smoothed model", "smoothed-periodic", "the full body's 90 % region / path spread", "the premise on the full body's members"]),
        rows,
    ));
    o.csvs.push(("corrected.csv".into(), csv));
    format!(
        "{} {departure}",
        headline(flown.len(), &held, &landings.0, &landings.1)
    )
}

fn cell(b: &Breakdown, full: &Scatter) -> String {
    format!(
        "landing {} m [{}–{}], path {} m [{}–{}], {:.0} % inside: {}",
        g(b.landing_m.median),
        g(b.landing_m.p05),
        g(b.landing_m.p95),
        g(b.path_m.median),
        g(b.path_m.p05),
        g(b.path_m.p95),
        100.0 * b.inside_share,
        if b.holds(full) { "holds" } else { "fails" }
    )
}

fn write_row(csv: &mut String, case: &str, model: &str, n: usize, b: &Breakdown, s: &Scatter) {
    let _ = writeln!(
        csv,
        "{},{model},{n},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4},{:.6},{:.6},{}",
        super::ladder::csv_case(case),
        b.landing_m.p05,
        b.landing_m.median,
        b.landing_m.p95,
        b.path_m.p05,
        b.path_m.median,
        b.path_m.p95,
        b.inside_share,
        s.r90_m,
        s.path_spread_m,
        b.holds(s)
    );
}

fn finding(label: &str, b: &Breakdown, hess: &Breakdown, full: &Scatter) -> String {
    format!(
        "{label}: the corrected smoothed theory (smoothed-periodic) lands {} m from the full body member by member (90 %: {}–{} m) against Hess's {} m, {:.0} % of its landings inside the full body's 90 % region (r90 {} m); its path {} m RMS against the full body's own spread of {} m: it {}.",
        g(b.landing_m.median),
        g(b.landing_m.p05),
        g(b.landing_m.p95),
        g(hess.landing_m.median),
        100.0 * b.inside_share,
        g(full.r90_m),
        g(b.path_m.median),
        g(full.path_spread_m),
        if b.holds(full) { "holds" } else { "does not hold" }
    )
}

fn headline(cases: usize, held: &[String], periodic: &[f64], hess: &[f64]) -> String {
    let median = |v: &[f64]| boomerang::studies::divergence::median(v.to_vec());
    format!(
        "The corrected smoothed theory (smoothed-periodic, Hess's equations on tables averaged over the real body's periodic wobble) holds against the full body's thrower ensemble in {} of {cases} cases{}; its median landing is {} m from the full body's member by member, against {} m for Hess's smoothed model (the medians over the {} cases it flew).",
        held.len(),
        if held.is_empty() { String::new() } else { format!(" ({})", held.join("; ")) },
        g(median(periodic)),
        g(median(hess)),
        periodic.len()
    )
}

/// The corrected theory's premise measured on every full-body member of every case
/// (`periodic_premise`; an empty list for a case whose held air cannot be set up).
fn premises(flown: &[Flown<'_>]) -> Vec<Vec<Premise>> {
    flown
        .par_iter()
        .map(|f| {
            let (c, l, s) = f.run;
            let Ok(env) = boomerang::studies::stability::held_environment_of(c, *s) else {
                return Vec::new();
            };
            let env = boomerang::body::equations::Environment {
                density_kg_m3: l.density_kg_m3,
                ..env
            };
            f.full
                .flights
                .par_iter()
                .map(|flight| periodic_premise::measure(&c.rigid, &env, flight))
                .collect()
        })
        .collect()
}

const VERDICTS: [Verdict; 5] = [
    Verdict::Holds,
    Verdict::FlipBoundary,
    Verdict::WobbleGrows,
    Verdict::NotSettled,
    Verdict::DriftsFasterThanItSettles,
];

/// The members' verdicts counted, and the medians of the measures behind them.
fn premise_cell(p: &[Premise]) -> String {
    let median = |f: &dyn Fn(&Premise) -> f64| {
        boomerang::studies::divergence::median(p.iter().map(f).collect())
    };
    let counts: Vec<String> = VERDICTS
        .iter()
        .map(|v| (v, p.iter().filter(|m| m.verdict() == *v).count()))
        .filter(|(_, n)| *n > 0)
        .map(|(v, n)| format!("{} {n}", v.name()))
        .collect();
    format!(
        "{}; medians: settles in {} rev of {}, drift {} per settling, first revolution's nutation {}° against the periodic {}°",
        counts.join(", "),
        g(median(&|m| m.settle_revolutions)),
        g(median(&|m| m.revolutions as f64)),
        g(median(&|m| m.drift_per_settle())),
        g(median(&|m| m.first_nutation_deg)),
        g(median(&|m| m.first_periodic_wobble_deg)),
    )
}

fn premise_csv(flown: &[Flown<'_>], premises: &[Vec<Premise>]) -> String {
    let mut csv = String::from("case,member,revolutions,without_periodic_revolutions,growing_revolutions,settle_revolutions,drift_per_revolution,drift_per_settle,first_nutation_deg,first_periodic_wobble_deg,verdict\n");
    for (f, ps) in flown.iter().zip(premises) {
        for (k, p) in ps.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{},{k},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{}",
                super::ladder::csv_case(&f.label),
                p.revolutions,
                p.without_periodic,
                p.growing,
                p.settle_revolutions,
                p.drift_per_revolution,
                p.drift_per_settle(),
                p.first_nutation_deg,
                p.first_periodic_wobble_deg,
                p.verdict().name()
            );
        }
    }
    csv
}

/// The loads of each case's nominal launch flown without inflow in the full body, against
/// the periodic tables (`periodic_premise::check_launch`); `None` for a case with inflow
/// (the rows carry no inflow state), an error's text where it could not be flown.
fn load_checks(flown: &[Flown<'_>]) -> Vec<Option<Result<LoadCheck, String>>> {
    flown
        .par_iter()
        .map(|f| {
            let (c, l, s) = f.run;
            (s.inflow == boomerang::model::settings::InflowModel::None).then(|| {
                periodic_premise::check_launch(c, l, s.reversed_load).map_err(|e| e.to_string())
            })
        })
        .collect()
}

/// The largest of the three parts of the tables' distance from the body's loads, named.
fn largest_part(c: &LoadCheck) -> String {
    let parts = [
        (c.exact_torque_in_plane_rel, "the periodic motion itself (the body's loads against the motion solved at each revolution's own condition)"),
        (c.speed_torque_in_plane_rel, "the section data's speed (Reynolds) dependence, which the tables take at one speed"),
        (c.interpolation_torque_in_plane_rel, "the tables' interpolation"),
    ];
    let (size, what) = parts
        .iter()
        .fold(parts[0], |m, p| if p.0 > m.0 { *p } else { m });
    format!("{what}, {}", g(size))
}

/// The table, CSV and findings of why the corrected theory departs (or not) case by case.
fn why_it_departs(
    flown: &[Flown<'_>],
    premises: &[Vec<Premise>],
    held: &[String],
    o: &mut Outcome,
) -> String {
    let checks = load_checks(flown);
    let mut csv = String::from("case,holds,flip_boundary_members,members,revolutions,torque_vs_tables_rel,lift_vs_tables_rel,torque_vs_solved_rel,lift_vs_solved_rel,tables_vs_solved_torque_rel,speed_part_torque_rel,interpolation_part_torque_rel\n");
    let mut rows = Vec::new();
    for ((f, p), check) in flown.iter().zip(premises).zip(&checks) {
        let holds = held.contains(&f.label);
        let flips = p
            .iter()
            .filter(|m| m.verdict() == Verdict::FlipBoundary)
            .count();
        let cell = match check {
            None => "not measured: with inflow the rows carry no inflow state to evaluate the loads with".to_string(),
            Some(Err(e)) => format!("not flown: {e}"),
            Some(Ok(c)) => {
                let _ = writeln!(csv, "{},{holds},{flips},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}", super::ladder::csv_case(&f.label), p.len(), c.revolutions, c.torque_in_plane_rel, c.lift_rel, c.exact_torque_in_plane_rel, c.exact_lift_rel, c.tables_torque_in_plane_rel, c.speed_torque_in_plane_rel, c.interpolation_torque_in_plane_rel);
                o.findings.push(format!(
                    "{}: smoothed-periodic {}; {flips} of {} full-body members meet the flip boundary; over the nominal flight's revolutions (no inflow) its tables are {} from the body's in-plane torque and {} from its lift (medians), the largest part {}.",
                    f.label,
                    if holds { "holds" } else { "does not hold" },
                    p.len(),
                    g(c.torque_in_plane_rel),
                    g(c.lift_rel),
                    largest_part(c)
                ));
                format!("torque {} / lift {} from the tables; {} / {} from the solved motion; tables' speed part {}, interpolation {}", g(c.torque_in_plane_rel), g(c.lift_rel), g(c.exact_torque_in_plane_rel), g(c.exact_lift_rel), g(c.speed_torque_in_plane_rel), g(c.interpolation_torque_in_plane_rel))
            }
        };
        rows.push(vec![
            f.label.clone(),
            (if holds { "holds" } else { "fails" }).to_string(),
            format!("{flips} of {}", p.len()),
            cell,
        ]);
    }
    o.tables.push((
        "Why the corrected smoothed theory departs from the full body: members meeting the flip boundary, and over the nominal launch's full-body flight without inflow (40 rows a revolution) the body's revolution-mean loads against the periodic tables at each revolution's (Ω, α to L) and against the periodic motion solved there (medians over revolutions; relative to the in-plane torque T0⊥ and to the lift F0ζ). The tables' distance from the solved motion is split into the section data's speed dependence (the solve at the tables' speed against the revolution's) and the interpolation".to_string(),
        cols(&["case", "smoothed-periodic", "members at the flip boundary", "loads (nominal, no inflow)"]),
        rows,
    ));
    o.csvs.push(("departure.csv".into(), csv));
    departure_sentence(flown, &checks, held)
}

/// The measured reason where it fails, beside the loads where it holds (cases without
/// inflow, where the loads were checked).
fn departure_sentence(
    flown: &[Flown<'_>],
    checks: &[Option<Result<LoadCheck, String>>],
    held: &[String],
) -> String {
    let checked: Vec<(&Flown, &LoadCheck)> = flown
        .iter()
        .zip(checks)
        .filter_map(|(f, c)| Some((f, c.as_ref()?.as_ref().ok()?)))
        .collect();
    let range = |v: Vec<f64>| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        if v.is_empty() {
            "none".to_string()
        } else {
            format!("{}–{}", g(lo), g(hi))
        }
    };
    let holding: Vec<f64> = checked
        .iter()
        .filter(|(f, _)| held.contains(&f.label))
        .map(|(_, c)| c.torque_in_plane_rel)
        .collect();
    let failing: Vec<String> = checked
        .iter()
        .filter(|(f, _)| !held.contains(&f.label))
        .map(|(f, c)| {
            format!(
                "{}: tables {} from the body's in-plane torque, the largest part {}",
                f.label,
                g(c.torque_in_plane_rel),
                largest_part(c)
            )
        })
        .collect();
    format!(
        "Over the nominal flights without inflow its tables lie {} from the full body's revolution-mean in-plane torque where it holds; where it fails: {}.",
        range(holding),
        if failing.is_empty() { "none".to_string() } else { failing.join("; ") }
    )
}
