//! Sweep and tracking on the calibrated brake: Fig. 6, identity along the locus, step
//! independence, parallel = serial.

use model_core::modes::classify::frequency_hz;
use model_core::studies::{sweep, CoalescenceKind, Sweep, SweepOptions};
use model_core::{brakes, RuntimeModel};

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

fn grid(step: f64, end: f64) -> Vec<f64> {
    let n = (end / step).round() as usize;
    (0..=n).map(|i| i as f64 * step).collect()
}

fn locus(step: f64, options: SweepOptions) -> Sweep {
    sweep(&brake(), "mu", &grid(step, 0.7), &options).unwrap()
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
        "mu",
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
        .install(|| sweep(&brake(), "mu", &values, &SweepOptions::default()))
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
    assert!(sweep(&brake(), "nope", &[0.0, 0.1], &SweepOptions::default()).is_err());
    assert!(sweep(&brake(), "mu", &[0.1, 0.0, 0.2], &SweepOptions::default()).is_err());
    assert!(sweep(&brake(), "mu", &[], &SweepOptions::default()).is_err());
}
