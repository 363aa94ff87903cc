"""The simulator's compiler: Numba, with its on-disk cache, and a hypot that matches Python's.

Every per-step computation of the simulator (behaviour, contacts, the rolling ball)
is written once, as a plain Python function over the world's small arrays
(:mod:`gsscli.sim.state`), and compiled by :func:`njit` to machine code: the first
use after an install compiles it (tens of seconds, once) and stores it in Numba's
on-disk cache; later processes load it (a fraction of a second).

The cache lives in ``$NUMBA_CACHE_DIR`` (default ``~/.cache/gsscli/numba``), in a
folder named by a hash of the compiled modules' sources (:mod:`gsscli.sim.jitcache`).
Numba itself checks only the time stamp of the file a cached function is defined in,
not of the files of the functions it calls (``behaviour._step_robots`` calls
``dynamics._drive``), so without the hash an edit to ``dynamics.py`` could leave a
stale compiled behaviour in use; with it, any edit gives a fresh cache. Every module
that defines a compiled function must be in ``jitcache.COMPILED_SOURCES`` (a test
checks); ``gss cache clean`` removes the folders of other versions.
``NUMBA_DISABLE_JIT=1`` runs the same functions as plain Python (slow; for
debugging). Only the simulator imports this module: ``gss decide`` and the scorer
never load Numba.

Bit for bit the same as Python: the compiled code uses the same C library for
``atan2``, ``sin``, ``cos``, ``sqrt`` and the same floor-modulo; only ``math.hypot``
differs (CPython computes it its own, correctly rounded way, glibc's ``hypot`` is
within an ulp), so the compiled code calls :func:`hypot`, a transcription of
CPython's algorithm (``Modules/mathmodule.c``, ``vector_norm``, 3.11) — tested
equal to ``math.hypot`` on millions of values (tests/sim/test_sim_jit.py).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any, TypeVar

# The C library's functions, never Intel's SVML (other bits): before Numba is imported.
os.environ.setdefault("NUMBA_DISABLE_INTEL_SVML", "1")

import numba

from gsscli.sim.jitcache import cache_dir

numba.config.CACHE_DIR = str(cache_dir())  # type: ignore[attr-defined]

F = TypeVar("F", bound=Callable[..., Any])

_T27 = 134217729.0  # 2**27 + 1: Veltkamp's splitting constant


def njit(fn: F) -> F:
    """Compile ``fn`` with Numba (no Python objects, cached on disk)."""
    out: F = numba.njit(cache=True, nogil=True)(fn)  # type: ignore[assignment]
    return out


@njit
def _split_square(x: float, csum: float, frac1: float, frac2: float,
                  frac3: float) -> tuple[float, float, float, float]:
    """Add x² to the compensated sum (csum; frac1..3), exactly as CPython does."""
    t = x * _T27
    hi = t - (t - x)  # lossless splitting
    lo = x - hi
    sq = hi * hi  # lossless squaring
    old = csum
    csum += sq
    frac1 += (old - csum) + sq  # lossless addition
    sq = 2.0 * hi * lo
    old = csum
    csum += sq
    frac2 += (old - csum) + sq
    frac3 += lo * lo  # lossy squaring
    return csum, frac1, frac2, frac3


@njit
def hypot(a: float, b: float) -> float:
    """√(a² + b²), bit-identical to CPython 3.11's ``math.hypot(a, b)``."""
    a, b = abs(a), abs(b)
    mx = 0.0  # as CPython: NaN never becomes the maximum, so hypot(inf, nan) is inf
    if a > mx:
        mx = a
    if b > mx:
        mx = b
    if math.isinf(mx):
        return mx
    if math.isnan(a) or math.isnan(b):
        return math.nan
    if mx == 0.0:
        return mx
    max_e = math.frexp(mx)[1]
    if max_e < -1023:  # subnormal: CPython rescales; never reached for field sizes
        return math.sqrt(a * a + b * b)
    scale = math.ldexp(1.0, -max_e)  # lossless scaling into [0.5, 1)
    csum, frac1, frac2, frac3 = _split_square(a * scale, 1.0, 0.0, 0.0, 0.0)
    csum, frac1, frac2, frac3 = _split_square(b * scale, csum, frac1, frac2, frac3)
    h = math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    # Differential correction: subtract h² exactly, then one Newton step.
    t = h * _T27
    hi = t - (t - h)
    lo = h - hi
    x = -hi * hi
    old = csum
    csum += x
    frac1 += (old - csum) + x
    x = -2.0 * hi * lo
    old = csum
    csum += x
    frac2 += (old - csum) + x
    x = -lo * lo
    old = csum
    csum += x
    frac3 += (old - csum) + x
    x = csum - 1.0 + (frac1 + frac2 + frac3)
    return (h + x / (2.0 * h)) / scale
