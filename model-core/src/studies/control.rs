//! One control for every long study (sweep, map, onset, propensity, convergence): a progress
//! callback, a stop flag (e.g. set by Ctrl-C) and the number of worker threads.

use super::StudyError;
use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Progress, cancellation and thread count of a study; the default reports nothing, never
/// stops and runs on rayon's current pool.
///
/// ```
/// use model_core::studies::Control;
/// use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
/// use std::sync::Arc;
/// let done = Arc::new(AtomicUsize::new(0));
/// let seen = done.clone();
/// let stop = Arc::new(AtomicBool::new(false));
/// let control = Control::new()
///     .with_progress(move |n| {
///         seen.fetch_add(n, Ordering::Relaxed);
///     })
///     .with_stop(stop.clone())
///     .with_threads(2);
/// control.tick(3);
/// assert_eq!(done.load(Ordering::Relaxed), 3);
/// assert!(!control.stopped());
/// stop.store(true, Ordering::Relaxed); // what a Ctrl-C handler does
/// assert!(control.stopped());
/// ```
#[derive(Clone, Default)]
pub struct Control {
    progress: Option<Arc<dyn Fn(usize) + Send + Sync>>,
    stop: Option<Arc<AtomicBool>>,
    threads: Option<usize>,
}

impl Control {
    /// No progress, no stop flag, rayon's current pool.
    pub fn new() -> Control {
        Control::default()
    }

    /// Calls `f` with the number of units (solves; samples in propensity) just finished, from
    /// any worker thread.
    pub fn with_progress(mut self, f: impl Fn(usize) + Send + Sync + 'static) -> Control {
        self.progress = Some(Arc::new(f));
        self
    }

    /// Stops the study once `flag` is set: propensity after the samples in progress, with the
    /// result so far; every other study with [`StudyError::Stopped`] before its next solve.
    pub fn with_stop(mut self, flag: Arc<AtomicBool>) -> Control {
        self.stop = Some(flag);
        self
    }

    /// Runs the study's workers on a pool of `n` threads (0: one per core) instead of rayon's
    /// current pool. Results do not depend on it.
    pub fn with_threads(mut self, n: usize) -> Control {
        self.threads = Some(n);
        self
    }

    /// Reports `n` more finished units.
    pub fn tick(&self, n: usize) {
        if let Some(p) = &self.progress {
            p(n)
        }
    }

    /// Whether a stop was asked for.
    pub fn stopped(&self) -> bool {
        self.stop
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// [`StudyError::Stopped`] once a stop was asked for (studies call it before each solve).
    pub(crate) fn check(&self) -> Result<(), StudyError> {
        match self.stopped() {
            true => Err(StudyError::Stopped),
            false => Ok(()),
        }
    }

    /// Runs `job` on the thread pool this control asks for (rayon's current one by default).
    pub(crate) fn install<T: Send>(
        &self,
        job: impl FnOnce() -> Result<T, StudyError> + Send,
    ) -> Result<T, StudyError> {
        match self.threads {
            None => job(),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| StudyError::Invalid(format!("starting {n} worker threads: {e}")))?
                .install(job),
        }
    }
}

impl fmt::Debug for Control {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Control")
            .field("progress", &self.progress.is_some())
            .field("stop", &self.stop.is_some())
            .field("threads", &self.threads)
            .finish()
    }
}

impl PartialEq for Control {
    /// Two controls are equal when they share the same callback and flag (or have none) and
    /// ask for the same threads.
    fn eq(&self, other: &Control) -> bool {
        let same = |a: Option<&Arc<dyn Fn(usize) + Send + Sync>>,
                    b: Option<&Arc<dyn Fn(usize) + Send + Sync>>| match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        let flags = match (&self.stop, &other.stop) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        same(self.progress.as_ref(), other.progress.as_ref())
            && flags
            && self.threads == other.threads
    }
}
