//! Basis functions as sums of `c (x - x0)^p exp(lambda x + mu)`: the form the exact integrator reads.

use num_complex::Complex64;

/// One term `c (x - x0)^p exp(lambda x + mu)` of a basis function or of one of its derivatives.
///
/// `mu` carries the scale of hyperbolic parts (`exp(beta (x - a))` rather than `exp(beta x) /
/// cosh(beta a)`), so no term overflows for large `beta`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpTerm {
    /// Coefficient.
    pub c: Complex64,
    /// Origin of the polynomial factor.
    pub x0: f64,
    /// Power of the polynomial factor.
    pub p: u32,
    /// Exponential rate (complex: real for hyperbolic, imaginary for trigonometric parts).
    pub lambda: Complex64,
    /// Exponential offset.
    pub mu: Complex64,
}

impl ExpTerm {
    /// A pure exponential `c exp(lambda x + mu)`.
    pub fn exp(c: Complex64, lambda: Complex64, mu: Complex64) -> Self {
        ExpTerm {
            c,
            x0: 0.0,
            p: 0,
            lambda,
            mu,
        }
    }

    /// A polynomial term `c (x - x0)^p`.
    pub fn poly(c: f64, x0: f64, p: u32) -> Self {
        ExpTerm {
            c: Complex64::new(c, 0.0),
            x0,
            p,
            lambda: Complex64::new(0.0, 0.0),
            mu: Complex64::new(0.0, 0.0),
        }
    }

    /// Value at `x` (complex; a whole function's terms sum to a real number).
    pub fn eval(&self, x: f64) -> Complex64 {
        self.c * (x - self.x0).powi(self.p as i32) * (self.lambda * x + self.mu).exp()
    }
}
