//! The shared harness of the CLI tests: run `squeal`, read what it printed, make scratch files.
//! Each test binary uses part of it (hence `dead_code` allowed for the rest).

#![allow(dead_code)]

pub mod nullable;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `squeal` with `args` and waits for it.
pub fn squeal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(args)
        .output()
        .expect("run squeal")
}

/// What `squeal` printed on stdout.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 stdout")
}

/// What `squeal` printed on stderr; for a failed run, checked to be a short error
/// ([`short_error`]), so every CLI test that reads a failure enforces the rule.
pub fn stderr(o: &Output) -> String {
    let text = String::from_utf8(o.stderr.clone()).expect("utf-8 stderr");
    if !o.status.success() {
        if let Err(why) = short_error(&text) {
            panic!("{why}");
        }
    }
    text
}

/// Most lines of an error message (issue 18), blank lines not counted.
pub const MAX_ERROR_LINES: usize = 4;
/// Most characters of one line of an error message.
pub const MAX_ERROR_WIDTH: usize = 160;

/// `Err` unless `message` is a non-empty error of at most [`MAX_ERROR_LINES`] lines of at most
/// [`MAX_ERROR_WIDTH`] characters (the rule of every error message; lists a user asks for are
/// output, not errors).
pub fn short_error(message: &str) -> Result<(), String> {
    // The folders of absolute paths are not counted: the rule is about what the program says,
    // not about how long this machine's paths are (the file name stays).
    let text: String = message
        .lines()
        .map(|l| {
            l.split(' ')
                .map(
                    |w| match w.strip_prefix('/').and_then(|r| r.rsplit_once('/')) {
                        Some((_, name)) => name,
                        None => w,
                    },
                )
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    if lines.is_empty() {
        return Err("a failed run said nothing on stderr".into());
    }
    if lines.len() > MAX_ERROR_LINES {
        return Err(format!(
            "an error of {} lines (at most {MAX_ERROR_LINES}):\n{message}",
            lines.len()
        ));
    }
    match lines.iter().find(|l| l.chars().count() > MAX_ERROR_WIDTH) {
        Some(l) => Err(format!(
            "an error line of {} characters (at most {MAX_ERROR_WIDTH}):\n{message}",
            l.chars().count()
        )),
        None => Ok(()),
    }
}

/// The JSON document of a run that must succeed.
pub fn json(args: &[&str]) -> serde_json::Value {
    let o = squeal(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("stdout is one JSON document")
}

/// The modes of `squeal analyze --json` with `args`.
pub fn modes(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["analyze", "--json"];
    all.extend_from_slice(args);
    json(&all)["modes"].clone()
}

/// A fresh, empty directory for one test (`test` names it), under the system's temp dir.
pub fn scratch(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("squeal-test-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a scratch directory");
    d
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write a scratch file");
    path
}

/// A file of the shipped minimal 2-dof example (examples/minimal_2dof/), as a path argument.
pub fn minimal_2dof(file: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/minimal_2dof")
        .join(file)
        .display()
        .to_string()
}
