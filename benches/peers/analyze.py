#!/usr/bin/env python3
"""Peer of `squeal analyze`: every complex mode of the brake once, the unstable ones printed.

    python3 benches/peers/analyze.py brake.toml      # brake.toml from `squeal spec`

Assembles M and K = K0 + K_FF + K_LD by quadrature (brake.py), solves the standard form
M^-1/2 K M^-1/2 with vectors (scipy.linalg.eig, LAPACK dgeev), and prints each unstable mode's
frequency, growth rate, nodal diameters and travelling direction D (docs/model.md section 5).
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
    M, K0, Kff, Kld, params = brake.assemble(spec)
    K = K0 + Kff + Kld
    A, r = brake.standard_form(M, K)
    nu, v = sla.eig(A)
    s = brake.s_of_nu(nu)
    q = r[:, None] * v  # back to the Galerkin coordinates
    off, nd = brake.layout(spec)
    order = np.argsort(s.imag)
    flags = brake.unstable(s)
    print(f"{spec['name']}: {len(s)} dofs, {int(flags.sum())} unstable")
    print("  frequency Hz   growth 1/s  nodal diameters      D")
    for i in order:
        if not flags[i]:
            continue
        A_k = q[off : off + nd : 2, i]  # sin amplitudes, k = 1..
        B_k = q[off + 1 : off + nd : 2, i]  # cos amplitudes
        energy = np.abs(A_k) ** 2 + np.abs(B_k) ** 2
        k = int(np.argmax(energy))
        a, b = A_k[k], B_k[k]
        D = -2.0 * (a * np.conj(b)).imag / (abs(a) ** 2 + abs(b) ** 2)
        print(f"  {s[i].imag / (2 * np.pi):12.4f} {s[i].real:12.4f} {k + 1:16d} {D:+6.2f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "brake.toml")
