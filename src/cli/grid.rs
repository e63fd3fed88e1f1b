//! Coefficient grids shared by the commands that vary a coefficient (`sweep`, `map`): the values
//! from FROM to TO, the `NAME:FROM:TO:N` axis syntax, and the check of every value against the
//! model's own coefficient rules before anything is solved.

use super::error::CliError;
use super::format;
use model_core::Model;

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

/// Checks `name` and every value of it on a copy of `model` before any solve: an unknown name
/// (the model's error has a did-you-mean) or a value the model's rules refuse is a usage error
/// naming both.
pub fn check_values<M: Model + Clone>(
    model: &M,
    name: &str,
    values: &[f64],
    flag: &str,
) -> Result<(), CliError> {
    let mut probe = model.clone();
    for &v in values {
        if let Err(e) = probe.set_coefficient(name, v) {
            return Err(CliError::from(e).within(format!("{flag} {name} = {}", format::value(v))));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
