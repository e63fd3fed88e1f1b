//! Closed-form integrals of products of basis terms `c (x - x0)^p exp(lambda x + mu)`.
//!
//! Each product term is shifted to the interval's midpoint `m` (`x = m + u`, `|u| <= h`) so that
//! the polynomial factor is a short sum of `u^j` and the exponential is `exp(lambda m + mu)
//! exp(lambda u)`. The moments `integral_{-h}^{h} u^j exp(lambda u) du` come from a power series
//! when `|lambda| h` is small (no cancellation as `lambda -> 0`) and from the integration-by-parts
//! recursion otherwise, with each boundary exponential formed as one `exp` of the summed exponent
//! so that nothing overflows for large `beta`.

use crate::basis::ExpTerm;
use num_complex::Complex64;

/// `|lambda| h` below which the moments are summed as a power series.
const SERIES_LIMIT: f64 = 2.0;

/// `integral_a^b f(x) g(x) dx` for functions given as sums of exponential terms.
pub fn integrate_product(f: &[ExpTerm], g: &[ExpTerm], a: f64, b: f64) -> f64 {
    let mut sum = Complex64::new(0.0, 0.0);
    for s in f {
        for t in g {
            sum += integrate_pair(s, t, a, b);
        }
    }
    sum.re
}

/// `integral_a^b s(x) t(x) dx` for two terms.
pub fn integrate_pair(s: &ExpTerm, t: &ExpTerm, a: f64, b: f64) -> Complex64 {
    let m = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let lambda = s.lambda + t.lambda;
    let log_scale = lambda * m + s.mu + t.mu;
    // (u + (m - x0s))^ps (u + (m - x0t))^pt as coefficients of u^j.
    let ps = shifted_poly(s.p, m - s.x0);
    let pt = shifted_poly(t.p, m - t.x0);
    let mut poly = vec![0.0; ps.len() + pt.len() - 1];
    for (i, a) in ps.iter().enumerate() {
        for (j, b) in pt.iter().enumerate() {
            poly[i + j] += a * b;
        }
    }
    let mom = moments(lambda, h, log_scale, poly.len() - 1);
    let mut acc = Complex64::new(0.0, 0.0);
    for (j, c) in poly.iter().enumerate() {
        if *c != 0.0 {
            acc += mom[j] * *c;
        }
    }
    s.c * t.c * acc
}

/// Coefficients of `(u + d)^p` in powers of `u`.
fn shifted_poly(p: u32, d: f64) -> Vec<f64> {
    let p = p as usize;
    let mut out = vec![0.0; p + 1];
    let mut binom = 1.0;
    for (j, o) in out.iter_mut().enumerate() {
        *o = binom * d.powi((p - j) as i32);
        binom = binom * (p - j) as f64 / (j + 1) as f64;
    }
    out
}

/// `exp(log_scale) integral_{-h}^{h} u^j exp(lambda u) du` for `j = 0..=jmax`.
pub fn moments(lambda: Complex64, h: f64, log_scale: Complex64, jmax: usize) -> Vec<Complex64> {
    let z = lambda * h;
    if z.norm() < SERIES_LIMIT {
        let scale = log_scale.exp();
        (0..=jmax)
            .map(|j| {
                // sum_n lambda^n / n! * 2 h^{j+n+1} / (j+n+1) over even j+n.
                let mut sum = Complex64::new(0.0, 0.0);
                let mut zn = Complex64::new(1.0, 0.0); // z^n / n!
                for n in 0..80 {
                    if (j + n) % 2 == 0 {
                        let term = zn * (2.0 / (j + n + 1) as f64);
                        sum += term;
                        if n > 4 && term.norm() < 1e-18 * sum.norm().max(1e-300) {
                            break;
                        }
                    }
                    zn *= z / (n + 1) as f64;
                }
                scale * sum * h.powi(j as i32 + 1)
            })
            .collect()
    } else {
        let p = (log_scale + lambda * h).exp();
        let q = (log_scale - lambda * h).exp();
        let mut out = Vec::with_capacity(jmax + 1);
        out.push((p - q) / lambda);
        for j in 1..=jmax {
            let hj = h.powi(j as i32);
            let mhj = (-h).powi(j as i32);
            let v = (p * hj - q * mhj) / lambda - out[j - 1] * (j as f64) / lambda;
            out.push(v);
        }
        out
    }
}
