//! DEVX6 (Graebner et al. 2016, model M0; 4,669 dofs) at disc speed `omega = 4 pi`: the exact
//! road's certificates and coverage, and the modal and POD roads against it. The matrices are
//! test data outside the product: `../shared/fe/devx6` from the workspace root, or the folder
//! in `SQUEAL_DEVX6_DIR`; without them each test says so on stderr and passes.

use super::super::certify::Class;
use super::super::exact::{exact, Band, ExactOptions, ExactResult};
use super::super::lanczos::{real_modes, ModeWant, DEFAULT_SHIFT};
use super::super::market::read_matrix_market;
use super::super::pod::{pod_basis, DEFAULT_DROP};
use super::super::project::{certified_modes, reduce, SparseModel, SparsePart};
use super::super::sparse::combine;
use super::super::{Qep, Sparse};
use faer::c64;
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

/// The eight DEVX6 matrices.
pub(crate) struct Devx6 {
    m: Sparse,
    d1: Sparse,
    dg: Sparse,
    dr: Sparse,
    d4: Sparse,
    k1: Sparse,
    kr: Sparse,
    kgeo: Sparse,
}

fn folder() -> PathBuf {
    std::env::var_os("SQUEAL_DEVX6_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/fe/devx6"))
}

fn read(name: &str) -> Sparse {
    read_matrix_market(&folder().join(name)).unwrap()
}

/// The matrices, or `None` (with a note on stderr) when the folder is absent.
pub(crate) fn load(test: &str) -> Option<Devx6> {
    if !folder().join("M1.mtx").exists() {
        eprintln!(
            "SKIP: {test}: DEVX6 matrices not found at {}",
            folder().display()
        );
        return None;
    }
    Some(Devx6 {
        m: read("M1.mtx"),
        d1: read("D1.mtx"),
        dg: read("DG.mtx"),
        dr: read("DR.mtx"),
        d4: read("D4.mtx"),
        k1: read("K1.mtx"),
        kr: read("KR.mtx"),
        kgeo: read("KGeo.mtx"),
    })
}

impl Devx6 {
    /// `C = D1 + W DG + (1/W - 1) DR + D4 / (2 pi 1600)`, `K = K1 + KR + (W^2 - 1) KGeo`.
    pub(crate) fn qep(&self, w: f64) -> Qep {
        let n = self.m.nrows();
        Qep {
            mass: self.m.clone(),
            damping: Some(combine(
                n,
                &[
                    (1.0, &self.d1),
                    (w, &self.dg),
                    (1.0 / w - 1.0, &self.dr),
                    (1.0 / (2.0 * PI * 1600.0), &self.d4),
                ],
            )),
            stiffness: combine(
                n,
                &[(1.0, &self.k1), (1.0, &self.kr), (w * w - 1.0, &self.kgeo)],
            ),
        }
    }

    /// The symmetric stiffness without friction, `K1 + (W^2 - 1) KGeo` (the paper's `K_ref`).
    pub(crate) fn k_ref(&self, w: f64) -> Sparse {
        combine(
            self.m.nrows(),
            &[(1.0, &self.k1), (w * w - 1.0, &self.kgeo)],
        )
    }

    /// The affine model: `D1 + D4 / (2 pi 1600)` and `K1 + KR` constant, and one part per
    /// `omega` factor ([`factors`]), at `omega = 1`.
    pub(crate) fn affine(&self) -> SparseModel {
        let n = self.m.nrows();
        let part = |(name, v): (&str, f64), k: Option<&Sparse>, c: Option<&Sparse>| SparsePart {
            coefficient: name.into(),
            value: v,
            stiffness: k.cloned(),
            damping: c.cloned(),
        };
        let [f_dg, f_dr, f_kg] = factors(1.0);
        SparseModel {
            mass: self.m.clone(),
            stiffness: combine(n, &[(1.0, &self.k1), (1.0, &self.kr)]),
            damping: Some(combine(
                n,
                &[(1.0, &self.d1), (1.0 / (2.0 * PI * 1600.0), &self.d4)],
            )),
            parts: vec![
                part(f_dg, None, Some(&self.dg)),
                part(f_dr, None, Some(&self.dr)),
                part(f_kg, Some(&self.kgeo), None),
            ],
        }
    }

    /// The model at `W` as one affine [`SparseModel`] (every factor evaluated).
    pub(crate) fn model(&self, w: f64) -> SparseModel {
        let q = self.qep(w);
        SparseModel {
            mass: q.mass,
            stiffness: q.stiffness,
            damping: q.damping,
            parts: vec![],
        }
    }
}

/// The paper's window: 0 to 3.2 kHz, `-50 < Re l < 1000`.
pub(crate) const BAND: Band = Band {
    fmin_hz: 0.0,
    fmax_hz: 3200.0,
    growth_min: -50.0,
    growth_max: 1000.0,
};

/// The band with a 10 % margin: a reduced road's eigenvalue just outside may match an exact one
/// just inside.
fn near_band(s: c64) -> bool {
    let f = s.im / (2.0 * PI);
    (-0.1 * BAND.fmax_hz..=1.1 * BAND.fmax_hz).contains(&f)
        && s.re >= BAND.growth_min - 0.1 * (BAND.growth_max - BAND.growth_min)
}

fn solve_exact(d: &Devx6, w: f64) -> ExactResult {
    let t = Instant::now();
    let r = exact(&d.qep(w), BAND, ExactOptions::default()).unwrap();
    eprintln!(
        "exact at W = {w:.4}: {} eigenvalues, {} shifts, {:.2} s",
        r.modes.len(),
        r.shifts.len(),
        t.elapsed().as_secs_f64()
    );
    r
}

#[test]
fn devx6_exact_is_certified_and_covers_the_band() {
    let Some(d) = load("devx6_exact_is_certified_and_covers_the_band") else {
        return;
    };
    let r = solve_exact(&d, 4.0 * PI);
    assert!(r.gaps.is_empty(), "gaps {:?}", r.gaps);
    for m in &r.modes {
        let c = &m.certificate;
        eprintln!(
            "  {:10.3} Hz  growth {:+.6e}  eta_c {:.1e}  bound {:.1e}  {}",
            m.s.im / (2.0 * PI),
            m.s.re,
            c.backward_error,
            c.bound,
            c.class.name()
        );
    }
    for m in &r.modes {
        assert!(
            m.certificate.backward_error <= 1e-10,
            "{} {:?}",
            m.s,
            m.certificate
        );
        assert!(m.s.im <= 2.0 * PI * 3200.0 && m.s.re >= -50.0);
    }
    // The paper's picture at 4 pi: two squealing modes, and one at 816.6 Hz whose growth rate
    // (about 1e-4 1/s) is zero to the certified accuracy.
    let at = |hz: f64| {
        r.modes
            .iter()
            .find(|m| (m.s.im / (2.0 * PI) - hz).abs() < 0.5)
    };
    for (hz, class) in [
        (785.0, Class::Unstable),
        (2769.2, Class::Unstable),
        (816.6, Class::Neutral),
    ] {
        let m = at(hz).unwrap_or_else(|| panic!("no eigenvalue at {hz} Hz"));
        assert_eq!(m.certificate.class, class, "{hz} Hz: {}", m.s);
    }
    let unstable: Vec<c64> = r
        .modes
        .iter()
        .filter(|m| m.certificate.class == Class::Unstable)
        .map(|m| m.s)
        .collect();
    eprintln!("unstable at 4 pi: {unstable:?}");
    assert_eq!(unstable.len(), 2, "DEVX6 squeals at 4 pi in two modes");
}

/// Relative agreement the modal projection with d = 300 gives on modes with `|Re l| > 1` 1/s.
const MODAL_AGREEMENT: f64 = 1e-3;

#[test]
fn devx6_modal_300_agrees_with_exact_away_from_zero_growth() {
    let Some(d) = load("devx6_modal_300_agrees_with_exact_away_from_zero_growth") else {
        return;
    };
    let w = 4.0 * PI;
    let r = solve_exact(&d, w);
    let t = Instant::now();
    let modes = real_modes(&d.k_ref(w), &d.m, ModeWant::Count(300), DEFAULT_SHIFT).unwrap();
    let reduced = reduce("devx6", &d.model(w), &modes.basis).unwrap();
    let t_red = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let cm = certified_modes(&reduced, &modes.basis, &d.qep(w), near_band).unwrap();
    eprintln!(
        "modal d = 300: reduction {t_red:.2} s ({} Lanczos steps), evaluation + certificates {:.2} s",
        modes.steps,
        t.elapsed().as_secs_f64()
    );
    let mut worst = 0.0f64;
    for m in r.modes.iter().filter(|m| m.s.re.abs() > 1.0) {
        let near = cm
            .iter()
            .map(|c| (c.s - m.s).norm())
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(near / m.s.norm());
    }
    eprintln!("modal vs exact, |Re| > 1: worst relative {worst:.2e}");
    assert!(worst <= MODAL_AGREEMENT, "worst {worst:e}");
}

/// The three `omega` factors of the affine DEVX6 model, as its parts' coefficient values.
fn factors(w: f64) -> [(&'static str, f64); 3] {
    [
        ("omega", w),
        ("inv_omega_minus_1", 1.0 / w - 1.0),
        ("omega2_minus_1", w * w - 1.0),
    ]
}

/// The reduced model moved to `omega = w` (its three coefficients set).
fn set_omega(reduced: &mut crate::matrix_model::MatrixModel, w: f64) {
    use crate::model::Model;
    for (name, v) in factors(w) {
        let slot = reduced.slot(name).unwrap();
        reduced.set(slot, v).unwrap();
    }
}

#[test]
#[ignore = "about 60 s in release (eight exact solves of DEVX6); run with --ignored"]
fn devx6_pod_3_snapshots_finds_every_unstable_eigenvalue() {
    let Some(d) = load("devx6_pod_3_snapshots_finds_every_unstable_eigenvalue") else {
        return;
    };
    let t = Instant::now();
    let mut snaps = Vec::new();
    // Snapshots need right vectors only: no left run (and so no error bounds, unused here).
    let opts = ExactOptions {
        left: false,
        ..Default::default()
    };
    for w in [2.0 * PI, 5.0 * PI, 8.0 * PI] {
        let r = exact(&d.qep(w), BAND, opts).unwrap();
        snaps.extend(r.modes.into_iter().map(|m| m.vector));
    }
    // [Re X, Im X] has two columns per snapshot.
    let (q, _) = pod_basis(&snaps, 2 * snaps.len(), DEFAULT_DROP).unwrap();
    let mut reduced = reduce("devx6-pod", &d.affine(), &q).unwrap();
    eprintln!(
        "POD: {} snapshots, d = {}, reduction {:.2} s",
        snaps.len(),
        q.ncols(),
        t.elapsed().as_secs_f64()
    );
    let mut checked = 0;
    for w in [2.5 * PI, 3.5 * PI, 4.0 * PI, 6.0 * PI, 7.5 * PI] {
        set_omega(&mut reduced, w);
        let cm = certified_modes(&reduced, &q, &d.qep(w), near_band).unwrap();
        let r = exact(&d.qep(w), BAND, ExactOptions::default()).unwrap();
        for m in r.modes.iter().filter(|m| m.s.re > 0.0) {
            let near = cm
                .iter()
                .map(|c| (c.s - m.s).norm())
                .fold(f64::INFINITY, f64::min);
            let rel = near / m.s.norm();
            eprintln!("W = {w:.4}: exact {:.6} found by POD to {rel:.1e}", m.s);
            assert!(rel <= 1e-6, "W = {w}: {} found to {rel:e}", m.s);
            checked += 1;
        }
    }
    assert!(
        checked >= 5,
        "only {checked} right-half-plane eigenvalues checked"
    );
}
