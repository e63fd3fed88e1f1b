//! The full model's certificate of an eigenpair `(l, x)` of `P(l) = l^2 M + l C + K`, whichever
//! road found it (a reduced road lifts its vector first, `x = Q x_r`):
//! - the componentwise backward error of the issue,
//!   `eta_c = ||P(l) x||_inf / ||(|l|^2 |M| + |l| |C| + |K|) |x| ||_inf`: the smallest relative
//!   change of each matrix entry that makes `(l, x)` exact (Higham and Higham 1998); it is the
//!   acceptance test of the exact road;
//! - the normwise backward error of Tisseur (2000), with Frobenius norms,
//!   `eta = ||P(l) x||_2 / ((|l|^2 ||M|| + |l| ||C|| + ||K||) ||x||_2)`, and with a left vector
//!   `y` the first-order error bound `|dl| <= max(eta, u) alpha ||x|| ||y|| / |y^H P'(l) x|`,
//!   the formula of `modes::certify`, here on sparse matrices;
//! - the four-state [`Class`] the bound decides.

use super::sparse::{add_abs_product, add_product, entries};
use super::{Qep, Sparse};
use crate::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use faer::c64;

/// Frobenius norm of a sparse matrix.
pub fn frobenius(a: &Sparse) -> f64 {
    entries(a).map(|e| e.2 * e.2).sum::<f64>().sqrt()
}

/// `P(l) x`.
pub fn residual(q: &Qep, l: c64, x: &[c64]) -> Vec<c64> {
    let mut r = vec![c64::new(0.0, 0.0); q.n()];
    add_product(&q.mass, l * l, x, &mut r);
    if let Some(c) = &q.damping {
        add_product(c, l, x, &mut r);
    }
    add_product(&q.stiffness, c64::new(1.0, 0.0), x, &mut r);
    r
}

/// The componentwise backward error `eta_c` of `(l, x)` (module docs); infinite for a zero or
/// non-finite vector.
pub fn componentwise(q: &Qep, l: c64, x: &[c64]) -> f64 {
    componentwise_of(q, l, x, &residual(q, l, x))
}

/// [`componentwise`] with the residual `r = P(l) x` already formed.
fn componentwise_of(q: &Qep, l: c64, x: &[c64], r: &[c64]) -> f64 {
    let ax: Vec<f64> = x.iter().map(|v| v.norm()).collect();
    let mut scale = vec![0.0; q.n()];
    add_abs_product(&q.mass, l.norm_sqr(), &ax, &mut scale);
    if let Some(c) = &q.damping {
        add_abs_product(c, l.norm(), &ax, &mut scale);
    }
    add_abs_product(&q.stiffness, 1.0, &ax, &mut scale);
    let num = r.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let den = scale.iter().copied().fold(0.0, f64::max);
    finite_ratio(num, den)
}

fn finite_ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 && num.is_finite() && den.is_finite() {
        num / den
    } else {
        f64::INFINITY
    }
}

/// Norms the normwise certificate needs, computed once per model.
#[derive(Clone, Copy, Debug)]
pub struct Norms {
    mass: f64,
    damping: f64,
    stiffness: f64,
}

impl Norms {
    /// Frobenius norms of `M`, `C`, `K`.
    pub fn of(q: &Qep) -> Norms {
        Norms {
            mass: frobenius(&q.mass),
            damping: q.damping.as_ref().map_or(0.0, frobenius),
            stiffness: frobenius(&q.stiffness),
        }
    }

    fn alpha(&self, l: c64) -> f64 {
        l.norm_sqr() * self.mass + l.norm() * self.damping + self.stiffness
    }
}

/// The certificate of one eigenpair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Certificate {
    /// Componentwise backward error `eta_c` in the full model.
    pub backward_error: f64,
    /// Normwise backward error `eta` in the full model.
    pub normwise: f64,
    /// First-order bound on `|dl|`, 1/s (infinite without a usable left vector).
    pub bound: f64,
    /// What the bound decides about the growth rate.
    pub class: Class,
}

/// The certificate of `(l, x)` with left vector `y` (`y^H P(l) = 0`, approximately).
pub fn certify(q: &Qep, norms: &Norms, l: c64, x: &[c64], y: Option<&[c64]>) -> Certificate {
    let r = residual(q, l, x);
    let backward_error = componentwise_of(q, l, x, &r);
    let (nx, nr) = (norm2(x), norm2(&r));
    let alpha = norms.alpha(l);
    let normwise = finite_ratio(nr, alpha * nx);
    let bound = y.map_or(f64::INFINITY, |y| {
        // y^H P'(l) x with P'(l) = 2 l M + C.
        let mut px = vec![c64::new(0.0, 0.0); q.n()];
        add_product(&q.mass, 2.0 * l, x, &mut px);
        if let Some(c) = &q.damping {
            add_product(c, c64::new(1.0, 0.0), x, &mut px);
        }
        let ypx: c64 = y.iter().zip(&px).map(|(a, b)| a.conj() * b).sum();
        let b = normwise.max(f64::EPSILON) * alpha * nx * norm2(y) / ypx.norm();
        if b.is_nan() {
            f64::INFINITY
        } else {
            b
        }
    });
    Certificate {
        backward_error,
        normwise,
        bound,
        class: Class::of(l, bound),
    }
}

fn norm2(x: &[c64]) -> f64 {
    x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

/// What an eigenvalue's bound decides about its growth rate `Re l`.
///
/// With `tol = max(UNSTABLE_GROWTH, UNSTABLE_RELATIVE |l|)` (the thresholds of
/// `modes::classify::is_unstable`) and the certified interval `[Re l - b, Re l + b]`:
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Class {
    /// The whole interval is above `tol`: it squeals.
    Unstable,
    /// The interval is below `tol` and not inside `[-tol, tol]`: it cannot squeal.
    Stable,
    /// The interval lies inside `[-tol, tol]`: zero growth to the certified accuracy.
    Neutral,
    /// The interval reaches above `tol` and below it: the sign is not decided.
    Unresolved,
}

impl Class {
    /// The class of `l` with error bound `bound` (NaN or infinite: unresolved).
    pub fn of(l: c64, bound: f64) -> Class {
        if bound.is_nan() || bound < 0.0 || !bound.is_finite() || !l.re.is_finite() {
            return Class::Unresolved;
        }
        let tol = UNSTABLE_GROWTH.max(UNSTABLE_RELATIVE * l.norm());
        let (lo, hi) = (l.re - bound, l.re + bound);
        if lo > tol {
            Class::Unstable
        } else if lo >= -tol && hi <= tol {
            Class::Neutral
        } else if hi <= tol {
            Class::Stable
        } else {
            Class::Unresolved
        }
    }

    /// `unstable`, `stable`, `neutral` or `unresolved`.
    pub fn name(self) -> &'static str {
        match self {
            Class::Unstable => "unstable",
            Class::Stable => "stable",
            Class::Neutral => "neutral",
            Class::Unresolved => "unresolved",
        }
    }
}
