//! Why a brake could not be opened: every variant is bad input (a file, its contents or an
//! override), named as the user gave it.

use super::reader::{shown, ReadError};
use super::MAX_PROBLEMS;
use crate::check::Problems;
use crate::matrix_model::MatrixModelError;
use std::path::PathBuf;

/// An override of the brake as opened ([`super::Overrides`]), for naming it in an error.
#[derive(Clone, Debug, PartialEq)]
pub enum Override {
    /// The friction coefficient of every lining (or a matrix model's `mu`), with its value.
    Mu(f64),
    /// The moment form of every lining.
    Form,
    /// One `NAME=VALUE` setting, as written.
    Set(String),
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Override::Mu(mu) => write!(f, "mu = {mu}"),
            Override::Form => f.write_str("form"),
            Override::Set(text) => f.write_str(text),
        }
    }
}

/// Why a brake could not be opened.
#[derive(Debug)]
pub enum LoadError {
    /// A file could not be read (missing, not a regular file, too large, not text).
    Read {
        /// What the file is (`spec file`).
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// Why.
        error: ReadError,
    },
    /// A variant's bases or unit strings could not be resolved.
    Variant(crate::variant::LoadError),
    /// The TOML does not describe a brake: every problem, each with its field path.
    Invalid {
        /// The spec file.
        path: PathBuf,
        /// Every problem found.
        problems: Vec<String>,
    },
    /// The spec reads but breaks a rule of the model (checking stage).
    Checked {
        /// The source's label.
        source: String,
        /// What validation found.
        problems: Problems,
    },
    /// The matrices could not be read.
    Matrices(MatrixModelError),
    /// A spec was asked of a brake given as matrices.
    NoSpec {
        /// The manifest's label.
        source: String,
    },
    /// An override does not apply.
    Override {
        /// The source's label, when the message needs it.
        source: Option<String>,
        /// Which override.
        what: Override,
        /// Why it does not apply.
        message: String,
    },
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Read { what, path, error } => read_message(f, what, path, error),
            LoadError::Variant(e) => write!(f, "{e}"),
            LoadError::Invalid { path, problems } => {
                // A machine-made file can hold thousands of problems: the first ones show the
                // pattern.
                let shown_count = problems.len().min(MAX_PROBLEMS);
                let mut text = problems[..shown_count].join("\n  ");
                if problems.len() > shown_count {
                    text.push_str(&format!(
                        "\n  ... and {} more",
                        problems.len() - shown_count
                    ));
                }
                write!(f, "{} is not a valid brake spec:\n  {text}", shown(path))
            }
            LoadError::Checked { source, problems } => {
                write!(f, "{source}: {}", problems.to_string().trim_end())
            }
            LoadError::Matrices(e) => write!(f, "{e}"),
            LoadError::NoSpec { source } => {
                write!(f, "{source}: a brake given as matrices has no spec")
            }
            LoadError::Override {
                source: Some(source),
                what,
                message,
            } => write!(f, "{source}: {what}: {message}"),
            LoadError::Override {
                source: None,
                what,
                message,
            } => write!(f, "{what}: {message}"),
        }
    }
}

/// The message of a file that could not be read.
fn read_message(
    f: &mut std::fmt::Formatter<'_>,
    what: &str,
    path: &std::path::Path,
    error: &ReadError,
) -> std::fmt::Result {
    let path = shown(path);
    match error {
        ReadError::TooLarge { size, limit } => {
            write!(f, "{what} {path} is {size} bytes; the limit is {limit}")
        }
        other => write!(f, "cannot read {what} {path}: {other}"),
    }
}

impl std::error::Error for LoadError {}
