//! The paper's 66-dof brake (calibrated set), written out as sparse matrices: the modal, POD and
//! exact roads each equal the product's dense solve of the same brake to 1e-9 relative.

use super::super::exact::{exact, ExactOptions};
use super::super::lanczos::{real_modes, ModeWant, DEFAULT_SHIFT};
use super::super::pod::{pod_basis, DEFAULT_DROP};
use super::super::project::{certified_modes, reduce, SparseModel};
use super::super::sparse::{from_dense, symmetric_part};
use super::{enclosing_band, worst_relative};
use crate::brake::{Brake, BuiltIn, Source};
use crate::model::Model;
use crate::modes::{solve_model, Want};
use faer::c64;

/// The calibrated brake at friction `mu`: its dense eigenvalues and its matrices as sparse.
fn brake_at(mu: f64) -> (Vec<c64>, SparseModel) {
    let mut brake = Brake::open(Source::BuiltIn(BuiltIn::Calibrated)).unwrap();
    let slot = brake.slot("mu").unwrap();
    brake.set(slot, mu).unwrap();
    let dense = solve_model(&brake, Want::VALUES).unwrap().s;
    let damping = brake.damping_parts().map(|d| {
        assert!(
            d.k_imag.iter().all(|v| *v == 0.0),
            "no loss factors in the calibrated set"
        );
        from_dense(&d.c)
    });
    let model = SparseModel {
        mass: from_dense(&brake.mass()),
        stiffness: from_dense(&brake.stiffness()),
        damping,
        parts: vec![],
    };
    (dense, model)
}

#[test]
fn brake66_modal_with_all_modes_equals_the_dense_solve() {
    let (dense, sm) = brake_at(0.6);
    let n = sm.mass.nrows();
    assert_eq!(n, 66);
    let modes = real_modes(
        &symmetric_part(&sm.stiffness),
        &sm.mass,
        ModeWant::Count(n),
        DEFAULT_SHIFT,
    )
    .unwrap();
    let reduced = reduce("brake66", &sm, &modes.basis).unwrap();
    let cm = certified_modes(&reduced, &modes.basis, &sm.qep(), |_| true).unwrap();
    let s: Vec<c64> = cm.iter().map(|m| m.s).collect();
    let err = worst_relative(&s, &dense);
    assert!(err <= 1e-9, "modal (66 modes) vs dense: {err:e}");
    assert!(
        dense.iter().any(|s| s.re > 0.0),
        "the calibrated brake squeals at mu = 0.6"
    );
}

#[test]
fn brake66_exact_equals_the_dense_solve() {
    let (dense, sm) = brake_at(0.6);
    let band = enclosing_band(&dense);
    let r = exact(&sm.qep(), band, ExactOptions::default()).unwrap();
    assert!(r.gaps.is_empty(), "gaps {:?}", r.gaps);
    let s: Vec<c64> = r.modes.iter().map(|m| m.s).collect();
    assert_eq!(s.len(), dense.len());
    let err = worst_relative(&s, &dense);
    assert!(err <= 1e-9, "exact vs dense: {err:e}");
    assert!(r
        .modes
        .iter()
        .all(|m| m.certificate.backward_error <= 1e-10));
}

#[test]
fn brake66_pod_from_two_friction_values_equals_the_dense_solve_at_a_third() {
    let mut snaps = Vec::new();
    for mu in [0.3, 0.9] {
        let (dense, sm) = brake_at(mu);
        let r = exact(&sm.qep(), enclosing_band(&dense), ExactOptions::default()).unwrap();
        assert_eq!(r.modes.len(), dense.len());
        snaps.extend(r.modes.into_iter().map(|m| m.vector));
    }
    let (q, sv) = pod_basis(&snaps, 66, DEFAULT_DROP).unwrap();
    assert_eq!(q.ncols(), 66, "singular values {sv:?}");
    let (dense, sm) = brake_at(0.6);
    let reduced = reduce("brake66-pod", &sm, &q).unwrap();
    let s: Vec<c64> = certified_modes(&reduced, &q, &sm.qep(), |_| true)
        .unwrap()
        .iter()
        .map(|m| m.s)
        .collect();
    let err = worst_relative(&s, &dense);
    assert!(err <= 1e-9, "POD vs dense: {err:e}");
}
