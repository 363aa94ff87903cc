"""What the analysis modules share: JSON-able dataclasses and the normal quantile."""

from __future__ import annotations

import math
from dataclasses import asdict
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import special

FloatArray = NDArray[np.float64]

#: Elo points per unit of natural log-strength, :math:`400 / \ln 10`.
ELO_PER_NAT = 400.0 / math.log(10.0)


def _z(confidence: float) -> float:
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    return float(special.ndtri(0.5 + confidence / 2.0))  # scipy.stats.norm.ppf's


def _jsonable(v: Any) -> Any:
    """Plain JSON value: tuples and arrays become lists, NaN and ±inf become ``None``."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, tuple | list):
        return [_jsonable(x) for x in v]
    if isinstance(v, bool | int | str) or v is None:
        return v
    f = float(v)
    return f if math.isfinite(f) else None


class _ToDict:
    """Mixin giving a dataclass a ``to_dict()`` of plain JSON values."""

    def to_dict(self) -> dict[str, Any]:
        # asdict() wants a dataclass instance; every subclass is one.
        return {k: _jsonable(v) for k, v in asdict(self).items()}  # type: ignore[call-overload]
