//! The grouped engine: each matrix part as `sum_g c_g(p) T_g`, one pre-summed sparse table per
//! distinct coefficient product (docs/model.md section 4 writes every term as a constant factor
//! times a product of runtime coefficients times a table).
//!
//! [`GroupedTables::new`] groups the terms of each [`Part`] of a [`Baked`] by the sorted multiset
//! of their coefficient slots, folds each term's constant factor into its table and pre-sums the
//! tables of a group into one pattern that keeps only the structurally non-zero entries (those a
//! term's block covers), stored as runs of contiguous rows within a column. Groups come in the
//! plan order of their first term, and every sum runs in plan order, so the same `Baked` gives
//! the same groups bit for bit: the runtime assembler builds them after quadrature, `brake_model!`
//! builds them at compile time from its exact tables and writes them out as `static`s.
//!
//! [`Groups`] (borrowed, so that generated code can bake it into `static`s) holds the only summing
//! loops of both roads for `M`, `K0`, `K_FF`, `K_LD`, `C` (without modal ratios) and `K_imag`.
//! The modal damping `2 zeta sqrt(k_jj m_jj)` is not linear in its tables and stays on the term
//! tables ([`super::engine::Tables::add_modal`]).
//!
//! No linear algebra here: the macro uses model-core without the `linalg` feature.

use super::engine::{Baked, Block};
use super::plan::Part;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};

/// Counter behind [`Groups::build`]: every [`GroupedTables::new`] gets its own number.
static BUILDS: AtomicU64 = AtomicU64::new(1);

/// A fresh [`Groups::build`] number, for groups built elsewhere (a matrix model's).
pub fn new_build() -> u64 {
    BUILDS.fetch_add(1, Ordering::Relaxed)
}

/// `len` contiguous entries of one column of a group's table, rows `row..row + len`, values at
/// `offset` in the groups' value list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    /// Column of the matrix.
    pub col: usize,
    /// First row of the matrix.
    pub row: usize,
    /// How many rows.
    pub len: usize,
    /// Start of the run's values in [`Groups::values`].
    pub offset: usize,
    /// Whether this group is the first of its part (in group order) to touch these entries:
    /// writing a part assigns them instead of adding, so no pass zeroes the pattern first.
    pub assign: bool,
}

/// The groups of a model, borrowed: slices, so that generated code can bake them into `static`s.
/// Group `g` is `c_g = prod(values[slots(g)])` times the sparse table of its runs. Equality
/// compares the groups themselves, not [`Groups::build`].
#[derive(Clone, Copy, Debug)]
pub struct Groups<'a> {
    /// Which grouping built these tables (0 for `static`s, which their address identifies): a
    /// [`super::reassembly::Reassembly`] rebuilds what other groups wrote, even at a reused
    /// address.
    pub build: u64,
    /// Size of the matrices the groups fit (every run lies within `n x n`).
    pub n: usize,
    /// The part of every group.
    pub parts: &'a [Part],
    /// Group `g`'s slots are `slots[slot_starts[g]..slot_starts[g + 1]]` (one more than groups).
    pub slot_starts: &'a [usize],
    /// The coefficient slots of every group, sorted within a group, concatenated.
    pub slots: &'a [usize],
    /// The exponent of each entry of `slots` (same length), or empty when every exponent is 1
    /// (the beam models: a repeated slot is a square). A matrix model's factors take whole
    /// powers, negative ones too (`omega^-1`), each slot once per group.
    pub powers: &'a [i32],
    /// Group `g`'s runs are `runs[run_starts[g]..run_starts[g + 1]]` (one more than groups).
    pub run_starts: &'a [usize],
    /// The runs of every group, column-major within a group.
    pub runs: &'a [Run],
    /// The pre-summed table entries of every run (constant factors folded in).
    pub values: &'a [f64],
}

/// The groups of a model, owned (what [`GroupedTables::new`] builds from a [`Baked`]).
/// Equality compares the groups themselves, not [`Groups::build`].
#[derive(Clone, Debug, Default)]
pub struct GroupedTables {
    /// See [`Groups::build`].
    pub build: u64,
    /// See [`Groups::n`].
    pub n: usize,
    /// See [`Groups::parts`].
    pub parts: Vec<Part>,
    /// See [`Groups::slot_starts`].
    pub slot_starts: Vec<usize>,
    /// See [`Groups::slots`].
    pub slots: Vec<usize>,
    /// See [`Groups::powers`].
    pub powers: Vec<i32>,
    /// See [`Groups::run_starts`].
    pub run_starts: Vec<usize>,
    /// See [`Groups::runs`].
    pub runs: Vec<Run>,
    /// See [`Groups::values`].
    pub values: Vec<f64>,
}

impl GroupedTables {
    /// Groups the terms of `baked` for `n x n` matrices (a term whose block does not fit is left
    /// out, as the term engine skips it; a plan always fits its own layout).
    pub fn new(baked: &Baked, n: usize) -> GroupedTables {
        let tables = baked.tables();
        // Group of every term: (part, sorted slots), numbered in plan order of first appearance.
        let mut index: HashMap<(Part, Vec<usize>), usize> = HashMap::new();
        let mut keys: Vec<(Part, Vec<usize>)> = Vec::new();
        let mut members: Vec<Vec<usize>> = Vec::new();
        for (k, t) in baked.terms.iter().enumerate() {
            let mut slots = baked.slots[t.slot_start..t.slot_start + t.slot_len].to_vec();
            slots.sort_unstable();
            let key = (t.part, slots);
            let g = *index.entry(key.clone()).or_insert_with(|| {
                keys.push(key);
                members.push(Vec::new());
                keys.len() - 1
            });
            members[g].push(k);
        }
        let mut out = GroupedTables {
            build: BUILDS.fetch_add(1, Ordering::Relaxed),
            n,
            slot_starts: vec![0],
            run_starts: vec![0],
            ..GroupedTables::default()
        };
        // Entries already written by an earlier group of the same part (then a run adds), one
        // flag per matrix entry and part; and one group's running sums, dense, with the entries
        // it has touched. A dense accumulator (not a hash set or a sort of every entry) because
        // this runs on the serial start-up of every command; its memory is that of one matrix.
        let mut seen_by_part: Vec<(Part, Vec<bool>)> = Vec::new();
        let mut sum = vec![0.0; n * n];
        let mut held = vec![false; n * n];
        let mut touched: Vec<usize> = Vec::new();
        for ((part, slots), terms) in keys.into_iter().zip(members) {
            // Each entry's sum runs over the group's terms in plan order, starting from the first
            // term's value (so a lone `-0.0` stays `-0.0`). Columns and rows touched: min..=max.
            let mut bounds = (usize::MAX, 0, usize::MAX, 0);
            touched.clear();
            for &k in &terms {
                let t = &baked.terms[k];
                block_entries(&tables, t, n, |c, r, v| {
                    let at = c * n + r;
                    if held[at] {
                        sum[at] += v;
                    } else {
                        held[at] = true;
                        sum[at] = v;
                        touched.push(at);
                        bounds = (
                            bounds.0.min(c),
                            bounds.1.max(c),
                            bounds.2.min(r),
                            bounds.3.max(r),
                        );
                    }
                });
            }
            // The touched entries in column-major order (`at = col * n + row`): read off the
            // flags within the touched rectangle where it is mostly full (cheaper than sorting,
            // the usual case of a few dense blocks), sorted where it is sparse (a spring
            // coupling far-apart dofs of a large model must not cost a scan of the matrix).
            let area = (bounds.1 + 1)
                .checked_sub(bounds.0)
                .zip((bounds.3 + 1).checked_sub(bounds.2))
                .map(|(c, r)| c * r);
            if area.is_some_and(|area| area <= 8 * touched.len()) {
                touched.clear();
                for c in bounds.0..=bounds.1 {
                    for r in bounds.2..=bounds.3 {
                        if held[c * n + r] {
                            touched.push(c * n + r);
                        }
                    }
                }
            } else {
                touched.sort_unstable();
            }
            let seen = match seen_by_part.iter().position(|(p, _)| *p == part) {
                Some(i) => &mut seen_by_part[i].1,
                None => {
                    seen_by_part.push((part, vec![false; n * n]));
                    &mut seen_by_part.last_mut().expect("just pushed").1
                }
            };
            for &at in &touched {
                let (c, r, v) = (at / n, at % n, sum[at]);
                held[at] = false;
                let assign = !seen[at];
                seen[at] = true;
                let start = out.run_starts.last().copied().unwrap_or(0);
                let extends = out.runs[start..].last().is_some_and(|run: &Run| {
                    run.col == c && run.row + run.len == r && run.assign == assign
                });
                if extends {
                    if let Some(run) = out.runs.last_mut() {
                        run.len += 1;
                    }
                } else {
                    out.runs.push(Run {
                        col: c,
                        row: r,
                        len: 1,
                        offset: out.values.len(),
                        assign,
                    });
                }
                out.values.push(v);
            }
            out.parts.push(part);
            out.slots.extend_from_slice(&slots);
            out.slot_starts.push(out.slots.len());
            out.run_starts.push(out.runs.len());
        }
        out
    }

    /// The borrowed view the engine runs on.
    pub fn groups(&self) -> Groups<'_> {
        Groups {
            build: self.build,
            n: self.n,
            parts: &self.parts,
            slot_starts: &self.slot_starts,
            slots: &self.slots,
            powers: &self.powers,
            run_starts: &self.run_starts,
            runs: &self.runs,
            values: &self.values,
        }
    }
}

impl PartialEq for Groups<'_> {
    fn eq(&self, other: &Self) -> bool {
        (
            self.n,
            self.parts,
            self.slot_starts,
            self.slots,
            self.powers,
        ) == (
            other.n,
            other.parts,
            other.slot_starts,
            other.slots,
            other.powers,
        ) && (self.run_starts, self.runs, self.values)
            == (other.run_starts, other.runs, other.values)
    }
}

impl PartialEq for GroupedTables {
    fn eq(&self, other: &Self) -> bool {
        self.groups() == other.groups()
    }
}

/// Calls `out(col, row, factor * entry)` for every entry of a term's block that fits `n x n`,
/// column by column.
fn block_entries<D: AsRef<[f64]>>(
    tables: &super::engine::Tables<'_, D>,
    t: &super::engine::BakedTerm,
    n: usize,
    mut out: impl FnMut(usize, usize, f64),
) {
    let (r0, c0, f) = (t.r0, t.c0, t.factor);
    match t.block {
        Block::Dense { table, cols } => {
            let Some(v) = tables.dense.get(table).map(AsRef::as_ref) else {
                return;
            };
            let rows = v.len() / cols.max(1);
            if rows == 0 || r0 + rows > n || c0 + cols > n {
                return;
            }
            for (j, col) in v.chunks_exact(rows).enumerate() {
                for (i, x) in col.iter().enumerate() {
                    out(c0 + j, r0 + i, f * x);
                }
            }
        }
        Block::Outer { row, col } => {
            let (Some(u), Some(w)) = (tables.vectors.get(row), tables.vectors.get(col)) else {
                return;
            };
            let (u, w) = (u.as_ref(), w.as_ref());
            if r0 + u.len() > n || c0 + w.len() > n {
                return;
            }
            for (j, wj) in w.iter().enumerate() {
                for (i, ui) in u.iter().enumerate() {
                    out(c0 + j, r0 + i, f * (ui * wj));
                }
            }
        }
        Block::Entry { i, j } => {
            if r0 + i < n && c0 + j < n {
                out(c0 + j, r0 + i, f);
            }
        }
    }
}

impl<'a> Groups<'a> {
    /// Number of groups.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether there are no groups (a model without terms).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The part group `g` adds to.
    pub fn part(&self, g: usize) -> Part {
        self.parts[g]
    }

    /// The coefficient slots of group `g`'s product (sorted; a repeated slot appears repeatedly).
    pub fn slots(&self, g: usize) -> &'a [usize] {
        &self.slots[self.slot_starts[g]..self.slot_starts[g + 1]]
    }

    /// The runs of group `g`.
    pub fn runs(&self, g: usize) -> &'a [Run] {
        &self.runs[self.run_starts[g]..self.run_starts[g + 1]]
    }

    /// How many entries group `g`'s table keeps.
    pub fn nnz(&self, g: usize) -> usize {
        self.runs(g).iter().map(|r| r.len).sum()
    }

    /// The exponents of group `g`'s slots (each 1 when [`Groups::powers`] is empty).
    fn exponents(&self, g: usize) -> impl Iterator<Item = i32> + '_ {
        let range = self.slot_starts[g]..self.slot_starts[g + 1];
        let given = self.powers.get(range.clone());
        range
            .enumerate()
            .map(move |(k, _)| given.map_or(1, |p| p[k]))
    }

    /// The coefficient product `c_g = prod(values[slots(g)]^powers)` (the constant factors
    /// are in the table).
    #[inline]
    pub fn coefficient(&self, g: usize, values: &[f64]) -> f64 {
        if self.powers.is_empty() {
            return self.slots(g).iter().map(|&s| values[s]).product();
        }
        self.slots(g)
            .iter()
            .zip(self.exponents(g))
            .map(|(&s, e)| values[s].powi(e))
            .product()
    }

    /// The exact derivative of `c_g` with respect to `values[slot]` (zero when the group does
    /// not use it; a repeated slot counts once per occurrence).
    pub fn coefficient_derivative(&self, g: usize, values: &[f64], slot: usize) -> f64 {
        let slots = self.slots(g);
        let exps = self
            .powers
            .get(self.slot_starts[g]..self.slot_starts[g + 1]);
        let power = |l: usize| exps.map_or(1, |e| e[l]);
        let mut d = 0.0;
        for (k, &sk) in slots.iter().enumerate() {
            if sk == slot {
                let others: f64 = slots
                    .iter()
                    .enumerate()
                    .filter(|&(l, _)| l != k)
                    .map(|(l, &s)| match power(l) {
                        1 => values[s],
                        e => values[s].powi(e),
                    })
                    .product();
                d += match power(k) {
                    1 => others,
                    e => f64::from(e) * values[sk].powi(e - 1) * others,
                };
            }
        }
        d
    }

    /// The entries `(row, col, T_g[row, col])` of group `g`'s table, column-major.
    pub fn entries(&self, g: usize) -> impl Iterator<Item = (usize, usize, f64)> + 'a {
        let values = self.values;
        self.runs(g).iter().flat_map(move |r| {
            values[r.offset..r.offset + r.len]
                .iter()
                .enumerate()
                .map(move |(k, &v)| (r.row + k, r.col, v))
        })
    }

    /// Whether `out` can hold the groups' `n x n` matrices as `m x m`, column-major.
    fn fits(&self, out: &[f64], m: usize) -> bool {
        self.n <= m && out.len() >= m * m
    }

    /// Adds `coef` times group `g`'s table into `out` (`m x m`, column-major); `assign_first`
    /// assigns the entries this group is the first of its part to touch.
    #[inline]
    fn apply(&self, g: usize, coef: f64, out: &mut [f64], m: usize, assign_first: bool) {
        for r in self.runs(g) {
            let o = &mut out[r.col * m + r.row..][..r.len];
            let v = &self.values[r.offset..][..r.len];
            if assign_first && r.assign {
                for (o, x) in o.iter_mut().zip(v) {
                    *o = coef * x;
                }
            } else {
                for (o, x) in o.iter_mut().zip(v) {
                    *o += coef * x;
                }
            }
        }
    }

    /// Adds `part` with coefficient `values` into `out`, an `m x m` column-major matrix. Does
    /// nothing when the groups do not fit `m x m`.
    #[inline]
    pub fn add_part(&self, part: Part, values: &[f64], out: &mut [f64], m: usize) {
        if !self.fits(out, m) {
            return;
        }
        for g in 0..self.len() {
            if self.parts[g] == part {
                let coef = self.coefficient(g, values);
                if coef != 0.0 {
                    self.apply(g, coef, out, m, false);
                }
            }
        }
    }

    /// Writes `part` with coefficient `values` over its own pattern in `out` (`m x m`,
    /// column-major): every entry of the pattern is assigned by its first group and added to
    /// by the later ones; entries outside the pattern are left alone (zero them once). The one
    /// road of `stiffness_parts` and re-assembly, so both give the same bits.
    #[inline]
    pub fn write_part(&self, part: Part, values: &[f64], out: &mut [f64], m: usize) {
        if !self.fits(out, m) {
            return;
        }
        for g in 0..self.len() {
            if self.parts[g] == part {
                let coef = self.coefficient(g, values);
                self.apply(g, coef, out, m, true);
            }
        }
    }

    /// Adds the exact derivative of `part` with respect to `values[slot]` into `out` (`m x m`,
    /// column-major): each group's table times the derivative of its product. For
    /// `Part::Damping` add the modal ratios' derivative from the term tables too.
    pub fn add_part_derivative(
        &self,
        part: Part,
        values: &[f64],
        slot: usize,
        out: &mut [f64],
        m: usize,
    ) {
        if !self.fits(out, m) {
            return;
        }
        for g in 0..self.len() {
            if self.parts[g] == part {
                let d = self.coefficient_derivative(g, values, slot);
                if d != 0.0 {
                    self.apply(g, d, out, m, false);
                }
            }
        }
    }

    /// Whether a group of `part` uses a coefficient whose value differs (in bits) between `old`
    /// and `new` (slots missing from either count as changed).
    pub fn part_changed(&self, part: Part, old: &[f64], new: &[f64]) -> bool {
        (0..self.len()).any(|g| {
            self.parts[g] == part
                && self
                    .slots(g)
                    .iter()
                    .any(|&s| match (old.get(s), new.get(s)) {
                        (Some(a), Some(b)) => a.to_bits() != b.to_bits(),
                        _ => true,
                    })
        })
    }

    /// Whether any group adds to `part`.
    pub fn has_part(&self, part: Part) -> bool {
        self.parts.contains(&part)
    }
}
