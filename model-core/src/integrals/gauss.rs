//! Gauss-Legendre quadrature: the runtime road's integrator, independent of the closed forms.

use std::f64::consts::PI;

/// An `n`-point Gauss-Legendre rule on `[-1, 1]`.
#[derive(Clone, Debug)]
pub struct GaussRule {
    /// Nodes in `(-1, 1)`.
    pub nodes: Vec<f64>,
    /// Weights, summing to 2.
    pub weights: Vec<f64>,
}

/// Rules of at most this many points are kept once computed: assembling a brake asks for the
/// same few orders table after table, and each costs `O(n^2)` Newton work on the serial start-up
/// of every command (bounded: at most `CACHED_ORDERS` rules of up to 8 kB each).
const CACHED_ORDERS: usize = 512;

impl GaussRule {
    /// The `n`-point rule (Newton on the Legendre polynomial from Tricomi's initial guesses),
    /// computed once per process for `n <= CACHED_ORDERS` (the same bits every call).
    pub fn new(n: usize) -> Self {
        use std::collections::HashMap;
        use std::sync::{Mutex, OnceLock};
        static CACHE: OnceLock<Mutex<HashMap<usize, GaussRule>>> = OnceLock::new();
        if n > CACHED_ORDERS {
            return Self::compute(n);
        }
        let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
        if let Some(rule) = cache.lock().ok().and_then(|c| c.get(&n).cloned()) {
            return rule;
        }
        let rule = Self::compute(n);
        if let Ok(mut c) = cache.lock() {
            c.insert(n, rule.clone());
        }
        rule
    }

    /// The `n`-point rule, computed.
    fn compute(n: usize) -> Self {
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos()
                * (1.0 - (nf - 1.0) / (8.0 * nf * nf * nf));
            let mut dp = 0.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            dp = if d != 0.0 { d } else { dp };
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[i] = -x;
            nodes[n - 1 - i] = x;
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        GaussRule { nodes, weights }
    }

    /// Nodes and weights mapped to `[a, b]`.
    pub fn on(&self, a: f64, b: f64) -> (Vec<f64>, Vec<f64>) {
        let m = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let x = self.nodes.iter().map(|t| m + h * t).collect();
        let w = self.weights.iter().map(|w| h * w).collect();
        (x, w)
    }
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

/// Points needed to integrate a product whose spatial rates add to `rate` (1/m) over a
/// half-width `h` (m) to round-off: twice the `rate * h / 2` that resolves the oscillation,
/// plus a margin for the hyperbolic boundary layers. The tests hold it to 1e-12 against the
/// closed forms for 60-function pads and discs.
///
/// Capped at [`MAX_ORDER`]: a degenerate geometry (a length of `5e-324` makes `rate` infinite) must
/// give a bounded rule, and the non-finite integrals it leads to are refused by the solver.
pub fn order_for(rate: f64, h: f64) -> usize {
    let x = rate * h;
    if x.is_finite() && x >= 0.0 && x < (MAX_ORDER - 24) as f64 {
        x.ceil() as usize + 24
    } else {
        MAX_ORDER
    }
}

/// The most points [`order_for`] asks for: 1000 functions of a disc or pad need about 1600.
pub const MAX_ORDER: usize = 4096;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_rates_give_a_bounded_rule() {
        assert_eq!(order_for(f64::INFINITY, 0.0), MAX_ORDER);
        assert_eq!(order_for(f64::INFINITY, 1.0), MAX_ORDER);
        assert_eq!(order_for(f64::NAN, 1.0), MAX_ORDER);
        assert_eq!(order_for(1e300, 1e300), MAX_ORDER);
        assert_eq!(order_for(0.0, 0.0), 24);
        // 20 disc functions on the paper's disc: kappa_10 = 2 pi 10 / 1.301, twice, over L/2.
        let rate = 2.0 * 2.0 * PI * 10.0 / 1.301;
        assert_eq!(
            order_for(rate, 1.301 / 2.0),
            (rate * 1.301 / 2.0).ceil() as usize + 24
        );
    }
}
