//! The generic runtime assembler: a [`Model`] built from a [`Spec`] at run time by quadrature,
//! summed by the shared engine ([`super::engine`]) that generated models call too.

use super::engine::{rebuild_spec, Baked};
use super::plan::{Part, Plan};
use super::tables::{self, Method};
use crate::check::{self, CheckOptions, CheckedSpec, Problems};
use crate::coefficient::{find_checked, Coefficient, CoefficientError, CoefficientId};
use crate::model::{DampingParts, Derivatives, Layout, Model, StiffnessParts};
use crate::spec::Spec;
use nalgebra::DMatrix;

/// A model assembled at run time: the checked spec, its baked tables and the coefficient values.
#[derive(Clone, Debug)]
pub struct RuntimeModel {
    checked: CheckedSpec,
    plan: Plan,
    baked: Baked,
    values: Vec<f64>,
    damped: bool,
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
        let baked = tables::bake(&checked, &plan, method);
        let values = checked.coefficients().iter().map(|c| c.value).collect();
        let damped = spec.declares_damping();
        Ok(RuntimeModel {
            checked,
            plan,
            baked,
            values,
            damped,
        })
    }

    /// The checked spec behind the model.
    pub fn checked(&self) -> &CheckedSpec {
        &self.checked
    }

    /// Re-evaluates every table by quadrature (what a from-scratch assembly costs).
    pub fn recompute_tables(&mut self) {
        self.baked = tables::bake(&self.checked, &self.plan, Method::Quadrature);
    }

    /// Sums the terms of one part into a dense matrix (for `C`, the modal ratios too).
    pub fn assemble(&self, part: Part) -> DMatrix<f64> {
        let n = self.checked.ndof();
        let mut m = DMatrix::zeros(n, n);
        let t = self.baked.tables();
        t.add_part(part, &self.values, m.as_mut_slice(), n);
        if part == Part::Damping {
            t.add_modal(&self.values, m.as_mut_slice(), n);
        }
        m
    }
}

impl RuntimeModel {
    /// The exact derivative of one part with respect to coefficient `slot`.
    fn derivative(&self, part: Part, slot: usize) -> DMatrix<f64> {
        let n = self.checked.ndof();
        let mut m = DMatrix::zeros(n, n);
        let t = self.baked.tables();
        t.add_part_derivative(part, &self.values, slot, m.as_mut_slice(), n);
        if part == Part::Damping {
            t.add_modal_derivative(&self.values, slot, m.as_mut_slice(), n);
        }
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
                        || self.baked.tables().part_changed(part, old, &self.values)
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
            self.baked
                .tables()
                .add_part(part, &self.values, m.as_mut_slice(), n);
            match &mut r.summed[k] {
                Some(old) if old.len() == self.values.len() => old.copy_from_slice(&self.values),
                slot => *slot = Some(self.values.clone()),
            }
        }
        &r.parts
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

    fn damping_parts(&self) -> Option<DampingParts> {
        self.damped.then(|| DampingParts {
            c: self.assemble(Part::Damping),
            k_imag: self.assemble(Part::KImag),
        })
    }

    fn derivatives(&self, index: usize) -> Option<Derivatives> {
        if index >= self.values.len() {
            return None;
        }
        Some(Derivatives {
            mass: self.derivative(Part::Mass, index),
            stiffness: StiffnessParts {
                k0: self.derivative(Part::K0, index),
                kff: self.derivative(Part::Kff, index),
                kld: self.derivative(Part::Kld, index),
            },
            damping: self.damped.then(|| DampingParts {
                c: self.derivative(Part::Damping, index),
                k_imag: self.derivative(Part::KImag, index),
            }),
        })
    }

    fn spec(&self) -> Option<Spec> {
        let ids: Vec<CoefficientId> = self.checked.coefficients().iter().map(|c| c.id).collect();
        Some(rebuild_spec(
            self.checked.spec().clone(),
            &ids,
            &self.values,
        ))
    }

    fn coefficients(&self) -> Vec<Coefficient> {
        self.checked
            .coefficients()
            .iter()
            .zip(&self.values)
            .map(|(c, &v)| Coefficient {
                value: v,
                ..c.clone()
            })
            .collect()
    }

    fn set_coefficient(&mut self, name: &str, value: f64) -> Result<(), CoefficientError> {
        let known = self.checked.coefficients();
        let i = find_checked(
            known.iter().map(|c| c.name.as_str()),
            |i| known[i].rule,
            name,
            value,
        )?;
        self.values[i] = value;
        Ok(())
    }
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
