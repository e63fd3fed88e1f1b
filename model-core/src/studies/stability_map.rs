//! Stability map: the largest growth rate on a grid of two runtime coefficients.

use super::StudyError;
use crate::model::Model;
use crate::modes::classify::{frequency_hz, is_unstable};
use crate::modes::fast;
use rayon::prelude::*;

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
    let mut probe = model.clone();
    probe.set_coefficient(a, model_value(model, a))?;
    probe.set_coefficient(b, model_value(model, b))?;
    let cells: Vec<(f64, f64)> = a_values
        .iter()
        .flat_map(|&x| b_values.iter().map(move |&y| (x, y)))
        .collect();
    let solved: Vec<(f64, f64, usize)> = cells
        .par_iter()
        .map_init(
            || model.clone(),
            |m, &(x, y)| -> Result<(f64, f64, usize), StudyError> {
                m.set_coefficient(a, x)?;
                m.set_coefficient(b, y)?;
                let s = fast::eigenvalues(&m.mass(), &m.stiffness())?;
                let top = s
                    .iter()
                    .copied()
                    .max_by(|p, q| p.re.total_cmp(&q.re))
                    .unwrap_or_default();
                let count = s.iter().filter(|&&z| is_unstable(z)).count();
                Ok((top.re, frequency_hz(top), count))
            },
        )
        .collect::<Result<_, _>>()?;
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

fn model_value<M: Model>(model: &M, name: &str) -> f64 {
    model
        .coefficients()
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.value)
        .unwrap_or(0.0)
}
