//! The corrected smoothed theory (`smoothed-periodic`) on the smoothing map's returning
//! cells: the same thrower's members as Hess's model, against the same full body.

use super::smoothing_map::{Cells, MapRow};
use crate::validate::harness::{cols, g, Outcome};
use boomerang::flight::launch::Launch;
use boomerang::models::{Compiled, Model, ModelConfig};
use boomerang::studies::thrower::{breakdown, fly_members, LaunchSpread};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::sync::Arc;

/// One returning cell: the body's label and compiled form, χ0, its launch and its cell.
pub(crate) type Returning<'a> = (
    &'a str,
    &'a Arc<Compiled>,
    f64,
    &'a Launch,
    &'a boomerang::studies::ladder::ThrowerCell,
);

/// The returning cells of `cells` (rows × χ0), with what flew them.
pub(crate) fn returning<'a>(
    rows: &'a [MapRow],
    chis: &[f64],
    launches: &'a [Vec<Launch>],
    cells: &'a Cells,
) -> Vec<Returning<'a>> {
    let mut out = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        for (k, c) in cells[i].iter().enumerate() {
            if let Some(c) = c.as_ref().ok().filter(|c| c.returns()) {
                out.push((row.label.as_str(), &row.b, chis[k], &launches[i][k], c));
            }
        }
    }
    out
}

/// `smoothed-periodic` over each returning cell's members in `inflow`, against the full
/// body beside Hess's model: a table, a CSV and a finding.
pub(crate) fn corrected_on_map(
    cells: &[Returning<'_>],
    inflow: &str,
    spread: &LaunchSpread,
    members: usize,
    o: &mut Outcome,
) -> Result<(), String> {
    let flown: Vec<Result<boomerang::studies::thrower::Breakdown, String>> = cells
        .par_iter()
        .map(|(_, b, _, l, cell)| {
            let s = crate::validate::harness::settings_named(b, inflow)?;
            let cfg = ModelConfig {
                inflow: Some(s.inflow),
                reversed_load: Some(s.reversed_load),
                ..ModelConfig::new(Model::SmoothedPeriodic)
            };
            let base = boomerang::studies::ensemble::dense_rows(l);
            let m = fly_members(b, &base, &cfg, spread, members).map_err(|e| e.to_string())?;
            Ok(breakdown(&m.flights, &cell.full_body.flights))
        })
        .collect();
    let mut csv = String::from("boomerang,inflow,chi0,model,landing_median_m,path_median_m,inside_r90_share,full_body_r90_m,full_body_path_spread_m,holds\n");
    let (mut rows, mut held, mut periodic, mut hess) = (Vec::new(), 0, Vec::new(), Vec::new());
    for ((label, _, chi, _, cell), p) in cells.iter().zip(&flown) {
        let sc = &cell.scatter;
        let mut row = vec![format!("{label}, χ0 = {chi}")];
        for (model, b) in [
            ("smoothed", Ok(&cell.breakdown)),
            ("smoothed-periodic", p.as_ref()),
        ] {
            match b {
                Ok(b) => {
                    let holds = b.holds(sc);
                    let _ = writeln!(
                        csv,
                        "{label},{inflow},{chi},{model},{:.6},{:.6},{:.4},{:.6},{:.6},{holds}",
                        b.landing_m.median,
                        b.path_m.median,
                        b.inside_share,
                        sc.r90_m,
                        sc.path_spread_m
                    );
                    row.push(format!(
                        "landing {} m, path {} m: {}",
                        g(b.landing_m.median),
                        g(b.path_m.median),
                        if holds { "holds" } else { "fails" }
                    ));
                    if model == "smoothed-periodic" {
                        held += usize::from(holds);
                        periodic.push(b.landing_m.median);
                        hess.push(cell.breakdown.landing_m.median);
                    }
                }
                Err(e) => row.push(format!("not flown: {e}")),
            }
        }
        rows.push(row);
    }
    o.tables.push((
        format!("The corrected smoothed theory on the map's returning cells (inflow {inflow}): each model against the full body member by member over the same thrower's {members} members, median landing and whole-path distance; holds as in the map"),
        cols(&["cell", "Hess's smoothed model", "smoothed-periodic"]),
        rows,
    ));
    o.csvs.push((format!("map-corrected-{inflow}.csv"), csv));
    let median = |v: &[f64]| boomerang::studies::divergence::median(v.to_vec());
    o.findings.push(format!(
        "On the smoothing map's {} returning cells (the family's and the controls', inflow {inflow}) the corrected smoothed theory (smoothed-periodic) holds in {held} of the {} it flew, Hess's model in {}; its median landing is {} m from the full body's member by member, against {} m for Hess's.",
        cells.len(),
        periodic.len(),
        cells.iter().filter(|c| c.4.breakdown.holds(&c.4.scatter)).count(),
        g(median(&periodic)),
        g(median(&hess)),
    ));
    Ok(())
}
