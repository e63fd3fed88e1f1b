"""A user's own FE matrices, straight from SciPy sparse arrays (no files): the minimal model of
Hoffmann et al. (2002), whose mode-coupling onset is known in closed form.

    python examples/python/sparse_matrices.py
"""

import scipy.sparse as sp

import brake_squeal as bs

# m q'' + K q = 0 with M = I and K = [[k11, k12 - mu kn], [k21, k22]].
k11, k12, k21, k22, kn = 1.0, 0.3, 0.3, 1.5, 1.0
M = sp.identity(2, format="csr")
K0 = sp.csr_array([[k11, k12], [k21, k22]])
K_mu = sp.csr_array([[0.0, -kn], [0.0, 0.0]])

brake = bs.Brake.from_matrices(M, K0, parts={"mu": (0.3, K_mu)}, name="minimal_2dof")
found = brake.onset("mu", 0.0, 1.0)
closed_form = (k12 + (k11 - k22) ** 2 / (4 * k21)) / kn
print(f"onset mu = {found.values[0]:.9f}, closed form {closed_form:.9f}")
assert abs(found.values[0] - closed_form) < 1e-8
modes = brake.set(mu=0.6).modes()
for f, g, c in zip(modes.frequency_hz, modes.growth_rate, modes.mode_class):
    print(f"  mu = 0.6: {f:.4f} Hz, growth rate {g:+.4f} 1/s, {c}")
