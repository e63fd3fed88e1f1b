//! Errors as Python sees them: bad input is a `SpecError` (a `ValueError`) whose `.problems`
//! lists every problem as `{"path": ..., "message": ...}`; a solve that cannot be trusted is a
//! `SolveError` (a `RuntimeError`); a study stopped by Ctrl-C is `KeyboardInterrupt`.

use model_core::studies::{ScatterError, StudyError};
use model_core::{CoefficientError, LoadError, MatrixModelError, Problems};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

pyo3::create_exception!(
    _brake_squeal,
    SpecError,
    PyValueError,
    "Bad input: a spec, a coefficient, a value or a study's argument. `.problems` lists every \
     problem as a dict with `path` (the field, coefficient or argument) and `message`."
);
pyo3::create_exception!(
    _brake_squeal,
    SolveError,
    PyRuntimeError,
    "An eigen-solution that cannot be trusted (non-finite matrices, a mass matrix that is not \
     positive definite, a residual above the trust limit)."
);

/// One problem: where (a field path, coefficient name, file or argument) and what.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Field path, coefficient, file or argument.
    pub path: String,
    /// What is wrong, naming the value.
    pub message: String,
}

impl Problem {
    /// A problem at `path`.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Problem {
        Problem {
            path: path.into(),
            message: message.into(),
        }
    }

    /// A `path: message` line as the spec reader writes them (no path when there is no `: `).
    fn from_line(line: &str, fallback: &str) -> Problem {
        match line.split_once(": ") {
            Some((path, message)) if !path.contains(' ') => Problem::at(path, message),
            _ => Problem::at(fallback, line),
        }
    }
}

/// A `SpecError` with `message` and `problems`.
pub fn spec_error(message: impl Into<String>, problems: Vec<Problem>) -> PyErr {
    let message = message.into();
    Python::attach(|py| {
        let err = SpecError::new_err(message);
        let list = PyList::empty(py);
        for p in &problems {
            let d = PyDict::new(py);
            // Building a two-key dict of strings cannot fail short of memory; the error is
            // raised without `.problems` then rather than replaced.
            let _ = d.set_item("path", &p.path);
            let _ = d.set_item("message", &p.message);
            let _ = list.append(d);
        }
        let _ = err.value(py).setattr("problems", list);
        err
    })
}

/// One problem at `path` as a `SpecError`.
pub fn bad(path: &str, message: impl Into<String>) -> PyErr {
    let message = message.into();
    spec_error(
        format!("{path}: {message}"),
        vec![Problem::at(path, message)],
    )
}

/// The problems of a checked spec.
fn checked(problems: &Problems) -> Vec<Problem> {
    problems
        .0
        .iter()
        .map(|p| Problem::at(p.path.clone(), p.message.clone()))
        .collect()
}

/// A brake that could not be opened.
pub fn load_error(e: LoadError) -> PyErr {
    let text = e.to_string();
    let problems = match &e {
        LoadError::Invalid { path, problems } => {
            let file = path.display().to_string();
            problems
                .iter()
                .map(|l| Problem::from_line(l, &file))
                .collect()
        }
        LoadError::Checked { problems, .. } => checked(problems),
        LoadError::Read { path, .. } => vec![Problem::at(path.display().to_string(), &text)],
        LoadError::Matrices(m) => vec![matrix_problem(m)],
        LoadError::Override { what, message, .. } => {
            vec![Problem::at(what.to_string(), message.clone())]
        }
        _ => vec![Problem::from_line(&text, "spec")],
    };
    spec_error(text, problems)
}

/// A matrix model that could not be built (its message names the file or matrix first).
pub fn matrix_error(e: MatrixModelError) -> PyErr {
    spec_error(e.to_string(), vec![matrix_problem(&e)])
}

/// The one problem of a matrix model's error.
fn matrix_problem(e: &MatrixModelError) -> Problem {
    Problem::from_line(&e.to_string(), "matrices")
}

/// A coefficient that cannot be set (its name is the path).
pub fn coefficient_error(e: CoefficientError) -> PyErr {
    let text = e.to_string();
    let path = match &e {
        CoefficientError::Unknown { name, .. } | CoefficientError::Invalid { name, .. } => {
            name.clone()
        }
        CoefficientError::NoSlot { .. } => "slot".to_string(),
    };
    let message = text
        .strip_prefix(&format!("{path}: "))
        .unwrap_or(&text)
        .to_string();
    spec_error(text, vec![Problem::at(path, message)])
}

/// A scatter declaration that cannot be used (`vary`).
pub fn scatter_error(e: ScatterError) -> PyErr {
    bad("vary", e.to_string())
}

/// A study that could not run; `what` names the study in messages (`sweep of mu`).
pub fn study_error(e: StudyError, what: &str) -> PyErr {
    match e {
        StudyError::Coefficient(c) => coefficient_error(c),
        StudyError::Solve(s) => SolveError::new_err(format!("{what}: {s}")),
        StudyError::Spec(p) => spec_error(format!("{what}: {p}"), checked(&p)),
        StudyError::Invalid(m) => bad(what, m),
        StudyError::Stopped => PyKeyboardInterrupt::new_err(format!("{what}: stopped")),
    }
}

/// A solve that cannot be trusted.
pub fn solve_error(e: model_core::modes::SolveError, title: &str) -> PyErr {
    SolveError::new_err(format!("{title}: {e}"))
}

/// A JSON view that could not be written (not expected: every view is plain data).
pub fn json_error(e: serde_json::Error) -> PyErr {
    PyRuntimeError::new_err(format!("writing the result: {e}"))
}

/// Runs `job` and turns a panic inside it into a `RuntimeError` (a bug in the library must not
/// reach Python as pyo3's `PanicException`, a `BaseException` that `except Exception` misses).
pub fn guarded<T>(what: &str, job: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(job)).map_err(|panic| {
        let reason = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        PyRuntimeError::new_err(format!("internal error in {what}: {reason}"))
    })
}
