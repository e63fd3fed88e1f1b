//! `brake_squeal._brake_squeal`: the extension module behind the Python package
//! `brake_squeal` (python/brake_squeal/). It uses model-core through its facade only, as a
//! downstream crate does (examples/downstream): it opens brakes, sets coefficients by slot,
//! solves modes and runs studies, and hands results to the Python layer as NumPy arrays and as
//! the CLI's JSON documents. Every error is a Python exception (`errors`); solves and studies
//! run with the GIL released.

mod brake;
mod errors;
mod studies;
mod views;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _brake_squeal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<brake::PyBrake>()?;
    m.add("SpecError", py.get_type::<errors::SpecError>())?;
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add_function(wrap_pyfunction!(studies::sweep_json, m)?)?;
    m.add_function(wrap_pyfunction!(studies::onset_json, m)?)?;
    m.add_function(wrap_pyfunction!(studies::map_json, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sensitivity_json, m)?)?;
    m.add_function(wrap_pyfunction!(studies::propensity_json_of, m)?)?;
    Ok(())
}
