//! Mutation test of the `squeal` command line (issue 8, item 4): the same hand edits of the
//! example spec as model-core's in-process mutation test, run as a user would,
//! `squeal analyze --spec FILE --json` and, when that succeeds, `squeal sweep --spec FILE
//! --steps 2 --json` (the values-only road of the studies).
//!
//! Every run must end within the watchdog with exit 0, 1 (the solve failed or cannot be
//! trusted) or 2 (bad input), never a panic (101) or a signal; a failing run must say why on
//! stderr; a run that exits 0 must print JSON with no `null` (a documented number that was NaN
//! or infinite) except at the keys the README documents as nullable. 300 cases by default (each
//! is up to two processes; the in-process test in model-core runs 12,000), in four `#[test]`
//! shards that run on every core; `MUTATION_CLI_CASES=N` changes the count. Cases slower than
//! 5 s are listed on stderr, not failed.

#[path = "../model-core/tests/mutation_edits/mod.rs"]
mod mutation_edits;

use mutation_edits::{cases, changes, drive, EXAMPLE};
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// A run that takes longer than this is a hang (a healthy one takes well under a second; the
/// margin is for a machine loaded by parallel builds, this is no timing test).
const WATCHDOG: Duration = Duration::from_secs(120);

/// A case slower than this is listed on stderr (not a failure: no timing assertions).
const SLOW: Duration = Duration::from_secs(5);

/// How a case ended, as indices into [`ENDS`].
const ENDS: [&str; 4] = [
    "refused as input (exit 2)",
    "refused by the solver (exit 1)",
    "analysed, sweep refused",
    "analysed and swept",
];

/// Exit code, stdout and stderr of `squeal args...`, or `Err` on a hang or a signal.
fn squeal(args: &[&str]) -> Result<(i32, String, String), String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start squeal: {e}"))?;
    // Read both pipes on their own threads so a large output cannot block the child.
    let mut out = child.stdout.take().expect("piped");
    let mut err = child.stderr.take().expect("piped");
    let out_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            break status;
        }
        if start.elapsed() > WATCHDOG {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!(
                "`squeal {}` gave no answer within {WATCHDOG:?} (hang)",
                args.join(" ")
            ));
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let (out, err) = (
        out_t.join().unwrap_or_default(),
        err_t.join().unwrap_or_default(),
    );
    match status.code() {
        Some(code) => Ok((code, out, err)),
        None => Err(format!(
            "`squeal {}` was killed by a signal\n{err}",
            args.join(" ")
        )),
    }
}

#[path = "support/mod.rs"]
mod support;
use support::nullable::NULLABLE;

/// The path of the first `-0.0` in `v` (issue 18: a stable mode's zero is printed unsigned).
fn first_negative_zero(v: &serde_json::Value, path: &str) -> Option<String> {
    match v {
        serde_json::Value::Number(n) => n
            .as_f64()
            .filter(|x| *x == 0.0 && x.is_sign_negative())
            .map(|_| path.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_negative_zero(x, &format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| first_negative_zero(x, &format!("{path}.{k}"))),
        _ => None,
    }
}

/// The path of the first `null` in a JSON value at a key not documented as nullable, if any.
fn first_null(v: &serde_json::Value, key: &str, path: &str) -> Option<String> {
    match v {
        serde_json::Value::Null if NULLABLE.contains(&key) => None,
        serde_json::Value::Null => Some(path.to_string()),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_null(x, key, &format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| first_null(x, k, &format!("{path}.{k}"))),
        _ => None,
    }
}

/// Checks one run of `squeal args...`: `Ok(code)` when it kept the contract.
fn checked(args: &[&str]) -> Result<i32, String> {
    let (code, out, err) = squeal(args)?;
    let cmd = format!("squeal {}", args.join(" "));
    match code {
        0 => {
            let json: serde_json::Value = serde_json::from_str(&out)
                .map_err(|e| format!("`{cmd}` exited 0 with output that is not JSON: {e}"))?;
            if let Some(path) = first_null(&json, "", "") {
                return Err(format!("`{cmd}` exited 0 with null at {path}"));
            }
            if let Some(path) = first_negative_zero(&json, "") {
                return Err(format!("`{cmd}` exited 0 with -0.0 at {path}"));
            }
            Ok(0)
        }
        1 | 2 if err.trim().is_empty() => {
            Err(format!("`{cmd}` exited {code} and said nothing on stderr"))
        }
        1 | 2 => support::short_error(&err)
            .map(|()| code)
            .map_err(|why| format!("`{cmd}`: {why}")),
        _ => Err(format!("`{cmd}` exited {code}:\n{err}")),
    }
}

/// Where each case's spec is written (one file per case, removed afterwards).
fn spec_file(n: usize) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("squeal-mutation-{}-{n}.toml", std::process::id()))
}

/// One mutated spec through `analyze` and, when that works, `sweep`.
fn case(text: &str, n: usize) -> Result<usize, String> {
    let path = spec_file(n);
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let start = Instant::now();
    let result = run_case(&path);
    let _ = std::fs::remove_file(&path);
    if start.elapsed() > SLOW {
        eprintln!(
            "slow case ({:.1} s, ended {result:?}):\n{}",
            start.elapsed().as_secs_f64(),
            changes(EXAMPLE, text)
        );
    }
    result
}

/// `analyze`, then `sweep` when `analyze` succeeded: the index into [`ENDS`] of how it ended.
fn run_case(path: &Path) -> Result<usize, String> {
    let file = path.to_str().expect("temp paths are UTF-8 here");
    match checked(&["analyze", "--spec", file, "--json"])? {
        2 => Ok(0),
        1 => Ok(1),
        _ => match checked(&["sweep", "--spec", file, "--steps", "2", "--json"])? {
            0 => Ok(3),
            _ => Ok(2),
        },
    }
}

/// The unmutated example analyses and sweeps.
#[test]
fn example_spec_runs() {
    assert_eq!(case(EXAMPLE, usize::MAX).map_err(|e| e.to_string()), Ok(3));
}

/// Numbers the spec files of every shard, so that shards running at once never share a file.
static CASE: AtomicUsize = AtomicUsize::new(0);

/// Shards of the mutation test: one `#[test]` per shard, so that the harness runs them on every
/// core. Each shard draws its own random cases; together they run the full count.
const SHARDS: u32 = 4;

/// The number of cases of shard `i` (0-based) of `SHARDS`: the counts add up to `total`.
fn shard_cases(total: u32, i: u32) -> u32 {
    total / SHARDS + u32::from(i < total % SHARDS)
}

/// Shard `i` of the mutation test: 300 cases in all by default.
fn shard(i: u32) {
    let n = shard_cases(cases("MUTATION_CLI_CASES", 300), i);
    let c = drive(
        EXAMPLE,
        n,
        &ENDS,
        |text| case(&text, CASE.fetch_add(1, Ordering::Relaxed)),
        |_, _| {},
    );
    assert!(n == 0 || c[3] > 0, "no mutated spec was analysed and swept");
}

/// The shards add up to the full count, whatever it is.
#[test]
fn shards_cover_every_case() {
    for total in [0, 1, 3, 4, 5, 300, 301] {
        let counts: Vec<u32> = (0..SHARDS).map(|i| shard_cases(total, i)).collect();
        assert_eq!(counts.iter().sum::<u32>(), total, "{total}: {counts:?}");
        assert!(counts.iter().max().unwrap() - counts.iter().min().unwrap() <= 1);
    }
}

/// Mutated specs through the binary: exit 0, 1 or 2, a reason on stderr, and no null in JSON;
/// shard 1 of 4.
#[test]
fn mutated_specs_through_the_cli_1() {
    shard(0);
}

/// Shard 2 of 4.
#[test]
fn mutated_specs_through_the_cli_2() {
    shard(1);
}

/// Shard 3 of 4.
#[test]
fn mutated_specs_through_the_cli_3() {
    shard(2);
}

/// Shard 4 of 4.
#[test]
fn mutated_specs_through_the_cli_4() {
    shard(3);
}
