"""Shared fixtures: the repository root and the `squeal` CLI built by cargo (the tests that
compare with the CLI skip visibly when it is absent; `.ci/python` builds it)."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def _squeal_binary():
    """$SQUEAL_BIN, else the release or debug build in target/, else `squeal` on PATH."""
    env = os.environ.get("SQUEAL_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "squeal"
        if p.is_file():
            return str(p)
    return shutil.which("squeal")


@pytest.fixture(scope="session")
def squeal():
    """Runs the CLI with `args` and returns its parsed JSON output."""
    binary = _squeal_binary()
    if binary is None:
        pytest.skip("SKIP: the squeal CLI was not found (cargo build --release --bin squeal, or set SQUEAL_BIN)")

    def run(*args):
        out = subprocess.run(
            [binary, *map(str, args)], capture_output=True, text=True, cwd=ROOT, timeout=600
        )
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def root():
    """The repository root."""
    return ROOT
