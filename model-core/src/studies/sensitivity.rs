//! Eigenvalue sensitivity `ds/dp` of every mode to every runtime coefficient, from left and
//! right eigenvectors.
//!
//! With `K x = nu M x`, `y^H K = nu y^H M` (`s^2 = -nu`), first-order perturbation gives
//! `dnu/dp = y^H (dK/dp - nu dM/dp) x / (y^H M x)` and `ds/dp = -(dnu/dp) / (2 s)`.
//! `dK/dp` and `dM/dp` come from the model itself: every matrix entry is a sum of terms each a
//! product of coefficients, so as a function of one coefficient it is a polynomial of degree at
//! most 2 in practice (degree 1 unless a coefficient is used twice in one product). For such a
//! polynomial the central difference `(K(p + D) - K(p - D)) / 2D` is exact, whatever `D`; the
//! study takes `D = p` (or `D = 1` for `p = 0`) so that the difference keeps the coefficient's
//! own contribution at full size and round-off stays at `eps |K| / |p dK/dp|`.
//! The expansion is singular at a coalescence (`y^H M x -> 0`): there the sensitivities grow
//! without bound, as they should.

use super::StudyError;
use crate::check::Coefficient;
use crate::model::Model;
use crate::modes::classify::s_from_nu;
use crate::modes::eigen::{solve, Want};
use crate::modes::fast::by_frequency;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// `ds/dp` of every mode (rows, sorted by frequency) to every coefficient (columns).
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// The coefficients, in [`Model::coefficients`] order, with the values used.
    pub coefficients: Vec<Coefficient>,
    /// `s` of every mode, sorted by frequency.
    pub s: Vec<Complex64>,
    /// `ds/dp`, `modes x coefficients`, in 1/s per unit of the coefficient.
    pub ds: DMatrix<Complex64>,
}

impl Sensitivity {
    /// Column of a coefficient by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.coefficients.iter().position(|c| c.name == name)
    }

    /// `ds/dp` of mode `mode` to coefficient `name`.
    pub fn ds_dp(&self, mode: usize, name: &str) -> Option<Complex64> {
        self.column(name).map(|c| self.ds[(mode, c)])
    }

    /// `(p / |s|) ds/dp`: relative change of `s` per relative change of `p`.
    pub fn relative(&self, mode: usize, coefficient: usize) -> Complex64 {
        self.ds[(mode, coefficient)] * self.coefficients[coefficient].value / self.s[mode].norm()
    }

    /// The modes (indices) most sensitive in growth rate to coefficient `name`, largest first.
    pub fn growth_ranking(&self, name: &str) -> Vec<usize> {
        let Some(c) = self.column(name) else {
            return Vec::new();
        };
        let mut idx: Vec<usize> = (0..self.s.len()).collect();
        idx.sort_by(|&a, &b| {
            self.ds[(b, c)]
                .re
                .abs()
                .total_cmp(&self.ds[(a, c)].re.abs())
        });
        idx
    }
}

/// Exact `dM/dp` and `dK/dp` of one coefficient (see the module docs).
pub fn matrix_derivatives<M: Model + Clone>(
    model: &M,
    name: &str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), StudyError> {
    let p = model
        .coefficients()
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.value);
    let Some(p) = p else {
        return Err(crate::model::unknown_coefficient(name, &model.coefficients()).into());
    };
    let d = if p == 0.0 { 1.0 } else { p.abs() };
    let mut m = model.clone();
    m.set_coefficient(name, p + d)?;
    let (mp, kp) = (m.mass(), m.stiffness());
    m.set_coefficient(name, p - d)?;
    let (mm, km) = (m.mass(), m.stiffness());
    let h = 0.5 / d;
    Ok(((mp - mm) * h, (kp - km) * h))
}

/// `ds/dp` of every mode to every runtime coefficient of `model`.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::sensitivities;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let sens = sensitivities(&brake).unwrap();
/// // The most unstable mode's growth rate rises with friction.
/// let top = (0..sens.s.len()).max_by(|&a, &b| sens.s[a].re.total_cmp(&sens.s[b].re)).unwrap();
/// assert!(sens.ds_dp(top, "mu").unwrap().re > 0.0);
/// ```
pub fn sensitivities<M: Model + Clone>(model: &M) -> Result<Sensitivity, StudyError> {
    let mass = model.mass();
    let k = model.stiffness();
    let sol = solve(
        &mass,
        &k,
        Want {
            right: true,
            left: true,
        },
    )?;
    let (x, y) = (sol.right.expect("asked"), sol.left.expect("asked"));
    let n = sol.nu.len();
    let mut order: Vec<usize> = (0..n).collect();
    let s_all: Vec<Complex64> = sol.nu.iter().map(|&z| s_from_nu(z)).collect();
    order.sort_by(|&a, &b| by_frequency(&s_all[a], &s_all[b]));
    let c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
    let xs = DMatrix::from_fn(n, n, |i, j| x[(i, order[j])]);
    let ys = DMatrix::from_fn(n, n, |i, j| y[(i, order[j])]);
    let nu: Vec<Complex64> = order.iter().map(|&j| sol.nu[j]).collect();
    let s: Vec<Complex64> = order.iter().map(|&j| s_all[j]).collect();
    // Denominators y^H M x.
    let mx = c(&mass) * &xs;
    let den: Vec<Complex64> = (0..n).map(|j| ys.column(j).dotc(&mx.column(j))).collect();
    let coefficients = model.coefficients();
    let mut ds = DMatrix::zeros(n, coefficients.len());
    for (ci, coef) in coefficients.iter().enumerate() {
        let (dm, dk) = matrix_derivatives(model, &coef.name)?;
        let dkx = c(&dk) * &xs;
        let dmx = c(&dm) * &xs;
        for j in 0..n {
            let num = ys.column(j).dotc(&dkx.column(j)) - nu[j] * ys.column(j).dotc(&dmx.column(j));
            let dnu = num / den[j];
            ds[(j, ci)] = if s[j].norm() > 0.0 {
                -dnu / (2.0 * s[j])
            } else {
                Complex64::new(f64::INFINITY, 0.0)
            };
        }
    }
    Ok(Sensitivity {
        coefficients,
        s,
        ds,
    })
}
