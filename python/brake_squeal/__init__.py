"""brake-squeal from Python: open a disc brake, set its coefficients, solve its complex modes
and run its studies, with NumPy arrays.

>>> import brake_squeal as bs
>>> brake = bs.open("calibrated").set(mu=0.4, k_l="1.2e10 N/m^2")
>>> modes = brake.modes()
>>> bool(modes.unstable.any())
True

Every bad input (a spec, a coefficient name, a value, a study's argument) raises
:class:`SpecError`, a ``ValueError`` whose ``.problems`` lists each problem with its field
path. Solves and studies release the GIL; studies stop on Ctrl-C with ``KeyboardInterrupt``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _brake_squeal as _core
from ._checks import Progress
from ._checks import count as _count
from ._checks import number as _number
from ._checks import progress as _progress
from ._checks import spec_error as _core_spec_error
from ._checks import values as _values
from ._propensity import Distribution, lognormal, normal, propensity, triangular, uniform
from ._results import Modes, Onsets, Propensity, Sensitivity, StabilityMap, Sweep

SpecError = _core.SpecError
SolveError = _core.SolveError

__all__ = [
    "Brake",
    "Coefficient",
    "Distribution",
    "Modes",
    "Onsets",
    "Propensity",
    "Sensitivity",
    "SolveError",
    "SpecError",
    "StabilityMap",
    "Sweep",
    "lognormal",
    "normal",
    "open",
    "propensity",
    "triangular",
    "uniform",
]

Value = Union[float, int, str]


@dataclass(frozen=True)
class Coefficient:
    """A runtime coefficient: its name (a parameter or a field path), current value, SI unit
    (``-`` when dimensionless, None when unknown), the rule its values obey, and whether it is
    a named parameter.

    >>> import brake_squeal as bs
    >>> mu = bs.open("calibrated").coefficients["mu"]
    >>> (mu.name, mu.unit)
    ('mu', '-')
    """

    name: str
    value: float
    unit: Optional[str]
    rule: str
    is_param: bool


class Coefficients(Sequence[Coefficient]):
    """Every coefficient of a brake, in the library's order; index by position or by name.

    >>> import brake_squeal as bs
    >>> cs = bs.open("calibrated").coefficients
    >>> cs["k_l"].unit
    'N/m^2'
    """

    def __init__(self, items: List[Coefficient]):
        self._items = items
        self._by_name = {c.name: c for c in items}

    def __len__(self) -> int:
        return len(self._items)

    def __getitem__(self, key):  # type: ignore[override]
        if isinstance(key, str):
            try:
                return self._by_name[key]
            except KeyError:
                raise KeyError(f"unknown coefficient `{key}`") from None
        return self._items[key]

    def names(self) -> List[str]:
        """Every name, in order."""
        return [c.name for c in self._items]

    def __repr__(self) -> str:
        return f"<Coefficients: {', '.join(c.name for c in self._items if c.is_param)} and more>"


class Brake:
    """An opened brake: a beam model from a spec, or a model given as matrices.

    Open one with :func:`open`, :meth:`from_toml_str` or :meth:`from_matrices`.

    >>> import brake_squeal as bs
    >>> brake = bs.open("calibrated")
    >>> brake.ndof
    66
    """

    def __init__(self, inner: "_core.Brake"):
        self._inner = inner

    # -- opening ------------------------------------------------------------------------------

    @staticmethod
    def from_toml_str(text: str, label: str = "<string>") -> "Brake":
        """A brake from the text of a TOML spec (unit strings and ``base`` as in a file; a
        ``base`` is relative to the current directory).

        >>> import brake_squeal as bs, pathlib
        >>> text = pathlib.Path("examples/heavy_vehicle.toml").read_text()  # doctest: +SKIP
        >>> bs.Brake.from_toml_str(text).name  # doctest: +SKIP
        'heavy_vehicle'
        """
        if not isinstance(text, str):
            raise _core_spec_error("text", f"expected TOML text (str), got {type(text).__name__}")
        return Brake(_core.Brake.spec_text(text, label))

    @staticmethod
    def from_matrices(
        mass: Any,
        stiffness: Any,
        damping: Any = None,
        parts: Optional[Mapping[str, Tuple[float, Any]]] = None,
        damping_parts: Optional[Mapping[str, Any]] = None,
        name: str = "matrices",
    ) -> "Brake":
        """A brake from matrices in memory (NumPy arrays or SciPy sparse matrices):
        ``s^2 M + s C + K = 0`` with ``K = K0 + sum p_i K_i`` and ``C = C0 + sum p_i C_i``.
        ``parts`` maps each coefficient to ``(value, K_i)`` (``K_i`` may be None when the part
        enters only the damping); ``damping_parts`` maps a coefficient to its ``C_i``.

        >>> import numpy as np, brake_squeal as bs
        >>> M = np.eye(2); K = np.array([[1.0, 0.3], [0.3, 1.5]])
        >>> Kmu = np.array([[0.0, -1.0], [0.0, 0.0]])
        >>> b = bs.Brake.from_matrices(M, K, parts={"mu": (0.6, Kmu)})
        >>> bool(b.modes().unstable.any())
        True
        """
        dense = _dense_matrix
        damping_parts = dict(damping_parts or {})
        items = []
        for coefficient, spec in (parts or {}).items():
            value, k = spec
            c = damping_parts.pop(coefficient, None)
            items.append(
                (
                    coefficient,
                    _number(f"parts.{coefficient}.value", value),
                    None if k is None else dense(f"parts.{coefficient}.stiffness", k),
                    None if c is None else dense(f"parts.{coefficient}.damping", c),
                )
            )
        for coefficient, c in damping_parts.items():
            items.append((coefficient, 0.0, None, dense(f"parts.{coefficient}.damping", c)))
        return Brake(
            _core.Brake.from_arrays(
                name,
                dense("mass", mass),
                dense("stiffness", stiffness),
                None if damping is None else dense("damping", damping),
                items,
            )
        )

    # -- what it is ---------------------------------------------------------------------------

    @property
    def name(self) -> str:
        """The model's name."""
        return self._inner.name

    @property
    def title(self) -> str:
        """``name (source)``, the title of every report."""
        return self._inner.title

    @property
    def source(self) -> str:
        """``calibrated``, ``appendix-b``, a spec file's or a manifest's path, or ``arrays``."""
        return self._inner.source

    @property
    def ndof(self) -> int:
        """Number of degrees of freedom (= number of modes)."""
        return self._inner.ndof

    @property
    def is_matrix_model(self) -> bool:
        """Whether the brake is given as matrices (no spec)."""
        return self._inner.is_matrix_model

    @property
    def dof_labels(self) -> List[str]:
        """``body: function`` of every dof, in matrix order."""
        return self._inner.dof_labels()

    @property
    def coefficients(self) -> Coefficients:
        """Every runtime coefficient with its value, SI unit and rule.

        >>> import brake_squeal as bs
        >>> bs.open("calibrated").coefficients["mu"].value
        0.35
        """
        return Coefficients([Coefficient(**c) for c in self._inner.coefficients()])

    def __repr__(self) -> str:
        return f"<Brake {self.title}: {self.ndof} dofs>"

    def copy(self) -> "Brake":
        """An independent copy (``set`` on one leaves the other as it is).

        >>> import brake_squeal as bs
        >>> a = bs.open("calibrated"); b = a.copy().set(mu=0.5)
        >>> (a.get("mu"), b.get("mu"))
        (0.35, 0.5)
        """
        return Brake(self._inner.copy())

    # -- coefficients -------------------------------------------------------------------------

    def get(self, name: str) -> float:
        """The current value of coefficient ``name`` (SI).

        >>> import brake_squeal as bs
        >>> bs.open("calibrated").get("mu")
        0.35
        """
        return self._inner.get(name)

    def set(self, values: Optional[Mapping[str, Value]] = None, **kwargs: Value) -> "Brake":
        """Sets coefficients by name, as numbers in SI or as quantities with a unit as in TOML
        (``"1.2e10 N/m^2"``, ``"250 mm"``). Field paths go in the mapping
        (``{"bodies.housing.mass": "3 kg"}``). Every value is checked first; when one is
        refused none is set. Returns the brake.

        >>> import brake_squeal as bs
        >>> b = bs.open("calibrated").set(mu=0.4, k_l="1.2e10 N/m^2")
        >>> b.get("k_l")
        12000000000.0
        """
        items: Dict[str, Any] = {}
        if values is not None:
            if not isinstance(values, Mapping):
                raise _core_spec_error("values", f"expected a mapping, got {type(values).__name__}")
            items.update(values)
        items.update(kwargs)
        for name in items:
            if not isinstance(name, str):
                raise _core_spec_error(str(name), "a coefficient name is a string")
        self._inner.set(list(items.items()))
        return self

    # -- matrices and modes -------------------------------------------------------------------

    def matrices(self, sparse: Optional[bool] = None) -> Dict[str, Any]:
        """The model's matrices by name: ``mass``, ``stiffness`` (total), ``damping`` and
        ``stiffness_imag`` (None without damping), and the parts (``k0``, ``kff``, ``kld`` of a
        beam model; ``k0`` and ``c0`` of a matrix model). Dense NumPy arrays for beam
        models; ``scipy.sparse`` CSR matrices for matrix models (``sparse=False`` for dense;
        SciPy is needed otherwise).

        >>> import brake_squeal as bs
        >>> m = bs.open("calibrated").matrices()
        >>> m["mass"].shape
        (66, 66)
        """
        raw = self._inner.matrices()
        if sparse is None:
            sparse = self.is_matrix_model
        if not sparse:
            return raw
        try:
            import scipy.sparse as sp
        except ImportError as e:
            raise ImportError(
                "brake.matrices() of a brake given as matrices returns scipy.sparse matrices: "
                "pip install scipy, or call brake.matrices(sparse=False) for dense arrays"
            ) from e

        def conv(x: Any) -> Any:
            if isinstance(x, np.ndarray):
                return sp.csr_array(x)
            if isinstance(x, list):
                return [{k: conv(v) for k, v in p.items()} for p in x]
            return x

        return {k: conv(v) for k, v in raw.items()}

    def modes(self, vectors: bool = False) -> Modes:
        """Every complex mode, by increasing frequency, as NumPy arrays (the GIL is released
        during the solve). The records equal ``squeal analyze --json``'s ``modes``.

        >>> import brake_squeal as bs
        >>> m = bs.open("calibrated").modes(vectors=True)
        >>> m.vectors.shape
        (66, 66)
        """
        text, shapes = self._inner.modes_json(bool(vectors))
        return Modes(json.loads(text), shapes)

    # -- studies ------------------------------------------------------------------------------

    def sweep(
        self,
        name: str,
        start: float,
        stop: float,
        steps: int = 701,
        waves: bool = True,
        progress: Progress = None,
    ) -> Sweep:
        """Sweeps coefficient ``name`` over ``steps`` values from ``start`` to ``stop`` with
        mode tracking (root locus): the document of ``squeal sweep --json`` as arrays.
        ``waves=False`` skips the disc wave at every value (faster; nodal diameters are then
        known only where events are reported).

        >>> import brake_squeal as bs
        >>> sw = bs.open("calibrated").sweep("mu", 0.0, 0.7, steps=36)
        >>> sw.growth_rate.shape
        (66, 36)
        """
        doc = _core.sweep_json(
            self._inner,
            name,
            _number("start", start),
            _number("stop", stop),
            _count("steps", steps),
            bool(waves),
            _progress(progress, f"sweeping {name}"),
        )
        return Sweep(json.loads(doc))

    def onset(
        self, name: str, start: float, stop: float, steps: int = 71, progress: Progress = None
    ) -> Onsets:
        """The onsets of instability of coefficient ``name`` between ``start`` and ``stop``,
        each refined to 1e-9 relative (``squeal onset --json``).

        >>> import brake_squeal as bs
        >>> o = bs.open("calibrated").onset("mu", 0.0, 0.7)
        >>> 6 in [x.get("nodal_diameters") for x in o.onsets]
        True
        """
        doc = _core.onset_json(
            self._inner,
            name,
            _number("start", start),
            _number("stop", stop),
            _count("steps", steps),
            _progress(progress, f"onsets of {name}"),
        )
        return Onsets(json.loads(doc))

    def map(
        self,
        x: str,
        x_values: Union[Sequence[float], np.ndarray],
        y: str,
        y_values: Union[Sequence[float], np.ndarray],
        progress: Progress = None,
    ) -> StabilityMap:
        """The largest growth rate on the grid ``x_values x y_values`` (``squeal map --json``).

        >>> import numpy as np, brake_squeal as bs
        >>> m = bs.open("calibrated").map("mu", np.linspace(0, 0.7, 3), "k_l", [1e10, 1.2e10])
        >>> m.unstable.shape
        (3, 2)
        """
        doc = _core.map_json(
            self._inner,
            x,
            _values("x_values", x_values),
            y,
            _values("y_values", y_values),
            _progress(progress, "stability map"),
        )
        return StabilityMap(json.loads(doc))

    def sensitivity(self, mode_hz: Optional[float] = None) -> Sensitivity:
        """``p ds/dp`` of every unstable mode (or the mode nearest ``mode_hz``) to every
        coefficient, ranked (``squeal sensitivity --json``).

        >>> import brake_squeal as bs
        >>> s = bs.open("calibrated").sensitivity()
        >>> round(s.modes[0]["frequency_hz"])
        4826
        """
        hz = None if mode_hz is None else _number("mode_hz", mode_hz)
        return Sensitivity(json.loads(_core.sensitivity_json(self._inner, hz)))


def _dense_matrix(path: str, m: Any) -> np.ndarray:
    """A float64 C-ordered square array from a NumPy array or a SciPy sparse matrix."""
    if hasattr(m, "toarray") and not isinstance(m, np.ndarray):
        m = m.toarray()
    try:
        a = np.ascontiguousarray(m, dtype=np.float64)
    except (TypeError, ValueError):
        raise _core_spec_error(path, f"expected a real matrix, got {type(m).__name__}")
    if a.ndim != 2:
        raise _core_spec_error(path, f"expected a 2-D matrix, got shape {a.shape}")
    return a


def open(  # noqa: A001 (the package's entry point mirrors the CLI's --brake/--spec/--matrices)
    name: Optional[str] = None,
    *,
    spec: Optional[Union[str, "os.PathLike[str]"]] = None,
    matrices: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Brake:
    """Opens a brake: a built-in one by name (``calibrated``, the default, or
    ``appendix-b``), a TOML spec file (``spec=``) or a TOML manifest of Matrix Market files
    (``matrices=``). Give one of the three.

    >>> import brake_squeal as bs
    >>> bs.open("calibrated").title
    'HeavyVehicleAirDisc (calibrated)'
    >>> bs.open(matrices="examples/minimal_2dof/model.toml").ndof  # doctest: +SKIP
    2
    """
    given = [x is not None for x in (name, spec, matrices)]
    if sum(given) > 1:
        raise _core_spec_error("open", "give one of a built-in name, spec= or matrices=")
    if spec is not None:
        return Brake(_core.Brake.spec_file(os.fspath(spec)))
    if matrices is not None:
        return Brake(_core.Brake.matrices_file(os.fspath(matrices)))
    if name is not None and not isinstance(name, str):
        raise _core_spec_error("name", f"expected a built-in brake's name, got {type(name).__name__}")
    return Brake(_core.Brake.builtin(name or "calibrated"))


