//! Real Schur form `A = Z T Z^T` with a bounded iteration, and eigenvectors from it by
//! back-substitution: the road LAPACK's `dgeev` takes at this size (`dgehrd`, `dlahqr`,
//! `dtrevc`).
//!
//! nalgebra's `complex_eigenvalues` has no iteration limit and no exceptional shifts: on some
//! matrices (a disc with `ei = 1e-6`) it cycles for ever. [`real_schur`] follows LAPACK's
//! small-matrix QR (`dlahqr`: Francis double shifts, Ahues-Tisseur deflation, an exceptional
//! shift every 10 iterations without deflation) and stops after [`iteration_limit`] iterations
//! with [`SolveError::NoConvergence`]. Without vectors it updates only the active window, which
//! is what makes the values-only solve cheaper than nalgebra's.
//!
//! The Hessenberg reduction is nalgebra's (Householder); the QR iteration is the LAPACK port in
//! `schur/lahqr.rs` (kept whole there); this file holds the [`RealSchur`] type, the
//! vectors by back-substitution and their packing. The matrices are column-major, and the loops
//! index the raw column-major storage because they are the whole cost of a solve.

mod lahqr;

use super::error::SolveError;
use lahqr::lahqr;
use nalgebra::{DMatrix, Hessenberg};
use num_complex::Complex64;

/// Iterations (double-shift sweeps) after which a window of `n` rows counts as not converging:
/// LAPACK's `30 max(10, n)` per deflation window, so a whole solve ends after at most
/// `n` times this many.
pub fn iteration_limit(n: usize) -> usize {
    30 * n.max(10)
}

/// A real Schur form: `T` quasi upper triangular (1x1 and standardized 2x2 blocks), `Z`
/// orthogonal, eigenvalues `wr + i wi` in block order (a complex pair `+wi` first).
#[derive(Clone, Debug)]
pub struct RealSchur {
    /// `T` (only the eigenvalue blocks are meaningful when built without vectors).
    pub t: DMatrix<f64>,
    /// `Z` with `A = Z T Z^T`, when asked for.
    pub z: Option<DMatrix<f64>>,
    /// Real parts of the eigenvalues.
    pub wr: Vec<f64>,
    /// Imaginary parts of the eigenvalues.
    pub wi: Vec<f64>,
    /// Double-shift sweeps it took.
    pub iterations: usize,
}

impl RealSchur {
    /// The eigenvalues as complex numbers, in block order.
    pub fn eigenvalues(&self) -> Vec<Complex64> {
        self.wr
            .iter()
            .zip(&self.wi)
            .map(|(&r, &i)| Complex64::new(r, i))
            .collect()
    }
}

/// The real Schur form of `a`; with `vectors` the full `T` and `Z` (for [`right_vectors`] and
/// [`left_vectors`]), without only the eigenvalues (cheaper).
pub fn real_schur(a: DMatrix<f64>, vectors: bool) -> Result<RealSchur, SolveError> {
    let n = a.nrows();
    let (z, mut h) = if n < 2 {
        (vectors.then(|| DMatrix::identity(n, n)), a)
    } else if vectors {
        let (q, h) = Hessenberg::new(a).unpack();
        (Some(q), h)
    } else {
        (None, Hessenberg::new(a).unpack_h())
    };
    let mut z = z;
    let mut wr = vec![0.0; n];
    let mut wi = vec![0.0; n];
    let iterations = lahqr(
        n,
        h.as_mut_slice(),
        z.as_mut().map(|z| z.as_mut_slice()),
        vectors,
        &mut wr,
        &mut wi,
    )?;
    Ok(RealSchur {
        t: h,
        z,
        wr,
        wi,
        iterations,
    })
}

/// Smallest pivot allowed in the back-substitution, relative to the eigenvalue (LAPACK's
/// `smin`): a nearly repeated eigenvalue gets a perturbed, not an infinite, vector.
fn pivot_floor(lambda: Complex64, n: usize) -> f64 {
    (f64::EPSILON * (lambda.re.abs() + lambda.im.abs()))
        .max(f64::MIN_POSITIVE * (n as f64 / f64::EPSILON))
}

/// `a / b` by Smith's algorithm: num_complex divides through `|b|^2`, which underflows to 0 for
/// `|b|` below about `1e-154` (the pivot floor is far smaller) and gives NaN.
fn cdiv(a: Complex64, b: Complex64) -> Complex64 {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let d = b.re + b.im * r;
        Complex64::new((a.re + a.im * r) / d, (a.im - a.re * r) / d)
    } else {
        let r = b.re / b.im;
        let d = b.re * r + b.im;
        Complex64::new((a.re * r + a.im) / d, (a.im * r - a.re) / d)
    }
}

/// Solves the 1x1 or 2x2 complex system `(B - lambda I) x = r` (`B` real, given as
/// `[b11 b12; b21 b22]` or its first entry), with tiny pivots raised to `floor`.
fn solve_block(
    b: [f64; 4],
    size: usize,
    lambda: Complex64,
    r: [Complex64; 2],
    floor: f64,
) -> [Complex64; 2] {
    let zero = Complex64::new(0.0, 0.0);
    if size == 1 {
        let mut p = Complex64::new(b[0], 0.0) - lambda;
        if p.norm() < floor {
            p = Complex64::new(floor, 0.0);
        }
        return [cdiv(r[0], p), zero];
    }
    let a11 = Complex64::new(b[0], 0.0) - lambda;
    let a12 = Complex64::new(b[1], 0.0);
    let a21 = Complex64::new(b[2], 0.0);
    let a22 = Complex64::new(b[3], 0.0) - lambda;
    let mut det = a11 * a22 - a12 * a21;
    let scale = a11.norm().max(a12.norm()).max(a21.norm()).max(a22.norm());
    if det.norm() < floor * scale.max(floor) {
        det = Complex64::new(floor * scale.max(floor), 0.0);
    }
    [
        cdiv(a22 * r[0] - a12 * r[1], det),
        cdiv(a11 * r[1] - a21 * r[0], det),
    ]
}

/// Block structure of `T`: the first row of every 1x1 or 2x2 diagonal block and its size.
fn blocks(t: &DMatrix<f64>, wi: &[f64]) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        if wi[j] != 0.0 && j + 1 < n {
            out.push((j, 2));
            j += 2;
        } else {
            out.push((j, 1));
            j += 1;
        }
    }
    out
}

/// Rescales `x` when it grows past `1e150`, so a long back-substitution cannot overflow.
fn keep_bounded(x: &mut [Complex64]) {
    let big = x
        .iter()
        .map(|z| z.re.abs().max(z.im.abs()))
        .fold(0.0, f64::max);
    if big > 1e150 {
        let s = 1.0 / big;
        for z in x.iter_mut() {
            *z *= s;
        }
    }
}

/// Vectors packed as [`right_vectors_packed`] gives them, as complex columns (the pair's second
/// column the conjugate of its first).
pub fn packed_to_complex(v: &DMatrix<f64>, wi: &[f64]) -> DMatrix<Complex64> {
    let n = v.nrows();
    let mut out = DMatrix::zeros(n, v.ncols());
    let mut j = 0;
    while j < v.ncols() {
        if wi[j] != 0.0 && j + 1 < v.ncols() {
            for i in 0..n {
                out[(i, j)] = Complex64::new(v[(i, j)], v[(i, j + 1)]);
                out[(i, j + 1)] = Complex64::new(v[(i, j)], -v[(i, j + 1)]);
            }
            j += 2;
        } else {
            for i in 0..n {
                out[(i, j)] = Complex64::new(v[(i, j)], 0.0);
            }
            j += 1;
        }
    }
    out
}

/// Right eigenvectors `v_j` of `A = Z T Z^T` (`A v_j = lambda_j v_j`), columns in eigenvalue
/// order, not normalized (of `T` itself when `schur` was computed without vectors).
pub fn right_vectors(schur: &RealSchur) -> DMatrix<Complex64> {
    packed_to_complex(&right_vectors_packed(schur), &schur.wi)
}

/// [`right_vectors`] packed as LAPACK's `dgeev` returns them: a real column per real eigenvalue;
/// for a complex pair (`+wi` first) the real and imaginary parts of the `+wi` vector in its two
/// columns (the `-wi` vector is the conjugate). Unpack with [`packed_to_complex`].
pub fn right_vectors_packed(schur: &RealSchur) -> DMatrix<f64> {
    let t = &schur.t;
    let n = t.nrows();
    let ts = t.as_slice();
    let bl = blocks(t, &schur.wi);
    let mut packed = DMatrix::<f64>::zeros(n, n);
    let mut x = vec![Complex64::new(0.0, 0.0); n];
    for (bi, &(k, size)) in bl.iter().enumerate() {
        let lambda = Complex64::new(schur.wr[k], schur.wi[k]);
        let floor = pivot_floor(lambda, n);
        x.iter_mut().for_each(|z| *z = Complex64::new(0.0, 0.0));
        let top = k + size; // x[top..] = 0
        if size == 1 {
            x[k] = Complex64::new(1.0, 0.0);
        } else {
            // (T_kk - lambda) v = 0 on the standardized block [a b; c a], lambda = a + i wi.
            let b = ts[k + (k + 1) * n];
            let c = ts[k + 1 + k * n];
            if b.abs() >= c.abs() {
                x[k] = Complex64::new(1.0, 0.0);
                x[k + 1] = Complex64::new(0.0, lambda.im / b);
            } else {
                x[k] = Complex64::new(0.0, lambda.im / c);
                x[k + 1] = Complex64::new(1.0, 0.0);
            }
        }
        // r = -T[0..k, k..top] x[k..top], then back-substitution block by block upwards.
        let mut r = vec![Complex64::new(0.0, 0.0); k];
        for j in k..top {
            let col = &ts[j * n..j * n + k];
            let xj = x[j];
            for (ri, &tij) in r.iter_mut().zip(col) {
                *ri -= xj * tij;
            }
        }
        for &(j, sj) in bl[..bi].iter().rev() {
            let b = if sj == 1 {
                [ts[j + j * n], 0.0, 0.0, 0.0]
            } else {
                [
                    ts[j + j * n],
                    ts[j + (j + 1) * n],
                    ts[j + 1 + j * n],
                    ts[j + 1 + (j + 1) * n],
                ]
            };
            let rhs = [r[j], if sj == 2 { r[j + 1] } else { r[j] }];
            let sol = solve_block(b, sj, lambda, rhs, floor);
            for (d, &v) in sol.iter().enumerate().take(sj) {
                x[j + d] = v;
                let col = &ts[(j + d) * n..(j + d) * n + j];
                for (ri, &tij) in r[..j].iter_mut().zip(col) {
                    *ri -= v * tij;
                }
            }
            if x[j].norm() > 1e150 {
                let big = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let s = 1.0 / big;
                x.iter_mut().for_each(|z| *z *= s);
                r.iter_mut().for_each(|z| *z *= s);
            }
        }
        keep_bounded(&mut x);
        if size == 1 {
            for i in 0..n {
                packed[(i, k)] = x[i].re;
            }
        } else {
            for i in 0..n {
                packed[(i, k)] = x[i].re;
                packed[(i, k + 1)] = x[i].im;
            }
        }
    }
    // Without Z (a form computed without vectors) these are the vectors of T itself.
    match &schur.z {
        Some(z) => z * packed,
        None => packed,
    }
}

/// Left eigenvectors `w_j` of `A = Z T Z^T` (`w_j^H A = lambda_j w_j^H`), columns in
/// eigenvalue order, not normalized (of `T` itself when `schur` was computed without vectors).
pub fn left_vectors(schur: &RealSchur) -> DMatrix<Complex64> {
    let t = &schur.t;
    let n = t.nrows();
    let ts = t.as_slice();
    let bl = blocks(t, &schur.wi);
    let mut packed = DMatrix::<f64>::zeros(n, n);
    let mut u = vec![Complex64::new(0.0, 0.0); n];
    for (bi, &(k, size)) in bl.iter().enumerate() {
        // w^H A = lambda w^H is A^T w = conj(lambda) w, so with u = Z^T w: u^T T =
        // conj(lambda) u^T. Solve that for the `+wi` eigenvalue of the block; w = Z u.
        let lambda = Complex64::new(schur.wr[k], -schur.wi[k]);
        let floor = pivot_floor(lambda, n);
        u.iter_mut().for_each(|z| *z = Complex64::new(0.0, 0.0));
        if size == 1 {
            u[k] = Complex64::new(1.0, 0.0);
        } else {
            // u^T (T_kk - lambda) = 0 on the standardized block [a b; c a], lambda = a - i wi.
            let b = ts[k + (k + 1) * n];
            let c = ts[k + 1 + k * n];
            if c.abs() >= b.abs() {
                u[k] = Complex64::new(1.0, 0.0);
                u[k + 1] = Complex64::new(0.0, lambda.im / c);
            } else {
                u[k] = Complex64::new(0.0, lambda.im / b);
                u[k + 1] = Complex64::new(1.0, 0.0);
            }
        }
        // Forward substitution: (T_jj^T - lambda) u_j = -T[k.., j]^T u[k..] for later blocks.
        for &(j, sj) in &bl[bi + 1..] {
            let mut rhs = [Complex64::new(0.0, 0.0); 2];
            for (d, rd) in rhs.iter_mut().enumerate().take(sj) {
                let col = &ts[(j + d) * n + k..(j + d) * n + j];
                let mut acc = Complex64::new(0.0, 0.0);
                for (&tij, &ui) in col.iter().zip(&u[k..j]) {
                    acc += ui * tij;
                }
                *rd = -acc;
            }
            // Transposed block.
            let b = if sj == 1 {
                [ts[j + j * n], 0.0, 0.0, 0.0]
            } else {
                [
                    ts[j + j * n],
                    ts[j + 1 + j * n],
                    ts[j + (j + 1) * n],
                    ts[j + 1 + (j + 1) * n],
                ]
            };
            let sol = solve_block(b, sj, lambda, rhs, floor);
            u[j..j + sj].copy_from_slice(&sol[..sj]);
            if u[j].norm() > 1e150 {
                keep_bounded(&mut u);
            }
        }
        keep_bounded(&mut u);
        if size == 1 {
            for i in 0..n {
                packed[(i, k)] = u[i].re;
            }
        } else {
            for i in 0..n {
                packed[(i, k)] = u[i].re;
                packed[(i, k + 1)] = u[i].im;
            }
        }
    }
    let packed = match &schur.z {
        Some(z) => z * packed,
        None => packed,
    };
    packed_to_complex(&packed, &schur.wi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_matrix(n: usize) -> DMatrix<f64> {
        // A deterministic unsymmetric matrix with real and complex eigenvalues.
        DMatrix::from_fn(n, n, |i, j| {
            let x = ((i * 7 + j * 13) % 17) as f64 - 8.0;
            if i == j {
                x + 3.0 * i as f64
            } else if j > i {
                x / (1.0 + (j - i) as f64)
            } else {
                -x / (1.0 + (i - j) as f64)
            }
        })
    }

    fn max_residuals(a: &DMatrix<f64>, s: &RealSchur) -> (f64, f64) {
        let ac = a.map(|x| Complex64::new(x, 0.0));
        let lam = s.eigenvalues();
        let (v, w) = (right_vectors(s), left_vectors(s));
        let norm = a.norm();
        let mut rr: f64 = 0.0;
        let mut rl: f64 = 0.0;
        for (j, &l) in lam.iter().enumerate() {
            let x = v.column(j);
            let r = &ac * x - x * l;
            rr = rr.max(r.norm() / (norm * x.norm()));
            let y = w.column(j);
            let r = ac.adjoint() * y - y * l.conj();
            rl = rl.max(r.norm() / (norm * y.norm()));
        }
        (rr, rl)
    }

    #[test]
    fn vectors_of_the_schur_form_satisfy_the_eigen_equation() {
        for n in [1, 2, 3, 5, 12, 40] {
            let a = test_matrix(n);
            let s = real_schur(a.clone(), true).unwrap();
            assert!(
                s.wi.iter().any(|&x| x != 0.0) || n < 12,
                "n = {n}: some complex pairs"
            );
            let (rr, rl) = max_residuals(&a, &s);
            assert!(
                rr < 1e-13 && rl < 1e-13,
                "n = {n}: right {rr:e}, left {rl:e}"
            );
            // Z T Z^T = A.
            let z = s.z.as_ref().unwrap();
            let back = z * &s.t * z.transpose();
            assert!((back - &a).norm() < 1e-12 * a.norm());
        }
    }

    #[test]
    fn a_zero_matrix_has_the_unit_vectors() {
        let s = real_schur(DMatrix::zeros(5, 5), true).unwrap();
        assert_eq!(right_vectors(&s), DMatrix::identity(5, 5));
        assert_eq!(left_vectors(&s), DMatrix::identity(5, 5));
    }

    #[test]
    fn values_only_gives_the_same_spectrum() {
        let a = test_matrix(30);
        let mut x = real_schur(a.clone(), true).unwrap().eigenvalues();
        let mut y = real_schur(a, false).unwrap().eigenvalues();
        let key = |a: &Complex64, b: &Complex64| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
        x.sort_by(key);
        y.sort_by(key);
        let scale = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (p, q) in x.iter().zip(&y) {
            assert!((p - q).norm() < 1e-12 * scale, "{p} vs {q}");
        }
    }

    #[test]
    fn a_closed_form_spectrum() {
        // Rotation-like blocks with known eigenvalues 1 +- 2i, 3, -4, conjugated by an
        // orthogonal-ish similarity.
        let d = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 2.0, 0.0, 0.0, -2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, -4.0,
            ],
        );
        let p = DMatrix::from_fn(4, 4, |i, j| {
            1.0 / (1.0 + i as f64 + j as f64) + if i == j { 1.0 } else { 0.0 }
        });
        let a = &p * d * p.clone().try_inverse().unwrap();
        let mut got = real_schur(a, false).unwrap().eigenvalues();
        got.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        let want = [
            Complex64::new(-4.0, 0.0),
            Complex64::new(1.0, -2.0),
            Complex64::new(1.0, 2.0),
            Complex64::new(3.0, 0.0),
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).norm() < 1e-12, "{g} vs {w}");
        }
    }

    #[test]
    fn the_iteration_is_bounded_on_a_matrix_that_defeats_plain_shifts() {
        // The cyclic shift matrix: every Francis double shift is zero (a classic stall of
        // unshifted or naive QR); the exceptional shifts must break it, within the limit.
        let n = 8;
        let a = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let s = real_schur(a, false).unwrap();
        assert!(s.iterations <= n * iteration_limit(n));
        for z in s.eigenvalues() {
            assert!((z.norm() - 1.0).abs() < 1e-12, "roots of unity: {z}");
        }
    }
}
