//! Validation: turns a [`Spec`] into a [`CheckedSpec`], or reports every problem at once.
//!
//! Each [`Problem`] names the field by a path, the value and the rule broken. Paths are
//! `params.<name>`, `bodies.<name>.<field>` (or `bodies[<i>].name` for a name problem),
//! `linings[<i>].<field>` and `springs[<i>].<field>[<j>]`; the macro maps each back to the
//! token it came from, so a wrong brake does not compile.

mod held;
mod rules;

pub use rules::{did_you_mean, edit_distance};

use crate::basis::{Basis, CyclicBasis, FreeFreeBasis, RigidBasis};
use crate::spec::{BodyKind, Spec, Value};
use std::fmt;

/// At most this many test functions on one body.
pub const MAX_FUNCTIONS: usize = 1000;
/// At most this many degrees of freedom in one model (dense matrices of this size fit in memory).
pub const MAX_DOFS: usize = 3000;

/// One thing wrong with a spec.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Field path, e.g. `bodies.outer.length`.
    pub path: String,
    /// What is wrong, naming the value and the rule.
    pub message: String,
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

/// A runtime coefficient: a named parameter or a literal value at a field path.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficient {
    /// Parameter name, or the field path of a literal.
    pub name: String,
    /// Value.
    pub value: f64,
    /// Whether it is a named parameter (rather than a literal field).
    pub is_param: bool,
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
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedSpec {
    /// The spec as given.
    pub spec: Spec,
    /// Bodies in spec order.
    pub bodies: Vec<CheckedBody>,
    /// Runtime coefficients: parameters first, then literal fields in spec order.
    pub coefficients: Vec<Coefficient>,
}

impl CheckedSpec {
    /// Total degrees of freedom.
    pub fn ndof(&self) -> usize {
        self.bodies.iter().map(|b| b.basis.len()).sum()
    }

    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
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

    /// Index of the coefficient a value stands for (parameter name or literal path).
    pub fn slot(&self, value: &Value, path: &str) -> usize {
        let key = match value {
            Value::Num(_) => path,
            Value::Param(name) => name.as_str(),
        };
        self.coefficients
            .iter()
            .position(|c| c.name == key)
            .expect("checked specs resolve every value")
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
    Ok(CheckedSpec {
        spec: spec.clone(),
        bodies,
        coefficients: coefficients(spec),
    })
}

/// Every coefficient-valued field with its path, in spec order.
pub fn value_fields(spec: &Spec) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    let mut copy = spec.clone();
    for_each_value_mut(&mut copy, |path, v| out.push((path.to_string(), v.clone())));
    out
}

/// Calls `f` on every coefficient-valued field with its path in spec order.
pub fn for_each_value_mut(spec: &mut Spec, mut f: impl FnMut(&str, &mut Value)) {
    for b in &mut spec.bodies {
        let p = |x: &str| format!("bodies.{}.{x}", b.name);
        match &mut b.kind {
            BodyKind::Disc(d) => {
                f(&p("ei"), &mut d.ei);
                f(&p("mass"), &mut d.mass);
                f(&p("thickness"), &mut d.thickness);
                f(&p("foundation"), &mut d.foundation);
            }
            BodyKind::Pad(pad) => {
                f(&p("ei"), &mut pad.ei);
                f(&p("mass"), &mut pad.mass);
                f(&p("offset"), &mut pad.offset);
            }
            BodyKind::Rigid(r) => {
                f(&p("mass"), &mut r.mass);
                if let Some(j) = r.pitch.as_mut().and_then(|p| p.inertia.as_mut()) {
                    f(&p("pitch.inertia"), j);
                }
            }
        }
    }
    for (i, l) in spec.linings.iter_mut().enumerate() {
        f(&format!("linings[{i}].stiffness"), &mut l.stiffness);
        f(&format!("linings[{i}].friction"), &mut l.friction);
        f(&format!("linings[{i}].preload"), &mut l.preload);
    }
    for (i, s) in spec.springs.iter_mut().enumerate() {
        for (j, k) in s.stiffness.iter_mut().enumerate() {
            f(&format!("springs[{i}].stiffness[{j}]"), k);
        }
    }
}

fn coefficients(spec: &Spec) -> Vec<Coefficient> {
    let mut out: Vec<Coefficient> = spec
        .params
        .iter()
        .map(|p| Coefficient {
            name: p.name.clone(),
            value: p.value,
            is_param: true,
        })
        .collect();
    for (path, v) in value_fields(spec) {
        if let Value::Num(x) = v {
            out.push(Coefficient {
                name: path,
                value: x,
                is_param: false,
            });
        }
    }
    out
}

/// Resolves a value to a number (parameters by name); `None` for an unknown parameter.
pub fn resolve(spec: &Spec, v: &Value) -> Option<f64> {
    match v {
        Value::Num(x) => Some(*x),
        Value::Param(n) => spec.params.iter().find(|p| &p.name == n).map(|p| p.value),
    }
}
