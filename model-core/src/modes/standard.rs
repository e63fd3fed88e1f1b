//! The standard form of `K q = nu M q` on the mass metric, written once for every solve.
//!
//! `M` is symmetric positive definite, so with `M = L L^T` the problem becomes `A v = nu v`,
//! `A = L^-1 K L^-T`, `q = L^-T v` (and the same map for left vectors: `w^H A = nu w^H` gives
//! `y = L^-T w` with `y^H K = nu y^H M`). For a diagonal `M` (every beam brake: its bases are
//! orthogonal) `L = M^1/2` and the congruence is a row and column scaling, cheaper and better
//! conditioned than a generalized (QZ) solve; otherwise a Cholesky factor. Damped problems map
//! `C` and `K_imag` with the same congruence (docs/model.md, damping).

use super::error::{Magnitudes, SolveError};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Off-diagonal mass entries at most this fraction of `sqrt(m_ii m_jj)` count as zero.
///
/// The bases are orthogonal, so `M` is diagonal in exact arithmetic, but its integrals leave
/// round-off off the diagonal (up to about `2e-15` relative on the 66-dof brake, on both roads).
/// An exact-zero test would send every solve through a Cholesky factor, an explicit inverse and
/// a triangular solve for the vectors; dropping entries this small changes the eigenvalues by at
/// most about this fraction.
pub const DIAGONAL_MASS_TOLERANCE: f64 = 1e-12;

/// Whether `M` is diagonal up to [`DIAGONAL_MASS_TOLERANCE`] (then the metric is a scaling).
/// With a non-positive diagonal entry only exact zeros count, so such a mass still gets
/// [`SolveError::MassNotPositive`].
pub fn is_diagonal(mass: &DMatrix<f64>) -> bool {
    let n = mass.nrows();
    let d: Vec<f64> = (0..n).map(|i| mass[(i, i)]).collect();
    if d.iter().any(|&x| x <= 0.0) {
        return (0..n).all(|j| (0..n).all(|i| i == j || mass[(i, j)] == 0.0));
    }
    (0..n).all(|j| {
        (0..n)
            .all(|i| i == j || mass[(i, j)].abs() <= DIAGONAL_MASS_TOLERANCE * (d[i] * d[j]).sqrt())
    })
}

/// Checks that `x` is `n x n` with finite entries (`what` names it in the error).
pub fn check_matrix(what: &'static str, x: &DMatrix<f64>, n: usize) -> Result<(), SolveError> {
    if x.nrows() != n || x.ncols() != n {
        return Err(SolveError::Shape {
            matrix: what,
            rows: x.nrows(),
            cols: x.ncols(),
            n,
        });
    }
    for j in 0..n {
        for i in 0..n {
            let v = x[(i, j)];
            if !v.is_finite() {
                return Err(SolveError::NonFinite {
                    matrix: what,
                    row: i,
                    col: j,
                    value: v,
                    labels: Vec::new(),
                });
            }
        }
    }
    Ok(())
}

/// The mass metric `M = L L^T`: what maps a matrix into the standard form and vectors back.
#[derive(Clone, Debug)]
pub enum MassMetric {
    /// Diagonal `M`: `L = diag(sqrt(m_ii))`, held as `1 / sqrt(m_ii)`.
    Diagonal(Vec<f64>),
    /// Any symmetric positive definite `M`: the Cholesky factor `L` and its inverse.
    Cholesky {
        /// Lower-triangular `L`.
        l: DMatrix<f64>,
        /// `L^-1`.
        l_inv: DMatrix<f64>,
    },
}

impl MassMetric {
    /// The metric of a finite square `mass` (checked by the caller), or
    /// [`SolveError::MassNotPositive`].
    pub fn of(mass: &DMatrix<f64>) -> Result<Self, SolveError> {
        let n = mass.nrows();
        if is_diagonal(mass) {
            if let Some(dof) = (0..n).find(|&i| mass[(i, i)] <= 0.0) {
                return Err(SolveError::MassNotPositive {
                    dof: Some(dof),
                    labels: Vec::new(),
                });
            }
            return Ok(MassMetric::Diagonal(
                (0..n).map(|i| mass[(i, i)].sqrt().recip()).collect(),
            ));
        }
        let chol = nalgebra::Cholesky::new(mass.clone()).ok_or(SolveError::MassNotPositive {
            dof: None,
            labels: Vec::new(),
        })?;
        let l = chol.l();
        let l_inv = l.clone().try_inverse().ok_or(SolveError::MassNotPositive {
            dof: None,
            labels: Vec::new(),
        })?;
        Ok(MassMetric::Cholesky { l, l_inv })
    }

    /// `L^-1 X L^-T` (for the diagonal metric exactly `d_i x_ij d_j`).
    pub fn congruence(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        match self {
            MassMetric::Diagonal(d) => {
                let n = d.len();
                DMatrix::from_fn(n, n, |i, j| d[i] * x[(i, j)] * d[j])
            }
            MassMetric::Cholesky { l_inv, .. } => l_inv * x * l_inv.transpose(),
        }
    }

    /// `L^-T v` for every column of a real `v` (packed standard-form vectors back to dofs).
    pub fn to_dofs_real(&self, v: DMatrix<f64>) -> DMatrix<f64> {
        match self {
            MassMetric::Diagonal(d) => scale_rows(v, d),
            MassMetric::Cholesky { l, .. } => {
                // L is invertible (its inverse exists), so the solve cannot fail.
                l.transpose().solve_upper_triangular(&v).unwrap_or(v)
            }
        }
    }

    /// `L^-T v` for every column of `v` (standard-form vectors back to dof coordinates).
    pub fn to_dofs(&self, v: DMatrix<Complex64>) -> DMatrix<Complex64> {
        match self {
            MassMetric::Diagonal(d) => scale_rows(v, d),
            MassMetric::Cholesky { l, .. } => {
                let lt = l.transpose().map(|x| Complex64::new(x, 0.0));
                // L is invertible (its inverse exists), so the solve cannot fail.
                lt.solve_upper_triangular(&v).unwrap_or(v)
            }
        }
    }
}

/// `A = L^-1 K L^-T` with the metric that maps its vectors back.
#[derive(Clone, Debug)]
pub struct StandardForm {
    /// The standard-form matrix whose eigenvalues are `nu`.
    pub a: DMatrix<f64>,
    /// The mass metric.
    pub metric: MassMetric,
}

impl StandardForm {
    /// Checks `M` and `K` (square, same size, finite, `M` positive definite) and forms `A`; an
    /// `A` that overflows is [`SolveError::Overflow`] with the magnitudes of the inputs.
    pub fn new(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Result<Self, SolveError> {
        let n = mass.nrows();
        check_matrix("mass", mass, n)?;
        check_matrix("stiffness", stiffness, n)?;
        let metric = MassMetric::of(mass)?;
        let a = metric.congruence(stiffness);
        if a.iter().any(|x| !x.is_finite()) {
            return Err(SolveError::Overflow {
                magnitudes: Magnitudes::of(&[("M", mass), ("K", stiffness)]),
            });
        }
        Ok(StandardForm { a, metric })
    }
}

/// `diag(d) v`: row `i` of `v` times `d[i]` (real or complex `v`).
fn scale_rows<T>(mut v: DMatrix<T>, d: &[f64]) -> DMatrix<T>
where
    T: nalgebra::Scalar + std::ops::MulAssign<f64>,
{
    for mut col in v.column_iter_mut() {
        for (z, &di) in col.iter_mut().zip(d) {
            *z *= di;
        }
    }
    v
}
