//! Tests of the sparse roads against the dense solve of the same small model, and their errors.

use super::certify::Class;
use super::exact::{exact, Band, ExactOptions};
use super::lanczos::{real_modes, ModeWant, DEFAULT_SHIFT};
use super::pod::{pod_basis, DEFAULT_DROP};
use super::project::{certified_modes, reduce, SparseModel, SparsePart};
use super::sparse::{from_dense, symmetric_part, to_dense};
use super::{Qep, ReductionError};
use crate::model::DampingParts;
use crate::modes::{damped_eigenvalues, eigenvalues, nearest_assignment};
use faer::c64;
use nalgebra::DMatrix;

mod brake66;
mod devx6;

/// Deterministic uniform numbers in `[-0.5, 0.5)` (SplitMix64).
pub(super) struct Rand(u64);

impl Rand {
    pub(super) fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// A banded FE-like model of `n` dofs: SPD mass and stiffness (a spring chain plus a random
/// banded SPD part), light Rayleigh damping plus a skew gyroscopic part, and a coefficient part
/// `mu` with a non-symmetric (circulatory) stiffness and a damping on a few "contact" dofs.
fn small_model(n: usize, mu: f64) -> SparseModel {
    let mut r = Rand(7);
    let band = |r: &mut Rand, w: usize, diag: f64| {
        let mut b = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i..(i + w).min(n) {
                b[(i, j)] = r.next();
            }
            b[(i, i)] += diag;
        }
        b.transpose() * b
    };
    let m = band(&mut r, 3, 1.0) * 1e-3;
    let mut k = band(&mut r, 4, 1.0) * 1e4;
    for i in 0..n {
        k[(i, i)] += 2e5;
        if i + 1 < n {
            k[(i, i + 1)] -= 1e5;
            k[(i + 1, i)] -= 1e5;
        }
    }
    let mut g = DMatrix::zeros(n, n);
    let mut kr = DMatrix::zeros(n, n);
    let mut cr = DMatrix::zeros(n, n);
    for i in 0..n.saturating_sub(2) {
        let v = 0.02 * r.next();
        g[(i, i + 2)] = v;
        g[(i + 2, i)] = -v;
    }
    // The contact: dofs 10..20 couple tangentially to their neighbours (follower force).
    for i in 10..20.min(n - 1) {
        kr[(i, i + 1)] = 2e5 * (1.0 + r.next());
        kr[(i + 1, i)] = -2e5 * (1.0 + r.next());
        cr[(i, i)] = 0.05;
    }
    let c = &m * 0.5 + &k * 1e-7 + g;
    SparseModel {
        mass: from_dense(&m),
        stiffness: from_dense(&k),
        damping: Some(from_dense(&c)),
        parts: vec![SparsePart {
            coefficient: "mu".into(),
            value: mu,
            stiffness: Some(from_dense(&kr)),
            damping: Some(from_dense(&cr)),
        }],
    }
}

/// The dense solve of the full model: `n` eigenvalues, `Im s >= 0`.
fn dense_eigenvalues(q: &Qep) -> Vec<c64> {
    let (m, k) = (to_dense(&q.mass), to_dense(&q.stiffness));
    let n = m.nrows();
    let d = DampingParts {
        c: q.damping.as_ref().map_or(DMatrix::zeros(n, n), to_dense),
        k_imag: DMatrix::zeros(n, n),
    };
    damped_eigenvalues(&m, &k, &d).expect("dense solve")
}

/// A band enclosing every eigenvalue of `s`, with a margin.
pub(super) fn enclosing_band(s: &[c64]) -> Band {
    let top = s.iter().map(|s| s.im).fold(0.0, f64::max) / (2.0 * std::f64::consts::PI);
    let (gmin, gmax) = s
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), s| (a.min(s.re), b.max(s.re)));
    Band {
        fmin_hz: 0.0,
        fmax_hz: 1.05 * top,
        growth_min: 1.5 * gmin - 1.0,
        growth_max: 1.5 * gmax + 1.0,
    }
}

/// Largest `|a_i - b_j| / |b_j|` over the nearest pairing of `b` into `a`.
pub(super) fn worst_relative(a: &[c64], b: &[c64]) -> f64 {
    let pair = nearest_assignment(b, a);
    b.iter()
        .zip(&pair)
        .map(|(x, &j)| {
            if j < a.len() {
                (a[j] - x).norm() / x.norm()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn lanczos_real_modes_equal_the_dense_undamped_solve() {
    let sm = small_model(90, 0.3);
    let k_ref = symmetric_part(&sm.stiffness);
    let dense = eigenvalues(&to_dense(&sm.mass), &to_dense(&k_ref)).unwrap();
    let modes = real_modes(&k_ref, &sm.mass, ModeWant::Count(25), DEFAULT_SHIFT).unwrap();
    assert_eq!(modes.omega2.len(), 25);
    for (i, w2) in modes.omega2.iter().enumerate() {
        let w = dense[i].im;
        assert!(
            (w2.sqrt() - w).abs() <= 1e-10 * w,
            "mode {i}: {} vs {w}",
            w2.sqrt()
        );
    }
    // Q^T M Q = I and Q^T K Q = diag(w^2).
    let q = &modes.basis;
    let qm = super::project::project(q, &sm.mass);
    let qk = super::project::project(q, &k_ref);
    for i in 0..25 {
        for j in 0..25 {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!(
                (qm[(i, j)] - id).abs() < 1e-10,
                "QtMQ ({i},{j}) = {}",
                qm[(i, j)]
            );
            let kd = if i == j { modes.omega2[i] } else { 0.0 };
            assert!(
                (qk[(i, j)] - kd).abs() < 1e-9 * modes.omega2[24],
                "QtKQ ({i},{j})"
            );
        }
    }
}

#[test]
fn lanczos_cutoff_takes_every_mode_below_it() {
    let sm = small_model(90, 0.0);
    let dense = eigenvalues(&to_dense(&sm.mass), &to_dense(&sm.stiffness)).unwrap();
    let hz = 0.5 * (dense[11].im + dense[12].im) / (2.0 * std::f64::consts::PI);
    let want = ModeWant::Cutoff { hz, max_count: 60 };
    let modes = real_modes(&sm.stiffness, &sm.mass, want, DEFAULT_SHIFT).unwrap();
    assert_eq!(modes.omega2.len(), 12);
    let few = ModeWant::Cutoff { hz, max_count: 5 };
    let e = real_modes(&sm.stiffness, &sm.mass, few, DEFAULT_SHIFT).unwrap_err();
    assert!(matches!(e, ReductionError::Input(_)), "{e}");
}

#[test]
fn modal_with_all_modes_equals_the_dense_solve() {
    let n = 70;
    let sm = small_model(n, 0.3);
    let k_ref = symmetric_part(&sm.stiffness);
    let modes = real_modes(&k_ref, &sm.mass, ModeWant::Count(n), DEFAULT_SHIFT).unwrap();
    let reduced = reduce("small", &sm, &modes.basis).unwrap();
    let full = sm.qep();
    let cm = certified_modes(&reduced, &modes.basis, &full, |_| true).unwrap();
    let s: Vec<c64> = cm.iter().map(|m| m.s).collect();
    let dense = dense_eigenvalues(&full);
    assert_eq!(s.len(), n);
    let err = worst_relative(&s, &dense);
    assert!(err <= 1e-9, "modal (all modes) vs dense: {err:e}");
    for m in &cm {
        assert!(m.certificate.backward_error <= 1e-10, "{:?}", m.certificate);
        assert!(
            m.certificate.bound <= 1e-6 * m.s.norm(),
            "{:?}",
            m.certificate
        );
    }
    // Friction makes some modes squeal; they are certified so, as many as the dense solve has.
    let unstable = cm
        .iter()
        .filter(|m| m.certificate.class == Class::Unstable)
        .count();
    let dense_unstable = dense.iter().filter(|s| s.re > 1e-3).count();
    assert!(
        dense_unstable > 0,
        "max growth {}",
        dense.iter().map(|s| s.re).fold(f64::MIN, f64::max)
    );
    assert_eq!(unstable, dense_unstable);
}

#[test]
fn exact_equals_the_dense_solve_and_covers_the_band() {
    let sm = small_model(60, 0.3);
    let full = sm.qep();
    let dense = dense_eigenvalues(&full);
    let band = enclosing_band(&dense);
    let opts = ExactOptions {
        per_shift: 16,
        ..Default::default()
    };
    let r = exact(&full, band, opts).unwrap();
    assert!(
        r.gaps.is_empty(),
        "gaps {:?} (shifts {:?})",
        r.gaps,
        r.shifts
    );
    assert!(r.rejected.is_empty(), "rejected {:?}", r.rejected);
    let s: Vec<c64> = r.modes.iter().map(|m| m.s).collect();
    assert_eq!(s.len(), dense.len(), "found {s:?}");
    let err = worst_relative(&s, &dense);
    assert!(err <= 1e-9, "exact vs dense: {err:e}");
    for m in &r.modes {
        assert!(m.certificate.backward_error <= 1e-10);
        assert!(
            m.certificate.bound.is_finite(),
            "no left vector for {}",
            m.s
        );
    }
}

#[test]
fn exact_reports_the_gap_it_cannot_reach() {
    let sm = small_model(60, 0.3);
    let full = sm.qep();
    let band = Band {
        fmin_hz: 0.0,
        fmax_hz: 1e6,
        growth_min: -50.0,
        growth_max: 50.0,
    };
    let opts = ExactOptions {
        per_shift: 4,
        max_shifts: 2,
        ..Default::default()
    };
    let r = exact(&full, band, opts).unwrap();
    assert!(!r.gaps.is_empty());
    assert!(r.gaps.last().unwrap().1 == 1e6, "{:?}", r.gaps);
}

#[test]
fn pod_of_full_snapshots_equals_the_dense_solve_at_another_value() {
    let n = 50;
    let mut snaps = Vec::new();
    for mu in [0.1, 0.5] {
        let full = small_model(n, mu).qep();
        let band = enclosing_band(&dense_eigenvalues(&full));
        let r = exact(
            &full,
            band,
            ExactOptions {
                per_shift: 16,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(r.modes.len(), n);
        snaps.extend(r.modes.into_iter().map(|m| m.vector));
    }
    let (q, sv) = pod_basis(&snaps, n, DEFAULT_DROP).unwrap();
    assert_eq!(q.ncols(), n, "singular values {sv:?}");
    let sm = small_model(n, 0.3);
    let reduced = reduce("pod", &sm, &q).unwrap();
    let full = sm.qep();
    let s: Vec<c64> = certified_modes(&reduced, &q, &full, |_| true)
        .unwrap()
        .iter()
        .map(|m| m.s)
        .collect();
    let err = worst_relative(&s, &dense_eigenvalues(&full));
    assert!(err <= 1e-9, "POD (full rank) vs dense: {err:e}");
}

#[test]
fn a_truncated_basis_is_certified_worse_than_a_full_one() {
    let n = 70;
    let sm = small_model(n, 0.3);
    let k_ref = symmetric_part(&sm.stiffness);
    let modes = real_modes(&k_ref, &sm.mass, ModeWant::Count(20), DEFAULT_SHIFT).unwrap();
    let reduced = reduce("small", &sm, &modes.basis).unwrap();
    let cm = certified_modes(&reduced, &modes.basis, &sm.qep(), |_| true).unwrap();
    let worst = cm
        .iter()
        .map(|m| m.certificate.backward_error)
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-8,
        "a 20-mode basis of 70 dofs is not exact: {worst:e}"
    );
}

#[test]
fn a_mass_that_is_not_positive_definite_is_an_error() {
    let sm = small_model(30, 0.3);
    let mut m = to_dense(&sm.mass);
    m[(5, 5)] = -1.0;
    let e = real_modes(
        &sm.stiffness,
        &from_dense(&m),
        ModeWant::Count(4),
        DEFAULT_SHIFT,
    );
    assert!(
        matches!(e, Err(ReductionError::NotDefinite(ref s)) if s.contains("mass")),
        "{e:?}"
    );
}

#[test]
fn an_indefinite_reference_stiffness_is_an_error() {
    let sm = small_model(30, 0.3);
    let mut k = to_dense(&sm.stiffness);
    k[(3, 3)] = -1e9;
    let e = real_modes(&from_dense(&k), &sm.mass, ModeWant::Count(4), DEFAULT_SHIFT).unwrap_err();
    assert!(
        matches!(e, ReductionError::NotDefinite(ref s) if s.contains("K_ref")),
        "{e}"
    );
}

#[test]
fn a_singular_dynamic_stiffness_is_an_error_not_a_panic() {
    // Dof 4 has no mass, damping or stiffness: P(tau) is singular at every shift.
    let sm = small_model(20, 0.0);
    let cut = |a: &super::Sparse| {
        let mut d = to_dense(a);
        d.row_mut(4).fill(0.0);
        d.column_mut(4).fill(0.0);
        from_dense(&d)
    };
    let q = Qep {
        mass: cut(&sm.mass),
        damping: None,
        stiffness: cut(&sm.stiffness),
    };
    let band = Band {
        fmin_hz: 0.0,
        fmax_hz: 100.0,
        growth_min: -1.0,
        growth_max: 1.0,
    };
    let e = exact(&q, band, ExactOptions::default()).unwrap_err();
    assert!(matches!(e, ReductionError::SingularShift(_)), "{e}");
}

#[test]
fn bad_band_and_sizes_are_errors() {
    let q = small_model(20, 0.0).qep();
    let band = Band {
        fmin_hz: 10.0,
        fmax_hz: 5.0,
        growth_min: -1.0,
        growth_max: 1.0,
    };
    assert!(matches!(
        exact(&q, band, ExactOptions::default()),
        Err(ReductionError::Input(_))
    ));
    let sm = small_model(20, 0.0);
    let e = real_modes(&sm.stiffness, &sm.mass, ModeWant::Count(21), DEFAULT_SHIFT);
    assert!(matches!(e, Err(ReductionError::Input(_))));
    let big = small_model(21, 0.0);
    let e = real_modes(&big.stiffness, &sm.mass, ModeWant::Count(3), DEFAULT_SHIFT);
    assert!(matches!(e, Err(ReductionError::Input(ref s)) if s.contains("reference stiffness")));
}

#[test]
fn classes_follow_the_certified_interval() {
    let s = |re: f64| c64::new(re, 1000.0);
    assert_eq!(Class::of(s(5.0), 1.0), Class::Unstable);
    assert_eq!(Class::of(s(-5.0), 1.0), Class::Stable);
    assert_eq!(Class::of(s(1e-6), 1e-5), Class::Neutral);
    assert_eq!(Class::of(s(-1e-6), 1e-5), Class::Neutral);
    assert_eq!(Class::of(s(0.5), 1.0), Class::Unresolved);
    assert_eq!(Class::of(s(-0.5), 1.0), Class::Unresolved);
    assert_eq!(Class::of(s(-5.0), f64::NAN), Class::Unresolved);
    assert_eq!(Class::of(s(-5.0), f64::INFINITY), Class::Unresolved);
}

#[test]
fn matrix_market_storage_is_expanded_and_bad_lines_are_named() {
    let dir = std::env::temp_dir().join(format!("squeal-market-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let skew = write(
        "skew.mtx",
        "%%MatrixMarket matrix coordinate real skew-symmetric\n% c\n3 3 2\n2 1 1.5\n3 2 -2\n",
    );
    let a = to_dense(&super::market::read_matrix_market(&skew).unwrap());
    assert_eq!(a[(1, 0)], 1.5);
    assert_eq!(a[(0, 1)], -1.5);
    assert_eq!(a[(1, 2)], 2.0);
    assert_eq!(a[(0, 0)], 0.0);
    let sym = write(
        "sym.mtx",
        "%%MatrixMarket matrix coordinate integer symmetric\n2 2 2\n1 1 4\n2 1 1\n",
    );
    let a = to_dense(&super::market::read_matrix_market(&sym).unwrap());
    assert_eq!((a[(0, 1)], a[(1, 0)], a[(0, 0)]), (1.0, 1.0, 4.0));
    let bad = write(
        "bad.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 4\n3 1 1\n",
    );
    let e = super::market::read_matrix_market(&bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.mtx, line 4") && e.contains("(3, 1)"), "{e}");
    let short = write(
        "short.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 4\n",
    );
    let e = super::market::read_matrix_market(&short)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("short.mtx") && e.contains('3') && e.contains('1'),
        "{e}"
    );
    let arr = write(
        "arr.mtx",
        "%%MatrixMarket matrix array real general\n1 1\n4\n",
    );
    // Dense `array` files read too (the manifests' reader takes both layouts).
    let a = to_dense(&super::market::read_matrix_market(&arr).unwrap());
    assert_eq!(a[(0, 0)], 4.0);
    std::fs::remove_dir_all(&dir).ok();
}
