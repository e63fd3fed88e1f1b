//! End-to-end tests of the `squeal` binary: run it, read what it prints.

mod support;
use support::*;

use std::path::PathBuf;
use std::process::Command;

/// `(frequency, nodal diameters)` of every row of the unstable table.
fn unstable_rows(text: &str) -> Vec<(f64, usize)> {
    let section = text
        .split("Unstable modes")
        .nth(1)
        .expect("an unstable section")
        .split("\n\n")
        .next()
        .unwrap();
    section
        .lines()
        .filter(|l| l.trim_start().starts_with('*'))
        .map(|l| {
            let cells: Vec<&str> = l.split_whitespace().collect();
            // *, #, frequency, growth, damping, nodal diameters, D, wave, residual
            (cells[2].parse().unwrap(), cells[5].parse().unwrap())
        })
        .collect()
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("squeal-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn near(rows: &[(f64, usize)], hz: f64, nd: usize) -> bool {
    rows.iter()
        .any(|&(f, k)| k == nd && (f - hz).abs() <= 0.01 * hz)
}

#[test]
fn default_analyze_lists_the_papers_squeal() {
    let o = squeal(&["analyze"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("66 dofs"), "{text}");
    assert!(text.contains("mu = 0.35"), "{text}");
    assert!(text.contains("paper moment form"), "{text}");
    let rows = unstable_rows(&text);
    assert!(
        near(&rows, 6452.0, 6),
        "no 6-diameter mode near 6452 Hz: {rows:?}"
    );
    assert!(
        near(&rows, 11243.0, 8),
        "no 8-diameter mode near 11243 Hz: {rows:?}"
    );
    // The unstable table comes before the full one.
    assert!(text.find("Unstable modes").unwrap() < text.find("All modes").unwrap());
}

#[test]
fn json_has_every_mode_with_small_residuals() {
    let doc = json(&["analyze", "--json"]);
    let modes = doc["modes"].as_array().expect("modes array");
    assert_eq!(modes.len(), 66);
    assert_eq!(doc["model"]["dofs"], 66);
    assert_eq!(doc["model"]["mu"], 0.35);
    assert_eq!(doc["model"]["form"], "paper");
    for m in modes {
        let r = m["residual"].as_f64().expect("residual");
        assert!(r < 1e-10, "residual {r} in {m}");
        for key in [
            "frequency_hz",
            "growth_rate",
            "damping_ratio",
            "unstable",
            "nodal_diameters",
            "direction",
        ] {
            assert!(m.get(key).is_some(), "{key} missing in {m}");
        }
        assert!(m["s"]["re"].is_f64() && m["s"]["im"].is_f64());
    }
    let unstable = modes.iter().filter(|m| m["unstable"] == true).count();
    assert_eq!(doc["model"]["unstable_count"], unstable);
    let six = modes.iter().any(|m| {
        m["unstable"] == true
            && m["nodal_diameters"] == 6
            && (m["frequency_hz"].as_f64().unwrap() - 6452.0).abs() < 64.52
            && m["direction"].as_f64().unwrap() > 0.0
    });
    assert!(six, "no forward 6-diameter unstable mode near 6452 Hz");
}

#[test]
fn no_friction_no_squeal() {
    let o = squeal(&["analyze", "--mu", "0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("0 unstable"), "{text}");
    assert!(text.contains("No unstable modes"), "{text}");
    let doc = json(&["analyze", "--mu", "0", "--json"]);
    assert_eq!(doc["model"]["unstable_count"], 0);
    assert_eq!(doc["model"]["mu"], 0.0);
}

#[test]
fn spec_round_trips_and_analyzes_like_the_built_in() {
    let o = squeal(&["spec", "--brake", "calibrated"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = temp_file("calibrated.toml", &stdout(&o));
    let from_file = json(&["analyze", "--spec", path.to_str().unwrap(), "--json"]);
    let built_in = json(&["analyze", "--json"]);
    assert_eq!(from_file["modes"], built_in["modes"]);
    assert_eq!(from_file["model"]["source"], path.to_str().unwrap());
}

#[test]
fn example_spec_is_the_calibrated_brake() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/heavy_vehicle.toml");
    let from_file = json(&["analyze", "--spec", example, "--json"]);
    let built_in = json(&["analyze", "--json"]);
    assert_eq!(from_file["modes"], built_in["modes"]);
}

#[test]
fn bad_spec_names_the_field_and_value() {
    let o = squeal(&["spec"]);
    let text = stdout(&o).replacen("length = 0.25", "length = -0.25", 1);
    assert!(
        text.contains("length = -0.25"),
        "pad length not found in the spec"
    );
    let path = temp_file("bad.toml", &text);
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains(path.to_str().unwrap()), "{err}");
    assert!(err.contains("bodies.outer.length"), "{err}");
    assert!(err.contains("-0.25"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.stdout.is_empty());
}

#[test]
fn unparsable_spec_and_missing_file_exit_2() {
    let path = temp_file("garbage.toml", "name = \"x\"\nbodies = 3\nwheels = 4\n");
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a valid brake spec"),
        "{}",
        stderr(&o)
    );
    let o = squeal(&["analyze", "--spec", "/nonexistent/brake.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/nonexistent/brake.toml"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn negative_mu_is_a_problem_not_a_panic() {
    let o = squeal(&["analyze", "--mu", "-0.1"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("mu") && err.contains("-0.1"), "{err}");
}

#[test]
fn unknown_brake_is_a_clap_error() {
    let o = squeal(&["analyze", "--brake", "drum"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("invalid value 'drum'"), "{err}");
    assert!(
        err.contains("calibrated") && err.contains("appendix-b"),
        "{err}"
    );
}

#[test]
fn brake_and_spec_conflict() {
    let o = squeal(&["analyze", "--brake", "appendix-b", "--spec", "x.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

#[test]
fn consistent_form_and_appendix_b_run() {
    let doc = json(&["analyze", "--form", "consistent", "--json"]);
    assert_eq!(doc["model"]["form"], "consistent");
    let doc = json(&["analyze", "--brake", "appendix-b", "--json"]);
    assert_eq!(doc["model"]["source"], "appendix-b");
    assert_eq!(doc["modes"].as_array().unwrap().len(), 66);
}

#[test]
fn sweep_finds_the_8_diameter_merge_near_mu_0_2() {
    let doc = json(&[
        "sweep", "--from", "0", "--to", "0.4", "--steps", "21", "--json",
    ]);
    assert_eq!(doc["coefficient"], "mu");
    let merge = doc["coalescences"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["kind"] == "merge" && (c["frequency_hz"].as_f64().unwrap() - 11300.0).abs() < 200.0
        })
        .expect("a merge near 11.3 kHz");
    let mu = merge["value"].as_f64().unwrap();
    assert!((0.15..0.25).contains(&mu), "merge at mu = {mu}");
    let tracks = doc["tracks"].as_array().unwrap();
    assert_eq!(tracks.len(), 66);
    let values = doc["values"].as_array().unwrap().len();
    assert!(tracks
        .iter()
        .all(|t| t["s"].as_array().unwrap().len() == values));
}

#[test]
fn sweep_writes_csv_tables_and_plots() {
    let dir = temp_file("x", "").parent().unwrap().to_path_buf();
    let svg = dir.join("locus.svg");
    let png = dir.join("locus.png");
    let o = squeal(&[
        "sweep",
        "--to",
        "0.3",
        "--steps",
        "7",
        "--csv",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("mu,on_grid,track,s_re,s_im,frequency_hz"));
    assert!(lines.count() >= 7 * 66);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let o = squeal(&[
        "sweep",
        "--to",
        "0.3",
        "--steps",
        "7",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("Modes that turn unstable"));
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    assert!(
        o.stderr.is_empty(),
        "progress must stay hidden off a terminal: {}",
        stderr(&o)
    );
}

#[test]
fn sweep_rejects_unknown_coefficients_and_plot_formats() {
    let o = squeal(&["sweep", "--param", "nope", "--steps", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("nope") && stderr(&o).contains("mu"),
        "{}",
        stderr(&o)
    );
    let o = squeal(&["sweep", "--steps", "3", "--plot", "locus.gif"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(".svg or .png"), "{}", stderr(&o));
}

#[test]
fn shapes_of_the_6_diameter_squeal() {
    let png = temp_file("y", "").parent().unwrap().join("shapes.png");
    let o = squeal(&["shapes", "--mode", "6452", "--plot", png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("UNSTABLE") && text.contains("6 nodal diameters"),
        "{text}"
    );
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let o = squeal(&[
        "shapes", "--mode", "6452", "--phases", "2", "--points", "5", "--csv",
    ]);
    let csv = stdout(&o);
    assert!(csv.starts_with("body,phase,x,w\n"));
    assert!(csv.lines().any(|l| l.starts_with("outer,")));
}

/// A fresh directory for one test's files.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("squeal-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The example spec with the `n`-th (0-based) occurrence of `from` replaced by `to`.
fn spec_with(n: usize, from: &str, to: &str) -> String {
    let o = squeal(&["spec"]);
    let text = stdout(&o);
    let at = text
        .match_indices(from)
        .nth(n)
        .unwrap_or_else(|| panic!("`{from}` #{n} not in the spec"))
        .0;
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

#[test]
fn a_device_as_spec_ends_at_once_with_exit_2() {
    let o = squeal(&["analyze", "--spec", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    let dir = temp_dir("devzero");
    let o = squeal(&["analyze", "--spec", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "a directory: {}", stderr(&o));
}

#[test]
fn toml_type_errors_name_the_body_and_field_and_all_are_shown() {
    // The second `functions = 20` is the outer pad's; the first `length = 0.25` a pad's too.
    let text =
        spec_with(1, "functions = 20", "functions = 20.5").replacen("thickness =", "thicknes =", 1);
    let path = temp_file("typed.toml", &text);
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("bodies.outer.functions: expected an integer >= 0, got 20.5"),
        "{err}"
    );
    // The unknown key in another body is reported in the same run, with a suggestion.
    assert!(
        err.contains("unknown field `thicknes` (did you mean `thickness`?)"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn unknown_top_level_keys_get_a_suggestion() {
    let text = spec_with(0, "[[linings]]", "[[lining]]");
    let path = temp_file("lining.toml", &text);
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("`lining` (did you mean `linings`?)"), "{err}");
}

#[test]
fn plots_never_overwrite_without_force_and_never_an_input() {
    let dir = temp_dir("overwrite");
    let plot = dir.join("locus.svg");
    std::fs::write(&plot, "mine").unwrap();
    let p = plot.to_str().unwrap();
    let o = squeal(&["sweep", "--steps", "3", "--to", "0.1", "--plot", p]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&plot).unwrap(), "mine");
    let o = squeal(&[
        "sweep", "--steps", "3", "--to", "0.1", "--plot", p, "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));

    // The spec itself, renamed .svg so only the input rule can refuse it, even with --force.
    let spec = dir.join("brake.svg");
    std::fs::write(&spec, stdout(&squeal(&["spec"]))).unwrap();
    let s = spec.to_str().unwrap();
    let o = squeal(&[
        "sweep", "--spec", s, "--steps", "3", "--to", "0.1", "--plot", s, "--force",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("input"), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&spec)
        .unwrap()
        .contains("[[bodies]]"));
}

#[test]
fn bad_plot_paths_are_refused_before_computing() {
    let dir = temp_dir("badpath");
    let missing = dir.join("no/such/dir/map.svg");
    for args in [
        vec!["map", "--plot", missing.to_str().unwrap()],
        vec!["map", "--plot", "map.pdf"],
        vec!["shapes", "--mode", "6452", "--plot", dir.to_str().unwrap()],
    ] {
        let o = squeal(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn negative_friction_in_a_sweep_is_refused_naming_the_value() {
    let o = squeal(&["sweep", "--from", "-0.2", "--to", "0", "--steps", "3"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("mu") && err.contains("-0.2"), "{err}");
    assert!(err.contains("rotation"), "{err}");
    assert!(o.stdout.is_empty());
}

#[test]
fn zero_bending_stiffness_in_a_sweep_is_refused_naming_the_coefficient() {
    let o = squeal(&[
        "sweep",
        "--param",
        "bodies.disc.ei",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("bodies.disc.ei") && err.contains("0"), "{err}");
}

#[test]
fn unknown_sweep_coefficients_get_a_suggestion() {
    let o = squeal(&["sweep", "--param", "k_p7", "--steps", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean `k_p6`?"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn flag_values_are_validated() {
    for args in [
        &["shapes", "--mode", "nan"][..],
        &["shapes", "--mode", "-5"],
        &["sensitivity", "--mode", "inf"],
        &["analyze", "--mu", "nan"],
        &["sweep", "--steps", "0"],
        &["sweep", "--steps", "3", "--from", "0.2", "--to", "0.2"],
        &["sweep", "--to", "inf"],
        &["sweep", "--band", "5:1"],
        &["spec", "--mu", "-1"],
    ] {
        let o = squeal(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
        assert!(!stderr(&o).contains("panicked"), "{args:?}");
    }
}

#[test]
fn analyze_csv_has_the_struct_header_and_one_row_per_mode() {
    let o = squeal(&["analyze", "--csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("index,frequency_hz,growth_rate,damping_ratio,unstable,nodal_diameters,direction,wave,residual,error_bound,class")
    );
    assert_eq!(lines.count(), 66);
    let o = squeal(&["analyze", "--csv", "-u"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 5, "{text}");
    assert!(
        rows.iter().all(|r| r.split(',').nth(4) == Some("true")),
        "{text}"
    );
}

#[test]
fn json_holds_no_null_where_a_number_is_documented() {
    // Keys documented as "null when ...": everything else must be a number, string or bool.
    use support::nullable::NULLABLE;
    fn walk(v: &serde_json::Value, key: &str, path: &str) {
        match v {
            serde_json::Value::Null => {
                assert!(NULLABLE.contains(&key), "null at {path}")
            }
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| walk(x, key, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => o
                .iter()
                .for_each(|(k, x)| walk(x, k, &format!("{path}.{k}"))),
            _ => {}
        }
    }
    for args in [
        &["analyze", "--json"][..],
        &["analyze", "--mu", "0", "--json"],
        &["mechanisms", "--json"],
        &["mechanisms", "--mu", "0", "--json"],
        &["sensitivity", "--json"],
        &["convergence", "--counts", "14,20", "--json"],
        &["sweep", "--steps", "5", "--json"],
    ] {
        walk(&json(args), "", "");
    }
}

#[test]
fn analyze_lists_each_parameter_with_its_si_unit() {
    // The units a lining stiffness per length, a spring stiffness, a preload per length, a
    // length and a friction coefficient have (docs/model.md section 6), not the code's table.
    let doc = json(&["analyze", "--json"]);
    let units = &doc["model"]["params_units"];
    assert_eq!(units["k_l"], "N/m^2");
    assert_eq!(units["k_p6"], "N/m");
    assert_eq!(units["n0"], "N/m");
    assert_eq!(units["t"], "m");
    assert_eq!(units["mu"], "-");
    let names = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(names(units), names(&doc["model"]["params"]));
    let o = squeal(&["analyze"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let header = text.lines().nth(1).unwrap();
    assert!(header.starts_with("parameters (SI): "), "{text}");
    assert!(header.contains("k_l = 1.215e10 N/m^2"), "{header}");
    assert!(header.contains("t = 0.0214711 m"), "{header}");
    assert!(header.contains("mu = 0.35,"), "{header}");
}

#[test]
fn three_type_errors_in_two_bodies_are_all_named_in_one_run() {
    // The disc's `mass`, the outer pad's `functions` (the second `functions = 20`) and its
    // `length` (the first `length = 0.25`): serde stops at the first bad field of a body, the
    // reader must not.
    let text = spec_with(1, "functions = 20", "functions = 20.5")
        .replacen("length = 0.25", "length = \"abc\"", 1)
        .replacen("mass = 30.32", "mass = true", 1);
    let path = temp_file("three.toml", &text);
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    for expected in [
        "bodies.outer.functions: expected an integer >= 0, got 20.5",
        "bodies.outer.length: expected a number, got the string \"abc\"",
        "bodies.disc.mass: expected a number or the name of a [[params]] entry",
    ] {
        assert!(err.contains(expected), "`{expected}` not in\n{err}");
    }
    assert_eq!(
        err.lines().filter(|l| l.starts_with("  bodies.")).count(),
        3,
        "{err}"
    );
}

#[test]
fn streamed_json_and_csv_end_quietly_when_the_reader_stops() {
    use std::io::Read;
    for format in ["--json", "--csv"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_squeal"))
            .args(["sweep", "--steps", "400", format])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run squeal");
        let mut head = [0u8; 64];
        child.stdout.take().unwrap().read_exact(&mut head).unwrap();
        // The pipe is closed here (the reader is dropped), long before the document ends.
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{format}: {}", stderr(&o));
        assert!(!stderr(&o).contains("error"), "{format}: {}", stderr(&o));
    }
}

/// The numbers in `text` that are a negative zero (`-0.0`, `-0`, `-0e0`, ...), as written.
fn negative_zeros(text: &str) -> Vec<String> {
    text.split(|c: char| c.is_whitespace() || ",:[]{}\"".contains(c))
        .filter(|t| t.starts_with('-') && t.parse::<f64>() == Ok(0.0))
        .map(str::to_string)
        .collect()
}

#[test]
fn no_json_or_csv_of_the_built_in_brakes_carries_a_negative_zero() {
    assert_eq!(
        negative_zeros("-0.0, 0.0 -0 -1e-3 [-0e0]"),
        ["-0.0", "-0", "-0e0"]
    );
    let minimal = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/minimal_2dof/model.toml"
    );
    let damped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/specs/brakes/heavy_vehicle_damped.toml"
    );
    for args in [
        &["analyze", "--json"][..],
        &["analyze", "--csv"],
        &["analyze", "--brake", "appendix-b", "--json"],
        &["analyze", "--spec", damped, "--json"],
        &["analyze", "--spec", damped, "--csv"],
        &["analyze", "--matrices", minimal, "--json"],
        &["analyze", "--matrices", minimal, "--csv"],
        &["mechanisms", "--json"],
        &["sweep", "--steps", "5", "--json"],
        &["sweep", "--steps", "5", "--csv"],
        &[
            "map",
            "--x",
            "mu:0:0.7:3",
            "--y",
            "k_l:1e10:1.4e10:3",
            "--json",
        ],
        &[
            "map",
            "--x",
            "mu:0:0.7:3",
            "--y",
            "k_l:1e10:1.4e10:3",
            "--csv",
        ],
    ] {
        let o = squeal(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let zeros = negative_zeros(&stdout(&o));
        assert!(zeros.is_empty(), "{args:?}: {} negative zeros", zeros.len());
    }
}

#[test]
fn every_mode_carries_its_error_bound_and_class() {
    let doc = json(&["analyze", "--json"]);
    assert_eq!(doc["model"]["unresolved_count"], 0);
    for m in doc["modes"].as_array().unwrap() {
        let bound = m["error_bound"]
            .as_f64()
            .expect("a finite bound on the brake");
        let s = m["s"]["re"]
            .as_f64()
            .unwrap()
            .hypot(m["s"]["im"].as_f64().unwrap());
        assert!(bound > 0.0 && bound < 1e-9 * s, "{m}");
        let class = m["class"].as_str().unwrap();
        assert_eq!(m["unstable"] == true, class == "unstable", "{m}");
        assert!(class == "unstable" || class == "stable", "{m}");
    }
}

#[test]
fn a_rigid_spring_is_refused_by_name_with_a_rigid_joint_suggested() {
    let o = squeal(&["spec"]);
    let text = stdout(&o).replacen("value = 3e9", "value = 1e30", 1);
    assert!(
        text.contains("1e30"),
        "k_p6 is a parameter of the built-in spec"
    );
    let path = temp_file("rigid_k_p6.toml", &text);
    for command in ["analyze", "sweep"] {
        let o = squeal(&[command, "--spec", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1), "{command}: {}", stdout(&o));
        let err = stderr(&o);
        assert!(err.contains("k_p6 = 1.000e30 N/m"), "{err}");
        assert!(err.contains("rigid"), "{err}");
        assert!(err.lines().count() <= 4, "{err}");
        assert!(err.lines().all(|l| l.chars().count() <= 160), "{err}");
        assert!(o.stdout.is_empty(), "{command}");
    }
}

#[test]
fn close_frequencies_print_apart_and_magnitudes_in_significant_digits() {
    let minimal = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/minimal_2dof/model.toml"
    );
    let o = squeal(&["analyze", "--matrices", minimal]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains(" 0.1592 ") && text.contains(" 0.1949 "),
        "{text}"
    );
    assert!(!text.contains("0.0e0"), "{text}");
    let o = squeal(&["shapes", "--mode", "6452"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let peaks = text.split("mode shape):").nth(1).expect("the peak list");
    for line in peaks.lines().filter(|l| !l.trim().is_empty()) {
        let cell = line.split_whitespace().nth(1).unwrap();
        assert!(!cell.contains('e'), "{line}");
        let digits = cell.trim_start_matches(['0', '.']).replace('.', "");
        assert_eq!(digits.len(), 4, "{line}");
    }
}
