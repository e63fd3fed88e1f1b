//! Runtime coefficients: their typed identity, the rule each value must satisfy, and the error
//! for a coefficient that is unknown or set to a value its rule refuses.
//!
//! A coefficient is identified by a [`CoefficientId`] (a named parameter, or a field of a body,
//! lining, spring or the global damping). Its text form (`bodies.disc.ei`, `linings[0].friction`,
//! `springs[3].stiffness[2]`, `damping.alpha`, or a parameter's own name) is made only by
//! [`CoefficientId::render`] and read only by [`CoefficientId::parse`]: diagnostics, `--param`
//! and JSON are the edges where names appear. No linear algebra here: the macro uses it.

use crate::spec::{BodyKind, Spec, Value};
use std::fmt;

mod slot;

#[cfg(test)]
pub(crate) use slot::validations;
#[cfg(feature = "linalg")]
pub(crate) use slot::Admitted;
pub use slot::{find_slot, Checked, Slot};

/// What owns a literal coefficient field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Owner {
    /// The model as a whole (global Rayleigh damping).
    Global,
    /// Body `i` of [`Spec::bodies`].
    Body(usize),
    /// Lining `i` of [`Spec::linings`].
    Lining(usize),
    /// Entry `position` of spring statement `spring` of [`Spec::springs`].
    Spring {
        /// Index of the spring statement.
        spring: usize,
        /// Index into its value list (0 when one value serves every position).
        position: usize,
    },
}

/// The kind of a coefficient field; [`Field::rule`] is the rule its values obey.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Field {
    /// Bending stiffness `EI`, N m^2.
    Ei,
    /// Mass per length (beams), kg/m, or mass (rigid bodies), kg.
    Mass,
    /// Disc thickness `h`, m.
    Thickness,
    /// Disc mounting foundation stiffness, N/m/m.
    Foundation,
    /// Pad friction-surface offset `t`, m.
    Offset,
    /// Rigid-body pitch inertia `J`, kg m^2.
    PitchInertia,
    /// Lining stiffness `k_l`, N/m/m, or spring stiffness, N/m.
    Stiffness,
    /// Lining friction coefficient `mu`.
    Friction,
    /// Lining normal preload `N0`, N/m.
    Preload,
    /// Body modal damping ratio `zeta`.
    DampingRatio,
    /// Body structural loss factor `eta`.
    LossFactor,
    /// Dashpot of a spring, N s/m, or of a lining, N s/m per metre.
    Damping,
    /// Rayleigh mass factor `alpha`, 1/s.
    Alpha,
    /// Rayleigh stiffness factor `beta`, s.
    Beta,
}

impl Field {
    /// The field's name in paths (`pitch.inertia` for the pitch inertia).
    pub fn as_str(self) -> &'static str {
        match self {
            Field::Ei => "ei",
            Field::Mass => "mass",
            Field::Thickness => "thickness",
            Field::Foundation => "foundation",
            Field::Offset => "offset",
            Field::PitchInertia => "pitch.inertia",
            Field::Stiffness => "stiffness",
            Field::Friction => "friction",
            Field::Preload => "preload",
            Field::DampingRatio => "damping_ratio",
            Field::LossFactor => "loss_factor",
            Field::Damping => "damping",
            Field::Alpha => "alpha",
            Field::Beta => "beta",
        }
    }

    /// Every field, for parsing.
    const ALL: [Field; 14] = [
        Field::Ei,
        Field::Mass,
        Field::Thickness,
        Field::Foundation,
        Field::Offset,
        Field::PitchInertia,
        Field::Stiffness,
        Field::Friction,
        Field::Preload,
        Field::DampingRatio,
        Field::LossFactor,
        Field::Damping,
        Field::Alpha,
        Field::Beta,
    ];

    fn from_str(s: &str) -> Option<Field> {
        Field::ALL.into_iter().find(|f| f.as_str() == s)
    }

    /// The rule every value of this field obeys (the one table spec validation and
    /// `Model::set` share).
    pub fn rule(self) -> Rule {
        match self {
            Field::Ei | Field::Mass | Field::Thickness | Field::PitchInertia | Field::Stiffness => {
                Rule::Positive
            }
            Field::Friction => Rule::Friction,
            Field::Foundation
            | Field::Offset
            | Field::Preload
            | Field::DampingRatio
            | Field::LossFactor
            | Field::Damping
            | Field::Alpha
            | Field::Beta => Rule::NonNegative,
        }
    }

    /// What the field is, with its unit (for docs and messages).
    pub fn quantity(self) -> &'static str {
        match self {
            Field::Ei => "bending stiffness EI, N m^2",
            Field::Mass => "mass (per length for beams), kg/m or kg",
            Field::Thickness => "disc thickness h, m",
            Field::Foundation => "foundation stiffness, N/m/m",
            Field::Offset => "friction-surface offset t, m",
            Field::PitchInertia => "pitch inertia J, kg m^2",
            Field::Stiffness => "stiffness, N/m/m (lining) or N/m (spring)",
            Field::Friction => "friction coefficient mu",
            Field::Preload => "preload per length N0, N/m",
            Field::DampingRatio => "modal damping ratio zeta",
            Field::LossFactor => "structural loss factor eta",
            Field::Damping => "dashpot, N s/m (spring) or N s/m/m (lining)",
            Field::Alpha => "Rayleigh mass factor alpha, 1/s",
            Field::Beta => "Rayleigh stiffness factor beta, s",
        }
    }
}

/// The rule a coefficient's value must satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// Any finite number (a parameter no field uses).
    Finite,
    /// Finite and `>= 0`.
    NonNegative,
    /// Finite and `>= 0`, a friction coefficient (its message names the rotation setting).
    Friction,
    /// Finite and `> 0`.
    Positive,
}

impl Rule {
    /// Why `x` breaks the rule (`must be > 0, got -1`), or `None` when it holds.
    pub fn violation(self, x: f64) -> Option<String> {
        #[cfg(test)]
        slot::count_validation();
        if !x.is_finite() {
            return Some(format!("must be finite, got {x}"));
        }
        match self {
            Rule::Finite => None,
            Rule::NonNegative if x < 0.0 => Some(format!("must be >= 0, got {x}")),
            Rule::Friction if x < 0.0 => Some(format!(
                "friction coefficient must be >= 0, got {x} (the turning direction is the lining's `rotation` setting)"
            )),
            Rule::Positive if x <= 0.0 => Some(format!("must be > 0, got {x}")),
            _ => None,
        }
        .or_else(|| magnitude(self, x))
    }

    /// The stricter of two rules (a parameter used by several fields obeys all of them).
    pub fn and(self, other: Rule) -> Rule {
        self.max(other)
    }
}

/// Largest magnitude of any coefficient, and smallest of a positive one. Assembly multiplies a
/// coefficient by shape-function integrals and by other coefficients (`EI` by `1/L^3`, `k` by
/// `phi^2`, `mu` by `k_l`), and the solve forms `M^-1/2 K M^-1/2` and squares of its entries:
/// with every factor within `[1e-150, 1e150]`, a product of two stays within `[1e-300, 1e300]`,
/// finite and normal (`f64` spans about `2.2e-308` to `1.8e308`). Beyond these a value is no
/// physical brake, and its error would name a matrix row rather than the input.
pub const MAGNITUDE_LIMIT: f64 = 1e150;
/// Smallest value of a positive coefficient, the inverse of [`MAGNITUDE_LIMIT`].
pub const MAGNITUDE_MIN: f64 = 1e-150;

/// Why `x` is beyond [`MAGNITUDE_LIMIT`] (any rule) or below [`MAGNITUDE_MIN`] (a positive rule).
fn magnitude(rule: Rule, x: f64) -> Option<String> {
    if x.abs() > MAGNITUDE_LIMIT {
        Some(format!(
            "must be at most {MAGNITUDE_LIMIT:e} in magnitude (matrix products would overflow), got {x:e}"
        ))
    } else if rule == Rule::Positive && x < MAGNITUDE_MIN {
        Some(format!(
            "must be at least {MAGNITUDE_MIN:e} (matrix products would underflow), got {x:e}"
        ))
    } else {
        None
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Rule::Finite => "finite",
            Rule::NonNegative => "finite and >= 0",
            Rule::Friction => "a friction coefficient, finite and >= 0",
            Rule::Positive => "finite and > 0",
        })
    }
}

/// The typed identity of a runtime coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CoefficientId {
    /// Named parameter `i` of [`Spec::params`].
    Param(usize),
    /// A literal field.
    Field {
        /// What owns it.
        owner: Owner,
        /// Which field.
        field: Field,
    },
}

impl CoefficientId {
    /// Whether it is a named parameter.
    pub fn is_param(self) -> bool {
        matches!(self, CoefficientId::Param(_))
    }

    /// The text form in `spec`: a parameter's name, `bodies.disc.ei`, `linings[0].friction`,
    /// `springs[3].stiffness[2]` or `damping.alpha`.
    pub fn render(self, spec: &Spec) -> String {
        match self {
            CoefficientId::Param(i) => spec
                .params
                .get(i)
                .map_or_else(|| format!("params[{i}]"), |p| p.name.clone()),
            CoefficientId::Field { owner, field } => render_field(spec, owner, field),
        }
    }

    /// Reads the text form back against `spec`; `None` when it names nothing `spec` has (it
    /// does not say whether the field holds a literal or a parameter: see [`value_of`]).
    pub fn parse(spec: &Spec, name: &str) -> Option<CoefficientId> {
        if let Some(i) = spec.params.iter().position(|p| p.name == name) {
            return Some(CoefficientId::Param(i));
        }
        let field_id =
            |owner, f: &str| Field::from_str(f).map(|field| CoefficientId::Field { owner, field });
        let id = if let Some(rest) = name.strip_prefix("bodies.") {
            let (body, f) = rest.split_once('.')?;
            let i = spec.bodies.iter().position(|b| b.name == body)?;
            field_id(Owner::Body(i), f)?
        } else if let Some(rest) = name.strip_prefix("linings[") {
            let (i, f) = rest.split_once("].")?;
            field_id(Owner::Lining(i.parse().ok()?), f)?
        } else if let Some(rest) = name.strip_prefix("springs[") {
            let (i, rest) = rest.split_once("].")?;
            spring_field(i.parse().ok()?, rest)?
        } else if let Some(rest) = name.strip_prefix("springs.") {
            let (n, rest) = rest.split_once('.')?;
            let i = spec
                .springs
                .iter()
                .position(|s| s.name.as_deref() == Some(n))?;
            spring_field(i, rest)?
        } else if let Some(f) = name.strip_prefix("damping.") {
            field_id(Owner::Global, f)?
        } else {
            return None;
        };
        let CoefficientId::Field { owner, field } = id else {
            return None;
        };
        value_of(spec, owner, field).map(|_| id)
    }
}

/// `stiffness[j]` or `damping[j]` of spring `i`.
fn spring_field(i: usize, rest: &str) -> Option<CoefficientId> {
    let (f, j) = rest.strip_suffix(']')?.split_once('[')?;
    let owner = Owner::Spring {
        spring: i,
        position: j.parse().ok()?,
    };
    Field::from_str(f).map(|field| CoefficientId::Field { owner, field })
}

fn render_field(spec: &Spec, owner: Owner, field: Field) -> String {
    let f = field.as_str();
    match owner {
        Owner::Global => format!("damping.{f}"),
        Owner::Body(i) => match spec.bodies.get(i) {
            Some(b) => format!("bodies.{}.{f}", b.name),
            None => format!("bodies[{i}].{f}"),
        },
        Owner::Lining(i) => format!("linings[{i}].{f}"),
        Owner::Spring { spring, position } => {
            match spec.springs.get(spring).and_then(|s| s.name.as_deref()) {
                Some(name) => format!("springs.{name}.{f}[{position}]"),
                None => format!("springs[{spring}].{f}[{position}]"),
            }
        }
    }
}

/// The value of `owner`'s `field` in `spec`, if the field exists there.
pub fn value_of(spec: &Spec, owner: Owner, field: Field) -> Option<&Value> {
    match owner {
        Owner::Global => {
            let d = spec.damping.as_ref()?;
            match field {
                Field::Alpha => Some(&d.alpha),
                Field::Beta => Some(&d.beta),
                _ => None,
            }
        }
        Owner::Body(i) => match (&spec.bodies.get(i)?.kind, field) {
            (BodyKind::Disc(d), Field::Ei) => Some(&d.ei),
            (BodyKind::Disc(d), Field::Mass) => Some(&d.mass),
            (BodyKind::Disc(d), Field::Thickness) => Some(&d.thickness),
            (BodyKind::Disc(d), Field::Foundation) => Some(&d.foundation),
            (BodyKind::Disc(d), Field::DampingRatio) => d.damping_ratio.as_ref(),
            (BodyKind::Disc(d), Field::LossFactor) => d.loss_factor.as_ref(),
            (BodyKind::Pad(p), Field::Ei) => Some(&p.ei),
            (BodyKind::Pad(p), Field::Mass) => Some(&p.mass),
            (BodyKind::Pad(p), Field::Offset) => Some(&p.offset),
            (BodyKind::Pad(p), Field::DampingRatio) => p.damping_ratio.as_ref(),
            (BodyKind::Pad(p), Field::LossFactor) => p.loss_factor.as_ref(),
            (BodyKind::Rigid(r), Field::Mass) => Some(&r.mass),
            (BodyKind::Rigid(r), Field::PitchInertia) => {
                r.pitch.as_ref().and_then(|p| p.inertia.as_ref())
            }
            _ => None,
        },
        Owner::Lining(i) => {
            let l = spec.linings.get(i)?;
            match field {
                Field::Stiffness => Some(&l.stiffness),
                Field::Friction => Some(&l.friction),
                Field::Preload => Some(&l.preload),
                Field::Damping => l.damping.as_ref(),
                _ => None,
            }
        }
        Owner::Spring { spring, position } => {
            let s = spec.springs.get(spring)?;
            match field {
                Field::Stiffness => s.stiffness.get(position),
                Field::Damping => s.damping.as_ref().and_then(|d| d.get(position)),
                _ => None,
            }
        }
    }
}

/// Calls `f` on every coefficient-valued field of `spec`, in spec order (bodies, linings,
/// springs, then global damping): the order of literal coefficients on both roads.
pub fn for_each_value_mut(spec: &mut Spec, mut f: impl FnMut(Owner, Field, &mut Value)) {
    for (i, b) in spec.bodies.iter_mut().enumerate() {
        let o = Owner::Body(i);
        match &mut b.kind {
            BodyKind::Disc(d) => {
                f(o, Field::Ei, &mut d.ei);
                f(o, Field::Mass, &mut d.mass);
                f(o, Field::Thickness, &mut d.thickness);
                f(o, Field::Foundation, &mut d.foundation);
                if let Some(z) = d.damping_ratio.as_mut() {
                    f(o, Field::DampingRatio, z);
                }
                if let Some(e) = d.loss_factor.as_mut() {
                    f(o, Field::LossFactor, e);
                }
            }
            BodyKind::Pad(pad) => {
                f(o, Field::Ei, &mut pad.ei);
                f(o, Field::Mass, &mut pad.mass);
                f(o, Field::Offset, &mut pad.offset);
                if let Some(z) = pad.damping_ratio.as_mut() {
                    f(o, Field::DampingRatio, z);
                }
                if let Some(e) = pad.loss_factor.as_mut() {
                    f(o, Field::LossFactor, e);
                }
            }
            BodyKind::Rigid(r) => {
                f(o, Field::Mass, &mut r.mass);
                if let Some(j) = r.pitch.as_mut().and_then(|p| p.inertia.as_mut()) {
                    f(o, Field::PitchInertia, j);
                }
            }
        }
    }
    for (i, l) in spec.linings.iter_mut().enumerate() {
        let o = Owner::Lining(i);
        f(o, Field::Stiffness, &mut l.stiffness);
        f(o, Field::Friction, &mut l.friction);
        f(o, Field::Preload, &mut l.preload);
        if let Some(c) = l.damping.as_mut() {
            f(o, Field::Damping, c);
        }
    }
    for (i, s) in spec.springs.iter_mut().enumerate() {
        for (j, k) in s.stiffness.iter_mut().enumerate() {
            let o = Owner::Spring {
                spring: i,
                position: j,
            };
            f(o, Field::Stiffness, k);
        }
        for (j, c) in s.damping.iter_mut().flatten().enumerate() {
            let o = Owner::Spring {
                spring: i,
                position: j,
            };
            f(o, Field::Damping, c);
        }
    }
    if let Some(d) = spec.damping.as_mut() {
        f(Owner::Global, Field::Alpha, &mut d.alpha);
        f(Owner::Global, Field::Beta, &mut d.beta);
    }
}

/// Every coefficient-valued field of `spec` with its owner and kind, in spec order.
pub fn value_fields(spec: &Spec) -> Vec<(Owner, Field, Value)> {
    let mut out = Vec::new();
    let mut copy = spec.clone();
    for_each_value_mut(&mut copy, |o, f, v| out.push((o, f, v.clone())));
    out
}

/// A runtime coefficient of a model: its identity, name, current value and rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficient {
    /// Typed identity.
    pub id: CoefficientId,
    /// Text form of [`Coefficient::id`] (a parameter name or a field path).
    pub name: String,
    /// Current value.
    pub value: f64,
    /// The rule the value obeys (for a parameter: the strictest of the fields using it).
    pub rule: Rule,
}

impl Coefficient {
    /// Whether it is a named parameter (rather than a literal field).
    pub fn is_param(&self) -> bool {
        self.id.is_param()
    }
}

/// A coefficient that cannot be set: unknown, or the value breaks its rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CoefficientError {
    /// No coefficient has that name.
    #[error(
        "unknown coefficient `{name}`{suggestion}; known: {}",
        known_summary(known)
    )]
    Unknown {
        /// The name asked for.
        name: String,
        /// Comma-separated known names (the message shows the parameters and counts the paths).
        known: String,
        /// ` (did you mean `x`?)` or empty.
        suggestion: String,
    },
    /// No coefficient sits at that slot (a slot of another model).
    #[error("no coefficient at slot {index}: the model has {count}")]
    NoSlot {
        /// The slot's index.
        index: usize,
        /// How many coefficients the model has.
        count: usize,
    },
    /// The value breaks the coefficient's rule.
    #[error("{name}: {}", rule.violation(*value).unwrap_or_else(|| format!("must be {rule}, got {value}")))]
    Invalid {
        /// The coefficient's name.
        name: String,
        /// The refused value.
        value: f64,
        /// The rule it breaks.
        rule: Rule,
    },
}

/// The error for `name` when the known coefficient names are `known`.
pub fn unknown<'a>(name: &str, known: impl Iterator<Item = &'a str> + Clone) -> CoefficientError {
    let names: Vec<&str> = known.collect();
    CoefficientError::Unknown {
        name: name.to_string(),
        known: names.join(", "),
        suggestion: crate::suggest::did_you_mean(name, &names),
    }
}

/// Most names an unknown-coefficient message lists.
const LISTED: usize = 12;

/// The named parameters (up to [`LISTED`]) and how many field paths and other names remain:
/// `mu, n0, k_l, t, k_p6 and 44 field paths`. The whole list (49 names on the paper's brake) on
/// one line was longer than a terminal.
fn known_summary(known: &str) -> String {
    let names: Vec<&str> = known.split(", ").filter(|n| !n.is_empty()).collect();
    let is_path = |n: &&str| n.contains('.') || n.contains('[');
    let params: Vec<&str> = names.iter().copied().filter(|n| !is_path(n)).collect();
    let paths = names.iter().filter(|n| is_path(n)).count();
    let mut parts: Vec<String> = params.iter().take(LISTED).map(|p| p.to_string()).collect();
    if params.len() > LISTED {
        parts.push(format!("{} more", params.len() - LISTED));
    }
    match paths {
        0 => {}
        1 => parts.push("1 field path".into()),
        n => parts.push(format!("{n} field paths")),
    }
    match parts.len() {
        0 => "none".into(),
        1 => parts.remove(0),
        n => format!("{} and {}", parts[..n - 1].join(", "), parts[n - 1]),
    }
}
