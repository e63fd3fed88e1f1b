"""Propensity studies: the scatter of each coefficient (:class:`Distribution`) and the run."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Dict, Mapping, Optional, Tuple, Union

from . import _brake_squeal as _core
from ._checks import Progress
from ._checks import count as _count
from ._checks import number as _number
from ._checks import progress as _progress
from ._checks import spec_error as _core_spec_error
from ._results import Propensity


@dataclass(frozen=True)
class Distribution:
    """The scatter of one coefficient in a propensity study, as ``--vary`` writes it
    (``uniform(0.1,0.5)``); ``truncate=(lo, hi)`` cuts it.

    >>> import brake_squeal as bs
    >>> bs.uniform(0.1, 0.5).text
    'uniform(0.1,0.5)'
    """

    kind: str
    args: Tuple[float, ...]
    truncate: Optional[Tuple[float, float]] = None

    @property
    def text(self) -> str:
        """The declaration as ``squeal propensity --vary NAME=...`` takes it."""
        body = f"{self.kind}({','.join(repr(float(a)) for a in self.args)})"
        if self.truncate is not None:
            lo, hi = self.truncate
            body += f"[{float(lo)!r},{float(hi)!r}]"
        return body


def uniform(lo: float, hi: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution:
    """Uniform on ``[lo, hi]``.

    >>> import brake_squeal as bs
    >>> bs.uniform(0.3, 0.4).kind
    'uniform'
    """
    return Distribution("uniform", (lo, hi), truncate)


def normal(mean: float, sd: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution:
    """Normal with ``mean`` and standard deviation ``sd``.

    >>> import brake_squeal as bs
    >>> bs.normal(1.215e10, 1e9, truncate=(1e10, 1.4e10)).text
    'normal(12150000000.0,1000000000.0)[10000000000.0,14000000000.0]'
    """
    return Distribution("normal", (mean, sd), truncate)


def lognormal(
    median: float, sd_log: float, truncate: Optional[Tuple[float, float]] = None
) -> Distribution:
    """Log-normal: ``ln x`` is normal with mean ``ln median`` and standard deviation ``sd_log``.

    >>> import brake_squeal as bs
    >>> bs.lognormal(0.35, 0.1).kind
    'lognormal'
    """
    return Distribution("lognormal", (median, sd_log), truncate)


def triangular(
    lo: float, mode: float, hi: float, truncate: Optional[Tuple[float, float]] = None
) -> Distribution:
    """Triangular on ``[lo, hi]`` with its peak at ``mode``.

    >>> import brake_squeal as bs
    >>> bs.triangular(0.2, 0.35, 0.5).args
    (0.2, 0.35, 0.5)
    """
    return Distribution("triangular", (lo, mode, hi), truncate)


def propensity(
    brake: Any,
    vary: Mapping[str, Union[Distribution, str]],
    samples: int = 1000,
    seed: int = 1,
    method: str = "monte-carlo",
    shard: Optional[Tuple[int, int]] = None,
    sobol_samples: Optional[int] = None,
    min_growth: Optional[float] = None,
    progress: Progress = None,
) -> Propensity:
    """The probability of squeal when the coefficients in ``vary`` scatter
    (``squeal propensity --json``): ``samples`` draws by ``method`` (``monte-carlo``,
    ``latin-hypercube`` or ``sobol``) from ``seed``; ``shard=(k, n)`` runs slice ``k`` of ``n``
    of the same run (its ``tally`` merges exactly). Results do not depend on the thread count.

    >>> import brake_squeal as bs
    >>> p = bs.propensity(bs.open("calibrated"), vary={"mu": bs.uniform(0.1, 0.5)}, samples=32, seed=7)
    >>> 0.0 <= p.probability <= 1.0
    True
    """
    if not hasattr(brake, "_inner") or not isinstance(brake._inner, _core.Brake):
        raise _core_spec_error("brake", f"expected a Brake, got {type(brake).__name__}")
    if not isinstance(vary, Mapping):
        raise _core_spec_error("vary", f"expected a mapping NAME -> distribution, got {type(vary).__name__}")
    decls = []
    for name, dist in vary.items():
        text = dist.text if isinstance(dist, Distribution) else dist
        if not isinstance(text, str):
            raise _core_spec_error(f"vary.{name}", f"expected a distribution, got {type(dist).__name__}")
        decls.append(f"{name}={text}")
    if shard is not None:
        shard = (_count("shard", shard[0]), _count("shard", shard[1]))
    args = {
        "vary": decls,
        "samples": _count("samples", samples),
        "seed": _count("seed", seed),
        "method": str(method),
        "shard": shard,
        "sobol_samples": None if sobol_samples is None else _count("sobol_samples", sobol_samples),
        "min_growth": None if min_growth is None else _number("min_growth", min_growth),
    }
    doc = _core.propensity_json_of(brake._inner, _Args(args), _progress(progress, "propensity"))
    return Propensity(json.loads(doc))


class _Args:
    """Keyword arguments as attributes (the extension reads them with getattr)."""

    def __init__(self, d: Dict[str, Any]):
        self.__dict__.update(d)
