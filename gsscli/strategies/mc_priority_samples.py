"""`mc-priority`'s per-sample helpers (steps 2-3 of :mod:`gsscli.strategies.mc_priority`).

Safety of a roll (:func:`_clear_of`, with the conservative pre-filter
:func:`_near_rolls`), the kicker's eq. 8 time from its post-kick pose
(:func:`_pose_times`) and column gathers of the (2, C·N) sample layout (:func:`_columns`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gsscli.model import libm
from gsscli.model.geometry import FloatArray, norm2, wrap
from gsscli.model.scoring import ModelContext


def _columns(rows: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
    """Gather the columns ``idx`` of ``rows`` (k, S) into an array (P, k), a row a sample."""
    out = np.empty((len(rows), len(idx)))
    for i, row in enumerate(rows):
        np.take(row, idx, out=out[i])
    return out.T


def _clear_of(ends: FloatArray, b0: FloatArray, robots: FloatArray, radius: float,
              near: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
    """Tell for each roll b0 → ends[i] (P, 2) whether it stays clear of the robots.

    Clear: every robot centre (m, 3) at least ``radius`` from it; a (P,) bool array
    (all True if m = 0). ``near`` (m, P), if given, says which (robot, roll) pairs need
    the test; the others are known to be clear (:func:`_near_rolls`). Robots are taken
    most-often-near first, and a roll already found unsafe is not tested again.
    """
    rob = np.asarray(robots, dtype=np.float64).reshape(-1, 3)
    out = np.ones(len(ends), dtype=bool)
    if len(rob) == 0:
        return out
    if near is None:
        near = np.ones((len(rob), len(ends)), dtype=bool)
    dx, dy = ends[:, 0] - b0[0], ends[:, 1] - b0[1]
    len2 = np.maximum(dx * dx + dy * dy, 1e-18)
    for i in np.argsort(-near.sum(axis=1), kind="stable"):
        roll = np.flatnonzero(near[i] & out)
        rx, ry = rob[i, 0] - b0[0], rob[i, 1] - b0[1]
        dxi, dyi = dx[roll], dy[roll]
        t = np.clip((rx * dxi + ry * dyi) / len2[roll], 0.0, 1.0)  # nearest point
        ex, ey = rx - t * dxi, ry - t * dyi
        out[roll[ex * ex + ey * ey < radius * radius]] = False
    return out


def _near_rolls(b0: FloatArray, robots: FloatArray, radius: float, lo: FloatArray,
                hi: FloatArray, longest: FloatArray) -> NDArray[np.bool_]:
    """Which robots (m, 3) may come within ``radius`` of a roll of each candidate: (m, C).

    Candidate j's rolls leave b0 at angles in [lo[j], hi[j]] and are at most
    ``longest[j]`` long. A robot at distance ρ and bearing β from b0 is farther than
    ``radius`` from all of them if ρ exceeds the longest roll by ``radius``, or if β is
    at least asin(radius / ρ) outside that arc (robots within 2 radius + 1 cm of b0 are
    always tested). The margins (1e-6 rad, 1 cm) are far above rounding, so a pair left
    out is one the exact test in :func:`_clear_of` would pass.
    """
    rob = np.asarray(robots, dtype=np.float64).reshape(-1, 3)
    rx, ry = rob[:, 0] - b0[0], rob[:, 1] - b0[1]
    rho = norm2(rx, ry)
    close = rho < 2.0 * radius + 0.01
    half_cone = libm.arcsin(np.where(close, 1.0, radius / np.maximum(rho, 1e-12))) + 1e-6
    off = np.abs(wrap(libm.arctan2(ry, rx)[:, None] - 0.5 * (lo + hi)[None, :]))
    near = off <= 0.5 * (hi - lo)[None, :] + half_cone[:, None]
    near &= rho[:, None] < longest[None, :] + radius + 0.01
    near |= close[:, None]
    return near


def _pose_times(ctx: ModelContext, points: FloatArray, poses: FloatArray) -> FloatArray:
    """Eq. 8 time from ``poses[i]`` (P, 3) to ``points[i]`` (P, 2), row by row.

    The same formula as :func:`gsscli.model.scoring.reach_times`, which pairs every robot
    with every point; here each sample has its own kicker pose (its candidate's
    heading), and the pairwise form would cost n_dir times more.
    """
    dx, dy = points[:, 0] - poses[:, 0], points[:, 1] - poses[:, 1]
    dist = norm2(dx, dy)
    turn = np.abs(wrap(libm.arctan2(dy, dx) - poses[:, 2]))
    t: FloatArray = dist / ctx.v + np.where(dist < 1e-9, 0.0, turn) / ctx.omega
    return t
