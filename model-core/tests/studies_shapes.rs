//! Deflection shapes (Fig. 7), the trust flag and the stability map.

use model_core::modes::complex_modes;
use model_core::studies::{deflection_shapes, stability_map, trust};
use model_core::{brakes, RuntimeModel};

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

#[test]
fn deflection_shapes_reconstruct_the_mode_and_travel_forward() {
    let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let modes = complex_modes(&brake).unwrap();
    let m = modes
        .unstable()
        .find(|m| m.nodal_diameters() == Some(6))
        .unwrap();
    let shape = deflection_shapes(&brake, m, 261, 16).unwrap();
    let names: Vec<&str> = shape.bodies.iter().map(|b| b.body.as_str()).collect();
    assert_eq!(
        names,
        ["disc", "outer", "inner", "piston_a", "piston_b", "housing", "finger"]
    );
    let disc = &shape.bodies[0];
    assert_eq!(disc.x.len(), 261);
    assert_eq!(disc.w.len(), 16);
    // Phase 0 is Re q . phi: check one point against a direct sum.
    let layout_disc = &brake.checked().bodies()[0];
    let x = disc.x[37];
    let direct: f64 = (0..20)
        .map(|j| (m.vector[j] * layout_disc.basis.eval(j, 0, x)).re)
        .sum();
    assert!((disc.w[0][37] - direct).abs() < 1e-14);
    // A forward wave: the crest moves to +x over a quarter period (6 nodal diameters, L = 1.301).
    let crest = |k: usize| {
        let w = &disc.w[k];
        let i = (0..w.len()).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap();
        disc.x[i]
    };
    let lambda = 1.301 / 6.0;
    let moved = (crest(1) - crest(0) + lambda / 2.0).rem_euclid(lambda) - lambda / 2.0;
    println!(
        "crest moves {moved:.4} m per 1/16 cycle (pure forward wave: {:.4})",
        lambda / 16.0
    );
    assert!(moved > 0.0);
    // Rigid bodies: a translating piston is one point, the pitching housing a line.
    assert_eq!(shape.bodies[3].x.len(), 1);
    assert_eq!(shape.bodies[5].x.len(), 261);
}

#[test]
fn trust_flags_the_top_of_the_basis() {
    let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let modes = complex_modes(&brake).unwrap();
    let flags = trust(&brake, &modes.modes);
    for (m, t) in modes.modes.iter().zip(&flags).filter(|(m, _)| m.unstable) {
        println!(
            "{m}: trusted {} (margin {:.3} of {} at {:.0} Hz)",
            t.trusted, t.margin, t.body, t.ceiling_hz
        );
    }
    let at = |hz: f64| {
        let i = modes
            .modes
            .iter()
            .position(|m| m.unstable && (m.frequency_hz - hz).abs() < 100.0)
            .unwrap();
        &flags[i]
    };
    assert!(at(6_487.0).trusted && at(11_250.0).trusted);
    assert!(!at(17_430.0).trusted);
    // Every mode above the lowest ceiling of the bodies it moves is untrusted.
    assert!(modes
        .modes
        .iter()
        .zip(&flags)
        .all(|(_, t)| t.margin < 0.8 || !t.trusted));
}

#[test]
fn stability_map_has_no_growth_without_friction() {
    let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let mu = [0.0, 0.1, 0.35];
    let kl = [0.8e10, 1.215e10];
    let map = stability_map(&brake, slot(&brake, "mu"), &mu, slot(&brake, "k_l"), &kl).unwrap();
    assert_eq!(map.max_growth.len(), 6);
    for j in 0..2 {
        assert_eq!(map.unstable[j], 0);
        assert!(map.growth(0, j).abs() < 1e-3);
        assert!(map.growth(2, j) > 100.0);
    }
    assert_eq!(map.unstable[2 * 2 + 1], 5);
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(
        serial.install(
            || stability_map(&brake, slot(&brake, "mu"), &mu, slot(&brake, "k_l"), &kl).unwrap()
        ),
        map
    );
}
