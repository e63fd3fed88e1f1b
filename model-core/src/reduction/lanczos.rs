//! Real modes of a symmetric pair `(K_ref, M)`: `K_ref x = w^2 M x`, the lowest ones, by
//! shift-invert Lanczos in the `M` inner product (Ericsson and Ruhe 1980) with full
//! reorthogonalisation, on a sparse Cholesky factor of `K_ref - sigma M`.
//!
//! The operator `(K_ref - sigma M)^-1 M` is self-adjoint in the `M` inner product, so its Krylov
//! basis is kept `M`-orthonormal (each vector with its `M` image, so no product with `M` is
//! repeated) and the Ritz vectors come out mass-normalised. faer's Krylov-Schur solvers work in
//! the Euclidean inner product, which would need the factor's half solves; the plain Lanczos
//! with growing dimension needs only full solves. `sigma < 0` keeps `K_ref - sigma M` positive
//! definite for a positive semi-definite `K_ref` (free bodies), so Cholesky applies.

use super::sparse::{check, product};
use super::{ReductionError, Sparse};
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Col, Mat, Par, Side};

/// Which modes: the lowest `count`, or all up to a frequency (at most `max_count`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeWant {
    /// The `d` lowest modes.
    Count(usize),
    /// Every mode up to `hz` (Hz); more than `max_count` of them is an error.
    Cutoff {
        /// Cut-off frequency, Hz.
        hz: f64,
        /// Most modes taken.
        max_count: usize,
    },
}

/// Real modes: `omega2[i] = w_i^2` ascending and the mass-normalised basis `Q` (`Q^T M Q = I`).
#[derive(Clone, Debug)]
pub struct RealModes {
    /// Squared circular frequencies `w^2`, (rad/s)^2, ascending.
    pub omega2: Vec<f64>,
    /// Mode shapes, `n x d`, columns `M`-orthonormal.
    pub basis: Mat<f64>,
    /// Lanczos steps taken.
    pub steps: usize,
}

/// Relative residual of a Ritz value below which it counts as converged.
const RITZ_TOL: f64 = 1e-11;

/// The shift `sigma` ((rad/s)^2): just below zero, `-(2 pi x 1 Hz)^2`.
pub const DEFAULT_SHIFT: f64 = -(2.0 * std::f64::consts::PI) * (2.0 * std::f64::consts::PI);

/// The lowest real modes of `(k_ref, mass)` (both symmetric; `mass` positive definite,
/// `k_ref - sigma mass` positive definite), found by shift-invert Lanczos at `sigma`.
pub fn real_modes(
    k_ref: &Sparse,
    mass: &Sparse,
    want: ModeWant,
    sigma: f64,
) -> Result<RealModes, ReductionError> {
    let n = mass.nrows();
    check("mass", mass, n)?;
    check("reference stiffness", k_ref, n)?;
    let cap = match want {
        ModeWant::Count(d) => d,
        ModeWant::Cutoff { max_count, .. } => max_count,
    };
    if cap == 0 || cap > n || !sigma.is_finite() {
        return Err(ReductionError::Input(format!(
            "asked for {cap} modes of a {n}-dof model at shift {sigma}"
        )));
    }
    mass.as_ref()
        .sp_cholesky(Side::Lower)
        .map_err(|_| ReductionError::NotDefinite("the mass matrix (Cholesky failed)".into()))?;
    let shifted = super::sparse::combine(n, &[(1.0, k_ref), (-sigma, mass)]);
    let factor = shifted.as_ref().sp_cholesky(Side::Lower).map_err(|_| {
        ReductionError::NotDefinite(format!(
            "K_ref - sigma M at sigma = {sigma:.4e} (rad/s)^2: the reference stiffness has a \
             negative eigenvalue"
        ))
    })?;
    let solve = |rhs: &Col<f64>| {
        let mut x = rhs.clone();
        factor.solve_in_place(x.as_mat_mut());
        x
    };
    let m_max = n.min(2 * cap + 64);
    let mut lz = Krylov::new(mass, m_max);
    let mut check_at = n.min(cap + cap / 2 + 20);
    for j in 0..m_max {
        let u = solve(&lz.mv.col(j).to_owned());
        lz.extend(j, u, mass)?;
        if j + 1 == check_at || j + 1 == m_max {
            if let Some(r) = lz.ritz(j + 1, want, sigma)? {
                return Ok(r);
            }
            check_at = m_max.min(check_at + (cap / 4).max(16));
        }
    }
    Err(ReductionError::NotConverged(format!(
        "shift-invert Lanczos: {cap} modes not converged in {m_max} steps"
    )))
}

/// The `M`-orthonormal Krylov basis `V`, its image `M V`, and the tridiagonal `T`.
struct Krylov {
    v: Mat<f64>,
    mv: Mat<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    restarts: u64,
}

impl Krylov {
    fn new(mass: &Sparse, m_max: usize) -> Krylov {
        let n = mass.nrows();
        let mut k = Krylov {
            v: Mat::zeros(n, m_max + 1),
            mv: Mat::zeros(n, m_max + 1),
            alpha: Vec::new(),
            beta: Vec::new(),
            restarts: 0,
        };
        let x = start_vector(n, 0);
        let (mx, b2) = m_norm2(mass, &x);
        let b = b2.max(f64::MIN_POSITIVE).sqrt();
        k.v.col_mut(0).copy_from(&x * (1.0 / b));
        k.mv.col_mut(0).copy_from(&mx * (1.0 / b));
        k
    }

    /// Orthogonalises `u = Op v_j` against `v_0..=v_j` (twice: Kahan's "twice is enough") and
    /// appends it as `v_{j+1}`; an invariant subspace continues from a fresh vector (`beta = 0`).
    fn extend(&mut self, j: usize, mut u: Col<f64>, mass: &Sparse) -> Result<(), ReductionError> {
        let scale = u.norm_l2().max(f64::MIN_POSITIVE);
        let alpha = self.orthogonalise(j, &mut u) + self.orthogonalise(j, &mut u);
        self.alpha.push(alpha);
        let (mut mu, mut b2) = m_norm2(mass, &u);
        let mut beta = b2.max(0.0).sqrt();
        if beta <= 1e-10 * scale {
            // Invariant subspace: T decouples; one fresh direction, orthogonalised, suffices
            // unless the basis already spans everything (then the Ritz check stops at m = n).
            self.restarts += 1;
            u = start_vector(u.nrows(), self.restarts);
            self.orthogonalise(j, &mut u);
            self.orthogonalise(j, &mut u);
            (mu, b2) = m_norm2(mass, &u);
            beta = 0.0;
        }
        if b2 <= 0.0 {
            return Err(ReductionError::NotDefinite(
                "the mass matrix (a Lanczos vector has M-norm <= 0)".into(),
            ));
        }
        let b = b2.sqrt();
        self.beta.push(beta);
        self.v.col_mut(j + 1).copy_from(&u * (1.0 / b));
        self.mv.col_mut(j + 1).copy_from(&mu * (1.0 / b));
        Ok(())
    }

    /// `u -= V h` with `h = (M V)^T u` over the first `j + 1` vectors; returns `h_j`.
    fn orthogonalise(&self, j: usize, u: &mut Col<f64>) -> f64 {
        let mut h = Col::<f64>::zeros(j + 1);
        let mv = self.mv.get(.., ..j + 1);
        let v = self.v.get(.., ..j + 1);
        matmul(
            h.as_mat_mut(),
            Accum::Replace,
            mv.transpose(),
            u.as_mat(),
            1.0,
            Par::Seq,
        );
        matmul(u.as_mat_mut(), Accum::Add, v, h.as_mat(), -1.0, Par::Seq);
        h[j]
    }

    /// Ritz pairs after `m` steps, when the wanted ones have converged.
    fn ritz(
        &self,
        m: usize,
        want: ModeWant,
        sigma: f64,
    ) -> Result<Option<RealModes>, ReductionError> {
        let t = Mat::from_fn(m, m, |i, k| match i.abs_diff(k) {
            0 => self.alpha[i],
            1 => self.beta[i.min(k)],
            _ => 0.0,
        });
        let evd = t.self_adjoint_eigen(Side::Lower).map_err(|_| {
            ReductionError::NotConverged("the Lanczos tridiagonal eigen-solve".into())
        })?;
        let (s, u) = (evd.S().column_vector(), evd.U());
        // Largest theta first: the modes nearest sigma from above.
        let order: Vec<usize> = (0..m).rev().collect();
        let top = s[order[0]].abs().max(f64::MIN_POSITIVE);
        let converged = |i: usize| self.beta[m - 1] * u[(m - 1, i)].abs() <= RITZ_TOL * top;
        let lead = order.iter().take_while(|&&i| converged(i)).count();
        let take = match want {
            ModeWant::Count(d) => (lead >= d || m == self.v.nrows()).then_some(d.min(m)),
            ModeWant::Cutoff { hz, max_count } => {
                let w2 = (2.0 * std::f64::consts::PI * hz).powi(2);
                let below = order
                    .iter()
                    .filter(|&&i| sigma + 1.0 / s[i] <= w2 && s[i] > 0.0)
                    .count();
                if below > max_count {
                    return Err(ReductionError::Input(format!(
                        "more than {max_count} modes below {hz} Hz: raise the mode count"
                    )));
                }
                (lead > below || m == self.v.nrows()).then_some(below)
            }
        };
        let Some(d) = take else { return Ok(None) };
        let cols = &order[..d];
        let s_sel = Mat::from_fn(m, d, |i, k| u[(i, cols[k])]);
        let mut basis = Mat::zeros(self.v.nrows(), d);
        matmul(
            basis.as_mut(),
            Accum::Replace,
            self.v.get(.., ..m),
            s_sel.as_ref(),
            1.0,
            Par::Seq,
        );
        let omega2 = cols.iter().map(|&i| sigma + 1.0 / s[i]).collect();
        Ok(Some(RealModes {
            omega2,
            basis,
            steps: m,
        }))
    }
}

fn dot(a: &Col<f64>, b: &Col<f64>) -> f64 {
    a.transpose() * b
}

/// `M u` and `u^T M u`.
fn m_norm2(mass: &Sparse, u: &Col<f64>) -> (Col<f64>, f64) {
    let mu = product(
        mass,
        u.as_ref()
            .try_as_col_major()
            .expect("owned column")
            .as_slice(),
    );
    let mu = Col::from_fn(mu.len(), |i| mu[i]);
    let b2 = dot(u, &mu);
    (mu, b2)
}

/// A deterministic pseudo-random vector (SplitMix64): the same modes on every run.
fn start_vector(n: usize, seed: u64) -> Col<f64> {
    let mut state = 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(seed + 1);
    Col::from_fn(n, |_| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}
