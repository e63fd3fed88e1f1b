//! How the CLI prints numbers: one round-off rule for every table and plot label.
//!
//! The rule: a number is printed with the digits its quantity needs (a frequency with at least
//! four significant digits and one decimal, a growth rate with 0.001 1/s, a magnitude with four
//! significant digits, ...), and anything that prints as zero prints as `0`-style digits without
//! a sign (never `-0.0`); an exact zero in exponent form is `0`, not `0.0e0`. A growth rate the
//! mode classification treats as round-off (|Re s| within the instability thresholds) prints as
//! `0`. Coefficient values print with up to nine decimals so that grid round-off
//! (`0.30000000000000004`) disappears, in exponent form outside 1e-3 ..= 1e5.

use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::ComplexMode;

/// `v` with `decimals` decimals; a value that rounds to zero has no sign.
pub fn fixed(v: f64, decimals: usize) -> String {
    unsigned_zero(format!("{v:.decimals$}"))
}

/// `v` with `decimals` decimals and a sign (`+1.50`); a value that rounds to zero has none.
pub fn signed(v: f64, decimals: usize) -> String {
    unsigned_zero(format!("{v:+.decimals$}"))
}

/// `v` in exponent form with `decimals` decimals (`1.2e-3`), with a sign when `sign`; an exact
/// zero is `0`.
pub fn sci(v: f64, decimals: usize, sign: bool) -> String {
    if v == 0.0 {
        "0".into()
    } else if sign {
        unsigned_zero(format!("{v:+.decimals$e}"))
    } else {
        unsigned_zero(format!("{v:.decimals$e}"))
    }
}

/// Drops the sign of a string that has no non-zero digit (`-0.00`, `+0.0e0`).
fn unsigned_zero(s: String) -> String {
    let mantissa = s.split(['e', 'E']).next().unwrap_or("");
    if mantissa.chars().any(|c| ('1'..='9').contains(&c)) {
        s
    } else {
        s.trim_start_matches(['+', '-']).to_string()
    }
}

/// Whether a growth rate is round-off by the classification's thresholds (neither unstable nor
/// decaying): `|g| <= UNSTABLE_GROWTH` or `|g| <= UNSTABLE_RELATIVE |s|`.
pub fn is_round_off(growth: f64, s_norm: f64) -> bool {
    let g = growth.abs();
    g <= UNSTABLE_GROWTH || g <= UNSTABLE_RELATIVE * s_norm
}

/// A growth rate in 1/s with three decimals and a sign, `0` when it is round-off.
pub fn growth(g: f64, s_norm: f64) -> String {
    if is_round_off(g, s_norm) {
        "0".into()
    } else {
        signed(g, 3)
    }
}

/// The growth rate of a mode, by [`growth`].
pub fn mode_growth(m: &ComplexMode) -> String {
    growth(m.growth_rate, m.s.norm())
}

/// The damping ratio of a mode: `0` where its growth rate is round-off (as [`mode_growth`]
/// prints it), else three significant digits.
pub fn mode_damping_ratio(m: &ComplexMode) -> String {
    if is_round_off(m.growth_rate, m.s.norm()) {
        "0".into()
    } else {
        sci(m.damping_ratio, 2, true)
    }
}

/// A frequency in Hz with at least four significant digits and at least one decimal
/// (`6452.3`, `57.30`, `0.1592`): two modes at 0.159 and 0.195 Hz never print alike.
pub fn hz(f: f64) -> String {
    if !f.is_finite() || f == 0.0 {
        return fixed(f, 1);
    }
    let magnitude = f.abs().log10().floor() as i32;
    fixed(f, (3 - magnitude).clamp(1, 17) as usize)
}

/// A magnitude with `digits` significant digits (`1.125`, `0.5657`), in exponent form
/// (`2.500e-6`) outside 1e-3 ..= 1e5; zero is `0`.
pub fn sig(v: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !v.is_finite() {
        return v.to_string();
    }
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&v.abs()) {
        return sci(v, digits - 1, false);
    }
    let magnitude = v.abs().log10().floor() as i32;
    fixed(v, (digits as i32 - 1 - magnitude).max(0) as usize)
}

/// A coefficient value: up to nine decimals, exponent form outside 1e-3 ..= 1e5.
pub fn value(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        // Nine significant digits, trailing zeros of the mantissa dropped.
        let s = format!("{v:.8e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    unsigned_zero(s.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_has_no_sign() {
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(signed(-0.0001, 2), "0.00");
        assert_eq!(signed(0.5, 2), "+0.50");
        assert_eq!(signed(-0.5, 1), "-0.5");
        assert_eq!(sci(-0.0, 1, true), "0");
        assert_eq!(sci(-1e-300 * 1e-300, 1, true), "0");
        assert_eq!(sci(-2.5e-9, 1, true), "-2.5e-9");
    }

    #[test]
    fn frequencies_keep_four_significant_digits() {
        assert_eq!(hz(0.159_15), "0.1592");
        assert_eq!(hz(0.194_97), "0.1950");
        assert_eq!(hz(57.296), "57.30");
        assert_eq!(hz(6452.34), "6452.3");
        assert_eq!(hz(11243.2), "11243.2");
        assert_eq!(hz(0.0), "0.0");
        assert_eq!(hz(-0.0), "0.0");
        assert_eq!(sci(0.0, 1, false), "0");
        assert_eq!(sig(1.125, 4), "1.125");
        assert_eq!(sig(0.565_685, 4), "0.5657");
        assert_eq!(sig(2.5e-6, 4), "2.500e-6");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(12345.0, 4), "12345");
    }

    #[test]
    fn values_lose_grid_round_off() {
        assert_eq!(value(0.1 + 0.2), "0.3");
        assert_eq!(value(0.35), "0.35");
        assert_eq!(value(-0.0), "0");
        assert_eq!(value(2e9), "2e9");
        assert_eq!(value(4.09e12), "4.09e12");
        assert_eq!(value(1.0 / 3.0 * 3e9), "1e9");
        assert_eq!(value(12.5), "12.5");
        assert_eq!(value(1.5e-4), "1.5e-4");
    }

    #[test]
    fn growth_round_off_follows_the_thresholds() {
        assert_eq!(growth(UNSTABLE_GROWTH / 2.0, 1.0), "0");
        assert_eq!(growth(-UNSTABLE_RELATIVE * 1e4 / 2.0, 1e4), "0");
        assert_eq!(growth(12.0, 1e4), "+12.000");
        assert_eq!(growth(-12.0, 1e4), "-12.000");
    }
}
