//! Studies that explain squeal, on any [`Model`] (generated, runtime or matrices). Each
//! returns plain data; printing and plotting are the caller's business.
//!
//! - [`sweep()`]: a runtime coefficient swept with mode tracking (root locus, paper Fig. 6),
//!   onset values and coalescence points;
//! - [`convergence()`]: frequencies and growth rates against test-function counts (Figs. 4, 5);
//! - [`mechanism_split`]: solutions with `K_FF` or `K_LD` removed, Frobenius norms (eq. 15,
//!   section 3.3);
//! - [`sensitivities`]: `ds/dp` of every mode to every runtime coefficient (left and right
//!   vectors);
//! - [`deflection_shapes`]: deflection of every body over one cycle (Fig. 7) and the basis trust
//!   flag;
//! - [`stability_map()`]: the largest growth rate on a grid of two coefficients;
//! - [`onsets`]: exact onsets along one coefficient, and [`stability_boundary`] against a second;
//! - [`paradox()`]: the onsets as disc and pad damping go to zero (destabilisation paradox);
//! - [`propensity()`]: the probability of squeal under declared scatter of the coefficients.
//!
//! Every study takes its coefficients as [`Slot`]s and a [`Control`] (progress, stop, threads).
//! Every list of modes in the studies is sorted by [`crate::modes::by_frequency`].

pub(crate) mod control;
pub(crate) mod convergence;
pub(crate) mod mechanism;
pub(crate) mod onset;
pub(crate) mod paradox;
pub(crate) mod propensity;
pub(crate) mod sensitivity;
pub(crate) mod shapes;
pub(crate) mod stability_map;
pub(crate) mod sweep;

pub use control::Control;
pub use convergence::{convergence, convergence_with, Convergence, ConvergencePoint};
pub use mechanism::{mechanism_split, MechanismSplit};
pub use onset::{
    onsets, stability_boundary, BoundaryBranch, Onset, OnsetOptions, Onsets, StabilityBoundary,
};
pub use paradox::{paradox, DampingPath, Paradox, ParadoxOptions, ParadoxPath};
pub use propensity::{
    parse_vary, propensity, Criterion, Distribution, Estimate, Method, Propensity,
    PropensityOptions, SampleRecord, Scatter, ScatterError, SobolIndex,
};
pub use sensitivity::{sensitivities, Road, Sensitivity};
pub use shapes::{deflection_shapes, trust, BodyShape, DeflectionShape, Trust};
pub use stability_map::{stability_map, stability_map_with, MapOptions, StabilityMap};
pub use sweep::{
    sweep, Coalescence, CoalescenceKind, Crossing, CrossingKind, EventSearch, Sweep, SweepOptions,
    Track, WaveSample,
};

use crate::check::Problems;
use crate::coefficient::{Admitted, CoefficientError, Slot};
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
    /// The study's [`Control`] asked it to stop (e.g. Ctrl-C) before it finished.
    #[error("stopped before the study finished")]
    Stopped,
}

/// Runs `job(model, k)` for every `k` in `0..count` on rayon's current pool and returns the
/// results in `k` order. Each worker runs on its own clone of `model` (one clone per thread,
/// not per rayon split) and takes the next `k` as it is free, so that items of unequal cost and
/// cores of unequal speed (a shared machine) still keep every thread busy to the end. The
/// result does not depend on the thread count when `job` depends only on `k` (it sets every
/// coefficient it reads). After an error no worker starts another item; the error of the
/// smallest `k` that failed is returned.
pub(crate) fn par_each<M, T, F>(model: &M, count: usize, job: F) -> Result<Vec<T>, StudyError>
where
    M: Model + Clone,
    T: Send,
    F: Fn(&mut M, usize) -> Result<T, StudyError> + Sync,
{
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let workers = rayon::current_num_threads().clamp(1, count.max(1));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let batches: Vec<Vec<(usize, Result<T, StudyError>)>> = (0..workers)
        .into_par_iter()
        .map(|_| {
            let mut m = model.clone();
            let mut done = Vec::new();
            while !failed.load(Ordering::Relaxed) {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= count {
                    break;
                }
                let r = job(&mut m, k);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                done.push((k, r));
            }
            done
        })
        .collect();
    let mut slots: Vec<Option<Result<T, StudyError>>> = (0..count).map(|_| None).collect();
    for (k, r) in batches.into_iter().flatten() {
        slots[k] = Some(r);
    }
    // Items are taken in `k` order and every one taken is finished, so an item not run comes
    // after one that failed: in `k` order the first error is met before any gap.
    let mut out = Vec::with_capacity(count);
    for r in slots {
        match r {
            Some(r) => out.push(r?),
            None => {
                return Err(StudyError::Invalid(
                    "an item of a parallel study was not run".into(),
                ))
            }
        }
    }
    Ok(out)
}

/// Checks every one of `values` (at least one) against the rule of the coefficient at `slot`,
/// once: the study's one rule check. Returns the range they span, inside which the study then
/// sets values ([`put`]) without checking again (every rule is an interval).
pub(crate) fn admit<M: Model + ?Sized>(
    model: &M,
    slot: Slot,
    values: &[f64],
) -> Result<Admitted, StudyError> {
    let mut range: Option<Admitted> = None;
    for &v in values {
        let c = model.check(slot, v)?;
        range = Some(match range {
            None => Admitted::of(c),
            Some(r) => r.with(c),
        });
    }
    range.ok_or_else(|| StudyError::Invalid("a study needs at least one value".into()))
}

/// Sets `value` of the coefficient of `range`, a value inside the range the study checked up
/// front (so not checked again).
pub(crate) fn put<M: Model + ?Sized>(
    model: &mut M,
    range: &Admitted,
    value: f64,
) -> Result<(), StudyError> {
    match range.at(value) {
        Some(c) => {
            model.apply(c);
            Ok(())
        }
        None => Err(StudyError::Invalid(format!(
            "{value} lies outside the values the study checked"
        ))),
    }
}

/// The name of the coefficient at `slot`, for results and messages (an error when the model
/// has no coefficient there).
pub(crate) fn coefficient_name<M: Model + ?Sized>(
    model: &M,
    slot: Slot,
) -> Result<String, StudyError> {
    let known = model.coefficients();
    let count = known.len();
    known
        .into_iter()
        .nth(slot.index())
        .map(|c| c.name)
        .ok_or(StudyError::Coefficient(CoefficientError::NoSlot {
            index: slot.index(),
            count,
        }))
}

/// Eigenvalues `s` of `model` at its current coefficients, sorted by frequency: the one solve
/// every sweep, map and onset search runs per point.
pub(crate) fn point_values<M: Model + ?Sized>(model: &M) -> Result<Vec<Complex64>, StudyError> {
    Ok(crate::modes::eigenvalues_of(model)?)
}

#[cfg(test)]
mod par_each_tests {
    use super::*;
    use crate::{brakes, RuntimeModel};

    /// Results come back in item order on any thread count, and of several failing items the
    /// one with the smallest index is reported.
    #[test]
    fn results_in_order_and_the_first_error() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let all = pool
                .install(|| {
                    par_each(&model, 50, |m, k| {
                        let mu = m.slot("mu")?;
                        m.set(mu, k as f64 * 0.01)?;
                        Ok(m.coefficients()
                            .iter()
                            .find(|c| c.name == "mu")
                            .unwrap()
                            .value)
                    })
                })
                .unwrap();
            let expected: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
            assert_eq!(all, expected, "{threads} threads");
            let failing = pool.install(|| {
                par_each(&model, 50, |_, k| match k {
                    7 | 30 => Err(StudyError::Invalid(format!("item {k}"))),
                    _ => Ok(k),
                })
            });
            match failing {
                Err(StudyError::Invalid(e)) => assert_eq!(e, "item 7", "{threads} threads"),
                other => panic!("{threads} threads: {other:?}"),
            }
            assert_eq!(
                pool.install(|| par_each(&model, 0, |_, k| Ok(k))).unwrap(),
                vec![]
            );
        }
    }
}
