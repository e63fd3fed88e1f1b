//! Sparse eigen-solvers for finite-element brakes (thousands to millions of dofs): the modal and
//! POD reductions to a small dense model, and the exact shift-and-invert road on the full
//! quadratic problem, each eigenvalue certified by the full model's backward error.
//!
//! Matrices are faer's compressed sparse columns ([`Sparse`]); memory is `O(nnz)` plus the
//! basis (`n x d`) and the Krylov vectors, never `n^2`. faer, because one crate already in the
//! tree has all three pieces these roads need: a supernodal sparse Cholesky (real modes), a
//! sparse LU in complex arithmetic (the dynamic stiffness at a complex shift) and a Krylov-Schur
//! partial eigen-solver over any linear operator; nalgebra-sparse has Cholesky only, real only.
//! - [`lanczos::real_modes`]: real modes of the symmetric pair `(K_ref, M)` by shift-invert
//!   Lanczos in the `M` inner product, on a sparse Cholesky of `K_ref - sigma M`;
//! - [`project`]: `Q^T A Q` of every part, and the small [`crate::matrix_model::MatrixModel`]
//!   they make;
//! - [`pod`]: the basis of the paper's Algorithm 1 (Graebner et al. 2016) from eigenvector
//!   snapshots;
//! - [`exact`]: eigenvalues of `l^2 M + l C + K` in a frequency band by shift-and-invert Arnoldi
//!   on the first companion linearisation, with the band's coverage;
//! - [`certify`]: the backward error of a (lifted) eigenpair and the four-state class.

pub mod certify;
pub mod exact;
pub mod lanczos;
pub mod market;
pub mod pod;
pub mod project;
pub mod sparse;
#[cfg(test)]
mod tests;

use std::fmt;

/// A real sparse matrix in compressed sparse columns.
pub type Sparse = faer::sparse::SparseColMat<usize, f64>;

/// The full quadratic eigenproblem `(l^2 M + l C + K) x = 0` at fixed coefficient values.
#[derive(Clone, Debug)]
pub struct Qep {
    /// Mass `M` (symmetric positive definite).
    pub mass: Sparse,
    /// Damping `C` (any structure), if any.
    pub damping: Option<Sparse>,
    /// Stiffness `K` (any structure).
    pub stiffness: Sparse,
}

impl Qep {
    /// Number of dofs `n`.
    pub fn n(&self) -> usize {
        self.mass.nrows()
    }
}

/// What a sparse solve could not do; each message names the matrix, shift or step.
#[derive(Clone, Debug, PartialEq)]
pub enum ReductionError {
    /// A matrix has the wrong size or a non-finite entry.
    Input(String),
    /// A matrix that must be symmetric positive definite is not.
    NotDefinite(String),
    /// A shift at which the dynamic stiffness cannot be factored (it is, or is near, an
    /// eigenvalue, or the matrix is singular).
    SingularShift(String),
    /// An iteration stopped at its bound before it converged.
    NotConverged(String),
}

impl fmt::Display for ReductionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReductionError::Input(m) => write!(f, "sparse model: {m}"),
            ReductionError::NotDefinite(m) => write!(f, "not positive definite: {m}"),
            ReductionError::SingularShift(m) => write!(f, "singular shift: {m}"),
            ReductionError::NotConverged(m) => write!(f, "did not converge: {m}"),
        }
    }
}

impl std::error::Error for ReductionError {}
