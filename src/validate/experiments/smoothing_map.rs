//! Experiment kind `smoothing_map`: where the smoothed theory holds against a thrower's
//! scatter, in metres with intervals, over launches that come back in the full body, for
//! the elbow family and controls that each change one thing
//! (`boomerang::studies::ladder::thrower_cell`).

use crate::validate::harness::{Outcome, Params, Runner};
use boomerang::flight::launch::{Launch, LaunchFile};
use boomerang::models::{Compiled, Model, ModelConfig};
use boomerang::output::plot;
use boomerang::studies::ladder::{thrower_cell, ThrowerCell, RETURN_MISS_M, RETURN_RANGE_M};
use boomerang::studies::thrower::{Interval, LaunchSpread};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

/// A row of the map: a boomerang and the V it is a control of (itself for the family).
/// Every row flies its own launches: every cell must come back in the full body, so a
/// control gets its own returning launch by the same search.
pub(crate) struct MapRow {
    pub(crate) label: String,
    pub(crate) b: Arc<Compiled>,
    reference_row: usize,
}

/// The family, then the controls: files, and the reference V with its inertia changed
/// (the in-plane gap (I2 − I1)/I3 scaled, I1 + I2 kept; or every moment scaled).
fn rows(r: &Runner, p: &Params) -> Result<(Vec<MapRow>, usize), String> {
    let family = p.ss("boomerangs")?;
    let reference = p.s("reference")?;
    let mut out: Vec<MapRow> = Vec::new();
    for n in &family {
        out.push(MapRow {
            label: n.clone(),
            b: r.boomerang(n)?,
            reference_row: out.len(),
        });
    }
    let ref_index = family
        .iter()
        .position(|n| *n == reference)
        .ok_or("params.reference: one of params.boomerangs")?;
    for n in p.ss("controls")? {
        out.push(MapRow {
            label: n.clone(),
            b: r.boomerang(&n)?,
            reference_row: ref_index,
        });
    }
    let base = r.boomerang(&reference)?;
    for f in p.fs("gap_factors")? {
        let b = base.boomerang.with_in_plane_gap_scaled(f);
        out.push(MapRow {
            label: format!("{reference} (I2 − I1)×{f}"),
            b: Arc::new(Compiled::new(b)),
            reference_row: ref_index,
        });
    }
    let stiff = p.f("stiff_factor")?;
    let mut b = base.boomerang.clone();
    b.inertia_principal_kg_m2 *= stiff;
    out.push(MapRow {
        label: format!("{reference} inertia×{stiff}"),
        b: Arc::new(Compiled::new(b)),
        reference_row: ref_index,
    });
    Ok((out, family.len()))
}

/// Candidate launches at spin ratio `chi` for boomerang radius `radius_m`: every
/// (speed, θ, ψ, α) combination of the lists given.
fn candidates(
    r: &Runner,
    chi: f64,
    radius_m: f64,
    grid: [&[f64]; 4],
) -> Result<Vec<Launch>, String> {
    let mut out = Vec::new();
    for &v in grid[0] {
        for &t in grid[1] {
            for &s in grid[2] {
                for &a in grid[3] {
                    out.push(r.launch(LaunchFile {
                        spin_rev_s: Some(chi * v / (2.0 * PI * radius_m)),
                        speed_m_s: Some(v),
                        theta_deg: Some(t),
                        psi_deg: Some(s),
                        alpha_deg: Some(a),
                        ..Default::default()
                    })?);
                }
            }
        }
    }
    Ok(out)
}

/// The returning launch of a boomerang at χ0, by two grids whose rigid flights (its
/// defaults, phase 0) come back best, at least `min_range` out: speed × ψ at the middle θ
/// and α = 0, then θ × α at that speed and ψ. Returns the launch and its closest pass.
fn select_launches(
    r: &Runner,
    p: &Params,
    rows: &[MapRow],
    n_family: usize,
    chis: &[f64],
    inflow: &str,
) -> Result<Vec<Vec<(Launch, f64)>>, String> {
    let min_range = p.f("min_range_m")?;
    let (speeds, thetas) = (p.fs("speeds_m_s")?, p.fs("theta_deg")?);
    let (psis, alphas) = (p.fs("psi_deg")?, p.fs("alpha_deg")?);
    let theta_mid = [*thetas
        .get(thetas.len() / 2)
        .ok_or("params.theta_deg: empty")?];
    let jobs: Vec<(usize, f64)> = (0..n_family)
        .flat_map(|i| chis.iter().map(move |&c| (i, c)))
        .collect();
    let refine = p.f("refine_flights")? as usize;
    let per_job = speeds.len() * psis.len() + thetas.len() * alphas.len() + refine;
    r.pb.inc_length((jobs.len() * per_job) as u64);
    let picked: Vec<Result<(Launch, f64), String>> = jobs
        .par_iter()
        .map(|&(i, chi)| {
            let b = &rows[i].b;
            let s = crate::validate::harness::settings_named(b, inflow)?;
            let cfg = ModelConfig {
                rtol: Some(p.f("rigid_rtol")?),
                inflow: Some(s.inflow),
                reversed_load: Some(s.reversed_load),
                ..ModelConfig::new(Model::Rigid)
            };
            let best = |c: &[Launch]| {
                let x = best_of_grid(b, c, &cfg, min_range)
                    .map_err(|e| format!("{}: {e}", rows[i].label));
                r.pb.inc(c.len() as u64);
                x
            };
            let first = candidates(
                r,
                chi,
                b.boomerang.radius_m,
                [&speeds, &theta_mid, &psis, &[0.0]],
            )?;
            let l = &first[best(&first)?.0];
            let speed = [l.speed_m_s];
            let psi = [l.psi_rad.to_degrees()];
            let second = candidates(
                r,
                chi,
                b.boomerang.radius_m,
                [&speed, &thetas, &psi, &alphas],
            )?;
            let (k, flight) = best(&second)?;
            let found = (second[k].clone(), flight.closest_return().1);
            if found.1 <= boomerang::flight::record::CATCH_RADIUS_M || refine == 0 {
                return Ok(found);
            }
            let x = refine_launch(r, b, &cfg, chi, &found.0, refine, min_range);
            r.pb.inc(refine as u64);
            Ok(match x {
                Some(x) if x.1 < found.1 => x,
                _ => found,
            })
        })
        .collect();
    let mut out = vec![Vec::new(); n_family];
    for ((i, _), l) in jobs.iter().zip(picked) {
        out[*i].push(l?);
    }
    Ok(out)
}

/// How badly a flight fails to come back (m): its closest pass to the thrower after its
/// farthest point, plus three times the range short of `min_range_m` (a throw that never
/// goes out is no return, however close it lands: at one metre per metre short, a 10-m
/// flight landing 10 m away would beat a 45-m one passing 17 m away).
fn map_score_m(f: &boomerang::flight::record::Flight, min_range_m: f64) -> f64 {
    f.closest_return().1 + 3.0 * (min_range_m - f.max_range_m()).max(0.0)
}

/// Among `candidates`, the launch whose flight in `cfg` comes back best by
/// [`map_score_m`]; flown in parallel; the index and the flight.
fn best_of_grid(
    b: &Compiled,
    candidates: &[Launch],
    cfg: &ModelConfig,
    min_range_m: f64,
) -> Result<(usize, boomerang::flight::record::Flight), String> {
    let flights = candidates
        .par_iter()
        .map(|l| boomerang::models::fly(b, l, cfg).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let score = |f: &boomerang::flight::record::Flight| map_score_m(f, min_range_m);
    let best = (0..flights.len())
        .min_by(|&i, &j| score(&flights[i]).total_cmp(&score(&flights[j])))
        .ok_or("no candidate launches")?;
    Ok((best, flights[best].clone()))
}

/// Beyond the grid: a Nelder–Mead search (`search::nelder_mead`, the return search's) over
/// speed, θ, ψ and α from the grid's best launch, the spin tied to χ0 = ω a / v, within
/// 10–40 m/s, θ 30–110°, ψ −45…30° and α −10…20°, on the grid's objective (closest pass
/// after the farthest point plus any range short of `min_range_m`), in `budget` flights.
/// A candidate whose flight fails scores +∞ (a search, not a result); `None` when no
/// candidate reached the range.
fn refine_launch(
    r: &Runner,
    b: &Compiled,
    cfg: &ModelConfig,
    chi: f64,
    start: &Launch,
    budget: usize,
    min_range_m: f64,
) -> Option<(Launch, f64)> {
    const LO: [f64; 4] = [10.0, 30.0, -45.0, -10.0];
    const HI: [f64; 4] = [40.0, 110.0, 30.0, 20.0];
    let at = |x: &[f64]| {
        let x: Vec<f64> = (0..4).map(|j| x[j].clamp(LO[j], HI[j])).collect();
        r.launch(LaunchFile {
            spin_rev_s: Some(chi * x[0] / (2.0 * PI * b.boomerang.radius_m)),
            speed_m_s: Some(x[0]),
            theta_deg: Some(x[1]),
            psi_deg: Some(x[2]),
            alpha_deg: Some(x[3]),
            ..Default::default()
        })
    };
    let mut best: Option<(Launch, f64)> = None;
    let mut objective = |x: &[f64]| -> f64 {
        let flown = at(x).and_then(|l| {
            boomerang::models::fly(b, &l, cfg)
                .map(|f| (l, f))
                .map_err(|e| e.to_string())
        });
        match flown {
            Ok((l, f)) => {
                let closest = f.closest_return().1;
                if f.max_range_m() >= min_range_m && best.as_ref().is_none_or(|b| closest < b.1) {
                    best = Some((l, closest));
                }
                map_score_m(&f, min_range_m)
            }
            Err(_) => f64::INFINITY,
        }
    };
    let x0 = [
        start.speed_m_s,
        start.theta_rad.to_degrees(),
        start.psi_rad.to_degrees(),
        start.alpha_rad.to_degrees(),
    ];
    boomerang::math::search::nelder_mead(&mut objective, &x0, &[3.0, 10.0, 5.0, 3.0], budget, 0.05);
    best
}

pub(crate) fn smoothing_map(
    r: &Runner,
    p: &Params,
    out: &Path,
    o: &mut Outcome,
) -> Result<(), String> {
    let chis = p.fs("chi0")?;
    let members = p.f("members")? as usize;
    let (rows, n_family) = rows(r, p)?;
    let mut csv = String::from("boomerang,inflow,inertia_gap,in_plane_gap,chi0,spin_rev_s,speed_m_s,theta_deg,psi_deg,alpha_deg,returns,centroid_range_m,centroid_closest_return_m,t_smoothed_median_s,t_full_body_p05_s,t_full_body_median_s,t_full_body_p95_s,landing_p05_m,landing_median_m,landing_p95_m,path_p05_m,path_median_m,path_p95_m,inside_r90_share,full_body_r90_m,full_body_path_spread_m,holds,max_nutation_median_deg\n");
    let mut launch_csv = String::from(
        "boomerang,inflow,chi0,spin_rev_s,speed_m_s,theta_deg,psi_deg,alpha_deg,centroid_range_m,centroid_closest_return_m\n",
    );
    let with_controls = p.ss("control_inflows")?;
    for (n, inflow) in p.ss("inflows")?.iter().enumerate() {
        let rows = if with_controls.contains(inflow) {
            &rows[..]
        } else {
            &rows[..n_family]
        };
        let picked = select_launches(r, p, rows, rows.len(), &chis, inflow)?;
        let launches: Vec<Vec<Launch>> = picked
            .into_iter()
            .map(|v| v.into_iter().map(|(l, _)| l).collect())
            .collect();
        let cells = fly_cells(r, p, rows, &launches, inflow, &LaunchSpread::DEFAULT)?;
        table_and_csv(
            o,
            rows,
            &chis,
            &launches,
            inflow,
            &cells,
            &mut csv,
            &mut launch_csv,
        )?;
        draw(out, o, rows, n_family, &chis, inflow, &cells, members)?;
        findings(o, rows, n_family, &chis, inflow, &cells);
        if n == 0 {
            spread_sensitivity(r, p, o, &rows[..n_family], &launches, inflow, &cells)?;
            let back = super::smoothing_map_corrected::returning(rows, &chis, &launches, &cells);
            super::smoothing_map_corrected::corrected_on_map(
                &back,
                inflow,
                &LaunchSpread::DEFAULT,
                members,
                o,
            )?;
        }
    }
    o.csvs.push(("map.csv".into(), csv));
    o.csvs.push(("map-launches.csv".into(), launch_csv));
    Ok(())
}

pub(crate) type Cells = Vec<Vec<Result<ThrowerCell, String>>>;

fn fly_cells(
    r: &Runner,
    p: &Params,
    rows: &[MapRow],
    launches: &[Vec<Launch>],
    inflow: &str,
    spread: &LaunchSpread,
) -> Result<Cells, String> {
    let members = p.f("members")? as usize;
    let rtol = p.f("rigid_rtol")?;
    let n_chi = launches[0].len();
    let jobs: Vec<(usize, usize)> = (0..rows.len())
        .flat_map(|i| (0..n_chi).map(move |k| (i, k)))
        .collect();
    r.pb.inc_length((jobs.len() * 2 * members) as u64);
    let flown: Vec<Result<ThrowerCell, String>> = jobs
        .par_iter()
        .map(|&(i, k)| {
            let row = &rows[i];
            let s = crate::validate::harness::settings_named(&row.b, inflow)?;
            let l = &launches[i][k];
            let x =
                thrower_cell(&row.b, l, s, spread, members, Some(rtol)).map_err(|e| e.to_string());
            r.pb.inc((2 * members) as u64);
            x
        })
        .collect();
    let mut cells: Cells = (0..rows.len()).map(|_| Vec::new()).collect();
    for ((i, _), c) in jobs.iter().zip(flown) {
        cells[*i].push(c);
    }
    Ok(cells)
}

/// A cell's text in the table: distances with their intervals, the verdict, the flight
/// times; or why it is empty.
fn cell_text(c: &ThrowerCell) -> String {
    if !c.returns() {
        return format!(
            "— (no return: centroid {} m out, back to {} m)",
            s3(c.centroid_range_m),
            s3(c.centroid_closest_m)
        );
    }
    let (l, pth) = (c.breakdown.landing_m, c.breakdown.path_m);
    let ts = Interval::of(c.smoothed.flights.iter().map(|f| f.touchdown().0).collect());
    format!(
        "{} m [{}–{}] / {} m [{}–{}]: {} (t {} / {} s)",
        s3(l.median),
        s3(l.p05),
        s3(l.p95),
        s3(pth.median),
        s3(pth.p05),
        s3(pth.p95),
        if c.breakdown.holds(&c.scatter) {
            "holds"
        } else {
            "fails"
        },
        s3(ts.median),
        s3(c.scatter.flight_time_s.median)
    )
}

/// The report's table, the CSV rows and the returning launches.
#[allow(clippy::too_many_arguments)]
fn table_and_csv(
    o: &mut Outcome,
    rows: &[MapRow],
    chis: &[f64],
    launches: &[Vec<Launch>],
    inflow: &str,
    cells: &Cells,
    csv: &mut String,
    launch_csv: &mut String,
) -> Result<(), String> {
    let mut table = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let b = &row.b.boomerang;
        let (gap, x) = (b.inertia_gap(), b.inertia_principal_kg_m2);
        let ip = (x.y - x.x) / x.z;
        let name = crate::validate::harness::settings_named(&row.b, inflow)?.inflow;
        let mut line = vec![row.label.clone()];
        for (k, cell) in cells[i].iter().enumerate() {
            let l = &launches[i][k];
            let head = format!(
                "{},{name},{gap:.6},{ip:.6},{},{:.6},{:.4},{:.3},{:.3},{:.3}",
                row.label,
                chis[k],
                l.spin_rad_s / (2.0 * PI),
                l.speed_m_s,
                l.theta_rad.to_degrees(),
                l.psi_rad.to_degrees(),
                l.alpha_rad.to_degrees()
            );
            let Ok(c) = cell else {
                let _ = writeln!(csv, "{head},failed,,,,,,,,,,,,,,,,,");
                line.push(format!("failed: {}", cell.as_ref().err().map_or("", |e| e)));
                continue;
            };
            let (b, s) = (&c.breakdown, &c.scatter);
            let ts = Interval::of(c.smoothed.flights.iter().map(|f| f.touchdown().0).collect());
            let nut = Interval::of(
                c.full_body
                    .flights
                    .iter()
                    .map(|f| f.max_nutation_deg().unwrap_or(0.0))
                    .collect(),
            );
            let _ = writeln!(
                csv,
                "{head},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.3}",
                c.returns(),
                c.centroid_range_m,
                c.centroid_closest_m,
                ts.median,
                s.flight_time_s.p05,
                s.flight_time_s.median,
                s.flight_time_s.p95,
                b.landing_m.p05,
                b.landing_m.median,
                b.landing_m.p95,
                b.path_m.p05,
                b.path_m.median,
                b.path_m.p95,
                b.inside_share,
                s.r90_m,
                s.path_spread_m,
                c.returns() && b.holds(s),
                nut.median,
            );
            if c.returns() {
                let _ = writeln!(
                    launch_csv,
                    "{},{name},{},{:.6},{:.4},{:.3},{:.3},{:.3},{:.4},{:.4}",
                    row.label,
                    chis[k],
                    l.spin_rad_s / (2.0 * PI),
                    l.speed_m_s,
                    l.theta_rad.to_degrees(),
                    l.psi_rad.to_degrees(),
                    l.alpha_rad.to_degrees(),
                    c.centroid_range_m,
                    c.centroid_closest_m
                );
            }
            line.push(cell_text(c));
        }
        table.push(line);
    }
    let mut header = vec!["boomerang".to_string()];
    header.extend(chis.iter().map(|c| format!("χ0 = {c}")));
    o.tables.push((
        format!("Smoothed against the full body over a thrower's ensemble, inflow {inflow}: landing distance / whole-path RMS distance member by member, median [90 % interval]; holds if both medians lie within the full body's own 90 % region and path spread; flight times smoothed / full body (medians). A cell is empty where the launch does not come back in the full body (centroid path at least {RETURN_RANGE_M} m out and back within {RETURN_MISS_M} m)"),
        header,
        table,
    ));
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn draw(
    out: &Path,
    o: &mut Outcome,
    rows: &[MapRow],
    n_family: usize,
    chis: &[f64],
    inflow: &str,
    cells: &Cells,
    members: usize,
) -> Result<(), String> {
    let value = |c: &ThrowerCell| {
        if c.returns() {
            c.breakdown.path_m.median / c.scatter.path_spread_m
        } else {
            f64::NAN
        }
    };
    let values: Vec<Vec<f64>> = cells
        .iter()
        .map(|r| {
            r.iter()
                .map(|c| c.as_ref().map_or(f64::NAN, value))
                .collect()
        })
        .collect();
    let notes: Vec<Vec<String>> = cells
        .iter()
        .map(|r| {
            r.iter()
                .map(|c| match c {
                    Ok(c) if c.returns() => format!(
                        "{:.1} m, {:.1}/{:.1} s",
                        c.breakdown.landing_m.median,
                        Interval::of(c.smoothed.flights.iter().map(|f| f.touchdown().0).collect())
                            .median,
                        c.scatter.flight_time_s.median
                    ),
                    Ok(_) => "no return".into(),
                    Err(_) => "failed".into(),
                })
                .collect()
        })
        .collect();
    let names: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    let file = format!("divergence-map-{inflow}.svg");
    let title = format!("Where smoothing holds against a thrower's scatter (inflow {inflow})");
    let note = vec![format!("each cell: a returning launch for the row's V (controls fly their V's); {members} members of a thrower's ensemble in both models; value = median smoothed path distance from the full body, member by member / the full body's own path spread (≤ 1: holds); second line: median landing distance, flight times smoothed / full body")];
    plot::heatmap(
        &out.join(&file),
        &plot::Heatmap {
            title: &title,
            notes: &note,
            x_label: "initial spin ratio χ0 = ω a / v",
            y_label: "",
            xs: chis,
            ys: &[],
            values: &values,
            level: 1.0,
            value_label: "path distance / path spread",
            y_names: &names,
            contour_rows: n_family,
            log_colour: true,
            cell_notes: Some(&notes),
        },
    )?;
    o.plots.push((file, format!("Path distance over the full body's path spread, inflow {inflow} (log colour; black line: 1, over the elbow family only; blank: no return). Rows below the family are controls, each on its own returning launches.")));
    Ok(())
}

/// The generated paragraph: where smoothing holds and where and why it fails, by elbow
/// angle, χ0 and inertia gap, and the controls beside the reference V.
fn findings(
    o: &mut Outcome,
    rows: &[MapRow],
    n_family: usize,
    chis: &[f64],
    inflow: &str,
    cells: &Cells,
) {
    let returning: Vec<(usize, usize, &ThrowerCell)> = (0..n_family)
        .flat_map(|i| (0..chis.len()).map(move |k| (i, k)))
        .filter_map(|(i, k)| match &cells[i][k] {
            Ok(c) if c.returns() => Some((i, k, c)),
            _ => None,
        })
        .collect();
    let total = n_family * chis.len();
    let holds: Vec<String> = returning
        .iter()
        .filter(|(_, _, c)| c.breakdown.holds(&c.scatter))
        .map(|(i, k, _)| format!("{} at χ0 = {}", rows[*i].label, chis[*k]))
        .collect();
    let ratio = |c: &ThrowerCell| c.breakdown.path_m.median / c.scatter.path_spread_m;
    // Where it fails worst, with the body's inertia gap (I3 − I2)/I3 there.
    let worst = returning
        .iter()
        .max_by(|a, b| ratio(a.2).total_cmp(&ratio(b.2)));
    let median =
        boomerang::studies::divergence::median(returning.iter().map(|c| ratio(c.2)).collect());
    let landing = boomerang::studies::divergence::median(
        returning
            .iter()
            .map(|c| c.2.breakdown.landing_m.median)
            .collect(),
    );
    let by_chi: Vec<String> = chis
        .iter()
        .enumerate()
        .map(|(k, chi)| {
            let r: Vec<f64> = returning
                .iter()
                .filter(|c| c.1 == k)
                .map(|c| ratio(c.2))
                .collect();
            format!(
                "χ0 = {chi}: {} cells, median {}",
                r.len(),
                s3(boomerang::studies::divergence::median(r))
            )
        })
        .collect();
    let controls = control_medians(rows, n_family, cells, &ratio);
    o.fig(
        format!("returning_cells_family_{inflow}"),
        returning.len() as f64,
        "",
    );
    o.fig(
        format!("cells_holding_family_{inflow}"),
        holds.len() as f64,
        "",
    );
    o.fig(
        format!("median_path_over_spread_family_{inflow}"),
        median,
        "",
    );
    if let Some(stiff) = rows.iter().position(|r| r.label.contains("inertia×")) {
        let path = |i: usize| {
            boomerang::studies::divergence::median(
                cells[i]
                    .iter()
                    .filter_map(|c| c.as_ref().ok().map(|c| c.breakdown.path_m.median))
                    .collect(),
            )
        };
        o.fig(
            format!("stiff_over_reference_path_{inflow}"),
            path(stiff) / path(rows[stiff].reference_row),
            "",
        );
    }
    o.headlines.push(format!(
        "Against a thrower's scatter (inflow {inflow}), on launches that come back in the full body ({} of {} cells of the elbow family; the rest are left empty), Hess's smoothed model holds in {}{}; its median landing is {} m from the full body's, its path a median {} × the full body's own path spread ({}); it fails worst on {} (inertia gap (I3 − I2)/I3 = {}). Controls, each on its own returning launches (median path over spread): {}.",
        returning.len(),
        total,
        holds.len(),
        if holds.is_empty() { String::new() } else { format!(" ({})", holds.join(", ")) },
        s3(landing),
        s3(median),
        by_chi.join("; "),
        worst.map_or("none".into(), |w| format!("{} at χ0 = {}", rows[w.0].label, chis[w.1])),
        worst.map_or("—".into(), |w| s3(rows[w.0].b.boomerang.inertia_gap())),
        if controls.is_empty() { "not flown in this setting".to_string() } else { controls.join("; ") }
    ));
}

/// Each control row's median of `ratio` over its returning cells, with their count.
fn control_medians(
    rows: &[MapRow],
    n_family: usize,
    cells: &Cells,
    ratio: &dyn Fn(&ThrowerCell) -> f64,
) -> Vec<String> {
    rows.iter()
        .enumerate()
        .skip(n_family)
        .map(|(i, r)| {
            let v: Vec<f64> = cells[i]
                .iter()
                .filter_map(|c| c.as_ref().ok().filter(|c| c.returns()).map(ratio))
                .collect();
            format!(
                "{} {} ({} returning)",
                r.label,
                s3(boomerang::studies::divergence::median(v.clone())),
                v.len()
            )
        })
        .collect()
}

/// How the verdicts on the reference V move when the thrower is half and twice as erratic.
fn spread_sensitivity(
    r: &Runner,
    p: &Params,
    o: &mut Outcome,
    rows: &[MapRow],
    launches: &[Vec<Launch>],
    inflow: &str,
    cells: &Cells,
) -> Result<(), String> {
    let reference = p.s("reference")?;
    let Some(i) = rows.iter().position(|r| r.label == reference) else {
        return Ok(());
    };
    let verdict = |c: &ThrowerCell| c.returns() && c.breakdown.holds(&c.scatter);
    let mut line = vec![];
    for k in [0.5, 2.0] {
        let s = LaunchSpread::DEFAULT.scaled(k);
        let scaled = fly_cells(r, p, &rows[i..=i], &launches[i..=i], inflow, &s)?;
        let agree = scaled[0]
            .iter()
            .zip(&cells[i])
            .filter(|(a, b)| match (a, b) {
                (Ok(a), Ok(b)) => verdict(a) == verdict(b),
                _ => false,
            })
            .count();
        o.fig(
            format!("spread_x{k}_verdicts_unchanged_{inflow}"),
            agree as f64,
            "",
        );
        line.push(format!(
            "× {k}: {agree} of {} verdicts unchanged",
            cells[i].len()
        ));
    }
    o.findings.push(format!(
        "The thrower's spread on {reference} (inflow {inflow}), half and twice the default: {}.",
        line.join("; ")
    ));
    Ok(())
}

fn s3(x: f64) -> String {
    boomerang::output::plot::significant(x, 3)
}
