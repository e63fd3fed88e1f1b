//! The JSON views shared by the commands: a mode (`squeal analyze --json`, `mechanisms --json`),
//! a complex number, the analysis report (field by field in the README).

use model_core::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::{wave_name, ComplexMode, Modes};
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// Version of the document layout; bumped when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

/// The whole document: the model summary and every mode.
#[derive(Debug, Serialize)]
pub struct Report {
    /// Layout version, [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What was analysed.
    pub model: ModelSummary,
    /// Every mode, by increasing frequency.
    pub modes: Vec<ModeJson>,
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

/// One mode.
#[derive(Debug, Serialize)]
pub struct ModeJson {
    /// 1-based position in frequency order (the `#` column of the table).
    pub index: usize,
    /// Eigenvalue `s = sigma + i omega`, 1/s.
    pub s: Complex,
    /// `Im s / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// `Re s`, 1/s; positive grows.
    pub growth_rate: f64,
    /// `-Re s / |s|`; negative for a growing mode.
    pub damping_ratio: f64,
    /// Whether the mode squeals.
    pub unstable: bool,
    /// Dominant disc nodal-diameter count, `null` when the mode does not move the disc.
    pub nodal_diameters: Option<usize>,
    /// Travelling direction `D` of that disc wave, -1 ..= +1.
    pub direction: Option<f64>,
    /// `forward`, `backward` or `standing` (|D| <= 0.5).
    pub wave: Option<&'static str>,
    /// Share of the disc's modal amplitude in the dominant nodal-diameter count, 0 ..= 1.
    pub disc_share: Option<f64>,
    /// Relative residual `||K q + s^2 M q|| / (||K|| ||q||)`.
    pub residual: f64,
}

impl ModeJson {
    /// The JSON view of mode number `index` (1-based).
    pub fn new(index: usize, m: &ComplexMode) -> ModeJson {
        ModeJson {
            index,
            s: Complex {
                re: m.s.re,
                im: m.s.im,
            },
            frequency_hz: m.frequency_hz,
            growth_rate: m.growth_rate,
            damping_ratio: m.damping_ratio,
            unstable: m.unstable,
            nodal_diameters: m.nodal_diameters(),
            direction: m.direction(),
            wave: m.direction().map(wave_name),
            disc_share: m.wave.map(|w| w.share),
            residual: m.residual,
        }
    }
}

/// Every mode of `modes` in JSON form.
pub fn modes_json(modes: &Modes) -> Vec<ModeJson> {
    modes
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| ModeJson::new(i + 1, m))
        .collect()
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
