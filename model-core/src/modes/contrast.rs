//! The stiffness contrast a double-precision eigen-solution resolves, checked on the spec before
//! every solve (docs/model.md 5.4).
//!
//! **Why a limit.** Every solve is backward stable: it returns the exact eigenvalues of matrices
//! within about `u ||K||` of the model's (`u = 2.2e-16`). A spring of stiffness `k` puts `k` into
//! `||K||`, so every mode is perturbed by about `u k` in stiffness units; a bending mode of a body
//! of stiffness scale `k_b = EI / L^3` has modal stiffness of order `k_b`, and so loses the
//! relative accuracy `u k / k_b` in `s^2`. At a contrast `k / k_b` of [`MAX_CONTRAST`] that is
//! `2e-4`: about `1e-4` of the frequency, a growth-rate error of several 1/s at 5 kHz, as large
//! as the growth rates of the paper's squeal; beyond it the soft modes are round-off (with
//! `k_p6 = 1e30` the solver finds 0 Hz modes "growing" at 3.5e6 1/s). A spring that much stiffer
//! than every body it could bend is rigid for the model's purposes: it belongs in the model as a
//! rigid joint (one rigid body instead of two), not as a number.
//!
//! **The rule.** Each stiffness is compared in N/m with the softest flexible body's scale
//! `min EI / L^3` over the disc and pads: a spring's `k`, a lining's `k_l` times the length it
//! covers, the disc foundation's `k_m` times the disc's length. The built-in brakes reach
//! `1.4e8` (their 4.09e12 N/m contact springs against the disc's 3.0e4 N/m). Models given as
//! matrices have no such fields; their modes carry error bounds ([`super::certify`]) and come out
//! unresolved instead.

use super::error::SolveError;
use crate::coefficient::{value_fields, CoefficientId, Field, Owner};
use crate::model::Model;
use crate::spec::{BodyKind, Spec, Value};

pub use super::error::MAX_CONTRAST;

/// Refuses a model whose dense solve would not fit in memory ([`super::error::check_size`]), or
/// one whose spec holds a stiffness beyond [`MAX_CONTRAST`] (module docs); a model without a
/// spec (given as matrices) passes the second.
pub fn check<M: Model + ?Sized>(model: &M) -> Result<(), SolveError> {
    // Before any matrix is made dense: a sparse model of 10^5 dofs would not fit.
    super::error::check_size(model.ndof())?;
    match model.spec() {
        Some(spec) => check_spec(&spec),
        None => Ok(()),
    }
}

/// The stiffness contrast rule (module docs) on `spec`.
pub fn check_spec(spec: &Spec) -> Result<(), SolveError> {
    let value = |v: &Value| match v {
        Value::Num(x) => Some(*x),
        Value::Param(name) => spec
            .params
            .iter()
            .find(|p| &p.name == name)
            .map(|p| p.value),
    };
    let length = |name: &str| match spec.body(name).map(|b| &b.kind) {
        Some(BodyKind::Disc(d)) => Some(d.length),
        Some(BodyKind::Pad(p)) => Some(p.length),
        _ => None,
    };
    // The softest flexible body: (name, EI / L^3).
    let mut softest: Option<(String, f64)> = None;
    for b in &spec.bodies {
        let (ei, len) = match &b.kind {
            BodyKind::Disc(d) => (value(&d.ei), d.length),
            BodyKind::Pad(p) => (value(&p.ei), p.length),
            BodyKind::Rigid(_) => continue,
        };
        let scale = ei.unwrap_or(f64::NAN) / len.powi(3);
        if scale > 0.0 && softest.as_ref().is_none_or(|(_, s)| scale < *s) {
            softest = Some((b.name.clone(), scale));
        }
    }
    let Some((body, body_stiffness)) = softest else {
        return Ok(());
    };
    for (owner, field, v) in value_fields(spec) {
        // The stiffness in N/m and what it couples.
        let (k, joint, unit) = match (owner, field) {
            (Owner::Spring { spring, .. }, Field::Stiffness) => {
                let s = &spec.springs[spring];
                (value(&v), format!("{} to {}", s.a, s.b), "N/m")
            }
            (Owner::Lining(i), Field::Stiffness) => {
                let l = &spec.linings[i];
                let covered = l
                    .span
                    .map(|[a, b]| (b - a).abs())
                    .or_else(|| length(&l.pad));
                (
                    value(&v).zip(covered).map(|(k, c)| k * c),
                    format!("lining {} to {}", l.disc, l.pad),
                    "N/m^2",
                )
            }
            (Owner::Body(i), Field::Foundation) => {
                let b = &spec.bodies[i];
                (
                    value(&v).zip(length(&b.name)).map(|(k, c)| k * c),
                    format!("{} to ground", b.name),
                    "N/m^2",
                )
            }
            _ => continue,
        };
        let Some(k) = k else { continue };
        let contrast = k / body_stiffness;
        if contrast > MAX_CONTRAST || !contrast.is_finite() {
            let coefficient = match &v {
                Value::Param(name) => name.clone(),
                Value::Num(_) => CoefficientId::Field { owner, field }.render(spec),
            };
            return Err(SolveError::StiffnessContrast {
                coefficient,
                value: value(&v).unwrap_or(k),
                unit,
                joint,
                contrast,
                body,
                body_stiffness,
                limit: MAX_CONTRAST * body_stiffness,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brakes;

    fn set_param(spec: &mut Spec, name: &str, v: f64) {
        spec.params
            .iter_mut()
            .find(|p| p.name == name)
            .unwrap()
            .value = v;
    }

    #[test]
    fn the_built_in_brakes_pass_and_a_rigid_piston_spring_is_refused_by_name() {
        for spec in [brakes::calibrated(), brakes::appendix_b()] {
            check_spec(&spec).unwrap();
        }
        let mut spec = brakes::calibrated();
        set_param(&mut spec, "k_p6", 1e30);
        let e = check_spec(&spec).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, SolveError::StiffnessContrast { .. }), "{e}");
        assert!(text.contains("k_p6 = 1.000e30"), "{text}");
        assert!(text.contains("rigid"), "{text}");
        assert!(text.lines().count() <= 4, "{text}");
        assert!(text.lines().all(|l| l.chars().count() <= 160), "{text}");
    }

    #[test]
    fn the_limit_sits_at_the_contrast() {
        // The disc's EI / L^3 is the softest scale of the calibrated brake.
        let spec = brakes::calibrated();
        let BodyKind::Disc(d) = &spec.bodies[0].kind else {
            panic!("the disc comes first")
        };
        let Value::Num(ei) = d.ei else {
            panic!("literal EI")
        };
        let limit = MAX_CONTRAST * ei / d.length.powi(3);
        for (k, ok) in [(0.99 * limit, true), (1.01 * limit, false)] {
            let mut s = spec.clone();
            set_param(&mut s, "k_p6", k);
            assert_eq!(check_spec(&s).is_ok(), ok, "k_p6 = {k:e}");
        }
        // A literal spring names its field path.
        let mut s = spec.clone();
        s.springs[0].stiffness[3] = Value::Num(1.01 * limit);
        let text = check_spec(&s).unwrap_err().to_string();
        assert!(text.starts_with("springs[0].stiffness[3] = "), "{text}");
    }
}
