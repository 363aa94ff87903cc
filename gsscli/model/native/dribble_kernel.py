r"""Eqs. 19–20 as a compiled scalar kernel: the kick of each objective point and its axis.

The same computation as :func:`gsscli.model.dribble.kick_per_point` (with its
``_avoid_obstacles``, ``_block_cosines`` and ``_first_free_offset``), bit for bit, written
as loops: over the points (outer), then over the kicks l and the opponents (inner).

For an objective point :math:`p_m` and a kick :math:`l` the robot holding the ball walks
with it to the kick spot :math:`\mu_{r,l}` before :math:`p_m` on an axis through
:math:`p_m`, and turns so that its heading plus :math:`\mu_{\theta,l}` points along it:

.. math:: t_d(l, m) = \frac{|\Delta x_{m,l}|}{v_D} + \frac{|\Delta\theta_{m,l}|}{\omega_R}
          \qquad l(p_m) = \arg\min_l t_d(l, m)

The axis is the straight one b0 → p_m unless an opponent blocks the kick path; then the
nearest free axis (±δ, ±2δ, … up to the largest multiple of δ within ``avoid_max_deg``)
is used, + first on a tie; no free axis: t_d = ∞.

Bit-identity: every floating-point operation is the numpy code's, in the same order and
association (``wrap`` as :func:`gsscli.model.geometry.wrap_into`, √(x² + y²) as
``norm2``, ``np.radians(x)`` as x·(π/180), np.minimum/np.maximum as :func:`_min` and
:func:`_max`, which propagate NaN). Divisions that could meet a zero only through
rounding go through :func:`_div` (IEEE results, as numpy), so that the kernel never
raises. The divisors v_D, ω_R and δ are validated > 0 by the configs.

What the kernel computes once instead of again (same operations on the same values, so
the same bits): cos and sin of the straight axis (the opponents' ``along`` and the kick
spot), each opponent's cone centre and 1/ρ, ρ² − R², √(ρ² − R²) per point rather than
per kick, and the first free offset of a kick whose μ_r equals an earlier kick's.
Bit-identity also needs Numba's defaults: no fastmath, and no Intel SVML
(``numba.config.USING_SVML`` False; with SVML, loops LLVM vectorises would call its
atan2/acos, which are not libm's).

Conventions for the loader: helpers are ``numba.njit``, those taking arrays with
``inline="always"`` (inlined in Numba's IR, so that the per-point calls pay no
reference counting of their array arguments: ~30 % of the time otherwise); the entry
point :func:`kick_choice` is a plain function, compiled with the signature in
:data:`EXPORTS`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gsscli.model.native.borrow import borrowed, keep
from gsscli.model.native.dribble_block import (
    BASE,
    BEST,
    BLOCK,
    CB,
    DIST,
    FIRST,
    N_ROWS,
    PX,
    PY,
    ROT_BEST,
    SB,
    T_BEST,
    _any_blocked,
    _first_contacts,
    _straight_best,
)
from gsscli.model.native.dribble_cones import (
    AVOID_MAX_DEG,
    AVOID_STEP_DEG,
    AXIS,
    BLOCK_RADIUS,
    COS,
    DEG2RAD,
    INF,
    N_OV,
    NAN,
    NOT_SEARCHED,
    OMEGA,
    QX,
    QY,
    RHO,
    ROT,
    SIN,
    V_DRIBBLE,
    T,
    _first_free_offset,
    _prepare_cones,
)
from gsscli.model.native.scalar import _max, _min, _wrap

EXPORTS: dict[str, str] = {
    # points, b0, theta0, opp, mu_r, mu_theta, consts,
    # out_kick, out_t, out_axis, out_spot, out_rot
    "kick_choice": ("void(f8[:, :], f8[:], f8, f8[:, :], f8[:], f8[:], f8[:], "
                    "i8[:], f8[:], f8[:], f8[:, :], f8[:])"),
}


@numba.njit(cache=False, inline="always")
def _straight_axes(base: float, cb: float, sb: float, d_m: float, theta0: float,
                   mu_r: np.ndarray, mu_theta: np.ndarray, v_d: float, omega: float,
                   kv: np.ndarray) -> None:
    """Eq. 20 on the straight axis b0 → p_m for every kick l.

    The robot walks |d_m − μ_r,l| and turns Δθ = wrap(angle(p_m − b0) − μ_θ,l − θ0).

    Parameters
    ----------
    base, d_m : direction (rad) and distance of p_m from b0; cb, sb : cos and sin of base.
    theta0 : the holder's heading θ0.
    mu_r, mu_theta : (K,) the kicks' μ_r,l and μ_θ,l.
    v_d, omega : v_D and ω_R.
    kv : (5, K) written: t_d, Δθ, the axis (``base``) and its cos and sin, per kick.
    """
    for k in range(len(mu_r)):
        r = _wrap(base - mu_theta[k] - theta0)
        kv[ROT, k] = r
        kv[T, k] = abs(d_m - mu_r[k]) / v_d + abs(r) / omega  # eq. 20
        kv[AXIS, k] = base
        kv[COS, k] = cb
        kv[SIN, k] = sb


@numba.njit(cache=False, inline="always")
def _opponents(px: float, py: float, cb: float, sb: float, opp: np.ndarray, radius: float,
               ov: np.ndarray) -> tuple[float, bool]:
    """Where the opponents stand relative to p_m, and how far its straight kick path is free.

    The straight kick path runs from p_m back towards b0 (direction angle + π). In that
    direction an opponent sits ``along`` metres away, √h2 to the side; the path comes
    within R of it once it is longer than along − √(R² − h2) (if h2 < R² and the far end
    of that stretch lies ahead of p_m). A kick l is blocked iff μ_r,l exceeds the least
    such length over the opponents, the first contact.

    Parameters
    ----------
    px, py : p_m; cb, sb : cosine and sine of the straight axis' angle.
    opp : (O, ≥2) opponents' positions; radius : the block radius R.
    ov : (N_OV, O) written: rows QX, QY (each opponent relative to p_m) and RHO (ρ).

    Returns
    -------
    first_contact : the least blocking path length (inf if none).
    hopeless : an opponent within R of p_m (it blocks every axis).
    """
    r2 = radius * radius
    first = INF
    hopeless = False
    for o in range(len(opp)):
        x = opp[o, 0] - px
        y = opp[o, 1] - py
        d = math.sqrt(x * x + y * y)
        ov[QX, o] = x
        ov[QY, o] = y
        ov[RHO, o] = d
        along = -(x * cb + y * sb)
        h2 = d * d - along * along
        if h2 < r2:  # (reach = √(R² − h2)⁺ only matters then)
            reach = math.sqrt(_max(r2 - h2, 0.0))
            if along + reach > 0:
                first = _min(first, along - reach)
        if d <= radius:
            hopeless = True
    return first, hopeless


@numba.njit(cache=False, inline="always")
def _block(mu_r: np.ndarray, first: float, kv: np.ndarray, blocked: np.ndarray
           ) -> tuple[bool, float]:
    """Mark the kicks whose straight path is blocked (μ_r,l > first contact).

    Parameters
    ----------
    mu_r : (K,) μ_r,l; first : the first contact (:func:`_opponents`).
    kv : (5, K) the straight axes' values (row T: t_d); blocked : (K,) written.

    Returns
    -------
    any_blocked : whether any kick is blocked.
    best_free : the least straight t_d over the free kicks (inf if none).
    """
    any_blocked = False
    best_free = INF
    for k in range(len(mu_r)):
        b = mu_r[k] > first
        blocked[k] = b
        any_blocked = any_blocked or b
        best_free = _min(best_free, INF if b else kv[T, k])
    return any_blocked, best_free


@numba.njit(cache=False, inline="always")
def _detour(px: float, py: float, b0: np.ndarray, alpha: float, ca: float, sa: float,
            mu: float, mu_th: float, theta0: float, v_d: float, omega: float, kv: np.ndarray,
            k: int) -> None:
    """Eq. 20 on the axis α: the robot walks from b0 to the spot μ before p_m on it, and turns.

    Writes column k of ``kv``: t_d = |spot − b0| / v_D + |Δθ| / ω_R, Δθ = wrap(α − μ_θ,l − θ0),
    α, cos α and sin α (``ca``, ``sa``: the C library's, computed by the caller).
    """
    wx = px - mu * ca - b0[0]
    wy = py - mu * sa - b0[1]
    walk = math.sqrt(wx * wx + wy * wy)
    r = _wrap(alpha - mu_th - theta0)
    kv[T, k] = walk / v_d + abs(r) / omega  # eq. 20
    kv[ROT, k] = r
    kv[AXIS, k] = alpha
    kv[COS, k] = ca
    kv[SIN, k] = sa


@numba.njit(cache=False, inline="always")
def _same_kick_length(mu_r: np.ndarray, k: int, found: np.ndarray) -> int:
    """Return the offset found for an earlier kick of the same μ_r (bit for bit), else NOT_SEARCHED.

    The first free offset depends on the kick only through μ_r,l, and kick tables repeat
    distances (kicks differing in μ_θ only).
    """
    mu = mu_r[k]
    for j in range(k):
        if (found[j] != NOT_SEARCHED and mu_r[j] == mu
                and math.copysign(1.0, mu_r[j]) == math.copysign(1.0, mu)):
            return int(found[j])
    return NOT_SEARCHED


@numba.njit(cache=False, inline="always")
def _avoid_obstacles(px: float, py: float, b0: np.ndarray, base: float, cb: float,
                     sb: float, d_m: float, theta0: float, opp: np.ndarray,
                     mu_r: np.ndarray, mu_theta: np.ndarray, consts: np.ndarray,
                     kv: np.ndarray, blocked: np.ndarray, found: np.ndarray,
                     ov: np.ndarray, runs: np.ndarray) -> None:
    """Replace the blocked straight axes of p_m by the nearest free ones (t_d = ∞ if none).

    A blocked kick gets t_d = ∞ and axis NaN, unless its nearest free axis is found; no
    search where an opponent stands within R of p_m, nor for a kick whose least possible
    walk |d_m − μ_r,l| / v_D is not below the best free kick's t_d (it cannot win eq. 19).

    Parameters
    ----------
    px, py, b0, base, d_m, theta0 : p_m, the ball, the straight axis' angle, |p_m − b0|, θ0.
    cb, sb : cos and sin of the straight axis' angle.
    opp, mu_r, mu_theta, consts : as :func:`kick_choice`.
    kv : (5, K) the straight axes' values (:func:`_straight_axes`), updated in place.
    blocked : (K,) bool scratch; found : (K,) integer scratch (offsets found);
    ov : (N_OV, O) float scratch (the per-opponent rows QX … RUN_MP);
    runs : (2, O) integer scratch (lo, hi).
    """
    v_d, radius = consts[V_DRIBBLE], consts[BLOCK_RADIUS]
    first, hopeless = _opponents(px, py, cb, sb, opp, radius, ov)
    any_blocked, best_free = _block(mu_r, first, kv, blocked)
    if not any_blocked:
        return
    step = consts[AVOID_STEP_DEG] * DEG2RAD
    n_steps = int(np.floor(consts[AVOID_MAX_DEG] / consts[AVOID_STEP_DEG] + 1e-9))
    found[:] = NOT_SEARCHED
    prepared = False
    cos_off, sin_off, last_off = NAN, NAN, 0  # cos, sin of the last detour's axis, its offset
    for k in range(len(mu_r)):
        if not blocked[k]:
            continue
        kv[T, k] = INF
        kv[AXIS, k] = NAN
        kv[COS, k] = math.cos(NAN)  # what the spot's np.cos(axis) gives
        kv[SIN, k] = math.sin(NAN)
        if hopeless or not abs(d_m - mu_r[k]) / v_d < best_free:
            continue
        if not prepared:  # once per point, and only for a point that needs a search
            _prepare_cones(radius, ov)
            prepared = True
        off = _same_kick_length(mu_r, k, found)
        if off == NOT_SEARCHED:
            off = _first_free_offset(ov, base, mu_r[k], radius, step, n_steps, runs)
        found[k] = off
        if off != 0:
            alpha = base + off * step
            if off != last_off:  # kicks detouring by the same offset share the axis
                cos_off, sin_off, last_off = math.cos(alpha), math.sin(alpha), off
            _detour(px, py, b0, alpha, cos_off, sin_off, mu_r[k], mu_theta[k], theta0, v_d,
                    consts[OMEGA], kv, k)


@numba.njit(cache=False, inline="always")
def _choose(p: int, px: float, py: float, mu_r: np.ndarray, kv: np.ndarray,
            out_kick: np.ndarray, out_t: np.ndarray, out_axis: np.ndarray,
            out_spot: np.ndarray, out_rot: np.ndarray) -> None:
    """Eq. 19 for p_m: l(p_m) = argmin_l t_d(l, m), the first kick on a tie; write row p.

    The kick is −1 where t_d is not finite; the spot is μ_r,l before p_m on the axis.
    """
    best = 0
    t_best = kv[T, 0]
    for k in range(1, len(mu_r)):
        if kv[T, k] < t_best:
            best = k
        t_best = _min(t_best, kv[T, k])
    _write(p, px, py, best, t_best, kv[AXIS, best], kv[COS, best], kv[SIN, best],
           kv[ROT, best], mu_r, out_kick, out_t, out_axis, out_spot, out_rot)


@numba.njit(cache=False, inline="always")
def _write(p: int, px: float, py: float, k: int, t: float, axis: float, ca: float, sa: float,
           rot: float, mu_r: np.ndarray, out_kick: np.ndarray, out_t: np.ndarray,
           out_axis: np.ndarray, out_spot: np.ndarray, out_rot: np.ndarray) -> None:
    """Write row p: kick k (−1 where t_d is not finite), t_d, the axis, the spot, Δθ.

    The spot is μ_r,l before p_m on the axis (``ca``, ``sa``: its cos and sin).
    """
    out_kick[p] = k if math.isfinite(t) else -1
    out_t[p] = t
    out_axis[p] = axis
    out_spot[p, 0] = px - mu_r[k] * ca  # p − μ_r,l (cos, sin)(axis)
    out_spot[p, 1] = py - mu_r[k] * sa
    out_rot[p] = rot


def kick_choice(points: np.ndarray, b0: np.ndarray, theta0: float, opp: np.ndarray,
                mu_r: np.ndarray, mu_theta: np.ndarray, consts: np.ndarray,
                out_kick: np.ndarray, out_t: np.ndarray, out_axis: np.ndarray,
                out_spot: np.ndarray, out_rot: np.ndarray) -> None:
    """Eqs. 19–20 for (P, 2) points: the kick of least dribbling time and its axis.

    Bit for bit :func:`gsscli.model.dribble.kick_per_point`.

    Parameters
    ----------
    points : (P, 2) objective points p_m; b0 : (2,) the ball; theta0 : the holder's θ0.
    opp : (O, ≥2) opponents (x, y, …); O may be 0.
    mu_r, mu_theta : (K,) the kick table's μ_r,l (m) and μ_θ,l (rad); K ≥ 1.
    consts : (5,) v_D (``ctx.v_dribble``), ω_R (``ctx.omega``), R
        (``params.block_radius_m``), δ in degrees (``params.avoid_step_deg``) and the
        largest offset in degrees (``params.avoid_max_deg``).
    out_kick : (P,) written: l(p_m), the index into the kick table, −1 if no kick has a
        free axis.
    out_t : (P,) written: t_d(l(p_m), m) in s, inf if none.
    out_axis : (P,) written: the kick axis' angle (rad; NaN if blocked with no detour).
    out_spot : (P, 2) written: the kick spot, μ_r,l before p_m on the axis.
    out_rot : (P,) written: Δθ, the turn the kick needs (rad).

    In blocks of :data:`BLOCK` points: the straight axis of each point (the C library's
    atan2, cos and sin, one point after the other), then the straight axes' best kick
    and the opponents' first contacts for the whole block (:func:`_straight_best`,
    :func:`_first_contacts`, on vectors); a point with a blocked kick then takes the
    point-by-point path (:func:`_straight_axes`, :func:`_avoid_obstacles`,
    :func:`_choose`), every other point its straight best.
    """
    # Views without reference counts (:mod:`gsscli.model.native.borrow`): the caller
    # holds the arguments, and the scratch arrays are kept to the end.
    points, b0, opp, mu_r, mu_theta, consts = (borrowed(points), borrowed(b0), borrowed(opp),
                                               borrowed(mu_r), borrowed(mu_theta),
                                               borrowed(consts))
    out_kick, out_t, out_axis, out_spot, out_rot = (borrowed(out_kick), borrowed(out_t),
                                                    borrowed(out_axis), borrowed(out_spot),
                                                    borrowed(out_rot))
    n_k, n_o = len(mu_r), len(opp)
    scratch = np.empty(5 * n_k + N_OV * n_o)
    counts = np.empty(2 * n_o + n_k, dtype=np.int64)
    blocked_own = np.empty(n_k, dtype=np.bool_)
    block_own = np.empty(N_ROWS * BLOCK)  # the block's rows (dribble_block.PX …)
    work, iwork, blocked = borrowed(scratch), borrowed(counts), borrowed(blocked_own)
    blk = borrowed(block_own)
    kv = work[:5 * n_k].reshape((5, n_k))  # t_d, Δθ, axis, cos, sin of each kick's axis
    ov = work[5 * n_k:].reshape((N_OV, n_o))  # qx, qy, ρ, the cone, its run's μ', per opponent
    runs = iwork[:2 * n_o].reshape((2, n_o))  # lo, hi of each opponent's blocked run
    found = iwork[2 * n_o:]  # the offset found for each kick, per point
    search = n_o > 0 and consts[BLOCK_RADIUS] > 0
    v_d, omega = consts[V_DRIBBLE], consts[OMEGA]
    b = BLOCK
    for start in range(0, len(points), BLOCK):
        n = min(BLOCK, len(points) - start)
        for q in range(n):
            x = points[start + q, 0]
            y = points[start + q, 1]
            relx = x - b0[0]
            rely = y - b0[1]
            base = math.atan2(rely, relx)
            blk[PX * b + q] = x
            blk[PY * b + q] = y
            blk[BASE * b + q] = base
            blk[DIST * b + q] = math.sqrt(relx * relx + rely * rely)
            blk[CB * b + q] = math.cos(base)
            blk[SB * b + q] = math.sin(base)
        _straight_best(n, blk, theta0, mu_r, mu_theta, v_d, omega)
        if search:
            _first_contacts(n, blk, opp, consts[BLOCK_RADIUS])
        for q in range(n):
            p = start + q
            px, py = blk[PX * b + q], blk[PY * b + q]
            base, dist = blk[BASE * b + q], blk[DIST * b + q]
            cb, sb = blk[CB * b + q], blk[SB * b + q]
            if search and _any_blocked(mu_r, blk[FIRST * b + q]):
                _straight_axes(base, cb, sb, dist, theta0, mu_r, mu_theta, v_d, omega, kv)
                _avoid_obstacles(px, py, b0, base, cb, sb, dist, theta0, opp, mu_r, mu_theta,
                                 consts, kv, blocked, found, ov, runs)
                _choose(p, px, py, mu_r, kv, out_kick, out_t, out_axis, out_spot, out_rot)
                continue
            _write(p, px, py, int(blk[BEST * b + q]), blk[T_BEST * b + q], base, cb, sb,
                   blk[ROT_BEST * b + q], mu_r, out_kick, out_t, out_axis, out_spot, out_rot)
    keep(scratch)
    keep(block_own)
    keep(counts)
    keep(blocked_own)
