//! Closed-form ground-contact cases, flown in the Rapier model without air (the same
//! adapter, contact shapes and solver settings as every flight): a plate sliding to rest
//! under Coulomb friction, a plate dropped flat with restitution e, a thin rod falling onto
//! one end without slip, a plate spinning flat on the ground, a disk sliding and spinning
//! (the coupled stop of Farkas et al. 2003). Each returns what the run measured beside the
//! closed form (`body::contact_closed_form`).

use crate::body::contact_closed_form::{
    routh_impact, slide_spin_stop, square_mean_lever_m, ImpactOutcome, PlanarImpact, SlideSpin,
    Slip,
};
use crate::body::rapier::RapierOptions;
use crate::flight::launch::{hess_default, Launch, LaunchFile};
use crate::flight::record::{Flight, Row};
use crate::models::{self, Compiled, Model, ModelConfig};
use crate::Error;
use nalgebra::Vector3;
use std::path::Path;

/// One measurement against its closed form.
#[derive(Debug, Clone)]
pub struct Measured {
    pub case: &'static str,
    pub quantity: &'static str,
    pub unit: &'static str,
    pub measured: f64,
    pub closed_form: f64,
}

impl Measured {
    pub fn relative_error(&self) -> f64 {
        self.measured / self.closed_form - 1.0
    }
}

/// A flat test body (plate or disk): the body and its thickness (from its file); `side_m`
/// is the square plate's side (unused for the disk).
pub struct Plate<'a> {
    pub body: &'a Compiled,
    pub side_m: f64,
    pub thickness_m: f64,
}

/// A thin rod of square section.
pub struct Rod<'a> {
    pub body: &'a Compiled,
    pub length_m: f64,
    pub thickness_m: f64,
}

/// Row spacing of the cases (s): fine enough to fit a deceleration and find an apex.
const ROW_INTERVAL_S: f64 = 2.5e-4;

fn fly(body: &Compiled, launch: LaunchFile, opts: &RapierOptions) -> Result<Flight, Error> {
    let l = Launch::resolve(
        &hess_default().overridden_by(&LaunchFile {
            output_interval_s: Some(ROW_INTERVAL_S),
            ..launch
        }),
        Path::new("contact case"),
    )?;
    let mut cfg = ModelConfig::new(Model::Rapier);
    cfg.aero = false;
    cfg.rapier = *opts;
    models::fly(body, &l, &cfg)
}

/// At rest on its face: the body's 3-axis vertical, its lowest point `gap_m` above the
/// ground, with a horizontal speed and a body angular velocity.
fn flat(plate: &Plate, gap_m: f64, speed_m_s: f64, omega: [f64; 3], t_max_s: f64) -> LaunchFile {
    let half = plate.thickness_m / 2.0;
    LaunchFile {
        theta_deg: Some(0.0),
        alpha_deg: Some(0.0),
        speed_m_s: Some(speed_m_s.max(1e-6)),
        omega_body_rad_s: Some(omega),
        position_m: Some([0.0, 0.0, half + gap_m]),
        t_max_s: Some(t_max_s),
        ..Default::default()
    }
}

/// The slope and intercept of the least-squares line through `pts`.
fn line_fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / n, sy / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

fn first_contact_t_s(f: &Flight) -> f64 {
    f.impact
        .as_ref()
        .and_then(|i| i.first_contact_t_s)
        .unwrap_or(f64::NAN)
}

/// A plate sliding flat at `speed_m_s` with friction μ: it stops after v²/(2μg) in v/(μg).
/// The stopping time is the zero of a line fitted to the speed between 90 % and 10 % of
/// the start (the constant deceleration), the distance the rest point's.
pub fn sliding_plate(
    plate: &Plate,
    speed_m_s: f64,
    opts: &RapierOptions,
) -> Result<[Measured; 2], Error> {
    let f = fly(
        plate.body,
        flat(plate, 1e-6, speed_m_s, [0.0; 3], 5.0),
        opts,
    )?;
    let g = crate::G_M_S2;
    let pts: Vec<(f64, f64)> = f
        .rows
        .iter()
        .filter(|r| (0.1 * speed_m_s..0.9 * speed_m_s).contains(&r.speed_m_s))
        .map(|r| (r.t_s, r.speed_m_s))
        .collect();
    let (slope, intercept) = line_fit(&pts);
    let d = f.distance_from_thrower_m();
    Ok([
        Measured {
            case: "sliding plate",
            quantity: "stopping distance",
            unit: "m",
            measured: d,
            closed_form: speed_m_s.powi(2) / (2.0 * opts.friction * g),
        },
        Measured {
            case: "sliding plate",
            quantity: "stopping time",
            unit: "s",
            measured: -intercept / slope,
            closed_form: speed_m_s / (opts.friction * g),
        },
    ])
}

/// A plate dropped flat from rest, its face `drop_m` above the ground: the centre of mass
/// rises e² h above where it touched (the apex before the next contact).
pub fn dropped_plate(plate: &Plate, drop_m: f64, opts: &RapierOptions) -> Result<Measured, Error> {
    let f = fly(plate.body, flat(plate, drop_m, 0.0, [0.0; 3], 3.0), opts)?;
    let t_contact = first_contact_t_s(&f);
    let z_contact = f
        .impact
        .as_ref()
        .and_then(|i| i.first_contact_cm_m)
        .map_or(f64::NAN, |p| p[2]);
    let flight_time = 2.0 * opts.restitution * (2.0 * drop_m / crate::G_M_S2).sqrt();
    let apex = f
        .rows
        .iter()
        .filter(|r| r.t_s > t_contact && r.t_s < t_contact + flight_time * 0.9)
        .map(|r| r.pos_m[2])
        .fold(z_contact, f64::max);
    Ok(Measured {
        case: "dropped plate",
        quantity: "rebound of the c.m.",
        unit: "m",
        measured: apex - z_contact,
        closed_form: opts.restitution.powi(2) * drop_m,
    })
}

/// A thin rod (length, thickness) inclined at `incline_deg`, dropped from rest so that its
/// lower end falls `drop_m`, hitting without slip or bounce: the angular momentum about the
/// contact point is kept, so ω = m v Δx / (I + m |r|²) with Δx the contact point's
/// horizontal distance from the c.m. and r its distance (I about the rotation axis, from the
/// model). Measured just after the impact: a line fitted to |ω| 1–6 ms after the contact
/// (the rod pivots on its end, gravity turning it faster) taken back to the contact.
pub fn falling_rod(
    rod: &Rod,
    incline_deg: f64,
    drop_m: f64,
    opts: &RapierOptions,
) -> Result<Measured, Error> {
    let (length_m, thickness_m) = (rod.length_m, rod.thickness_m);
    let beta = incline_deg.to_radians();
    let half_rise = 0.5 * length_m * beta.sin() + 0.5 * thickness_m * beta.cos();
    let launch = LaunchFile {
        theta_deg: Some(incline_deg),
        psi_deg: Some(0.0),
        spin_phase_deg: Some(90.0),
        alpha_deg: Some(0.0),
        speed_m_s: Some(1e-6),
        omega_body_rad_s: Some([0.0; 3]),
        position_m: Some([0.0, 0.0, half_rise + drop_m]),
        t_max_s: Some(2.0),
        ..Default::default()
    };
    let f = fly(rod.body, launch, opts)?;
    let t_contact = first_contact_t_s(&f);
    let pts: Vec<(f64, f64)> = rows_between(&f, t_contact + 1e-3, t_contact + 6e-3)
        .filter_map(|r| {
            r.rigid
                .map(|x| (r.t_s - t_contact, Vector3::from(x.omega_body_rad_s).norm()))
        })
        .collect();
    let (_, omega_at_contact) = line_fit(&pts);
    let b = &rod.body.boomerang;
    let m = b.mass_kg;
    let i_axis = b.inertia_principal_kg_m2.y;
    let dx = 0.5 * length_m * beta.cos() - 0.5 * thickness_m * beta.sin();
    let r2 = 0.25 * (length_m * length_m + thickness_m * thickness_m);
    let v = (2.0 * crate::G_M_S2 * drop_m).sqrt();
    Ok(Measured {
        case: "falling rod",
        quantity: "angular velocity after impact",
        unit: "rad/s",
        measured: omega_at_contact,
        closed_form: m * v * dx / (i_axis + m * r2),
    })
}

fn rows_between(f: &Flight, from_s: f64, to_s: f64) -> impl Iterator<Item = &Row> {
    f.rows
        .iter()
        .filter(move |r| r.t_s >= from_s && r.t_s <= to_s)
}

/// A square plate spinning flat on the ground from ω0: the spin falls at a constant rate,
/// against the uniform-pressure closed form dω/dt = μ m g ⟨r⟩ / I with ⟨r⟩ the mean
/// distance of the area from the centre (`square_mean_lever_m`, 0.383 s). The rate is the
/// slope of a line fitted to |ω| between 90 % and 20 % of ω0.
pub fn spinning_plate(
    plate: &Plate,
    omega0_rad_s: f64,
    opts: &RapierOptions,
) -> Result<Measured, Error> {
    let f = fly(
        plate.body,
        flat(plate, 1e-6, 0.0, [0.0, 0.0, omega0_rad_s], 5.0),
        opts,
    )?;
    let pts: Vec<(f64, f64)> = f
        .rows
        .iter()
        .filter_map(|r| r.rigid.map(|x| (r.t_s, x.omega_body_rad_s[2].abs())))
        .filter(|(_, w)| (0.2 * omega0_rad_s..0.9 * omega0_rad_s).contains(w))
        .collect();
    let (slope, _) = line_fit(&pts);
    let b = &plate.body.boomerang;
    let per_lever = opts.friction * crate::G_M_S2 * b.mass_kg / b.inertia_principal_kg_m2.z;
    Ok(Measured {
        case: "spinning plate",
        quantity: "spin-down rate",
        unit: "rad/s²",
        measured: -slope,
        closed_form: per_lever * square_mean_lever_m(plate.side_m),
    })
}

/// When a quantity of the rows first falls to `level` (linear between rows).
fn falls_to(rows: &[Row], level: f64, value: impl Fn(&Row) -> f64) -> f64 {
    rows.windows(2)
        .find(|w| value(&w[0]) > level && value(&w[1]) <= level)
        .map_or(f64::NAN, |w| {
            let (a, b) = (value(&w[0]), value(&w[1]));
            w[0].t_s + (w[1].t_s - w[0].t_s) * (a - level) / (a - b)
        })
}

/// The fraction of speed and spin whose fall the disk case times.
pub const DISK_STOP_FRACTION: f64 = 0.01;

/// A disk (the 32-gon of validation/bodies) sliding flat at v0 and spinning at ω0:
/// against the coupled equations of the uniform disk (`slide_spin_stop`, radius √(A/π) of
/// the planform's area, I3 from the model), the times at which the speed and the spin
/// have fallen to 1 % and the distance slid to rest. Without the coupling the spin would
/// stop long before the slide.
pub fn sliding_spinning_disk(
    disk: &Plate,
    v0_m_s: f64,
    omega0_rad_s: f64,
    opts: &RapierOptions,
) -> Result<[Measured; 3], Error> {
    let f = fly(
        disk.body,
        flat(disk, 1e-6, v0_m_s, [0.0, 0.0, omega0_rad_s], 5.0),
        opts,
    )?;
    let q = DISK_STOP_FRACTION;
    let slide_t = falls_to(&f.rows, q * v0_m_s, |r| r.speed_m_s);
    let spin_t = falls_to(&f.rows, q * omega0_rad_s, |r| {
        r.rigid.map_or(f64::NAN, |x| x.omega_body_rad_s[2].abs())
    });
    let b = &disk.body.boomerang;
    let radius = (b.area_m2 / std::f64::consts::PI).sqrt();
    let stop = slide_spin_stop(
        &SlideSpin {
            v0_m_s,
            omega0_rad_s,
            radius_m: radius,
            i_over_m_r2: b.inertia_principal_kg_m2.z / (b.mass_kg * radius * radius),
            friction: opts.friction,
            g_m_s2: crate::G_M_S2,
        },
        q,
    );
    let case = "disk sliding and spinning";
    Ok([
        Measured {
            case,
            quantity: "time to 1 % of the speed",
            unit: "s",
            measured: slide_t,
            closed_form: stop.slide_t_s,
        },
        Measured {
            case,
            quantity: "time to 1 % of the spin",
            unit: "s",
            measured: spin_t,
            closed_form: stop.spin_t_s,
        },
        Measured {
            case,
            quantity: "distance slid",
            unit: "m",
            measured: f.distance_from_thrower_m(),
            closed_form: stop.distance_m,
        },
    ])
}

/// The oblique impact: a plate in a vertical plane, spinning about its normal, dropped onto
/// a corner (the planform vertex farthest from the c.m.) that points `corner_deg` from
/// straight below the c.m. (towards +x), the corner `gap_m` above the ground, the c.m.
/// moving at (v_x, v_z) = `velocity_m_s` and spinning at `spin_rad_s` (counter-clockwise
/// from x to z).
pub struct CornerImpact {
    pub corner_deg: f64,
    pub gap_m: f64,
    pub velocity_m_s: [f64; 2],
    pub spin_rad_s: f64,
}

/// The planform vertex farthest from the c.m. (a corner): its distance and its angle in
/// the body 1–2 plane.
fn farthest_corner(body: &Compiled) -> (f64, f64) {
    body.boomerang
        .pieces
        .iter()
        .flat_map(|p| p.vertices_body_m.iter())
        .map(|v| (v.x.hypot(v.y), v.y.atan2(v.x)))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// When the free flight brings the corner down to the ground, and the corner's angle from
/// straight below there (gravity on the c.m., the spin turning the corner).
fn corner_touch(c: &CornerImpact, distance_m: f64, g: f64) -> (f64, f64) {
    let phi0 = c.corner_deg.to_radians();
    let z0 = distance_m * phi0.cos() + c.gap_m;
    let height = |t: f64| {
        z0 + c.velocity_m_s[1] * t - 0.5 * g * t * t - distance_m * (phi0 + c.spin_rad_s * t).cos()
    };
    let (mut lo, mut hi) = (0.0, 1e-3);
    while height(hi) > 0.0 && hi < 1.0 {
        hi *= 2.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if height(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (hi, phi0 + c.spin_rad_s * hi)
}

/// The plate's launch for the corner impact: in the world x–z plane (θ 90°), its in-plane
/// angle ψ + phase putting the corner `corner_deg` from below, the velocity along −ξ.
fn corner_launch(c: &CornerImpact, distance_m: f64, corner_angle: f64) -> LaunchFile {
    let [vx, vz] = c.velocity_m_s;
    let psi = (-vz).atan2(-vx);
    let in_plane = 1.5 * std::f64::consts::PI + c.corner_deg.to_radians() - corner_angle;
    LaunchFile {
        theta_deg: Some(90.0),
        phi_deg: Some(0.0),
        psi_deg: Some(psi.to_degrees()),
        spin_phase_deg: Some((in_plane - psi).to_degrees()),
        alpha_deg: Some(0.0),
        speed_m_s: Some(vx.hypot(vz)),
        omega_body_rad_s: Some([0.0, 0.0, c.spin_rad_s]),
        position_m: Some([
            0.0,
            0.0,
            distance_m * c.corner_deg.to_radians().cos() + c.gap_m,
        ]),
        t_max_s: Some(0.05),
        ..Default::default()
    }
}

/// The corner impact's case refused: what it needs and what it got.
fn corner_case_error(expected: &str, got: String) -> Error {
    Error::Input(crate::InputError::Field {
        file: "contact case".into(),
        field: "corner impact".into(),
        expected: expected.into(),
        got,
    })
}

/// Routh's impact for the corner case (`corner_impact`'s closed form).
pub fn corner_routh(
    plate: &Plate,
    c: &CornerImpact,
    opts: &RapierOptions,
) -> Result<ImpactOutcome, Error> {
    Ok(corner_strike(plate, c, opts)?.0)
}

/// Routh's impact where the free flight brings the corner down, with the touch's time, the
/// c.m.'s velocity there, the corner's distance and its planform angle.
#[allow(clippy::type_complexity)]
fn corner_strike(
    plate: &Plate,
    c: &CornerImpact,
    opts: &RapierOptions,
) -> Result<(ImpactOutcome, (f64, [f64; 2], f64, f64)), Error> {
    let g = crate::G_M_S2;
    if plate.body.rigid.spin_sign < 0.0 {
        return Err(corner_case_error(
            "a right-handed body",
            "a left-handed one (flown mirrored)".into(),
        ));
    }
    let (distance_m, corner_angle) = farthest_corner(plate.body);
    let (t_touch, phi) = corner_touch(c, distance_m, g);
    let b = &plate.body.boomerang;
    let before = [c.velocity_m_s[0], c.velocity_m_s[1] - g * t_touch];
    let out = routh_impact(&PlanarImpact {
        mass_kg: b.mass_kg,
        inertia_kg_m2: b.inertia_principal_kg_m2.z,
        contact_m: [distance_m * phi.sin(), -distance_m * phi.cos()],
        velocity_m_s: before,
        omega_rad_s: c.spin_rad_s,
        friction: opts.friction,
        restitution: opts.restitution,
    })
    .ok_or_else(|| {
        corner_case_error(
            "an impact whose compression ends",
            "a normal velocity that never stops falling (Painlevé's jam)".into(),
        )
    })?;
    Ok((out, (t_touch, before, distance_m, corner_angle)))
}

/// Routh's impact (`routh_impact`) against the plate flown onto its corner: the normal and
/// the friction impulse (m times the c.m.'s velocity change), the spin just after and the
/// c.m.'s vertical velocity just after (the rebound, a small difference of two large
/// velocities), read from the free flight 1–5 ms after the touch (the spin constant, x
/// linear in t, z + g t²/2 linear) and taken back to the touch. The slip may keep its
/// direction or stop (the adapter's restitution phase is an implicit Coulomb step, Routh's
/// end state in both), not reverse.
pub fn corner_impact(
    plate: &Plate,
    c: &CornerImpact,
    opts: &RapierOptions,
) -> Result<[Measured; 4], Error> {
    let g = crate::G_M_S2;
    let (out, struck) = corner_strike(plate, c, opts)?;
    let (t_touch, before, distance_m, corner_angle) = struck;
    if matches!(out.slip, Slip::Reverses(_)) {
        return Err(corner_case_error(
            "a slip that keeps its direction or stops (the adapter's restitution is an implicit Coulomb step)",
            format!("{:?} (Routh's method)", out.slip),
        ));
    }
    let b = &plate.body.boomerang;
    let f = fly(plate.body, corner_launch(c, distance_m, corner_angle), opts)?;
    let from = t_touch + opts.dt_s.max(5e-4) * 2.0;
    let after: Vec<&Row> = rows_between(&f, from, from + 4e-3).collect();
    if after.len() < 3 || after.iter().any(|r| r.rigid.is_none_or(|x| x.contact)) {
        return Err(corner_case_error(
            "the plate flying free for 4 ms after the impact",
            format!("a contact or too few rows from {from} s"),
        ));
    }
    let spin = after
        .iter()
        .filter_map(|r| r.rigid.map(|x| x.omega_body_rad_s[2]))
        .sum::<f64>()
        / after.len() as f64;
    let fit = |value: &dyn Fn(&Row) -> f64| {
        let pts: Vec<(f64, f64)> = after.iter().map(|r| (r.t_s - t_touch, value(r))).collect();
        line_fit(&pts).0
    };
    let vx = fit(&|r| r.pos_m[0]);
    let vz = fit(&|r| r.pos_m[2] + 0.5 * g * (r.t_s - t_touch).powi(2));
    let case = "plate striking on a spinning corner";
    let m = |quantity, unit, measured, closed_form| Measured {
        case,
        quantity,
        unit,
        measured,
        closed_form,
    };
    let mass = b.mass_kg;
    Ok([
        m(
            "normal impulse",
            "N s",
            mass * (vz - before[1]),
            out.impulse_n_s[1],
        ),
        m(
            "friction impulse",
            "N s",
            mass * (vx - before[0]),
            out.impulse_n_s[0],
        ),
        m("spin after impact", "rad/s", spin, out.omega_rad_s),
        m(
            "vertical velocity after impact",
            "m/s",
            vz,
            out.velocity_m_s[1],
        ),
    ])
}
