//! Eigenvalue sensitivity `ds/dp` of every mode to every runtime coefficient, from left and
//! right eigenvectors and the exact derivatives of the model's matrices.
//!
//! With `P(s) = s^2 M + s C + K` (`K = K0 + K_FF + K_LD + i K_imag`; `C = 0` without damping),
//! `P(s) x = 0` and `y^H P(s) = 0`, first-order perturbation gives
//!
//! ```text
//! ds/dp = -y^H (s^2 dM/dp + s dC/dp + dK/dp) x / y^H (2 s M + C) x
//! ```
//!
//! (docs/model.md, damping). Undamped, this is the familiar `dnu/dp = y^H (dK - nu dM) x /
//! y^H M x` with `s^2 = -nu`, `ds = -dnu / 2 s`. The expansion is singular at a coalescence
//! (`y^H (2 s M + C) x -> 0`): there the sensitivities grow without bound, as they should, and
//! a denominator of exactly zero gives an infinite `ds/dp`.
//!
//! **Roads** ([`Road`]). Nothing is differenced and nothing re-assembled on the first two:
//! - [`Road::Groups`], for a model with [`Model::groups`] (runtime and generated brakes): the
//!   model is `sum_g c_g(p) T_g`, so with one bilinear form `b_gj = y_j^H T_g x_j` per group and
//!   mode, `ds_j/dp = -sum_g (dc_g/dp) w_g(s_j) b_gj / den_j` with `w = s^2` (mass), `s`
//!   (damping), `1` (the stiffness parts), `i` (`K_imag`), and the denominator from the same
//!   forms: `den_j = 2 s_j sum_{g in M} c_g b_gj + sum_{g in C} c_g b_gj`. The forms of all
//!   modes are one pass over each group's entries (below). The modal damping ratios
//!   (`2 zeta sqrt(k_jj m_jj)` on a body's diagonal, not linear in any table) are not in the
//!   groups: with [`Model::has_modal_damping`] their diagonal comes from `C` and their
//!   derivative from [`Model::derivatives`] (only the diagonal: `y^H D x = sum_d conj(y_d)
//!   D_dd x_d`), less the groups' share.
//! - [`Road::Derivatives`], for a model with [`Model::derivatives`] but no groups (a brake given
//!   as matrices): the dense exact derivatives of each coefficient, their non-zero entries
//!   through the same kernel.
//! - [`Road::Differences`], only for a model that gives neither (the trait allows it): the
//!   central difference `(P(p + D) - P(p - D)) / 2D` of the assembled matrices with `D = p`
//!   (`D = 1` for `p = 0`), exact whatever `D` for matrices of degree at most 2 in each
//!   coefficient (every model of this crate), one-sided `(P(p + D) - P(p)) / D` when the rule of
//!   the coefficient refuses `p - D` (exact for degree 1).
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
//!
//! The public API kept its names; what is new: [`sensitivities_of`] (from a solution with both
//! vectors, on a chosen [`Road`]) and [`Road`]; [`matrix_derivatives`] now takes the model's
//! exact derivatives when it has them and differences only otherwise.

use super::StudyError;
use crate::assembly::{Groups, Part, Run};
use crate::check::Coefficient;
use crate::coefficient::{CoefficientError, Slot};
use crate::model::{DampingParts, Derivatives, Model};
use crate::modes::{solve_model, EigenSolution, Want};
use nalgebra::DMatrix;
use num_complex::Complex64;
use pulp::{Arch, Simd, WithSimd};
use std::ops::Range;

/// `ds/dp` of every mode (rows, sorted by frequency) to every coefficient (columns).
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// The coefficients, in [`Model::coefficients`] order, with the values used.
    pub coefficients: Vec<Coefficient>,
    /// `s` of every mode, sorted by frequency.
    pub s: Vec<Complex64>,
    /// `ds/dp`, `modes x coefficients`, in 1/s per unit of the coefficient.
    pub ds: DMatrix<Complex64>,
}

impl Sensitivity {
    /// Column of a coefficient by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.coefficients.iter().position(|c| c.name == name)
    }

    /// `ds/dp` of mode `mode` to coefficient `name`.
    pub fn ds_dp(&self, mode: usize, name: &str) -> Option<Complex64> {
        self.column(name).map(|c| self.ds[(mode, c)])
    }

    /// `(p / |s|) ds/dp`: relative change of `s` per relative change of `p`.
    pub fn relative(&self, mode: usize, coefficient: usize) -> Complex64 {
        self.ds[(mode, coefficient)] * self.coefficients[coefficient].value / self.s[mode].norm()
    }

    /// The modes (indices) most sensitive in growth rate to coefficient `name`, largest first.
    pub fn growth_ranking(&self, name: &str) -> Vec<usize> {
        let Some(c) = self.column(name) else {
            return Vec::new();
        };
        let mut idx: Vec<usize> = (0..self.s.len()).collect();
        idx.sort_by(|&a, &b| {
            self.ds[(b, c)]
                .re
                .abs()
                .total_cmp(&self.ds[(a, c)].re.abs())
        });
        idx
    }
}

/// Exact derivatives of the model's matrices with respect to one coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixDerivatives {
    /// `dM/dp`.
    pub mass: DMatrix<f64>,
    /// `dK/dp` (real part).
    pub stiffness: DMatrix<f64>,
    /// `dC/dp` and `dK_imag/dp`, when the model declares damping.
    pub damping: Option<DampingParts>,
}

impl From<Derivatives> for MatrixDerivatives {
    fn from(d: Derivatives) -> Self {
        MatrixDerivatives {
            mass: d.mass,
            stiffness: d.stiffness.total(),
            damping: d.damping,
        }
    }
}

/// How [`sensitivities_of`] gets the derivatives of the matrices (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Road {
    /// [`Road::Groups`] when the model has groups, else [`Road::Derivatives`] when it gives
    /// derivatives, else [`Road::Differences`].
    #[default]
    Auto,
    /// The coefficient groups of [`Model::groups`]: one bilinear form per group, every mode at
    /// once (an error for a model without groups).
    Groups,
    /// The dense exact matrices of [`Model::derivatives`], one coefficient at a time (an error
    /// for a model that does not give them).
    Derivatives,
    /// Differences of the assembled matrices (exact for degree <= 2 in each coefficient).
    Differences,
}

/// Modes per block of the kernels: the accumulators of one block stay in registers. Sixteen
/// (four AVX2 vectors each for `Re t`, `Im t`) gives eight independent multiply-add chains,
/// enough to hide their latency at two per cycle; eight gave four and ran latency-bound.
pub const BLOCK: usize = 16;

/// The matrices of `model` at its current coefficients.
fn matrices<M: Model + ?Sized>(model: &M) -> (DMatrix<f64>, DMatrix<f64>, Option<DampingParts>) {
    (model.mass(), model.stiffness(), model.damping_parts())
}

/// `dM/dp`, `dK/dp` and (with damping) `dC/dp`, `dK_imag/dp` of one coefficient: the model's
/// exact [`Model::derivatives`] when it gives them, else differences (module docs).
pub fn matrix_derivatives<M: Model + Clone>(
    model: &M,
    slot: Slot,
) -> Result<MatrixDerivatives, StudyError> {
    let Some(p) = model.value(slot) else {
        return Err(CoefficientError::NoSlot {
            index: slot.index(),
            count: model.coefficients().len(),
        }
        .into());
    };
    match model.derivatives(slot.index()) {
        Some(d) => Ok(d.into()),
        None => differenced(model, slot, p),
    }
}

/// The difference road of [`matrix_derivatives`] for the coefficient at `slot`, at value `p`.
fn differenced<M: Model + Clone>(
    model: &M,
    slot: Slot,
    p: f64,
) -> Result<MatrixDerivatives, StudyError> {
    let d = if p == 0.0 { 1.0 } else { p.abs() };
    let mut m = model.clone();
    m.set(slot, p + d)?;
    let plus = matrices(&m);
    // p - d may be refused (a value that must stay >= 0 or > 0): one-sided then.
    let (minus, h) = match m.set(slot, p - d) {
        Ok(()) => (matrices(&m), 0.5 / d),
        Err(_) => {
            m.set(slot, p)?;
            (matrices(&m), 1.0 / d)
        }
    };
    let damping = match (plus.2, minus.2) {
        (Some(a), Some(b)) => Some(DampingParts {
            c: (a.c - b.c) * h,
            k_imag: (a.k_imag - b.k_imag) * h,
        }),
        _ => None,
    };
    Ok(MatrixDerivatives {
        mass: (plus.0 - minus.0) * h,
        stiffness: (plus.1 - minus.1) * h,
        damping,
    })
}

/// `ds/dp` of every mode to every runtime coefficient of `model` (damped when the model
/// declares damping): one solve with right and left vectors, then [`sensitivities_of`].
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::sensitivities;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let sens = sensitivities(&brake).unwrap();
/// // The most unstable mode's growth rate rises with friction.
/// let top = (0..sens.s.len()).max_by(|&a, &b| sens.s[a].re.total_cmp(&sens.s[b].re)).unwrap();
/// assert!(sens.ds_dp(top, "mu").unwrap().re > 0.0);
/// ```
pub fn sensitivities<M: Model + Clone>(model: &M) -> Result<Sensitivity, StudyError> {
    let sol = solve_model(model, Want::BOTH)?;
    sensitivities_of(model, &sol, Road::Auto)
}

/// `ds/dp` of every mode of `sol` (a solution of `model` at its current coefficients with right
/// and left vectors, as `solve_model(model, Want::BOTH)` gives) to every coefficient, on `road`.
pub fn sensitivities_of<M: Model + Clone>(
    model: &M,
    sol: &EigenSolution,
    road: Road,
) -> Result<Sensitivity, StudyError> {
    let basis = Basis::of(sol, model.ndof())?;
    let coefficients = model.coefficients();
    let mut sums = Sums::new(coefficients.len(), basis.stride);
    let road = match road {
        Road::Auto if model.groups().is_some() => Road::Groups,
        Road::Auto if coefficients.is_empty() || model.derivatives(0).is_some() => {
            Road::Derivatives
        }
        Road::Auto => Road::Differences,
        other => other,
    };
    match road {
        Road::Groups => {
            let Some((groups, values)) = model.groups() else {
                return Err(StudyError::Invalid(
                    "the model has no coefficient groups (Road::Groups)".into(),
                ));
            };
            grouped(model, &groups, &values, &basis, &sol.s, &mut sums)?;
        }
        _ => {
            let (mass, _, damping) = matrices(model);
            let by_difference = road != Road::Derivatives;
            sums.denominator_of(&basis, &sol.s, &mass, damping.as_ref().map(|d| &d.c))?;
            for (p, coef) in coefficients.iter().enumerate() {
                let dp = if by_difference {
                    differenced(model, Slot::at(p), coef.value)?
                } else {
                    match model.derivatives(p) {
                        Some(d) => d.into(),
                        None => {
                            return Err(StudyError::Invalid(format!(
                                "the model gives no exact derivative for coefficient '{}' \
                                 (Road::Derivatives)",
                                coef.name
                            )))
                        }
                    }
                };
                sums.numerator_of(&basis, &sol.s, p, &dp)?;
            }
        }
    }
    Ok(Sensitivity {
        coefficients,
        s: sol.s.clone(),
        ds: sums.finish(&sol.s),
    })
}

/// `ds/dp` of every mode of `sol` (a solution with right and left vectors of the problem with
/// `mass` and `damping`) for the matrix derivatives `dp`:
/// `-y^H (s^2 dM + s dC + dK) x / y^H (2 s M + C) x` (infinite where the denominator vanishes,
/// at a coalescence).
pub fn eigenvalue_derivatives(
    sol: &EigenSolution,
    mass: &DMatrix<f64>,
    damping: Option<&DampingParts>,
    dp: &MatrixDerivatives,
) -> Result<Vec<Complex64>, StudyError> {
    let basis = Basis::of(sol, mass.nrows())?;
    let mut sums = Sums::new(1, basis.stride);
    sums.denominator_of(&basis, &sol.s, mass, damping.map(|d| &d.c))?;
    sums.numerator_of(&basis, &sol.s, 0, dp)?;
    let ds = sums.finish(&sol.s);
    Ok(ds.column(0).iter().copied().collect())
}

/// The weight of a part's bilinear form in the numerator: `s^2` (mass), `s` (damping), `1`
/// (stiffness), `i` (`K_imag`).
fn weight(part: Part, s: Complex64) -> Complex64 {
    match part {
        Part::Mass => s * s,
        Part::Damping => s,
        Part::K0 | Part::Kff | Part::Kld => Complex64::new(1.0, 0.0),
        Part::KImag => Complex64::new(0.0, 1.0),
    }
}

/// Bilinear forms `y_j^H T_i x_j` of a list of tables for every mode, real and imaginary parts
/// apart, padded like the [`Basis`]: table `i`, mode `j` at `i * stride + j`.
#[derive(Clone, Debug)]
struct Forms {
    stride: usize,
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Forms {
    /// No forms yet, for `stride` (padded) modes.
    fn new(stride: usize) -> Self {
        Forms {
            stride,
            re: Vec::new(),
            im: Vec::new(),
        }
    }

    /// Zero forms for `tables` tables (keeps the buffers).
    fn reset(&mut self, tables: usize) {
        for v in [&mut self.re, &mut self.im] {
            v.clear();
            v.resize(tables * self.stride, 0.0);
        }
    }

    /// Form of table `i` for mode `j`.
    fn at(&self, i: usize, j: usize) -> Complex64 {
        let o = i * self.stride + j;
        Complex64::new(self.re[o], self.im[o])
    }
}

/// One table as column runs over a value list: strictly column-major (so every entry is
/// distinct), every row and column below the model's `n`, every run inside `values`.
#[derive(Clone, Copy, Debug)]
struct Table<'a> {
    runs: &'a [Run],
    values: &'a [f64],
}

impl<'a> Table<'a> {
    /// The values of `run` (empty when it lies outside the list, which [`Table::check`]
    /// refuses beforehand).
    #[inline(always)]
    fn values_of(&self, run: &Run) -> &'a [f64] {
        self.values
            .get(run.offset..run.offset + run.len)
            .unwrap_or(&[])
    }

    /// Whether the runs keep the promises of [`Table`] for `n x n`; the error names the run.
    fn check(&self, n: usize, what: &dyn Fn() -> String) -> Result<usize, StudyError> {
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
                return Err(StudyError::Invalid(format!(
                    "{}: run {i} (column {}, rows {}..{}) is outside {n} x {n} or out of \
                     column-major order",
                    what(),
                    r.col,
                    r.row,
                    r.row.saturating_add(r.len)
                )));
            }
            end = Some((r.col, r.row + r.len));
            nnz += r.len;
        }
        Ok(nnz)
    }

    /// The diagonal entries `(d, T_dd)`.
    fn diagonal(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.runs.iter().filter_map(|r| {
            (r.row <= r.col && r.col < r.row + r.len)
                .then(|| self.values_of(r).get(r.col - r.row).map(|&v| (r.col, v)))
                .flatten()
        })
    }
}

/// A table of our own (a dense matrix's non-zero entries, a diagonal): runs and values.
#[derive(Clone, Debug, Default)]
struct OwnedTable {
    runs: Vec<Run>,
    values: Vec<f64>,
}

impl OwnedTable {
    /// The borrowed view.
    fn table(&self) -> Table<'_> {
        Table {
            runs: &self.runs,
            values: &self.values,
        }
    }

    /// Empties the table (keeps the buffers).
    fn clear(&mut self) {
        self.runs.clear();
        self.values.clear();
    }

    /// Appends entry `(row, col)` (in column-major order), extending the last run when it can.
    fn push(&mut self, row: usize, col: usize, value: f64) {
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
    fn dense(&mut self, m: &DMatrix<f64>) {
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
struct Basis {
    /// Number of dofs.
    n: usize,
    /// Number of modes.
    modes: usize,
    /// Padded number of modes.
    stride: usize,
    /// The instruction set the kernels run with (detected once).
    arch: Arch,
    /// Right vectors `x`.
    x: Vec<f64>,
    /// Left vectors `y`.
    y: Vec<f64>,
}

/// Values per dof of one block: [`BLOCK`] real parts, then [`BLOCK`] imaginary parts.
const CHUNK: usize = 2 * BLOCK;

impl Basis {
    /// Block `b` of `v` (`x` or `y`): `n` chunks of [`CHUNK`] values.
    #[inline(always)]
    fn block<'v>(&self, v: &'v [f64], b: usize) -> &'v [f64] {
        let len = self.n * CHUNK;
        v.get(b * len..(b + 1) * len).unwrap_or(&[])
    }
}

/// Rows `row..row + len` of a block (empty outside it: the callers check their tables
/// beforehand, so this only keeps the kernels free of panics).
#[inline(always)]
fn rows(block: &[f64], row: usize, len: usize) -> &[f64] {
    block.get(row * CHUNK..(row + len) * CHUNK).unwrap_or(&[])
}

/// The real and imaginary SIMD vectors (`BLOCK / lanes` each) of one dof's chunk.
#[inline(always)]
fn parts<S: Simd>(chunk: &[f64]) -> (&[S::f64s], &[S::f64s]) {
    const ZERO: [f64; CHUNK] = [0.0; CHUNK];
    let c: &[f64; CHUNK] = chunk.try_into().unwrap_or(&ZERO);
    let (re, im) = c.split_at(BLOCK);
    (S::as_simd_f64s(re).0, S::as_simd_f64s(im).0)
}

/// Adds the accumulators `(re, im)` of one block to the forms of table `i` at mode `k0`.
#[inline(always)]
fn store<S: Simd>(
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
enum Item<'a> {
    /// A general table (the kernel of the module docs).
    Runs(Table<'a>),
    /// `u w^T`.
    Outer { u: Range<usize>, w: Range<usize> },
}

/// The forms of every item for every mode: the blocks of modes outermost and every item within
/// a block, so that the block's vectors (`2 n` chunks, 34 kB on the paper's brake) stay in the
/// first-level cache while the tables stream past; table by table, every table read the whole
/// basis from the second level (256 bytes per entry and block) and ran at its bandwidth.
struct Pass<'a> {
    basis: &'a Basis,
    items: &'a [Item<'a>],
    factors: &'a [(usize, f64)],
    out: &'a mut Forms,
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
struct One<'a> {
    item: &'a Item<'a>,
    factors: &'a [(usize, f64)],
    xb: &'a [f64],
    yb: &'a [f64],
}

impl One<'_> {
    /// The forms of the block's first `NV` vectors of modes into table `i` of `out` at `k0`
    /// (a table of runs summed in `P` parts, [`runs_block`]).
    #[inline(always)]
    fn run<S: Simd, const NV: usize, const P: usize>(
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
fn runs_block<S: Simd, const NV: usize, const P: usize>(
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
fn outer_block<S: Simd, const NV: usize>(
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
    /// The vectors of `sol`, which must have both kinds, `n` rows and one column per mode.
    fn of(sol: &EigenSolution, n: usize) -> Result<Basis, StudyError> {
        let (Some(x), Some(y)) = (&sol.right, &sol.left) else {
            return Err(StudyError::Invalid(
                "eigenvalue derivatives need right and left vectors".into(),
            ));
        };
        let modes = sol.s.len();
        for (what, v) in [("right", x), ("left", y)] {
            if v.nrows() != n || v.ncols() != modes {
                return Err(StudyError::Invalid(format!(
                    "{what} vectors are {} x {}, expected {n} x {modes} (dofs x modes)",
                    v.nrows(),
                    v.ncols()
                )));
            }
        }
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
        Ok(Basis {
            n,
            modes,
            stride,
            arch: Arch::new(),
            x: lay(x),
            y: lay(y),
        })
    }

    /// The item of a checked table with `nnz` entries: its outer product when it is one (the
    /// factors appended to `factors`), else its runs.
    fn item<'t>(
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
    fn forms(&self, items: &[Item<'_>], factors: &[(usize, f64)], out: &mut Forms) {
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
const RANK_ONE_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// The factors of a table that is one outer product, with reused buffers.
#[derive(Clone, Debug, Default)]
struct RankOne {
    /// `(row, u_r)`.
    u: Vec<(usize, f64)>,
    /// `(col, w_c)`.
    w: Vec<(usize, f64)>,
    /// `u` and `w` by dof, NaN where absent (so that an entry outside the product fails the
    /// check); back to NaN after each use.
    u_at: Vec<f64>,
    w_at: Vec<f64>,
}

impl RankOne {
    /// Whether a checked table with `nnz` entries is `u w^T` to [`RANK_ONE_TOLERANCE`] and the
    /// factors pay (`|u| + |w|` well under `|u| |w|`); then `self.u`, `self.w` hold them. The
    /// pivot is the first non-zero entry `(r0, c0)`: `u` is column `c0`, `w` row `r0` over the
    /// pivot. As the entries are distinct, `nnz = |u| |w|` and every entry in `rows(u) x
    /// cols(w)` make the pattern the whole product; the per-entry check does the rest.
    fn factor(&mut self, table: Table<'_>, nnz: usize, n: usize) -> bool {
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

/// The numerators (per coefficient and mode) and denominators (per mode) being summed.
#[derive(Clone, Debug)]
struct Sums {
    /// Number of coefficients.
    coefficients: usize,
    /// Padded number of modes.
    stride: usize,
    /// `sum w(s_j) dc/dp b_j`, coefficient `p` at `p * stride + j`.
    num: Vec<Complex64>,
    /// `y_j^H (2 s_j M + C) x_j`.
    den: Vec<Complex64>,
    /// Reused buffers.
    forms: Forms,
    table: OwnedTable,
    rank_one: RankOne,
    factors: Vec<(usize, f64)>,
}

impl Sums {
    /// Zero sums for `coefficients` coefficients and `stride` (padded) modes.
    fn new(coefficients: usize, stride: usize) -> Self {
        Sums {
            coefficients,
            stride,
            num: vec![Complex64::new(0.0, 0.0); coefficients * stride],
            den: vec![Complex64::new(0.0, 0.0); stride],
            forms: Forms::new(stride),
            table: OwnedTable::default(),
            rank_one: RankOne::default(),
            factors: Vec::new(),
        }
    }

    /// Adds `factor w(part, s_j) b_j` (`b` the forms of table `i`) to the numerators of
    /// coefficient `p`.
    fn add_numerator(&mut self, p: usize, part: Part, factor: f64, s: &[Complex64], i: usize) {
        let num = &mut self.num[p * self.stride..][..s.len()];
        for (j, (n, &sj)) in num.iter_mut().zip(s).enumerate() {
            *n += weight(part, sj) * self.forms.at(i, j) * factor;
        }
    }

    /// Adds `factor b_j` (times `2 s_j` for the mass; `b` the forms of table `i`) to the
    /// denominators.
    fn add_denominator(&mut self, part: Part, factor: f64, s: &[Complex64], i: usize) {
        for (j, (d, &sj)) in self.den.iter_mut().zip(s).enumerate() {
            let w = if part == Part::Mass {
                sj * 2.0
            } else {
                1.0.into()
            };
            *d += w * self.forms.at(i, j) * factor;
        }
    }

    /// The forms of `self.table` into `self.forms` as table 0 (zero first).
    fn forms_of_own_table(&mut self, basis: &Basis) -> Result<(), StudyError> {
        let table = self.table.table();
        let nnz = table.check(basis.n, &|| "a derivative matrix".into())?;
        self.factors.clear();
        let item = basis.item(table, nnz, &mut self.rank_one, &mut self.factors);
        basis.forms(&[item], &self.factors, &mut self.forms);
        Ok(())
    }

    /// The forms of a dense matrix into `self.forms` (zero first).
    fn forms_of_dense(&mut self, basis: &Basis, m: &DMatrix<f64>) -> Result<(), StudyError> {
        if m.nrows() != basis.n || m.ncols() != basis.n {
            return Err(StudyError::Invalid(format!(
                "a matrix is {} x {}, expected {n} x {n}",
                m.nrows(),
                m.ncols(),
                n = basis.n
            )));
        }
        self.table.dense(m);
        self.forms_of_own_table(basis)
    }

    /// Denominators from dense `M` and `C`.
    fn denominator_of(
        &mut self,
        basis: &Basis,
        s: &[Complex64],
        mass: &DMatrix<f64>,
        damping: Option<&DMatrix<f64>>,
    ) -> Result<(), StudyError> {
        self.forms_of_dense(basis, mass)?;
        self.add_denominator(Part::Mass, 1.0, s, 0);
        if let Some(c) = damping {
            self.forms_of_dense(basis, c)?;
            self.add_denominator(Part::Damping, 1.0, s, 0);
        }
        Ok(())
    }

    /// Numerators of coefficient `p` from its dense derivatives.
    fn numerator_of(
        &mut self,
        basis: &Basis,
        s: &[Complex64],
        p: usize,
        dp: &MatrixDerivatives,
    ) -> Result<(), StudyError> {
        let mut parts = vec![(Part::Mass, &dp.mass), (Part::K0, &dp.stiffness)];
        if let Some(d) = &dp.damping {
            parts.push((Part::Damping, &d.c));
            parts.push((Part::KImag, &d.k_imag));
        }
        for (part, m) in parts {
            self.forms_of_dense(basis, m)?;
            self.add_numerator(p, part, 1.0, s, 0);
        }
        Ok(())
    }

    /// `ds/dp = -num / den`, `modes x coefficients` (infinite where `den = 0`).
    fn finish(&self, s: &[Complex64]) -> DMatrix<Complex64> {
        // One reciprocal per mode (a test for zero, not a modulus: no hypot per entry).
        let inverse: Vec<Option<Complex64>> = self.den[..s.len()]
            .iter()
            .map(|d| (d.re != 0.0 || d.im != 0.0).then(|| d.conj() / d.norm_sqr()))
            .collect();
        DMatrix::from_fn(s.len(), self.coefficients, |j, p| match inverse[j] {
            Some(inv) => -self.num[p * self.stride + j] * inv,
            None => Complex64::new(f64::INFINITY, 0.0),
        })
    }
}

/// The groups road (module docs): numerators and denominators from one form per group.
fn grouped<M: Model + ?Sized>(
    model: &M,
    groups: &Groups<'_>,
    values: &[f64],
    basis: &Basis,
    s: &[Complex64],
    sums: &mut Sums,
) -> Result<(), StudyError> {
    let (n, nc) = (basis.n, sums.coefficients);
    if groups.n != n || values.len() != nc {
        return Err(StudyError::Invalid(format!(
            "the model's groups are for {} dofs and {} coefficients, the model has {n} and {nc}",
            groups.n,
            values.len()
        )));
    }
    let modal = model.has_modal_damping();
    // The damping groups, for the modal share.
    let mut damping_groups: Vec<usize> = Vec::new();
    // The groups that count and their items, for one pass over the basis (see [`Pass`]).
    let mut kept: Vec<usize> = Vec::new();
    let mut items: Vec<Item<'_>> = Vec::new();
    sums.factors.clear();
    for g in 0..groups.len() {
        let part = groups.part(g);
        let slots = groups.slots(g);
        let in_denominator = matches!(part, Part::Mass | Part::Damping);
        if slots.is_empty() && !in_denominator {
            continue;
        }
        if let Some(&bad) = slots.iter().find(|&&p| p >= nc) {
            return Err(StudyError::Invalid(format!(
                "group {g} uses coefficient slot {bad}, the model has {nc} coefficients"
            )));
        }
        let table = Table {
            runs: groups.runs(g),
            values: groups.values,
        };
        let nnz = table.check(n, &|| format!("group {g}"))?;
        if modal && part == Part::Damping {
            damping_groups.push(g);
        }
        items.push(basis.item(table, nnz, &mut sums.rank_one, &mut sums.factors));
        kept.push(g);
    }
    basis.forms(&items, &sums.factors, &mut sums.forms);
    for (i, &g) in kept.iter().enumerate() {
        let (part, slots) = (groups.part(g), groups.slots(g));
        if matches!(part, Part::Mass | Part::Damping) {
            sums.add_denominator(part, groups.coefficient(g, values), s, i);
        }
        for (k, &p) in slots.iter().enumerate() {
            // Each distinct slot once (the derivative counts repeats).
            if slots[..k].contains(&p) {
                continue;
            }
            let d = groups.coefficient_derivative(g, values, p);
            if d != 0.0 {
                sums.add_numerator(p, part, d, s, i);
            }
        }
    }
    if modal {
        modal_share(model, groups, values, &damping_groups, basis, s, sums)?;
    }
    Ok(())
}

/// The modal damping's share of the denominators and numerators: its diagonal is `C`'s less
/// the damping groups', its derivative [`Model::derivatives`]' `dC/dp` diagonal less theirs.
fn modal_share<M: Model + ?Sized>(
    model: &M,
    groups: &Groups<'_>,
    values: &[f64],
    damping_groups: &[usize],
    basis: &Basis,
    s: &[Complex64],
    sums: &mut Sums,
) -> Result<(), StudyError> {
    let n = basis.n;
    let square = |what: &str, m: &DMatrix<f64>| {
        if m.nrows() == n && m.ncols() == n {
            Ok(())
        } else {
            Err(StudyError::Invalid(format!(
                "{what} is {} x {}, expected {n} x {n}",
                m.nrows(),
                m.ncols()
            )))
        }
    };
    // The diagonal of `full` less `sum_g scale(g) T_g` over the damping groups, into `out`.
    let modal_diagonal =
        |full: &DMatrix<f64>, scale: &dyn Fn(usize) -> f64, out: &mut OwnedTable| {
            let mut d: Vec<f64> = (0..n).map(|i| full[(i, i)]).collect();
            for &g in damping_groups {
                let c = scale(g);
                if c != 0.0 {
                    let table = Table {
                        runs: groups.runs(g),
                        values: groups.values,
                    };
                    for (i, v) in table.diagonal() {
                        d[i] -= c * v;
                    }
                }
            }
            out.clear();
            for (i, &v) in d.iter().enumerate() {
                if v != 0.0 {
                    out.push(i, i, v);
                }
            }
        };
    let Some(damping) = model.damping_parts() else {
        return Err(StudyError::Invalid(
            "the model declares modal damping but has no damping matrices".into(),
        ));
    };
    square("C", &damping.c)?;
    modal_diagonal(
        &damping.c,
        &|g| groups.coefficient(g, values),
        &mut sums.table,
    );
    sums.forms_of_own_table(basis)?;
    sums.add_denominator(Part::Damping, 1.0, s, 0);
    for (p, coef) in model.coefficients().iter().enumerate() {
        let Some(dc) = model.derivatives(p).and_then(|d| d.damping) else {
            return Err(StudyError::Invalid(format!(
                "the model declares modal damping but gives no exact dC/d{}",
                coef.name
            )));
        };
        square(&format!("dC/d{}", coef.name), &dc.c)?;
        modal_diagonal(
            &dc.c,
            &|g| groups.coefficient_derivative(g, values, p),
            &mut sums.table,
        );
        if sums.table.values.is_empty() {
            continue;
        }
        sums.forms_of_own_table(basis)?;
        sums.add_numerator(p, Part::Damping, 1.0, s, 0);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic values in `[-1, 1)` (a 64-bit linear congruential generator).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }

        fn vectors(&mut self, n: usize, modes: usize) -> DMatrix<Complex64> {
            DMatrix::from_fn(n, modes, |_, _| Complex64::new(self.next(), self.next()))
        }
    }

    /// `y_j^H T x_j` entry by entry, and the sum of the entries' magnitudes (for the tolerance).
    fn entry_by_entry(t: &DMatrix<f64>, sol: &EigenSolution, j: usize) -> (Complex64, f64) {
        let (Some(x), Some(y)) = (&sol.right, &sol.left) else {
            unreachable!("the test's solutions have both kinds of vectors")
        };
        let (mut b, mut scale) = (Complex64::new(0.0, 0.0), 0.0);
        for c in 0..t.ncols() {
            for r in 0..t.nrows() {
                let term = y[(r, j)].conj() * t[(r, c)] * x[(c, j)];
                b += term;
                scale += term.norm();
            }
        }
        (b, scale)
    }

    /// Every block width (the last block's one to four vectors, split in parts, and whole
    /// blocks), both kinds of table and both instruction sets give the forms of the plain sum.
    #[test]
    fn forms_equal_the_entry_by_entry_sum_for_every_block_width_and_kind_of_table() {
        let n = 23;
        let mut rng = Lcg(7);
        // Columns of 0 to 23 rows in one or more runs of varied lengths; not a product.
        let general = DMatrix::from_fn(n, n, |r, c| {
            if r == c || (r * 7 + c * 3) % 5 < 2 {
                rng.next()
            } else {
                0.0
            }
        });
        // A point spring's `k g g^T`-like product over some rows and columns.
        let u: Vec<f64> = (0..n)
            .map(|r| if r % 4 == 1 { 0.0 } else { rng.next() })
            .collect();
        let w: Vec<f64> = (0..n)
            .map(|c| if c % 3 == 0 { 0.0 } else { rng.next() })
            .collect();
        let outer = DMatrix::from_fn(n, n, |r, c| u[r] * w[c]);
        for modes in [1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 15, 16, 17, 20, 31, 33, 47] {
            let sol = EigenSolution {
                s: (0..modes).map(|j| Complex64::new(-0.1, j as f64)).collect(),
                right: Some(rng.vectors(n, modes)),
                left: Some(rng.vectors(n, modes)),
                residuals: Vec::new(),
            };
            let mut basis = Basis::of(&sol, n).unwrap();
            for arch in [Arch::new(), Arch::Scalar] {
                basis.arch = arch;
                let mut sums = Sums::new(0, basis.stride);
                for (what, t, product) in [("general", &general, false), ("outer", &outer, true)] {
                    sums.table.dense(t);
                    let table = sums.table.table();
                    let nnz = table.check(n, &|| what.into()).unwrap();
                    let mut factors = Vec::new();
                    let item = basis.item(table, nnz, &mut sums.rank_one, &mut factors);
                    assert_eq!(matches!(item, Item::Outer { .. }), product, "{what}");
                    // Twice in one pass: the second table's forms are not the first's.
                    basis.forms(&[item.clone(), item], &factors, &mut sums.forms);
                    for j in 0..modes {
                        let (want, scale) = entry_by_entry(t, &sol, j);
                        for i in 0..2 {
                            let got = sums.forms.at(i, j);
                            assert!(
                                (got - want).norm() <= 1e-14 * scale,
                                "{what}, {modes} modes, {arch:?}, table {i}, mode {j}: \
                                 {got} vs {want}"
                            );
                        }
                    }
                }
            }
        }
    }
}
