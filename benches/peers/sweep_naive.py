#!/usr/bin/env python3
"""The naive peer of `squeal sweep --steps 701`: generalized eig(K, M) with vectors everywhere.

    python3 benches/peers/sweep_naive.py brake.toml [STEPS]

What a first script does: assemble once (mu = 1, the friction parts scale with mu), then at
each mu call scipy.linalg.eig(K, M) (LAPACK dggev, QZ) with right eigenvectors, whether or not
they are used. Prints the same onset summary as sweep.py.
"""
import os
import sys

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402

import brake  # noqa: E402
from sweep import report  # noqa: E402


def main(path, steps):
    spec = brake.read(path)
    M, K0, Kff, Kld, _ = brake.assemble(spec, mu=1.0)
    mus = np.linspace(0.0, 0.7, steps)
    roots = []
    for mu in mus:
        nu, _vectors = sla.eig(K0 + mu * (Kff + Kld), M)
        roots.append(brake.s_of_nu(nu))
    report(spec["name"], mus, roots)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "brake.toml", int(sys.argv[2]) if len(sys.argv) > 2 else 701)
