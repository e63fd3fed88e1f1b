//! The CLI's one error type and its one exit-code policy.
//!
//! Exit codes: 0 success; 1 a computation failed (the eigen-solver did not converge, a result
//! cannot be trusted, writing a file failed); 2 bad usage or bad input (a flag value, a spec or
//! matrix file, an unknown or invalid coefficient value, an output path that would overwrite a
//! file). clap uses 2 for its own errors too. Every conversion from a library error is here, so
//! each command maps the same error to the same code.

use model_core::modes::SolveError;
use model_core::studies::StudyError;
use model_core::CoefficientError;
use model_core::Problems;

/// Exit code of bad usage or bad input.
pub const USAGE: u8 = 2;
/// Exit code of a computation that failed.
pub const FAILURE: u8 = 1;

/// An error for the user, with the exit code it ends the program with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Process exit code ([`USAGE`] or [`FAILURE`]).
    pub code: u8,
    /// What went wrong, for stderr.
    pub message: String,
}

impl CliError {
    /// Bad input (a spec file, a flag value): exit code 2.
    pub fn usage(message: impl Into<String>) -> CliError {
        CliError {
            code: USAGE,
            message: message.into(),
        }
    }

    /// A computation that failed: exit code 1.
    pub fn failure(message: impl Into<String>) -> CliError {
        CliError {
            code: FAILURE,
            message: message.into(),
        }
    }

    /// The same error with `what: ` in front of its message (the code is kept).
    pub fn within(self, what: impl std::fmt::Display) -> CliError {
        CliError {
            code: self.code,
            message: format!("{what}: {}", self.message),
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<StudyError> for CliError {
    fn from(e: StudyError) -> CliError {
        match e {
            StudyError::Coefficient(e) => e.into(),
            StudyError::Solve(e) => e.into(),
            // A spec the study built (a test-function count, a coefficient value) is bad input.
            StudyError::Spec(p) => p.into(),
            StudyError::Invalid(m) => CliError::usage(m),
            StudyError::Stopped => CliError::failure("stopped before the study finished"),
        }
    }
}

impl From<SolveError> for CliError {
    fn from(e: SolveError) -> CliError {
        CliError::failure(format!("solving for the modes: {e}"))
    }
}

impl From<CoefficientError> for CliError {
    fn from(e: CoefficientError) -> CliError {
        match e {
            // The message lists only the parameters; the command lists every name.
            CoefficientError::Unknown { .. } => {
                CliError::usage(format!("{e}; `squeal coefficients` lists them"))
            }
            e => CliError::usage(e.to_string()),
        }
    }
}

impl From<Problems> for CliError {
    fn from(p: Problems) -> CliError {
        CliError::usage(p.to_string().trim_end())
    }
}

/// Writes `text` and a newline to stderr. A stderr that cannot be written (closed, a full disk,
/// `2>/dev/full`) is ignored, where `eprintln!` would panic: the exit code still tells.
pub fn eprint_line(text: &str) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{text}").and_then(|()| err.flush());
}

/// Most lines of an error on stderr (issue 18); longer lists end in a pointer to `squeal check`.
pub const MAX_LINES: usize = 4;
/// Most characters of one line of an error, not counting the folders of absolute paths.
pub const MAX_WIDTH: usize = 160;

/// How wide `word` reads: an absolute path counts as its file name (the rule is about what the
/// program says, not about how deep the user's folders are).
fn width(word: &str) -> usize {
    match word.strip_prefix('/').and_then(|r| r.rsplit_once('/')) {
        Some((_, name)) => name.chars().count() + 1,
        None => word.chars().count(),
    }
}

/// `message` as stderr shows it: lines wrapped at word boundaries to [`MAX_WIDTH`] (continuation
/// lines indented), and at most [`MAX_LINES`] lines, the rest counted in a last line that says
/// where the whole list is.
pub fn shortened(message: &str) -> String {
    let mut lines: Vec<String> = Vec::new();
    for line in message.lines().filter(|l| !l.trim().is_empty()) {
        let indent = line.len() - line.trim_start().len();
        let mut current = line[..indent].to_string();
        let mut used = indent;
        for word in line[indent..].split(' ') {
            let w = width(word);
            if used > indent && used + 1 + w > MAX_WIDTH {
                lines.push(std::mem::take(&mut current));
                current = " ".repeat(indent + 4);
                used = indent + 4;
            } else if used > indent {
                current.push(' ');
                used += 1;
            }
            // A single word wider than a line (a long value) is cut, not wrapped.
            let room = MAX_WIDTH.saturating_sub(used);
            if w > room {
                current.extend(word.chars().take(room.saturating_sub(3)));
                current.push_str("...");
                used = MAX_WIDTH;
            } else {
                current.push_str(word);
                used += w;
            }
        }
        lines.push(current);
    }
    if lines.len() > MAX_LINES {
        let more = lines.len() - (MAX_LINES - 1);
        lines.truncate(MAX_LINES - 1);
        lines.push(format!(
            "  ... and {more} more line(s): `squeal check` with the same brake flags lists every problem"
        ));
    }
    lines.join("\n")
}

/// ` (did you mean `x`?)` for the candidate closest to `name` within a third of its length in
/// edits (at least two), or nothing: for names the CLI itself checks (spec keys, `--body`).
pub fn did_you_mean(name: &str, candidates: &[&str]) -> String {
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(name, c), *c))
        .filter(|&(d, c)| d <= 2.max(name.len() / 3) && d < c.len().max(1))
        .min()
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Long lines wrap, long lists end in a count, and nothing is lost below the limits.
    #[test]
    fn errors_are_at_most_four_lines_of_160_characters() {
        let short = "error: a.toml: bodies.disc.functions: must be even, got 21";
        assert_eq!(shortened(short), short);
        let long = format!("error: x: {}", "word ".repeat(60));
        let wrapped = shortened(&long);
        assert_eq!(wrapped.lines().count(), 2, "{wrapped}");
        assert!(wrapped.lines().all(|l| l.chars().count() <= MAX_WIDTH));
        assert_eq!(
            wrapped.split_whitespace().count(),
            long.split_whitespace().count()
        );
        let list = format!(
            "error: the model has 9 problem(s):\n{}",
            "  p: bad\n".repeat(9)
        );
        let capped = shortened(&list);
        assert_eq!(capped.lines().count(), MAX_LINES, "{capped}");
        assert!(capped.ends_with("lists every problem"), "{capped}");
        let deep = format!("error: /{}/b.toml: bad", "folder/".repeat(40));
        assert_eq!(shortened(&deep), deep);
        let value = format!("error: got {}", "9".repeat(400));
        assert!(shortened(&value)
            .lines()
            .all(|l| l.chars().count() <= MAX_WIDTH));
    }

    #[test]
    fn one_policy_for_every_study_error() {
        let unknown = CoefficientError::Unknown {
            name: "nope".into(),
            known: "mu".into(),
            suggestion: String::new(),
        };
        assert_eq!(CliError::from(StudyError::Coefficient(unknown)).code, USAGE);
        assert_eq!(
            CliError::from(StudyError::Invalid("bad".into())).code,
            USAGE
        );
        assert_eq!(
            CliError::from(StudyError::Spec(Problems(vec![]))).code,
            USAGE
        );
    }

    #[test]
    fn suggestions_are_close_names_only() {
        assert_eq!(
            did_you_mean("lenght", &["length", "ei"]),
            " (did you mean `length`?)"
        );
        assert_eq!(did_you_mean("zzzzzz", &["length", "ei"]), "");
    }

    #[test]
    fn within_keeps_the_code() {
        let e = CliError::failure("x").within("sweep of mu");
        assert_eq!(e.code, FAILURE);
        assert_eq!(e.message, "sweep of mu: x");
    }
}
