//! `squeal analyze --matrices FILE --solver modal|pod:K|exact`: the sparse roads give the dense
//! solve's eigenvalues on the shipped minimal models, each with its certificate; the flags'
//! misuse is a usage error naming the flag; DEVX6 (test data beside the repository) squeals at
//! 785 Hz and 2769 Hz by the exact road.

mod support;
use support::*;

use std::path::{Path, PathBuf};

/// `(re, im)` of every mode of `squeal analyze --json` with `args`, and the solver summary.
fn eigenvalues(args: &[&str]) -> (Vec<(f64, f64)>, serde_json::Value) {
    let mut all = vec!["analyze", "--json"];
    all.extend_from_slice(args);
    let doc = json(&all);
    let s = doc["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .map(|m| {
            (
                m["s"]["re"].as_f64().expect("re"),
                m["s"]["im"].as_f64().expect("im"),
            )
        })
        .collect();
    (s, doc["solver"].clone())
}

/// Every eigenvalue of `want` has one in `got` within `tol` relative, and as many.
fn assert_same(got: &[(f64, f64)], want: &[(f64, f64)], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for w in want {
        let near = got
            .iter()
            .map(|g| (g.0 - w.0).hypot(g.1 - w.1))
            .fold(f64::INFINITY, f64::min);
        let scale = w.0.hypot(w.1);
        assert!(
            near <= tol * scale,
            "{what}: {w:?} off by {near:e} in {got:?}"
        );
    }
}

/// Modes of the sparse road's JSON are certified: a backward error and a four-state class each.
fn assert_certified(summary: &serde_json::Value, count: usize, max_error: f64) {
    let certs = summary["certificates"].as_array().expect("certificates");
    assert_eq!(certs.len(), count, "{summary}");
    for c in certs {
        let e = c["backward_error"].as_f64().expect("backward_error");
        assert!(e <= max_error, "{c}");
        let class = c["class"].as_str().unwrap();
        assert!(
            ["unstable", "neutral", "stable", "unresolved"].contains(&class),
            "{c}"
        );
    }
}

#[test]
fn exact_and_modal_equal_the_dense_solve_on_the_minimal_model() {
    for (file, mu) in [
        ("model.toml", "0.3"),
        ("model.toml", "0.8"),
        ("model_damped_even.toml", "0.3"),
        ("model_damped_even.toml", "0.8"),
    ] {
        let m = minimal_2dof(file);
        let base = ["--matrices", m.as_str(), "--mu", mu];
        let (dense, none) = eigenvalues(&base);
        assert!(none.is_null(), "the dense road has no solver summary");
        let what = format!("{file} at mu = {mu}");
        let modal = [&base[..], &["--solver", "modal"]].concat();
        let (s, summary) = eigenvalues(&modal);
        assert_same(&s, &dense, 1e-9, &format!("modal, {what}"));
        assert_certified(&summary, dense.len(), 1e-12);
        assert_eq!(summary["reduced_dofs"], 2);
        // The exact road looks in its band and growth window only: the dense modes inside it.
        let exact = [&base[..], &["--solver", "exact", "--band", "0:10"]].concat();
        let (s, summary) = eigenvalues(&exact);
        let (glo, ghi) = (
            summary["growth_window"][0].as_f64().unwrap(),
            summary["growth_window"][1].as_f64().unwrap(),
        );
        let inside: Vec<(f64, f64)> = dense
            .iter()
            .copied()
            .filter(|s| s.0 >= glo && s.0 <= ghi)
            .collect();
        assert!(!inside.is_empty(), "{what}: {dense:?}");
        assert_same(&s, &inside, 1e-9, &format!("exact, {what}"));
        assert_certified(&summary, inside.len(), 1e-10);
        assert_eq!(summary["gaps_hz"].as_array().unwrap().len(), 0, "{summary}");
    }
}

#[test]
fn pod_equals_the_dense_solve_on_the_minimal_model() {
    let m = minimal_2dof("model.toml");
    let base = ["--matrices", m.as_str(), "--mu", "0.3"];
    let (dense, _) = eigenvalues(&base);
    let pod = [&base[..], &["--solver", "pod:2", "--band", "0:1"]].concat();
    let (s, summary) = eigenvalues(&pod);
    assert_same(&s, &dense, 1e-9, "pod:2");
    assert_certified(&summary, dense.len(), 1e-12);
}

#[test]
fn the_text_names_the_solver_and_its_settings() {
    let m = minimal_2dof("model.toml");
    let o = squeal(&[
        "analyze",
        "--matrices",
        &m,
        "--solver",
        "exact",
        "--band",
        "0:1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("solver exact, band 0 to 1 Hz"), "{text}");
    assert!(text.contains("band covered"), "{text}");
    let o = squeal(&["analyze", "--matrices", &m, "--solver", "modal"]);
    assert!(stdout(&o).contains("solver modal, d = 2"), "{}", stdout(&o));
}

/// A usage error (exit 2) whose message contains `needle`.
fn assert_usage<S: AsRef<str>>(args: &[S], needle: &str) {
    let args: Vec<&str> = args.iter().map(AsRef::as_ref).collect();
    let o = squeal(&args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(needle), "{args:?}: {e}");
}

#[test]
fn a_sparse_solver_on_a_beam_brake_is_a_usage_error() {
    assert_usage(&["analyze", "--solver", "modal"], "--matrices");
    assert_usage(
        &[
            "analyze",
            "--brake",
            "appendix-b",
            "--solver",
            "exact",
            "--band",
            "0:100",
        ],
        "need a brake given as matrices",
    );
}

#[test]
fn bad_solver_flags_are_usage_errors_naming_the_flag() {
    let m = minimal_2dof("model.toml");
    let with = |extra: &[&'static str]| -> Vec<String> {
        ["analyze", "--matrices", m.as_str()]
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    };
    for band in ["3:1", "1", "a:2", "-1:2", "0:inf"] {
        assert_usage(&with(&["--solver", "exact", "--band", band]), "--band");
    }
    assert_usage(&with(&["--solver", "exact"]), "--band");
    assert_usage(&with(&["--solver", "lanczos"]), "--solver");
    assert_usage(&with(&["--solver", "pod:0", "--band", "0:1"]), "--solver");
    assert_usage(&with(&["--modes", "2"]), "--modes");
    assert_usage(&with(&["--band", "0:1"]), "--band");
    assert_usage(
        &with(&["--solver", "modal", "--modes", "3"]),
        "3 modes of a 2-dof",
    );
}

/// The DEVX6 data folder: `SQUEAL_DEVX6_DIR`, `SQUEAL_SHARED/fe/devx6`, or `../shared/fe/devx6`
/// beside the repository.
fn devx6_dir() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::var_os("SQUEAL_DEVX6_DIR")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("SQUEAL_SHARED").map(|s| PathBuf::from(s).join("fe/devx6")))
        .unwrap_or_else(|| root.join("../shared/fe/devx6"));
    if dir.join("K1.mtx").is_file() {
        Some(dir)
    } else {
        eprintln!("SKIP: DEVX6 test data not found at {}", dir.display());
        None
    }
}

/// `examples/devx6.toml` with its data folder replaced by the one found, in a scratch folder.
fn devx6_manifest(test: &str) -> Option<String> {
    let dir = devx6_dir()?;
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/devx6.toml"))
            .expect("examples/devx6.toml");
    let text = text.replace("../../shared/fe/devx6", &dir.display().to_string());
    Some(
        write(&scratch(test), "devx6.toml", &text)
            .display()
            .to_string(),
    )
}

#[test]
fn devx6_exact_finds_the_squeal_at_785_and_2769_hz() {
    let Some(manifest) = devx6_manifest("solver-devx6") else {
        return;
    };
    let args = [
        "analyze",
        "--json",
        "--matrices",
        &manifest,
        "--solver",
        "exact",
        "--band",
        "0:3200",
    ];
    let doc = json(&args);
    let modes = doc["modes"].as_array().unwrap();
    let unstable: Vec<f64> = modes
        .iter()
        .filter(|m| m["class"] == "unstable")
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert_eq!(unstable.len(), 2, "{unstable:?}");
    assert!((unstable[0] - 785.0).abs() < 1.0, "{unstable:?}");
    assert!((unstable[1] - 2769.2).abs() < 1.0, "{unstable:?}");
    let summary = &doc["solver"];
    assert_eq!(summary["gaps_hz"].as_array().unwrap().len(), 0, "{summary}");
    assert_certified(summary, modes.len(), 1e-10);
    // The mode at 816.6 Hz grows at about 1e-4 1/s: zero to its certified accuracy.
    let near_816 = modes
        .iter()
        .position(|m| (m["frequency_hz"].as_f64().unwrap() - 816.6).abs() < 0.5)
        .expect("a mode at 816.6 Hz");
    assert_eq!(summary["certificates"][near_816]["class"], "neutral");
}

#[test]
fn a_truncated_modal_basis_is_certified_worse_and_the_cutoff_counts_modes() {
    let m = minimal_2dof("model.toml");
    let base = ["--matrices", m.as_str(), "--mu", "0.3", "--solver", "modal"];
    // The real modes of K0 are at 0.147 and 0.204 Hz: a 0.18 Hz cut-off takes one, 1 Hz both.
    for (cutoff, d) in [("0.18", 1), ("1", 2)] {
        let (_, summary) = eigenvalues(&[&base[..], &["--modal-cutoff", cutoff]].concat());
        assert_eq!(summary["reduced_dofs"], d, "{summary}");
    }
    // One mode of two cannot reproduce the coupled pair: its backward error says so.
    let (s, summary) = eigenvalues(&[&base[..], &["--modes", "1"]].concat());
    assert_eq!(s.len(), 1);
    let e = summary["certificates"][0]["backward_error"]
        .as_f64()
        .unwrap();
    assert!(e > 1e-6, "a 1-mode basis of the coupled 2-dof model: {e:e}");
}

#[test]
fn devx6_modal_300_agrees_with_exact_and_says_what_it_cannot_decide() {
    let Some(manifest) = devx6_manifest("solver-devx6-modal") else {
        return;
    };
    let base = ["--matrices", manifest.as_str(), "--band", "0:3200"];
    let (exact, _) = eigenvalues(&[&base[..], &["--solver", "exact"]].concat());
    let (modal, summary) =
        eigenvalues(&[&base[..], &["--solver", "modal", "--modes", "300"]].concat());
    assert_eq!(summary["reduced_dofs"], 300);
    // The projection's accuracy (model-core's DEVX6 test): 1e-3 relative where |Re s| > 1.
    for e in exact.iter().filter(|e| e.0.abs() > 1.0) {
        let near = modal
            .iter()
            .map(|m| (m.0 - e.0).hypot(m.1 - e.1))
            .fold(f64::INFINITY, f64::min);
        assert!(near <= 1e-3 * e.0.hypot(e.1), "{e:?} off by {near}");
    }
    // Its bounds are far wider than the growth rates: no mode is called stable or unstable.
    for c in summary["certificates"].as_array().unwrap() {
        assert_eq!(c["class"], "unresolved", "{c}");
    }
}
