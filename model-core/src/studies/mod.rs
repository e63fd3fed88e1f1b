//! Studies that explain squeal, on any [`Model`](crate::Model) (generated or runtime). Each
//! returns plain data; printing and plotting are the caller's business.
//!
//! - [`sweep`](mod@sweep): a runtime coefficient swept with mode tracking (root locus, paper Fig. 6),
//!   onset values and coalescence points;
//! - [`convergence`](mod@convergence): frequencies and growth rates against test-function counts (Figs. 4, 5);
//! - [`mechanism`]: solutions with `K_FF` or `K_LD` removed, Frobenius norms (eq. 15, section 3.3);
//! - [`sensitivity`]: `ds/dp` of every mode to every runtime coefficient (left and right vectors);
//! - [`shapes`]: deflection of every body over one cycle (Fig. 7) and the basis trust flag;
//! - [`stability_map`](mod@stability_map): the largest growth rate on a grid of two coefficients;
//! - [`onset`]: exact onsets along one coefficient and the stability boundary against a second;
//! - [`paradox`](mod@paradox): the onsets as disc and pad damping go to zero (destabilisation paradox).
//!
//! Every list of modes in the studies is sorted by [`crate::modes::by_frequency`].

pub mod convergence;
pub mod mechanism;
pub mod onset;
pub mod paradox;
pub mod propensity;
pub mod sensitivity;
pub mod shapes;
pub mod stability_map;
pub mod sweep;

pub use convergence::{convergence, Convergence, ConvergencePoint};
pub use mechanism::{mechanism_split, MechanismSplit};
pub use onset::{
    onsets, stability_boundary, BoundaryBranch, Onset, OnsetOptions, Onsets, StabilityBoundary,
};
pub use paradox::{paradox, DampingPath, Paradox, ParadoxOptions, ParadoxPath};
pub use sensitivity::{sensitivities, Sensitivity};
pub use shapes::{deflection_shapes, trust, BodyShape, DeflectionShape, Trust};
pub use stability_map::{stability_map, stability_map_with, MapOptions, StabilityMap};
pub use sweep::{
    sweep, Coalescence, CoalescenceKind, Crossing, CrossingKind, EventSearch, Progress, Sweep,
    SweepOptions, Track, WaveSample,
};

use crate::check::Problems;
use crate::coefficient::CoefficientError;
use crate::model::Model;
use crate::modes::SolveError;
use num_complex::Complex64;

/// Why a study could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A coefficient the model does not know, or a value its rule refuses.
    #[error(transparent)]
    Coefficient(#[from] CoefficientError),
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

/// Eigenvalues `s` of `model` at its current coefficients, sorted by frequency: the one solve
/// every sweep, map and onset search runs per point.
pub(crate) fn point_values<M: Model + ?Sized>(model: &M) -> Result<Vec<Complex64>, StudyError> {
    Ok(crate::modes::eigenvalues_of(model)?)
}
