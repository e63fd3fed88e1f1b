//! A [`Brake`] is a [`Model`]: every method delegated to the model inside.

use super::open::{Brake, Inner};
use crate::assembly::{Groups, Reassembly};
use crate::coefficient::{Checked, Rule, Slot};
use crate::model::{DampingParts, Derivatives, Layout, Model, StiffnessParts};
use crate::spec::Spec;
use crate::{Coefficient, CoefficientError};
use nalgebra::DMatrix;

impl Brake {
    /// The inner model as a trait object.
    fn inner(&self) -> &dyn Model {
        match &self.inner {
            Inner::Spec(m) => m.as_ref(),
            Inner::Matrices(m) => m.as_ref(),
        }
    }
}

impl Model for Brake {
    fn ndof(&self) -> usize {
        self.inner().ndof()
    }
    fn dof_labels(&self) -> Vec<String> {
        self.inner().dof_labels()
    }
    fn layout(&self) -> Layout {
        self.inner().layout()
    }
    fn mass(&self) -> DMatrix<f64> {
        self.inner().mass()
    }
    fn stiffness_parts(&self) -> StiffnessParts {
        self.inner().stiffness_parts()
    }
    fn stiffness(&self) -> DMatrix<f64> {
        self.inner().stiffness()
    }
    fn damping_parts(&self) -> Option<DampingParts> {
        self.inner().damping_parts()
    }
    fn spec(&self) -> Option<Spec> {
        self.inner().spec()
    }
    fn coefficients(&self) -> Vec<Coefficient> {
        self.inner().coefficients()
    }
    // Every method the inner models may override is delegated (a default here would hide
    // their exact derivatives from the sensitivities).
    fn derivatives(&self, index: usize) -> Option<Derivatives> {
        self.inner().derivatives(index)
    }
    fn groups(&self) -> Option<(Groups<'_>, Vec<f64>)> {
        self.inner().groups()
    }
    fn has_modal_damping(&self) -> bool {
        self.inner().has_modal_damping()
    }
    fn reassemble<'r>(&self, r: &'r mut Reassembly) -> &'r StiffnessParts {
        self.inner().reassemble(r)
    }
    fn slot(&self, name: &str) -> Result<Slot, CoefficientError> {
        self.inner().slot(name)
    }
    fn rule(&self, slot: Slot) -> Option<Rule> {
        self.inner().rule(slot)
    }
    fn value(&self, slot: Slot) -> Option<f64> {
        self.inner().value(slot)
    }
    fn apply(&mut self, value: Checked) {
        match &mut self.inner {
            Inner::Spec(m) => m.apply(value),
            Inner::Matrices(m) => m.apply(value),
        }
    }
}
