#!/usr/bin/env python3
"""Checks the peer assembly (brake.py) against closed forms, before it is trusted as a peer.

    python3 benches/peers/selfcheck.py brake.toml     # brake.toml from `squeal spec`

Each check is an independent road (docs/model.md section 7), not squeal's output:
- the free-free roots and the pads' own frequencies, 697 / 1922 / 3768 Hz (the paper's Table 2);
- the bare disc, (2 pi f)^2 = (EI1 kappa^4 + k_m) / m1, from the disc's own blocks;
- the structure: M diagonal and positive, K0 symmetric positive definite, and at mu = 0 every
  s purely imaginary;
- eq. 15, ||K_FF|| / ||K_LD|| = 1.18625e-4 (the fit of t, so a check of the assembly);
- the pad functions: orthonormal to l and free-ended (y'' = y''' = 0 at both ends).
Exits 1 on the first failed check.
"""
import math
import sys

import numpy as np

import brake


def check(name, ok, detail=""):
    print(f"{'ok  ' if ok else 'FAIL'} {name} {detail}")
    if not ok:
        sys.exit(1)


def main(path):
    spec = brake.read(path)
    M, K0, Kff, Kld, params = brake.assemble(spec)
    roots = brake.free_free_roots(3)
    check("free-free roots", np.allclose(roots, [4.730040745, 7.853204624, 10.995607838], rtol=1e-9),
          f"{roots}")

    # Body by body: offsets as in brake.assemble.
    value = lambda v: params[v] if isinstance(v, str) else float(v)  # noqa: E731
    off = 0
    for b in spec["bodies"]:
        n = {"disc": lambda: int(b["functions"]), "pad": lambda: int(b["functions"]),
             "rigid": lambda: 2 if b.get("pitch") else 1}[b["kind"]]()
        sl = slice(off, off + n)
        if b["kind"] == "pad":
            pad = brake.Pad(b, value)
            # Own stiffness block (bending only): not K0's block, which has springs and linings.
            a, e = pad.centre - pad.length / 2, pad.centre + pad.length / 2
            kb = pad.ei * brake._integral(pad, 2, pad, 2, a, e)
            mb = M[sl, sl]
            w = np.sqrt(np.sort(np.diag(kb)[2:5] / np.diag(mb)[2:5])) / (2 * math.pi)
            expect = [(z**2) * math.sqrt(pad.ei / (pad.mass * pad.length**4)) / (2 * math.pi)
                      for z in brake.free_free_roots(3)]
            check(f"pad {b['name']} alone", np.allclose(w, expect, rtol=1e-10), f"{np.round(w, 1)} Hz")
            g = brake._integral(pad, 0, pad, 0, a, e)
            check(f"pad {b['name']} functions orthogonal, normalised to l",
                  np.allclose(g[2:, 2:], pad.length * np.eye(n - 2), atol=1e-12 * pad.length))
            betas = np.array(pad.betas)[:, None]
            y2 = np.abs(pad.phi([a, e], 2)[2:] / betas**2).max()
            y3 = np.abs(pad.phi([a, e], 3)[2:] / betas**3).max()
            check(f"pad {b['name']} free ends (y'' = y''' = 0)", max(y2, y3) < 1e-9,
                  f"max |y''|/beta^2, |y'''|/beta^3 = {y2:.1e}, {y3:.1e}")
        if b["kind"] == "disc":
            disc = brake.Disc(b, value)
            L = disc.length
            kb = disc.ei * brake._integral(disc, 2, disc, 2, -L / 2, L / 2) \
                + disc.km * brake._integral(disc, 0, disc, 0, -L / 2, L / 2)
            f = np.sqrt(np.diag(kb) / np.diag(M[sl, sl])) / (2 * math.pi)
            k = np.repeat(np.arange(1, n // 2 + 1), 2)
            kap = 2 * math.pi * k / L
            exact = np.sqrt((disc.ei * kap**4 + disc.km) / disc.mass) / (2 * math.pi)
            check("bare disc", np.allclose(f, exact, rtol=1e-12),
                  f"{np.round(f[2:16:2], 0)} Hz (2..8 diameters)")
        off += n

    d = np.diag(M)
    check("M diagonal, positive", d.min() > 0 and np.abs(M - np.diag(d)).max() < 1e-12 * d.max())
    check("K0 symmetric", np.abs(K0 - K0.T).max() < 1e-14 * np.abs(K0).max())
    check("K0 positive definite", np.linalg.eigvalsh(K0).min() > 0)
    A, _ = brake.standard_form(M, K0)
    s0 = brake.s_of_nu(np.linalg.eigvals(A))
    check("mu = 0: s purely imaginary", np.abs(s0.real).max() < 1e-9 * np.abs(s0).max())
    ratio = np.linalg.norm(Kff) / np.linalg.norm(Kld)
    check("eq. 15 norm ratio", abs(ratio / 1.18625e-4 - 1) < 1e-4, f"{ratio:.6e}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "brake.toml")
