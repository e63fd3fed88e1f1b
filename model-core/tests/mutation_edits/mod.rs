//! Hand edits of a spec's TOML text for the mutation tests (model-core/tests/mutation.rs runs
//! them through the library, tests/mutation.rs through the `squeal` binary): the edits, the
//! example specs they start from, and a driver that runs every case and reports each kind of
//! failure once.
#![allow(dead_code)]

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, TestRunner};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// The spec every case starts from.
pub const EXAMPLE: &str = include_str!("../../../examples/heavy_vehicle.toml");

/// The example with every kind of damping declared (docs/model.md section 8), so the damped
/// first-order road is mutated too.
pub fn damped_example() -> String {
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

/// Values a number is replaced with: zero, tiny, huge, non-finite, and small integers (test
/// function counts). `-` is the negated original.
pub const REPLACEMENTS: &[&str] = &[
    "0", "0.0", "-0.0", "-", "-", "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-308",
    "5e-324", "1e-30", "1e30", "1", "2", "3", "-1", "1e-6", "1e15",
];

/// Values of another type for `key = value` lines.
pub const SWAPS: &[&str] = &[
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
pub const KEYS: &[&str] = &[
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
pub enum Edit {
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

pub fn edit() -> impl Strategy<Value = Edit> {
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
pub fn numbers(line: &str) -> Vec<(usize, usize)> {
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

pub fn apply(lines: &mut Vec<String>, e: &Edit) {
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

/// Lines of `text` that the example does not have, and example lines `text` lost: a short
/// description of a mutated spec for a failure message.
pub fn changes(base: &str, text: &str) -> String {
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
pub fn kind(reason: &str) -> String {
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

/// Runs `cases` mutations of `base` through `check`, which returns the index of how the case
/// ended (into `ends`, the names printed) or `Err` with what broke. Every case runs (no stop at
/// the first failure and no shrinking: the edits are already small); each kind of failure is
/// reported once with the spec lines that produced it, and `rerun` is called on the first
/// failing text (e.g. to print a panic's location outside the runner).
pub fn drive(
    base: &str,
    cases: u32,
    ends: &[&str],
    check: impl Fn(String) -> Result<usize, String>,
    rerun: impl Fn(&str, &str),
) -> Vec<usize> {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let lines: Vec<String> = base.lines().map(str::to_string).collect();
    let counts = Mutex::new(vec![0usize; ends.len()]);
    // kind -> (count, reason, spec text) of the first case of that kind
    let failures = Mutex::new(BTreeMap::<String, (usize, String, String)>::new());
    let result = runner.run(&prop::collection::vec(edit(), 1..=3), |edits| {
        let mut l = lines.clone();
        for e in &edits {
            apply(&mut l, e);
        }
        let text = l.join("\n");
        match check(text.clone()) {
            Ok(end) => counts.lock().expect("not poisoned")[end] += 1,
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
    let summary: Vec<String> = ends
        .iter()
        .zip(&c)
        .map(|(name, n)| format!("{n} {name}"))
        .collect();
    eprintln!(
        "mutation cases: {}, {} broke the contract",
        summary.join(", "),
        failures.values().map(|f| f.0).sum::<usize>()
    );
    result.expect("the runner itself failed");
    if let Some((_, why, text)) = failures.values().next() {
        rerun(why, text);
    }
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
        panic!("{msg}");
    }
    c
}

/// The case count from `var`, else `default`.
pub fn cases(var: &str, default: u32) -> u32 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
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
