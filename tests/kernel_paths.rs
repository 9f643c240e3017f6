//! Issue 47: the packed kernel's AVX path gives the portable path's bits, on every shipped
//! boomerang: its wrench at many states, short flights of the full-body models, and the
//! tables' phase averages.
//! Where the CPU has no AVX there is nothing to compare, and the tests say so.

mod common;
use common::launch;

use boomerang::aero::kernel_path::{with_path, KernelPath};
use boomerang::aero::{Conditions, InflowField, Wrench};
use boomerang::flight::launch::LaunchFile;
use boomerang::model::settings::{InflowModel, ReversedLoad};
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::smoothed::tables::AeroTables;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

fn shipped_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{}", dir.display());
    files
}

fn avx_present() -> bool {
    let ok = KernelPath::Avx.available();
    if !ok {
        println!("skipped: this CPU has no AVX, so only the portable path runs");
    }
    ok
}

/// Every bit of a wrench.
fn bits(w: &Wrench) -> Vec<u64> {
    [w.force_n, w.torque_nm, w.section_torque_nm]
        .iter()
        .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        .collect()
}

/// xorshift64*, in [−1, 1).
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

#[test]
fn the_avx_kernel_gives_the_portable_kernels_bits() {
    if !avx_present() {
        return;
    }
    let mut seed = 0x9E37_79B9_7F4A_7C15;
    let conditions = [
        Conditions::PLAIN,
        Conditions {
            inflow: Some(InflowField {
                v0_m_s: 0.8,
                gradient_per_s: Vector3::new(3.0, -2.0, 0.5),
            }),
            reversed_load: ReversedLoad::Upstream,
            reynolds_scale: 1.0,
        },
    ];
    let mut compared = 0;
    for f in shipped_files() {
        let c = Compiled::load(&f).unwrap();
        let packed = &c.rigid.packed_aero;
        // At rest, straight down, and states across flow reversal, stall and hover.
        let mut states = vec![
            (Vector3::zeros(), Vector3::zeros()),
            (Vector3::new(0.0, 0.0, -7.0), Vector3::zeros()),
        ];
        for _ in 0..300 {
            let mut r = || uniform(&mut seed);
            states.push((
                Vector3::new(30.0 * r(), 30.0 * r(), 10.0 * r()),
                Vector3::new(20.0 * r(), 20.0 * r(), 120.0 * r()),
            ));
        }
        for (v, w) in &states {
            // The modes of a nearby state, so that some elements hold the other side.
            let held = packed.flow_modes(&(v * 0.9), w, ReversedLoad::Upstream);
            for cond in &conditions {
                let on = |path| {
                    with_path(path, || {
                        let free = packed.wrench(v, w, 1.2, cond);
                        let modes = held
                            .as_ref()
                            .map(|m| packed.wrench_in_modes(v, w, 1.2, cond, m));
                        (bits(&free), modes.as_ref().map(bits))
                    })
                };
                let (portable, avx) = (on(KernelPath::Portable), on(KernelPath::Avx));
                assert_eq!(portable, avx, "{}: v {v:?}, ω {w:?}, {cond:?}", f.display());
                compared += 1;
            }
        }
    }
    assert!(compared > 5000);
}

/// A short flight (0.6 s) of each full-body model, default and plain aerodynamics.
#[test]
fn full_body_flights_are_the_same_bits_on_both_paths() {
    if !avx_present() {
        return;
    }
    let l = launch(LaunchFile {
        t_max_s: Some(0.6),
        ..Default::default()
    });
    for f in shipped_files() {
        let c = Compiled::load(&f).unwrap();
        for model in [Model::Rigid, Model::Rapier, Model::RigidSymmetric] {
            for plain in [false, true] {
                let mut cfg = ModelConfig::new(model);
                if plain {
                    cfg.inflow = Some(InflowModel::None);
                    cfg.reversed_load = Some(ReversedLoad::Leading);
                }
                let fly = |path| {
                    let flight = with_path(path, || models::fly(&c, &l, &cfg).unwrap());
                    // Debug prints each f64 in its shortest exact form: equal text, equal bits.
                    let rows = format!("{:?}", flight.rows);
                    (rows, flight.rhs_evals_total, flight.rows.len())
                };
                let (portable, avx) = (fly(KernelPath::Portable), fly(KernelPath::Avx));
                assert!(
                    portable.2 > 10,
                    "{}: {model:?}: {} rows",
                    f.display(),
                    portable.2
                );
                assert!(
                    portable == avx,
                    "{}: {model:?} (plain {plain}): the flights differ ({} and {} rows, {} and {} evaluations)",
                    f.display(),
                    portable.2,
                    avx.2,
                    portable.1,
                    avx.1
                );
            }
        }
    }
}

/// The tables (default aerodynamics: inflow balanced at every mesh point) built on one
/// thread on each path: the same bits, on a Hess-profile and a section-data boomerang.
#[test]
fn tables_are_the_same_bits_on_both_paths() {
    if !avx_present() {
        return;
    }
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for name in ["hess-6402", "naca4410-xfoil"] {
        let b = common::shipped(&format!("{name}.toml"));
        // On the pool's one thread, where the path's override holds for the whole build.
        let build = |path| {
            one.install(|| {
                with_path(path, || {
                    let t = AeroTables::default_mesh_with(&b, &b.aero_defaults).unwrap();
                    format!("{t:?}")
                })
            })
        };
        let (portable, avx) = (build(KernelPath::Portable), build(KernelPath::Avx));
        assert!(portable.len() > 1000, "{name}");
        assert!(
            portable == avx,
            "{name}: the tables differ between the paths"
        );
    }
}

/// The override forces the portable path in a fresh process (`BOOMERANG_KERNEL=portable`),
/// and `bench` says which path flights use.
#[test]
fn the_environment_forces_the_portable_path() {
    let run = |value: Option<&str>| {
        let mut cmd = std::process::Command::new(common::exe());
        cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["bench", "--kernel-only"]);
        match value {
            Some(v) => cmd.env("BOOMERANG_KERNEL", v),
            None => cmd.env_remove("BOOMERANG_KERNEL"),
        };
        common::text(&cmd.output().unwrap())
    };
    let forced = run(Some("portable"));
    assert!(
        forced.contains("on the portable path, which flights use"),
        "{forced}"
    );
    let default = run(None);
    let expected = if KernelPath::Avx.available() {
        "on the avx path, which flights use"
    } else {
        "on the portable path, which flights use"
    };
    assert!(default.contains(expected), "{default}");
}
