//! Matrix models whose parts carry factors of named coefficients, as FE exports depend on
//! their parameters: the manifest's factors and file lists, the running sums a study re-adds
//! (bit for bit the full sum), the groups road of the sensitivities, the rules `Model::set`
//! enforces, and DEVX6 (4,669 dofs, from the test data beside the repository when present).

use model_core::__private::matrix_model::{read_sparse, MatrixModel, MatrixModelError};
use model_core::__private::studies::sensitivity::{sensitivities_of, Road};
use model_core::{modes, Model};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

mod common;
use common::set_named;

/// A fresh scratch folder for one test's files.
pub(crate) fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("matrix_factors")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

pub(crate) fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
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
