//! Growth with size: the runtime road on the paper's brake with more or fewer test functions,
//! at about 20, 40, 66, 100, 200 and 400 dofs, and the fitted exponent `p` of `cost ~ n^p`.
//!
//! - `growth/assemble/n`: `RuntimeModel::new(&spec)` and `M`, `K` (check, plan, quadrature);
//! - `growth/solve/n`: `modes::solve` with right vectors on those matrices;
//! - `growth/analysis/n`: the whole road, `RuntimeModel::new` and `modes::complex_modes`.
//!
//! After measuring, the bench reads criterion's medians of this run back and prints the
//! least-squares exponents (all sizes, and the 66..400 tail where O(n^3) terms dominate).

mod common;

use criterion::{criterion_group, BenchmarkId, Criterion};
use model_core::modes::{self, Want};
use model_core::{Model, RuntimeModel};
use std::hint::black_box;

const RIGHT: Want = Want {
    right: true,
    left: false,
};

fn ndofs() -> Vec<usize> {
    common::SIZES.iter().map(|&(d, p)| d + 2 * p + 6).collect()
}

fn growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("growth");
    g.sample_size(10);
    for &(d, p) in &common::SIZES {
        let spec = common::brake_sized(d, p);
        let model = RuntimeModel::new(&spec).expect("valid");
        let n = model.ndof();
        assert_eq!(n, d + 2 * p + 6);
        let (m, k) = (model.mass(), model.stiffness());
        // The road holds up at every size (outside the timed loop).
        let check = modes::complex_modes(&model).expect("solves");
        assert!(
            check.max_residual() < 1e-8,
            "n = {n}: residual {}",
            check.max_residual()
        );
        g.bench_with_input(BenchmarkId::new("assemble", n), &spec, |b, s| {
            b.iter(|| {
                let model = RuntimeModel::new(black_box(s)).unwrap();
                black_box((model.mass(), model.stiffness()))
            })
        });
        g.bench_with_input(BenchmarkId::new("solve", n), &(m, k), |b, (m, k)| {
            b.iter(|| modes::solve(black_box(m), black_box(k), RIGHT).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("analysis", n), &spec, |b, s| {
            b.iter(|| {
                let model = RuntimeModel::new(black_box(s)).unwrap();
                modes::complex_modes(&model).unwrap()
            })
        });
    }
    g.finish();
}

/// Prints the exponents fitted to this run's medians.
fn report() {
    let sizes = ndofs();
    println!("\ngrowth: cost ~ n^p, least squares on this run's medians");
    for what in ["assemble", "solve", "analysis"] {
        let pts: Vec<(f64, f64)> = sizes
            .iter()
            .filter_map(|&n| {
                common::median_ns("growth", &format!("{what}/{n}")).map(|t| (n as f64, t))
            })
            .collect();
        if pts.len() < 2 {
            println!(
                "  {what}: no medians found under {}",
                common::criterion_dir().display()
            );
            continue;
        }
        let table: Vec<String> = pts
            .iter()
            .map(|(n, t)| format!("{n}: {:.3} ms", t * 1e-6))
            .collect();
        let tail: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= 66.0).collect();
        println!(
            "  {what}: p = {:.2} (all sizes), p = {:.2} (n >= 66)   [{}]",
            common::fit_exponent(&pts),
            common::fit_exponent(&tail),
            table.join(", ")
        );
    }
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = growth
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    report();
}
