//! Validation: turns a [`Spec`] into a [`CheckedSpec`], or reports every problem at once.
//!
//! Each [`Problem`] names the field by a path, the value and the rule broken. Paths are
//! `params.<name>`, `bodies.<name>.<field>` (or `bodies[<i>].name` for a name problem),
//! `linings[<i>].<field>` and `springs[<i>].<field>[<j>]`, the text of its typed [`Site`]; the
//! macro maps each site back to the token it came from, so a wrong brake does not compile.

mod held;
pub(crate) mod rules;
mod site;

pub use site::{BodyField, LiningField, Site, SpringField};

pub use crate::coefficient::{for_each_value_mut, value_fields, Coefficient};

use crate::basis::{Basis, CyclicBasis, FreeFreeBasis, RigidBasis};
use crate::coefficient::{CoefficientId, Field, Owner, Rule};
use crate::spec::{BodyKind, Spec, Value};
use std::collections::HashMap;
use std::fmt;

/// At most this many test functions on one body.
pub const MAX_FUNCTIONS: usize = 1000;
/// At most this many degrees of freedom in one model (dense matrices of this size fit in memory).
pub const MAX_DOFS: usize = 3000;

/// One thing wrong with a spec.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Where: the typed key diagnostics are keyed by.
    pub site: Site,
    /// Field path, e.g. `bodies.outer.length`: the text form of [`Problem::site`].
    pub path: String,
    /// What is wrong, naming the value and the rule.
    pub message: String,
}

impl Problem {
    /// A problem at `site`, its path rendered in `spec`.
    pub fn at(spec: &Spec, site: Site, message: impl Into<String>) -> Problem {
        Problem {
            site,
            path: site.render(spec),
            message: message.into(),
        }
    }

    /// A problem at a path given as text, its site read back from it ([`Site::parse`]).
    pub fn new(spec: &Spec, path: impl Into<String>, message: impl Into<String>) -> Problem {
        let path = path.into();
        Problem {
            site: Site::parse(spec, &path),
            path,
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Every problem found in a spec.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct Problems(pub Vec<Problem>);

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "the model has {} problem(s):", self.0.len())?;
        for p in &self.0 {
            writeln!(f, "  {p}")?;
        }
        Ok(())
    }
}

/// What validation may relax.
#[derive(Clone, Copy, Debug)]
pub struct CheckOptions {
    /// Reject bodies whose rigid-body motion nothing holds (singular `K0`). On by default; a
    /// free-free component test turns it off.
    pub require_held: bool,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions { require_held: true }
    }
}

/// A body with its basis and its place among the degrees of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedBody {
    /// Name.
    pub name: String,
    /// Test functions.
    pub basis: Basis,
    /// Index of its first degree of freedom.
    pub offset: usize,
}

/// A spec that passed validation, with bases, dof layout and runtime coefficients resolved.
/// Only [`check`] and [`check_with`] make one, so holding one proves the spec is valid.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedSpec {
    spec: Spec,
    bodies: Vec<CheckedBody>,
    coefficients: Vec<Coefficient>,
    /// The coefficient each field resolves to (its literal, or the parameter it names).
    slots: HashMap<(Owner, Field), usize>,
    /// Body index by name.
    body_names: HashMap<String, usize>,
}

impl CheckedSpec {
    /// The spec as given.
    pub fn spec(&self) -> &Spec {
        &self.spec
    }

    /// Bodies in spec order, with bases and dof offsets.
    pub fn bodies(&self) -> &[CheckedBody] {
        &self.bodies
    }

    /// Runtime coefficients: parameters first, then literal fields in spec order.
    pub fn coefficients(&self) -> &[Coefficient] {
        &self.coefficients
    }

    /// Total degrees of freedom.
    pub fn ndof(&self) -> usize {
        self.bodies.iter().map(|b| b.basis.len()).sum()
    }

    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.body_names.get(name).copied()
    }

    /// The disc body, if the model has one.
    pub fn disc(&self) -> Option<&CheckedBody> {
        self.bodies
            .iter()
            .find(|b| matches!(b.basis, Basis::Cyclic(_)))
    }

    /// Label of every degree of freedom, `body: function`.
    pub fn dof_labels(&self) -> Vec<String> {
        self.bodies
            .iter()
            .flat_map(|b| {
                (0..b.basis.len()).map(move |j| format!("{}: {}", b.name, b.basis.label(j)))
            })
            .collect()
    }

    /// Index into [`Self::coefficients`] of the coefficient `owner`'s `field` stands for (its
    /// literal or the parameter it names); `None` when the spec has no such field.
    pub fn slot(&self, owner: Owner, field: Field) -> Option<usize> {
        self.slots.get(&(owner, field)).copied()
    }

    /// Index of a coefficient by name.
    pub fn coefficient_index(&self, name: &str) -> Option<usize> {
        self.coefficients.iter().position(|c| c.name == name)
    }
}

/// Validates a spec with the default options.
pub fn check(spec: &Spec) -> Result<CheckedSpec, Problems> {
    check_with(spec, CheckOptions::default())
}

/// Validates a spec, collecting every problem before giving up.
pub fn check_with(spec: &Spec, options: CheckOptions) -> Result<CheckedSpec, Problems> {
    let mut problems = Vec::new();
    rules::check_all(spec, &mut problems);
    if problems.is_empty() && options.require_held {
        held::check_held(spec, &mut problems);
    }
    if !problems.is_empty() {
        return Err(Problems(problems));
    }
    let mut offset = 0;
    let bodies = spec
        .bodies
        .iter()
        .map(|b| {
            let basis = match &b.kind {
                BodyKind::Disc(d) => Basis::Cyclic(CyclicBasis {
                    length: d.length,
                    n: d.functions,
                }),
                BodyKind::Pad(p) => {
                    Basis::FreeFree(FreeFreeBasis::new(p.length, p.centre, p.functions))
                }
                BodyKind::Rigid(r) => Basis::Rigid(RigidBasis {
                    centre: r.centre,
                    pitch_length: r.pitch.as_ref().map(|p| p.length),
                }),
            };
            let body = CheckedBody {
                name: b.name.clone(),
                basis,
                offset,
            };
            offset += body.basis.len();
            body
        })
        .collect();
    let (coefficients, slots) = coefficients(spec);
    let body_names = spec
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| (b.name.clone(), i))
        .collect();
    Ok(CheckedSpec {
        spec: spec.clone(),
        bodies,
        coefficients,
        slots,
        body_names,
    })
}

/// The runtime coefficients of a valid spec (parameters, then literals in spec order) and the
/// coefficient every field resolves to. A parameter's rule is the strictest of its uses.
fn coefficients(spec: &Spec) -> (Vec<Coefficient>, HashMap<(Owner, Field), usize>) {
    let mut out: Vec<Coefficient> = spec
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| Coefficient {
            id: CoefficientId::Param(i),
            name: p.name.clone(),
            value: p.value,
            rule: Rule::Finite,
        })
        .collect();
    let params: HashMap<&str, usize> = spec
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let mut slots = HashMap::new();
    for (owner, field, v) in value_fields(spec) {
        match v {
            Value::Num(x) => {
                let id = CoefficientId::Field { owner, field };
                slots.insert((owner, field), out.len());
                out.push(Coefficient {
                    id,
                    name: id.render(spec),
                    value: x,
                    rule: field.rule(),
                });
            }
            Value::Param(name) => {
                // Validation has resolved every name.
                if let Some(&i) = params.get(name.as_str()) {
                    out[i].rule = out[i].rule.and(field.rule());
                    slots.insert((owner, field), i);
                }
            }
        }
    }
    (out, slots)
}

/// Resolves a value to a number (parameters by name); `None` for an unknown parameter.
pub fn resolve(spec: &Spec, v: &Value) -> Option<f64> {
    match v {
        Value::Num(x) => Some(*x),
        Value::Param(n) => spec.params.iter().find(|p| &p.name == n).map(|p| p.value),
    }
}
