#!/usr/bin/env python3
"""SciPy/LAPACK reference for the eigen bench: the same 66-dof matrices, the same solves.

    python3 benches/scipy_eig.py            # exports the matrices via the eigen bench if needed
    python3 benches/scipy_eig.py m.json     # or reads a file SQUEAL_EXPORT_MATRICES wrote

Times scipy.linalg.eig (LAPACK dgeev on the standard form, dggev on (K, M)) with and without
vectors, median of many repeats, and checks its eigenvalues against faer's. LAPACK runs on one
thread (OPENBLAS_NUM_THREADS etc. = 1, set before numpy loads), like faer's sequential mode.
"""
import json
import os
import subprocess
import sys
import time

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg as sla  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def matrices():
    if len(sys.argv) > 1:
        path = sys.argv[1]
    else:
        target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
        path = os.path.join(target, "brake66_matrices.json")
        env = dict(os.environ, SQUEAL_EXPORT_MATRICES=path)
        subprocess.run(["cargo", "bench", "--bench", "eigen"], cwd=ROOT, env=env, check=True)
    with open(path) as f:
        return json.load(f)


def median_time(f, min_total=2.0, min_reps=50):
    f()  # warm-up
    times = []
    start = time.perf_counter()
    while len(times) < min_reps or time.perf_counter() - start < min_total:
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return float(np.median(times)), len(times)


def main():
    data = matrices()
    m = np.array(data["mass"])
    k = np.array(data["stiffness"])
    d = 1.0 / np.sqrt(np.diag(m))
    a = d[:, None] * k * d[None, :]
    nu_faer = np.array([complex(re, im) for re, im in data["nu_faer"]])

    nu = sla.eig(a, right=False)
    key = lambda z: (round(z.real, 3), z.imag)  # noqa: E731
    got = np.array(sorted(nu, key=key))
    ref = np.array(sorted(nu_faer, key=key))
    err = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, n = {a.shape[0]}")
    print(f"eigenvalues vs faer: max relative difference {err:.1e}")

    cases = [
        ("standard, values only (dgeev)", lambda: sla.eig(a, right=False, check_finite=False)),
        ("standard, right vectors (dgeev)", lambda: sla.eig(a, check_finite=False)),
        (
            "standard, left + right (dgeev)",
            lambda: sla.eig(a, left=True, right=True, check_finite=False),
        ),
        (
            "generalized, values only (dggev)",
            lambda: sla.eig(k, m, right=False, check_finite=False),
        ),
        ("generalized, right vectors (dggev)", lambda: sla.eig(k, m, check_finite=False)),
    ]
    for name, f in cases:
        t, reps = median_time(f)
        print(f"{name:40s} median {t * 1e3:8.3f} ms  ({reps} reps)")


if __name__ == "__main__":
    main()
