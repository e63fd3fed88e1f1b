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

// The facade: the four public modules below and the re-exports after them are the whole API a
// front end (the CLI, the Python package, a downstream crate) needs. The stages behind them are
// private; the macro's generated code, the CLI's internals and the tests reach them through
// `__private`, which is not part of the API.
pub mod brakes;
#[cfg(feature = "linalg")]
pub mod modes;
#[cfg(feature = "linalg")]
mod reduction;
pub mod spec;
#[cfg(feature = "linalg")]
pub mod studies;

mod assembly;
mod basis;
mod brake;
mod check;
mod coefficient;
mod integrals;
#[cfg(feature = "linalg")]
mod matrix_model;
#[cfg(feature = "linalg")]
mod model;
mod suggest;
mod units;
mod variant;

pub use assembly::Method;
#[cfg(feature = "linalg")]
pub use assembly::RuntimeModel;
#[cfg(feature = "linalg")]
pub use brake::{
    parse_spec, read_spec, Brake, BuiltIn, LoadError, Override, Overrides, Setting, Source,
};
pub use check::{Problem, Problems};
pub use coefficient::{Checked, Coefficient, CoefficientError, CoefficientId, Rule, Slot};
#[cfg(feature = "linalg")]
pub use matrix_model::{MatrixModel, MatrixModelError, MatrixPart};
// A coefficient's dimension and SI unit, by name: what a front end needs to take a value as a
// quantity (`"1.2e10 N/m^2"`) after the brake is open (the Python package's `set`).
#[cfg(feature = "linalg")]
pub use brake::fields::{dimension_of, unit_of};
#[cfg(feature = "linalg")]
pub use model::{BodyDofs, BodyTag, DampingParts, Derivatives, Layout, Model, StiffnessParts};
pub use spec::Spec;
// The quantity reader those units go with (`"250 mm"` to 0.25 m).
pub use units::{parse as parse_quantity, Dimension, Quantity, UnitError};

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

    // The stages behind the facade, by their module paths, for the CLI's own formatting, the
    // macro's generated code and the tests of the internals.
    /// Stages: assembly.
    pub mod assembly {
        pub use crate::assembly::*;
    }
    /// Stages: test functions.
    pub mod basis {
        pub use crate::basis::*;
    }
    /// The one brake type's reader and field table.
    pub mod brake {
        pub use crate::brake::*;
    }
    /// Stages: validation.
    pub mod check {
        pub use crate::check::*;
    }
    /// Coefficient identity and rules.
    pub mod coefficient {
        pub use crate::coefficient::*;
    }
    /// Stages: integrals.
    pub mod integrals {
        pub use crate::integrals::*;
    }
    /// Brakes given as matrices.
    #[cfg(feature = "linalg")]
    pub mod matrix_model {
        pub use crate::matrix_model::*;
    }
    /// The model trait's types.
    #[cfg(feature = "linalg")]
    pub mod model {
        pub use crate::model::*;
    }
    /// Units of measure.
    pub mod units {
        pub use crate::units::*;
    }
    /// Variant files.
    pub mod variant {
        pub use crate::variant::*;
    }
    /// The eigen-solver's stages behind [`crate::modes`].
    #[cfg(feature = "linalg")]
    pub mod modes {
        pub use crate::modes::*;
        // The old flat surface of `modes`, for the tests and benches of the eigen stages.
        pub use crate::modes::certify::Problem;
        pub use crate::modes::classify::{disc_wave, nearest_assignment, s_from_nu};
        pub use crate::modes::damped::{damped_eigenvalues, solve_damped};
        pub use crate::modes::standard::{MassMetric, StandardForm};
        /// [`crate::modes`]'s `certify` stage.
        pub mod certify {
            pub use crate::modes::certify::*;
        }
        /// [`crate::modes`]'s `classify` stage.
        pub mod classify {
            pub use crate::modes::classify::*;
        }
        /// [`crate::modes`]'s `contrast` stage.
        pub mod contrast {
            pub use crate::modes::contrast::*;
        }
        /// [`crate::modes`]'s `damped` stage.
        pub mod damped {
            pub use crate::modes::damped::*;
        }
        /// [`crate::modes`]'s `eigen` stage.
        pub mod eigen {
            pub use crate::modes::eigen::*;
        }
        /// [`crate::modes`]'s `error` stage.
        pub mod error {
            pub use crate::modes::error::*;
        }
        /// [`crate::modes`]'s `schur` stage.
        pub mod schur {
            pub use crate::modes::schur::*;
        }
        /// [`crate::modes`]'s `standard` stage.
        pub mod standard {
            pub use crate::modes::standard::*;
        }
    }
    /// The studies' stages behind [`crate::studies`].
    #[cfg(feature = "linalg")]
    pub mod studies {
        pub use crate::studies::*;
        /// [`crate::studies`]'s `control` stage.
        pub mod control {
            pub use crate::studies::control::*;
        }
        /// [`crate::studies`]'s `convergence` stage.
        pub mod convergence {
            pub use crate::studies::convergence::*;
        }
        /// [`crate::studies`]'s `mechanism` stage.
        pub mod mechanism {
            pub use crate::studies::mechanism::*;
        }
        /// [`crate::studies`]'s `onset` stage.
        pub mod onset {
            pub use crate::studies::onset::*;
        }
        /// [`crate::studies`]'s `paradox` stage.
        pub mod paradox {
            pub use crate::studies::paradox::*;
        }
        /// [`crate::studies`]'s `propensity` stage.
        pub mod propensity {
            pub use crate::studies::propensity::*;
        }
        /// [`crate::studies`]'s `sensitivity` stage.
        pub mod sensitivity {
            pub use crate::studies::sensitivity::*;
        }
        /// [`crate::studies`]'s `shapes` stage.
        pub mod shapes {
            pub use crate::studies::shapes::*;
        }
        /// [`crate::studies`]'s `stability_map` stage.
        pub mod stability_map {
            pub use crate::studies::stability_map::*;
        }
        /// [`crate::studies`]'s `sweep` stage.
        pub mod sweep {
            pub use crate::studies::sweep::*;
        }
    }
    #[cfg(feature = "linalg")]
    pub use nalgebra;
    /// The sparse roads for finite-element brakes (modal, POD, exact).
    #[cfg(feature = "linalg")]
    pub mod reduction {
        pub use crate::reduction::{
            certify, exact, lanczos, market, pod, project, sparse, Qep, ReductionError, Sparse,
        };
    }
}
