//! One sample of a propensity run: draw its inputs, set them on the worker's model, solve with
//! every residual checked ([`Vectors::solve`]), and classify the squealing modes by their disc
//! wave from the vectors that check computed; for a Sobol base sample also the pick-freeze
//! solves (values only).

use super::design::{self, Sampling};
use super::tally::{self, Contribution};
use super::{PropensityOptions, SampleRecord, Sampler};
use crate::coefficient::Admitted;
use crate::model::{Layout, Model};
use crate::modes::classify::frequency_hz;
use crate::modes::vectors::Vectors;
use crate::modes::wave_name;
use crate::studies::StudyError;
use num_complex::Complex64;
use rand_chacha::ChaCha8Rng;

/// Everything a worker reads.
pub(super) struct Plan<'a> {
    pub(super) samplers: &'a [Sampler],
    pub(super) names: &'a [String],
    /// Per input: its slot and the support checked against its rule.
    pub(super) ranges: &'a [Admitted],
    pub(super) layout: &'a Layout,
    pub(super) options: &'a PropensityOptions,
}

/// One thread's model.
pub(super) struct Worker<M> {
    pub(super) model: M,
}

/// What the squealing modes of one solve give the tally and the record.
struct Squealing {
    /// Squealing modes.
    count: usize,
    /// Their distinct families (`"{k} {wave}"`, or `-` without a disc wave), in solver order.
    families: Vec<String>,
    /// Their distinct nodal diameters.
    nodal_diameters: Vec<u32>,
    /// Their distinct third-octave bands.
    bands: Vec<i32>,
    /// The disc wave of the fastest-growing mode, when it squeals.
    top_wave: Option<(usize, &'static str)>,
}

/// A sample's inputs and their ranks in their distributions, in [0, 1].
fn draw(plan: &Plan<'_>, rng: &mut ChaCha8Rng, index: u64, first: usize) -> (Vec<f64>, Vec<f64>) {
    let o = plan.options;
    match o.method {
        Sampling::MonteCarlo => {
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
            let d = plan.samplers.len();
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
}

/// The squealing modes of a solve whose largest growth is `top`, each classified by the disc
/// wave of its kept vector.
fn squealing(solved: &Vectors, plan: &Plan<'_>, top: Complex64) -> Squealing {
    let c = plan.options.criterion;
    let mut out = Squealing {
        count: 0,
        families: Vec::new(),
        nodal_diameters: Vec::new(),
        bands: Vec::new(),
        top_wave: None,
    };
    for (j, &s) in solved.s.iter().enumerate().filter(|&(_, &s)| c.squeals(s)) {
        out.count += 1;
        let band = tally::band_of(frequency_hz(s));
        if !out.bands.contains(&band) {
            out.bands.push(band);
        }
        let wave = solved
            .disc_wave(plan.layout, j)
            .map(|w| (w.nodal_diameters, wave_name(w.direction)));
        let family = match wave {
            Some((k, w)) => {
                if !out.nodal_diameters.contains(&(k as u32)) {
                    out.nodal_diameters.push(k as u32);
                }
                format!("{k} {w}")
            }
            None => "-".to_string(),
        };
        if !out.families.contains(&family) {
            out.families.push(family);
        }
        if s == top {
            out.top_wave = wave;
        }
    }
    out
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

    /// The pick-freeze indicators of a Sobol base sample `xa`: `f(B)` and `f(A_B^j)` per input,
    /// or why one of their solves failed.
    fn pick_freeze(
        &mut self,
        plan: &Plan<'_>,
        rng: &mut ChaCha8Rng,
        index: u64,
        xa: &[f64],
    ) -> Result<Result<(bool, Vec<bool>), String>, StudyError> {
        let (xb, _) = draw(plan, rng, index, plan.samplers.len());
        let fb = match self.squeals(plan, &xb)? {
            Ok(f) => f,
            Err(why) => return Ok(Err(why)),
        };
        let mut fab = Vec::with_capacity(xa.len());
        for j in 0..xa.len() {
            let mut x = xa.to_vec();
            x[j] = xb[j];
            match self.squeals(plan, &x)? {
                Ok(f) => fab.push(f),
                Err(why) => return Ok(Err(why)),
            }
        }
        Ok(Ok((fb, fab)))
    }

    /// Sample `index`: its record and its contribution to the tally.
    pub(super) fn sample(
        &mut self,
        plan: &Plan<'_>,
        index: u64,
    ) -> Result<(SampleRecord, Contribution), StudyError> {
        let o = plan.options;
        let mut rng = design::stream(o.seed, index);
        let (xa, units) = draw(plan, &mut rng, index, 0);
        self.set(plan, &xa)?;
        let solved = match Vectors::solve(&self.model) {
            Ok(solved) => solved,
            Err(e) => return Ok(untrusted(index, xa, e.to_string())),
        };
        let top = solved
            .s
            .iter()
            .copied()
            .max_by(|p, q| p.re.total_cmp(&q.re))
            .unwrap_or_default();
        let modes = squealing(&solved, plan, top);
        let squeals = modes.count > 0;
        let sobol = if index < o.sobol_samples {
            // A pick-freeze solve that cannot be trusted makes the whole sample untrusted.
            match self.pick_freeze(plan, &mut rng, index, &xa)? {
                Ok(f) => Some(f),
                Err(why) => return Ok(untrusted(index, xa, why)),
            }
        } else {
            None
        };
        let record = SampleRecord {
            index,
            inputs: xa,
            squeals,
            unstable_modes: modes.count,
            max_growth: top.re,
            frequency_hz: frequency_hz(top),
            nodal_diameters: modes.top_wave.map(|w| w.0),
            wave: modes.top_wave.map(|w| w.1),
            untrusted: None,
        };
        let contribution = Contribution {
            index,
            units,
            max_growth: top.re,
            squeals,
            families: modes.families,
            nodal_diameters: modes.nodal_diameters,
            bands: modes.bands,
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
