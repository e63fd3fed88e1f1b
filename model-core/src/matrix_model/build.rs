//! From a plan (the parts with their factors and sources, from a manifest or from memory) to a
//! checked model: names and values first, then each matrix read in turn (mass first: the
//! others must have its size) and checked, summed sparse.

use super::factor::Factor;
use super::market::{self, Entries};
use super::{
    Coef, MatrixModel, MatrixModelError, MatrixPart, Part, Which, MAX_DOFS, MAX_MATRIX_FILE_BYTES,
    MAX_READ_DOFS, SYMMETRY_TOLERANCE,
};
use crate::coefficient::Rule;
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

/// Where a matrix comes from: a file not read yet, or a matrix in memory with the label its
/// errors name. Matrices are taken one at a time.
pub(super) enum Source {
    File(PathBuf),
    Memory(String, DMatrix<f64>),
}

/// A part whose matrices are not read yet.
pub(super) struct PlanPart {
    pub(super) label: String,
    pub(super) which: Which,
    pub(super) factor: Factor,
    pub(super) sources: Vec<Source>,
}

/// Everything a model is built from, checked as far as it can be without the matrices.
pub(super) struct Plan {
    /// The manifest (or `model`), for errors.
    pub(super) manifest: String,
    pub(super) name: String,
    /// Coefficient names, values and rules, in slot order.
    pub(super) coefficients: Vec<(String, f64, Rule)>,
    pub(super) mass: Vec<Source>,
    /// Damping and stiffness parts in manifest order.
    pub(super) parts: Vec<PlanPart>,
}

/// The plan of a model given in memory the old way: `K0`, `C0` and one coefficient per part.
pub(super) fn from_memory(
    name: String,
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    damping: Option<DMatrix<f64>>,
    parts: Vec<MatrixPart>,
) -> Result<MatrixModel, MatrixModelError> {
    let manifest = "model".to_string();
    super::manifest::check_part_count(&manifest, parts.len())?;
    let mut plan = Plan {
        manifest,
        name,
        coefficients: Vec::new(),
        mass: vec![Source::Memory("mass".into(), mass)],
        parts: vec![PlanPart {
            label: "stiffness".into(),
            which: Which::Stiffness,
            factor: Factor::one(),
            sources: vec![Source::Memory("stiffness".into(), stiffness)],
        }],
    };
    if let Some(d) = damping {
        plan.parts.push(PlanPart {
            label: "damping".into(),
            which: Which::Damping,
            factor: Factor::one(),
            sources: vec![Source::Memory("damping".into(), d)],
        });
    }
    for (k, p) in parts.into_iter().enumerate() {
        let c = p.coefficient.clone();
        if p.stiffness.is_none() && p.damping.is_none() {
            return Err(MatrixModelError::EmptyPart {
                file: plan.manifest.clone(),
                name: c,
            });
        }
        for (which, what, m) in [
            (Which::Stiffness, "stiffness", p.stiffness),
            (Which::Damping, "damping", p.damping),
        ] {
            if let Some(m) = m {
                plan.parts.push(PlanPart {
                    label: c.clone(),
                    which,
                    factor: Factor::coefficient(k),
                    sources: vec![Source::Memory(format!("parts.{c}.{what}"), m)],
                });
            }
        }
        plan.coefficients
            .push((p.coefficient, p.value, super::part_rule(&c)));
    }
    build(plan)
}

/// Coefficient names: unique (O(n log n)), usable on a command line, values finite and within
/// their rules.
fn check_names(file: &str, coefficients: &[(String, f64, Rule)]) -> Result<(), MatrixModelError> {
    let mut seen = std::collections::BTreeSet::new();
    for (name, value, rule) in coefficients {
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
                value: *value,
            });
        }
        if let Some(why) = rule.violation(*value) {
            return Err(MatrixModelError::BadValue {
                file: file.into(),
                name: name.clone(),
                why,
            });
        }
    }
    Ok(())
}

/// Checks the names, then reads each matrix in turn (mass first) and builds the model.
pub(super) fn build(plan: Plan) -> Result<MatrixModel, MatrixModelError> {
    check_names(&plan.manifest, &plan.coefficients)?;
    let mut mass_file = String::new();
    let mut triplets = Vec::new();
    let mut n = 0;
    for (k, s) in plan.mass.into_iter().enumerate() {
        let (file, e) = s.take()?;
        check_shape(&file, &e, (k > 0).then_some((n, mass_file.as_str())))?;
        if k == 0 {
            (mass_file, n) = (file, e.rows);
        }
        triplets.extend(e.triplets);
    }
    let mass = compressed(&mass_file, n, n, &triplets)?;
    drop(triplets);
    let mass = checked_mass(&mass_file, &mass)?;
    let mut parts = vec![Part {
        label: "mass".into(),
        which: Which::Mass,
        factor: Factor::one(),
        matrix: mass,
    }];
    for p in plan.parts {
        let mut triplets = Vec::new();
        let mut label = String::new();
        for s in p.sources {
            let (file, e) = s.take()?;
            check_shape(&file, &e, Some((n, &mass_file)))?;
            label = file;
            triplets.extend(e.triplets);
        }
        parts.push(Part {
            matrix: compressed(&label, n, n, &triplets)?,
            label: p.label,
            which: p.which,
            factor: p.factor,
        });
    }
    // Sum order: the mass, then per matrix the constant parts, then the coefficient parts,
    // each in manifest order (a stable sort).
    parts.sort_by_key(|p| (p.which != Which::Mass, !p.factor.is_constant()));
    let coefficients = plan
        .coefficients
        .into_iter()
        .map(|(name, value, rule)| Coef { name, value, rule })
        .collect();
    let mut model = MatrixModel {
        name: plan.name,
        n,
        coefficients,
        grouped: Box::new(super::sums::grouped(&parts, n)),
        parts,
        dense: None,
    };
    if n <= MAX_DOFS {
        model.dense = Some(Box::new(super::sums::Dense::new(&model)));
    }
    Ok(model)
}

impl Source {
    /// The matrix's label (its file as shown, or its in-memory name) and entries.
    fn take(self) -> Result<(String, Entries), MatrixModelError> {
        match self {
            Source::File(path) => {
                let e = read_entries(&path)?;
                Ok((crate::brake::shown(&path), e))
            }
            Source::Memory(label, m) => {
                let e = memory_entries(&label, &m)?;
                Ok((label, e))
            }
        }
    }
}

/// The non-zero entries of a matrix in memory, once it is finite and of a size the model takes.
fn memory_entries(file: &str, m: &DMatrix<f64>) -> Result<Entries, MatrixModelError> {
    let (rows, cols) = m.shape();
    if rows == 0 || cols == 0 {
        return Err(MatrixModelError::Empty {
            file: file.into(),
            rows,
            cols,
        });
    }
    if rows > MAX_READ_DOFS || cols > MAX_READ_DOFS {
        return Err(MatrixModelError::TooManyDofs {
            file: file.into(),
            rows,
            cols,
            limit: MAX_READ_DOFS,
        });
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
    let mut triplets = Vec::new();
    for (j, col) in m.column_iter().enumerate() {
        for (i, &x) in col.iter().enumerate() {
            if x != 0.0 {
                triplets.push(Triplet::new(i, j, x));
            }
        }
    }
    Ok(Entries {
        rows,
        cols,
        triplets,
    })
}

/// A matrix square and, with `against` (the mass matrix's size and file), of its size.
fn check_shape(
    file: &str,
    e: &Entries,
    against: Option<(usize, &str)>,
) -> Result<(), MatrixModelError> {
    let (rows, cols) = (e.rows, e.cols);
    if rows != cols {
        return Err(MatrixModelError::NotSquare {
            file: file.into(),
            rows,
            cols,
        });
    }
    match against {
        Some((n, mass_file)) if rows != n => Err(MatrixModelError::SizeMismatch {
            file: file.into(),
            size: rows,
            mass_file: mass_file.into(),
            expected: n,
        }),
        _ => Ok(()),
    }
}

/// The compressed columns of `triplets` (duplicates summed).
pub(super) fn compressed(
    file: &str,
    rows: usize,
    cols: usize,
    triplets: &[Triplet<usize, usize, f64>],
) -> Result<SparseColMat<usize, f64>, MatrixModelError> {
    SparseColMat::try_new_from_triplets(rows, cols, triplets).map_err(|e| MatrixModelError::Read {
        file: file.into(),
        message: format!("cannot hold the matrix ({e:?})"),
    })
}

/// Reads a regular file of at most `limit` bytes as UTF-8 text, by the one reader (a FIFO, a
/// device or a directory is refused before it is opened; the file joins the input set).
pub(super) fn read_limited(path: &Path, limit: u64) -> Result<String, MatrixModelError> {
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

/// The entries of one Matrix Market file.
pub(super) fn read_entries(path: &Path) -> Result<Entries, MatrixModelError> {
    let file = crate::brake::shown(path);
    let text = read_limited(path, MAX_MATRIX_FILE_BYTES)?;
    market::read(&file, &text)
}

/// The entries of column `j` of `m`: rows and values.
pub(super) fn column(m: &SparseColMat<usize, f64>, j: usize) -> (&[usize], &[f64]) {
    let range = m.col_range(j);
    (&m.row_idx()[range.clone()], &m.val()[range])
}

/// `M` symmetric (to [`SYMMETRY_TOLERANCE`], then symmetrised, `(M + M^T) / 2`, so the
/// eigen-solver's Cholesky factor, which reads one triangle, sees the matrix the file gives)
/// and positive definite.
fn checked_mass(
    file: &str,
    mass: &SparseColMat<usize, f64>,
) -> Result<SparseColMat<usize, f64>, MatrixModelError> {
    let n = mass.nrows();
    let transpose =
        mass.as_ref()
            .transpose()
            .to_col_major()
            .map_err(|e| MatrixModelError::Read {
                file: file.into(),
                message: format!("cannot hold the matrix ({e:?})"),
            })?;
    let scale = mass.val().iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut triplets = Vec::with_capacity(mass.val().len());
    for j in 0..n {
        let (ra, va) = column(mass, j);
        let (rb, vb) = column(&transpose, j);
        let (mut p, mut q) = (0, 0);
        while p < ra.len() || q < rb.len() {
            // The next row of the union, `a = M_ij`, `b = M_ji` (zero where absent).
            let i = ra
                .get(p)
                .copied()
                .unwrap_or(usize::MAX)
                .min(rb.get(q).copied().unwrap_or(usize::MAX));
            let a = if ra.get(p) == Some(&i) {
                p += 1;
                va[p - 1]
            } else {
                0.0
            };
            let b = if rb.get(q) == Some(&i) {
                q += 1;
                vb[q - 1]
            } else {
                0.0
            };
            if i > j && (a - b).abs() > SYMMETRY_TOLERANCE * scale {
                return Err(MatrixModelError::MassNotSymmetric {
                    file: file.into(),
                    row: i + 1,
                    col: j + 1,
                    a,
                    b,
                });
            }
            triplets.push(Triplet::new(i, j, (a + b) * 0.5));
        }
    }
    let sym = compressed(file, n, n, &triplets)?;
    drop(triplets);
    let diagonal = |i: usize| {
        let (rows, values) = column(&sym, i);
        rows.binary_search(&i).map_or(0.0, |k| values[k])
    };
    if let Some(i) = (0..n).find(|&i| diagonal(i) <= 0.0) {
        return Err(MatrixModelError::MassNotPositive {
            file: file.into(),
            detail: format!("diagonal entry ({}, {}) is {}", i + 1, i + 1, diagonal(i)),
        });
    }
    let factored = if n <= MAX_DOFS {
        nalgebra::Cholesky::new(super::sums::dense_of(&sym)).is_some()
    } else {
        sym.sp_cholesky(faer::Side::Lower).is_ok()
    };
    if !factored {
        return Err(MatrixModelError::MassNotPositive {
            file: file.into(),
            detail: "its Cholesky factorisation fails: some combination of dofs has no mass".into(),
        });
    }
    Ok(sym)
}
