//! The Matrix Market reader: one pass over the lines that checks every rule of the format,
//! reports each error on one line naming the file and the 1-based line, and gives the entries
//! as triplets with the storage expanded (`symmetric`: the lower triangle mirrored; `skew-symmetric`:
//! `A_ji = -A_ij`). `real`, `double` and `integer` fields read as `f64`. Coordinate entries are
//! kept as written, explicit zeros included (a zero at `(n, n)` is how exports fix the size);
//! zeros of `array` files are dropped (they are dense listings, not structure).
//!
//! (A general reader such as `nalgebra-sparse`'s parses each file a second time, refuses the
//! zero diagonal entry FE exports write into skew-symmetric files, and words its errors for a
//! parser; this pass already reads every value.)

use super::{MatrixModelError, MAX_READ_DOFS};
use faer::sparse::Triplet;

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
    if rows > MAX_READ_DOFS || cols > MAX_READ_DOFS {
        return Err(MatrixModelError::TooManyDofs {
            file: file.into(),
            rows,
            cols,
            limit: MAX_READ_DOFS,
        });
    }
    if h.storage != Storage::General && rows != cols {
        return Err(MatrixModelError::NotSquare {
            file: file.into(),
            rows,
            cols,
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
        // Sizes are at most MAX_READ_DOFS, so these products fit in u64.
        dims[2] = match h.storage {
            Storage::General => rows.saturating_mul(cols),
            Storage::Symmetric => rows.saturating_mul(rows + 1) / 2,
            Storage::Skew => rows.saturating_mul(rows - 1) / 2,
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
/// the lower triangle; gives the 0-based `(row, col, value)`.
fn entry(
    file: &str,
    line: usize,
    words: &[&str],
    dims: [usize; 3],
    h: &Header,
) -> Result<(usize, usize, f64), MatrixModelError> {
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
    if matches!(h.storage, Storage::Symmetric | Storage::Skew) && j > i {
        return Err(at(file, line, format!("entry ({i}, {j}) is above the diagonal; symmetric storage lists the lower triangle")));
    }
    let x = value(file, line, words[2], i, j)?;
    // A zero on the diagonal agrees with skew-symmetry (exports write one at (n, n) to fix the
    // size); any other diagonal value cannot.
    if h.storage == Storage::Skew && i == j && x != 0.0 {
        return Err(at(
            file,
            line,
            format!("entry ({i}, {j}) is {x}: the diagonal of a skew-symmetric matrix is zero"),
        ));
    }
    Ok((i - 1, j - 1, x))
}

/// The entries of a Matrix Market file, storage expanded (module docs).
#[derive(Clone, Debug)]
pub(super) struct Entries {
    /// Rows.
    pub(super) rows: usize,
    /// Columns.
    pub(super) cols: usize,
    /// `(row, col, value)`, 0-based, duplicates not yet summed.
    pub(super) triplets: Vec<Triplet<usize, usize, f64>>,
}

impl Entries {
    /// Adds `(i, j, x)` and, for symmetric storage, its mirror.
    fn push(&mut self, storage: Storage, i: usize, j: usize, x: f64) {
        self.triplets.push(Triplet::new(i, j, x));
        if i != j {
            match storage {
                Storage::General => {}
                Storage::Symmetric => self.triplets.push(Triplet::new(j, i, x)),
                Storage::Skew => self.triplets.push(Triplet::new(j, i, -x)),
            }
        }
    }
}

/// Reads `text` line by line into its entries; every error names `file` and a line. Memory is
/// bounded by the text: at most two triplets per data line.
pub(super) fn read(file: &str, text: &str) -> Result<Entries, MatrixModelError> {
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
    // Reserve no more than the text can hold (a line is at least two bytes), whatever the
    // size line claims.
    let mirrored = if h.storage == Storage::General { 1 } else { 2 };
    let mut out = Entries {
        rows,
        cols: dims[1],
        triplets: Vec::with_capacity(expected.min(text.len() / 2 + 1) * mirrored),
    };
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
            let (i, j, x) = entry(file, line, &words, dims, &h)?;
            out.push(h.storage, i, j, x);
            continue;
        }
        if words.len() != 1 {
            return Err(at(
                file,
                line,
                format!("an array entry is one value, got {} words", words.len()),
            ));
        }
        let x = value(file, line, words[0], r + 1, c + 1)?;
        if x != 0.0 {
            out.push(h.storage, r, c, x);
        }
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
    Ok(out)
}

#[cfg(test)]
mod tests {
    fn tuples(e: &super::Entries) -> Vec<(usize, usize, f64)> {
        e.triplets.iter().map(|t| (t.row, t.col, t.val)).collect()
    }

    /// Skew-symmetric storage expands to `-A^T` above the diagonal; a zero diagonal entry is
    /// kept, any other refused.
    #[test]
    fn skew_symmetric_storage_expands_to_minus_the_transpose() {
        let text =
            "%%MatrixMarket matrix coordinate real skew-symmetric\n3 3 3\n2 1 1.5\n3 2 -2\n3 3 0\n";
        let e = super::read("A.mtx", text).unwrap();
        assert_eq!(
            tuples(&e),
            vec![
                (1, 0, 1.5),
                (0, 1, -1.5),
                (2, 1, -2.0),
                (1, 2, 2.0),
                (2, 2, 0.0)
            ]
        );
        let bad = "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n2 2 1\n";
        let err = super::read("A.mtx", bad).unwrap_err().to_string();
        assert_eq!(err, "A.mtx, line 3: not a valid Matrix Market file: entry (2, 2) is 1: the diagonal of a skew-symmetric matrix is zero");
        let array = "%%MatrixMarket matrix array real skew-symmetric\n3 3\n1\n0\n4\n";
        let e = super::read("A.mtx", array).unwrap();
        assert_eq!(
            tuples(&e),
            vec![(1, 0, 1.0), (0, 1, -1.0), (2, 1, 4.0), (1, 2, -4.0)]
        );
    }
}
