//! From a checked spec to matrices: the shared plan, table evaluation, the one summing engine,
//! and the runtime assembler.

pub(crate) mod engine;
pub(crate) mod plan;
#[cfg(feature = "linalg")]
pub mod runtime;
pub(crate) mod tables;

pub use plan::Part;
#[cfg(feature = "linalg")]
pub use runtime::RuntimeModel;
pub use tables::Method;
