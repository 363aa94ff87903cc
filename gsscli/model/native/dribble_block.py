"""The kick choice's passes over a block of points at once (eqs. 19–20 on straight axes).

Helpers of :mod:`gsscli.model.native.dribble_kernel` (its own module to keep each file
short): the best kick of each point on its straight axis, and the first contact of the
opponents with each point's straight kick path, for :data:`BLOCK` points at a time, the
points innermost and without branches so that LLVM runs the loops on vectors. The same
operations, in the same order, as the kernel's point-by-point helpers, so the same bits.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gsscli.model.native.dribble_cones import INF
from gsscli.model.native.scalar import _max_v, _min_v, _wrap

__all__ = ["BASE", "BEST", "BLOCK", "CB", "DIST", "FIRST", "N_ROWS", "PX", "PY", "ROT_BEST", "SB",
           "T_BEST", "_any_blocked", "_first_contacts", "_straight_best"]

#: Points per block of :func:`kick_choice`'s passes.
BLOCK = 256
#: Rows of the block buffer (each :data:`BLOCK` long, row q at q·BLOCK): the point,
#: the straight axis (direction from b0, distance, cos, sin), its best kick, that
#: kick's t_d and Δθ, and the opponents' first contact with the straight kick path.
PX, PY, BASE, DIST, CB, SB, BEST, T_BEST, ROT_BEST, FIRST = range(10)
N_ROWS = 10


@numba.njit(cache=False, inline="always")
def _straight_best(n: int, blk: np.ndarray, theta0: float, mu_r: np.ndarray,
                   mu_theta: np.ndarray, v_d: float, omega: float) -> None:
    """Eqs. 19–20 on the straight axes of n points at once: the kick of least t_d.

    What the kernel's ``_straight_axes`` and ``_choose`` give a point none of whose
    kicks is blocked, with the same operations (the first kick on a tie, NaN as
    np.minimum): rows BEST (the kick's index, exact in a float64), T_BEST and ROT_BEST
    (Δθ of that kick) of ``blk``, from its rows BASE and DIST, for points 0 … n−1.
    Loops over the points innermost, without branches and with rows at constant
    distances in one buffer, so that they run on vectors.
    """
    b = BLOCK
    for p in range(n):
        r = _wrap(blk[BASE * b + p] - mu_theta[0] - theta0)
        blk[BEST * b + p] = 0.0
        blk[ROT_BEST * b + p] = r
        blk[T_BEST * b + p] = abs(blk[DIST * b + p] - mu_r[0]) / v_d + abs(r) / omega  # eq. 20
    for k in range(1, len(mu_r)):
        mt, mr, kf = mu_theta[k], mu_r[k], float(k)
        for p in range(n):
            r = _wrap(blk[BASE * b + p] - mt - theta0)
            t = abs(blk[DIST * b + p] - mr) / v_d + abs(r) / omega  # eq. 20
            t_b = blk[T_BEST * b + p]
            take = t < t_b  # eq. 19
            blk[BEST * b + p] = kf if take else blk[BEST * b + p]
            blk[ROT_BEST * b + p] = r if take else blk[ROT_BEST * b + p]
            blk[T_BEST * b + p] = _min_v(t_b, t)


@numba.njit(cache=False, inline="always")
def _first_contacts(n: int, blk: np.ndarray, opp: np.ndarray, radius: float) -> None:
    """Write the first contact of the kernel's ``_opponents`` for n points into row FIRST.

    The same operations per point and opponent, the opponents in the same order;
    without branches (the points innermost), so that the loop runs on vectors.
    """
    b = BLOCK
    r2 = radius * radius
    for p in range(n):
        blk[FIRST * b + p] = INF
    for o in range(len(opp)):
        ox, oy = opp[o, 0], opp[o, 1]
        for p in range(n):
            x = ox - blk[PX * b + p]
            y = oy - blk[PY * b + p]
            d = math.sqrt(x * x + y * y)
            along = -(x * blk[CB * b + p] + y * blk[SB * b + p])
            h2 = d * d - along * along
            reach = math.sqrt(_max_v(r2 - h2, 0.0))
            hit = (h2 < r2) & (along + reach > 0)
            f = blk[FIRST * b + p]
            blk[FIRST * b + p] = _min_v(f, along - reach) if hit else f


@numba.njit(cache=False, inline="always")
def _any_blocked(mu_r: np.ndarray, first: float) -> bool:
    """Tell whether some kick's straight path is blocked: μ_r,l > the first contact."""
    for k in range(len(mu_r)):
        if mu_r[k] > first:
            return True
    return False
