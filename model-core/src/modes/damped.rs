//! Damped complex modes: `s^2 M q + s C q + K q = 0` with `K = K_re + i K_imag` (structural
//! loss factors) through a first-order form of size `2n` (docs/model.md, damping).
//!
//! With the mass metric `M = L L^T` of [`MassMetric`] (a scaling for a diagonal `M`),
//! `Kt = L^-1 K L^-T`, `Ct = L^-1 C L^-T` and `z = (x, s x / g)`, `x = L^T q`, the problem is
//! `B z = s z` with
//!
//! ```text
//! B = [    0      g I ]
//!     [ -Kt / g   -Ct ]
//! ```
//!
//! The scale `g = sqrt(||Kt||_F)` (1 for a zero stiffness) makes both block rows about as large
//! as the largest `|s|`: unscaled (`g = 1`) the form has norm `||Kt||` (about the largest
//! `|s|^2`) and the low modes would lose `|s|_max / |s|` of their digits. Left vectors of `B`
//! are `(., w2)` with `w2^H (s^2 + s Ct + Kt) = 0`, so `y = L^-T w2`; right vectors give
//! `q = L^-T x`.
//!
//! `B` is real when `K_imag = 0` (the bounded real Schur road of [`real_schur`]), complex
//! otherwise (faer's complex eigen-solver, whose QR iteration has LAPACK's limit). Of the `2n`
//! roots each physical mode is reported once: sorted by decreasing `Im s`, then decreasing
//! `Re s`, the first `n`. For real `C` and `K` that keeps the `Im s > 0` member of every
//! conjugate pair and the larger half of the real roots (for an undamped divergence pair
//! `+-sqrt(-nu)` the positive one, as the undamped road reports); with loss factors the roots
//! have no conjugate partners and the `n` with the largest `Im s` are the positive-frequency ones.
//!
//! **Residual** of a damped mode: `||(s^2 M + s C + K) q|| / ((|s|^2 ||M|| + |s| ||C|| + ||K||)
//! ||q||)` (Frobenius norms, `||K||` of the complex `K`): the backward error of the quadratic
//! problem. It reduces to about the undamped residual when `C = 0`.

use super::classify::by_frequency;
use super::eigen::{
    check_finite, check_residuals, frequency_order, normalize, EigenSolution, Want,
};
use super::error::{Magnitudes, SolveError};
use super::schur::{iteration_limit, left_vectors, real_schur, right_vectors};
use super::standard::{check_matrix, MassMetric};
use crate::model::DampingParts;
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{c64, Mat, Par};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// The first-order matrix `B`, real or complex.
enum Form {
    Real(DMatrix<f64>),
    Complex(Mat<c64>),
}

/// Checks the inputs and builds `B` with the metric that maps its vectors back.
fn first_order(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DampingParts,
) -> Result<(Form, MassMetric), SolveError> {
    let n = mass.nrows();
    check_matrix("mass", mass, n)?;
    check_matrix("stiffness", stiffness, n)?;
    check_matrix("damping", &damping.c, n)?;
    check_matrix("structural damping (K_imag)", &damping.k_imag, n)?;
    let metric = MassMetric::of(mass)?;
    let kt = metric.congruence(stiffness);
    let ct = metric.congruence(&damping.c);
    let complex = damping.k_imag.iter().any(|&x| x != 0.0);
    let kit = complex.then(|| metric.congruence(&damping.k_imag));
    let knorm = match &kit {
        Some(ki) => (kt.norm_squared() + ki.norm_squared()).sqrt(),
        None => kt.norm(),
    };
    let g = if knorm > 0.0 && knorm.is_finite() {
        knorm.sqrt()
    } else {
        1.0
    };
    let overflow = kt.iter().chain(ct.iter()).any(|x| !x.is_finite())
        || kit
            .as_ref()
            .is_some_and(|k| k.iter().any(|x| !x.is_finite()));
    if overflow || !knorm.is_finite() {
        return Err(SolveError::Overflow {
            magnitudes: magnitudes(mass, stiffness, damping),
        });
    }
    let m = 2 * n;
    let form = match kit {
        None => Form::Real(DMatrix::from_fn(m, m, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => {
                if i + n == j {
                    g
                } else {
                    0.0
                }
            }
            (false, true) => -kt[(i - n, j)] / g,
            (false, false) => -ct[(i - n, j - n)],
        })),
        Some(ki) => Form::Complex(Mat::from_fn(m, m, |i, j| match (i < n, j < n) {
            (true, true) => c64::new(0.0, 0.0),
            (true, false) => c64::new(if i + n == j { g } else { 0.0 }, 0.0),
            (false, true) => c64::new(-kt[(i - n, j)] / g, -ki[(i - n, j)] / g),
            (false, false) => c64::new(-ct[(i - n, j - n)], 0.0),
        })),
    };
    Ok((form, metric))
}

/// Magnitudes of the four input matrices.
fn magnitudes(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>, d: &DampingParts) -> Magnitudes {
    Magnitudes::of(&[
        ("M", mass),
        ("K", stiffness),
        ("C", &d.c),
        ("K_imag", &d.k_imag),
    ])
}

/// The `2n` eigenvalues of `B` and, if asked, its right and left vectors (columns).
type Roots = (
    Vec<Complex64>,
    Option<DMatrix<Complex64>>,
    Option<DMatrix<Complex64>>,
);

fn roots(form: Form, want: Want) -> Result<Roots, SolveError> {
    match form {
        Form::Real(b) => {
            let schur = real_schur(b, want.right || want.left)?;
            let right = want.right.then(|| right_vectors(&schur));
            let left = want.left.then(|| left_vectors(&schur));
            Ok((schur.eigenvalues(), right, left))
        }
        Form::Complex(b) => {
            let m = b.nrows();
            let flag = |x: bool| {
                if x {
                    ComputeEigenvectors::Yes
                } else {
                    ComputeEigenvectors::No
                }
            };
            let scratch = evd::evd_scratch::<c64>(
                m,
                flag(want.left),
                flag(want.right),
                Par::Seq,
                Default::default(),
            );
            let mut mem = faer::dyn_stack::MemBuffer::new(scratch);
            let mut s = faer::diag::Diag::<c64>::zeros(m);
            let mut ur = want.right.then(|| Mat::<c64>::zeros(m, m));
            let mut ul = want.left.then(|| Mat::<c64>::zeros(m, m));
            evd::evd_cplx(
                b.as_ref(),
                s.as_mut(),
                ul.as_mut().map(|u| u.as_mut()),
                ur.as_mut().map(|u| u.as_mut()),
                Par::Seq,
                faer::dyn_stack::MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|_| SolveError::NoConvergence {
                iterations: iteration_limit(m),
                limit: iteration_limit(m),
                magnitudes: Magnitudes::default(),
            })?;
            let to_na = |u: Mat<c64>| DMatrix::from_fn(m, m, |i, j| u[(i, j)]);
            Ok(((0..m).map(|i| s[i]).collect(), ur.map(to_na), ul.map(to_na)))
        }
    }
}

/// The `n` physical roots of `2n` (see the module docs), as indices.
fn physical(lambda: &[Complex64], n: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..lambda.len()).collect();
    idx.sort_by(|&a, &b| {
        lambda[b]
            .im
            .total_cmp(&lambda[a].im)
            .then(lambda[b].re.total_cmp(&lambda[a].re))
    });
    idx.truncate(n);
    idx
}

/// Rows `rows` of the columns `cols` of `v`.
fn block(
    v: &DMatrix<Complex64>,
    rows: std::ops::Range<usize>,
    cols: &[usize],
) -> DMatrix<Complex64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| v[(rows.start + i, cols[j])])
}

/// Solves `s^2 M q + s C q + (K + i K_imag) q = 0`, with the vectors asked for.
pub fn solve_damped(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DampingParts,
    want: Want,
) -> Result<EigenSolution, SolveError> {
    let n = mass.nrows();
    let (form, metric) = first_order(mass, stiffness, damping)?;
    let mats = [
        ("M", mass),
        ("K", stiffness),
        ("C", &damping.c),
        ("K_imag", &damping.k_imag),
    ];
    let (lambda, right, left) = roots(form, want).map_err(|e| e.with_magnitudes(&mats))?;
    check_finite(&lambda, &mats)?;
    let keep = physical(&lambda, n);
    let kept: Vec<Complex64> = keep.iter().map(|&j| lambda[j]).collect();
    let order = frequency_order(&kept);
    let cols: Vec<usize> = order.iter().map(|&j| keep[j]).collect();
    let s: Vec<Complex64> = cols.iter().map(|&j| lambda[j]).collect();
    let mut residual_list = Vec::new();
    let right = match right {
        Some(z) => {
            let q = normalize(metric.to_dofs(block(&z, 0..n, &cols)));
            residual_list = damped_residuals(mass, stiffness, damping, &s, &q);
            check_residuals(&s, &residual_list, &mats)?;
            Some(q)
        }
        None => None,
    };
    let left = left.map(|w| normalize(metric.to_dofs(block(&w, n..2 * n, &cols))));
    Ok(EigenSolution {
        s,
        right,
        left,
        residuals: residual_list,
    })
}

/// Eigenvalues `s` of the damped problem (no vectors), sorted by [`by_frequency`].
pub fn damped_eigenvalues(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DampingParts,
) -> Result<Vec<Complex64>, SolveError> {
    let n = mass.nrows();
    let (form, _) = first_order(mass, stiffness, damping)?;
    let mats = [
        ("M", mass),
        ("K", stiffness),
        ("C", &damping.c),
        ("K_imag", &damping.k_imag),
    ];
    let (lambda, _, _) = roots(form, Want::VALUES).map_err(|e| e.with_magnitudes(&mats))?;
    check_finite(&lambda, &mats)?;
    let mut s: Vec<Complex64> = physical(&lambda, n)
        .into_iter()
        .map(|j| lambda[j])
        .collect();
    s.sort_by(by_frequency);
    Ok(s)
}

/// The residual (module docs) of every column `q_j` of `vectors` with `s[j]`.
pub fn damped_residuals(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DampingParts,
    s: &[Complex64],
    vectors: &DMatrix<Complex64>,
) -> Vec<f64> {
    let qr = vectors.map(|z| z.re);
    let qi = vectors.map(|z| z.im);
    let prod = |x: &DMatrix<f64>| {
        let (a, b) = (x * &qr, x * &qi);
        DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
            Complex64::new(a[(i, j)], b[(i, j)])
        })
    };
    let (mq, cq, kq, kiq) = (
        prod(mass),
        prod(&damping.c),
        prod(stiffness),
        prod(&damping.k_imag),
    );
    let (mn, cn) = (mass.norm(), damping.c.norm());
    let kn = (stiffness.norm_squared() + damping.k_imag.norm_squared()).sqrt();
    let i = Complex64::i();
    (0..vectors.ncols())
        .map(|j| {
            let sj = s[j];
            let mut r2 = 0.0;
            for row in 0..vectors.nrows() {
                let r =
                    mq[(row, j)] * sj * sj + cq[(row, j)] * sj + kq[(row, j)] + kiq[(row, j)] * i;
                r2 += r.norm_sqr();
            }
            let scale = match sj.norm_sqr() * mn + sj.norm() * cn + kn {
                x if x > 0.0 => x,
                _ => 1.0,
            };
            r2.sqrt() / (scale * vectors.column(j).norm())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small damped gyroscopic-free system with a non-diagonal mass.
    fn small(complex: bool) -> (DMatrix<f64>, DMatrix<f64>, DampingParts) {
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 1.0]);
        let k =
            DMatrix::from_row_slice(3, 3, &[40.0, -5.0, 1.0, -7.0, 30.0, -2.0, 0.5, -2.0, 90.0]);
        let c = DMatrix::from_row_slice(3, 3, &[0.4, 0.1, 0.0, 0.1, 0.2, 0.0, 0.0, 0.0, 0.9]);
        let ki = if complex {
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.8, 0.0, 1.8]))
        } else {
            DMatrix::zeros(3, 3)
        };
        (m, k, DampingParts { c, k_imag: ki })
    }

    #[test]
    fn damped_vectors_solve_the_quadratic_problem_on_both_roads() {
        for complex in [false, true] {
            let (m, k, d) = small(complex);
            let sol = solve_damped(&m, &k, &d, Want::BOTH).unwrap();
            assert_eq!(sol.s.len(), 3);
            assert!(sol.s.iter().all(|s| s.im > 0.0), "{:?}", sol.s);
            assert!(
                sol.residuals.iter().all(|&r| r < 1e-13),
                "{:?}",
                sol.residuals
            );
            // Left vectors: y^H P(s) = 0, i.e. P(s)^H y = 0.
            let y = sol.left.unwrap();
            for (j, &s) in sol.s.iter().enumerate() {
                let p = DMatrix::from_fn(3, 3, |a, b| {
                    Complex64::new(m[(a, b)], 0.0) * s * s
                        + Complex64::new(d.c[(a, b)], 0.0) * s
                        + Complex64::new(k[(a, b)], d.k_imag[(a, b)])
                });
                let r = p.adjoint() * y.column(j);
                assert!(r.norm() < 1e-12 * p.norm(), "left {j}: {}", r.norm());
            }
            let values = damped_eigenvalues(&m, &k, &d).unwrap();
            for (a, b) in values.iter().zip(&sol.s) {
                assert!((a - b).norm() < 1e-12 * b.norm(), "{a} vs {b}");
            }
            // Each s is a root of det(s^2 M + s C + K) (the 3x3 determinant, a closed form).
            for &s in &sol.s {
                let p = DMatrix::from_fn(3, 3, |a, b| {
                    Complex64::new(m[(a, b)], 0.0) * s * s
                        + Complex64::new(d.c[(a, b)], 0.0) * s
                        + Complex64::new(k[(a, b)], d.k_imag[(a, b)])
                });
                let det = p.determinant();
                let scale = p.norm().powi(3);
                assert!(det.norm() < 1e-12 * scale, "det {det} at {s}");
            }
        }
    }

    #[test]
    fn zero_damping_keeps_the_undamped_roots() {
        let (m, k, _) = small(false);
        let zero = DampingParts {
            c: DMatrix::zeros(3, 3),
            k_imag: DMatrix::zeros(3, 3),
        };
        let a = solve_damped(&m, &k, &zero, Want::RIGHT).unwrap().s;
        let b = super::super::eigen::eigenvalues(&m, &k).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() < 1e-12 * y.norm(), "{x} vs {y}");
        }
    }

    #[test]
    fn bad_damping_is_a_typed_error() {
        let (m, k, mut d) = small(false);
        d.c[(0, 1)] = f64::INFINITY;
        let e = solve_damped(&m, &k, &d, Want::VALUES).unwrap_err();
        assert!(
            matches!(
                e,
                SolveError::NonFinite {
                    matrix: "damping",
                    ..
                }
            ),
            "{e}"
        );
        d.c = DMatrix::zeros(2, 2);
        let e = damped_eigenvalues(&m, &k, &d).unwrap_err();
        assert!(
            matches!(
                e,
                SolveError::Shape {
                    matrix: "damping",
                    ..
                }
            ),
            "{e}"
        );
    }
}
