//! The paper's brake through the runtime road: invariants, Table 3, eq. 15, residuals.

mod common;

use common::rel;
use model_core::__private::assembly::Method;
use model_core::__private::check::CheckOptions;
use model_core::brakes;
use model_core::modes::complex_modes;
use model_core::spec::MomentForm;
use model_core::{Model, RuntimeModel};

fn brake(form: MomentForm, mu: f64) -> RuntimeModel {
    let mut spec = brakes::with_form(brakes::calibrated(), form);
    assert!(spec.set_param("mu", mu));
    RuntimeModel::new(&spec).unwrap()
}

#[test]
fn the_paper_brake_has_66_dofs_in_paper_order() {
    let m = brake(MomentForm::Paper, 0.35);
    assert_eq!(m.ndof(), 66);
    let labels = m.dof_labels();
    assert_eq!(labels[0], "disc: sin 1");
    assert_eq!(labels[19], "disc: cos 10");
    assert_eq!(labels[20], "outer: translation");
    assert_eq!(labels[60], "piston_a: translation");
    assert_eq!(labels[65], "finger: pitch");
}

#[test]
fn k0_is_symmetric_positive_definite_and_m_is_diagonal_positive() {
    for form in [MomentForm::Paper, MomentForm::Consistent] {
        let m = brake(form, 0.35);
        let k0 = m.stiffness_parts().k0;
        let asym = (&k0 - k0.transpose()).norm() / k0.norm();
        assert!(asym < 1e-14, "K0 asymmetry {asym:e}");
        assert!(
            nalgebra::Cholesky::new(k0).is_some(),
            "K0 not positive definite"
        );
        let mass = m.mass();
        assert_eq!((&mass - mass.transpose()).norm(), 0.0);
        assert!(nalgebra::Cholesky::new(mass.clone()).is_some());
        for i in 0..66 {
            assert!(mass[(i, i)] > 0.0);
            for j in 0..66 {
                if i != j {
                    assert!(
                        mass[(i, j)].abs() < 1e-13 * mass[(i, i)],
                        "M[{i},{j}] = {}",
                        mass[(i, j)]
                    );
                }
            }
        }
    }
}

#[test]
fn without_friction_every_mode_is_purely_imaginary() {
    for form in [MomentForm::Paper, MomentForm::Consistent] {
        let modes = complex_modes(&brake(form, 0.0)).unwrap();
        assert_eq!(modes.modes.len(), 66);
        for m in &modes.modes {
            assert!(m.s.re.abs() < 1e-8 * m.s.norm(), "{form:?}: s = {}", m.s);
            assert!(m.s.im > 0.0);
            assert!(!m.unstable);
        }
    }
}

#[test]
fn calibrated_brake_squeals_at_the_table_3_frequencies() {
    let modes = complex_modes(&brake(MomentForm::Paper, 0.35)).unwrap();
    let unstable: Vec<_> = modes.unstable().collect();
    let near = |hz: f64, nd: usize| {
        unstable
            .iter()
            .find(|m| (m.frequency_hz - hz).abs() < 0.01 * hz && m.nodal_diameters() == Some(nd))
            .copied()
    };
    let m6 = near(6452.0, 6).expect("an unstable 6-nodal-diameter mode within 1 % of 6452 Hz");
    assert!(
        m6.direction().unwrap() > 0.0,
        "the 6452 Hz wave travels forward"
    );
    assert!(m6.growth_rate > 1.0);
    near(11243.0, 8).expect("an unstable 8-nodal-diameter mode within 1 % of 11243 Hz");
}

#[test]
fn follower_to_lining_deformation_norm_ratio_is_eq_15() {
    let p = brake(MomentForm::Paper, 0.35).stiffness_parts();
    let ratio = p.kff.norm() / p.kld.norm();
    assert!(
        (ratio / 1.18625e-4 - 1.0).abs() < 1e-3,
        "||K_FF|| / ||K_LD|| = {ratio:e}"
    );
}

#[test]
fn every_eigen_solution_has_a_small_residual() {
    for spec in [brakes::calibrated(), brakes::appendix_b()] {
        for form in [MomentForm::Paper, MomentForm::Consistent] {
            for mu in [0.0, 0.35, 0.7] {
                let mut s = brakes::with_form(spec.clone(), form);
                s.set_param("mu", mu);
                let modes = complex_modes(&RuntimeModel::new(&s).unwrap()).unwrap();
                assert!(
                    modes.max_residual() < 1e-10,
                    "{} {form:?} mu={mu}: {:e}",
                    s.name,
                    modes.max_residual()
                );
            }
        }
    }
}

#[test]
fn quadrature_and_closed_forms_give_the_same_paper_brake() {
    for form in [MomentForm::Paper, MomentForm::Consistent] {
        let spec = brakes::with_form(brakes::calibrated(), form);
        let q = RuntimeModel::new(&spec).unwrap();
        let e = RuntimeModel::with(&spec, CheckOptions::default(), Method::Exact).unwrap();
        let (pq, pe) = (q.stiffness_parts(), e.stiffness_parts());
        for (name, a, b) in [
            ("M", q.mass(), e.mass()),
            ("K0", pq.k0, pe.k0),
            ("K_FF", pq.kff, pe.kff),
            ("K_LD", pq.kld, pe.kld),
        ] {
            let r = rel(&a, &b);
            assert!(r < 1e-12, "{form:?} {name}: {r:e}");
        }
    }
}

#[test]
fn appendix_b_bare_disc_sits_where_model_md_says() {
    // docs/model.md section 6: with Appendix B's EI1 the bare disc is at 7.36 and 12.98 kHz for 6 and 8 nd.
    let mut spec = brakes::appendix_b();
    spec.bodies.truncate(1);
    spec.linings.clear();
    spec.springs.clear();
    let modes = complex_modes(&RuntimeModel::new(&spec).unwrap()).unwrap();
    for (nd, khz) in [(6, 7.36), (8, 12.98)] {
        let m = modes
            .modes
            .iter()
            .find(|m| m.nodal_diameters() == Some(nd))
            .unwrap();
        assert!(
            (m.frequency_hz / (khz * 1e3) - 1.0).abs() < 1e-3,
            "{nd} nd: {} Hz",
            m.frequency_hz
        );
    }
}
