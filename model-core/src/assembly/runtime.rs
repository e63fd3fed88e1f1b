//! The generic runtime assembler: a [`Model`] built from a [`Spec`] at run time by quadrature.

use super::plan::{Part, Plan};
use super::tables::{self, Method, Table};
use crate::check::{self, for_each_value_mut, CheckOptions, CheckedSpec, Coefficient, Problems};
use crate::model::{unknown_coefficient, Layout, Model, StiffnessParts, UnknownCoefficient};
use crate::spec::{Spec, Value};
use nalgebra::DMatrix;

/// A model assembled at run time: the plan, its tables (cached) and the coefficient values.
#[derive(Clone, Debug)]
pub struct RuntimeModel {
    checked: CheckedSpec,
    plan: Plan,
    tables: Vec<Table>,
    values: Vec<f64>,
}

impl RuntimeModel {
    /// Checks a spec and evaluates its integrals by Gauss-Legendre quadrature.
    pub fn new(spec: &Spec) -> Result<Self, Problems> {
        Self::with(spec, CheckOptions::default(), Method::Quadrature)
    }

    /// Checks a spec with `options` and evaluates its integrals with `method`.
    pub fn with(spec: &Spec, options: CheckOptions, method: Method) -> Result<Self, Problems> {
        let checked = check::check_with(spec, options)?;
        let plan = Plan::new(&checked);
        let tables = tables::evaluate(&checked, &plan, method);
        let values = checked.coefficients.iter().map(|c| c.value).collect();
        Ok(RuntimeModel {
            checked,
            plan,
            tables,
            values,
        })
    }

    /// The checked spec behind the model.
    pub fn checked(&self) -> &CheckedSpec {
        &self.checked
    }

    /// The assembly plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The evaluated tables, in plan order.
    pub fn tables(&self) -> &[Table] {
        &self.tables
    }

    /// Re-evaluates every table by quadrature (what a from-scratch assembly costs).
    pub fn recompute_tables(&mut self) {
        self.tables = tables::evaluate(&self.checked, &self.plan, Method::Quadrature);
    }

    /// Sums the terms of one part into a dense matrix.
    pub fn assemble(&self, part: Part) -> DMatrix<f64> {
        let n = self.checked.ndof();
        let mut m = DMatrix::zeros(n, n);
        self.add_part(part, &mut m);
        m
    }
}

/// Reused buffers of [`RuntimeModel::reassemble`]: the stiffness parts and the coefficient
/// values each part was last summed with.
#[derive(Clone, Debug)]
pub struct Reassembly {
    parts: StiffnessParts,
    /// Coefficient values `K0`, `K_FF`, `K_LD` were summed with (`None`: never).
    summed: [Option<Vec<f64>>; 3],
}

impl Reassembly {
    /// Empty buffers for an `n`-dof model: the first [`RuntimeModel::reassemble`] sums every part.
    pub fn new(n: usize) -> Self {
        Reassembly {
            parts: StiffnessParts {
                k0: DMatrix::zeros(n, n),
                kff: DMatrix::zeros(n, n),
                kld: DMatrix::zeros(n, n),
            },
            summed: [None, None, None],
        }
    }

    /// The parts as last re-assembled.
    pub fn parts(&self) -> &StiffnessParts {
        &self.parts
    }

    /// The parts, taking them out of the buffers.
    pub fn into_parts(self) -> StiffnessParts {
        self.parts
    }
}

impl RuntimeModel {
    /// Fresh re-assembly buffers for this model (sums nothing yet).
    pub fn reassembly(&self) -> Reassembly {
        Reassembly::new(self.ndof())
    }

    /// Re-assembles into `r` only the stiffness parts with a term whose coefficients changed
    /// since `r` last saw this model (a new `mu` touches `K_FF` and `K_LD`, never `K0`), into
    /// the buffers `r` already holds. Each rebuilt part is summed in the order of
    /// [`RuntimeModel::assemble`], so the result equals [`Model::stiffness_parts`] bit for bit.
    /// `r` must come from this model (or one with the same plan), as [`Self::reassembly`] gives.
    pub fn reassemble<'r>(&self, r: &'r mut Reassembly) -> &'r StiffnessParts {
        let n = self.ndof();
        let parts = [Part::K0, Part::Kff, Part::Kld];
        for (k, part) in parts.into_iter().enumerate() {
            let stale = match &r.summed[k] {
                None => true,
                Some(old) => {
                    old.len() != self.values.len()
                        || self.plan.terms.iter().any(|t| {
                            t.part == part && t.slots.iter().any(|&s| old[s] != self.values[s])
                        })
                }
            };
            if !stale {
                continue;
            }
            let m = match part {
                Part::K0 => &mut r.parts.k0,
                Part::Kff => &mut r.parts.kff,
                _ => &mut r.parts.kld,
            };
            if m.nrows() != n || m.ncols() != n {
                *m = DMatrix::zeros(n, n);
            } else {
                m.fill(0.0);
            }
            self.add_part(part, m);
            match &mut r.summed[k] {
                Some(old) if old.len() == self.values.len() => old.copy_from_slice(&self.values),
                slot => *slot = Some(self.values.clone()),
            }
        }
        &r.parts
    }

    /// Adds the terms of one part into `m` (`n x n`, column-major), without bounds checks in the
    /// inner loop (what [`Self::assemble`] and [`Self::reassemble`] both sum with).
    fn add_part(&self, part: Part, m: &mut DMatrix<f64>) {
        let n = m.nrows();
        let out = m.as_mut_slice();
        for term in self.plan.terms.iter().filter(|t| t.part == part) {
            let coef = term.factor * term.slots.iter().map(|&s| self.values[s]).product::<f64>();
            if coef == 0.0 {
                continue;
            }
            let table = &self.tables[term.table];
            let r0 = self.checked.bodies[term.row].offset;
            let c0 = self.checked.bodies[term.col].offset;
            assert!(r0 + table.rows <= n && c0 + table.cols <= n);
            for (i, row) in table.values.chunks_exact(table.cols.max(1)).enumerate() {
                // Column j of the block starts at out[(c0 + j) * n + r0 + i].
                let base = &mut out[c0 * n + r0 + i..];
                for (j, x) in row.iter().enumerate() {
                    base[j * n] += coef * x;
                }
            }
        }
    }
}

impl Model for RuntimeModel {
    fn ndof(&self) -> usize {
        self.checked.ndof()
    }

    fn dof_labels(&self) -> Vec<String> {
        self.checked.dof_labels()
    }

    fn layout(&self) -> Layout {
        Layout::of(&self.checked)
    }

    fn mass(&self) -> DMatrix<f64> {
        self.assemble(Part::Mass)
    }

    fn stiffness_parts(&self) -> StiffnessParts {
        StiffnessParts {
            k0: self.assemble(Part::K0),
            kff: self.assemble(Part::Kff),
            kld: self.assemble(Part::Kld),
        }
    }

    fn spec(&self) -> Option<Spec> {
        Some(spec_with_values(&self.checked, &self.values))
    }

    fn coefficients(&self) -> Vec<Coefficient> {
        self.checked
            .coefficients
            .iter()
            .zip(&self.values)
            .map(|(c, &v)| Coefficient {
                value: v,
                ..c.clone()
            })
            .collect()
    }

    fn set_coefficient(&mut self, name: &str, value: f64) -> Result<(), UnknownCoefficient> {
        match self.checked.coefficient_index(name) {
            Some(i) => {
                self.values[i] = value;
                Ok(())
            }
            None => Err(unknown_coefficient(name, &self.checked.coefficients)),
        }
    }
}

/// The checked spec with every coefficient set to `values` (parameters by name, literals by path).
pub fn spec_with_values(c: &CheckedSpec, values: &[f64]) -> Spec {
    let mut spec = c.spec.clone();
    for (coef, &v) in c.coefficients.iter().zip(values) {
        if coef.is_param {
            spec.set_param(&coef.name, v);
        }
    }
    let literal = |path: &str| {
        c.coefficients
            .iter()
            .zip(values)
            .find(|(k, _)| !k.is_param && k.name == path)
            .map(|(_, v)| *v)
    };
    for_each_value_mut(&mut spec, |path, v| {
        if let (Value::Num(x), Some(new)) = (&mut *v, literal(path)) {
            *x = new;
        }
    });
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brakes;

    #[test]
    fn reassemble_equals_stiffness_parts_bit_for_bit() {
        let mut model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let mut r = model.reassembly();
        assert_eq!(model.reassemble(&mut r), &model.stiffness_parts());
        for (name, value) in [("mu", 0.6), ("mu", 0.1), ("k_p6", 1e9), ("n0", 2e5)] {
            model.set_coefficient(name, value).unwrap();
            let expected = model.stiffness_parts();
            assert_eq!(
                model.reassemble(&mut r),
                &expected,
                "after {name} = {value}"
            );
        }
        // A buffer of the wrong size is rebuilt.
        let mut small = Reassembly::new(3);
        assert_eq!(model.reassemble(&mut small), &model.stiffness_parts());
    }
}
