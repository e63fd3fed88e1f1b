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
//! **Bounded memory.** The grid is solved in chunks of [`CHUNK`] points and tracked as it
//! comes; only the current point's vectors are kept, so peak memory is the result (`s` of every
//! track at every value, 16 bytes each) plus one chunk, whatever the number of values.
//! **Parallel**: the points of a chunk (and the event refinements and wave samples) are solved
//! with rayon, each worker on its own clone of the model; tracking runs serially in a fixed
//! order, so a parallel sweep is bit-identical to a serial one whatever the thread count.
//!
//! **Events.** A track turns unstable (an *onset*) or stable again (a *restabilization*)
//! between two values where [`is_unstable`] changes. When another track is its mirror
//! (`-sigma + i omega`, same frequency) at the unstable end, the event is a *coalescence* of the
//! two (flutter): a merge or, the reverse, a split. Every event is refined inside its step to
//! `event_tolerance` relative in the coefficient, by bracketed root finding (Illinois regula
//! falsi with bisection safeguards, at most [`MAX_EVENT_ITERATIONS`] solves) on the tracked
//! mode(s), re-identified at each trial value by nearest assignment to the interpolated tracks:
//! - an event of a mode that is damped on its stable side (`Re s < -DAMPED_RELATIVE |s|` there,
//!   beyond round-off): the zero of `Re s` of the tracked mode, found from the last value where
//!   `Re s < 0` (the threshold of [`is_unstable`] is for round-off on neutral modes; a damped
//!   mode crosses `Re s = 0` itself, and that is the onset reported, also when a near-mirror
//!   partner makes it a coalescence);
//! - a coalescence of neutral (undamped) modes: the zero of `Re (s_a - s_b)^2`, analytic and
//!   simple through the exceptional point (negative while the two are neutral at different
//!   frequencies, `4 sigma^2` after the merge);
//! - an event of an undamped (neutral) mode: bisection on [`is_unstable`] itself.

use super::{point_values, point_vectors, StudyError};
use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, frequency_hz, is_unstable, DiscWave};
use crate::modes::{by_frequency, nearest_assignment};
use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;
use std::fmt;
use std::sync::Arc;

/// Number of grid points solved (in parallel) before they are tracked and dropped.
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
            progress: None,
        }
    }
}

impl SweepOptions {
    /// Checks the options (every one bounds some loop).
    fn check(&self) -> Result<(), StudyError> {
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
    name: &str,
    value: f64,
    vectors: bool,
    progress: &Option<Progress>,
) -> Result<Snapshot, StudyError> {
    model.set_coefficient(name, value)?;
    let s = point_values(model)?;
    let x = if vectors {
        Some(point_vectors(model, &s)?)
    } else {
        None
    };
    tick(progress, 1);
    Ok(Snapshot { value, s, x })
}

/// Checks that `values` are finite and strictly monotone and that `model` accepts each of them
/// for `name` (before any solve, so a bad value is reported at once).
pub(crate) fn check_values<M: Model + Clone>(
    model: &M,
    name: &str,
    values: &[f64],
    what: &str,
) -> Result<(), StudyError> {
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
    let mut probe = model.clone();
    for &v in values {
        probe.set_coefficient(name, v)?;
    }
    Ok(())
}

/// Sweeps coefficient `name` of `model` over `values` (strictly monotone) and tracks every mode.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::{sweep, SweepOptions};
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let mu: Vec<f64> = (0..=35).map(|i| i as f64 * 0.01).collect();
/// let locus = sweep(&brake, "mu", &mu, &SweepOptions::default()).unwrap();
/// // The 8-nodal-diameter pair near 11.3 kHz has merged by mu = 0.35.
/// let t = locus.track_near(0.35, 11_250.0, true).unwrap();
/// let onset = locus.tracks[t].onset_crossings().next().unwrap();
/// assert!(onset.value < 0.3);
/// assert_eq!(onset.wave.unwrap().nodal_diameters, 8);
/// ```
pub fn sweep<M: Model + Clone>(
    model: &M,
    name: &str,
    values: &[f64],
    options: &SweepOptions,
) -> Result<Sweep, StudyError> {
    options.check()?;
    check_values(model, name, values, "a sweep")?;
    let mut work = model.clone();
    work.set_coefficient(name, values[0])?;
    let vectors = options.vectors_everywhere;
    let progress = &options.progress;
    let mut tracker: Option<Tracker<M>> = None;
    for chunk in values.chunks(CHUNK) {
        let solved: Vec<Snapshot> = if options.parallel {
            chunk
                .par_iter()
                .map_init(
                    || model.clone(),
                    |m, &v| solve_point(m, name, v, vectors, progress),
                )
                .collect::<Result<_, _>>()?
        } else {
            chunk
                .iter()
                .map(|&v| solve_point(&mut work, name, v, vectors, progress))
                .collect::<Result<_, _>>()?
        };
        for b in solved {
            match tracker.as_mut() {
                None => tracker = Some(Tracker::new(work.clone(), name, options, b)),
                Some(t) => t.step(b, 0, true)?,
            }
        }
    }
    let tracker = tracker.expect("at least one value");
    // With vectors everywhere, every solved point (grid and refinement) had its vectors.
    let vector_solves = tracker.vector_solves + if vectors { tracker.values.len() } else { 0 };
    let mut out = tracker.finish();
    let extra = events(model, &mut out, options)?;
    out.vector_solves = vector_solves + extra + sample_waves(model, &mut out, options)?;
    Ok(out)
}

/// The serial tracking pass.
struct Tracker<'a, M: Model> {
    model: M,
    name: &'a str,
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
    fn new(model: M, name: &'a str, options: &'a SweepOptions, first: Snapshot) -> Self {
        let n = first.s.len();
        let layout = model.layout();
        let mut t = Tracker {
            model,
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
            self.model.set_coefficient(self.name, snap.value)?;
            snap.x = Some(point_vectors(&self.model, &snap.s)?);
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
                    self.name,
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
            coefficient: self.name.to_string(),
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
            // Two candidates equal to 1e-12 |s|: either choice gives the same path.
            let degenerate = d2 - d1 <= 1e-12 * p.norm();
            (d1 <= margin * d2 || (degenerate && d1 <= 1e-9 * p.norm())).then_some(i1)
        })
        .collect()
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

/// Every track's `s` at `v`: the eigenvalues there, assigned to the tracks by nearest
/// distance to their linear interpolation between `lo` and `hi`.
fn identify<M: Model>(
    model: &mut M,
    name: &str,
    v: f64,
    lo: &End,
    hi: &End,
    progress: &Option<Progress>,
) -> Result<Vec<Complex64>, StudyError> {
    model.set_coefficient(name, v)?;
    let s = point_values(model)?;
    tick(progress, 1);
    if s.len() != lo.s.len() {
        return Err(StudyError::Invalid(format!(
            "{} modes at {name} = {v} but {} along the sweep",
            s.len(),
            lo.s.len()
        )));
    }
    let r = (v - lo.v) / (hi.v - lo.v);
    let pred: Vec<Complex64> =
        lo.s.iter()
            .zip(&hi.s)
            .map(|(&a, &b)| a + (b - a) * r)
            .collect();
    let order = nearest_assignment(&pred, &s);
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

/// Refines one event inside its step (module docs, *Events*).
fn refine<M: Model>(
    model: &mut M,
    sweep: &Sweep,
    ev: &RawEvent,
    options: &SweepOptions,
) -> Result<Refined, StudyError> {
    let name = sweep.coefficient.as_str();
    let (k, u) = (ev.step, ev.track);
    let at = |i: usize| -> Vec<Complex64> { sweep.tracks.iter().map(|t| t.s[i]).collect() };
    let mut lo = End {
        v: sweep.values[k],
        s: at(k),
        f: 0.0,
    };
    let mut hi = End {
        v: sweep.values[k + 1],
        s: at(k + 1),
        f: 0.0,
    };
    // A mode damped on its stable side: bracket its own `Re s = 0`, which may lie a few values
    // before the first value classified unstable (growth below the threshold of
    // `is_unstable` in between). Otherwise a merge of neutral modes, or a neutral mode alone.
    let mut level = match growth_crossing(&sweep.tracks[u].s, k, ev.onset) {
        Some(j) => {
            lo = End {
                v: sweep.values[j],
                s: at(j),
                f: 0.0,
            };
            hi = End {
                v: sweep.values[j + 1],
                s: at(j + 1),
                f: 0.0,
            };
            Level::Growth(u)
        }
        None => match ev.partner {
            Some(p) => Level::Pair(u, p),
            None => Level::Threshold(u),
        },
    };
    lo.f = level.eval(&lo.s);
    hi.f = level.eval(&hi.s);
    // A merge just before the first point classified unstable (its growth still below the
    // threshold of `is_unstable` there): the zero of the pair's level is one step back.
    if matches!(level, Level::Pair(..)) && lo.f * hi.f >= 0.0 {
        let widened = if ev.onset && k > 0 {
            Some((k - 1, true))
        } else if !ev.onset && k + 2 < sweep.values.len() {
            Some((k + 2, false))
        } else {
            None
        };
        if let Some((i, back)) = widened {
            let s = at(i);
            let f = level.eval(&s);
            let end = End {
                v: sweep.values[i],
                s,
                f,
            };
            if back && f * hi.f < 0.0 {
                lo = end;
            } else if !back && f * lo.f < 0.0 {
                hi = end;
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
    let span = (sweep.values[sweep.values.len() - 1] - sweep.values[0]).abs();
    let floor = 1e-3 * span;
    // Illinois: which end moved last (-1 lo, +1 hi), and the width two iterations back.
    let mut side = 0i8;
    let mut width_before = f64::INFINITY;
    for it in 0..MAX_EVENT_ITERATIONS {
        if exact.is_some() {
            break;
        }
        let width = (hi.v - lo.v).abs();
        let scale = lo.v.abs().max(hi.v.abs()).max(floor);
        if width <= options.event_tolerance * scale {
            break;
        }
        let secant = (lo.v * hi.f - hi.v * lo.f) / (hi.f - lo.f);
        let inside = secant.is_finite()
            && (secant - lo.v) * (secant - hi.v) < 0.0
            && secant != lo.v
            && secant != hi.v;
        // Bisect when the secant is unusable or two secant steps did not halve the bracket.
        let stalled = it % 2 == 0 && width > 0.5 * width_before;
        if it % 2 == 0 {
            width_before = width;
        }
        let c = if smooth && inside && !stalled {
            secant
        } else {
            0.5 * (lo.v + hi.v)
        };
        if c == lo.v || c == hi.v {
            break;
        }
        let s = identify(model, name, c, &lo, &hi, &options.progress)?;
        let f = level.eval(&s);
        let end = End { v: c, s, f };
        if f == 0.0 {
            exact = Some(end);
            break;
        }
        if f.signum() == lo.f.signum() {
            lo = end;
            if side == -1 {
                hi.f *= 0.5;
            }
            side = -1;
        } else {
            hi = end;
            if side == 1 {
                lo.f *= 0.5;
            }
            side = 1;
        }
    }
    let value = match &exact {
        Some(e) => e.v,
        None if smooth => {
            let secant = (lo.v * hi.f - hi.v * lo.f) / (hi.f - lo.f);
            if secant.is_finite() && (secant - lo.v) * (secant - hi.v) <= 0.0 {
                secant
            } else {
                0.5 * (lo.v + hi.v)
            }
        }
        None => 0.5 * (lo.v + hi.v),
    };
    // The mode at the refined value, with its vector for the wave.
    let s = identify(model, name, value, &lo, &hi, &options.progress)?;
    let s_u = match ev.partner {
        Some(p) if s[p].re > s[u].re => s[p],
        _ => s[u],
    };
    let x = point_vectors(model, &[s_u])?;
    tick(&options.progress, 1);
    let wave = disc_wave(&model.layout(), &x.column(0).into_owned());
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
        step: (0..sweep.values.len() - 1)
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

/// Finds and refines every event of `sweep`; returns the number of vector solves.
fn events<M: Model + Clone>(
    model: &M,
    sweep: &mut Sweep,
    options: &SweepOptions,
) -> Result<usize, StudyError> {
    let raw = raw_events(sweep.values.len(), &sweep.tracks);
    let refined: Vec<Refined> = if options.parallel {
        raw.par_iter()
            .map_init(|| model.clone(), |m, ev| refine(m, sweep, ev, options))
            .collect::<Result<_, _>>()?
    } else {
        let mut m = model.clone();
        raw.iter()
            .map(|ev| refine(&mut m, sweep, ev, options))
            .collect::<Result<_, _>>()?
    };
    let mut coalescences = Vec::new();
    for (ev, r) in raw.iter().zip(refined) {
        let track = &mut sweep.tracks[ev.track];
        match r.crossing.kind {
            CrossingKind::Onset => track.onsets.push(r.crossing.value),
            CrossingKind::Restabilization => track.restabilizations.push(r.crossing.value),
        }
        track.crossings.push(r.crossing);
        coalescences.extend(r.coalescence);
    }
    coalescences.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.tracks.cmp(&b.tracks)));
    sweep.coalescences = coalescences;
    Ok(raw.len())
}

/// Fills [`Track::samples`]: the wave at the first and last value of every track and at the
/// growth peak of every track that turns unstable; returns the number of vector solves.
fn sample_waves<M: Model + Clone>(
    model: &M,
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
        return Ok(0);
    }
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
    let layout = model.layout();
    let name = sweep.coefficient.as_str();
    let solve =
        |m: &mut M, (i, ts): &(usize, Vec<usize>)| -> Result<Vec<Option<DiscWave>>, StudyError> {
            m.set_coefficient(name, sweep.values[*i])?;
            let s: Vec<Complex64> = ts.iter().map(|&t| sweep.tracks[t].s[*i]).collect();
            let x = point_vectors(m, &s)?;
            tick(&options.progress, 1);
            Ok((0..ts.len())
                .map(|c| disc_wave(&layout, &x.column(c).into_owned()))
                .collect())
        };
    let waves: Vec<Vec<Option<DiscWave>>> = if options.parallel {
        points
            .par_iter()
            .map_init(|| model.clone(), solve)
            .collect::<Result<_, _>>()?
    } else {
        let mut m = model.clone();
        points
            .iter()
            .map(|p| solve(&mut m, p))
            .collect::<Result<_, _>>()?
    };
    for ((i, ts), ws) in points.iter().zip(waves) {
        for (&t, wave) in ts.iter().zip(ws) {
            sweep.tracks[t].samples.push(WaveSample { index: *i, wave });
        }
    }
    Ok(points.len())
}
