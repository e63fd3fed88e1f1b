//! Assembly of the 66-dof brake: what it costs to get `K0`, `K_FF`, `K_LD` for a new `mu`.
//!
//! - `generated`: `specs::HeavyVehicleAirDisc` (brake_model!, integrals baked at compile time),
//!   `brake.mu = x; brake.stiffness_parts()` into `SMatrix<f64, 66, 66>`;
//! - `generated_dyn`: the same through the `Model` trait (into `DMatrix`);
//! - `runtime_from_scratch`: `RuntimeModel::new(&spec)` (check, plan, quadrature) and assembly;
//! - `runtime_quadrature`: `recompute_tables()` (every integral by quadrature) and assembly;
//! - `runtime_cached`: `set_coefficient("mu", x); stiffness_parts()` on cached tables;
//! - `runtime_cached_parts`: `reassemble` (rebuilds only the parts that depend on
//!   the coefficients that changed since the last call, into reused buffers);
//! - `copy_floor_*`: copying the three output matrices, the least any road can cost.
//!
//! Before timing, every road is asserted to give the same matrices.

mod common;

use common::MUS;
use criterion::{criterion_group, criterion_main, Criterion};
use model_core::{brakes, Model, RuntimeModel, StiffnessParts};
use std::hint::black_box;

fn assembly(c: &mut Criterion) {
    let spec = brakes::calibrated();
    let mut runtime = common::brake66();
    let mut generated = specs::HeavyVehicleAirDisc::default();

    // Same matrices on every road (outside the timed loops), at a mu other than the default.
    let mu = 0.41;
    runtime.set_coefficient("mu", mu).unwrap();
    generated.mu = mu;
    let mut spec_mu = spec.clone();
    spec_mu.set_param("mu", mu);
    let scratch = RuntimeModel::new(&spec_mu).unwrap();
    common::assert_same_matrices("runtime cached vs from scratch", &runtime, &scratch, 0.0);
    common::assert_same_matrices(
        "generated vs runtime quadrature",
        &generated,
        &runtime,
        1e-9,
    );
    let (k0, kff, kld) = generated.stiffness_parts();
    let dynamic = Model::stiffness_parts(&generated);
    assert_eq!(k0.as_slice(), dynamic.k0.as_slice());
    assert_eq!(kff.as_slice(), dynamic.kff.as_slice());
    assert_eq!(kld.as_slice(), dynamic.kld.as_slice());
    let mut parts = runtime.reassembly();
    runtime.set_coefficient("mu", 0.2).unwrap();
    runtime.reassemble(&mut parts);
    runtime.set_coefficient("mu", mu).unwrap();
    let again = runtime.reassemble(&mut parts).clone();
    assert_eq!(again, runtime.stiffness_parts(), "reassemble");

    let mut g = c.benchmark_group("assembly66");
    let mut i = 0usize;
    let mut next_mu = move || {
        i = (i + 1) % MUS.len();
        MUS[i]
    };

    g.bench_function("generated", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            black_box(black_box(&generated).stiffness_parts())
        })
    });
    g.bench_function("generated_dyn", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            black_box(Model::stiffness_parts(black_box(&generated)))
        })
    });
    g.bench_function("runtime_from_scratch", |b| {
        b.iter(|| {
            let mut s = spec.clone();
            s.set_param("mu", next_mu());
            let m = RuntimeModel::new(black_box(&s)).unwrap();
            black_box(m.stiffness_parts())
        })
    });
    g.bench_function("runtime_quadrature", |b| {
        b.iter(|| {
            runtime.set_coefficient("mu", next_mu()).unwrap();
            runtime.recompute_tables();
            black_box(runtime.stiffness_parts())
        })
    });
    g.bench_function("runtime_cached", |b| {
        b.iter(|| {
            runtime.set_coefficient("mu", next_mu()).unwrap();
            black_box(black_box(&runtime).stiffness_parts())
        })
    });
    g.bench_function("runtime_cached_parts", |b| {
        b.iter(|| {
            runtime.set_coefficient("mu", next_mu()).unwrap();
            black_box(runtime.reassemble(&mut parts));
        })
    });
    let out = generated.stiffness_parts();
    g.bench_function("copy_floor_smatrix", |b| {
        b.iter(|| black_box(*black_box(&out)))
    });
    let out_dyn: StiffnessParts = runtime.stiffness_parts();
    g.bench_function("copy_floor_dmatrix", |b| {
        b.iter(|| black_box(black_box(&out_dyn).clone()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = assembly
}
criterion_main!(benches);
