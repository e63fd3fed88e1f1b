//! Brakes given as matrices: mass, damping and stiffness exported from a finite-element tool,
//! as sums of sparse parts each scaled by a factor of named coefficients, read from a TOML
//! manifest of Matrix Market files.
//!
//! The model is `s^2 M + s C + K = 0` with
//!
//! ```text
//! K = sum_i f_i(p) K_i,    C = sum_i f_i(p) C_i,    f_i(p) = c_i prod_k p_k^e_ik
//! ```
//!
//! where each part `i` is the sum of one or more files, `c_i` a constant and `e_ik` whole
//! powers (negative ones too) of the runtime coefficients `p_k` (`mu`, a disc speed `omega`,
//! a friction scale), so every study (sweeps, maps, sensitivities, onsets) runs on them. DEVX6
//! at disc speed `omega` is `C = D1 + omega DG + (omega^-1 - 1) DR + D4 / (2 pi 1600)`,
//! `K = K1 + KR + (omega^2 - 1) KGeo`: nine parts (docs/model.md, section 9).
//!
//! As [`Model::stiffness_parts`] it reports `k0` = the parts whose factor is a constant,
//! `kff = 0` and `kld` = the parts that depend on a coefficient: the coefficient parts of a
//! reduced FE brake are its friction coupling (as the lining deformation part of the beam
//! model), and the mechanism study then reads "without lining deformation" as "without the
//! coefficient parts". The model has no disc in its layout, so studies that need one (shapes,
//! convergence) say so.
//!
//! **Storage.** Every part is a sparse matrix (`faer`'s compressed columns): memory `O(nnz)`,
//! and so are the coefficient groups. The dense mass and running sums exist only for models of
//! at most [`MAX_DOFS`] dofs; a larger model reads (up to [`MAX_READ_DOFS`]), gives its sparse
//! parts ([`MatrixModel::sparse_parts`]) to sparse solvers and sums `K`, `C` when asked. The
//! dense eigen-solve checks its memory before it starts (`modes::error::check_size`).
//!
//! **Sums and what a study re-evaluates.** `K` (and `C`) is summed in one fixed order: the
//! constant parts in manifest order, then the coefficient parts in manifest order, each entry
//! `x += f_i * T_ij`. Setting coefficient `p` keeps the partial sum of everything before the
//! first part that uses `p` (rebuilt when another coefficient is set), so a study that moves
//! one coefficient re-adds only the parts from there on, and the result is the full sum bit for
//! bit (the same additions in the same order). The coefficient groups ([`Model::groups`], one
//! per part, its constant folded into its table) give the exact derivatives of the sensitivity
//! study and [`Model::stiffness_parts`]; they agree with the direct sums to round-off.
//!
//! Files are read by module `market`: one pass that checks every rule of the format and names
//! the 1-based line of every error, non-finite values included; an `integer` field reads as
//! real values. Symmetric storage expands to both triangles, skew-symmetric storage to `-A^T`
//! above the diagonal; duplicate coordinate entries are summed, as FE exports expect.

mod build;
mod error;
pub mod factor;
mod manifest;
mod market;
mod model;
mod sums;

pub use error::MatrixModelError;
pub use factor::Factor;

pub use crate::check::MAX_DOFS;
use crate::coefficient::Rule;
use faer::sparse::SparseColMat;
use nalgebra::DMatrix;
use std::fmt;
use std::path::Path;

/// Largest Matrix Market file read, in bytes. Reading holds the text and at most two triplets
/// (48 bytes) per line, then the compressed columns (16 bytes per entry): about three times
/// the file for a typical export (40 to 50 bytes a line).
pub const MAX_MATRIX_FILE_BYTES: u64 = 1024 * 1024 * 1024;
/// Largest manifest read, in bytes.
pub const MAX_MANIFEST_BYTES: u64 = 1024 * 1024;
/// Most parts in one model (the base files count as parts too).
pub const MAX_PARTS: usize = 64;
/// Most files summed into one part.
pub const MAX_FILES_PER_PART: usize = 64;
/// Most rows or columns of a matrix read (sparse).
pub const MAX_READ_DOFS: usize = 10_000_000;
/// `|M_ij - M_ji|` above this fraction of the largest `|M|` entry makes `M` unsymmetric.
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// One part given in memory, the old way: `p K_i` in the stiffness, `p C_i` in the damping.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixPart {
    /// Coefficient name, e.g. `mu`.
    pub coefficient: String,
    /// Coefficient value.
    pub value: f64,
    /// `K_i` (N/m in dof units), if the part enters the stiffness.
    pub stiffness: Option<DMatrix<f64>>,
    /// `C_i` (N s/m in dof units), if the part enters the damping.
    pub damping: Option<DMatrix<f64>>,
}

/// Which matrix of `s^2 M + s C + K` a part adds to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Which {
    /// The mass `M` (one part, constant, symmetrised).
    Mass,
    /// The damping `C`.
    Damping,
    /// The stiffness `K`.
    Stiffness,
}

/// One sparse part at the model's current coefficients, as [`MatrixModel::sparse_parts`]
/// gives it: the matrix adds `value * matrix` to `which`.
#[derive(Clone, Copy, Debug)]
pub struct SparsePart<'a> {
    /// The matrix it adds to.
    pub which: Which,
    /// Its name in messages: `mass`, `stiffness`, `damping`, or the manifest part's name.
    pub label: &'a str,
    /// Its factor (constant and powers; evaluate at other values with [`Factor::value`]).
    pub factor: &'a Factor,
    /// The factor's value at the current coefficients.
    pub value: f64,
    /// The sum of the part's files, unscaled.
    pub matrix: &'a SparseColMat<usize, f64>,
}

/// A stored part: its matrix, factor and label.
#[derive(Clone, Debug)]
struct Part {
    label: String,
    which: Which,
    factor: Factor,
    matrix: SparseColMat<usize, f64>,
}

/// A runtime coefficient of a matrix model.
#[derive(Clone, Debug, PartialEq)]
struct Coef {
    name: String,
    value: f64,
    rule: Rule,
}

/// A brake given as matrices: `M`, `C = sum f_i(p) C_i`, `K = sum f_i(p) K_i` (module docs).
#[derive(Clone, Debug)]
pub struct MatrixModel {
    name: String,
    n: usize,
    coefficients: Vec<Coef>,
    /// `M`, symmetrised, then the damping and stiffness parts in sum order (constant parts
    /// first, each matrix's in manifest order).
    parts: Vec<Part>,
    /// One coefficient group per part (`O(nnz)`).
    grouped: Box<crate::assembly::GroupedTables>,
    /// The dense mass and running sums of a model of at most [`MAX_DOFS`] dofs (`3 n^2`
    /// numbers, 216 MB at most); a larger model sums `K` and `C` from its parts on demand.
    dense: Option<Box<sums::Dense>>,
}

impl PartialEq for MatrixModel {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: &Part, b: &Part| {
            (&a.label, a.which, &a.factor) == (&b.label, b.which, &b.factor)
                && a.matrix.col_ptr() == b.matrix.col_ptr()
                && a.matrix.row_idx() == b.matrix.row_idx()
                && a.matrix.val() == b.matrix.val()
        };
        (&self.name, self.n, &self.coefficients) == (&other.name, other.n, &other.coefficients)
            && self.parts.len() == other.parts.len()
            && self.parts.iter().zip(&other.parts).all(|(a, b)| same(a, b))
    }
}

/// The rule of a part's coefficient: `mu` is a friction coefficient (`>= 0`, as on a beam
/// brake and as `--mu` documents), any other name only finite.
pub fn part_rule(name: &str) -> Rule {
    if name == "mu" {
        Rule::Friction
    } else {
        Rule::Finite
    }
}

impl MatrixModel {
    /// Builds a model from matrices in memory, with the checks [`MatrixModel::load`] applies
    /// (errors name the matrix: `mass`, `stiffness`, `damping`, `parts.mu.stiffness`, ...).
    pub fn new(
        name: impl Into<String>,
        mass: DMatrix<f64>,
        stiffness: DMatrix<f64>,
        damping: Option<DMatrix<f64>>,
        parts: Vec<MatrixPart>,
    ) -> Result<MatrixModel, MatrixModelError> {
        build::from_memory(name.into(), mass, stiffness, damping, parts)
    }

    /// Reads a model from a TOML manifest of Matrix Market files (paths relative to the
    /// manifest's folder); every error names the file and, where it can, the line, entry or
    /// part.
    pub fn load(manifest: impl AsRef<Path>) -> Result<MatrixModel, MatrixModelError> {
        manifest::load(manifest.as_ref())
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The sum of the constant stiffness parts (`K0`), dense.
    pub fn base_stiffness(&self) -> DMatrix<f64> {
        self.dense_sum(Which::Stiffness, true)
    }

    /// The sum of the constant damping parts (`C0`), dense, if the model declares damping.
    pub fn base_damping(&self) -> Option<DMatrix<f64>> {
        self.is_damped()
            .then(|| self.dense_sum(Which::Damping, true))
    }

    /// Whether any damping is declared (a constant or a coefficient part), even if zero.
    pub fn is_damped(&self) -> bool {
        self.parts.iter().any(|p| p.which == Which::Damping)
    }

    /// Every sparse part (the mass first, then the damping and stiffness parts in sum order)
    /// with its factor's value at the current coefficients: what sparse solvers assemble
    /// `M`, `C(p)`, `K(p)` from, in `O(nnz)`.
    pub fn sparse_parts(&self) -> impl Iterator<Item = SparsePart<'_>> + '_ {
        let values = self.values();
        self.parts.iter().map(move |p| SparsePart {
            which: p.which,
            label: &p.label,
            factor: &p.factor,
            value: p.factor.value(&values),
            matrix: &p.matrix,
        })
    }

    /// The current coefficient values, in [`Model::coefficients`] order (the values a
    /// [`Factor`] reads).
    pub fn values(&self) -> Vec<f64> {
        self.coefficients.iter().map(|c| c.value).collect()
    }

    /// Stored entries of all parts (explicit zeros of the files included).
    pub fn nnz(&self) -> usize {
        self.parts.iter().map(|p| p.matrix.val().len()).sum()
    }

    /// `sum f_i T_i` over the parts of `which` (only the constant ones with `constant_only`),
    /// dense, in sum order.
    fn dense_sum(&self, which: Which, constant_only: bool) -> DMatrix<f64> {
        let values = self.values();
        let mut out = DMatrix::zeros(self.n, self.n);
        for p in &self.parts {
            if p.which == which && (!constant_only || p.factor.is_constant()) {
                sums::add_scaled(&mut out, &p.matrix, p.factor.value(&values));
            }
        }
        out
    }
}

use crate::model::Model;

impl fmt::Display for MatrixModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({} dofs, matrices", self.name, self.ndof())?;
        for c in &self.coefficients {
            write!(f, ", {} = {}", c.name, c.value)?;
        }
        write!(f, ")")
    }
}

/// Reads one Matrix Market file into a dense matrix (symmetric storage expanded, duplicate
/// entries summed); a matrix above [`MAX_DOFS`] rows or columns is refused (read it sparse
/// with [`read_sparse`]).
pub fn read_matrix_market(path: &Path) -> Result<DMatrix<f64>, MatrixModelError> {
    let file = crate::brake::shown(path);
    let entries = build::read_entries(path)?;
    if entries.rows > MAX_DOFS || entries.cols > MAX_DOFS {
        return Err(MatrixModelError::TooManyDofs {
            file,
            rows: entries.rows,
            cols: entries.cols,
            limit: MAX_DOFS,
        });
    }
    let mut m = DMatrix::zeros(entries.rows, entries.cols);
    for t in &entries.triplets {
        m[(t.row, t.col)] += t.val;
    }
    Ok(m)
}

/// Reads one Matrix Market file into a sparse matrix (storage expanded, duplicate entries
/// summed, explicit zeros kept), up to [`MAX_READ_DOFS`] rows and columns.
pub fn read_sparse(path: &Path) -> Result<SparseColMat<usize, f64>, MatrixModelError> {
    let file = crate::brake::shown(path);
    let entries = build::read_entries(path)?;
    build::compressed(&file, entries.rows, entries.cols, &entries.triplets)
}
