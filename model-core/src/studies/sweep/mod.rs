//! Parameter sweep of one runtime coefficient with mode tracking (root locus, paper Fig. 6).
//!
//! **Tracking.** Tracks are numbered by the mode order (by frequency) at the first value. Each
//! step from one value to the next assigns every track one eigenvalue of the next point:
//! 1. *eigenvalue continuity*: each track's `s` is predicted by linear extrapolation of its last
//!    step; a track takes the nearest eigenvalue when that one is unclaimed and at most
//!    `eigen_margin` times as far as the second nearest;
//! 2. *eigenvector continuity*: tracks left ambiguous by 1 (and every track when
//!    `vectors_everywhere` is set) are matched by the modal assurance criterion
//!    `MAC = |x_a^H x_b|^2 / (|x_a|^2 |x_b|^2)` between the step's two points; a MAC match is
//!    decisive when the best MAC is at least `mac_min` and the second best at most half of it.
//!    With both criteria decisive and disagreeing, the step is ambiguous;
//! 3. *adaptive refinement*: an ambiguous step is halved (up to `max_refine` times) and both
//!    halves tracked; the extra points appear in [`Sweep::values`] with `on_grid = false`.
//!    A step still ambiguous at the deepest level takes the nearest free eigenvalues and is
//!    listed in [`Sweep::unresolved`] (this happens at exceptional points, where two modes
//!    share one eigenvector and identity is a convention).
//!
//! **The fast road** (the default): vectors are computed only where step 2 needs them, so a
//! sweep costs about one eigenvalue-only solve per point. The disc wave (nodal diameters and
//! travelling direction) is computed only where it is reported ([`Track::samples`]): at each
//! track's first and last value, at the growth peak of every track that turns unstable, and at
//! every onset, restabilization and coalescence ([`Track::crossings`]); each from one vector solve
//! at that value, shared by the tracks that need it there. With `vectors_everywhere` every point
//! gets vectors, MAC on every step and a wave on every track point ([`Track::waves`]).
//!
//! **Bounded memory.** The grid is solved in half chunks of [`CHUNK`] / 2 points and tracked as
//! it comes; at most two half chunks are held (one tracked while the next is solved) and only
//! the current point's vectors are kept beyond them, so peak memory is the result (`s` of every
//! track at every value, 16 bytes each) plus one chunk, whatever the number of values.
//! **Parallel**: the points of a half chunk are solved with rayon, each worker on its own clone
//! of the model, while the previous half chunk is tracked (serially, in a fixed order, on its
//! own clone); then the event refinements and the wave samples are solved in one parallel
//! batch. A parallel sweep is bit-identical to a serial one whatever the thread count.
//!
//! **Events.** A track turns unstable (an *onset*) or stable again (a *restabilization*)
//! between two values where [`is_unstable`] changes. When another track is its mirror
//! (`-sigma + i omega`, same frequency) at the unstable end, the event is a *coalescence* of the
//! two (flutter): a merge or, the reverse, a split. Every event is refined inside its step to
//! `event_tolerance` relative in the coefficient, by bracketed root finding on a level function
//! of the tracked mode(s) (below), re-identified at each trial value by nearest assignment to the
//! interpolated tracks, at most [`MAX_EVENT_ITERATIONS`] solves an event
//! ([`EventSearch::Interpolation`], the default): the level is known without a solve at the
//! bracket's ends and at the [`NEIGHBOURS`] grid values either side (the tracks there), so the
//! first estimate is the zero of the inverse interpolant through them (`v` as a polynomial in
//! the level, points keeping the level monotone); once the change from dropping the farthest
//! point is within a fifth of the tolerance, two solves 0.4 tolerance either side of the
//! estimate close the bracket (usually two solves an event on a fine grid), otherwise the
//! estimate itself is solved and the interpolation repeated; an iteration that with the one
//! before it did not halve the bracket is followed by a bisection. The value reported is the
//! secant of the final bracket. [`EventSearch::Bisection`] bisects to the tolerance instead
//! (the tests' independent road). The level functions:
//! - an event of a mode that is damped on its stable side (`Re s < -DAMPED_RELATIVE |s|` there,
//!   beyond round-off): the zero of `Re s` of the tracked mode, found from the last value where
//!   `Re s < 0` (the threshold of [`is_unstable`] is for round-off on neutral modes; a damped
//!   mode crosses `Re s = 0` itself, and that is the onset reported, also when a near-mirror
//!   partner makes it a coalescence);
//! - a coalescence of neutral (undamped) modes: the zero of `Re (s_a - s_b)^2`, analytic and
//!   simple through the exceptional point (negative while the two are neutral at different
//!   frequencies, `4 sigma^2` after the merge);
//! - an event of an undamped (neutral) mode: bisection on [`is_unstable`] itself.

mod events;
mod refinement;
#[cfg(test)]
mod tests;
mod tracking;

pub use refinement::NEIGHBOURS;

use super::{admit, coefficient_name, par_each, point_values, put, Control, StudyError};
use crate::coefficient::{Admitted, Slot};
use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, frequency_hz, is_unstable, DiscWave};
use crate::modes::{by_frequency, nearest_assignment, solve_model, Want};
use events::events_and_waves;
use nalgebra::DMatrix;
use num_complex::Complex64;
use tracking::{vectors_for, Tracker};

/// Most solved grid points held at once: two half chunks, one tracked while the next is solved
/// (in parallel), then dropped.
pub const CHUNK: usize = 256;

/// Decay `-Re s / |s|` above which a mode counts as damped rather than neutral with round-off
/// (both eigen roads put neutral modes within about 1e-15 of the imaginary axis).
pub const DAMPED_RELATIVE: f64 = 1e-12;

/// Most solves spent refining one event.
pub const MAX_EVENT_ITERATIONS: usize = 100;

/// Most halvings of an ambiguous step that [`SweepOptions::max_refine`] may ask for (each
/// level can double the solves of a step).
pub const MAX_REFINE_LIMIT: u32 = 20;

/// How a sweep tracks modes.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOptions {
    /// Compute eigenvectors at every point: MAC on every step and the disc wave on every track
    /// point ([`Track::waves`]). Off: vectors only where eigenvalue continuity is ambiguous and
    /// where a wave is reported ([`Track::samples`]).
    pub vectors_everywhere: bool,
    /// Most halvings of one ambiguous step (at most [`MAX_REFINE_LIMIT`]).
    pub max_refine: u32,
    /// Solve the grid points in parallel (rayon's current pool).
    pub parallel: bool,
    /// Eigenvalue match: nearest distance at most this fraction of the second nearest.
    pub eigen_margin: f64,
    /// MAC match: smallest best MAC that counts as decisive.
    pub mac_min: f64,
    /// Relative tolerance in the coefficient to which onsets and coalescences are refined.
    pub event_tolerance: f64,
    /// How events are refined inside their step (both reach `event_tolerance`).
    pub event_search: EventSearch,
    /// Progress (ticked as solves finish: the grid, refinement points, events, vectors), the
    /// stop flag and the thread count.
    pub control: Control,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            vectors_everywhere: false,
            max_refine: 6,
            parallel: true,
            eigen_margin: 0.3,
            mac_min: 0.8,
            event_tolerance: 1e-9,
            event_search: EventSearch::Interpolation,
            control: Control::default(),
        }
    }
}

/// How an event is refined inside its step (module docs, *Events*).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventSearch {
    /// Inverse interpolation through the bracket and its grid neighbours, closed by two solves
    /// a quarter tolerance either side of the estimate (bisection when that stalls): about two
    /// solves per event on a fine grid.
    Interpolation,
    /// Plain bisection to the tolerance, the midpoint reported: slow (about 30 solves per event
    /// at 1e-9), kept as the independent road the tests hold the interpolation to.
    Bisection,
}

impl SweepOptions {
    /// Checks the options (every one bounds some loop).
    pub(crate) fn check(&self) -> Result<(), StudyError> {
        let bad = |what: &str| Err(StudyError::Invalid(format!("sweep options: {what}")));
        if self.max_refine > MAX_REFINE_LIMIT {
            return bad(&format!(
                "max_refine = {} is above {MAX_REFINE_LIMIT}",
                self.max_refine
            ));
        }
        if !(self.eigen_margin > 0.0 && self.eigen_margin <= 1.0) {
            return bad(&format!(
                "eigen_margin = {} must be in (0, 1]",
                self.eigen_margin
            ));
        }
        if !(self.mac_min > 0.0 && self.mac_min <= 1.0) {
            return bad(&format!("mac_min = {} must be in (0, 1]", self.mac_min));
        }
        if !(self.event_tolerance >= 1e-15 && self.event_tolerance < 1.0) {
            return bad(&format!(
                "event_tolerance = {} must be in [1e-15, 1)",
                self.event_tolerance
            ));
        }
        Ok(())
    }
}

/// Which way a track crosses the stability boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrossingKind {
    /// The mode turns unstable.
    Onset,
    /// The mode turns stable again.
    Restabilization,
}

/// A refined onset or restabilization of one track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Coefficient value, refined to the sweep's `event_tolerance`.
    pub value: f64,
    /// Onset or restabilization.
    pub kind: CrossingKind,
    /// `s` of the track at `value`, 1/s (for a coalescence: the growing root of the pair).
    pub s: Complex64,
    /// `Im s / 2 pi` at `value`, Hz.
    pub frequency_hz: f64,
    /// Disc wave of the track at `value` (None: the model has no disc or the mode does not
    /// move it).
    pub wave: Option<DiscWave>,
    /// The other track when the crossing is a coalescence (merge or split).
    pub partner: Option<usize>,
    /// Index `k` of the step `values[k]..values[k + 1]` that holds the crossing.
    pub step: usize,
}

/// The disc wave of a track at one of [`Sweep::values`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveSample {
    /// Index into [`Sweep::values`].
    pub index: usize,
    /// The wave (None: no disc, or the mode does not move it).
    pub wave: Option<DiscWave>,
}

/// One tracked mode along a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// `s` at each of [`Sweep::values`], 1/s.
    pub s: Vec<Complex64>,
    /// Disc wave at each value (empty unless `vectors_everywhere`).
    pub waves: Vec<Option<DiscWave>>,
    /// Disc wave where it is reported: the first and last value, the growth peak when the
    /// track turns unstable, by increasing index (also filled with `vectors_everywhere`).
    pub samples: Vec<WaveSample>,
    /// Refined onsets and restabilizations, in sweep order, each with its wave.
    pub crossings: Vec<Crossing>,
    /// Values where the mode turns unstable (a merge value when it starts by coalescence).
    pub onsets: Vec<f64>,
    /// Values where the mode turns stable again.
    pub restabilizations: Vec<f64>,
}

impl Track {
    /// Frequency in Hz at each value.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.s.iter().map(|&s| frequency_hz(s)).collect()
    }

    /// Growth rate `Re s` at each value, 1/s.
    pub fn growth_rates(&self) -> Vec<f64> {
        self.s.iter().map(|s| s.re).collect()
    }

    /// Whether the mode is unstable at value index `i`.
    pub fn unstable_at(&self, i: usize) -> bool {
        is_unstable(self.s[i])
    }

    /// First value where the mode turns unstable.
    pub fn onset(&self) -> Option<f64> {
        self.onsets.first().copied()
    }

    /// Index of the largest growth rate.
    pub fn peak(&self) -> usize {
        (0..self.s.len())
            .max_by(|&a, &b| self.s[a].re.total_cmp(&self.s[b].re))
            .unwrap_or(0)
    }

    /// The disc wave at value index `i` when it was computed there ([`Track::waves`] or
    /// [`Track::samples`]); None also when the mode does not move a disc.
    pub fn wave_at(&self, i: usize) -> Option<DiscWave> {
        if let Some(w) = self.waves.get(i) {
            return *w;
        }
        self.samples
            .binary_search_by_key(&i, |w| w.index)
            .ok()
            .and_then(|k| self.samples[k].wave)
    }

    /// The onsets with their frequency and wave.
    pub fn onset_crossings(&self) -> impl Iterator<Item = &Crossing> {
        self.crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
    }
}

/// Two tracks meeting at one frequency.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoalescenceKind {
    /// Two neutral modes merge into a flutter pair (one grows).
    Merge,
    /// A flutter pair splits into two neutral modes.
    Split,
}

impl CoalescenceKind {
    /// `merge` or `split`, as tables and JSON print it.
    pub fn name(self) -> &'static str {
        match self {
            CoalescenceKind::Merge => "merge",
            CoalescenceKind::Split => "split",
        }
    }
}

/// A coalescence (exceptional point) between two tracks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coalescence {
    /// Coefficient value of the exceptional point, refined to the sweep's `event_tolerance`.
    pub value: f64,
    /// Both partners (indices into [`Sweep::tracks`]): the growing one first.
    pub tracks: [usize; 2],
    /// Frequency where they meet, Hz (at `value`).
    pub frequency_hz: f64,
    /// Merge or split.
    pub kind: CoalescenceKind,
    /// Disc wave of the pair at `value`.
    pub wave: Option<DiscWave>,
}

/// The result of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Name of the swept coefficient.
    pub coefficient: String,
    /// Every value solved: the grid and the refinement points, in sweep order.
    pub values: Vec<f64>,
    /// Whether each value is one of the given grid values.
    pub on_grid: Vec<bool>,
    /// Tracks, numbered by frequency order at the first value.
    pub tracks: Vec<Track>,
    /// Merges and splits, in sweep order.
    pub coalescences: Vec<Coalescence>,
    /// Number of refinement points added.
    pub refinements: usize,
    /// Number of points whose eigenvectors were computed (tracking, events and waves).
    pub vector_solves: usize,
    /// Start values of steps still ambiguous at the deepest refinement.
    pub unresolved: Vec<f64>,
}

impl Sweep {
    /// Index of the value nearest `value`.
    pub fn index_of(&self, value: f64) -> usize {
        (0..self.values.len())
            .min_by(|&a, &b| {
                (self.values[a] - value)
                    .abs()
                    .total_cmp(&(self.values[b] - value).abs())
            })
            .unwrap_or(0)
    }

    /// The track whose frequency at the value nearest `value` is nearest `hz` (unstable tracks
    /// first when `unstable` is set).
    pub fn track_near(&self, value: f64, hz: f64, unstable: bool) -> Option<usize> {
        let i = self.index_of(value);
        (0..self.tracks.len())
            .filter(|&t| !unstable || self.tracks[t].unstable_at(i))
            .min_by(|&a, &b| {
                let fa = (frequency_hz(self.tracks[a].s[i]) - hz).abs();
                let fb = (frequency_hz(self.tracks[b].s[i]) - hz).abs();
                fa.total_cmp(&fb)
            })
    }

    /// Indices of the grid values (not refinement points).
    pub fn grid_indices(&self) -> Vec<usize> {
        (0..self.values.len())
            .filter(|&i| self.on_grid[i])
            .collect()
    }

    /// Tracks that are unstable at some value.
    pub fn unstable_tracks(&self) -> Vec<usize> {
        (0..self.tracks.len())
            .filter(|&t| self.tracks[t].s.iter().any(|&s| is_unstable(s)))
            .collect()
    }
}

/// One solved point.
#[derive(Clone, Debug)]
struct Snapshot {
    value: f64,
    s: Vec<Complex64>,
    x: Option<DMatrix<Complex64>>,
}

fn solve_point<M: Model>(
    model: &mut M,
    range: &Admitted,
    value: f64,
    vectors: bool,
    control: &Control,
) -> Result<Snapshot, StudyError> {
    control.check()?;
    put(model, range, value)?;
    let s = point_values(model)?;
    let x = if vectors {
        Some(vectors_for(model, &s)?)
    } else {
        None
    };
    control.tick(1);
    Ok(Snapshot { value, s, x })
}

/// Checks that `values` are finite and strictly monotone and that the rule of the coefficient at
/// `slot` admits each of them, once (before any solve, so a bad value is reported at once):
/// the range every later point of the study lies in. Also returns the coefficient's name.
pub(crate) fn check_values<M: Model + ?Sized>(
    model: &M,
    slot: Slot,
    values: &[f64],
    what: &str,
) -> Result<(Admitted, String), StudyError> {
    let name = coefficient_name(model, slot)?;
    if values.is_empty() {
        return Err(StudyError::Invalid(format!(
            "{what} needs at least one value"
        )));
    }
    let up = values.windows(2).all(|w| w[1] > w[0]);
    let down = values.windows(2).all(|w| w[1] < w[0]);
    if !(up || down) || values.iter().any(|v| !v.is_finite()) {
        return Err(StudyError::Invalid(format!(
            "{what} values of `{name}` must be finite and strictly monotone"
        )));
    }
    Ok((admit(model, slot, values)?, name))
}

/// Sweeps the coefficient at `slot` of `model` over `values` (strictly monotone) and tracks
/// every mode; each value is checked against the coefficient's rule once, before any solve.
///
/// ```
/// use model_core::{brakes, Model, RuntimeModel};
/// use model_core::studies::{sweep, SweepOptions};
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let mu: Vec<f64> = (0..=35).map(|i| i as f64 * 0.01).collect();
/// let slot = brake.slot("mu").unwrap();
/// let locus = sweep(&brake, slot, &mu, &SweepOptions::default()).unwrap();
/// // The 8-nodal-diameter pair near 11.3 kHz has merged by mu = 0.35.
/// let t = locus.track_near(0.35, 11_250.0, true).unwrap();
/// let onset = locus.tracks[t].onset_crossings().next().unwrap();
/// assert!(onset.value < 0.3);
/// assert_eq!(onset.wave.unwrap().nodal_diameters, 8);
/// ```
pub fn sweep<M: Model + Clone>(
    model: &M,
    slot: Slot,
    values: &[f64],
    options: &SweepOptions,
) -> Result<Sweep, StudyError> {
    options.check()?;
    let checked = check_values(model, slot, values, "a sweep")?;
    options
        .control
        .install(|| sweep_checked(model, checked, values, options))
}

/// [`sweep`] over `values` already checked ([`check_values`]: their range and the name), with
/// checked options.
pub(crate) fn sweep_checked<M: Model + Clone>(
    model: &M,
    (range, name): (Admitted, String),
    values: &[f64],
    options: &SweepOptions,
) -> Result<Sweep, StudyError> {
    let range = &range;
    let vectors = options.vectors_everywhere;
    let progress = &options.control;
    let mut serial = model.clone();
    let mut solve_chunk = |chunk: &[f64]| -> Result<Vec<Snapshot>, StudyError> {
        if options.parallel {
            par_each(model, chunk.len(), |m, k| {
                solve_point(m, range, chunk[k], vectors, progress)
            })
        } else {
            chunk
                .iter()
                .map(|&v| solve_point(&mut serial, range, v, vectors, progress))
                .collect()
        }
    };
    let mut chunks = values.chunks(CHUNK / 2);
    let first = solve_chunk(chunks.next().expect("at least one value"))?;
    let mut solved = first.into_iter();
    let start = solved.next().expect("at least one value");
    let mut tracker = Tracker::new(model.clone(), (*range, name), options, start);
    let track = |tracker: &mut Tracker<M>, points: std::vec::IntoIter<Snapshot>| {
        points
            .into_iter()
            .try_for_each(|b| tracker.step(b, 0, true))
    };
    // Tracking is serial; on more than one thread it runs while the next half chunk is solved
    // (the tracker has its own model), so the serial part of the grid is the first half chunk's
    // start-up and the last one's tracking.
    for chunk in chunks {
        let (tracked, next) = if options.parallel {
            rayon::join(|| track(&mut tracker, solved), || solve_chunk(chunk))
        } else {
            (track(&mut tracker, solved), solve_chunk(chunk))
        };
        tracked?;
        solved = next?.into_iter();
    }
    track(&mut tracker, solved)?;
    // With vectors everywhere, every solved point (grid and refinement) had its vectors.
    let vector_solves = tracker.vector_solves + if vectors { tracker.values.len() } else { 0 };
    let mut out = tracker.finish();
    out.vector_solves = vector_solves + events_and_waves(model, range, &mut out, options)?;
    Ok(out)
}
