//! Travelling direction and mirror symmetry.

use model_core::modes::{complex_modes, Modes};
use model_core::spec::Rotation;
use model_core::{brakes, RuntimeModel};

fn modes(spec: &model_core::Spec) -> Modes {
    complex_modes(&RuntimeModel::new(spec).unwrap()).unwrap()
}

#[test]
fn mode_near_6452_hz_travels_forward() {
    let m = modes(&brakes::calibrated());
    let squeal = m
        .unstable()
        .min_by(|a, b| {
            (a.frequency_hz - 6452.0)
                .abs()
                .total_cmp(&(b.frequency_hz - 6452.0).abs())
        })
        .unwrap();
    println!("{squeal}");
    assert!((squeal.frequency_hz - 6452.0).abs() < 0.01 * 6452.0);
    assert_eq!(squeal.nodal_diameters(), Some(6));
    assert!(squeal.direction().unwrap() > 0.5);
}

#[test]
fn abutments_at_the_other_end_mirror_the_disc_turning_backward() {
    let mut other_end = brakes::calibrated();
    for i in [4, 5] {
        assert_eq!(other_end.springs[i].b, "ground");
        assert_eq!(other_end.springs[i].at, vec![0.125]);
        other_end.springs[i].at = vec![-0.125];
    }
    let mut backward = brakes::calibrated();
    for l in &mut backward.linings {
        l.rotation = Rotation::Backward;
    }
    let (a, b) = (modes(&other_end), modes(&backward));
    assert_eq!(a.modes.len(), b.modes.len());
    let mut worst = 0.0f64;
    let mut flipped = 0;
    for ma in &a.modes {
        let mb = b
            .modes
            .iter()
            .min_by(|x, y| (x.s - ma.s).norm().total_cmp(&(y.s - ma.s).norm()))
            .unwrap();
        let rel = (ma.s - mb.s).norm() / ma.s.norm();
        worst = worst.max(rel);
        assert!(rel < 1e-9, "{ma} vs {mb}: {rel:.2e}");
        let (da, db) = (ma.direction().unwrap(), mb.direction().unwrap());
        assert_eq!(ma.nodal_diameters(), mb.nodal_diameters());
        assert!((da + db).abs() < 1e-6, "{ma} vs {mb}");
        if da.abs() > 0.1 {
            flipped += 1;
        }
    }
    println!("worst eigenvalue difference {worst:.2e}; {flipped} modes with |D| > 0.1 flip");
    assert!(a.unstable().count() > 0 && flipped > 0);
}
