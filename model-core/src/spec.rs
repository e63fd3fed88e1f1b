//! The model IR: a brake described as plain data (bodies, couplings, named parameters).
//!
//! `Spec` is what both roads start from: the `brake_model!` macro lowers its tokens to it, and the
//! CLI reads it from TOML. It carries no derived data; [`crate::check::check`] turns it into a
//! [`crate::check::CheckedSpec`] or reports every problem at once. All values are SI units.

use serde::{Deserialize, Serialize};

/// A complete brake model: bodies, couplings between them and named runtime parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Name of the model (a Rust type name for generated models).
    pub name: String,
    /// Free text describing the model.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
    /// Named runtime coefficients that body and coupling fields may refer to by name.
    #[serde(default)]
    pub params: Vec<Param>,
    /// Every body: one cyclic disc, any number of pads and rigid bodies.
    pub bodies: Vec<Body>,
    /// Lining contacts between the disc and a pad (or ground).
    #[serde(default)]
    pub linings: Vec<Lining>,
    /// Point springs and spring arrays.
    #[serde(default)]
    pub springs: Vec<Spring>,
    /// Global Rayleigh damping `C += alpha M + beta K0` (docs/model.md, damping).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Damping>,
}

/// Global Rayleigh damping: `C += alpha M + beta K0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// Mass factor `alpha`, 1/s.
    #[serde(default = "zero_value")]
    pub alpha: Value,
    /// Stiffness factor `beta`, s (times the zero-friction stiffness `K0`).
    #[serde(default = "zero_value")]
    pub beta: Value,
}

/// A named runtime coefficient with its default value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Param {
    /// Identifier, also the field name of generated models.
    pub name: String,
    /// Default value.
    pub value: f64,
}

/// A coefficient that multiplies an integral: a number or the name of a [`Param`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A literal number.
    Num(f64),
    /// A reference to a named parameter.
    Param(String),
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Num(v)
    }
}

impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Param(v.to_string())
    }
}

/// One body of the brake.
// No `deny_unknown_fields` here: serde cannot combine it with `flatten`; the body kinds
// below deny unknown fields themselves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Unique name; couplings refer to bodies by it. `ground` is reserved.
    pub name: String,
    /// What kind of body it is and its properties.
    #[serde(flatten)]
    pub kind: BodyKind,
}

/// The three kinds of body the model knows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BodyKind {
    /// Periodic Euler-Bernoulli beam standing for the disc.
    Disc(Disc),
    /// Free-free Euler-Bernoulli beam standing for a pad's backplate.
    Pad(Pad),
    /// Rigid body with translation and optional pitch.
    Rigid(Rigid),
}

/// The disc: a cyclo-symmetric beam on `[-length/2, length/2]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disc {
    /// Equivalent circumferential length `L`, m.
    pub length: f64,
    /// Bending stiffness `EI1`, N m^2.
    pub ei: Value,
    /// Mass per length `m1`, kg/m.
    pub mass: Value,
    /// Thickness `h`, m (the lever arm of the friction forces).
    pub thickness: Value,
    /// Mounting foundation stiffness `k_m` over the whole length, N/m/m.
    #[serde(default = "zero_value")]
    pub foundation: Value,
    /// Number of test functions `N1` (even: a sin/cos pair per nodal-diameter count).
    pub functions: usize,
    /// Modal damping ratio `zeta`: `c_ii = 2 zeta sqrt(k_ii m_ii)` on the disc's own blocks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<Value>,
    /// Structural loss factor `eta`: the disc's own stiffness block times `i eta`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_factor: Option<Value>,
}

fn zero_value() -> Value {
    Value::Num(0.0)
}

/// Side of the disc a pad lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Outboard, finger side, `+z`.
    #[serde(rename = "+z")]
    Plus,
    /// Inboard, piston side, `-z`.
    #[serde(rename = "-z")]
    Minus,
}

/// A pad: free-free beam on `[centre - length/2, centre + length/2]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pad {
    /// Side of the disc.
    pub side: Side,
    /// Pad length `l`, m (fixed at compile time: it sits inside the integrals).
    pub length: f64,
    /// Circumferential position of the pad centre, m.
    #[serde(default)]
    pub centre: f64,
    /// Bending stiffness `EIp`, N m^2.
    pub ei: Value,
    /// Mass per length `mp`, kg/m.
    pub mass: Value,
    /// Distance `t` from the backplate's neutral axis to the friction surface, m.
    pub offset: Value,
    /// Number of test functions `Np` (>= 2: translation, rotation, then free-free modes).
    pub functions: usize,
    /// Modal damping ratio `zeta` on the pad's own blocks (its rigid functions stay undamped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<Value>,
    /// Structural loss factor `eta`: the pad's own stiffness block times `i eta`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_factor: Option<Value>,
}

/// A rigid body: translation, and pitch when `pitch` is given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rigid {
    /// Mass, kg.
    pub mass: Value,
    /// Pitch degree of freedom, test function `2 (x - centre) / length`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch: Option<Pitch>,
    /// Circumferential position of the reference point, m.
    #[serde(default)]
    pub centre: f64,
}

/// The pitch degree of freedom of a rigid body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pitch {
    /// Reference length `Lp`, m: the pitch function is 1 at `centre + Lp/2`.
    pub length: f64,
    /// Pitch moment of inertia `J`, kg m^2; `mass * length^2 / 12` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<Value>,
}

/// How the lining's distributed friction moment enters the Galerkin equations (docs/model.md, section 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MomentForm {
    /// `integral phi_a m' dx` over the open pad: reproduces the paper.
    #[default]
    Paper,
    /// `-integral phi_a' m dx`: virtual work, includes the end point forces.
    Consistent,
}

/// Direction the disc turns relative to `+x`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rotation {
    /// The disc moves in `+x`; friction on the disc points along `-x`.
    #[default]
    Forward,
    /// The disc moves in `-x`.
    Backward,
}

impl Rotation {
    /// `+1` forward, `-1` backward: the sign friction terms carry.
    pub fn sign(self) -> f64 {
        match self {
            Rotation::Forward => 1.0,
            Rotation::Backward => -1.0,
        }
    }
}

/// A lining contact between the disc and a pad, or the disc and ground over a span.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lining {
    /// Name of the disc.
    pub disc: String,
    /// Name of the pad, or `ground` for a lining held fixed (then `span` is required).
    pub pad: String,
    /// Lining stiffness `k_l`, N/m/m.
    pub stiffness: Value,
    /// Coulomb friction coefficient `mu`.
    pub friction: Value,
    /// Normal preload per length `N0`, N/m.
    pub preload: Value,
    /// Span `[x0, x1]` of a ground lining, m (a pad lining covers its pad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span: Option<[f64; 2]>,
    /// Moment form.
    #[serde(default)]
    pub form: MomentForm,
    /// Direction the disc turns.
    #[serde(default)]
    pub rotation: Rotation,
    /// Include the lining-deformation moments (`K_LD`).
    #[serde(default = "yes")]
    pub lining_deformation: bool,
    /// Include the follower forces (`K_FF`).
    #[serde(default = "yes")]
    pub follower_force: bool,
    /// Normal dashpot per length `c_l`, N s/m/m (the normal-term blocks of `k_l` with `c_l`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Value>,
}

fn yes() -> bool {
    true
}

/// Point springs from body `a` to body `b` (or `ground`), one per position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spring {
    /// The springs' name (`abutment`), used in coefficient names (`springs.abutment.stiffness[0]`)
    /// instead of their index.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// First body.
    pub a: String,
    /// Second body, or `ground`.
    pub b: String,
    /// Positions on `a`, m (also on `b` unless `at_b` is given).
    pub at: Vec<f64>,
    /// Positions on `b`, m, when they differ from `at`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_b: Option<Vec<f64>>,
    /// Stiffness of each spring, N/m: one value for all, or one per position.
    pub stiffness: Vec<Value>,
    /// Dashpot beside each spring, N s/m: one value for all, or one per position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Vec<Value>>,
}

/// The reserved body name for the fixed frame.
pub const GROUND: &str = "ground";

impl Spec {
    /// Whether the spec declares any damping at all (even zero): then models carry
    /// `DampingParts`, otherwise the undamped road runs.
    pub fn declares_damping(&self) -> bool {
        self.damping.is_some()
            || self.linings.iter().any(|l| l.damping.is_some())
            || self.springs.iter().any(|s| s.damping.is_some())
            || self.bodies.iter().any(|b| match &b.kind {
                BodyKind::Disc(d) => d.damping_ratio.is_some() || d.loss_factor.is_some(),
                BodyKind::Pad(p) => p.damping_ratio.is_some() || p.loss_factor.is_some(),
                BodyKind::Rigid(_) => false,
            })
    }

    /// Looks up a body by name.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// Sets a named parameter's default value; `false` when no parameter has that name.
    pub fn set_param(&mut self, name: &str, value: f64) -> bool {
        match self.params.iter_mut().find(|p| p.name == name) {
            Some(p) => {
                p.value = value;
                true
            }
            None => false,
        }
    }

    /// Sets the test-function count of a body; `false` when it has none to set.
    pub fn set_functions(&mut self, body: &str, n: usize) -> bool {
        match self
            .bodies
            .iter_mut()
            .find(|b| b.name == body)
            .map(|b| &mut b.kind)
        {
            Some(BodyKind::Disc(d)) => d.functions = n,
            Some(BodyKind::Pad(p)) => p.functions = n,
            _ => return false,
        }
        true
    }
}
