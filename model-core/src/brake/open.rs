//! Opening a brake: where it comes from ([`Source`]), reading its spec, and the opened
//! [`Brake`].

use super::{parse_spec, reader, shown, LoadError, Override, Overrides};
use crate::assembly::RuntimeModel;
use crate::brakes;
use crate::matrix_model::MatrixModel;
use crate::spec::Spec;
use std::path::{Path, PathBuf};

/// Largest spec file read, bytes (the example spec is about 2 kB).
pub const MAX_SPEC_BYTES: u64 = 10 * 1024 * 1024;

/// A built-in brake (docs/model.md, parameter sets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuiltIn {
    /// The paper's brake with EI1 fitted to the paper's Table 1 (reproduces its squeal).
    Calibrated,
    /// The paper's brake with Appendix B's values as printed.
    AppendixB,
}

impl BuiltIn {
    /// The name users type (`calibrated`, `appendix-b`).
    pub fn name(self) -> &'static str {
        match self {
            BuiltIn::Calibrated => "calibrated",
            BuiltIn::AppendixB => "appendix-b",
        }
    }

    /// The spec of this brake.
    pub fn spec(self) -> Spec {
        match self {
            BuiltIn::Calibrated => brakes::calibrated(),
            BuiltIn::AppendixB => brakes::appendix_b(),
        }
    }
}

/// Where a brake comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A built-in parameter set.
    BuiltIn(BuiltIn),
    /// A TOML spec file (it may name a `base` and use unit strings).
    SpecFile(PathBuf),
    /// A TOML spec as text; `label` names it in messages. A `base` is relative to the current
    /// directory.
    SpecText {
        /// The TOML text.
        text: String,
        /// What messages call it (`<stdin>`, a cell name).
        label: String,
    },
    /// A TOML manifest of Matrix Market files.
    Matrices(PathBuf),
}

impl Source {
    /// How messages and report titles name it: the built-in's name or the path.
    pub fn label(&self) -> String {
        match self {
            Source::BuiltIn(b) => b.name().to_string(),
            Source::SpecFile(p) | Source::Matrices(p) => shown(p),
            Source::SpecText { label, .. } => reader::escape_controls(label),
        }
    }

    /// The spec of a beam brake with `overrides` applied, neither checked nor assembled; an
    /// error for a brake given as matrices.
    pub fn declare(&self, overrides: &Overrides) -> Result<Spec, LoadError> {
        let source = self.label();
        let mut spec = match self {
            Source::Matrices(_) => return Err(LoadError::NoSpec { source }),
            Source::BuiltIn(b) => b.spec(),
            Source::SpecFile(path) => read_spec(path)?,
            Source::SpecText { text, label } => spec_from_text(Path::new(label), text)?,
        };
        overrides.apply_to_spec(&mut spec, &source)?;
        Ok(spec)
    }
}

/// Reads and parses a TOML spec file (bases merged, units converted), reporting every problem
/// with its field path.
pub fn read_spec(path: &Path) -> Result<Spec, LoadError> {
    let text = reader::read_text(path, MAX_SPEC_BYTES).map_err(|error| LoadError::Read {
        what: "spec file",
        path: path.to_path_buf(),
        error,
    })?;
    spec_from_text(path, &text)
}

/// A spec from the text of the file at `path` (the path resolves its `base` and names it).
fn spec_from_text(path: &Path, text: &str) -> Result<Spec, LoadError> {
    // `base = "file.toml"` merged and unit strings (`"250 mm"`) converted to SI first.
    let text = crate::variant::prepare_text(path, text).map_err(LoadError::Variant)?;
    parse_spec(&text).map_err(|problems| LoadError::Invalid {
        path: path.to_path_buf(),
        problems,
    })
}

/// Which model a brake is.
#[derive(Clone, Debug)]
pub(super) enum Inner {
    /// Given as a spec, assembled at run time (boxed, as the other: both are large).
    Spec(Box<RuntimeModel>),
    /// Given as matrices.
    Matrices(Box<MatrixModel>),
}

/// An opened brake: its model and where it came from. It is a [`crate::Model`] by delegation.
#[derive(Clone, Debug)]
pub struct Brake {
    /// The model's name.
    name: String,
    /// The spec as opened (overrides applied); `None` for matrices.
    spec: Option<Spec>,
    /// How messages name the source ([`Source::label`]).
    source: String,
    /// The model.
    pub(super) inner: Inner,
}

impl Brake {
    /// Opens a brake without overrides.
    pub fn open(source: Source) -> Result<Brake, LoadError> {
        Brake::open_with(source, &Overrides::default())
    }

    /// Opens a brake: reads it, applies `overrides`, checks and assembles it.
    pub fn open_with(source: Source, overrides: &Overrides) -> Result<Brake, LoadError> {
        if let Source::Matrices(path) = &source {
            return open_matrices(path, overrides);
        }
        let spec = source.declare(overrides)?;
        let label = source.label();
        let model = RuntimeModel::new(&spec).map_err(|problems| LoadError::Checked {
            source: label.clone(),
            problems,
        })?;
        Ok(Brake {
            name: spec.name.clone(),
            spec: Some(spec),
            source: label,
            inner: Inner::Spec(Box::new(model)),
        })
    }

    /// A brake from a model already in memory, named `source` in messages.
    pub fn from_matrices(model: MatrixModel, source: impl Into<String>) -> Brake {
        Brake {
            name: model.name().to_string(),
            spec: None,
            source: source.into(),
            inner: Inner::Matrices(Box::new(model)),
        }
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The spec as opened, overrides applied (later coefficient changes are in
    /// [`crate::Model::spec`]); `None` for a brake given as matrices.
    pub fn declared(&self) -> Option<&Spec> {
        self.spec.as_ref()
    }

    /// `calibrated`, `appendix-b`, or the spec file's or manifest's path (control characters
    /// escaped).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// `name (source)`, the title of every report.
    pub fn title(&self) -> String {
        format!("{} ({})", self.name, self.source)
    }

    /// The runtime model of a brake given as a spec.
    pub fn runtime(&self) -> Option<&RuntimeModel> {
        match &self.inner {
            Inner::Spec(m) => Some(m),
            Inner::Matrices(_) => None,
        }
    }

    /// The matrix model of a brake given as matrices.
    pub fn matrices(&self) -> Option<&MatrixModel> {
        match &self.inner {
            Inner::Spec(_) => None,
            Inner::Matrices(m) => Some(m.as_ref()),
        }
    }
}

/// Reads a brake given as matrices; `mu` sets its coefficient `mu`, a moment form is refused,
/// then the settings.
fn open_matrices(path: &Path, overrides: &Overrides) -> Result<Brake, LoadError> {
    let source = shown(path);
    if overrides.form.is_some() {
        return Err(LoadError::Override {
            source: None,
            what: Override::Form,
            message: format!(
                "{source} is given as matrices; the moment form is part of a beam model"
            ),
        });
    }
    let model = MatrixModel::load(path).map_err(LoadError::Matrices)?;
    let mut brake = Brake::from_matrices(model, source);
    overrides.apply_to_model(&mut brake)?;
    Ok(brake)
}
