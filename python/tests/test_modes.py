"""Modes from Python: the same records as `squeal analyze --json`, bit for bit, and the same
eigenvalues as SciPy's own solve of the exported matrices."""

import numpy as np
import pytest

import brake_squeal as bs

from conftest import EXAMPLES

SOURCES = {
    "calibrated": (lambda: bs.open("calibrated"), ["--brake", "calibrated"]),
    "appendix-b": (lambda: bs.open("appendix-b"), ["--brake", "appendix-b"]),
    "spec": (lambda: bs.open(spec=EXAMPLES / "heavy_vehicle.toml"), ["--spec", EXAMPLES / "heavy_vehicle.toml"]),
    "matrices": (
        lambda: bs.open(matrices=EXAMPLES / "minimal_2dof" / "model.toml"),
        ["--matrices", EXAMPLES / "minimal_2dof" / "model.toml"],
    ),
    "damped matrices": (
        lambda: bs.open(matrices=EXAMPLES / "minimal_2dof" / "model_damped_uneven.toml"),
        ["--matrices", EXAMPLES / "minimal_2dof" / "model_damped_uneven.toml"],
    ),
}


def test_the_calibrated_brake_squeals_at_6487_hz_with_6_nodal_diameters():
    brake = bs.open("calibrated")
    assert brake.ndof == 66
    modes = brake.modes()
    assert len(modes) == 66 and modes.s.dtype == np.complex128
    near = np.flatnonzero(modes.unstable & (np.abs(modes.frequency_hz - 6487) < 5))
    assert len(near) == 1, modes.frequency_hz[modes.unstable]
    k = near[0]
    assert modes.nodal_diameters[k] == 6
    assert modes.growth_rate[k] > 0 and modes.mode_class[k] == "unstable"
    # A mode that does not move the disc has its nodal diameters masked, never a number.
    assert np.ma.getmaskarray(modes.nodal_diameters).sum() == sum(w is None for w in modes.wave)
    # Every eigenvalue carries its bound; the frequency is Im s / 2 pi.
    assert np.all(np.isfinite(modes.error_bound))
    np.testing.assert_array_equal(modes.frequency_hz, modes.s.imag / (2 * np.pi))


@pytest.mark.parametrize("which", list(SOURCES))
def test_modes_equal_the_cli_bit_for_bit(which, squeal):
    open_, flags = SOURCES[which]
    cli = squeal("analyze", "--json", *flags)
    assert open_().modes().to_records() == cli["modes"]


def test_vectors_are_the_mode_shapes():
    brake = bs.open("calibrated")
    m = brake.modes(vectors=True)
    M, K = brake.matrices()["mass"], brake.matrices()["stiffness"]
    for j in range(0, 66, 7):
        q, s = m.vectors[:, j], m.s[j]
        r = np.linalg.norm(K @ q + s * s * (M @ q)) / (np.linalg.norm(K) * np.linalg.norm(q))
        assert r < 1e-10, (j, r)
    assert bs.open("calibrated").modes().vectors is None


def _scipy_eigenvalues(mats):
    """Eigenvalues s of s^2 M + s C + (K + i K_imag) = 0 by SciPy, from the exported matrices."""
    import scipy.linalg as la
    import scipy.sparse as sp

    dense = lambda a: a.toarray() if sp.issparse(a) else a
    M, K = dense(mats["mass"]), dense(mats["stiffness"])
    if mats["damping"] is None:
        return np.sqrt(la.eigvals(-K, M).astype(complex))
    C = dense(mats["damping"])
    K = K + 1j * dense(mats["stiffness_imag"])
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    return la.eigvals(A, B)


@pytest.mark.parametrize("which", list(SOURCES))
def test_scipy_eig_of_the_exported_matrices_gives_the_same_s(which):
    pytest.importorskip("scipy")
    brake = SOURCES[which][0]()
    s = brake.modes().s
    lam = _scipy_eigenvalues(brake.matrices())
    # sqrt gives one root of each pair: compare +-s (undamped), s itself (damped).
    cands = np.concatenate([lam, -lam, np.conj(lam), -np.conj(lam)])
    for z in s:
        err = np.min(np.abs(cands - z)) / abs(z)
        assert err < 1e-9, (which, z, err)


def test_to_dict_and_to_pandas():
    m = bs.open("calibrated").modes()
    d = m.to_dict()
    assert set(d) >= {"s", "frequency_hz", "growth_rate", "damping_ratio", "unstable", "nodal_diameters", "wave", "residual", "error_bound", "class"}
    pd = pytest.importorskip("pandas")
    df = m.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 66
    assert df.loc[df.unstable, "nodal_diameters"].tolist() == list(m.nodal_diameters[m.unstable])
