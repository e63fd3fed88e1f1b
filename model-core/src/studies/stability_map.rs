//! Stability map: the largest growth rate on a grid of two runtime coefficients.

use super::{admit, coefficient_name, par_each, point_values, put, Control, StudyError};
use crate::coefficient::Slot;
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
    /// Progress (ticked as cells are solved), the stop flag and the thread count.
    pub control: Control,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            parallel: true,
            control: Control::default(),
        }
    }
}

/// Solves every grid point (in parallel, each worker on its own model clone; the result does
/// not depend on the thread count) and keeps the most unstable mode of each.
///
/// ```
/// use model_core::{brakes, Model, RuntimeModel};
/// use model_core::studies::stability_map;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let (mu, n0) = (brake.slot("mu").unwrap(), brake.slot("n0").unwrap());
/// let map = stability_map(&brake, mu, &[0.0, 0.35], n0, &[1e5, 2e5]).unwrap();
/// assert_eq!(map.unstable[0], 0); // no friction, no squeal
/// assert!(map.growth(1, 0) > 0.0);
/// ```
pub fn stability_map<M: Model + Clone>(
    model: &M,
    a: Slot,
    a_values: &[f64],
    b: Slot,
    b_values: &[f64],
) -> Result<StabilityMap, StudyError> {
    stability_map_with(model, a, a_values, b, b_values, &MapOptions::default())
}

/// [`stability_map`] with options (serial solving, a progress callback). Every value of both
/// axes is checked against its coefficient's rule once, before any solve; memory is the result
/// (three numbers per cell) plus one model per worker.
pub fn stability_map_with<M: Model + Clone>(
    model: &M,
    a_slot: Slot,
    a_values: &[f64],
    b_slot: Slot,
    b_values: &[f64],
    options: &MapOptions,
) -> Result<StabilityMap, StudyError> {
    let (a, b) = (
        coefficient_name(model, a_slot)?,
        coefficient_name(model, b_slot)?,
    );
    if a_slot == b_slot {
        return Err(StudyError::Invalid(format!(
            "a stability map needs two different coefficients (both are `{a}`)"
        )));
    }
    if a_values.is_empty() || b_values.is_empty() {
        return Err(StudyError::Invalid(
            "a stability map needs at least one value of each coefficient".into(),
        ));
    }
    let mut ranges = Vec::with_capacity(2);
    for (slot, name, values) in [(a_slot, &a, a_values), (b_slot, &b, b_values)] {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(StudyError::Invalid(format!(
                "stability map: `{name}` = {v} is not finite"
            )));
        }
        ranges.push(admit(model, slot, values)?);
    }
    let (a_range, b_range) = (ranges[0], ranges[1]);
    let nb = b_values.len();
    let cell = |m: &mut M, k: usize| -> Result<Cell, StudyError> {
        options.control.check()?;
        put(m, &a_range, a_values[k / nb])?;
        put(m, &b_range, b_values[k % nb])?;
        let s = point_values(m)?;
        options.control.tick(1);
        let top = s
            .iter()
            .copied()
            .max_by(|p, q| p.re.total_cmp(&q.re))
            .unwrap_or_default();
        let count = s.iter().filter(|&&z| is_unstable(z)).count();
        Ok((top.re, frequency_hz(top), count))
    };
    let cells = a_values.len() * nb;
    let solved: Vec<Cell> = options.control.install(|| {
        if options.parallel {
            par_each(model, cells, cell)
        } else {
            let mut m = model.clone();
            (0..cells).map(|k| cell(&mut m, k)).collect()
        }
    })?;
    Ok(StabilityMap {
        a,
        b,
        a_values: a_values.to_vec(),
        b_values: b_values.to_vec(),
        max_growth: solved.iter().map(|c| c.0).collect(),
        frequency_hz: solved.iter().map(|c| c.1).collect(),
        unstable: solved.iter().map(|c| c.2).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coefficient::validations;

    /// Each value of each axis is checked once, not once per cell (serial: the checks run on
    /// this thread, which the per-thread counter sees alone).
    #[test]
    fn a_map_checks_each_axis_value_once() {
        let brake = crate::RuntimeModel::new(&crate::brakes::calibrated()).unwrap();
        let (mu, n0) = (brake.slot("mu").unwrap(), brake.slot("n0").unwrap());
        let options = MapOptions {
            parallel: false,
            ..MapOptions::default()
        };
        let before = validations();
        let map =
            stability_map_with(&brake, mu, &[0.0, 0.2, 0.35], n0, &[1e5, 2e5], &options).unwrap();
        assert_eq!(validations() - before, 5);
        assert_eq!(map.max_growth.len(), 6);
        let e = stability_map_with(&brake, mu, &[0.1], n0, &[-1.0], &options).unwrap_err();
        assert!(
            e.to_string().contains("n0") && e.to_string().contains("-1"),
            "{e}"
        );
    }
}
