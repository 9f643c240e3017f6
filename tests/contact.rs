//! Ground contact against closed forms (`boomerang::studies::contact_cases`): the Rapier model at its
//! default step, without air, on the test bodies of validation/bodies.

use boomerang::body::rapier::{GroundFriction, RapierOptions};
use boomerang::models::Compiled;
use boomerang::studies::contact_cases::{self, Plate, Rod};

fn body(name: &str) -> Compiled {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("validation/bodies/{name}.toml"));
    Compiled::load(&p).unwrap()
}

/// The plate or the disk of validation/bodies as the closed forms see it: 0.2 m across,
/// 8 mm thick.
fn flat(body: &Compiled) -> Plate<'_> {
    Plate {
        body,
        side_m: 0.2,
        thickness_m: 0.008,
    }
}

fn within(m: &contact_cases::Measured, tol: f64) {
    assert!(
        m.relative_error().abs() <= tol,
        "{} {}: {} {} against {} (closed form)",
        m.case,
        m.quantity,
        m.measured,
        m.unit,
        m.closed_form
    );
}

/// A plate sliding at 3 m/s with μ 0.5 stops after v²/(2μg) in v/(μg), to 2 %.
#[test]
fn a_sliding_plate_stops_where_coulomb_says() {
    let b = body("plate");
    let plate = flat(&b);
    for m in contact_cases::sliding_plate(&plate, 3.0, &RapierOptions::default()).unwrap() {
        within(&m, 0.02);
    }
}

/// Dropped flat from 0.5 m with e = 0.5 (and 0.3) the c.m. rises e² h, to 2 %.
#[test]
fn a_dropped_plate_rebounds_e_squared_h() {
    let b = body("plate");
    let plate = flat(&b);
    for e in [0.5, 0.3] {
        let opts = RapierOptions {
            restitution: e,
            ..Default::default()
        };
        within(
            &contact_cases::dropped_plate(&plate, 0.5, &opts).unwrap(),
            0.02,
        );
    }
}

/// A rod at 30° falling onto one end without slip (μ 1.5; 0.74 is needed) and without
/// bounce leaves with the angular velocity the angular momentum about the contact point
/// gives, to 2 % (measured −0.013 %); with Rapier's own single iteration it leaves several
/// times too fast (measured +353 %).
#[test]
fn a_falling_rod_keeps_its_angular_momentum_about_the_contact() {
    let b = body("rod");
    let rod = Rod {
        body: &b,
        length_m: 0.5,
        thickness_m: 0.01,
    };
    let opts = RapierOptions {
        friction: 1.5,
        ..Default::default()
    };
    within(
        &contact_cases::falling_rod(&rod, 30.0, 0.27, &opts).unwrap(),
        0.02,
    );
    let one = RapierOptions {
        contact_iterations: 1,
        ..opts
    };
    let m = contact_cases::falling_rod(&rod, 30.0, 0.27, &one).unwrap();
    assert!(m.relative_error() > 0.04, "{m:?}");
}

/// Spinning flat on the ground, the plate spins down at the uniform-pressure closed form
/// μ m g ⟨r⟩ / I, to 2 % (one friction budget for the face's sliding and twisting); under
/// Rapier's default (simplified) friction, which gives each piece's sliding and twisting a
/// full budget each, it spins down over twice as fast (measured 2.11 times).
#[test]
fn a_spinning_plate_spins_down_as_coulomb_under_uniform_pressure_says() {
    let b = body("plate");
    let plate = flat(&b);
    let m = contact_cases::spinning_plate(&plate, 20.0, &RapierOptions::default()).unwrap();
    within(&m, 0.02);
    let rapier = RapierOptions {
        ground_friction: GroundFriction::RapierSimplified,
        ..Default::default()
    };
    let m = contact_cases::spinning_plate(&plate, 20.0, &rapier).unwrap();
    assert!(m.measured / m.closed_form > 2.0, "{m:?}");
}

/// A disk (the 32-gon) sliding at 2 m/s and spinning at 20 rad/s (ε = v/(Rω) = 1 at the
/// start) slows as the coupled equations of the uniform disk say (Farkas et al. 2003): the
/// times to 1 % of the speed and of the spin and the distance slid each within 2 %
/// (measured +0.07 %, +0.07 %, +0.10 %), speed and spin ending together. Under Rapier's
/// default friction, where sliding and twisting each take the whole budget, both stop
/// early (measured −10.0 % and −11.2 % on the 32-gon, −7.3 % and −7.9 % on a 64-gon:
/// Rapier's budget depends on the pieces, the patch's does not).
#[test]
fn a_sliding_spinning_disk_stops_sliding_and_spinning_together() {
    let b = body("disk");
    let disk = flat(&b);
    let [slide, spin, distance] =
        contact_cases::sliding_spinning_disk(&disk, 2.0, 20.0, &RapierOptions::default()).unwrap();
    for m in [&slide, &spin, &distance] {
        within(m, 0.02);
    }
    // The closed form's own gap between the two 1 % times is 0.4 %.
    assert!(
        (slide.measured / spin.measured - 1.0).abs() < 0.01,
        "{slide:?} {spin:?}"
    );
    let rapier = RapierOptions {
        ground_friction: GroundFriction::RapierSimplified,
        ..Default::default()
    };
    let [slide, spin, _] = contact_cases::sliding_spinning_disk(&disk, 2.0, 20.0, &rapier).unwrap();
    assert!(slide.relative_error() < -0.05, "{slide:?}");
    assert!(spin.relative_error() < -0.05, "{spin:?}");
}

/// Every case's error against its closed form shrinks as the step halves from 1e-3 s to
/// the default 2.5e-4 s (the touchdown located within the step, so where it falls does
/// not matter): measured for the sliding plate's distance +0.33, +0.16, +0.08 %, the drop
/// −0.31, −0.16, −0.08 %, the rod −0.21, −0.014, −0.013 %.
#[test]
fn contact_errors_shrink_with_the_step() {
    let (plate_body, rod_body) = (body("plate"), body("rod"));
    let plate = flat(&plate_body);
    let rod = Rod {
        body: &rod_body,
        length_m: 0.5,
        thickness_m: 0.01,
    };
    let errors = |dt_s: f64| {
        let o = RapierOptions {
            dt_s,
            ..Default::default()
        };
        let slide = contact_cases::sliding_plate(&plate, 3.0, &o).unwrap()[0].relative_error();
        let bouncy = RapierOptions {
            restitution: 0.5,
            ..o
        };
        let drop = contact_cases::dropped_plate(&plate, 0.5, &bouncy)
            .unwrap()
            .relative_error();
        let grippy = RapierOptions { friction: 1.5, ..o };
        let rod = contact_cases::falling_rod(&rod, 30.0, 0.27, &grippy)
            .unwrap()
            .relative_error();
        [slide, drop, rod]
    };
    let by_dt: Vec<[f64; 3]> = [1e-3, 5e-4, 2.5e-4].into_iter().map(errors).collect();
    for k in 0..3 {
        let e: Vec<f64> = by_dt.iter().map(|x| x[k].abs()).collect();
        assert!(e[0] > e[1] && e[1] > e[2], "case {k}: {e:?}");
        assert!(e[0] < 0.02, "case {k} at 1e-3 s: {e:?}");
    }
}

/// The corner strike of the contact experiment: a corner 10° from straight below the c.m.,
/// 1 mm up, the plate falling at 2 m/s and spinning at 20 rad/s.
fn striking_corner() -> contact_cases::CornerImpact {
    contact_cases::CornerImpact {
        corner_deg: 10.0,
        gap_m: 1e-3,
        velocity_m_s: [0.0, -2.0],
        spin_rad_s: 20.0,
    }
}

/// The same strike with friction enough to stop the slip within the impact (Routh: the
/// corner sticks), e 0.5: Poisson's restitution then keeps the corner stuck, where adding
/// e times the whole compression impulse (friction included) would drive it backwards at
/// e times its first slip. The impulses and the spin after within 2 % of Routh's at the
/// default step.
#[test]
fn a_corner_whose_slip_stops_stays_stuck_through_the_restitution() {
    use boomerang::body::contact_closed_form::Slip;
    let b = body("plate");
    let plate = flat(&b);
    let corner = striking_corner();
    let o = RapierOptions {
        friction: 0.8,
        restitution: 0.5,
        ..Default::default()
    };
    let routh = contact_cases::corner_routh(&plate, &corner, &o).unwrap();
    assert!(matches!(routh.slip, Slip::Sticks(_)), "{:?}", routh.slip);
    let ms = contact_cases::corner_impact(&plate, &corner, &o).unwrap();
    for m in &ms {
        println!(
            "{} {}: {} against {} ({:+.2} %)",
            m.case,
            m.quantity,
            m.measured,
            m.closed_form,
            100.0 * m.relative_error()
        );
    }
    for m in &ms[..3] {
        within(m, 0.02);
    }
}

/// A plate in its own vertical plane, spinning at 20 rad/s and falling at 2 m/s onto a
/// corner 10° from straight below its c.m., μ 0.3, e 0.5 (the corner slides throughout):
/// the normal and friction impulses and the spin after the impact within 2 % of Routh's
/// method with Poisson's restitution at the default step (measured −0.67 %, −0.67 %,
/// +0.25 %), every error, the rebound velocity's too (−4.5 %), halving with the step.
#[test]
fn a_plate_striking_on_a_spinning_corner_leaves_as_routh_says() {
    let b = body("plate");
    let plate = flat(&b);
    let corner = striking_corner();
    let errors = |dt_s: f64| {
        let o = RapierOptions {
            dt_s,
            friction: 0.3,
            restitution: 0.5,
            ..Default::default()
        };
        let ms = contact_cases::corner_impact(&plate, &corner, &o).unwrap();
        if dt_s == RapierOptions::default().dt_s {
            for m in &ms[..3] {
                within(m, 0.02);
            }
        }
        ms.map(|m| m.relative_error().abs())
    };
    let by_dt: Vec<[f64; 4]> = [1e-3, 5e-4, 2.5e-4, 1.25e-4]
        .into_iter()
        .map(errors)
        .collect();
    for k in 0..4 {
        let e: Vec<f64> = by_dt.iter().map(|x| x[k]).collect();
        assert!(e.windows(2).all(|w| w[0] > w[1]), "quantity {k}: {e:?}");
    }
}
