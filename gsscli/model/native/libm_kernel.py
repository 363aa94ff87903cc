"""The C library's arctan2, cos, sin and arcsin over arrays, compiled.

numpy computes these with the C library on some CPUs and with its own SIMD code
(Intel's SVML) on CPUs with AVX-512, whose results differ in the last bit; these
kernels call the C library everywhere, as the other kernels do, so that a decision
has the same bits on every machine. Wrapped for arrays of any shape by
:mod:`gsscli.model.libm`.

Compiled by :mod:`gsscli.model.native`; only that package imports this module.
"""

from __future__ import annotations

import math

from gsscli.model.geometry import FloatArray

EXPORTS = {
    "atan2_rows": "void(f8[:], f8[:], f8[:])",
    "cos_rows": "void(f8[:], f8[:])",
    "sin_rows": "void(f8[:], f8[:])",
    "asin_rows": "void(f8[:], f8[:])",
}


def atan2_rows(y: FloatArray, x: FloatArray, out: FloatArray) -> None:
    """``out[i] = atan2(y[i], x[i])``."""
    for i in range(out.shape[0]):
        out[i] = math.atan2(y[i], x[i])


def cos_rows(x: FloatArray, out: FloatArray) -> None:
    """``out[i] = cos(x[i])``."""
    for i in range(out.shape[0]):
        out[i] = math.cos(x[i])


def sin_rows(x: FloatArray, out: FloatArray) -> None:
    """``out[i] = sin(x[i])``."""
    for i in range(out.shape[0]):
        out[i] = math.sin(x[i])


def asin_rows(x: FloatArray, out: FloatArray) -> None:
    """``out[i] = asin(x[i])`` (NaN outside [−1, 1])."""
    for i in range(out.shape[0]):
        v = x[i]
        out[i] = math.asin(v) if -1.0 <= v <= 1.0 else math.nan
