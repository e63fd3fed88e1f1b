//! The runtime road against closed forms: free pads, the bare disc, full lining contact,
//! the free-free basis itself, and the simple beam's eq. 12.

mod common;

use common::*;
use model_core::__private::assembly::Method;
use model_core::__private::basis::{Basis, FreeFreeBasis};
use model_core::__private::check::CheckOptions;
use model_core::__private::integrals::{exact, GaussRule};
use model_core::modes::{complex_modes, eigenvalues};
use model_core::spec::MomentForm;
use model_core::{Model, RuntimeModel};
use num_complex::Complex64;
use std::f64::consts::PI;

fn free(spec: &model_core::Spec) -> RuntimeModel {
    RuntimeModel::with(
        spec,
        CheckOptions {
            require_held: false,
        },
        Method::Quadrature,
    )
    .unwrap()
}

#[test]
fn free_pad_frequencies_match_the_closed_form_and_table_2() {
    let model = free(&spec(vec![pad("pad", 20)], vec![], vec![]));
    let s = eigenvalues(&model.mass(), &model.stiffness()).unwrap();
    let hz: Vec<f64> = s.iter().map(|s| s.im / (2.0 * PI)).collect();
    // Two rigid-body modes at 0 Hz, then f = (beta l)^2 / (2 pi l^2) sqrt(EI / m).
    assert!(hz[0].abs() < 1e-3 && hz[1].abs() < 1e-3, "{:?}", &hz[..2]);
    for (m, f) in hz[2..].iter().enumerate() {
        let bl = model_core::__private::basis::free_free::beta_l(m + 1);
        let closed = bl * bl / (2.0 * PI * 0.25 * 0.25) * (1.179e3f64 / 7.873).sqrt();
        assert!(
            (f - closed).abs() < 1e-9 * closed,
            "mode {m}: {f} vs {closed}"
        );
    }
    for (f, table) in hz[2..5].iter().zip([697.0, 1922.0, 3768.0]) {
        assert!((f - table).abs() < 1e-3 * table, "{f} vs Table 2 {table}");
    }
}

/// `f_k = sqrt((EI1 kappa^4 + k_m) / m1) / 2 pi`, each twice (sine and cosine).
fn bare_disc_hz(k: usize, ei: f64) -> f64 {
    let kappa = 2.0 * PI * k as f64 / 1.301;
    ((ei * kappa.powi(4) + 1.3653e9) / 30.32).sqrt() / (2.0 * PI)
}

#[test]
fn bare_disc_matches_the_cyclic_beam_and_table_1() {
    let model = RuntimeModel::new(&spec(vec![disc(20)], vec![], vec![])).unwrap();
    let s = eigenvalues(&model.mass(), &model.stiffness()).unwrap();
    for (j, s) in s.iter().enumerate() {
        let closed = bare_disc_hz(j / 2 + 1, 6.5706e4);
        let f = s.im / (2.0 * PI);
        assert!((f - closed).abs() < 1e-10 * closed, "{j}: {f} vs {closed}");
        assert!(s.re.abs() < 1e-8 * s.norm());
    }
    let table1 = [1272.0, 1887.0, 2964.0, 4450.0, 6312.0, 8535.0, 11111.0];
    for (k, t) in (2..=8).zip(table1) {
        let f = s[2 * (k - 1)].im / (2.0 * PI);
        assert!(
            (f - t).abs() < 1e-3 * t,
            "{k} nodal diameters: {f} vs Table 1 {t}"
        );
    }
}

#[test]
fn full_contact_matches_the_analytic_flutter_roots_in_both_forms() {
    let (l, mu) = (1.301, 0.35);
    for form in [MomentForm::Paper, MomentForm::Consistent] {
        // Pads held at zero: both linings go to ground over the whole disc.
        let span = [-l / 2.0, l / 2.0];
        let linings = vec![ground_lining(span, mu, form), ground_lining(span, mu, form)];
        let model = RuntimeModel::new(&spec(vec![disc(20)], linings, vec![])).unwrap();
        let modes = complex_modes(&model).unwrap();
        for k in 1..=10 {
            let kappa = 2.0 * PI * k as f64 / l;
            let re = 6.5706e4 * kappa.powi(4) + 2.0 * 1.215e10 + 1.3653e9;
            let im = mu * kappa * (1.215e10 * 0.045 + 2.0 * 1.0e5);
            for sign in [1.0, -1.0] {
                let nu = Complex64::new(re, sign * im) / 30.32;
                let hit = modes
                    .modes
                    .iter()
                    .map(|m| (-(m.s * m.s) - nu).norm() / nu.norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(hit < 1e-9, "{form:?} k={k}: nearest nu off by {hit:e}");
            }
        }
        // The growing root of each pair is the forward wave.
        for m in modes.modes.iter().filter(|m| m.unstable) {
            let w = m.wave.unwrap();
            assert!(
                w.direction > 0.999,
                "{form:?}: {} Hz D = {}",
                m.frequency_hz,
                w.direction
            );
        }
        assert_eq!(modes.unstable().count(), 10, "{form:?}");
    }
}

#[test]
fn free_free_modes_are_orthonormal_and_free_for_60_functions() {
    let basis = FreeFreeBasis::new(0.25, 0.03, 62);
    let b = Basis::FreeFree(basis.clone());
    let (a, e) = (0.03 - 0.125, 0.03 + 0.125);
    let rule = GaussRule::new(400);
    let (x, w) = rule.on(a, e);
    for i in 2..62 {
        for j in 2..62 {
            let q: f64 = x
                .iter()
                .zip(&w)
                .map(|(x, w)| w * b.eval(i, 0, *x) * b.eval(j, 0, *x))
                .sum();
            let ex = exact::integrate_product(&b.terms(i, 0), &b.terms(j, 0), a, e);
            let want = if i == j { 0.25 } else { 0.0 };
            assert!((q - want).abs() < 1e-10, "quadrature ({i},{j}) = {q}");
            assert!((ex - want).abs() < 1e-10, "exact ({i},{j}) = {ex}");
        }
        // Orthogonal to both rigid-body functions.
        for r in 0..2 {
            let ex = exact::integrate_product(&b.terms(i, 0), &b.terms(r, 0), a, e);
            assert!(ex.abs() < 1e-10, "({i},{r}) = {ex}");
        }
        // Free ends: y'' = y''' = 0, relative to the size of those derivatives in the interior.
        let beta = basis.wavenumber(i);
        for end in [a, e] {
            for d in [2, 3] {
                let v = b.eval(i, d, end) / beta.powi(d as i32);
                assert!(v.abs() < 1e-10, "y^({d}) of {i} at {end}: {v}");
            }
        }
        assert!(
            (b.eval(i, 0, e) - 2.0).abs() < 1e-10,
            "y(+l/2) = {}",
            b.eval(i, 0, e)
        );
        // The pointwise road and the exponential terms describe the same function.
        for d in 0..4 {
            for &xx in &[a, a + 0.01, 0.03, e - 0.003, e] {
                let t: Complex64 = b.terms(i, d).iter().map(|t| t.eval(xx)).sum();
                let v = b.eval(i, d, xx);
                assert!(
                    (t.re - v).abs() < 1e-9 * beta.powi(d as i32),
                    "{i} d{d} at {xx}: {} vs {v}",
                    t.re
                );
            }
        }
    }
}

#[test]
fn simple_beam_follower_to_moment_ratio_is_eq_12() {
    for (h, want) in [(0.045, 3.66e-4), (0.001, 1.65e-2)] {
        let mut d = disc(20);
        if let model_core::spec::BodyKind::Disc(dd) = &mut d.kind {
            dd.thickness = h.into();
        }
        let span = [-0.125, 0.125];
        let linings = vec![
            ground_lining(span, 0.35, MomentForm::Paper),
            ground_lining(span, 0.35, MomentForm::Paper),
        ];
        let model = RuntimeModel::new(&spec(vec![d], linings, vec![])).unwrap();
        let p = model.stiffness_parts();
        let ratio = p.kff.norm() / p.kld.norm();
        assert!((ratio - 2.0 * 1.0e5 / (1.215e10 * h)).abs() < 1e-12 * ratio);
        assert!(
            (ratio - want).abs() < 0.005 * want,
            "h = {h}: {ratio} vs paper {want}"
        );
    }
}
