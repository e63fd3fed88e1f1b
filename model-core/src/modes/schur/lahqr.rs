//! LAPACK's small-matrix QR, ported whole: `dlahqr` (the bounded double-shift iteration),
//! `dlanv2` (standardized 2x2 blocks) and `dlarfg` (reflectors), with the reflector loops they
//! share.
//!
//! `lahqr` and `lanv2` stay single long functions on purpose: they follow the Fortran line by
//! line (same variable names, same branch order), so they can be checked against the reference
//! and against LAPACK's own tests; cutting them into helpers would break that correspondence.

use super::{iteration_limit, SolveError};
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
pub(super) fn lahqr(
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
