"""Studies from Python: the same documents as the CLI's `--json`, the closed-form onset of the
2-dof model, tracks as 2-D arrays, progress, and the GIL released while they run."""

import threading
import time

import numpy as np
import pytest

import brake_squeal as bs

from conftest import EXAMPLES

MINIMAL = EXAMPLES / "minimal_2dof" / "model.toml"


def test_a_sweep_gives_tracks_by_values():
    sw = bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=15)
    n = len(sw.values)
    assert n >= 15 and sw.on_grid.sum() == 15
    for a in (sw.s, sw.frequency_hz, sw.growth_rate, sw.unstable, sw.nodal_diameters):
        assert a.shape == (66, n)
    # The CLI's grid: from + (to - from) * i / (n - 1).
    np.testing.assert_array_equal(sw.values[sw.on_grid], [0.7 * i / 14 for i in range(15)])
    np.testing.assert_array_equal(sw.growth_rate, sw.s.real)
    # The 6487 Hz track turns unstable inside the range.
    k = np.argmin(np.abs(sw.frequency_hz[:, -1] - 6487) + 1e9 * ~sw.unstable[:, -1])
    assert sw.onsets[k] and sw.unstable[k, -1]


def test_the_sweep_equals_the_cli(squeal):
    cli = squeal("sweep", "--json", "--param", "mu", "--from", 0.0, "--to", 0.7, "--steps", 36)
    assert bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=36).to_dict() == cli


def test_onset_equals_the_cli(squeal):
    cli = squeal("onset", "--json", "--param", "mu", "--from", 0.0, "--to", 0.7)
    found = bs.open("calibrated").onset("mu", 0.0, 0.7)
    assert found.to_dict() == cli
    assert any(o.get("nodal_diameters") == 6 for o in found.onsets)


def test_map_equals_the_cli(squeal):
    cli = squeal("map", "--json", "--x", "mu:0:0.7:4", "--y", "k_l:1e10:1.4e10:3")
    grid = lambda a, b, n: [a + (b - a) * i / (n - 1) for i in range(n)]  # the CLI's axis values
    ours = bs.open("calibrated").map("mu", grid(0.0, 0.7, 4), "k_l", grid(1e10, 1.4e10, 3))
    assert ours.to_dict() == cli
    assert ours.max_growth.shape == (4, 3)


def test_sensitivity_equals_the_cli(squeal):
    cli = squeal("sensitivity", "--json")
    assert bs.open("calibrated").sensitivity().to_dict() == cli


def test_propensity_equals_the_cli(squeal):
    cli = squeal("propensity", "--json", "--vary", "mu=uniform(0.1,0.5)", "--samples", 64, "--seed", 7)
    ours = bs.propensity(bs.open("calibrated"), vary={"mu": bs.uniform(0.1, 0.5)}, samples=64, seed=7).to_dict()
    tally = ours.pop("tally")
    cli.pop("criterion")
    assert ours == cli
    assert tally["samples"] == cli["samples"] and tally["squeal"] == cli["squeal"]["count"]


def test_shards_merge_to_the_whole_run():
    brake = bs.open("calibrated")
    vary = {"mu": bs.uniform(0.1, 0.5)}
    whole = bs.propensity(brake, vary=vary, samples=40, seed=3)
    parts = [bs.propensity(brake, vary=vary, samples=40, seed=3, shard=(k, 3)) for k in range(3)]
    assert sum(p.tally["squeal"] for p in parts) == whole.tally["squeal"]
    assert sum(p.samples for p in parts) == whole.samples == 40


def test_the_2dof_model_flutters_at_the_closed_form_friction():
    # K = [[k11, k12 - mu kn], [k21, k22]], M = I: flutter above
    # mu0 = (k12 + (k11 - k22)^2 / (4 k21)) / kn with k11 = 1, k12 = k21 = 0.3, k22 = 1.5, kn = 1.
    mu0 = (0.3 + (1.0 - 1.5) ** 2 / (4 * 0.3)) / 1.0
    found = bs.open(matrices=MINIMAL).onset("mu", 0.0, 1.0)
    assert len(found.onsets) == 1
    assert abs(found.values[0] - mu0) <= 1e-8 * mu0, (found.values[0], mu0)


def test_matrices_from_scipy_sparse_in_memory_equal_the_matrix_market_files():
    sio = pytest.importorskip("scipy.io")
    d = EXAMPLES / "minimal_2dof"
    M, K0, Kmu = (sio.mmread(d / f) for f in ("M.mtx", "K0.mtx", "K_mu.mtx"))
    mem = bs.Brake.from_matrices(M, K0, parts={"mu": (0.3, Kmu)}, name="minimal_2dof")
    files = bs.open(matrices=d / "model.toml")
    np.testing.assert_array_equal(mem.modes().s, files.modes().s)
    for mu in (0.4, 0.6):
        np.testing.assert_array_equal(mem.set(mu=mu).modes().s, files.set(mu=mu).modes().s)
    m = files.matrices()
    import scipy.sparse as sp

    assert sp.issparse(m["mass"]) and sp.issparse(m["k0"])


def test_progress_is_reported_and_an_exception_in_it_stops_the_study():
    calls = []
    bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=71, progress=lambda d, t: calls.append((d, t)))
    assert calls and calls[-1][0] >= 71 and all(t == 71 for _, t in calls)

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop

    with pytest.raises(Stop):
        bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=701, progress=stop)


def test_a_sweep_releases_the_gil():
    # Another Python thread keeps running while a sweep solves: the GIL is not held.
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=201, waves=False)
    elapsed = time.perf_counter() - start
    done.set()
    t.join()
    # At 1 ms a tick a free thread ticks hundreds of times a second; a held GIL allows none.
    assert ticks >= 20 * elapsed, (ticks, elapsed)
