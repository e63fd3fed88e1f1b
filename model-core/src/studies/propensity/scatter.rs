//! Declared scatter of runtime coefficients: a distribution per coefficient, optionally truncated.
//!
//! Two ways in: `[[scatter]]` entries of a TOML file ([`ScatterEntry`], deserialized by the
//! caller) and the command line's `NAME=DIST(ARGS)` with an optional `[LO,HI]` truncation
//! ([`parse_vary`]). Both end in a [`Scatter`], whose [`Sampler`] draws values (rand_distr) and
//! maps unit numbers through the inverse CDF (statrs) for stratified designs.

use rand::Rng;
use rand_distr::Distribution as _;
use serde::{Deserialize, Serialize};
use statrs::distribution::ContinuousCDF;
use std::fmt;

/// A distribution of one coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "distribution", rename_all = "lowercase")]
pub enum Distribution {
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// Log-normal: `ln x` is normal with mean `ln median` and standard deviation `sd_log`.
    Lognormal {
        /// Median (> 0).
        median: f64,
        /// Standard deviation of `ln x` (> 0).
        sd_log: f64,
    },
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower end.
        lo: f64,
        /// Upper end (> lo).
        hi: f64,
    },
    /// Triangular on `[lo, hi]` with its peak at `mode`.
    Triangular {
        /// Lower end.
        lo: f64,
        /// Peak (lo <= mode <= hi).
        mode: f64,
        /// Upper end (> lo).
        hi: f64,
    },
}

/// A number as typed: `0.35`, or `1.215e10` for very large and very small magnitudes; an
/// infinite end as `-inf`/`inf` (never the 309 digits of the largest double).
pub fn num(v: f64) -> String {
    if v.is_infinite() {
        return if v < 0.0 { "-inf" } else { "inf" }.to_string();
    }
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Distribution::Normal { mean, sd } => write!(f, "normal({}, {})", num(mean), num(sd)),
            Distribution::Lognormal { median, sd_log } => {
                write!(f, "lognormal({}, {})", num(median), num(sd_log))
            }
            Distribution::Uniform { lo, hi } => write!(f, "uniform({}, {})", num(lo), num(hi)),
            Distribution::Triangular { lo, mode, hi } => {
                write!(f, "triangular({}, {}, {})", num(lo), num(mode), num(hi))
            }
        }
    }
}

/// One declared scatter: which coefficient, its distribution, and an optional truncation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scatter {
    /// Runtime coefficient: a parameter name or a field path.
    pub coefficient: String,
    /// Its distribution.
    pub distribution: Distribution,
    /// Values kept, `[lo, hi]` (the distribution renormalised on it).
    pub truncate: Option<[f64; 2]>,
}

impl fmt::Display for Scatter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.coefficient, self.distribution)?;
        if let Some([lo, hi]) = self.truncate {
            write!(f, " truncated to [{}, {}]", num(lo), num(hi))?;
        }
        Ok(())
    }
}

/// A scatter declaration that cannot be used: which entry, and why (the number at fault).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{entry}: {message}")]
pub struct ScatterError {
    /// The entry: `scatter[2] (mu)` for a file entry, `--vary 'mu=...'` for a flag.
    pub entry: String,
    /// What is wrong with it.
    pub message: String,
}

/// One `[[scatter]]` entry of a TOML file, as written (validated by [`ScatterEntry::to_scatter`]).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterEntry {
    /// Runtime coefficient name.
    pub coefficient: String,
    /// `normal`, `lognormal`, `uniform` or `triangular`.
    pub distribution: String,
    /// Normal mean.
    pub mean: Option<f64>,
    /// Normal standard deviation.
    pub sd: Option<f64>,
    /// Log-normal median.
    pub median: Option<f64>,
    /// Log-normal standard deviation of the logarithm.
    pub sd_log: Option<f64>,
    /// Lower end (uniform, triangular).
    pub lo: Option<f64>,
    /// Peak (triangular).
    pub mode: Option<f64>,
    /// Upper end (uniform, triangular).
    pub hi: Option<f64>,
    /// Truncation `[lo, hi]`.
    pub truncate: Option<Vec<f64>>,
}

/// A TOML scatter file: `[[scatter]]` entries.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterFile {
    /// The entries in file order.
    #[serde(default)]
    pub scatter: Vec<ScatterEntry>,
}

impl ScatterEntry {
    /// The validated scatter of entry number `index` (0-based, as `scatter[index]` in messages).
    pub fn to_scatter(&self, index: usize) -> Result<Scatter, ScatterError> {
        let entry = format!("scatter[{index}] ({})", self.coefficient);
        let bad = |message: String| ScatterError {
            entry: entry.clone(),
            message,
        };
        let need = |field: &str, v: Option<f64>| {
            v.ok_or_else(|| {
                bad(format!(
                    "distribution `{}` needs `{field}`",
                    self.distribution
                ))
            })
        };
        // Fields that belong to another distribution are a mistake worth naming.
        let given: [(&str, Option<f64>); 7] = [
            ("mean", self.mean),
            ("sd", self.sd),
            ("median", self.median),
            ("sd_log", self.sd_log),
            ("lo", self.lo),
            ("mode", self.mode),
            ("hi", self.hi),
        ];
        let (distribution, fields): (Distribution, &[&str]) = match self.distribution.as_str() {
            "normal" => (
                Distribution::Normal {
                    mean: need("mean", self.mean)?,
                    sd: need("sd", self.sd)?,
                },
                &["mean", "sd"],
            ),
            "lognormal" => (
                Distribution::Lognormal {
                    median: need("median", self.median)?,
                    sd_log: need("sd_log", self.sd_log)?,
                },
                &["median", "sd_log"],
            ),
            "uniform" => (
                Distribution::Uniform {
                    lo: need("lo", self.lo)?,
                    hi: need("hi", self.hi)?,
                },
                &["lo", "hi"],
            ),
            "triangular" => (
                Distribution::Triangular {
                    lo: need("lo", self.lo)?,
                    mode: need("mode", self.mode)?,
                    hi: need("hi", self.hi)?,
                },
                &["lo", "mode", "hi"],
            ),
            other => {
                return Err(bad(format!(
                    "unknown distribution `{other}`; known: normal, lognormal, uniform, triangular"
                )))
            }
        };
        if let Some((name, _)) = given
            .iter()
            .find(|(name, v)| v.is_some() && !fields.contains(name))
        {
            return Err(bad(format!(
                "`{name}` does not belong to a {} distribution (it takes {})",
                self.distribution,
                fields.join(", ")
            )));
        }
        let truncate = match self.truncate.as_deref() {
            None => None,
            Some(&[lo, hi]) => Some([lo, hi]),
            Some(other) => {
                return Err(bad(format!(
                    "truncate must be [lo, hi], two numbers; got {} numbers",
                    other.len()
                )))
            }
        };
        let s = Scatter {
            coefficient: self.coefficient.clone(),
            distribution,
            truncate,
        };
        validate(&s).map_err(bad)?;
        Ok(s)
    }
}

/// Parses a command-line declaration `NAME=DIST(A,B[,C])[LO,HI]`, e.g. `mu=uniform(0.1,0.5)` or
/// `k_l=normal(1.215e10,1e9)[1e10,1.4e10]` (the bracket truncates).
pub fn parse_vary(text: &str) -> Result<Scatter, ScatterError> {
    use crate::brake::reader::echo;
    // Echoed cut and escaped: a pasted wall of text or an escape sequence stays out.
    let entry = format!("--vary '{}'", echo(text));
    let bad = |message: String| ScatterError {
        entry: entry.clone(),
        message,
    };
    let (name, rest) = text
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=DIST(ARGS), e.g. mu=uniform(0.1,0.5)".into()))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(bad("the coefficient name is empty".into()));
    }
    let rest = rest.trim();
    let open = rest.find('(').ok_or_else(|| {
        bad(format!(
            "`{}`: expected DIST(ARGS), e.g. uniform(0.1,0.5)",
            echo(rest)
        ))
    })?;
    let close = rest
        .find(')')
        .filter(|&c| c > open)
        .ok_or_else(|| bad(format!("`{}`: missing `)`", echo(rest))))?;
    let kind = rest[..open].trim();
    let numbers = |list: &str, what: &str| -> Result<Vec<f64>, ScatterError> {
        list.split(',')
            .map(|t| {
                let t = t.trim();
                t.parse::<f64>()
                    .map_err(|_| bad(format!("{}: `{}` is not a number", echo(what), echo(t))))
            })
            .collect()
    };
    let args = numbers(&rest[open + 1..close], kind)?;
    let tail = rest[close + 1..].trim();
    let truncate = if tail.is_empty() {
        None
    } else {
        let inner = tail
            .strip_prefix('[')
            .and_then(|t| t.strip_suffix(']'))
            .ok_or_else(|| {
                bad(format!(
                    "`{}` after the distribution: expected a truncation [LO,HI]",
                    echo(tail)
                ))
            })?;
        match numbers(inner, "truncation")?[..] {
            [lo, hi] => Some([lo, hi]),
            _ => return Err(bad("a truncation is [LO,HI], two numbers".into())),
        }
    };
    let arity = |n: usize, names: &str| {
        if args.len() == n {
            Ok(())
        } else {
            Err(bad(format!(
                "{} takes {n} numbers ({names}); got {}",
                echo(kind),
                args.len()
            )))
        }
    };
    let distribution = match kind {
        "normal" => {
            arity(2, "mean, sd")?;
            Distribution::Normal {
                mean: args[0],
                sd: args[1],
            }
        }
        "lognormal" => {
            arity(2, "median, sd_log")?;
            Distribution::Lognormal {
                median: args[0],
                sd_log: args[1],
            }
        }
        "uniform" => {
            arity(2, "lo, hi")?;
            Distribution::Uniform {
                lo: args[0],
                hi: args[1],
            }
        }
        "triangular" => {
            arity(3, "lo, mode, hi")?;
            Distribution::Triangular {
                lo: args[0],
                mode: args[1],
                hi: args[2],
            }
        }
        other => {
            return Err(bad(format!(
                "unknown distribution `{}`; known: normal, lognormal, uniform, triangular",
                echo(other)
            )))
        }
    };
    let s = Scatter {
        coefficient: name.to_string(),
        distribution,
        truncate,
    };
    validate(&s).map_err(bad)?;
    Ok(s)
}

/// The distribution's own rules (no model needed): finite numbers, sd > 0, lo < hi, a
/// truncation that keeps some probability.
pub(crate) fn validate(s: &Scatter) -> Result<(), String> {
    let finite = |name: &str, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {} is not a finite number", num(v)))
        }
    };
    match s.distribution {
        Distribution::Normal { mean, sd } => {
            finite("mean", mean)?;
            finite("sd", sd)?;
            if sd <= 0.0 {
                return Err(format!("sd = {} must be > 0", num(sd)));
            }
        }
        Distribution::Lognormal { median, sd_log } => {
            finite("median", median)?;
            finite("sd_log", sd_log)?;
            if median <= 0.0 {
                return Err(format!("median = {} must be > 0", num(median)));
            }
            if sd_log <= 0.0 {
                return Err(format!("sd_log = {} must be > 0", num(sd_log)));
            }
        }
        Distribution::Uniform { lo, hi } => {
            finite("lo", lo)?;
            finite("hi", hi)?;
            if lo >= hi {
                return Err(format!("lo = {} must be < hi = {}", num(lo), num(hi)));
            }
        }
        Distribution::Triangular { lo, mode, hi } => {
            finite("lo", lo)?;
            finite("mode", mode)?;
            finite("hi", hi)?;
            if lo >= hi {
                return Err(format!("lo = {} must be < hi = {}", num(lo), num(hi)));
            }
            if !(lo..=hi).contains(&mode) {
                return Err(format!(
                    "mode = {} must lie in [lo, hi] = [{}, {}]",
                    num(mode),
                    num(lo),
                    num(hi)
                ));
            }
        }
    }
    if let Some([lo, hi]) = s.truncate {
        finite("truncation lo", lo)?;
        finite("truncation hi", hi)?;
        if lo >= hi {
            return Err(format!(
                "truncation lo = {} must be < hi = {}",
                num(lo),
                num(hi)
            ));
        }
        let sampler = Sampler::new(s)?;
        // A window holding almost nothing would make every draw a far-tail quantile.
        if sampler.mass < 1e-9 {
            return Err(format!(
                "truncation [{}, {}] keeps {:.1e} of {}: nothing to sample",
                num(lo),
                num(hi),
                sampler.mass,
                s.distribution
            ));
        }
    }
    // Quantiles past the largest double (`normal(0, 1e308)`, `lognormal(1, 1e3)`) are no values.
    let sampler = Sampler::new(s)?;
    let (a, b) = (sampler.at(1e-15), sampler.at(1.0 - 1e-15));
    if a.abs() >= f64::MAX || b.abs() >= f64::MAX {
        return Err(format!(
            "{} reaches beyond the largest number (1.8e308); narrow it or truncate it",
            s.distribution
        ));
    }
    Ok(())
}

/// The interval a scatter can give values in (ends may be infinite), with whether each end
/// itself can occur.
pub fn support(s: &Scatter) -> (f64, f64) {
    let (lo, hi) = match s.distribution {
        Distribution::Normal { .. } => (f64::NEG_INFINITY, f64::INFINITY),
        // The log-normal never gives 0, but values come arbitrarily close.
        Distribution::Lognormal { .. } => (f64::MIN_POSITIVE, f64::INFINITY),
        Distribution::Uniform { lo, hi } => (lo, hi),
        Distribution::Triangular { lo, hi, .. } => (lo, hi),
    };
    match s.truncate {
        Some([a, b]) => (lo.max(a), hi.min(b)),
        None => (lo, hi),
    }
}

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
    mass: f64,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_parses_each_distribution_and_truncation() {
        let s = parse_vary("mu=uniform(0.1,0.5)").unwrap();
        assert_eq!(s.distribution, Distribution::Uniform { lo: 0.1, hi: 0.5 });
        let s = parse_vary("k_l = normal(1.215e10, 1e9)[1e10,1.4e10]").unwrap();
        assert_eq!(s.coefficient, "k_l");
        assert_eq!(s.truncate, Some([1e10, 1.4e10]));
        assert!(parse_vary("t=triangular(1,2,4)").is_ok());
        assert!(parse_vary("t=lognormal(1,0.1)").is_ok());
    }

    #[test]
    fn vary_errors_name_the_number() {
        let e = parse_vary("mu=normal(0.3,-1)").unwrap_err();
        assert!(e.message.contains("sd = -1"), "{e}");
        let e = parse_vary("mu=uniform(0.5,0.1)").unwrap_err();
        assert!(e.message.contains("lo = 0.5"), "{e}");
        let e = parse_vary("mu=gamma(1,2)").unwrap_err();
        assert!(e.message.contains("gamma"), "{e}");
        let e = parse_vary("mu=normal(0.3,0.1)[0.5,0.2]").unwrap_err();
        assert!(e.message.contains("truncation lo = 0.5"), "{e}");
        let e = parse_vary("mu=normal(0,1)[50,60]").unwrap_err();
        assert!(e.message.contains("keeps"), "{e}");
        assert!(parse_vary("mu=uniform(0.1,nan)").is_err());
        assert!(parse_vary("mu").is_err());
    }

    #[test]
    fn inverse_cdf_and_cdf_agree_inside_the_truncation() {
        let s = parse_vary("x=normal(1,2)[0,3]").unwrap();
        let d = Sampler::new(&s).unwrap();
        for u in [0.01, 0.3, 0.5, 0.9, 0.999] {
            let x = d.at(u);
            assert!((0.0..=3.0).contains(&x));
            assert!((d.unit(x) - u).abs() < 1e-9, "{u} {x}");
        }
    }
}
