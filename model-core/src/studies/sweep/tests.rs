//! Unit tests of the sweep's tracking, refinement and rule checks.

use super::refinement::*;
use super::tracking::*;
use super::*;

/// A sweep of `mu` on the 66-dof brake runs the rule check once per grid value: not again
/// at the grid points, the refinement points, the event trials or the wave samples (all
/// inside the checked range). Serial, so every check runs on this thread (the counter is
/// per thread: tests running beside this one do not add to it).
#[test]
fn a_sweep_checks_each_value_once() {
    use crate::coefficient::validations;
    let brake = crate::RuntimeModel::new(&crate::brakes::calibrated()).unwrap();
    assert_eq!(brake.ndof(), 66);
    let mu = brake.slot("mu").unwrap();
    let values: Vec<f64> = (0..=35).map(|i| i as f64 * 0.01).collect();
    let options = SweepOptions {
        parallel: false,
        ..SweepOptions::default()
    };
    let before = validations();
    let locus = sweep(&brake, mu, &values, &options).unwrap();
    assert_eq!(validations() - before, values.len());
    // Points beyond the grid were set too (events refined, waves sampled), unchecked.
    assert!(!locus.coalescences.is_empty() && locus.vector_solves > 0);
    // A value the rule refuses is reported before any solve, naming it.
    let e = sweep(&brake, mu, &[-0.1, 0.2], &options).unwrap_err();
    assert!(e.to_string().contains("got -0.1"), "{e}");
}

/// Lists of eigenvalue-like numbers with exact ties, near ties (a few ulp apart) and NaN,
/// from a fixed linear congruential sequence.
fn lists() -> Vec<Vec<Complex64>> {
    let mut x: u64 = 12345;
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = Vec::new();
    for case in 0..400 {
        let n = 1 + case % 12;
        let mut s: Vec<Complex64> = (0..n)
            .map(|_| Complex64::new(next() - 0.5, 1e4 * next()))
            .collect();
        match case % 5 {
            1 if n > 1 => s[1] = s[0],
            2 if n > 1 => s[1] = Complex64::new(s[0].re, s[0].im * (1.0 + 2e-16)),
            3 if n > 2 => s[2] = Complex64::new(f64::NAN, 1.0),
            _ => {}
        }
        out.push(s);
    }
    out
}

#[test]
fn assign_is_nearest_assignment() {
    let all = lists();
    for (a, b) in all.iter().zip(all.iter().skip(1)) {
        for (ours, theirs) in [(a, b), (b, a), (a, a)] {
            assert_eq!(
                assign(ours, theirs),
                nearest_assignment(ours, theirs),
                "{ours:?} to {theirs:?}"
            );
        }
        // Predictions a little off their targets: the fast road.
        let moved: Vec<Complex64> = a.iter().map(|z| z * 1.000001).collect();
        assert_eq!(assign(&moved, a), nearest_assignment(&moved, a));
    }
}

#[test]
fn nearest_two_is_the_scan_by_distance() {
    let scan = |p: &Complex64, s: &[Complex64]| {
        let (mut i1, mut d1, mut d2) = (usize::MAX, f64::INFINITY, f64::INFINITY);
        for (i, z) in s.iter().enumerate() {
            let d = (z - p).norm();
            if d < d1 {
                (d2, d1, i1) = (d1, d, i);
            } else if d < d2 {
                d2 = d;
            }
        }
        (i1, d1, d2)
    };
    let all = lists();
    for (a, b) in all.iter().zip(all.iter().skip(1)) {
        for p in a.iter().chain(b) {
            let (i, d1, d2) = nearest_two(p, b);
            let (j, e1, e2) = scan(p, b);
            assert_eq!(i, j, "{p} in {b:?}");
            assert_eq!(d1.to_bits(), e1.to_bits(), "{p} in {b:?}");
            assert_eq!(d2.to_bits(), e2.to_bits(), "{p} in {b:?}");
        }
    }
}

#[test]
fn inverse_interpolation_finds_the_zero_of_a_cubic() {
    // v(f) cubic: the interpolant through four points is exact.
    let v = |f: f64| 0.3 + 0.01 * f + 0.002 * f * f - 0.0005 * f * f * f;
    let pts: Vec<(f64, f64)> = [-2.0, -0.5, 0.7, 1.9].iter().map(|&f| (v(f), f)).collect();
    assert!((inverse_zero(&pts) - 0.3).abs() < 1e-15);
    // Through the bracket ends and two more known points, the estimate and its error.
    let end = |(v, f): (f64, f64)| End {
        v,
        s: Vec::new(),
        f,
    };
    let (x, err) = estimate(&[pts[0], pts[3]], &end(pts[1]), &end(pts[2])).unwrap();
    assert!((x - 0.3).abs() < 1e-15 && err < 1e-3, "{x} {err}");
    // A point that breaks monotonicity is left out; the ends alone give the secant.
    let (x, err) = estimate(&[(0.29, 5.0)], &end(pts[1]), &end(pts[2])).unwrap();
    let secant = (pts[1].0 * pts[2].1 - pts[2].0 * pts[1].1) / (pts[2].1 - pts[1].1);
    assert_eq!((x, err), (secant, f64::INFINITY));
}
