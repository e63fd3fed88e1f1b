//! End-to-end tests of `squeal propensity`: bad scatter declarations exit 2 naming them, the
//! output does not depend on the thread count, merged shards equal one run, CSV rows, Ctrl-C.

mod support;
use support::*;

use std::process::{Command, Output, Stdio};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("squeal-propensity-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `propensity` with `args` and expects exit 2 with every one of `needles` in the message.
fn refused(args: &[&str], needles: &[&str]) {
    let mut all = vec!["propensity", "--samples", "8"];
    all.extend_from_slice(args);
    let o = squeal(&all);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in {err}");
    }
    assert!(longest_digit_run(&err) <= 20, "{args:?}: {err}");
}

/// The longest run of decimal digits in `text` (the largest double printed in full has 309).
fn longest_digit_run(text: &str) -> usize {
    text.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// A short error: at most 4 lines of at most 160 characters, no panic, no 309-digit numbers.
fn short_error(o: &Output) -> String {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.lines().count() <= 4, "{err}");
    assert!(err.lines().all(|l| l.chars().count() <= 160), "{err}");
    // 2^64 - 1 (20 digits) is a count a user may type; the largest double has 309.
    assert!(
        longest_digit_run(&err) <= 20 && !err.contains("e308"),
        "{err}"
    );
    err
}

#[test]
fn bad_scatter_declarations_exit_2_naming_them() {
    refused(
        &["--vary", "mu=normal(0.3,-1)"],
        &["mu=normal(0.3,-1)", "sd = -1"],
    );
    refused(
        &["--vary", "mu=uniform(0.5,0.1)"],
        &["lo = 0.5", "hi = 0.1"],
    );
    refused(&["--vary", "mu=triangular(0.1,0.6,0.5)"], &["mode = 0.6"]);
    refused(&["--vary", "mu=lognormal(0,0.1)"], &["median = 0"]);
    refused(
        &["--vary", "mu=gamma(1,2)"],
        &["gamma", "normal, lognormal"],
    );
    refused(&["--vary", "mu=uniform(0.1"], &["missing `)`"]);
    refused(&["--vary", "mu=uniform(0.1,x)"], &["`x` is not a number"]);
    refused(
        &["--vary", "mu=normal(0.3,0.1)[0.5,0.2]"],
        &["truncation lo = 0.5"],
    );
    refused(&["--vary", "nope=uniform(0,1)"], &["nope"]);
    // Friction may not be negative: a normal reaches there unless truncated.
    refused(
        &["--vary", "mu=normal(0.35,0.05)"],
        &["scatter[0] (mu)", "truncate"],
    );
    refused(
        &[
            "--vary",
            "mu=uniform(0.1,0.2)",
            "--vary",
            "mu=uniform(0.2,0.3)",
        ],
        &["scatter[1] (mu)", "twice"],
    );
    refused(&[], &["nothing varies"]);
    refused(
        &["--vary", "mu=uniform(0.1,0.2)", "--shard", "3/3"],
        &["0 <= K < N"],
    );
    refused(
        &["--vary", "mu=uniform(0.1,0.2)", "--max-damping-ratio", "2"],
        &["--max-damping-ratio 2"],
    );
    refused(
        &["--vary", "mu=uniform(0.1,0.2)", "--sobol-samples", "9"],
        &["--sobol-samples 9"],
    );
    let dir = temp_dir("bad");
    let file = dir.join("scatter.toml");
    std::fs::write(
        &file,
        "[[scatter]]\ncoefficient = \"mu\"\ndistribution = \"uniform\"\nlo = 0.1\nhi = 0.5\n\n\
         [[scatter]]\ncoefficient = \"k_l\"\ndistribution = \"normal\"\nmean = 1.2e10\nsd = -5\n",
    )
    .unwrap();
    let path = file.to_str().unwrap();
    refused(&["--scatter", path], &["scatter[1] (k_l)", "sd = -5"]);
    std::fs::write(
        &file,
        "[[scatter]]\ncoefficient = \"mu\"\ndistribution = \"uniform\"\nlo = 0.1\nhi = 0.5\nsd = 1\n",
    )
    .unwrap();
    refused(
        &["--scatter", path],
        &["scatter[0] (mu)", "`sd` does not belong"],
    );
    std::fs::write(&file, "[[scatter]]\ncoefficient = \"mu\"\nspread = 3\n").unwrap();
    refused(&["--scatter", path], &["spread"]);
}

#[test]
fn one_thread_and_two_threads_write_the_same_rows_and_summary() {
    let base = [
        "propensity",
        "--vary",
        "mu=uniform(0.2,0.45)",
        "--vary",
        "k_l=normal(1.215e10,1e9)[1e10,1.4e10]",
        "--samples",
        "96",
        "--sobol-samples",
        "16",
        "--seed",
        "7",
        "--method",
        "latin-hypercube",
    ];
    for out in ["--csv", "--json"] {
        let run = |threads: &str| {
            let mut a = base.to_vec();
            a.extend_from_slice(&[out, "--threads", threads]);
            let o = squeal(&a);
            assert!(o.status.success(), "{}", stderr(&o));
            stdout(&o)
        };
        assert_eq!(run("1"), run("2"), "{out}");
    }
}

#[test]
fn csv_has_one_row_per_sample_with_the_inputs() {
    let o = squeal(&[
        "propensity",
        "--vary",
        "mu=uniform(0.2,0.45)",
        "--samples",
        "20",
        "--sobol-samples",
        "0",
        "--csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut r = csv::Reader::from_reader(text.as_bytes());
    assert_eq!(
        r.headers().unwrap(),
        vec![
            "index",
            "mu",
            "squeals",
            "unstable_modes",
            "max_growth",
            "frequency_hz",
            "nodal_diameters",
            "wave"
        ]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 20);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0].parse::<usize>().unwrap(), i);
        let mu: f64 = row[1].parse().unwrap();
        assert!((0.2..=0.45).contains(&mu));
        // The calibrated brake squeals at every mu above 0.1 (9 and 10 nodal diameters).
        assert_eq!(&row[2], "true");
        assert!(row[4].parse::<f64>().unwrap() > 0.0);
    }
    // The summary line goes to stderr.
    assert!(
        stderr(&o).contains("squeals in 20 of 20 samples"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn merged_shards_equal_one_run() {
    let dir = temp_dir("merge");
    let base = [
        "propensity",
        "--vary",
        "mu=triangular(0.1,0.3,0.5)",
        "--samples",
        "90",
        "--sobol-samples",
        "20",
        "--method",
        "sobol",
        "--min-growth",
        "250",
    ];
    let mut whole = base.to_vec();
    whole.push("--json");
    let o = squeal(&whole);
    assert!(o.status.success(), "{}", stderr(&o));
    let one_run = stdout(&o);
    let mut files = Vec::new();
    for k in ["2/3", "0/3", "1/3"] {
        let mut a = base.to_vec();
        a.extend_from_slice(&["--shard", k]);
        let o = squeal(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        let f = dir.join(format!("shard-{}.json", &k[..1]));
        std::fs::write(&f, o.stdout).unwrap();
        files.push(f.to_str().unwrap().to_string());
    }
    let mut m = vec!["propensity", "--json", "--merge"];
    m.extend(files.iter().map(String::as_str));
    let o = squeal(&m);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), one_run);
    // A shard given twice is refused, naming it.
    let mut m = vec!["propensity", "--merge"];
    m.extend(files.iter().map(String::as_str));
    m.push(&files[0]);
    let o = squeal(&m);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("two shards"), "{}", stderr(&o));
}

#[test]
fn ctrl_c_stops_and_reports_the_samples_done() {
    let child = Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args([
            "propensity",
            "--vary",
            "mu=uniform(0.2,0.45)",
            "--samples",
            "100000000",
            "--sobol-samples",
            "0",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Long enough for the handler to be installed (loading the brake takes milliseconds).
    std::thread::sleep(std::time::Duration::from_secs(3));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("STOPPED: the summary covers the"), "{text}");
    assert!(text.contains("samples done of 100000000"), "{text}");
}

#[test]
fn the_example_scatter_file_is_the_same_as_the_flags() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cluster/scatter.toml");
    let common = [
        "propensity",
        "--samples",
        "12",
        "--sobol-samples",
        "4",
        "--json",
    ];
    let mut a = common.to_vec();
    a.extend_from_slice(&["--scatter", file]);
    let mut b = common.to_vec();
    b.extend_from_slice(&[
        "--vary",
        "mu=uniform(0.1,0.5)",
        "--vary",
        "k_l=normal(1.215e10,1e9)[1e10,1.4e10]",
    ]);
    let (oa, ob) = (squeal(&a), squeal(&b));
    assert!(oa.status.success(), "{}", stderr(&oa));
    assert!(ob.status.success(), "{}", stderr(&ob));
    assert_eq!(stdout(&oa), stdout(&ob));
}

#[test]
fn matrix_models_squeal_above_their_closed_form_onsets() {
    // examples/minimal_2dof: the onsets are closed forms (coalescence undamped, Routh-Hurwitz
    // damped); with mu uniform on [0, 1] the probability of squeal is 1 - onset.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/minimal_2dof/");
    for (manifest, onset) in [
        ("model.toml", 0.508333),
        ("model_damped_even.toml", 0.51875),
        ("model_damped_uneven.toml", 0.368919),
    ] {
        let path = format!("{dir}{manifest}");
        let o = squeal(&[
            "propensity",
            "--matrices",
            &path,
            "--vary",
            "mu=uniform(0,1)",
            "--samples",
            "20000",
            "--sobol-samples",
            "0",
            "--min-growth",
            "0",
            "--json",
        ]);
        assert!(o.status.success(), "{manifest}: {}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let (lo, hi) = (
            doc["squeal"]["lo"].as_f64().unwrap(),
            doc["squeal"]["hi"].as_f64().unwrap(),
        );
        let exact = 1.0 - onset;
        assert!(
            lo <= exact && exact <= hi,
            "{manifest}: {exact} not in [{lo}, {hi}]"
        );
    }
}

#[test]
fn a_normal_friction_is_refused_with_a_truncation_to_type() {
    // Issue 18: this printed -1.797e308 and the same value as a 309-digit integer.
    let o = squeal(&[
        "propensity",
        "--vary",
        "mu=normal(0.35,0.05)",
        "--samples",
        "10",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = short_error(&o);
    assert!(
        err.contains("normal(0.35, 0.05) reaches below 0, which mu does not allow;\n  truncate it")
            && err.contains("`mu=normal(0.35,0.05)[0,0.55]`"),
        "{err}"
    );
    // The suggestion runs.
    let o = squeal(&[
        "propensity",
        "--vary",
        "mu=normal(0.35,0.05)[0,0.55]",
        "--samples",
        "4",
        "--sobol-samples",
        "0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A directory holding the minimal 2-dof model with `M = m I` and `K` scaled by `k`.
fn minimal_model(name: &str, m: &str, k: f64) -> String {
    let dir = temp_dir(name);
    let head = "%%MatrixMarket matrix coordinate real general\n";
    std::fs::write(
        dir.join("M.mtx"),
        format!("{head}2 2 2\n1 1 {m}\n2 2 {m}\n"),
    )
    .unwrap();
    std::fs::write(
        dir.join("K0.mtx"),
        format!(
            "{head}2 2 4\n1 1 {:e}\n1 2 {:e}\n2 1 {:e}\n2 2 {:e}\n",
            k,
            0.3 * k,
            0.3 * k,
            1.5 * k
        ),
    )
    .unwrap();
    std::fs::write(dir.join("K_mu.mtx"), format!("{head}2 2 1\n1 2 {:e}\n", -k)).unwrap();
    std::fs::write(
        dir.join("model.toml"),
        "name = \"minimal\"\nmass = \"M.mtx\"\nstiffness = \"K0.mtx\"\n\n[[parts]]\n\
         coefficient = \"mu\"\nvalue = 0.3\nstiffness = \"K_mu.mtx\"\n",
    )
    .unwrap();
    dir.join("model.toml").to_str().unwrap().to_string()
}

#[test]
fn samples_that_cannot_be_trusted_fail_the_run_with_exit_1() {
    // Issue 18: on M = 1e300 I every other command stops with exit 1 ("residual 1.6e-1 ...
    // cannot be trusted"); propensity exited 0 with "squeals in 0 of 40".
    let model = minimal_model("untrusted", "1e300", 1.0);
    let analyze = squeal(&["analyze", "--matrices", &model]);
    assert_eq!(analyze.status.code(), Some(1), "{}", stderr(&analyze));
    let base = [
        "propensity",
        "--matrices",
        &model,
        "--vary",
        "mu=uniform(0.1,0.5)",
    ];
    for extra in [
        &["--samples", "40"][..],
        &["--samples", "40", "--shard", "0/2"],
    ] {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        let o = squeal(&a);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {}", stderr(&o));
        let err = short_error(&o);
        let n = if extra.len() == 2 { 40 } else { 20 };
        assert!(
            err.contains(&format!("{n} of {n} samples cannot be trusted"))
                && err.contains("\nmore than the 1 % allowed")
                && err.contains("First: sample 0 (mu = ")
                && err.contains("residual"),
            "{extra:?}: {err}"
        );
        assert!(stdout(&o).is_empty(), "{extra:?}: printed a result");
    }
    // A solver failure (the scaled stiffness overflows) is exit 1 too, as documented; it was 2.
    let model = minimal_model("overflow", "1e-300", 1e300);
    let o = squeal(&[
        "propensity",
        "--matrices",
        &model,
        "--vary",
        "mu=uniform(0.1,0.5)",
        "--samples",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(short_error(&o).contains("overflows"), "{}", stderr(&o));
    // Trusted samples: the JSON says how many were left out (none).
    let model = minimal_model("trusted", "1", 1.0);
    let o = squeal(&[
        "propensity",
        "--matrices",
        &model,
        "--vary",
        "mu=uniform(0.1,0.9)",
        "--samples",
        "40",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(doc["untrusted"], 0);
    assert_eq!(doc["samples"], 40);
}

#[test]
fn merge_refuses_impossible_shards_naming_the_file_and_the_field() {
    let dir = temp_dir("hostile");
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/minimal_2dof/model.toml"
    );
    let mut shards = Vec::new();
    for k in ["0/2", "1/2"] {
        let o = squeal(&[
            "propensity",
            "--matrices",
            example,
            "--vary",
            "mu=uniform(0.3,0.9)",
            "--samples",
            "40",
            "--sobol-samples",
            "10",
            "--shard",
            k,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(doc["tally"]["untrusted"], 0);
        shards.push(doc);
    }
    let second = dir.join("shard-1.json");
    std::fs::write(&second, shards[1].to_string()).unwrap();
    let merge = |name: &str, doc: &serde_json::Value| {
        let path = dir.join(name);
        std::fs::write(&path, doc.to_string()).unwrap();
        squeal(&[
            "propensity",
            "--merge",
            path.to_str().unwrap(),
            second.to_str().unwrap(),
        ])
    };
    let o = merge("shard-0.json", &shards[0]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("of 40 samples"), "{}", stdout(&o));
    let growth_bin = shards[0]["tally"]["growth"]
        .as_object()
        .unwrap()
        .keys()
        .next()
        .unwrap()
        .parse::<i64>()
        .unwrap();
    // The mutations, each with the field it names.
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        ("tally.squeal = 25", Box::new(|t| t["squeal"] = 25.into())),
        (
            "tally.samples",
            Box::new(|t| t["samples"] = u64::MAX.into()),
        ),
        (
            "tally.families[\"-\"] = 999",
            Box::new(|t| t["families"]["-"] = 999.into()),
        ),
        ("tally.bands", Box::new(|t| t["bands"]["99999"] = 1.into())),
        // A joint cell in a growth bin the histogram lacks: this panicked.
        (
            "tally.joint[0]",
            Box::new(move |t| {
                let key = 990_000 + (growth_bin + 1) + 5_000;
                t["joint"][0][key.to_string()] = 1.into();
            }),
        ),
        (
            "tally.ranges",
            Box::new(|t| t["ranges"] = serde_json::json!([[0, 30]])),
        ),
    ];
    for (field, edit) in cases {
        let mut doc = shards[0].clone();
        edit(&mut doc["tally"]);
        let o = merge("bad.json", &doc);
        assert_eq!(o.status.code(), Some(2), "{field}: {}", stderr(&o));
        let err = short_error(&o);
        assert!(
            err.contains("bad.json") && err.contains(field),
            "{field}: {err}"
        );
    }
    // A shard that says it ran to its end but counts fewer samples.
    let mut doc = shards[0].clone();
    doc["run"]["options"]["range"] = serde_json::json!([0, 21]);
    let o = merge("short.json", &doc);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(short_error(&o).contains("short.json"), "{}", stderr(&o));
}
