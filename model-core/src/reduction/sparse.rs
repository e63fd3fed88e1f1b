//! Sparse-matrix helpers the solvers share: checks, linear combinations, products with real and
//! complex vectors (the residuals of the certificates), conversions for the small dense models.

use super::{ReductionError, Sparse};
use faer::sparse::{SparseColMat, Triplet};
use faer::{c64, Mat};
use nalgebra::DMatrix;

/// Every stored entry `(row, column, value)` of `a`, column by column.
pub fn entries(a: &Sparse) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
    let s = a.symbolic();
    let (rows, vals) = (s.row_idx(), a.val());
    (0..a.ncols()).flat_map(move |j| s.col_range(j).map(move |p| (rows[p], j, vals[p])))
}

/// Checks that `a` is `n x n` with finite entries; the error names it `what`.
pub fn check(what: &str, a: &Sparse, n: usize) -> Result<(), ReductionError> {
    if a.nrows() != n || a.ncols() != n {
        return Err(ReductionError::Input(format!(
            "{what} is {} x {}, expected {n} x {n}",
            a.nrows(),
            a.ncols()
        )));
    }
    if let Some((i, j, v)) = entries(a).find(|e| !e.2.is_finite()) {
        return Err(ReductionError::Input(format!(
            "{what} has entry ({}, {}) = {v}",
            i + 1,
            j + 1
        )));
    }
    Ok(())
}

/// Checks every matrix of a quadratic problem (sizes and finite entries).
pub fn check_qep(q: &super::Qep) -> Result<(), ReductionError> {
    let n = q.n();
    check("mass", &q.mass, n)?;
    check("stiffness", &q.stiffness, n)?;
    if let Some(c) = &q.damping {
        check("damping", c, n)?;
    }
    Ok(())
}

/// `sum_i f_i A_i` of `n x n` matrices (the pattern is the union; duplicates are summed).
pub fn combine(n: usize, terms: &[(f64, &Sparse)]) -> Sparse {
    let t: Vec<Triplet<usize, usize, f64>> = terms
        .iter()
        .flat_map(|&(f, a)| entries(a).map(move |(row, col, v)| Triplet::new(row, col, f * v)))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).expect("indices below n by construction")
}

/// `sum_i f_i A_i` with complex factors: the dynamic stiffness `tau^2 M + tau C + K`.
pub fn combine_complex(n: usize, terms: &[(c64, &Sparse)]) -> SparseColMat<usize, c64> {
    let t: Vec<Triplet<usize, usize, c64>> = terms
        .iter()
        .flat_map(|&(f, a)| entries(a).map(move |(row, col, v)| Triplet::new(row, col, f * v)))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).expect("indices below n by construction")
}

/// `(A + A^T) / 2`.
pub fn symmetric_part(a: &Sparse) -> Sparse {
    let n = a.nrows();
    let t: Vec<Triplet<usize, usize, f64>> = entries(a)
        .flat_map(|(i, j, v)| [Triplet::new(i, j, 0.5 * v), Triplet::new(j, i, 0.5 * v)])
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).expect("square by construction")
}

/// `y += alpha A x` for a complex vector `x`.
pub fn add_product(a: &Sparse, alpha: c64, x: &[c64], y: &mut [c64]) {
    for (i, j, v) in entries(a) {
        y[i] += alpha * v * x[j];
    }
}

/// `y += w |A| |x|` (entrywise absolute values): the scale of the componentwise backward error.
pub fn add_abs_product(a: &Sparse, w: f64, x: &[f64], y: &mut [f64]) {
    for (i, j, v) in entries(a) {
        y[i] += w * v.abs() * x[j];
    }
}

/// `A x` for a real vector.
pub fn product(a: &Sparse, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (i, j, v) in entries(a) {
        y[i] += v * x[j];
    }
    y
}

/// A dense `faer` matrix as `nalgebra`'s (the type of the dense models).
pub fn to_nalgebra(a: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// A dense matrix as sparse (entries that are exactly zero dropped).
pub fn from_dense(a: &DMatrix<f64>) -> Sparse {
    let mut t = Vec::new();
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                t.push(Triplet::new(i, j, a[(i, j)]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(a.nrows(), a.ncols(), &t).expect("in range")
}

/// The sparse matrix as dense (small models and tests only).
pub fn to_dense(a: &Sparse) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows(), a.ncols());
    for (i, j, v) in entries(a) {
        m[(i, j)] += v;
    }
    m
}
