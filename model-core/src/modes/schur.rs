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
//! The Hessenberg reduction is nalgebra's (Householder); the matrices are column-major, and the
//! loops below index the raw column-major storage because they are the whole cost of a solve.

use super::error::SolveError;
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

/// `sign(a, b)` of Fortran: `|a|` with the sign of `b`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// LAPACK `dlahqr` on the Hessenberg `h` (column-major, `n x n`): eigenvalues into `wr`, `wi`;
/// with `wantt` the Schur form in `h` and the rotations accumulated into `z`. Returns the
/// number of sweeps.
fn lahqr(
    n: usize,
    h: &mut [f64],
    mut z: Option<&mut [f64]>,
    wantt: bool,
    wr: &mut [f64],
    wi: &mut [f64],
) -> Result<usize, SolveError> {
    const DAT1: f64 = 0.75;
    const DAT2: f64 = -0.4375;
    const KEXSH: usize = 10;
    if n == 0 {
        return Ok(0);
    }
    let at = |i: usize, j: usize| i + j * n;
    if n == 1 {
        wr[0] = h[0];
        wi[0] = 0.0;
        return Ok(0);
    }
    // Clear the trash below the subdiagonal.
    for j in 0..n.saturating_sub(3) {
        h[at(j + 2, j)] = 0.0;
        h[at(j + 3, j)] = 0.0;
    }
    if n >= 3 {
        h[at(n - 1, n - 3)] = 0.0;
    }
    let safmin = f64::MIN_POSITIVE;
    let ulp = f64::EPSILON;
    let smlnum = safmin * (n as f64 / ulp);
    let itmax = iteration_limit(n);
    let mut total = 0usize;
    let mut kdefl = 0usize;
    // `i` is one past the last row of the active block (0-based rows l..i-1), so that the
    // loop ends cleanly at i = 0.
    let mut i = n;
    let (mut i1, mut i2) = (0usize, n - 1);
    while i > 0 {
        let ii = i - 1; // last active row
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=itmax {
            // A single small subdiagonal entry.
            let mut k = ii;
            while k > l {
                let hkk1 = h[at(k, k - 1)].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h[at(k - 1, k - 1)].abs() + h[at(k, k)].abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h[at(k - 1, k - 2)].abs();
                    }
                    if k + 1 < n {
                        tst += h[at(k + 1, k)].abs();
                    }
                }
                // Ahues & Tisseur's conservative deflation criterion.
                if hkk1 <= ulp * tst {
                    let hk1k = h[at(k - 1, k)].abs();
                    let ab = hkk1.max(hk1k);
                    let ba = hkk1.min(hk1k);
                    let d = (h[at(k - 1, k - 1)] - h[at(k, k)]).abs();
                    let hk = h[at(k, k)].abs();
                    let aa = hk.max(d);
                    let bb = hk.min(d);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[at(l, l - 1)] = 0.0;
            }
            // A 1x1 or 2x2 block has split off.
            if l + 1 >= ii {
                converged = true;
                break;
            }
            total += 1;
            kdefl += 1;
            if !wantt {
                i1 = l;
                i2 = ii;
            }
            let (h11, h12, h21, h22);
            if kdefl % (2 * KEXSH) == 0 {
                // Exceptional shift at the bottom.
                let s = h[at(ii, ii - 1)].abs() + h[at(ii - 1, ii - 2)].abs();
                h11 = DAT1 * s + h[at(ii, ii)];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl % KEXSH == 0 {
                // Exceptional shift at the top.
                let s = h[at(l + 1, l)].abs() + h[at(l + 2, l + 1)].abs();
                h11 = DAT1 * s + h[at(l, l)];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h[at(ii - 1, ii - 1)];
                h21 = h[at(ii, ii - 1)];
                h12 = h[at(ii - 1, ii)];
                h22 = h[at(ii, ii)];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                rt1r = 0.0;
                rt1i = 0.0;
                rt2r = 0.0;
                rt2i = 0.0;
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    // Real shifts: use the one closer to h22 twice.
                    let a = tr + rtdisc;
                    let b = tr - rtdisc;
                    let r = if (a - h22).abs() <= (b - h22).abs() {
                        a * s
                    } else {
                        b * s
                    };
                    rt1r = r;
                    rt2r = r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }
            // Two consecutive small subdiagonal entries.
            let mut v = [0.0f64; 3];
            let mut m = ii - 2;
            loop {
                let h21s = h[at(m + 1, m)];
                let s = (h[at(m, m)] - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h21s / s;
                v[0] = h21s * h[at(m, m + 1)] + (h[at(m, m)] - rt1r) * ((h[at(m, m)] - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (h[at(m, m)] + h[at(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[at(m + 2, m + 1)];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                v[0] /= s;
                v[1] /= s;
                v[2] /= s;
                if m == l {
                    break;
                }
                let h00 = h[at(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
                let h01 = v[0].abs()
                    * (h[at(m - 1, m - 1)].abs() + h[at(m, m)].abs() + h[at(m + 1, m + 1)].abs());
                if h00 <= ulp * h01 {
                    break;
                }
                m -= 1;
            }
            // The double-shift QR step.
            for k in m..ii {
                let nr = 3.min(ii - k + 1);
                if k > m {
                    for (r, vr) in v.iter_mut().enumerate().take(nr) {
                        *vr = h[at(k + r, k - 1)];
                    }
                }
                let t1 = larfg(nr, &mut v);
                if k > m {
                    h[at(k, k - 1)] = v[0];
                    h[at(k + 1, k - 1)] = 0.0;
                    if k + 1 < ii {
                        h[at(k + 2, k - 1)] = 0.0;
                    }
                } else if m > l {
                    // Not -h(k, k-1): that goes wrong when v[1] and v[2] underflow.
                    h[at(k, k - 1)] *= 1.0 - t1;
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    for col in h[k * n..(i2 + 1) * n].chunks_exact_mut(n) {
                        let sum = col[k] + v2 * col[k + 1] + v3 * col[k + 2];
                        col[k] -= sum * t1;
                        col[k + 1] -= sum * t2;
                        col[k + 2] -= sum * t3;
                    }
                    let top = (k + 3).min(ii);
                    let (a, b, c) = three_columns(h, n, k);
                    reflect3(
                        &mut a[i1..=top],
                        &mut b[i1..=top],
                        &mut c[i1..=top],
                        v2,
                        v3,
                        t1,
                    );
                    if let Some(z) = z.as_deref_mut() {
                        let (a, b, c) = three_columns(z, n, k);
                        reflect3(a, b, c, v2, v3, t1);
                    }
                } else if nr == 2 {
                    for col in h[k * n..(i2 + 1) * n].chunks_exact_mut(n) {
                        let sum = col[k] + v2 * col[k + 1];
                        col[k] -= sum * t1;
                        col[k + 1] -= sum * t2;
                    }
                    let (a, b) = h[k * n..(k + 2) * n].split_at_mut(n);
                    reflect2(&mut a[i1..=ii], &mut b[i1..=ii], v2, t1);
                    if let Some(z) = z.as_deref_mut() {
                        let (a, b) = z[k * n..(k + 2) * n].split_at_mut(n);
                        reflect2(a, b, v2, t1);
                    }
                }
            }
        }
        if !converged {
            return Err(SolveError::NoConvergence {
                iterations: total,
                limit: itmax,
                magnitudes: Default::default(),
            });
        }
        if l == ii {
            wr[ii] = h[at(ii, ii)];
            wi[ii] = 0.0;
        } else {
            // A 2x2 block: standardize it, and carry the rotation through T and Z.
            let p = ii - 1;
            let r = lanv2(h[at(p, p)], h[at(p, ii)], h[at(ii, p)], h[at(ii, ii)]);
            h[at(p, p)] = r.a;
            h[at(p, ii)] = r.b;
            h[at(ii, p)] = r.c;
            h[at(ii, ii)] = r.d;
            wr[p] = r.rt1r;
            wi[p] = r.rt1i;
            wr[ii] = r.rt2r;
            wi[ii] = r.rt2i;
            let (cs, sn) = (r.cs, r.sn);
            if wantt {
                // Rows p, ii of the columns right of the block.
                for j in ii + 1..=i2 {
                    let (x, y) = (h[at(p, j)], h[at(ii, j)]);
                    h[at(p, j)] = cs * x + sn * y;
                    h[at(ii, j)] = cs * y - sn * x;
                }
                // Columns p, ii of the rows above the block.
                for j in i1..p {
                    let (x, y) = (h[at(j, p)], h[at(j, ii)]);
                    h[at(j, p)] = cs * x + sn * y;
                    h[at(j, ii)] = cs * y - sn * x;
                }
            }
            if let Some(z) = z.as_deref_mut() {
                for j in 0..n {
                    let (x, y) = (z[at(j, p)], z[at(j, ii)]);
                    z[at(j, p)] = cs * x + sn * y;
                    z[at(j, ii)] = cs * y - sn * x;
                }
            }
        }
        kdefl = 0;
        i = l;
    }
    Ok(total)
}

/// Columns `k`, `k + 1`, `k + 2` of the column-major `n x n` matrix `x`, as three slices (so the
/// reflector loops below run without index checks).
fn three_columns(x: &mut [f64], n: usize, k: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
    let (a, rest) = x[k * n..(k + 3) * n].split_at_mut(n);
    let (b, c) = rest.split_at_mut(n);
    (a, b, c)
}

/// Applies the reflector `I - t1 (1, v2, v3) (1, v2, v3)^T` from the right to the rows held in
/// `a`, `b`, `c` (three columns).
fn reflect3(a: &mut [f64], b: &mut [f64], c: &mut [f64], v2: f64, v3: f64, t1: f64) {
    let (t2, t3) = (t1 * v2, t1 * v3);
    for ((x, y), z) in a.iter_mut().zip(b.iter_mut()).zip(c.iter_mut()) {
        let sum = *x + v2 * *y + v3 * *z;
        *x -= sum * t1;
        *y -= sum * t2;
        *z -= sum * t3;
    }
}

/// [`reflect3`] for a reflector of length 2.
fn reflect2(a: &mut [f64], b: &mut [f64], v2: f64, t1: f64) {
    let t2 = t1 * v2;
    for (x, y) in a.iter_mut().zip(b.iter_mut()) {
        let sum = *x + v2 * *y;
        *x -= sum * t1;
        *y -= sum * t2;
    }
}

/// LAPACK `dlarfg` on `v[..nr]` (`alpha = v[0]`): the Householder reflector `I - tau u u^T`
/// with `u = (1, v[1..])` that maps `v` to `(beta, 0, ...)`; `v` becomes `(beta, u[1..])`.
fn larfg(nr: usize, v: &mut [f64; 3]) -> f64 {
    if nr <= 1 {
        return 0.0;
    }
    let mut xnorm = v[1..nr].iter().map(|x| x * x).sum::<f64>().sqrt();
    if xnorm == 0.0 {
        return 0.0;
    }
    let mut alpha = v[0];
    let mut beta = -sign(alpha.hypot(xnorm), alpha);
    let safmin = f64::MIN_POSITIVE / f64::EPSILON;
    let mut knt = 0;
    // Rescale tiny vectors (bounded: each pass multiplies by 2^970).
    while beta.abs() < safmin && knt < 20 {
        knt += 1;
        for x in v[1..nr].iter_mut() {
            *x /= safmin;
        }
        beta /= safmin;
        alpha /= safmin;
    }
    if knt > 0 {
        xnorm = v[1..nr].iter().map(|x| x * x).sum::<f64>().sqrt();
        beta = -sign(alpha.hypot(xnorm), alpha);
    }
    let tau = (beta - alpha) / beta;
    let scal = 1.0 / (alpha - beta);
    for x in v[1..nr].iter_mut() {
        *x *= scal;
    }
    for _ in 0..knt {
        beta *= safmin;
    }
    v[0] = beta;
    tau
}

/// A standardized 2x2 block and the rotation that made it.
struct Lanv2 {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    rt1r: f64,
    rt1i: f64,
    rt2r: f64,
    rt2i: f64,
    cs: f64,
    sn: f64,
}

/// LAPACK `dlanv2`: the Schur factorization of a real 2x2 block, `[a b; c d] = [cs -sn; sn cs]
/// [aa bb; cc dd] [cs sn; -sn cs]` with either `cc = 0` (real eigenvalues) or `aa = dd` and
/// `bb cc < 0` (a complex pair).
fn lanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> Lanv2 {
    const MULTPL: f64 = 4.0;
    let eps = f64::EPSILON;
    let safmn2 = 2f64.powi(-485);
    let safmx2 = 1.0 / safmn2;
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // Swap rows and columns.
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && sign(1.0, b) != sign(1.0, c) {
        cs = 1.0;
        sn = 0.0;
    } else {
        let mut temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let mut scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * eps {
            // Real eigenvalues.
            z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or (almost) equal real eigenvalues: make the diagonal entries equal.
            let mut count = 0;
            let mut sigma = b + c;
            loop {
                count += 1;
                scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 && count <= 20 {
                    sigma *= safmn2;
                    temp *= safmn2;
                    continue;
                }
                if scale <= safmn2 && count <= 20 {
                    sigma *= safmx2;
                    temp *= safmx2;
                    continue;
                }
                break;
            }
            p = 0.5 * temp;
            let mut tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if sign(1.0, b) == sign(1.0, c) {
                        // Real eigenvalues after all: reduce to upper triangular.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = sign(sab * sac, c);
                        tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    let (rt1i, rt2i) = if c == 0.0 {
        (0.0, 0.0)
    } else {
        let r = b.abs().sqrt() * c.abs().sqrt();
        (r, -r)
    };
    Lanv2 {
        a,
        b,
        c,
        d,
        rt1r: a,
        rt1i,
        rt2r: d,
        rt2i,
        cs,
        sn,
    }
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
