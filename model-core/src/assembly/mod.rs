//! From a checked spec to matrices: the shared plan, table evaluation, the grouped summing
//! engine (`K(p) = sum_g c_g(p) T_g`), re-assembly buffers and the runtime assembler.

#[cfg(feature = "linalg")]
pub(crate) mod bilinear;
pub(crate) mod engine;
pub mod groups;
pub(crate) mod plan;
#[cfg(feature = "linalg")]
pub mod reassembly;
#[cfg(feature = "linalg")]
pub mod runtime;
pub(crate) mod tables;

pub use groups::{GroupedTables, Groups, Run};
pub use plan::Part;
#[cfg(feature = "linalg")]
pub use reassembly::Reassembly;
#[cfg(feature = "linalg")]
pub use runtime::RuntimeModel;
pub use tables::Method;
