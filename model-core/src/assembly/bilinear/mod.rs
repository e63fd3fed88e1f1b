//! Bilinear forms `y_j^H T x_j` of the coefficient groups' tables (and of any table given as
//! column runs) for every mode of a pair of vector sets, in one SIMD pass: the kernel of the
//! exact sensitivities (`studies::sensitivity`).
//!
//! **The kernel.** The vectors are laid out in blocks of [`BLOCK`] modes, dof-major within a
//! block, real and imaginary parts apart, so that one table entry updates a block of modes with
//! whole SIMD vectors (contiguous loads) and a run of rows is one slice. A column `c` of a table
//! is one accumulation `t_j = sum_r T_rc conj(y_rj)` (two real multiply-adds per entry and mode)
//! followed by `b_j += t_j x_cj`. A group that is one outer product `u w^T` to round-off (a
//! point spring or dashpot `k g g^T`: most of `K0`'s entries on the paper's brake) is found by
//! its pattern and a per-entry check and costs `(|u| + |w|)` instead of `|u| |w|` per mode:
//! `b_j = (sum_r u_r conj(y_rj)) (sum_c w_c x_cj)`. The kernels run in AVX2 with fused
//! multiply-adds where the CPU has them (`pulp`'s runtime dispatch, no `unsafe` here) and as
//! plain multiply-adds elsewhere; the two agree to round-off. On the paper's brake 28 of the 48
//! groups (the point springs, 13,750 of the 23,390 entries) are outer products. All the groups'
//! forms are one pass with the blocks of modes outermost (a block's vectors stay in the
//! first-level cache); the last block, when partly padding, runs only its live vectors.

use super::groups::Run;
use nalgebra::DMatrix;
use num_complex::Complex64;
use pulp::{Arch, Simd, WithSimd};
use std::ops::Range;

/// Modes per block of the kernels: the accumulators of one block stay in registers. Sixteen
/// (four AVX2 vectors each for `Re t`, `Im t`) gives eight independent multiply-add chains,
/// enough to hide their latency at two per cycle; eight gave four and ran latency-bound.
pub const BLOCK: usize = 16;

/// Bilinear forms `y_j^H T_i x_j` of a list of tables for every mode, real and imaginary parts
/// apart, padded like the [`Basis`]: table `i`, mode `j` at `i * stride + j`.
#[derive(Clone, Debug)]
pub(crate) struct Forms {
    pub(crate) stride: usize,
    pub(crate) re: Vec<f64>,
    pub(crate) im: Vec<f64>,
}

impl Forms {
    /// No forms yet, for `stride` (padded) modes.
    pub(crate) fn new(stride: usize) -> Self {
        Forms {
            stride,
            re: Vec::new(),
            im: Vec::new(),
        }
    }

    /// Zero forms for `tables` tables (keeps the buffers).
    pub(crate) fn reset(&mut self, tables: usize) {
        for v in [&mut self.re, &mut self.im] {
            v.clear();
            v.resize(tables * self.stride, 0.0);
        }
    }

    /// Form of table `i` for mode `j`.
    pub(crate) fn at(&self, i: usize, j: usize) -> Complex64 {
        let o = i * self.stride + j;
        Complex64::new(self.re[o], self.im[o])
    }
}

/// One table as column runs over a value list: strictly column-major (so every entry is
/// distinct), every row and column below the model's `n`, every run inside `values`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Table<'a> {
    pub(crate) runs: &'a [Run],
    pub(crate) values: &'a [f64],
}

impl<'a> Table<'a> {
    /// The values of `run` (empty when it lies outside the list, which [`Table::check`]
    /// refuses beforehand).
    #[inline(always)]
    pub(crate) fn values_of(&self, run: &Run) -> &'a [f64] {
        self.values
            .get(run.offset..run.offset + run.len)
            .unwrap_or(&[])
    }

    /// Whether the runs keep the promises of [`Table`] for `n x n`; the error names the run.
    pub(crate) fn check(&self, n: usize, what: &dyn Fn() -> String) -> Result<usize, String> {
        let mut nnz = 0;
        let mut end: Option<(usize, usize)> = None;
        for (i, r) in self.runs.iter().enumerate() {
            let fits = r.col < n
                && r.row.checked_add(r.len).is_some_and(|e| e <= n)
                && r.offset
                    .checked_add(r.len)
                    .is_some_and(|e| e <= self.values.len());
            let ordered = end.is_none_or(|(c, e)| c < r.col || (c == r.col && e <= r.row));
            if !fits || !ordered {
                return Err(format!(
                    "{}: run {i} (column {}, rows {}..{}) is outside {n} x {n} or out of \
                     column-major order",
                    what(),
                    r.col,
                    r.row,
                    r.row.saturating_add(r.len)
                ));
            }
            end = Some((r.col, r.row + r.len));
            nnz += r.len;
        }
        Ok(nnz)
    }

    /// The diagonal entries `(d, T_dd)`.
    pub(crate) fn diagonal(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.runs.iter().filter_map(|r| {
            (r.row <= r.col && r.col < r.row + r.len)
                .then(|| self.values_of(r).get(r.col - r.row).map(|&v| (r.col, v)))
                .flatten()
        })
    }
}

/// A table of our own (a dense matrix's non-zero entries, a diagonal): runs and values.
#[derive(Clone, Debug, Default)]
pub(crate) struct OwnedTable {
    pub(crate) runs: Vec<Run>,
    pub(crate) values: Vec<f64>,
}

impl OwnedTable {
    /// The borrowed view.
    pub(crate) fn table(&self) -> Table<'_> {
        Table {
            runs: &self.runs,
            values: &self.values,
        }
    }

    /// Empties the table (keeps the buffers).
    pub(crate) fn clear(&mut self) {
        self.runs.clear();
        self.values.clear();
    }

    /// Appends entry `(row, col)` (in column-major order), extending the last run when it can.
    pub(crate) fn push(&mut self, row: usize, col: usize, value: f64) {
        if let Some(last) = self.runs.last_mut() {
            if last.col == col && last.row + last.len == row {
                last.len += 1;
                self.values.push(value);
                return;
            }
        }
        self.runs.push(Run {
            col,
            row,
            len: 1,
            offset: self.values.len(),
            assign: false,
        });
        self.values.push(value);
    }

    /// The non-zero entries of a dense matrix.
    pub(crate) fn dense(&mut self, m: &DMatrix<f64>) {
        self.clear();
        for (c, col) in m.column_iter().enumerate() {
            for (r, &v) in col.iter().enumerate() {
                if v != 0.0 {
                    self.push(r, c, v);
                }
            }
        }
    }
}

/// Right and left vectors laid out for the kernels (module docs): the modes in blocks of
/// [`BLOCK`], and within block `b` the dofs one after the other, each as its [`BLOCK`] real
/// parts then its [`BLOCK`] imaginary parts (entry (dof `d`, mode `b BLOCK + l`) at
/// `(b n + d) 2 BLOCK + l`, its imaginary part [`BLOCK`] further). A run of rows of one block is
/// then one contiguous slice the kernels walk without an index check per entry; the modes are
/// padded with zeros to `stride`, a multiple of [`BLOCK`].
#[derive(Clone, Debug)]
pub(crate) struct Basis {
    /// Number of dofs.
    pub(crate) n: usize,
    /// Number of modes.
    pub(crate) modes: usize,
    /// Padded number of modes.
    pub(crate) stride: usize,
    /// The instruction set the kernels run with (detected once).
    pub(crate) arch: Arch,
    /// Right vectors `x`.
    pub(crate) x: Vec<f64>,
    /// Left vectors `y`.
    pub(crate) y: Vec<f64>,
}

/// Values per dof of one block: [`BLOCK`] real parts, then [`BLOCK`] imaginary parts.
pub(crate) const CHUNK: usize = 2 * BLOCK;

impl Basis {
    /// Block `b` of `v` (`x` or `y`): `n` chunks of [`CHUNK`] values.
    #[inline(always)]
    pub(crate) fn block<'v>(&self, v: &'v [f64], b: usize) -> &'v [f64] {
        let len = self.n * CHUNK;
        v.get(b * len..(b + 1) * len).unwrap_or(&[])
    }
}

/// Rows `row..row + len` of a block (empty outside it: the callers check their tables
/// beforehand, so this only keeps the kernels free of panics).
#[inline(always)]
pub(crate) fn rows(block: &[f64], row: usize, len: usize) -> &[f64] {
    block.get(row * CHUNK..(row + len) * CHUNK).unwrap_or(&[])
}

/// The real and imaginary SIMD vectors (`BLOCK / lanes` each) of one dof's chunk.
#[inline(always)]
pub(crate) fn parts<S: Simd>(chunk: &[f64]) -> (&[S::f64s], &[S::f64s]) {
    const ZERO: [f64; CHUNK] = [0.0; CHUNK];
    let c: &[f64; CHUNK] = chunk.try_into().unwrap_or(&ZERO);
    let (re, im) = c.split_at(BLOCK);
    (S::as_simd_f64s(re).0, S::as_simd_f64s(im).0)
}

/// Adds the accumulators `(re, im)` of one block to the forms of table `i` at mode `k0`.
#[inline(always)]
pub(crate) fn store<S: Simd>(
    simd: S,
    (re, im): (&[S::f64s], &[S::f64s]),
    out: &mut Forms,
    i: usize,
    k0: usize,
) {
    let o = i * out.stride + k0;
    for (dst, src) in [(&mut out.re, re), (&mut out.im, im)] {
        if let Some(d) = dst.get_mut(o..o + BLOCK) {
            for (d, &s) in S::as_mut_simd_f64s(d).0.iter_mut().zip(src) {
                *d = simd.add_f64s(*d, s);
            }
        }
    }
}

/// One table of a [`Pass`]: its column runs, or the factors `u`, `w` of its outer product
/// (ranges of the pass's factor list).
#[derive(Clone, Debug)]
pub(crate) enum Item<'a> {
    /// A general table (the kernel of the module docs).
    Runs(Table<'a>),
    /// `u w^T`.
    Outer { u: Range<usize>, w: Range<usize> },
}

/// The forms of every item for every mode: the blocks of modes outermost and every item within
/// a block, so that the block's vectors (`2 n` chunks, 34 kB on the paper's brake) stay in the
/// first-level cache while the tables stream past; table by table, every table read the whole
/// basis from the second level (256 bytes per entry and block) and ran at its bandwidth.
pub(crate) struct Pass<'a> {
    pub(crate) basis: &'a Basis,
    pub(crate) items: &'a [Item<'a>],
    pub(crate) factors: &'a [(usize, f64)],
    pub(crate) out: &'a mut Forms,
}

impl WithSimd for Pass<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Pass {
            basis,
            items,
            factors,
            out,
        } = self;
        // Lanes divide BLOCK (1, 2, 4, 8 or 16), so a block is `full` whole vectors.
        let full = BLOCK / S::F64_LANES;
        for b in 0..basis.stride / BLOCK {
            let (xb, yb) = (basis.block(&basis.x, b), basis.block(&basis.y, b));
            // The vectors with a mode in them: fewer in the last block (66 modes leave 2 of 16).
            let live = (basis.modes - b * BLOCK).min(BLOCK).div_ceil(S::F64_LANES);
            for (i, item) in items.iter().enumerate() {
                let k0 = b * BLOCK;
                let one = One {
                    item,
                    factors,
                    xb,
                    yb,
                };
                // With AVX2 (four lanes) the last block runs only its live vectors, in parts
                // enough for eight chains (the full blocks have them as they are: `P = 1`, the
                // sums entry by entry); other instruction sets run whole blocks.
                match (full, live) {
                    (4, 1) => one.run::<S, 1, 4>(simd, out, i, k0),
                    (4, 2) => one.run::<S, 2, 2>(simd, out, i, k0),
                    (4, 3) => one.run::<S, 3, 2>(simd, out, i, k0),
                    (4, _) => one.run::<S, 4, 1>(simd, out, i, k0),
                    (8, _) => one.run::<S, 8, 1>(simd, out, i, k0),
                    (2, _) => one.run::<S, 2, 1>(simd, out, i, k0),
                    (1, _) => one.run::<S, 1, 1>(simd, out, i, k0),
                    _ => one.run::<S, 16, 1>(simd, out, i, k0),
                }
            }
        }
    }
}

/// One item of a [`Pass`] on one block of modes (vectors `xb`, `yb`).
pub(crate) struct One<'a> {
    pub(crate) item: &'a Item<'a>,
    pub(crate) factors: &'a [(usize, f64)],
    pub(crate) xb: &'a [f64],
    pub(crate) yb: &'a [f64],
}

impl One<'_> {
    /// The forms of the block's first `NV` vectors of modes into table `i` of `out` at `k0`
    /// (a table of runs summed in `P` parts, [`runs_block`]).
    #[inline(always)]
    pub(crate) fn run<S: Simd, const NV: usize, const P: usize>(
        &self,
        simd: S,
        out: &mut Forms,
        i: usize,
        k0: usize,
    ) {
        let (xb, yb) = (self.xb, self.yb);
        let (br, bi) = match self.item {
            Item::Runs(table) => runs_block::<S, NV, P>(simd, *table, xb, yb),
            Item::Outer { u, w } => {
                let u = self.factors.get(u.clone()).unwrap_or(&[]);
                let w = self.factors.get(w.clone()).unwrap_or(&[]);
                outer_block::<S, NV>(simd, u, w, xb, yb)
            }
        };
        store(simd, (&br, &bi), out, i, k0);
    }
}

/// `y_j^H T x_j` of one block of modes (vectors `xb`, `yb`) for a table of runs (module docs,
/// the kernel): `NV` vectors of accumulators (the block's first `NV` lanes), real and imaginary.
/// A column's `t` is summed in `P` interleaved parts (entry `k` of a run into part `k mod P`,
/// the run's last `len mod P` into part 0), added at the column's end: with few vectors one
/// chain of multiply-adds per vector waits on their latency, `P` chains do not. `P = 1` is the
/// plain sum, entry by entry.
#[inline(always)]
pub(crate) fn runs_block<S: Simd, const NV: usize, const P: usize>(
    simd: S,
    table: Table<'_>,
    xb: &[f64],
    yb: &[f64],
) -> ([S::f64s; NV], [S::f64s; NV]) {
    let zero = simd.splat_f64s(0.0);
    let (mut br, mut bi) = ([zero; NV], [zero; NV]);
    let (mut tr, mut ti) = ([[zero; NV]; P], [[zero; NV]; P]);
    let mut runs = table.runs.iter().peekable();
    while let Some(run) = runs.next() {
        // t = sum over the column's entries of T_rc conj(y_r).
        let ys = rows(yb, run.row, run.len);
        let (mut vs, mut yc) = (
            table.values_of(run).chunks_exact(P),
            ys.chunks_exact(P * CHUNK),
        );
        for (v, y) in (&mut vs).zip(&mut yc) {
            for (p, (&v, chunk)) in v.iter().zip(y.chunks_exact(CHUNK)).enumerate() {
                let (yr, yi) = parts::<S>(chunk);
                let v = simd.splat_f64s(v);
                for q in 0..NV {
                    tr[p][q] = simd.mul_add_e_f64s(v, yr[q], tr[p][q]);
                    ti[p][q] = simd.negate_mul_add_e_f64s(v, yi[q], ti[p][q]);
                }
            }
        }
        for (&v, chunk) in vs
            .remainder()
            .iter()
            .zip(yc.remainder().chunks_exact(CHUNK))
        {
            let (yr, yi) = parts::<S>(chunk);
            let v = simd.splat_f64s(v);
            for q in 0..NV {
                tr[0][q] = simd.mul_add_e_f64s(v, yr[q], tr[0][q]);
                ti[0][q] = simd.negate_mul_add_e_f64s(v, yi[q], ti[0][q]);
            }
        }
        if runs.peek().is_some_and(|next| next.col == run.col) {
            continue;
        }
        // Column done: b += t x_c.
        let (xr, xi) = parts::<S>(rows(xb, run.col, 1));
        for q in 0..NV {
            let (mut t_re, mut t_im) = (tr[0][q], ti[0][q]);
            for p in 1..P {
                t_re = simd.add_f64s(t_re, tr[p][q]);
                t_im = simd.add_f64s(t_im, ti[p][q]);
            }
            br[q] = simd.mul_add_e_f64s(t_re, xr[q], br[q]);
            br[q] = simd.negate_mul_add_e_f64s(t_im, xi[q], br[q]);
            bi[q] = simd.mul_add_e_f64s(t_re, xi[q], bi[q]);
            bi[q] = simd.mul_add_e_f64s(t_im, xr[q], bi[q]);
            for p in 0..P {
                tr[p][q] = zero;
                ti[p][q] = zero;
            }
        }
    }
    (br, bi)
}

/// `(sum_r u_r conj(y_rj)) (sum_c w_c x_cj)` of one block of modes: the form of the outer
/// product `u w^T`, as [`runs_block`] returns it.
#[inline(always)]
pub(crate) fn outer_block<S: Simd, const NV: usize>(
    simd: S,
    u: &[(usize, f64)],
    w: &[(usize, f64)],
    xb: &[f64],
    yb: &[f64],
) -> ([S::f64s; NV], [S::f64s; NV]) {
    let zero = simd.splat_f64s(0.0);
    let (mut tr, mut ti) = ([zero; NV], [zero; NV]);
    for &(r, v) in u {
        let (yr, yi) = parts::<S>(rows(yb, r, 1));
        let v = simd.splat_f64s(v);
        for q in 0..NV {
            tr[q] = simd.mul_add_e_f64s(v, yr[q], tr[q]);
            ti[q] = simd.negate_mul_add_e_f64s(v, yi[q], ti[q]);
        }
    }
    let (mut qr, mut qi) = ([zero; NV], [zero; NV]);
    for &(c, v) in w {
        let (xr, xi) = parts::<S>(rows(xb, c, 1));
        let v = simd.splat_f64s(v);
        for q in 0..NV {
            qr[q] = simd.mul_add_e_f64s(v, xr[q], qr[q]);
            qi[q] = simd.mul_add_e_f64s(v, xi[q], qi[q]);
        }
    }
    let (mut br, mut bi) = ([zero; NV], [zero; NV]);
    for q in 0..NV {
        br[q] = simd.mul_f64s(tr[q], qr[q]);
        br[q] = simd.negate_mul_add_e_f64s(ti[q], qi[q], br[q]);
        bi[q] = simd.mul_f64s(tr[q], qi[q]);
        bi[q] = simd.mul_add_e_f64s(ti[q], qr[q], bi[q]);
    }
    (br, bi)
}

impl Basis {
    /// The vectors `x` (right) and `y` (left), `n x modes` each (the caller checks the sizes).
    pub(crate) fn new(x: &DMatrix<Complex64>, y: &DMatrix<Complex64>) -> Basis {
        let (n, modes) = x.shape();
        let stride = modes.div_ceil(BLOCK) * BLOCK;
        // Chunk by chunk (the writes in order), each gathering its block's columns at one dof.
        let lay = |v: &DMatrix<Complex64>| {
            let mut out = vec![0.0; n * stride * 2];
            let cols = v.as_slice();
            for (b, block) in out.chunks_exact_mut((n * CHUNK).max(1)).enumerate() {
                let first = b * BLOCK;
                let width = BLOCK.min(modes - first);
                let src = cols.get(first * n..(first + width) * n).unwrap_or(&[]);
                for (d, chunk) in block.chunks_exact_mut(CHUNK).enumerate() {
                    for (l, z) in src.iter().skip(d).step_by(n).enumerate() {
                        chunk[l] = z.re;
                        chunk[BLOCK + l] = z.im;
                    }
                }
            }
            out
        };
        Basis {
            n,
            modes,
            stride,
            arch: Arch::new(),
            x: lay(x),
            y: lay(y),
        }
    }

    /// The item of a checked table with `nnz` entries: its outer product when it is one (the
    /// factors appended to `factors`), else its runs.
    pub(crate) fn item<'t>(
        &self,
        table: Table<'t>,
        nnz: usize,
        scratch: &mut RankOne,
        factors: &mut Vec<(usize, f64)>,
    ) -> Item<'t> {
        if scratch.factor(table, nnz, self.n) {
            let u = factors.len()..factors.len() + scratch.u.len();
            factors.extend_from_slice(&scratch.u);
            let w = u.end..u.end + scratch.w.len();
            factors.extend_from_slice(&scratch.w);
            Item::Outer { u, w }
        } else {
            Item::Runs(table)
        }
    }

    /// The forms `y_j^H T_i x_j` of every item into `out` (zero first), in one [`Pass`].
    pub(crate) fn forms(&self, items: &[Item<'_>], factors: &[(usize, f64)], out: &mut Forms) {
        out.reset(items.len());
        self.arch.dispatch(Pass {
            basis: self,
            items,
            factors,
            out,
        });
    }
}

/// Relative accuracy to which every entry of a table must equal `u_r w_c` to count as one
/// outer product (a few roundings of the product that built it).
pub(crate) const RANK_ONE_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// The factors of a table that is one outer product, with reused buffers.
#[derive(Clone, Debug, Default)]
pub(crate) struct RankOne {
    /// `(row, u_r)`.
    pub(crate) u: Vec<(usize, f64)>,
    /// `(col, w_c)`.
    pub(crate) w: Vec<(usize, f64)>,
    /// `u` and `w` by dof, NaN where absent (so that an entry outside the product fails the
    /// check); back to NaN after each use.
    pub(crate) u_at: Vec<f64>,
    pub(crate) w_at: Vec<f64>,
}

impl RankOne {
    /// Whether a checked table with `nnz` entries is `u w^T` to [`RANK_ONE_TOLERANCE`] and the
    /// factors pay (`|u| + |w|` well under `|u| |w|`); then `self.u`, `self.w` hold them. The
    /// pivot is the first non-zero entry `(r0, c0)`: `u` is column `c0`, `w` row `r0` over the
    /// pivot. As the entries are distinct, `nnz = |u| |w|` and every entry in `rows(u) x
    /// cols(w)` make the pattern the whole product; the per-entry check does the rest.
    pub(crate) fn factor(&mut self, table: Table<'_>, nnz: usize, n: usize) -> bool {
        self.u.clear();
        self.w.clear();
        if nnz < 16 {
            return false;
        }
        let pivot = table.runs.iter().find_map(|r| {
            let vals = table.values_of(r);
            vals.iter()
                .position(|&v| v != 0.0)
                .map(|k| (r.row + k, r.col, vals[k]))
        });
        let Some((r0, c0, v0)) = pivot else {
            return false;
        };
        if !v0.is_finite() {
            return false;
        }
        for r in table.runs.iter().filter(|r| r.col == c0) {
            let vals = table.values_of(r);
            self.u
                .extend(vals.iter().enumerate().map(|(k, &v)| (r.row + k, v)));
        }
        for r in table.runs {
            if r.row <= r0 && r0 < r.row + r.len {
                if let Some(&v) = table.values_of(r).get(r0 - r.row) {
                    self.w.push((r.col, v / v0));
                }
            }
        }
        let (nu, nw) = (self.u.len(), self.w.len());
        if nu * nw != nnz || 2 * (nu + nw) > nnz {
            return false;
        }
        if self.u_at.len() != n {
            self.u_at = vec![f64::NAN; n];
            self.w_at = vec![f64::NAN; n];
        }
        for &(r, v) in &self.u {
            self.u_at[r] = v;
        }
        for &(c, v) in &self.w {
            self.w_at[c] = v;
        }
        // Per run without an early exit, so that the check vectorises (a NaN factor fails it).
        let ok = table.runs.iter().all(|r| {
            let w = self.w_at[r.col];
            let us = self.u_at.get(r.row..r.row + r.len).unwrap_or(&[]);
            let vals = table.values_of(r);
            us.len() == vals.len()
                && vals.iter().zip(us).fold(true, |ok, (&v, &u)| {
                    ok & ((v - u * w).abs() <= RANK_ONE_TOLERANCE * v.abs())
                })
        });
        for &(r, _) in &self.u {
            self.u_at[r] = f64::NAN;
        }
        for &(c, _) in &self.w {
            self.w_at[c] = f64::NAN;
        }
        ok
    }
}

#[cfg(test)]
mod tests;
