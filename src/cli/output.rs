//! The output options every command shares (`--json`, `--csv`, `--plot FILE`, `--force`), the
//! one JSON writer and the one CSV writer.
//!
//! A plot path is checked before any computation: its extension (`.svg` or `.png`), that its
//! directory exists, that it is not an existing file (unless `--force`) and never one of the
//! command's inputs (`--spec`, `--matrices`), whatever `--force` says. It is checked again when
//! written, against every file the command read (bases, .mtx files, scatter files, shards), by
//! canonical path and (device, inode); the file is written beside and renamed into place.

use super::error::CliError;
use super::plot;
use clap::Args;
use model_core::__private::brake::{files_read, shown, FileId};
use serde::Serialize;
use std::io::Write;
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
/// existing file unless `force`, never one of `inputs` or of the files read so far
/// ([`refuse_inputs`]).
pub fn check_new_file(
    path: &Path,
    force: bool,
    inputs: &[&Path],
) -> Result<plot::Format, CliError> {
    let shown = shown(path);
    let format = plot::format_of(path)?;
    let target = target_of(path)?;
    refuse_inputs(path, &target, inputs)?;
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

/// Where `path` is written: its canonical directory joined with its file name (the name itself
/// may be a symlink: the write replaces the link, [`write_file`]).
fn target_of(path: &Path) -> Result<PathBuf, CliError> {
    let plot = shown(path);
    let name = path
        .file_name()
        .ok_or_else(|| CliError::usage(format!("--plot {plot}: not a file name")))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let dir = parent.canonicalize().map_err(|e| {
        CliError::usage(format!(
            "--plot {plot}: the directory {} cannot be used: {e}",
            shown(&parent)
        ))
    })?;
    if !dir.is_dir() {
        return Err(CliError::usage(format!(
            "--plot {plot}: {} is not a directory",
            shown(&parent)
        )));
    }
    Ok(dir.join(name))
}

/// Refuses an output whose target is one of the command's inputs: one of `inputs` or any file
/// read so far ([`model_core::__private::brake::files_read`]: variant bases, .mtx files, scatter files,
/// shards), compared by canonical path and by (device, inode), so that neither a symlink nor a
/// hard link to an input passes.
pub fn refuse_inputs(path: &Path, target: &Path, inputs: &[&Path]) -> Result<(), CliError> {
    // The target as it is now (through a symlink, the file it points at) and the path itself.
    let existing = FileId::of(target).ok();
    let is_target = |input: &FileId| {
        input.canonical == target || existing.as_ref().is_some_and(|t| t.same_file(input))
    };
    let named = inputs
        .iter()
        .filter_map(|p| FileId::of(p).ok().map(|id| (shown(p), id)));
    let read = files_read()
        .into_iter()
        .map(|id| (shown(&id.canonical), id));
    match named.chain(read).find(|(_, id)| is_target(id)) {
        Some((input, _)) => Err(CliError::usage(format!(
            "--plot {}: that is the command's input {input}; refusing to write over it",
            shown(path)
        ))),
        None => Ok(()),
    }
}

/// Writes the file `path` by `write` into a temporary file beside it, renamed into place once
/// complete (a failed or interrupted write leaves any old file whole), after checking again
/// that it is none of the files the command read ([`refuse_inputs`]).
pub fn write_file(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let target = target_of(path)?;
    refuse_inputs(path, &target, &[])?;
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    // The extension stays last: the PNG encoder chooses the format by it.
    let ext = target.extension().unwrap_or_default().to_string_lossy();
    let tmp = target.with_file_name(format!(".{name}.{}.partial.{ext}", std::process::id()));
    let written = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, &target)
            .map_err(|e| CliError::failure(format!("writing {}: {e}", shown(path))))
    });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Capacity of the buffer between a writer and stdout: large enough that a long document goes
/// out in few system calls, small beside any result.
const BUFFER: usize = 64 * 1024;

/// A buffered stdout for the writers below (`Stdout` alone flushes at every newline).
fn stdout() -> std::io::BufWriter<std::io::Stdout> {
    std::io::BufWriter::with_capacity(BUFFER, std::io::stdout())
}

/// The text a command leaves for `main` to print after a writer has streamed its document:
/// nothing, also when the reader closed the pipe (`squeal sweep --json | head`: its choice).
fn streamed(result: std::io::Result<()>, what: &str) -> Result<String, CliError> {
    match result {
        Ok(()) => Ok(String::new()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(String::new()),
        Err(e) => Err(CliError::failure(format!("writing {what}: {e}"))),
    }
}

/// Writes `value` to `w` as one pretty-printed JSON document with a final newline, each part as
/// it is serialised: nothing is built in memory first, so a view that serialises its arrays from
/// iterators ([`super::json::Lazy`]) is written in bounded memory.
pub fn write_json<W: Write, T: Serialize + ?Sized>(mut w: W, value: &T) -> std::io::Result<()> {
    serde_json::to_writer_pretty(&mut w, value).map_err(std::io::Error::from)?;
    w.write_all(b"\n")?;
    w.flush()
}

/// The one JSON writer: `value` streamed to stdout as one pretty-printed document with a final
/// newline ([`write_json`]). Returns the text left for `main` to print: none.
pub fn json<T: Serialize + ?Sized>(value: &T) -> Result<String, CliError> {
    streamed(write_json(stdout(), value), "JSON")
}

/// A CSV writer that writes each row as it comes: the header once, then rows, cells quoted
/// where they need it.
pub struct CsvRows<W: Write> {
    /// The writer (header written by [`CsvRows::new`]; rows by serde or as text records).
    inner: csv::Writer<W>,
}

impl<W: Write> CsvRows<W> {
    /// A writer onto `w` that has written `header`.
    pub fn new<S: AsRef<[u8]>>(w: W, header: &[S]) -> Result<CsvRows<W>, csv::Error> {
        let mut inner = csv::WriterBuilder::new().has_headers(false).from_writer(w);
        inner.write_record(header)?;
        Ok(CsvRows { inner })
    }

    /// Writes one row from a `Serialize` struct (its fields in header order).
    pub fn row<R: Serialize>(&mut self, row: R) -> Result<(), csv::Error> {
        self.inner.serialize(row)
    }

    /// Writes one row of cells given as text.
    pub fn record<S: AsRef<[u8]>>(&mut self, cells: &[S]) -> Result<(), csv::Error> {
        self.inner.write_record(cells)
    }

    /// Writes out what is buffered.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl CsvRows<std::io::BufWriter<std::io::Stdout>> {
    /// A writer onto the buffered stdout that has written `header`.
    pub fn stdout<S: AsRef<[u8]>>(header: &[S]) -> Result<Self, CliError> {
        CsvRows::new(stdout(), header).map_err(|e| csv_failure(&e))
    }
}

/// The header of `R` from its field names, with `rename` applied (the columns named after a
/// coefficient): `R::default()` is serialised once with headers and its first line kept, so the
/// header exists even when there are no rows.
pub fn csv_header<R: Serialize + Default>(
    rename: &[(&str, &str)],
) -> Result<Vec<String>, csv::Error> {
    let mut probe = csv::Writer::from_writer(Vec::new());
    probe.serialize(R::default())?;
    let probe = probe
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    let header = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(probe.as_slice())
        .records()
        .next()
        .transpose()?
        .unwrap_or_default();
    Ok(header
        .iter()
        .map(|h| {
            rename
                .iter()
                .find(|(from, _)| *from == h)
                .map_or(h, |(_, to)| *to)
                .to_string()
        })
        .collect())
}

/// Writes CSV to `w`: the header of `R` ([`csv_header`]), then one row per record as it comes.
pub fn write_csv<W: Write, R: Serialize + Default>(
    w: W,
    rows: impl IntoIterator<Item = R>,
    rename: &[(&str, &str)],
) -> Result<(), csv::Error> {
    let mut out = CsvRows::new(w, &csv_header::<R>(rename)?)?;
    for row in rows {
        out.row(row)?;
    }
    Ok(out.flush()?)
}

/// A CSV error as a failure.
fn csv_failure(e: &csv::Error) -> CliError {
    CliError::failure(format!("writing CSV: {e}"))
}

/// A CSV error, except a closed pipe: the reader's choice, not a failure ([`streamed`]).
pub fn closed_pipe(e: &csv::Error) -> Result<(), CliError> {
    match e.kind() {
        csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        _ => Err(csv_failure(e)),
    }
}

/// The one CSV writer for rows of a `Serialize` struct: [`write_csv`] streamed to stdout.
/// Returns the text left for `main` to print: none.
pub fn csv<R: Serialize + Default>(
    rows: impl IntoIterator<Item = R>,
    rename: &[(&str, &str)],
) -> Result<String, CliError> {
    write_csv(stdout(), rows, rename).or_else(|e| closed_pipe(&e))?;
    Ok(String::new())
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
        let text = csv_text(rows, &[("value", "mu")]);
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(r.headers().unwrap(), vec!["mu", "name", "count"]);
        let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(&recs[0][1], "a, \"b\"");
        assert_eq!(&recs[1][2], "");
        assert_eq!(csv_text(Vec::<Row>::new(), &[]), "value,name,count\n");
    }

    /// What [`write_csv`] writes, as text.
    fn csv_text(rows: Vec<Row>, rename: &[(&str, &str)]) -> String {
        let mut out = Vec::new();
        write_csv(&mut out, rows, rename).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn csv_rows_stream_the_same_bytes_as_one_document() {
        // Independent road: the csv crate's own writer with headers, on the whole list at once.
        let rows = |n: usize| {
            (0..n).map(|i| Row {
                value: i as f64 / 7.0,
                name: format!("r,{i}"),
                count: (i % 2 == 0).then_some(i),
            })
        };
        let mut whole = csv::Writer::from_writer(Vec::new());
        for r in rows(50) {
            whole.serialize(r).unwrap();
        }
        let whole = String::from_utf8(whole.into_inner().unwrap()).unwrap();
        assert_eq!(csv_text(rows(50).collect(), &[]), whole);
    }

    #[test]
    fn json_streams_the_same_bytes_as_serde_json_builds() {
        #[derive(Serialize)]
        struct Doc {
            name: &'static str,
            rows: Vec<Row>,
            empty: Vec<f64>,
            lazy: crate::cli::json::Lazy<Box<dyn Fn() -> std::ops::Range<u32>>>,
        }
        let doc = Doc {
            name: "x",
            rows: vec![
                Row::default(),
                Row {
                    value: -1.5e300,
                    name: "\"q\"".into(),
                    count: Some(2),
                },
            ],
            empty: vec![],
            lazy: crate::cli::json::Lazy(Box::new(|| 3..7)),
        };
        let mut out = Vec::new();
        write_json(&mut out, &doc).unwrap();
        let mut whole = serde_json::to_string_pretty(&doc).unwrap();
        whole.push('\n');
        assert_eq!(String::from_utf8(out).unwrap(), whole);
        // The lazy array is an ordinary JSON array.
        assert!(
            whole.contains("\"lazy\": [\n    3,\n    4,\n    5,\n    6\n  ]"),
            "{whole}"
        );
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
