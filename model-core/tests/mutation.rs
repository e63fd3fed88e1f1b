//! Mutation test of the spec reader, validation and solver (issue 8, item 4).
//!
//! Takes the example spec (`examples/heavy_vehicle.toml`, what `squeal spec` prints), applies
//! one to three random edits of the kinds a user makes by hand (a number set to 0, negative, NaN,
//! infinite, 1e308 or tiny; a line dropped or duplicated; a key renamed; a value of another type)
//! and runs the library road the CLI takes: `toml::from_str` -> `Spec` -> `check` ->
//! `RuntimeModel::new` -> `modes::complex_modes`. Every case must end in modes or a clear error
//! (a non-empty message), never a panic or a hang; modes that come back must hold only finite
//! numbers wherever the JSON report has one (eigenvalue, frequency, growth, damping ratio,
//! residual, wave direction). Each case runs on its own thread under a watchdog, so a hang fails
//! the test with the mutated input instead of stalling CI.
//!
//! 10,000 cases of the example and 2,000 of the example with every kind of damping declared, by
//! default; `MUTATION_CASES=N` and `MUTATION_DAMPED_CASES=N` change the counts (e.g. 200 for a
//! quick look).

use model_core::check::check;
use model_core::modes::complex_modes;
use model_core::{Model, RuntimeModel, Spec};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};
use std::sync::mpsc;
use std::time::Duration;

/// The spec every case starts from.
const EXAMPLE: &str = include_str!("../../examples/heavy_vehicle.toml");

/// The example with every kind of damping declared (docs/model.md section 8), so the damped
/// first-order road is mutated too.
fn damped_example() -> String {
    EXAMPLE
        .replacen(
            "\n[[params]]",
            "\n[damping]\nalpha = 5.0\nbeta = 1e-8\n\n[[params]]",
            1,
        )
        .replace(
            "foundation = 1.3653e9\n",
            "foundation = 1.3653e9\ndamping_ratio = 0.002\n",
        )
        .replace("offset = \"t\"\n", "offset = \"t\"\nloss_factor = 0.01\n")
        .replace(
            "follower_force = true\n",
            "follower_force = true\ndamping = 2e3\n",
        )
        .replace(
            "stiffness = [5e8]\n",
            "stiffness = [5e8]\ndamping = [50.0]\n",
        )
        .replace(
            "stiffness = [2.34e8]\n",
            "stiffness = [2.34e8]\ndamping = [20.0]\n",
        )
}

/// A case that takes longer than this is a hang (a healthy case takes milliseconds).
const WATCHDOG: Duration = Duration::from_secs(30);

/// Cases with more degrees of freedom than this are checked and assembled but not solved,
/// which caps the work of one case (the example has 66).
const MAX_SOLVED_DOFS: usize = 200;

/// Values a number is replaced with: zero, tiny, huge, non-finite, and small integers (test
/// function counts). `-` is the negated original.
const REPLACEMENTS: &[&str] = &[
    "0", "0.0", "-0.0", "-", "-", "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-308",
    "5e-324", "1e-30", "1e30", "1", "2", "3", "-1", "1e-6", "1e15",
];

/// Values of another type for `key = value` lines.
const SWAPS: &[&str] = &[
    "\"oops\"",
    "\"mu\"",
    "\"ground\"",
    "\"\"",
    "true",
    "[]",
    "[1.0, 2.0]",
    "[\"k_l\"]",
    "{ a = 1 }",
    "20.5",
    "-3",
    "0",
    "1979-05-27",
    "\"+z\"",
    "\"-z\"",
    "\"consistent\"",
    "\"backward\"",
    "\"disc\"",
    "\"pad\"",
    "\"rigid\"",
];

/// Keys a key is renamed to: typos, other fields, and names of other sections.
const KEYS: &[&str] = &[
    "nmae",
    "Name",
    "value",
    "kind",
    "length",
    "ei",
    "mass",
    "thickness",
    "foundation",
    "functions",
    "side",
    "centre",
    "offset",
    "pitch",
    "inertia",
    "disc",
    "pad",
    "stiffness",
    "friction",
    "preload",
    "span",
    "form",
    "rotation",
    "a",
    "b",
    "at",
    "at_b",
    "unknown",
];

/// One hand edit of the spec text.
#[derive(Clone, Debug)]
enum Edit {
    /// Replace one number token (line, token, replacement).
    Number(Index, Index, Index),
    /// Drop a line.
    Drop(Index),
    /// Duplicate a line.
    Duplicate(Index),
    /// Rename the key of a `key = value` line.
    Rename(Index, Index),
    /// Replace the value of a `key = value` line with one of another type.
    Swap(Index, Index),
    /// Swap two lines.
    Exchange(Index, Index),
    /// Duplicate a whole `[[...]]` or `[...]` block (header and its lines).
    DuplicateBlock(Index),
    /// Drop a whole block.
    DropBlock(Index),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        12 => (any::<Index>(), any::<Index>(), any::<Index>()).prop_map(|(a, b, c)| Edit::Number(a, b, c)),
        1 => any::<Index>().prop_map(Edit::Drop),
        1 => any::<Index>().prop_map(Edit::Duplicate),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Rename(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Swap(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Exchange(a, b)),
        1 => any::<Index>().prop_map(Edit::DuplicateBlock),
        1 => any::<Index>().prop_map(Edit::DropBlock),
    ]
}

/// Byte ranges of the number tokens of a line (outside strings and comments).
fn numbers(line: &str) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut in_string = false;
    let mut i = 0;
    // Only the value side of `key = value`: a key such as `k_p6` holds digits too.
    if let Some(eq) = line.find('=') {
        i = eq + 1;
    } else if !line
        .trim_start()
        .starts_with(['-', '0', '1', '2', '3', '4', '5', '6', '7', '8', '9'])
    {
        return out;
    }
    while i < b.len() {
        let c = b[i];
        if c == b'"' {
            in_string = !in_string;
            i += 1;
            continue;
        }
        if in_string {
            i += 1;
            continue;
        }
        if c == b'#' {
            break;
        }
        let starts = c.is_ascii_digit()
            || ((c == b'-' || c == b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b"+-._".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
            continue;
        }
        i += 1;
    }
    out
}

fn apply(lines: &mut Vec<String>, e: &Edit) {
    if lines.is_empty() {
        return;
    }
    match e {
        Edit::Number(l, t, r) => {
            // Pick among the lines that hold numbers, so most edits change a value.
            let with: Vec<usize> = (0..lines.len())
                .filter(|&i| !numbers(&lines[i]).is_empty())
                .collect();
            if with.is_empty() {
                return;
            }
            let li = with[l.index(with.len())];
            let toks = numbers(&lines[li]);
            let (s, end) = toks[t.index(toks.len())];
            let orig = lines[li][s..end].to_string();
            let rep = REPLACEMENTS[r.index(REPLACEMENTS.len())];
            let new = if rep == "-" {
                match orig.strip_prefix('-') {
                    Some(pos) => pos.to_string(),
                    None => format!("-{}", orig.trim_start_matches('+')),
                }
            } else {
                rep.to_string()
            };
            lines[li].replace_range(s..end, &new);
        }
        Edit::Drop(l) => {
            lines.remove(l.index(lines.len()));
        }
        Edit::Duplicate(l) => {
            let i = l.index(lines.len());
            let line = lines[i].clone();
            lines.insert(i, line);
        }
        Edit::Rename(l, k) => {
            let with: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].contains('='))
                .collect();
            if with.is_empty() {
                return;
            }
            let li = with[l.index(with.len())];
            let eq = lines[li].find('=').expect("filtered");
            let key = KEYS[k.index(KEYS.len())];
            lines[li].replace_range(..eq, &format!("{key} "));
        }
        Edit::Swap(l, v) => {
            let with: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].contains('='))
                .collect();
            if with.is_empty() {
                return;
            }
            let li = with[l.index(with.len())];
            let eq = lines[li].find('=').expect("filtered");
            let value = SWAPS[v.index(SWAPS.len())];
            lines[li].replace_range(eq + 1.., &format!(" {value}"));
        }
        Edit::Exchange(a, b) => {
            let (i, j) = (a.index(lines.len()), b.index(lines.len()));
            lines.swap(i, j);
        }
        Edit::DuplicateBlock(b) | Edit::DropBlock(b) => {
            let heads: Vec<usize> = (0..lines.len())
                .filter(|&i| lines[i].trim_start().starts_with('['))
                .collect();
            if heads.is_empty() {
                return;
            }
            let h = b.index(heads.len());
            let (start, end) = (heads[h], heads.get(h + 1).copied().unwrap_or(lines.len()));
            if matches!(e, Edit::DropBlock(_)) {
                lines.drain(start..end);
            } else {
                let block: Vec<String> = lines[start..end].to_vec();
                lines.splice(end..end, block);
            }
        }
    }
}

/// How one case ended (anything else is a failure).
#[derive(Debug)]
enum End {
    /// The TOML did not read as a spec.
    Parse,
    /// Validation reported problems.
    Invalid,
    /// Valid, but too large to solve here.
    Large,
    /// The solver refused with an error.
    Refused,
    /// Modes, all finite.
    Modes,
}

/// Runs one mutated spec through the library; `Err` describes a broken contract.
fn run(text: &str) -> Result<End, String> {
    let spec: Spec = match toml::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            return if e.to_string().trim().is_empty() {
                Err("empty TOML error message".into())
            } else {
                Ok(End::Parse)
            }
        }
    };
    if let Err(problems) = check(&spec) {
        if problems.0.is_empty() {
            return Err("check failed with no problem listed".into());
        }
        if let Some(p) = problems.0.iter().find(|p| p.message.trim().is_empty()) {
            return Err(format!("problem with an empty message at {}", p.path));
        }
        return Ok(End::Invalid);
    }
    let model = match RuntimeModel::new(&spec) {
        Ok(m) => m,
        Err(p) => return Err(format!("check passed but RuntimeModel::new refused: {p}")),
    };
    let n = model.ndof();
    if n > MAX_SOLVED_DOFS {
        return Ok(End::Large);
    }
    let modes = match complex_modes(&model) {
        Ok(m) => m,
        Err(e) => {
            return if e.to_string().trim().is_empty() {
                Err("empty solver error message".into())
            } else {
                Ok(End::Refused)
            }
        }
    };
    if modes.modes.len() != n {
        return Err(format!("{} modes for {n} dofs", modes.modes.len()));
    }
    for (i, m) in modes.modes.iter().enumerate() {
        let fields = [
            ("s.re", m.s.re),
            ("s.im", m.s.im),
            ("frequency_hz", m.frequency_hz),
            ("growth_rate", m.growth_rate),
            ("damping_ratio", m.damping_ratio),
            ("residual", m.residual),
            ("direction", m.direction().unwrap_or(0.0)),
        ];
        if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!(
                "mode {} has {name} = {v} without a solver error (it would print as null)",
                i + 1
            ));
        }
    }
    Ok(End::Modes)
}

/// `run` on its own thread under the watchdog: a panic or a hang becomes an `Err`.
fn guarded(text: String) -> Result<End, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(|| run(&text));
        // The receiver may have given up (hang); nothing to do then.
        let _ = tx.send(r);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(r)) => r,
        Ok(Err(panic)) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {msg}"))
        }
        Err(_) => Err(format!("no answer within {WATCHDOG:?} (hang)")),
    }
}

/// The unmutated example must solve: otherwise every case below would test only errors.
#[test]
fn example_spec_solves() {
    match run(EXAMPLE) {
        Ok(End::Modes) => {}
        other => panic!("the example spec gave {other:?}"),
    }
}

/// The damped example must solve (through the damped road) and differ from the undamped one.
#[test]
fn damped_example_solves() {
    let text = damped_example();
    assert_ne!(text, EXAMPLE, "the damping edits found nothing to edit");
    let spec: Spec = toml::from_str(&text).expect("the damped example reads");
    assert!(spec.declares_damping());
    match run(&text) {
        Ok(End::Modes) => {}
        other => panic!("the damped example gave {other:?}"),
    }
}

/// Lines of `text` that the example does not have, and example lines `text` lost: a short
/// description of a mutated spec for a failure message.
fn changes(base: &str, text: &str) -> String {
    let mut pool: Vec<&str> = base.lines().collect();
    let mut added = Vec::new();
    for line in text.lines() {
        match pool.iter().position(|l| *l == line) {
            Some(i) => {
                pool.remove(i);
            }
            None => added.push(line),
        }
    }
    let mut out = String::new();
    for l in &added {
        out += &format!("    + {l}\n");
    }
    for l in pool.iter().filter(|l| !l.trim().is_empty()) {
        out += &format!("    - {l}\n");
    }
    out
}

/// A failure reason without its numbers, so that one kind of failure is reported once.
fn kind(reason: &str) -> String {
    reason
        .split_whitespace()
        .map(|w| {
            if w.chars().any(|c| c.is_ascii_digit()) {
                "#"
            } else {
                w
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs `cases` mutations of `base` (every case, no stop at the first failure and no shrinking:
/// the edits are already small) and reports each kind of failure once, with the spec lines
/// that produced it.
fn mutation_test(base: &str, cases: u32) {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let lines: Vec<String> = base.lines().map(str::to_string).collect();
    let counts = std::sync::Mutex::new([0usize; 5]);
    // kind -> (count, reason, spec text) of the first case of that kind
    let failures =
        std::sync::Mutex::new(std::collections::BTreeMap::<String, (usize, String, String)>::new());
    let result = runner.run(&prop::collection::vec(edit(), 1..=3), |edits| {
        let mut l = lines.clone();
        for e in &edits {
            apply(&mut l, e);
        }
        let text = l.join("\n");
        match guarded(text.clone()) {
            Ok(end) => counts.lock().expect("not poisoned")[end as usize] += 1,
            Err(why) => {
                let mut f = failures.lock().expect("not poisoned");
                let e = f.entry(kind(&why)).or_insert((0, why, text));
                e.0 += 1;
            }
        }
        Ok(())
    });
    let c = counts.into_inner().expect("not poisoned");
    let failures = failures.into_inner().expect("not poisoned");
    eprintln!(
        "mutation cases: {} parse errors, {} invalid, {} too large, {} refused by the solver, {} solved, {} broke the contract",
        c[0],
        c[1],
        c[2],
        c[3],
        c[4],
        failures.values().map(|f| f.0).sum::<usize>()
    );
    result.expect("the runner itself failed");
    if !failures.is_empty() {
        let mut msg = format!(
            "{} kind(s) of mutated spec broke the contract:\n",
            failures.len()
        );
        for (n, why, text) in failures.values() {
            msg += &format!(
                "\n{n} case(s): {why}\n  first one, against the unmutated spec:\n{}",
                changes(base, text)
            );
        }
        // Re-run the first panicking case outside the runner, so that the default panic hook
        // prints where it panicked.
        if let Some((_, _, text)) = failures.values().find(|f| f.1.starts_with("panicked")) {
            let _ = std::panic::catch_unwind(|| run(text));
        }
        panic!("{msg}");
    }
    // Most cases are single-number edits that still validate: make sure the solver ran.
    assert!(c[4] > 0, "no mutated spec reached the solver");
}

/// The case count from `var`, else `default`.
fn cases(var: &str, default: u32) -> u32 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The mutation test itself: 10,000 cases of the example spec by default.
#[test]
fn mutated_specs_end_in_modes_or_a_clear_error() {
    mutation_test(EXAMPLE, cases("MUTATION_CASES", 10_000));
}

/// The same on the damped example (the first-order road is about 8 times the work per solve):
/// 2,000 cases by default.
#[test]
fn mutated_damped_specs_end_in_modes_or_a_clear_error() {
    mutation_test(&damped_example(), cases("MUTATION_DAMPED_CASES", 2_000));
}

/// The token finder sees the numbers of a value, not those inside keys or strings.
#[test]
fn numbers_finds_value_tokens_only() {
    let line = "stiffness = [4.09e9, -1e10, \"k_p6\"] # 3";
    let toks: Vec<&str> = numbers(line)
        .into_iter()
        .map(|(s, e)| &line[s..e])
        .collect();
    assert_eq!(toks, ["4.09e9", "-1e10"]);
    assert!(numbers("k_p6 = \"k_p6\"").is_empty());
    assert!(numbers("[[bodies]]").is_empty());
}
