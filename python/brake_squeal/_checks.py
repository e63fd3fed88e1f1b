"""Argument checks shared by the package: each refusal is a SpecError naming the argument."""

from __future__ import annotations

import sys
from typing import Any, Callable, List, Optional, Sequence, Union

import numpy as np

from . import _brake_squeal as _core

Progress = Union[None, bool, Callable[[int, int], Any]]


def progress(given: "Progress", what: str) -> Optional[Callable[[int, int], Any]]:
    """The callable a study reports to: the user's, a tqdm bar (when tqdm is installed and
    stderr is a terminal, or ``progress=True``), or none."""
    if callable(given):
        return given
    if given is False:
        return None
    if given is None and not (hasattr(sys.stderr, "isatty") and sys.stderr.isatty()):
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    bar = None

    def update(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, desc=what, leave=False)
        bar.total = max(total, done)
        bar.n = done
        bar.refresh()
        if done >= total:
            bar.close()

    return update


def values(name: str, given: Union[Sequence[float], np.ndarray]) -> List[float]:
    """A 1-D list of floats for a study axis (a SpecError naming `name` otherwise)."""
    try:
        arr = np.asarray(given, dtype=np.float64)
    except (TypeError, ValueError):
        raise spec_error(name, f"expected a sequence of numbers, got {type(given).__name__}")
    if arr.ndim != 1:
        raise spec_error(name, f"expected a 1-D sequence, got shape {arr.shape}")
    return [float(v) for v in arr]


def spec_error(path: str, message: str) -> "_core.SpecError":
    """A SpecError with one problem at `path`."""
    e = _core.SpecError(f"{path}: {message}")
    e.problems = [{"path": path, "message": message}]
    return e


def number(path: str, value: Any) -> float:
    """A float argument (a SpecError naming `path` for a bool or anything not a number)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise spec_error(path, f"expected a number, got {type(value).__name__}")
    return float(value)


def count(path: str, value: Any) -> int:
    """A non-negative int argument."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise spec_error(path, f"expected a non-negative integer, got {value!r}")
    return int(value)
