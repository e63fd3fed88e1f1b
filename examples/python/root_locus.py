"""The paper's root locus (Fig. 6): every mode's frequency and growth rate as mu goes from 0 to
0.7 on the calibrated brake. Writes root_locus.png when matplotlib is installed (headless).

    python examples/python/root_locus.py [OUT.png]
"""

import sys

import numpy as np

import brake_squeal as bs

locus = bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=141)
for k in np.flatnonzero(locus.unstable[:, -1]):
    print(f"track {k + 1}: unstable from mu = {locus.onsets[k][0]:.4f}, "
          f"{locus.frequency_hz[k, -1]:.0f} Hz, {locus.nodal_diameters[k, -1]} nodal diameters")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: no plot")
    sys.exit(0)

fig, (ax_f, ax_g) = plt.subplots(1, 2, figsize=(11, 4))
band = locus.frequency_hz[:, 0] < 20_000
for k in np.flatnonzero(band):
    ax_f.plot(locus.values, locus.frequency_hz[k] / 1000, lw=0.8)
    ax_g.plot(locus.values, locus.growth_rate[k], lw=0.8)
ax_f.set(xlabel="mu", ylabel="frequency, kHz", title=locus.model)
ax_g.set(xlabel="mu", ylabel="growth rate, 1/s")
out = sys.argv[1] if len(sys.argv) > 1 else "root_locus.png"
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"root locus written to {out}")
