//! The exact road: eigenvalues of the full `l^2 M + l C + K` in a band, by shift-and-invert
//! Arnoldi (faer's Krylov-Schur `partial_eigen`) on the first companion linearisation
//! `A z = l B z`, `A = [0 I; -K -C]`, `B = [I 0; 0 M]`, `z = [x; l x]`, at shifts `tau`.
//!
//! `(A - tau B)^-1 B` is applied without forming the `2n` matrices: with
//! `P(tau) = tau^2 M + tau C + K` (one complex sparse LU per shift),
//! `w1 = -P(tau)^-1 (M (v2 + tau v1) + C v1)`, `w2 = v1 + tau w1`; its eigenvalues
//! `theta = 1 / (l - tau)` are largest for the `l` nearest the shift. Left vectors (for the
//! error bound) are right vectors of the transposed problem, from the same LU transposed.
//!
//! Shifts climb the band in rows. A row is one shift in the middle of the growth window, or
//! several side by side when one shift's disc is narrower than the window. Each shift's converged
//! eigenvalues fill a disc around it (all eigenvalues nearer than the farthest one found); the
//! row's discs cover a strip of the band's rectangle, and the next row is placed from the strip
//! found. What no strip covers (when the shift budget runs out) is reported as a gap.

use super::certify::{certify, Certificate, Norms};
use super::sparse::{check_qep, combine_complex, entries};
use super::{Qep, ReductionError, Sparse};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::solvers::Solve;
use faer::matrix_free::eigen::{partial_eigen, partial_eigen_scratch, PartialEigenParams};
use faer::matrix_free::LinOp;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{c64, Col, Mat, MatMut, MatRef, Par};
use std::f64::consts::PI;

/// The region of the complex plane wanted: frequencies and growth rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Lowest frequency, Hz.
    pub fmin_hz: f64,
    /// Highest frequency, Hz.
    pub fmax_hz: f64,
    /// Lowest growth rate `Re l` wanted, 1/s (the floor: more strongly damped modes are left).
    pub growth_min: f64,
    /// Highest growth rate `Re l` wanted, 1/s.
    pub growth_max: f64,
}

/// Tuning of the exact road.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactOptions {
    /// Eigenvalues asked of each shift.
    pub per_shift: usize,
    /// Most shifts placed.
    pub max_shifts: usize,
    /// Largest componentwise backward error accepted.
    pub accept: f64,
    /// Compute left vectors (the error bounds need them; without, every bound is infinite).
    pub left: bool,
}

impl Default for ExactOptions {
    fn default() -> Self {
        ExactOptions {
            per_shift: 48,
            max_shifts: 64,
            accept: 1e-10,
            left: true,
        }
    }
}

/// One accepted eigenpair of the full model.
#[derive(Clone, Debug)]
pub struct ExactMode {
    /// Eigenvalue `l`, 1/s.
    pub s: c64,
    /// Right vector `x` (unit 2-norm).
    pub vector: Vec<c64>,
    /// Its certificate.
    pub certificate: Certificate,
}

/// The eigenvalues found in the band, the stretches of it covered and the gaps.
#[derive(Clone, Debug)]
pub struct ExactResult {
    /// Accepted eigenpairs in the band's rectangle, by frequency.
    pub modes: Vec<ExactMode>,
    /// Covered frequency intervals, Hz, ascending and disjoint.
    pub covered: Vec<(f64, f64)>,
    /// Frequency intervals of the band no shift covered, Hz.
    pub gaps: Vec<(f64, f64)>,
    /// The shifts used, 1/s.
    pub shifts: Vec<c64>,
    /// Eigenvalues in the rectangle whose backward error exceeded the acceptance (left out).
    pub rejected: Vec<(c64, f64)>,
}

/// Eigenvalues of `q` in `band` by shift-and-invert Arnoldi (module docs).
pub fn exact(q: &Qep, band: Band, opts: ExactOptions) -> Result<ExactResult, ReductionError> {
    check_qep(q)?;
    check_band(&band, &opts)?;
    let (w_lo, w_hi) = (2.0 * PI * band.fmin_hz, 2.0 * PI * band.fmax_hz);
    let pattern = Pattern::of(q)?;
    let norms = Norms::of(q);
    let mut out = ExactResult {
        modes: Vec::new(),
        covered: Vec::new(),
        gaps: Vec::new(),
        shifts: Vec::new(),
        rejected: Vec::new(),
    };
    // `lo` is the lowest uncovered circular frequency; `step` the last row's half-height;
    // `columns` how many shifts side by side span the growth window (doubled when one disc is
    // narrower than its column, so a wide window is still covered).
    let (mut lo, mut step, mut columns) = (w_lo, (w_hi - w_lo).max(1.0) / 8.0, 1usize);
    while lo < w_hi && out.shifts.len() + columns <= opts.max_shifts {
        let im = (lo + 0.8 * step).min(w_hi);
        let width = (band.growth_max - band.growth_min) / columns as f64;
        let mut h = f64::INFINITY;
        let mut narrowest = f64::INFINITY;
        for c in 0..columns {
            let tau = c64::new(band.growth_min + (c as f64 + 0.5) * width, im);
            out.shifts.push(tau);
            let found = shift_solve(q, &pattern, tau, &opts)?;
            // The disc is trusted only up to the nearest eigenvalue that failed its test: beyond
            // it, the Krylov space resolved eigenvalues too coarsely to vouch for what it missed.
            let failed = keep(
                &mut out,
                q,
                &norms,
                &band,
                (w_lo, w_hi),
                &opts,
                tau,
                found.pairs,
            );
            let r = found.radius.min(failed);
            narrowest = narrowest.min(r);
            h = h.min(if r > 0.5 * width {
                (r * r - 0.25 * width * width).sqrt()
            } else {
                0.0
            });
        }
        if h > 0.0 {
            out.covered.push(((im - h).max(w_lo), (im + h).min(w_hi)));
        }
        if h > 0.0 && im - h <= lo {
            lo = im + h;
            step = h;
        } else if h > 0.0 || narrowest <= 0.0 {
            // The row left a stretch below it: keep what it found, place the next one closer.
            step *= 0.5;
        } else {
            // Each disc is narrower than its column: split the window finer, same height.
            columns = (columns * 2).max((width / narrowest).ceil() as usize);
        }
    }
    out.rejected.retain(|(s, _)| {
        !out.modes
            .iter()
            .any(|m| (m.s - s).norm() <= 1e-8 * s.norm().max(1.0))
    });
    out.modes.sort_by(|a, b| a.s.im.total_cmp(&b.s.im));
    finish_coverage(&mut out, w_lo, w_hi);
    Ok(out)
}

/// Certifies the pairs one shift `tau` found that lie in the band, keeping the accepted ones;
/// returns the distance from `tau` of the nearest rejected one (infinite if none).
#[allow(clippy::too_many_arguments)]
fn keep(
    out: &mut ExactResult,
    q: &Qep,
    norms: &Norms,
    band: &Band,
    (w_lo, w_hi): (f64, f64),
    opts: &ExactOptions,
    tau: c64,
    pairs: Vec<Pair>,
) -> f64 {
    let mut failed = f64::INFINITY;
    for (s, x, y) in pairs {
        let inside =
            s.re >= band.growth_min && s.re <= band.growth_max && s.im >= w_lo && s.im <= w_hi;
        if !inside {
            continue;
        }
        let c = certify(q, norms, s, &x, y.as_deref());
        if c.backward_error > opts.accept {
            out.rejected.push((s, c.backward_error));
            failed = failed.min((s - tau).norm());
            continue;
        }
        insert(
            &mut out.modes,
            ExactMode {
                s,
                vector: x,
                certificate: c,
            },
        );
    }
    failed
}

fn check_band(band: &Band, opts: &ExactOptions) -> Result<(), ReductionError> {
    let ok = band.fmin_hz.is_finite()
        && band.fmax_hz.is_finite()
        && 0.0 <= band.fmin_hz
        && band.fmin_hz < band.fmax_hz
        && band.growth_min.is_finite()
        && band.growth_max.is_finite()
        && band.growth_min < band.growth_max;
    if !ok {
        return Err(ReductionError::Input(format!(
            "band {}..{} Hz, growth {}..{} 1/s: need 0 <= FMIN < FMAX and GMIN < GMAX, finite",
            band.fmin_hz, band.fmax_hz, band.growth_min, band.growth_max
        )));
    }
    if opts.per_shift == 0 || opts.max_shifts == 0 || opts.accept.is_nan() || opts.accept <= 0.0 {
        return Err(ReductionError::Input(format!(
            "exact options: {} per shift, {} shifts, accept {}: each must be positive",
            opts.per_shift, opts.max_shifts, opts.accept
        )));
    }
    Ok(())
}

/// Keeps the better-certified copy of an eigenvalue two shifts both found.
fn insert(modes: &mut Vec<ExactMode>, m: ExactMode) {
    let same = |a: c64| (a - m.s).norm() <= 1e-8 * m.s.norm().max(1.0);
    match modes.iter_mut().find(|o| same(o.s)) {
        Some(o) if o.certificate.backward_error > m.certificate.backward_error => *o = m,
        Some(_) => {}
        None => modes.push(m),
    }
}

/// Merges the covered stretches (Hz) and names the gaps between `w_lo` and `w_hi` (rad/s).
fn finish_coverage(out: &mut ExactResult, w_lo: f64, w_hi: f64) {
    let mut c = std::mem::take(&mut out.covered);
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in c {
        match merged.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    let mut at = w_lo;
    for &(a, b) in &merged {
        if a > at {
            out.gaps.push((at, a));
        }
        at = at.max(b);
    }
    if at < w_hi {
        out.gaps.push((at, w_hi));
    }
    let hz = |(a, b): (f64, f64)| (a / (2.0 * PI), b / (2.0 * PI));
    out.covered = merged.into_iter().map(hz).collect();
    out.gaps = out.gaps.iter().copied().map(hz).collect();
}

/// The union pattern of `M`, `C`, `K` and its symbolic LU, shared by every shift.
struct Pattern {
    symbolic: SymbolicLu<usize>,
}

impl Pattern {
    fn of(q: &Qep) -> Result<Pattern, ReductionError> {
        let p = dynamic_stiffness(q, c64::new(1.0, 1.0));
        let symbolic = SymbolicLu::try_new(p.symbolic()).map_err(|e| {
            ReductionError::SingularShift(format!("symbolic LU of tau^2 M + tau C + K: {e:?}"))
        })?;
        Ok(Pattern { symbolic })
    }
}

fn dynamic_stiffness(q: &Qep, tau: c64) -> faer::sparse::SparseColMat<usize, c64> {
    let one = c64::new(1.0, 0.0);
    let mut terms = vec![(tau * tau, &q.mass), (one, &q.stiffness)];
    if let Some(c) = &q.damping {
        terms.push((tau, c));
    }
    combine_complex(q.n(), &terms)
}

/// An eigenvalue with its right vector and (if found) left vector.
type Pair = (c64, Vec<c64>, Option<Vec<c64>>);

/// What one shift found: eigenpairs `(l, x, y)` and the radius of the disc they fill.
struct ShiftFound {
    pairs: Vec<Pair>,
    radius: f64,
}

fn shift_solve(
    q: &Qep,
    pattern: &Pattern,
    tau: c64,
    opts: &ExactOptions,
) -> Result<ShiftFound, ReductionError> {
    let p = dynamic_stiffness(q, tau);
    let lu = Lu::try_new_with_symbolic(pattern.symbolic.clone(), p.as_ref())
        .map_err(|e| singular(tau, &format!("{e:?}")))?;
    check_factor(&p, &lu, tau)?;
    let op = ShiftInvert {
        q,
        lu: &lu,
        tau,
        gamma: tau.norm().max(1.0),
        transposed: false,
    };
    let opt = ShiftInvert {
        transposed: true,
        ..op
    };
    // The right and the left (transposed) runs share the factor and nothing else: two cores
    // run them side by side.
    let (right, left) = rayon::join(
        || arnoldi(&op, opts.per_shift),
        || opts.left.then(|| arnoldi(&opt, opts.per_shift)).transpose(),
    );
    let (right, left) = (right?, left?);
    let n = q.n();
    let mut radius = 0.0f64;
    let mut pairs = Vec::new();
    for (theta, z) in &right {
        let s = tau + 1.0 / theta;
        radius = radius.max((s - tau).norm());
        let x = unit(&z[..n]);
        // The left vector of the same eigenvalue: the transposed problem's right vector, conj.
        let y = left.as_ref().and_then(|l| {
            l.iter()
                .map(|(t, w)| (tau + 1.0 / t, w))
                .filter(|(sl, _)| (sl - s).norm() <= 1e-6 * s.norm().max(1.0))
                .min_by(|a, b| (a.0 - s).norm().total_cmp(&(b.0 - s).norm()))
                .map(|(_, w)| w[..n].iter().map(|v| v.conj()).collect())
        });
        pairs.push((s, x, y));
    }
    if right.len() < opts.per_shift.min(2 * n) {
        // Not all asked for converged: only the disc of the nearest is trusted.
        radius = right
            .iter()
            .map(|(t, _)| 1.0 / t.norm())
            .fold(f64::INFINITY, f64::min);
        if !radius.is_finite() {
            radius = 0.0;
        }
    }
    Ok(ShiftFound { pairs, radius })
}

fn singular(tau: c64, why: &str) -> ReductionError {
    ReductionError::SingularShift(format!(
        "tau^2 M + tau C + K at tau = {:.6e}{:+.6e}i: {why}",
        tau.re, tau.im
    ))
}

/// A numerically singular LU shows in the solve: a random right-hand side must come back with a
/// small residual.
fn check_factor(
    p: &faer::sparse::SparseColMat<usize, c64>,
    lu: &Lu<usize, c64>,
    tau: c64,
) -> Result<(), ReductionError> {
    let n = p.nrows();
    let b = Col::from_fn(n, |i| c64::new(1.0 + (i % 7) as f64, (i % 3) as f64 - 1.0));
    let mut x = b.clone();
    lu.solve_in_place(x.as_mat_mut());
    let mut r = b.clone();
    let (sym, val) = (p.symbolic(), p.val());
    let mut scale = 0.0f64;
    for j in 0..n {
        for k in sym.col_range(j) {
            let i = sym.row_idx()[k];
            r[i] -= val[k] * x[j];
            scale = scale.max((val[k] * x[j]).norm());
        }
    }
    let res = (0..n).map(|i| r[i].norm()).fold(0.0, f64::max);
    if res.is_nan() || res > 1e-6 * scale.max(f64::MIN_POSITIVE) {
        return Err(singular(
            tau,
            "the factor is numerically singular (move the band or the shift)",
        ));
    }
    Ok(())
}

fn unit(x: &[c64]) -> Vec<c64> {
    let n = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    x.iter().map(|v| v / n.max(f64::MIN_POSITIVE)).collect()
}

/// The converged `(theta, z)` of the operator, by faer's Krylov-Schur (bounded restarts).
fn arnoldi(op: &ShiftInvert<'_>, want: usize) -> Result<Vec<(c64, Vec<c64>)>, ReductionError> {
    let dim = 2 * op.q.n();
    let want = want.min(dim);
    let params = PartialEigenParams {
        max_restarts: 60,
        ..Default::default()
    };
    let v0 = Col::from_fn(dim, |i| {
        c64::new(1.0 + ((i * 7919) % 101) as f64 / 101.0, 0.0)
    });
    // Scale of theta, for the absolute tolerance: the largest |theta| from a few power steps.
    let scale = power_estimate(op, &v0);
    let mut vecs = Mat::<c64>::zeros(dim, want);
    let mut vals = vec![c64::new(0.0, 0.0); want];
    let mut mem = MemBuffer::new(partial_eigen_scratch(op, want, Par::Seq, params));
    let info = partial_eigen(
        vecs.as_mut(),
        &mut vals,
        op,
        v0.as_ref(),
        1e-12 * scale,
        Par::Seq,
        MemStack::new(&mut mem),
        params,
    );
    let k = info.n_converged_eigen.min(want);
    Ok((0..k)
        .filter(|&j| vals[j].norm() > 0.0 && vals[j].is_finite())
        .map(|j| (vals[j], (0..dim).map(|i| vecs[(i, j)]).collect()))
        .collect())
}

fn power_estimate(op: &ShiftInvert<'_>, v0: &Col<c64>) -> f64 {
    let mut v = v0.clone();
    let mut est = 0.0;
    let mut mem = MemBuffer::new(StackReq::EMPTY);
    for _ in 0..4 {
        let nv = v.norm_l2();
        v /= faer::Scale(c64::new(nv, 0.0));
        let mut w = Col::<c64>::zeros(v.nrows());
        op.apply(
            w.as_mat_mut(),
            v.as_mat(),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        est = w.norm_l2();
        v = w;
    }
    if est.is_finite() && est > 0.0 {
        est
    } else {
        1.0
    }
}

/// `(A - tau B)^-1 B` of the linearisation (or of the transposed problem's).
#[derive(Debug)]
struct ShiftInvert<'a> {
    q: &'a Qep,
    lu: &'a Lu<usize, c64>,
    tau: c64,
    /// The second block holds `l x / gamma`, `gamma = |tau|`: both blocks of an eigenvector
    /// near the shift then have the same size (unscaled, `|l| ~ 10^4` leaves the `x` block in
    /// the round-off of the Arnoldi vectors, and spurious Ritz values converge).
    gamma: f64,
    transposed: bool,
}

impl ShiftInvert<'_> {
    /// `y += alpha A x` (`A^T` for the transposed problem).
    fn add(&self, a: &Sparse, alpha: c64, x: &[c64], y: &mut [c64]) {
        for (i, j, v) in entries(a) {
            let (i, j) = if self.transposed { (j, i) } else { (i, j) };
            y[i] += alpha * v * x[j];
        }
    }

    fn apply_one(&self, v: &[c64], out: &mut [c64]) {
        let n = self.q.n();
        let (v1, v2) = v.split_at(n);
        let mid: Vec<c64> = v1
            .iter()
            .zip(v2)
            .map(|(a, b)| self.gamma * b + self.tau * a)
            .collect();
        let mut b = vec![c64::new(0.0, 0.0); n];
        let one = c64::new(1.0, 0.0);
        self.add(&self.q.mass, one, &mid, &mut b);
        if let Some(c) = &self.q.damping {
            self.add(c, one, v1, &mut b);
        }
        let mut w = Mat::from_fn(n, 1, |i, _| -b[i]);
        if self.transposed {
            self.lu.solve_transpose_in_place(w.as_mut());
        } else {
            self.lu.solve_in_place(w.as_mut());
        }
        for i in 0..n {
            out[i] = w[(i, 0)];
            out[n + i] = (v1[i] + self.tau * w[(i, 0)]) / self.gamma;
        }
    }
}

impl LinOp<c64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn nrows(&self) -> usize {
        2 * self.q.n()
    }

    fn ncols(&self) -> usize {
        2 * self.q.n()
    }

    fn apply(&self, mut out: MatMut<'_, c64>, rhs: MatRef<'_, c64>, _par: Par, _s: &mut MemStack) {
        let mut o = vec![c64::new(0.0, 0.0); rhs.nrows()];
        for j in 0..rhs.ncols() {
            let v: Vec<c64> = (0..rhs.nrows()).map(|i| rhs[(i, j)]).collect();
            self.apply_one(&v, &mut o);
            for (i, x) in o.iter().enumerate() {
                out[(i, j)] = *x;
            }
        }
    }

    fn conj_apply(
        &self,
        mut out: MatMut<'_, c64>,
        rhs: MatRef<'_, c64>,
        _par: Par,
        _s: &mut MemStack,
    ) {
        // conj(Op) v = conj(Op conj(v)): the matrices are real, tau is not.
        let mut o = vec![c64::new(0.0, 0.0); rhs.nrows()];
        for j in 0..rhs.ncols() {
            let v: Vec<c64> = (0..rhs.nrows()).map(|i| rhs[(i, j)].conj()).collect();
            self.apply_one(&v, &mut o);
            for (i, x) in o.iter().enumerate() {
                out[(i, j)] = x.conj();
            }
        }
    }
}
