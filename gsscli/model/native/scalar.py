"""The kernels' scalar arithmetic: NaN-propagating min and max, the angle wrap, the arc tangent.

Helpers of the kernels of :mod:`gsscli.model.native` (the scorer, the kick choice, the
obstacle search, mc-priority), each compiled into them by Numba; plain IEEE arithmetic,
no fused multiply-add (nothing is compiled with fast-math), so the same bits at every
CPU level and vector width. :func:`_atan2` is the scorer's own arc tangent (eqs. 8, 11,
12; :mod:`gsscli.model.native.scorer_kernel`, "The arc tangent is our own").
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["_atan2", "_inline", "_jit", "_max", "_max_v", "_min", "_min_v", "_wrap"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_INV_TWO_PI = 1.0 / _TWO_PI

# The kernels' decorators (every kernel module takes them from here): numpy's error
# model, x / 0 is ±inf or NaN, as in the numpy code, not ZeroDivisionError.
_jit = numba.njit(cache=False, error_model="numpy")
_inline = numba.njit(cache=False, error_model="numpy", inline="always")


@_jit
def _min(a: float, b: float) -> float:
    """``np.minimum(a, b)``: the smaller, NaN if ``a`` or ``b`` is NaN."""
    return a if (a <= b or a != a) else b


@_jit
def _max(a: float, b: float) -> float:
    """``np.maximum(a, b)``: the larger, NaN if ``a`` or ``b`` is NaN."""
    return a if (a >= b or a != a) else b


#: The same two, inlined in Numba's IR: the scorer's loops over positions must have no
#: call left in them to run on vectors (the other kernels call them per point).
_min_v = _inline(_min.py_func)
_max_v = _inline(_max.py_func)


@_inline
def _wrap(a: float) -> float:
    """Map an angle into (−π, π], as :func:`gsscli.model.geometry.wrap_into`.

    ``np.floor``, a float, not ``math.floor``: Numba's ``math.floor`` returns an integer,
    and the round trip float → int64 → float (the same value for every finite angle
    the model meets) was taken one lane at a time, a fifth of the scorer's angle pass.
    """
    return a + np.floor((_PI - a) * _INV_TWO_PI) * _TWO_PI


# Cephes' atan (S. L. Moshier, ``atan.c``): its rational approximation
# t + t·z·P(z)/Q(z), z = t², for |t| ≤ 0.66, after reducing t ∈ (tan π/8, 1] to
# (t − 1)/(t + 1) with π/4 added back.
_P0, _P1, _P2, _P3, _P4 = (-8.750608600031904122785e-1, -1.615753718733365076637e1,
                           -7.500855792314704667340e1, -1.228866684490136173410e2,
                           -6.485021904942025371773e1)
_Q0, _Q1, _Q2, _Q3, _Q4 = (2.485846490142306297962e1, 1.650270098316988542046e2,
                           4.328810604912902668951e2, 4.853903996359136964868e2,
                           1.945506571482613964425e2)
_TAN_PI_8 = 0.41421356237309503
_PI_2 = 0.5 * math.pi
_PI_4 = 0.25 * math.pi


@_inline
def _atan2(y: float, x: float) -> float:
    """atan2(y, x) in [−π, π], with no branch (selects only), so that loops vectorise.

    The first octant's arc tangent t = min/max of |x|, |y|, then the octant's
    symmetries: π/2 − r if |y| > |x|, π − r for x < 0 (−0 too), the sign of y
    (−0 too). atan2(±0, ±0) is 0 or ±π as in C; a NaN gives NaN; an infinite
    argument gives NaN (positions are finite).
    """
    ax = abs(x)
    ay = abs(y)
    steep = ay > ax
    big = ay if steep else ax
    small = ax if steep else ay
    t = small / big
    reduced = t > _TAN_PI_8
    u = (t - 1.0) / (t + 1.0) if reduced else t
    z = u * u
    p = (((_P0 * z + _P1) * z + _P2) * z + _P3) * z + _P4
    q = ((((z + _Q0) * z + _Q1) * z + _Q2) * z + _Q3) * z + _Q4
    r = u + u * (z * p / q)
    r = r + (_PI_4 if reduced else 0.0)
    r = _PI_2 - r if steep else r
    west = math.copysign(1.0, x) < 0.0
    r = _PI - r if west else r
    r = (_PI if west else 0.0) if big == 0.0 else r
    r = r + (x - x) + (y - y)  # a NaN argument gives NaN (finite ones add +0)
    return math.copysign(r, y)
