"""The scorer's inner pass (eqs. 6–16) and eq. 8, as scalar kernels compiled to machine code.

One loop over ball positions; for each, both teams' terms in the order of
``spec/gss.md`` (items 1–10). The arithmetic is the numpy pass's it replaced, step
for step and in the same association (the same bits, tested against the plain
formulas in ``tests/model/test_fast_paths.py``); ``math.atan2``, ``sqrt`` and ``floor``
are the C library's, which numpy calls too.

Compiled by :mod:`gsscli.model.native` (ahead of time, or by Numba's JIT as a fallback);
only that package imports this module.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.layout import (
    AFTER_RIVAL,
    ALIGN,
    C_HALF_GOAL,
    C_HALF_LENGTH,
    C_MU_MAX,
    C_MU_MAX_OPP,
    C_NU1,
    C_OMEGA,
    C_SIGMA,
    C_SIGMA_OPP,
    C_T_HOLD,
    C_TAU_MU,
    C_TAU_MU_OPP,
    C_V,
    CATCH,
    FREE,
    GIVEN_CATCH,
    GSS,
    OPENING,
    P_CATCH,
    P_TEAM,
)

_AT_BALL = 1e-9  # below this distance a robot is "at the ball": no turning term (eq. 8)
_TINY = 1e-12
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_INV_TWO_PI = 1.0 / _TWO_PI

# numpy's error model: x / 0 is ±inf or NaN, as in the numpy code, not ZeroDivisionError.
_jit = numba.njit(cache=False, error_model="numpy")

EXPORTS = {
    "score_rows": "void(f8[:], f8[:], f8[:, :], f8[:, :], f8[:], f8[:, :, :], i8[:, :])",
    "reach_rows": "void(f8[:], f8[:], f8[:, :], f8, f8, f8[:, :], f8[:, :])",
}


@_jit
def _min(a: float, b: float) -> float:
    """``np.minimum(a, b)``: the smaller, NaN if ``a`` or ``b`` is NaN."""
    return a if (a <= b or a != a) else b


@_jit
def _max(a: float, b: float) -> float:
    """``np.maximum(a, b)``: the larger, NaN if ``a`` or ``b`` is NaN."""
    return a if (a >= b or a != a) else b


@_jit
def _wrap(a: float) -> float:
    """Map an angle into (−π, π], as :func:`gsscli.model.geometry.wrap_into`."""
    return a + math.floor((_PI - a) * _INV_TWO_PI) * _TWO_PI


@_jit
def _reach(bx: float, by: float, x: float, y: float, theta: float, v: float,
           omega: float) -> tuple[float, float]:
    """Eq. 8: a robot's time to the ball, and its heading when it arrives.

    t = |b − x| / v_R + |wrap(angle(b − x) − θ)| / ω_R; a robot already at the ball
    keeps its heading θ (no turning term).
    """
    dx = bx - x
    dy = by - y
    heading = math.atan2(dy, dx)
    dist = math.sqrt(dx * dx + dy * dy)
    if dist < _AT_BALL:
        heading = theta
    return dist / v + abs(_wrap(heading - theta)) / omega, heading


@_jit
def _catcher_plain(bx: float, by: float, robots: FloatArray, v: float,
                   omega: float) -> tuple[float, float, int]:
    """Eq. 8's catcher by evaluating every robot in turn (the definition; NaN-safe)."""
    t_c, h_c = _reach(bx, by, robots[0, 0], robots[0, 1], robots[0, 2], v, omega)
    index = 0
    for i in range(1, robots.shape[0]):
        t, h = _reach(bx, by, robots[i, 0], robots[i, 1], robots[i, 2], v, omega)
        if t < t_c:
            index = i
            h_c = h
        t_c = _min(t_c, t)
    return t_c, h_c, index


@_jit
def _distance(bx: float, by: float, robots: FloatArray, i: int) -> float:
    """|b − x_i|, as :func:`_reach` computes it."""
    dx = bx - robots[i, 0]
    dy = by - robots[i, 1]
    return math.sqrt(dx * dx + dy * dy)


@_jit
def _catcher(bx: float, by: float, robots: FloatArray, v: float,
             omega: float) -> tuple[float, float, int]:
    """Eq. 8: the fastest robot of a team (the first one on a tie): its time, heading, index.

    The same result as :func:`_catcher_plain`, bit for bit, with fewer atan2: the
    nearest robot goes first, and a robot whose walk alone, |b − x|/v_R (a lower bound
    of its t, as the turning term is ≥ 0 and a rounded sum never falls below an
    addend), cannot beat the best t so far — or only tie it with a larger index — is
    not evaluated.
    """
    near, d_near = 0, _distance(bx, by, robots, 0)
    for i in range(1, robots.shape[0]):
        d = _distance(bx, by, robots, i)
        if d != d:  # NaN positions: the definition, which propagates them
            return _catcher_plain(bx, by, robots, v, omega)
        if d < d_near:
            near, d_near = i, d
    if d_near != d_near:
        return _catcher_plain(bx, by, robots, v, omega)
    t_c, h_c = _reach(bx, by, robots[near, 0], robots[near, 1], robots[near, 2], v, omega)
    index = near
    for i in range(robots.shape[0]):
        if i == near:
            continue
        walk = _distance(bx, by, robots, i) / v
        if walk > t_c or (walk == t_c and i > index):
            continue
        t, h = _reach(bx, by, robots[i, 0], robots[i, 1], robots[i, 2], v, omega)
        if t < t_c or (t == t_c and i < index):
            t_c, h_c, index = t, h, i
    return t_c, h_c, index


@_jit
def _bearing(gx: float, by: float, attack: float) -> float:
    """Eq. 11: direction from the ball to the attacked goal's centre (``attack`` on it)."""
    if gx == 0.0 and by == 0.0:
        return attack
    return math.atan2(-by, gx)


@_jit
def _opening(gx: float, by: float, half_goal: float) -> float:
    """Eq. 12: the opening angle between the goal posts, seen from the ball."""
    return abs(_wrap(math.atan2(half_goal - by, gx) - math.atan2(-half_goal - by, gx)))


@_jit
def _given_catch(margin: float, opening: float, d: float, c: FloatArray,
                 mu_max: float, sigma: float) -> float:
    """Eqs. 9, 12, 13: P(team scores | its catcher gets the ball).

    ``margin`` is t_f − t_a; its lower clip 0 is taken once here, since both factors
    that use it grow with it.
    """
    margin = _max(margin, 0.0)
    now = _min(margin / c[C_T_HOLD], 1.0)  # eq. 12: time to shoot before a rival
    now = now * _min(opening / sigma, 1.0)  # eq. 12: goal wide vs kick spread
    if mu_max < d:
        now = 0.0  # eq. 12: step u, the goal is within reach
    later = _min(margin * c[C_NU1] * mu_max / d, 1.0)  # eq. 13
    return now + (1.0 - now) * later  # eq. 9


@_jit
def _after_rival(t_free_rival: float, d: float, tau_mu: float, tau_ok: bool) -> float:
    """Eqs. 14–16: P(team scores later | the rival catches) = τ·μ_max / (t'_f · d), clipped.

    1 when the rival has no free time (τ·μ_max / 0 = ∞ clips to 1 by itself when
    τ·μ_max > 0; ``tau_ok`` is whether both teams' τ·μ_max are > 0).
    """
    out = _min(tau_mu / (t_free_rival * d), 1.0)  # eq. 16
    if not tau_ok:
        out = _max(out, 0.0) if t_free_rival > 0.0 else 1.0
    return out


def score_rows(bx: FloatArray, by: FloatArray, own: FloatArray, opp: FloatArray, c: FloatArray,
               res: FloatArray, catcher: np.ndarray) -> None:
    """Eqs. 6–16 for N ball positions into ``res`` (ROWS, 2, N) and ``catcher`` (2, N).

    ``own`` (n, 3) and ``opp`` (m, 3) are poses, n, m ≥ 1; ``c`` the constants
    (``C_*``). Column 0 of each row is the own team's term, column 1 the opponents'.
    """
    hl, hg = c[C_HALF_LENGTH], c[C_HALF_GOAL]
    tau_ok = min(c[C_TAU_MU], c[C_TAU_MU_OPP]) > 0.0
    for i in range(bx.shape[0]):
        x, y = bx[i], by[i]
        t0, h0, i0 = _catcher(x, y, own, c[C_V], c[C_OMEGA])  # eq. 8
        t1, h1, i1 = _catcher(x, y, opp, c[C_V], c[C_OMEGA])
        catcher[0, i], catcher[1, i] = i0, i1
        res[CATCH, 0, i], res[CATCH, 1, i] = t0, t1
        tot = t0 + t1  # eq. 7
        p0 = t1 / tot if tot > 0.0 else 0.5
        res[P_CATCH, 0, i], res[P_CATCH, 1, i] = p0, 1.0 - p0
        f0, f1 = _max(0.0, t1 - t0), _max(0.0, t0 - t1)  # eq. 10
        res[FREE, 0, i], res[FREE, 1, i] = f0, f1
        gx0, gx1 = hl - x, -hl - x  # goal centre − ball, x: own team attacks +x
        a0 = abs(_wrap(h0 - _bearing(gx0, y, 0.0))) / c[C_OMEGA]  # eq. 11
        a1 = abs(_wrap(h1 - _bearing(gx1, y, _PI))) / c[C_OMEGA]
        res[ALIGN, 0, i], res[ALIGN, 1, i] = a0, a1
        phi0, phi1 = _opening(gx0, y, hg), _opening(gx1, y, hg)  # eq. 12
        res[OPENING, 0, i], res[OPENING, 1, i] = phi0, phi1
        d0 = _max(math.sqrt(gx0 * gx0 + y * y), _TINY)  # eqs. 13, 16
        d1 = _max(math.sqrt(gx1 * gx1 + y * y), _TINY)
        g0 = _given_catch(f0 - a0, phi0, d0, c, c[C_MU_MAX], c[C_SIGMA])
        g1 = _given_catch(f1 - a1, phi1, d1, c, c[C_MU_MAX_OPP], c[C_SIGMA_OPP])
        res[GIVEN_CATCH, 0, i], res[GIVEN_CATCH, 1, i] = g0, g1
        r0 = _after_rival(f1, d0, c[C_TAU_MU], tau_ok)
        r1 = _after_rival(f0, d1, c[C_TAU_MU_OPP], tau_ok)
        res[AFTER_RIVAL, 0, i], res[AFTER_RIVAL, 1, i] = r0, r1
        q0 = p0 * g0 + (1.0 - p0) * r0  # eq. 6
        q1 = (1.0 - p0) * g1 + p0 * r1
        res[P_TEAM, 0, i], res[P_TEAM, 1, i] = q0, q1
        res[GSS, 0, i], res[GSS, 1, i] = q0 - q1, q1 - q0  # eq. 3


def reach_rows(bx: FloatArray, by: FloatArray, robots: FloatArray, v: float, omega: float,
               t: FloatArray, heading: FloatArray) -> None:
    """Eq. 8 for every robot (n, 3) and ball position (N,) into ``t`` and ``heading`` (n, N)."""
    for j in range(robots.shape[0]):
        for i in range(bx.shape[0]):
            t[j, i], heading[j, i] = _reach(bx[i], by[i], robots[j, 0], robots[j, 1],
                                            robots[j, 2], v, omega)
