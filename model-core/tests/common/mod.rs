//! Small spec builders shared by the foundation and damping tests.
#![allow(dead_code)]

use model_core::spec::*;

/// Sets coefficient `name` of `model` through its slot (the one setter).
pub fn set_named<M: model_core::Model + ?Sized>(
    model: &mut M,
    name: &str,
    value: f64,
) -> Result<(), model_core::CoefficientError> {
    let slot = model.slot(name)?;
    model.set(slot, value)
}

/// The calibrated disc of docs/model.md section 6 with `n` functions.
pub fn disc(n: usize) -> Body {
    Body {
        name: "disc".into(),
        kind: BodyKind::Disc(Disc {
            length: 1.301,
            ei: 6.5706e4.into(),
            mass: 30.32.into(),
            thickness: 0.045.into(),
            foundation: 1.3653e9.into(),
            functions: n,
            damping_ratio: None,
            loss_factor: None,
        }),
    }
}

/// A pad of docs/model.md section 6 with `n` functions.
pub fn pad(name: &str, n: usize) -> Body {
    Body {
        name: name.into(),
        kind: BodyKind::Pad(Pad {
            side: Side::Plus,
            length: 0.25,
            centre: 0.0,
            ei: 1.179e3.into(),
            mass: 7.873.into(),
            offset: 0.0214711.into(),
            functions: n,
            damping_ratio: None,
            loss_factor: None,
        }),
    }
}

/// A lining from the disc to ground over `span`.
pub fn ground_lining(span: [f64; 2], mu: f64, form: MomentForm) -> Lining {
    Lining {
        disc: "disc".into(),
        pad: GROUND.into(),
        stiffness: 1.215e10.into(),
        friction: mu.into(),
        preload: 1.0e5.into(),
        span: Some(span),
        form,
        rotation: Rotation::Forward,
        lining_deformation: true,
        follower_force: true,
        damping: None,
    }
}

/// A spec of the given bodies and couplings.
pub fn spec(bodies: Vec<Body>, linings: Vec<Lining>, springs: Vec<Spring>) -> Spec {
    Spec {
        name: "Test".into(),
        doc: String::new(),
        params: vec![],
        bodies,
        linings,
        springs,
        damping: None,
    }
}

/// Relative Frobenius difference.
pub fn rel(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    (a - b).norm() / a.norm().max(b.norm())
}

/// The calibrated brake (docs/model.md section 6) with Rayleigh damping `alpha M + beta K0` and,
/// when given, a dashpot on each lining.
pub fn damped_spec(alpha: f64, beta: f64, lining: Option<f64>) -> Spec {
    let mut spec = model_core::brakes::calibrated();
    spec.damping = Some(Damping {
        alpha: alpha.into(),
        beta: beta.into(),
    });
    for l in &mut spec.linings {
        l.damping = lining.map(Into::into);
    }
    spec
}
