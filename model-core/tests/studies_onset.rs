//! Exact onsets on the minimal 2-dof model of Hoffmann et al.: `M = I`, `C = diag(c1, c2)`,
//! `K = [[k11, k12 - mu kn], [k21, k22]]`, against its closed forms (docs/model.md section 9.1):
//! undamped, the coalescence `mu0 = (k12 + (k11 - k22)^2 / (4 k21)) / kn`; damped, the
//! Hurwitz condition of the characteristic quartic.

use model_core::__private::matrix_model::{MatrixModel, MatrixPart};
use model_core::studies::{
    onsets, stability_boundary, sweep, CoalescenceKind, CrossingKind, OnsetOptions, SweepOptions,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

/// The minimal model with friction coefficient `mu` as its one coefficient.
fn minimal(k: [f64; 4], kn: f64, c: Option<(f64, f64)>) -> MatrixModel {
    let [k11, k12, k21, k22] = k;
    MatrixModel::new(
        "minimal",
        DMatrix::identity(2, 2),
        DMatrix::from_row_slice(2, 2, &[k11, k12, k21, k22]),
        c.map(|(c1, c2)| DMatrix::from_row_slice(2, 2, &[c1, 0.0, 0.0, c2])),
        vec![MatrixPart {
            coefficient: "mu".into(),
            value: 0.0,
            stiffness: Some(DMatrix::from_row_slice(2, 2, &[0.0, -kn, 0.0, 0.0])),
            damping: None,
        }],
    )
    .unwrap()
}

const PAPER: [f64; 4] = [1.0, 0.3, 0.3, 1.5];

/// Undamped critical friction: where the two real `nu` of `K` coalesce.
fn mu0(k: [f64; 4], kn: f64) -> f64 {
    let [k11, k12, k21, k22] = k;
    (k12 + (k11 - k22).powi(2) / (4.0 * k21)) / kn
}

/// Damped critical friction (m = 1) from the Hurwitz determinant of
/// `s^4 + (c1+c2) s^3 + (k11+k22+c1 c2) s^2 + (c1 k22 + c2 k11) s + (k11 k22 - b k21)`,
/// `b = k12 - mu kn`: stable while `a1 a2 a3 - a3^2 - a1^2 a4 > 0`, and `a4` grows with `mu`.
fn mu_hurwitz(k: [f64; 4], kn: f64, (c1, c2): (f64, f64)) -> f64 {
    let [k11, k12, k21, k22] = k;
    let (a1, a2, a3) = (c1 + c2, k11 + k22 + c1 * c2, c1 * k22 + c2 * k11);
    let a4_max = (a1 * a2 * a3 - a3 * a3) / (a1 * a1);
    (a4_max - k11 * k22 + k12 * k21) / (kn * k21)
}

fn first_onset(model: &MatrixModel, to: f64, steps: usize) -> f64 {
    let options = OnsetOptions {
        steps,
        ..Default::default()
    };
    let found = onsets(model, slot(model, "mu"), 0.0, to, &options).unwrap();
    assert!(found.unstable_at_start.is_empty());
    found.first().expect("an onset in range").value
}

#[test]
fn the_closed_forms_give_the_issue_table() {
    // Checks the test's own formulas against the values the issue states.
    assert!((mu0(PAPER, 1.0) - 0.508333).abs() < 1e-6);
    for ((c1, c2), want) in [
        ((0.05, 0.05), 0.51875),
        ((0.01, 0.001), 0.368919),
        ((0.05, 0.0), 0.3),
    ] {
        let got = mu_hurwitz(PAPER, 1.0, (c1, c2));
        assert!((got - want).abs() < 1e-6, "({c1}, {c2}): {got} vs {want}");
    }
}

#[test]
fn undamped_onset_is_the_coalescence_mu0() {
    let model = minimal(PAPER, 1.0, None);
    let found = onsets(
        &model,
        slot(&model, "mu"),
        0.0,
        1.0,
        &OnsetOptions::default(),
    )
    .unwrap();
    assert_eq!(found.onsets.len(), 1, "{found:?}");
    let onset = found.onsets[0];
    let want = mu0(PAPER, 1.0);
    println!("onset {onset:?}, closed form {want}");
    assert!(
        (onset.value - want).abs() <= 1e-9 * want,
        "{} vs {want}",
        onset.value
    );
    assert!(onset.partner.is_some(), "a coalescence");
    assert!(onset.wave.is_none(), "no disc");
    // At the coalescence both roots of nu are (k11 + k22) / 2: s = i sqrt(1.25).
    let omega = ((PAPER[0] + PAPER[3]) / 2.0).sqrt();
    assert!((onset.s.im - omega).abs() < 1e-4, "{}", onset.s);
    // The grid only separates events: a coarse grid and a fine one find the same value.
    let coarse = first_onset(&model, 1.0, 3);
    let fine = first_onset(&model, 1.0, 997);
    assert!((coarse - want).abs() <= 1e-9 * want, "{coarse}");
    assert!((fine - want).abs() <= 1e-9 * want, "{fine}");
}

#[test]
fn damped_onsets_follow_the_hurwitz_table() {
    for ((c1, c2), want) in [
        ((0.05, 0.05), 0.51875),
        ((0.01, 0.001), 0.368919),
        ((0.05, 0.0), 0.3),
    ] {
        let model = minimal(PAPER, 1.0, Some((c1, c2)));
        let got = first_onset(&model, 1.0, 41);
        println!("(c1, c2) = ({c1}, {c2}): onset {got}, table {want}");
        assert!((got - want).abs() < 1e-6, "({c1}, {c2}): {got} vs {want}");
    }
}

#[test]
fn boundary_against_the_coupling_stiffness_follows_the_closed_form() {
    // `k21` is not a coefficient of the matrix model; `kn` scales the friction part, so vary
    // the friction part's own stiffness through a second model coefficient: a part `kn` that
    // adds to K12 directly (K = K0 - mu K_mu + kn K_kn with K_kn = [[0, 1], [0, 0]]) shifts
    // k12 and with it mu0 = (k12 + kn + (k11 - k22)^2 / (4 k21)).
    let [k11, k12, k21, k22] = PAPER;
    let model = MatrixModel::new(
        "minimal",
        DMatrix::identity(2, 2),
        DMatrix::from_row_slice(2, 2, &[k11, k12, k21, k22]),
        None,
        vec![
            MatrixPart {
                coefficient: "mu".into(),
                value: 0.0,
                stiffness: Some(DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 0.0, 0.0])),
                damping: None,
            },
            MatrixPart {
                coefficient: "dk12".into(),
                value: 0.0,
                stiffness: Some(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0])),
                damping: None,
            },
        ],
    )
    .unwrap();
    let dk: Vec<f64> = (0..5).map(|i| 0.05 * i as f64).collect();
    let b = stability_boundary(
        &model,
        slot(&model, "mu"),
        0.0,
        1.5,
        slot(&model, "dk12"),
        &dk,
        &OnsetOptions::default(),
    )
    .unwrap();
    assert_eq!(b.branches.len(), 1, "{:?}", b.branches);
    for (j, &d) in dk.iter().enumerate() {
        let want = mu0([k11, k12 + d, k21, k22], 1.0);
        let got = b.branches[0].onsets[j].expect("an onset").value;
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "dk12 = {d}: {got} vs {want}"
        );
    }
}

#[test]
fn a_downward_sweep_restabilizes_at_the_same_values() {
    // mu from 1 down to 0: the flutter pair splits at mu0 (undamped) and the damped mode's
    // Re s crosses 0 at the Hurwitz value, now as restabilizations.
    let values: Vec<f64> = (0..=40).map(|i| 1.0 - i as f64 / 40.0).collect();
    let cases = [(None, mu0(PAPER, 1.0)), (Some((0.01, 0.001)), 0.368919)];
    for (c, want) in cases {
        let r = sweep(
            &minimal(PAPER, 1.0, c),
            slot(&minimal(PAPER, 1.0, c), "mu"),
            &values,
            &SweepOptions::default(),
        )
        .unwrap();
        let crossings: Vec<_> = r.tracks.iter().flat_map(|t| t.crossings.iter()).collect();
        assert_eq!(crossings.len(), 1, "{c:?}: {crossings:?}");
        let x = crossings[0];
        assert_eq!(x.kind, CrossingKind::Restabilization, "{c:?}");
        assert!(
            (x.value - want).abs() < 1e-6,
            "{c:?}: {} vs {want}",
            x.value
        );
        if c.is_none() {
            assert!((x.value - want).abs() <= 1e-9 * want);
            assert_eq!(r.coalescences.len(), 1);
            assert_eq!(r.coalescences[0].kind, CoalescenceKind::Split);
        }
    }
}

#[test]
fn sweeps_longer_than_a_chunk_are_the_same_serial_and_on_two_threads() {
    let values: Vec<f64> = (0..1000).map(|i| i as f64 / 999.0).collect();
    let model = minimal(PAPER, 1.0, Some((0.01, 0.001)));
    let serial = SweepOptions {
        parallel: false,
        ..Default::default()
    };
    let a = sweep(&model, slot(&model, "mu"), &values, &serial).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let b = pool
        .install(|| {
            sweep(
                &model,
                slot(&model, "mu"),
                &values,
                &SweepOptions::default(),
            )
        })
        .unwrap();
    assert!(values.len() > 3 * model_core::__private::studies::sweep::CHUNK);
    assert_eq!(a, b);
}

#[test]
fn bad_onset_inputs_are_errors() {
    let model = minimal(PAPER, 1.0, None);
    let o = OnsetOptions::default();
    assert!(onsets(&model, slot(&model, "mu"), 0.5, 0.5, &o).is_err());
    assert!(onsets(&model, slot(&model, "mu"), 0.0, f64::NAN, &o).is_err());
    assert!(model_core::Model::slot(&model, "nope").is_err());
    let one = OnsetOptions {
        steps: 1,
        ..o.clone()
    };
    assert!(onsets(&model, slot(&model, "mu"), 0.0, 1.0, &one).is_err());
    assert!(stability_boundary(
        &model,
        slot(&model, "mu"),
        0.0,
        1.0,
        slot(&model, "mu"),
        &[0.1],
        &o
    )
    .is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn undamped_onset_matches_mu0_on_random_models(
        k11 in 0.8f64..2.0, k22 in 0.8f64..2.0, k12 in 0.05f64..0.5, k21 in 0.05f64..0.5,
        kn in 0.5f64..2.0,
    ) {
        let k = [k11, k12, k21, k22];
        let want = mu0(k, kn);
        let got = first_onset(&minimal(k, kn, None), 2.0 * want, 21);
        prop_assert!((got - want).abs() <= 1e-8 * want, "{} vs {}", got, want);
    }

    #[test]
    fn damped_onset_matches_hurwitz_on_random_models(
        k11 in 0.8f64..2.0, k22 in 0.8f64..2.0, k12 in 0.05f64..0.5, k21 in 0.05f64..0.5,
        c1 in 0.001f64..0.1, c2 in 0.0f64..0.1,
    ) {
        let k = [k11, k12, k21, k22];
        let want = mu_hurwitz(k, 1.0, (c1, c2));
        prop_assume!(want > 0.0);
        let got = first_onset(&minimal(k, 1.0, Some((c1, c2))), 2.0 * want + 0.5, 41);
        prop_assert!((got - want).abs() <= 1e-6 * want.max(1.0), "{} vs {}", got, want);
    }
}

/// The destabilisation paradox on the paper's brake (docs/model.md section 8): the onset of the
/// 8-nodal-diameter pair (the paper's 11.3 kHz squeal) as disc and pad damping go to zero.
mod brake_paradox {
    use super::slot;
    use model_core::brakes;

    use model_core::studies::{onsets, paradox, OnsetOptions, ParadoxOptions};
    use model_core::RuntimeModel;

    #[test]
    fn the_8_diameter_onset_drops_below_the_undamped_one_as_damping_vanishes() {
        // Around the 8-diameter merge only (mu 0.15 to 0.25), to keep the damped solves few.
        let options = ParadoxOptions {
            from: 0.15,
            to: 0.25,
            ratios: vec![0.0, 1e-6, 1e-4, 1e-2],
            onset: OnsetOptions {
                steps: 11,
                ..Default::default()
            },
            ..Default::default()
        };
        let study = paradox(&brakes::calibrated(), &options).unwrap();
        // The undamped brake on its own (n-size) road.
        let undamped = onsets(
            &RuntimeModel::new(&brakes::calibrated()).unwrap(),
            slot(&RuntimeModel::new(&brakes::calibrated()).unwrap(), "mu"),
            options.from,
            options.to,
            &options.onset,
        )
        .unwrap();
        let mu0 = undamped
            .onsets
            .iter()
            .find(|o| o.nodal_diameters() == Some(8))
            .expect("the 8-diameter merge")
            .value;
        for p in &study.paths {
            let name = p.path.name();
            // At zero damping the first-order road finds the undamped onsets.
            let at_zero: Vec<f64> = p.boundary.scans[0].onsets.iter().map(|o| o.value).collect();
            let want: Vec<f64> = undamped.onsets.iter().map(|o| o.value).collect();
            assert_eq!(at_zero.len(), want.len(), "{name}");
            for (a, b) in at_zero.iter().zip(&want) {
                assert!((a - b).abs() <= 1e-8 * b, "{name}: {a} vs {b}");
            }
            let pair = p.pair(8, 11_280.0).expect("the 8-diameter pair");
            let on: Vec<Option<f64>> = pair.onsets.iter().map(|o| o.map(|o| o.value)).collect();
            println!("{name}: 8-diameter onset {on:?} at zeta {:?}", study.ratios);
            let (tiny, small) = (on[1].unwrap(), on[2].unwrap());
            // Vanishing damping: the limit depends on how the damping is spread, not on its
            // size (zeta 1e-6 and 1e-4 agree), and lies below the undamped onset (Bottema,
            // Kirillov: never above it); the undamped value holds only at exactly zero.
            assert!(
                (tiny - small).abs() <= 1e-3 * tiny,
                "{name}: {tiny} vs {small}"
            );
            assert!(tiny < mu0 - 1e-3, "{name}: {tiny} is not below {mu0}");
        }
    }
}
