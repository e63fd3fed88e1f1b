//! What a brake's coefficients are in the user's terms: the SI unit of each (from the spec's
//! field table, [`crate::units::fields`]), the named parameters with their values, the friction
//! coefficient and the moment form of the linings.

use super::Brake;
use crate::check::resolve;
use crate::coefficient::{value_fields, Field, Owner};
use crate::model::Model;
use crate::spec::{BodyKind, MomentForm, Spec, Value};
use crate::units::{field_kind, Dimension, Section};
use crate::CoefficientId;
use std::collections::BTreeMap;

/// The dimension of coefficient `name` of `model` (whose spec is `spec`, `None` for matrices):
/// that of the fields it sets; `None` when unknown (a matrix model's part other than `mu`) or
/// when the fields a parameter sets differ.
pub fn dimension_of(spec: Option<&Spec>, model: &dyn Model, name: &str) -> Option<Dimension> {
    let Some(spec) = spec else {
        return (name == "mu").then_some(Dimension::NONE);
    };
    let coef = model.coefficients().into_iter().find(|c| c.name == name)?;
    coefficient_dimension(spec, coef.id)
}

/// The dimension of the coefficient `id` of `spec` ([`dimension_of`]).
pub fn coefficient_dimension(spec: &Spec, id: CoefficientId) -> Option<Dimension> {
    match id {
        CoefficientId::Field { owner, field } => field_dimension(spec, owner, field),
        CoefficientId::Param(i) => {
            let param = &spec.params.get(i)?.name;
            let mut dims = value_fields(spec)
                .into_iter()
                .filter(|(_, _, v)| matches!(v, Value::Param(p) if p == param))
                .map(|(o, f, _)| field_dimension(spec, o, f));
            let first = dims.next()??;
            dims.all(|d| d == Some(first)).then_some(first)
        }
    }
}

/// The SI unit of coefficient `name` ([`dimension_of`]), `-` for a dimensionless one.
pub fn unit_of(spec: Option<&Spec>, model: &dyn Model, name: &str) -> Option<String> {
    dimension_of(spec, model, name).map(unit_text)
}

/// A dimension as a header writes it: `-` for none.
pub fn unit_text(dimension: Dimension) -> String {
    if dimension == Dimension::NONE {
        "-".into()
    } else {
        dimension.unit()
    }
}

/// The dimension of field `field` of `owner`, by the section of the spec it stands in.
fn field_dimension(spec: &Spec, owner: Owner, field: Field) -> Option<Dimension> {
    let section = match owner {
        Owner::Global => Section::Damping,
        Owner::Lining(_) => Section::Lining,
        Owner::Spring { .. } => Section::Spring,
        Owner::Body(_) if field == Field::PitchInertia => Section::Pitch,
        Owner::Body(i) => match spec.bodies.get(i)?.kind {
            BodyKind::Disc(_) => Section::Disc,
            BodyKind::Pad(_) => Section::Pad,
            BodyKind::Rigid(_) => Section::Rigid,
        },
    };
    // The path name of a field is `pitch.inertia`; the pitch table's own is its last part.
    let key = field.as_str().rsplit('.').next()?;
    Some(field_kind(section, key)?.dimension())
}

/// The named parameters with their values (a matrix model's part coefficients).
pub fn params(spec: Option<&Spec>, model: &dyn Model) -> BTreeMap<String, f64> {
    match spec {
        Some(spec) => spec
            .params
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect(),
        None => model
            .coefficients()
            .into_iter()
            .map(|c| (c.name, c.value))
            .collect(),
    }
}

/// The value of coefficient `mu` of a model, if it has one.
fn matrix_mu(model: &dyn Model) -> Option<f64> {
    model
        .coefficients()
        .into_iter()
        .find(|c| c.name == "mu")
        .map(|c| c.value)
}

/// The friction coefficient when every lining has the same one (a matrix model's `mu`).
pub fn mu_value(spec: Option<&Spec>, model: &dyn Model) -> Option<f64> {
    match spec {
        Some(spec) => single_mu(spec),
        None => matrix_mu(model),
    }
}

/// The friction coefficient when every lining of `spec` has the same one.
pub fn single_mu(spec: &Spec) -> Option<f64> {
    let mut values = spec.linings.iter().map(|l| resolve(spec, &l.friction));
    let first = values.next()??;
    values.all(|v| v == Some(first)).then_some(first)
}

/// The distinct friction coefficients of the linings, in lining order.
pub fn mu_values(spec: &Spec) -> Vec<f64> {
    let mut values: Vec<f64> = spec
        .linings
        .iter()
        .filter_map(|l| resolve(spec, &l.friction))
        .collect();
    values.dedup();
    values
}

/// The moment form of the linings: `paper`, `consistent`, `mixed` or `none`.
pub fn form_name(spec: &Spec) -> &'static str {
    let name = |f: MomentForm| match f {
        MomentForm::Paper => "paper",
        MomentForm::Consistent => "consistent",
    };
    match spec.linings.first() {
        None => "none",
        Some(first) if spec.linings.iter().all(|l| l.form == first.form) => name(first.form),
        Some(_) => "mixed",
    }
}

impl Brake {
    /// The SI unit of coefficient `name` ([`unit_of`]).
    pub fn unit_of(&self, name: &str) -> Option<String> {
        unit_of(self.declared(), self, name)
    }

    /// The named parameters with their values ([`params`]).
    pub fn params(&self) -> BTreeMap<String, f64> {
        params(self.declared(), self)
    }

    /// The moment form of the linings (`none` for matrices).
    pub fn form_name(&self) -> &'static str {
        self.declared().map_or("none", form_name)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{BuiltIn, Source};
    use super::*;

    #[test]
    fn units_come_from_the_fields_a_coefficient_sets() {
        let brake = Brake::open(Source::BuiltIn(BuiltIn::Calibrated)).unwrap();
        let unit = |name: &str| brake.unit_of(name);
        assert_eq!(unit("mu").as_deref(), Some("-"));
        assert_eq!(unit("k_p6").as_deref(), Some("N/m"));
        assert_eq!(unit("k_l").as_deref(), Some("N/m^2"));
        assert_eq!(unit("t").as_deref(), Some("m"));
        assert_eq!(unit("bodies.disc.ei").as_deref(), Some("N m^2"));
        assert_eq!(unit("bodies.disc.mass").as_deref(), Some("kg/m"));
        assert_eq!(unit("bodies.housing.mass").as_deref(), Some("kg"));
        assert_eq!(unit("bodies.disc.foundation").as_deref(), Some("N/m^2"));
        assert_eq!(unit("nope"), None);
    }
}
