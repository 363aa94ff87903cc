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
from gsscli.model.native.scorer_kernel import _max, _min, _wrap

__all__ = ["BLOCK", "_any_blocked", "_first_contacts", "_straight_best"]

#: Points per block of :func:`kick_choice`'s passes.
BLOCK = 256


@numba.njit(cache=False, inline="always")
def _straight_best(n: int, base: np.ndarray, dist: np.ndarray, theta0: float,
                   mu_r: np.ndarray, mu_theta: np.ndarray, v_d: float, omega: float,
                   best: np.ndarray, t_best: np.ndarray, rot_best: np.ndarray) -> None:
    """Eqs. 19–20 on the straight axes of n points at once: the kick of least t_d.

    What the kernel's ``_straight_axes`` and ``_choose`` give a point none of whose
    kicks is blocked, with the same operations (the first kick on a tie, NaN as np.minimum):
    ``best``, ``t_best`` and ``rot_best`` (Δθ of that kick) written for points 0 … n−1.
    Loops over the points innermost, without branches, so that they run on vectors.
    """
    for p in range(n):
        r = _wrap(base[p] - mu_theta[0] - theta0)
        best[p] = 0
        rot_best[p] = r
        t_best[p] = abs(dist[p] - mu_r[0]) / v_d + abs(r) / omega  # eq. 20
    for k in range(1, len(mu_r)):
        for p in range(n):
            r = _wrap(base[p] - mu_theta[k] - theta0)
            t = abs(dist[p] - mu_r[k]) / v_d + abs(r) / omega  # eq. 20
            take = t < t_best[p]  # eq. 19
            best[p] = k if take else best[p]
            rot_best[p] = r if take else rot_best[p]
            t_best[p] = _min(t_best[p], t)


@numba.njit(cache=False, inline="always")
def _first_contacts(n: int, px: np.ndarray, py: np.ndarray, cb: np.ndarray, sb: np.ndarray,
                    opp: np.ndarray, radius: float, first: np.ndarray) -> None:
    """Write the first contact of the kernel's ``_opponents`` for n points into ``first``.

    The same operations per point and opponent, the opponents in the same order;
    without branches (the points innermost), so that the loop runs on vectors.
    """
    r2 = radius * radius
    for p in range(n):
        first[p] = INF
    for o in range(len(opp)):
        ox, oy = opp[o, 0], opp[o, 1]
        for p in range(n):
            x = ox - px[p]
            y = oy - py[p]
            d = math.sqrt(x * x + y * y)
            along = -(x * cb[p] + y * sb[p])
            h2 = d * d - along * along
            reach = math.sqrt(_max(r2 - h2, 0.0))
            hit = (h2 < r2) & (along + reach > 0)
            first[p] = _min(first[p], along - reach) if hit else first[p]


@numba.njit(cache=False, inline="always")
def _any_blocked(mu_r: np.ndarray, first: float) -> bool:
    """Tell whether some kick's straight path is blocked: μ_r,l > the first contact."""
    for k in range(len(mu_r)):
        if mu_r[k] > first:
            return True
    return False
