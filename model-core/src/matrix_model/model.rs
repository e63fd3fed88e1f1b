//! A matrix model is a [`Model`]: its matrices from the running sums (dense models) or summed on
//! demand, its coefficients by slot, its exact derivatives and its coefficient groups.

use super::{sums, MatrixModel, Which};
use crate::assembly::{Groups, Part as GroupPart};
use crate::coefficient::{
    find_slot, Checked, Coefficient, CoefficientError, CoefficientId, Rule, Slot,
};
use crate::model::{DampingParts, Derivatives, Layout, Model, StiffnessParts};
use crate::spec::Spec;
use nalgebra::DMatrix;

impl MatrixModel {
    /// `sum_i d f_i / d p_index T_i` over the parts of `which`, dense.
    fn derivative_of(&self, which: Which, index: usize) -> DMatrix<f64> {
        let values = self.values();
        let mut out = DMatrix::zeros(self.n, self.n);
        for p in &self.parts {
            if p.which == which {
                sums::add_scaled(&mut out, &p.matrix, p.factor.derivative(&values, index));
            }
        }
        out
    }

    /// `part` of the stiffness written by the groups over zeros (the road of
    /// [`Model::reassemble`], so both give the same bits).
    fn stiffness_part(&self, part: GroupPart) -> DMatrix<f64> {
        let n = self.n;
        let mut out = DMatrix::zeros(n, n);
        self.grouped
            .groups()
            .write_part(part, &self.values(), out.as_mut_slice(), n);
        out
    }
}

impl Model for MatrixModel {
    fn ndof(&self) -> usize {
        self.n
    }

    fn dof_labels(&self) -> Vec<String> {
        (1..=self.ndof())
            .map(|i| format!("{}: dof {i}", self.name))
            .collect()
    }

    /// No bodies: a matrix model has no disc (studies that need one say so).
    fn layout(&self) -> Layout {
        Layout::default()
    }

    fn mass(&self) -> DMatrix<f64> {
        match &self.dense {
            Some(d) => d.mass().clone(),
            None => self.dense_sum(Which::Mass, false),
        }
    }

    fn stiffness_parts(&self) -> StiffnessParts {
        let n = self.n;
        StiffnessParts {
            k0: self.stiffness_part(GroupPart::K0),
            kff: DMatrix::zeros(n, n),
            kld: self.stiffness_part(GroupPart::Kld),
        }
    }

    fn stiffness(&self) -> DMatrix<f64> {
        // The kept partial sum and the parts from the first one the last set coefficient
        // moves: the sweep's per-point cost.
        match &self.dense {
            Some(d) => d.stiffness(&self.parts, &self.values()),
            None => self.dense_sum(Which::Stiffness, false),
        }
    }

    fn damping_parts(&self) -> Option<DampingParts> {
        self.is_damped().then(|| {
            let n = self.ndof();
            let c = match &self.dense {
                Some(d) => d.damping(&self.parts, &self.values()),
                None => None,
            };
            DampingParts {
                c: c.unwrap_or_else(|| self.dense_sum(Which::Damping, false)),
                k_imag: DMatrix::zeros(n, n),
            }
        })
    }

    fn spec(&self) -> Option<Spec> {
        None
    }

    /// Exact: every part is its factor times a constant matrix, so `d/dp` is each factor's
    /// derivative times its matrix (stiffness reported in `K_LD`, as [`Model::stiffness_parts`]
    /// reports the coefficient parts).
    fn derivatives(&self, index: usize) -> Option<Derivatives> {
        if index >= self.coefficients.len() {
            return None;
        }
        let n = self.ndof();
        Some(Derivatives {
            mass: DMatrix::zeros(n, n),
            stiffness: StiffnessParts {
                k0: DMatrix::zeros(n, n),
                kff: DMatrix::zeros(n, n),
                kld: self.derivative_of(Which::Stiffness, index),
            },
            damping: self.is_damped().then(|| DampingParts {
                c: self.derivative_of(Which::Damping, index),
                k_imag: DMatrix::zeros(n, n),
            }),
        })
    }

    fn coefficients(&self) -> Vec<Coefficient> {
        self.coefficients
            .iter()
            .enumerate()
            .map(|(i, c)| Coefficient {
                id: CoefficientId::Param(i),
                name: c.name.clone(),
                value: c.value,
                rule: c.rule,
            })
            .collect()
    }

    fn slot(&self, name: &str) -> Result<Slot, CoefficientError> {
        // The shared lookup: unknown names get a did-you-mean.
        find_slot(self.coefficients.iter().map(|c| c.name.as_str()), name)
    }

    /// `mu` must be >= 0, as on the beam models, and so must `friction`; a coefficient a
    /// factor raises to a negative power must be > 0; every other coefficient only finite.
    fn rule(&self, slot: Slot) -> Option<Rule> {
        self.coefficients.get(slot.index()).map(|c| c.rule)
    }

    fn value(&self, slot: Slot) -> Option<f64> {
        self.coefficients.get(slot.index()).map(|c| c.value)
    }

    fn apply(&mut self, value: Checked) {
        let slot = value.slot().index();
        let Some(c) = self.coefficients.get_mut(slot) else {
            return;
        };
        c.value = value.value();
        let values = self.values();
        if let Some(d) = &mut self.dense {
            d.moved(&self.parts, &values, slot);
        }
    }

    /// One group per part (the mass, then the damping and stiffness parts in sum order), its
    /// constant in its table, its coefficients and powers as the group's product.
    fn groups(&self) -> Option<(Groups<'_>, Vec<f64>)> {
        Some((self.grouped.groups(), self.values()))
    }
}
