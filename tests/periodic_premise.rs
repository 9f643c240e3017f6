//! The corrected smoothed theory's premise measured on full-body flights
//! (`boomerang::studies::periodic_premise`) against what the stability analysis found.

mod common;
use boomerang::body::equations::Environment;
use boomerang::flight::launch::LaunchFile;
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::studies::periodic_premise::{self, Premise, Verdict};
use boomerang::studies::stability;
use common::shipped;

fn premise_at_hess_launch(file: &str, spin_rev_s: f64) -> Premise {
    let c = Compiled::new(shipped(file));
    let l = common::launch(LaunchFile {
        spin_rev_s: Some(spin_rev_s),
        ..Default::default()
    });
    let cfg = ModelConfig::new(Model::Rigid);
    let f = models::fly(&c, &l, &cfg).unwrap();
    let env = Environment {
        density_kg_m3: l.density_kg_m3,
        ..stability::held_environment_of(&c, cfg.flight_settings(&c.boomerang, &l)).unwrap()
    };
    periodic_premise::measure(&c.rigid, &env, &f)
}

/// Hess's launch at 12 rev/s: classic-150's wobble grows along its flight (the stability
/// analysis's finding, #41), so its flight breaks the premise there; classic-140's decays,
/// so the premise's first two conditions hold and the transient's e-folding time is finite.
#[test]
fn the_premise_fails_where_the_wobble_grows() {
    let open = premise_at_hess_launch("classic-150.toml", 12.0);
    println!("classic-150: {open:?}, {}", open.verdict().name());
    assert!(open.revolutions >= 3, "{open:?}");
    assert!(
        matches!(open.verdict(), Verdict::WobbleGrows | Verdict::FlipBoundary),
        "{open:?}"
    );
    let closed = premise_at_hess_launch("classic-140.toml", 12.0);
    println!("classic-140: {closed:?}, {}", closed.verdict().name());
    assert!(closed.revolutions >= 3, "{closed:?}");
    assert_eq!(
        (closed.without_periodic, closed.growing),
        (0, 0),
        "{closed:?}"
    );
    assert!(
        closed.settle_revolutions.is_finite() && closed.settle_revolutions > 0.0,
        "{closed:?}"
    );
    assert!(closed.drift_per_revolution > 0.0, "{closed:?}");
}

/// Why the corrected theory departs, measured on the loads (no inflow): on naca4410-xfoil
/// (XFOIL polars at three Reynolds numbers) the periodic tables, taken at one speed, miss
/// the full body's revolution-mean in-plane torque by far more than the periodic motion
/// solved at each revolution's own speed does, and the speed is the largest part of it; on
/// classic-110's return launch (Reynolds-free sections) the tables hold the body's loads
/// as the solved motion does, and the speed part is nil.
#[test]
fn the_loads_say_where_the_tables_depart() {
    use boomerang::flight::launch::Launch;
    use boomerang::model::settings::ReversedLoad;
    let check = |file: &str, launch: Option<&str>| {
        let c = Compiled::new(shipped(file));
        let path = launch.map(|l| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("boomerangs/launches/{l}"))
        });
        let (lf, name) = boomerang::flight::launch::base_file(path.as_deref()).unwrap();
        let l = Launch::resolve(&lf, &name).unwrap();
        let r = periodic_premise::check_launch(&c, &l, ReversedLoad::Upstream).unwrap();
        println!("{file} {launch:?}: {r:?}");
        r
    };
    let xfoil = check("naca4410-xfoil.toml", None);
    assert!(xfoil.revolutions >= 10, "{xfoil:?}");
    assert!(
        xfoil.torque_in_plane_rel > 2.0 * xfoil.exact_torque_in_plane_rel,
        "{xfoil:?}"
    );
    assert!(
        xfoil.speed_torque_in_plane_rel > 3.0 * xfoil.interpolation_torque_in_plane_rel,
        "{xfoil:?}"
    );
    let classic = check("classic-110.toml", Some("classic-110-return.toml"));
    assert!(classic.revolutions >= 10, "{classic:?}");
    assert!(
        classic.speed_torque_in_plane_rel < 0.01 * classic.exact_torque_in_plane_rel,
        "{classic:?}"
    );
    assert!(
        (classic.torque_in_plane_rel - classic.exact_torque_in_plane_rel).abs()
            < 0.2 * classic.exact_torque_in_plane_rel,
        "{classic:?}"
    );
}
