//! Changes to a brake as opened: the friction of every lining, the moment form of every lining,
//! and any coefficient by name (`k_l = 1e10`, `bodies.housing.mass = 3 kg`).
//!
//! They apply in that order, after the brake is read: on a spec before it is checked and
//! assembled (so the result is the same, bit for bit, as a spec file with those values), on a
//! matrix model through its coefficients.

use super::error::{LoadError, Override};
use super::fields::{coefficient_dimension, unit_text};
use super::Brake;
use crate::brakes;
use crate::coefficient::{for_each_value_mut, value_fields};
use crate::model::Model;
use crate::spec::{MomentForm, Spec, Value};
use crate::CoefficientId;

/// One `NAME=VALUE`: a coefficient by name and its value as written (a number, or a quantity
/// with a unit such as `250 mm` where the coefficient's unit is known).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Setting {
    /// The coefficient's name (a parameter or a field path, as `coefficients` lists them).
    pub name: String,
    /// The value as written.
    pub value: String,
}

impl Setting {
    /// Reads `NAME=VALUE`.
    pub fn parse(text: &str) -> Result<Setting, String> {
        match text.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() && !value.trim().is_empty() => {
                Ok(Setting {
                    name: name.trim().to_string(),
                    value: value.trim().to_string(),
                })
            }
            _ => Err(format!("`{text}` is not NAME=VALUE (for example k_l=1e10)")),
        }
    }

    /// `NAME=VALUE` as written.
    pub fn text(&self) -> String {
        format!("{}={}", self.name, self.value)
    }

    /// The value in SI: a plain number as it is; a quantity converted once its unit has the
    /// coefficient's dimension (`expected`; `None` when the coefficient's unit is unknown).
    fn si_value(&self, expected: Option<crate::units::Dimension>) -> Result<f64, String> {
        let q = crate::units::parse(&self.value).map_err(|e| e.to_string())?;
        match (q.dimension, expected) {
            (None, _) => Ok(q.value),
            (Some(got), Some(want)) if got == want => Ok(q.value),
            (Some(got), Some(want)) => Err(format!(
                "{} is in {}, `{}` is in {}",
                self.name,
                unit_text(want),
                self.value,
                unit_text(got)
            )),
            (Some(_), None) => Err(format!(
                "the unit of {} is not known; give a plain number in SI",
                self.name
            )),
        }
    }

    /// The error of this setting.
    fn error(&self, message: String) -> LoadError {
        LoadError::Override {
            source: None,
            what: Override::Set(self.text()),
            message,
        }
    }
}

/// What to change in a brake as opened (none by default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// The friction coefficient of every lining: the named parameter a lining's `friction`
    /// refers to, or the lining's own number; a matrix model's coefficient `mu`.
    pub mu: Option<f64>,
    /// The moment form of every lining (refused for matrices).
    pub form: Option<MomentForm>,
    /// Coefficients by name, applied last, in order.
    pub set: Vec<Setting>,
}

impl Overrides {
    /// Applies the overrides to a spec (`source` names it in errors).
    pub(super) fn apply_to_spec(&self, spec: &mut Spec, source: &str) -> Result<(), LoadError> {
        if let Some(mu) = self.mu {
            set_mu(spec, mu).map_err(|message| LoadError::Override {
                source: Some(source.to_string()),
                what: Override::Mu(mu),
                message,
            })?;
        }
        if let Some(form) = self.form {
            *spec = brakes::with_form(spec.clone(), form);
        }
        for s in &self.set {
            set_in_spec(spec, s)?;
        }
        Ok(())
    }

    /// Applies `mu` and the settings to a brake given as matrices.
    pub(super) fn apply_to_model(&self, brake: &mut Brake) -> Result<(), LoadError> {
        if let Some(mu) = self.mu {
            brake
                .slot("mu")
                .and_then(|slot| brake.set(slot, mu))
                .map_err(|e| LoadError::Override {
                    source: None,
                    what: Override::Mu(mu),
                    message: e.to_string(),
                })?;
        }
        for s in &self.set {
            let expected = super::fields::dimension_of(None, brake, &s.name);
            let value = s.si_value(expected).map_err(|m| s.error(m))?;
            brake
                .slot(&s.name)
                .and_then(|slot| brake.set(slot, value))
                .map_err(|e| s.error(e.to_string()))?;
        }
        Ok(())
    }
}

/// Sets the friction coefficient of every lining: the named parameter it refers to, or the number.
fn set_mu(spec: &mut Spec, mu: f64) -> Result<(), String> {
    if spec.linings.is_empty() {
        return Err("the brake has no lining to set the friction of".into());
    }
    let mut names = Vec::new();
    for lining in &mut spec.linings {
        match &lining.friction {
            Value::Param(name) => names.push(name.clone()),
            Value::Num(_) => lining.friction = Value::Num(mu),
        }
    }
    for name in names {
        // An unknown name is left for validation, which reports it with its path.
        spec.set_param(&name, mu);
    }
    Ok(())
}

/// Sets one coefficient of a spec: a named parameter or a field that holds a number (a field
/// that names a parameter is set through the parameter). The value's rule is checked with the
/// rest of the spec, when it is assembled.
fn set_in_spec(spec: &mut Spec, s: &Setting) -> Result<(), LoadError> {
    let id = CoefficientId::parse(spec, &s.name).filter(|&id| match id {
        CoefficientId::Param(_) => true,
        CoefficientId::Field { owner, field } => matches!(
            crate::coefficient::value_of(spec, owner, field),
            Some(Value::Num(_))
        ),
    });
    let Some(id) = id else {
        let known = known_names(spec);
        let e = crate::coefficient::unknown(&s.name, known.iter().map(String::as_str));
        return Err(s.error(e.to_string()));
    };
    let value = s
        .si_value(coefficient_dimension(spec, id))
        .map_err(|m| s.error(m))?;
    match id {
        CoefficientId::Param(i) => spec.params[i].value = value,
        CoefficientId::Field { owner, field } => for_each_value_mut(spec, |o, f, v| {
            if (o, f) == (owner, field) {
                *v = Value::Num(value);
            }
        }),
    }
    Ok(())
}

/// The names of a spec's runtime coefficients: the parameters, then every field holding a
/// number, by path (the order [`crate::Model::coefficients`] lists them in).
fn known_names(spec: &Spec) -> Vec<String> {
    let params = spec.params.iter().map(|p| p.name.clone());
    let fields = value_fields(spec)
        .into_iter()
        .filter(|(_, _, v)| matches!(v, Value::Num(_)))
        .map(|(owner, field, _)| CoefficientId::Field { owner, field }.render(spec));
    params.chain(fields).collect()
}

#[cfg(test)]
mod tests {
    use super::super::{BuiltIn, Source};
    use super::*;

    fn open(set: &[&str]) -> Result<Brake, LoadError> {
        let overrides = Overrides {
            set: set.iter().map(|s| Setting::parse(s).unwrap()).collect(),
            ..Overrides::default()
        };
        Brake::open_with(Source::BuiltIn(BuiltIn::Calibrated), &overrides)
    }

    #[test]
    fn settings_equal_the_spec_with_those_values() {
        let set = open(&["k_l=1e10", "mu=0.4", "bodies.housing.mass=3000 g"]).unwrap();
        let mut spec = brakes::calibrated();
        spec.set_param("k_l", 1e10);
        spec.set_param("mu", 0.4);
        for_each_value_mut(&mut spec, |o, f, v| {
            let id = CoefficientId::Field { owner: o, field: f };
            if id.render(&brakes::calibrated()) == "bodies.housing.mass" {
                *v = Value::Num(3.0);
            }
        });
        assert_eq!(set.declared(), Some(&spec));
        assert_eq!(
            set.stiffness(),
            crate::RuntimeModel::new(&spec).unwrap().stiffness()
        );
    }

    #[test]
    fn bad_settings_name_the_setting() {
        let e = open(&["k_ll=1"]).unwrap_err().to_string();
        assert!(
            e.starts_with("k_ll=1: unknown coefficient `k_ll` (did you mean `k_l`?)"),
            "{e}"
        );
        let e = open(&["bodies.housing.mass=2 m"]).unwrap_err().to_string();
        assert_eq!(
            e,
            "bodies.housing.mass=2 m: bodies.housing.mass is in kg, `2 m` is in m"
        );
        let e = open(&["mu=abc"]).unwrap_err().to_string();
        assert!(e.starts_with("mu=abc: `abc` is not a number"), "{e}");
        assert!(Setting::parse("mu").is_err() && Setting::parse("=1").is_err());
    }
}
