//! Any brake, opened with one call: a built-in parameter set, a TOML spec file or text, or a
//! manifest of matrices, with overrides; read, checked and assembled into one [`crate::Model`].
//!
//! ```no_run
//! use model_core::{Brake, Source};
//! use model_core::Model;
//! let brake = Brake::open(Source::SpecFile("my_brake.toml".into()))?;
//! println!("{} dofs", brake.ndof());
//! # Ok::<(), model_core::LoadError>(())
//! ```
//!
//! Every file is read by [`reader`], which refuses anything but a regular file under a size
//! limit and records the input set. A TOML file that does not describe a brake gets every
//! problem the reader can find ([`parse_spec`]); the unit of each coefficient comes from the
//! spec's field table ([`fields`]).

// Without `linalg` (the proc-macro's build) only the reader compiles: variant bases are read
// at compile time too.
#[cfg(feature = "linalg")]
mod error;
#[cfg(feature = "linalg")]
pub mod fields;
#[cfg(feature = "linalg")]
mod model;
#[cfg(feature = "linalg")]
mod overrides;
pub mod reader;
#[cfg(feature = "linalg")]
mod templates;
#[cfg(feature = "linalg")]
mod toml_reader;

#[cfg(feature = "linalg")]
pub use error::{LoadError, Override};
#[cfg(feature = "linalg")]
pub use overrides::{Overrides, Setting};
pub use reader::{files_read, shown, FileId};
#[cfg(feature = "linalg")]
pub use toml_reader::{parse_spec, MAX_PROBLEMS};

#[cfg(feature = "linalg")]
mod open;
#[cfg(feature = "linalg")]
pub use open::{read_spec, Brake, BuiltIn, Source, MAX_SPEC_BYTES};
