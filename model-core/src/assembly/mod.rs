//! From a checked spec to matrices: the shared plan, table evaluation, and the runtime assembler.

pub mod plan;
#[cfg(feature = "linalg")]
pub mod runtime;
pub mod tables;

pub use plan::{Integrand, Part, Plan, Term};
#[cfg(feature = "linalg")]
pub use runtime::RuntimeModel;
pub use tables::{Method, Table};
