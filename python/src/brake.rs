//! The opened brake as a Python object: opening, coefficients (with units), matrices and modes.
//! The Python layer (`brake_squeal/__init__.py`) wraps it in the public `Brake` class.

use crate::errors::{bad, coefficient_error, guarded, load_error, matrix_error, solve_error};
use model_core::modes::complex_modes;
use model_core::{
    dimension_of, parse_quantity, unit_of, Brake, BuiltIn, MatrixModel, MatrixPart, Model, Slot,
    Source,
};
use nalgebra::DMatrix;
use numpy::{Complex64, PyArray2, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyString};
use std::path::PathBuf;

/// An opened brake (the library's `Brake`): a beam model from a spec or a model given as
/// matrices.
#[pyclass(name = "Brake", module = "brake_squeal._brake_squeal", frozen)]
pub struct PyBrake {
    /// The brake, behind a lock: `set` changes it, solves read a clone taken under the lock.
    pub inner: std::sync::RwLock<Brake>,
}

impl PyBrake {
    /// A Python brake around `brake`.
    pub fn new(brake: Brake) -> PyBrake {
        PyBrake {
            inner: std::sync::RwLock::new(brake),
        }
    }

    /// A copy of the brake as it is now (studies run on their own copy, without the GIL).
    pub fn snapshot(&self) -> Brake {
        match self.inner.read() {
            Ok(b) => b.clone(),
            // A panic while the lock was held cannot leave a half-set brake (set checks every
            // value before it writes any): the brake inside is whole.
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }

    /// Resolves `name` to a slot of `brake`.
    pub fn slot_of(brake: &Brake, name: &str) -> PyResult<Slot> {
        brake.slot(name).map_err(coefficient_error)
    }
}

/// Opens `source`, with the GIL released (a spec is checked and assembled).
fn open(py: Python<'_>, source: Source) -> PyResult<PyBrake> {
    py.detach(|| guarded("opening a brake", || Brake::open(source)))?
        .map(PyBrake::new)
        .map_err(load_error)
}

/// A dense matrix from a 2-D NumPy array of float64 (the Python layer checked its shape).
fn dense(a: &PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let v = a.as_array();
    DMatrix::from_fn(v.nrows(), v.ncols(), |i, j| v[(i, j)])
}

/// The SI value of `value` for the coefficient `name` of `brake`: a number as it is, or a
/// quantity string (`"1.2e10 N/m^2"`) whose unit has the coefficient's dimension.
fn si_value(brake: &Brake, name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if value.is_instance_of::<PyBool>() {
        return Err(bad(name, "expected a number, got a bool"));
    }
    if let Ok(text) = value.cast::<PyString>() {
        let text = text.to_str()?;
        let q = parse_quantity(text).map_err(|e| bad(name, format!("`{text}`: {e}")))?;
        let expected = dimension_of(brake.declared(), brake, name);
        return match (q.dimension, expected) {
            (None, _) => Ok(q.value),
            (Some(got), Some(want)) if got == want => Ok(q.value),
            (Some(got), Some(want)) => Err(bad(
                name,
                format!(
                    "{name} is in {}, `{text}` is in {}",
                    unit_text(want),
                    unit_text(got)
                ),
            )),
            (Some(_), None) => Err(bad(
                name,
                format!("the unit of {name} is not known; give a plain number in SI"),
            )),
        };
    }
    value.extract::<f64>().map_err(|_| {
        let kind = value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into());
        bad(
            name,
            format!("expected a number or a quantity such as \"250 mm\", got {kind}"),
        )
    })
}

/// A dimension as the spec's field table writes it (`-` for a dimensionless one).
fn unit_text(d: model_core::Dimension) -> String {
    match d == model_core::Dimension::NONE {
        true => "-".into(),
        false => d.unit(),
    }
}

#[pymethods]
impl PyBrake {
    /// Opens a built-in brake: `calibrated` or `appendix-b`.
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<PyBrake> {
        let b = match name {
            "calibrated" => BuiltIn::Calibrated,
            "appendix-b" | "appendix_b" => BuiltIn::AppendixB,
            other => {
                return Err(bad(
                    "name",
                    format!("unknown built-in brake `{other}`; known: calibrated, appendix-b"),
                ))
            }
        };
        open(py, Source::BuiltIn(b))
    }

    /// Opens a TOML spec file.
    #[staticmethod]
    fn spec_file(py: Python<'_>, path: PathBuf) -> PyResult<PyBrake> {
        open(py, Source::SpecFile(path))
    }

    /// Opens a TOML manifest of Matrix Market files.
    #[staticmethod]
    fn matrices_file(py: Python<'_>, path: PathBuf) -> PyResult<PyBrake> {
        open(py, Source::Matrices(path))
    }

    /// Opens a TOML spec given as text; `label` names it in messages.
    #[staticmethod]
    fn spec_text(py: Python<'_>, text: String, label: String) -> PyResult<PyBrake> {
        open(py, Source::SpecText { text, label })
    }

    /// A brake from dense float64 matrices: `parts` is a list of
    /// `(coefficient, value, stiffness or None, damping or None)`.
    #[staticmethod]
    #[pyo3(signature = (name, mass, stiffness, damping, parts))]
    #[allow(clippy::type_complexity)]
    fn from_arrays(
        name: String,
        mass: PyReadonlyArray2<'_, f64>,
        stiffness: PyReadonlyArray2<'_, f64>,
        damping: Option<PyReadonlyArray2<'_, f64>>,
        parts: Vec<(
            String,
            f64,
            Option<PyReadonlyArray2<'_, f64>>,
            Option<PyReadonlyArray2<'_, f64>>,
        )>,
    ) -> PyResult<PyBrake> {
        let parts = parts
            .iter()
            .map(|(c, v, k, d)| MatrixPart {
                coefficient: c.clone(),
                value: *v,
                stiffness: k.as_ref().map(dense),
                damping: d.as_ref().map(dense),
            })
            .collect();
        let (mass, stiffness, damping) =
            (dense(&mass), dense(&stiffness), damping.map(|d| dense(&d)));
        let model = guarded("reading the matrices", || {
            MatrixModel::new(name, mass, stiffness, damping, parts)
        })?
        .map_err(matrix_error)?;
        Ok(PyBrake::new(Brake::from_matrices(model, "arrays")))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.snapshot().name().to_string()
    }

    /// `name (source)`, the title of every report.
    #[getter]
    fn title(&self) -> String {
        self.snapshot().title()
    }

    /// `calibrated`, `appendix-b`, or the spec file's or manifest's path.
    #[getter]
    fn source(&self) -> String {
        self.snapshot().source().to_string()
    }

    /// Number of degrees of freedom.
    #[getter]
    fn ndof(&self) -> usize {
        self.snapshot().ndof()
    }

    /// Whether the brake is given as matrices (no spec).
    #[getter]
    fn is_matrix_model(&self) -> bool {
        self.snapshot().matrices().is_some()
    }

    /// `body: function` of every dof.
    fn dof_labels(&self) -> Vec<String> {
        self.snapshot().dof_labels()
    }

    /// Every runtime coefficient: name, value, SI unit (`-`, or None when unknown), rule and
    /// whether it is a named parameter.
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let brake = self.snapshot();
        let out = PyList::empty(py);
        for c in brake.coefficients() {
            let d = PyDict::new(py);
            d.set_item("name", &c.name)?;
            d.set_item("value", c.value)?;
            d.set_item("unit", unit_of(brake.declared(), &brake, &c.name))?;
            d.set_item("rule", c.rule.to_string())?;
            d.set_item("is_param", c.is_param())?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The current value of coefficient `name`.
    fn get(&self, name: &str) -> PyResult<f64> {
        let brake = self.snapshot();
        let slot = PyBrake::slot_of(&brake, name)?;
        brake
            .value(slot)
            .ok_or_else(|| bad(name, "the brake has no value there"))
    }

    /// Sets coefficients by name: every value is read and checked first, then all are set
    /// (none is set when one is refused).
    fn set(&self, items: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<()> {
        let mut brake = self.snapshot();
        let mut checked = Vec::with_capacity(items.len());
        for (name, value) in &items {
            let slot = PyBrake::slot_of(&brake, name)?;
            let v = si_value(&brake, name, value)?;
            checked.push(brake.check(slot, v).map_err(coefficient_error)?);
        }
        for c in checked {
            brake.apply(c);
        }
        match self.inner.write() {
            Ok(mut b) => *b = brake,
            Err(poisoned) => *poisoned.into_inner() = brake,
        }
        Ok(())
    }

    /// The matrices as dense float64 arrays: `mass`, `stiffness` (total), `damping` and
    /// `stiffness_imag` (None when the model declares no damping), and the parts (`k0`, `kff`,
    /// `kld` of a beam model; `k0` and `c0` of a matrix model).
    fn matrices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let brake = self.snapshot();
        let d = PyDict::new(py);
        d.set_item("mass", brake.mass().to_pyarray(py))?;
        d.set_item("stiffness", brake.stiffness().to_pyarray(py))?;
        let damping = brake.damping_parts();
        d.set_item("damping", damping.as_ref().map(|p| p.c.to_pyarray(py)))?;
        d.set_item(
            "stiffness_imag",
            damping.as_ref().map(|p| p.k_imag.to_pyarray(py)),
        )?;
        match brake.matrices() {
            None => {
                let s = brake.stiffness_parts();
                d.set_item("k0", s.k0.to_pyarray(py))?;
                d.set_item("kff", s.kff.to_pyarray(py))?;
                d.set_item("kld", s.kld.to_pyarray(py))?;
            }
            Some(m) => {
                d.set_item("k0", m.base_stiffness().to_pyarray(py))?;
                d.set_item("c0", m.base_damping().map(|c| c.to_pyarray(py)))?;
            }
        }
        Ok(d)
    }

    /// Every mode as the CLI's JSON records (`squeal analyze --json`'s `modes`), and the mode
    /// shapes as columns of a complex128 array when `vectors` is true. The GIL is released
    /// during the solve.
    fn modes_json<'py>(
        &self,
        py: Python<'py>,
        vectors: bool,
    ) -> PyResult<(String, Option<Bound<'py, PyArray2<Complex64>>>)> {
        let brake = self.snapshot();
        let modes = py
            .detach(|| guarded("the solve", || complex_modes(&brake)))?
            .map_err(|e| solve_error(e, &brake.title()))?;
        let json = serde_json::to_string(&modes).map_err(crate::errors::json_error)?;
        let shapes = vectors.then(|| {
            let n = brake.ndof();
            let m = DMatrix::from_fn(n, modes.modes.len(), |i, j| modes.modes[j].vector[i]);
            m.to_pyarray(py)
        });
        Ok((json, shapes))
    }

    /// An independent copy.
    fn copy(&self) -> PyBrake {
        PyBrake::new(self.snapshot())
    }
}
