//! Test functions of the cyclo-symmetric disc: `sin(kappa_k x), cos(kappa_k x)`, `kappa_k = 2 pi k / L`.

use super::terms::ExpTerm;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The disc basis: `n` interleaved sine and cosine functions on a period of length `length`.
#[derive(Clone, Debug, PartialEq)]
pub struct CyclicBasis {
    /// Period `L`, m.
    pub length: f64,
    /// Number of functions (even).
    pub n: usize,
}

impl CyclicBasis {
    /// Nodal-diameter count `k` of function `j` (0-based): functions `2k-2` and `2k-1`.
    pub fn nodal_diameters(j: usize) -> usize {
        j / 2 + 1
    }

    /// Whether function `j` is the sine (even `j`) or cosine (odd `j`) of its pair.
    pub fn is_sine(j: usize) -> bool {
        j % 2 == 0
    }

    /// Wavenumber `kappa_k = 2 pi k / L` of function `j`.
    pub fn wavenumber(&self, j: usize) -> f64 {
        2.0 * PI * Self::nodal_diameters(j) as f64 / self.length
    }

    /// `d`-th derivative of function `j` at `x`.
    pub fn eval(&self, j: usize, d: u32, x: f64) -> f64 {
        let k = self.wavenumber(j);
        // The d-th derivative of sin(theta) is sin(theta + d pi/2); reduce the phase exactly.
        let base = k * x;
        let phase = (d as usize + if Self::is_sine(j) { 0 } else { 1 }) % 4;
        let v = match phase {
            0 => base.sin(),
            1 => base.cos(),
            2 => -base.sin(),
            _ => -base.cos(),
        };
        k.powi(d as i32) * v
    }

    /// `d`-th derivative of function `j` as exponential terms.
    pub fn terms(&self, j: usize, d: u32) -> Vec<ExpTerm> {
        let k = self.wavenumber(j);
        let kd = k.powi(d as i32);
        let i = Complex64::i();
        let plus = i.powu(d);
        let minus = (-i).powu(d);
        let zero = Complex64::new(0.0, 0.0);
        let (cp, cm) = if Self::is_sine(j) {
            // sin = (e^{i t} - e^{-i t}) / (2i)
            (plus * kd / (2.0 * i), -minus * kd / (2.0 * i))
        } else {
            (plus * kd / 2.0, minus * kd / 2.0)
        };
        vec![
            ExpTerm::exp(cp, Complex64::new(0.0, k), zero),
            ExpTerm::exp(cm, Complex64::new(0.0, -k), zero),
        ]
    }

    /// Label of function `j`, e.g. `sin 3`.
    pub fn label(j: usize) -> String {
        format!(
            "{} {}",
            if Self::is_sine(j) { "sin" } else { "cos" },
            Self::nodal_diameters(j)
        )
    }
}
