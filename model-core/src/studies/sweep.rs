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
//! Vectors are computed only where step 2 needs them (unless `vectors_everywhere`), so a sweep
//! costs about one eigenvalue-only solve per point ([`crate::modes::fast::eigenvalues`]).
//! **Parallel**: the grid points are solved with rayon, each on its own clone of the model;
//! tracking and refinement then run serially in a fixed order, so a parallel sweep is
//! bit-identical to a serial one.
//!
//! **Coalescence**: a track that turns unstable while another track becomes its mirror
//! (`-sigma + i omega`, same frequency) is a merge of the two (flutter); the merge value is
//! where `Re (s_a - s_b)^2` crosses zero, interpolated linearly (`(s_a - s_b)^2` is analytic
//! through the exceptional point). The reverse is a split.

use super::StudyError;
use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, frequency_hz, is_unstable, DiscWave};
use crate::modes::fast;
use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;

/// How a sweep tracks modes.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOptions {
    /// Compute eigenvectors at every point: MAC on every step and the disc wave on every track
    /// point ([`Track::waves`]). Off: vectors only where eigenvalue continuity is ambiguous.
    pub vectors_everywhere: bool,
    /// Most halvings of one ambiguous step.
    pub max_refine: u32,
    /// Solve the grid points in parallel (rayon's current pool).
    pub parallel: bool,
    /// Eigenvalue match: nearest distance at most this fraction of the second nearest.
    pub eigen_margin: f64,
    /// MAC match: smallest best MAC that counts as decisive.
    pub mac_min: f64,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            vectors_everywhere: false,
            max_refine: 6,
            parallel: true,
            eigen_margin: 0.3,
            mac_min: 0.8,
        }
    }
}

/// One tracked mode along a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// `s` at each of [`Sweep::values`], 1/s.
    pub s: Vec<Complex64>,
    /// Disc wave at each value (empty unless `vectors_everywhere`).
    pub waves: Vec<Option<DiscWave>>,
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
}

/// Two tracks meeting at one frequency.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoalescenceKind {
    /// Two neutral modes merge into a flutter pair (one grows).
    Merge,
    /// A flutter pair splits into two neutral modes.
    Split,
}

/// A coalescence (exceptional point) between two tracks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coalescence {
    /// Interpolated coefficient value of the exceptional point.
    pub value: f64,
    /// Both partners (indices into [`Sweep::tracks`]): the growing one first.
    pub tracks: [usize; 2],
    /// Frequency where they meet, Hz (at the first point after the event).
    pub frequency_hz: f64,
    /// Merge or split.
    pub kind: CoalescenceKind,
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
    /// Number of points whose eigenvectors were computed.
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
) -> Result<Snapshot, StudyError> {
    model.set_coefficient(name, value)?;
    let mass = model.mass();
    let k = model.stiffness();
    let s = fast::eigenvalues(&mass, &k)?;
    let x = if vectors {
        Some(fast::align_vectors(&mass, &k, &s)?.0)
    } else {
        None
    };
    Ok(Snapshot { value, s, x })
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
/// assert!(locus.tracks[t].onset().unwrap() < 0.3);
/// ```
pub fn sweep<M: Model + Clone>(
    model: &M,
    name: &str,
    values: &[f64],
    options: &SweepOptions,
) -> Result<Sweep, StudyError> {
    if values.is_empty() {
        return Err(StudyError::Invalid(
            "a sweep needs at least one value".into(),
        ));
    }
    let up = values.windows(2).all(|w| w[1] > w[0]);
    let down = values.windows(2).all(|w| w[1] < w[0]);
    if !(up || down) || values.iter().any(|v| !v.is_finite()) {
        return Err(StudyError::Invalid(format!(
            "sweep values of `{name}` must be finite and strictly monotone"
        )));
    }
    let mut work = model.clone();
    work.set_coefficient(name, values[0])?;
    let vectors = options.vectors_everywhere;
    let grid: Vec<Snapshot> = if options.parallel {
        values
            .par_iter()
            .map_init(|| model.clone(), |m, &v| solve_point(m, name, v, vectors))
            .collect::<Result<_, _>>()?
    } else {
        values
            .iter()
            .map(|&v| solve_point(&mut work, name, v, vectors))
            .collect::<Result<_, _>>()?
    };
    let mut tracker = Tracker::new(work, name, options, grid[0].clone());
    for b in grid.into_iter().skip(1) {
        tracker.step(b, 0, true)?;
    }
    Ok(tracker.finish())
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
            if let Some(x) = &self.cur.x {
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
            let mass = self.model.mass();
            let k = self.model.stiffness();
            snap.x = Some(fast::align_vectors(&mass, &k, &snap.s)?.0);
            self.vector_solves += 1;
        }
        Ok(())
    }

    /// Moves the tracks from `cur` to `b`, refining the step when it is ambiguous.
    fn step(&mut self, mut b: Snapshot, depth: u32, grid: bool) -> Result<(), StudyError> {
        let h = b.value - self.cur.value;
        let n = self.idx.len();
        let pred: Vec<Complex64> = (0..n)
            .map(|t| self.cur.s[self.idx[t]] + self.slope[t] * h)
            .collect();
        // 1. Eigenvalue continuity.
        let eig = eigen_choices(&pred, &b.s, self.options.eigen_margin);
        let mut eig = eig;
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
        let values = self.values;
        let mut tracks: Vec<Track> = self
            .paths
            .into_iter()
            .zip(self.waves)
            .map(|(s, waves)| Track {
                s,
                waves,
                onsets: Vec::new(),
                restabilizations: Vec::new(),
            })
            .collect();
        let mut coalescences = events(&values, &mut tracks);
        coalescences.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.tracks.cmp(&b.tracks)));
        Sweep {
            coefficient: self.name.to_string(),
            values,
            on_grid: self.on_grid,
            tracks,
            coalescences,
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
    fast::by_frequency(&a, &b) != std::cmp::Ordering::Greater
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
    let order = fast::nearest_assignment(&ours, &theirs);
    for (k, &t) in open.iter().enumerate() {
        choice[t] = Some(free[order[k]]);
    }
}

/// Onsets, restabilizations and coalescences from the tracked paths.
fn events(values: &[f64], tracks: &mut [Track]) -> Vec<Coalescence> {
    let mut out = Vec::new();
    let n = tracks.len();
    for k in 0..values.len().saturating_sub(1) {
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
            let (v0, v1) = (values[k], values[k + 1]);
            let value = match partner {
                Some(p) => {
                    let d0 = (tracks[u].s[k] - tracks[p].s[k]).powu(2).re;
                    let d1 = (tracks[u].s[k + 1] - tracks[p].s[k + 1]).powu(2).re;
                    crossing(v0, v1, d0, d1)
                }
                None => crossing(v0, v1, a.re, b.re),
            };
            if ub {
                tracks[u].onsets.push(value);
            } else {
                tracks[u].restabilizations.push(value);
            }
            if let Some(p) = partner {
                out.push(Coalescence {
                    value,
                    tracks: [u, p],
                    frequency_hz: frequency_hz(s_u),
                    kind: if ub {
                        CoalescenceKind::Merge
                    } else {
                        CoalescenceKind::Split
                    },
                });
            }
        }
    }
    out
}

/// Where the line through `(v0, f0)`, `(v1, f1)` crosses zero, clamped to `[v0, v1]`.
fn crossing(v0: f64, v1: f64, f0: f64, f1: f64) -> f64 {
    if f0 == f1 || f0.signum() == f1.signum() {
        return if f0.abs() <= f1.abs() { v0 } else { v1 };
    }
    let r = (f0 / (f0 - f1)).clamp(0.0, 1.0);
    v0 + r * (v1 - v0)
}
