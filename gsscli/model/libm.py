"""arctan2, cos, sin and arcsin with the same bits on every machine, for arrays of any shape.

Drop-in for the numpy functions of those names where a decision depends on the
result: numpy's own SIMD versions, used on CPUs with AVX-512, differ from the C
library's in the last bit, and so would a match played from the same seed
(docs/performance.md, "The same bits on every machine"). These broadcast their
arguments like numpy and return a new float64 array (or write into ``out``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels

__all__ = ["arcsin", "arctan2", "cos", "sin"]


def _apply(name: str, args: tuple[ArrayLike, ...], out: FloatArray | None) -> FloatArray:
    """Run kernel ``name`` over ``args`` broadcast together, into ``out`` or a new array."""
    arrays = [np.asarray(a, dtype=np.float64) for a in args]
    shape = arrays[0].shape
    if not all(a.shape == shape and a.flags.c_contiguous for a in arrays):
        arrays = [np.ascontiguousarray(a) for a in np.broadcast_arrays(*arrays)]
    res = np.empty(arrays[0].shape) if out is None or not out.flags.c_contiguous else out
    getattr(kernels(), name)(*(a.reshape(-1) for a in arrays), res.reshape(-1))
    if out is not None and res is not out:
        out[...] = res
        return out
    return res


def arctan2(y: ArrayLike, x: ArrayLike, out: FloatArray | None = None) -> FloatArray:
    """``np.arctan2(y, x)``, by the C library's atan2."""
    return _apply("atan2_rows", (y, x), out)


def cos(x: ArrayLike, out: FloatArray | None = None) -> FloatArray:
    """``np.cos(x)``, by the C library's cos."""
    return _apply("cos_rows", (x,), out)


def sin(x: ArrayLike, out: FloatArray | None = None) -> FloatArray:
    """``np.sin(x)``, by the C library's sin."""
    return _apply("sin_rows", (x,), out)


def arcsin(x: ArrayLike, out: FloatArray | None = None) -> FloatArray:
    """``np.arcsin(x)``, by the C library's asin (NaN outside [−1, 1])."""
    return _apply("asin_rows", (x,), out)
