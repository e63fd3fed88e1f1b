//! End-to-end tests of the study commands: `squeal mechanisms`, `convergence`, `sensitivity`, `map`.

mod support;
use support::*;

#[test]
fn mechanisms_kld_drives_the_squeal_kff_does_not() {
    let o = squeal(&["mechanisms"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains(
            "Unstable modes: 5 with all terms, 5 with K_FF (follower forces) removed, 0 with K_LD"
        ),
        "{text}"
    );
    let ratio: f64 = text
        .split("||K_FF|| / ||K_LD|| = ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .expect("the norm ratio")
        .parse()
        .unwrap();
    assert!((ratio / 1.18625e-4 - 1.0).abs() < 1e-4, "{ratio}");
    assert!(text.contains("Conclusion: the lining-deformation moments K_LD cause the squeal"));

    let doc = json(&["mechanisms", "--json"]);
    let n = |k: &str| doc[k].as_array().unwrap().len();
    assert_eq!(n("full"), 5);
    assert_eq!(n("without_follower_force"), 5);
    assert_eq!(n("without_lining_deformation"), 0);
    let r = doc["norm_ratio"].as_f64().unwrap();
    assert!((r / 1.18625e-4 - 1.0).abs() < 1e-4, "{r}");
    let e = &doc["entries"];
    assert!(e["mean"].as_f64().unwrap() < e["max"].as_f64().unwrap());
    assert!(e["max"].as_f64().unwrap() < 1.0);
}

#[test]
fn convergence_of_the_11_25_khz_mode_in_disc_functions() {
    let o = squeal(&["convergence", "--body", "disc", "--counts", "20,30"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    // The block of the mode near 11.25 kHz: its row at 30 functions has the change from 20.
    let block = text
        .split("\nMode at ")
        .skip(1)
        .find(|b| {
            let f: f64 = b.split_whitespace().next().unwrap().parse().unwrap();
            (f - 11_250.0).abs() < 150.0
        })
        .unwrap_or_else(|| panic!("no mode near 11.25 kHz:\n{text}"));
    let row: Vec<&str> = block
        .lines()
        .find(|l| l.trim_start().starts_with("30 "))
        .expect("the row at 30 functions")
        .split_whitespace()
        .collect();
    // functions, frequency, change %, growth, change %
    let change: f64 = row[2].parse().unwrap();
    assert!(change.abs() < 0.05, "{change} % from 20 to 30: {block}");
    let growth: f64 = row[3].parse().unwrap();
    assert!(growth > 0.0, "{block}");

    let doc = json(&[
        "convergence",
        "--body",
        "disc",
        "--counts",
        "30,20",
        "--json",
    ]);
    assert_eq!(doc["counts"], serde_json::json!([20, 30]));
    assert_eq!(doc["dofs"][1], 76);
    let m = doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| (m["frequency_hz"][1].as_f64().unwrap() - 11_250.0).abs() < 150.0)
        .expect("the 11.25 kHz mode in JSON");
    let f: Vec<f64> = m["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!((f[1] - f[0]).abs() / f[1] < 5e-4, "{f:?}");
}

#[test]
fn convergence_rejects_unknown_bodies_and_odd_disc_counts() {
    let o = squeal(&["convergence", "--body", "rotor", "--counts", "4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("rotor"), "{}", stderr(&o));
    let o = squeal(&["convergence", "--counts", "21"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn sensitivity_ranks_mu_for_the_6487_hz_mode() {
    let o = squeal(&["sensitivity", "--mode", "6487"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("Mode "), "{text}");
    assert!(text.contains("UNSTABLE"), "{text}");
    let doc = json(&["sensitivity", "--mode", "6487", "--json"]);
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 1);
    let m = &modes[0];
    assert!((m["frequency_hz"].as_f64().unwrap() - 6487.0).abs() < 50.0);
    let effects = m["effects"].as_array().unwrap();
    let names: Vec<&str> = effects
        .iter()
        .map(|e| e["coefficient"].as_str().unwrap())
        .collect();
    let mu = names.iter().position(|&n| n == "mu").expect("mu listed");
    assert!(mu < 3, "mu ranks {} on growth: {names:?}", mu + 1);
    // More friction, more growth.
    assert!(effects[mu]["growth_per_relative"].as_f64().unwrap() > 0.0);

    // Without --mode: every unstable mode.
    let all = json(&["sensitivity", "--json"]);
    assert_eq!(all["modes"].as_array().unwrap().len(), 5);
}

#[test]
fn map_has_no_growth_without_friction() {
    let o = squeal(&["map", "--x", "mu:0:0.35:3", "--y", "k_p6:1e9:3e9:2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("3 x 2 grid of mu (columns) and k_p6 (rows)"),
        "{text}"
    );
    let o = squeal(&[
        "map",
        "--x",
        "mu:0:0.35:3",
        "--y",
        "k_p6:1e9:3e9:2",
        "--csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("mu,k_p6,max_growth,frequency_hz,unstable")
    );
    // Stable cells have no frequency (an empty cell), unstable ones a number (issue 8: a stable
    // cell used to get the bogus frequency of some round-off mode).
    let rows: Vec<Vec<Option<f64>>> = lines
        .map(|l| l.split(',').map(|c| c.parse().ok()).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    for r in &rows {
        let [x, _, growth, freq, unstable] = r[..] else {
            panic!("{r:?}")
        };
        let (x, growth, unstable) = (x.unwrap(), growth.unwrap(), unstable.unwrap());
        if x == 0.0 {
            assert!(growth.abs() < 1e-3 && unstable == 0.0, "{r:?}");
        }
        if x == 0.35 {
            assert!(growth > 100.0 && unstable > 0.0, "{r:?}");
        }
        assert_eq!(freq.is_some(), unstable > 0.0, "{r:?}");
        if let Some(f) = freq {
            assert!(f > 0.0 && f < 20_000.0, "{r:?}");
        }
    }
}

#[test]
fn map_writes_a_heat_map() {
    let dir = std::env::temp_dir().join(format!("squeal-cli-studies-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("map.svg");
    let o = squeal(&[
        "map",
        "--x",
        "mu:0.2:0.4:2",
        "--y",
        "k_p6:2e9:3e9:2",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("<rect"));
    assert!(stdout(&o).contains("Heat map written to"));
}

#[test]
fn map_rejects_bad_axes_naming_the_value() {
    for (flag, bad) in [
        ("--x", "mu:0:zero:3"),
        ("--x", "mu:0:0.7"),
        ("--y", "k_p6:1e9:3e9:0"),
    ] {
        let o = squeal(&["map", flag, bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains(bad), "{bad}: {}", stderr(&o));
    }
    let o = squeal(&["map", "--x", "nope:0:1:2", "--y", "mu:0:0.3:2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("nope"), "{}", stderr(&o));
}

#[test]
fn map_json_has_no_frequency_for_stable_cells() {
    let doc = json(&[
        "map",
        "--x",
        "mu:0:0.35:2",
        "--y",
        "k_p6:1e9:3e9:2",
        "--json",
    ]);
    for c in doc["cells"].as_array().unwrap() {
        assert!(c["max_growth"].is_f64(), "{c}");
        let unstable = c["unstable"].as_u64().unwrap();
        assert_eq!(c["frequency_hz"].is_null(), unstable == 0, "{c}");
    }
}

#[test]
fn studies_without_csv_or_plot_say_so() {
    for args in [
        &["mechanisms", "--csv"][..],
        &["convergence", "--plot", "x.svg"],
        &["sensitivity", "--plot", "x.svg"],
        &["shapes", "--mode", "6452", "--json"],
    ] {
        let o = squeal(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn sensitivity_csv_has_a_header_and_one_row_per_coefficient() {
    let o = squeal(&["sensitivity", "--mode", "6487", "--csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..4],
        [
            "mode",
            "mode_frequency_hz",
            "mode_growth_rate",
            "coefficient"
        ]
    );
    let rows: Vec<&str> = lines.collect();
    assert!(
        rows.iter().any(|r| r.split(',').nth(3) == Some("mu")),
        "{text}"
    );
    assert!(
        rows.iter().all(|r| r.split(',').count() == header.len()),
        "{text}"
    );
}

#[test]
fn map_refuses_invalid_coefficient_values_before_solving() {
    let o = squeal(&["map", "--x", "mu:-0.2:0.2:3", "--y", "k_p6:1e9:3e9:2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("-0.2"), "{}", stderr(&o));
}

/// The mechanism split solves with the damping, as `analyze` does: on the 2-dof example damped
/// in its first mode, at mu = 0.4, both find one unstable mode (the undamped split found none).
#[test]
fn mechanisms_all_terms_equals_analyze_with_damping() {
    let m = "examples/minimal_2dof/model_damped_first.toml";
    let a = json(&["analyze", "--matrices", m, "--mu", "0.4", "--json"]);
    let s = json(&["mechanisms", "--matrices", m, "--mu", "0.4", "--json"]);
    let unstable = a["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["unstable"] == true)
        .count();
    assert_eq!(unstable, 1, "{a}");
    assert_eq!(s["full"].as_array().unwrap().len(), unstable, "{s}");
    let text = stdout(&squeal(&["mechanisms", "--matrices", m, "--mu", "0.4"]));
    assert!(text.contains("Unstable modes: 1 with all terms"), "{text}");
}

/// Every line of an error: at most 4 lines of at most 160 characters.
fn short(e: &str) {
    assert!(e.lines().count() <= 4, "{e}");
    assert!(e.lines().all(|l| l.chars().count() <= 160), "{e}");
}

/// A misspelt coefficient gets the did-you-mean and the pointer to `squeal coefficients`,
/// which lists every name grouped, with units, values and rules.
#[test]
fn coefficients_are_listed_and_an_unknown_one_points_there() {
    let o = squeal(&["sweep", "--param", "kp6", "--steps", "3"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("did you mean `k_p6`?") && e.contains("squeal coefficients"),
        "{e}"
    );
    short(&e);
    let o = squeal(&["coefficients"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    for want in [
        "49 runtime coefficients",
        "Parameters:",
        "Body `disc` (disc):",
        "bodies.disc.ei",
        "N m^2",
        "finite and > 0",
        "used by linings[0].friction, linings[1].friction",
        "Spring 4: `outer` to `ground`, 1 position:",
    ] {
        assert!(t.contains(want), "`{want}` not in:\n{t}");
    }
    // The value shown is the model's: `--mu` changes it.
    let t = stdout(&squeal(&["coefficients", "--mu", "0.5"]));
    assert!(
        t.lines()
            .any(|l| l.trim_start().starts_with("mu ") && l.contains("0.5")),
        "{t}"
    );
    let t = stdout(&squeal(&[
        "coefficients",
        "--matrices",
        "examples/minimal_2dof/model.toml",
    ]));
    assert!(
        t.contains("Coefficients of the matrix parts") && t.contains("mu"),
        "{t}"
    );
}

/// Bounds and rules of issue 18, reliability 10: each refused with the flag or field named.
#[test]
fn bounds_and_rules_are_refused_with_the_input_named() {
    let ratios = vec!["0.001"; 65].join(",");
    let o = squeal(&["onset", "--paradox", "--ratios", &ratios]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--ratios") && stderr(&o).contains("64"),
        "{}",
        stderr(&o)
    );
    short(&stderr(&o));
    let m = "examples/minimal_2dof/model.toml";
    let o = squeal(&["analyze", "--matrices", m, "--mu", "-0.3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(">= 0"), "{}", stderr(&o));
}

/// A 1-dof model with `M = K = 1e-300`: the sensitivity's denominator `2 s M` squares below
/// the smallest double; the table shows numbers, not NaN.
#[test]
fn sensitivity_of_a_tiny_mass_is_not_nan() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("tiny_mass");
    std::fs::create_dir_all(&dir).unwrap();
    let one = |x: &str| format!("%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 {x}\n");
    std::fs::write(dir.join("M.mtx"), one("1e-300")).unwrap();
    std::fs::write(dir.join("K.mtx"), one("1e-300")).unwrap();
    std::fs::write(dir.join("Kmu.mtx"), one("1e-300")).unwrap();
    let manifest = dir.join("m.toml");
    std::fs::write(
        &manifest,
        "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n[[parts]]\ncoefficient = \"mu\"\nvalue = 0.3\nstiffness = \"Kmu.mtx\"\n",
    )
    .unwrap();
    let o = squeal(&[
        "sensitivity",
        "--matrices",
        manifest.to_str().unwrap(),
        "--mode",
        "0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("NaN"), "{}", stdout(&o));
}
