//! The generic runtime assembler: a [`Model`] built from a [`Spec`] at run time by quadrature,
//! summed by the shared engine (`assembly::engine`) that generated models call too.

use super::engine::{rebuild_spec, Baked};
use super::groups::{GroupedTables, Groups};
use super::plan::{Part, Plan};
use super::reassembly::Reassembly;
use super::tables::{self, Method};
use crate::check::{self, CheckOptions, CheckedSpec, Problems};
use crate::coefficient::{
    find_slot, Checked, Coefficient, CoefficientError, CoefficientId, Rule, Slot,
};
use crate::model::{DampingParts, Derivatives, Layout, Model, StiffnessParts};
use crate::spec::Spec;
use nalgebra::DMatrix;
use std::sync::Arc;

/// A model assembled at run time: the checked spec, its grouped tables (and the term tables of
/// its modal damping ratios) and the coefficient values.
///
/// Everything but the coefficient values is shared (`Arc`) between clones: studies clone the
/// model once per worker, and a clone then costs the values, not a copy of the tables.
#[derive(Clone, Debug)]
pub struct RuntimeModel {
    checked: Arc<CheckedSpec>,
    plan: Arc<Plan>,
    grouped: Arc<GroupedTables>,
    /// The term tables the modal ratios sum their diagonals from (empty without modal ratios).
    modal: Arc<Baked>,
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
        let values = checked.coefficients().iter().map(|c| c.value).collect();
        let damped = spec.declares_damping();
        let mut model = RuntimeModel {
            checked: Arc::new(checked),
            plan: Arc::new(plan),
            grouped: Arc::default(),
            modal: Arc::default(),
            values,
            damped,
        };
        model.bake(method);
        Ok(model)
    }

    /// Evaluates the tables with `method` and groups them (what `brake_model!` does at compile
    /// time with exact integrals).
    fn bake(&mut self, method: Method) {
        let baked = tables::bake(&self.checked, &self.plan, method);
        self.grouped = Arc::new(GroupedTables::new(&baked, self.checked.ndof()));
        self.modal = Arc::new(baked.modal_only());
    }

    /// The checked spec behind the model.
    pub fn checked(&self) -> &CheckedSpec {
        &self.checked
    }

    /// Re-evaluates every table by quadrature and groups them again (what a from-scratch
    /// assembly costs, without the check and plan).
    pub fn recompute_tables(&mut self) {
        self.bake(Method::Quadrature);
    }

    /// The grouped tables, borrowed.
    pub fn grouped(&self) -> Groups<'_> {
        self.grouped.groups()
    }

    /// Writes one part into a dense matrix (for `C`, the modal ratios too).
    pub fn assemble(&self, part: Part) -> DMatrix<f64> {
        let n = self.checked.ndof();
        let mut m = DMatrix::zeros(n, n);
        self.grouped
            .groups()
            .write_part(part, &self.values, m.as_mut_slice(), n);
        if part == Part::Damping {
            self.modal
                .tables()
                .add_modal(&self.values, m.as_mut_slice(), n);
        }
        m
    }
}

impl RuntimeModel {
    /// The exact derivative of one part with respect to coefficient `slot`.
    fn derivative(&self, part: Part, slot: usize) -> DMatrix<f64> {
        let n = self.checked.ndof();
        let mut m = DMatrix::zeros(n, n);
        self.grouped
            .groups()
            .add_part_derivative(part, &self.values, slot, m.as_mut_slice(), n);
        if part == Part::Damping {
            self.modal
                .tables()
                .add_modal_derivative(&self.values, slot, m.as_mut_slice(), n);
        }
        m
    }
}

impl RuntimeModel {
    /// Fresh re-assembly buffers for this model (sums nothing yet).
    pub fn reassembly(&self) -> Reassembly {
        Reassembly::new(self.ndof())
    }

    /// Re-assembles into `r` only the stiffness parts with a group whose coefficients changed
    /// since `r` last saw this model (a new `mu` touches `K_FF` and `K_LD`, never `K0`), each
    /// written over its own pattern in the buffers `r` already holds: the road of
    /// [`Model::stiffness_parts`], so the result equals it bit for bit.
    pub fn reassemble<'r>(&self, r: &'r mut Reassembly) -> &'r StiffnessParts {
        r.update(self.grouped.groups(), &self.values)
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

    fn groups(&self) -> Option<(Groups<'_>, Vec<f64>)> {
        Some((self.grouped.groups(), self.values.clone()))
    }

    fn has_modal_damping(&self) -> bool {
        !self.modal.modal.is_empty()
    }

    fn reassemble<'r>(&self, r: &'r mut Reassembly) -> &'r StiffnessParts {
        RuntimeModel::reassemble(self, r)
    }

    fn slot(&self, name: &str) -> Result<Slot, CoefficientError> {
        find_slot(
            self.checked.coefficients().iter().map(|c| c.name.as_str()),
            name,
        )
    }

    fn rule(&self, slot: Slot) -> Option<Rule> {
        self.checked
            .coefficients()
            .get(slot.index())
            .map(|c| c.rule)
    }

    fn value(&self, slot: Slot) -> Option<f64> {
        self.values.get(slot.index()).copied()
    }

    fn apply(&mut self, value: Checked) {
        if let Some(v) = self.values.get_mut(value.slot().index()) {
            *v = value.value();
        }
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
            let slot = model.slot(name).unwrap();
            model.set(slot, value).unwrap();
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
