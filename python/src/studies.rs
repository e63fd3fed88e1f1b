//! The studies from Python: each runs on its own copy of the brake in a worker thread with the
//! GIL released, while the calling thread reports progress to a Python callable and watches for
//! Ctrl-C (a `KeyboardInterrupt` sets the study's stop flag, the worker ends at its next solve,
//! and the interrupt is raised). Each returns the CLI's JSON document (`views`).

use crate::brake::PyBrake;
use crate::errors::{bad, guarded, json_error, scatter_error, solve_error, study_error};
use crate::views::{propensity_json, MapJson, OnsetsJson, RunHeader, SensitivityJson, SweepJson};
use model_core::modes::complex_modes;
use model_core::studies::{
    onsets, parse_vary, propensity, sensitivities, stability_map_with, sweep, Control, Criterion,
    MapOptions, OnsetOptions, PropensityOptions, Sampling, StudyError, SweepOptions,
};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the calling thread looks at the worker, reports progress and checks for Ctrl-C.
const POLL: Duration = Duration::from_millis(20);

/// Most values of a sweep or onset grid (the CLI's `--steps` limit).
const MAX_VALUES: usize = 100_000;

/// Most cells of a map.
const MAX_CELLS: usize = 1_000_000;

/// Most samples of a propensity run (the CLI's `--samples` limit).
const MAX_SAMPLES: u64 = 1 << 32;

/// Runs `job` on a worker thread with the GIL released; calls `progress(done, total)` from
/// this thread as units finish; on Ctrl-C stops the job and raises `KeyboardInterrupt`.
fn run<T: Send>(
    py: Python<'_>,
    total: usize,
    progress: Option<&Bound<'_, PyAny>>,
    job: impl FnOnce(&Control) -> Result<T, StudyError> + Send,
) -> PyResult<Result<T, StudyError>> {
    let stop = Arc::new(AtomicBool::new(false));
    let done = Arc::new(AtomicUsize::new(0));
    let counter = done.clone();
    let control = Control::new()
        .with_progress(move |n| {
            counter.fetch_add(n, Ordering::Relaxed);
        })
        .with_stop(stop.clone());
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || job(&control));
        let mut reported = 0;
        let mut failure: Option<PyErr> = None;
        loop {
            let finished = py.detach(|| {
                let start = Instant::now();
                while !worker.is_finished() && start.elapsed() < POLL {
                    std::thread::sleep(Duration::from_millis(1));
                }
                worker.is_finished()
            });
            let now = done.load(Ordering::Relaxed);
            if let (Some(cb), true) = (progress, now != reported && failure.is_none()) {
                reported = now;
                if let Err(e) = cb.call1((now, total)) {
                    failure = Some(e);
                }
            }
            if finished {
                break;
            }
            if failure.is_none() {
                failure = py.check_signals().err();
            }
            if failure.is_some() {
                stop.store(true, Ordering::Relaxed);
            }
        }
        // The worker has finished: joining does not block. A panic in the library is a bug;
        // it becomes a Python exception, never a crashed interpreter.
        let result = worker.join().map_err(|_| {
            pyo3::exceptions::PyRuntimeError::new_err("internal error: the study panicked")
        })?;
        match failure {
            Some(e) => Err(e),
            None => Ok(result),
        }
    })
}

/// `count` evenly spaced values from `from` to `to`, both included: the CLI's grid.
fn grid(from: f64, to: f64, count: usize) -> PyResult<Vec<f64>> {
    if !(from.is_finite() && to.is_finite()) {
        return Err(bad(
            "from/to",
            format!("must be finite, got {from} and {to}"),
        ));
    }
    if from == to {
        return Err(bad("from/to", format!("both are {from}: nothing to vary")));
    }
    if !(2..=MAX_VALUES).contains(&count) {
        return Err(bad(
            "steps",
            format!("must be in 2..={MAX_VALUES}, got {count}"),
        ));
    }
    Ok((0..count)
        .map(|i| from + (to - from) * i as f64 / (count - 1) as f64)
        .collect())
}

/// A study's result as JSON text.
fn json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(json_error)
}

/// Sweeps `name` from `start` to `stop` over `steps` values with mode tracking (`squeal sweep
/// --json`; `waves`: disc waves at every value, as the CLI's JSON has them).
#[pyfunction]
#[pyo3(signature = (brake, name, start, stop, steps, waves, progress))]
// The arguments are the Python call's, one each.
#[allow(clippy::too_many_arguments)]
pub fn sweep_json(
    py: Python<'_>,
    brake: &PyBrake,
    name: &str,
    start: f64,
    stop: f64,
    steps: usize,
    waves: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let model = brake.snapshot();
    let slot = PyBrake::slot_of(&model, name)?;
    let values = grid(start, stop, steps)?;
    let total = values.len();
    let done = run(py, total, progress.as_ref(), |control| {
        let options = SweepOptions {
            vectors_everywhere: waves,
            control: control.clone(),
            ..SweepOptions::default()
        };
        sweep(&model, slot, &values, &options)
    })?;
    let s = done.map_err(|e| study_error(e, &format!("sweep of {name}")))?;
    let title = model.title();
    json(&SweepJson::new(&s, &title))
}

/// The onsets of instability of `name` from `start` to `stop` (`squeal onset --json`).
#[pyfunction]
#[pyo3(signature = (brake, name, start, stop, steps, progress))]
pub fn onset_json(
    py: Python<'_>,
    brake: &PyBrake,
    name: &str,
    start: f64,
    stop: f64,
    steps: usize,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let model = brake.snapshot();
    let slot = PyBrake::slot_of(&model, name)?;
    grid(start, stop, steps)?;
    let done = run(py, steps, progress.as_ref(), |control| {
        let options = OnsetOptions {
            steps,
            sweep: SweepOptions {
                control: control.clone(),
                ..SweepOptions::default()
            },
        };
        onsets(&model, slot, start, stop, &options)
    })?;
    let found = done.map_err(|e| study_error(e, &format!("onsets of {name}")))?;
    json(&OnsetsJson::new(&found, &model.title(), steps))
}

/// The largest growth rate on a grid of two coefficients (`squeal map --json`).
#[pyfunction]
#[pyo3(signature = (brake, x, x_values, y, y_values, progress))]
pub fn map_json(
    py: Python<'_>,
    brake: &PyBrake,
    x: &str,
    x_values: Vec<f64>,
    y: &str,
    y_values: Vec<f64>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    if x == y {
        return Err(bad("y", format!("x and y both vary `{x}`")));
    }
    let model = brake.snapshot();
    let xs = PyBrake::slot_of(&model, x)?;
    let ys = PyBrake::slot_of(&model, y)?;
    let total = x_values.len().saturating_mul(y_values.len());
    if total == 0 || total > MAX_CELLS {
        return Err(bad(
            "x_values/y_values",
            format!("the grid has {total} cells; it needs 1..={MAX_CELLS}"),
        ));
    }
    let done = run(py, total, progress.as_ref(), |control| {
        let options = MapOptions {
            control: control.clone(),
            ..MapOptions::default()
        };
        stability_map_with(&model, xs, &x_values, ys, &y_values, &options)
    })?;
    let map = done.map_err(|e| study_error(e, "stability map"))?;
    if let Some(k) = map.max_growth.iter().position(|g| !g.is_finite()) {
        return Err(crate::errors::SolveError::new_err(format!(
            "stability map: the growth rate of cell {k} is not finite: the result cannot be trusted"
        )));
    }
    json(&MapJson::new(&map, &model.title()))
}

/// `ds/dp` of the chosen modes to every coefficient (`squeal sensitivity --json`): the mode
/// nearest `mode_hz`, or every unstable mode.
#[pyfunction]
#[pyo3(signature = (brake, mode_hz))]
pub fn sensitivity_json(py: Python<'_>, brake: &PyBrake, mode_hz: Option<f64>) -> PyResult<String> {
    let model = brake.snapshot();
    let title = model.title();
    let modes = py
        .detach(|| guarded("the solve", || complex_modes(&model)))?
        .map_err(|e| solve_error(e, &title))?;
    let done = run(py, 1, None, |_| sensitivities(&model))?;
    let sens = done.map_err(|e| study_error(e, "sensitivities"))?;
    let chosen: Vec<usize> = match mode_hz {
        Some(hz) => vec![modes
            .nearest(hz)
            .ok_or_else(|| bad("mode", format!("no mode near {hz} Hz")))?],
        None => (0..modes.modes.len())
            .filter(|&i| modes.modes[i].unstable)
            .collect(),
    };
    json(&SensitivityJson::new(&sens, &modes, &chosen, &title))
}

/// Options of a propensity run as Python gives them.
#[derive(FromPyObject)]
pub struct PropensityArgs {
    /// `NAME=DIST(...)` declarations, as `squeal propensity --vary`.
    vary: Vec<String>,
    /// Samples in the whole run.
    samples: u64,
    /// Seed of every stream.
    seed: u64,
    /// `monte-carlo`, `latin-hypercube` or `sobol`.
    method: String,
    /// Shard `(k, n)` of the run, or None for the whole run.
    shard: Option<(u64, u64)>,
    /// Base samples of the Sobol indices (None: up to 4096).
    sobol_samples: Option<u64>,
    /// `Re s > G` instead of the default thresholds.
    min_growth: Option<f64>,
}

/// The design method by the name users type.
fn method(name: &str) -> PyResult<Sampling> {
    match name {
        "monte-carlo" | "monte_carlo" => Ok(Sampling::MonteCarlo),
        "latin-hypercube" | "latin_hypercube" | "lhs" => Ok(Sampling::LatinHypercube),
        "sobol" => Ok(Sampling::Sobol),
        other => Err(bad(
            "method",
            format!("unknown method `{other}`; known: monte-carlo, latin-hypercube, sobol"),
        )),
    }
}

/// The probability of squeal under the declared scatter (`squeal propensity --json`).
#[pyfunction]
#[pyo3(signature = (brake, args, progress))]
pub fn propensity_json_of(
    py: Python<'_>,
    brake: &PyBrake,
    args: PropensityArgs,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let model = brake.snapshot();
    let scatter = args
        .vary
        .iter()
        .map(|v| parse_vary(v).map_err(scatter_error))
        .collect::<PyResult<Vec<_>>>()?;
    if scatter.is_empty() {
        return Err(bad("vary", "give at least one coefficient to vary"));
    }
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        return Err(bad(
            "samples",
            format!("must be from 1 to {MAX_SAMPLES}, got {}", args.samples),
        ));
    }
    let mut options = PropensityOptions::new(method(&args.method)?, args.samples, args.seed);
    if let Some(n) = args.sobol_samples {
        if n > args.samples {
            return Err(bad(
                "sobol_samples",
                format!("{n} exceeds samples = {}", args.samples),
            ));
        }
        options.sobol_samples = n;
    }
    if let Some(g) = args.min_growth {
        if !g.is_finite() {
            return Err(bad("min_growth", format!("must be finite, got {g}")));
        }
        options.criterion = Criterion::MinGrowth(g);
    }
    if let Some((k, n)) = args.shard {
        if n == 0 || k >= n {
            return Err(bad("shard", format!("({k}, {n}): need 0 <= k < n")));
        }
        options = options.shard(k, n);
    }
    let total = (options.range[1] - options.range[0]) as usize;
    let done = run(py, total, progress.as_ref(), |control| {
        propensity(&model, &scatter, &options, control, &mut |_| Ok(()))
    })?;
    let p = done.map_err(|e| study_error(e, "propensity"))?;
    // As the CLI: more untrusted samples than the limit fail the run.
    p.tally
        .check_trust()
        .map_err(|e| crate::errors::SolveError::new_err(format!("propensity: {e}")))?;
    let title = model.title();
    let header = RunHeader {
        model: &title,
        scatter: &scatter,
        options: &options,
    };
    let doc = propensity_json(&p, header);
    json(&doc)
}
