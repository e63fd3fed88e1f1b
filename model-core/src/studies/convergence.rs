//! Convergence over test-function counts (paper section 2.4, Figs. 4 and 5): the model is
//! rebuilt at run time ([`RuntimeModel`]) with the chosen bodies' counts set to each value, and
//! every mode of a reference solution is followed across the counts.
//!
//! Modes are followed by their disc wave: at each count, a reference mode takes the nearest `s`
//! among the modes with the same dominant nodal-diameter count (any mode when it has no disc
//! wave or none matches).

use super::{Control, StudyError};
use crate::assembly::RuntimeModel;
use crate::model::Model;
use crate::modes::{complex_modes, ComplexMode};
use num_complex::Complex64;
use rayon::prelude::*;

/// The modes at one count.
#[derive(Clone, Debug)]
pub struct ConvergencePoint {
    /// Test functions given to each varied body.
    pub count: usize,
    /// Degrees of freedom of the model.
    pub ndof: usize,
    /// Every mode, by frequency.
    pub modes: Vec<ComplexMode>,
}

/// The result of [`convergence`].
#[derive(Clone, Debug)]
pub struct Convergence {
    /// The bodies whose counts were varied.
    pub bodies: Vec<String>,
    /// One point per count, in the order given.
    pub points: Vec<ConvergencePoint>,
    /// Index of the reference point (the largest count).
    pub reference: usize,
    /// Per reference mode (rows, the reference point's order), its `s` at each point.
    pub paths: Vec<Vec<Complex64>>,
}

impl Convergence {
    /// The reference mode nearest `hz` (unstable ones only when `unstable`).
    pub fn mode_near(&self, hz: f64, unstable: bool) -> Option<usize> {
        let modes = &self.points[self.reference].modes;
        (0..modes.len())
            .filter(|&i| !unstable || modes[i].unstable)
            .min_by(|&a, &b| {
                (modes[a].frequency_hz - hz)
                    .abs()
                    .total_cmp(&(modes[b].frequency_hz - hz).abs())
            })
    }

    /// Frequencies (Hz) of reference mode `mode` at each count.
    pub fn frequencies_hz(&self, mode: usize) -> Vec<f64> {
        self.paths[mode]
            .iter()
            .map(|s| s.im / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Growth rates (1/s) of reference mode `mode` at each count.
    pub fn growth_rates(&self, mode: usize) -> Vec<f64> {
        self.paths[mode].iter().map(|s| s.re).collect()
    }

    /// Relative frequency change of `mode` from count index `from` to count index `to`.
    pub fn relative_change(&self, mode: usize, from: usize, to: usize) -> f64 {
        let f = self.frequencies_hz(mode);
        (f[to] - f[from]).abs() / f[to].abs()
    }
}

/// Solves `model` with the test-function count of every body in `bodies` set to each of
/// `counts` (the coefficients keep their current values; counts solved in parallel).
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::convergence;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let disc = convergence(&brake, &["disc"], &[16, 20]).unwrap();
/// let m = disc.mode_near(11_250.0, true).unwrap();
/// assert!(disc.relative_change(m, 0, 1) < 0.01);
/// ```
pub fn convergence<M: Model>(
    model: &M,
    bodies: &[&str],
    counts: &[usize],
) -> Result<Convergence, StudyError> {
    convergence_with(model, bodies, counts, &Control::default())
}

/// [`convergence`] with a [`Control`]: ticked once per count solved, stopped before the next
/// count, on the thread pool it asks for.
pub fn convergence_with<M: Model>(
    model: &M,
    bodies: &[&str],
    counts: &[usize],
    control: &Control,
) -> Result<Convergence, StudyError> {
    if counts.is_empty() || bodies.is_empty() {
        return Err(StudyError::Invalid(
            "a convergence study needs bodies and counts".into(),
        ));
    }
    let base = model.spec().ok_or_else(|| {
        StudyError::Invalid(
            "a convergence study rebuilds the brake with other test-function counts; this model is given as matrices and has none".into(),
        )
    })?;
    let point = |count: usize| -> Result<ConvergencePoint, StudyError> {
        control.check()?;
        let mut spec = base.clone();
        for b in bodies {
            if !spec.set_functions(b, count) {
                return Err(StudyError::Invalid(format!(
                    "body `{b}` has no test-function count to set"
                )));
            }
        }
        let m = RuntimeModel::new(&spec)?;
        let modes = complex_modes(&m)?.modes;
        control.tick(1);
        Ok(ConvergencePoint {
            count,
            ndof: m.ndof(),
            modes,
        })
    };
    let points: Vec<ConvergencePoint> =
        control.install(|| counts.par_iter().map(|&c| point(c)).collect())?;
    let reference = (0..points.len())
        .max_by_key(|&i| (points[i].count, usize::MAX - i))
        .expect("non-empty");
    let paths = points[reference]
        .modes
        .iter()
        .map(|r| {
            points
                .iter()
                .map(|p| follow(r, &p.modes).map(|m| m.s).unwrap_or_default())
                .collect()
        })
        .collect();
    Ok(Convergence {
        bodies: bodies.iter().map(|b| b.to_string()).collect(),
        points,
        reference,
        paths,
    })
}

/// The mode of `modes` that continues `r`: same nodal diameters, nearest `s`.
fn follow<'a>(r: &ComplexMode, modes: &'a [ComplexMode]) -> Option<&'a ComplexMode> {
    let nd = r.nodal_diameters();
    let near = |pool: &mut dyn Iterator<Item = &'a ComplexMode>| {
        pool.min_by(|a, b| (a.s - r.s).norm().total_cmp(&(b.s - r.s).norm()))
    };
    near(
        &mut modes
            .iter()
            .filter(|m| nd.is_some() && m.nodal_diameters() == nd),
    )
    .or_else(|| near(&mut modes.iter()))
}
