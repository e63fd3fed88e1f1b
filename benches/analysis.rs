//! Full analysis of the 66-dof brake for a new `mu`: assemble, solve with vectors, classify
//! every mode (frequency, growth, damping, stability, disc wave, residual), sort.
//!
//! - `generated`: `specs::HeavyVehicleAirDisc`, `brake.mu = x; modes::complex_modes(&brake)`;
//! - `runtime_cached`: `RuntimeModel` with cached tables, `set_coefficient("mu", x)`, the same;
//! - `runtime_from_scratch`: `RuntimeModel::new(&spec)` (quadrature) and the same;
//! - `classify_only`: `modes::modes_of` on matrices assembled beforehand (solve + classify).

mod common;

use common::MUS;
use criterion::{criterion_group, criterion_main, Criterion};
use model_core::modes;
use model_core::{brakes, Model, RuntimeModel};
use std::hint::black_box;

fn analysis(c: &mut Criterion) {
    let spec = brakes::calibrated();
    let mut runtime = common::brake66();
    let mut generated = specs::HeavyVehicleAirDisc::default();

    // Both roads give the same modes (outside the timed loops).
    let a = modes::complex_modes(&runtime).unwrap();
    let b = modes::complex_modes(&generated).unwrap();
    assert_eq!(a.modes.len(), b.modes.len());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert!(
            (x.s - y.s).norm() <= 1e-8 * x.s.norm().max(1.0),
            "{x} vs {y}"
        );
        assert_eq!(x.unstable, y.unstable);
    }
    assert!(a.max_residual() < 1e-9, "residual {}", a.max_residual());

    let mut i = 0usize;
    let mut next_mu = move || {
        i = (i + 1) % MUS.len();
        MUS[i]
    };
    let mut g = c.benchmark_group("analysis66");
    g.bench_function("generated", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            modes::complex_modes(black_box(&generated)).unwrap()
        })
    });
    g.bench_function("runtime_cached", |b| {
        b.iter(|| {
            runtime.set_coefficient("mu", next_mu()).unwrap();
            modes::complex_modes(black_box(&runtime)).unwrap()
        })
    });
    g.bench_function("runtime_from_scratch", |b| {
        b.iter(|| {
            let mut s = spec.clone();
            s.set_param("mu", next_mu());
            let m = RuntimeModel::new(black_box(&s)).unwrap();
            modes::complex_modes(&m).unwrap()
        })
    });
    let (m, k, layout) = (runtime.mass(), runtime.stiffness(), runtime.layout());
    g.bench_function("classify_only", |b| {
        b.iter(|| modes::modes_of(black_box(&m), black_box(&k), &layout).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = analysis
}
criterion_main!(benches);
