//! Sweep and tracking on the calibrated brake: Fig. 6, identity along the locus, step
//! independence, parallel = serial, refined onsets, reported waves, progress.

use model_core::__private::modes::classify::frequency_hz;
use model_core::modes::complex_modes;
use model_core::studies::{sweep, CoalescenceKind, Control, Sweep, SweepOptions};
use model_core::{brakes, Model, RuntimeModel};
use num_complex::Complex64;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

mod common;
use common::set_named;

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

fn grid(step: f64, end: f64) -> Vec<f64> {
    let n = (end / step).round() as usize;
    (0..=n).map(|i| i as f64 * step).collect()
}

fn locus(step: f64, options: SweepOptions) -> Sweep {
    sweep(&brake(), slot(&brake(), "mu"), &grid(step, 0.7), &options).unwrap()
}

#[test]
fn fig6_pair_near_11300_hz_merges_between_015_and_030_then_grows() {
    let r = locus(0.01, SweepOptions::default());
    let t = r
        .track_near(0.35, 11_250.0, true)
        .expect("an unstable mode near 11.3 kHz");
    let merge = r
        .coalescences
        .iter()
        .find(|c| c.kind == CoalescenceKind::Merge && c.tracks.contains(&t))
        .expect("the mode starts by coalescence");
    println!(
        "merge at mu = {:.4}, {:.1} Hz, tracks {:?}",
        merge.value, merge.frequency_hz, merge.tracks
    );
    assert!(merge.value > 0.15 && merge.value < 0.30, "{merge:?}");
    assert!((merge.frequency_hz - 11_300.0).abs() < 200.0, "{merge:?}");
    assert_eq!(r.tracks[t].onset(), Some(merge.value));
    // Both partners sit at one frequency after the merge, one grows, the other decays.
    let [a, b] = merge.tracks;
    let i = r.index_of(0.3);
    let (sa, sb) = (r.tracks[a].s[i], r.tracks[b].s[i]);
    assert!((frequency_hz(sa) - frequency_hz(sb)).abs() < 1e-6 * frequency_hz(sa));
    assert!(sa.re > 0.0 && (sa.re + sb.re).abs() < 1e-6 * sa.norm());
    // The growing partner's growth rate rises with mu after the merge.
    let after: Vec<f64> = r
        .grid_indices()
        .into_iter()
        .filter(|&i| r.values[i] > merge.value && r.values[i] <= 0.5)
        .map(|i| r.tracks[a].s[i].re)
        .collect();
    println!("growth after merge: {after:.1?}");
    assert!(after.windows(2).all(|w| w[1] > w[0]), "{after:?}");
}

#[test]
fn unstable_6_and_8_nodal_diameter_modes_keep_their_count_from_0_to_07() {
    let r = locus(
        0.01,
        SweepOptions {
            vectors_everywhere: true,
            ..Default::default()
        },
    );
    for (hz, nd) in [(6_487.0, 6), (11_250.0, 8)] {
        let t = r.track_near(0.35, hz, true).unwrap();
        let counts: Vec<usize> = r.tracks[t]
            .waves
            .iter()
            .map(|w| w.unwrap().nodal_diameters)
            .collect();
        assert_eq!(counts.len(), r.values.len());
        assert!(counts.iter().all(|&k| k == nd), "{hz} Hz: {counts:?}");
        println!(
            "{hz} Hz track {t}: {nd} nd at all {} points, onset {:?}",
            counts.len(),
            r.tracks[t].onset()
        );
    }
    // The fast tracker (vectors only where needed) gives the same tracks.
    let fast = locus(0.01, SweepOptions::default());
    assert_same_tracks(&r, &fast, 1e-9);
}

/// Every track of `coarse` equals the same-numbered track of `fine` at the common values.
fn assert_same_tracks(coarse: &Sweep, fine: &Sweep, tol: f64) {
    assert_eq!(coarse.tracks.len(), fine.tracks.len());
    let mut compared = 0;
    for i in coarse.grid_indices() {
        let v = coarse.values[i];
        let j = fine.index_of(v);
        assert!((fine.values[j] - v).abs() < 1e-12);
        for (t, (c, f)) in coarse.tracks.iter().zip(&fine.tracks).enumerate() {
            let (a, b) = (c.s[i], f.s[j]);
            assert!(
                (a - b).norm() <= tol * a.norm(),
                "track {t} at mu = {v}: {a} vs {b}"
            );
            compared += 1;
        }
    }
    assert!(compared > 0);
}

#[test]
fn step_001_and_0002_give_the_same_tracks() {
    let coarse = locus(0.01, SweepOptions::default());
    let fine = locus(0.002, SweepOptions::default());
    assert_same_tracks(&coarse, &fine, 1e-9);
    assert_eq!(coarse.coalescences.len(), fine.coalescences.len());
    for (c, f) in coarse.coalescences.iter().zip(&fine.coalescences) {
        assert_eq!((c.tracks, c.kind), (f.tracks, f.kind));
        assert!((c.value - f.value).abs() < 2e-3, "{c:?} vs {f:?}");
    }
}

#[test]
fn parallel_and_serial_sweeps_are_bit_identical() {
    let values = grid(0.005, 0.7);
    let serial = sweep(
        &brake(),
        slot(&brake(), "mu"),
        &values,
        &SweepOptions {
            parallel: false,
            ..Default::default()
        },
    )
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let parallel = pool
        .install(|| {
            sweep(
                &brake(),
                slot(&brake(), "mu"),
                &values,
                &SweepOptions::default(),
            )
        })
        .unwrap();
    assert_eq!(serial, parallel);
    for (a, b) in serial.tracks.iter().zip(&parallel.tracks) {
        for (x, y) in a.s.iter().zip(&b.s) {
            assert_eq!(x.re.to_bits(), y.re.to_bits());
            assert_eq!(x.im.to_bits(), y.im.to_bits());
        }
    }
}

#[test]
fn bad_inputs_are_errors() {
    assert!(brake().slot("nope").is_err());
    assert!(sweep(
        &brake(),
        slot(&brake(), "mu"),
        &[0.1, 0.0, 0.2],
        &SweepOptions::default()
    )
    .is_err());
    assert!(sweep(
        &brake(),
        slot(&brake(), "mu"),
        &[],
        &SweepOptions::default()
    )
    .is_err());
}

/// `Re (s_a - s_b)^2` of the two modes nearest `s0` at `mu`, by the vector road
/// (`complex_modes`), which is independent of the sweep's eigenvalue-only solver: negative
/// while the pair is neutral at two frequencies, positive once it has merged into flutter.
fn pair_level(mu: f64, s0: Complex64) -> f64 {
    let mut b = brake();
    set_named(&mut b, "mu", mu).unwrap();
    let modes = complex_modes(&b).unwrap();
    let mut s: Vec<Complex64> = modes.modes.iter().map(|m| m.s).collect();
    s.sort_by(|a, b| (a - s0).norm().total_cmp(&(b - s0).norm()));
    (s[0] - s[1]).powu(2).re
}

#[test]
fn refined_merges_bracket_the_exceptional_point_to_1e_8() {
    let r = locus(0.01, SweepOptions::default());
    let mut checked = 0;
    for track in &r.tracks {
        for c in track.onset_crossings() {
            let (before, after) = (c.value * (1.0 - 1e-8), c.value * (1.0 + 1e-8));
            let (lb, la) = (pair_level(before, c.s), pair_level(after, c.s));
            println!(
                "onset at mu = {:.12}, {:.1} Hz, {:?}: Re (s_a - s_b)^2 {lb:.3e} before, {la:.3e} after",
                c.value, c.frequency_hz, c.wave
            );
            assert!(
                c.partner.is_some(),
                "every onset of the undamped brake is a merge"
            );
            assert!(lb < 0.0 && la > 0.0, "{c:?}: {lb} before, {la} after");
            checked += 1;
        }
    }
    assert!(checked >= 2, "the 6 and 8 nodal-diameter pairs at least");
}

#[test]
fn the_progress_callback_counts_every_solve_and_changes_nothing() {
    let count = Arc::new(AtomicUsize::new(0));
    let seen = count.clone();
    let options = SweepOptions {
        control: Control::new().with_progress(move |n| {
            seen.fetch_add(n, Ordering::Relaxed);
        }),
        ..Default::default()
    };
    let with = locus(0.01, options);
    let without = locus(0.01, SweepOptions::default());
    assert_eq!(with.tracks, without.tracks);
    assert_eq!(with.coalescences, without.coalescences);
    let solves = count.load(Ordering::Relaxed);
    // Every value once, plus the event refinements and the vector solves.
    assert!(
        solves >= with.values.len() + with.vector_solves,
        "{solves} ticks for {} values and {} vector solves",
        with.values.len(),
        with.vector_solves
    );
}

#[test]
fn waves_are_reported_at_onsets_peaks_and_ends_without_vectors_everywhere() {
    let r = locus(0.01, SweepOptions::default());
    assert!(
        r.vector_solves < r.values.len() / 3,
        "{} vector solves",
        r.vector_solves
    );
    let last = r.values.len() - 1;
    let unstable = r.unstable_tracks();
    for (k, t) in r.tracks.iter().enumerate() {
        assert!(t.waves.is_empty());
        let idx: Vec<usize> = t.samples.iter().map(|w| w.index).collect();
        assert!(idx.windows(2).all(|w| w[0] < w[1]), "{idx:?}");
        assert!(idx.contains(&0) && idx.contains(&last), "{idx:?}");
        if unstable.contains(&k) {
            assert!(idx.contains(&t.peak()));
            assert!(t.wave_at(t.peak()).is_some());
        }
    }
    for (hz, nd) in [(6_487.0, 6), (11_250.0, 8)] {
        let t = r.track_near(0.35, hz, true).unwrap();
        let onset = r.tracks[t].onset_crossings().next().unwrap();
        assert_eq!(onset.wave.unwrap().nodal_diameters, nd);
        assert_eq!(
            r.tracks[t]
                .wave_at(r.tracks[t].peak())
                .unwrap()
                .nodal_diameters,
            nd
        );
    }
}

#[test]
fn bad_options_are_errors() {
    let bad = [
        SweepOptions {
            max_refine: 1000,
            ..Default::default()
        },
        SweepOptions {
            eigen_margin: f64::NAN,
            ..Default::default()
        },
        SweepOptions {
            event_tolerance: 0.0,
            ..Default::default()
        },
    ];
    for options in bad {
        assert!(
            sweep(&brake(), slot(&brake(), "mu"), &[0.0, 0.1], &options).is_err(),
            "{options:?}"
        );
    }
}
