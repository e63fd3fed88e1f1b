"""Squeal propensity in a few lines: the probability that the calibrated brake squeals when the
friction coefficient and the lining stiffness scatter.

    python examples/python/propensity.py [SAMPLES]
"""

import sys

import brake_squeal as bs

samples = int(sys.argv[1]) if len(sys.argv) > 1 else 500
p = bs.propensity(
    bs.open("calibrated"),
    vary={"mu": bs.uniform(0.1, 0.5), "k_l": bs.normal(1.215e10, 1e9, truncate=(1e10, 1.4e10))},
    samples=samples,
    seed=1,
    method="latin-hypercube",
)
print(p)
for family in p["families"][:5]:
    print(f"  {family['label']:>12}: p = {family['p']:.3f} [{family['lo']:.3f}, {family['hi']:.3f}]")
for x in p["influence"]:
    print(f"  {x['coefficient']}: rank correlation with the largest growth rate {x['rank_correlation']:+.2f}")
