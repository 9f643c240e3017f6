//! `boomerang bench`: figures of cost, printed.

use super::args::*;
use super::bench_floor;
use super::commands::resolve_launch;
use boomerang::aero::kernel_path::{self, with_path, KernelPath};
use boomerang::body::rapier::{self, RapierOptions};
use boomerang::flight::launch::Launch;
use boomerang::flight::record::Flight;
use boomerang::model::settings::{AeroSettings, InflowModel, ReversedLoad};
use boomerang::models::{self, Compiled, Model, ModelConfig};
use boomerang::smoothed::hess::{CoefficientSource, SmoothedModel};
use boomerang::smoothed::tables::AeroTables;
use boomerang::Error;
use std::path::Path;

pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// What `bench` measured, for `--speed-goals`.
pub(super) struct Figures {
    pub kernel: KernelTimes,
    /// The default tables (default aerodynamics) built on one core (s).
    pub tables_one_s: f64,
    pub floors: Vec<bench_floor::Work>,
    pub integrator_s: f64,
}

pub(super) fn bench(file: &Path, repeats: usize) -> Result<Figures, Error> {
    use std::time::Instant;
    let c = Compiled::load(file)?;
    let b = &c.boomerang;
    let repeats = repeats.max(3);
    let defaults = b.aero_defaults;
    let plain = AeroSettings::PLAIN;
    let time_tables = |settings: &AeroSettings| -> Result<Vec<f64>, Error> {
        (0..repeats.min(21))
            .map(|_| {
                let t0 = Instant::now();
                std::hint::black_box(AeroTables::default_mesh_with(b, settings)?);
                Ok(t0.elapsed().as_secs_f64())
            })
            .collect()
    };
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::Io(e.to_string()))?;
    println!(
        "machine: {} logical cores, {} {}",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        std::env::consts::OS,
        std::env::consts::ARCH
    );
    println!(
        "boomerang {}: {} blade elements; default launch θ = 90°, ψ = −20°; default aerodynamics: {defaults}",
        b.name,
        b.aero.elements.len()
    );
    let launch = resolve_launch(None, &LaunchFlags::default())?;
    let mut floors = Vec::new();
    let mut tables_one_s = f64::NAN;
    for (label, settings) in [("no inflow, load leading", plain), ("default", defaults)] {
        let build = time_tables(&settings)?;
        let n_timed = build.len();
        let (build_s, build_one_s) = (
            median(build),
            median(one_thread.install(|| time_tables(&settings))?),
        );
        println!(
            "default tables (8 × 6), {label}, median of {n_timed}: {:.3} ms on {} threads, {:.3} ms on one",
            1e3 * build_s,
            rayon::current_num_threads(),
            1e3 * build_one_s
        );
        let tables = c.tables(&settings)?;
        if settings == defaults {
            tables_goal(b, &settings, &tables, build_one_s, repeats)?;
            tables_one_s = build_one_s;
        }
        let model = SmoothedModel::new(b, CoefficientSource::Tables((*tables).clone()));
        let mut evals = 0;
        let fly: Vec<f64> = (0..repeats)
            .map(|_| {
                let t0 = Instant::now();
                let f = model.fly(&launch).expect("default flight");
                evals = f.rhs_evals_total;
                t0.elapsed().as_secs_f64()
            })
            .collect();
        let t_fly = median(fly);
        if settings == defaults {
            floors.push(bench_floor::Work {
                label: "smoothed, default aerodynamics".into(),
                measured_s: t_fly,
                evals,
                eval_cost_s: bench_floor::table_eval_s(&tables),
                eval_what: "table lookup",
                rapier_steps: None,
                rhs_cost_s: Some(bench_floor::smoothed_rhs_s(&model, &launch)),
                rest_what: bench_floor::DRIVER,
            });
        }
        println!(
            "smoothed flight, {label}, median of {repeats}: {:.1} µs ({:.0} flights/s), {evals} evaluations of the equations",
            1e6 * t_fly,
            1.0 / t_fly
        );
    }
    let periodic = periodic_tables_cost(&c, &one_thread, &launch, &mut floors)?;
    let (kernel, floors, integrator_s) = bench_rigid(&c, &launch, floors, &periodic)?;
    Ok(Figures {
        kernel,
        tables_one_s,
        floors,
        integrator_s,
    })
}

/// The periodic-motion tables' one-core build: its time and its counted work.
struct PeriodicBuild {
    one_core_s: f64,
    points: usize,
    /// Right-hand sides of the held equations (and wrenches) its solves evaluated.
    evaluations: usize,
    /// One of those right-hand sides timed alone (s), where one was found to time.
    rhs_s: Option<f64>,
}

impl PeriodicBuild {
    /// Against its floor: each evaluation one kernel (`kernel_s`) and the integrator's
    /// arithmetic (DOPRI5's, which is more than the solves' RK4).
    fn work(&self, kernel_s: f64) -> bench_floor::Work {
        bench_floor::Work {
            label: format!(
                "periodic-motion tables (one build on one core, {} mesh points), default aerodynamics",
                self.points
            ),
            measured_s: self.one_core_s,
            evals: self.evaluations as u64,
            eval_cost_s: kernel_s,
            eval_what: "kernel",
            rapier_steps: None,
            rhs_cost_s: self.rhs_s,
            rest_what: "the solves' own work (RK4's steps, the replayed flow-reversal sides of the monodromy's flows, Newton's linear algebra)",
        }
    }
}

/// The corrected smoothed theory's tables (`smoothed-periodic`): one build on the pool and
/// one on one thread (each a periodic solve per mesh point, so seconds, not milliseconds),
/// with the right-hand sides they evaluated.
fn periodic_tables_cost(
    c: &Compiled,
    one_thread: &rayon::ThreadPool,
    launch: &Launch,
    floors: &mut Vec<bench_floor::Work>,
) -> Result<PeriodicBuild, Error> {
    let density_kg_m3 = &launch.density_kg_m3;
    use boomerang::studies::periodic_tables;
    use std::time::Instant;
    let settings = c.boomerang.aero_defaults;
    let time = || -> Result<(f64, usize, usize, usize), Error> {
        let t0 = Instant::now();
        let (t, evaluations) = periodic_tables::build_counted(c, &settings, *density_kg_m3)?;
        let missing = t.missing.iter().filter(|m| m.is_some()).count();
        Ok((
            t0.elapsed().as_secs_f64(),
            t.values.len(),
            missing,
            evaluations,
        ))
    };
    let (pool_s, points, missing, evaluations) = time()?;
    let (one_s, ..) = one_thread.install(time)?;
    println!(
        "periodic-motion tables (smoothed-periodic, default aerodynamics, the ordinary tables already built; one build each): {pool_s:.2} s on {} threads, {one_s:.2} s on one ({:.0} ms for each of {points} mesh points); {missing} points without a periodic motion; {evaluations} right-hand sides of the held equations ({:.0} per mesh point, RK4 flows of one period each), {:.2} µs each on one core",
        rayon::current_num_threads(),
        1e3 * one_s / points.max(1) as f64,
        evaluations as f64 / points.max(1) as f64,
        1e6 * one_s / evaluations.max(1) as f64,
    );
    // A flight on them, as the smoothed model's is timed (tables built: the cost per flight).
    let cfg = ModelConfig {
        tables: Some(std::sync::Arc::new(periodic_tables::build(
            c,
            &settings,
            *density_kg_m3,
        )?)),
        ..ModelConfig::new(Model::SmoothedPeriodic)
    };
    let mut evals = 0;
    let times: Vec<f64> = (0..5)
        .map(|_| {
            let t0 = Instant::now();
            let f = models::fly(c, launch, &cfg)?;
            evals = f.rhs_evals_total;
            Ok(t0.elapsed().as_secs_f64())
        })
        .collect::<Result<_, Error>>()?;
    let tables = cfg.tables.as_ref().expect("tables");
    let model = boomerang::smoothed::hess::SmoothedModel::new(
        &c.boomerang,
        boomerang::smoothed::hess::CoefficientSource::Tables((**tables).clone()),
    );
    floors.push(bench_floor::Work {
        label: "smoothed-periodic (tables built), default aerodynamics".into(),
        measured_s: median(times),
        evals,
        eval_cost_s: bench_floor::table_eval_s(tables),
        eval_what: "table lookup",
        rapier_steps: None,
        rhs_cost_s: Some(bench_floor::smoothed_rhs_s(&model, launch)),
        rest_what: bench_floor::DRIVER,
    });
    Ok(PeriodicBuild {
        one_core_s: one_s,
        points,
        evaluations,
        rhs_s: bench_floor::periodic_rhs_s(c, &settings, *density_kg_m3)?,
    })
}

/// Issue 25's tables goal (≤ 20 ms on one core) for the tables computed, and for the same
/// tables read from the cache, each as measured in this run.
fn tables_goal(
    b: &boomerang::Boomerang,
    settings: &AeroSettings,
    tables: &AeroTables,
    computed_s: f64,
    repeats: usize,
) -> Result<(), Error> {
    use boomerang::smoothed::cache;
    const GOAL_S: f64 = 20e-3;
    let dir = tempfile_dir()?;
    let key = cache::key(b, settings, &tables.alpha_rad, &tables.reduced_spin);
    cache::store(&dir, &key, tables).map_err(|e| Error::Io(e.to_string()))?;
    let loads: Vec<f64> = (0..repeats.min(21))
        .map(|_| {
            let t0 = std::time::Instant::now();
            let (a, o) = (&tables.alpha_rad, &tables.reduced_spin);
            std::hint::black_box(cache::load(&dir, &key, a, o, settings).expect("just stored"));
            t0.elapsed().as_secs_f64()
        })
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    let loaded_s = median(loads);
    let verdict = |s: f64| if s <= GOAL_S { "met" } else { "missed" };
    println!(
        "tables goal (≤ 20 ms, one core): computed {:.1} ms, {}{}; from the cache {:.2} ms, {}",
        1e3 * computed_s,
        verdict(computed_s),
        if computed_s > GOAL_S {
            " (its work is counted in `--speed-goals`'s table: phase averages per mesh point, kernel evaluations and their cost)"
        } else {
            ""
        },
        1e3 * loaded_s,
        verdict(loaded_s)
    );
    Ok(())
}

/// A fresh folder under the system's temporary directory, for the cache timing.
fn tempfile_dir() -> Result<std::path::PathBuf, Error> {
    let d = std::env::temp_dir().join(format!("boomerang-bench-{}", std::process::id()));
    std::fs::create_dir_all(&d).map_err(|e| Error::Io(format!("{}: {e}", d.display())))?;
    Ok(d)
}

/// A step's cost split into the aerodynamics (evaluations × the kernel timed alone) and
/// the rest; where the kernel timed alone exceeds the whole (a loaded machine, or a kernel
/// faster in the flight's warm cache) there is no split to print, and it says so.
fn step_split(total_us: f64, aero_us: f64) -> String {
    if aero_us <= total_us {
        format!(
            "{total_us:.2} µs = {aero_us:.2} µs aerodynamics + {:.2} µs the rest",
            total_us - aero_us
        )
    } else {
        format!("{total_us:.2} µs (the aerodynamics timed alone, {aero_us:.2} µs, exceed it: no split in this run)")
    }
}

/// Full-model figures: time per flight of the default launch for `rigid` and `rapier`,
/// steps, µs per step split into aerodynamics and the rest, heap allocations; then the
/// floors. Returns the kernel's times, the floors and the integrator's cost per evaluation.
fn bench_rigid(
    c: &Compiled,
    launch: &Launch,
    mut floors: Vec<bench_floor::Work>,
    periodic: &PeriodicBuild,
) -> Result<(KernelTimes, Vec<bench_floor::Work>, f64), Error> {
    let kernel = time_kernels(c, launch);
    let eval_s = kernel.used_s();
    floors.push(periodic.work(eval_s));
    let run = |name: &str, fly: &dyn Fn() -> Result<Flight, Error>| time_flight(name, fly, eval_s);
    let o = RapierOptions {
        after_landing_s: 0.0,
        ..RapierOptions::default()
    };
    let coarse = RapierOptions { dt_s: 1e-3, ..o };
    let plain = ModelConfig {
        inflow: Some(InflowModel::None),
        reversed_load: Some(ReversedLoad::Leading),
        ..ModelConfig::new(Model::Rigid)
    };
    let with_default = ModelConfig::new(Model::Rigid);
    let quasi_steady = ModelConfig {
        inflow: Some(InflowModel::PittPeters),
        ..ModelConfig::new(Model::Rigid)
    };
    let mut rapier_step = Timed {
        per_step: [0.0; 3],
        flight_s: f64::NAN,
        evals: 0,
        steps: None,
    };
    run(
        "rigid (reference, DOPRI5 rtol 1e-9), quasi-steady Pitt–Peters balanced at every evaluation",
        &|| models::fly(c, launch, &quasi_steady),
    )?;
    for (label, base) in [
        ("no inflow, load leading", &plain),
        ("default aerodynamics", &with_default),
    ] {
        let rigid_cfg = base.clone();
        let rigid = run(
            &format!("rigid (reference, DOPRI5 rtol 1e-9), {label}"),
            &|| models::fly(c, launch, &rigid_cfg),
        )?;
        if std::ptr::eq(base, &with_default) {
            floors.push(bench_floor::Work {
                label: "rigid (rtol 1e-9), default aerodynamics".into(),
                measured_s: rigid.flight_s,
                evals: rigid.evals,
                eval_cost_s: eval_s,
                eval_what: "kernel",
                rapier_steps: None,
                rhs_cost_s: Some(bench_floor::rigid_rhs_s(c, launch, &rigid_cfg)),
                rest_what: bench_floor::DRIVER,
            });
        }
        for opts in [o, coarse] {
            let cfg = ModelConfig {
                model: Model::Rapier,
                rapier: opts,
                ..base.clone()
            };
            let figures = run(
                &format!("rapier (dt {:e} s, to first contact), {label}", opts.dt_s),
                &|| models::fly(c, launch, &cfg),
            )?;
            if opts.dt_s == coarse.dt_s && std::ptr::eq(base, &with_default) {
                rapier_step = figures;
            }
        }
    }
    let own = time_rapier_step(c, launch, &coarse);
    floors.push(bench_floor::Work {
        label: "rapier (dt 1e-3 s, to first contact), default aerodynamics".into(),
        measured_s: rapier_step.flight_s,
        evals: rapier_step.evals,
        eval_cost_s: eval_s,
        eval_what: "kernel",
        rapier_steps: rapier_step.steps.map(|n| (n, 1e-6 * own.without_us)),
        rhs_cost_s: None,
        rest_what: bench_floor::DRIVER,
    });
    rapier_goal(rapier_step.per_step, own, eval_s);
    let integrator_s = bench_floor::integrator_per_eval_s::<16>(1e-9);
    bench_floor::print(&floors, integrator_s);
    Ok((kernel, floors, integrator_s))
}

/// A flight's figures from [`time_flight`].
struct Timed {
    /// µs, allocations and kernel evaluations per step (Rapier's, or a DOPRI5 attempt).
    per_step: [f64; 3],
    /// The median wall time of one flight (s).
    flight_s: f64,
    evals: u64,
    steps: Option<u64>,
}

/// One flight timed `repeats` times and printed.
fn time_flight(
    name: &str,
    fly: &dyn Fn() -> Result<Flight, Error>,
    eval_s: f64,
) -> Result<Timed, Error> {
    use std::sync::atomic::Ordering::Relaxed;
    use std::time::Instant;
    let allocs = || crate::ALLOCATIONS.load(Relaxed);
    let repeats = 5;
    let mut times = Vec::new();
    let mut last = None;
    let mut alloc_count = 0;
    for _ in 0..repeats {
        let a0 = allocs();
        let t0 = Instant::now();
        let f = fly()?;
        times.push(t0.elapsed().as_secs_f64());
        alloc_count = allocs() - a0;
        last = Some(f);
    }
    let f = last.expect("repeats > 0");
    let t = median(times);
    let flight_s = f.landing().t_s;
    let steps = f.impact.as_ref().map(|i| i.steps);
    let aero_s = f.rhs_evals_total as f64 * eval_s;
    println!(
        "{name}: {:.1} ms per flight of {:.2} s ({:.2} flights/s; {:.1} ms per 10 s of flight), {} RHS/wrench evaluations{}",
        1e3 * t,
        flight_s,
        1.0 / t,
        1e3 * t * 10.0 / flight_s,
        f.rhs_evals_total,
        steps.map(|n| format!(", {n} steps")).unwrap_or_default()
    );
    // The adaptive integrator's steps include rejected and cut ones: count per six
    // evaluations (one DOPRI5 attempt).
    let per = steps.unwrap_or(f.rhs_evals_total / 6).max(1) as f64;
    println!(
        "    per {}: {}; {} heap allocations in the flight ({} output rows)",
        if steps.is_some() {
            "step"
        } else {
            "6 evaluations (a DOPRI5 step)"
        },
        step_split(1e6 * t / per, 1e6 * aero_s / per),
        alloc_count,
        f.rows.len()
    );
    Ok(Timed {
        per_step: [
            1e6 * t / per,
            alloc_count as f64 / per,
            f.rhs_evals_total as f64 / per,
        ],
        flight_s: t,
        evals: f.rhs_evals_total,
        steps,
    })
}

/// Rapier's own step alone (µs with and without the contact shapes, allocations per step).
struct OwnStep {
    with_shapes_us: f64,
    without_us: f64,
    allocations_per_step: f64,
}

/// Issue 25's goal for `rapier`: a step in flight (dt 1e-3 s, default aerodynamics)
/// within 1.5× Rapier's own step at the same dt, in the air (contact shapes culled).
fn rapier_goal([step_us, allocs_per_step, evals_per_step]: [f64; 3], own: OwnStep, eval_s: f64) {
    let ratio = step_us / own.without_us;
    let aero_us = evals_per_step * 1e6 * eval_s;
    println!(
        "rapier goal (a step in flight ≤ 1.5× Rapier's own step in the air, dt 1e-3 s): {step_us:.2} µs against {:.2} µs, {ratio:.1}×, {}; the aerodynamics alone ({evals_per_step:.1} kernel evaluations per step, each as timed alone) take {aero_us:.2} µs = {:.1}× Rapier's step",
        own.without_us,
        if ratio <= 1.5 { "met" } else { "missed" },
        aero_us / own.without_us,
    );
    println!(
        "allocations: rapier {allocs_per_step:.2} per step in flight, Rapier's own step alone {:.2} per step (with contact shapes {:.2} µs per step)",
        own.allocations_per_step, own.with_shapes_us
    );
}

/// One packed-kernel evaluation (all elements) on each path this CPU has.
#[derive(Debug, Clone, Copy)]
pub(super) struct KernelTimes {
    pub portable_s: f64,
    /// None: the CPU has no AVX.
    pub avx_s: Option<f64>,
    pub elements: usize,
}

impl KernelTimes {
    /// The time on the path flights use (s).
    pub fn used_s(&self) -> f64 {
        match kernel_path::chosen() {
            KernelPath::Avx => self.avx_s.unwrap_or(self.portable_s),
            KernelPath::Portable => self.portable_s,
        }
    }

    pub fn ns_per_element(&self, s: f64) -> f64 {
        1e9 * s / self.elements as f64
    }
}

/// One blade-element evaluation (all elements) at the launch state: the packed kernel the
/// flights use, on each path, and the scalar one it is checked against.
pub(super) fn time_kernels(c: &Compiled, launch: &Launch) -> KernelTimes {
    use boomerang::aero::blade_element_wrench;
    use std::time::Instant;
    let rb = &c.rigid;
    let s0 = boomerang::body::equations::initial_state(rb, launch);
    let n_eval = 20_000;
    let time_eval = |f: &dyn Fn(&nalgebra::Vector3<f64>) -> boomerang::aero::Wrench| {
        let t0 = Instant::now();
        for k in 0..n_eval {
            let w = nalgebra::Vector3::new(0.0, 0.0, 75.0 + 1e-9 * k as f64);
            std::hint::black_box(f(std::hint::black_box(&w)));
        }
        t0.elapsed().as_secs_f64() / n_eval as f64
    };
    let scalar_s = time_eval(&|w| blade_element_wrench(&rb.aero, &s0.vel_m_s, w, 1.2));
    let packed = |path| {
        with_path(path, || {
            time_eval(&|w| {
                rb.packed_aero
                    .wrench(&s0.vel_m_s, w, 1.2, &boomerang::aero::Conditions::PLAIN)
            })
        })
    };
    let times = KernelTimes {
        portable_s: packed(KernelPath::Portable),
        avx_s: KernelPath::Avx.available().then(|| packed(KernelPath::Avx)),
        elements: rb.aero.elements.len(),
    };
    let (chosen, eval_s) = (kernel_path::chosen(), times.used_s());
    println!(
        "blade-element wrench ({} elements): {:.2} µs per evaluation packed four wide on the {} path, which flights use ({:.2} µs scalar, {:.1}x)",
        rb.aero.elements.len(),
        1e6 * eval_s,
        chosen.name(),
        1e6 * scalar_s,
        scalar_s / eval_s
    );
    let per_el = |s: f64| times.ns_per_element(s);
    println!(
        "kernel paths (the same bits; {}=portable forces the portable one): portable {:.1} ns per element, {}",
        kernel_path::ENV,
        per_el(times.portable_s),
        times.avx_s.map_or("avx: this CPU has no AVX".to_string(), |s| format!(
            "avx {:.1} ns per element",
            per_el(s)
        ))
    );
    let atan_ns = 1e9 * time_lane_atan2();
    println!(
        "kernel goal (≤ 15 ns per element, packed four wide): {:.1} ns per element, {}; of it atan2 alone takes {atan_ns:.1} ns per lane (`wide`'s, three divisions, on SSE2)",
        per_el(eval_s),
        if per_el(eval_s) <= 15.0 { "met" } else { "missed" },
    );
    times
}

/// The kernel's atan2 (`wide`'s, the Cephes rational) per lane, over independent arguments.
fn time_lane_atan2() -> f64 {
    use wide::f64x4;
    let args: Vec<(f64x4, f64x4)> = (0..256)
        .map(|i| {
            let a = 0.0245 * i as f64 - 3.1;
            (f64x4::splat(a.sin()), f64x4::splat(a.cos() + 1e-3))
        })
        .collect();
    let rounds = 2000;
    let t0 = std::time::Instant::now();
    let mut acc = f64x4::ZERO;
    for _ in 0..rounds {
        for (y, x) in &args {
            acc += std::hint::black_box(*y).atan2(*x);
        }
    }
    std::hint::black_box(acc);
    t0.elapsed().as_secs_f64() / (4 * rounds * args.len()) as f64
}

/// Rapier's own step, high above the ground with no forces: the floor under any `rapier`
/// flight at a given dt.
fn time_rapier_step(c: &Compiled, launch: &Launch, o: &RapierOptions) -> OwnStep {
    use std::time::Instant;
    let (b, rb) = (&c.boomerang, &c.rigid);
    let mut high = boomerang::body::equations::initial_state(rb, launch);
    high.pos_m.z = 1000.0;
    let steps = 20_000;
    let allocs = || crate::ALLOCATIONS.load(std::sync::atomic::Ordering::Relaxed);
    let step_us = |shapes: bool| {
        let mut w = rapier::RapierWorld::new(b, &high, launch.gravity_m_s2, o);
        w.set_contact_shapes(shapes);
        let (t0, a0) = (Instant::now(), allocs());
        for _ in 0..steps {
            w.step();
        }
        let per_step = (allocs() - a0) as f64 / steps as f64;
        (1e6 * t0.elapsed().as_secs_f64() / steps as f64, per_step)
    };
    let ((with, _), (without, allocations_per_step)) = (step_us(true), step_us(false));
    println!(
        "Rapier's own step in flight: {with:.2} µs with the contact shapes, {without:.2} µs without; at dt {:e} s Rapier alone takes {:.0} ms per 10 s of flight",
        o.dt_s,
        1e-3 * without * 10.0 / o.dt_s
    );
    OwnStep {
        with_shapes_us: with,
        without_us: without,
        allocations_per_step,
    }
}

/// `bench --kernel-only`: the packed kernel on each path, and the path flights use.
pub(super) fn kernel_only(file: &Path) -> Result<(), Error> {
    let c = Compiled::load(file)?;
    let launch = resolve_launch(None, &LaunchFlags::default())?;
    time_kernels(&c, &launch);
    Ok(())
}

/// The full body's levers on continuous-force boomerangs (issue: `rapier` within 1 cm
/// of the reference at dt ≥ 1e-3 s for ≤ 40 ms per 10 s of flight; `rigid` within 1 mm of
/// its own rtol 1e-12 landing for ≤ 30 ms per 10 s), on one core: the
/// rigid tolerance, Rapier's dt, and the blade-element layout (equal strips or
/// Gauss–Legendre stations, and how many). Landing errors are horizontal distances (m).
pub(super) fn full_body_levers(file: &Path, launch_file: Option<&Path>) -> Result<(), Error> {
    use boomerang::model::file::BoomerangFile;
    use std::time::Instant;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| Error::Io(e.to_string()))?;
    let text =
        std::fs::read_to_string(file).map_err(|e| Error::Io(format!("{}: {e}", file.display())))?;
    let bf = BoomerangFile::parse(&text, file)?;
    let layout = |stations: &str, n: usize| -> Result<Compiled, Error> {
        let mut f = bf.clone();
        f.elements_per_arm = Some(n);
        f.element_stations = Some(stations.to_string());
        Ok(Compiled::new(boomerang::model::boomerang::compile(
            &f, file,
        )?))
    };
    let launch = resolve_launch(launch_file, &LaunchFlags::default())?;
    let rigid_at = |rtol: f64| ModelConfig {
        rtol: Some(rtol),
        ..ModelConfig::new(Model::Rigid)
    };
    let rapier_with = |dt: f64, free_flight_rk4: bool| ModelConfig {
        rapier: RapierOptions {
            dt_s: dt,
            after_landing_s: 0.0,
            free_flight_rk4,
            ..RapierOptions::default()
        },
        ..ModelConfig::new(Model::Rapier)
    };
    // Median of 3 timings, one core; the flight and its per-10-s cost.
    let timed = |c: &Compiled, cfg: &ModelConfig| -> Result<(Flight, f64), Error> {
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..3 {
            let t0 = Instant::now();
            let f = one.install(|| models::fly(c, &launch, cfg))?;
            times.push(t0.elapsed().as_secs_f64());
            last = Some(f);
        }
        let f = last.expect("three runs");
        let per10 = median(times) * 10.0 / f.touchdown().0;
        Ok((f, per10))
    };
    println!(
        "full-body levers on {} (default aerodynamics, {}, one core); landing errors horizontal",
        file.display(),
        launch_file.map_or("Hess's default launch".to_string(), |p| format!(
            "launch {}",
            p.display()
        ))
    );
    let base = Compiled::load(file)?;
    let (reference, _) = timed(&base, &rigid_at(1e-12))?;
    println!(
        "  layout of the file ({} elements): reference landing (rigid, rtol 1e-12) at {:.3} s",
        base.boomerang.aero.elements.len(),
        reference.touchdown().0
    );
    rigid_tolerances(&|rtol| timed(&base, &rigid_at(rtol)), &reference)?;

    for (dt, rk4) in [
        (1e-3, false),
        (2e-3, false),
        (1e-3, true),
        (1.5e-3, true),
        (2e-3, true),
        (4e-3, true),
    ] {
        let (f, per10) = timed(&base, &rapier_with(dt, rk4))?;
        println!(
            "  rapier dt {dt:e}{}: {:.4} m from the reference, {:.1} ms per 10 s of flight (goal ≤ 1 cm, ≤ 40 ms)",
            if rk4 { ", --free-flight rk4" } else { "" },
            apart(land(&f), land(&reference)),
            1e3 * per10
        );
    }
    element_layouts(&layout, &timed, &rigid_at, &rapier_with)
}

/// A landing's position.
pub(super) fn land(f: &Flight) -> [f64; 3] {
    f.touchdown().1
}

/// Horizontal distance between two landings (m).
pub(super) fn apart(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The landing's convergence in the blade-element layout, and each layout's cost in the
/// rigid body and Rapier.
fn element_layouts(
    layout: &dyn Fn(&str, usize) -> Result<Compiled, Error>,
    timed: &dyn Fn(&Compiled, &ModelConfig) -> Result<(Flight, f64), Error>,
    rigid_at: &dyn Fn(f64) -> ModelConfig,
    rapier_with: &dyn Fn(f64, bool) -> ModelConfig,
) -> Result<(), Error> {
    // The landing's convergence in the element layout, against 32 Gauss–Legendre
    // stations per arm (which land within 2 mm of 24 on both shipped section files).
    let fine = layout("gauss-legendre", 32)?;
    let (fine_ref, _) = timed(&fine, &rigid_at(1e-10))?;
    println!("  element layouts (rigid rtol 1e-10 against 32 Gauss–Legendre stations per arm; rigid rtol 1e-7 and rapier against the same layout's rtol-1e-10 rigid):");
    for (stations, n) in [
        ("equal", 24),
        ("equal", 12),
        ("gauss-legendre", 4),
        ("gauss-legendre", 8),
        ("gauss-legendre", 12),
        ("gauss-legendre", 16),
        ("gauss-legendre", 24),
    ] {
        let c = layout(stations, n)?;
        let (r, _) = timed(&c, &rigid_at(1e-10))?;
        let (fast, rigid_per10) = timed(&c, &rigid_at(1e-7))?;
        let (rp, rapier_per10) = timed(&c, &rapier_with(1e-3, false))?;
        let (rk, rk4_per10) = timed(&c, &rapier_with(2e-3, true))?;
        println!(
            "    {stations:>14} × {n:>2} per arm: landing {:.4} m from the converged one; rigid rtol 1e-7 {:.4} m off, {:.1} ms / 10 s; rapier dt 1e-3 {:.4} m off, {:.1} ms / 10 s; rapier dt 2e-3 rk4 {:.4} m off, {:.1} ms / 10 s",
            apart(land(&r), land(&fine_ref)),
            apart(land(&fast), land(&r)),
            1e3 * rigid_per10,
            apart(land(&rp), land(&r)),
            1e3 * rapier_per10,
            apart(land(&rk), land(&r)),
            1e3 * rk4_per10
        );
    }
    Ok(())
}

/// The rigid tolerances against the rtol-1e-12 `reference`, and the rigid goal's verdict:
/// the loosest tolerance within 1 mm at ≤ 30 ms per 10 s of flight.
/// Returns the loosest tolerance within 1 mm and its cost per 10 s (s), if any.
pub(super) fn rigid_tolerances(
    timed: &dyn Fn(f64) -> Result<(Flight, f64), Error>,
    reference: &Flight,
) -> Result<Option<(f64, f64)>, Error> {
    // The loosest tolerance that is within 1 mm with every tighter one (a looser one that
    // lands close by luck does not count).
    let mut within_mm = None;
    let mut all_tighter_within = true;
    for rtol in [1e-8, 1e-7, 3e-7, 1e-6, 1e-5, 3e-5, 1e-4] {
        let (f, per10) = timed(rtol)?;
        let error_m = apart(land(&f), land(reference));
        println!(
            "  rigid rtol {rtol:e}: {error_m:.4} m from its rtol-1e-12 landing, {:.1} ms per 10 s of flight (goal ≤ 1 mm, ≤ 30 ms)",
            1e3 * per10
        );
        all_tighter_within &= error_m <= 1e-3;
        if all_tighter_within {
            within_mm = Some((rtol, per10, f.rhs_evals_total));
        }
    }
    match within_mm {
        Some((rtol, per10, evals)) => println!(
            "  rigid goal (≤ 30 ms per 10 s within 1 mm): rtol {rtol:e} is the loosest within 1 mm, at {:.1} ms per 10 s, {} ({evals} evaluations of the kernel and inflow)",
            1e3 * per10,
            if per10 <= 30e-3 { "met" } else { "missed" }
        ),
        None => println!("  rigid goal (≤ 30 ms per 10 s within 1 mm): no tolerance tried lands within 1 mm"),
    }
    Ok(within_mm.map(|(rtol, per10, _)| (rtol, per10)))
}

#[cfg(test)]
mod tests {
    use super::step_split;

    /// The battery saw "6.48 µs = 8.70 µs aerodynamics + -2.23 µs the rest".
    #[test]
    fn a_split_never_prints_a_negative_rest() {
        assert_eq!(
            step_split(10.0, 4.0),
            "10.00 µs = 4.00 µs aerodynamics + 6.00 µs the rest"
        );
        let over = step_split(6.48, 8.70);
        assert!(!over.contains('-') && over.contains("no split"), "{over}");
    }
}
