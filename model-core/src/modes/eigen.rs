//! The eigen-solution of `s^2 M q + K q = 0` (`K q = nu M q`, `s^2 = -nu`): one road for
//! values only and with vectors, both from the [`StandardForm`] and the bounded
//! [`real_schur`] (docs/model.md, eigenproblem).
//!
//! **What a result promises.** Every solve ends (the QR iteration has a limit); a solve that
//! cannot be trusted is an error, never a result: a non-finite eigenvalue, a standard form that
//! overflows, or (with vectors) a mode whose residual exceeds [`TRUSTED_RESIDUAL`]. The error
//! carries the magnitudes of the input matrices, since entries far apart (say `1e300` against
//! `1`) are the usual cause. A values-only solve has no residual to check: it promises finite
//! eigenvalues from a converged iteration.

use super::classify::{by_frequency, s_from_nu};
pub use super::error::{Magnitudes, SolveError, TRUSTED_RESIDUAL};
use super::schur::{left_vectors, packed_to_complex, real_schur, right_vectors_packed};
use super::standard::StandardForm;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Which eigenvectors to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Want {
    /// Right vectors `q` (`(s^2 M + s C + K) q = 0`).
    pub right: bool,
    /// Left vectors `y` (`y^H (s^2 M + s C + K) = 0`).
    pub left: bool,
}

impl Want {
    /// No vectors.
    pub const VALUES: Want = Want {
        right: false,
        left: false,
    };
    /// Right vectors.
    pub const RIGHT: Want = Want {
        right: true,
        left: false,
    };
    /// Right and left vectors.
    pub const BOTH: Want = Want {
        right: true,
        left: true,
    };
}

/// Eigenvalues `s` (one per mode, `Im s >= 0`, sorted by [`by_frequency`]) with the vectors
/// asked for (columns in `s` order).
#[derive(Clone, Debug)]
pub struct EigenSolution {
    /// Eigenvalues `s`, 1/s.
    pub s: Vec<Complex64>,
    /// Right vectors `q`, unit 2-norm, largest entry real and positive.
    pub right: Option<DMatrix<Complex64>>,
    /// Left vectors `y`, unit 2-norm, largest entry real and positive.
    pub left: Option<DMatrix<Complex64>>,
    /// Residual of every right vector (empty without right vectors), each at most
    /// [`TRUSTED_RESIDUAL`].
    pub residuals: Vec<f64>,
}

/// The permutation that sorts `s` by [`by_frequency`].
pub(crate) fn frequency_order(s: &[Complex64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| by_frequency(&s[a], &s[b]));
    order
}

/// Columns of `v` in `order`.
pub(crate) fn permute_columns(v: &DMatrix<Complex64>, order: &[usize]) -> DMatrix<Complex64> {
    let mut out = DMatrix::zeros(v.nrows(), order.len());
    for (j, &o) in order.iter().enumerate() {
        out.set_column(j, &v.column(o));
    }
    out
}

/// The first non-finite value of `values`, as an error.
pub(crate) fn check_finite(
    values: &[Complex64],
    matrices: &[(&'static str, &DMatrix<f64>)],
) -> Result<(), SolveError> {
    match values
        .iter()
        .find(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        Some(&value) => Err(SolveError::NonFiniteEigenvalue {
            value,
            magnitudes: Magnitudes::of(matrices),
        }),
        None => Ok(()),
    }
}

/// The first residual above [`TRUSTED_RESIDUAL`] (or NaN), as an error.
pub(crate) fn check_residuals(
    s: &[Complex64],
    residuals: &[f64],
    matrices: &[(&'static str, &DMatrix<f64>)],
) -> Result<(), SolveError> {
    match residuals
        .iter()
        .position(|r| r.is_nan() || *r > TRUSTED_RESIDUAL)
    {
        Some(mode) => Err(SolveError::Inaccurate {
            mode: mode + 1,
            s: s[mode],
            residual: residuals[mode],
            magnitudes: Magnitudes::of(matrices),
        }),
        None => Ok(()),
    }
}

/// Solves `s^2 M q + K q = 0` (undamped), with the vectors asked for.
pub fn solve(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    want: Want,
) -> Result<EigenSolution, SolveError> {
    let inputs = [("M", mass), ("K", stiffness)];
    let sf = StandardForm::new(mass, stiffness)?;
    let vectors = want.right || want.left;
    let schur = real_schur(sf.a, vectors).map_err(|e| e.with_magnitudes(&inputs))?;
    let nu = schur.eigenvalues();
    check_finite(&nu, &inputs)?;
    let s_all: Vec<Complex64> = nu.iter().map(|&z| s_from_nu(z)).collect();
    let order = frequency_order(&s_all);
    let s: Vec<Complex64> = order.iter().map(|&j| s_all[j]).collect();
    let mut residual_list = Vec::new();
    let right = if want.right {
        // Residuals on the packed real vectors (one real product per matrix, a conjugate pair
        // once), then complex, sorted and normalized.
        let p = sf.metric.to_dofs_real(right_vectors_packed(&schur));
        let by_solver = packed_residuals(mass, stiffness, &nu, &p);
        residual_list = order.iter().map(|&j| by_solver[j]).collect();
        check_residuals(&s, &residual_list, &inputs)?;
        Some(normalize(permute_columns(
            &packed_to_complex(&p, &schur.wi),
            &order,
        )))
    } else {
        None
    };
    let left = want.left.then(|| {
        normalize(permute_columns(
            &sf.metric.to_dofs(left_vectors(&schur)),
            &order,
        ))
    });
    Ok(EigenSolution {
        s,
        right,
        left,
        residuals: residual_list,
    })
}

/// Eigenvalues `s` of `s^2 M q + K q = 0` (no vectors: the cheapest solve), sorted by
/// [`by_frequency`].
pub fn eigenvalues(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<Vec<Complex64>, SolveError> {
    let inputs = [("M", mass), ("K", stiffness)];
    let sf = StandardForm::new(mass, stiffness)?;
    let schur = real_schur(sf.a, false).map_err(|e| e.with_magnitudes(&inputs))?;
    let nu = schur.eigenvalues();
    check_finite(&nu, &inputs)?;
    let mut s: Vec<Complex64> = nu.into_iter().map(s_from_nu).collect();
    s.sort_by(by_frequency);
    Ok(s)
}

/// Each column to unit 2-norm with its largest entry real and positive (a reproducible phase).
pub(crate) fn normalize(mut v: DMatrix<Complex64>) -> DMatrix<Complex64> {
    for mut col in v.column_iter_mut() {
        // Squared moduli only (no hypot per entry): this runs on every vector of every solve.
        let (mut norm2, mut big, mut big2) = (0.0, Complex64::new(0.0, 0.0), 0.0);
        for &z in col.iter() {
            let z2 = z.norm_sqr();
            norm2 += z2;
            if z2 > big2 {
                big2 = z2;
                big = z;
            }
        }
        if norm2 > 0.0 && big2 > 0.0 {
            let phase = big.conj() / big.norm();
            let scale = phase / norm2.sqrt();
            for z in col.iter_mut() {
                *z *= scale;
            }
        }
    }
    v
}

/// [`residual`] of every vector of a packed real matrix `p` ([`right_vectors_packed`] in dof
/// coordinates) with its eigenvalue `nu[j]`: `K P` and `M P` once, a conjugate pair's
/// residual (the same for both members) computed once.
pub fn packed_residuals(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    nu: &[Complex64],
    p: &DMatrix<f64>,
) -> Vec<f64> {
    let (kp, mp) = (stiffness * p, mass * p);
    let knorm = match stiffness.norm() {
        x if x > 0.0 => x,
        _ => 1.0,
    };
    let n = p.ncols();
    let mut out = vec![0.0; n];
    let mut j = 0;
    while j < n {
        if nu[j].im != 0.0 && j + 1 < n {
            let (mut r2, mut q2) = (0.0, 0.0);
            for i in 0..p.nrows() {
                let q = Complex64::new(p[(i, j)], p[(i, j + 1)]);
                let kq = Complex64::new(kp[(i, j)], kp[(i, j + 1)]);
                let mq = Complex64::new(mp[(i, j)], mp[(i, j + 1)]);
                r2 += (kq - mq * nu[j]).norm_sqr();
                q2 += q.norm_sqr();
            }
            out[j] = r2.sqrt() / (knorm * q2.sqrt());
            out[j + 1] = out[j];
            j += 2;
        } else {
            let (mut r2, mut q2) = (0.0, 0.0);
            for i in 0..p.nrows() {
                r2 += (kp[(i, j)] - mp[(i, j)] * nu[j].re).powi(2);
                q2 += p[(i, j)].powi(2);
            }
            out[j] = r2.sqrt() / (knorm * q2.sqrt());
            j += 1;
        }
    }
    out
}

/// [`residual`] of every column `q_j` of `vectors` with `nu[j]`, from two real products per
/// matrix (`K Q`, `M Q`) instead of a complex copy of `K` and `M` per mode.
pub fn residuals(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    nu: &[Complex64],
    vectors: &DMatrix<Complex64>,
) -> Vec<f64> {
    let qr = vectors.map(|z| z.re);
    let qi = vectors.map(|z| z.im);
    let (kr, ki) = (stiffness * &qr, stiffness * &qi);
    let (mr, mi) = (mass * &qr, mass * &qi);
    // A zero K (no stiffness at all) has nu = 0 and a zero residual: measure it absolutely.
    let knorm = match stiffness.norm() {
        x if x > 0.0 => x,
        _ => 1.0,
    };
    (0..vectors.ncols())
        .map(|j| {
            let l = nu[j];
            let mut r2 = 0.0;
            for i in 0..vectors.nrows() {
                let mq = Complex64::new(mr[(i, j)], mi[(i, j)]);
                let r = Complex64::new(kr[(i, j)], ki[(i, j)]) - mq * l;
                r2 += r.norm_sqr();
            }
            let qn = vectors.column(j).norm();
            r2.sqrt() / (knorm * qn)
        })
        .collect()
}

/// `||K q + s^2 M q|| / (||K||_F ||q||)` for `s^2 = -nu`: the residual of an undamped mode
/// (`||K||_F` taken as 1 for a zero `K`).
pub fn residual(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    nu: Complex64,
    q: &DVector<Complex64>,
) -> f64 {
    let kc = stiffness.map(|x| Complex64::new(x, 0.0));
    let mc = mass.map(|x| Complex64::new(x, 0.0));
    let r = &kc * q - &mc * q * nu;
    let knorm = match stiffness.norm() {
        x if x > 0.0 => x,
        _ => 1.0,
    };
    r.norm() / (knorm * q.norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::standard::is_diagonal;
    use crate::{brakes, Model, RuntimeModel};

    #[test]
    fn the_brake_mass_counts_as_diagonal_and_round_off_does_not_matter() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        assert!(is_diagonal(&m));
        let exact = DMatrix::from_diagonal(&m.diagonal());
        let a = eigenvalues(&m, &k).unwrap();
        let b = eigenvalues(&exact, &k).unwrap();
        assert_eq!(a, b, "the same scaled matrix, so the same values");
        // A real coupling is not dropped.
        let mut coupled = m.clone();
        coupled[(0, 1)] = 1e-6 * (m[(0, 0)] * m[(1, 1)]).sqrt();
        coupled[(1, 0)] = coupled[(0, 1)];
        assert!(!is_diagonal(&coupled));
    }

    #[test]
    fn batched_residuals_equal_the_per_mode_ones_and_are_tiny_on_the_brake() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        let sol = solve(&m, &k, Want::RIGHT).unwrap();
        let q = sol.right.unwrap();
        let nu: Vec<Complex64> = sol.s.iter().map(|s| -s * s).collect();
        let batch = residuals(&m, &k, &nu, &q);
        for (j, r) in batch.iter().enumerate() {
            let one = residual(&m, &k, nu[j], &q.column(j).into_owned());
            assert!((r - one).abs() <= 1e-13 + 1e-6 * one, "{j}: {r} vs {one}");
            assert!(*r < 1e-12, "mode {j}: residual {r:e}");
        }
        assert_eq!(sol.residuals.len(), batch.len());
        for (j, (a, b)) in sol.residuals.iter().zip(&batch).enumerate() {
            assert!((a - b).abs() <= 1e-13 + 1e-6 * b, "{j}: packed {a} vs {b}");
        }
    }

    #[test]
    fn left_vectors_are_left_vectors_on_the_brake() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        let sol = solve(&m, &k, Want::BOTH).unwrap();
        let y = sol.left.unwrap();
        let (kc, mc) = (
            k.map(|x| Complex64::new(x, 0.0)),
            m.map(|x| Complex64::new(x, 0.0)),
        );
        for (j, s) in sol.s.iter().enumerate() {
            let yj = y.column(j);
            let r = kc.adjoint() * yj + mc.adjoint() * yj * (s * s).conj();
            let rel = r.norm() / (k.norm() * yj.norm());
            assert!(rel < 1e-12, "mode {j}: left residual {rel:e}");
        }
    }

    #[test]
    fn values_only_and_vector_solves_agree() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        let a = eigenvalues(&m, &k).unwrap();
        let b = solve(&m, &k, Want::RIGHT).unwrap().s;
        let scale = a.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() < 1e-12 * scale, "{x} vs {y}");
        }
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let m = DMatrix::<f64>::identity(3, 3);
        let mut k = DMatrix::<f64>::identity(3, 3);
        k[(1, 2)] = f64::NAN;
        let e = eigenvalues(&m, &k).unwrap_err();
        assert!(
            matches!(
                e,
                SolveError::NonFinite {
                    matrix: "stiffness",
                    row: 1,
                    col: 2,
                    ..
                }
            ),
            "{e}"
        );
        let e = eigenvalues(&m, &DMatrix::identity(2, 2)).unwrap_err();
        assert!(matches!(e, SolveError::Shape { .. }), "{e}");
        let mut bad = m.clone();
        bad[(2, 2)] = 0.0;
        let e = eigenvalues(&bad, &m).unwrap_err();
        assert_eq!(
            e,
            SolveError::MassNotPositive {
                dof: Some(2),
                labels: Vec::new()
            }
        );
        // Entries 1e300 apart: a tiny mass under a huge stiffness overflows the scaling.
        let mut tiny = m.clone();
        tiny[(0, 0)] = 1e-300;
        let mut huge = m.clone();
        huge[(0, 0)] = 1e300;
        let e = eigenvalues(&tiny, &huge).unwrap_err();
        assert!(matches!(e, SolveError::Overflow { .. }), "{e}");
        assert!(e.to_string().contains("1.0e300"), "{e}");
    }
}
