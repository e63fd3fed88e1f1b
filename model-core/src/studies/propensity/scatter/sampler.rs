//! Sampling a declared scatter: draws (rand_distr) and the inverse CDF (statrs) of one
//! distribution, truncated or not.

use super::*;
use rand::Rng;
use rand_distr::Distribution as _;
use statrs::distribution::ContinuousCDF;

/// The two libraries' view of one distribution: rand_distr to draw, statrs for the CDF.
#[derive(Clone, Debug)]
enum Pair {
    Normal(rand_distr::Normal<f64>, statrs::distribution::Normal),
    Lognormal(rand_distr::LogNormal<f64>, statrs::distribution::LogNormal),
    Uniform(rand_distr::Uniform<f64>, statrs::distribution::Uniform),
    Triangular(
        rand_distr::Triangular<f64>,
        statrs::distribution::Triangular,
    ),
}

/// Draws values of one scatter: directly (Monte Carlo) or from a unit number (stratified designs).
#[derive(Clone, Debug)]
pub struct Sampler {
    pair: Pair,
    /// Truncation window (infinite when none).
    lo: f64,
    hi: f64,
    /// CDF at the window's ends.
    f_lo: f64,
    f_hi: f64,
    /// Probability inside the window.
    pub(super) mass: f64,
}

/// Rejection tries for a truncated Monte Carlo draw before falling back to the inverse CDF.
const REJECTION_TRIES: usize = 64;

impl Sampler {
    /// The sampler of a validated scatter.
    pub fn new(s: &Scatter) -> Result<Sampler, String> {
        let e = |e: &dyn fmt::Display| format!("{}: {e}", s.distribution);
        let pair = match s.distribution {
            Distribution::Normal { mean, sd } => Pair::Normal(
                rand_distr::Normal::new(mean, sd).map_err(|x| e(&x))?,
                statrs::distribution::Normal::new(mean, sd).map_err(|x| e(&x))?,
            ),
            Distribution::Lognormal { median, sd_log } => Pair::Lognormal(
                rand_distr::LogNormal::new(median.ln(), sd_log).map_err(|x| e(&x))?,
                statrs::distribution::LogNormal::new(median.ln(), sd_log).map_err(|x| e(&x))?,
            ),
            Distribution::Uniform { lo, hi } => Pair::Uniform(
                rand_distr::Uniform::new_inclusive(lo, hi).map_err(|x| e(&x))?,
                statrs::distribution::Uniform::new(lo, hi).map_err(|x| e(&x))?,
            ),
            Distribution::Triangular { lo, mode, hi } => Pair::Triangular(
                rand_distr::Triangular::new(lo, hi, mode).map_err(|x| e(&x))?,
                statrs::distribution::Triangular::new(lo, hi, mode).map_err(|x| e(&x))?,
            ),
        };
        // Values are kept in the support (the inverse CDF of a triangular distribution rounds
        // below its lower end) and finite: a far-tail quantile past the largest double is kept at
        // it (`validate` refuses a distribution that gets there within 1e-15).
        let (lo, hi) = support(s);
        let (lo, hi) = (lo.max(f64::MIN), hi.min(f64::MAX));
        let mut out = Sampler {
            pair,
            lo,
            hi,
            f_lo: 0.0,
            f_hi: 1.0,
            mass: 1.0,
        };
        if s.truncate.is_some() {
            out.f_lo = out.cdf_raw(lo);
            out.f_hi = out.cdf_raw(hi);
            out.mass = out.f_hi - out.f_lo;
            // Ends far apart (`triangular(-1e300, 0, 1e300)`) overflow the CDF into NaN, which
            // the inverse CDF would panic on.
            if !(out.f_lo.is_finite() && out.f_hi.is_finite() && out.mass.is_finite()) {
                return Err(format!(
                    "{}: its distribution function cannot be evaluated at the truncation",
                    s.distribution
                ));
            }
        }
        Ok(out)
    }

    fn cdf_raw(&self, x: f64) -> f64 {
        match &self.pair {
            Pair::Normal(_, d) => d.cdf(x),
            Pair::Lognormal(_, d) => d.cdf(x),
            Pair::Uniform(_, d) => d.cdf(x),
            Pair::Triangular(_, d) => d.cdf(x),
        }
    }

    fn inverse_raw(&self, p: f64) -> f64 {
        // statrs panics outside [0, 1]; round-off in f_lo + u * mass must not reach it.
        let p = p.clamp(0.0, 1.0);
        match &self.pair {
            Pair::Normal(_, d) => d.inverse_cdf(p),
            Pair::Lognormal(_, d) => d.inverse_cdf(p),
            Pair::Uniform(_, d) => d.inverse_cdf(p),
            Pair::Triangular(_, d) => d.inverse_cdf(p),
        }
    }

    /// The value at unit number `u` in (0, 1): the inverse CDF of the truncated distribution.
    pub fn at(&self, u: f64) -> f64 {
        let x = self.inverse_raw(self.f_lo + u * self.mass);
        x.clamp(self.lo, self.hi)
    }

    /// The truncated CDF at `x`, in [0, 1] (the value's rank among all the scatter can give).
    pub fn unit(&self, x: f64) -> f64 {
        if self.mass <= 0.0 {
            return 0.5;
        }
        ((self.cdf_raw(x) - self.f_lo) / self.mass).clamp(0.0, 1.0)
    }

    /// A Monte Carlo draw with rand_distr (rejection for a truncation; after
    /// `REJECTION_TRIES` misses, the inverse CDF of one more uniform, so the loop is bounded).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        for _ in 0..REJECTION_TRIES {
            let x = match &self.pair {
                Pair::Normal(d, _) => d.sample(rng),
                Pair::Lognormal(d, _) => d.sample(rng),
                Pair::Uniform(d, _) => d.sample(rng),
                Pair::Triangular(d, _) => d.sample(rng),
            };
            if (self.lo..=self.hi).contains(&x) {
                return x;
            }
        }
        let u: f64 = rand_distr::StandardUniform.sample(rng);
        self.at(u)
    }
}
