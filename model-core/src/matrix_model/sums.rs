//! The dense side of a matrix model of at most `MAX_DOFS` dofs: its mass and the running sums of
//! `K` and `C` that a study moving one coefficient re-adds only from the first part that uses
//! it (module docs of `matrix_model`, *Sums*); and the coefficient groups of every matrix model
//! (one per part, `O(nnz)`).

use super::{Part, Which};
use crate::assembly::{GroupedTables, Part as GroupPart, Run};
use faer::sparse::SparseColMat;
use nalgebra::DMatrix;
use std::collections::HashSet;

/// `out += factor * m`, entry by entry in column order (skipped when `factor` is zero).
pub(super) fn add_scaled(out: &mut DMatrix<f64>, m: &SparseColMat<usize, f64>, factor: f64) {
    if factor == 0.0 {
        return;
    }
    for j in 0..m.ncols() {
        let (rows, values) = super::build::column(m, j);
        let col = &mut out.column_mut(j);
        for (&i, &x) in rows.iter().zip(values) {
            col[i] += factor * x;
        }
    }
}

/// `m` as a dense matrix.
pub(super) fn dense_of(m: &SparseColMat<usize, f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(m.nrows(), m.ncols());
    add_scaled(&mut out, m, 1.0);
    out
}

/// The running sum of one matrix (`K` or `C`): `prefix` holds the parts of `which` before
/// part `from` (in sum order) at the current coefficients; the rest are added on each call.
#[derive(Clone, Debug)]
struct Sum {
    which: Which,
    prefix: DMatrix<f64>,
    from: usize,
    /// The coefficient the prefix was cut for (`None`: only the constant parts).
    key: Option<usize>,
}

impl Sum {
    /// The sum of the constant parts, cut before the first coefficient part.
    fn new(which: Which, parts: &[Part], values: &[f64], n: usize) -> Sum {
        let from = parts
            .iter()
            .position(|p| p.which == which && !p.factor.is_constant())
            .unwrap_or(parts.len());
        let mut s = Sum {
            which,
            prefix: DMatrix::zeros(n, n),
            from,
            key: None,
        };
        s.fill_prefix(parts, values);
        s
    }

    /// Re-sums the prefix: the parts of `which` before `from` at `values`.
    fn fill_prefix(&mut self, parts: &[Part], values: &[f64]) {
        self.prefix.fill(0.0);
        for p in &parts[..self.from] {
            if p.which == self.which {
                add_scaled(&mut self.prefix, &p.matrix, p.factor.value(values));
            }
        }
    }

    /// After coefficient `slot` changed: cut the prefix before the first part that uses it
    /// (nothing to do when the prefix was cut for `slot` already, as no other coefficient
    /// changed since).
    fn moved(&mut self, parts: &[Part], values: &[f64], slot: usize) {
        if self.key == Some(slot) {
            return;
        }
        self.from = parts
            .iter()
            .position(|p| p.which == self.which && p.factor.uses(slot))
            .unwrap_or(parts.len());
        self.key = Some(slot);
        self.fill_prefix(parts, values);
    }

    /// The whole sum at `values`: the prefix, then every later part of `which` in order.
    fn total(&self, parts: &[Part], values: &[f64]) -> DMatrix<f64> {
        let mut out = self.prefix.clone();
        for p in &parts[self.from..] {
            if p.which == self.which {
                add_scaled(&mut out, &p.matrix, p.factor.value(values));
            }
        }
        out
    }
}

/// The dense matrices and groups of a small matrix model.
#[derive(Clone, Debug)]
pub(super) struct Dense {
    mass: DMatrix<f64>,
    stiffness: Sum,
    damping: Option<Sum>,
}

impl Dense {
    /// The dense side of `model` at its current coefficients.
    pub(super) fn new(model: &super::MatrixModel) -> Dense {
        let (parts, n) = (&model.parts, model.n);
        let values = model.values();
        let stiffness = Sum::new(Which::Stiffness, parts, &values, n);
        let damping = model
            .is_damped()
            .then(|| Sum::new(Which::Damping, parts, &values, n));
        Dense {
            mass: parts
                .iter()
                .find(|p| p.which == Which::Mass)
                .map_or_else(|| DMatrix::zeros(n, n), |p| dense_of(&p.matrix)),
            stiffness,
            damping,
        }
    }

    /// `M`.
    pub(super) fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// `K` at `values`.
    pub(super) fn stiffness(&self, parts: &[Part], values: &[f64]) -> DMatrix<f64> {
        self.stiffness.total(parts, values)
    }

    /// `C` at `values`, if the model is damped.
    pub(super) fn damping(&self, parts: &[Part], values: &[f64]) -> Option<DMatrix<f64>> {
        self.damping.as_ref().map(|d| d.total(parts, values))
    }

    /// After coefficient `slot` was set to its entry of `values`.
    pub(super) fn moved(&mut self, parts: &[Part], values: &[f64], slot: usize) {
        self.stiffness.moved(parts, values, slot);
        if let Some(d) = &mut self.damping {
            d.moved(parts, values, slot);
        }
    }
}

/// The group part of a model part: `M`, `C`, and `K` split into `K0` (constant) and `K_LD`.
pub(super) fn group_part(p: &Part) -> GroupPart {
    match p.which {
        Which::Mass => GroupPart::Mass,
        Which::Damping => GroupPart::Damping,
        Which::Stiffness if p.factor.is_constant() => GroupPart::K0,
        Which::Stiffness => GroupPart::Kld,
    }
}

/// One group per part: its coefficient slots and powers, and its matrix times its constant as
/// column runs; an entry is assigned by the first group of its group part that touches it
/// (the entries touched so far are kept as a set: memory `O(nnz)`, never `n^2`).
pub(super) fn grouped(parts: &[Part], n: usize) -> GroupedTables {
    let mut out = GroupedTables {
        build: crate::assembly::groups::new_build(),
        n,
        slot_starts: vec![0],
        run_starts: vec![0],
        ..GroupedTables::default()
    };
    let mut seen: Vec<(GroupPart, HashSet<usize>)> = Vec::new();
    for p in parts {
        let part = group_part(p);
        let k = match seen.iter().position(|(q, _)| *q == part) {
            Some(k) => k,
            None => {
                seen.push((part, HashSet::new()));
                seen.len() - 1
            }
        };
        let touched = &mut seen[k].1;
        for j in 0..n {
            let (rows, values) = super::build::column(&p.matrix, j);
            for (&i, &x) in rows.iter().zip(values) {
                // n <= MAX_READ_DOFS = 10^7, so j n + i < 10^14 fits in usize on 64 bits.
                let assign = touched.insert(j * n + i);
                let extends = out.runs[out.run_starts[out.run_starts.len() - 1]..]
                    .last()
                    .is_some_and(|r: &Run| r.col == j && r.row + r.len == i && r.assign == assign);
                if extends {
                    if let Some(r) = out.runs.last_mut() {
                        r.len += 1;
                    }
                } else {
                    out.runs.push(Run {
                        col: j,
                        row: i,
                        len: 1,
                        offset: out.values.len(),
                        assign,
                    });
                }
                out.values.push(p.factor.constant * x);
            }
        }
        out.parts.push(part);
        out.slots.extend(p.factor.powers.iter().map(|&(s, _)| s));
        out.powers.extend(p.factor.powers.iter().map(|&(_, e)| e));
        out.slot_starts.push(out.slots.len());
        out.run_starts.push(out.runs.len());
    }
    out
}
