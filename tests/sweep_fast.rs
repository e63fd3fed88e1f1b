//! The fast sweep (eigenvalues at every point, vectors only where tracking is ambiguous, waves
//! only where reported) reports the same onsets, coalescences and waves as a sweep with
//! vectors at every point, on the built-in brakes, the example spec and every declared variant
//! of the `specs` crate (generated road).

use model_core::studies::{sweep, Sweep, SweepOptions};
use model_core::{brakes, Model, RuntimeModel, Spec};

/// The friction coefficient from 0 to 0.7 in steps of 0.01.
fn mus() -> Vec<f64> {
    (0..=70).map(|i| i as f64 * 0.01).collect()
}

/// Whether `s` has another eigenvalue of the track set within 1e-6 of it at value index `i`
/// (a degenerate pair, where the travelling direction of a vector is a convention).
fn degenerate(r: &Sweep, t: usize, i: usize) -> bool {
    let s = r.tracks[t].s[i];
    r.tracks
        .iter()
        .enumerate()
        .any(|(u, o)| u != t && (o.s[i] - s).norm() <= 1e-6 * s.norm())
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-8 * a.abs().max(b.abs()).max(scale)
}

fn compare<M: Model + Clone>(name: &str, model: &M) {
    let values = mus();
    let fast = sweep(model, "mu", &values, &SweepOptions::default()).unwrap();
    let every = sweep(
        model,
        "mu",
        &values,
        &SweepOptions {
            vectors_everywhere: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(fast.tracks.len(), every.tracks.len(), "{name}");
    // The same tracks at every grid value.
    for i in fast.grid_indices() {
        let j = every.index_of(fast.values[i]);
        assert_eq!(fast.values[i], every.values[j], "{name}");
        for (t, (a, b)) in fast.tracks.iter().zip(&every.tracks).enumerate() {
            assert!(
                (a.s[i] - b.s[j]).norm() <= 1e-9 * a.s[i].norm(),
                "{name}: track {t} at mu = {}: {} vs {}",
                fast.values[i],
                a.s[i],
                b.s[j]
            );
        }
    }
    // The same crossings (onsets, restabilizations) with the same waves.
    let mut crossings = 0;
    for (t, (a, b)) in fast.tracks.iter().zip(&every.tracks).enumerate() {
        assert_eq!(a.crossings.len(), b.crossings.len(), "{name}: track {t}");
        for (x, y) in a.crossings.iter().zip(&b.crossings) {
            assert_eq!(
                (x.kind, x.partner),
                (y.kind, y.partner),
                "{name}: track {t}"
            );
            assert!(close(x.value, y.value, 1e-3), "{name}: {x:?} vs {y:?}");
            let (wx, wy) = (x.wave.unwrap(), y.wave.unwrap());
            assert_eq!(
                wx.nodal_diameters, wy.nodal_diameters,
                "{name}: {x:?} vs {y:?}"
            );
            crossings += 1;
        }
        assert_eq!(a.onsets.len(), b.onsets.len());
        for (x, y) in a.onsets.iter().zip(&b.onsets) {
            assert!(close(*x, *y, 1e-3), "{name}: track {t}: {x} vs {y}");
        }
    }
    // The same coalescences.
    assert_eq!(fast.coalescences.len(), every.coalescences.len(), "{name}");
    for (x, y) in fast.coalescences.iter().zip(&every.coalescences) {
        assert_eq!((x.tracks, x.kind), (y.tracks, y.kind), "{name}");
        assert!(close(x.value, y.value, 1e-3), "{name}: {x:?} vs {y:?}");
        assert_eq!(
            x.wave.map(|w| w.nodal_diameters),
            y.wave.map(|w| w.nodal_diameters),
            "{name}"
        );
    }
    // Every wave the fast sweep reports equals the vectors-everywhere wave there.
    let mut waves = 0;
    for (t, a) in fast.tracks.iter().enumerate() {
        for w in &a.samples {
            let j = every.index_of(fast.values[w.index]);
            let (x, y) = (w.wave.unwrap(), every.tracks[t].waves[j].unwrap());
            assert_eq!(
                x.nodal_diameters, y.nodal_diameters,
                "{name}: track {t} at mu = {}",
                fast.values[w.index]
            );
            if !degenerate(&fast, t, w.index) {
                assert!(
                    (x.direction - y.direction).abs() < 1e-6,
                    "{name}: track {t} at mu = {}: D {} vs {}",
                    fast.values[w.index],
                    x.direction,
                    y.direction
                );
            }
            waves += 1;
        }
    }
    println!(
        "{name}: {crossings} crossings, {} coalescences, {waves} waves; vector solves {} (fast) vs {}",
        fast.coalescences.len(),
        fast.vector_solves,
        every.vector_solves
    );
    assert!(waves >= 2 * fast.tracks.len(), "{name}");
}

fn runtime(spec: &Spec) -> RuntimeModel {
    RuntimeModel::new(spec).unwrap()
}

#[test]
fn built_in_brakes_and_the_example_spec() {
    compare("calibrated", &runtime(&brakes::calibrated()));
    compare("appendix-b", &runtime(&brakes::appendix_b()));
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/heavy_vehicle.toml"
    ))
    .unwrap();
    let spec: Spec = toml::from_str(&text).unwrap();
    compare("examples/heavy_vehicle.toml", &runtime(&spec));
}

#[test]
fn declared_variants_on_the_generated_road() {
    compare(
        "HeavyVehicleAirDisc",
        &specs::HeavyVehicleAirDisc::default(),
    );
    compare(
        "HeavyVehicleAirDiscAppendixB",
        &specs::HeavyVehicleAirDiscAppendixB::default(),
    );
    compare(
        "HeavyVehicleAirDiscReduced",
        &specs::HeavyVehicleAirDiscReduced::default(),
    );
    compare("AbutmentOtherEnd", &specs::AbutmentOtherEnd::default());
    compare("OffsetPads", &specs::OffsetPads::default());
    compare("ShortPads", &specs::ShortPads::default());
    compare("SimpleBeam", &specs::SimpleBeam::default());
    compare("SinglePadRig", &specs::SinglePadRig::default());
}
