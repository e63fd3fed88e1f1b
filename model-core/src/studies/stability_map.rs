//! Stability map: the largest growth rate on a grid of two runtime coefficients.

use super::sweep::{tick, Progress};
use super::{par_each, point_values, StudyError};
use crate::model::Model;
use crate::modes::classify::{frequency_hz, is_unstable};

/// The result of [`stability_map`]; cell `(i, j)` is `a = a_values[i]`, `b = b_values[j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityMap {
    /// First coefficient's name.
    pub a: String,
    /// Second coefficient's name.
    pub b: String,
    /// Values of the first coefficient (rows).
    pub a_values: Vec<f64>,
    /// Values of the second coefficient (columns).
    pub b_values: Vec<f64>,
    /// Largest `Re s` of any mode, 1/s, row-major (`i * b_values.len() + j`).
    pub max_growth: Vec<f64>,
    /// Frequency of that mode, Hz.
    pub frequency_hz: Vec<f64>,
    /// Number of unstable modes.
    pub unstable: Vec<usize>,
}

impl StabilityMap {
    /// Largest growth rate at `(i, j)`.
    pub fn growth(&self, i: usize, j: usize) -> f64 {
        self.max_growth[i * self.b_values.len() + j]
    }
}

/// One solved cell: the largest `Re s`, its frequency (Hz) and the number of unstable modes.
type Cell = (f64, f64, usize);

/// How a stability map is solved.
#[derive(Clone, Debug, PartialEq)]
pub struct MapOptions {
    /// Solve the cells in parallel (rayon's current pool).
    pub parallel: bool,
    /// Called as cells are solved (with the number just finished).
    pub progress: Option<Progress>,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            parallel: true,
            progress: None,
        }
    }
}

/// Solves every grid point (in parallel, each worker on its own model clone; the result does
/// not depend on the thread count) and keeps the most unstable mode of each.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::stability_map;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let map = stability_map(&brake, "mu", &[0.0, 0.35], "n0", &[1e5, 2e5]).unwrap();
/// assert_eq!(map.unstable[0], 0); // no friction, no squeal
/// assert!(map.growth(1, 0) > 0.0);
/// ```
pub fn stability_map<M: Model + Clone>(
    model: &M,
    a: &str,
    a_values: &[f64],
    b: &str,
    b_values: &[f64],
) -> Result<StabilityMap, StudyError> {
    stability_map_with(model, a, a_values, b, b_values, &MapOptions::default())
}

/// [`stability_map`] with options (serial solving, a progress callback). Every value of both
/// axes is checked with the model's `set_coefficient` before any solve; memory is the result
/// (three numbers per cell) plus one model per worker.
pub fn stability_map_with<M: Model + Clone>(
    model: &M,
    a: &str,
    a_values: &[f64],
    b: &str,
    b_values: &[f64],
    options: &MapOptions,
) -> Result<StabilityMap, StudyError> {
    if a == b {
        return Err(StudyError::Invalid(format!(
            "a stability map needs two different coefficients (both are `{a}`)"
        )));
    }
    if a_values.is_empty() || b_values.is_empty() {
        return Err(StudyError::Invalid(
            "a stability map needs at least one value of each coefficient".into(),
        ));
    }
    let mut probe = model.clone();
    for (name, values) in [(a, a_values), (b, b_values)] {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(StudyError::Invalid(format!(
                "stability map: `{name}` = {v} is not finite"
            )));
        }
        for &v in values {
            probe.set_coefficient(name, v)?;
        }
    }
    let nb = b_values.len();
    let cell = |m: &mut M, k: usize| -> Result<Cell, StudyError> {
        m.set_coefficient(a, a_values[k / nb])?;
        m.set_coefficient(b, b_values[k % nb])?;
        let s = point_values(m)?;
        tick(&options.progress, 1);
        let top = s
            .iter()
            .copied()
            .max_by(|p, q| p.re.total_cmp(&q.re))
            .unwrap_or_default();
        let count = s.iter().filter(|&&z| is_unstable(z)).count();
        Ok((top.re, frequency_hz(top), count))
    };
    let cells = a_values.len() * nb;
    let solved: Vec<Cell> = if options.parallel {
        par_each(model, cells, cell)?
    } else {
        let mut m = model.clone();
        (0..cells)
            .map(|k| cell(&mut m, k))
            .collect::<Result<_, _>>()?
    };
    Ok(StabilityMap {
        a: a.to_string(),
        b: b.to_string(),
        a_values: a_values.to_vec(),
        b_values: b_values.to_vec(),
        max_growth: solved.iter().map(|c| c.0).collect(),
        frequency_hz: solved.iter().map(|c| c.1).collect(),
        unstable: solved.iter().map(|c| c.2).collect(),
    })
}
