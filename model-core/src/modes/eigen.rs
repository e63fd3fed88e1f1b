//! The eigen-solution of `K q = nu M q` with faer, through the standard form on the mass metric.
//!
//! `M` is symmetric positive definite (diagonal with this model's bases), so with `M = L L^T`
//! the problem becomes `A v = nu v`, `A = L^-1 K L^-T`, `q = L^-T v`. For a diagonal `M`
//! (every model here) `L = M^1/2` and the transformation is a row and column scaling, which is
//! cheaper and better conditioned than a generalized (QZ) solve. faer runs sequentially: at
//! this size its parallel mode costs more than it gains.

use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// What went wrong in an eigen-solution.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SolveError {
    /// `M` is not symmetric positive definite.
    #[error("the mass matrix is not symmetric positive definite")]
    MassNotPositive,
    /// A matrix holds NaN or infinity.
    #[error("the {0} matrix holds a non-finite entry")]
    NonFinite(&'static str),
    /// The QR iteration did not converge.
    #[error("the eigenvalue iteration did not converge")]
    NoConvergence,
}

/// Which eigenvectors to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Want {
    /// Right vectors `q` (`K q = nu M q`).
    pub right: bool,
    /// Left vectors `y` (`y^H K = nu y^H M`).
    pub left: bool,
}

/// Eigenvalues `nu` of `K q = nu M q`, with the vectors asked for (columns, in `nu` order).
#[derive(Clone, Debug)]
pub struct EigenSolution {
    /// Eigenvalues `nu` (= `-s^2`).
    pub nu: Vec<Complex64>,
    /// Right vectors `q`, unit 2-norm, largest entry real and positive.
    pub right: Option<DMatrix<Complex64>>,
    /// Left vectors `y`: `y^H K = nu y^H M`, unit 2-norm.
    pub left: Option<DMatrix<Complex64>>,
}

/// Off-diagonal mass entries at most this fraction of `sqrt(m_ii m_jj)` count as zero.
///
/// The bases are orthogonal, so `M` is diagonal in exact arithmetic, but its integrals leave
/// round-off off the diagonal (up to about `2e-15` relative on the 66-dof brake, on both roads).
/// An exact-zero test would send every solve through a Cholesky factor, an explicit inverse,
/// two dense products and a triangular solve for the vectors; dropping entries this small
/// changes the eigenvalues by at most about this fraction.
pub const DIAGONAL_MASS_TOLERANCE: f64 = 1e-12;

/// Whether `M` is diagonal up to [`DIAGONAL_MASS_TOLERANCE`] (then [`solve`] takes the
/// scaling road `A = M^-1/2 K M^-1/2`). With a non-positive diagonal entry only exact zeros
/// count, as before, so such a mass still gets [`SolveError::MassNotPositive`].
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

/// Solves `K q = nu M q`.
pub fn solve(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    want: Want,
) -> Result<EigenSolution, SolveError> {
    let n = mass.nrows();
    if mass.iter().any(|x| !x.is_finite()) {
        return Err(SolveError::NonFinite("mass"));
    }
    if stiffness.iter().any(|x| !x.is_finite()) {
        return Err(SolveError::NonFinite("stiffness"));
    }
    let diagonal = is_diagonal(mass);
    // L (lower) with M = L L^T; A = L^-1 K L^-T.
    let (a, l) = if diagonal {
        if (0..n).any(|i| mass[(i, i)] <= 0.0) {
            return Err(SolveError::MassNotPositive);
        }
        let d: Vec<f64> = (0..n).map(|i| mass[(i, i)].sqrt().recip()).collect();
        let a = Mat::from_fn(n, n, |i, j| d[i] * stiffness[(i, j)] * d[j]);
        (a, None)
    } else {
        let chol = nalgebra::Cholesky::new(mass.clone()).ok_or(SolveError::MassNotPositive)?;
        let l = chol.l();
        let linv = l.clone().try_inverse().ok_or(SolveError::MassNotPositive)?;
        let an = &linv * stiffness * linv.transpose();
        (Mat::from_fn(n, n, |i, j| an[(i, j)]), Some(l))
    };
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut ur = want.right.then(|| Mat::<f64>::zeros(n, n));
    let mut ul = want.left.then(|| Mat::<f64>::zeros(n, n));
    let flag = |b: bool| {
        if b {
            ComputeEigenvectors::Yes
        } else {
            ComputeEigenvectors::No
        }
    };
    let par = Par::Seq;
    let scratch = evd::evd_scratch::<f64>(
        n,
        flag(want.left),
        flag(want.right),
        par,
        Default::default(),
    );
    let mut mem = faer::dyn_stack::MemBuffer::new(scratch);
    evd::evd_real(
        a.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        ul.as_mut().map(|u| u.as_mut()),
        ur.as_mut().map(|u| u.as_mut()),
        par,
        faer::dyn_stack::MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|_| SolveError::NoConvergence)?;
    let nu: Vec<Complex64> = (0..n).map(|i| Complex64::new(s_re[i], s_im[i])).collect();
    // Both vector kinds map back the same way: q = L^-T v, and y = L^-T w (w^H A = nu w^H
    // gives y^H K = nu y^H M).
    let unscale = |v: DMatrix<Complex64>| match &l {
        None => DMatrix::from_fn(n, n, |i, j| v[(i, j)] / mass[(i, i)].sqrt()),
        Some(l) => {
            let lt = l.transpose().map(|x| Complex64::new(x, 0.0));
            lt.solve_upper_triangular(&v).expect("L is invertible")
        }
    };
    let right = ur.map(|u| normalize(unscale(to_complex(&u, &s_im))));
    let left = ul.map(|u| normalize(unscale(to_complex(&u, &s_im))));
    Ok(EigenSolution { nu, right, left })
}

/// faer's real packing of complex-pair vectors (`re` in column `j`, `im` in `j+1`) as complex columns.
fn to_complex(u: &Mat<f64>, s_im: &faer::diag::Diag<f64>) -> DMatrix<Complex64> {
    let n = u.nrows();
    let mut out = DMatrix::zeros(n, n);
    let mut j = 0;
    while j < n {
        if s_im[j] == 0.0 {
            for i in 0..n {
                out[(i, j)] = Complex64::new(u[(i, j)], 0.0);
            }
            j += 1;
        } else {
            for i in 0..n {
                out[(i, j)] = Complex64::new(u[(i, j)], u[(i, j + 1)]);
                out[(i, j + 1)] = Complex64::new(u[(i, j)], -u[(i, j + 1)]);
            }
            j += 2;
        }
    }
    out
}

/// Each column to unit 2-norm with its largest entry real and positive (a reproducible phase).
fn normalize(mut v: DMatrix<Complex64>) -> DMatrix<Complex64> {
    for mut col in v.column_iter_mut() {
        let norm = col.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let big = col.iter().copied().fold(Complex64::new(0.0, 0.0), |a, z| {
            if z.norm() > a.norm() {
                z
            } else {
                a
            }
        });
        if norm > 0.0 && big.norm() > 0.0 {
            let phase = big.conj() / big.norm();
            for z in col.iter_mut() {
                *z = *z * phase / norm;
            }
        }
    }
    v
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
    let knorm = stiffness.norm();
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

/// `||K q + s^2 M q|| / (||K||_F ||q||)` for `s^2 = -nu`.
pub fn residual(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    nu: Complex64,
    q: &DVector<Complex64>,
) -> f64 {
    let kc = stiffness.map(|x| Complex64::new(x, 0.0));
    let mc = mass.map(|x| Complex64::new(x, 0.0));
    let r = &kc * q - &mc * q * nu;
    r.norm() / (stiffness.norm() * q.norm())
}

/// Reused buffers for many values-only solves of one size (sweeps): the scaled matrix, faer's
/// scratch and the eigenvalue storage are allocated once, not per solve.
pub struct EigenWorkspace {
    n: usize,
    a: Mat<f64>,
    s_re: faer::diag::Diag<f64>,
    s_im: faer::diag::Diag<f64>,
    scale: Vec<f64>,
    mem: faer::dyn_stack::MemBuffer,
    nu: Vec<Complex64>,
}

impl std::fmt::Debug for EigenWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EigenWorkspace")
            .field("n", &self.n)
            .finish_non_exhaustive()
    }
}

impl EigenWorkspace {
    /// Buffers for `n`-dof problems.
    pub fn new(n: usize) -> Self {
        let scratch = evd::evd_scratch::<f64>(
            n,
            ComputeEigenvectors::No,
            ComputeEigenvectors::No,
            Par::Seq,
            Default::default(),
        );
        EigenWorkspace {
            n,
            a: Mat::zeros(n, n),
            s_re: faer::diag::Diag::zeros(n),
            s_im: faer::diag::Diag::zeros(n),
            scale: vec![0.0; n],
            mem: faer::dyn_stack::MemBuffer::new(scratch),
            nu: Vec::with_capacity(n),
        }
    }

    /// Eigenvalues `nu` of `K q = nu M q`, in the order [`solve`] gives them (the same values,
    /// bit for bit, for a diagonal `M`; a non-diagonal `M` goes through [`solve`]).
    pub fn values(
        &mut self,
        mass: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
    ) -> Result<&[Complex64], SolveError> {
        let n = mass.nrows();
        if n != self.n {
            *self = EigenWorkspace::new(n);
        }
        if mass.iter().any(|x| !x.is_finite()) {
            return Err(SolveError::NonFinite("mass"));
        }
        if stiffness.iter().any(|x| !x.is_finite()) {
            return Err(SolveError::NonFinite("stiffness"));
        }
        if !is_diagonal(mass) {
            let sol = solve(mass, stiffness, Want::default())?;
            self.nu.clear();
            self.nu.extend_from_slice(&sol.nu);
            return Ok(&self.nu);
        }
        for i in 0..n {
            let m = mass[(i, i)];
            if m <= 0.0 {
                return Err(SolveError::MassNotPositive);
            }
            self.scale[i] = m.sqrt().recip();
        }
        let d = &self.scale;
        for j in 0..n {
            for i in 0..n {
                self.a[(i, j)] = d[i] * stiffness[(i, j)] * d[j];
            }
        }
        evd::evd_real(
            self.a.as_ref(),
            self.s_re.as_mut(),
            self.s_im.as_mut(),
            None,
            None,
            Par::Seq,
            faer::dyn_stack::MemStack::new(&mut self.mem),
            Default::default(),
        )
        .map_err(|_| SolveError::NoConvergence)?;
        self.nu.clear();
        self.nu
            .extend((0..n).map(|i| Complex64::new(self.s_re[i], self.s_im[i])));
        Ok(&self.nu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{brakes, Model, RuntimeModel};

    const RIGHT: Want = Want {
        right: true,
        left: false,
    };

    #[test]
    fn the_brake_mass_counts_as_diagonal_and_round_off_does_not_matter() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        assert!(is_diagonal(&m));
        let exact = DMatrix::from_diagonal(&m.diagonal());
        let a = solve(&m, &k, Want::default()).unwrap().nu;
        let b = solve(&exact, &k, Want::default()).unwrap().nu;
        let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x, y, "the same scaled matrix, so the same values");
        }
        assert!(scale > 0.0);
        // A real coupling is not dropped.
        let mut coupled = m.clone();
        coupled[(0, 1)] = 1e-6 * (m[(0, 0)] * m[(1, 1)]).sqrt();
        coupled[(1, 0)] = coupled[(0, 1)];
        assert!(!is_diagonal(&coupled));
    }

    #[test]
    fn batched_residuals_equal_the_per_mode_ones() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        let sol = solve(&m, &k, RIGHT).unwrap();
        let q = sol.right.unwrap();
        let batch = residuals(&m, &k, &sol.nu, &q);
        for (j, r) in batch.iter().enumerate() {
            let one = residual(&m, &k, sol.nu[j], &q.column(j).into_owned());
            assert!((r - one).abs() <= 1e-13 + 1e-6 * one, "{j}: {r} vs {one}");
            assert!(*r < 1e-10);
        }
    }

    #[test]
    fn the_workspace_gives_the_values_of_solve() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let (m, k) = (model.mass(), model.stiffness());
        let mut ws = EigenWorkspace::new(3);
        let a = ws.values(&m, &k).unwrap().to_vec();
        assert_eq!(a, solve(&m, &k, Want::default()).unwrap().nu);
        assert_eq!(
            ws.values(&m, &k).unwrap(),
            &a[..],
            "reused buffers, same result"
        );
    }
}
