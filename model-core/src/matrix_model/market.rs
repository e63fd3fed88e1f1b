//! The line-by-line pass over a Matrix Market file before `nalgebra-sparse` reads it: every
//! error the format allows is found here and reported on one line naming the file and the
//! 1-based line (the reader's own messages are multi-line parser dumps, 0-based, or name Rust
//! types), and an `integer` field is read as real values.

use super::MatrixModelError;
use crate::check::MAX_DOFS;

/// Storage of a Matrix Market file.
#[derive(Clone, Copy, PartialEq)]
enum Storage {
    General,
    Symmetric,
    Skew,
}

/// The header's meaning, as far as the pass needs it.
struct Header {
    /// `array` (dense, column-major values) rather than `coordinate`.
    array: bool,
    storage: Storage,
}

/// The error for `line` of `file`.
fn at(file: &str, line: usize, message: impl Into<String>) -> MatrixModelError {
    MatrixModelError::MatrixMarket {
        file: file.into(),
        line: Some(line),
        message: message.into(),
    }
}

/// The header line read, or the error naming what in it is wrong.
fn header(file: &str, line: usize, text: &str) -> Result<Header, MatrixModelError> {
    let words: Vec<String> = text
        .split_whitespace()
        .map(|w| w.to_ascii_lowercase())
        .collect();
    if words.first().map(String::as_str) != Some("%%matrixmarket") {
        let why =
            "the first line must be a header like `%%MatrixMarket matrix coordinate real general`";
        return Err(at(file, line, why));
    }
    if words.len() != 5 || words[1] != "matrix" {
        let why = "the header must be `%%MatrixMarket matrix FORMAT FIELD STORAGE`";
        return Err(at(file, line, why));
    }
    let array = match words[2].as_str() {
        "array" => true,
        "coordinate" => false,
        w => {
            return Err(at(
                file,
                line,
                format!("format `{w}` is neither `coordinate` nor `array`"),
            ))
        }
    };
    match words[3].as_str() {
        "real" | "double" | "integer" => {}
        "pattern" => {
            return Err(at(
                file,
                line,
                "a `pattern` matrix holds no values; write the entries as `real`",
            ))
        }
        "complex" => {
            return Err(at(
                file,
                line,
                "complex matrices are not supported; write `real` entries",
            ))
        }
        w => {
            return Err(at(
                file,
                line,
                format!("field `{w}` is not `real` or `integer`"),
            ))
        }
    }
    let storage = match words[4].as_str() {
        "general" => Storage::General,
        "symmetric" => Storage::Symmetric,
        "skew-symmetric" => Storage::Skew,
        "hermitian" => {
            return Err(at(
                file,
                line,
                "`hermitian` storage is for complex matrices; write `symmetric`",
            ))
        }
        w => {
            return Err(at(
                file,
                line,
                format!("storage `{w}` is not `general`, `symmetric` or `skew-symmetric`"),
            ))
        }
    };
    Ok(Header { array, storage })
}

/// The size line: rows, columns and (coordinate format) the entry count.
fn size(file: &str, line: usize, text: &str, h: &Header) -> Result<[usize; 3], MatrixModelError> {
    let want = if h.array { 2 } else { 3 };
    let words: Vec<&str> = text.split_whitespace().collect();
    let what = if h.array {
        "`rows columns`"
    } else {
        "`rows columns entries`"
    };
    if words.len() != want || !words.iter().all(|w| w.bytes().all(|b| b.is_ascii_digit())) {
        return Err(at(
            file,
            line,
            format!("the size line must be {what}, got `{}`", clip(text)),
        ));
    }
    let mut dims = [0usize; 3];
    for (d, w) in dims.iter_mut().zip(&words) {
        *d = w.parse().map_err(|_| MatrixModelError::BadLine {
            file: file.into(),
            line,
            message: format!("size `{}` is too large", clip(w)),
        })?;
    }
    let [rows, cols, _] = dims;
    if rows > MAX_DOFS || cols > MAX_DOFS {
        return Err(MatrixModelError::TooManyDofs {
            file: file.into(),
            rows,
            cols,
            limit: MAX_DOFS,
        });
    }
    if rows == 0 || cols == 0 {
        return Err(MatrixModelError::Empty {
            file: file.into(),
            rows,
            cols,
        });
    }
    if h.array {
        // Symmetric and skew-symmetric arrays list the lower triangle (with / without the
        // diagonal), column by column.
        dims[2] = match h.storage {
            Storage::General => rows * cols,
            Storage::Symmetric => rows * (rows + 1) / 2,
            Storage::Skew => rows * (rows - 1) / 2,
        };
    }
    Ok(dims)
}

/// At most 40 characters of `s`, for messages.
fn clip(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

/// A value word read as a finite number, or the error naming the line.
fn value(
    file: &str,
    line: usize,
    w: &str,
    row: usize,
    col: usize,
) -> Result<f64, MatrixModelError> {
    let x: f64 = w
        .parse()
        .map_err(|_| at(file, line, format!("`{}` is not a number", clip(w))))?;
    if !x.is_finite() {
        return Err(MatrixModelError::NonFinite {
            file: file.into(),
            line: Some(line),
            row,
            col,
            value: x,
        });
    }
    Ok(x)
}

/// A 1-based index word of a coordinate line, within `1..=n`.
fn index(file: &str, line: usize, w: &str, n: usize) -> Result<usize, MatrixModelError> {
    if !w.bytes().all(|b| b.is_ascii_digit()) {
        return Err(at(
            file,
            line,
            format!("index `{}` is not a whole number", clip(w)),
        ));
    }
    // More than nine digits would overflow the reader's `row * column` in `usize`.
    if w.trim_start_matches('0').len() > 9 {
        return Err(MatrixModelError::BadLine {
            file: file.into(),
            line,
            message: format!("index `{}` is out of range", clip(w)),
        });
    }
    let i: usize = w.parse().unwrap_or(0);
    if i == 0 {
        return Err(at(
            file,
            line,
            "index 0: Matrix Market rows and columns count from 1",
        ));
    }
    Ok(i.min(n + 1))
}

/// One coordinate line: `row column value`, inside the matrix and, for symmetric storage, in
/// the lower triangle.
fn entry(
    file: &str,
    line: usize,
    words: &[&str],
    dims: [usize; 3],
    h: &Header,
) -> Result<(), MatrixModelError> {
    if words.len() != 3 {
        return Err(at(
            file,
            line,
            format!("an entry is `row column value`, got {} words", words.len()),
        ));
    }
    let (i, j) = (
        index(file, line, words[0], dims[0])?,
        index(file, line, words[1], dims[1])?,
    );
    if i > dims[0] || j > dims[1] {
        return Err(MatrixModelError::BadLine {
            file: file.into(),
            line,
            message: format!(
                "entry ({}, {}) is outside the {} x {} matrix",
                clip(words[0]),
                clip(words[1]),
                dims[0],
                dims[1]
            ),
        });
    }
    match h.storage {
        Storage::Symmetric | Storage::Skew if j > i => {
            return Err(at(file, line, format!("entry ({i}, {j}) is above the diagonal; symmetric storage lists the lower triangle")));
        }
        Storage::Skew if i == j => {
            return Err(at(
                file,
                line,
                format!(
                    "entry ({i}, {j}) is on the diagonal, which skew-symmetric storage leaves out"
                ),
            ));
        }
        _ => {}
    }
    value(file, line, words[2], i, j).map(|_| ())
}

/// Checks `text` line by line and returns it ready for the reader (an `integer` header read as
/// `real`: the reader would refuse integers as `f64`); every error names `file` and a line.
pub(super) fn prepare(file: &str, text: &str) -> Result<String, MatrixModelError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let Some((header_line, header_text)) = lines.by_ref().find(|(_, l)| !l.is_empty()) else {
        return Err(at(file, 1, "the file is empty"));
    };
    let h = header(file, header_line, header_text)?;
    let mut data = lines.filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let Some((size_line, size_text)) = data.next() else {
        return Err(at(file, header_line, "no size line after the header"));
    };
    let dims = size(file, size_line, size_text, &h)?;
    let (rows, expected) = (dims[0], dims[2]);
    // Column-major position of the next array entry, as the format orders them.
    let (mut r, mut c) = (usize::from(h.storage == Storage::Skew), 0usize);
    let mut count = 0usize;
    for (line, l) in data {
        count += 1;
        if count > expected {
            return Err(at(
                file,
                line,
                format!("more entries than the {expected} the size line (line {size_line}) gives"),
            ));
        }
        let words: Vec<&str> = l.split_whitespace().collect();
        if !h.array {
            entry(file, line, &words, dims, &h)?;
            continue;
        }
        if words.len() != 1 {
            return Err(at(
                file,
                line,
                format!("an array entry is one value, got {} words", words.len()),
            ));
        }
        value(file, line, words[0], r + 1, c + 1)?;
        r += 1;
        if r >= rows {
            c += 1;
            r = match h.storage {
                Storage::General => 0,
                Storage::Symmetric => c,
                Storage::Skew => c + 1,
            };
        }
    }
    if count < expected {
        return Err(at(
            file,
            size_line,
            format!("the size line gives {expected} entries, the file has {count}"),
        ));
    }
    // The reader takes `real` only; integers are exact as `f64` up to 2^53, and larger ones
    // round as a `real` field would.
    let real = header_text
        .split_whitespace()
        .map(|w| {
            if w.eq_ignore_ascii_case("integer") {
                "real"
            } else {
                w
            }
        })
        .collect::<Vec<_>>()
        .join(" ");
    Ok(text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == header_line {
                real.as_str()
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n")
}

/// The reader's error on one line: its message's first line and, from a parser dump, the
/// 1-based position (` --> line:column`) and what was expected.
pub(super) fn reader_error(file: &str, message: &str) -> MatrixModelError {
    let position = message.split_once("-->").and_then(|(_, rest)| {
        let pos = rest.split_whitespace().next()?;
        let (l, c) = pos.split_once(':')?;
        Some((l.parse::<usize>().ok()?, c.parse::<usize>().ok()?))
    });
    let expected = message
        .lines()
        .map(str::trim)
        .find_map(|l| l.strip_prefix("= "))
        .map(str::to_string);
    let first = message
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("unreadable");
    let text = match (position, expected) {
        (Some((_, col)), Some(e)) => format!("column {col}: {}", clip(&e)),
        (Some((_, col)), None) => format!("column {col}: cannot be read"),
        _ => clip(first),
    };
    MatrixModelError::MatrixMarket {
        file: file.into(),
        line: position.map(|p| p.0),
        message: text,
    }
}

#[cfg(test)]
mod tests {
    /// A reader error the pass lets through is still one line with the parser's position.
    #[test]
    fn a_parser_dump_becomes_one_line() {
        let dump = "Can't parse the data.\n Error:  --> 3:5\n  |\n3 | 1 1 1.0.0\n  |     ^---\n  |\n  = expected EOI";
        let e = super::reader_error("A.mtx", dump).to_string();
        assert_eq!(
            e,
            "A.mtx, line 3: not a valid Matrix Market file: column 5: expected EOI"
        );
        let e = super::reader_error(
            "A.mtx",
            "Entry: row 0 col 1 should be put into lower triangle",
        );
        assert!(!e.to_string().contains('\n'));
    }
}
