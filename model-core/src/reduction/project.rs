//! Galerkin projection of a sparse affine model onto a basis `Q` (`n x d`): every part becomes
//! the dense `Q^T A Q`, and together they make an ordinary small [`MatrixModel`], so every study
//! runs on it unchanged. The reduced road's eigenpairs are then lifted, `x = Q x_r`, and
//! certified in the full model ([`certified_modes`]).

use super::certify::{certify, Certificate, Norms};
use super::sparse::{combine, to_nalgebra};
use super::{Qep, Sparse};
use crate::matrix_model::{MatrixModel, MatrixModelError, MatrixPart};
use crate::modes::{solve_model, SolveError, Want};
use faer::linalg::matmul::matmul;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{c64, Accum, Mat, Par};
use nalgebra::DMatrix;

/// A part `p A_i` of a sparse affine model (the sparse counterpart of [`MatrixPart`]).
#[derive(Clone, Debug)]
pub struct SparsePart {
    /// Coefficient name.
    pub coefficient: String,
    /// Coefficient value.
    pub value: f64,
    /// `K_i`, if the part enters the stiffness.
    pub stiffness: Option<Sparse>,
    /// `C_i`, if the part enters the damping.
    pub damping: Option<Sparse>,
}

/// `M`, `C = C0 + sum p_i C_i`, `K = K0 + sum p_i K_i` with sparse matrices: what
/// [`MatrixModel::new`] takes, before projection.
#[derive(Clone, Debug)]
pub struct SparseModel {
    /// Mass `M`.
    pub mass: Sparse,
    /// `K0`.
    pub stiffness: Sparse,
    /// `C0`, if any.
    pub damping: Option<Sparse>,
    /// The coefficient parts.
    pub parts: Vec<SparsePart>,
}

impl SparseModel {
    /// The quadratic problem at the parts' current values.
    pub fn qep(&self) -> Qep {
        let n = self.mass.nrows();
        let mut k = vec![(1.0, &self.stiffness)];
        let mut c: Vec<(f64, &Sparse)> = self.damping.iter().map(|c| (1.0, c)).collect();
        for p in &self.parts {
            k.extend(p.stiffness.iter().map(|a| (p.value, a)));
            c.extend(p.damping.iter().map(|a| (p.value, a)));
        }
        Qep {
            mass: self.mass.clone(),
            damping: (!c.is_empty()).then(|| combine(n, &c)),
            stiffness: combine(n, &k),
        }
    }
}

/// `Q^T A Q` (dense `d x d`); only the rows of `A Q` where `A` has entries are multiplied, so a
/// part on a few dofs (the contact's friction) costs little.
pub fn project(q: &Mat<f64>, a: &Sparse) -> Mat<f64> {
    let (n, d) = (q.nrows(), q.ncols());
    let mut aq = Mat::zeros(n, d);
    sparse_dense_matmul(
        aq.as_mut(),
        Accum::Replace,
        a.as_ref(),
        q.as_ref(),
        1.0,
        Par::Seq,
    );
    let mut rows: Vec<usize> = a.symbolic().row_idx().to_vec();
    rows.sort_unstable();
    rows.dedup();
    let mut out = Mat::zeros(d, d);
    if rows.len() * 2 < n {
        let qr = Mat::from_fn(rows.len(), d, |i, j| q[(rows[i], j)]);
        let aqr = Mat::from_fn(rows.len(), d, |i, j| aq[(rows[i], j)]);
        matmul(
            out.as_mut(),
            Accum::Replace,
            qr.transpose(),
            aqr.as_ref(),
            1.0,
            Par::Seq,
        );
    } else {
        matmul(
            out.as_mut(),
            Accum::Replace,
            q.transpose(),
            aq.as_ref(),
            1.0,
            Par::Seq,
        );
    }
    out
}

fn dense(q: &Mat<f64>, a: &Sparse) -> DMatrix<f64> {
    to_nalgebra(&project(q, a))
}

/// The reduced model `Q^T (.) Q` of every part, as a [`MatrixModel`] named `name` (the
/// projected mass symmetrised: it is symmetric up to round-off, and the dense model checks it).
pub fn reduce(
    name: &str,
    model: &SparseModel,
    q: &Mat<f64>,
) -> Result<MatrixModel, MatrixModelError> {
    let m = dense(q, &model.mass);
    let m = (&m + m.transpose()) * 0.5;
    let parts = model
        .parts
        .iter()
        .map(|p| MatrixPart {
            coefficient: p.coefficient.clone(),
            value: p.value,
            stiffness: p.stiffness.as_ref().map(|a| dense(q, a)),
            damping: p.damping.as_ref().map(|a| dense(q, a)),
        })
        .collect();
    MatrixModel::new(
        name,
        m,
        dense(q, &model.stiffness),
        model.damping.as_ref().map(|c| dense(q, c)),
        parts,
    )
}

/// One eigenvalue of a reduced road with its certificate in the full model.
#[derive(Clone, Debug)]
pub struct CertifiedMode {
    /// Eigenvalue `s`, 1/s.
    pub s: c64,
    /// The full model's certificate of `(s, Q x_r)` (left vector `Q y_r`).
    pub certificate: Certificate,
}

/// Every eigenvalue of the reduced `model` (dense solve, right and left vectors), each lifted
/// through `q` and certified in `full` (the same coefficient values).
pub fn certified_modes(
    model: &MatrixModel,
    q: &Mat<f64>,
    full: &Qep,
) -> Result<Vec<CertifiedMode>, SolveError> {
    let sol = solve_model(model, Want::BOTH)?;
    let norms = Norms::of(full);
    let (right, left) = (sol.right.as_ref(), sol.left.as_ref());
    Ok(sol
        .s
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let x = lift(q, right.map(|r| r.column(k).iter().copied().collect()));
            let y = lift(q, left.map(|r| r.column(k).iter().copied().collect()));
            // Both are present (Want::BOTH); a missing one is a zero vector, whose
            // certificate is infinite, never a panic.
            let certificate = certify(full, &norms, s, &x, Some(&y));
            CertifiedMode { s, certificate }
        })
        .collect())
}

/// `Q x_r` for a complex `x_r` (zero when there is none or its length is not `d`).
pub fn lift(q: &Mat<f64>, xr: Option<Vec<c64>>) -> Vec<c64> {
    let xr = xr
        .filter(|x| x.len() == q.ncols())
        .unwrap_or_else(|| vec![c64::new(0.0, 0.0); q.ncols()]);
    (0..q.nrows())
        .map(|i| (0..q.ncols()).map(|j| xr[j] * q[(i, j)]).sum())
        .collect()
}
