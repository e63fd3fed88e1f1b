//! Eigenvalues of a sample, and the vectors of the squealing modes only (for their disc wave).
//!
//! Undamped: the standard form `A = L^-1 K L^-T` and its real Schur form `A = Z T Z^T` (the
//! bounded iteration of `modes::schur`); accumulating `Z` costs about what the
//! values-only iteration costs, so the eigenvalues and, only for the squealing modes, their
//! vectors come from one factorisation: inverse iteration on the quasi-triangular `T` (an upper
//! Hessenberg matrix, so its LU with partial pivoting costs `O(n^2)`: row swaps only between
//! neighbours), then `Z` and `L^-T`. Damped: the
//! values from [`crate::modes::eigenvalues_of`], and per squealing mode inverse iteration on the
//! quadratic `Q(s) = s^2 M + s C + K + i K_imag` with a dense complex LU.

use crate::model::{DampingParts, Model};
use crate::modes::classify::s_from_nu;
use crate::modes::eigen::{packed_residuals, TRUSTED_RESIDUAL};
use crate::modes::schur::{real_schur, right_vectors_packed, RealSchur};
use crate::modes::{solve_damped, Magnitudes, MassMetric, SolveError, StandardForm, Want};
use faer::linalg::solvers::Solve;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Relative shift of the inverse-iteration eigenvalue, so the factor is not exactly singular.
const SHIFT: f64 = 1e-10;
/// Inverse-iteration steps (near an eigenvalue one step nearly converges; three are plenty).
const STEPS: usize = 3;

/// What the vectors of one sample are computed from, and its eigenvalues `s` (solver order).
pub enum Vectors {
    /// Undamped: the Schur form of the standard form.
    Schur {
        /// `A = Z T Z^T` with `Z`.
        schur: RealSchur,
        /// Maps standard-form vectors back to dofs.
        metric: MassMetric,
    },
    /// Damped: the matrices of the quadratic problem.
    Quadratic {
        /// Mass.
        mass: DMatrix<f64>,
        /// Stiffness.
        stiffness: DMatrix<f64>,
        /// Damping.
        damping: DampingParts,
    },
}

impl Vectors {
    /// The eigenvalues `s` of a model (in the solver's order, not sorted) and what gives their
    /// vectors, once every mode's residual is at most [`TRUSTED_RESIDUAL`] (the check every
    /// other command makes); otherwise the solver's [`SolveError::Inaccurate`].
    ///
    /// Undamped, the residuals come from all right vectors of the Schur form already computed
    /// (a back-substitution and two products, about a fifth of the Schur form's cost); damped,
    /// from the vector solve of the first-order form.
    pub fn solve<M: Model + ?Sized>(model: &M) -> Result<(Vec<Complex64>, Vectors), SolveError> {
        let (mass, stiffness) = (model.mass(), model.stiffness());
        match model.damping_parts() {
            Some(damping) => {
                // `solve_damped` with vectors checks every residual itself.
                let s = solve_damped(&mass, &stiffness, &damping, Want::RIGHT)?.s;
                Ok((
                    s,
                    Vectors::Quadratic {
                        mass,
                        stiffness,
                        damping,
                    },
                ))
            }
            None => {
                let sf = StandardForm::new(&mass, &stiffness)?;
                let schur = real_schur(sf.a, true)?;
                let nu = schur.eigenvalues();
                let s: Vec<Complex64> = nu.iter().copied().map(s_from_nu).collect();
                if let Some(&value) = s.iter().find(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    return Err(SolveError::NonFiniteEigenvalue {
                        value,
                        magnitudes: Magnitudes::of(&[("M", &mass), ("K", &stiffness)]),
                    });
                }
                let p = sf.metric.to_dofs_real(right_vectors_packed(&schur));
                let residuals = packed_residuals(&mass, &stiffness, &nu, &p);
                check_trusted(&s, &residuals, &[("M", &mass), ("K", &stiffness)])?;
                Ok((
                    s,
                    Vectors::Schur {
                        schur,
                        metric: sf.metric,
                    },
                ))
            }
        }
    }

    /// The right vector (unit 2-norm, dof coordinates) of the mode with eigenvalue `s` (one of
    /// [`Vectors::solve`]'s list).
    pub fn vector(&self, s: Complex64) -> Option<DVector<Complex64>> {
        let v = match self {
            Vectors::Schur { schur, metric } => {
                let zt = schur.z.as_ref()?;
                let nu = -(s * s) * Complex64::new(1.0 + SHIFT, SHIFT);
                let w = hessenberg_inverse_iteration(&schur.t, nu)?;
                let n = zt.nrows();
                let y = DMatrix::from_fn(n, 1, |i, _| {
                    (0..n).map(|k| w[k] * zt[(i, k)]).sum::<Complex64>()
                });
                metric.to_dofs(y).column(0).into_owned()
            }
            Vectors::Quadratic {
                mass,
                stiffness,
                damping,
            } => quadratic_inverse_iteration(mass, stiffness, damping, s)?,
        };
        let norm = v.norm();
        (norm.is_finite() && norm > 0.0).then(|| v / Complex64::new(norm, 0.0))
    }
}

/// The mode of largest residual (or a NaN one) when it exceeds [`TRUSTED_RESIDUAL`], as the
/// solver's error (its mode numbered by frequency, as the tables count).
fn check_trusted(
    s: &[Complex64],
    residuals: &[f64],
    matrices: &[(&'static str, &DMatrix<f64>)],
) -> Result<(), SolveError> {
    let worst = (0..residuals.len())
        .filter(|&j| residuals[j].is_nan() || residuals[j] > TRUSTED_RESIDUAL)
        .max_by(|&a, &b| residuals[a].total_cmp(&residuals[b]).then(b.cmp(&a)));
    let Some(j) = worst else {
        return Ok(());
    };
    let mode = s
        .iter()
        .filter(|z| crate::modes::by_frequency(z, &s[j]).is_lt())
        .count();
    Err(SolveError::Inaccurate {
        mode,
        s: s[j],
        residual: residuals[j],
        magnitudes: Magnitudes::of(matrices),
    })
}

/// Inverse iteration on the upper Hessenberg `h - nu I` (LU with partial pivoting, where only
/// rows `k` and `k + 1` hold column `k` below the diagonal).
fn hessenberg_inverse_iteration(h: &DMatrix<f64>, nu: Complex64) -> Option<Vec<Complex64>> {
    let n = h.nrows();
    // Row-major copy: the elimination and the back-substitution walk rows.
    let mut t: Vec<Complex64> = (0..n * n)
        .map(|ij| {
            let (i, j) = (ij / n, ij % n);
            let x = Complex64::new(h[(i, j)], 0.0);
            if i == j {
                x - nu
            } else {
                x
            }
        })
        .collect();
    let mut swap = vec![false; n];
    let mut factor = vec![Complex64::new(0.0, 0.0); n];
    // A pivot this small stands for an exact zero (the shifted matrix is nearly singular by
    // design; a tiny pivot just makes that direction dominate, as inverse iteration wants).
    let tiny = (f64::EPSILON * h.norm() * 1e-6).max(f64::MIN_POSITIVE);
    for k in 0..n.saturating_sub(1) {
        if t[(k + 1) * n + k].norm() > t[k * n + k].norm() {
            swap[k] = true;
            for j in k..n {
                t.swap(k * n + j, (k + 1) * n + j);
            }
        }
        if t[k * n + k].norm() < tiny {
            t[k * n + k] = Complex64::new(tiny, 0.0);
        }
        let l = t[(k + 1) * n + k] / t[k * n + k];
        factor[k] = l;
        for j in k..n {
            let a = t[k * n + j];
            t[(k + 1) * n + j] -= l * a;
        }
    }
    if n > 0 && t[(n - 1) * n + n - 1].norm() < tiny {
        t[(n - 1) * n + n - 1] = Complex64::new(tiny, 0.0);
    }
    let mut x: Vec<Complex64> = (0..n)
        .map(|i| Complex64::new(1.0, 0.1 * i as f64))
        .collect();
    for _ in 0..STEPS {
        for k in 0..n.saturating_sub(1) {
            if swap[k] {
                x.swap(k, k + 1);
            }
            let a = x[k];
            x[k + 1] -= factor[k] * a;
        }
        for i in (0..n).rev() {
            let mut acc = x[i];
            for j in i + 1..n {
                acc -= t[i * n + j] * x[j];
            }
            x[i] = acc / t[i * n + i];
        }
        let norm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        for z in &mut x {
            *z /= norm;
        }
    }
    Some(x)
}

/// Inverse iteration `Q(sigma) y = M x` on the damped quadratic problem (dense complex LU).
fn quadratic_inverse_iteration(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: &DampingParts,
    s: Complex64,
) -> Option<DVector<Complex64>> {
    let n = mass.nrows();
    let sigma = s * Complex64::new(1.0 + SHIFT, SHIFT);
    let sigma2 = sigma * sigma;
    let a = faer::Mat::<Complex64>::from_fn(n, n, |i, j| {
        Complex64::new(stiffness[(i, j)], damping.k_imag[(i, j)])
            + sigma2 * mass[(i, j)]
            + sigma * damping.c[(i, j)]
    });
    let lu = a.partial_piv_lu();
    let mut x: Vec<Complex64> = (0..n)
        .map(|i| Complex64::new(1.0, 0.1 * i as f64))
        .collect();
    for _ in 0..STEPS {
        let mx =
            faer::Mat::<Complex64>::from_fn(n, 1, |i, _| (0..n).map(|j| x[j] * mass[(i, j)]).sum());
        let y = lu.solve(&mx);
        let norm = (0..n).map(|i| y[(i, 0)].norm_sqr()).sum::<f64>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        x = (0..n).map(|i| y[(i, 0)] / norm).collect();
    }
    Some(DVector::from_vec(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Layout;
    use crate::modes::{solve, Want};
    use crate::{brakes, RuntimeModel};

    #[test]
    fn vectors_are_the_solver_s_vectors() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let _: Layout = model.layout();
        let sol = solve(&model.mass(), &model.stiffness(), Want::RIGHT).unwrap();
        let right = sol.right.unwrap();
        let (s, v) = Vectors::solve(&model).unwrap();
        for (j, &z) in s.iter().enumerate() {
            let i = (0..sol.s.len())
                .min_by(|&a, &b| (sol.s[a] - z).norm().total_cmp(&(sol.s[b] - z).norm()))
                .unwrap();
            let q = v.vector(z).unwrap();
            let r = right.column(i).into_owned();
            let dot = q.dotc(&r).norm() / r.norm();
            assert!((dot - 1.0).abs() < 1e-6, "mode {j}: {dot}");
        }
    }

    #[test]
    fn damped_inverse_iteration_solves_the_quadratic() {
        let n = 3;
        let mass = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 2.0, 1.5]));
        let stiffness =
            DMatrix::from_row_slice(3, 3, &[40.0, -3.0, 1.0, -2.0, 55.0, -4.0, 2.0, -1.0, 70.0]);
        let damping = DampingParts {
            c: DMatrix::from_fn(n, n, |i, j| if i == j { 0.3 } else { 0.05 }),
            k_imag: DMatrix::zeros(n, n),
        };
        let s = crate::modes::damped_eigenvalues(&mass, &stiffness, &damping).unwrap();
        for &z in &s {
            let q = quadratic_inverse_iteration(&mass, &stiffness, &damping, z).unwrap();
            let qm = |x: &DMatrix<f64>| x.map(|v| Complex64::new(v, 0.0));
            let r = (qm(&mass) * z * z + qm(&damping.c) * z + qm(&stiffness)) * &q;
            assert!(r.norm() < 1e-6 * stiffness.norm(), "{z}: {}", r.norm());
        }
    }
}
