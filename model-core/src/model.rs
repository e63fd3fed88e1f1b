//! The one trait every model implements, generated (`brake_model!`) or assembled at run time.

use crate::assembly::{Groups, Reassembly};
use crate::coefficient::{find_slot, Checked, Coefficient, CoefficientError, Rule, Slot};
use crate::spec::Spec;
use nalgebra::DMatrix;

/// The three parts of the stiffness matrix (paper eq. 14).
#[derive(Clone, Debug, PartialEq)]
pub struct StiffnessParts {
    /// Zero-friction part `K0` (symmetric positive definite).
    pub k0: DMatrix<f64>,
    /// Follower-force part `K_FF`.
    pub kff: DMatrix<f64>,
    /// Lining-deformation part `K_LD`.
    pub kld: DMatrix<f64>,
}

impl StiffnessParts {
    /// `K0 + K_FF + K_LD`.
    pub fn total(&self) -> DMatrix<f64> {
        &self.k0 + &self.kff + &self.kld
    }
}

/// Damping of a model, beside its stiffness (docs/model.md, damping): `s^2 M + s C + K = 0` with
/// `K = K0 + K_FF + K_LD + i K_imag`.
#[derive(Clone, Debug, PartialEq)]
pub struct DampingParts {
    /// Viscous damping `C` (Rayleigh, body modal ratios, dashpots), N s/m in dof units.
    pub c: DMatrix<f64>,
    /// Imaginary part of the stiffness from structural loss factors (`eta` times a body's own
    /// stiffness block); zero when no body has a loss factor.
    pub k_imag: DMatrix<f64>,
}

/// Exact derivatives of a model's matrices with respect to one runtime coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct Derivatives {
    /// `dM/dp`.
    pub mass: DMatrix<f64>,
    /// `dK0/dp`, `dK_FF/dp`, `dK_LD/dp`.
    pub stiffness: StiffnessParts,
    /// `dC/dp` and `dK_imag/dp` when the model declares damping.
    pub damping: Option<DampingParts>,
}

/// Kind of a body, as far as the dof layout needs to know.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyTag {
    /// Cyclic disc: dofs `sin 1, cos 1, sin 2, cos 2, ...`.
    Disc,
    /// Free-free pad.
    Pad,
    /// Rigid body.
    Rigid,
}

/// Where one body's degrees of freedom sit.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDofs {
    /// Body name.
    pub name: String,
    /// Body kind.
    pub tag: BodyTag,
    /// First dof.
    pub offset: usize,
    /// Number of dofs.
    pub len: usize,
}

/// The dof layout of a model: bodies in order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Layout {
    /// Bodies in dof order.
    pub bodies: Vec<BodyDofs>,
}

impl Layout {
    /// The layout of a checked spec.
    pub fn of(c: &crate::check::CheckedSpec) -> Layout {
        use crate::basis::Basis;
        Layout {
            bodies: c
                .bodies()
                .iter()
                .map(|b| BodyDofs {
                    name: b.name.clone(),
                    tag: match b.basis {
                        Basis::Cyclic(_) => BodyTag::Disc,
                        Basis::FreeFree(_) => BodyTag::Pad,
                        Basis::Rigid(_) => BodyTag::Rigid,
                    },
                    offset: b.offset,
                    len: b.basis.len(),
                })
                .collect(),
        }
    }

    /// The disc's dofs, if there is a disc.
    pub fn disc(&self) -> Option<&BodyDofs> {
        self.bodies.iter().find(|b| b.tag == BodyTag::Disc)
    }
}

/// A brake model: its dofs, matrices and runtime coefficients.
pub trait Model: Send + Sync {
    /// Number of degrees of freedom.
    fn ndof(&self) -> usize;
    /// `body: function` label of every dof.
    fn dof_labels(&self) -> Vec<String>;
    /// Where each body's dofs sit.
    fn layout(&self) -> Layout;
    /// Mass matrix `M`.
    fn mass(&self) -> DMatrix<f64>;
    /// `K0`, `K_FF`, `K_LD`.
    fn stiffness_parts(&self) -> StiffnessParts;
    /// Total stiffness `K = K0 + K_FF + K_LD`.
    fn stiffness(&self) -> DMatrix<f64> {
        self.stiffness_parts().total()
    }
    /// Damping `C` and structural `K_imag`; `None` when the model declares no damping at all (then
    /// the undamped n-size eigen road runs, bit for bit as without damping support).
    fn damping_parts(&self) -> Option<DampingParts> {
        None
    }
    /// The model as a runtime spec, with the current coefficient values; `None` for a model that is
    /// not a beam brake (e.g. one given as matrices), so studies that rebuild the brake say so.
    fn spec(&self) -> Option<Spec>;
    /// Every runtime coefficient (named parameters, then literal fields by path).
    fn coefficients(&self) -> Vec<Coefficient>;
    /// Exact derivatives of every matrix with respect to coefficient `index` of
    /// [`Model::coefficients`], or `None` when the model cannot give them (then a caller uses
    /// differences) or `index` is out of range.
    fn derivatives(&self, index: usize) -> Option<Derivatives> {
        let _ = index;
        None
    }
    /// The slot of the coefficient named `name` (a parameter name or a field path, as
    /// [`Model::coefficients`] names them): names are resolved once, at the edge, and every
    /// later read or write is by slot. An unknown name is an error with a did-you-mean.
    fn slot(&self, name: &str) -> Result<Slot, CoefficientError> {
        let known = self.coefficients();
        find_slot(known.iter().map(|c| c.name.as_str()), name)
    }
    /// The rule the coefficient at `slot` obeys (the rule table of spec validation: finite;
    /// friction >= 0; stiffness, mass, length, EI > 0; ...); `None` when no coefficient is there.
    fn rule(&self, slot: Slot) -> Option<Rule>;
    /// The current value of the coefficient at `slot`; `None` when no coefficient is there.
    fn value(&self, slot: Slot) -> Option<f64>;
    /// `value` for the coefficient at `slot` once it obeys the coefficient's rule: the one rule
    /// check of every setting.
    fn check(&self, slot: Slot, value: f64) -> Result<Checked, CoefficientError> {
        let Some(rule) = self.rule(slot) else {
            return Err(CoefficientError::NoSlot {
                index: slot.index(),
                count: self.coefficients().len(),
            });
        };
        match rule.violation(value) {
            None => Ok(Checked::new(slot, value)),
            Some(_) => Err(CoefficientError::Invalid {
                name: self
                    .coefficients()
                    .into_iter()
                    .nth(slot.index())
                    .map_or_else(|| format!("slot {}", slot.index()), |c| c.name),
                value,
                rule,
            }),
        }
    }
    /// Writes a value [`Model::check`] admitted (no second check; a slot this model does not
    /// have is ignored). Call [`Model::set`]: this is what it calls after the check.
    fn apply(&mut self, value: Checked);
    /// Sets the coefficient at `slot` once `value` obeys its rule ([`Model::check`]): the only
    /// setter.
    fn set(&mut self, slot: Slot, value: f64) -> Result<(), CoefficientError> {
        let checked = self.check(slot, value)?;
        self.apply(checked);
        Ok(())
    }
    /// The model as `sum_g c_g(p) T_g` (every matrix part but the modal damping ratios) and the
    /// current coefficient values (slot `i` is coefficient `i` of [`Model::coefficients`]);
    /// `None` when the model has no groups (e.g. one given as matrices). The groups must
    /// describe this model's own matrices.
    fn groups(&self) -> Option<(Groups<'_>, Vec<f64>)> {
        None
    }
    /// Whether a body declares a modal damping ratio: that part of `C` is not in
    /// [`Model::groups`] (its derivative then comes from [`Model::derivatives`]).
    fn has_modal_damping(&self) -> bool {
        false
    }
    /// `K0`, `K_FF`, `K_LD` into the buffers of `r`, rewriting only the parts whose
    /// coefficients changed since `r` last saw this model (with [`Model::groups`]; otherwise
    /// every part, from [`Model::stiffness_parts`]). Equal to `stiffness_parts()` bit for bit.
    fn reassemble<'r>(&self, r: &'r mut Reassembly) -> &'r StiffnessParts {
        match self.groups() {
            Some((groups, values)) => r.update(groups, &values),
            None => r.replace(self.stiffness_parts()),
        }
    }
}

/// The error for a coefficient name that `known` does not contain (with a did-you-mean).
pub fn unknown_coefficient(name: &str, known: &[Coefficient]) -> CoefficientError {
    crate::coefficient::unknown(name, known.iter().map(|c| c.name.as_str()))
}
