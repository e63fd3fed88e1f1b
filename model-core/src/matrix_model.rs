//! Brakes given as matrices: mass, damping and stiffness exported from a finite-element tool,
//! with named coefficient-affine parts, read from a TOML manifest of Matrix Market files.
//!
//! The model is `s^2 M + s C + K = 0` with
//!
//! ```text
//! K = K0 + sum_i p_i K_i,    C = C0 + sum_i p_i C_i
//! ```
//!
//! where each part `i` has a runtime coefficient `p_i` (e.g. the friction coefficient `mu`), so
//! every study (sweeps, maps, sensitivities, onsets) runs on it. As [`Model::stiffness_parts`]
//! it reports `k0 = K0`, `kff = 0` and `kld = sum_i p_i K_i`: the coefficient parts of a reduced
//! FE brake are its friction coupling (normal force times friction coefficient, as the lining
//! deformation part of the beam model), and the mechanism study then reads "without lining
//! deformation" as "without the coefficient parts". The model has no disc in its layout, so
//! studies that need one (shapes, convergence) say so.
//!
//! A manifest (paths relative to the manifest's folder):
//!
//! ```toml
//! name = "minimal"
//! mass = "M.mtx"
//! stiffness = "K0.mtx"
//! damping = "C.mtx"            # optional
//! [[parts]]
//! coefficient = "mu"
//! value = 0.3
//! stiffness = "K_mu.mtx"       # K = K0 + mu * K_mu
//! # damping = "C_mu.mtx"       # optional
//! ```
//!
//! Files are read by `nalgebra-sparse`'s Matrix Market reader; before it, a pass over the
//! lines (module `market`) rejects what that reader would panic on (indices or sizes that overflow)
//! and names the 1-based line of every other error, non-finite values included (the reader
//! accepts `inf`, `NaN`, `1e999`, and words its own errors for a parser, not a user); an
//! `integer` field reads as real values. Symmetric-storage files expand to both triangles; duplicate coordinate entries
//! are summed, as FE exports expect.

mod market;

use crate::check::MAX_DOFS;
use crate::coefficient::{
    find_slot, Checked, Coefficient, CoefficientError, CoefficientId, Rule, Slot,
};
use crate::model::{DampingParts, Derivatives, Layout, Model, StiffnessParts};
use crate::spec::Spec;
use nalgebra::DMatrix;
use nalgebra_sparse::io::load_coo_from_matrix_market_str;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// Largest Matrix Market file read, in bytes (a dense 3,000-dof matrix in text is about 200 MB).
pub const MAX_MATRIX_FILE_BYTES: u64 = 200 * 1024 * 1024;
/// Largest manifest read, in bytes.
pub const MAX_MANIFEST_BYTES: u64 = 1024 * 1024;
/// Most coefficient-affine parts in one model (each is read as a dense matrix before it is
/// stored sparse).
pub const MAX_PARTS: usize = 64;
/// `|M_ij - M_ji|` above this fraction of the largest `|M|` entry makes `M` unsymmetric.
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// What is wrong with a matrix model or its files. `file` is the path as given (or, for
/// matrices built in memory, which matrix it is).
#[derive(Debug, thiserror::Error)]
pub enum MatrixModelError {
    /// A file could not be opened or read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// A path that is not a regular file (a folder, a device such as /dev/zero, a pipe).
    #[error("{file}: not a regular file")]
    NotRegular {
        /// The file.
        file: String,
    },
    /// A file above the size limit.
    #[error("{file}: {size} bytes, more than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        file: String,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The manifest is not valid TOML or has a wrong, missing or unknown field.
    #[error("{file}: {message}")]
    Manifest {
        /// The manifest.
        file: String,
        /// The TOML reader's message (names the key, line and column).
        message: String,
    },
    /// A coefficient named twice in the manifest.
    #[error("{file}: coefficient `{name}` is given by more than one part")]
    DuplicateCoefficient {
        /// The manifest.
        file: String,
        /// The name.
        name: String,
    },
    /// A coefficient name that studies could not take (empty, or with `:`, `,` or spaces).
    #[error("{file}: coefficient name `{name}` {reason}")]
    BadCoefficientName {
        /// The manifest.
        file: String,
        /// The name.
        name: String,
        /// Why.
        reason: &'static str,
    },
    /// A coefficient value that is NaN or infinite.
    #[error("{file}: coefficient `{name}` has value {value}, which is not finite")]
    NonFiniteValue {
        /// The manifest.
        file: String,
        /// The coefficient.
        name: String,
        /// The value.
        value: f64,
    },
    /// A coefficient value its rule refuses (`mu` below 0).
    #[error("{file}: coefficient `{name}`: {why}")]
    BadValue {
        /// The manifest.
        file: String,
        /// The coefficient.
        name: String,
        /// The rule's reason.
        why: String,
    },
    /// More parts than [`MAX_PARTS`].
    #[error("{file}: {count} parts, more than the limit of {limit}")]
    TooManyParts {
        /// The manifest.
        file: String,
        /// Parts given.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A part with neither a stiffness nor a damping matrix.
    #[error("{file}: part `{name}` gives neither `stiffness` nor `damping`")]
    EmptyPart {
        /// The manifest.
        file: String,
        /// Its coefficient.
        name: String,
    },
    /// The file breaks the Matrix Market format (one line, 1-based `line` when known).
    #[error("{file}{}: not a valid Matrix Market file: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    MatrixMarket {
        /// The file.
        file: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// What is wrong, on one line.
        message: String,
    },
    /// A size line or an index that is not a number or is too large to hold.
    #[error("{file}, line {line}: {message}")]
    BadLine {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A matrix with more rows or columns than the model takes.
    #[error("{file}: {rows} x {cols} is larger than the limit of {limit} dofs")]
    TooManyDofs {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The limit.
        limit: usize,
    },
    /// A matrix with no rows or no columns.
    #[error("{file}: the matrix is empty ({rows} x {cols})")]
    Empty {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix that is not square.
    #[error("{file}: the matrix is {rows} x {cols}, not square")]
    NotSquare {
        /// The file.
        file: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A matrix whose size differs from the mass matrix's.
    #[error(
        "{file}: the matrix is {size} x {size}, but the mass matrix {} is {expected} x {expected}",
        beside(mass_file, file)
    )]
    SizeMismatch {
        /// The file.
        file: String,
        /// Its size.
        size: usize,
        /// The mass matrix's file.
        mass_file: String,
        /// The mass matrix's size.
        expected: usize,
    },
    /// A NaN or infinite entry (`line` when it was read from a file line as such).
    #[error("{file}{}: entry ({row}, {col}) is {value}, which is not finite", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    NonFinite {
        /// The file.
        file: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// The value.
        value: f64,
    },
    /// A mass matrix that is not symmetric.
    #[error("{file}: the mass matrix is not symmetric: entry ({row}, {col}) is {a} but ({col}, {row}) is {b}")]
    MassNotSymmetric {
        /// The file.
        file: String,
        /// 1-based row.
        row: usize,
        /// 1-based column.
        col: usize,
        /// `M_row,col`.
        a: f64,
        /// `M_col,row`.
        b: f64,
    },
    /// A mass matrix that is not positive definite.
    #[error("{file}: the mass matrix is not positive definite ({detail})")]
    MassNotPositive {
        /// The file.
        file: String,
        /// Which entry or why.
        detail: String,
    },
}

/// `other` as a message names it after `file`: its file name alone when both are in one folder
/// (the folder is already on the line), else as it is.
fn beside<'a>(other: &'a str, file: &str) -> &'a str {
    match (other.rsplit_once('/'), file.rsplit_once('/')) {
        (Some((d1, name)), Some((d2, _))) if d1 == d2 => name,
        _ => other,
    }
}

/// One coefficient-affine part: `p K_i` in the stiffness, `p C_i` in the damping.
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

/// Nonzero entries `(row, col, value)` of a part's matrix: adding them is `O(nnz)`, not `O(n^2)`.
#[derive(Clone, Debug, PartialEq)]
struct Sparse(Vec<(usize, usize, f64)>);

impl Sparse {
    fn of(m: &DMatrix<f64>) -> Sparse {
        let mut v = Vec::new();
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                if m[(i, j)] != 0.0 {
                    v.push((i, j, m[(i, j)]));
                }
            }
        }
        Sparse(v)
    }

    fn add_to(&self, target: &mut DMatrix<f64>, factor: f64) {
        for &(i, j, x) in &self.0 {
            target[(i, j)] += factor * x;
        }
    }

    fn dense(&self, n: usize) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(n, n);
        self.add_to(&mut m, 1.0);
        m
    }
}

#[derive(Clone, Debug, PartialEq)]
struct Part {
    coefficient: String,
    value: f64,
    stiffness: Option<Sparse>,
    damping: Option<Sparse>,
}

/// A brake given as matrices: `M`, `C = C0 + sum p_i C_i`, `K = K0 + sum p_i K_i`.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixModel {
    name: String,
    mass: DMatrix<f64>,
    k0: DMatrix<f64>,
    c0: Option<DMatrix<f64>>,
    parts: Vec<Part>,
}

/// The manifest file, as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    /// Model name; the manifest's file stem when absent.
    name: Option<String>,
    mass: PathBuf,
    stiffness: PathBuf,
    damping: Option<PathBuf>,
    #[serde(default)]
    parts: Vec<ManifestPart>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestPart {
    coefficient: String,
    value: f64,
    stiffness: Option<PathBuf>,
    damping: Option<PathBuf>,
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
        let parts = parts
            .into_iter()
            .map(|p| {
                let c = p.coefficient.clone();
                let label = |what: &str, m| Source::Memory(format!("parts.{c}.{what}"), m);
                SourcePart {
                    stiffness: p.stiffness.map(|m| label("stiffness", m)),
                    damping: p.damping.map(|m| label("damping", m)),
                    coefficient: p.coefficient,
                    value: p.value,
                }
            })
            .collect();
        build(
            "model",
            name.into(),
            Source::Memory("mass".into(), mass),
            Source::Memory("stiffness".into(), stiffness),
            damping.map(|d| Source::Memory("damping".into(), d)),
            parts,
        )
    }

    /// Reads a model from a TOML manifest of Matrix Market files (paths relative to the
    /// manifest's folder); every error names the file and, where it can, the line or entry.
    pub fn load(manifest: impl AsRef<Path>) -> Result<MatrixModel, MatrixModelError> {
        let path = manifest.as_ref();
        let file = crate::brake::shown(path);
        let text = read_limited(path, MAX_MANIFEST_BYTES)?;
        let m: Manifest = toml::from_str(&text).map_err(|e| MatrixModelError::Manifest {
            file: file.clone(),
            message: crate::brake::reader::toml_message(&text, &e),
        })?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let source = |p: PathBuf| Source::File(dir.join(p));
        let parts = m
            .parts
            .into_iter()
            .map(|p| SourcePart {
                coefficient: p.coefficient,
                value: p.value,
                stiffness: p.stiffness.map(source),
                damping: p.damping.map(source),
            })
            .collect();
        let name = m.name.unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "matrices".into())
        });
        build(
            &file,
            name,
            source(m.mass),
            source(m.stiffness),
            m.damping.map(source),
            parts,
        )
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `K0`, the stiffness without the coefficient parts.
    pub fn base_stiffness(&self) -> &DMatrix<f64> {
        &self.k0
    }

    /// `C0`, the damping without the coefficient parts, if the manifest gives one.
    pub fn base_damping(&self) -> Option<&DMatrix<f64>> {
        self.c0.as_ref()
    }

    /// The coefficient-affine parts, with their current values.
    pub fn parts(&self) -> Vec<MatrixPart> {
        let n = self.mass.nrows();
        self.parts
            .iter()
            .map(|p| MatrixPart {
                coefficient: p.coefficient.clone(),
                value: p.value,
                stiffness: p.stiffness.as_ref().map(|s| s.dense(n)),
                damping: p.damping.as_ref().map(|s| s.dense(n)),
            })
            .collect()
    }

    /// Whether any damping is declared (`C0` or a part's `C_i`), even if zero.
    pub fn is_damped(&self) -> bool {
        self.c0.is_some() || self.parts.iter().any(|p| p.damping.is_some())
    }
}

/// Where a matrix comes from: a file not read yet, or a matrix in memory with the label its
/// errors name. Matrices are taken one at a time, so at most one dense part is held besides
/// the model's own.
enum Source {
    File(PathBuf),
    Memory(String, DMatrix<f64>),
}

impl Source {
    fn take(self) -> Result<(String, DMatrix<f64>), MatrixModelError> {
        match self {
            Source::File(path) => {
                let m = read_matrix_market(&path)?;
                Ok((crate::brake::shown(&path), m))
            }
            Source::Memory(label, m) => Ok((label, m)),
        }
    }
}

/// A part whose matrices are not taken yet.
struct SourcePart {
    coefficient: String,
    value: f64,
    stiffness: Option<Source>,
    damping: Option<Source>,
}

/// Coefficient names: unique (O(n log n)), usable on a command line, values finite.
fn check_names<'a>(
    file: &str,
    parts: impl Iterator<Item = (&'a String, f64)>,
) -> Result<(), MatrixModelError> {
    let mut seen = std::collections::BTreeSet::new();
    for (name, value) in parts {
        let reason = if name.is_empty() {
            Some("is empty")
        } else if name
            .chars()
            .any(|c| c.is_whitespace() || c == ':' || c == ',' || c == '=')
        {
            Some("holds a space, `:`, `,` or `=` (command lines split on them)")
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(MatrixModelError::BadCoefficientName {
                file: file.into(),
                name: name.clone(),
                reason,
            });
        }
        if !seen.insert(name.as_str()) {
            return Err(MatrixModelError::DuplicateCoefficient {
                file: file.into(),
                name: name.clone(),
            });
        }
        if !value.is_finite() {
            return Err(MatrixModelError::NonFiniteValue {
                file: file.into(),
                name: name.clone(),
                value,
            });
        }
        if let Some(why) = part_rule(name).violation(value) {
            return Err(MatrixModelError::BadValue {
                file: file.into(),
                name: name.clone(),
                why,
            });
        }
    }
    Ok(())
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

/// Checks the parts' names, then takes each matrix in turn (mass first: the others must have
/// its size) and checks it, and builds the model.
fn build(
    manifest: &str,
    name: String,
    mass: Source,
    stiffness: Source,
    damping: Option<Source>,
    parts: Vec<SourcePart>,
) -> Result<MatrixModel, MatrixModelError> {
    if parts.len() > MAX_PARTS {
        return Err(MatrixModelError::TooManyParts {
            file: manifest.into(),
            count: parts.len(),
            limit: MAX_PARTS,
        });
    }
    // A duplicate or bad name is reported before any matrix is read.
    check_names(manifest, parts.iter().map(|p| (&p.coefficient, p.value)))?;
    if let Some(p) = parts
        .iter()
        .find(|p| p.stiffness.is_none() && p.damping.is_none())
    {
        return Err(MatrixModelError::EmptyPart {
            file: manifest.into(),
            name: p.coefficient.clone(),
        });
    }
    let (mass_file, mass) = mass.take()?;
    check_matrix(&mass_file, &mass, None)?;
    let mass = checked_mass(&mass_file, mass)?;
    let n = mass.nrows();
    let next = |s: Source| -> Result<DMatrix<f64>, MatrixModelError> {
        let (file, m) = s.take()?;
        check_matrix(&file, &m, Some((n, &mass_file)))?;
        Ok(m)
    };
    let k0 = next(stiffness)?;
    let c0 = damping.map(next).transpose()?;
    let sparse = |s: Option<Source>| s.map(|s| next(s).map(|m| Sparse::of(&m))).transpose();
    let mut checked = Vec::with_capacity(parts.len());
    for p in parts {
        checked.push(Part {
            stiffness: sparse(p.stiffness)?,
            damping: sparse(p.damping)?,
            coefficient: p.coefficient,
            value: p.value,
        });
    }
    Ok(MatrixModel {
        name,
        mass,
        k0,
        c0,
        parts: checked,
    })
}

/// A matrix of at least one and at most [`MAX_DOFS`] rows, square, of the mass matrix's size
/// (`against`: its size and file) and finite.
fn check_matrix(
    file: &str,
    m: &DMatrix<f64>,
    against: Option<(usize, &str)>,
) -> Result<(), MatrixModelError> {
    let (rows, cols) = m.shape();
    if rows == 0 || cols == 0 {
        return Err(MatrixModelError::Empty {
            file: file.into(),
            rows,
            cols,
        });
    }
    if rows > MAX_DOFS || cols > MAX_DOFS {
        return Err(MatrixModelError::TooManyDofs {
            file: file.into(),
            rows,
            cols,
            limit: MAX_DOFS,
        });
    }
    if rows != cols {
        return Err(MatrixModelError::NotSquare {
            file: file.into(),
            rows,
            cols,
        });
    }
    if let Some((n, mass_file)) = against {
        if rows != n {
            return Err(MatrixModelError::SizeMismatch {
                file: file.into(),
                size: rows,
                mass_file: mass_file.into(),
                expected: n,
            });
        }
    }
    // Column-major, as the matrix stores it: the first bad entry in file order for arrays.
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        return Err(MatrixModelError::NonFinite {
            file: file.into(),
            line: None,
            row: k % rows + 1,
            col: k / rows + 1,
            value: m[(k % rows, k / rows)],
        });
    }
    Ok(())
}

/// `M` symmetric (to [`SYMMETRY_TOLERANCE`], then symmetrised so the eigen-solver's Cholesky
/// factor, which reads one triangle, sees the matrix the file gives) and positive definite.
fn checked_mass(file: &str, mass: DMatrix<f64>) -> Result<DMatrix<f64>, MatrixModelError> {
    let n = mass.nrows();
    let scale = mass.amax();
    for j in 0..n {
        for i in (j + 1)..n {
            let (a, b) = (mass[(i, j)], mass[(j, i)]);
            if (a - b).abs() > SYMMETRY_TOLERANCE * scale {
                return Err(MatrixModelError::MassNotSymmetric {
                    file: file.into(),
                    row: i + 1,
                    col: j + 1,
                    a,
                    b,
                });
            }
        }
    }
    if let Some(i) = (0..n).find(|&i| mass[(i, i)] <= 0.0) {
        return Err(MatrixModelError::MassNotPositive {
            file: file.into(),
            detail: format!("diagonal entry ({}, {}) is {}", i + 1, i + 1, mass[(i, i)]),
        });
    }
    let sym = (&mass + mass.transpose()) * 0.5;
    if nalgebra::Cholesky::new(sym.clone()).is_none() {
        return Err(MatrixModelError::MassNotPositive {
            file: file.into(),
            detail: "its Cholesky factorisation fails: some combination of dofs has no mass".into(),
        });
    }
    Ok(sym)
}

/// Reads a regular file of at most `limit` bytes as UTF-8 text, by the one reader (a FIFO, a
/// device or a directory is refused before it is opened; the file joins the input set).
fn read_limited(path: &Path, limit: u64) -> Result<String, MatrixModelError> {
    use crate::brake::reader::{read_text, ReadError};
    let file = crate::brake::shown(path);
    read_text(path, limit).map_err(|e| match e {
        ReadError::NotRegular => MatrixModelError::NotRegular { file },
        ReadError::TooLarge { size, limit } => MatrixModelError::TooLarge { file, size, limit },
        other => MatrixModelError::Read {
            file,
            message: other.to_string(),
        },
    })
}

/// Reads one Matrix Market file into a dense matrix (symmetric storage expanded, duplicate
/// entries summed).
pub fn read_matrix_market(path: &Path) -> Result<DMatrix<f64>, MatrixModelError> {
    let file = crate::brake::shown(path);
    let text = read_limited(path, MAX_MATRIX_FILE_BYTES)?;
    let text = market::prepare(&file, &text)?;
    let coo = load_coo_from_matrix_market_str::<f64>(&text)
        .map_err(|e| market::reader_error(&file, e.message()))?;
    let (rows, cols) = (coo.nrows(), coo.ncols());
    let mut m = DMatrix::zeros(rows, cols);
    for (i, j, &x) in coo.triplet_iter() {
        m[(i, j)] += x;
    }
    Ok(m)
}

impl MatrixModel {
    fn total_damping(&self) -> DMatrix<f64> {
        let n = self.mass.nrows();
        let mut c = self.c0.clone().unwrap_or_else(|| DMatrix::zeros(n, n));
        for p in &self.parts {
            if let Some(ci) = &p.damping {
                ci.add_to(&mut c, p.value);
            }
        }
        c
    }
}

impl Model for MatrixModel {
    fn ndof(&self) -> usize {
        self.mass.nrows()
    }

    fn dof_labels(&self) -> Vec<String> {
        (1..=self.ndof())
            .map(|i| format!("{}: dof {i}", self.name))
            .collect()
    }

    /// No bodies: a matrix model has no disc (studies that need one say so).
    fn layout(&self) -> Layout {
        Layout::default()
    }

    fn mass(&self) -> DMatrix<f64> {
        self.mass.clone()
    }

    fn stiffness_parts(&self) -> StiffnessParts {
        let n = self.ndof();
        let mut kld = DMatrix::zeros(n, n);
        for p in &self.parts {
            if let Some(ki) = &p.stiffness {
                ki.add_to(&mut kld, p.value);
            }
        }
        StiffnessParts {
            k0: self.k0.clone(),
            kff: DMatrix::zeros(n, n),
            kld,
        }
    }

    fn stiffness(&self) -> DMatrix<f64> {
        // One copy of K0 and sparse adds: the sweep's per-point cost.
        let mut k = self.k0.clone();
        for p in &self.parts {
            if let Some(ki) = &p.stiffness {
                ki.add_to(&mut k, p.value);
            }
        }
        k
    }

    fn damping_parts(&self) -> Option<DampingParts> {
        self.is_damped().then(|| {
            let n = self.ndof();
            DampingParts {
                c: self.total_damping(),
                k_imag: DMatrix::zeros(n, n),
            }
        })
    }

    fn spec(&self) -> Option<Spec> {
        None
    }

    /// Exact: `K` and `C` are affine in every coefficient, so `d/dp_i` is part `i`'s own
    /// `K_i` (reported in `K_LD`, as [`Model::stiffness_parts`] does) and `C_i`.
    fn derivatives(&self, index: usize) -> Option<Derivatives> {
        let part = self.parts.get(index)?;
        let n = self.ndof();
        let of = |m: &Option<Sparse>| {
            m.as_ref()
                .map_or_else(|| DMatrix::zeros(n, n), |m| m.dense(n))
        };
        Some(Derivatives {
            mass: DMatrix::zeros(n, n),
            stiffness: StiffnessParts {
                k0: DMatrix::zeros(n, n),
                kff: DMatrix::zeros(n, n),
                kld: of(&part.stiffness),
            },
            damping: self.is_damped().then(|| DampingParts {
                c: of(&part.damping),
                k_imag: DMatrix::zeros(n, n),
            }),
        })
    }

    fn coefficients(&self) -> Vec<Coefficient> {
        self.parts
            .iter()
            .enumerate()
            .map(|(i, p)| Coefficient {
                id: CoefficientId::Param(i),
                name: p.coefficient.clone(),
                value: p.value,
                rule: part_rule(&p.coefficient),
            })
            .collect()
    }

    fn slot(&self, name: &str) -> Result<Slot, CoefficientError> {
        // The shared lookup: unknown names get a did-you-mean.
        find_slot(self.parts.iter().map(|p| p.coefficient.as_str()), name)
    }

    /// `mu` must be >= 0, as on the beam models; every other coefficient only finite.
    fn rule(&self, slot: Slot) -> Option<Rule> {
        self.parts
            .get(slot.index())
            .map(|p| part_rule(&p.coefficient))
    }

    fn value(&self, slot: Slot) -> Option<f64> {
        self.parts.get(slot.index()).map(|p| p.value)
    }

    fn apply(&mut self, value: Checked) {
        if let Some(p) = self.parts.get_mut(value.slot().index()) {
            p.value = value.value();
        }
    }
}

impl fmt::Display for MatrixModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({} dofs, matrices", self.name, self.ndof())?;
        for p in &self.parts {
            write!(f, ", {} = {}", p.coefficient, p.value)?;
        }
        write!(f, ")")
    }
}
