//! Shared by the criterion benches: the 66-dof brake, sized variants, criterion settings.
//!
//! Each bench includes this file with `mod common;`, so not every item is used by every bench.
#![allow(dead_code)]

use criterion::Criterion;
use model_core::{brakes, Model, RuntimeModel, Spec};
use nalgebra::DMatrix;
use std::path::PathBuf;
use std::time::Duration;

/// The friction coefficients the re-assembly benches cycle through (each call sees a new `mu`).
pub const MUS: [f64; 7] = [0.30, 0.32, 0.34, 0.36, 0.38, 0.40, 0.42];

/// Criterion settings for this 2-core machine: short warm-up, 3 s of measurement, 40 samples.
/// `--quick`, `--measurement-time` and friends on the command line still override them.
pub fn criterion() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(40)
        .configure_from_args()
}

/// The paper's brake, calibrated set, 66 dofs, assembled by quadrature.
pub fn brake66() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).expect("the built-in brake is valid")
}

/// The paper's brake with `disc` disc functions (even) and `pad` functions on each pad;
/// `disc + 2 pad + 6` dofs (the six rigid dofs stay).
pub fn brake_sized(disc: usize, pad: usize) -> Spec {
    let mut spec = brakes::calibrated();
    assert!(spec.set_functions("disc", disc));
    assert!(spec.set_functions("outer", pad));
    assert!(spec.set_functions("inner", pad));
    spec
}

/// Test-function counts `(disc, pad)` for about 20, 40, 66, 100, 200 and 400 dofs.
pub const SIZES: [(usize, usize); 6] = [(6, 4), (14, 10), (20, 20), (32, 31), (64, 65), (130, 132)];

/// `||a - b||_F / ||b||_F` (0 when both are zero).
pub fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let d = (a - b).norm();
    let n = b.norm();
    if n == 0.0 {
        d
    } else {
        d / n
    }
}

/// Asserts that two models give the same `M`, `K0`, `K_FF`, `K_LD` to `tol` (relative, Frobenius).
pub fn assert_same_matrices(what: &str, a: &dyn Model, b: &dyn Model, tol: f64) {
    let (pa, pb) = (a.stiffness_parts(), b.stiffness_parts());
    for (name, x, y) in [
        ("M", a.mass(), b.mass()),
        ("K0", pa.k0, pb.k0),
        ("K_FF", pa.kff, pb.kff),
        ("K_LD", pa.kld, pb.kld),
    ] {
        let d = rel_diff(&x, &y);
        assert!(d <= tol, "{what}: {name} differs by {d:e} (relative)");
    }
}

/// Where criterion writes its results: `$CRITERION_HOME`, else `$CARGO_TARGET_DIR/criterion`,
/// else `target/criterion` (cargo runs benches from the package root).
pub fn criterion_dir() -> PathBuf {
    if let Some(h) = std::env::var_os("CRITERION_HOME") {
        return PathBuf::from(h);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target"));
    target.join("criterion")
}

/// The median (ns) criterion measured for `group/id` in this run, if it wrote one.
pub fn median_ns(group: &str, id: &str) -> Option<f64> {
    let path = criterion_dir()
        .join(group)
        .join(id)
        .join("new")
        .join("estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["median"]["point_estimate"].as_f64()
}

/// Least-squares slope of `ln y` over `ln x`: the exponent `p` of `y ~ c x^p`.
pub fn fit_exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let lx: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
    let ly: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}
