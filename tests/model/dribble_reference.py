"""The numpy kick choice (eqs. 19–20) that the compiled kernel replaced, as a test oracle.

:func:`kick_per_point` here is :func:`gsscli.model.dribble.kick_per_point` as it stood
before the kernel (revision aefda91, vectorised over points, loops over opponents),
kept in the tests only: the kernel (:mod:`gsscli.model.native.dribble_kernel`) must
give its very bits (tests/model/test_dribble_kernel.py), and its offset walk is checked
against the plain pre-issue-12 formula (tests/model/test_fast_paths.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gsscli.configs.models import ModelParams
from gsscli.model import libm
from gsscli.model.dribble import KickArrays, KickChoice
from gsscli.model.geometry import FloatArray, norm2, wrap
from gsscli.model.scoring import ModelContext

#: acos by the C library, as the kernel calls it: numpy's own arccos (and its arctan2,
#: cos and sin, hence :mod:`gsscli.model.libm` above) differ from the C library's in the
#: last bit on CPUs with AVX-512, where numpy dispatches SIMD versions of its own.
c_acos = np.vectorize(math.acos, otypes=[np.float64])


def _block_cosines(rho: FloatArray, mu: FloatArray, radius: float) -> FloatArray:
    """Cosine of the half-width of the cone of axis directions blocked by one opponent.

    A kick path is the segment of length μ from the target p back to the kick spot,
    in direction α + π. An opponent at distance ρ from p, at angle β, lies within
    R = ``radius`` of that segment iff |wrap(α + π − β)| < w, where
    w = asin(R/ρ) when the segment reaches the tangent point (μ ≥ √(ρ² − R²)), else
    w = acos((ρ² + μ² − R²) / (2ρμ)) (only the spot's end can touch the disc), and no
    direction at all when that cosine is ≥ 1. Returned as cos w, because the test
    |wrap(d)| < w is cos d > cos w and needs no angle wrapping: cos(asin(R/ρ)) =
    √(ρ² − R²)/ρ. An opponent within R of p blocks every axis (−2); one that blocks
    none gets 2.

    Parameters
    ----------
    rho : distances from opponents to points; mu : kick distances, broadcast with rho.

    Returns
    -------
    cosines, of the broadcast shape.
    """
    r2 = radius * radius
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = 1.0 / rho
        rr = rho * rho - r2
        tangent = np.sqrt(np.maximum(rr, 0.0))
        # c_end(μ) = (ρ² − R² + μ²) / (2ρμ) falls to c_tan at μ = tangent and rises
        # after it, so cos w = c_end(min(μ, tangent)) covers both cases at once.
        mp = np.minimum(mu, tangent)
        c = (0.5 * rr * inv) / mp + mp * (0.5 * inv)
    c = np.minimum(c, 2.0)
    c[np.broadcast_to(rho <= radius, c.shape)] = -2.0
    return c


@dataclass(frozen=True)
class _Targets:
    """Objective points (P, 2) seen from b0: direction ``angle`` (rad) and ``distance``."""

    b0: FloatArray
    points: FloatArray
    angle: FloatArray
    distance: FloatArray


@dataclass(frozen=True)
class _Detours:
    """What the obstacle search found.

    The blocked straight axes, (P, K), and for some of them (point ``point[j]``, kick
    ``kick[j]``) a free axis ``axis[j]`` with its Δθ ``rotation[j]`` and dribbling time
    ``dribble_time[j]``.
    """

    blocked: NDArray[np.bool_]
    point: NDArray[np.intp]
    kick: NDArray[np.intp]
    axis: FloatArray
    rotation: FloatArray
    dribble_time: FloatArray


def walk_time(ctx: ModelContext, distance: FloatArray) -> FloatArray:
    """Return the walking part of eq. 20: |Δx| / v_D, the robot walking with the ball.

    The one place where the walking speed enters the dribbling time: v_D is the
    robot's dribbling speed (``dribble_speed_m_s``), v_R unless set (the paper's eq. 20).
    """
    t: FloatArray = distance / ctx.v_dribble
    return t


def dribble_time(ctx: ModelContext, distance: FloatArray, rotation: FloatArray) -> FloatArray:
    """Eq. 20: t_d = |Δx| / v_D + |Δθ| / ω_R (v_D = v_R in the paper)."""
    t: FloatArray = walk_time(ctx, distance) + np.abs(rotation) / ctx.omega
    return t


def kick_per_point(
    ctx: ModelContext,
    params: ModelParams,
    kicks: KickArrays,
    b0: FloatArray,
    theta0: float,
    points: FloatArray,
    opp: FloatArray,
) -> KickChoice:
    """Eqs. 19–20 for (P, 2) points: the kick of least dribbling time and its axis.

    On the straight axis b0 → p the robot walks |d_m − μ_r,l| and turns
    wrap(angle(p − b0) − μ_θ,l − θ0); when an opponent blocks that path, the nearest
    free axis through p (±δ, ±2δ, …) is used instead, walking to the spot μ_r,l
    before p on it; no free axis: t_d = ∞.

    Returns
    -------
    KickChoice
        Per point: l(p), t_d, the axis, the kick spot and Δθ.
    """
    n_p = len(points)
    rel = points - b0
    base = libm.arctan2(rel[:, 1], rel[:, 0])  # (P,)
    d_m = norm2(rel[:, 0], rel[:, 1])
    # Straight axis for every kick and point (eq. 20): (K, P), points innermost.
    rot = wrap(base - kicks.mu_theta[:, None] - theta0)
    t_d = dribble_time(ctx, np.abs(d_m - kicks.mu_r[:, None]), rot)  # eq. 20
    axis = None

    if len(opp) and params.block_radius_m > 0:
        detours = _avoid_obstacles(ctx, params, kicks, theta0,
                                   _Targets(b0, points, base, d_m), opp, t_d.T)
        if detours is not None:  # blocked axes: t_d = ∞ unless a detour is free
            blocked = detours.blocked.T
            t_d[blocked] = np.inf
            axis = np.where(blocked, np.nan, base)
            j = detours.kick, detours.point
            axis[j], rot[j], t_d[j] = detours.axis, detours.rotation, detours.dribble_time

    # eq. 19: the least t_d, the first kick in the table on a tie (as np.argmin).
    t_best = np.array(t_d[0])
    best: NDArray[np.intp] = np.zeros(n_p, dtype=np.intp)
    less = np.empty(n_p, dtype=bool)
    for k in range(1, len(t_d)):
        np.less(t_d[k], t_best, out=less)
        np.minimum(t_best, t_d[k], out=t_best)
        best[less] = k
    flat = best * n_p + np.arange(n_p)
    kick = np.where(np.isfinite(t_best), best, -1)
    ax = base if axis is None else axis.ravel()[flat]
    mu = kicks.mu_r[best]
    spot = np.empty((n_p, 2))
    np.subtract(points[:, 0], mu * libm.cos(ax), out=spot[:, 0])
    np.subtract(points[:, 1], mu * libm.sin(ax), out=spot[:, 1])
    return KickChoice(kick=kick, dribble_time=t_best, axis=ax, spot=spot,
                      rotation=rot.ravel()[flat])


def _avoid_obstacles(
    ctx: ModelContext, params: ModelParams, kicks: KickArrays, theta0: float,
    targets: _Targets, opp: FloatArray, t_straight: FloatArray,
) -> _Detours | None:
    """Find the straight axes an opponent blocks, and the nearest free axis of each.

    The straight axes have dribbling times ``t_straight``, (P, K); the result is None
    when nothing is blocked.

    The loops run over the few opponents' passes, never over points: each step is one
    array operation over all points, points innermost ((K, P) and (O, P) internally).
    """
    points, base, d_m, b0 = targets.points, targets.angle, targets.distance, targets.b0
    qx = opp[:, 0:1] - points[None, :, 0]  # (O, P) opponent relative to p
    qy = opp[:, 1:2] - points[None, :, 1]
    rho = norm2(qx, qy)
    radius = params.block_radius_m
    # The straight kick path runs from p back towards b0 for μ_r,l. In that direction
    # an opponent sits at `along` metres, `h` to the side; the path comes within R of
    # it once it is longer than along − √(R² − h²) (and only if h < R and the near
    # end of that stretch lies ahead of p). So a kick is blocked iff its μ_r exceeds
    # the shortest such length over the opponents: one (O, P) computation, not
    # (K, O, P).
    along = -(qx * libm.cos(base) + qy * libm.sin(base))
    h2 = rho * rho - along * along
    reach = np.sqrt(np.maximum(radius * radius - h2, 0.0))
    first_contact = np.where((h2 < radius * radius) & (along + reach > 0), along - reach,
                             np.inf).min(axis=0)  # (P,)
    blocked = kicks.mu_r[:, None] > first_contact  # (K, P)
    if not blocked.any():
        return None
    t_free = np.where(blocked, np.inf, t_straight.T)
    # An opponent standing on p blocks every axis: no search for those. And a detour
    # cannot beat a free kick of the same point that is already quicker: on any axis
    # the walk is at least |d_m − μ_r,l| (the spot lies on the circle of radius μ_r,l
    # around p), so those searches could not change l(p_m) or its t_d (eq. 19).
    hopeless = np.any(rho <= radius, axis=0)  # (P,)
    lower = walk_time(ctx, np.abs(d_m - kicks.mu_r[:, None]))
    best_free = np.min(t_free, axis=0)
    kb, pb = np.nonzero(blocked & ~hopeless & (lower < best_free))
    none = np.empty(0)
    if len(pb) == 0:
        return _Detours(blocked.T, pb, kb, none, none, none)
    step = np.radians(params.avoid_step_deg)
    n_steps = int(np.floor(params.avoid_max_deg / params.avoid_step_deg + 1e-9))
    beta = libm.arctan2(qy[:, pb], qx[:, pb])  # (O, B) direction from p to each opponent
    cos_hw = _block_cosines(rho[:, pb], kicks.mu_r[kb], radius)  # (O, B)
    k = _first_free_offset(base[pb], cos_hw, beta, step, n_steps)
    ok = k != 0
    pf, kf = pb[ok], kb[ok]
    alpha = base[pf] + k[ok] * step
    mu = kicks.mu_r[kf]
    walk = norm2(points[pf, 0] - mu * libm.cos(alpha) - b0[0],
                 points[pf, 1] - mu * libm.sin(alpha) - b0[1])
    r = wrap(alpha - kicks.mu_theta[kf] - theta0)
    return _Detours(blocked.T, pf, kf, alpha, r, dribble_time(ctx, walk, r))  # eq. 20


def _first_free_offset(
    base: FloatArray, cos_hw: FloatArray, beta: FloatArray, step: float, n_steps: int,
) -> NDArray[np.int64]:
    """First free axis offset k (axis = base + kδ) in the order +1, −1, +2, −2, …, ±n.

    Each opponent blocks the axes within its cone: an open interval of offsets
    (c − w, c + w)/δ, c = wrap(β + π − α₀) its centre relative to the straight axis α₀
    and w its half-width, so the blocked offsets of one opponent are a run of integers.
    Walking up from +1 (down from −1) past every run that contains the current offset
    finds the first free one on each side; the nearer wins, + on a tie. Returns 0 where
    no offset within ±n is free. Every step is over all opponents and pairs at once.
    """
    w = c_acos(np.clip(cos_hw, -1.0, 1.0))
    # The cone's axis: α with α + π pointing at the opponent.
    centre = wrap(beta + np.pi - base)
    none = cos_hw >= 1.0  # this opponent blocks no axis of this pair
    lo = np.where(none, 1, np.floor((centre - w) / step).astype(np.int32) + 1)
    hi = np.where(none, 0, np.ceil((centre + w) / step).astype(np.int32) - 1)
    # Walking down from −1 is walking up from +1 past the mirrored runs [−hi, −lo]:
    # both walks in one array, [up, −down]; one opponent's runs at a time (contiguous
    # (2, B) arrays: numpy is several times slower broadcasting over a middle axis).
    # An opponent whose runs are empty for every pair plays no part in the walk.
    blocking = np.flatnonzero((lo <= hi).any(axis=1))
    lo, hi, n_o = lo[blocking], hi[blocking], len(blocking)
    run_lo, run_hi = np.empty((2, n_o, 2, len(base)), dtype=np.int32)
    run_lo[:, 0], run_hi[:, 0] = lo, hi
    np.negative(hi, out=run_lo[:, 1])
    np.negative(lo, out=run_hi[:, 1])
    past = run_hi + 1
    at = np.ones((2, len(base)), dtype=np.int32)
    hit, below = np.empty(at.shape, dtype=bool), np.empty(at.shape, dtype=bool)
    # Each pass over the runs moves past at least one of them, so n_o passes suffice;
    # usually one or two do, and a pass that moves nothing ends the walk.
    for _ in range(n_o):
        moved = False
        for o in range(n_o):
            np.less_equal(run_lo[o], at, out=hit)
            np.logical_and(hit, np.less_equal(at, run_hi[o], out=below), out=hit)
            if hit.any():
                np.copyto(at, past[o], where=hit)
                moved = True
        if not moved:
            break
    up, down = at[0].astype(np.int64), -at[1].astype(np.int64)
    up_ok = up <= n_steps
    down_ok = -down <= n_steps
    return np.where(up_ok & (~down_ok | (up <= -down)), up, np.where(down_ok, down, 0))
