//! Progress of long studies: a bar on stderr, hidden when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressStyle};
use model_core::check::Coefficient;
use model_core::model::{Layout, UnknownCoefficient};
use model_core::{Model, Spec, StiffnessParts};
use nalgebra::DMatrix;

/// A progress bar of `len` solves with a message.
pub fn bar(len: u64, message: &str) -> ProgressBar {
    // `ProgressBar::new` draws to stderr and draws nothing when it is not a terminal.
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} solves, {elapsed}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(message.to_string());
    bar
}

/// A model that ticks a progress bar each time a study assembles its stiffness (once per solve).
#[derive(Clone)]
pub struct Counted<M> {
    /// The model.
    pub inner: M,
    /// The bar it ticks.
    pub bar: ProgressBar,
}

impl<M: Model> Model for Counted<M> {
    fn ndof(&self) -> usize {
        self.inner.ndof()
    }
    fn dof_labels(&self) -> Vec<String> {
        self.inner.dof_labels()
    }
    fn layout(&self) -> Layout {
        self.inner.layout()
    }
    fn mass(&self) -> DMatrix<f64> {
        self.inner.mass()
    }
    fn stiffness_parts(&self) -> StiffnessParts {
        self.inner.stiffness_parts()
    }
    fn stiffness(&self) -> DMatrix<f64> {
        self.bar.inc(1);
        // Refinement points add solves the bar did not plan for.
        if self
            .bar
            .length()
            .is_some_and(|len| self.bar.position() > len)
        {
            self.bar.set_length(self.bar.position());
        }
        self.inner.stiffness()
    }
    fn spec(&self) -> Option<Spec> {
        self.inner.spec()
    }
    fn coefficients(&self) -> Vec<Coefficient> {
        self.inner.coefficients()
    }
    fn set_coefficient(&mut self, name: &str, value: f64) -> Result<(), UnknownCoefficient> {
        self.inner.set_coefficient(name, value)
    }
}
