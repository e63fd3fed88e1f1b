//! The output options every command shares (`--json`, `--csv`, `--plot FILE`, `--force`), the
//! one JSON writer and the one CSV writer.
//!
//! A plot path is checked before any computation: its extension (`.svg` or `.png`), that its
//! directory exists, that it is not an existing file (unless `--force`) and never one of the
//! command's inputs (`--spec`, `--matrices`), whatever `--force` says.

use super::error::CliError;
use super::plot;
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Output options, flattened into every command that computes something.
#[derive(Args, Clone, Debug, Default)]
pub struct OutputArgs {
    /// Write the result as one JSON document instead of tables.
    #[arg(long)]
    pub json: bool,

    /// Write the result as CSV rows (a header, then one row per record) instead of tables.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,

    /// Also draw the result into FILE (.svg or .png); refuses an existing file unless --force.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,

    /// Let --plot replace an existing file (never one of the command's inputs).
    #[arg(long)]
    pub force: bool,
}

/// What a command can write besides tables.
#[derive(Clone, Copy, Debug, Default)]
pub struct Supports {
    /// `--csv`.
    pub csv: bool,
    /// `--plot`.
    pub plot: bool,
}

/// How the command's stdout is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Plain-text tables.
    Text,
    /// One JSON document.
    Json,
    /// CSV rows.
    Csv,
}

/// The checked output options: what to write, and where to draw.
#[derive(Clone, Debug)]
pub struct Output {
    /// What goes to stdout.
    pub mode: Mode,
    /// The checked plot path and its format.
    pub plot: Option<(PathBuf, plot::Format)>,
}

impl OutputArgs {
    /// Checks the options for `command` before anything is computed: flags the command does not
    /// support, the plot path (extension, directory, existing file, inputs).
    pub fn check(
        &self,
        command: &str,
        supports: Supports,
        inputs: &[&Path],
    ) -> Result<Output, CliError> {
        if self.csv && !supports.csv {
            return Err(CliError::usage(format!(
                "squeal {command} has no CSV output (use --json)"
            )));
        }
        if self.plot.is_some() && !supports.plot {
            return Err(CliError::usage(format!("squeal {command} draws no plot")));
        }
        if self.force && self.plot.is_none() {
            return Err(CliError::usage("--force only applies to --plot FILE"));
        }
        let plot = match &self.plot {
            None => None,
            Some(path) => Some((path.clone(), check_new_file(path, self.force, inputs)?)),
        };
        let mode = if self.json {
            Mode::Json
        } else if self.csv {
            Mode::Csv
        } else {
            Mode::Text
        };
        Ok(Output { mode, plot })
    }
}

/// Checks that `path` may be written as a plot: `.svg`/`.png`, an existing directory, not an
/// existing file unless `force`, never one of `inputs`.
pub fn check_new_file(
    path: &Path,
    force: bool,
    inputs: &[&Path],
) -> Result<plot::Format, CliError> {
    let shown = path.display();
    let format = plot::format_of(path)?;
    let name = path
        .file_name()
        .ok_or_else(|| CliError::usage(format!("--plot {shown}: not a file name")))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let dir = parent.canonicalize().map_err(|e| {
        CliError::usage(format!(
            "--plot {shown}: the directory {} cannot be used: {e}",
            parent.display()
        ))
    })?;
    if !dir.is_dir() {
        return Err(CliError::usage(format!(
            "--plot {shown}: {} is not a directory",
            parent.display()
        )));
    }
    let target = dir.join(name);
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == target) {
            return Err(CliError::usage(format!(
                "--plot {shown}: that is the command's input {}; refusing to write over it",
                input.display()
            )));
        }
    }
    match std::fs::symlink_metadata(&target) {
        Ok(meta) if meta.is_dir() => Err(CliError::usage(format!(
            "--plot {shown}: that is a directory"
        ))),
        Ok(_) if !force => Err(CliError::usage(format!(
            "--plot {shown}: the file exists; pass --force to replace it"
        ))),
        _ => Ok(format),
    }
}

/// One JSON document, pretty-printed, with a final newline.
pub fn json<T: Serialize>(value: &T) -> Result<String, CliError> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::failure(format!("writing JSON: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// CSV text: the header from `R`'s field names (with `rename` applied: the columns named after a
/// coefficient), then one row per record, quoted where a cell needs it.
///
/// `R::default()` gives the header, so that an empty result still has one.
pub fn csv<R: Serialize + Default>(
    rows: impl IntoIterator<Item = R>,
    rename: &[(&str, &str)],
) -> Result<String, CliError> {
    let fail = |e: csv::Error| CliError::failure(format!("writing CSV: {e}"));
    let mut probe = csv::Writer::from_writer(Vec::new());
    probe.serialize(R::default()).map_err(fail)?;
    let probe = probe
        .into_inner()
        .map_err(|e| CliError::failure(format!("writing CSV: {e}")))?;
    let header = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(probe.as_slice())
        .records()
        .next()
        .transpose()
        .map_err(fail)?
        .unwrap_or_default();
    let header: Vec<&str> = header
        .iter()
        .map(|h| {
            rename
                .iter()
                .find(|(from, _)| *from == h)
                .map_or(h, |(_, to)| *to)
        })
        .collect();
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(&header).map_err(fail)?;
    for row in rows {
        w.serialize(row).map_err(fail)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::failure(format!("writing CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| CliError::failure(format!("writing CSV: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, Default)]
    struct Row {
        value: f64,
        name: String,
        count: Option<usize>,
    }

    #[test]
    fn csv_header_comes_from_the_struct_and_cells_are_quoted() {
        let rows = vec![
            Row {
                value: 0.5,
                name: "a, \"b\"".into(),
                count: Some(3),
            },
            Row {
                value: 1.0,
                name: "c".into(),
                count: None,
            },
        ];
        let text = csv(rows, &[("value", "mu")]).unwrap();
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(r.headers().unwrap(), vec!["mu", "name", "count"]);
        let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(&recs[0][1], "a, \"b\"");
        assert_eq!(&recs[1][2], "");
        assert_eq!(csv(Vec::<Row>::new(), &[]).unwrap(), "value,name,count\n");
    }

    #[test]
    fn plot_paths_are_checked_before_anything_runs() {
        let dir = std::env::temp_dir().join(format!("squeal-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let existing = dir.join("old.svg");
        std::fs::write(&existing, "x").unwrap();
        assert_eq!(check_new_file(&existing, false, &[]).unwrap_err().code, 2);
        assert!(check_new_file(&existing, true, &[]).is_ok());
        assert!(check_new_file(&existing, true, &[&existing]).is_err());
        assert!(check_new_file(&dir.join("new.svg"), false, &[]).is_ok());
        assert!(check_new_file(&dir.join("new.gif"), false, &[]).is_err());
        assert!(check_new_file(&dir.join("no/such/new.svg"), false, &[]).is_err());
        assert!(check_new_file(&dir, true, &[]).is_err());
    }
}
