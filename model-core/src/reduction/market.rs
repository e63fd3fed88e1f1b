//! A Matrix Market file read straight into a [`Sparse`] matrix, `O(nnz)` memory, by the one
//! reader the manifests use ([`crate::matrix_model::read_sparse`]): what the sparse roads' tests
//! and benches load DEVX6's single files with.

use super::{ReductionError, Sparse};
use std::path::Path;

/// The matrix in the Matrix Market file at `path`; errors name the file and the 1-based line.
pub fn read_matrix_market(path: &Path) -> Result<Sparse, ReductionError> {
    crate::matrix_model::read_sparse(path).map_err(|e| ReductionError::Input(e.to_string()))
}
