"""Type stub of brake_squeal (the public API; tests/test_stub.py holds it to the module)."""

import os
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

Value = Union[float, int, str]
Progress = Union[None, bool, Callable[[int, int], Any]]

class SpecError(ValueError):
    """Bad input; ``problems`` lists each as ``{"path": ..., "message": ...}``."""

    problems: List[Dict[str, str]]

class SolveError(RuntimeError):
    """An eigen-solution that cannot be trusted."""

class Coefficient:
    name: str
    value: float
    unit: Optional[str]
    rule: str
    is_param: bool
    def __init__(self, name: str, value: float, unit: Optional[str], rule: str, is_param: bool) -> None: ...

class Coefficients(Sequence[Coefficient]):
    def __len__(self) -> int: ...
    @overload
    def __getitem__(self, key: int) -> Coefficient: ...
    @overload
    def __getitem__(self, key: str) -> Coefficient: ...
    @overload
    def __getitem__(self, key: slice) -> List[Coefficient]: ...
    def names(self) -> List[str]: ...

class Modes:
    index: npt.NDArray[np.int64]
    s: npt.NDArray[np.complex128]
    frequency_hz: npt.NDArray[np.float64]
    growth_rate: npt.NDArray[np.float64]
    damping_ratio: npt.NDArray[np.float64]
    unstable: npt.NDArray[np.bool_]
    nodal_diameters: np.ma.MaskedArray
    direction: np.ma.MaskedArray
    wave: npt.NDArray[np.object_]
    disc_share: np.ma.MaskedArray
    residual: npt.NDArray[np.float64]
    error_bound: npt.NDArray[np.float64]
    mode_class: npt.NDArray[np.object_]
    vectors: Optional[npt.NDArray[np.complex128]]
    def __len__(self) -> int: ...
    def to_records(self) -> List[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_pandas(self) -> Any: ...

class Sweep:
    model: str
    coefficient: str
    values: npt.NDArray[np.float64]
    on_grid: npt.NDArray[np.bool_]
    s: npt.NDArray[np.complex128]
    frequency_hz: npt.NDArray[np.float64]
    growth_rate: npt.NDArray[np.float64]
    unstable: npt.NDArray[np.bool_]
    nodal_diameters: np.ma.MaskedArray
    onsets: List[List[float]]
    restabilizations: List[List[float]]
    coalescences: List[Dict[str, Any]]
    unresolved: npt.NDArray[np.float64]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...

class Onsets:
    onsets: List[Dict[str, Any]]
    unstable_at_start: List[Dict[str, Any]]
    values: npt.NDArray[np.float64]
    frequency_hz: npt.NDArray[np.float64]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...

class StabilityMap:
    x: str
    y: str
    x_values: npt.NDArray[np.float64]
    y_values: npt.NDArray[np.float64]
    max_growth: npt.NDArray[np.float64]
    frequency_hz: npt.NDArray[np.float64]
    unstable: npt.NDArray[np.int64]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...

class Sensitivity:
    modes: List[Dict[str, Any]]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...

class Propensity:
    samples: int
    squeal: Dict[str, Any]
    probability: float
    tally: Dict[str, Any]
    def to_dict(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...

class Distribution:
    kind: str
    args: Tuple[float, ...]
    truncate: Optional[Tuple[float, float]]
    def __init__(self, kind: str, args: Tuple[float, ...], truncate: Optional[Tuple[float, float]] = None) -> None: ...
    @property
    def text(self) -> str: ...

class Brake:
    @staticmethod
    def from_toml_str(text: str, label: str = "<string>") -> Brake: ...
    @staticmethod
    def from_matrices(
        mass: Any,
        stiffness: Any,
        damping: Any = None,
        parts: Optional[Mapping[str, Tuple[float, Any]]] = None,
        damping_parts: Optional[Mapping[str, Any]] = None,
        name: str = "matrices",
    ) -> Brake: ...
    @property
    def name(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def ndof(self) -> int: ...
    @property
    def is_matrix_model(self) -> bool: ...
    @property
    def dof_labels(self) -> List[str]: ...
    @property
    def coefficients(self) -> Coefficients: ...
    def copy(self) -> Brake: ...
    def get(self, name: str) -> float: ...
    def set(self, values: Optional[Mapping[str, Value]] = None, **kwargs: Value) -> Brake: ...
    def matrices(self, sparse: Optional[bool] = None) -> Dict[str, Any]: ...
    def modes(self, vectors: bool = False) -> Modes: ...
    def sweep(
        self, name: str, start: float, stop: float, steps: int = 701, waves: bool = True, progress: Progress = None
    ) -> Sweep: ...
    def onset(self, name: str, start: float, stop: float, steps: int = 71, progress: Progress = None) -> Onsets: ...
    def map(
        self,
        x: str,
        x_values: Union[Sequence[float], npt.NDArray[np.float64]],
        y: str,
        y_values: Union[Sequence[float], npt.NDArray[np.float64]],
        progress: Progress = None,
    ) -> StabilityMap: ...
    def sensitivity(self, mode_hz: Optional[float] = None) -> Sensitivity: ...

def open(
    name: Optional[str] = None,
    *,
    spec: Optional[Union[str, os.PathLike[str]]] = None,
    matrices: Optional[Union[str, os.PathLike[str]]] = None,
) -> Brake: ...
def uniform(lo: float, hi: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution: ...
def normal(mean: float, sd: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution: ...
def lognormal(median: float, sd_log: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution: ...
def triangular(lo: float, mode: float, hi: float, truncate: Optional[Tuple[float, float]] = None) -> Distribution: ...
def propensity(
    brake: Brake,
    vary: Mapping[str, Union[Distribution, str]],
    samples: int = 1000,
    seed: int = 1,
    method: str = "monte-carlo",
    shard: Optional[Tuple[int, int]] = None,
    sobol_samples: Optional[int] = None,
    min_growth: Optional[float] = None,
    progress: Progress = None,
) -> Propensity: ...
