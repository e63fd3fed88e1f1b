//! Test functions of a free-free pad: `1`, `2 xi / l`, then free-free beam modes by increasing `beta`.
//!
//! `xi = x - centre`, `a = l/2`. The modes are (docs/model.md section 2)
//! symmetric `A [cos(beta xi) + cos(beta a) cosh(beta xi)/cosh(beta a)]`, `A = 1/cos(beta a)`, and
//! antisymmetric `A [sin(beta xi) + sin(beta a) sinh(beta xi)/sinh(beta a)]`, `A = 1/sin(beta a)`.
//! With these amplitudes `y(+a) = 2` and `integral y^2 = l` (the free-free identity
//! `integral y^2 = l y(a)^2 / 4`; the tests check it to 1e-12). The hyperbolic ratios are
//! evaluated as `exp(beta (xi - a)) +- exp(-beta (xi + a))` over `1 +- exp(-2 beta a)`, which never
//! overflows and never subtracts two large numbers.

use super::terms::ExpTerm;
use num_complex::Complex64;
use std::f64::consts::PI;

/// `beta_n l` for the `n`-th free-free mode (`n = 1, 2, ...`): the roots of `cos z cosh z = 1`.
pub fn beta_l(n: usize) -> f64 {
    // Solve cos z - sech z = 0 by Newton from (n + 1/2) pi; sech z is tiny for large z, so the
    // root approaches the guess and Newton converges in a few steps without cancellation.
    let mut z = (n as f64 + 0.5) * PI;
    for _ in 0..60 {
        let e = (-z).exp();
        let sech = 2.0 * e / (1.0 + e * e);
        let tanh = (1.0 - e * e) / (1.0 + e * e);
        let g = z.cos() - sech;
        let dg = -z.sin() + sech * tanh;
        let step = g / dg;
        z -= step;
        if step.abs() < 1e-15 * z {
            break;
        }
    }
    z
}

/// The pad basis on `[centre - length/2, centre + length/2]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeFreeBasis {
    /// Pad length `l`, m.
    pub length: f64,
    /// Pad centre, m.
    pub centre: f64,
    /// Number of functions (>= 2).
    pub n: usize,
    /// `beta` of each elastic mode (`n - 2` of them), 1/m.
    pub betas: Vec<f64>,
}

impl FreeFreeBasis {
    /// The basis of a pad of `length` centred at `centre` with `n` functions.
    pub fn new(length: f64, centre: f64, n: usize) -> Self {
        let betas = (1..n.saturating_sub(1))
            .map(|m| beta_l(m) / length)
            .collect();
        FreeFreeBasis {
            length,
            centre,
            n,
            betas,
        }
    }

    /// `beta` of function `j` (0 for the rigid-body functions).
    pub fn wavenumber(&self, j: usize) -> f64 {
        if j < 2 {
            0.0
        } else {
            self.betas[j - 2]
        }
    }

    /// Whether elastic function `j` is symmetric (the first elastic mode is).
    fn symmetric(j: usize) -> bool {
        j % 2 == 0
    }

    /// `d`-th derivative of function `j` at global `x`.
    pub fn eval(&self, j: usize, d: u32, x: f64) -> f64 {
        let xi = x - self.centre;
        let l = self.length;
        match (j, d) {
            (0, 0) => 1.0,
            (0, _) => 0.0,
            (1, 0) => 2.0 * xi / l,
            (1, 1) => 2.0 / l,
            (1, _) => 0.0,
            _ => {
                let b = self.betas[j - 2];
                let a = l / 2.0;
                let ep = (b * (xi - a)).exp();
                let em = (-b * (xi + a)).exp();
                let e2 = (-2.0 * b * a).exp();
                let bd = b.powi(d as i32);
                let odd = d % 2 == 1;
                if Self::symmetric(j) {
                    // cosh(b xi)/cosh(b a) and its derivatives (sinh when d is odd).
                    let hyp = if odd {
                        (ep - em) / (1.0 + e2)
                    } else {
                        (ep + em) / (1.0 + e2)
                    };
                    let trig = trig_derivative(false, b * xi, d);
                    bd * (trig + (b * a).cos() * hyp) / (b * a).cos()
                } else {
                    // sinh(b xi)/sinh(b a) and its derivatives (cosh when d is odd).
                    let hyp = if odd {
                        (ep + em) / (1.0 - e2)
                    } else {
                        (ep - em) / (1.0 - e2)
                    };
                    let trig = trig_derivative(true, b * xi, d);
                    bd * (trig + (b * a).sin() * hyp) / (b * a).sin()
                }
            }
        }
    }

    /// [`Self::eval`] at every point of `xs`, the same values, with the function's constants
    /// (`cos(beta a)`, `exp(-2 beta a)`, `beta^d`) computed once: quadrature samples every
    /// function at tens of nodes on the start-up of every command.
    pub fn eval_points(&self, j: usize, d: u32, xs: &[f64]) -> Vec<f64> {
        if j < 2 {
            return xs.iter().map(|&x| self.eval(j, d, x)).collect();
        }
        let l = self.length;
        let b = self.betas[j - 2];
        let a = l / 2.0;
        let e2 = (-2.0 * b * a).exp();
        let bd = b.powi(d as i32);
        let odd = d % 2 == 1;
        let sym = Self::symmetric(j);
        let edge = if sym { (b * a).cos() } else { (b * a).sin() };
        xs.iter()
            .map(|&x| {
                let xi = x - self.centre;
                let ep = (b * (xi - a)).exp();
                let em = (-b * (xi + a)).exp();
                let hyp = match (sym, odd) {
                    (true, true) => (ep - em) / (1.0 + e2),
                    (true, false) => (ep + em) / (1.0 + e2),
                    (false, true) => (ep + em) / (1.0 - e2),
                    (false, false) => (ep - em) / (1.0 - e2),
                };
                let trig = trig_derivative(!sym, b * xi, d);
                bd * (trig + edge * hyp) / edge
            })
            .collect()
    }

    /// `d`-th derivative of function `j` as exponential terms in global `x`.
    pub fn terms(&self, j: usize, d: u32) -> Vec<ExpTerm> {
        let l = self.length;
        let c = self.centre;
        match (j, d) {
            (0, 0) => vec![ExpTerm::poly(1.0, c, 0)],
            (0, _) => vec![],
            (1, 0) => vec![ExpTerm::poly(2.0 / l, c, 1)],
            (1, 1) => vec![ExpTerm::poly(2.0 / l, c, 0)],
            (1, _) => vec![],
            _ => {
                let b = self.betas[j - 2];
                let a = l / 2.0;
                let bd = b.powi(d as i32);
                let i = Complex64::i();
                let sym = Self::symmetric(j);
                let amp = if sym {
                    1.0 / (b * a).cos()
                } else {
                    1.0 / (b * a).sin()
                };
                let ratio = if sym { (b * a).cos() } else { (b * a).sin() };
                let e2 = (-2.0 * b * a).exp();
                let denom = if sym { 1.0 + e2 } else { 1.0 - e2 };
                // Sign of the exp(-b (xi + a)) part after d derivatives: (-1)^d, times -1 for sinh.
                let mut minus_sign = if d % 2 == 0 { 1.0 } else { -1.0 };
                if !sym {
                    minus_sign = -minus_sign;
                }
                // Trigonometric part: cos(b xi) = (e^{i b xi} + e^{-i b xi})/2, sin = (...-...)/(2i).
                let plus = i.powu(d);
                let minus = (-i).powu(d);
                let (tp, tm) = if sym {
                    (plus / 2.0, minus / 2.0)
                } else {
                    (plus / (2.0 * i), -minus / (2.0 * i))
                };
                let scale = amp * bd;
                let r = |v: f64| Complex64::new(v, 0.0);
                vec![
                    ExpTerm::exp(
                        tp * scale,
                        Complex64::new(0.0, b),
                        Complex64::new(0.0, -b * c),
                    ),
                    ExpTerm::exp(
                        tm * scale,
                        Complex64::new(0.0, -b),
                        Complex64::new(0.0, b * c),
                    ),
                    ExpTerm::exp(r(scale * ratio / denom), r(b), r(-b * (c + a))),
                    ExpTerm::exp(r(scale * ratio * minus_sign / denom), r(-b), r(b * (c - a))),
                ]
            }
        }
    }

    /// Label of function `j`: `translation`, `rotation`, `mode 1` ...
    pub fn label(j: usize) -> String {
        match j {
            0 => "translation".into(),
            1 => "rotation".into(),
            _ => format!("mode {}", j - 1),
        }
    }
}

/// `d`-th derivative of `cos(t)` (or `sin(t)` when `sine`) with respect to `t`.
fn trig_derivative(sine: bool, t: f64, d: u32) -> f64 {
    let phase = (d as usize + if sine { 0 } else { 1 }) % 4;
    match phase {
        0 => t.sin(),
        1 => t.cos(),
        2 => -t.sin(),
        _ => -t.cos(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `eval_points` is `eval` at each point, bit for bit, for every function and derivative
    /// up to the fourth, inside and outside the pad.
    #[test]
    fn eval_points_equals_eval_at_each_point() {
        let basis = FreeFreeBasis::new(0.17, 0.42, 12);
        let xs: Vec<f64> = (0..41).map(|k| 0.42 - 0.1 + 0.005 * k as f64).collect();
        for j in 0..basis.n {
            for d in 0..5 {
                let many = basis.eval_points(j, d, &xs);
                assert_eq!(many.len(), xs.len());
                for (&x, v) in xs.iter().zip(&many) {
                    let one = basis.eval(j, d, x);
                    assert_eq!(
                        one.to_bits(),
                        v.to_bits(),
                        "j {j} d {d} x {x}: {one} vs {v}"
                    );
                }
            }
        }
    }
}
