//! Matrix models whose parts carry factors of named coefficients, as FE exports depend on
//! their parameters: the manifest's factors and file lists, the running sums a study re-adds
//! (bit for bit the full sum), the groups road of the sensitivities, the rules `Model::set`
//! enforces, and DEVX6 (4,669 dofs, from the test data beside the repository when present).

use model_core::__private::matrix_model::{read_sparse, MatrixModel, MatrixModelError, Which};
use model_core::__private::studies::sensitivity::{sensitivities_of, Road};
use model_core::{modes, Model};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

mod common;
use common::set_named;

/// A fresh scratch folder for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("matrix_factors")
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

/// A general coordinate file of the non-zero entries of `m`.
fn mtx(m: &DMatrix<f64>) -> String {
    let mut lines = Vec::new();
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if m[(i, j)] != 0.0 {
                lines.push(format!("{} {} {:e}", i + 1, j + 1, m[(i, j)]));
            }
        }
    }
    format!(
        "%%MatrixMarket matrix coordinate real general\n{} {} {}\n{}\n",
        m.nrows(),
        m.ncols(),
        lines.len(),
        lines.join("\n")
    )
}

/// A deterministic `n x n` matrix with irregular entries (seeded by `k`), every fourth zero.
fn filled(n: usize, k: u32) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        let x = ((i * 7 + j * 13 + k as usize * 29) % 17) as f64;
        if (i + j + k as usize) % 4 == 0 {
            0.0
        } else {
            (x - 8.0) / 3.0 + 0.1 * f64::from(k)
        }
    })
}

/// A 6-dof model with parts on `a`, `b`, `a b`, `a^-1` and constants, in stiffness and
/// damping, each from its own files (one part from a list of two files).
fn six_dof(test: &str) -> PathBuf {
    let dir = scratch(test);
    let n = 6;
    let mass = DMatrix::from_fn(n, n, |i, j| if i == j { 2.0 + i as f64 } else { 0.0 });
    write(&dir, "M.mtx", &mtx(&mass));
    let k0 = DMatrix::from_fn(
        n,
        n,
        |i, j| if i == j { 50.0 } else { filled(n, 1)[(i, j)] },
    );
    write(&dir, "K0.mtx", &mtx(&k0));
    for k in 2..9 {
        write(&dir, &format!("P{k}.mtx"), &mtx(&filled(n, k)));
    }
    write(
        &dir,
        "model.toml",
        r#"mass = "M.mtx"
stiffness = ["K0.mtx", "P2.mtx"]
damping = "P3.mtx"
[coefficients]
a = 0.7
b = 1.3
[[parts]]
name = "Ka"
stiffness = "P4.mtx"
factor = "a"
[[parts]]
name = "Kab"
stiffness = ["P5.mtx", "P6.mtx"]
factor = "-0.5 * a * b"
[[parts]]
name = "Cinv"
damping = "P7.mtx"
factor = "2 / a"
[[parts]]
name = "Kb2"
stiffness = "P8.mtx"
damping = "P8.mtx"
factor = "b^2 / 3"
"#,
    )
}

/// `K` and `C` after setting coefficients in any order equal a model built fresh at the same
/// values (the full sum in its fixed order), bit for bit; the groups write `K0`, `K_LD` as
/// re-assembly does, and agree with the direct sums to round-off.
#[test]
fn kept_sums_equal_the_full_sum_bit_for_bit() {
    let path = six_dof("kept_sums");
    let mut model = MatrixModel::load(&path).expect("loads");
    let steps = [
        ("a", 0.9),
        ("a", 1.1),
        ("b", -0.4),
        ("a", 0.2),
        ("b", 2.5),
        ("b", 2.6),
    ];
    for (k, (name, value)) in steps.iter().enumerate() {
        set_named(&mut model, name, *value).expect("a valid value");
        let text = std::fs::read_to_string(&path).unwrap();
        let (a, b) = (model.values()[0], model.values()[1]);
        let fresh_text = text
            .replace("a = 0.7", &format!("a = {a:?}"))
            .replace("b = 1.3", &format!("b = {b:?}"));
        let fresh = MatrixModel::load(write(path.parent().unwrap(), "fresh.toml", &fresh_text))
            .expect("loads");
        let bits = |m: &DMatrix<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&model.stiffness()),
            bits(&fresh.stiffness()),
            "step {k}: K"
        );
        let (c, cf) = (
            model.damping_parts().unwrap(),
            fresh.damping_parts().unwrap(),
        );
        assert_eq!(bits(&c.c), bits(&cf.c), "step {k}: C");
        // The independent road: every file summed by hand with its factor.
        let dir = path.parent().unwrap();
        let read = |f: &str| {
            model_core::__private::matrix_model::read_matrix_market(&dir.join(f)).unwrap()
        };
        let k_hand = read("K0.mtx") + read("P2.mtx") + read("P4.mtx") * a
            - (read("P5.mtx") + read("P6.mtx")) * (0.5 * a * b)
            + read("P8.mtx") * (b * b / 3.0);
        let c_hand = read("P3.mtx") + read("P7.mtx") * (2.0 / a) + read("P8.mtx") * (b * b / 3.0);
        assert!(
            (model.stiffness() - &k_hand).amax() < 1e-12 * k_hand.amax(),
            "step {k}"
        );
        assert!((c.c - &c_hand).amax() < 1e-12 * c_hand.amax(), "step {k}");
        let mut r = model_core::__private::assembly::Reassembly::new(model.ndof());
        let parts = model.stiffness_parts();
        assert_eq!(model.reassemble(&mut r), &parts, "step {k}");
        assert!(
            (parts.total() - &k_hand).amax() < 1e-12 * k_hand.amax(),
            "step {k}"
        );
        // The groups' re-assembly and the kept sums: the same matrix to 1e-14 relative.
        let kept = model.stiffness();
        let gap = (parts.total() - &kept).amax();
        assert!(gap <= 1e-14 * kept.amax(), "step {k}: {gap:e}");
    }
}

/// The groups road of the sensitivities (one bilinear form per part, the factor's exact
/// derivative) is the road a matrix model takes, and agrees with the dense exact derivatives
/// and with differences of the assembled matrices.
#[test]
fn sensitivities_take_the_groups_road() {
    let model = MatrixModel::load(six_dof("sensitivities")).expect("loads");
    let (groups, values) = model.groups().expect("a matrix model has groups");
    // The mass, the two constant parts (K0 + P2 summed, P3), and five coefficient parts (Kb2
    // counts twice: in K and in C).
    assert_eq!(groups.len(), 8, "one group per part");
    assert_eq!(values, vec![0.7, 1.3]);
    let sol = modes::solve_model(&model, modes::Want::BOTH).unwrap();
    let auto = sensitivities_of(&model, &sol, Road::Auto).unwrap();
    assert_eq!(auto, sensitivities_of(&model, &sol, Road::Groups).unwrap());
    // The dense exact derivatives agree in every coefficient; central differences are exact
    // only in `b` (degree 2; `a` enters as `2 / a`), so they are checked there.
    let norm = |m: &DMatrix<num_complex::Complex64>| m.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let other = sensitivities_of(&model, &sol, Road::Derivatives).unwrap();
    let err = norm(&(&auto.ds - &other.ds));
    assert!(err < 1e-9 * norm(&auto.ds), "derivatives: {err:e}");
    let diff = sensitivities_of(&model, &sol, Road::Differences).unwrap();
    let (b, db) = (
        auto.ds.columns(1, 1).into_owned(),
        diff.ds.columns(1, 1).into_owned(),
    );
    let err = norm(&(&b - &db));
    assert!(
        err < 1e-9 * norm(&b),
        "differences in b: {err:e} of {:e}",
        norm(&b)
    );
}

/// A factor's coefficient follows the rule its use implies: `mu` and `friction` >= 0, one
/// raised to a negative power > 0; `Model::set` refuses the rest and leaves the value.
#[test]
fn set_refuses_what_the_rule_forbids_on_matrix_models() {
    let mut model = MatrixModel::load(six_dof("rules")).expect("loads");
    let a = model.slot("a").unwrap();
    let e = model
        .set(a, 0.0)
        .expect_err("a is raised to -1: must be > 0");
    assert!(e.to_string().contains("must be > 0"), "{e}");
    assert_eq!(model.value(a), Some(0.7));
    let b = model.slot("b").unwrap();
    model.set(b, -3.0).expect("b is only finite");
    assert!(model.set(b, f64::NAN).is_err());
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/minimal_2dof");
    let mut factors = MatrixModel::load(example.join("model_factors.toml")).unwrap();
    let mu = factors.slot("mu").unwrap();
    let e = factors.set(mu, -0.1).expect_err("mu >= 0");
    assert!(
        e.to_string().contains("friction coefficient must be >= 0"),
        "{e}"
    );
    assert_eq!(factors.value(mu), Some(0.3));
}

/// The shipped factor example is the minimal model with `mu kn` for `mu`: bit for bit the old
/// manifest at `mu = 0.3 * 2`, so it flutters above `mu = 0.508333 / 2`.
#[test]
fn the_factor_example_is_the_minimal_model_scaled() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/minimal_2dof");
    let factors = MatrixModel::load(dir.join("model_factors.toml")).unwrap();
    let mut old = MatrixModel::load(dir.join("model.toml")).unwrap();
    set_named(&mut old, "mu", 0.3 * 2.0).unwrap();
    assert_eq!(factors.stiffness(), old.stiffness());
    assert_eq!(factors.coefficients().len(), 2);
    let growth = |mu: f64| {
        let mut m = factors.clone();
        set_named(&mut m, "mu", mu).unwrap();
        modes::eigenvalues_of(&m)
            .unwrap()
            .iter()
            .map(|s| s.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mu0 = (0.3 + 0.25 / 1.2) / 2.0;
    assert!(growth(mu0 - 1e-4) < 1e-6, "stable below the onset");
    assert!(growth(mu0 + 1e-4) > 1e-3, "flutter above the onset");
}

/// The onset study on the factor example finds the closed-form critical friction of the
/// minimal model, `mu0 = k12 + (k11 - k22)^2 / (4 k21) = 0.508333` for `kn = 1`, here
/// `mu0 / kn` at `kn = 2`, to the study's stated 1e-9.
#[test]
fn the_factor_example_gives_the_closed_form_critical_friction() {
    use model_core::studies::{onsets, OnsetOptions};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/minimal_2dof");
    let model = MatrixModel::load(dir.join("model_factors.toml")).unwrap();
    let mu = model.slot("mu").unwrap();
    let found = onsets(&model, mu, 0.0, 0.5, &OnsetOptions::default()).expect("onsets");
    let mu0 = (0.3 + 0.25 / 1.2) / 2.0;
    let first = found.first().expect("an onset in 0 .. 0.5");
    assert!(
        (first.value - mu0).abs() < 1e-9,
        "onset {} against {mu0}",
        first.value
    );
    assert_eq!(found.onsets.len(), 1, "one flutter pair");
}

/// The manifest's errors name the file, the part and the token.
#[test]
fn factor_errors_name_the_file_part_and_token() {
    let dir = scratch("errors");
    let m = "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1.0\n2 2 1.0\n";
    write(&dir, "M.mtx", m);
    write(&dir, "K.mtx", m);
    let base = "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n[coefficients]\nomega = 2.0\n";
    let cases = [
        (
            "[[parts]]\nname = \"KGeo\"\nstiffness = \"K.mtx\"\nfactor = \"omgea^2\"\n",
            "model.toml: part `KGeo`: factor `omgea^2`: unknown coefficient `omgea` (did you mean `omega`?)",
        ),
        (
            "[[parts]]\nstiffness = \"K.mtx\"\nfactor = \"omega^\"\n",
            "model.toml: part `1`: factor `omega^`: `^` must be followed by a whole number",
        ),
        (
            "[[parts]]\nname = \"x\"\nstiffness = \"K.mtx\"\nfactor = \"omega 2\"\n",
            "model.toml: part `x`: factor `omega 2`: `2` where `*`, `/` or the end belongs",
        ),
        (
            "[[parts]]\ncoefficient = \"mu\"\nvalue = 0.1\nfactor = \"omega\"\nstiffness = \"K.mtx\"\n",
            "model.toml: part `mu`: give `coefficient` and `value`, or a `factor`",
        ),
        (
            "[[parts]]\nname = \"x\"\nstiffness = \"K.mtx\"\nfactor = true\n",
            "model.toml: part `x`: factor `true`: a factor is a number or a string",
        ),
        ("", "model.toml: coefficient `omega` is used by no part's factor"),
    ];
    for (parts, wanted) in cases {
        let path = write(&dir, "model.toml", &format!("{base}{parts}"));
        let e = MatrixModel::load(&path).expect_err(wanted).to_string();
        assert!(e.contains(wanted), "`{wanted}` not in: {e}");
        assert!(!e.contains('\n') && e.len() <= 160, "one short line: {e}");
    }
    // An unknown coefficient is an error naming the manifest, never a panic.
    let path = write(&dir, "model.toml", &format!("{base}[coefficients2]\n"));
    assert!(matches!(
        MatrixModel::load(&path),
        Err(MatrixModelError::Manifest { .. })
    ));
}

/// Skew-symmetric storage expands to `-A^T` (and keeps the zero diagonal an export writes).
#[test]
fn a_skew_symmetric_part_is_minus_its_transpose() {
    let dir = scratch("skew");
    write(
        &dir,
        "M.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n3 3 3\n1 1 1\n2 2 1\n3 3 1\n",
    );
    write(
        &dir,
        "K.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n3 3 3\n1 1 4\n2 2 5\n3 3 6\n",
    );
    write(
        &dir,
        "G.mtx",
        "%%MatrixMarket matrix coordinate real skew-symmetric\n3 3 3\n2 1 1.5\n3 1 -2\n3 3 0\n",
    );
    let path = write(
        &dir,
        "model.toml",
        "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n[coefficients]\nomega = 3.0\n[[parts]]\ndamping = \"G.mtx\"\nfactor = \"omega\"\n",
    );
    let model = MatrixModel::load(&path).unwrap();
    let c = model.damping_parts().unwrap().c;
    assert_eq!(
        c,
        DMatrix::from_row_slice(3, 3, &[0.0, -4.5, 6.0, 4.5, 0.0, 0.0, -6.0, 0.0, 0.0])
    );
    let g = read_sparse(&dir.join("G.mtx")).unwrap();
    assert_eq!(
        g.val().len(),
        5,
        "four mirrored entries and the explicit zero"
    );
}

/// The DEVX6 test data: `../shared/fe/devx6` beside the repository, or under the folder
/// `SQUEAL_SHARED` names (a git worktree elsewhere).
fn devx6() -> Option<PathBuf> {
    let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    let root = std::env::var_os("SQUEAL_SHARED").map_or(beside, PathBuf::from);
    let dir = root.join("fe/devx6");
    if dir.join("K1.mtx").is_file() {
        Some(dir)
    } else {
        eprintln!("SKIP: DEVX6 test data not found at {}", dir.display());
        None
    }
}

/// `examples/devx6.toml` with its data folder replaced by `dir` (the same manifest wherever
/// the data is).
fn devx6_manifest(dir: &Path) -> PathBuf {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/devx6.toml");
    let text = std::fs::read_to_string(example).expect("examples/devx6.toml");
    assert!(text.contains("\"../../shared/fe/devx6/"));
    let text = text.replace("../../shared/fe/devx6", &dir.display().to_string());
    write(&scratch("devx6"), "devx6.toml", &text)
}

/// `y = A x` for a sparse `A`.
fn matvec(a: &faer::sparse::SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        let r = a.col_range(j);
        for (&i, &v) in a.row_idx()[r.clone()].iter().zip(&a.val()[r]) {
            y[i] += v * xj;
        }
    }
    y
}

/// DEVX6 reads sparse: 4,669 dofs, every file's entries as the data's table counts them (the
/// expanded pattern, explicit zeros included), the factors at `omega = 4 pi` as the paper
/// writes `C` and `K`, one entry of `K` and a product `K x`, `C x` checked against the files
/// summed by hand.
#[test]
fn devx6_reads_with_its_factors() {
    let Some(dir) = devx6() else { return };
    let model = MatrixModel::load(devx6_manifest(&dir)).expect("DEVX6 loads");
    assert_eq!(model.ndof(), 4669);
    let table = [
        ("M1", 93_207),
        ("D1", 5_683),
        ("DG", 66_643),
        ("DR", 5_683),
        ("D4", 23_885),
        ("K1", 280_845),
        ("KR", 21_646),
        ("KGeo", 280_871),
    ];
    let files: Vec<_> = table
        .iter()
        .map(|(f, nnz)| {
            let m = read_sparse(&dir.join(format!("{f}.mtx"))).unwrap();
            assert_eq!(m.val().len(), *nnz, "{f}");
            m
        })
        .collect();
    let omega = 4.0 * std::f64::consts::PI;
    let parts: Vec<_> = model.sparse_parts().collect();
    let value = |label: &str| {
        let p = parts.iter().find(|p| p.label == label).expect(label);
        (p.which, p.value)
    };
    assert_eq!(value("mass"), (Which::Mass, 1.0));
    assert_eq!(value("stiffness"), (Which::Stiffness, 1.0));
    assert_eq!(value("damping"), (Which::Damping, 1.0));
    assert_eq!(value("DG"), (Which::Damping, omega));
    assert_eq!(value("DR/omega"), (Which::Damping, 1.0 / omega));
    assert_eq!(value("-DR"), (Which::Damping, -1.0));
    let d4 = value("D4").1 * 2.0 * std::f64::consts::PI * 1600.0;
    assert!((d4 - 1.0).abs() < 1e-15, "{d4}");
    assert_eq!(value("KR"), (Which::Stiffness, 1.0));
    assert_eq!(value("KGeo omega^2"), (Which::Stiffness, omega * omega));
    assert_eq!(value("-KGeo"), (Which::Stiffness, -1.0));
    // One entry of K = K1 + KR + (omega^2 - 1) KGeo, where all three are non-zero.
    let get = |m: &faer::sparse::SparseColMat<usize, f64>, i: usize, j: usize| {
        let r = m.col_range(j);
        let rows = &m.row_idx()[r.clone()];
        rows.binary_search(&i).map_or(0.0, |k| m.val()[r][k])
    };
    let (k1, kr, kgeo) = (&files[5], &files[6], &files[7]);
    let (i, j) = (0..k1.ncols())
        .flat_map(|j| {
            let r = kr.col_range(j);
            kr.row_idx()[r]
                .iter()
                .map(move |&i| (i, j))
                .collect::<Vec<_>>()
        })
        .find(|&(i, j)| i != j && get(k1, i, j) != 0.0 && get(kgeo, i, j) != 0.0)
        .expect("an entry all three share");
    let by_hand = get(k1, i, j) + get(kr, i, j) + (omega * omega - 1.0) * get(kgeo, i, j);
    let assembled: f64 = parts
        .iter()
        .filter(|p| p.which == Which::Stiffness)
        .map(|p| p.value * get(p.matrix, i, j))
        .sum();
    assert!(
        (assembled - by_hand).abs() <= 1e-14 * by_hand.abs(),
        "K({i}, {j})"
    );
    // K x and C x of the model's parts against the README's combination of the files.
    let x: Vec<f64> = (0..model.ndof())
        .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
        .collect();
    let product = |which: Which| {
        let mut y = vec![0.0; x.len()];
        for p in parts.iter().filter(|p| p.which == which) {
            for (yi, v) in y.iter_mut().zip(matvec(p.matrix, &x)) {
                *yi += p.value * v;
            }
        }
        y
    };
    let combine = |terms: &[(usize, f64)]| {
        let mut y = vec![0.0; x.len()];
        for &(f, c) in terms {
            for (yi, v) in y.iter_mut().zip(matvec(&files[f], &x)) {
                *yi += c * v;
            }
        }
        y
    };
    let two_pi_f = 2.0 * std::f64::consts::PI * 1600.0;
    let k_hand = combine(&[(5, 1.0), (6, 1.0), (7, omega * omega - 1.0)]);
    let c_hand = combine(&[
        (1, 1.0),
        (2, omega),
        (3, 1.0 / omega - 1.0),
        (4, 1.0 / two_pi_f),
    ]);
    for (which, hand) in [(Which::Stiffness, k_hand), (Which::Damping, c_hand)] {
        let got = product(which);
        let scale = hand.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = got
            .iter()
            .zip(&hand)
            .fold(0.0f64, |a, (g, h)| a.max((g - h).abs()));
        assert!(
            scale > 0.0 && err <= 1e-13 * scale,
            "{which:?}: {err:e} of {scale:e}"
        );
    }
    // The groups (one per part, O(nnz)) write K as the direct sum does, to round-off.
    let (groups, _) = model.groups().expect("groups at any size");
    assert_eq!(groups.len(), 10, "the mass and nine parts");
    let entries: usize = (0..groups.len()).map(|g| groups.entries(g).count()).sum();
    assert_eq!(
        entries,
        model.nnz(),
        "the groups hold each part's entries once"
    );
    // 4,669 dofs fit the dense solve's memory limit (2n = 9,338 states: about 8.4 GB).
    assert!(model_core::__private::modes::error::check_size(model.ndof()).is_ok());
}

/// The 3,000-dof cap of the beam models does not apply to matrices: a 4,000-dof model loads and
/// gives its groups; one whose dense solve would exceed the memory limit loads too, and its
/// solve is refused before any dense matrix is made, naming the size and the limit.
#[test]
fn a_large_sparse_model_loads_and_a_dense_solve_beyond_memory_is_refused() {
    let dir = scratch("large");
    let diagonal = |n: usize, x: f64| {
        let lines: Vec<String> = (1..=n).map(|i| format!("{i} {i} {x}")).collect();
        format!(
            "%%MatrixMarket matrix coordinate real symmetric\n{n} {n} {n}\n{}\n",
            lines.join("\n")
        )
    };
    for n in [4_000, 40_000] {
        write(&dir, "M.mtx", &diagonal(n, 2.0));
        write(&dir, "K.mtx", &diagonal(n, 8.0));
        let path = write(
            &dir,
            "model.toml",
            "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n",
        );
        let model = MatrixModel::load(&path).expect("a large sparse model loads");
        assert_eq!((model.ndof(), model.nnz()), (n, 2 * n));
        assert!(model.groups().is_some());
        let fits = model_core::__private::modes::error::check_size(n);
        if n == 4_000 {
            assert!(fits.is_ok(), "{fits:?}");
            continue;
        }
        let e = modes::eigenvalues_of(&model).unwrap_err().to_string();
        assert_eq!(
            e,
            "40000 dofs: the dense eigen-solve needs about 614.4 GB, above its limit of 8.6 GB; \
             reduce the model"
        );
    }
}

/// A file whose entries are skew but whose header says `symmetric` (both triangles listed), a
/// skew-symmetric mass, and a part's file of the wrong size: each error names the file.
#[test]
fn storage_and_size_errors_name_the_file() {
    let dir = scratch("storage");
    let eye = "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1\n2 2 1\n";
    write(&dir, "M.mtx", eye);
    write(&dir, "K.mtx", eye);
    write(
        &dir,
        "G.mtx",
        "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n2 1 1.5\n1 2 -1.5\n",
    );
    write(
        &dir,
        "S.mtx",
        "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n2 1 1.5\n",
    );
    write(
        &dir,
        "K3.mtx",
        "%%MatrixMarket matrix coordinate real general\n3 3 1\n1 1 1.0\n",
    );
    let part = |files: &str| {
        format!(
            "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n[coefficients]\nomega = 2.0\n\
             [[parts]]\nname = \"DG\"\ndamping = {files}\nfactor = \"omega\"\n"
        )
    };
    let cases = [
        (
            part("\"G.mtx\""),
            "G.mtx, line 4: not a valid Matrix Market file: entry (1, 2) is above the diagonal",
        ),
        (
            "mass = \"S.mtx\"\nstiffness = \"K.mtx\"\n".to_string(),
            "S.mtx: the mass matrix is not symmetric: entry (2, 1) is 1.5 but (1, 2) is -1.5",
        ),
        (
            part("[\"K.mtx\", \"K3.mtx\"]"),
            "K3.mtx: the matrix is 3 x 3, but the mass matrix M.mtx is 2 x 2",
        ),
    ];
    for (manifest, wanted) in cases {
        let path = write(&dir, "model.toml", &manifest);
        let e = MatrixModel::load(&path).expect_err(wanted).to_string();
        assert!(e.contains(wanted), "`{wanted}` not in: {e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
}
