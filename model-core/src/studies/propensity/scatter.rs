//! Declared scatter of runtime coefficients: a distribution per coefficient, optionally truncated.
//!
//! Two ways in: `[[scatter]]` entries of a TOML file ([`ScatterEntry`], deserialized by the
//! caller) and the command line's `NAME=DIST(ARGS)` with an optional `[LO,HI]` truncation
//! ([`parse_vary`]). Both end in a [`Scatter`], whose [`Sampler`] draws values (rand_distr) and
//! maps unit numbers through the inverse CDF (statrs) for stratified designs.

use serde::{Deserialize, Serialize};
use std::fmt;

mod sampler;
pub use sampler::Sampler;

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
        let (distribution, fields) = self.distribution_of(&bad)?;
        self.no_foreign_fields(fields, &bad)?;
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

    /// The entry's distribution from its named fields, with the fields it takes.
    fn distribution_of(
        &self,
        bad: &impl Fn(String) -> ScatterError,
    ) -> Result<(Distribution, &'static [&'static str]), ScatterError> {
        let need = |field: &str, v: Option<f64>| {
            v.ok_or_else(|| {
                bad(format!(
                    "distribution `{}` needs `{field}`",
                    self.distribution
                ))
            })
        };
        let found: (Distribution, &'static [&'static str]) = match self.distribution.as_str() {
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
        Ok(found)
    }

    /// Refuses a field that belongs to another distribution than the entry's (it takes `fields`).
    fn no_foreign_fields(
        &self,
        fields: &[&str],
        bad: &impl Fn(String) -> ScatterError,
    ) -> Result<(), ScatterError> {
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
        Ok(())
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
    let args = vary_numbers(&rest[open + 1..close], kind, &bad)?;
    let truncate = vary_truncation(rest[close + 1..].trim(), &bad)?;
    let distribution = vary_distribution(kind, &args, &bad)?;
    let s = Scatter {
        coefficient: name.to_string(),
        distribution,
        truncate,
    };
    validate(&s).map_err(bad)?;
    Ok(s)
}

/// The comma-separated numbers of `list` (the arguments of `what`).
fn vary_numbers(
    list: &str,
    what: &str,
    bad: &impl Fn(String) -> ScatterError,
) -> Result<Vec<f64>, ScatterError> {
    use crate::brake::reader::echo;
    list.split(',')
        .map(|t| {
            let t = t.trim();
            t.parse::<f64>()
                .map_err(|_| bad(format!("{}: `{}` is not a number", echo(what), echo(t))))
        })
        .collect()
}

/// The truncation `[LO,HI]` written after the distribution, if any.
fn vary_truncation(
    tail: &str,
    bad: &impl Fn(String) -> ScatterError,
) -> Result<Option<[f64; 2]>, ScatterError> {
    use crate::brake::reader::echo;
    if tail.is_empty() {
        return Ok(None);
    }
    let inner = tail
        .strip_prefix('[')
        .and_then(|t| t.strip_suffix(']'))
        .ok_or_else(|| {
            bad(format!(
                "`{}` after the distribution: expected a truncation [LO,HI]",
                echo(tail)
            ))
        })?;
    match vary_numbers(inner, "truncation", bad)?[..] {
        [lo, hi] => Ok(Some([lo, hi])),
        _ => Err(bad("a truncation is [LO,HI], two numbers".into())),
    }
}

/// The distribution `kind` with its numbers `args`, checked for their count.
fn vary_distribution(
    kind: &str,
    args: &[f64],
    bad: &impl Fn(String) -> ScatterError,
) -> Result<Distribution, ScatterError> {
    use crate::brake::reader::echo;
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
    Ok(distribution)
}

/// The distribution's own rules (no model needed): finite numbers, sd > 0, lo < hi, a
/// truncation that keeps some probability.
pub(crate) fn validate(s: &Scatter) -> Result<(), String> {
    validate_parameters(&s.distribution)?;
    if let Some([lo, hi]) = s.truncate {
        validate_truncation(s, lo, hi)?;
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

/// Refuses a value `name = v` that is not a finite number.
fn finite(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} = {} is not a finite number", num(v)))
    }
}

/// The rules on a distribution's own parameters: finite, sd > 0, lo < hi, mode in [lo, hi].
fn validate_parameters(d: &Distribution) -> Result<(), String> {
    match *d {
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
    Ok(())
}

/// The rules on a truncation `[lo, hi]`: finite, lo < hi, and some probability kept.
fn validate_truncation(s: &Scatter, lo: f64, hi: f64) -> Result<(), String> {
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

#[cfg(test)]
mod tests;
