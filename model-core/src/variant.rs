//! Variants as differences: a TOML spec may start from a base file and state only what differs.
//!
//! ```toml
//! base = "heavy_vehicle.toml"      # relative to this file
//! name = "ShortPads"
//!
//! [[bodies]]                       # matched by `name`: only the fields given change
//! name = "outer"
//! length = "200 mm"
//! ```
//!
//! Merging, by [`merge`]:
//! - Top-level `name` and `doc` replace the base's; `[damping]` (and a body's `[bodies.pitch]`)
//!   merge field by field.
//! - `[[params]]` and `[[bodies]]` entries are matched by `name`.
//! - `[[linings]]` are matched by the fields of `disc` and `pad` that the entry gives (usually
//!   just `pad = "outer"`), `[[springs]]` by `a` and `b`. When only one entry joins those items,
//!   it is the one meant and a `span` (`at`) given is a change (`at = [0.1]` moves the spring);
//!   when several do, `span` (`at`) chooses one of them by its current value (a number matches
//!   whether written bare or with a unit) and stays as it is.
//! - An entry with `remove = true` (and only its matching fields) removes the one it matches;
//!   an entry with `add = true` is appended as written (a complete entry). Without either, an
//!   entry must match exactly one base entry: a missing body, a misspelled field or an
//!   ambiguous match is an error with a did-you-mean. A body's `kind` cannot change (remove
//!   and add it). An optional field the base gives cannot be unset: remove and re-add the entry.
//! - A base may itself have a base, up to [`MAX_BASE_DEPTH`] files deep; a cycle is an error
//!   naming the files.
//!
//! Why TOML `base` rather than serde-level defaults: the spec types deny unknown fields and
//! stay a plain IR; resolving at the document level lets the loader and `brake_model!` (which
//! reads the base file at compile time) share this one merge. [`load_spec`] is the whole
//! loading road: resolve bases, convert units ([`crate::units::normalize_units`]), read a
//! [`Spec`].

use crate::brake::shown;
use crate::spec::Spec;
use crate::suggest::did_you_mean;
use crate::units::{self, UnitProblem};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod merge;
pub use merge::merge;

/// Longest chain of `base` links followed (a file, its base, that base's base, ...).
pub const MAX_BASE_DEPTH: usize = 8;
/// Largest spec file read, in bytes (as the CLI's limit).
pub const MAX_FILE_BYTES: u64 = 10 * 1024 * 1024;

/// Why a variant could not be resolved.
#[derive(Debug, Error)]
pub enum VariantError {
    /// A file in the chain could not be read.
    #[error("cannot read {}: {source}", shown(path))]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file in the chain is not TOML.
    #[error("{} is not valid TOML:\n{message}", shown(path))]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// `base` is not a string.
    #[error("{}: `base` must be the name of a TOML file (a string)", shown(path))]
    BadBase {
        /// The file.
        path: PathBuf,
    },
    /// More than [`MAX_BASE_DEPTH`] bases.
    #[error("more than {MAX_BASE_DEPTH} bases: {chain}")]
    TooDeep {
        /// The files, each followed by its base.
        chain: String,
    },
    /// A file is its own (indirect) base.
    #[error("the bases form a cycle: {chain}")]
    Cycle {
        /// The files of the cycle, first and last the same.
        chain: String,
    },
    /// Overrides that name missing entries or fields, or are malformed.
    #[error("{} does not apply to its base:\n  {}", shown(path), problems.join("\n  "))]
    Override {
        /// The variant file.
        path: PathBuf,
        /// Every problem, each starting with where it is.
        problems: Vec<String>,
    },
}

/// A resolved spec document and the files it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The merged document, without `base`.
    pub value: toml::Value,
    /// The file itself, then its base, that base's base, ...: every file the result depends on.
    pub files: Vec<PathBuf>,
}

/// Reads a spec document and merges it onto its bases, if any.
pub fn resolve_base(path: &Path) -> Result<toml::Value, VariantError> {
    resolve(path).map(|r| r.value)
}

/// [`resolve_base`], also listing the files read (for rebuild tracking in `brake_model!`).
pub fn resolve(path: &Path) -> Result<Resolved, VariantError> {
    let mut chain: Vec<(PathBuf, PathBuf, toml::Table)> = Vec::new();
    let mut next = Some(path.to_path_buf());
    while let Some(p) = next.take() {
        let io = |source| VariantError::Io {
            path: p.clone(),
            source,
        };
        let canon = std::fs::canonicalize(&p).map_err(io)?;
        let names = |from: usize| {
            let mut names: Vec<String> = chain[from..].iter().map(|c| shown(&c.1)).collect();
            names.push(shown(&p));
            names.join(" -> ")
        };
        if let Some(i) = chain.iter().position(|c| c.0 == canon) {
            return Err(VariantError::Cycle { chain: names(i) });
        }
        if chain.len() > MAX_BASE_DEPTH {
            return Err(VariantError::TooDeep { chain: names(0) });
        }
        let text = read_limited(&p)?;
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| VariantError::Parse {
            path: p.clone(),
            message: crate::brake::reader::toml_message(&text, &e),
        })?;
        match table.remove("base") {
            None => {}
            Some(toml::Value::String(b)) => {
                next = Some(p.parent().unwrap_or(Path::new("")).join(b));
            }
            Some(_) => return Err(VariantError::BadBase { path: p }),
        }
        chain.push((canon, p, table));
    }
    let files = chain.iter().map(|c| c.1.clone()).collect();
    let mut acc = match chain.pop() {
        Some((_, _, root)) => root,
        None => toml::Table::new(),
    };
    while let Some((_, p, over)) = chain.pop() {
        merge(&mut acc, over).map_err(|problems| VariantError::Override { path: p, problems })?;
    }
    Ok(Resolved {
        value: toml::Value::Table(acc),
        files,
    })
}

/// Reads a file of at most [`MAX_FILE_BYTES`] by the one reader (a FIFO, a device or a
/// directory is refused before it is opened; the file joins the input set).
fn read_limited(path: &Path) -> Result<String, VariantError> {
    use crate::brake::reader::{read_text, ReadError};
    read_text(path, MAX_FILE_BYTES).map_err(|e| VariantError::Io {
        path: path.to_path_buf(),
        source: match e {
            ReadError::Io(io) => io,
            other => std::io::Error::other(other.to_string()),
        },
    })
}

/// Why a spec file could not be loaded.
#[derive(Debug, Error)]
pub enum LoadError {
    /// Its bases could not be resolved.
    #[error(transparent)]
    Variant(#[from] VariantError),
    /// Quantities with wrong or unknown units.
    #[error("{} has unit errors:\n  {}", shown(path), problems.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  "))]
    Units {
        /// The file.
        path: PathBuf,
        /// Every problem with its field path.
        problems: Vec<UnitProblem>,
    },
    /// The merged, converted document is not a spec.
    #[error("{} is not a valid brake spec:\n{message}", shown(path))]
    Spec {
        /// The file.
        path: PathBuf,
        /// The reader's message.
        message: String,
    },
}

/// Loads a spec file: bases merged, units converted to SI, then read as a [`Spec`].
pub fn load_spec(path: &Path) -> Result<Spec, LoadError> {
    let invalid = |e: toml::de::Error| LoadError::Spec {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    };
    let resolved = resolve(path)?;
    let mut value = resolved.value;
    let plain = resolved.files.len() == 1;
    let before = plain.then(|| value.clone());
    units::normalize_units(&mut value).map_err(|problems| LoadError::Units {
        path: path.to_path_buf(),
        problems,
    })?;
    if before.as_ref() == Some(&value) {
        // Nothing merged or converted: read the text itself so errors keep line and column.
        return toml::from_str(&read_limited(path)?).map_err(invalid);
    }
    value.try_into().map_err(invalid)
}

/// The TOML text a spec reader should read for the file at `path` whose text is `text`: the
/// text itself when it has no `base` and no unit strings (so messages keep its lines), else the
/// merged document with every quantity in SI. Text that is not TOML comes back as it is, for
/// the reader to report.
pub fn prepare_text(path: &Path, text: &str) -> Result<String, LoadError> {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return Ok(text.to_string());
    };
    let mut value = if table.contains_key("base") {
        resolve(path)?.value
    } else {
        toml::Value::Table(table.clone())
    };
    units::normalize_units(&mut value).map_err(|problems| LoadError::Units {
        path: path.to_path_buf(),
        problems,
    })?;
    if value == toml::Value::Table(table) {
        return Ok(text.to_string());
    }
    toml::to_string(&value).map_err(|e| LoadError::Spec {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A merged spec document with its units normalised to SI, read as a [`Spec`].
fn normalized_spec(mut value: toml::Value) -> Result<Spec, String> {
    units::normalize_units(&mut value).map_err(|p| {
        p.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")
    })?;
    value.try_into().map_err(|e: toml::de::Error| e.to_string())
}

/// Reads a spec from TOML text (no `base`: it has no file to be relative to), units converted.
pub fn spec_from_str(text: &str) -> Result<Spec, String> {
    let value: toml::Value = toml::Value::Table(toml::from_str(text).map_err(|e| e.to_string())?);
    if value.get("base").is_some() {
        return Err("`base` needs a file: load the spec from its path".into());
    }
    normalized_spec(value)
}

/// Reads a spec from in-memory TOML: `text`, whose `base` (if any) names one of `files`
/// (`(name, text)` pairs, the name as `base` writes it), which may name another, up to
/// [`MAX_BASE_DEPTH`] deep; merged as [`resolve`] does, units converted. For specs compiled into
/// a binary (`include_str!`), which have no directory to resolve a base in.
pub fn spec_from_texts(text: &str, files: &[(&str, &str)]) -> Result<Spec, String> {
    let mut chain: Vec<toml::Table> = Vec::new();
    let mut names: Vec<&str> = vec!["<text>"];
    let mut next = Some(text);
    while let Some(t) = next.take() {
        if chain.len() > MAX_BASE_DEPTH {
            return Err(format!(
                "more than {MAX_BASE_DEPTH} bases: {}",
                names.join(" -> ")
            ));
        }
        let mut table: toml::Table = toml::from_str(t).map_err(|e| {
            format!(
                "{} is not valid TOML: {e}",
                names.last().unwrap_or(&"<text>")
            )
        })?;
        match table.remove("base") {
            None => {}
            Some(toml::Value::String(b)) => {
                let Some((name, body)) = files.iter().find(|(n, _)| *n == b) else {
                    let known: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "base {b:?} is not one of the given texts{}",
                        did_you_mean(&b, &known)
                    ));
                };
                names.push(name);
                next = Some(body);
            }
            Some(_) => return Err("`base` must be the name of a TOML text (a string)".into()),
        }
        chain.push(table);
    }
    let mut acc = chain.pop().unwrap_or_default();
    while let Some(over) = chain.pop() {
        merge(&mut acc, over).map_err(|p| p.join("\n"))?;
    }
    normalized_spec(toml::Value::Table(acc))
}

#[cfg(test)]
mod tests;
