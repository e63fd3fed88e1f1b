//! End-to-end tests of brakes given as matrices: `squeal analyze --matrices FILE` on the shipped
//! minimal 2-dof model (held to its closed forms), and every bad file refused with exit 2 and
//! its name.

mod support;
use support::*;

use nalgebra::Complex;
use std::path::{Path, PathBuf};

fn example(file: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/minimal_2dof")
        .join(file)
        .display()
        .to_string()
}

/// `(frequency_hz, growth_rate)` of every mode of `squeal analyze --json` with `args`.
fn modes(args: &[&str]) -> Vec<(f64, f64)> {
    let mut all = vec!["analyze", "--json"];
    all.extend_from_slice(args);
    let o = squeal(&all);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    doc["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .map(|m| {
            (
                m["frequency_hz"].as_f64().expect("frequency"),
                m["growth_rate"].as_f64().expect("growth"),
            )
        })
        .collect()
}

/// The undamped minimal model's `s` with `Im s >= 0`: `s = i sqrt(nu)`,
/// `nu = (k11 + k22)/2 +- sqrt(((k11 - k22)/2)^2 + (k12 - mu kn) k21)` (m = 1).
fn closed_form(mu: f64) -> Vec<Complex<f64>> {
    let (k11, k12, k21, k22, kn) = (1.0, 0.3, 0.3, 1.5, 1.0);
    let root = Complex::new(((k11 - k22) / 2.0f64).powi(2) + (k12 - mu * kn) * k21, 0.0).sqrt();
    [1.0, -1.0]
        .iter()
        .map(|sign| {
            let nu = Complex::new((k11 + k22) / 2.0, 0.0) + root * *sign;
            let s = Complex::new(0.0, 1.0) * nu.sqrt();
            if s.im < 0.0 {
                -s
            } else {
                s
            }
        })
        .collect()
}

fn assert_modes_match(got: &[(f64, f64)], mu: f64) {
    let expected = closed_form(mu);
    assert_eq!(got.len(), expected.len(), "mu = {mu}: {got:?}");
    for s in &expected {
        let (f, g) = (s.im / (2.0 * std::f64::consts::PI), s.re);
        assert!(
            got.iter()
                .any(|(gf, gg)| (gf - f).abs() < 1e-9 && (gg - g).abs() < 1e-9),
            "mu = {mu}: closed form ({f} Hz, {g} 1/s) not in {got:?}"
        );
    }
}

#[test]
fn analyze_the_minimal_model() {
    let manifest = example("model.toml");
    let o = squeal(&["analyze", "--matrices", &manifest]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("minimal_2dof"), "{text}");
    assert!(text.contains("2 dofs"), "{text}");
    // Its own mu = 0.3: two neutral modes at 1/(2 pi) and sqrt(1.5)/(2 pi) Hz.
    assert_modes_match(&modes(&["--matrices", &manifest]), 0.3);
    // Above mu0 = 0.508333 the pair has coalesced: one mode grows.
    let above = modes(&["--matrices", &manifest, "--mu", "0.6"]);
    assert_modes_match(&above, 0.6);
    assert!(above.iter().any(|m| m.1 > 1e-2), "{above:?}");
}

#[test]
fn damped_minimal_model_onsets_bracket_the_table() {
    // The Hurwitz onsets: 0.51875 with c1 = c2 = 0.05, 0.368919 with (0.01, 0.001).
    for (file, onset) in [
        ("model_damped_even.toml", 0.51875),
        ("model_damped_uneven.toml", 0.368919),
    ] {
        let manifest = example(file);
        let below = format!("{}", onset - 0.005);
        let above = format!("{}", onset + 0.005);
        let stable = modes(&["--matrices", &manifest, "--mu", &below]);
        assert!(
            stable.iter().all(|m| m.1 < 0.0),
            "{file} at {below}: {stable:?}"
        );
        let growing = modes(&["--matrices", &manifest, "--mu", &above]);
        assert!(
            growing.iter().any(|m| m.1 > 0.0),
            "{file} at {above}: {growing:?}"
        );
    }
}

/// A scratch folder with a valid 2-dof set; returns its path.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_matrices")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    for (name, text) in [
        (
            "M.mtx",
            "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1.0\n2 2 1.0\n",
        ),
        (
            "K0.mtx",
            "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1.0\n2 1 0.3\n2 2 1.5\n",
        ),
        (
            "Kmu.mtx",
            "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 2 -1.0\n",
        ),
    ] {
        std::fs::write(dir.join(name), text).expect("write");
    }
    dir
}

const GOOD: &str = "mass = \"M.mtx\"\nstiffness = \"K0.mtx\"\n[[parts]]\ncoefficient = \"mu\"\nvalue = 0.3\nstiffness = \"Kmu.mtx\"\n";

/// One bad-input case: its name, the manifest, an extra file (name, text), and the text its
/// error must name.
type BadCase<'a> = (&'a str, String, Option<(&'a str, &'a str)>, &'a str);

#[test]
fn bad_files_exit_2_naming_the_file() {
    let cases: Vec<BadCase> = vec![
        (
            "not_square",
            GOOD.replace("K0.mtx", "K.mtx"),
            Some(("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 3 1\n1 1 1.0\n")),
            "K.mtx",
        ),
        (
            "size_differs",
            GOOD.replace("K0.mtx", "K.mtx"),
            Some(("K.mtx", "%%MatrixMarket matrix coordinate real general\n3 3 1\n1 1 1.0\n")),
            "K.mtx",
        ),
        (
            "nan_entry",
            GOOD.replace("K0.mtx", "K.mtx"),
            Some(("K.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 nan\n")),
            "K.mtx, line 3",
        ),
        (
            "mass_not_positive",
            GOOD.replace("M.mtx", "Mx.mtx"),
            Some(("Mx.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1.0\n2 1 2.0\n2 2 1.0\n")),
            "Mx.mtx",
        ),
        (
            "mass_not_symmetric",
            GOOD.replace("M.mtx", "Mx.mtx"),
            Some(("Mx.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1.0\n2 2 1.0\n2 1 0.5\n")),
            "Mx.mtx",
        ),
        (
            "unknown_field",
            format!("stiffnes = \"K0.mtx\"\n{GOOD}"),
            None,
            "stiffnes",
        ),
        (
            "missing_file",
            GOOD.replace("Kmu.mtx", "gone.mtx"),
            None,
            "gone.mtx",
        ),
        (
            "duplicate_coefficient",
            format!("{GOOD}[[parts]]\ncoefficient = \"mu\"\nvalue = 1.0\nstiffness = \"Kmu.mtx\"\n"),
            None,
            "`mu`",
        ),
        (
            "device",
            GOOD.replace("\"M.mtx\"", "\"/dev/zero\""),
            None,
            "/dev/zero",
        ),
        (
            "not_matrix_market",
            GOOD.replace("K0.mtx", "K.mtx"),
            Some(("K.mtx", "this is not a matrix\n")),
            "K.mtx",
        ),
    ];
    for (test, manifest, extra, named) in cases {
        let dir = scratch(test);
        if let Some((name, text)) = extra {
            std::fs::write(dir.join(name), text).expect("write");
        }
        let path = dir.join("model.toml");
        std::fs::write(&path, manifest).expect("write");
        let o = squeal(&["analyze", "--matrices", &path.display().to_string()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{test}: {err}");
        assert!(err.contains(named), "{test}: `{named}` not in: {err}");
        assert!(!err.contains("panicked"), "{test}: {err}");
    }
}

#[test]
fn bad_manifest_paths_exit_2() {
    for path in ["/dev/zero", "/nonexistent/model.toml", "/tmp"] {
        let o = squeal(&["analyze", "--matrices", path]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{path}: {err}");
        assert!(err.contains(path), "{path}: {err}");
    }
}

#[test]
fn a_non_finite_mu_is_refused() {
    let o = squeal(&[
        "analyze",
        "--matrices",
        &example("model.toml"),
        "--mu",
        "nan",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("mu"), "{}", stderr(&o));
}

#[test]
fn squeal_onset_gives_the_minimal_models_table() {
    // The closed forms: mu0 = (k12 + (k11 - k22)^2 / (4 k21)) / kn undamped, the Routh-Hurwitz
    // boundary damped (model-core/tests/matrix_model.rs derives it).
    for (file, table) in [
        ("model.toml", 0.3 + 0.25 / 1.2),
        ("model_damped_even.toml", 0.51875),
        ("model_damped_uneven.toml", 0.368919),
        ("model_damped_first.toml", 0.3),
    ] {
        let manifest = example(file);
        let o = squeal(&[
            "onset",
            "--matrices",
            &manifest,
            "--from",
            "0",
            "--to",
            "1",
            "--json",
        ]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
        let onsets = doc["onsets"].as_array().expect("onsets");
        assert_eq!(onsets.len(), 1, "{file}: one pair, one onset: {onsets:?}");
        let value = onsets[0]["value"].as_f64().expect("value");
        assert!(
            (value - table).abs() < 1e-6,
            "{file}: onset {value}, table {table}"
        );
    }
}
