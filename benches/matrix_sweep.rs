//! Per-point cost of a sweep on a brake given as matrices: the 66-dof brake written as
//! `K = K0 + mu K_mu + a A + b B` (`K_mu = (K_FF + K_LD) / mu` of the calibrated brake, `A` and
//! `B` two more coupling parts of `K_LD`'s pattern), swept in `b`, the last part.
//!
//! - `matrix66/assemble_701`: set `b` and form `K` at each of 701 values (no solve): the part of
//!   a sweep point that the kept partial sums change (the old road re-added every part; the
//!   new one keeps `K0 + mu K_mu + a A` and re-adds `b B`);
//! - `matrix66/sweep_101`: `studies::sweep` of `b` over 101 values on one thread, eigenvalues and
//!   tracking included: what a user waits for.
//!
//! - `devx6/load`: read DEVX6 (4,669 dofs, nine parts, 15 MB of Matrix Market) with its
//!   factors and build its groups, from `../shared/fe/devx6` beside the repository or the
//!   folder `SQUEAL_SHARED` names (skipped, said on stderr, when absent). Only after: the
//!   manifest of old had no factors.
//!
//! The `matrix66` benches use only API that both roads have, so the same file measures before
//! and after.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use model_core::__private::matrix_model::{MatrixModel, MatrixPart};
use model_core::studies::{sweep, SweepOptions};
use model_core::Model;
use nalgebra::DMatrix;
use std::hint::black_box;

/// The 66-dof brake as a matrix model with three coefficient parts (`mu`, `a`, `b`).
fn matrix66() -> MatrixModel {
    let brake = common::brake66();
    let mu = brake
        .coefficients()
        .iter()
        .find(|c| c.name == "mu")
        .map(|c| c.value)
        .expect("mu");
    let parts = brake.stiffness_parts();
    let coupling = (&parts.kff + &parts.kld) / mu;
    let part = |name: &str, value: f64, k: DMatrix<f64>| MatrixPart {
        coefficient: name.into(),
        value,
        stiffness: Some(k),
        damping: None,
    };
    MatrixModel::new(
        "brake66",
        brake.mass(),
        parts.k0.clone(),
        None,
        vec![
            part("mu", mu, coupling.clone()),
            part("a", 0.01, parts.kld.map(|x| 0.5 * x)),
            part("b", 0.01, coupling.transpose()),
        ],
    )
    .expect("a valid matrix model")
}

fn bs(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.01 * i as f64 / (n - 1) as f64).collect()
}

fn benches(c: &mut Criterion) {
    let model = matrix66();
    let b = model.slot("b").expect("b");
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a rayon pool");
    let mut g = c.benchmark_group("matrix66");
    g.sample_size(20);
    let values = bs(701);
    g.bench_function("assemble_701", |bch| {
        let mut m = model.clone();
        bch.iter(|| {
            for &v in &values {
                m.set(b, v).expect("valid");
                black_box(m.stiffness());
            }
        })
    });
    let grid = bs(101);
    let options = SweepOptions::default();
    g.bench_function("sweep_101", |bch| {
        bch.iter(|| one.install(|| black_box(sweep(&model, b, &grid, &options).expect("sweeps"))))
    });
    g.finish();
    devx6(c);
}

/// `examples/devx6.toml` with its data folder where the data is, or `None` (said) when absent.
fn devx6_manifest() -> Option<std::path::PathBuf> {
    let root = std::env::var_os("SQUEAL_SHARED")
        .map_or_else(|| "../shared".into(), std::path::PathBuf::from);
    let dir = root.join("fe/devx6");
    if !dir.join("K1.mtx").is_file() {
        eprintln!(
            "SKIP: devx6/load: DEVX6 test data not found at {}",
            dir.display()
        );
        return None;
    }
    let text = std::fs::read_to_string("examples/devx6.toml").expect("examples/devx6.toml");
    let text = text.replace("../../shared/fe/devx6", &dir.display().to_string());
    let path = std::env::temp_dir().join("squeal_bench_devx6.toml");
    std::fs::write(&path, text).expect("a scratch manifest");
    Some(path)
}

fn devx6(c: &mut Criterion) {
    let Some(manifest) = devx6_manifest() else {
        return;
    };
    let mut g = c.benchmark_group("devx6");
    g.sample_size(10);
    g.bench_function("load", |bch| {
        bch.iter(|| black_box(MatrixModel::load(&manifest).expect("DEVX6 loads")))
    });
    g.finish();
}

criterion_group! {
    name = matrix;
    config = common::criterion();
    targets = benches
}
criterion_main!(matrix);
