#!/usr/bin/env python3
"""Peer of `squeal map`: the largest growth rate on a 15 x 9 grid of mu x k_p6.

    python3 benches/peers/map.py brake.toml

mu from 0 to 0.7 (15 columns), k_p6 from 1e9 to 5e9 N/m (9 rows), eigenvalues only on the
standard form. K_FF and K_LD are linear in mu and K0 is linear in k_p6 (it only scales the two
piston springs), so the brake is assembled twice (k_p6 = 1e9 and 5e9, mu = 1) and every cell is
K0(k_p6) + mu (K_FF + K_LD) by interpolation, exact up to round-off.
"""
import os
import sys

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402

import brake  # noqa: E402


def main(path):
    spec = brake.read(path)
    lo, hi = 1e9, 5e9
    M, K0a, Kff, Kld, _ = brake.assemble(spec, mu=1.0, k_p6=lo)
    _, K0b, _, _, _ = brake.assemble(spec, mu=1.0, k_p6=hi)
    A0, r = brake.standard_form(M, K0a)
    dA0 = r[:, None] * ((K0b - K0a) / (hi - lo)) * r[None, :]
    A1 = r[:, None] * (Kff + Kld) * r[None, :]
    mus = np.linspace(0.0, 0.7, 15)
    kps = np.linspace(lo, hi, 9)
    print(f"{spec['name']}: largest growth rate, 1/s (0 where no mode squeals)")
    print("  k_p6 \\ mu " + " ".join(f"{m:7.3g}" for m in mus))
    for kp in kps[::-1]:
        row = []
        for mu in mus:
            s = brake.s_of_nu(sla.eigvals(A0 + (kp - lo) * dA0 + mu * A1))
            u = brake.unstable(s)
            row.append(s.real[u].max() if u.any() else 0.0)
        print(f"  {kp:9.3g} " + " ".join(f"{g:7.1f}" for g in row))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "brake.toml")
