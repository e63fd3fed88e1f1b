//! Why a scatter cannot be used on its coefficient, said so a user can fix it: the bound its
//! support crosses and a truncation, in the `--vary` syntax, that the coefficient allows.

use super::scatter::{num, support, validate, Distribution, Scatter};
use crate::coefficient::{CoefficientError, Rule};

/// `v` rounded to three significant digits (a suggested bound, typed by a user).
fn round3(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}

/// The scatter as `--vary` takes it: `mu=normal(0.35,0.05)`, with `[LO,HI]` when `window` is given
/// (replacing any truncation).
pub fn vary_text(s: &Scatter, window: Option<[f64; 2]>) -> String {
    let args: Vec<String> = match s.distribution {
        Distribution::Normal { mean, sd } => vec![num(mean), num(sd)],
        Distribution::Lognormal { median, sd_log } => vec![num(median), num(sd_log)],
        Distribution::Uniform { lo, hi } => vec![num(lo), num(hi)],
        Distribution::Triangular { lo, mode, hi } => vec![num(lo), num(mode), num(hi)],
    };
    let kind = match s.distribution {
        Distribution::Normal { .. } => "normal",
        Distribution::Lognormal { .. } => "lognormal",
        Distribution::Uniform { .. } => "uniform",
        Distribution::Triangular { .. } => "triangular",
    };
    let mut out = format!("{}={kind}({})", s.coefficient, args.join(","));
    if let Some([lo, hi]) = window.or(s.truncate) {
        out.push_str(&format!("[{},{}]", num(lo), num(hi)));
    }
    out
}

/// Where the bulk of a distribution lies: four standard deviations about a normal's mean (of
/// the logarithm for a log-normal), the whole of a uniform or triangular one.
fn bulk(d: &Distribution) -> (f64, f64) {
    match *d {
        Distribution::Normal { mean, sd } => (mean - 4.0 * sd, mean + 4.0 * sd),
        Distribution::Lognormal { median, sd_log } => (
            median * (-4.0 * sd_log).exp(),
            median * (4.0 * sd_log).exp(),
        ),
        Distribution::Uniform { lo, hi } | Distribution::Triangular { lo, hi, .. } => (lo, hi),
    }
}

/// Why a scatter cannot be used on its coefficient: its support reaches `end` (an infinite end
/// for an untruncated tail), which the coefficient refused with `why`; with a truncation that
/// the coefficient allows at both ends (`allowed` judges a value) when one is near at hand.
/// No number in it is printed longer than a few digits; the suggestion is on a second line (the
/// entry and the brake's name come before the first).
pub fn refusal(
    s: &Scatter,
    end: f64,
    rule: Option<Rule>,
    why: &CoefficientError,
    allowed: &dyn Fn(f64) -> bool,
) -> String {
    let name = &s.coefficient;
    // The lower bound of the rule, and whether the bound itself is allowed.
    let bound = match rule {
        Some(Rule::NonNegative | Rule::Friction) => Some((0.0, true)),
        Some(Rule::Positive) => Some((0.0, false)),
        _ => None,
    };
    let (lo, hi) = support(s);
    // What the support reaches, and whether that names the rule's bound.
    let (reach, names_bound) = match bound {
        Some((b, true)) if end == lo && end < b => (format!("reaches below {}", num(b)), true),
        Some((b, false)) if end == lo && end <= b => {
            (format!("reaches {} and below", num(b)), true)
        }
        _ if end.is_infinite() => (
            format!("is unbounded {}", if end < 0.0 { "below" } else { "above" }),
            false,
        ),
        _ => (format!("can give {}", num(end)), false),
    };
    // Otherwise the rule, or the refusal (never the refused value: an infinite end was probed
    // as +-f64::MAX).
    let because = match why {
        CoefficientError::Invalid { .. } if names_bound => String::new(),
        CoefficientError::Invalid { rule, .. } => format!(" ({name} must be {rule})"),
        other => format!(" ({other})"),
    };
    let (bulk_lo, bulk_hi) = bulk(&s.distribution);
    let b = round3(if hi.is_finite() { hi } else { bulk_hi });
    let a = match bound {
        Some((floor, true)) => floor.max(if lo.is_finite() {
            lo
        } else {
            f64::NEG_INFINITY
        }),
        Some((_, false)) if lo > 0.0 => lo,
        Some((_, false)) if bulk_lo > 0.0 => round3(bulk_lo),
        Some((_, false)) => round3(b * 1e-3),
        None => round3(if lo.is_finite() {
            lo.max(bulk_lo)
        } else {
            bulk_lo
        }),
    };
    let window = Scatter {
        truncate: Some([a, b]),
        ..s.clone()
    };
    let usable = a < b && allowed(a) && allowed(b) && validate(&window).is_ok();
    let example = if usable {
        vary_text(s, Some([a, b]))
    } else {
        format!("{}[LO,HI]", vary_text(s, None))
    };
    format!(
        "{} {reach}, which {name} does not allow{because};\n  truncate it, e.g. `{example}`",
        s.distribution
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::propensity::parse_vary;

    #[test]
    fn extremes_print_short_and_the_suggestion_types_back() {
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
        assert_eq!(num(-f64::MAX), "-1.7976931348623157e308");
        let s = parse_vary("mu=normal(0.35,0.05)").unwrap();
        assert_eq!(vary_text(&s, None), "mu=normal(0.35,0.05)");
        let typed = vary_text(&s, Some([0.0, 0.55]));
        assert_eq!(parse_vary(&typed).unwrap().truncate, Some([0.0, 0.55]));
        let why = CoefficientError::Invalid {
            name: "mu".into(),
            value: -f64::MAX,
            rule: Rule::Friction,
        };
        let m = refusal(&s, f64::NEG_INFINITY, Some(Rule::Friction), &why, &|v| {
            v >= 0.0
        });
        assert!(
            m.starts_with("normal(0.35, 0.05) reaches below 0, which mu does not allow;"),
            "{m}"
        );
        assert!(
            m.ends_with("`mu=normal(0.35,0.05)[0,0.55]`") && !m.contains("e308"),
            "{m}"
        );
        // No truncation the coefficient allows at hand: the form to fill in.
        let m = refusal(&s, f64::NEG_INFINITY, Some(Rule::Friction), &why, &|_| {
            false
        });
        assert!(m.ends_with("`mu=normal(0.35,0.05)[LO,HI]`"), "{m}");
    }
}
