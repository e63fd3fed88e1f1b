//! The engine's term data both roads start from: baked terms over tables.
//!
//! A [`Tables`] is plain data: every term of the plan as `factor * prod(values[slots]) * table`
//! at a block offset, with the slots flattened into one list and the tables in two lists (dense
//! column-major blocks, and test-function vectors at spring points whose outer product is the
//! block). The runtime assembler fills one from quadrature, `brake_model!` exactly at compile
//! time; both group it ([`super::groups::GroupedTables::new`]) and sum the groups. The term
//! tables stay for the modal damping ratios ([`Tables::add_modal`], not linear in its tables;
//! [`Baked::modal_only`] keeps just those terms) and as the independent term-by-term road the
//! tests and benches compare the groups with ([`Tables::add_part`]). [`rebuild_spec`] is the
//! only spec rebuild and [`crate::coefficient::find_slot`] the only coefficient lookup of
//! both roads.

use super::plan::Part;
use crate::coefficient::{for_each_value_mut, Coefficient, CoefficientId, Field, Owner, Rule};
use crate::spec::{Spec, Value};
use std::collections::HashMap;

/// How a term's block is stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Block {
    /// Dense column-major table `dense[table]` with `cols` columns.
    Dense {
        /// Index into [`Tables::dense`].
        table: usize,
        /// Columns of the block.
        cols: usize,
    },
    /// Outer product `vectors[row] vectors[col]^T` (a point spring).
    Outer {
        /// Index into [`Tables::vectors`] of the row body's function values.
        row: usize,
        /// Index into [`Tables::vectors`] of the column body's function values.
        col: usize,
    },
    /// A single 1 at `(i, j)` of the block (rigid-body mass).
    Entry {
        /// Row within the block.
        i: usize,
        /// Column within the block.
        j: usize,
    },
}

/// One baked term: adds `factor * prod(values[slots]) * block` at `(r0, c0)` of `part`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakedTerm {
    /// Matrix part.
    pub part: Part,
    /// First row of the block.
    pub r0: usize,
    /// First column of the block.
    pub c0: usize,
    /// Constant factor.
    pub factor: f64,
    /// Start of this term's coefficient slots in [`Tables::slots`].
    pub slot_start: usize,
    /// How many slots.
    pub slot_len: usize,
    /// The block.
    pub block: Block,
}

/// A body's modal damping ratio, baked: `c_jj += 2 zeta sqrt(k_jj m_jj)` over its own dofs,
/// `k_jj` and `m_jj` summed from its own terms (listed in [`Tables::modal_terms`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BakedModal {
    /// Coefficient slot of `zeta`.
    pub zeta: usize,
    /// First dof of the body.
    pub offset: usize,
    /// Number of dofs of the body.
    pub len: usize,
    /// Start of the body's own mass terms in [`Tables::modal_terms`].
    pub mass_start: usize,
    /// How many mass terms.
    pub mass_len: usize,
    /// Start of the body's own stiffness terms in [`Tables::modal_terms`].
    pub stiffness_start: usize,
    /// How many stiffness terms.
    pub stiffness_len: usize,
}

/// The data of an assembly: terms, their slots and their tables. `D` is a table: `Vec<f64>` at
/// run time, `&'static [f64]` in generated code.
#[derive(Clone, Copy, Debug)]
pub struct Tables<'a, D> {
    /// Every term, in plan order.
    pub terms: &'a [BakedTerm],
    /// The slots of every term, concatenated.
    pub slots: &'a [usize],
    /// Dense column-major tables.
    pub dense: &'a [D],
    /// Test-function vectors at spring points.
    pub vectors: &'a [D],
    /// Bodies with a modal damping ratio.
    pub modal: &'a [BakedModal],
    /// Term indices the modal entries refer to.
    pub modal_terms: &'a [usize],
}

impl<D: AsRef<[f64]>> Tables<'_, D> {
    /// The coefficient product `factor * prod(values[slots])` of a term.
    #[inline]
    pub fn coefficient(&self, t: &BakedTerm, values: &[f64]) -> f64 {
        let slots = &self.slots[t.slot_start..t.slot_start + t.slot_len];
        t.factor * slots.iter().map(|&s| values[s]).product::<f64>()
    }

    /// The exact derivative of a term's coefficient product with respect to `values[slot]`
    /// (zero when the term does not use it; a repeated slot counts once per occurrence).
    pub fn coefficient_derivative(&self, t: &BakedTerm, values: &[f64], slot: usize) -> f64 {
        let slots = &self.slots[t.slot_start..t.slot_start + t.slot_len];
        let mut d = 0.0;
        for (k, &sk) in slots.iter().enumerate() {
            if sk == slot {
                let others: f64 = slots
                    .iter()
                    .enumerate()
                    .filter(|&(l, _)| l != k)
                    .map(|(_, &s)| values[s])
                    .product();
                d += others;
            }
        }
        t.factor * d
    }

    /// Adds the exact derivative of `part` with respect to `values[slot]` into `out` (`n x n`,
    /// column-major), term by term: the same terms and tables as [`Self::add_part`], each with
    /// the derivative of its coefficient product (both roads use
    /// [`super::groups::Groups::add_part_derivative`]; this is the independent road).
    pub fn add_part_derivative(
        &self,
        part: Part,
        values: &[f64],
        slot: usize,
        out: &mut [f64],
        n: usize,
    ) {
        for t in self.terms.iter().filter(|t| t.part == part) {
            let d = self.coefficient_derivative(t, values, slot);
            if d != 0.0 {
                self.add_block(t, d, out, n);
            }
        }
    }

    /// Adds the exact derivative of the modal damping `2 zeta sqrt(k_jj m_jj)` with respect to
    /// `values[slot]` (through `zeta`, and through the body's own mass and stiffness).
    pub fn add_modal_derivative(&self, values: &[f64], slot: usize, out: &mut [f64], n: usize) {
        for m in self.modal {
            let zeta = values[m.zeta];
            let dzeta = if m.zeta == slot { 1.0 } else { 0.0 };
            let mass = &self.modal_terms[m.mass_start..m.mass_start + m.mass_len];
            let stiffness =
                &self.modal_terms[m.stiffness_start..m.stiffness_start + m.stiffness_len];
            for j in 0..m.len {
                // (value, derivative) of a diagonal entry summed over the body's own terms.
                let diagonal = |terms: &[usize]| -> (f64, f64) {
                    terms.iter().fold((0.0, 0.0), |(v, d), &k| {
                        let t = &self.terms[k];
                        let e = self.block_diagonal(t, j);
                        (
                            v + self.coefficient(t, values) * e,
                            d + self.coefficient_derivative(t, values, slot) * e,
                        )
                    })
                };
                let ((mjj, dm), (kjj, dk)) = (diagonal(mass), diagonal(stiffness));
                let root = (kjj.max(0.0) * mjj.max(0.0)).sqrt();
                if root == 0.0 {
                    continue;
                }
                let dc = 2.0 * dzeta * root + zeta * (dk * mjj + kjj * dm) / root;
                let d = m.offset + j;
                if let Some(o) = out.get_mut(d * n + d) {
                    *o += dc;
                }
            }
        }
    }

    /// Adds the terms of `part` with coefficient `values` into `out`, an `n x n` column-major
    /// matrix, term by term (the road before the groups, kept as the tests' independent road).
    /// Terms whose block would not fit are skipped (a plan always fits its own layout).
    #[inline]
    pub fn add_part(&self, part: Part, values: &[f64], out: &mut [f64], n: usize) {
        for t in self.terms.iter().filter(|t| t.part == part) {
            let coef = self.coefficient(t, values);
            if coef == 0.0 {
                continue;
            }
            self.add_block(t, coef, out, n);
        }
    }

    /// Whether the model has any damping (viscous, modal or structural): `None` from
    /// `damping_parts` otherwise.
    pub fn has_damping(&self) -> bool {
        !self.modal.is_empty()
            || self
                .terms
                .iter()
                .any(|t| matches!(t.part, Part::Damping | Part::KImag))
    }

    /// Adds each body's modal damping `2 zeta sqrt(k_jj m_jj)` to the diagonal of `out`
    /// (`n x n`, column-major); zero where `k_jj = 0` (a pad's rigid functions).
    pub fn add_modal(&self, values: &[f64], out: &mut [f64], n: usize) {
        for m in self.modal {
            let zeta = values[m.zeta];
            if zeta == 0.0 {
                continue;
            }
            let mass = &self.modal_terms[m.mass_start..m.mass_start + m.mass_len];
            let stiffness =
                &self.modal_terms[m.stiffness_start..m.stiffness_start + m.stiffness_len];
            for j in 0..m.len {
                let diagonal = |terms: &[usize]| -> f64 {
                    terms
                        .iter()
                        .map(|&k| {
                            let t = &self.terms[k];
                            self.coefficient(t, values) * self.block_diagonal(t, j)
                        })
                        .sum()
                };
                let (mjj, kjj) = (diagonal(mass), diagonal(stiffness));
                let d = m.offset + j;
                if let Some(o) = out.get_mut(d * n + d) {
                    *o += 2.0 * zeta * (kjj.max(0.0) * mjj.max(0.0)).sqrt();
                }
            }
        }
    }

    /// Entry `(j, j)` of a term's block (zero when the block has no such entry).
    fn block_diagonal(&self, t: &BakedTerm, j: usize) -> f64 {
        match t.block {
            Block::Dense { table, cols } => self.dense[table]
                .as_ref()
                .get(j * cols + j)
                .copied()
                .unwrap_or(0.0),
            Block::Outer { row, col } => {
                let u = self.vectors[row].as_ref().get(j).copied().unwrap_or(0.0);
                let w = self.vectors[col].as_ref().get(j).copied().unwrap_or(0.0);
                u * w
            }
            Block::Entry { i, j: k } => f64::from(u8::from(i == j && k == j)),
        }
    }

    /// Adds `coef` times the block of `t` into `out` (`n x n`, column-major).
    #[inline]
    pub fn add_block(&self, t: &BakedTerm, coef: f64, out: &mut [f64], n: usize) {
        let (r0, c0) = (t.r0, t.c0);
        match t.block {
            Block::Dense { table, cols } => {
                // Column-major (as `bake` stores it): each block column is one contiguous
                // update of a matrix column.
                let v = self.dense[table].as_ref();
                let rows = v.len() / cols.max(1);
                if rows == 0 || r0 + rows > n || c0 + cols > n || out.len() < n * n {
                    return;
                }
                for (j, col) in v.chunks_exact(rows).enumerate() {
                    let o = &mut out[(c0 + j) * n + r0..][..rows];
                    for (o, x) in o.iter_mut().zip(col) {
                        *o += coef * x;
                    }
                }
            }
            Block::Outer { row, col } => {
                let (u, w) = (self.vectors[row].as_ref(), self.vectors[col].as_ref());
                if r0 + u.len() > n || c0 + w.len() > n || out.len() < n * n {
                    return;
                }
                for (j, wj) in w.iter().enumerate() {
                    let column = &mut out[(c0 + j) * n + r0..][..u.len()];
                    let cw = coef * wj;
                    for (o, ui) in column.iter_mut().zip(u) {
                        *o += cw * ui;
                    }
                }
            }
            Block::Entry { i, j } => {
                if let Some(o) = out.get_mut((c0 + j) * n + r0 + i) {
                    *o += coef;
                }
            }
        }
    }
}

/// `declared` with every coefficient set to `values` (parameters by index, literals by field):
/// the one spec rebuild of both roads.
pub fn rebuild_spec(mut declared: Spec, ids: &[CoefficientId], values: &[f64]) -> Spec {
    let mut literals: HashMap<(Owner, Field), f64> = HashMap::new();
    for (&id, &v) in ids.iter().zip(values) {
        match id {
            CoefficientId::Param(i) => {
                if let Some(p) = declared.params.get_mut(i) {
                    p.value = v;
                }
            }
            CoefficientId::Field { owner, field } => {
                literals.insert((owner, field), v);
            }
        }
    }
    for_each_value_mut(&mut declared, |owner, field, v| {
        if let (Value::Num(x), Some(&new)) = (&mut *v, literals.get(&(owner, field))) {
            *x = new;
        }
    });
    declared
}

/// An engine's data, owned: what the runtime assembler builds by quadrature and the macro
/// builds exactly and writes out as `static`s.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Baked {
    /// Every term, in plan order.
    pub terms: Vec<BakedTerm>,
    /// The slots of every term, concatenated.
    pub slots: Vec<usize>,
    /// Dense column-major tables.
    pub dense: Vec<Vec<f64>>,
    /// Test-function vectors at spring points.
    pub vectors: Vec<Vec<f64>>,
    /// Bodies with a modal damping ratio.
    pub modal: Vec<BakedModal>,
    /// Term indices the modal entries refer to.
    pub modal_terms: Vec<usize>,
}

impl Baked {
    /// The borrowed view the engine runs on.
    pub fn tables(&self) -> Tables<'_, Vec<f64>> {
        Tables {
            terms: &self.terms,
            slots: &self.slots,
            dense: &self.dense,
            vectors: &self.vectors,
            modal: &self.modal,
            modal_terms: &self.modal_terms,
        }
    }

    /// Only what the modal damping ratios need (the body terms they sum their diagonals from,
    /// with their tables), re-indexed: the groups cover every other sum, so this is all of the
    /// term tables a model keeps.
    pub fn modal_only(&self) -> Baked {
        let mut out = Baked::default();
        let mut term_of: HashMap<usize, usize> = HashMap::new();
        let mut dense_of: HashMap<usize, usize> = HashMap::new();
        let mut vector_of: HashMap<usize, usize> = HashMap::new();
        let mut keep = |k: usize, out: &mut Baked| -> Option<usize> {
            if let Some(&t) = term_of.get(&k) {
                return Some(t);
            }
            let t = *self.terms.get(k)?;
            let mut vector = |v: usize, out: &mut Baked| -> usize {
                *vector_of.entry(v).or_insert_with(|| {
                    out.vectors
                        .push(self.vectors.get(v).cloned().unwrap_or_default());
                    out.vectors.len() - 1
                })
            };
            let block = match t.block {
                Block::Dense { table, cols } => {
                    let table = *dense_of.entry(table).or_insert_with(|| {
                        out.dense
                            .push(self.dense.get(table).cloned().unwrap_or_default());
                        out.dense.len() - 1
                    });
                    Block::Dense { table, cols }
                }
                Block::Outer { row, col } => Block::Outer {
                    row: vector(row, out),
                    col: vector(col, out),
                },
                entry @ Block::Entry { .. } => entry,
            };
            let slot_start = out.slots.len();
            out.slots
                .extend_from_slice(&self.slots[t.slot_start..t.slot_start + t.slot_len]);
            out.terms.push(BakedTerm {
                slot_start,
                block,
                ..t
            });
            term_of.insert(k, out.terms.len() - 1);
            Some(out.terms.len() - 1)
        };
        for m in &self.modal {
            let mut list = |start: usize, len: usize, out: &mut Baked| -> (usize, usize) {
                let first = out.modal_terms.len();
                for &k in self.modal_terms.get(start..start + len).unwrap_or(&[]) {
                    if let Some(t) = keep(k, out) {
                        out.modal_terms.push(t);
                    }
                }
                (first, out.modal_terms.len() - first)
            };
            let (mass_start, mass_len) = list(m.mass_start, m.mass_len, &mut out);
            let (stiffness_start, stiffness_len) =
                list(m.stiffness_start, m.stiffness_len, &mut out);
            out.modal.push(BakedModal {
                mass_start,
                mass_len,
                stiffness_start,
                stiffness_len,
                ..*m
            });
        }
        out
    }
}

/// The coefficient list of a generated model from its baked names, ids and rules.
pub fn coefficient_list(
    names: &[&str],
    ids: &[CoefficientId],
    rules: &[Rule],
    values: &[f64],
) -> Vec<Coefficient> {
    names
        .iter()
        .zip(ids)
        .zip(rules.iter().zip(values))
        .map(|((name, &id), (&rule, &value))| Coefficient {
            id,
            name: (*name).to_string(),
            value,
            rule,
        })
        .collect()
}
