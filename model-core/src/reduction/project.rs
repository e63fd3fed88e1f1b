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

/// The eigenvalues of the reduced `model` that `wanted` keeps (dense solve, right and left
/// vectors), each lifted through `q` and certified in `full` (the same coefficient values).
/// Each certificate costs a few passes over the full matrices, so the band's filter comes first.
pub fn certified_modes(
    model: &MatrixModel,
    q: &Mat<f64>,
    full: &Qep,
    wanted: impl Fn(c64) -> bool,
) -> Result<Vec<CertifiedMode>, SolveError> {
    let mut sol = solve_model(model, Want::BOTH)?;
    let keep: Vec<usize> = (0..sol.s.len()).filter(|&k| wanted(sol.s[k])).collect();
    let pick = |v: &DMatrix<c64>| DMatrix::from_fn(v.nrows(), keep.len(), |i, j| v[(i, keep[j])]);
    sol.right = sol.right.as_ref().map(&pick);
    sol.left = sol.left.as_ref().map(&pick);
    sol.s = keep.iter().map(|&k| sol.s[k]).collect();
    let norms = Norms::of(full);
    let m = sol.s.len();
    // Both are present (Want::BOTH); a missing one lifts to zero vectors, whose certificate is
    // infinite, never a panic.
    let x = lift_all(q, sol.right.as_ref(), m);
    let y = lift_all(q, sol.left.as_ref(), m);
    Ok(sol
        .s
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let xk: Vec<c64> = x.col(k).iter().copied().collect();
            let yk: Vec<c64> = y.col(k).iter().copied().collect();
            let certificate = certify(full, &norms, s, &xk, Some(&yk));
            CertifiedMode { s, certificate }
        })
        .collect())
}

/// `Q X_r` for the `m` reduced vectors (columns of `xr`; zero when absent or of the wrong
/// height): two real products `Q Re X_r`, `Q Im X_r`, not `m` loops over `n x d`.
pub fn lift_all(q: &Mat<f64>, xr: Option<&DMatrix<c64>>, m: usize) -> Mat<c64> {
    let (n, d) = (q.nrows(), q.ncols());
    let Some(xr) = xr.filter(|x| x.nrows() == d && x.ncols() == m) else {
        return Mat::zeros(n, m);
    };
    let part = |f: fn(&c64) -> f64| {
        let p = Mat::from_fn(d, m, |i, j| f(&xr[(i, j)]));
        let mut out = Mat::zeros(n, m);
        matmul(
            out.as_mut(),
            Accum::Replace,
            q.as_ref(),
            p.as_ref(),
            1.0,
            Par::Seq,
        );
        out
    };
    let (re, im) = (part(|v| v.re), part(|v| v.im));
    Mat::from_fn(n, m, |i, j| c64::new(re[(i, j)], im[(i, j)]))
}
