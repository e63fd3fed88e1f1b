//! The fast sweep (eigenvalues at every point, vectors only where tracking is ambiguous, waves
//! only where reported, events refined by interpolation) reports the same tracks, onsets,
//! coalescences and waves as a sweep with vectors at every point, and the same event values as
//! plain bisection, on the built-in brakes, the example spec and every declared variant of the
//! `specs` crate (generated road).

use model_core::studies::{sweep, Control, EventSearch, Sweep, SweepOptions};
use model_core::{brakes, Model, RuntimeModel, Spec};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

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

/// Equal to `tol` relative (with `scale` as the smallest magnitude, as the sweep's tolerance).
fn within(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(scale)
}

/// Equal to 1e-9 relative: both sweeps refine their events to 1e-9 and bracket the same zero.
fn close(a: f64, b: f64, scale: f64) -> bool {
    within(a, b, scale, 2e-9)
}

fn compare<M: Model + Clone>(name: &str, model: &M) {
    let values = mus();
    let fast = sweep(model, slot(model, "mu"), &values, &SweepOptions::default()).unwrap();
    let every = sweep(
        model,
        slot(model, "mu"),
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
            assert!(
                (x.s - y.s).norm() <= 1e-6 * x.s.norm(),
                "{name}: {x:?} vs {y:?}"
            );
            let (wx, wy) = (x.wave.unwrap(), y.wave.unwrap());
            assert_eq!(
                wx.nodal_diameters, wy.nodal_diameters,
                "{name}: {x:?} vs {y:?}"
            );
            // (at a coalescence the pair shares one vector: its direction is a convention)
            if x.partner.is_none() {
                assert!(
                    (wx.direction - wy.direction).abs() < 1e-6,
                    "{name}: {x:?} vs {y:?}"
                );
            }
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
    // Every wave the fast sweep reports equals the vectors-everywhere wave there, at the same
    // values.
    let mut waves = 0;
    for (t, a) in fast.tracks.iter().enumerate() {
        let at = |r: &Sweep, t: usize| -> Vec<f64> {
            r.tracks[t]
                .samples
                .iter()
                .map(|w| r.values[w.index])
                .collect()
        };
        assert_eq!(at(&fast, t), at(&every, t), "{name}: track {t}");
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
    compare(
        "HeavyVehicleAirDiscDamped",
        &specs::HeavyVehicleAirDiscDamped::default(),
    );
}

/// The events of the default sweep against plain bisection to 1e-12 (the independent road):
/// equal to 1e-9 relative; returns the number of events and of solves spent refining them.
fn against_bisection<M: Model + Clone>(name: &str, model: &M, values: &[f64]) -> (usize, usize) {
    let count = Arc::new(AtomicUsize::new(0));
    let seen = count.clone();
    let fast = sweep(
        model,
        slot(model, "mu"),
        values,
        &SweepOptions {
            control: Control::new().with_progress(move |n| {
                seen.fetch_add(n, Ordering::Relaxed);
            }),
            ..Default::default()
        },
    )
    .unwrap();
    let bisected = sweep(
        model,
        slot(model, "mu"),
        values,
        &SweepOptions {
            event_search: EventSearch::Bisection,
            event_tolerance: 1e-12,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(fast.tracks.len(), bisected.tracks.len(), "{name}");
    let scale = 1e-3 * (values[values.len() - 1] - values[0]).abs();
    let mut events = 0;
    for (t, (a, b)) in fast.tracks.iter().zip(&bisected.tracks).enumerate() {
        assert_eq!(a.crossings.len(), b.crossings.len(), "{name}: track {t}");
        for (x, y) in a.crossings.iter().zip(&b.crossings) {
            assert_eq!(
                (x.kind, x.partner, x.step),
                (y.kind, y.partner, y.step),
                "{name}"
            );
            assert!(
                within(x.value, y.value, scale, 1e-9),
                "{name}: track {t}: {} (interpolation) vs {} (bisection)",
                x.value,
                y.value
            );
            assert_eq!(
                x.wave.map(|w| w.nodal_diameters),
                y.wave.map(|w| w.nodal_diameters),
                "{name}"
            );
            events += 1;
        }
    }
    assert_eq!(
        fast.coalescences.len(),
        bisected.coalescences.len(),
        "{name}"
    );
    for (x, y) in fast.coalescences.iter().zip(&bisected.coalescences) {
        assert_eq!((x.tracks, x.kind), (y.tracks, y.kind), "{name}");
        assert!(
            within(x.value, y.value, scale, 1e-9),
            "{name}: {x:?} vs {y:?}"
        );
    }
    // Every solve is a value of the sweep, a vector solve or an event trial.
    let trials = count.load(Ordering::Relaxed) - fast.values.len() - fast.vector_solves;
    println!(
        "{name}: {events} events, {trials} trial solves ({:.1} an event)",
        trials as f64 / events.max(1) as f64
    );
    (events, trials)
}

#[test]
fn refined_events_equal_bisection_to_1e_9() {
    let fine: Vec<f64> = (0..=700).map(|i| i as f64 * 0.001).collect();
    let (events, trials) = against_bisection(
        "calibrated, 701 values",
        &runtime(&brakes::calibrated()),
        &fine,
    );
    assert!(events >= 8);
    // Interpolation from the grid closes most brackets with two solves (bisection: about 30).
    assert!(trials <= 4 * events, "{trials} solves for {events} events");
    against_bisection("calibrated", &runtime(&brakes::calibrated()), &mus());
    against_bisection("appendix-b", &runtime(&brakes::appendix_b()), &mus());
    against_bisection(
        "HeavyVehicleAirDiscReduced",
        &specs::HeavyVehicleAirDiscReduced::default(),
        &mus(),
    );
    against_bisection(
        "AbutmentOtherEnd",
        &specs::AbutmentOtherEnd::default(),
        &mus(),
    );
    against_bisection("OffsetPads", &specs::OffsetPads::default(), &mus());
    against_bisection("ShortPads", &specs::ShortPads::default(), &mus());
    against_bisection("SimpleBeam", &specs::SimpleBeam::default(), &mus());
    against_bisection("SinglePadRig", &specs::SinglePadRig::default(), &mus());
    against_bisection(
        "HeavyVehicleAirDiscDamped",
        &specs::HeavyVehicleAirDiscDamped::default(),
        &mus(),
    );
}
