//! The sparse roads on DEVX6 (Graebner et al. 2016, 4,669 dofs) at `omega = 4 pi`, band 0 to
//! 3.2 kHz, each timed once (these are seconds, not microseconds; BENCHMARKS.md records one
//! run): the exact road; the modal road with d = 300 (reduction, one evaluation); POD with k = 3
//! snapshots on `[2 pi, 8 pi]` (reduction, each further evaluation with and without the full
//! model's certificates). Reads `../shared/fe/devx6` or `SQUEAL_DEVX6_DIR`; without it, says
//! so and exits.

use faer::c64;
use model_core::__private::reduction::exact::{exact, Band, ExactOptions};
use model_core::__private::reduction::lanczos::{real_modes, ModeWant, DEFAULT_SHIFT};
use model_core::__private::reduction::market::read_matrix_market;
use model_core::__private::reduction::pod::{pod_basis, DEFAULT_DROP};
use model_core::__private::reduction::project::{certified_modes, reduce, SparseModel, SparsePart};
use model_core::__private::reduction::sparse::combine;
use model_core::__private::reduction::{Qep, Sparse};
use model_core::modes::{solve_model, Want};
use model_core::{MatrixModel, Model};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

const BAND: Band = Band {
    fmin_hz: 0.0,
    fmax_hz: 3200.0,
    growth_min: -50.0,
    growth_max: 1000.0,
};

fn folder() -> PathBuf {
    std::env::var_os("SQUEAL_DEVX6_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/fe/devx6"))
}

fn read(name: &str) -> Sparse {
    read_matrix_market(&folder().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// `D1 + D4 / (2 pi 1600)`, `K1 + KR` and one part per `omega` factor.
fn affine() -> SparseModel {
    let [m, d1, dg, dr, d4, k1, kr, kg] =
        ["M1", "D1", "DG", "DR", "D4", "K1", "KR", "KGeo"].map(|f| read(&format!("{f}.mtx")));
    let n = m.nrows();
    let part = |name: &str, v: f64, k: Option<Sparse>, c: Option<Sparse>| SparsePart {
        coefficient: name.into(),
        value: v,
        stiffness: k,
        damping: c,
    };
    SparseModel {
        stiffness: combine(n, &[(1.0, &k1), (1.0, &kr)]),
        damping: Some(combine(n, &[(1.0, &d1), (1.0 / (2.0 * PI * 1600.0), &d4)])),
        mass: m,
        parts: vec![
            part("omega", 1.0, None, Some(dg)),
            part("inv_omega_minus_1", 0.0, None, Some(dr)),
            part("omega2_minus_1", 0.0, Some(kg), None),
        ],
    }
}

fn at(model: &SparseModel, w: f64) -> SparseModel {
    let mut m = model.clone();
    for (p, v) in m.parts.iter_mut().zip([w, 1.0 / w - 1.0, w * w - 1.0]) {
        p.value = v;
    }
    m
}

fn set_omega(reduced: &mut MatrixModel, w: f64) {
    for (name, v) in [
        ("omega", w),
        ("inv_omega_minus_1", 1.0 / w - 1.0),
        ("omega2_minus_1", w * w - 1.0),
    ] {
        let slot = reduced.slot(name).unwrap();
        reduced.set(slot, v).unwrap();
    }
}

fn in_band(s: c64) -> bool {
    (0.0..=2.0 * PI * 3300.0).contains(&s.im) && s.re >= -100.0
}

fn secs(t: Instant) -> f64 {
    t.elapsed().as_secs_f64()
}

fn main() {
    if !folder().join("M1.mtx").exists() {
        eprintln!("SKIP: DEVX6 matrices not found at {}", folder().display());
        return;
    }
    let model = affine();
    let w = 4.0 * PI;
    let full: Qep = at(&model, w).qep();

    let t = Instant::now();
    let r = exact(&full, BAND, ExactOptions::default()).unwrap();
    let worst = r
        .modes
        .iter()
        .map(|m| m.certificate.backward_error)
        .fold(0.0, f64::max);
    println!(
        "exact: {:.2} s, {} eigenvalues, {} shifts, gaps {:?}, worst eta_c {worst:.1e}",
        secs(t),
        r.modes.len(),
        r.shifts.len(),
        r.gaps
    );

    let t = Instant::now();
    // The paper's reference stiffness, K1 + (w^2 - 1) KGeo (symmetric; friction left out).
    let k_ref = combine(
        full.n(),
        &[(1.0, &read("K1.mtx")), (w * w - 1.0, &read("KGeo.mtx"))],
    );
    let modes = real_modes(&k_ref, &full.mass, ModeWant::Count(300), DEFAULT_SHIFT).unwrap();
    let mut reduced = reduce("devx6-modal", &model, &modes.basis).unwrap();
    set_omega(&mut reduced, w);
    let t_red = secs(t);
    let t = Instant::now();
    let values = solve_model(&reduced, Want::VALUES).unwrap();
    let t_eval = secs(t);
    let t = Instant::now();
    let cm = certified_modes(&reduced, &modes.basis, &full, in_band).unwrap();
    println!(
        "modal d = 300: reduction {t_red:.2} s ({} Lanczos steps), evaluation {t_eval:.2} s \
         ({} eigenvalues), with vectors and certificates of the {} in the band {:.2} s",
        modes.steps,
        values.s.len(),
        cm.len(),
        secs(t)
    );

    let t = Instant::now();
    let opts = ExactOptions {
        left: false,
        ..Default::default()
    };
    let mut snaps = Vec::new();
    for ws in [2.0 * PI, 5.0 * PI, 8.0 * PI] {
        let r = exact(&at(&model, ws).qep(), BAND, opts).unwrap();
        snaps.extend(r.modes.into_iter().map(|m| m.vector));
    }
    let (q, _) = pod_basis(&snaps, 2 * snaps.len(), DEFAULT_DROP).unwrap();
    let mut pod = reduce("devx6-pod", &model, &q).unwrap();
    let t_red = secs(t);
    let speeds: Vec<f64> = (0..61)
        .map(|i| 2.0 * PI + 6.0 * PI * i as f64 / 60.0)
        .collect();
    let t = Instant::now();
    for &ws in &speeds {
        set_omega(&mut pod, ws);
        std::hint::black_box(solve_model(&pod, Want::VALUES).unwrap());
    }
    let t_each = secs(t) / speeds.len() as f64;
    set_omega(&mut pod, w);
    let t = Instant::now();
    let cm = certified_modes(&pod, &q, &full, in_band).unwrap();
    println!(
        "POD k = 3: {} snapshots, d = {}, reduction {t_red:.2} s, evaluation {:.1} ms (mean of \
         61 speeds, values), with vectors and certificates of the {} in the band {:.2} s",
        snaps.len(),
        q.ncols(),
        1e3 * t_each,
        cm.len(),
        secs(t)
    );
}
