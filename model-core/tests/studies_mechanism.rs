//! Section 3.3: the follower forces do not matter, the lining-deformation moments do.

use model_core::studies::mechanism_split;
use model_core::{brakes, RuntimeModel};

mod common;
use common::set_named;

#[test]
fn removing_kff_keeps_the_unstable_set_removing_kld_leaves_none() {
    let split = mechanism_split(&RuntimeModel::new(&brakes::calibrated()).unwrap()).unwrap();
    let full: Vec<f64> = split.full.unstable().map(|m| m.frequency_hz).collect();
    let no_ff: Vec<f64> = split
        .without_follower_force
        .unstable()
        .map(|m| m.frequency_hz)
        .collect();
    println!("full {full:.1?}\nwithout K_FF {no_ff:.1?}");
    assert_eq!(full.len(), 5, "{full:?}");
    assert_eq!(full.len(), no_ff.len());
    for (a, b) in full.iter().zip(&no_ff) {
        assert!((a - b).abs() < 1e-3 * a, "{a} vs {b}");
        println!("  {a:.3} -> {b:.3} Hz: {:.2e} relative", (a - b).abs() / a);
    }
    assert_eq!(split.without_lining_deformation.unstable().count(), 0);
    // Eq. 15 with the calibrated t (docs/model.md section 7).
    println!(
        "||K_FF|| / ||K_LD|| = {:.6e}; entries {:?}",
        split.norm_ratio, split.entries
    );
    assert!((split.norm_ratio / 1.18625e-4 - 1.0).abs() < 1e-4);
    assert!(split.entries.count > 0 && split.entries.max < 1.0);
    assert!(split.entries.mean < split.entries.max);
}

/// The modes `analyze` reports (`complex_modes`) against the split's "all terms", mode by mode.
fn all_terms_is_analyze(model: &dyn model_core::Model, what: &str) -> usize {
    let analyze = model_core::modes::complex_modes(model).unwrap();
    let split = mechanism_split(model).unwrap();
    assert_eq!(split.full.modes.len(), analyze.modes.len(), "{what}");
    for (a, b) in split.full.modes.iter().zip(&analyze.modes) {
        assert_eq!(a.s, b.s, "{what}: the split solved another problem");
        assert_eq!(a.unstable, b.unstable, "{what}");
    }
    analyze.unstable().count()
}

/// Every damped example: "all terms" is the damped solve of `analyze`, not the undamped one.
#[test]
fn all_terms_equals_analyze_on_every_damped_example() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // The 2-dof manifests: at mu = 0.4 the first-mode damping leaves one mode unstable, which
    // the undamped split called stable (issue: "analyze finds 1 and mechanisms 0").
    for name in ["first", "even", "uneven"] {
        let path = root.join(format!("examples/minimal_2dof/model_damped_{name}.toml"));
        let mut m = model_core::__private::matrix_model::MatrixModel::load(&path).unwrap();
        for mu in [0.0, 0.2, 0.4, 0.6] {
            set_named(&mut m, "mu", mu).unwrap();
            let n = all_terms_is_analyze(&m, &format!("{name} at mu = {mu}"));
            if name == "first" && mu == 0.4 {
                assert_eq!(n, 1);
            }
        }
    }
    // The specs crate's damped variant, read from its TOML difference.
    let spec = model_core::__private::variant::load_spec(
        &root.join("specs/brakes/heavy_vehicle_damped.toml"),
    )
    .unwrap();
    all_terms_is_analyze(&RuntimeModel::new(&spec).unwrap(), "heavy_vehicle_damped");
    // Modal damping 0.01 on disc and pads: damping quietens four of the five undamped modes
    // (analyze finds 1; the undamped split said 5).
    let mut spec = brakes::calibrated();
    for b in &mut spec.bodies {
        use model_core::spec::{BodyKind, Value};
        match &mut b.kind {
            BodyKind::Disc(d) => d.damping_ratio = Some(Value::Num(0.01)),
            BodyKind::Pad(p) => p.damping_ratio = Some(Value::Num(0.01)),
            BodyKind::Rigid(_) => {}
        }
    }
    let n = all_terms_is_analyze(&RuntimeModel::new(&spec).unwrap(), "zeta = 0.01");
    assert_eq!(n, 1);
}

/// Entries near 1e154 overflow `sum x^2`; the scaled sum keeps the norm finite and right.
#[test]
fn frobenius_norm_does_not_overflow() {
    use model_core::__private::studies::mechanism::frobenius;
    let m = nalgebra::DMatrix::<f64>::from_element(3, 3, 1e160);
    assert!(m.norm().is_infinite());
    let f = frobenius(&m);
    assert!((f / 3e160 - 1.0).abs() < 1e-15, "{f}");
    let small = nalgebra::DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, 4.0]);
    assert_eq!(frobenius(&small), 5.0);
    assert_eq!(frobenius(&nalgebra::DMatrix::<f64>::zeros(2, 2)), 0.0);
}
