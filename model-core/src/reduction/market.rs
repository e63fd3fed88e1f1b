//! A Matrix Market `coordinate` file (real or integer; general, symmetric or skew-symmetric) read
//! straight into a [`Sparse`] matrix, `O(nnz)` memory: what the sparse roads' tests and benches
//! load DEVX6 with. Brakes given as matrices are read by `matrix_model`'s manifest reader.

use super::{ReductionError, Sparse};
use faer::sparse::{SparseColMat, Triplet};
use std::path::Path;

/// Largest dimension accepted (the solvers index with `usize`; this keeps `n^2` checks finite).
const MAX_N: usize = 100_000_000;

/// The matrix in the Matrix Market file at `path`; errors name the file and the 1-based line.
pub fn read_matrix_market(path: &Path) -> Result<Sparse, ReductionError> {
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| ReductionError::Input(format!("{file}: {e}")))?;
    let err = |line: usize, m: String| ReductionError::Input(format!("{file}:{line}: {m}"));
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let (_, head) = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
    let h: Vec<String> = head
        .split_whitespace()
        .map(str::to_ascii_lowercase)
        .collect();
    let ok_head = h.len() == 5
        && h[0] == "%%matrixmarket"
        && h[1] == "matrix"
        && h[2] == "coordinate"
        && (h[3] == "real" || h[3] == "integer");
    if !ok_head {
        return Err(err(1, format!("header `{head}`: need `%%MatrixMarket matrix coordinate real|integer general|symmetric|skew-symmetric`")));
    }
    let sign = match h[4].as_str() {
        "general" => 0.0,
        "symmetric" => 1.0,
        "skew-symmetric" => -1.0,
        other => {
            return Err(err(
                1,
                format!("storage `{other}` is not general, symmetric or skew-symmetric"),
            ))
        }
    };
    let mut body = lines.filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let (ln, size) = body.next().ok_or_else(|| err(1, "no size line".into()))?;
    let dims: Vec<usize> = size
        .split_whitespace()
        .map(|w| w.parse())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            err(
                ln,
                format!("size line `{size}`: need `ROWS COLUMNS ENTRIES`"),
            )
        })?;
    let [nr, nc, nnz] = dims[..] else {
        return Err(err(
            ln,
            format!("size line `{size}`: need `ROWS COLUMNS ENTRIES`"),
        ));
    };
    if nr > MAX_N || nc > MAX_N || nnz > nr.saturating_mul(nc) {
        return Err(err(
            ln,
            format!("size {nr} x {nc} with {nnz} entries is out of range"),
        ));
    }
    let mut t = Vec::with_capacity(if sign == 0.0 { nnz } else { 2 * nnz });
    for (ln, l) in body {
        let w: Vec<&str> = l.split_whitespace().collect();
        let parsed = (w.len() == 3)
            .then(|| {
                Some((
                    w[0].parse::<usize>().ok()?,
                    w[1].parse::<usize>().ok()?,
                    w[2].parse::<f64>().ok()?,
                ))
            })
            .flatten();
        let Some((i, j, v)) = parsed
            .filter(|&(i, j, v)| (1..=nr).contains(&i) && (1..=nc).contains(&j) && v.is_finite())
        else {
            return Err(err(ln, format!("entry `{l}`: need `ROW COLUMN VALUE`, 1 <= ROW <= {nr}, 1 <= COLUMN <= {nc}, finite")));
        };
        t.push(Triplet::new(i - 1, j - 1, v));
        if sign != 0.0 && i != j {
            t.push(Triplet::new(j - 1, i - 1, sign * v));
        }
    }
    let stored = if sign == 0.0 {
        t.len()
    } else {
        t.iter().filter(|e| e.row >= e.col).count()
    };
    if stored != nnz {
        return Err(err(
            1,
            format!("the size line says {nnz} entries, the file has {stored}"),
        ));
    }
    SparseColMat::try_new_from_triplets(nr, nc, &t).map_err(|e| err(1, format!("{e:?}")))
}
