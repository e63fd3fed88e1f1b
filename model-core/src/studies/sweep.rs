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

use super::{admit, coefficient_name, par_each, point_values, put, StudyError};
use crate::coefficient::{Admitted, Slot};
use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, frequency_hz, is_unstable, DiscWave};
use crate::modes::{by_frequency, nearest_assignment, solve_model, Want};
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::fmt;
use std::sync::Arc;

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

/// A progress callback: called with the number of eigen-solutions just finished (from any
/// worker thread, so it must be `Send + Sync`).
#[derive(Clone)]
pub struct Progress(Arc<dyn Fn(usize) + Send + Sync>);

impl Progress {
    /// A callback from a closure, e.g. `Progress::new(move |n| bar.inc(n as u64))`.
    pub fn new(f: impl Fn(usize) + Send + Sync + 'static) -> Progress {
        Progress(Arc::new(f))
    }

    /// Reports `n` more solves.
    pub fn tick(&self, n: usize) {
        (self.0)(n)
    }
}

impl fmt::Debug for Progress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Progress(..)")
    }
}

impl PartialEq for Progress {
    /// Two callbacks are equal when they are the same closure.
    fn eq(&self, other: &Progress) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// Reports `n` solves to an optional callback.
pub(crate) fn tick(progress: &Option<Progress>, n: usize) {
    if let Some(p) = progress {
        p.tick(n);
    }
}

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
    /// Called as solves finish (the grid, refinement points, events, vectors).
    pub progress: Option<Progress>,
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
            progress: None,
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
    progress: &Option<Progress>,
) -> Result<Snapshot, StudyError> {
    put(model, range, value)?;
    let s = point_values(model)?;
    let x = if vectors {
        Some(vectors_for(model, &s)?)
    } else {
        None
    };
    tick(progress, 1);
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
/// use model_core::{brakes, RuntimeModel};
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
    sweep_checked(model, checked, values, options)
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
    let progress = &options.progress;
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

/// The serial tracking pass.
struct Tracker<'a, M: Model> {
    model: M,
    /// The swept coefficient's checked range and name.
    range: Admitted,
    name: String,
    options: &'a SweepOptions,
    layout: Layout,
    /// Current point and, per track, its index in it.
    cur: Snapshot,
    idx: Vec<usize>,
    /// Per track: `ds/dp` of the last step.
    slope: Vec<Complex64>,
    values: Vec<f64>,
    on_grid: Vec<bool>,
    paths: Vec<Vec<Complex64>>,
    waves: Vec<Vec<Option<DiscWave>>>,
    refinements: usize,
    vector_solves: usize,
    unresolved: Vec<f64>,
}

impl<'a, M: Model> Tracker<'a, M> {
    fn new(
        model: M,
        (range, name): (Admitted, String),
        options: &'a SweepOptions,
        first: Snapshot,
    ) -> Self {
        let n = first.s.len();
        let layout = model.layout();
        let mut t = Tracker {
            model,
            range,
            name,
            options,
            layout,
            idx: (0..n).collect(),
            slope: vec![Complex64::new(0.0, 0.0); n],
            values: Vec::new(),
            on_grid: Vec::new(),
            paths: vec![Vec::new(); n],
            waves: vec![Vec::new(); n],
            refinements: 0,
            vector_solves: 0,
            unresolved: Vec::new(),
            cur: first,
        };
        t.record(true);
        t
    }

    fn record(&mut self, grid: bool) {
        self.values.push(self.cur.value);
        self.on_grid.push(grid);
        for (t, &i) in self.idx.iter().enumerate() {
            self.paths[t].push(self.cur.s[i]);
            if self.options.vectors_everywhere {
                let x = self.cur.x.as_ref().expect("vectors everywhere");
                self.waves[t].push(disc_wave(&self.layout, &x.column(i).into_owned()));
            }
        }
    }

    fn ensure_vectors(&mut self, which: Which, b: &mut Snapshot) -> Result<(), StudyError> {
        let snap = match which {
            Which::Cur => &mut self.cur,
            Which::Next => b,
        };
        if snap.x.is_none() {
            put(&mut self.model, &self.range, snap.value)?;
            snap.x = Some(vectors_for(&self.model, &snap.s)?);
            self.vector_solves += 1;
            tick(&self.options.progress, 1);
        }
        Ok(())
    }

    /// Moves the tracks from `cur` to `b`, refining the step when it is ambiguous.
    fn step(&mut self, mut b: Snapshot, depth: u32, grid: bool) -> Result<(), StudyError> {
        let h = b.value - self.cur.value;
        let n = self.idx.len();
        if b.s.len() != n {
            return Err(StudyError::Invalid(format!(
                "{} modes at {} = {} but {n} at the first value",
                b.s.len(),
                self.name,
                b.value
            )));
        }
        let pred: Vec<Complex64> = (0..n)
            .map(|t| self.cur.s[self.idx[t]] + self.slope[t] * h)
            .collect();
        // 1. Eigenvalue continuity.
        let mut eig = eigen_choices(&pred, &b.s, self.options.eigen_margin);
        unclaim_shared(&mut eig, b.s.len());
        if !self.options.vectors_everywhere && eig.iter().any(|c| c.is_none()) {
            // A flutter pair (mirror roots): its two vectors are conjugates, MAC cannot help.
            pair_convention(&mut eig, &pred, &b.s, true);
        }
        let need_mac: Vec<bool> = if self.options.vectors_everywhere {
            vec![true; n]
        } else {
            eig.iter().map(|c| c.is_none()).collect()
        };
        // 2. Eigenvector continuity where needed.
        let mut mac: Vec<Option<usize>> = vec![None; n];
        let mac_done = need_mac.iter().any(|&x| x);
        if mac_done {
            self.ensure_vectors(Which::Cur, &mut b)?;
            self.ensure_vectors(Which::Next, &mut b)?;
            let xa = self.cur.x.as_ref().expect("ensured");
            let xb = b.x.as_ref().expect("ensured");
            for t in (0..n).filter(|&t| need_mac[t]) {
                mac[t] = mac_choice(xa, self.idx[t], xb, self.options.mac_min);
            }
        }
        let mut choice: Vec<Option<usize>> = (0..n)
            .map(|t| match (eig[t], mac[t]) {
                (Some(e), Some(m)) if e != m => None,
                (Some(e), _) => Some(e),
                (None, m) => m,
            })
            .collect();
        unclaim_shared(&mut choice, b.s.len());
        // A pair of tracks meeting at one frequency: the convention decides, no refinement.
        if choice.iter().any(|c| c.is_none()) && mac_done {
            pair_convention(&mut choice, &pred, &b.s, false);
        }
        let ambiguous = choice.iter().any(|c| c.is_none());
        // 3. Refinement.
        if ambiguous && depth < self.options.max_refine {
            let mid = 0.5 * (self.cur.value + b.value);
            if mid != self.cur.value && mid != b.value {
                let m = solve_point(
                    &mut self.model,
                    &self.range,
                    mid,
                    self.options.vectors_everywhere,
                    &self.options.progress,
                )?;
                self.refinements += 1;
                self.step(m, depth + 1, false)?;
                return self.step(b, depth + 1, grid);
            }
        }
        if ambiguous {
            self.unresolved.push(self.cur.value);
            fill_nearest(&mut choice, &pred, &b.s);
        }
        let new_idx: Vec<usize> = choice.into_iter().map(|c| c.expect("filled")).collect();
        for ((slope, &new), &old) in self.slope.iter_mut().zip(&new_idx).zip(&self.idx) {
            *slope = (b.s[new] - self.cur.s[old]) / h;
        }
        self.idx = new_idx;
        self.cur = b;
        self.record(grid);
        Ok(())
    }

    fn finish(self) -> Sweep {
        let tracks: Vec<Track> = self
            .paths
            .into_iter()
            .zip(self.waves)
            .map(|(s, waves)| Track {
                s,
                waves,
                samples: Vec::new(),
                crossings: Vec::new(),
                onsets: Vec::new(),
                restabilizations: Vec::new(),
            })
            .collect();
        Sweep {
            coefficient: self.name,
            values: self.values,
            on_grid: self.on_grid,
            tracks,
            coalescences: Vec::new(),
            refinements: self.refinements,
            vector_solves: self.vector_solves,
            unresolved: self.unresolved,
        }
    }
}

#[derive(Clone, Copy)]
enum Which {
    Cur,
    Next,
}

/// Per track: the nearest eigenvalue to its prediction when decisive.
fn eigen_choices(pred: &[Complex64], s: &[Complex64], margin: f64) -> Vec<Option<usize>> {
    pred.iter()
        .map(|p| {
            let (i1, d1, d2) = nearest_two(p, s);
            // Two candidates equal to 1e-12 |s|: either choice gives the same path.
            let degenerate = d2 - d1 <= 1e-12 * p.norm();
            (d1 <= margin * d2 || (degenerate && d1 <= 1e-9 * p.norm())).then_some(i1)
        })
        .collect()
}

/// Relative gap between squared distances beyond which their order is that of the distances
/// themselves (`hypot` and `norm_sqr` round differently, by a few ulp at most).
const ORDER_GAP: f64 = 1e-9;

/// The index of the entry of `s` nearest `p` (the first of equals), its distance and the
/// second-nearest distance, as a scan by `(z - p).norm()` gives them. Tracking runs this for
/// every track at every step (`n^2` distances a step, serially), so candidates are ranked by
/// squared distance and only the nearest two get a `hypot`; near ties (and NaN) take the scan.
fn nearest_two(p: &Complex64, s: &[Complex64]) -> (usize, f64, f64) {
    let (mut i1, mut i2) = (usize::MAX, usize::MAX);
    let (mut q1, mut q2, mut q3) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut nan = false;
    for (i, z) in s.iter().enumerate() {
        let q = (z - p).norm_sqr();
        nan |= q.is_nan();
        if q < q1 {
            (q3, q2, i2) = (q2, q1, i1);
            (q1, i1) = (q, i);
        } else if q < q2 {
            (q3, q2, i2) = (q2, q, i);
        } else if q < q3 {
            q3 = q;
        }
    }
    let clear = |a: f64, b: f64| b.is_infinite() || b > a * (1.0 + ORDER_GAP);
    if !nan && clear(q1, q2) && clear(q2, q3) {
        let d2 = if i2 == usize::MAX {
            f64::INFINITY
        } else {
            (s[i2] - p).norm()
        };
        let d1 = if i1 == usize::MAX {
            f64::INFINITY
        } else {
            (s[i1] - p).norm()
        };
        return (i1, d1, d2);
    }
    let (mut i1, mut d1, mut d2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
    for (i, z) in s.iter().enumerate() {
        let d = (z - p).norm();
        if d < d1 {
            d2 = d1;
            d1 = d;
            i1 = i;
        } else if d < d2 {
            d2 = d;
        }
    }
    (i1, d1, d2)
}

/// For each of `ours`, a distinct index into `theirs`: exactly [`nearest_assignment`] (greedy
/// by increasing distance), with a fast road for the usual case where every one of `ours` has
/// its own clearly nearest entry (then greedy matching takes exactly those pairs). The full
/// assignment sorts all `n^2` pairs, which costs about as much as the eigenvalue solve of a
/// 66-dof brake: this runs after every event trial and vector solve.
fn assign(ours: &[Complex64], theirs: &[Complex64]) -> Vec<usize> {
    let mut out = Vec::with_capacity(ours.len());
    let mut taken = vec![false; theirs.len()];
    for a in ours {
        let (mut j1, mut q1, mut q2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
        let mut nan = false;
        for (j, b) in theirs.iter().enumerate() {
            let q = (a - b).norm_sqr();
            nan |= q.is_nan();
            if q < q1 {
                (q2, q1, j1) = (q1, q, j);
            } else if q < q2 {
                q2 = q;
            }
        }
        let clear = q1.is_finite() && (q2.is_infinite() || q2 > q1 * (1.0 + ORDER_GAP));
        if nan || !clear || taken[j1] {
            return nearest_assignment(ours, theirs);
        }
        taken[j1] = true;
        out.push(j1);
    }
    out
}

/// Right vectors of `model` for the eigenvalues `s`, in the order of `s` (unit columns): what
/// `modes::aligned_vectors` gives, matched by [`assign`].
fn vectors_for<M: Model>(model: &M, s: &[Complex64]) -> Result<DMatrix<Complex64>, StudyError> {
    let sol = solve_model(model, Want::RIGHT)?;
    Ok(aligned(&sol.s, sol.right, s, model.ndof()))
}

/// The columns of `right` (eigenvectors of the eigenvalues `all`, `n` rows) for the
/// eigenvalues `s`.
fn aligned(
    all: &[Complex64],
    right: Option<DMatrix<Complex64>>,
    s: &[Complex64],
    n: usize,
) -> DMatrix<Complex64> {
    let right = right.unwrap_or_else(|| DMatrix::zeros(n, 0));
    let order = assign(s, all);
    let mut out = DMatrix::zeros(right.nrows(), s.len());
    for (i, &j) in order.iter().enumerate() {
        if j < right.ncols() {
            out.set_column(i, &right.column(j));
        }
    }
    out
}

/// The best MAC partner in `xb` of column `j` of `xa`, when decisive.
fn mac_choice(
    xa: &DMatrix<Complex64>,
    j: usize,
    xb: &DMatrix<Complex64>,
    mac_min: f64,
) -> Option<usize> {
    let a = xa.column(j);
    let na = a.norm_squared();
    let (mut i1, mut m1, mut m2) = (usize::MAX, -1.0f64, -1.0f64);
    for i in 0..xb.ncols() {
        let b = xb.column(i);
        let m = a.dotc(&b).norm_sqr() / (na * b.norm_squared());
        if m > m1 {
            m2 = m1;
            m1 = m;
            i1 = i;
        } else if m > m2 {
            m2 = m;
        }
    }
    (m1 >= mac_min && m2 <= 0.5 * m1).then_some(i1)
}

/// Marks tracks that claim one eigenvalue together as undecided.
fn unclaim_shared(choice: &mut [Option<usize>], len: usize) {
    let mut claims = vec![0u32; len];
    for c in choice.iter().flatten() {
        claims[*c] += 1;
    }
    for c in choice.iter_mut() {
        if matches!(c, Some(i) if claims[*i] > 1) {
            *c = None;
        }
    }
}

/// Whether `a` and `b` are a flutter pair: `b` the mirror `-sigma + i omega` of `a`.
fn mirror_pair(a: Complex64, b: Complex64) -> bool {
    let tol = 1e-6 * a.norm();
    (a.im - b.im).abs() <= tol && (a.re + b.re).abs() <= tol && a.re.abs() > tol
}

/// Settles undecided tracks that come in pairs meeting at one frequency (an exceptional
/// point, where identity is a convention): when the undecided tracks and the free
/// eigenvalues pair up, each pair of tracks takes an isolated pair of eigenvalues, the lower
/// track number the growing root of a flutter pair or else the lower frequency. With
/// `mirror_only`, only flutter pairs count. Leaves `choice` untouched unless all pair up.
fn pair_convention(
    choice: &mut [Option<usize>],
    pred: &[Complex64],
    s: &[Complex64],
    mirror_only: bool,
) {
    let mut tentative = choice.to_vec();
    fill_nearest(&mut tentative, pred, s);
    let open: Vec<usize> = (0..choice.len()).filter(|&t| choice[t].is_none()).collect();
    if open.len() % 2 == 1 {
        return;
    }
    let mut settled = choice.to_vec();
    let mut done = vec![false; choice.len()];
    for &t in &open {
        if done[t] {
            continue;
        }
        let i = tentative[t].expect("filled");
        // Partner: the open track whose eigenvalue is nearest `s[i]`.
        let Some(&u) = open
            .iter()
            .filter(|&&u| u != t && !done[u])
            .min_by(|&&u, &&v| {
                let du = (s[tentative[u].expect("filled")] - s[i]).norm();
                let dv = (s[tentative[v].expect("filled")] - s[i]).norm();
                du.total_cmp(&dv)
            })
        else {
            return;
        };
        let j = tentative[u].expect("filled");
        let gap = (s[i] - s[j]).norm();
        let others = s
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != i && k != j)
            .map(|(_, z)| (z - s[i]).norm().min((z - s[j]).norm()))
            .fold(f64::INFINITY, f64::min);
        let mirror = mirror_pair(s[i], s[j]);
        if (mirror_only && !mirror) || gap >= 0.5 * others {
            return;
        }
        let (lo, hi) = if t < u { (t, u) } else { (u, t) };
        let first = if mirror {
            s[i].re >= s[j].re
        } else {
            by_freq(s[i], s[j])
        };
        let (a, b) = if first { (i, j) } else { (j, i) };
        settled[lo] = Some(a);
        settled[hi] = Some(b);
        done[t] = true;
        done[u] = true;
    }
    choice.copy_from_slice(&settled);
}

fn by_freq(a: Complex64, b: Complex64) -> bool {
    by_frequency(&a, &b) != std::cmp::Ordering::Greater
}

/// Gives every undecided track the nearest free eigenvalue, closest pairs first.
fn fill_nearest(choice: &mut [Option<usize>], pred: &[Complex64], s: &[Complex64]) {
    let mut taken = vec![false; s.len()];
    for c in choice.iter().flatten() {
        taken[*c] = true;
    }
    let open: Vec<usize> = (0..choice.len()).filter(|&t| choice[t].is_none()).collect();
    let free: Vec<usize> = (0..s.len()).filter(|&i| !taken[i]).collect();
    let ours: Vec<Complex64> = open.iter().map(|&t| pred[t]).collect();
    let theirs: Vec<Complex64> = free.iter().map(|&i| s[i]).collect();
    let order = nearest_assignment(&ours, &theirs);
    for (k, &t) in open.iter().enumerate() {
        choice[t] = Some(free[order[k]]);
    }
}

/// An event found on the grid, before refinement.
#[derive(Clone, Copy, Debug)]
struct RawEvent {
    track: usize,
    step: usize,
    onset: bool,
    partner: Option<usize>,
}

/// Onsets, restabilizations and coalescences between consecutive values of the tracked paths.
fn raw_events(len: usize, tracks: &[Track]) -> Vec<RawEvent> {
    let mut out = Vec::new();
    let n = tracks.len();
    for k in 0..len.saturating_sub(1) {
        for u in 0..n {
            let (a, b) = (tracks[u].s[k], tracks[u].s[k + 1]);
            let (ua, ub) = (is_unstable(a), is_unstable(b));
            if ua == ub {
                continue;
            }
            // The partner: the mirror image -sigma + i omega of the unstable end.
            let (at, s_u) = if ub { (k + 1, b) } else { (k, a) };
            let mirror = Complex64::new(-s_u.re, s_u.im);
            let partner = (0..n).filter(|&p| p != u).min_by(|&p, &q| {
                (tracks[p].s[at] - mirror)
                    .norm()
                    .total_cmp(&(tracks[q].s[at] - mirror).norm())
            });
            let partner = partner.filter(|&p| {
                (tracks[p].s[at] - mirror).norm() <= 1e-6 * s_u.norm()
                    && !is_unstable(tracks[p].s[k])
                    && !is_unstable(tracks[p].s[k + 1])
            });
            out.push(RawEvent {
                track: u,
                step: k,
                onset: ub,
                partner,
            });
        }
    }
    out
}

/// The function whose sign change marks an event (module docs, *Events*).
#[derive(Clone, Copy, Debug)]
enum Level {
    /// `Re (s_u - s_p)^2` of a coalescing pair.
    Pair(usize, usize),
    /// `Re s_u` of a mode damped on its stable side.
    Growth(usize),
    /// `+1` where [`is_unstable`] holds for `s_u`, else `-1` (bisection only).
    Threshold(usize),
}

impl Level {
    fn eval(self, s: &[Complex64]) -> f64 {
        match self {
            Level::Pair(u, p) => (s[u] - s[p]).powu(2).re,
            Level::Growth(u) => s[u].re,
            Level::Threshold(u) => {
                if is_unstable(s[u]) {
                    1.0
                } else {
                    -1.0
                }
            }
        }
    }
}

/// One end of an event's bracket: a value and every track's `s` there.
#[derive(Clone)]
struct End {
    v: f64,
    s: Vec<Complex64>,
    f: f64,
}

/// The tracks' `s` at `v` predicted by linear interpolation between `lo` and `hi`.
fn interpolated(v: f64, lo: &End, hi: &End) -> Vec<Complex64> {
    let r = (v - lo.v) / (hi.v - lo.v);
    lo.s.iter()
        .zip(&hi.s)
        .map(|(&a, &b)| a + (b - a) * r)
        .collect()
}

/// Checks that a trial value has as many modes as the sweep.
fn same_count(found: usize, lo: &End, name: &str, v: f64) -> Result<(), StudyError> {
    if found != lo.s.len() {
        return Err(StudyError::Invalid(format!(
            "{found} modes at {name} = {v} but {} along the sweep",
            lo.s.len()
        )));
    }
    Ok(())
}

/// Every track's `s` at `v`: the eigenvalues there, assigned to the tracks by nearest
/// distance to their linear interpolation between `lo` and `hi`.
fn identify<M: Model>(
    model: &mut M,
    (range, name): (&Admitted, &str),
    v: f64,
    lo: &End,
    hi: &End,
    progress: &Option<Progress>,
) -> Result<Vec<Complex64>, StudyError> {
    put(model, range, v)?;
    let s = point_values(model)?;
    tick(progress, 1);
    same_count(s.len(), lo, name, v)?;
    let order = assign(&interpolated(v, lo, hi), &s);
    Ok(order.into_iter().map(|j| s[j]).collect())
}

/// For an event of a track with path `s` in step `k`: the step `i` (`s[i]..s[i + 1]`) where
/// `Re s` changes sign (from `< 0` to `>= 0` on the way from the stable side), when the mode is
/// clearly damped (`Re s < -DAMPED_RELATIVE |s|`, beyond round-off) at some value on the stable side before
/// any other unstable value; None for a neutral (undamped) mode.
fn growth_crossing(s: &[Complex64], k: usize, onset: bool) -> Option<usize> {
    let damped = |z: Complex64| z.re < -DAMPED_RELATIVE * z.norm();
    // The values on the stable side, nearest the event first.
    let side: Vec<usize> = if onset {
        (0..=k).rev().collect()
    } else {
        (k + 1..s.len()).collect()
    };
    let mut last_non_negative = if onset { k + 1 } else { k };
    for &j in &side {
        if is_unstable(s[j]) {
            return None;
        }
        if s[j].re < 0.0 {
            // `j` is the first negative value from the event: is the mode damped here or
            // further out before it turns unstable again?
            let mut beyond = side.iter().skip_while(|&&i| i != j);
            let clearly = beyond
                .by_ref()
                .take_while(|&&i| !is_unstable(s[i]))
                .any(|&i| damped(s[i]));
            return clearly.then_some(if onset { j } else { last_non_negative });
        }
        last_non_negative = j;
    }
    None
}

/// A refined event: the crossing of its track, and the coalescence when it is one.
struct Refined {
    crossing: Crossing,
    coalescence: Option<Coalescence>,
}

/// Grid values on each side of an event's bracket whose tracks feed its first interpolation.
pub const NEIGHBOURS: usize = 3;

/// Refines one event inside its step (module docs, *Events*).
fn refine<M: Model>(
    model: &mut M,
    range: &Admitted,
    sweep: &Sweep,
    ev: &RawEvent,
    options: &SweepOptions,
) -> Result<Refined, StudyError> {
    let name = sweep.coefficient.as_str();
    let len = sweep.values.len();
    let (k, u) = (ev.step, ev.track);
    let at = |i: usize| -> Vec<Complex64> { sweep.tracks.iter().map(|t| t.s[i]).collect() };
    let end = |i: usize, level: Level| -> End {
        let s = at(i);
        End {
            v: sweep.values[i],
            f: level.eval(&s),
            s,
        }
    };
    // A mode damped on its stable side: bracket its own `Re s = 0`, which may lie a few values
    // before the first value classified unstable (growth below the threshold of
    // `is_unstable` in between). Otherwise a merge of neutral modes, or a neutral mode alone.
    let (mut il, mut ih) = (k, k + 1);
    let mut level = match growth_crossing(&sweep.tracks[u].s, k, ev.onset) {
        Some(j) => {
            (il, ih) = (j, j + 1);
            Level::Growth(u)
        }
        None => match ev.partner {
            Some(p) => Level::Pair(u, p),
            None => Level::Threshold(u),
        },
    };
    let (mut lo, mut hi) = (end(il, level), end(ih, level));
    // A merge just before the first point classified unstable (its growth still below the
    // threshold of `is_unstable` there): the zero of the pair's level is one step back.
    if matches!(level, Level::Pair(..)) && lo.f * hi.f >= 0.0 {
        if ev.onset && k > 0 {
            let e = end(k - 1, level);
            if e.f * hi.f < 0.0 {
                (lo, il) = (e, k - 1);
            }
        } else if !ev.onset && k + 2 < len {
            let e = end(k + 2, level);
            if e.f * lo.f < 0.0 {
                (hi, ih) = (e, k + 2);
            }
        }
    }
    // `Re s = 0` exactly at a value of the sweep: that value is the crossing.
    let mut exact = match level {
        Level::Growth(_) if lo.f == 0.0 => Some(lo.clone()),
        Level::Growth(_) if hi.f == 0.0 => Some(hi.clone()),
        _ => None,
    };
    // (NaN products count as no sign change.)
    let opposite = lo.f * hi.f < 0.0;
    if exact.is_none() && !opposite {
        level = Level::Threshold(u);
        lo.f = level.eval(&lo.s);
        hi.f = level.eval(&hi.s);
    }
    let smooth = !matches!(level, Level::Threshold(_));
    let interpolate = smooth && options.event_search == EventSearch::Interpolation;
    // The tracks at the grid values around the bracket are known without a solve.
    let mut known: Vec<(f64, f64)> = Vec::new();
    if interpolate {
        let first = il.saturating_sub(NEIGHBOURS);
        let last = (ih + NEIGHBOURS).min(len - 1);
        for i in (first..=last).filter(|&i| i != il && i != ih) {
            known.push((sweep.values[i], level.eval(&at(i))));
        }
    }
    let span = (sweep.values[len - 1] - sweep.values[0]).abs();
    let floor = 1e-3 * span;
    let progress = &options.progress;
    let mut solves = 0;
    // Bisect when an iteration and the one before it did not halve the bracket together.
    let (mut width_1, mut width_2) = (f64::INFINITY, f64::INFINITY);
    while exact.is_none() && solves < MAX_EVENT_ITERATIONS {
        let width = (hi.v - lo.v).abs();
        let scale = lo.v.abs().max(hi.v.abs()).max(floor);
        let tolerance = options.event_tolerance * scale;
        if width <= tolerance {
            break;
        }
        let mid = 0.5 * (lo.v + hi.v);
        let stalled = width > 0.5 * width_2;
        (width_2, width_1) = (width_1, width);
        let trials = match interpolate && !stalled {
            true => match estimate(&known, &lo, &hi) {
                // Close the bracket round a good estimate: two solves, a width of 0.8 tolerance.
                Some((x, err)) if err <= 0.2 * tolerance => {
                    [Some(x - 0.4 * tolerance), Some(x + 0.4 * tolerance)]
                }
                Some((x, _)) => [Some(x), None],
                None => [Some(mid), None],
            },
            false => [Some(mid), None],
        };
        let mut moved = false;
        for c in trials.into_iter().flatten() {
            // (a trial outside the bracket narrowed by the first one is not needed)
            let inside = (c - lo.v) * (c - hi.v) < 0.0;
            if !inside || solves >= MAX_EVENT_ITERATIONS {
                continue;
            }
            let s = identify(model, (range, name), c, &lo, &hi, progress)?;
            solves += 1;
            moved = true;
            let f = level.eval(&s);
            known.push((c, f));
            let e = End { v: c, s, f };
            if f == 0.0 {
                exact = Some(e);
                break;
            }
            if f.signum() == lo.f.signum() {
                lo = e;
            } else {
                hi = e;
            }
        }
        if !moved {
            // Rounding leaves no value strictly inside: the bracket is as narrow as it gets.
            break;
        }
    }
    let value = match &exact {
        Some(e) => e.v,
        None if interpolate => {
            let secant = (lo.v * hi.f - hi.v * lo.f) / (hi.f - lo.f);
            if secant.is_finite() && (secant - lo.v) * (secant - hi.v) <= 0.0 {
                secant
            } else {
                0.5 * (lo.v + hi.v)
            }
        }
        None => 0.5 * (lo.v + hi.v),
    };
    // The modes at the refined value and their vectors for the wave, from one vector solve.
    put(model, range, value)?;
    let sol = solve_model(model, Want::RIGHT)?;
    tick(progress, 1);
    same_count(sol.s.len(), &lo, name, value)?;
    let order = assign(&interpolated(value, &lo, &hi), &sol.s);
    let (su, sp) = (sol.s[order[u]], ev.partner.map(|p| sol.s[order[p]]));
    let (s_u, column) = match (sp, ev.partner) {
        (Some(z), Some(p)) if z.re > su.re => (z, order[p]),
        _ => (su, order[u]),
    };
    let wave = sol
        .right
        .as_ref()
        .filter(|x| column < x.ncols())
        .and_then(|x| disc_wave(&model.layout(), &x.column(column).into_owned()));
    let crossing = Crossing {
        value,
        kind: if ev.onset {
            CrossingKind::Onset
        } else {
            CrossingKind::Restabilization
        },
        s: s_u,
        frequency_hz: frequency_hz(s_u),
        wave,
        partner: ev.partner,
        step: (0..len - 1)
            .find(|&i| (value - sweep.values[i]) * (value - sweep.values[i + 1]) <= 0.0)
            .unwrap_or(k),
    };
    let coalescence = ev.partner.map(|p| Coalescence {
        value,
        tracks: [u, p],
        frequency_hz: frequency_hz(s_u),
        kind: if ev.onset {
            CoalescenceKind::Merge
        } else {
            CoalescenceKind::Split
        },
        wave,
    });
    Ok(Refined {
        crossing,
        coalescence,
    })
}

/// The zero of the inverse interpolant (`v` as a polynomial in the level `f`) through the
/// bracket's ends and the known points nearest it, with the change from dropping the farthest
/// of those as its error estimate (infinite with the ends alone: the secant). Points that would
/// make `f` non-monotone along `v` are dropped; None when the zero is not inside the bracket.
fn estimate(known: &[(f64, f64)], lo: &End, hi: &End) -> Option<(f64, f64)> {
    let (a, b) = (lo.v.min(hi.v), lo.v.max(hi.v));
    let dist = |v: f64| (a - v).max(v - b).max(0.0);
    let mut others: Vec<(f64, f64)> = known
        .iter()
        .copied()
        .filter(|&(v, f)| f.is_finite() && v != lo.v && v != hi.v)
        .collect();
    others.sort_by(|x, y| dist(x.0).total_cmp(&dist(y.0)));
    others.truncate(2 * NEIGHBOURS);
    let rising = (hi.f - lo.f) * (hi.v - lo.v) > 0.0;
    let mut pts = vec![(lo.v, lo.f), (hi.v, hi.f)];
    for p in others {
        pts.push(p);
        let mut sorted = pts.clone();
        sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
        let monotone = sorted
            .windows(2)
            .all(|w| (w[1].1 > w[0].1) == rising && w[1].1 != w[0].1);
        if !monotone {
            pts.pop();
        }
    }
    let x = inverse_zero(&pts);
    if !(x.is_finite() && a < x && x < b) {
        return None;
    }
    let err = if pts.len() > 2 {
        (x - inverse_zero(&pts[..pts.len() - 1])).abs()
    } else {
        f64::INFINITY
    };
    Some((x, err))
}

/// Neville's scheme for the polynomial `v(f)` through `pts` (`(v, f)`, distinct `f`) at `f = 0`.
fn inverse_zero(pts: &[(f64, f64)]) -> f64 {
    let mut p: Vec<f64> = pts.iter().map(|q| q.0).collect();
    let n = pts.len();
    for m in 1..n {
        for i in 0..n - m {
            let (yi, yj) = (pts[i].1, pts[i + m].1);
            p[i] = (yi * p[i + 1] - yj * p[i]) / (yi - yj);
        }
    }
    p[0]
}

/// Work done after tracking, in one parallel batch: refining an event, or the waves of the
/// tracks that report one at a value (the value's index and those tracks).
enum Job {
    Event(RawEvent),
    Waves(usize, Vec<usize>),
}

/// What a [`Job`] gives.
enum Done {
    Event(Box<Refined>),
    Waves(Vec<Option<DiscWave>>),
}

/// Refines every event of `sweep` and fills [`Track::samples`] (the wave at the first and last
/// value of every track and at the growth peak of every track that turns unstable); returns
/// the number of vector solves.
fn events_and_waves<M: Model + Clone>(
    model: &M,
    range: &Admitted,
    sweep: &mut Sweep,
    options: &SweepOptions,
) -> Result<usize, StudyError> {
    let last = sweep.values.len() - 1;
    let wanted: Vec<Vec<usize>> = sweep
        .tracks
        .iter()
        .map(|t| {
            let mut w = vec![0, last];
            if t.s.iter().any(|&s| is_unstable(s)) {
                w.push(t.peak());
            }
            w.sort_unstable();
            w.dedup();
            w
        })
        .collect();
    let mut jobs: Vec<Job> = raw_events(sweep.values.len(), &sweep.tracks)
        .into_iter()
        .map(Job::Event)
        .collect();
    if options.vectors_everywhere {
        for (t, idx) in sweep.tracks.iter_mut().zip(&wanted) {
            t.samples = idx
                .iter()
                .map(|&index| WaveSample {
                    index,
                    wave: t.waves[index],
                })
                .collect();
        }
    } else {
        // Per value index: the tracks that need a wave there.
        let mut points: Vec<(usize, Vec<usize>)> = Vec::new();
        for (t, idx) in wanted.iter().enumerate() {
            for &i in idx {
                match points.binary_search_by_key(&i, |p| p.0) {
                    Ok(k) => points[k].1.push(t),
                    Err(k) => points.insert(k, (i, vec![t])),
                }
            }
        }
        jobs.extend(points.into_iter().map(|(i, ts)| Job::Waves(i, ts)));
    }
    let layout = model.layout();
    let shared: &Sweep = sweep;
    let run = |m: &mut M, job: &Job| -> Result<Done, StudyError> {
        match job {
            Job::Event(ev) => Ok(Done::Event(Box::new(refine(
                m, range, shared, ev, options,
            )?))),
            Job::Waves(i, ts) => {
                put(m, range, shared.values[*i])?;
                let s: Vec<Complex64> = ts.iter().map(|&t| shared.tracks[t].s[*i]).collect();
                let x = vectors_for(m, &s)?;
                tick(&options.progress, 1);
                Ok(Done::Waves(
                    (0..ts.len())
                        .map(|c| disc_wave(&layout, &x.column(c).into_owned()))
                        .collect(),
                ))
            }
        }
    };
    let done: Vec<Done> = if options.parallel {
        par_each(model, jobs.len(), |m, k| run(m, &jobs[k]))?
    } else {
        let mut m = model.clone();
        jobs.iter()
            .map(|job| run(&mut m, job))
            .collect::<Result<_, _>>()?
    };
    let mut coalescences = Vec::new();
    for (job, result) in jobs.iter().zip(done) {
        match (job, result) {
            (Job::Event(ev), Done::Event(r)) => {
                let track = &mut sweep.tracks[ev.track];
                match r.crossing.kind {
                    CrossingKind::Onset => track.onsets.push(r.crossing.value),
                    CrossingKind::Restabilization => track.restabilizations.push(r.crossing.value),
                }
                track.crossings.push(r.crossing);
                coalescences.extend(r.coalescence);
            }
            (Job::Waves(i, ts), Done::Waves(ws)) => {
                for (&t, wave) in ts.iter().zip(ws) {
                    sweep.tracks[t].samples.push(WaveSample { index: *i, wave });
                }
            }
            _ => unreachable!("each job gives its own kind of result"),
        }
    }
    coalescences.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.tracks.cmp(&b.tracks)));
    sweep.coalescences = coalescences;
    // One vector solve a job: at each refined event and at each value reporting waves.
    Ok(jobs.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sweep of `mu` on the 66-dof brake runs the rule check once per grid value: not again
    /// at the grid points, the refinement points, the event trials or the wave samples (all
    /// inside the checked range). Serial, so every check runs on this thread (the counter is
    /// per thread: tests running beside this one do not add to it).
    #[test]
    fn a_sweep_checks_each_value_once() {
        use crate::coefficient::validations;
        let brake = crate::RuntimeModel::new(&crate::brakes::calibrated()).unwrap();
        assert_eq!(brake.ndof(), 66);
        let mu = brake.slot("mu").unwrap();
        let values: Vec<f64> = (0..=35).map(|i| i as f64 * 0.01).collect();
        let options = SweepOptions {
            parallel: false,
            ..SweepOptions::default()
        };
        let before = validations();
        let locus = sweep(&brake, mu, &values, &options).unwrap();
        assert_eq!(validations() - before, values.len());
        // Points beyond the grid were set too (events refined, waves sampled), unchecked.
        assert!(!locus.coalescences.is_empty() && locus.vector_solves > 0);
        // A value the rule refuses is reported before any solve, naming it.
        let e = sweep(&brake, mu, &[-0.1, 0.2], &options).unwrap_err();
        assert!(e.to_string().contains("got -0.1"), "{e}");
    }

    /// Lists of eigenvalue-like numbers with exact ties, near ties (a few ulp apart) and NaN,
    /// from a fixed linear congruential sequence.
    fn lists() -> Vec<Vec<Complex64>> {
        let mut x: u64 = 12345;
        let mut next = move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = Vec::new();
        for case in 0..400 {
            let n = 1 + case % 12;
            let mut s: Vec<Complex64> = (0..n)
                .map(|_| Complex64::new(next() - 0.5, 1e4 * next()))
                .collect();
            match case % 5 {
                1 if n > 1 => s[1] = s[0],
                2 if n > 1 => s[1] = Complex64::new(s[0].re, s[0].im * (1.0 + 2e-16)),
                3 if n > 2 => s[2] = Complex64::new(f64::NAN, 1.0),
                _ => {}
            }
            out.push(s);
        }
        out
    }

    #[test]
    fn assign_is_nearest_assignment() {
        let all = lists();
        for (a, b) in all.iter().zip(all.iter().skip(1)) {
            for (ours, theirs) in [(a, b), (b, a), (a, a)] {
                assert_eq!(
                    assign(ours, theirs),
                    nearest_assignment(ours, theirs),
                    "{ours:?} to {theirs:?}"
                );
            }
            // Predictions a little off their targets: the fast road.
            let moved: Vec<Complex64> = a.iter().map(|z| z * 1.000001).collect();
            assert_eq!(assign(&moved, a), nearest_assignment(&moved, a));
        }
    }

    #[test]
    fn nearest_two_is_the_scan_by_distance() {
        let scan = |p: &Complex64, s: &[Complex64]| {
            let (mut i1, mut d1, mut d2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
            for (i, z) in s.iter().enumerate() {
                let d = (z - p).norm();
                if d < d1 {
                    (d2, d1, i1) = (d1, d, i);
                } else if d < d2 {
                    d2 = d;
                }
            }
            (i1, d1, d2)
        };
        let all = lists();
        for (a, b) in all.iter().zip(all.iter().skip(1)) {
            for p in a.iter().chain(b) {
                let (i, d1, d2) = nearest_two(p, b);
                let (j, e1, e2) = scan(p, b);
                assert_eq!(i, j, "{p} in {b:?}");
                assert_eq!(d1.to_bits(), e1.to_bits(), "{p} in {b:?}");
                assert_eq!(d2.to_bits(), e2.to_bits(), "{p} in {b:?}");
            }
        }
    }

    #[test]
    fn inverse_interpolation_finds_the_zero_of_a_cubic() {
        // v(f) cubic: the interpolant through four points is exact.
        let v = |f: f64| 0.3 + 0.01 * f + 0.002 * f * f - 0.0005 * f * f * f;
        let pts: Vec<(f64, f64)> = [-2.0, -0.5, 0.7, 1.9].iter().map(|&f| (v(f), f)).collect();
        assert!((inverse_zero(&pts) - 0.3).abs() < 1e-15);
        // Through the bracket ends and two more known points, the estimate and its error.
        let end = |(v, f): (f64, f64)| End {
            v,
            s: Vec::new(),
            f,
        };
        let (x, err) = estimate(&[pts[0], pts[3]], &end(pts[1]), &end(pts[2])).unwrap();
        assert!((x - 0.3).abs() < 1e-15 && err < 1e-3, "{x} {err}");
        // A point that breaks monotonicity is left out; the ends alone give the secant.
        let (x, err) = estimate(&[(0.29, 5.0)], &end(pts[1]), &end(pts[2])).unwrap();
        let secant = (pts[1].0 * pts[2].1 - pts[2].0 * pts[1].1) / (pts[2].1 - pts[1].1);
        assert_eq!((x, err), (secant, f64::INFINITY));
    }
}
