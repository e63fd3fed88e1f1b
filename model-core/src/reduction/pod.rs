//! The POD basis of Graebner et al. (2016, Algorithm 1): eigenvectors of the full model at a few
//! coefficient values (snapshots), the SVD of `[Re X, Im X]`, and its leading left singular
//! vectors as the basis; the reduced road is then the modal one's ([`super::project`]).

use super::ReductionError;
use faer::{c64, Mat};

/// Relative singular value below which a POD direction is dropped (round-off of the snapshots).
pub const DEFAULT_DROP: f64 = 1e-12;

/// The POD basis of the snapshot vectors `snapshots` (each of length `n`): the left singular
/// vectors of `[Re X, Im X]` with singular value above `drop` times the largest, at most
/// `max_dim` of them, orthonormal (`Q^T Q = I`).
pub fn pod_basis(
    snapshots: &[Vec<c64>],
    max_dim: usize,
    drop: f64,
) -> Result<(Mat<f64>, Vec<f64>), ReductionError> {
    let Some(n) = snapshots.first().map(Vec::len) else {
        return Err(ReductionError::Input(
            "POD: no snapshot eigenvectors".into(),
        ));
    };
    if let Some(bad) = snapshots.iter().position(|x| x.len() != n) {
        return Err(ReductionError::Input(format!(
            "POD: snapshot {bad} has length {}, expected {n}",
            snapshots[bad].len()
        )));
    }
    let k = snapshots.len();
    let x = Mat::from_fn(n, 2 * k, |i, j| {
        if j < k {
            snapshots[j][i].re
        } else {
            snapshots[j - k][i].im
        }
    });
    if (0..2 * k).any(|j| (0..n).any(|i| !x[(i, j)].is_finite())) {
        return Err(ReductionError::Input(
            "POD: a snapshot has a non-finite entry".into(),
        ));
    }
    let svd = x
        .thin_svd()
        .map_err(|_| ReductionError::NotConverged("POD: SVD of the snapshots".into()))?;
    let s = svd.S().column_vector();
    let top = if s.nrows() > 0 { s[0] } else { 0.0 };
    let d = (0..s.nrows())
        .take_while(|&i| s[i] > drop * top && top > 0.0)
        .count()
        .min(max_dim);
    if d == 0 {
        return Err(ReductionError::Input(
            "POD: the snapshots are all zero".into(),
        ));
    }
    let u = svd.U();
    let basis = Mat::from_fn(n, d, |i, j| u[(i, j)]);
    Ok((basis, (0..s.nrows()).map(|i| s[i]).collect()))
}
