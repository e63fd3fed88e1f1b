//! Brakes given as matrices: the manifest reader, its errors, and the minimal 2-dof model of
//! Hoffmann et al. held to its closed forms (undamped eigenvalues, the undamped critical
//! friction, and the Routh-Hurwitz boundary with damping).

use model_core::__private::coefficient::CoefficientError;
use model_core::__private::matrix_model::{MatrixModel, MatrixModelError, MatrixPart};
use model_core::{modes, Model};
use nalgebra::DMatrix;
use num_complex::Complex64;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

mod common;
use common::set_named;

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

/// The example folder shipped with the repository.
fn example(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/minimal_2dof")
        .join(file)
}

/// A fresh scratch folder for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("matrix_model")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write scratch file");
    p
}

// The minimal model's constants (the example's files hold them).
const M: f64 = 1.0;
const K11: f64 = 1.0;
const K12: f64 = 0.3;
const K21: f64 = 0.3;
const K22: f64 = 1.5;
const KN: f64 = 1.0;

/// The minimal model in memory: `M = m I`, `C = diag(c1, c2)` (none when `damping` is None),
/// `K = [[k11, k12 - mu kn], [k21, k22]]`.
#[derive(Clone, Copy, Debug)]
struct Minimal {
    m: f64,
    k11: f64,
    k12: f64,
    k21: f64,
    k22: f64,
    kn: f64,
    damping: Option<(f64, f64)>,
}

impl Minimal {
    fn paper(damping: Option<(f64, f64)>) -> Minimal {
        Minimal {
            m: M,
            k11: K11,
            k12: K12,
            k21: K21,
            k22: K22,
            kn: KN,
            damping,
        }
    }

    fn model(&self, mu: f64) -> MatrixModel {
        let k0 = DMatrix::from_row_slice(2, 2, &[self.k11, self.k12, self.k21, self.k22]);
        let k_mu = DMatrix::from_row_slice(2, 2, &[0.0, -self.kn, 0.0, 0.0]);
        MatrixModel::new(
            "minimal",
            DMatrix::identity(2, 2) * self.m,
            k0,
            self.damping
                .map(|(c1, c2)| DMatrix::from_diagonal(&nalgebra::dvector![c1, c2])),
            vec![MatrixPart {
                coefficient: "mu".into(),
                value: mu,
                stiffness: Some(k_mu),
                damping: None,
            }],
        )
        .expect("valid minimal model")
    }

    /// Undamped critical friction: the discriminant of the 2x2 problem vanishes.
    fn mu0(&self) -> f64 {
        (self.k12 + (self.k11 - self.k22).powi(2) / (4.0 * self.k21)) / self.kn
    }

    /// The Routh-Hurwitz boundary with damping.
    ///
    /// `det(s^2 M + s C + K) = (m s^2 + c1 s + k11)(m s^2 + c2 s + k22) - b k21` with
    /// `b = k12 - mu kn` is `a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0` with
    /// `a4 = m^2`, `a3 = m (c1 + c2)`, `a2 = m (k11 + k22) + c1 c2`, `a1 = c1 k22 + c2 k11`,
    /// `a0 = k11 k22 - b k21 = (k11 k22 - k12 k21) + mu kn k21`.
    /// A quartic with positive coefficients is stable iff its Hurwitz minors
    /// `D2 = a3 a2 - a4 a1` and `D3 = a1 D2 - a3^2 a0` are positive. Here
    /// `D2 = m^2 (c1 k11 + c2 k22) + m c1 c2 (c1 + c2) > 0` whatever `mu`, and `a0 > 0` for every
    /// `mu >= 0` when `k11 k22 > k12 k21` and `kn k21 > 0`; so the boundary is `D3 = 0`, linear
    /// in `mu` through `a0`:
    /// `mu_c = (a1 D2 - a3^2 (k11 k22 - k12 k21)) / (a3^2 kn k21)`, unstable above it.
    fn mu_hurwitz(&self) -> f64 {
        let (c1, c2) = self.damping.expect("damped");
        let m = self.m;
        let a4 = m * m;
        let a3 = m * (c1 + c2);
        let a2 = m * (self.k11 + self.k22) + c1 * c2;
        let a1 = c1 * self.k22 + c2 * self.k11;
        let d2 = a3 * a2 - a4 * a1;
        (a1 * d2 - a3 * a3 * (self.k11 * self.k22 - self.k12 * self.k21))
            / (a3 * a3 * self.kn * self.k21)
    }
}

/// Eigenvalues `s` of `s^2 M + s C + K` through the first-order (state) matrix
/// `[[0, I], [-M^-1 K, -M^-1 C]]`, with nalgebra's own Schur road: independent of
/// model-core's eigen-solvers.
fn state_eigenvalues(model: &dyn Model) -> Vec<Complex64> {
    let n = model.ndof();
    let minv = model.mass().try_inverse().expect("M invertible");
    let k = model.stiffness();
    let c = model
        .damping_parts()
        .map(|d| d.c)
        .unwrap_or_else(|| DMatrix::zeros(n, n));
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n))
        .copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&minv * c));
    a.complex_eigenvalues().iter().copied().collect()
}

/// Largest `Re s` from model-core's own solver (`modes::eigenvalues_of`: the damped first-order
/// road when the model declares damping, the n-size road otherwise).
fn max_growth_core(model: &MatrixModel) -> f64 {
    modes::eigenvalues_of(model)
        .expect("solves")
        .iter()
        .map(|s| s.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn max_growth(model: &dyn Model) -> f64 {
    state_eigenvalues(model)
        .iter()
        .map(|s| s.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Smallest `mu` in `[lo, hi]` where `unstable(mu)` turns true (bisection, 100 steps at most).
fn bisect(mut lo: f64, mut hi: f64, unstable: impl Fn(f64) -> bool) -> f64 {
    assert!(!unstable(lo), "stable at {lo}");
    assert!(unstable(hi), "unstable at {hi}");
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if unstable(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-13 * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn example_loads_with_symmetric_storage_expanded() {
    let model = MatrixModel::load(example("model.toml")).expect("example loads");
    assert_eq!(model.name(), "minimal_2dof");
    assert_eq!(model.ndof(), 2);
    assert_eq!(model.mass(), DMatrix::identity(2, 2) * M);
    // K0.mtx stores only (2, 1) = 0.3: the reader must give (1, 2) too.
    assert_eq!(
        model.base_stiffness(),
        &DMatrix::from_row_slice(2, 2, &[K11, K12, K21, K22])
    );
    // At mu = 0.3: K = [[k11, k12 - mu kn], [k21, k22]].
    let k = model.stiffness();
    let expected = DMatrix::from_row_slice(2, 2, &[K11, K12 - 0.3 * KN, K21, K22]);
    assert!((&k - &expected).amax() < 1e-15, "{k}");
    assert_eq!(model.stiffness_parts().total(), k);
    let c = model.coefficients();
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].name.as_str(), c[0].value), ("mu", 0.3));
    assert!(model.damping_parts().is_none(), "no damping declared");
    assert!(model.spec().is_none());
    assert!(model.layout().disc().is_none());
    assert_eq!(model.dof_labels().len(), 2);
}

#[test]
fn damped_examples_give_their_damping() {
    for (file, c1, c2) in [
        ("model_damped_even.toml", 0.05, 0.05),
        ("model_damped_uneven.toml", 0.01, 0.001),
        ("model_damped_first.toml", 0.05, 0.0),
    ] {
        let model = MatrixModel::load(example(file)).expect("example loads");
        let d = model.damping_parts().expect("damping declared");
        assert_eq!(
            d.c,
            DMatrix::from_diagonal(&nalgebra::dvector![c1, c2]),
            "{file}"
        );
        assert_eq!(d.k_imag, DMatrix::zeros(2, 2));
    }
}

#[test]
fn undamped_eigenvalues_match_the_closed_form() {
    let mut model = MatrixModel::load(example("model.toml")).expect("example loads");
    for mu in [0.0, 0.2, 0.3, 0.5, 0.6, 1.0] {
        set_named(&mut model, "mu", mu).expect("mu is a coefficient");
        // s^2 = -nu, nu the eigenvalues of M^-1 K:
        // nu = (k11 + k22)/2 +- sqrt(((k11 - k22)/2)^2 + b k21) / m, b = k12 - mu kn.
        let b = K12 - mu * KN;
        let disc = Complex64::new(((K11 - K22) / 2.0).powi(2) + b * K21, 0.0).sqrt();
        let mut expected: Vec<Complex64> = [1.0, -1.0]
            .iter()
            .flat_map(|sign| {
                let nu = (Complex64::new((K11 + K22) / 2.0, 0.0) + sign * disc) / M;
                let s = (-nu).sqrt();
                [s, -s]
            })
            .filter(|s| s.im >= 0.0)
            .collect();
        let got = modes::eigenvalues(&model.mass(), &model.stiffness()).expect("solves");
        assert_eq!(got.len(), 2, "mu = {mu}");
        for s in &got {
            let (i, d) = expected
                .iter()
                .enumerate()
                .map(|(i, e)| (i, (e - s).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a closed-form root left");
            assert!(
                d < 1e-12,
                "mu = {mu}: {s} is {d} from the nearest closed form"
            );
            expected.remove(i);
        }
    }
}

#[test]
fn undamped_onset_is_mu0() {
    let model = MatrixModel::load(example("model.toml")).expect("example loads");
    let mu0 = Minimal::paper(None).mu0();
    assert!((mu0 - 0.508333).abs() < 1e-6, "closed form {mu0}");
    let unstable = |mu: f64| {
        let mut m = model.clone();
        set_named(&mut m, "mu", mu).expect("mu");
        modes::eigenvalues(&m.mass(), &m.stiffness())
            .expect("solves")
            .iter()
            .any(|s| s.re > 1e-7)
    };
    let onset = bisect(0.0, 1.0, unstable);
    assert!(
        (onset - mu0).abs() < 1e-6,
        "onset {onset}, closed form {mu0}"
    );
}

#[test]
fn damped_onsets_match_the_hurwitz_table() {
    for (file, c1, c2, table) in [
        ("model_damped_even.toml", 0.05, 0.05, 0.51875),
        ("model_damped_uneven.toml", 0.01, 0.001, 0.368919),
        ("model_damped_first.toml", 0.05, 0.0, 0.3),
    ] {
        let hurwitz = Minimal::paper(Some((c1, c2))).mu_hurwitz();
        assert!((hurwitz - table).abs() < 1e-6, "{file}: formula {hurwitz}");
        let model = MatrixModel::load(example(file)).expect("example loads");
        let onset = bisect(0.0, 1.0, |mu| {
            let mut m = model.clone();
            set_named(&mut m, "mu", mu).expect("mu");
            max_growth(&m) > 0.0
        });
        assert!((onset - table).abs() < 1e-6, "{file}: onset {onset}");
        let onset = bisect(0.0, 1.0, |mu| {
            let mut m = model.clone();
            set_named(&mut m, "mu", mu).expect("mu");
            max_growth_core(&m) > 0.0
        });
        assert!(
            (onset - table).abs() < 1e-6,
            "{file}: onset {onset} from the damped solver"
        );
    }
}

#[test]
fn the_onset_study_finds_the_table_on_the_examples() {
    // studies::onsets refines each onset on the tracked mode: the coalescence undamped, the
    // zero of Re s damped; the table is the closed forms above.
    for (file, table) in [
        ("model.toml", Minimal::paper(None).mu0()),
        ("model_damped_even.toml", 0.51875),
        ("model_damped_uneven.toml", 0.368919),
        ("model_damped_first.toml", 0.3),
    ] {
        let model = MatrixModel::load(example(file)).expect("example loads");
        let found = model_core::studies::onsets(
            &model,
            slot(&model, "mu"),
            0.0,
            1.0,
            &model_core::studies::OnsetOptions::default(),
        )
        .expect("onset search runs");
        let first = found.first().expect("an onset below mu = 1");
        assert!(
            (first.value - table).abs() < 1e-6,
            "{file}: onset {} against {table}",
            first.value
        );
        assert!(first.wave.is_none(), "a matrix model has no disc wave");
    }
}

#[test]
fn vanishing_uneven_damping_lowers_the_onset() {
    // With c1 = d eps, c2 = (1 - d) eps and eps -> 0 the Hurwitz boundary tends to
    // mu_d = (k12 + d (1 - d) (k11 - k22)^2 / k21) / kn, below mu0 unless d = 1/2 (the
    // destabilisation paradox): mu_c above, with a3 = eps, a1 = eps (d k22 + (1 - d) k11),
    // a2 -> k11 + k22, gives a1 D2 / a3^2 -> (d k22 + (1-d) k11)(d k11 + (1-d) k22), and
    // subtracting k11 k22 - k12 k21 leaves k12 k21 + d (1 - d) (k11 - k22)^2.
    let eps = 1e-6;
    let mu0 = Minimal::paper(None).mu0();
    for d in [0.05, 0.25, 0.5, 0.75, 1.0] {
        let limit = (K12 + d * (1.0 - d) * (K11 - K22).powi(2) / K21) / KN;
        let p = Minimal::paper(Some((d * eps, (1.0 - d) * eps)));
        let onset = bisect(0.0, 1.0, |mu| max_growth_core(&p.model(mu)) > 0.0);
        assert!(
            (onset - limit).abs() < 1e-4,
            "d = {d}: onset {onset}, limit {limit}"
        );
        if d != 0.5 {
            assert!(
                onset < mu0 - 1e-3,
                "d = {d}: onset {onset} not below mu0 {mu0}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The onset found from the eigenvalues is the Routh-Hurwitz boundary.
    #[test]
    fn onset_from_eigenvalues_is_the_hurwitz_boundary(
        m in 0.5f64..2.0,
        k11 in 0.5f64..2.0,
        k22 in 0.5f64..2.0,
        k12 in 0.0f64..0.45,
        k21 in 0.1f64..0.45,
        kn in 0.5f64..2.0,
        c1 in 0.001f64..0.2,
        c2 in 0.001f64..0.2,
    ) {
        let p = Minimal { m, k11, k12, k21, k22, kn, damping: Some((c1, c2)) };
        let mu_c = p.mu_hurwitz();
        // The bracket [0, 2 mu_c + 1] holds one crossing when mu_c > 0 (see mu_hurwitz).
        prop_assume!(mu_c > 1e-3);
        let hi = 2.0 * mu_c + 1.0;
        let onset = bisect(0.0, hi, |mu| max_growth(&p.model(mu)) > 0.0);
        prop_assert!(
            (onset - mu_c).abs() <= 1e-6 * mu_c.max(1.0),
            "onset {onset}, Hurwitz {mu_c}"
        );
        let onset = bisect(0.0, hi, |mu| max_growth_core(&p.model(mu)) > 0.0);
        prop_assert!(
            (onset - mu_c).abs() <= 1e-6 * mu_c.max(1.0),
            "onset {onset} from the damped solver, Hurwitz {mu_c}"
        );
    }

    /// Undamped: the onset from the eigenvalues is the discriminant's root `mu0`.
    #[test]
    fn undamped_onset_is_the_discriminant_root(
        m in 0.5f64..2.0,
        k11 in 0.5f64..2.0,
        k22 in 0.5f64..2.0,
        k12 in 0.0f64..0.45,
        k21 in 0.1f64..0.45,
        kn in 0.5f64..2.0,
    ) {
        let p = Minimal { m, k11, k12, k21, k22, kn, damping: None };
        let mu0 = p.mu0();
        let onset = bisect(0.0, 2.0 * mu0 + 1.0, |mu| {
            let model = p.model(mu);
            modes::eigenvalues(&model.mass(), &model.stiffness())
                .expect("solves")
                .iter()
                .any(|s| s.re > 1e-7)
        });
        prop_assert!((onset - mu0).abs() <= 1e-6 * mu0.max(1.0), "onset {onset}, mu0 {mu0}");
    }
}

#[test]
fn non_diagonal_mass_takes_the_cholesky_road() {
    // det(K - nu M) = 0 for 2x2: (m11 m22 - m12^2) nu^2 - (k11 m22 + k22 m11 - k12 m21 - k21 m12) nu
    // + det K = 0.
    let dir = scratch("non_diagonal_mass");
    write(
        &dir,
        "M.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 2.0\n2 1 0.5\n2 2 1.0\n",
    );
    write(
        &dir,
        "K.mtx",
        "%%MatrixMarket matrix array real general\n2 2\n3.0\n0.4\n-1.0\n2.0\n",
    );
    let manifest = write(&dir, "m.toml", "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n");
    let model = MatrixModel::load(&manifest).expect("loads");
    assert_eq!(model.name(), "m", "name defaults to the manifest's stem");
    // Array storage is column-major: K = [[3, -1], [0.4, 2]].
    let (m11, m12, m21, m22) = (2.0, 0.5, 0.5, 1.0);
    let (k11, k12, k21, k22) = (3.0, -1.0, 0.4, 2.0);
    assert_eq!(
        model.stiffness(),
        DMatrix::from_row_slice(2, 2, &[k11, k12, k21, k22])
    );
    let a = m11 * m22 - m12 * m21;
    let b = -(k11 * m22 + k22 * m11 - k12 * m21 - k21 * m12);
    let c = k11 * k22 - k12 * k21;
    let root = Complex64::new(b * b - 4.0 * a * c, 0.0).sqrt();
    let nus = [(-b + root) / (2.0 * a), (-b - root) / (2.0 * a)];
    let got = modes::eigenvalues(&model.mass(), &model.stiffness()).expect("solves");
    for s in got {
        let nu = -(s * s);
        let d = nus
            .iter()
            .map(|e| (e - nu).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-12, "nu = {nu} is {d} from the closed form {nus:?}");
    }
}

#[test]
fn set_validates() {
    let mut model = MatrixModel::load(example("model.toml")).expect("example loads");
    match set_named(&mut model, "mus", 0.4) {
        Err(CoefficientError::Unknown { suggestion, .. }) => {
            assert!(suggestion.contains("`mu`"), "{suggestion}")
        }
        other => panic!("unknown name accepted: {other:?}"),
    }
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                set_named(&mut model, "mu", bad),
                Err(CoefficientError::Invalid { .. })
            ),
            "{bad} accepted"
        );
    }
    assert_eq!(
        model.coefficients()[0].value,
        0.3,
        "refusals change nothing"
    );
    // `mu` is a friction coefficient on a matrix model too (>= 0, as `--mu` documents).
    assert!(
        set_named(&mut model, "mu", -0.2).is_err(),
        "negative mu accepted"
    );
    set_named(&mut model, "mu", 0.2).expect("mu >= 0");
    assert_eq!(model.stiffness()[(0, 1)], K12 - 0.2 * KN);
}

#[test]
fn damping_parts_scale_with_their_coefficient() {
    let dir = scratch("damping_part");
    write(
        &dir,
        "M.mtx",
        "%%MatrixMarket matrix array real symmetric\n2 2\n1.0\n0.0\n1.0\n",
    );
    write(
        &dir,
        "K.mtx",
        "%%MatrixMarket matrix array real symmetric\n2 2\n2.0\n0.0\n3.0\n",
    );
    write(
        &dir,
        "C0.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 0.1\n",
    );
    write(
        &dir,
        "Cp.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 2\n2 2 1.0\n2 2 1.0\n",
    );
    let manifest = write(
        &dir,
        "m.toml",
        "name = \"d\"\nmass = \"M.mtx\"\nstiffness = \"K.mtx\"\ndamping = \"C0.mtx\"\n\
         [[parts]]\ncoefficient = \"eta\"\nvalue = 0.5\ndamping = \"Cp.mtx\"\n",
    );
    let mut model = MatrixModel::load(&manifest).expect("loads");
    // Duplicate coordinate entries are summed: C_eta(2, 2) = 2.
    let c = model.damping_parts().expect("damped").c;
    assert_eq!(c, DMatrix::from_row_slice(2, 2, &[0.1, 0.0, 0.0, 1.0]));
    set_named(&mut model, "eta", 2.0).expect("eta");
    let c = model.damping_parts().expect("damped").c;
    assert_eq!(c, DMatrix::from_row_slice(2, 2, &[0.1, 0.0, 0.0, 4.0]));
    assert_eq!(
        model.stiffness(),
        DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 3.0])
    );
}

/// Writes a valid 2-dof set (M, K0, K_mu) into `dir` and returns the manifest text's header.
fn valid_files(dir: &Path) {
    write(
        dir,
        "M.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n2 2 1.0\n",
    );
    write(
        dir,
        "K0.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1.0\n2 1 0.3\n2 2 1.5\n",
    );
    write(
        dir,
        "Kmu.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 2 -1.0\n",
    );
}

const GOOD: &str = "mass = \"M.mtx\"\nstiffness = \"K0.mtx\"\n[[parts]]\ncoefficient = \"mu\"\nvalue = 0.3\nstiffness = \"Kmu.mtx\"\n";

/// Loads `manifest` (with `files` written beside the valid ones) and returns the error text.
fn load_error(test: &str, manifest: &str, files: &[(&str, &str)]) -> (MatrixModelError, String) {
    let dir = scratch(test);
    valid_files(&dir);
    for (name, text) in files {
        write(&dir, name, text);
    }
    let path = write(&dir, "model.toml", manifest);
    let err = MatrixModel::load(&path).expect_err("bad input refused");
    let text = err.to_string();
    (err, text)
}

#[test]
fn the_valid_scratch_set_loads() {
    let dir = scratch("valid");
    valid_files(&dir);
    let path = write(&dir, "model.toml", GOOD);
    let model = MatrixModel::load(&path).expect("loads");
    assert_eq!(
        model.stiffness(),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.3, 1.5])
    );
}

/// One bad-input case: its name, the manifest, extra files (name, text), and the phrases its
/// error must hold.
type BadCase<'a> = (&'a str, String, Vec<(&'a str, &'a str)>, Vec<&'a str>);

#[test]
fn bad_inputs_are_errors_naming_the_file() {
    let bad_mass = |m: &str| GOOD.replace("M.mtx", m);
    let bad_k0 = |k: &str| GOOD.replace("K0.mtx", k);
    let cases: Vec<BadCase> = vec![
        (
            "not_square",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 3 1\n1 1 1.0\n")],
            vec!["K.mtx", "2 x 3", "not square"],
        ),
        (
            "size_differs",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n3 3 1\n1 1 1.0\n")],
            vec!["K.mtx", "3 x 3", "M.mtx", "2 x 2"],
        ),
        (
            "nan_entry",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n% c\n2 2 2\n1 1 1.0\n2 1 NaN\n")],
            vec!["K.mtx", "line 5", "entry (2, 1)", "not finite"],
        ),
        (
            "overflowing_entry",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix array real general\n2 2\n1.0\n0.0\n1e999\n1.0\n")],
            vec!["K.mtx", "line 5", "entry (1, 2)", "inf"],
        ),
        (
            "mass_not_symmetric",
            bad_mass("Mx.mtx"),
            vec![("Mx.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1.0\n2 2 1.0\n1 2 0.5\n")],
            vec!["Mx.mtx", "not symmetric", "(2, 1)"],
        ),
        (
            "mass_negative_diagonal",
            bad_mass("Mx.mtx"),
            vec![("Mx.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n2 2 -1.0\n")],
            vec!["Mx.mtx", "not positive definite", "(2, 2)"],
        ),
        (
            "mass_indefinite",
            bad_mass("Mx.mtx"),
            vec![("Mx.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1.0\n2 1 2.0\n2 2 1.0\n")],
            vec!["Mx.mtx", "not positive definite"],
        ),
        (
            "unknown_field",
            format!("dampnig = \"C.mtx\"\n{GOOD}"),
            vec![],
            vec!["model.toml", "dampnig", "expected one of `name`"],
        ),
        (
            "unknown_part_field",
            GOOD.replace("value = 0.3", "value = 0.3\nstifness = \"Kmu.mtx\""),
            vec![],
            vec!["model.toml", "stifness"],
        ),
        (
            "missing_file",
            bad_k0("nowhere.mtx"),
            vec![],
            vec!["nowhere.mtx", "cannot read"],
        ),
        (
            "duplicate_coefficient",
            format!("{GOOD}[[parts]]\ncoefficient = \"mu\"\nvalue = 0.1\nstiffness = \"Kmu.mtx\"\n"),
            vec![],
            vec!["model.toml", "`mu`", "more than one part"],
        ),
        (
            "nan_value",
            GOOD.replace("value = 0.3", "value = nan"),
            vec![],
            vec!["model.toml", "`mu`", "not finite"],
        ),
        (
            "bad_name",
            GOOD.replace("\"mu\"", "\"mu:1\""),
            vec![],
            vec!["model.toml", "mu:1"],
        ),
        (
            "empty_part",
            GOOD.replace("stiffness = \"Kmu.mtx\"\n", ""),
            vec![],
            vec!["model.toml", "`mu`", "neither"],
        ),
        (
            "not_matrix_market",
            bad_k0("K.mtx"),
            vec![("K.mtx", "1 2 3\n")],
            vec!["K.mtx", "not a valid Matrix Market file"],
        ),
        (
            "entry_count",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1.0\n")],
            vec!["K.mtx", "not a valid Matrix Market file"],
        ),
        (
            "index_out_of_range",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1.0\n")],
            vec!["K.mtx", "line 3", "(3, 1)", "outside the 2 x 2"],
        ),
        (
            "index_overflow",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n99999999999999999999999 1 1.0\n")],
            vec!["K.mtx", "line 3", "out of range"],
        ),
        (
            "product_overflow",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n5000000000 5000000000 1.0\n")],
            vec!["K.mtx", "line 3", "out of range"],
        ),
        (
            "size_overflow",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n99999999999999999999999 2 1\n1 1 1.0\n")],
            vec!["K.mtx", "line 2", "too large"],
        ),
        (
            "too_many_dofs",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix coordinate real general\n100000 100000 1\n1 1 1.0\n")],
            vec!["K.mtx", "100000 x 100000", "limit"],
        ),
        (
            "empty_array",
            bad_k0("K.mtx"),
            vec![("K.mtx", "%%MatrixMarket matrix array real general\n0 0\n")],
            vec!["K.mtx", "empty"],
        ),
        (
            "too_many_parts",
            (0..=model_core::__private::matrix_model::MAX_PARTS).fold(GOOD.to_string(), |m, i| {
                m + &format!("[[parts]]\ncoefficient = \"p{i}\"\nvalue = 0.0\nstiffness = \"Kmu.mtx\"\n")
            }),
            vec![],
            vec!["model.toml", "parts, more than the limit of 64"],
        ),
        (
            "folder",
            bad_k0("."),
            vec![],
            vec!["not a regular file"],
        ),
        (
            "not_toml",
            "mass = ".to_string(),
            vec![],
            vec!["model.toml"],
        ),
    ];
    for (test, manifest, files, wanted) in cases {
        let (_, text) = load_error(test, &manifest, &files);
        if std::env::var_os("H5_PRINT").is_some() {
            eprintln!("{test}: {text}");
        }
        for w in wanted {
            assert!(text.contains(w), "{test}: `{w}` not in: {text}");
        }
    }
}

#[test]
fn files_above_the_size_limit_are_not_read() {
    let dir = scratch("too_large");
    valid_files(&dir);
    // A sparse file: its length is above the limit, its blocks are not written.
    let big = std::fs::File::create(dir.join("K.mtx")).expect("create");
    big.set_len(model_core::__private::matrix_model::MAX_MATRIX_FILE_BYTES + 1)
        .expect("set_len");
    let path = write(&dir, "model.toml", &GOOD.replace("K0.mtx", "K.mtx"));
    let err = MatrixModel::load(&path).expect_err("refused");
    assert!(matches!(err, MatrixModelError::TooLarge { .. }), "{err}");
    assert!(err.to_string().contains("K.mtx"), "{err}");
}

#[test]
fn in_memory_models_are_checked_too() {
    let e = MatrixModel::new(
        "x",
        DMatrix::identity(2, 2),
        DMatrix::identity(3, 3),
        None,
        vec![],
    )
    .expect_err("sizes differ");
    assert!(e.to_string().contains("stiffness"), "{e}");
    let e = MatrixModel::new(
        "x",
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
        None,
        vec![MatrixPart {
            coefficient: "mu".into(),
            value: 0.1,
            stiffness: Some(DMatrix::from_element(2, 2, f64::NAN)),
            damping: None,
        }],
    )
    .expect_err("non-finite part");
    assert!(e.to_string().contains("parts.mu.stiffness"), "{e}");
}

/// A random symmetric positive definite, banded `n x n` matrix (`M = B B^T + n I` style:
/// diagonally dominant), as Matrix Market text in symmetric storage.
fn banded_spd_mtx(n: usize, band: usize, seed: u64, diag: f64) -> String {
    let mut state = seed;
    let mut next = || {
        // xorshift: reproducible and dependency-free.
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut entries = Vec::new();
    for j in 0..n {
        entries.push((j, j, diag));
        for i in (j + 1)..(j + 1 + band).min(n) {
            entries.push((i, j, next()));
        }
    }
    let mut s = format!(
        "%%MatrixMarket matrix coordinate real symmetric\n{n} {n} {}\n",
        entries.len()
    );
    for (i, j, x) in entries {
        s.push_str(&format!("{} {} {x:e}\n", i + 1, j + 1));
    }
    s
}

#[test]
fn two_thousand_dofs_load() {
    let n = 2000;
    let dir = scratch("large");
    // Gershgorin: off-diagonal sums stay below 2 * band * 0.5 = band < diag, so both are SPD.
    write(&dir, "M.mtx", &banded_spd_mtx(n, 3, 1, 4.0));
    write(&dir, "K0.mtx", &banded_spd_mtx(n, 5, 2, 100.0));
    let mut kmu = format!(
        "%%MatrixMarket matrix coordinate real general\n{n} {n} {}\n",
        n - 1
    );
    for i in 1..n {
        kmu.push_str(&format!("{i} {} -1.0\n", i + 1));
    }
    write(&dir, "Kmu.mtx", &kmu);
    let path = write(
        &dir,
        "model.toml",
        "mass = \"M.mtx\"\nstiffness = \"K0.mtx\"\n[[parts]]\ncoefficient = \"mu\"\nvalue = 0.5\nstiffness = \"Kmu.mtx\"\n",
    );
    let model = MatrixModel::load(&path).expect("loads");
    assert_eq!(model.ndof(), n);
    let m = model.mass();
    assert!((0..n).all(|i| m[(i, i)] == 4.0));
    assert_eq!(m[(1, 0)], m[(0, 1)], "symmetric storage expanded");
    let k = model.stiffness();
    assert_eq!(
        k[(0, 1)],
        k[(1, 0)] - 0.5,
        "K0 symmetric plus mu K_mu above the diagonal"
    );
}

/// One token of a fuzzed Matrix Market line: numbers of every kind the reader might choke on.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        (0usize..5).prop_map(|i| i.to_string()),
        Just("0".to_string()),
        Just("99999999999999999999999".to_string()),
        Just("4294967296".to_string()),
        Just("5000000000".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e999".to_string()),
        Just("-1.5e-3".to_string()),
        Just("x".to_string()),
        Just("%".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Whatever a file holds, reading it is a value or an error, never a panic or a hang.
    #[test]
    fn reading_never_panics(
        sparsity in prop_oneof![Just("coordinate"), Just("array"), Just("bogus")],
        field in prop_oneof![Just("real"), Just("integer"), Just("pattern"), Just("complex")],
        storage in prop_oneof![
            Just("general"), Just("symmetric"), Just("skew-symmetric"), Just("hermitian")
        ],
        size in proptest::collection::vec(token(), 0..4),
        lines in proptest::collection::vec(proptest::collection::vec(token(), 0..5), 0..8),
        crlf in any::<bool>(),
    ) {
        let eol = if crlf { "\r\n" } else { "\n" };
        let mut text = format!("%%MatrixMarket matrix {sparsity} {field} {storage}{eol}");
        text.push_str(&size.join(" "));
        for l in &lines {
            text.push_str(eol);
            text.push_str(&l.join(" "));
        }
        let dir = scratch("fuzz");
        let path = write(&dir, "A.mtx", &text);
        match model_core::__private::matrix_model::read_matrix_market(&path) {
            Ok(m) => prop_assert!(m.nrows() <= 3000 && m.ncols() <= 3000),
            Err(e) => prop_assert!(e.to_string().contains("A.mtx"), "{e}"),
        }
    }
}
