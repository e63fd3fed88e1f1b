//! The JSON views shared by the commands: a complex number, the analysis report (field by field
//! in the README), and the CSV of records. A mode is not declared here: its JSON is the
//! serialised `model_core::modes::ComplexMode` (model-core's `serde` feature), its CSV a
//! selection of those keys ([`csv_of`]).

use super::error::CliError;
use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::Modes;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// Version of the document layout; bumped when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

/// The whole document: the model summary and every mode.
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    /// Layout version, [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What was analysed.
    pub model: ModelSummary,
    /// Every mode, by increasing frequency (the mode record's own keys).
    pub modes: &'a Modes,
    /// The sparse road that found the modes (absent for the dense solve).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<&'a super::solver::SolverSummary>,
}

/// What was analysed and a digest of the result.
#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// The spec's name.
    pub name: String,
    /// `calibrated`, `appendix-b` or the spec file's path.
    pub source: String,
    /// Number of degrees of freedom (= number of modes).
    pub dofs: usize,
    /// Friction coefficient when all linings share one, else `null`.
    pub mu: Option<f64>,
    /// Moment form: `paper`, `consistent`, `mixed` or `none`.
    pub form: String,
    /// Every named parameter with its value.
    pub params: BTreeMap<String, f64>,
    /// The SI unit of each entry of `params` (`-` for a dimensionless one), `null` when the
    /// fields a parameter sets disagree or are unknown (a matrix model's parts).
    pub params_units: BTreeMap<String, Option<String>>,
    /// Number of unstable modes.
    pub unstable_count: usize,
    /// Number of modes whose growth rate the error bound cannot sign.
    pub unresolved_count: usize,
    /// Largest relative residual of any mode.
    pub max_residual: f64,
    /// The growth-rate thresholds above which a mode counts as unstable.
    pub unstable_threshold: Thresholds,
}

/// A mode is unstable when `Re s > growth_rate` and `Re s > relative * |s|`.
#[derive(Debug, Serialize)]
pub struct Thresholds {
    /// Absolute threshold on `Re s`, 1/s.
    pub growth_rate: f64,
    /// Threshold on `Re s / |s|`.
    pub relative: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            growth_rate: UNSTABLE_GROWTH,
            relative: UNSTABLE_RELATIVE,
        }
    }
}

/// A complex number.
#[derive(Debug, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The CSV of `records`: a header of `keys`, then per record the values of those keys of its
/// serialised form (the record's own declaration, e.g. `model_core::modes::ComplexMode`'s), an
/// empty cell for `null`. The cells are the bytes the `csv` crate writes for the same numbers.
pub fn csv_of<'a, T: Serialize + 'a>(
    records: impl IntoIterator<Item = &'a T>,
    keys: &[&str],
) -> Result<String, CliError> {
    let failure = |e: &dyn std::fmt::Display| CliError::failure(format!("writing CSV: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(keys).map_err(|e| failure(&e))?;
    for r in records {
        let value = serde_json::to_value(r).map_err(|e| failure(&e))?;
        let cells = keys.iter().map(|k| match value.get(k) {
            None | Some(serde_json::Value::Null) => String::new(),
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(v) => v.to_string(),
        });
        w.write_record(cells).map_err(|e| failure(&e))?;
    }
    let bytes = w.into_inner().map_err(|e| failure(&e))?;
    String::from_utf8(bytes).map_err(|e| failure(&e))
}

/// A JSON array serialised from an iterator made when it is written: a long array of a view
/// (a sweep's tracks) is never held in memory, and writes the same bytes as a `Vec` of its items.
pub struct Lazy<F>(pub F);

impl<F, I> Serialize for Lazy<F>
where
    F: Fn() -> I,
    I: IntoIterator,
    I::Item: Serialize,
{
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq((self.0)())
    }
}
