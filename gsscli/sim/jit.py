"""The simulator's compiler: Numba, ahead of time by default, and a hypot that matches Python's.

Every per-step computation of the simulator (behaviour, contacts, the rolling ball)
is written once, as a plain Python function over the world's small arrays
(:mod:`gsscli.sim.state`), and decorated with :func:`njit`. Those that Python calls
(the match loop, the referee, the tests) say so with their argument types,
``@njit(export="i8(f8[:, ::1], …)")``; the others are only called by compiled code.

**Ahead of time** (``GSSCLI_NATIVE`` ``auto``, the default, or ``aot``): the first
import after an install compiles them with ``numba.pycc`` into one ordinary extension
module (:func:`gsscli.sim.jitcache.extension_name`, beside the decision kernels'
in :func:`gsscli.model.native.cache_dir`; in a child process, under a lock, once), and
every later process loads that file in milliseconds: an exported function is then the
extension's, an internal one exists only compiled into its callers (called from
Python, its stand-in raises), and **Numba is not imported**. That saves each process
that plays matches (a tournament's forkserver, ``gss match``) importing Numba and
loading its cache: about 0.6 s of CPU ("Eleventh round" in
``docs/performance.md``). In ``auto`` mode a failed build (no C compiler) falls back
to the just-in-time compiler with one warning; ``aot`` makes it an error.

**Just in time** (``GSSCLI_NATIVE=jit``, and in the build's child process):
:func:`njit` is Numba's, with its on-disk cache in ``$NUMBA_CACHE_DIR`` (default
``~/.cache/gsscli/numba``), in a folder named by a hash of the compiled modules'
sources (:mod:`gsscli.sim.jitcache`). Numba itself checks only the time stamp of the
file a cached function is defined in, not of the files of the functions it calls
(``behaviour._step_robots`` calls ``dynamics._drive``), so without the hash an edit to
``dynamics.py`` could leave a stale compiled behaviour in use; with it, any edit gives
a fresh cache (and a fresh extension). Every module that defines a compiled function
must be in ``jitcache.COMPILED_SOURCES`` (a test checks); ``gss cache clean`` removes
the builds of other versions. ``NUMBA_DISABLE_JIT=1`` runs the same functions as
plain Python (slow; for debugging; it implies the just-in-time mode here). The mode is
chosen once, when this module is first imported. Only the simulator imports it: ``gss decide`` and
the scorer never load it.

Both builds give the same bits (tests/sim/test_sim_aot.py): the same functions, types
and IEEE arithmetic, no fast-math. And the same as Python: the compiled code uses the
same C library for ``atan2``, ``sin``, ``cos``, ``sqrt`` and the same floor-modulo;
only ``math.hypot`` differs (CPython computes it its own, correctly rounded way,
glibc's ``hypot`` is within an ulp), so the compiled code calls :func:`hypot`, a
transcription of CPython's algorithm (``Modules/mathmodule.c``, ``vector_norm``, 3.11)
— tested equal to ``math.hypot`` on millions of values (tests/sim/test_sim_jit.py).
"""

from __future__ import annotations

import functools
import math
import os
import struct
from collections.abc import Callable
from fractions import Fraction
from types import ModuleType
from typing import Any, TypeVar, cast, overload

from gsscli.model import native
from gsscli.sim import jitcache

F = TypeVar("F", bound=Callable[..., Any])

#: Set in the build's child process: compile with Numba (the builder reads :data:`EXPORTED`).
BUILDING = "GSSCLI_SIM_BUILDING"

#: In the just-in-time mode, every exported function: its export name → (dispatcher, signature).
EXPORTED: dict[str, tuple[Any, str]] = {}


def _load() -> ModuleType | None:
    """Return the ahead-of-time extension (built first if missing), or None: compile with Numba."""
    if os.environ.get(BUILDING) == "1" or os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        return None
    return native.ahead_of_time(jitcache.extension_name, "gsscli.sim.build", "the simulator",
                                env={BUILDING: "1"})


#: The extension module, or None when Numba compiles (just in time, or building).
EXTENSION = _load()

if EXTENSION is None:
    # The C library's functions, never Intel's SVML (other bits): before Numba is imported.
    os.environ.setdefault("NUMBA_DISABLE_INTEL_SVML", "1")
    import numba

    numba.config.CACHE_DIR = str(jitcache.cache_dir())  # type: ignore[attr-defined]

if EXTENSION is None and not numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
    from llvmlite import ir
    from numba.core import types
    from numba.extending import intrinsic

    from gsscli.model.native.borrow import borrowed

    @intrinsic
    def _bits_of(typingctx: Any, x: Any) -> Any:
        """Return the IEEE 754 bits of the float64 ``x`` as an int64 (one register move)."""
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return builder.bitcast(args[0], ir.IntType(64))

        return types.int64(types.float64), codegen

    @intrinsic
    def _float_of(typingctx: Any, i: Any) -> Any:
        """Return the float64 whose IEEE 754 bits are the int64 ``i``."""
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return builder.bitcast(args[0], ir.DoubleType())

        return types.float64(types.int64), codegen

    @intrinsic
    def _fma_of(typingctx: Any, a: Any, b: Any, c: Any) -> Any:
        """Return a·b + c rounded once (LLVM's fma: one instruction where the CPU has FMA)."""
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            d = ir.DoubleType()
            fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
            return builder.call(fn, args)

        return types.float64(types.float64, types.float64, types.float64), codegen

    # Typed as what they do in compiled code (an intrinsic takes the typing context first).
    _bits = cast("Callable[[float], int]", _bits_of)
    _from_bits = cast("Callable[[int], float]", _float_of)
    _fma = cast("Callable[[float, float, float], float]", _fma_of)
else:
    def borrowed(arr: Any) -> Any:
        """Return ``arr``: as Python (ahead of time never run), nothing is counted."""
        return arr

    def _bits(x: float) -> int:
        """Return the IEEE 754 bits of ``x`` as an int (Python: NUMBA_DISABLE_JIT)."""
        return int(struct.unpack("<q", struct.pack("<d", x))[0])

    def _from_bits(i: int) -> float:
        """Return the float whose IEEE 754 bits are ``i``."""
        return float(struct.unpack("<d", struct.pack("<q", i))[0])

    def _fma(a: float, b: float, c: float) -> float:
        """Return a·b + c rounded once (Python: exact rationals, then one rounding)."""
        return float(Fraction(a) * Fraction(b) + Fraction(c))


def _compiled_only(f: F) -> F:
    """Return a stand-in for ``f`` that refuses to run it as Python (``py_func``: ``f``)."""
    @functools.wraps(f)
    def refuse(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError(
            f"{f.__module__}.{f.__qualname__} is compiled into the simulator's exported "
            "functions only, and Python called it: give it @njit(export=SIGNATURE)")

    refuse.py_func = f  # type: ignore[attr-defined]
    return refuse  # type: ignore[return-value]


def export_name(fn: Callable[..., Any]) -> str:
    """Return ``fn``'s name in the extension (``stepper_quiet_steps`` for ``_quiet_steps``)."""
    return f"{fn.__module__.rpartition('.')[2]}_{fn.__name__.lstrip('_')}"


@overload
def njit(fn: F, *, export: str | None = None) -> F: ...


@overload
def njit(fn: None = None, *, export: str | None = None) -> Callable[[F], F]: ...


def njit(fn: F | None = None, *, export: str | None = None) -> F | Callable[[F], F]:
    """Compile ``fn`` (no Python objects); ``export``: its Numba signature, if Python calls it.

    Ahead of time, an exported function is the extension's, and any other is compiled
    into its callers only: calling it from Python raises RuntimeError (its Python is
    ``.py_func``, as a dispatcher's); just in time, Numba's dispatcher (cached on disk).
    """
    def decorate(f: F) -> F:
        if EXTENSION is not None:
            out: F = getattr(EXTENSION, export_name(f)) if export else _compiled_only(f)
            return out
        compiled: F = numba.njit(cache=True, nogil=True)(f)  # type: ignore[assignment]
        if export:
            EXPORTED[export_name(f)] = (compiled, export)
        return compiled

    return decorate if fn is None else decorate(fn)


_T27 = 134217729.0  # 2**27 + 1: Veltkamp's splitting constant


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


_NEAR = 2.0 ** -20  # how near a rounding midpoint, in ulps, the fast path leaves to CPython's


@njit
def _rounded_norm(x: float, y: float) -> float:
    """Return √(x² + y²) rounded to nearest, for max(x, y) in [0.5, 1); 0.0: too near to call.

    x² + y² exactly, from FMA's exact products and a two-sum: s + e1 + ep + eq; r =
    √s rounded is within about an ulp of the result, and d = x² + y² − r² (exact but
    for roundings ~2^-103, r² = t + et by FMA, s − t exact by Sterbenz's lemma) tells
    which float is nearest to the root: √(x² + y²) = r + d / 2r + …, so the root is
    r where |d| < r·u, r + u where r·u < d (d < 2.5·r·u always, the margin kept), r − u
    where d < −r·u (u: r's ulp; r = 0.5 or 1, whose ulp below is u/2, is left to
    CPython's). Within 2^-20 ulp of a midpoint (about one root in 10⁶, also the
    ties) it returns 0.0 and :func:`hypot` does CPython's work. Elsewhere this is
    CPython's result too: CPython's corrected root is within ~2^-50 ulp of the exact
    one before its last rounding, which can then differ from this only across a midpoint.
    """
    p = x * x
    q = y * y
    ep = _fma(x, x, -p)  # x² = p + ep, exactly
    eq = _fma(y, y, -q)
    s = p + q
    bp = s - p
    e1 = (p - (s - bp)) + (q - bp)  # p + q = s + e1, exactly (Knuth's two-sum)
    r = math.sqrt(s)
    t = r * r
    et = _fma(r, r, -t)
    d = ((s - t) + e1) + ((ep + eq) - et)
    u = 2.0 ** -53 if r < 1.0 else 2.0 ** -52
    ru = r * u
    lo, hi = ru - ru * _NEAR, ru + ru * _NEAR
    if abs(d) < lo:
        return r
    if hi < d < 2.5 * ru:
        return r + u
    if -2.5 * ru < d < -hi and r != 0.5 and r != 1.0:
        return r - u
    return 0.0


@njit(export="f8(f8, f8)")
def hypot(a: float, b: float) -> float:
    """√(a² + b²), bit-identical to CPython 3.11's ``math.hypot(a, b)``.

    The correctly rounded root where it is not within 2^-20 ulp of a rounding midpoint
    (:func:`_rounded_norm`: no splitting, no division, about half the latency), which
    is CPython's result there; else CPython's algorithm, transcribed below.
    """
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
    # max_e = frexp(mx)[1] and scale = ldexp(1.0, -max_e), lossless scaling into [0.5, 1):
    # from mx's exponent field E (mx = 1.f · 2^(E − 1023), so max_e = E − 1022) for every
    # E whose scale and 1/scale are normal floats, built from their bits — the same values
    # as the C library's frexp and ldexp, without calling them (a third of this function).
    e = (_bits(mx) >> 52) & 0x7FF
    if 1 <= e <= 2044:
        scale = _from_bits((2045 - e) << 52)  # 2^(1022 − E) = 2^(−max_e)
        unscale = _from_bits((e + 1) << 52)  # 2^(E − 1022) = 1/scale, exactly
        h = _rounded_norm(a * scale, b * scale)
        if h > 0.0:
            return h * unscale
    else:  # subnormal, or above 2^1022: never for field sizes
        max_e = math.frexp(mx)[1]
        if max_e < -1023:  # CPython rescales here; this transcription does not
            return math.sqrt(a * a + b * b)
        scale = math.ldexp(1.0, -max_e)
        unscale = 0.0  # divide by scale below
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
    h = h + x / (2.0 * h)
    # h · 2^max_e and h / 2^(−max_e) are the same exact scaling: a multiplication is
    # ~10 cycles shorter than a division.
    return h * unscale if unscale != 0.0 else h / scale
