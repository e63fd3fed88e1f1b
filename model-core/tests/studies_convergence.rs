//! Section 2.4: the ~11.3 kHz squeal mode has converged at 20 disc and 20 pad functions.

use model_core::studies::convergence;
use model_core::{brakes, RuntimeModel};

#[test]
fn mode_near_11300_hz_converges_in_disc_and_pad_functions() {
    let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let disc = convergence(&brake, &["disc"], &[14, 16, 20, 24, 30]).unwrap();
    let pads = convergence(&brake, &["outer", "inner"], &[4, 10, 14, 20, 30]).unwrap();
    let d = disc.mode_near(11_250.0, true).unwrap();
    let p = pads.mode_near(11_250.0, true).unwrap();
    println!(
        "disc counts {:?}: {:.2?} Hz",
        [14, 16, 20, 24, 30],
        disc.frequencies_hz(d)
    );
    println!(
        "pad counts {:?}: {:.2?} Hz",
        [4, 10, 14, 20, 30],
        pads.frequencies_hz(p)
    );
    let dc = disc.relative_change(d, 2, 4);
    let pc = pads.relative_change(p, 3, 4);
    println!(
        "20 -> 30 disc: {:.4} %, pads: {:.4} %",
        dc * 100.0,
        pc * 100.0
    );
    assert!(dc < 5e-4, "disc 20 -> 30: {dc}");
    assert!(pc < 2e-3, "pads 20 -> 30: {pc}");
    // The reference point is the largest count and has the most dofs.
    assert_eq!(disc.points[disc.reference].count, 30);
    assert_eq!(disc.points[disc.reference].ndof, 76);
    assert_eq!(pads.points[pads.reference].ndof, 86);
    // Growth converges too: still unstable at 20 and 30 of both.
    assert!(disc.growth_rates(d)[2] > 0.0 && pads.growth_rates(p)[3] > 0.0);
}
