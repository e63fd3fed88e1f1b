#!/usr/bin/env python3
"""Peer of `squeal sweep --steps 701`: mu from 0 to 0.7, eigenvalues only, standard form.

    python3 benches/peers/sweep.py brake.toml [STEPS]

Assembles once with mu = 1 (K_FF and K_LD are linear in mu), then at each mu solves the
standard form M^-1/2 (K0 + mu (K_FF + K_LD)) M^-1/2 with scipy.linalg.eigvals (LAPACK dgeev, no
vectors). Prints the grid mu at which each new unstable frequency appears and the largest
growth rate, to compare with squeal's onsets (squeal tracks modes and refines; this does not).
"""
import os
import sys

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402

import brake  # noqa: E402


def report(name, mus, roots):
    """Onsets: a grid point where an unstable frequency appears that was not within 0.5 % of
    one at the previous point; then the largest growth over the sweep."""
    print(f"{name}: mu from {mus[0]:g} to {mus[-1]:g}, {len(mus)} values")
    print("  onset mu  frequency Hz")
    before = np.array([])
    best = (-np.inf, 0.0, 0.0)
    for mu, s in zip(mus, roots):
        f = np.sort(s[brake.unstable(s)].imag / (2 * np.pi))
        for x in f:
            if before.size == 0 or np.min(np.abs(before - x)) > 5e-3 * x:
                print(f"  {mu:8.4f}  {x:12.1f}")
        before = f
        i = int(np.argmax(s.real))
        if s.real[i] > best[0]:
            best = (s.real[i], mu, s[i].imag / (2 * np.pi))
    print(f"largest growth {best[0]:.3f} 1/s at mu = {best[1]:.4f}, {best[2]:.1f} Hz")


def main(path, steps):
    spec = brake.read(path)
    M, K0, Kff, Kld, _ = brake.assemble(spec, mu=1.0)
    A0, r = brake.standard_form(M, K0)
    A1 = r[:, None] * (Kff + Kld) * r[None, :]
    mus = np.linspace(0.0, 0.7, steps)
    roots = [brake.s_of_nu(sla.eigvals(A0 + mu * A1)) for mu in mus]
    report(spec["name"], mus, roots)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "brake.toml", int(sys.argv[2]) if len(sys.argv) > 2 else 701)
