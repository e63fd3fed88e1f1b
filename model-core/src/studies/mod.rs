//! Studies that explain squeal, on any [`Model`](crate::Model) (generated or runtime). Each
//! returns plain data; printing and plotting are the caller's business.
//!
//! - [`sweep`](mod@sweep): a runtime coefficient swept with mode tracking (root locus, paper Fig. 6),
//!   onset values and coalescence points;
//! - [`convergence`](mod@convergence): frequencies and growth rates against test-function counts (Figs. 4, 5);
//! - [`mechanism`]: solutions with `K_FF` or `K_LD` removed, Frobenius norms (eq. 15, section 3.3);
//! - [`sensitivity`]: `ds/dp` of every mode to every runtime coefficient (left and right vectors);
//! - [`shapes`]: deflection of every body over one cycle (Fig. 7) and the basis trust flag;
//! - [`stability_map`](mod@stability_map): the largest growth rate on a grid of two coefficients.
//!
//! Every list of modes in the studies is sorted by [`crate::modes::fast::by_frequency`].

pub mod convergence;
pub mod mechanism;
pub mod sensitivity;
pub mod shapes;
pub mod stability_map;
pub mod sweep;

pub use convergence::{convergence, Convergence, ConvergencePoint};
pub use mechanism::{mechanism_split, MechanismSplit};
pub use sensitivity::{sensitivities, Sensitivity};
pub use shapes::{deflection_shapes, trust, BodyShape, DeflectionShape, Trust};
pub use stability_map::{stability_map, StabilityMap};
pub use sweep::{sweep, Coalescence, CoalescenceKind, Sweep, SweepOptions, Track};

use crate::check::Problems;
use crate::model::UnknownCoefficient;
use crate::modes::SolveError;

/// Why a study could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A coefficient name the model does not know.
    #[error(transparent)]
    Coefficient(#[from] UnknownCoefficient),
    /// The eigen-solution failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A spec built by the study did not validate.
    #[error(transparent)]
    Spec(#[from] Problems),
    /// The study's own inputs are unusable (the message says which and why).
    #[error("{0}")]
    Invalid(String),
}
