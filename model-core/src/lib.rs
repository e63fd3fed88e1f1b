//! brake-squeal's runtime library: the model IR, bases, integrals, assemblers, eigen-solver and
//! studies of the distributed-parameter disc brake of Flint & Hulten (2002).
//!
//! Data flows one way: [`spec::Spec`] (declaration) -> [`check::CheckedSpec`] (validated, bases
//! built) -> the assembly plan (every Galerkin term) -> tables (exact or quadrature) -> matrices
//! ([`model::Model`]) -> [`modes::Modes`] (complex eigen-solution) -> studies -> report.
//! All quantities are SI: m, kg, N, s; frequencies in Hz.
//!
//! Without the `linalg` feature only the data and integral stages compile: that is what the
//! `brake_model!` proc-macro uses at compile time.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod assembly;
pub mod basis;
pub mod brake;
pub mod brakes;
pub mod check;
pub mod coefficient;
pub mod integrals;
#[cfg(feature = "linalg")]
pub mod matrix_model;
#[cfg(feature = "linalg")]
pub mod model;
#[cfg(feature = "linalg")]
pub mod modes;
#[cfg(feature = "linalg")]
mod reduction;
pub mod spec;
#[cfg(feature = "linalg")]
pub mod studies;
mod suggest;
pub mod units;
pub mod variant;

#[cfg(feature = "linalg")]
pub use assembly::RuntimeModel;
#[cfg(feature = "linalg")]
pub use brake::{Brake, LoadError, Source};
pub use coefficient::{Checked, Coefficient, CoefficientError, CoefficientId, Slot};
#[cfg(feature = "linalg")]
pub use model::{DampingParts, Derivatives, Model, StiffnessParts};
pub use spec::Spec;

/// The engine behind `brake_model!`: what the macro uses at compile time (plan, exact tables,
/// string helpers) and what the generated code calls at run time (the one summing loop, spec
/// rebuild and coefficient lookup the runtime assembler uses too). Not for hand use.
#[doc(hidden)]
pub mod __private {
    pub use crate::assembly::engine::{
        coefficient_list, rebuild_spec, Baked, BakedModal, BakedTerm, Block, Tables,
    };
    pub use crate::assembly::groups::{GroupedTables, Groups, Run};
    pub use crate::assembly::plan::{Integrand, Part, Plan, TableKey, Term};
    #[cfg(feature = "linalg")]
    pub use crate::assembly::reassembly::Reassembly;
    pub use crate::assembly::tables::{bake, evaluate_one, Method, Table};
    pub use crate::coefficient::{
        find_slot, for_each_value_mut, value_fields, Checked, Field, Owner, Rule, Slot,
    };
    pub use crate::suggest::{did_you_mean, edit_distance};
    #[cfg(feature = "linalg")]
    pub use nalgebra;
    /// The sparse roads for finite-element brakes (modal, POD, exact).
    #[cfg(feature = "linalg")]
    pub mod reduction {
        pub use crate::reduction::{
            certify, exact, lanczos, pod, project, sparse, Qep, ReductionError, Sparse,
        };
    }
}
