//! Full analysis of the 66-dof brake for a new `mu`: assemble, solve with vectors, classify
//! every mode (frequency, growth, damping, stability, disc wave, residual), sort.
//!
//! - `generated`: `specs::HeavyVehicleAirDisc`, `brake.mu = x; modes::complex_modes(&brake)`;
//! - `runtime_cached`: `RuntimeModel` with cached tables, `set(mu, x)` (by slot), the same;
//! - `runtime_from_scratch`: `RuntimeModel::new(&spec)` (quadrature) and the same;
//! - `classify_only`: `modes::modes_of` on matrices assembled beforehand (solve + classify).
//!
//! Sensitivities of every mode to every coefficient (`studies::sensitivity`), with the solves
//! they are measured against:
//! - `eigen66/right_vectors`, `eigen66/left_right_vectors`: `modes::solve` on `M`, `K`
//!   assembled beforehand, with right (and left) vectors: "one vector solve";
//! - `sensitivity66/all/{generated,runtime}`: the whole `studies::sensitivities(&brake)`
//!   (assembly, solve with both vectors, every `ds/dp`);
//! - `sensitivity66/derivatives_only/{generated,runtime}`: `sensitivities_of` given that solve
//!   (the groups road), and on the runtime brake the dense `derivatives()` road and the old
//!   differences road for comparison; `damped_generated`: the damped brake of `specs` (Rayleigh,
//!   modal ratios, loss factors, dashpots) on the groups road.
//!
//! `cargo bench --bench analysis -- 'sensitivity66|eigen66'` prints the ratios of the target
//! (sensitivities <= 2x one right-vector solve) after the run.

mod common;

use common::MUS;
use criterion::{criterion_group, criterion_main, Criterion};
use model_core::__private::studies::sensitivity::{sensitivities, sensitivities_of, Road};
use model_core::modes::{self, Want};
use model_core::{brakes, Model, RuntimeModel};
use std::hint::black_box;

fn analysis(c: &mut Criterion) {
    let spec = brakes::calibrated();
    let mut runtime = common::brake66();
    // Resolved once: every setting below is by slot, as a study sets it.
    let mu_slot = runtime.slot("mu").unwrap();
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
            runtime.set(mu_slot, next_mu()).unwrap();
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

fn sensitivity(c: &mut Criterion) {
    let runtime = common::brake66();
    let generated = specs::HeavyVehicleAirDisc::default();
    let damped = specs::HeavyVehicleAirDiscDamped::default();
    let sol_runtime = modes::solve_model(&runtime, Want::BOTH).unwrap();
    let sol_generated = modes::solve_model(&generated, Want::BOTH).unwrap();
    let sol_damped = modes::solve_model(&damped, Want::BOTH).unwrap();
    // The roads agree (outside the timed loops).
    let a = sensitivities_of(&runtime, &sol_runtime, Road::Groups).unwrap();
    let b = sensitivities_of(&runtime, &sol_runtime, Road::Derivatives).unwrap();
    let scale = b.ds.iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!((&a.ds - &b.ds).iter().all(|z| z.norm() <= 1e-10 * scale));
    let (m, k) = (runtime.mass(), runtime.stiffness());

    let mut g = c.benchmark_group("eigen66");
    g.bench_function("right_vectors", |b| {
        b.iter(|| modes::solve(black_box(&m), black_box(&k), Want::RIGHT).unwrap())
    });
    g.bench_function("left_right_vectors", |b| {
        b.iter(|| modes::solve(black_box(&m), black_box(&k), Want::BOTH).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("sensitivity66");
    g.bench_function("all/generated", |b| {
        b.iter(|| sensitivities(black_box(&generated)).unwrap())
    });
    g.bench_function("all/runtime", |b| {
        b.iter(|| sensitivities(black_box(&runtime)).unwrap())
    });
    g.bench_function("derivatives_only/generated", |b| {
        b.iter(|| sensitivities_of(black_box(&generated), &sol_generated, Road::Auto).unwrap())
    });
    g.bench_function("derivatives_only/runtime", |b| {
        b.iter(|| sensitivities_of(black_box(&runtime), &sol_runtime, Road::Auto).unwrap())
    });
    g.bench_function("derivatives_only/runtime_dense_road", |b| {
        b.iter(|| sensitivities_of(black_box(&runtime), &sol_runtime, Road::Derivatives).unwrap())
    });
    g.bench_function("derivatives_only/runtime_differences_road", |b| {
        b.iter(|| sensitivities_of(black_box(&runtime), &sol_runtime, Road::Differences).unwrap())
    });
    g.bench_function("derivatives_only/damped_generated", |b| {
        b.iter(|| sensitivities_of(black_box(&damped), &sol_damped, Road::Auto).unwrap())
    });
    g.finish();
    report_ratios();
}

/// The target's ratios from this run's medians (whichever of them ran).
fn report_ratios() {
    let right = common::median_ns("eigen66", "right_vectors");
    let both = common::median_ns("eigen66", "left_right_vectors");
    let Some(right) = right else {
        return;
    };
    for id in ["all/generated", "all/runtime"] {
        // Criterion writes `a/b` ids as `a_b` directories.
        let Some(all) = common::median_ns("sensitivity66", &id.replace('/', "_")) else {
            continue;
        };
        print!(
            "sensitivity66/{id}: {:.3} ms = {:.2}x one right-vector solve ({:.3} ms)",
            all * 1e-6,
            all / right,
            right * 1e-6
        );
        if let Some(both) = both {
            print!(
                "; beyond the left+right solve ({:.3} ms): {:.3} ms = {:.2}x",
                both * 1e-6,
                (all - both) * 1e-6,
                (all - both) / right
            );
        }
        println!();
    }
    for id in ["derivatives_only/generated", "derivatives_only/runtime"] {
        if let Some(d) = common::median_ns("sensitivity66", &id.replace('/', "_")) {
            println!(
                "sensitivity66/{id}: {:.3} ms = {:.2}x one right-vector solve",
                d * 1e-6,
                d / right
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = analysis, sensitivity
}
criterion_main!(benches);
