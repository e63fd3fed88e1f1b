//! Sweep of `mu` over 701 points (0 to 0.7 in steps of 0.001) with mode tracking, on the
//! 66-dof brake: `model_core::studies::sweep` with its default options (eigenvalue-only solves,
//! vectors only where eigenvalue continuity is ambiguous, adaptive refinement).
//!
//! - `*/1_thread`: the grid solved in a rayon pool of one thread;
//! - `*/N_threads`: in a pool of all `N` hardware threads (`available_parallelism`);
//! - `*/serial`: `parallel: false` (no rayon at all), for the overhead of the pool;
//! - `*/vectors_everywhere`: one thread, eigenvectors at every point (MAC on every step, a wave
//!   at every track point), the road `squeal sweep` took before the fast sweep.
//!
//! Every sweep refines its onsets and coalescences to 1e-9 relative (a few extra
//! eigenvalue-only solves per event) and computes the disc wave where it is reported.
//!
//! Generated (`specs::HeavyVehicleAirDisc`) and runtime (`RuntimeModel`, cached tables) roads.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use model_core::studies::{sweep, Sweep, SweepOptions};
use model_core::Model;
use std::hint::black_box;
use std::time::Duration;

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

fn mus() -> Vec<f64> {
    (0..=700).map(|i| i as f64 * 0.001).collect()
}

fn run<M: Model + Clone>(model: &M, options: &SweepOptions) -> Sweep {
    sweep(model, slot(model, "mu"), &mus(), options).expect("sweeps")
}

fn bench_road<M: Model + Clone>(c: &mut Criterion, road: &str, model: &M) {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let parallel = SweepOptions::default();
    let serial = SweepOptions {
        parallel: false,
        ..SweepOptions::default()
    };
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("a rayon pool")
    };
    let (one, all) = (pool(1), pool(threads));

    // Same tracks however it is run (outside the timed loops).
    let a = one.install(|| run(model, &parallel));
    let b = all.install(|| run(model, &parallel));
    let s = run(model, &serial);
    assert_eq!(a.values.len(), b.values.len());
    assert_eq!(a.values, s.values);
    for (x, y) in a.tracks.iter().zip(&b.tracks) {
        assert_eq!(
            x.s, y.s,
            "a parallel sweep is bit-identical to a serial one"
        );
    }
    eprintln!(
        "sweep {road}: {} points ({} refined), {} tracks, {} vector solves, {} unresolved, {} coalescences",
        a.values.len(),
        a.refinements,
        a.tracks.len(),
        a.vector_solves,
        a.unresolved.len(),
        a.coalescences.len()
    );

    let mut g = c.benchmark_group(format!("sweep701_{road}"));
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(8));
    g.bench_function("1_thread", |bch| {
        bch.iter(|| one.install(|| black_box(run(model, &parallel))))
    });
    g.bench_function(format!("{threads}_threads"), |bch| {
        bch.iter(|| all.install(|| black_box(run(model, &parallel))))
    });
    g.bench_function("serial", |bch| bch.iter(|| black_box(run(model, &serial))));
    let everywhere = SweepOptions {
        vectors_everywhere: true,
        ..SweepOptions::default()
    };
    g.bench_function("vectors_everywhere", |bch| {
        bch.iter(|| one.install(|| black_box(run(model, &everywhere))))
    });
    g.finish();
}

fn sweeps(c: &mut Criterion) {
    bench_road(c, "generated", &specs::HeavyVehicleAirDisc::default());
    bench_road(c, "runtime", &common::brake66());
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = sweeps
}
criterion_main!(benches);
