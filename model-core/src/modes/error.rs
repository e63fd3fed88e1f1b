//! What can go wrong in an eigen-solution, and the limits the messages name: the leaf of the
//! modes stage (every solver file returns these errors; none of them is imported back here).

use nalgebra::DMatrix;
use num_complex::Complex64;
use std::fmt;

/// Largest stiffness (N/m) relative to the softest body's `EI / L^3` that a model may hold
/// (the reasoning is in the `contrast` stage of `modes`).
pub const MAX_CONTRAST: f64 = 1e12;

/// Largest residual (see [`super::eigen::residual`]) of a mode that is returned as a result.
pub const TRUSTED_RESIDUAL: f64 = 1e-8;

/// Smallest and largest magnitude of the non-zero entries of each input matrix.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Magnitudes {
    /// `(matrix, smallest non-zero |entry|, largest |entry|)`; a zero matrix has `(0, 0)`.
    pub entries: Vec<(&'static str, f64, f64)>,
}

impl Magnitudes {
    /// The magnitudes of the named matrices.
    pub fn of(matrices: &[(&'static str, &DMatrix<f64>)]) -> Self {
        Magnitudes {
            entries: matrices
                .iter()
                .map(|(name, x)| {
                    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
                    for v in x.iter().map(|v| v.abs()).filter(|&v| v > 0.0) {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                    (*name, if hi > 0.0 { lo } else { 0.0 }, hi)
                })
                .collect(),
        }
    }
}

impl fmt::Display for Magnitudes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.entries.is_empty() {
            return Ok(());
        }
        // On a line of its own: the line before names the failure and is long enough.
        write!(f, ";\n  non-zero entry magnitudes:")?;
        for (i, (name, lo, hi)) in self.entries.iter().enumerate() {
            let sep = if i == 0 { "" } else { "," };
            if *hi == 0.0 {
                write!(f, "{sep} {name} all zero")?;
            } else {
                write!(f, "{sep} {name} {lo:.1e} to {hi:.1e}")?;
            }
        }
        Ok(())
    }
}

/// What went wrong in an eigen-solution.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A matrix is not `n x n`.
    #[error("the {matrix} matrix is {rows} x {cols}, expected {n} x {n}")]
    Shape {
        /// Which matrix.
        matrix: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// The problem size (from `M`).
        n: usize,
    },
    /// A matrix holds NaN or infinity.
    #[error(
        "the {matrix} matrix holds a non-finite entry ({value} at {} / {})",
        dof_name(.labels, 0, .row),
        dof_name(.labels, 1, .col)
    )]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the first such entry (0-based).
        row: usize,
        /// Its column (0-based).
        col: usize,
        /// The entry.
        value: f64,
        /// `body: function` labels of the row and column dofs ([`SolveError::with_labels`]);
        /// empty: the message says `dof i`, 1-based.
        labels: Vec<String>,
    },
    /// `M` is not symmetric positive definite.
    #[error(
        "the mass matrix is not symmetric positive definite{}",
        dof_note(.dof, .labels)
    )]
    MassNotPositive {
        /// The dof (0-based) of a non-positive diagonal entry, when that is the reason.
        dof: Option<usize>,
        /// `body: function` label of that dof ([`SolveError::with_labels`]); empty: `dof i`.
        labels: Vec<String>,
    },
    /// The standard form `M^-1/2 K M^-1/2` (or the damped first-order form) overflowed.
    #[error("the scaled stiffness overflows{magnitudes}")]
    Overflow {
        /// Magnitudes of the inputs.
        magnitudes: Magnitudes,
    },
    /// The QR iteration hit its limit.
    #[error(
        "the eigenvalue iteration did not converge ({iterations} iterations, limit {limit} per \
         eigenvalue window){magnitudes}"
    )]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// The limit of one deflation window.
        limit: usize,
        /// Magnitudes of the inputs.
        magnitudes: Magnitudes,
    },
    /// An eigenvalue came out NaN or infinite.
    #[error("an eigenvalue is not finite ({value}){magnitudes}")]
    NonFiniteEigenvalue {
        /// The eigenvalue `s`.
        value: Complex64,
        /// Magnitudes of the inputs.
        magnitudes: Magnitudes,
    },
    /// A stiffness too far above the bodies' for double precision (the `contrast` stage of `modes`).
    #[error(
        "{coefficient} = {value:.3e} {unit} ({joint}) is {contrast:.1e} times `{body}`'s EI/L^3 \
         ({body_stiffness:.1e} N/m),\nbeyond the {:.0e} double precision resolves: make that \
         joint rigid (one rigid body instead of two) or keep it below {limit:.1e} N/m",
        MAX_CONTRAST
    )]
    StiffnessContrast {
        /// The coefficient's name (a parameter, or a field path).
        coefficient: String,
        /// Its value (the spec's, before a lining's length is applied).
        value: f64,
        /// Its unit: `N/m` (a spring) or `N/m^2` (per length: a lining, the foundation).
        unit: &'static str,
        /// What it couples (`piston_a to housing`).
        joint: String,
        /// Its stiffness in N/m over the body's `EI / L^3`.
        contrast: f64,
        /// The softest flexible body.
        body: String,
        /// That body's `EI / L^3`, N/m.
        body_stiffness: f64,
        /// The largest stiffness accepted, N/m.
        limit: f64,
    },
    /// A mode's residual is too large for its values to be trusted.
    #[error(
        "mode {mode} (s = {s:.6e}, {:.6e} Hz) has residual {residual:.1e} > {:.0e}: \
         the solution cannot be trusted{magnitudes}",
        .s.im / (2.0 * std::f64::consts::PI),
        TRUSTED_RESIDUAL
    )]
    Inaccurate {
        /// 1-based position of the mode by frequency, as the tables count.
        mode: usize,
        /// Its eigenvalue `s`.
        s: Complex64,
        /// Its residual.
        residual: f64,
        /// Magnitudes of the inputs.
        magnitudes: Magnitudes,
    },
}

impl SolveError {
    /// The same error with the magnitudes of `matrices` filled in where it has them.
    pub fn with_magnitudes(self, matrices: &[(&'static str, &DMatrix<f64>)]) -> Self {
        match self {
            SolveError::NoConvergence {
                iterations, limit, ..
            } => SolveError::NoConvergence {
                iterations,
                limit,
                magnitudes: Magnitudes::of(matrices),
            },
            other => other,
        }
    }
}

/// ` (the diagonal entry of disc: cos 3 is not positive)` when the dof is known.
pub(crate) fn dof_note(dof: &Option<usize>, labels: &[String]) -> String {
    match dof {
        Some(d) => format!(
            " (the diagonal entry of {} is not positive)",
            dof_name(labels, 0, d)
        ),
        None => String::new(),
    }
}

/// Label `k` of `labels`, or `dof i` (1-based, as the tables count) for a 0-based `index`.
pub(crate) fn dof_name(labels: &[String], k: usize, index: &usize) -> String {
    labels
        .get(k)
        .cloned()
        .unwrap_or_else(|| format!("dof {}", index + 1))
}
