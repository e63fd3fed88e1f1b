"""The stub (brake_squeal/__init__.pyi) names what the module has, no more and no less, and
the module's public functions and methods have docstrings with an example."""

import ast
import inspect
import pathlib

import brake_squeal as bs

STUB = pathlib.Path(bs.__file__).with_name("__init__.pyi")
CLASSES = ["Brake", "Modes", "Sweep", "Onsets", "StabilityMap", "Sensitivity", "Propensity", "Distribution", "Coefficients"]


def _stub():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef) or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
    return top, members


def _public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_the_stub_names_every_public_name_of_the_module():
    top, _ = _stub()
    assert set(bs.__all__) | {"Coefficients"} == top


def test_the_stub_names_every_public_member_of_each_class():
    _, members = _stub()
    brake = bs.open("calibrated")
    instances = {
        "Brake": brake,
        "Modes": brake.modes(),
        "Sweep": brake.sweep("mu", 0.3, 0.4, steps=3),
        "Onsets": bs.open(matrices=pathlib.Path(__file__).parents[2] / "examples/minimal_2dof/model.toml").onset("mu", 0, 1),
        "StabilityMap": brake.map("mu", [0.3], "k_l", [1.2e10]),
        "Sensitivity": brake.sensitivity(),
        "Propensity": bs.propensity(brake, vary={"mu": bs.uniform(0.3, 0.4)}, samples=2),
        "Distribution": bs.uniform(0, 1),
        "Coefficients": brake.coefficients,
    }
    inherited = {"count", "index"}  # Sequence's mixins on Coefficients
    for name in CLASSES:
        have = _public(instances[name]) - (inherited if name == "Coefficients" else set())
        stub = {m for m in members[name] if not m.startswith("_")}
        assert have == stub, (name, have ^ stub)


def test_every_public_function_and_method_has_a_docstring_with_an_example():
    missing = []
    funcs = [getattr(bs, n) for n in bs.__all__ if inspect.isfunction(getattr(bs, n))]
    funcs += [m for n, m in inspect.getmembers(bs.Brake) if not n.startswith("_") and (inspect.isfunction(m) or isinstance(m, property))]
    for f in funcs:
        doc = inspect.getdoc(f.fget if isinstance(f, property) else f) or ""
        name = getattr(f, "__name__", None) or getattr(f.fget, "__name__", "?")
        # Properties say what they are; functions and methods show a call too.
        if not doc or (not isinstance(f, property) and ">>>" not in doc):
            missing.append(name)
    assert not missing, missing
