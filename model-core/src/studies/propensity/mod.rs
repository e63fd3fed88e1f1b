//! Squeal propensity: how likely a brake squeals when its coefficients scatter, in which mode
//! family and third-octave band, and which scatter matters.
//!
//! Each sample sets the varied coefficients, solves for the eigenvalues and checks every mode's
//! residual against the trust limit every other command applies ([`Vectors::solve`], damped
//! when the model declares damping). A sample whose solve fails or cannot be trusted is counted
//! as untrusted ([`Tally::untrusted`]) and adds nothing else; a run with more than
//! [`tally::MAX_UNTRUSTED_PERCENT`] % of them has no result ([`Tally::check_trust`]). For the
//! modes that squeal it finds each one's disc wave from its vector by inverse iteration
//! ([`vectors`]: one Hessenberg reduction per squealing sample, `O(n^2)` per mode). Samples are
//! processed in index order in chunks, spread over the rayon pool, and folded into a [`Tally`]
//! of integer counts: memory does not grow with the number of samples, and the result is the
//! same, bit for bit, for any thread count, and for shards merged with [`Tally::merge`]
//! (which refuses a shard no run can give, see [`Tally::check`]).
//!
//! Which input matters: Spearman's rank correlation of each input with the largest growth rate
//! (from bounded joint counts, see [`Tally::rank_correlations`]) and the Sobol indices of the 0/1
//! squeal indicator by pick-freeze on the first `sobol_samples` samples: first order by the
//! Saltelli (2010) estimator `V_j = mean f(B) (f(A_B^j) - f(A))`, total by Jansen's (1999)
//! `mean (f(A) - f(A_B^j))^2 / 2`. These are the estimators Saltelli et al. (2010) found the most
//! accurate of the classical forms, and on a 0/1 indicator every sum is an integer, so shards
//! merge exactly. They cost `d + 1` extra solves per Sobol sample (`d` inputs), hence the
//! separate, smaller sample count.

mod consistency;
pub mod design;
pub mod refusal;
pub mod scatter;
pub mod tally;
pub mod vectors;

pub use design::Method;
pub use scatter::{
    parse_vary, Distribution, Sampler, Scatter, ScatterEntry, ScatterError, ScatterFile,
};
pub use tally::{Estimate, SobolIndex, Tally};
pub use vectors::Vectors;

use super::{Control, StudyError};
use crate::coefficient::Admitted;
use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, frequency_hz, is_unstable};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};
use tally::Contribution;

/// When a mode counts as squealing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// The project's thresholds ([`crate::modes::classify::is_unstable`]).
    Default,
    /// `Re s > G` (1/s).
    MinGrowth(f64),
    /// Damping ratio `-Re s / |s| < Z` (negative: e.g. -0.001).
    MaxDampingRatio(f64),
}

impl Criterion {
    /// Whether a mode with eigenvalue `s` squeals.
    pub fn squeals(self, s: Complex64) -> bool {
        match self {
            Criterion::Default => is_unstable(s),
            Criterion::MinGrowth(g) => s.re > g,
            Criterion::MaxDampingRatio(z) => {
                let r = s.norm();
                r > 0.0 && -s.re / r < z
            }
        }
    }
}

/// What to sample and how.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PropensityOptions {
    /// Sampling design.
    pub method: Method,
    /// Samples in the whole run.
    pub samples: u64,
    /// Seed of every stream.
    pub seed: u64,
    /// This run's slice of the sample indices, `[start, end)` (a shard; the whole run by default).
    pub range: [u64; 2],
    /// Base samples (indices `0..sobol_samples`) that also run the pick-freeze solves.
    pub sobol_samples: u64,
    /// When a mode squeals.
    pub criterion: Criterion,
}

impl PropensityOptions {
    /// Options for `samples` samples, the whole run, with up to 4096 Sobol base samples.
    pub fn new(method: Method, samples: u64, seed: u64) -> PropensityOptions {
        PropensityOptions {
            method,
            samples,
            seed,
            range: [0, samples],
            sobol_samples: samples.min(4096),
            criterion: Criterion::Default,
        }
    }

    /// Shard `k` of `n` (0-based): a contiguous, deterministic slice of the indices.
    pub fn shard(mut self, k: u64, n: u64) -> PropensityOptions {
        let at = |j: u64| ((self.samples as u128 * j as u128) / n.max(1) as u128) as u64;
        self.range = [at(k), at(k + 1)];
        self
    }
}

/// One evaluated sample (the CSV row).
#[derive(Clone, Debug, PartialEq)]
pub struct SampleRecord {
    /// Sample index.
    pub index: u64,
    /// Values of the varied coefficients, in declaration order.
    pub inputs: Vec<f64>,
    /// Whether any mode squeals.
    pub squeals: bool,
    /// Squealing modes.
    pub unstable_modes: usize,
    /// Largest growth rate of any mode, 1/s.
    pub max_growth: f64,
    /// Frequency of that mode, Hz.
    pub frequency_hz: f64,
    /// Its dominant nodal diameters (computed only when it squeals and the model has a disc).
    pub nodal_diameters: Option<usize>,
    /// Its wave: `forward`, `backward` or `standing` (same condition).
    pub wave: Option<&'static str>,
    /// Why the sample's solve cannot be trusted (then it counts in [`Tally::untrusted`] only,
    /// and the fields above say nothing: `squeals` false, growth and frequency NaN).
    pub untrusted: Option<String>,
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Propensity {
    /// The summary (mergeable).
    pub tally: Tally,
    /// Whether the run stopped early, on request or because more than
    /// [`tally::MAX_UNTRUSTED_PERCENT`] % of its samples cannot be trusted whatever the rest
    /// gives (then the tally says how many were done).
    pub stopped: bool,
    /// The first sample whose solve cannot be trusted, with the reason.
    pub first_untrusted: Option<SampleRecord>,
}

/// Samples per worker per chunk: the progress and the records are reported after each chunk,
/// and the workers wait for each other only at its end (the stop flag is looked at before
/// every sample).
const CHUNK_PER_WORKER: u64 = 64;

/// What one sample gives: its record and its contribution to the tally.
type SampleResult = Result<(SampleRecord, Contribution), StudyError>;

/// Checks a scatter against a model: known, distinct coefficients and values the coefficient's
/// rules allow over the whole (truncated) support, as the model's [`Model::check`] judges them.
pub fn check_scatter<M: Model + Clone>(model: &M, scatter: &[Scatter]) -> Result<(), ScatterError> {
    admitted_scatter(model, scatter).map(|_| ())
}

/// [`check_scatter`], returning each entry's slot and checked support.
fn admitted_scatter<M: Model + ?Sized>(
    model: &M,
    scatter: &[Scatter],
) -> Result<Vec<Admitted>, ScatterError> {
    let mut out = Vec::with_capacity(scatter.len());
    for (i, s) in scatter.iter().enumerate() {
        let entry = format!("scatter[{i}] ({})", s.coefficient);
        let bad = |message: String| ScatterError {
            entry: entry.clone(),
            message,
        };
        let slot = model.slot(&s.coefficient).map_err(|e| bad(e.to_string()))?;
        if scatter[..i].iter().any(|o| o.coefficient == s.coefficient) {
            return Err(bad(format!(
                "`{}` is declared twice; give each coefficient one distribution",
                s.coefficient
            )));
        }
        let (lo, hi) = scatter::support(s);
        let rule = model.rule(slot);
        let allowed = |v: f64| model.check(slot, v).is_ok();
        let mut range: Option<Admitted> = None;
        for end in [lo, hi] {
            // An infinite end stands for "arbitrarily large": the largest finite number.
            let x = end.clamp(-f64::MAX, f64::MAX);
            match model.check(slot, x) {
                Ok(c) => range = Some(range.map_or(Admitted::of(c), |r| r.with(c))),
                Err(e) => return Err(bad(refusal::refusal(s, end, rule, &e, &allowed))),
            }
        }
        out.extend(range);
    }
    Ok(out)
}

/// Samples the scatter and tallies the squeal of each sample. `control` is ticked by the samples
/// done and, once its stop flag is set, ends the run after the samples in progress (the result
/// then holds every sample before the first one not done); `on_sample` gets each sample in index
/// order (e.g. a CSV row), and its error stops the run with it.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::{parse_vary, propensity, Method, PropensityOptions};
/// use model_core::studies::Control;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let scatter = [parse_vary("mu=uniform(0.3,0.4)").unwrap()];
/// let mut options = PropensityOptions::new(Method::Sobol, 16, 1);
/// options.sobol_samples = 0;
/// let run = propensity(&brake, &scatter, &options, &Control::new(), &mut |_| Ok(())).unwrap();
/// assert_eq!(run.tally.samples, 16);
/// assert_eq!(run.tally.squeal, 16); // the calibrated brake squeals at every mu in [0.3, 0.4]
/// ```
pub fn propensity<M: Model + Clone>(
    model: &M,
    scatter: &[Scatter],
    options: &PropensityOptions,
    control: &Control,
    on_sample: &mut (dyn FnMut(&SampleRecord) -> Result<(), String> + Send),
) -> Result<Propensity, StudyError> {
    control.install(|| run(model, scatter, options, control, on_sample))
}

/// [`propensity`] on the current thread pool.
fn run<M: Model + Clone>(
    model: &M,
    scatter: &[Scatter],
    options: &PropensityOptions,
    control: &Control,
    on_sample: &mut (dyn FnMut(&SampleRecord) -> Result<(), String> + Send),
) -> Result<Propensity, StudyError> {
    let invalid = |m: String| StudyError::Invalid(m);
    if scatter.is_empty() {
        return Err(invalid(
            "no scatter declared: give --vary NAME=DIST(...) or a [[scatter]] file".into(),
        ));
    }
    let [start, end] = options.range;
    if options.samples == 0 || start > end || end > options.samples {
        return Err(invalid(format!(
            "samples {}..{} of {}: not a slice of the run",
            start, end, options.samples
        )));
    }
    if options.sobol_samples > options.samples {
        return Err(invalid(format!(
            "sobol samples = {} exceeds samples = {}",
            options.sobol_samples, options.samples
        )));
    }
    if options.method == Method::LatinHypercube && options.samples > u32::MAX as u64 {
        return Err(invalid(format!(
            "a Latin hypercube of {} samples: at most {} (one stratum per sample)",
            options.samples,
            u32::MAX
        )));
    }
    if options.method == Method::Sobol && scatter.len() > design::MAX_SOBOL_INPUTS {
        return Err(invalid(format!(
            "{} inputs: the Sobol design takes at most {}",
            scatter.len(),
            design::MAX_SOBOL_INPUTS
        )));
    }
    match options.criterion {
        Criterion::MinGrowth(g) if !g.is_finite() => {
            return Err(invalid(format!("min growth = {g} is not a finite number")))
        }
        Criterion::MaxDampingRatio(z) if !(z.is_finite() && (-1.0..=1.0).contains(&z)) => {
            return Err(invalid(format!(
                "max damping ratio = {z} must be a number in [-1, 1]"
            )))
        }
        _ => {}
    }
    let ranges = admitted_scatter(model, scatter).map_err(|e| invalid(e.to_string()))?;
    let samplers: Vec<Sampler> = scatter
        .iter()
        .map(Sampler::new)
        .collect::<Result<_, _>>()
        .map_err(invalid)?;
    let names: Vec<String> = scatter.iter().map(|s| s.coefficient.clone()).collect();
    let layout = model.layout();
    let threads = rayon::current_num_threads().max(1);
    let mut workers: Vec<Worker<M>> = (0..threads)
        .map(|_| Worker {
            model: model.clone(),
        })
        .collect();
    let plan = Plan {
        samplers: &samplers,
        names: &names,
        ranges: &ranges,
        layout: &layout,
        options,
    };
    let mut tally = Tally::new(names.clone());
    let chunk = CHUNK_PER_WORKER * threads as u64;
    let mut next = start;
    let mut stopped = false;
    let mut first_untrusted = None;
    while next < end {
        // Once the untrusted samples exceed the share of the whole slice, the run fails
        // whatever the rest gives: stop instead of solving them.
        if control.stopped() || tally.untrusted_exceed(end - start) {
            stopped = true;
            break;
        }
        let hi = (next + chunk).min(end);
        // Each worker takes the next sample as it is free (samples differ in cost, and the
        // cores of a shared machine in speed), until the chunk is done or the stop flag is
        // set. (Not `studies::par_each`: that clones the model per call, and these workers keep
        // theirs across chunks; a brake given as matrices is expensive to clone.) The samples
        // taken are always `next..next + taken`, every one finished, tallied in sample order.
        let counter = AtomicU64::new(next);
        let results: Vec<Vec<(u64, SampleResult)>> = workers
            .par_iter_mut()
            .map(|worker| {
                let mut done = Vec::new();
                while !control.stopped() {
                    let i = counter.fetch_add(1, Ordering::Relaxed);
                    if i >= hi {
                        break;
                    }
                    done.push((i, worker.sample(&plan, i)));
                }
                done
            })
            .collect();
        let mut ordered: Vec<Option<SampleResult>> = (next..hi).map(|_| None).collect();
        for (i, r) in results.into_iter().flatten() {
            ordered[(i - next) as usize] = Some(r);
        }
        let taken = ordered.iter().take_while(|r| r.is_some()).count() as u64;
        for r in ordered.into_iter().flatten() {
            let (record, contribution) = r?;
            tally.add(&contribution);
            on_sample(&record).map_err(invalid)?;
            if record.untrusted.is_some() && first_untrusted.is_none() {
                first_untrusted = Some(record);
            }
        }
        next += taken;
        control.tick(taken as usize);
    }
    Ok(Propensity {
        tally,
        stopped,
        first_untrusted,
    })
}

/// Everything a worker reads.
struct Plan<'a> {
    samplers: &'a [Sampler],
    names: &'a [String],
    /// Per input: its slot and the support checked against its rule.
    ranges: &'a [Admitted],
    layout: &'a Layout,
    options: &'a PropensityOptions,
}

/// One thread's model.
struct Worker<M> {
    model: M,
}

impl<M: Model> Worker<M> {
    fn set(&mut self, plan: &Plan<'_>, x: &[f64]) -> Result<(), StudyError> {
        for ((name, range), &v) in plan.names.iter().zip(plan.ranges).zip(x) {
            // Inside the support checked up front: no second rule check. A draw rounded just
            // outside it is checked as any other setting.
            match range.at(v) {
                Some(c) => self.model.apply(c),
                None => self
                    .model
                    .set(range.slot(), v)
                    .map_err(|e| StudyError::Invalid(format!("setting {name} = {v}: {e}")))?,
            }
        }
        Ok(())
    }

    /// The squeal indicator at `x` (values only), or why the solve failed. The residuals are
    /// checked on the base samples only: a pick-freeze point has the same distribution as a
    /// base sample, so the base samples' untrusted share estimates these points' too, and a
    /// values-only solve costs half of one with vectors.
    fn squeals(&mut self, plan: &Plan<'_>, x: &[f64]) -> Result<Result<bool, String>, StudyError> {
        self.set(plan, x)?;
        let c = plan.options.criterion;
        Ok(match crate::modes::eigenvalues_of(&self.model) {
            Ok(s) => Ok(s.iter().any(|&s| c.squeals(s))),
            Err(e) => Err(e.to_string()),
        })
    }

    fn sample(
        &mut self,
        plan: &Plan<'_>,
        index: u64,
    ) -> Result<(SampleRecord, Contribution), StudyError> {
        let o = plan.options;
        let d = plan.samplers.len();
        let mut rng = design::stream(o.seed, index);
        let draw = |rng: &mut rand_chacha::ChaCha8Rng, first: usize| -> (Vec<f64>, Vec<f64>) {
            match o.method {
                Method::MonteCarlo => {
                    let x: Vec<f64> = plan.samplers.iter().map(|s| s.draw(rng)).collect();
                    let u = plan
                        .samplers
                        .iter()
                        .zip(&x)
                        .map(|(s, &v)| s.unit(v))
                        .collect();
                    (x, u)
                }
                method => {
                    let u = design::unit_point(method, o.seed, o.samples, index, first, d, rng);
                    let x = plan
                        .samplers
                        .iter()
                        .zip(&u)
                        .map(|(s, &u)| s.at(u))
                        .collect();
                    (x, u)
                }
            }
        };
        let (xa, units) = draw(&mut rng, 0);
        self.set(plan, &xa)?;
        let (point, vectors) = match Vectors::solve(&self.model) {
            Ok(solved) => solved,
            Err(e) => return Ok(untrusted(index, xa, e.to_string())),
        };
        let c = o.criterion;
        let top = point
            .iter()
            .copied()
            .max_by(|p, q| p.re.total_cmp(&q.re))
            .unwrap_or_default();
        let mut families = Vec::new();
        let mut nds = Vec::new();
        let mut bands = Vec::new();
        let mut top_wave = None;
        let mut unstable_modes = 0;
        for &s in point.iter().filter(|&&s| c.squeals(s)) {
            unstable_modes += 1;
            let band = tally::band_of(frequency_hz(s));
            if !bands.contains(&band) {
                bands.push(band);
            }
            let wave = if plan.layout.disc().is_some() {
                wave_of(&vectors, plan.layout, s)
            } else {
                None
            };
            let family = match wave {
                Some((k, w)) => {
                    if !nds.contains(&(k as u32)) {
                        nds.push(k as u32);
                    }
                    format!("{k} {w}")
                }
                None => "-".to_string(),
            };
            if !families.contains(&family) {
                families.push(family);
            }
            if s == top {
                top_wave = wave;
            }
        }
        let squeals = unstable_modes > 0;
        let sobol = if index < o.sobol_samples {
            let (xb, _) = draw(&mut rng, d);
            // A pick-freeze solve that cannot be trusted makes the whole sample untrusted.
            let fb = match self.squeals(plan, &xb)? {
                Ok(f) => f,
                Err(why) => return Ok(untrusted(index, xa, why)),
            };
            let mut fab = Vec::with_capacity(d);
            for j in 0..d {
                let mut x = xa.clone();
                x[j] = xb[j];
                match self.squeals(plan, &x)? {
                    Ok(f) => fab.push(f),
                    Err(why) => return Ok(untrusted(index, xa, why)),
                }
            }
            Some((fb, fab))
        } else {
            None
        };
        let record = SampleRecord {
            index,
            inputs: xa,
            squeals,
            unstable_modes,
            max_growth: top.re,
            frequency_hz: frequency_hz(top),
            nodal_diameters: top_wave.map(|w| w.0),
            wave: top_wave.map(|w| w.1),
            untrusted: None,
        };
        let contribution = Contribution {
            index,
            units,
            max_growth: top.re,
            squeals,
            families,
            nodal_diameters: nds,
            bands,
            sobol,
            untrusted: false,
        };
        Ok((record, contribution))
    }
}

/// What an untrusted sample gives: its record saying why, and a contribution that counts it
/// as untrusted only.
fn untrusted(index: u64, inputs: Vec<f64>, why: String) -> (SampleRecord, Contribution) {
    let record = SampleRecord {
        index,
        inputs,
        squeals: false,
        unstable_modes: 0,
        max_growth: f64::NAN,
        frequency_hz: f64::NAN,
        nodal_diameters: None,
        wave: None,
        untrusted: Some(why),
    };
    let contribution = Contribution {
        index,
        units: Vec::new(),
        max_growth: f64::NAN,
        squeals: false,
        families: Vec::new(),
        nodal_diameters: Vec::new(),
        bands: Vec::new(),
        sobol: None,
        untrusted: true,
    };
    (record, contribution)
}

/// `forward` (D > 0.5), `backward` (D < -0.5) or `standing`.
fn wave_label(direction: f64) -> &'static str {
    if direction > 0.5 {
        "forward"
    } else if direction < -0.5 {
        "backward"
    } else {
        "standing"
    }
}

/// Nodal diameters and wave of the mode with eigenvalue `s`, from its right vector.
pub fn wave_of(vectors: &Vectors, layout: &Layout, s: Complex64) -> Option<(usize, &'static str)> {
    let q = vectors.vector(s)?;
    let w = disc_wave(layout, &q)?;
    Some((w.nodal_diameters, wave_label(w.direction)))
}
