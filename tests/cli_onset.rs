//! End-to-end tests of `squeal onset`: the minimal 2-dof model of Hoffmann et al. against its
//! closed forms (docs/model.md section 9.1), the brake's merges, the stability boundary.

mod support;
use support::*;

fn example(file: &str) -> String {
    format!(
        "{}/examples/minimal_2dof/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The first onset of `mu` from 0 to 1 of a manifest, from `--json`.
fn first_onset(manifest: &str) -> f64 {
    let m = example(manifest);
    let doc = json(&["onset", "--matrices", &m, "--to", "1", "--json"]);
    assert!(doc["unstable_at_start"].as_array().unwrap().is_empty());
    doc["onsets"][0]["value"].as_f64().expect("an onset")
}

#[test]
fn minimal_model_onsets_hold_the_closed_forms_to_1e_6() {
    // Undamped: mu0 = (k12 + (k11 - k22)^2 / (4 k21)) / kn with k11 = 1, k12 = k21 = 0.3,
    // k22 = 1.5, kn = 1; damped: the Hurwitz condition of the characteristic quartic.
    let mu0 = (0.3 + 0.25f64 / 1.2) / 1.0;
    let got = first_onset("model.toml");
    assert!((got - mu0).abs() < 1e-6, "{got} vs {mu0}");
    let m = example("model.toml");
    let doc = json(&["onset", "--matrices", &m, "--to", "1", "--json"]);
    let o = &doc["onsets"][0];
    assert_eq!(o["merges_with"], 2, "{o}");
    assert!(o.get("nodal_diameters").is_none(), "no disc: {o}");
    for (manifest, want) in [
        ("model_damped_even.toml", 0.51875),
        ("model_damped_uneven.toml", 0.368919),
        ("model_damped_first.toml", 0.3),
    ] {
        let got = first_onset(manifest);
        assert!((got - want).abs() < 1e-6, "{manifest}: {got} vs {want}");
    }
}

#[test]
fn brake_onsets_list_the_8_diameter_merge() {
    let doc = json(&["onset", "--to", "0.4", "--steps", "21", "--json"]);
    assert_eq!(doc["coefficient"], "mu");
    let onsets = doc["onsets"].as_array().unwrap();
    let eight = onsets
        .iter()
        .find(|o| o["nodal_diameters"] == 8)
        .expect("the 8-diameter pair turns unstable below 0.4");
    let mu = eight["value"].as_f64().unwrap();
    assert!((0.15..0.25).contains(&mu), "{eight}");
    assert!((eight["frequency_hz"].as_f64().unwrap() - 11_300.0).abs() < 200.0);
    assert!(eight["merges_with"].is_u64());
    // Sorted from `from` on.
    let values: Vec<f64> = onsets
        .iter()
        .map(|o| o["value"].as_f64().unwrap())
        .collect();
    assert!(values.windows(2).all(|w| w[0] <= w[1]), "{values:?}");
    let text =
        String::from_utf8(squeal(&["onset", "--to", "0.4", "--steps", "21"]).stdout).unwrap();
    assert!(text.contains("merge with"), "{text}");
}

#[test]
fn stability_boundary_against_a_second_coefficient() {
    let dir = std::env::temp_dir().join(format!("squeal-onset-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("boundary.svg");
    let _ = std::fs::remove_file(&svg);
    let args = [
        "onset",
        "--to",
        "0.4",
        "--steps",
        "21",
        "--vs",
        "k_p6:2e9:4e9:3",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
    ];
    let doc = json(&args);
    assert_eq!(doc["vs"], "k_p6");
    assert_eq!(doc["vs_values"].as_array().unwrap().len(), 3);
    let eight = doc["branches"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["nodal_diameters"] == 8)
        .expect("an 8-diameter branch");
    assert_eq!(eight["points"].as_array().unwrap().len(), 3, "{eight}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // The plot exists now: a second run is refused before any solve.
    let o = squeal(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn bad_onset_arguments_exit_2() {
    for args in [
        &["onset", "--from", "0.3", "--to", "0.3"][..],
        &["onset", "--param", "nope"],
        &["onset", "--vs", "mu:0:1:3"],
        &["onset", "--plot", "x.svg"],
        &["onset", "--from", "-0.2", "--to", "0"],
        &["onset", "--steps", "1"],
    ] {
        let o = squeal(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).is_empty());
    }
}

#[test]
fn paradox_lowers_the_8_diameter_onset_on_every_path() {
    let doc = json(&[
        "onset",
        "--paradox",
        "--from",
        "0.15",
        "--to",
        "0.25",
        "--steps",
        "11",
        "--ratios",
        "0,1e-4",
        "--json",
    ]);
    let paths = doc["paths"].as_array().unwrap();
    let names: Vec<&str> = paths.iter().map(|p| p["path"].as_str().unwrap()).collect();
    assert_eq!(names, ["even", "disc only", "pads only"]);
    for p in paths {
        let eight = p["branches"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["nodal_diameters"] == 8)
            .expect("the 8-diameter pair");
        let points = eight["points"].as_array().unwrap();
        let at = |zeta: f64| {
            points
                .iter()
                .find(|q| q["at"].as_f64() == Some(zeta))
                .map(|q| q["onset"]["value"].as_f64().unwrap())
                .expect("an onset")
        };
        // Small damping, however spread, lowers the onset below the undamped coalescence.
        assert!(at(1e-4) < at(0.0) - 1e-3, "{}: {eight}", p["path"]);
    }
    let o = squeal(&["onset", "--ratios", "0,1e-3"]);
    assert_eq!(o.status.code(), Some(2), "--ratios needs --paradox");
}
