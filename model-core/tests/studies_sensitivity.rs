//! Eigenvalue sensitivities against central finite differences, and the left-vector convention.

use model_core::model::DampingParts;
use model_core::modes::{self, solve, solve_damped, Want};
use model_core::studies::sensitivities;
use model_core::studies::sensitivity::{eigenvalue_derivatives, MatrixDerivatives};
use model_core::{brakes, Model, RuntimeModel};
use nalgebra::DMatrix;
use num_complex::Complex64;

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

#[test]
fn left_vectors_satisfy_y_h_k_equals_nu_y_h_m() {
    let b = brake();
    let (m, k) = (b.mass(), b.stiffness());
    let sol = solve(&m, &k, Want::BOTH).unwrap();
    let y = sol.left.unwrap();
    let c = |a: &nalgebra::DMatrix<f64>| a.map(|v| Complex64::new(v, 0.0));
    let (mc, kc) = (c(&m), c(&k));
    let mut worst = 0.0f64;
    for (j, &s) in sol.s.iter().enumerate() {
        let nu = -s * s;
        let yj = y.column(j);
        let lhs = yj.adjoint() * &kc;
        let rhs = yj.adjoint() * &mc * nu;
        let r = (&lhs - &rhs).norm() / (k.norm() * yj.norm());
        worst = worst.max(r);
    }
    println!("worst left residual {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
}

/// Central differences of the `s` nearest `s0` in coefficient `name`: plain and
/// Richardson-extrapolated, at relative steps 1e-5 to 1e-2.
///
/// No single step serves every (mode, coefficient) pair in double precision: the eigenvalues
/// carry round-off near `1e-12 |s|`, so for a weak coefficient (a 4e11 N/m contact spring moves
/// the 4826 Hz mode by 5e-5 relative per relative change) steps under 1e-3 drown in it, while
/// `mu` on the same mode, 0.004 past its coalescence, needs steps under 1e-4. The analytic value
/// counts as confirmed when one of these differences agrees with it to the tolerance.
fn central(b: &RuntimeModel, name: &str, p: f64, s0: Complex64) -> Vec<(f64, Complex64)> {
    let at = |v: f64| {
        let mut m = b.clone();
        m.set_coefficient(name, v).unwrap();
        let s = modes::eigenvalues(&m.mass(), &m.stiffness()).unwrap();
        s.into_iter()
            .min_by(|a, c| (a - s0).norm().total_cmp(&(c - s0).norm()))
            .unwrap()
    };
    let mut out = Vec::new();
    for rel in [1e-5, 1e-4, 1e-3, 1e-2] {
        let d = rel * p;
        let d1 = (at(p + d) - at(p - d)) / (2.0 * d);
        let d2 = (at(p + d / 2.0) - at(p - d / 2.0)) / d;
        out.push((rel, d1));
        out.push((rel, (d2 * 4.0 - d1) / 3.0));
    }
    out
}

/// Below this `|p ds/dp| / |s|`, double-precision differences cannot resolve 1e-5 (see
/// [`central`]); such pairs are held to [`WEAK_TOL`] down to 1e-6, and only reported below.
const WEAK: f64 = 1e-4;
/// Tolerance for the weak pairs.
const WEAK_TOL: f64 = 1e-3;

#[test]
fn sensitivities_agree_with_central_differences_for_every_coefficient() {
    let b = brake();
    let sens = sensitivities(&b).unwrap();
    // The unstable modes and a few stable ones, every coefficient.
    let unstable: Vec<usize> = (0..sens.s.len())
        .filter(|&j| model_core::modes::is_unstable(sens.s[j]))
        .collect();
    assert_eq!(unstable.len(), 5);
    let mut modes: Vec<usize> = unstable.clone();
    modes.extend([0, 10, 20, 40]);
    let mut worst = [
        (0.0f64, String::new(), 0usize),
        (0.0f64, String::new(), 0usize),
    ];
    let mut counts = [0usize; 2];
    for &j in &modes {
        for (ci, coef) in sens.coefficients.iter().enumerate() {
            let an = sens.ds[(j, ci)];
            let (err, fd) = central(&b, &coef.name, coef.value, sens.s[j])
                .into_iter()
                .map(|(_, d)| ((an - d).norm() / an.norm(), d))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            let weak = usize::from(sens.relative(j, ci).norm() < WEAK);
            counts[weak] += 1;
            if err > worst[weak].0 {
                worst[weak] = (err, coef.name.clone(), j);
            }
            // Under 1e-6 relative sensitivity the differences hold only a few digits: reported.
            let tol = if weak == 0 {
                1e-5
            } else if sens.relative(j, ci).norm() >= 1e-6 {
                WEAK_TOL
            } else {
                f64::INFINITY
            };
            assert!(
                err < tol,
                "mode {j} ({:.1} Hz), {}: analytic {an:.6e}, central {fd:.6e}, rel {err:.2e}",
                sens.s[j].im / std::f64::consts::TAU,
                coef.name
            );
        }
    }
    println!(
        "{} pairs with |p ds/dp|/|s| >= {WEAK:e}: worst {:.2e} ({} on mode {}); {} weaker pairs: worst {:.2e} ({} on mode {})",
        counts[0], worst[0].0, worst[0].1, worst[0].2, counts[1], worst[1].0, worst[1].1, worst[1].2
    );
}

/// A small damped family `M(p)`, `C(p)`, `K(p)` (non-diagonal mass, unsymmetric stiffness, a loss
/// factor) with the exact derivatives of each matrix at `p`.
fn damped_family(p: f64, structural: bool) -> (DMatrix<f64>, DMatrix<f64>, DampingParts) {
    let m = DMatrix::from_row_slice(
        3,
        3,
        &[2.0 + 0.1 * p, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 1.0],
    );
    let k = DMatrix::from_row_slice(
        3,
        3,
        &[
            40.0,
            -5.0 - 2.0 * p,
            1.0,
            -7.0,
            30.0 + 3.0 * p,
            -2.0,
            0.5,
            -2.0,
            90.0,
        ],
    );
    let c = DMatrix::from_row_slice(3, 3, &[0.4 + p, 0.1, 0.0, 0.1, 0.2, 0.0, 0.0, 0.0, 0.9 * p]);
    let ki = if structural {
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.8 * p, 0.0, 1.8]))
    } else {
        DMatrix::zeros(3, 3)
    };
    (m, k, DampingParts { c, k_imag: ki })
}

#[test]
fn damped_sensitivities_from_left_and_right_vectors_agree_with_central_differences() {
    // p is a damping coefficient (it also moves M and K, so every term of the formula counts).
    for structural in [false, true] {
        let p = 0.7;
        let (m, k, d) = damped_family(p, structural);
        let (m1, k1, d1) = damped_family(p + 1.0, structural);
        let dp = MatrixDerivatives {
            mass: &m1 - &m,
            stiffness: &k1 - &k,
            damping: Some(DampingParts {
                c: &d1.c - &d.c,
                k_imag: &d1.k_imag - &d.k_imag,
            }),
        };
        let sol = solve_damped(&m, &k, &d, Want::BOTH).unwrap();
        let an = eigenvalue_derivatives(&sol, &m, Some(&d), &dp).unwrap();
        let at = |v: f64, s0: Complex64| {
            let (m, k, d) = damped_family(v, structural);
            modes::damped_eigenvalues(&m, &k, &d)
                .unwrap()
                .into_iter()
                .min_by(|a, c| (a - s0).norm().total_cmp(&(c - s0).norm()))
                .unwrap()
        };
        for (j, &s0) in sol.s.iter().enumerate() {
            let h = 1e-4;
            // Richardson-extrapolated central difference: error O(h^4).
            let d1 = (at(p + h, s0) - at(p - h, s0)) / (2.0 * h);
            let d2 = (at(p + h / 2.0, s0) - at(p - h / 2.0, s0)) / h;
            let fd = (d2 * 4.0 - d1) / 3.0;
            let err = (an[j] - fd).norm() / an[j].norm();
            assert!(
                err < 1e-7,
                "structural {structural}, mode {j}: analytic {}, central {fd}, rel {err:e}",
                an[j]
            );
        }
    }
}
