//! Valid parts of a spec, into which the every-problem reader puts one field of the user's at a
//! time. Struct literals, so that a field added to the spec types must be added here too.

use crate::spec::{
    Damping, Disc, Lining, MomentForm, Pad, Param, Rigid, Rotation, Side, Spec, Spring, Value,
};

/// A number field's stand-in.
fn one() -> Value {
    Value::Num(1.0)
}

/// The top level, without lists.
pub(super) fn spec() -> Spec {
    Spec {
        name: "template".into(),
        doc: String::new(),
        params: vec![],
        bodies: vec![],
        linings: vec![],
        springs: vec![],
        damping: None,
    }
}

/// A `[damping]` table.
pub(super) fn damping() -> Damping {
    Damping {
        alpha: one(),
        beta: one(),
    }
}

/// A `[[params]]` entry.
pub(super) fn param() -> Param {
    Param {
        name: "p".into(),
        value: 1.0,
    }
}

/// A disc's fields besides `name` and `kind`.
pub(super) fn disc() -> Disc {
    Disc {
        length: 1.0,
        ei: one(),
        mass: one(),
        thickness: one(),
        foundation: one(),
        functions: 2,
        damping_ratio: None,
        loss_factor: None,
    }
}

/// A pad's fields besides `name` and `kind`.
pub(super) fn pad() -> Pad {
    Pad {
        side: Side::Plus,
        length: 1.0,
        centre: 0.0,
        ei: one(),
        mass: one(),
        offset: one(),
        functions: 2,
        damping_ratio: None,
        loss_factor: None,
    }
}

/// A rigid body's fields besides `name` and `kind`.
pub(super) fn rigid() -> Rigid {
    Rigid {
        mass: one(),
        pitch: None,
        centre: 0.0,
    }
}

/// A `[[linings]]` entry.
pub(super) fn lining() -> Lining {
    Lining {
        disc: "disc".into(),
        pad: "pad".into(),
        stiffness: one(),
        friction: one(),
        preload: one(),
        span: None,
        form: MomentForm::Paper,
        rotation: Rotation::Forward,
        lining_deformation: true,
        follower_force: true,
        damping: None,
    }
}

/// A `[[springs]]` entry.
pub(super) fn spring() -> Spring {
    Spring {
        name: None,
        a: "a".into(),
        b: "b".into(),
        at: vec![0.0],
        at_b: None,
        stiffness: vec![one()],
        damping: None,
    }
}
