//! brake-squeal: predicts disc-brake squeal from a distributed-parameter Galerkin model.
//!
//! This facade re-exports the runtime library ([`model_core`]) and the declared brakes
//! ([`specs`]). See the README for the CLI.

pub use model_core;
pub use model_core::*;
pub use specs;

/// The names most programs need.
pub mod prelude {
    pub use model_core::modes::{complex_modes, ComplexMode, Modes};
    pub use model_core::{Model, RuntimeModel, Spec, StiffnessParts};
}
