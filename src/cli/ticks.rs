//! Plot axes that place and label their own ticks: one rule for every axis of every figure.
//!
//! plotters' own `f64` axes pass tick values with float noise (`-1.11e-16` for zero) to the
//! label formatter, which cannot know the step it should round to. [`Linear`] and [`Log`] are
//! plotters coordinates that choose the ticks (multiples of a 1-2-5 step, or powers of ten) and
//! format them themselves, so a chart built on them cannot print a noisy label:
//! - every label is rounded to the axis' step, and zero prints as `0`;
//! - one notation along an axis: fixed decimals when every tick lies in 1e-3 ..= 1e5 (or is 0),
//!   otherwise exponent form with one mantissa precision (`1.0e9`, `1.5e9`, `2.0e9`).

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use std::ops::Range;

/// Tick labels an axis aims at (at most this many).
pub const LABELS: usize = 8;

/// A step of the 1-2-5 series: `mantissa * 10^exponent`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// 1, 2 or 5.
    pub mantissa: u32,
    /// Power of ten.
    pub exponent: i32,
}

impl Step {
    /// The step as a number.
    pub fn value(self) -> f64 {
        f64::from(self.mantissa) * pow10(self.exponent)
    }

    /// The smallest 1-2-5 step that puts at most `max` ticks on `lo..=hi` (`hi > lo`).
    pub fn for_range(lo: f64, hi: f64, max: usize) -> Step {
        let span = hi - lo;
        let max = max.max(2);
        // Start one decade below the span / max estimate and walk up the series: bounded (at
        // most a dozen candidates), since the estimate is within a decade of the answer.
        let estimate = (span / max as f64).log10().floor();
        let mut exponent = if estimate.is_finite() {
            estimate.clamp(-330.0, 330.0) as i32 - 1
        } else {
            0
        };
        loop {
            for mantissa in [1, 2, 5] {
                let step = Step { mantissa, exponent };
                if count(lo, hi, step.value()) <= max || exponent > 330 {
                    return step;
                }
            }
            exponent += 1;
        }
    }

    /// The finer step of the light grid lines between ticks.
    fn minor(self) -> Step {
        match self.mantissa {
            1 => Step {
                mantissa: 2,
                exponent: self.exponent - 1,
            },
            2 => Step {
                mantissa: 5,
                exponent: self.exponent - 1,
            },
            _ => Step {
                mantissa: 1,
                exponent: self.exponent,
            },
        }
    }
}

/// `10^e` without the round-off of `powi` for negative `e` (`1e-3` is exact to the last bit).
fn pow10(e: i32) -> f64 {
    if e >= 0 {
        10f64.powi(e)
    } else {
        1.0 / 10f64.powi(-e)
    }
}

/// Number of multiples of `step` in `lo..=hi`.
fn count(lo: f64, hi: f64, step: f64) -> usize {
    // (a tick at an end of the range counts despite round-off in the division)
    let (a, b) = ((lo / step - 1e-9).ceil(), (hi / step + 1e-9).floor());
    if b < a {
        0
    } else {
        (b - a) as usize + 1
    }
}

/// The multiples of `step` in `lo..=hi`, each computed as `k * step` (zero is exactly 0).
fn multiples(lo: f64, hi: f64, step: Step) -> Vec<f64> {
    let s = step.value();
    let (a, b) = (
        (lo / s - 1e-9).ceil() as i64,
        (hi / s + 1e-9).floor() as i64,
    );
    // (bounded: `for_range` chose the step so there are at most a few hundred)
    (a..=b.min(a + 1000))
        .map(|k| {
            if step.exponent < 0 {
                // k * m / 10^n rounds once, where k * (m * 10^-n) would round twice.
                (k * i64::from(step.mantissa)) as f64 / pow10(-step.exponent)
            } else {
                k as f64 * s
            }
        })
        .collect()
}

/// How one axis prints its numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Notation {
    /// Fixed, with this many decimals.
    Fixed(usize),
    /// Exponent form, with this many mantissa decimals.
    Exponent(usize),
}

impl Notation {
    /// The notation for `ticks` spaced by `step` (or, with `step` None, powers of ten).
    fn of(ticks: &[f64], step: Step) -> Notation {
        let top = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let fixed = ticks
            .iter()
            .all(|&v| v == 0.0 || (1e-3..1e5).contains(&v.abs()));
        if fixed && top > 0.0 {
            Notation::Fixed((-step.exponent).max(0) as usize)
        } else {
            // Digits of the largest tick's exponent down to the step's.
            let e = if top > 0.0 {
                top.log10().floor() as i32
            } else {
                step.exponent
            };
            Notation::Exponent((e - step.exponent).max(0) as usize)
        }
    }

    /// `v` in this notation; a value that rounds to zero prints as `0`.
    fn format(self, v: f64) -> String {
        let s = match self {
            Notation::Fixed(d) => format!("{v:.d$}"),
            Notation::Exponent(d) => format!("{v:.d$e}"),
        };
        let mantissa = s.split('e').next().unwrap_or("");
        if mantissa.chars().any(|c| ('1'..='9').contains(&c)) {
            s
        } else {
            "0".into()
        }
    }
}

/// A linear axis over `lo..hi` with its own ticks and labels.
#[derive(Clone, Debug)]
pub struct Linear {
    lo: f64,
    hi: f64,
    step: Step,
    notation: Notation,
}

/// A linear axis over `range` with up to [`LABELS`] ticks (a flat or non-finite range gets a
/// width around it).
pub fn linear(range: Range<f64>) -> Linear {
    linear_with(range, LABELS)
}

/// A linear axis over `range` with up to `labels` ticks.
pub fn linear_with(range: Range<f64>, labels: usize) -> Linear {
    let (mut lo, mut hi) = (range.start.min(range.end), range.start.max(range.end));
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= hi.abs().max(lo.abs()) * 1e-12 {
        let w = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo, hi) = (lo - w, hi + w);
    }
    let step = Step::for_range(lo, hi, labels);
    let notation = Notation::of(&multiples(lo, hi, step), step);
    Linear {
        lo,
        hi,
        step,
        notation,
    }
}

impl Linear {
    /// The tick values (multiples of the step inside the range).
    pub fn ticks(&self) -> Vec<f64> {
        multiples(self.lo, self.hi, self.step)
    }
}

impl Ranged for Linear {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let r = (v - self.lo) / (self.hi - self.lo);
        let r = if r.is_finite() {
            r.clamp(-10.0, 11.0)
        } else {
            0.0
        };
        limit.0 + ((limit.1 - limit.0) as f64 * r).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() && hint.max_num_points() > 2 * LABELS {
            multiples(self.lo, self.hi, self.step.minor())
        } else {
            self.ticks()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Linear {
    fn format_ext(&self, v: &f64) -> String {
        self.notation.format(*v)
    }
}

/// A logarithmic axis over `lo..hi` (`0 < lo < hi`), ticks at the powers of ten.
#[derive(Clone, Debug)]
pub struct Log {
    lo: f64,
    hi: f64,
}

/// A logarithmic axis over `range` (a non-positive or flat range becomes 1e-6 ..= 1e-2).
pub fn log(range: Range<f64>) -> Log {
    let (lo, hi) = (range.start.min(range.end), range.start.max(range.end));
    if lo > 0.0 && hi > lo && hi.is_finite() {
        Log { lo, hi }
    } else {
        Log { lo: 1e-6, hi: 1e-2 }
    }
}

impl Log {
    /// The tick values: the powers of ten inside the range.
    pub fn ticks(&self) -> Vec<f64> {
        let (a, b) = (
            self.lo.log10().ceil() as i32,
            self.hi.log10().floor() as i32,
        );
        (a..=b.min(a + 400)).map(pow10).collect()
    }

    /// 2..9 times each power of ten (light grid lines).
    fn minor(&self) -> Vec<f64> {
        let (a, b) = (
            self.lo.log10().floor() as i32,
            self.hi.log10().ceil() as i32,
        );
        (a..=b.min(a + 400))
            .flat_map(|e| (1..10).map(move |m| f64::from(m) * pow10(e)))
            .filter(|&v| v >= self.lo && v <= self.hi)
            .collect()
    }

    /// A label by the axis rule: fixed when every tick is in 1e-3 ..= 1e5, else `1e-6`.
    fn label(&self, v: f64) -> String {
        let ticks = self.ticks();
        if ticks.iter().all(|v| (1e-3..1e5).contains(v)) {
            let decimals = (-v.log10().round()).max(0.0) as usize;
            format!("{v:.decimals$}")
        } else {
            format!("1e{}", v.log10().round() as i32)
        }
    }
}

impl Ranged for Log {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let r = (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln());
        let r = if r.is_finite() {
            r.clamp(-10.0, 11.0)
        } else {
            0.0
        };
        limit.0 + ((limit.1 - limit.0) as f64 * r).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() && hint.max_num_points() > 2 * LABELS {
            self.minor()
        } else {
            self.ticks()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Log {
    fn format_ext(&self, v: &f64) -> String {
        self.label(*v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(a: &Linear) -> Vec<String> {
        a.ticks().iter().map(|v| a.format_ext(v)).collect()
    }

    #[test]
    fn zero_is_zero_and_labels_round_to_the_step() {
        let a = linear(-0.6..0.6);
        assert_eq!(
            shown(&a),
            ["-0.6", "-0.4", "-0.2", "0", "0.2", "0.4", "0.6"]
        );
        let a = linear(-0.18..0.18);
        assert_eq!(
            shown(&a),
            ["-0.15", "-0.10", "-0.05", "0", "0.05", "0.10", "0.15"]
        );
    }

    #[test]
    fn one_exponent_notation_along_an_axis() {
        let a = linear_with(0.8e9..5.2e9, 10);
        assert_eq!(
            shown(&a),
            ["1.0e9", "1.5e9", "2.0e9", "2.5e9", "3.0e9", "3.5e9", "4.0e9", "4.5e9", "5.0e9"]
        );
        let a = linear(-2e-7..2e-7);
        assert!(shown(&a).iter().all(|s| s == "0" || s.contains('e')));
    }

    #[test]
    fn log_axes_keep_one_notation() {
        let a = log(5e-7..2e-2);
        let labels: Vec<String> = a.ticks().iter().map(|v| a.format_ext(v)).collect();
        assert_eq!(labels, ["1e-6", "1e-5", "1e-4", "1e-3", "1e-2"]);
        let a = log(0.002..20.0);
        let labels: Vec<String> = a.ticks().iter().map(|v| a.format_ext(v)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10"]);
    }

    #[test]
    fn steps_keep_the_label_count() {
        for (lo, hi) in [
            (0.0, 1.0),
            (-3.5e6, 1.2e3),
            (1e-9, 3e-9),
            (11000.0, 11000.5),
        ] {
            let a = linear(lo..hi);
            let n = a.ticks().len();
            assert!((2..=LABELS).contains(&n), "{lo}..{hi}: {n} ticks");
        }
    }

    #[test]
    fn flat_and_broken_ranges_get_a_width() {
        assert_eq!(linear(2.0..2.0).range(), 1.8..2.2);
        assert_eq!(linear(f64::NAN..f64::INFINITY).range(), 0.0..1.0);
    }
}
