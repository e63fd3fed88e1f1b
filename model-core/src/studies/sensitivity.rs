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
//! **The kernel** (`assembly::bilinear`): all the groups' forms of a block of modes in one SIMD
//! pass, a group that is one outer product (a point spring) at the cost of its two factors.
//!
//! The public API kept its names; what is new: [`sensitivities_of`] (from a solution with both
//! vectors, on a chosen [`Road`]) and [`Road`]; [`matrix_derivatives`] now takes the model's
//! exact derivatives when it has them and differences only otherwise.

use super::StudyError;
mod derivatives;

use derivatives::{differenced, matrices};
pub use derivatives::{matrix_derivatives, MatrixDerivatives};

use crate::assembly::bilinear::{Basis, Forms, Item, OwnedTable, RankOne, Table};
use crate::assembly::{Groups, Part};
use crate::check::Coefficient;
use crate::coefficient::Slot;
use crate::model::{DampingParts, Model};
use crate::modes::{solve_model, EigenSolution, Want};
use nalgebra::DMatrix;
use num_complex::Complex64;

pub use crate::assembly::bilinear::BLOCK;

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
    let basis = basis_of(sol, model.ndof())?;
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
    let basis = basis_of(sol, mass.nrows())?;
    let mut sums = Sums::new(1, basis.stride);
    sums.denominator_of(&basis, &sol.s, mass, damping.map(|d| &d.c))?;
    sums.numerator_of(&basis, &sol.s, 0, dp)?;
    let ds = sums.finish(&sol.s);
    Ok(ds.column(0).iter().copied().collect())
}

/// The kernel's vectors of `sol`, which must have both kinds, `n` rows and one column per mode.
fn basis_of(sol: &EigenSolution, n: usize) -> Result<Basis, StudyError> {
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
    Ok(Basis::new(x, y))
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
        let nnz = table
            .check(basis.n, &|| "a derivative matrix".into())
            .map_err(StudyError::Invalid)?;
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
        // One reciprocal per mode (a test for zero, not a modulus: no hypot per entry), scaled
        // by the larger part: `|d|^2` underflows to 0 below about 1e-154 (a 1-dof model with
        // `M = 1e-300` has such a denominator), and `0 * inf` printed NaN.
        let inverse: Vec<Option<Complex64>> = self.den[..s.len()]
            .iter()
            .map(|d| {
                let scale = d.re.abs().max(d.im.abs());
                (scale != 0.0).then(|| {
                    let u = d / scale;
                    u.conj() / (u.norm_sqr() * scale)
                })
            })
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
    // The groups that count and their items, for one pass over the basis (the kernel's `Pass`).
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
        let nnz = table
            .check(n, &|| format!("group {g}"))
            .map_err(StudyError::Invalid)?;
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
