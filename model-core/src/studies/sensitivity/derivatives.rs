//! The derivatives of a model's matrices by one coefficient: the model's exact ones, or
//! differences of the assembled matrices (the sensitivity's module docs, *Roads*).

use crate::coefficient::{CoefficientError, Slot};
use crate::model::{DampingParts, Derivatives, Model};
use crate::studies::StudyError;
use nalgebra::DMatrix;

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

impl From<Derivatives> for MatrixDerivatives {
    fn from(d: Derivatives) -> Self {
        MatrixDerivatives {
            mass: d.mass,
            stiffness: d.stiffness.total(),
            damping: d.damping,
        }
    }
}

/// The matrices of `model` at its current coefficients.
pub(super) fn matrices<M: Model + ?Sized>(
    model: &M,
) -> (DMatrix<f64>, DMatrix<f64>, Option<DampingParts>) {
    (model.mass(), model.stiffness(), model.damping_parts())
}

/// `dM/dp`, `dK/dp` and (with damping) `dC/dp`, `dK_imag/dp` of one coefficient: the model's
/// exact [`Model::derivatives`] when it gives them, else differences (module docs).
pub fn matrix_derivatives<M: Model + Clone>(
    model: &M,
    slot: Slot,
) -> Result<MatrixDerivatives, StudyError> {
    let Some(p) = model.value(slot) else {
        return Err(CoefficientError::NoSlot {
            index: slot.index(),
            count: model.coefficients().len(),
        }
        .into());
    };
    match model.derivatives(slot.index()) {
        Some(d) => Ok(d.into()),
        None => differenced(model, slot, p),
    }
}

/// The difference road of [`matrix_derivatives`] for the coefficient at `slot`, at value `p`.
pub(super) fn differenced<M: Model + Clone>(
    model: &M,
    slot: Slot,
    p: f64,
) -> Result<MatrixDerivatives, StudyError> {
    let d = if p == 0.0 { 1.0 } else { p.abs() };
    let mut m = model.clone();
    m.set(slot, p + d)?;
    let plus = matrices(&m);
    // p - d may be refused (a value that must stay >= 0 or > 0): one-sided then.
    let (minus, h) = match m.set(slot, p - d) {
        Ok(()) => (matrices(&m), 0.5 / d),
        Err(_) => {
            m.set(slot, p)?;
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
