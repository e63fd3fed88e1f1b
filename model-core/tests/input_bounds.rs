//! Inputs refused where they are read, with the field or the file and line named: magnitudes
//! whose products overflow, a negative `mu` of a matrix model, Matrix Market files the reader
//! words badly; and the sensitivity of a model with a tiny mass, computed rather than NaN.

use model_core::__private::matrix_model::{read_matrix_market, MatrixModel, MatrixPart};
use model_core::spec::{BodyKind, Value};
use model_core::{brakes, RuntimeModel, Spec};
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};

mod common;
use common::set_named;

/// The validation message of `spec` (it must be refused).
fn refused(spec: &Spec) -> String {
    match RuntimeModel::new(spec) {
        Ok(_) => panic!("accepted"),
        Err(p) => p.to_string(),
    }
}

/// The index of the first body of `spec` matching `pick`.
fn body(spec: &Spec, pick: impl Fn(&BodyKind) -> bool) -> usize {
    spec.bodies.iter().position(|b| pick(&b.kind)).unwrap()
}

/// The three repros: each is refused at validation with the field and the bound named, not
/// as a matrix row or a mode of the solve.
#[test]
fn absurd_magnitudes_are_refused_naming_the_field() {
    let mut s = brakes::calibrated();
    let i = s
        .springs
        .iter()
        .position(|sp| sp.stiffness == vec![Value::Num(4e8)])
        .unwrap();
    s.springs[i].stiffness = vec![Value::Num(1.797e308)];
    let e = refused(&s);
    assert!(e.contains(&format!("springs[{i}].stiffness[0]")), "{e}");
    assert!(e.contains("at most 1e150") && !e.contains("row"), "{e}");

    let mut s = brakes::calibrated();
    let p = body(&s, |k| matches!(k, BodyKind::Pad(_)));
    if let BodyKind::Pad(pad) = &mut s.bodies[p].kind {
        pad.mass = Value::Num(1.797e308);
    }
    let e = refused(&s);
    assert!(
        e.contains(&format!("bodies.{}.mass", s.bodies[p].name)),
        "{e}"
    );
    assert!(!e.contains("mode 0") && !e.contains("residual"), "{e}");

    let mut s = brakes::calibrated();
    let r = body(&s, |k| matches!(k, BodyKind::Rigid(_)));
    if let BodyKind::Rigid(rigid) = &mut s.bodies[r].kind {
        rigid.mass = Value::Num(5e-324);
    }
    let e = refused(&s);
    assert!(
        e.contains(&format!("bodies.{}.mass", s.bodies[r].name)),
        "{e}"
    );
    assert!(e.contains("at least 1e-150"), "{e}");
    assert!(!e.contains("positive definite"), "{e}");

    // A length whose fourth power leaves the range; a position far off.
    let mut s = brakes::calibrated();
    if let BodyKind::Pad(pad) = &mut s.bodies[p].kind {
        pad.length = 1e-40;
    }
    let e = refused(&s);
    assert!(e.contains(".length: must be at least 1e-30 m"), "{e}");
    let mut s = brakes::calibrated();
    s.springs[i].at = vec![1e35];
    assert!(refused(&s).contains(&format!("springs[{i}].at[0]: must be at most 1e30 m")));
}

/// The bounds are the rule's, so a study setting a coefficient meets them too; values just
/// inside stay accepted (the rule is still an interval).
#[test]
fn set_coefficient_applies_the_magnitude_bounds() {
    let mut m = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let e = set_named(&mut m, "k_p6", 1e200).unwrap_err().to_string();
    assert!(e.contains("k_p6") && e.contains("at most 1e150"), "{e}");
    let e = set_named(&mut m, "k_p6", 1e-200).unwrap_err().to_string();
    assert!(e.contains("at least 1e-150"), "{e}");
    set_named(&mut m, "k_p6", 1e150).unwrap();
    set_named(&mut m, "k_p6", 1e-150).unwrap();
    // mu >= 0 allows 0 and tiny values (its rule has no lower magnitude bound).
    set_named(&mut m, "mu", 0.0).unwrap();
    set_named(&mut m, "mu", 1e-300).unwrap();
}

/// A fresh scratch folder.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("input_bounds")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn mtx(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A 1-dof model `m s^2 + k0 + mu k1`.
fn one_dof(m: f64, k0: f64, k1: f64, mu: f64) -> MatrixModel {
    let one = |x: f64| DMatrix::from_element(1, 1, x);
    MatrixModel::new(
        "one",
        one(m),
        one(k0),
        None,
        vec![MatrixPart {
            coefficient: "mu".into(),
            value: mu,
            stiffness: Some(one(k1)),
            damping: None,
        }],
    )
    .unwrap()
}

/// `mu` of a matrix model obeys the friction rule, from the manifest and from `--mu`.
#[test]
fn a_negative_mu_of_a_matrix_model_is_refused() {
    let dir = scratch("mu");
    let one = "%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 1.0\n";
    for f in ["M.mtx", "K.mtx", "Kmu.mtx"] {
        mtx(&dir, f, one);
    }
    let manifest = |v: &str| {
        format!("mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n[[parts]]\ncoefficient = \"mu\"\nvalue = {v}\nstiffness = \"Kmu.mtx\"\n")
    };
    let e = MatrixModel::load(mtx(&dir, "m.toml", &manifest("-0.3")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.toml") && e.contains("`mu`") && e.contains(">= 0"),
        "{e}"
    );
    let mut m = MatrixModel::load(mtx(&dir, "m.toml", &manifest("0.3"))).unwrap();
    let e = set_named(&mut m, "mu", -0.3).unwrap_err().to_string();
    assert!(e.contains(">= 0"), "{e}");
    set_named(&mut m, "mu", 0.0).unwrap();
    // Other coefficient names stay only finite.
    let other = manifest("-0.3").replace("\"mu\"", "\"p\"");
    MatrixModel::load(mtx(&dir, "p.toml", &other)).unwrap();
}

/// The error text of reading `text` as a Matrix Market file.
fn market_error(test: &str, text: &str) -> String {
    let dir = scratch(test);
    let e = read_matrix_market(&mtx(&dir, "A.mtx", text))
        .unwrap_err()
        .to_string();
    // One short line naming the file (the path of the scratch folder aside).
    let short = e.replace(&dir.display().to_string(), "");
    assert!(!e.contains('\n') && short.len() <= 160, "{test}: {e}");
    assert!(e.contains("A.mtx"), "{test}: {e}");
    short
}

#[test]
fn an_integer_field_reads_as_real_values() {
    let dir = scratch("integer");
    let p = mtx(
        &dir,
        "A.mtx",
        "%%MatrixMarket matrix coordinate integer symmetric\n2 2 3\n1 1 4\n2 1 -1\n2 2 3\n",
    );
    let m = read_matrix_market(&p).unwrap();
    assert_eq!(m, DMatrix::from_row_slice(2, 2, &[4.0, -1.0, -1.0, 3.0]));
    let p = mtx(
        &dir,
        "B.mtx",
        "%%MatrixMarket matrix array integer general\n1 2\n7\n-2\n",
    );
    assert_eq!(
        read_matrix_market(&p).unwrap(),
        DMatrix::from_row_slice(1, 2, &[7.0, -2.0])
    );
}

/// Every error of the format on one line, 1-based, naming the line: no parser dump, no Rust
/// type, no 0-based row.
#[test]
fn matrix_market_errors_name_the_line() {
    let head = "%%MatrixMarket matrix coordinate real";
    let cases = [
        (
            "upper",
            format!("{head} symmetric\n2 2 1\n1 2 1.0\n"),
            vec!["line 3", "(1, 2)", "above the diagonal"],
        ),
        (
            "skew_diagonal",
            format!("{head} skew-symmetric\n2 2 1\n1 1 1.0\n"),
            vec!["line 3", "diagonal"],
        ),
        (
            "word",
            format!("{head} general\n2 2 1\n1 1 abc\n"),
            vec!["line 3", "`abc` is not a number"],
        ),
        (
            "index_zero",
            format!("{head} general\n2 2 1\n0 1 1.0\n"),
            vec!["line 3", "count from 1"],
        ),
        (
            "short_line",
            format!("{head} general\n2 2 1\n1 1\n"),
            vec!["line 3", "row column value"],
        ),
        (
            "too_few",
            format!("{head} general\n% c\n2 2 3\n1 1 1.0\n"),
            vec!["line 3", "3 entries", "has 1"],
        ),
        (
            "too_many",
            format!("{head} general\n2 2 1\n1 1 1.0\n2 2 1.0\n"),
            vec!["line 4", "more entries"],
        ),
        (
            "pattern",
            "%%MatrixMarket matrix coordinate pattern general\n2 2 1\n1 1\n".to_string(),
            vec!["line 1", "pattern"],
        ),
        (
            "complex",
            "%%MatrixMarket matrix coordinate complex hermitian\n1 1 1\n1 1 1 0\n".to_string(),
            vec!["line 1", "complex"],
        ),
        (
            "format",
            "%%MatrixMarket matrix bogus real general\n1 1 1\n1 1 1\n".to_string(),
            vec!["line 1", "`bogus`"],
        ),
        ("no_header", "1 2 3\n".to_string(), vec!["line 1", "header"]),
        (
            "size",
            format!("{head} general\n2 x 1\n1 1 1.0\n"),
            vec!["line 2", "size line"],
        ),
        (
            "array_words",
            "%%MatrixMarket matrix array real general\n1 1\n1 2\n".to_string(),
            vec!["line 3", "one value"],
        ),
        ("empty", String::new(), vec!["line 1", "empty"]),
    ];
    for (test, text, wanted) in cases {
        let e = market_error(test, &text);
        for w in wanted {
            assert!(e.contains(w), "{test}: `{w}` not in: {e}");
        }
        for bad in ["i128", "-->", "row 0", "Error:"] {
            assert!(!e.contains(bad), "{test}: `{bad}` in: {e}");
        }
    }
}

/// 1-dof `m s^2 + k = 0`, `k = k0 + mu k1`: `ds/dmu = i k1 / (2 sqrt(k m))`. With `m` and
/// `k` near 1e-300 the denominator `2 s m` is near 1e-300, whose square underflows: the
/// derivative must still come out right, not NaN.
#[test]
fn sensitivity_of_a_tiny_mass_is_finite_and_right() {
    for (m, k0, k1) in [
        (1e-300, 1e-300, 1e-300),
        (1e-300, 1e-300, 0.0),
        (1.0, 1.0, 1.0),
    ] {
        let model = one_dof(m, k0, k1, 0.3);
        let sens = model_core::studies::sensitivities(&model).unwrap();
        let ds = sens.ds_dp(0, "mu").unwrap();
        let k = k0 + 0.3 * k1;
        let want = k1 / (2.0 * k.sqrt() * m.sqrt());
        assert!(
            ds.re.is_finite() && ds.im.is_finite(),
            "{m} {k0} {k1}: {ds}"
        );
        assert!(ds.re.abs() <= 1e-12 * want.max(1.0), "{ds}");
        assert!(
            (ds.im.abs() - want).abs() <= 1e-9 * want.max(1e-300),
            "{ds} vs {want}"
        );
    }
}
