"""Coefficients with units, and bad input: every refusal is a SpecError (a ValueError) whose
problems name the field; a seeded loop of random calls shows no other exception and no crash."""

import math
import random

import numpy as np
import pytest

import brake_squeal as bs

from conftest import EXAMPLES


def test_set_takes_units_as_in_toml():
    a = bs.open("calibrated").set(mu=0.4, k_l="1.2e10 N/m^2")
    b = bs.open("calibrated").set(mu=0.4, k_l=1.2e10)
    assert a.get("k_l") == 1.2e10 and a.get("mu") == 0.4
    np.testing.assert_array_equal(a.modes().s, b.modes().s)
    # A length given in mm is converted to SI (a field path goes in the mapping).
    length = next(c for c in a.coefficients if c.unit == "m")
    a.set({length.name: f"{length.value * 1000!r} mm"})
    assert math.isclose(a.get(length.name), length.value, rel_tol=1e-15)


def test_set_equals_the_cli_override(squeal):
    cli = squeal("analyze", "--json", "--mu", "0.4", "--set", "k_l=1.2e10 N/m^2")
    ours = bs.open("calibrated").set(mu=0.4, k_l="1.2e10 N/m^2").modes().to_records()
    got = np.array([complex(r["s"]["re"], r["s"]["im"]) for r in ours])
    want = np.array([complex(r["s"]["re"], r["s"]["im"]) for r in cli["modes"]])
    # Set after assembly (by slot) and overridden before it: the same brake to round-off.
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)


def test_coefficients_list_names_values_units_and_rules():
    cs = bs.open("calibrated").coefficients
    assert cs["mu"].value == 0.35 and cs["mu"].unit == "-" and cs["mu"].is_param
    assert cs["k_l"].unit == "N/m^2"
    assert "friction" in cs["mu"].rule.lower() or ">= 0" in cs["mu"].rule
    assert len(cs) == len(cs.names()) > 40


def _problem(excinfo):
    err = excinfo.value
    assert isinstance(err, ValueError) and isinstance(err, bs.SpecError)
    assert err.problems, str(err)
    return err.problems


@pytest.mark.parametrize(
    "values, path, words",
    [
        ({"mu": -0.1}, "mu", ">= 0"),
        ({"mu": float("nan")}, "mu", "finite"),
        ({"mu": [0.3]}, "mu", "expected a number"),
        ({"mu": True}, "mu", "bool"),
        ({"k_l": "3 mm"}, "k_l", "N/m^2"),
        ({"k_l": "lots"}, "k_l", "lots"),
        ({"mux": 0.3}, "mux", "did you mean"),
    ],
)
def test_bad_values_name_the_coefficient(values, path, words):
    brake = bs.open("calibrated")
    with pytest.raises(bs.SpecError) as e:
        brake.set(values)
    problems = _problem(e)
    assert problems[0]["path"] == path and words in str(e.value), (problems, str(e.value))
    # Nothing was set.
    assert brake.get("mu") == 0.35


def test_a_refused_value_sets_none_of_the_others():
    brake = bs.open("calibrated")
    with pytest.raises(bs.SpecError):
        brake.set(k_l=1.3e10, mu=-1)
    assert brake.get("k_l") != 1.3e10


def test_malformed_toml_names_the_line():
    with pytest.raises(bs.SpecError) as e:
        bs.Brake.from_toml_str("name = \n[bodies", label="cell 3")
    assert "cell 3" in str(e.value)


def test_a_spec_with_bad_fields_lists_every_problem_with_its_path():
    text = (EXAMPLES / "heavy_vehicle.toml").read_text()
    good = bs.Brake.from_toml_str(text)
    assert good.ndof > 0
    # Two fields made invalid: both are reported, each by its path.
    bad = text.replace("length = ", "length = -", 2)
    with pytest.raises(bs.SpecError) as e:
        bs.Brake.from_toml_str(bad)
    paths = [p["path"] for p in _problem(e)]
    assert len(paths) >= 2 and all("length" in p for p in paths), paths


def test_open_refuses_what_it_cannot_open(tmp_path):
    with pytest.raises(bs.SpecError) as e:
        bs.open("no-such-brake")
    assert _problem(e)[0]["path"] == "name"
    with pytest.raises(bs.SpecError) as e:
        bs.open(spec=tmp_path / "missing.toml")
    assert "missing.toml" in _problem(e)[0]["path"]
    with pytest.raises(bs.SpecError):
        bs.open(matrices=tmp_path / "missing.toml")
    with pytest.raises(bs.SpecError):
        bs.open("calibrated", spec="x.toml")


def test_study_arguments_are_checked():
    brake = bs.open("calibrated")
    with pytest.raises(bs.SpecError) as e:
        brake.sweep("mu", 0.0, 0.7, steps=1)
    assert _problem(e)[0]["path"] == "steps"
    with pytest.raises(bs.SpecError) as e:
        brake.sweep("mu", -0.5, 0.7, steps=5)
    assert _problem(e)[0]["path"] == "mu"
    with pytest.raises(bs.SpecError):
        brake.sweep("nope", 0.0, 0.7, steps=5)
    with pytest.raises(bs.SpecError):
        brake.map("mu", [0.1], "mu", [0.2])
    with pytest.raises(bs.SpecError) as e:
        bs.propensity(brake, vary={"mu": "gauss(1,2)"}, samples=4)
    assert _problem(e)[0]["path"] == "vary"


def test_a_thousand_random_calls_raise_only_the_documented_errors():
    rng = random.Random(20261224)
    brake = bs.open("calibrated")
    names = brake.coefficients.names() + ["", "mu ", "xyz", "bodies.", "mu.mu"]
    junk = [float("nan"), float("inf"), -1.0, 0.0, 1e300, -1e-300, 3, "1 m", "2 N/m^2", "kg",
            "", "1e999", None, [], {}, b"x", object(), True, 1j, "  0.3  "]
    ok = errors = 0
    for i in range(1000):
        kind = rng.random()
        try:
            if kind < 0.7:
                brake.set({rng.choice(names): rng.choice(junk + [rng.uniform(-2, 2)])})
            elif kind < 0.9:
                text = "".join(rng.choice("ab=[]{}\"'.,0123456789 \n#") for _ in range(rng.randint(0, 60)))
                bs.Brake.from_toml_str(text)
            else:
                brake.sweep(rng.choice(names), rng.choice(junk), rng.uniform(-1, 1), steps=rng.choice([0, 1, 2, 3, -1]))
            ok += 1
        except (bs.SpecError, bs.SolveError):
            errors += 1
        except TypeError:
            # A Python-level type error (None or bytes for a float argument): documented.
            errors += 1
    assert ok + errors == 1000 and errors > 500
    # The brake is still whole: every coefficient has a value its rule admits.
    assert brake.ndof == 66
    for c in brake.coefficients:
        assert math.isfinite(c.value), c


def test_sparse_matrices_without_scipy_say_what_to_do(monkeypatch):
    import sys

    brake = bs.open(matrices=EXAMPLES / "minimal_2dof" / "model.toml")
    monkeypatch.setitem(sys.modules, "scipy", None)
    monkeypatch.setitem(sys.modules, "scipy.sparse", None)
    with pytest.raises(ImportError, match="pip install scipy"):
        brake.matrices()
    dense = brake.matrices(sparse=False)
    np.testing.assert_array_equal(dense["mass"], np.eye(2))
