//! Experiment kind `contact`: the Rapier model's ground contact against closed forms, at
//! each step size (`boomerang::studies::contact_cases`).

use crate::validate::harness::{cols, g, Outcome, Params, Runner};
use boomerang::body::rapier::{GroundFriction, RapierOptions, DEFAULT_DT_S};
use boomerang::models::Compiled;
use boomerang::studies::contact_cases::{self, Measured, Plate, Rod};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

fn body(r: &Runner, name: &str) -> Result<Compiled, String> {
    let p = r
        .root
        .join("validation/bodies")
        .join(format!("{name}.toml"));
    Compiled::load(&p).map_err(|e| e.to_string())
}

/// One step's cases: those held to their closed forms, and those reported beside them.
type Run = (Vec<Measured>, Vec<Measured>);

/// Every case at one step with the model's ground friction (one budget per patch), then
/// the comparisons reported beside them and not held to 2 %: the corner impact's rebound
/// velocity (a small difference of two large velocities; its impulse is checked) and the
/// spin-down under Rapier's own default friction (`GroundFriction::RapierSimplified`).
fn cases_at(p: &Params, b: &Bodies, dt_s: f64, disk_s: &mut f64) -> Result<Run, String> {
    let base = RapierOptions {
        dt_s,
        friction: p.f("friction")?,
        ..Default::default()
    };
    let e = |x: boomerang::Error| x.to_string();
    let mut out = contact_cases::sliding_plate(&b.plate, p.f("slide_speed_m_s")?, &base)
        .map_err(e)?
        .to_vec();
    let bouncy = RapierOptions {
        restitution: p.f("restitution")?,
        ..base
    };
    out.push(contact_cases::dropped_plate(&b.plate, p.f("drop_m")?, &bouncy).map_err(e)?);
    let grippy = RapierOptions {
        friction: p.f("rod_friction")?,
        ..base
    };
    out.push(
        contact_cases::falling_rod(&b.rod, p.f("rod_incline_deg")?, p.f("rod_drop_m")?, &grippy)
            .map_err(e)?,
    );
    out.push(contact_cases::spinning_plate(&b.plate, p.f("spin_rad_s")?, &base).map_err(e)?);
    let disk_start = Instant::now();
    out.extend(
        contact_cases::sliding_spinning_disk(
            &b.disk,
            p.f("disk_speed_m_s")?,
            p.f("disk_spin_rad_s")?,
            &base,
        )
        .map_err(e)?,
    );
    *disk_s = disk_start.elapsed().as_secs_f64();
    let corner = contact_cases::CornerImpact {
        corner_deg: p.f("corner_deg")?,
        gap_m: p.f("corner_gap_m")?,
        velocity_m_s: [p.f("corner_vx_m_s")?, p.f("corner_vz_m_s")?],
        spin_rad_s: p.f("corner_spin_rad_s")?,
    };
    let striking = RapierOptions {
        friction: p.f("corner_friction")?,
        restitution: p.f("restitution")?,
        ..base
    };
    let [normal, friction, spin, rebound] =
        contact_cases::corner_impact(&b.plate, &corner, &striking).map_err(e)?;
    out.extend([normal, friction, spin]);
    // Friction enough that the corner's slip stops within the impact and it sticks.
    let sticking = RapierOptions {
        friction: p.f("corner_stick_friction")?,
        ..striking
    };
    let [n, f, s, _] = contact_cases::corner_impact(&b.plate, &corner, &sticking).map_err(e)?;
    out.extend([n, f, s].map(|mut m| {
        m.case = "plate striking on a spinning corner that sticks";
        m
    }));
    let rapier_default = RapierOptions {
        ground_friction: GroundFriction::RapierSimplified,
        ..base
    };
    let mut rapier_spin =
        contact_cases::spinning_plate(&b.plate, p.f("spin_rad_s")?, &rapier_default).map_err(e)?;
    rapier_spin.quantity = "spin-down rate (Rapier's default friction)";
    Ok((out, vec![rebound, rapier_spin]))
}

/// The test bodies of validation/bodies.
struct Bodies<'a> {
    plate: Plate<'a>,
    disk: Plate<'a>,
    rod: Rod<'a>,
}

pub(crate) fn contact(r: &Runner, p: &Params, _out: &Path, o: &mut Outcome) -> Result<(), String> {
    let (plate_body, rod_body, disk_body) = (body(r, "plate")?, body(r, "rod")?, body(r, "disk")?);
    let thickness = p.f("plate_thickness_m")?;
    let b = Bodies {
        plate: Plate {
            body: &plate_body,
            side_m: p.f("plate_side_m")?,
            thickness_m: thickness,
        },
        disk: Plate {
            body: &disk_body,
            side_m: 2.0 * p.f("disk_radius_m")?,
            thickness_m: thickness,
        },
        rod: Rod {
            body: &rod_body,
            length_m: p.f("rod_length_m")?,
            thickness_m: p.f("rod_thickness_m")?,
        },
    };
    let dts = p.fs("dt_s")?;
    let timed: Vec<(Run, [f64; 2])> = dts
        .par_iter()
        .map(|dt| {
            let (start, mut disk_s) = (Instant::now(), 0.0);
            let run = cases_at(p, &b, *dt, &mut disk_s)?;
            Ok((run, [start.elapsed().as_secs_f64(), disk_s]))
        })
        .collect::<Result<_, String>>()?;
    let (runs, costs): (Vec<_>, Vec<_>) = timed.into_iter().unzip();
    cost_table(&dts, &costs, o);
    each_case_at_each_step(&dts, &runs, o);
    convergence_table(&dts, &runs, o);
    let at_default = dts
        .iter()
        .position(|d| (*d - DEFAULT_DT_S).abs() < 1e-12)
        .ok_or("params.dt_s: must include the default step")?;
    let (ms, beside) = &runs[at_default];
    let (rebound, rapier) = (&beside[0], &beside[1]);
    let worst = ms
        .iter()
        .map(|m| m.relative_error().abs())
        .fold(0.0, f64::max);
    o.fig("max_closed_form_error_default_dt", worst, "");
    let spin = ms
        .iter()
        .find(|m| m.case == "spinning plate")
        .ok_or("no spinning plate case")?;
    o.fig(
        "spin_down_over_uniform_pressure",
        spin.measured / spin.closed_form,
        "",
    );
    o.fig(
        "rapier_default_spin_down_over_uniform_pressure",
        rapier.measured / rapier.closed_form,
        "",
    );
    o.fig(
        "corner_rebound_velocity_error_default_dt",
        rebound.relative_error(),
        "",
    );
    let line = findings_line(ms, spin, rebound, rapier);
    o.findings.push(line.clone());
    o.headlines.push(line);
    Ok(())
}

/// Every case's measured quantity at every step against its closed form: contact.csv and
/// the report's table.
fn each_case_at_each_step(dts: &[f64], runs: &[Run], o: &mut Outcome) {
    let mut csv = String::from("case,quantity,unit,dt_s,measured,closed_form,relative_error\n");
    let mut rows = Vec::new();
    for (dt, (ms, beside)) in dts.iter().zip(runs) {
        for m in ms.iter().chain(beside) {
            let _ = writeln!(
                csv,
                "{},{},{},{dt:e},{:.8e},{:.8e},{:.6e}",
                m.case,
                m.quantity,
                m.unit,
                m.measured,
                m.closed_form,
                m.relative_error()
            );
            rows.push(vec![
                m.case.into(),
                m.quantity.into(),
                g(*dt),
                format!("{} {}", g(m.measured), m.unit),
                format!("{} {}", g(m.closed_form), m.unit),
                format!("{:+.2} %", 100.0 * m.relative_error()),
            ]);
        }
    }
    o.csvs.push(("contact.csv".into(), csv));
    o.tables.push((
        "Each case at each step (closed forms in Method)".into(),
        cols(&[
            "case",
            "quantity",
            "dt (s)",
            "measured",
            "closed form",
            "error",
        ]),
        rows,
    ));
}

/// What each step costs (this run's wall-clock seconds, one core per step size): the
/// default step is chosen by the errors, and this says what a finer one would cost.
fn cost_table(dts: &[f64], costs: &[[f64; 2]], o: &mut Outcome) {
    let rows = dts
        .iter()
        .zip(costs)
        .map(|(dt, [all, disk])| {
            vec![
                g(*dt),
                format!("{:.2}", all),
                format!("{:.2}", disk),
                format!("{:.2}", all - disk),
            ]
        })
        .collect();
    o.tables.push((
        "Cost of each step size: seconds of one core for every case at that step (this run; the step sizes run in parallel)".into(),
        cols(&["dt (s)", "all cases (s)", "the disk (s)", "the other cases (s)"]),
        rows,
    ));
}

/// Each quantity's error against the step, one column per step.
fn convergence_table(dts: &[f64], runs: &[Run], o: &mut Outcome) {
    let mut header = vec!["case".to_string(), "quantity".to_string()];
    header.extend(dts.iter().map(|dt| format!("error at dt {} s", g(*dt))));
    let all = |k: usize| runs.iter().map(move |(ms, r)| ms.iter().chain(r).nth(k));
    let n = runs.first().map_or(0, |(ms, r)| ms.len() + r.len());
    let rows = (0..n)
        .filter_map(|k| {
            let first = all(k).next().flatten()?;
            let mut row = vec![first.case.to_string(), first.quantity.to_string()];
            row.extend(all(k).map(|m| {
                m.map_or("–".into(), |m| {
                    format!("{:+.3} %", 100.0 * m.relative_error())
                })
            }));
            Some(row)
        })
        .collect();
    o.tables.push((
        "Convergence in the step: each quantity's error against its closed form".into(),
        header,
        rows,
    ));
}

fn findings_line(
    ms: &[Measured],
    spin: &Measured,
    rebound: &Measured,
    rapier: &Measured,
) -> String {
    let parts: Vec<String> = ms
        .iter()
        .filter(|m| m.case != "spinning plate")
        .map(|m| {
            format!(
                "{} {} {:+.2} %",
                m.case,
                m.quantity,
                100.0 * m.relative_error()
            )
        })
        .collect();
    format!(
        "Ground contact against closed forms at the default step ({DEFAULT_DT_S} s): {parts}. With one friction budget per contact patch (force and twist inside Coulomb's limit surface under uniform pressure) a plate spinning flat on the ground spins down at {patch:.3} times the uniform-pressure closed form; under Rapier's default (simplified) friction, which gives sliding μN and twisting μN times the points' levers each in full, it spins down {rapier:.2} times as fast. The plate striking on its spinning corner rebounds at {bounce} m/s against Routh's {routh} m/s ({bounce_error:+.1} %): the impulse's small shortfall, first order in the step, is a larger part of the rebound, the difference of two large velocities.",
        parts = parts.join("; "),
        patch = spin.measured / spin.closed_form,
        rapier = rapier.measured / rapier.closed_form,
        bounce = g(rebound.measured),
        routh = g(rebound.closed_form),
        bounce_error = 100.0 * rebound.relative_error(),
    )
}
