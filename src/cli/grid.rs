//! Coefficient grids shared by the commands that vary a coefficient (`sweep`, `onset`, `map`):
//! the range flags `--param/--from/--to/--steps` ([`RangeArgs`]), the values from FROM to TO,
//! the `NAME:FROM:TO:N` axis syntax, the coefficient names resolved to slots, and the studies'
//! refusal of a value (checked once, before anything is solved) told with the flag that gave it.

use super::brake::finite;
use super::error::CliError;
use super::format;
use clap::Args;
use model_core::studies::StudyError;
use model_core::{CoefficientError, Model, Slot};

/// The range of one coefficient, flattened into `sweep` and `onset` (each adds to the help of
/// `--steps` what the steps do there).
#[derive(Args, Clone, Debug)]
pub struct RangeArgs {
    /// Runtime coefficient to vary: a parameter name (mu, n0, k_l, t, k_p6 built in) or a field path.
    #[arg(long, default_value = "mu")]
    pub param: String,

    /// First value.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = finite)]
    pub from: f64,

    /// Last value.
    #[arg(long, default_value_t = 0.7, allow_negative_numbers = true, value_parser = finite)]
    pub to: f64,

    /// Number of values from FROM to TO, both included.
    #[arg(long, default_value_t = 71, value_parser = clap::value_parser!(u32).range(2..=MAX_STEPS as i64))]
    pub steps: u32,
}

/// Largest `--steps`.
pub const MAX_STEPS: u32 = 100_000;

impl RangeArgs {
    /// The `--steps` values from FROM to TO; a usage error when FROM = TO (`nothing` says what
    /// that leaves undone: `nothing to sweep`).
    pub fn values(&self, nothing: &str) -> Result<Vec<f64>, CliError> {
        if self.from == self.to {
            return Err(CliError::usage(format!(
                "--from and --to are both {}: {nothing}",
                format::value(self.from)
            )));
        }
        Ok(grid(self.from, self.to, self.steps as usize))
    }
}

/// `n` evenly spaced values from `from` to `to`, both included (`n = 1`: just `from`).
pub fn grid(from: f64, to: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![from];
    }
    (0..n)
        .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
        .collect()
}

/// One axis of a grid: a coefficient and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Coefficient name.
    pub name: String,
    /// Values, first to last.
    pub values: Vec<f64>,
}

/// Largest number of values on one axis of `NAME:FROM:TO:N`.
pub const MAX_AXIS: u32 = 1000;

/// Parses `NAME:FROM:TO:N` (N values from FROM to TO, both included).
pub fn parse_axis(s: &str) -> Result<Axis, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [name, from, to, n] = parts[..] else {
        return Err(format!("`{s}`: expected NAME:FROM:TO:N, e.g. mu:0:0.7:15"));
    };
    if name.trim().is_empty() {
        return Err(format!("`{s}`: the coefficient name is empty"));
    }
    let num = |t: &str| match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}`: `{t}` is not a finite number")),
    };
    let (from, to) = (num(from)?, num(to)?);
    let n: u32 = n
        .trim()
        .parse()
        .ok()
        .filter(|&n| (1..=MAX_AXIS).contains(&n))
        .ok_or_else(|| format!("`{s}`: N = `{n}` must be a whole number from 1 to {MAX_AXIS}"))?;
    if n > 1 && from == to {
        return Err(format!("`{s}`: FROM and TO must differ for N > 1"));
    }
    Ok(Axis {
        name: name.trim().to_string(),
        values: grid(from, to, n as usize),
    })
}

/// The slot of coefficient `name`, given with `flag`: an unknown name is a usage error naming
/// the flag (with the model's did-you-mean). Names are resolved here, once; the studies take
/// the slot.
pub fn slot_of<M: Model + ?Sized>(model: &M, name: &str, flag: &str) -> Result<Slot, CliError> {
    model.slot(name).map_err(|e| CliError::from(e).within(flag))
}

/// A study's error as the CLI says it. A value a coefficient's rule refuses (each study checks
/// every value once, before any solve) names the flag that gave it, `flags` pairing each flag
/// with its coefficient's name: `--param mu = -0.1: ...`. Anything else is `within what`.
pub fn study_error(e: StudyError, flags: &[(&str, &str)], what: &str) -> CliError {
    if let StudyError::Coefficient(CoefficientError::Invalid { name, value, .. }) = &e {
        if let Some((flag, _)) = flags.iter().find(|(_, n)| n == name) {
            let at = format!("{flag} {name} = {}", format::value(*value));
            return CliError::from(e).within(at);
        }
    }
    CliError::from(e).within(what)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_needs_two_ends() {
        let range = |from, to| RangeArgs {
            param: "mu".into(),
            from,
            to,
            steps: 3,
        };
        assert_eq!(range(0.0, 1.0).values("x").unwrap(), vec![0.0, 0.5, 1.0]);
        let e = range(0.3, 0.3).values("nothing to sweep").unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("both 0.3: nothing to sweep"),
            "{}",
            e.message
        );
    }

    #[test]
    fn grids_hold_both_ends() {
        assert_eq!(grid(0.0, 1.0, 3), vec![0.0, 0.5, 1.0]);
        assert_eq!(grid(2.0, 5.0, 1), vec![2.0]);
    }

    #[test]
    fn axes_parse_and_refuse_with_the_value() {
        let a = parse_axis("mu:0:0.7:15").unwrap();
        assert_eq!((a.name.as_str(), a.values.len()), ("mu", 15));
        assert_eq!(a.values[14], 0.7);
        for bad in [
            "mu:0:nan:3",
            "mu:0:1",
            ":0:1:2",
            "mu:0:1:0",
            "mu:1:1:2",
            "mu:0:1:1001",
        ] {
            let e = parse_axis(bad).unwrap_err();
            assert!(e.contains(bad), "{e}");
        }
    }
}
