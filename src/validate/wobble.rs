//! Experiment kind `wobble_torque`: the mean torque a wobbling full body receives over each
//! revolution, against the torque of the ideal top that Hess's smoothed theory puts in its
//! place (spinning exactly about the 3-axis at the same mean state).

use super::{cols, g, ok, parse_model, Outcome, Params, RunSpec, Runner};
use boomerang::aero::{AeroSettings, Conditions, InflowModel, ReversedLoad};
use boomerang::flight::{Flight, Row};
use boomerang::launch::LaunchFile;
use boomerang::model::Boomerang;
use boomerang::plot::Series;
use boomerang::tables::rectangle_phase_average;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

/// Spin phases per revolution of the ideal-top average (midpoint rule: the flow-reversal
/// jumps make its error O(1/n), about 1e-4 of the torque here).
const PHASES: usize = 3600;

/// The ideal top's torque (world frame) at a mean state: air velocity `vel_m_s` of the
/// body, spin `omega3_rad_s` exactly about the disk axis `axis`, averaged over one
/// revolution; with `frame_rate_world` zero the frame rates are neglected (Hess (4.3)), as
/// in his tables. The kernel without inflow, the load at the leading-edge quarter chord,
/// each element at its own Reynolds number (the tables take it at 28 m/s).
fn ideal_top_torque(
    b: &Boomerang,
    rho: f64,
    vel_m_s: &Vector3<f64>,
    axis: &Vector3<f64>,
    omega3_rad_s: f64,
    frame_rate_world: &Vector3<f64>,
) -> Vector3<f64> {
    let e3 = axis.normalize();
    let in_plane = vel_m_s - e3 * vel_m_s.dot(&e3);
    let e1 = in_plane.normalize();
    let e2 = e3.cross(&e1);
    let disk = Matrix3::from_columns(&[e1, e2, e3]); // disk frame -> world
    let (_, torque_disk) = rectangle_phase_average(
        &b.aero,
        &(disk.transpose() * vel_m_s),
        &(disk.transpose() * frame_rate_world),
        omega3_rad_s,
        rho,
        &Conditions::PLAIN,
        PHASES,
    );
    disk * torque_disk
}

/// Angular momentum (world frame) in a rigid-body row.
fn angular_momentum(b: &Boomerang, r: &Row) -> Option<Vector3<f64>> {
    let x = r.rigid?;
    let [w, i, j, k] = x.attitude_wxyz;
    let q = UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k));
    let body =
        Matrix3::from_diagonal(&b.inertia_principal_kg_m2) * Vector3::from(x.omega_body_rad_s);
    Some(q * body)
}

/// One revolution's window: start time, mean α, the two torques' components across the
/// angular momentum, and their ratio and angle.
struct Window {
    t_s: f64,
    alpha_deg: f64,
    rigid_nm: f64,
    ideal_nm: f64,
    angle_deg: f64,
    /// The ideal top's, with the revolution's mean precession rate of L in its blade speeds.
    ideal_with_rate_nm: f64,
}

/// Consecutive one-revolution windows of a rigid flight from t = 0 to `until_s`.
fn windows(b: &Boomerang, f: &Flight, rho: f64, until_s: f64) -> Result<Vec<Window>, String> {
    let rows = &f.rows;
    let dt = rows
        .get(1)
        .map(|r| r.t_s - rows[0].t_s)
        .ok_or("a flight of one row")?;
    let mut out = Vec::new();
    let mut k = 0;
    loop {
        let l0 = angular_momentum(b, &rows[k]).ok_or("not a rigid flight")?;
        let spin = l0.norm() / b.inertia_principal_kg_m2.z;
        let n = (2.0 * PI / spin / dt).round() as usize;
        if k + n + 1 >= rows.len() || rows[k].t_s + n as f64 * dt > until_s + 1e-9 {
            break;
        }
        let l1 = angular_momentum(b, &rows[k + n]).ok_or("not a rigid flight")?;
        let mean_torque = (l1 - l0) / (rows[k + n].t_s - rows[k].t_s);
        // The mean state: the mid-window angular momentum and c.m. velocity.
        let j = k + n / 2;
        let lm = angular_momentum(b, &rows[j]).ok_or("not a rigid flight")?;
        let pos = |r: &Row| Vector3::from(r.pos_m);
        let vel = (pos(&rows[j + 1]) - pos(&rows[j - 1])) / (rows[j + 1].t_s - rows[j - 1].t_s);
        let e3 = lm.normalize();
        let spin = lm.norm() / b.inertia_principal_kg_m2.z;
        let ideal = ideal_top_torque(b, rho, &vel, &e3, spin, &Vector3::zeros());
        // L turns at L × L̇ / |L|² (its precession rate).
        let rate = lm.cross(&mean_torque) / lm.norm_squared();
        let with_rate = ideal_top_torque(b, rho, &vel, &e3, spin, &rate);
        let across = |t: Vector3<f64>| t - e3 * t.dot(&e3);
        let (a, c) = (across(mean_torque), across(ideal));
        out.push(Window {
            t_s: rows[k].t_s,
            alpha_deg: (-vel.dot(&e3) / vel.norm()).asin().to_degrees(),
            rigid_nm: a.norm(),
            ideal_nm: c.norm(),
            angle_deg: (a.dot(&c) / (a.norm() * c.norm()))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
            ideal_with_rate_nm: across(with_rate).norm(),
        });
        k += n;
    }
    Ok(out)
}

pub(super) fn wobble_torque(
    r: &Runner,
    p: &Params,
    out: &Path,
    o: &mut Outcome,
) -> Result<(), String> {
    let names = p.ss("boomerangs")?;
    let revolutions = p.f("revolutions")?;
    let until_s = revolutions / 12.0;
    let plain = AeroSettings {
        inflow: InflowModel::None,
        reversed_load: ReversedLoad::Leading,
    };
    let rigid = parse_model("rigid")?;
    let smoothed = parse_model("smoothed")?;
    let fine = r.launch(LaunchFile {
        output_interval_s: Some(2e-4),
        ..Default::default()
    })?;
    let whole = r.launch(LaunchFile::default())?;
    let mut specs = Vec::new();
    for n in &names {
        let b = r.boomerang(n)?;
        specs.push(RunSpec::new(b.clone(), fine.clone(), rigid.clone()).with_settings(plain));
        specs.push(RunSpec::new(b.clone(), whole.clone(), smoothed.clone()).with_settings(plain));
    }
    let flights = r.run(&specs);
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut csv = String::from(
        "boomerang,t_s,alpha_deg,torque_rigid_n_m,torque_ideal_top_n_m,ratio,angle_deg\n",
    );
    for (k, n) in names.iter().enumerate() {
        let b = &r.boomerang(n)?.boomerang;
        let (fr, fs) = (ok(&flights[2 * k])?, ok(&flights[2 * k + 1])?);
        let w = windows(b, fr, fine.density_kg_m3, until_s)?;
        if w.is_empty() {
            return Err(format!("{n}: no whole revolution before {until_s} s"));
        }
        for x in &w {
            let _ = writeln!(
                csv,
                "{n},{:.6},{:.4},{:.6e},{:.6e},{:.5},{:.3}",
                x.t_s,
                x.alpha_deg,
                x.rigid_nm,
                x.ideal_nm,
                x.rigid_nm / x.ideal_nm,
                x.angle_deg
            );
        }
        let ratios: Vec<f64> = w.iter().map(|x| x.rigid_nm / x.ideal_nm).collect();
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        let (lo, hi) = ratios
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, c), &x| (a.min(x), c.max(x)));
        let angle = w.iter().map(|x| x.angle_deg).sum::<f64>() / w.len() as f64;
        let rate_effect = w
            .iter()
            .map(|x| (x.ideal_with_rate_nm / x.ideal_nm - 1.0).abs())
            .fold(0.0, f64::max);
        o.fig(format!("precession_rate_effect_{n}"), rate_effect, "");
        let i = b.inertia_principal_kg_m2;
        o.fig(format!("torque_ratio_{n}"), mean, "");
        rows.push(vec![
            n.clone(),
            g((i.y - i.x) / i.z),
            format!("{} revolutions", w.len()),
            format!("{} ({}…{})", g(mean), g(lo), g(hi)),
            g(angle),
            format!("{:.1} %", 100.0 * rate_effect),
            format!("{} / {}", g(fs.touchdown().0), g(fr.touchdown().0)),
            format!("{} / {}", g(fs.max_range_m()), g(fr.max_range_m())),
        ]);
        series.push(Series {
            name: n.clone(),
            points: w.iter().map(|x| (x.t_s, x.rigid_nm / x.ideal_nm)).collect(),
        });
    }
    o.tables.push((
        format!("Mean torque across L over each revolution of the full body (ΔL/Δt, exact: gravity exerts none), against the ideal top's at the revolution's mean state; Hess's default launch, no inflow, revolutions starting in the first {:.2} s", until_s),
        cols(&["boomerang", "(I2 − I1)/I3", "windows", "ratio: mean (range)", "angle between (deg)", "largest change by the precession rate", "flight time smoothed / rigid (s)", "max range smoothed / rigid (m)"]),
        rows,
    ));
    o.line_chart(
        out,
        "wobble-torque.svg",
        "Mean torque of the wobbling body over the ideal top's, each revolution",
        "Hess's default launch, no inflow; 1 = the smoothed theory's torque".into(),
        ("t at the revolution's start (s)", "torque ratio (rigid / ideal top)"),
        &series,
        "Ratio of the torque across the angular momentum that the full body receives over each revolution to the ideal top's at the same mean state (speed, α, spin).",
    )?;
    o.csvs.push(("wobble-torque.csv".into(), csv));
    o.findings.push("The ideal top is what Hess's tables hold: the same blade elements averaged over one revolution of a body spinning exactly about its 3-axis (frame rates neglected), here at the full body's mean speed, α and spin of each revolution. Bodies with I1 = I2 (tri-blade, quad-blade) receive it to a few per cent. A two-armed body's 2/rev blade loads make it wobble, and the mean torque it receives can then differ from the ideal top's in size and direction (the table): where it does, the smoothed model precesses at the wrong rate, its α runs away from the full body's, and the flights part (the last two columns).".into());
    Ok(())
}
