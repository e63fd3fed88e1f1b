//! Eigenvalue sensitivity `ds/dp` of every mode to every runtime coefficient, from left and
//! right eigenvectors.
//!
//! With `P(s) = s^2 M + s C + K` (`K` complex with loss factors; `C = 0` without damping),
//! `P(s) x = 0` and `y^H P(s) = 0`, first-order perturbation gives
//! `ds/dp = -y^H (s^2 dM/dp + s dC/dp + dK/dp) x / y^H (2 s M + C) x`. Undamped, this is the
//! familiar `dnu/dp = y^H (dK - nu dM) x / y^H M x` with `s^2 = -nu`, `ds = -dnu / 2 s`.
//! The derivatives come from the model itself: every matrix entry is a sum of terms each a
//! product of coefficients, so as a function of one coefficient it is a polynomial of degree at
//! most 2 in practice (degree 1 unless a coefficient is used twice in one product). For such a
//! polynomial the central difference `(K(p + D) - K(p - D)) / 2D` is exact, whatever `D`; the
//! study takes `D = p` (or `D = 1` for `p = 0`) so that the difference keeps the coefficient's
//! own contribution at full size and round-off stays at `eps |K| / |p dK/dp|`. A coefficient
//! that must stay positive (a damping value of 0, a stiffness) is differenced one-sided
//! instead when `p - D` is refused: `(K(p + D) - K(p)) / D`, exact for degree 1.
//! The expansion is singular at a coalescence (`y^H (2 s M + C) x -> 0`): there the
//! sensitivities grow without bound, as they should.

use super::StudyError;
use crate::check::Coefficient;
use crate::model::{DampingParts, Model};
use crate::modes::{solve_model, EigenSolution, Want};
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

/// Exact derivatives of the model's matrices with respect to one coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixDerivatives {
    /// `dM/dp`.
    pub mass: DMatrix<f64>,
    /// `dK/dp` (real part).
    pub stiffness: DMatrix<f64>,
    /// `dC/dp` and `dK_imag/dp`, when the model declares damping.
    pub damping: Option<DampingParts>,
}

/// The matrices of `model` at its current coefficients.
fn matrices<M: Model>(model: &M) -> (DMatrix<f64>, DMatrix<f64>, Option<DampingParts>) {
    (model.mass(), model.stiffness(), model.damping_parts())
}

/// Exact `dM/dp`, `dK/dp` and (with damping) `dC/dp`, `dK_imag/dp` of one coefficient (see the
/// module docs).
pub fn matrix_derivatives<M: Model + Clone>(
    model: &M,
    name: &str,
) -> Result<MatrixDerivatives, StudyError> {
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
    let plus = matrices(&m);
    // p - d may be refused (a value that must stay >= 0 or > 0): one-sided then.
    let (minus, h) = match m.set_coefficient(name, p - d) {
        Ok(()) => (matrices(&m), 0.5 / d),
        Err(_) => {
            m.set_coefficient(name, p)?;
            (matrices(&m), 1.0 / d)
        }
    };
    let damping = match (plus.2, minus.2) {
        (Some(a), Some(b)) => Some(DampingParts {
            c: (a.c - b.c) * h,
            k_imag: (a.k_imag - b.k_imag) * h,
        }),
        _ => None,
    };
    Ok(MatrixDerivatives {
        mass: (plus.0 - minus.0) * h,
        stiffness: (plus.1 - minus.1) * h,
        damping,
    })
}

/// `ds/dp` of every mode to every runtime coefficient of `model` (damped when the model
/// declares damping).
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
    let (mass, _, damping) = matrices(model);
    let sol = solve_model(model, Want::BOTH)?;
    let n = sol.s.len();
    let coefficients = model.coefficients();
    let mut ds = DMatrix::zeros(n, coefficients.len());
    for (ci, coef) in coefficients.iter().enumerate() {
        let dp = matrix_derivatives(model, &coef.name)?;
        let col = eigenvalue_derivatives(&sol, &mass, damping.as_ref(), &dp)?;
        ds.set_column(ci, &nalgebra::DVector::from_vec(col));
    }
    let s = sol.s;
    Ok(Sensitivity {
        coefficients,
        s,
        ds,
    })
}

/// `ds/dp` of every mode of `sol` (a solution with right and left vectors of the problem with
/// `mass` and `damping`) for the matrix derivatives `dp`:
/// `-y^H (s^2 dM + s dC + dK) x / y^H (2 s M + C) x` (infinite where the denominator vanishes,
/// at a coalescence).
pub fn eigenvalue_derivatives(
    sol: &EigenSolution,
    mass: &DMatrix<f64>,
    damping: Option<&DampingParts>,
    dp: &MatrixDerivatives,
) -> Result<Vec<Complex64>, StudyError> {
    let (Some(x), Some(y)) = (&sol.right, &sol.left) else {
        return Err(StudyError::Invalid(
            "eigenvalue derivatives need right and left vectors".into(),
        ));
    };
    let s = &sol.s;
    let c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
    let mx = c(mass) * x;
    let cx = damping.map(|d| c(&d.c) * x);
    let dkx = match &dp.damping {
        Some(d) => dp.stiffness.zip_map(&d.k_imag, Complex64::new) * x,
        None => c(&dp.stiffness) * x,
    };
    let dmx = c(&dp.mass) * x;
    let dcx = dp.damping.as_ref().map(|d| c(&d.c) * x);
    Ok((0..s.len())
        .map(|j| {
            let yj = y.column(j);
            let mut den = yj.dotc(&mx.column(j)) * (2.0 * s[j]);
            if let Some(cx) = &cx {
                den += yj.dotc(&cx.column(j));
            }
            let mut num = yj.dotc(&dkx.column(j)) + yj.dotc(&dmx.column(j)) * (s[j] * s[j]);
            if let Some(dcx) = &dcx {
                num += yj.dotc(&dcx.column(j)) * s[j];
            }
            if den.norm() > 0.0 {
                -num / den
            } else {
                Complex64::new(f64::INFINITY, 0.0)
            }
        })
        .collect())
}
