//! Exact onsets of instability along one coefficient, and the stability boundary against a
//! second one (`squeal onset`).
//!
//! [`onsets`] runs a [`sweep`](super::sweep()) over a grid and returns every track's onsets,
//! each refined inside its step to the sweep's `event_tolerance` (1e-9 relative by default) on
//! the tracked mode: a coalescence (two neutral modes merging into a flutter pair) at the zero
//! of `Re (s_a - s_b)^2`, the onset of a damped mode where its `Re s` crosses 0 (see the sweep's
//! module docs, *Events*). The grid only has to separate the events: its step decides which
//! onsets are found, not how exact they are.
//!
//! [`stability_boundary`] repeats the search for each value of a second coefficient and joins
//! the onsets into branches, one per pair (same nodal-diameter count, nearest frequency), so the
//! boundary of each pair can be read or plotted against the second coefficient.

use super::sweep::{check_values, sweep_checked, CrossingKind, SweepOptions};
use super::{admit, coefficient_name, point_values, put, StudyError};
use crate::coefficient::{Admitted, Slot};
use crate::model::Model;
use crate::modes::classify::{
    frequency_hz, is_unstable, DiscWave, UNSTABLE_GROWTH, UNSTABLE_RELATIVE,
};
use num_complex::Complex64;

/// Most grid values of one onset search.
pub const MAX_STEPS: usize = 100_000;

/// How onsets are searched.
#[derive(Clone, Debug, PartialEq)]
pub struct OnsetOptions {
    /// Number of grid values from `from` to `to`, both included (at least 2).
    pub steps: usize,
    /// Tracking and refinement (the event tolerance among them).
    pub sweep: SweepOptions,
}

impl Default for OnsetOptions {
    fn default() -> Self {
        OnsetOptions {
            steps: 71,
            sweep: SweepOptions::default(),
        }
    }
}

/// One onset of instability of a track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onset {
    /// Track number (index into the sweep's tracks: frequency order at `from`).
    pub track: usize,
    /// Coefficient value of the onset (the start of the range for a mode unstable there).
    pub value: f64,
    /// `s` of the mode at `value`, 1/s.
    pub s: Complex64,
    /// Frequency at `value`, Hz.
    pub frequency_hz: f64,
    /// Disc wave at `value` (None: no disc, or the mode does not move it).
    pub wave: Option<DiscWave>,
    /// The partner track when the onset is a coalescence (flutter merge).
    pub partner: Option<usize>,
    /// Whether `value` is refined inside its step; false: the refinement ended on a grid value
    /// and a second search did not confirm it, so `value` is only the grid value where the
    /// mode is first seen unstable (the onset lies within one step before it).
    pub refined: bool,
}

impl Onset {
    /// Dominant nodal-diameter count of the disc wave.
    pub fn nodal_diameters(&self) -> Option<usize> {
        self.wave.map(|w| w.nodal_diameters)
    }
}

/// Every onset along one coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct Onsets {
    /// The coefficient searched.
    pub coefficient: String,
    /// First value of the range.
    pub from: f64,
    /// Last value of the range.
    pub to: f64,
    /// Onsets by increasing distance from `from` (ties by track).
    pub onsets: Vec<Onset>,
    /// Modes already unstable at `from` (no onset in the range: `value` is `from`).
    pub unstable_at_start: Vec<Onset>,
}

impl Onsets {
    /// The first onset, if any.
    pub fn first(&self) -> Option<&Onset> {
        self.onsets.first()
    }
}

/// The grid of `steps` values from `from` to `to`, both included.
fn grid(from: f64, to: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|i| {
            if i + 1 == steps {
                to
            } else {
                from + (to - from) * i as f64 / (steps - 1) as f64
            }
        })
        .collect()
}

/// Every onset of instability of `model` as the coefficient at `slot` goes from `from` to `to`
/// (every grid value checked against its rule once, before any solve).
///
/// ```
/// use model_core::{brakes, Model, RuntimeModel};
/// use model_core::studies::{onsets, OnsetOptions};
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let mu = brake.slot("mu").unwrap();
/// let found = onsets(&brake, mu, 0.0, 0.4, &OnsetOptions::default()).unwrap();
/// let first = found.first().unwrap();
/// assert!(first.partner.is_some()); // a coalescence (mode-coupling flutter)
/// ```
pub fn onsets<M: Model + Clone>(
    model: &M,
    slot: Slot,
    from: f64,
    to: f64,
    options: &OnsetOptions,
) -> Result<Onsets, StudyError> {
    let (values, checked) = onset_grid(model, slot, from, to, options)?;
    options
        .sweep
        .control
        .install(|| onsets_checked(model, checked, &values, options))
}

/// The grid of an onset search, checked (options, range, the coefficient's rule).
fn onset_grid<M: Model + ?Sized>(
    model: &M,
    slot: Slot,
    from: f64,
    to: f64,
    options: &OnsetOptions,
) -> Result<(Vec<f64>, (Admitted, String)), StudyError> {
    let coefficient = coefficient_name(model, slot)?;
    if !(from.is_finite() && to.is_finite()) || from == to {
        return Err(StudyError::Invalid(format!(
            "an onset search of `{coefficient}` needs a finite range with FROM != TO (got {from} to {to})"
        )));
    }
    if !(2..=MAX_STEPS).contains(&options.steps) {
        return Err(StudyError::Invalid(format!(
            "an onset search needs 2 to {MAX_STEPS} steps (got {})",
            options.steps
        )));
    }
    options.sweep.check()?;
    let values = grid(from, to, options.steps);
    let checked = check_values(model, slot, &values, "a sweep")?;
    Ok((values, checked))
}

/// [`onsets`] on a checked grid `values` (from [`onset_grid`]).
fn onsets_checked<M: Model + Clone>(
    model: &M,
    checked: (Admitted, String),
    values: &[f64],
    options: &OnsetOptions,
) -> Result<Onsets, StudyError> {
    let (range, coefficient) = (checked.0, checked.1.clone());
    let (from, to) = (values[0], values[values.len() - 1]);
    let locus = sweep_checked(model, checked, values, &options.sweep)?;
    let mut found: Vec<Onset> = Vec::new();
    let mut at_start = Vec::new();
    for (t, track) in locus.tracks.iter().enumerate() {
        if is_unstable(track.s[0]) {
            at_start.push(Onset {
                track: t,
                value: from,
                s: track.s[0],
                frequency_hz: frequency_hz(track.s[0]),
                wave: track.wave_at(0),
                partner: None,
                refined: true,
            });
        }
        for c in track
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
        {
            let onset = Onset {
                track: t,
                value: c.value,
                s: c.s,
                frequency_hz: c.frequency_hz,
                wave: c.wave,
                partner: c.partner,
                refined: true,
            };
            found.push(confirmed(model, &range, values, onset, &options.sweep)?);
        }
    }
    found.sort_by(|a, b| {
        (a.value - from)
            .abs()
            .total_cmp(&(b.value - from).abs())
            .then(a.track.cmp(&b.track))
    });
    Ok(Onsets {
        coefficient,
        from,
        to,
        onsets: found,
        unstable_at_start: at_start,
    })
}

/// Relative frequency window within which [`confirmed`] looks for the unstable mode of an onset.
const WINDOW: f64 = 0.02;

/// Most solves of [`confirmed`]'s bisection (each halves the bracket: 2^-60 of a step).
const MAX_BISECTIONS: usize = 60;

/// The unstable modes of `m` within [`WINDOW`] of `f0` at `v`, the most growing first.
fn unstable_near<M: Model>(
    m: &mut M,
    range: &Admitted,
    v: f64,
    f0: f64,
    options: &SweepOptions,
) -> Result<Vec<Complex64>, StudyError> {
    put(m, range, v)?;
    let s = point_values(m)?;
    options.control.tick(1);
    let mut near: Vec<Complex64> = s
        .into_iter()
        .filter(|&z| (frequency_hz(z) - f0).abs() <= WINDOW * f0.abs() && is_unstable(z))
        .collect();
    near.sort_by(|a, b| b.re.total_cmp(&a.re));
    Ok(near)
}

/// `onset`, confirmed when its refinement ended on a grid value.
///
/// The sweep refines inside a step on the tracked mode; when the two modes of a weakly damped
/// pair swap tracks inside the step, that refinement can close onto the step's end, a grid
/// value where the mode is already well unstable. Such an onset is searched again by bisection
/// on a test that does not depend on tracking: "more modes within [`WINDOW`] of its frequency
/// are unstable than at the grid value before it". It is `refined` when the grid value has more
/// and the bisection closes to the event tolerance; otherwise (a swap of tracks, or no bracket)
/// it keeps the grid value, not refined.
fn confirmed<M: Model + Clone>(
    model: &M,
    range: &Admitted,
    values: &[f64],
    onset: Onset,
    options: &SweepOptions,
) -> Result<Onset, StudyError> {
    let span = (values[values.len() - 1] - values[0]).abs();
    let tolerance = |v: f64| options.event_tolerance * v.abs().max(1e-3 * span);
    let Some(g) = values
        .iter()
        .position(|&g| (onset.value - g).abs() <= 4.0 * tolerance(g))
    else {
        return Ok(onset);
    };
    // `Re s` zero up to round-off at the grid value: the onset is that value.
    let z = onset.s;
    if !is_unstable(z) && z.re.abs() <= UNSTABLE_GROWTH.max(UNSTABLE_RELATIVE * z.norm()) {
        return Ok(onset);
    }
    let unrefined = Onset {
        refined: false,
        value: values[g],
        ..onset
    };
    if g == 0 {
        return Ok(unrefined);
    }
    let f0 = onset.frequency_hz;
    let mut m = model.clone();
    let mut unstable_near = |v: f64| unstable_near(&mut m, range, v, f0, options);
    // An onset adds an unstable mode near its frequency; the same count on both sides of the
    // step is a swap of tracks, not an onset.
    let (mut lo, mut hi) = (values[g - 1], values[g]);
    let before = unstable_near(lo)?.len();
    let after = unstable_near(hi)?;
    if after.len() <= before {
        return Ok(unrefined);
    }
    let mut s_hi = after[0];
    for _ in 0..MAX_BISECTIONS {
        if (hi - lo).abs() <= tolerance(hi) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let near = unstable_near(mid)?;
        if near.len() > before {
            (hi, s_hi) = (mid, near[0]);
        } else {
            lo = mid;
        }
    }
    if (hi - lo).abs() > tolerance(hi) {
        return Ok(unrefined);
    }
    // The wave at the confirmed onset, from the modes there.
    put(&mut m, range, hi)?;
    let wave = crate::modes::complex_modes(&m)?
        .modes
        .iter()
        .min_by(|a, b| (a.s - s_hi).norm().total_cmp(&(b.s - s_hi).norm()))
        .and_then(|mode| mode.wave);
    Ok(Onset {
        value: hi,
        s: s_hi,
        frequency_hz: frequency_hz(s_hi),
        wave,
        refined: true,
        ..onset
    })
}

/// The onsets of one pair across the values of the second coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryBranch {
    /// Nodal diameters of the pair (None: no disc wave).
    pub nodal_diameters: Option<usize>,
    /// Per value of the second coefficient: the pair's onset there, if it has one in range.
    pub onsets: Vec<Option<Onset>>,
}

/// Onset values of every pair against a second coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityBoundary {
    /// The coefficient searched for onsets.
    pub coefficient: String,
    /// The coefficient stepped.
    pub second: String,
    /// Its values.
    pub second_values: Vec<f64>,
    /// The onset search at each of `second_values`.
    pub scans: Vec<Onsets>,
    /// One branch per pair, by first appearance then frequency.
    pub branches: Vec<BoundaryBranch>,
}

/// Relative frequency distance within which onsets at neighbouring values of the second
/// coefficient belong to one branch.
const BRANCH_FREQUENCY: f64 = 0.15;

/// [`onsets`] at each of `second_values` of the coefficient at `second_slot`, joined into
/// branches. The grid of the searched coefficient and then the values of the second one are
/// each checked against their rule once, before any solve.
pub fn stability_boundary<M: Model + Clone>(
    model: &M,
    slot: Slot,
    from: f64,
    to: f64,
    second_slot: Slot,
    second_values: &[f64],
    options: &OnsetOptions,
) -> Result<StabilityBoundary, StudyError> {
    let second = coefficient_name(model, second_slot)?;
    if second_slot == slot {
        return Err(StudyError::Invalid(format!(
            "the stability boundary needs two different coefficients (both are `{second}`)"
        )));
    }
    if second_values.is_empty() || second_values.iter().any(|v| !v.is_finite()) {
        return Err(StudyError::Invalid(format!(
            "the values of `{second}` must be finite, at least one"
        )));
    }
    let (values, checked) = onset_grid(model, slot, from, to, options)?;
    let second_range = admit(model, second_slot, second_values)?;
    let coefficient = checked.1.clone();
    let scans = options.sweep.control.install(|| {
        let mut scans = Vec::with_capacity(second_values.len());
        for &v in second_values {
            let mut m = model.clone();
            put(&mut m, &second_range, v)?;
            scans.push(onsets_checked(&m, checked.clone(), &values, options)?);
        }
        Ok(scans)
    })?;
    let branches = join_branches(&scans);
    Ok(StabilityBoundary {
        coefficient,
        second,
        second_values: second_values.to_vec(),
        scans,
        branches,
    })
}

/// Joins the onsets of consecutive scans: an onset continues the free branch with its
/// nodal-diameter count whose last onset was on the same track, else the one whose last onset
/// frequency is nearest (within [`BRANCH_FREQUENCY`]), or starts a new branch.
fn join_branches(scans: &[Onsets]) -> Vec<BoundaryBranch> {
    let n = scans.len();
    let mut branches: Vec<BoundaryBranch> = Vec::new();
    for (j, scan) in scans.iter().enumerate() {
        let mut taken = vec![false; branches.len()];
        // Nearest pairs first, so one onset cannot steal a closer one's branch.
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (o, onset) in scan.onsets.iter().enumerate() {
            for (b, branch) in branches.iter().enumerate() {
                let Some(last) = branch.onsets.iter().rev().flatten().next() else {
                    continue;
                };
                if branch.nodal_diameters != onset.nodal_diameters() {
                    continue;
                }
                let d = (onset.frequency_hz - last.frequency_hz).abs()
                    / last.frequency_hz.abs().max(f64::MIN_POSITIVE);
                if d <= BRANCH_FREQUENCY {
                    // The same track (numbered by frequency at `from`) first: pairs of one
                    // nodal-diameter count near one frequency are told apart by it.
                    let other_track = if onset.track == last.track { 0.0 } else { 1.0 };
                    pairs.push((d + other_track, o, b));
                }
            }
        }
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
        let mut placed = vec![false; scan.onsets.len()];
        for (_, o, b) in pairs {
            if !placed[o] && !taken[b] {
                branches[b].onsets[j] = Some(scan.onsets[o]);
                placed[o] = true;
                taken[b] = true;
            }
        }
        for (o, onset) in scan.onsets.iter().enumerate() {
            if !placed[o] {
                let mut onsets = vec![None; n];
                onsets[j] = Some(*onset);
                branches.push(BoundaryBranch {
                    nodal_diameters: onset.nodal_diameters(),
                    onsets,
                });
            }
        }
    }
    branches
}
