#!/usr/bin/env python3
"""Peer of `squeal propensity`: Monte Carlo of the brake under mu and k_l scatter.

    python3 benches/peers/propensity.py brake.toml [samples] [sobol_samples] [seed]

The same study as

    squeal propensity --vary 'mu=uniform(0.1,0.5)' \\
        --vary 'k_l=normal(1.215e10,1e9)[1e10,1.4e10]' --samples N

as a NumPy engineer would write it: mu ~ U(0.1, 0.5), k_l ~ N(1.215e10, 1e9) truncated to
[1e10, 1.4e10] (scipy.stats.truncnorm); per sample the standard form, `scipy.linalg.eig` with
right vectors, and for each squealing mode its nodal diameters and wave from the disc dofs; the
probability of squeal with its Wilson interval, per mode family and third-octave band, growth
quantiles, Spearman correlations and Saltelli/Jansen Sobol indices (values only) on the first
`sobol_samples` samples. Every sample's results are kept in arrays (the usual NumPy way).

K depends on the two inputs affinely: K0 is affine in k_l, K_FF and K_LD are mu times matrices
affine in k_l. So the brake is assembled by quadrature three times (mu = 1, k_l = lo, hi, mid),
the third checking the affine interpolation, and every sample is an interpolation: no per-sample
quadrature, which favours the peer. Prints samples per second of the sampling loop.
"""
import os
import sys
import time

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
import scipy.stats as st  # noqa: E402

import brake  # noqa: E402

Z95 = 1.959963984540054


def wilson(k, n):
    p = k / n
    d = 1 + Z95**2 / n
    c = (p + Z95**2 / (2 * n)) / d
    h = Z95 * np.sqrt(p * (1 - p) / n + Z95**2 / (4 * n * n)) / d
    return p, max(c - h, 0.0), min(c + h, 1.0)


def main(path, samples=10000, sobol_samples=4096, seed=1):
    spec = brake.read(path)
    lo, hi = 1e10, 1.4e10
    M, K0a, Kffa, Klda, _ = brake.assemble(spec, mu=1.0, k_l=lo)
    _, K0b, Kffb, Kldb, _ = brake.assemble(spec, mu=1.0, k_l=hi)
    mid = 0.5 * (lo + hi)
    _, K0m, Kffm, Kldm, _ = brake.assemble(spec, mu=1.0, k_l=mid)
    err = max(np.abs(0.5 * (X + Y) - Z).max() / np.abs(Z).max()
              for X, Y, Z in ((K0a, K0b, K0m), (Kffa, Kffb, Kffm), (Klda, Kldb, Kldm)))
    A0, r = brake.standard_form(M, K0a)
    scale = r[:, None] * r[None, :]
    dA0 = scale * (K0b - K0a) / (hi - lo)
    A1 = scale * (Kffa + Klda)
    dA1 = scale * ((Kffb + Kldb) - (Kffa + Klda)) / (hi - lo)
    off, nd = brake.layout(spec)

    def matrix(mu, kl):
        return A0 + (kl - lo) * dA0 + mu * (A1 + (kl - lo) * dA1)

    rng = np.random.default_rng(seed)
    trunc = st.truncnorm((lo - 1.215e10) / 1e9, (hi - 1.215e10) / 1e9, loc=1.215e10, scale=1e9)

    def draw(n):
        return np.column_stack([rng.uniform(0.1, 0.5, n), trunc.rvs(n, random_state=rng)])

    x = draw(samples)
    t0, c0 = time.perf_counter(), time.process_time()
    squeal = np.zeros(samples, bool)
    top = np.zeros(samples)
    families, bands = {}, {}
    for i in range(samples):
        nu, v = sla.eig(matrix(*x[i]))
        s = brake.s_of_nu(nu)
        u = brake.unstable(s)
        top[i] = s.real.max()
        squeal[i] = u.any()
        fam, bnd = set(), set()
        q = r[:, None] * v[:, u]
        for j, z in enumerate(s[u]):
            a_k, b_k = q[off:off + nd:2, j], q[off + 1:off + nd:2, j]
            e = np.abs(a_k) ** 2 + np.abs(b_k) ** 2
            k = int(np.argmax(e))
            d = -2.0 * (a_k[k] * np.conj(b_k[k])).imag / e[k]
            wave = "forward" if d > 0.5 else "backward" if d < -0.5 else "standing"
            fam.add(f"{k + 1} {wave}")
            bnd.add(int(np.round(10 * np.log10(max(z.imag / (2 * np.pi), 1e-3) / 1000))))
        for f in fam:
            families[f] = families.get(f, 0) + 1
        for b in bnd:
            bands[b] = bands.get(b, 0) + 1
    t_main, c_main = time.perf_counter() - t0, time.process_time() - c0

    # Sobol indices of the squeal indicator: B and A_B^j (values only).
    t1, c1 = time.perf_counter(), time.process_time()
    m = min(sobol_samples, samples)
    B = draw(m)

    def f(row):
        return brake.unstable(brake.s_of_nu(sla.eigvals(matrix(*row)))).any()

    fa = squeal[:m].astype(float)
    fb = np.array([f(b) for b in B], float)
    first, total = [], []
    for j in range(2):
        ab = x[:m].copy()
        ab[:, j] = B[:, j]
        fab = np.array([f(row) for row in ab], float)
        var = np.var(np.concatenate([fa, fb]))
        first.append(np.mean(fb * (fab - fa)) / var if var > 0 else float("nan"))
        total.append(0.5 * np.mean((fa - fab) ** 2) / var if var > 0 else float("nan"))
    t_sobol, c_sobol = time.perf_counter() - t1, time.process_time() - c1
    solves = samples + m * 3

    p, plo, phi = wilson(squeal.sum(), samples)
    print(f"{spec['name']}: {samples} samples, affine interpolation error {err:.1e}")
    print(f"P(squeal) = {p:.4f} ({plo:.4f} .. {phi:.4f})")
    for fam, c in sorted(families.items(), key=lambda t: -t[1]):
        print(f"  {fam:12s} {wilson(c, samples)[0]:.4f}")
    for b, c in sorted(bands.items()):
        print(f"  band {1000 * 10 ** (b / 10):8.0f} Hz {wilson(c, samples)[0]:.4f}")
    print("growth quantiles", np.quantile(top, [0.05, 0.25, 0.5, 0.75, 0.95, 0.99]).round(3))
    for j, name in enumerate(["mu", "k_l"]):
        rho = st.spearmanr(x[:, j], top).statistic
        print(f"  {name}: rho {rho:+.3f}  S1 {first[j]:+.3f}  ST {total[j]:+.3f}")
    print(f"sampling loop: {samples / t_main:.0f} samples/s wall, {samples / c_main:.0f} per CPU "
          f"second (eig with vectors); Sobol: {3 * m / max(c_sobol, 1e-9):.0f} solves per CPU "
          f"second (eigvals); whole study {solves} solves in {t_main + t_sobol:.1f} s wall, "
          f"{c_main + c_sobol:.1f} s CPU")


if __name__ == "__main__":
    a = sys.argv[1:]
    main(a[0] if a else "brake.toml",
         int(a[1]) if len(a) > 1 else 10000,
         int(a[2]) if len(a) > 2 else 4096,
         int(a[3]) if len(a) > 3 else 1)
