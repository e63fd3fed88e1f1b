"""Result objects: NumPy arrays built from the documents the CLI writes with ``--json``.

Each result keeps the document it was built from: ``to_dict()`` returns it, key for key and
number for number what ``squeal <study> --json`` prints for the same brake and arguments.
"""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional

import numpy as np


def _masked_int(values: List[Optional[int]]) -> np.ma.MaskedArray:
    """Integers with ``None`` masked (a mode that does not move the disc)."""
    mask = np.array([v is None for v in values], dtype=bool)
    data = np.array([0 if v is None else v for v in values], dtype=np.int64)
    return np.ma.MaskedArray(data, mask=mask)


def _masked_float(values: List[Optional[float]]) -> np.ma.MaskedArray:
    """Floats with ``None`` masked."""
    mask = np.array([v is None for v in values], dtype=bool)
    data = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    return np.ma.MaskedArray(data, mask=mask)


def _complex(pairs: List[Dict[str, float]]) -> np.ndarray:
    """``[{re, im}, ...]`` as complex128."""
    out = np.empty(len(pairs), dtype=np.complex128)
    out.real = [p["re"] for p in pairs]
    out.imag = [p["im"] for p in pairs]
    return out


class Modes:
    """Every complex mode of a brake, by increasing frequency, as NumPy arrays.

    Attributes (one entry per mode): ``index`` (1-based), ``s`` (complex128, 1/s),
    ``frequency_hz``, ``growth_rate`` (1/s), ``damping_ratio``, ``unstable`` (bool),
    ``nodal_diameters`` and ``direction`` (masked where the mode does not move the disc),
    ``wave`` (``forward``/``backward``/``standing`` or None), ``disc_share``, ``residual``
    (backward error), ``error_bound`` (1/s; inf when the bound is unknown), ``mode_class``
    (``unstable``/``stable``/``unresolved``), and ``vectors`` (ndof x modes, complex128) when
    asked for.

    >>> import brake_squeal as bs
    >>> m = bs.open("calibrated").modes()
    >>> int(m.unstable.sum())
    5
    >>> [int(f) for f in m.frequency_hz[m.unstable]][:2]
    [4825, 6487]
    """

    def __init__(self, records: List[Dict[str, Any]], vectors: Optional[np.ndarray] = None):
        self._records = records
        self.index = np.array([r["index"] for r in records], dtype=np.int64)
        self.s = _complex([r["s"] for r in records])
        self.frequency_hz = np.array([r["frequency_hz"] for r in records], dtype=np.float64)
        self.growth_rate = np.array([r["growth_rate"] for r in records], dtype=np.float64)
        self.damping_ratio = np.array([r["damping_ratio"] for r in records], dtype=np.float64)
        self.unstable = np.array([r["unstable"] for r in records], dtype=bool)
        self.nodal_diameters = _masked_int([r["nodal_diameters"] for r in records])
        self.direction = _masked_float([r["direction"] for r in records])
        self.wave = np.array([r["wave"] for r in records], dtype=object)
        self.disc_share = _masked_float([r["disc_share"] for r in records])
        self.residual = np.array([r["residual"] for r in records], dtype=np.float64)
        # JSON writes an infinite bound as null.
        self.error_bound = np.array(
            [np.inf if r["error_bound"] is None else r["error_bound"] for r in records],
            dtype=np.float64,
        )
        self.mode_class = np.array([r["class"] for r in records], dtype=object)
        self.vectors = vectors

    def __len__(self) -> int:
        return len(self._records)

    def __repr__(self) -> str:
        return f"<Modes: {len(self)} modes, {int(self.unstable.sum())} unstable>"

    def to_records(self) -> List[Dict[str, Any]]:
        """The modes as ``squeal analyze --json`` writes its ``modes`` list.

        >>> import brake_squeal as bs
        >>> sorted(bs.open("calibrated").modes().to_records()[0])[:3]
        ['class', 'damping_ratio', 'direction']
        """
        return json.loads(json.dumps(self._records))

    def to_dict(self) -> Dict[str, Any]:
        """Every array by name (the mode record's keys; ``class`` for ``mode_class``).

        >>> import brake_squeal as bs
        >>> d = bs.open("calibrated").modes().to_dict()
        >>> d["s"].dtype
        dtype('complex128')
        """
        out = {
            "index": self.index,
            "s": self.s,
            "frequency_hz": self.frequency_hz,
            "growth_rate": self.growth_rate,
            "damping_ratio": self.damping_ratio,
            "unstable": self.unstable,
            "nodal_diameters": self.nodal_diameters,
            "direction": self.direction,
            "wave": self.wave,
            "disc_share": self.disc_share,
            "residual": self.residual,
            "error_bound": self.error_bound,
            "class": self.mode_class,
        }
        if self.vectors is not None:
            out["vectors"] = self.vectors
        return out

    def to_pandas(self) -> Any:
        """The modes as a pandas DataFrame, one row per mode (needs pandas).

        >>> import brake_squeal as bs
        >>> df = bs.open("calibrated").modes().to_pandas()  # doctest: +SKIP
        >>> df[df.unstable].frequency_hz  # doctest: +SKIP
        """
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Modes.to_pandas() needs pandas: pip install pandas") from e
        cols = {k: v for k, v in self.to_dict().items() if k != "vectors"}
        for k in ("nodal_diameters", "direction", "disc_share"):
            cols[k] = pd.array(
                [None if m else v for v, m in zip(cols[k].data, np.ma.getmaskarray(cols[k]))],
                dtype="Int64" if k == "nodal_diameters" else "Float64",
            )
        return pd.DataFrame(cols)


class _Document:
    """A study's result: its CLI JSON document and arrays built from it."""

    def __init__(self, doc: Dict[str, Any]):
        self._doc = doc

    def to_dict(self) -> Dict[str, Any]:
        """The document ``squeal <study> --json`` writes for the same inputs (a copy)."""
        return json.loads(json.dumps(self._doc))

    def __getitem__(self, key: str) -> Any:
        return self._doc[key]


class Sweep(_Document):
    """A root locus: every tracked mode at every value of the swept coefficient.

    2-D arrays are ``tracks x values``: ``s`` (complex128), ``frequency_hz``,
    ``growth_rate``, ``unstable`` (bool), ``nodal_diameters`` (masked where unknown or not
    moving the disc). ``values`` and ``on_grid`` (False at refinement points) are 1-D.
    ``onsets`` and ``restabilizations`` are per-track lists; ``coalescences`` are records.

    >>> import brake_squeal as bs
    >>> sw = bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=15)
    >>> sw.s.shape[0]
    66
    """

    def __init__(self, doc: Dict[str, Any]):
        super().__init__(doc)
        tracks = doc["tracks"]
        self.model: str = doc["model"]
        self.coefficient: str = doc["coefficient"]
        self.values = np.array(doc["values"], dtype=np.float64)
        self.on_grid = np.array(doc["on_grid"], dtype=bool)
        n = len(self.values)
        self.s = np.empty((len(tracks), n), dtype=np.complex128)
        for k, t in enumerate(tracks):
            self.s[k] = _complex(t["s"])
        self.frequency_hz = np.array([t["frequency_hz"] for t in tracks], dtype=np.float64)
        self.growth_rate = np.array([t["growth_rate"] for t in tracks], dtype=np.float64)
        self.unstable = np.array([t["unstable"] for t in tracks], dtype=bool).reshape(-1, n)
        nd = [[v for v in t["nodal_diameters"]] for t in tracks]
        mask = np.array([[v is None for v in row] for row in nd], dtype=bool).reshape(-1, n)
        data = np.array([[0 if v is None else v for v in row] for row in nd], dtype=np.int64)
        self.nodal_diameters = np.ma.MaskedArray(data.reshape(-1, n), mask=mask)
        self.onsets: List[List[float]] = [t["onsets"] for t in tracks]
        self.restabilizations: List[List[float]] = [t["restabilizations"] for t in tracks]
        self.coalescences: List[Dict[str, Any]] = doc["coalescences"]
        self.unresolved = np.array(doc["unresolved"], dtype=np.float64)

    def __repr__(self) -> str:
        return (
            f"<Sweep of {self.coefficient}: {self.s.shape[0]} tracks x {len(self.values)} values,"
            f" {len(self.coalescences)} coalescences>"
        )


class Onsets(_Document):
    """Onsets of instability along one coefficient: ``onsets`` and ``unstable_at_start``
    are records (``track``, ``value``, ``frequency_hz``, ``growth_rate``, ``nodal_diameters``,
    ``wave``, ``merges_with``, ``refined``); ``values`` is the onset values as an array.

    >>> import brake_squeal as bs
    >>> o = bs.open("calibrated").onset("mu", 0.0, 0.7)
    >>> bool(0.0 < o.values[0] < 0.7)
    True
    """

    def __init__(self, doc: Dict[str, Any]):
        super().__init__(doc)
        self.onsets: List[Dict[str, Any]] = doc["onsets"]
        self.unstable_at_start: List[Dict[str, Any]] = doc["unstable_at_start"]
        self.values = np.array([o["value"] for o in self.onsets], dtype=np.float64)
        self.frequency_hz = np.array([o["frequency_hz"] for o in self.onsets], dtype=np.float64)

    def __repr__(self) -> str:
        return f"<Onsets of {self._doc['coefficient']}: {len(self.onsets)} found>"


class StabilityMap(_Document):
    """The largest growth rate on a grid: ``max_growth``, ``frequency_hz`` (NaN where nothing
    is unstable) and ``unstable`` (count) are ``len(x_values) x len(y_values)`` arrays.

    >>> import brake_squeal as bs
    >>> m = bs.open("calibrated").map("mu", [0.1, 0.4], "k_l", [1e10, 1.2e10])
    >>> m.max_growth.shape
    (2, 2)
    """

    def __init__(self, doc: Dict[str, Any]):
        super().__init__(doc)
        self.x: str = doc["x"]
        self.y: str = doc["y"]
        self.x_values = np.array(doc["x_values"], dtype=np.float64)
        self.y_values = np.array(doc["y_values"], dtype=np.float64)
        shape = (len(self.x_values), len(self.y_values))
        cells = doc["cells"]
        self.max_growth = np.array([c["max_growth"] for c in cells], dtype=np.float64).reshape(shape)
        self.frequency_hz = np.array(
            [np.nan if c["frequency_hz"] is None else c["frequency_hz"] for c in cells],
            dtype=np.float64,
        ).reshape(shape)
        self.unstable = np.array([c["unstable"] for c in cells], dtype=np.int64).reshape(shape)

    def __repr__(self) -> str:
        return f"<StabilityMap {self.x} x {self.y}: {self.max_growth.shape}>"


class Sensitivity(_Document):
    """``p ds/dp`` of the chosen modes to every coefficient: ``modes`` are records with
    ``effects`` ranked by ``|p d(Re s)/dp|`` (the CLI's ``sensitivity --json``).

    >>> import brake_squeal as bs
    >>> s = bs.open("calibrated").sensitivity()
    >>> s.modes[0]["effects"][0]["coefficient"] in {c.name for c in bs.open("calibrated").coefficients}
    True
    """

    def __init__(self, doc: Dict[str, Any]):
        super().__init__(doc)
        self.modes: List[Dict[str, Any]] = doc["modes"]

    def __repr__(self) -> str:
        return f"<Sensitivity: {len(self.modes)} modes>"


class Propensity(_Document):
    """The probability of squeal under scatter: ``squeal`` (``count``, ``p``, ``lo``, ``hi``:
    Wilson 95 %), ``families``, ``nodal_diameters``, ``bands``, ``growth_quantiles``,
    ``influence``, and the mergeable ``tally`` (what ``squeal propensity --shard`` writes).

    >>> import brake_squeal as bs
    >>> p = bs.propensity(bs.open("calibrated"), vary={"mu": bs.uniform(0.3, 0.4)}, samples=8, seed=1)
    >>> p.probability
    1.0
    """

    def __init__(self, doc: Dict[str, Any]):
        super().__init__(doc)
        self.samples: int = doc["samples"]
        self.squeal: Dict[str, Any] = doc["squeal"]
        self.probability: float = doc["squeal"]["p"]
        self.tally: Dict[str, Any] = doc["tally"]

    def __repr__(self) -> str:
        e = self.squeal
        return f"<Propensity: p = {e['p']:.3f} [{e['lo']:.3f}, {e['hi']:.3f}] of {self.samples} samples>"
