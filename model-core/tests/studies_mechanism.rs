//! Section 3.3: the follower forces do not matter, the lining-deformation moments do.

use model_core::studies::mechanism_split;
use model_core::{brakes, RuntimeModel};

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
