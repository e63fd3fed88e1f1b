//! Eigen-solution of the 66-dof brake, `s^2 M q + K q = 0` at the declared `mu`, and its damped
//! variants.
//!
//! - `modes_values`: `modes::eigenvalues` (what sweeps and maps solve at each point: the
//!   standard form, the bounded real Schur iteration without vectors, `s` from `nu`, sorted);
//! - `modes_right`, `modes_right_left`: `modes::solve` with right (and left) vectors (Schur form
//!   with `Z`, back-substitution, mapped back, normalized, residuals checked);
//! - `faer_std_*`: bare faer `evd_real` on the pre-scaled `A = M^-1/2 K M^-1/2` (a reference:
//!   no scaling, unpacking or normalization);
//! - `faer_gen_right`: faer's generalized (QZ) solver on `(K, M)` (`generalized_eigen`); its
//!   values-only path returns NaN on this pair (printed before timing), so it is not timed;
//! - `nalgebra_values`: nalgebra's `complex_eigenvalues` (Schur, no iteration limit) on `A`;
//! - `damped_*`: `internals::damped::solve_damped` / `damped_eigenvalues` on the 132 x 132 first-order form,
//!   real with `C = 10 M` (`damped_real_*`), complex with a loss factor 0.01 on `K`
//!   (`damped_complex_*`).
//!
//! `SQUEAL_EIGEN_MEDIANS=1 cargo bench --bench eigen` instead prints the median of single
//! calls of each road and of each stage of `modes::solve` (the statistic `scipy_eig.py`
//! prints, robust when other processes share the core) and exits.
//!
//! `SQUEAL_EXPORT_MATRICES=path cargo bench --bench eigen` writes `M`, `K` and faer's
//! eigenvalues as JSON to `path` and exits (the input of `benches/scipy_eig.py`, which times
//! LAPACK's `dgeev` on the same matrices).

mod common;

use criterion::{criterion_group, Criterion};
use faer::c64 as Complex64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::linalg::gevd;
use faer::{Mat, Par};
use model_core::__private::model::DampingParts;
use model_core::__private::modes as internals;
use model_core::modes::{self, Want};
use model_core::Model;
use nalgebra::DMatrix;
use std::hint::black_box;

fn flag(b: bool) -> ComputeEigenvectors {
    if b {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    }
}

/// `A = M^-1/2 K M^-1/2` for a diagonal `M`.
fn standard(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Mat<f64> {
    let n = m.nrows();
    let d: Vec<f64> = (0..n).map(|i| m[(i, i)].sqrt().recip()).collect();
    Mat::from_fn(n, n, |i, j| d[i] * k[(i, j)] * d[j])
}

/// Bare faer `evd_real` (sequential), right vectors if asked; eigenvalues `nu`.
fn faer_std(a: &Mat<f64>, right: bool, mem: &mut MemBuffer) -> Vec<Complex64> {
    let n = a.nrows();
    let mut re = faer::diag::Diag::<f64>::zeros(n);
    let mut im = faer::diag::Diag::<f64>::zeros(n);
    let mut ur = right.then(|| Mat::<f64>::zeros(n, n));
    evd::evd_real(
        a.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        ur.as_mut().map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    )
    .expect("converges");
    black_box(&ur);
    (0..n).map(|i| Complex64::new(re[i], im[i])).collect()
}

/// faer's generalized real solver on `(K, M)` (`gevd_real`, sequential), right vectors if asked.
fn faer_gen(k: &Mat<f64>, m: &Mat<f64>, right: bool, mem: &mut MemBuffer) -> Vec<Complex64> {
    let n = k.nrows();
    let mut ur = right.then(|| Mat::<f64>::zeros(n, n));
    let (mut a, mut b) = (k.clone(), m.clone());
    let mut re = faer::diag::Diag::<f64>::zeros(n);
    let mut im = faer::diag::Diag::<f64>::zeros(n);
    let mut beta = faer::diag::Diag::<f64>::zeros(n);
    gevd::gevd_real(
        a.as_mut(),
        b.as_mut(),
        re.as_mut(),
        im.as_mut(),
        beta.as_mut(),
        None,
        ur.as_mut().map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    )
    .expect("converges");
    black_box(&ur);
    (0..n)
        .map(|i| Complex64::new(re[i], im[i]) / beta[i])
        .collect()
}

/// Largest `|a_i - b_j| / max|b|` over the closest-pairs-first matching of `a` to `b`.
fn max_rel(a: Vec<Complex64>, b: Vec<Complex64>) -> f64 {
    let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let order = internals::classify::nearest_assignment(&a, &b);
    a.iter()
        .zip(order)
        .map(|(x, j)| (x - b[j]).norm() / scale)
        .fold(0.0, |w, d| {
            if d.is_nan() || w.is_nan() {
                f64::NAN
            } else {
                w.max(d)
            }
        })
}

fn export(path: &str, m: &DMatrix<f64>, k: &DMatrix<f64>) {
    let rows = |x: &DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..x.nrows())
            .map(|i| (0..x.ncols()).map(|j| x[(i, j)]).collect())
            .collect()
    };
    let n = m.nrows();
    let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        flag(false),
        flag(false),
        Par::Seq,
        Default::default(),
    ));
    let nu = faer_std(&standard(m, k), false, &mut mem);
    let json = serde_json::json!({
        "what": "66-dof brake, calibrated set, declared mu: K q = nu M q",
        "n": n,
        "mass": rows(m),
        "stiffness": rows(k),
        "nu_faer": nu.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
    });
    std::fs::write(path, serde_json::to_string(&json).unwrap()).expect("writes the matrices");
    eprintln!("wrote {path}");
}

fn eigen(c: &mut Criterion) {
    faer::set_global_parallelism(Par::Seq);
    let model = common::brake66();
    let m = model.mass();
    let k = model.stiffness();
    let n = m.nrows();
    let a = standard(&m, &k);
    let (kf, mf) = (
        Mat::from_fn(n, n, |i, j| k[(i, j)]),
        Mat::from_fn(n, n, |i, j| m[(i, j)]),
    );
    let a_na = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
    let viscous = DampingParts {
        c: &m * 10.0,
        k_imag: DMatrix::zeros(n, n),
    };
    let structural = DampingParts {
        c: DMatrix::zeros(n, n),
        k_imag: &k * 0.01,
    };

    // Every road finds the same eigenvalues (outside the timed loops), compared as nu.
    let mut mem_std = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        flag(false),
        flag(true),
        Par::Seq,
        Default::default(),
    ));
    let mut mem_gen = MemBuffer::new(gevd::gevd_scratch::<f64>(
        n,
        flag(false),
        flag(true),
        Par::Seq,
        Default::default(),
    ));
    let nu_of = |s: &[Complex64]| -> Vec<Complex64> { s.iter().map(|s| -s * s).collect() };
    let solved = modes::solve(&m, &k, Want::RIGHT).expect("solves");
    eprintln!(
        "modes::solve: largest residual {:.1e}",
        solved.residuals.iter().copied().fold(0.0, f64::max)
    );
    let reference = nu_of(&solved.s);
    let checks = [
        ("bare faer", faer_std(&a, false, &mut mem_std)),
        ("faer generalized", faer_gen(&kf, &mf, true, &mut mem_gen)),
        (
            "nalgebra",
            a_na.clone().complex_eigenvalues().iter().copied().collect(),
        ),
        (
            "values only",
            nu_of(&modes::eigenvalues(&m, &k).expect("solves")),
        ),
        (
            "left and right",
            nu_of(&modes::solve(&m, &k, Want::BOTH).expect("solves").s),
        ),
    ];
    // The standard road agrees to round-off; faer's QZ on the unscaled pair (K entries up to
    // 1e12, M down to 1e-1) loses digits on the largest eigenvalues: report it, bound it loosely.
    for (what, nu) in checks {
        let d = max_rel(nu, reference.clone());
        eprintln!("eigenvalues, {what} vs modes::solve: {d:.1e} (relative to max |nu|)");
        let tol = if what.starts_with("faer generalized") {
            1e-3
        } else {
            1e-10
        };
        assert!(d < tol, "{what}: eigenvalues differ by {d:e}");
    }
    for (what, d) in [("viscous", &viscous), ("structural", &structural)] {
        let sol = internals::damped::solve_damped(&m, &k, d, Want::RIGHT).expect("solves");
        eprintln!(
            "damped ({what}): {} modes, largest residual {:.1e}",
            sol.s.len(),
            sol.residuals.iter().copied().fold(0.0, f64::max)
        );
    }

    // faer 0.24's values-only QZ (`gevd_real` without vectors) returns NaN on this pair, and on
    // a small well-conditioned one too; the generalized road is timed with vectors only.
    let gen_values = faer_gen(&kf, &mf, false, &mut mem_gen);
    let small_k = Mat::from_fn(6, 6, |i, j| {
        if i == j {
            4.0 + i as f64
        } else {
            0.5 / (1.0 + (i + 2 * j) as f64)
        }
    });
    let small_m = Mat::from_fn(6, 6, |i, j| if i == j { 1.0 + 0.1 * i as f64 } else { 0.0 });
    let mut mem_small = MemBuffer::new(gevd::gevd_scratch::<f64>(
        6,
        flag(false),
        flag(true),
        Par::Seq,
        Default::default(),
    ));
    let small = faer_gen(&small_k, &small_m, false, &mut mem_small);
    let small_v = faer_gen(&small_k, &small_m, true, &mut mem_small);
    eprintln!(
        "faer gevd_real values-only: {} NaN of {} here; on a 6x6 test pair {} NaN (with vectors {})",
        gen_values.iter().filter(|z| z.re.is_nan()).count(),
        n,
        small.iter().filter(|z| z.re.is_nan()).count(),
        small_v.iter().filter(|z| z.re.is_nan()).count(),
    );

    let mut g = c.benchmark_group("eigen66");
    g.bench_function("modes_values", |b| {
        b.iter(|| modes::eigenvalues(black_box(&m), black_box(&k)).unwrap())
    });
    g.bench_function("modes_right", |b| {
        b.iter(|| modes::solve(black_box(&m), black_box(&k), Want::RIGHT).unwrap())
    });
    g.bench_function("modes_right_left", |b| {
        b.iter(|| modes::solve(black_box(&m), black_box(&k), Want::BOTH).unwrap())
    });
    g.bench_function("faer_std_values", |b| {
        b.iter(|| faer_std(black_box(&a), false, &mut mem_std))
    });
    g.bench_function("faer_std_right", |b| {
        b.iter(|| faer_std(black_box(&a), true, &mut mem_std))
    });
    g.bench_function("faer_gen_right", |b| {
        b.iter(|| black_box(&kf).generalized_eigen(black_box(&mf)).unwrap())
    });
    g.bench_function("nalgebra_values", |b| {
        b.iter(|| black_box(&a_na).clone().complex_eigenvalues())
    });
    for (what, d) in [("real", &viscous), ("complex", &structural)] {
        g.bench_function(format!("damped_{what}_values"), |b| {
            b.iter(|| {
                internals::damped::damped_eigenvalues(black_box(&m), black_box(&k), d).unwrap()
            })
        });
        g.bench_function(format!("damped_{what}_right"), |b| {
            b.iter(|| {
                internals::damped::solve_damped(black_box(&m), black_box(&k), d, Want::RIGHT)
                    .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = eigen
}

/// Median of single calls of `f` over about a second (at least 200 calls), in ms.
fn median_ms(mut f: impl FnMut()) -> f64 {
    f();
    let start = std::time::Instant::now();
    let mut t = Vec::new();
    while t.len() < 200 || start.elapsed().as_secs_f64() < 1.0 {
        let s = std::time::Instant::now();
        f();
        t.push(s.elapsed().as_secs_f64() * 1e3);
    }
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Per-call medians of every road and of the stages of `modes::solve`.
fn medians() {
    use model_core::__private::modes::schur::{left_vectors, real_schur, right_vectors_packed};
    faer::set_global_parallelism(Par::Seq);
    let model = common::brake66();
    let (m, k) = (model.mass(), model.stiffness());
    let n = m.nrows();
    let a = standard(&m, &k);
    let a_na = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
    let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        flag(false),
        flag(true),
        Par::Seq,
        Default::default(),
    ));
    let sf = internals::standard::StandardForm::new(&m, &k).unwrap();
    let schur = real_schur(sf.a.clone(), true).unwrap();
    let p = right_vectors_packed(&schur);
    let nu = schur.eigenvalues();
    let rows: Vec<(&str, f64)> = vec![
        (
            "modes_values",
            median_ms(|| {
                black_box(modes::eigenvalues(&m, &k).unwrap());
            }),
        ),
        (
            "modes_right",
            median_ms(|| {
                black_box(modes::solve(&m, &k, Want::RIGHT).unwrap());
            }),
        ),
        (
            "modes_right_left",
            median_ms(|| {
                black_box(modes::solve(&m, &k, Want::BOTH).unwrap());
            }),
        ),
        (
            "faer_std_values",
            median_ms(|| {
                black_box(faer_std(&a, false, &mut mem));
            }),
        ),
        (
            "faer_std_right",
            median_ms(|| {
                black_box(faer_std(&a, true, &mut mem));
            }),
        ),
        (
            "nalgebra_values",
            median_ms(|| {
                black_box(a_na.clone().complex_eigenvalues());
            }),
        ),
        (
            "  stage: standard form",
            median_ms(|| {
                black_box(internals::standard::StandardForm::new(&m, &k).unwrap());
            }),
        ),
        (
            "  stage: Hessenberg + Q",
            median_ms(|| {
                black_box(nalgebra::Hessenberg::new(sf.a.clone()).unpack());
            }),
        ),
        (
            "  stage: Schur, values",
            median_ms(|| {
                black_box(real_schur(sf.a.clone(), false).unwrap());
            }),
        ),
        (
            "  stage: Schur with Z",
            median_ms(|| {
                black_box(real_schur(sf.a.clone(), true).unwrap());
            }),
        ),
        (
            "  stage: right vectors",
            median_ms(|| {
                black_box(right_vectors_packed(&schur));
            }),
        ),
        (
            "  stage: left vectors",
            median_ms(|| {
                black_box(left_vectors(&schur));
            }),
        ),
        (
            "  stage: residuals",
            median_ms(|| {
                black_box(internals::eigen::packed_residuals(&m, &k, &nu, &p));
            }),
        ),
    ];
    for (what, t) in rows {
        println!("{what:28} median {t:.3} ms");
    }
}

fn main() {
    if std::env::var("SQUEAL_EIGEN_MEDIANS").is_ok() {
        medians();
        return;
    }
    if let Ok(path) = std::env::var("SQUEAL_EXPORT_MATRICES") {
        let model = common::brake66();
        export(&path, &model.mass(), &model.stiffness());
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
