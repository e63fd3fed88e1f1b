//! What the seeded mutation tests of the input surfaces share (issue 18: manifests and .mtx
//! files, unit strings, base chains, scatter strings): a small deterministic RNG, a watchdog that
//! turns a panic or a hang into a failure, the rule every error message keeps, and a tally that
//! reports each kind of failure once with the input that produced it.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// A case that takes longer than this is a hang (a healthy case takes milliseconds; the margin
/// is for a machine loaded by parallel builds, this is no timing test).
pub const WATCHDOG: Duration = Duration::from_secs(30);

/// Most lines of an error message (issue 18: every error message).
pub const MAX_LINES: usize = 4;
/// Most characters of one line of an error message.
pub const MAX_WIDTH: usize = 160;

/// SplitMix64: a fixed seed gives the same cases on every machine and run (no dependency, no
/// persistence file), so a failure is reproduced by running the test again.
pub struct Rng(u64);

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }

    /// One element of `xs` (which must not be empty).
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }

    /// True with probability `percent` / 100.
    pub fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

/// Runs `f` on its own thread under the [`WATCHDOG`]: a panic or a hang becomes an `Err`.
pub fn guarded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        // The receiver may have given up (hang); nothing to do then.
        let _ = tx.send(r);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(r)) => Ok(r),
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

/// `Err` when `message` breaks the rule of every error message: not empty, at most
/// [`MAX_LINES`] lines of at most [`MAX_WIDTH`] characters. `scratch` (the test's own folder,
/// which prefixes every path the message names) is left out of the count: the rule is about
/// what the program says, not about how long the user's paths are.
pub fn short_message(message: &str, scratch: Option<&Path>) -> Result<(), String> {
    let text = match scratch {
        Some(dir) => message.replace(&format!("{}/", dir.display()), ""),
        None => message.to_string(),
    };
    if text.trim().is_empty() {
        return Err("an empty error message".into());
    }
    let lines: Vec<&str> = text.trim_end().lines().collect();
    if lines.len() > MAX_LINES {
        return Err(format!(
            "an error message of {} lines (at most {MAX_LINES}):\n{}",
            lines.len(),
            clip(&text)
        ));
    }
    if let Some(l) = lines.iter().find(|l| l.chars().count() > MAX_WIDTH) {
        return Err(format!(
            "an error message line of {} characters (at most {MAX_WIDTH}):\n{}",
            l.chars().count(),
            clip(&text)
        ));
    }
    Ok(())
}

/// The first 1,000 characters of `text`, for a failure report.
pub fn clip(text: &str) -> String {
    let mut s: String = text.chars().take(1000).collect();
    if s.len() < text.len() {
        s.push_str(" ...");
    }
    s
}

/// A failure reason without its numbers, so that one kind of failure is reported once.
pub fn kind(reason: &str) -> String {
    reason
        .lines()
        .next()
        .unwrap_or("")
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

/// How the cases of one surface ended, and the failures, each kind once.
#[derive(Default)]
pub struct Tally {
    /// End name -> cases.
    ends: BTreeMap<&'static str, usize>,
    /// Failure kind -> (cases, first reason, first input).
    failures: BTreeMap<String, (usize, String, String)>,
}

impl Tally {
    /// Counts a case that kept the contract and ended as `end`.
    pub fn ended(&mut self, end: &'static str) {
        *self.ends.entry(end).or_default() += 1;
    }

    /// Counts a case that broke the contract, with why and the input (described).
    pub fn failed(&mut self, why: String, input: String) {
        let e = self.failures.entry(kind(&why)).or_insert((0, why, input));
        e.0 += 1;
    }

    /// Cases that ended as `end`.
    pub fn count(&self, end: &str) -> usize {
        self.ends.get(end).copied().unwrap_or(0)
    }

    /// Prints the summary and panics with every kind of failure if there was one.
    pub fn finish(self, surface: &str) {
        let summary: Vec<String> = self.ends.iter().map(|(e, n)| format!("{n} {e}")).collect();
        eprintln!(
            "{surface} mutation cases: {}; {} broke the contract",
            summary.join(", "),
            self.failures.values().map(|f| f.0).sum::<usize>()
        );
        if self.failures.is_empty() {
            return;
        }
        let mut msg = format!(
            "{} kind(s) of mutated {surface} broke the contract:\n",
            self.failures.len()
        );
        for (n, why, input) in self.failures.values() {
            msg += &format!("\n{n} case(s): {why}\n  first input:\n{input}\n");
        }
        panic!("{msg}");
    }
}

/// A fresh, empty folder for one case (`surface` and `case` name it), under the temp dir.
pub fn scratch(surface: &str, case: usize) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "squeal-fuzz-{}-{surface}-{case}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a scratch folder");
    d
}

/// The case count from `var` (e.g. `FUZZ_UNITS_CASES=5000` for a longer look), else `default`.
pub fn cases(var: &str, default: usize) -> usize {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The message rule itself: what passes and what does not.
#[test]
fn short_message_counts_lines_and_characters() {
    assert!(short_message("bad value", None).is_ok());
    assert!(short_message("", None).is_err());
    assert!(short_message(" \n", None).is_err());
    assert!(short_message("a\nb\nc\nd", None).is_ok());
    assert!(short_message("a\nb\nc\nd\ne", None).is_err());
    assert!(short_message(&"x".repeat(160), None).is_ok());
    assert!(short_message(&"x".repeat(161), None).is_err());
    let dir = Path::new("/some/long/scratch/folder");
    let long = format!("{}/{}: bad", dir.display(), "f".repeat(150));
    assert!(short_message(&long, Some(dir)).is_ok());
    assert!(short_message(&long, None).is_err());
}

/// The generator is deterministic and spreads over its range.
#[test]
fn rng_is_seeded_and_covers_its_range() {
    let draw = |seed| {
        let mut r = Rng::new(seed);
        (0..200).map(|_| r.below(7)).collect::<Vec<_>>()
    };
    assert_eq!(draw(1), draw(1));
    assert_ne!(draw(1), draw(2));
    assert!((0..7).all(|k| draw(3).contains(&k)));
}
