"""The scorer's inner pass (eqs. 6–16) and eq. 8, as kernels compiled to machine code.

Positions are taken in blocks of :data:`_BLOCK`. For each block, :func:`_angle_pass`
computes what needs an arc tangent — eq. 8's time and arrival heading for every robot
of both teams, eq. 11's bearing and eq. 12's opening of both goals — in loops over the
positions that have no branches, so that LLVM vectorises them; then one loop over the
block's positions takes both teams' terms in the order of ``spec/gss.md`` (items
1–10). The arithmetic is the numpy pass's it replaced, step for step and in the same
association, tested against the plain formulas in ``tests/model/test_fast_paths.py``.

**The arc tangent is our own** (:func:`gsscli.model.native.scalar._atan2`, Cephes'
rational approximation), not the C library's: the C library's ``atan2`` is a call
LLVM cannot vectorise, and at 14 calls per position it capped the scorer at ~3 M
positions/s. Ours is within a few ulp of the C library's (tests/model/test_native.py);
the GSS it gives differs from the C library's by at most ~1e-14 (none of the shipped
tournaments' matches changed: docs/performance.md, "Seventh round"). Being plain IEEE
arithmetic (no fused multiply-add: Numba's code is compiled without fast-math), it
gives the same bits at every CPU level and vector width, and with every C library.
``sqrt`` (exact) and ``floor`` (exact) are the C library's or the CPU's.

Compiled by :mod:`gsscli.model.native` (ahead of time, or by Numba's JIT as a fallback);
only that package imports this module.
"""

from __future__ import annotations

import math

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
    ROWS,
)
from gsscli.model.native.scalar import (
    _PI,
    _atan2,
    _inline,
    _jit,
    _max_v,
    _min_v,
    _wrap,
)

_AT_BALL = 1e-9  # below this distance a robot is "at the ball": no turning term (eq. 8)
_TINY = 1e-12
EXPORTS = {
    # res and catcher contiguous (``::1``): the terms' loop stores to them on vectors
    "score_rows": ("void(f8[:], f8[:], f8[:, :], f8[:, :], f8[:], f8[:, :, ::1], i8[:, ::1], "
                   "i1[:])"),
    "gss_rows": "void(f8[:], f8[:], f8[:, :], f8[:, :], f8[:], f8[:, :, ::1])",
    "reach_rows": "void(f8[:], f8[:], f8[:, :], f8, f8, f8[:, :], f8[:, :])",
    # contiguous arrays (``::1``): a loop over any-layout ones is not vectorised
    "own_atan2_rows": "void(f8[::1], f8[::1], f8[::1])",
}


@_inline
def _reach(bx: float, by: float, x: float, y: float, theta: float, v: float,
           omega: float) -> tuple[float, float]:
    """Eq. 8: a robot's time to the ball, and its heading when it arrives.

    t = |b − x| / v_R + |wrap(angle(b − x) − θ)| / ω_R; a robot already at the ball
    keeps its heading θ (no turning term).
    """
    dx = bx - x
    dy = by - y
    heading = _atan2(dy, dx)
    dist = math.sqrt(dx * dx + dy * dy)
    heading = theta if dist < _AT_BALL else heading
    return dist / v + abs(_wrap(heading - theta)) / omega, heading


#: Eq. 8 again, the same function compiled as a call rather than inlined, for
#: mc-priority's kernel: inlined at Numba's level into its many inlined helpers, it
#: doubled the kernels' build time (45 s against 25 s) for no measurable gain there.
reach_called = _jit(_reach.py_func)


@_inline
def _bearing(gx: float, by: float, attack: float) -> float:
    """Eq. 11: direction from the ball to the attacked goal's centre (``attack`` on it)."""
    a = _atan2(-by, gx)
    return attack if (gx == 0.0 and by == 0.0) else a


@_inline
def _opening(gx: float, by: float, half_goal: float) -> float:
    """Eq. 12: the opening angle between the goal posts, seen from the ball."""
    return abs(_wrap(_atan2(half_goal - by, gx) - _atan2(-half_goal - by, gx)))


@_inline
def _given_catch(margin: float, opening: float, d: float, t_hold: float, nu1: float,
                 mu_max: float, sigma: float) -> float:
    """Eqs. 9, 12, 13: P(team scores | its catcher gets the ball).

    ``margin`` is t_f − t_a; its lower clip 0 is taken once here, since both factors
    that use it grow with it. Selects only, no branch (the terms' loop runs on vectors).
    """
    margin = _max_v(margin, 0.0)
    now = _min_v(margin / t_hold, 1.0)  # eq. 12: time to shoot before a rival
    now = now * _min_v(opening / sigma, 1.0)  # eq. 12: goal wide vs kick spread
    now = 0.0 if mu_max < d else now  # eq. 12: step u, the goal is within reach
    later = _min_v(margin * nu1 * mu_max / d, 1.0)  # eq. 13
    return now + (1.0 - now) * later  # eq. 9


@_inline
def _after_rival(t_free_rival: float, d: float, tau_mu: float, tau_ok: bool) -> float:
    """Eqs. 14–16: P(team scores later | the rival catches) = τ·μ_max / (t'_f · d), clipped.

    1 when the rival has no free time (τ·μ_max / 0 = ∞ clips to 1 by itself when
    τ·μ_max > 0; ``tau_ok`` is whether both teams' τ·μ_max are > 0).
    """
    out = _min_v(tau_mu / (t_free_rival * d), 1.0)  # eq. 16
    if not tau_ok:
        out = _max_v(out, 0.0) if t_free_rival > 0.0 else 1.0
    return out


#: Ball positions per block: the angle passes' rows stay in the L1 cache.
_BLOCK = 256


@_jit
def _angle_pass(bx: FloatArray, by: FloatArray, lo: int, cnt: int, rob: FloatArray,
                c: FloatArray, px: FloatArray, py: FloatArray, t: FloatArray, h: FloatArray,
                ang: FloatArray) -> None:
    """Eq. 8 for every robot and eqs. 11–12's angles, for positions lo … lo + cnt − 1.

    Loops over positions innermost and without branches, so that LLVM vectorises
    them (with the own :func:`_atan2`). Rows of ``t``/``h``: own robots, then opponents;
    rows of ``ang``: the bearings (eq. 11) and openings (eq. 12) of both teams.
    """
    v, om = c[C_V], c[C_OMEGA]
    # Copies into contiguous buffers first: the exported bx, by are any-layout arrays
    # (strided views of the (N, 2) positions), and LLVM does not vectorise loads of an
    # unknown stride (the scorer ran at 3.8 M/s instead of 6.4 M/s on x86-64-v2).
    xs, ys = bx[lo:lo + cnt], by[lo:lo + cnt]  # views: no negative-index checks in the loop
    for k in range(cnt):
        px[k] = xs[k]
        py[k] = ys[k]
    for j in range(rob.shape[0]):
        x, y, th = rob[j, 0], rob[j, 1], rob[j, 2]
        for k in range(cnt):
            t[j, k], h[j, k] = _reach(px[k], py[k], x, y, th, v, om)
    hl, hg = c[C_HALF_LENGTH], c[C_HALF_GOAL]
    for k in range(cnt):
        y = py[k]
        gx0, gx1 = hl - px[k], -hl - px[k]
        ang[0, k] = _bearing(gx0, y, 0.0)
        ang[1, k] = _bearing(gx1, y, _PI)
        ang[2, k] = _opening(gx0, y, hg)
        ang[3, k] = _opening(gx1, y, hg)


@_jit
def _catchers(t: FloatArray, h: FloatArray, lo: int, hi: int, cnt: int, sel: FloatArray,
              team: int) -> None:
    """Eq. 8's catcher among rows lo … hi − 1 of ``t``, for the block's cnt positions.

    The first of least time on a tie (as the numpy code's argmin: the running least
    time is what the next row compares with), written to ``sel`` at
    [(3·team + q)·B + k], B = :data:`_BLOCK`: its time (q = 0), its heading (1) and
    its row (2; an integer, exact in a float64). The positions innermost, selects
    only, rows at constant distances, so that the loop runs on vectors.
    """
    b = _BLOCK
    at = 3 * team * b
    least = 6 * b  # the running least time, after the two teams' rows
    for k in range(cnt):
        sel[at + k] = t[lo, k]
        sel[at + b + k] = h[lo, k]
        sel[at + 2 * b + k] = float(lo)
        sel[least + k] = t[lo, k]
    for j in range(lo + 1, hi):
        for k in range(cnt):
            tj = t[j, k]
            take = tj < sel[least + k]
            sel[at + k] = tj if take else sel[at + k]
            sel[at + b + k] = h[j, k] if take else sel[at + b + k]
            sel[at + 2 * b + k] = float(j) if take else sel[at + 2 * b + k]
            sel[least + k] = _min_v(sel[least + k], tj)


@_jit
def _terms(cnt: int, px: FloatArray, py: FloatArray, ang: FloatArray, sel: FloatArray,
           c: FloatArray, tau_ok: bool, blk: FloatArray) -> None:
    """Eqs. 3, 6, 7, 9–16 for the block's positions, both teams, into ``blk``.

    ``blk`` holds row r, column col of ``res`` at [(2r + col)·B + k], B = :data:`_BLOCK`.
    The positions' loop has no branch and no call, and all rows are at constant
    distances in one buffer, so that it runs on vectors; the operations are the ones
    of ``spec/gss.md``'s items 1–10, in its order.
    """
    hl, om = c[C_HALF_LENGTH], c[C_OMEGA]
    t_hold, nu1 = c[C_T_HOLD], c[C_NU1]
    mu0, mu1, sig0, sig1 = c[C_MU_MAX], c[C_MU_MAX_OPP], c[C_SIGMA], c[C_SIGMA_OPP]
    tau0, tau1 = c[C_TAU_MU], c[C_TAU_MU_OPP]
    b = _BLOCK
    for k in range(cnt):
        x, y = px[k], py[k]
        t0, h0, t1, h1 = sel[k], sel[b + k], sel[3 * b + k], sel[4 * b + k]  # eq. 8
        blk[2 * CATCH * b + k], blk[(2 * CATCH + 1) * b + k] = t0, t1
        tot = t0 + t1  # eq. 7
        p0 = t1 / tot if tot > 0.0 else 0.5
        blk[2 * P_CATCH * b + k], blk[(2 * P_CATCH + 1) * b + k] = p0, 1.0 - p0
        f0, f1 = _max_v(0.0, t1 - t0), _max_v(0.0, t0 - t1)  # eq. 10
        blk[2 * FREE * b + k], blk[(2 * FREE + 1) * b + k] = f0, f1
        gx0, gx1 = hl - x, -hl - x  # goal centre − ball, x: own team attacks +x
        a0 = abs(_wrap(h0 - ang[0, k])) / om  # eq. 11
        a1 = abs(_wrap(h1 - ang[1, k])) / om
        blk[2 * ALIGN * b + k], blk[(2 * ALIGN + 1) * b + k] = a0, a1
        phi0, phi1 = ang[2, k], ang[3, k]  # eq. 12
        blk[2 * OPENING * b + k], blk[(2 * OPENING + 1) * b + k] = phi0, phi1
        d0 = _max_v(math.sqrt(gx0 * gx0 + y * y), _TINY)  # eqs. 13, 16
        d1 = _max_v(math.sqrt(gx1 * gx1 + y * y), _TINY)
        g0 = _given_catch(f0 - a0, phi0, d0, t_hold, nu1, mu0, sig0)
        g1 = _given_catch(f1 - a1, phi1, d1, t_hold, nu1, mu1, sig1)
        blk[2 * GIVEN_CATCH * b + k], blk[(2 * GIVEN_CATCH + 1) * b + k] = g0, g1
        r0 = _after_rival(f1, d0, tau0, tau_ok)
        r1 = _after_rival(f0, d1, tau1, tau_ok)
        blk[2 * AFTER_RIVAL * b + k], blk[(2 * AFTER_RIVAL + 1) * b + k] = r0, r1
        q0 = p0 * g0 + (1.0 - p0) * r0  # eq. 6
        q1 = (1.0 - p0) * g1 + p0 * r1
        blk[2 * P_TEAM * b + k], blk[(2 * P_TEAM + 1) * b + k] = q0, q1
        blk[2 * GSS * b + k], blk[(2 * GSS + 1) * b + k] = q0 - q1, q1 - q0  # eq. 3


@_jit
def _copy_row(blk: FloatArray, row: int, dst: FloatArray) -> None:
    """Copy row ``row`` of the block buffer (:func:`_terms`) into ``dst`` (a view, len ≤ B).

    Indexed from 0 through the view: an index ``lo + k`` would get a negative-index
    check on every access (Numba cannot know lo ≥ 0), and the loop would not vectorise.
    """
    at = row * _BLOCK
    for k in range(dst.shape[0]):
        dst[k] = blk[at + k]


@_jit
def _store(lo: int, cnt: int, n: int, blk: FloatArray, sel: FloatArray, res: FloatArray,
           catcher: np.ndarray) -> None:
    """Copy the block's terms (:func:`_terms`) and catchers into ``res`` and ``catcher``."""
    for r in range(res.shape[0]):
        for col in range(2):
            _copy_row(blk, 2 * r + col, res[r, col, lo:lo + cnt])
    for k in range(cnt):
        catcher[0, lo + k] = int(sel[2 * _BLOCK + k])
        catcher[1, lo + k] = int(sel[5 * _BLOCK + k]) - n


@_jit
def _rows(bx: FloatArray, by: FloatArray, own: FloatArray, opp: FloatArray, c: FloatArray,
          res: FloatArray, catcher: np.ndarray, in_goal: np.ndarray, full: bool) -> None:
    """:func:`score_rows` (``full``), or :func:`gss_rows` (the GSS row alone, into res[0, 0])."""
    n, m = own.shape[0], opp.shape[0]
    gss_at = GSS if full else 0  # the GSS row of ``res``
    rob = np.empty((n + m, 3))
    rob[:n] = own
    rob[n:] = opp
    t = np.empty((n + m, _BLOCK))
    h = np.empty((n + m, _BLOCK))
    ang = np.empty((4, _BLOCK))
    px = np.empty(_BLOCK)
    py = np.empty(_BLOCK)
    sel = np.empty(7 * _BLOCK)  # per team: the catcher's time, heading, row (:func:`_catchers`)
    blk = np.empty(2 * ROWS * _BLOCK)  # the block's terms (:func:`_terms`)
    hl, hg = c[C_HALF_LENGTH], c[C_HALF_GOAL]
    tau_ok = min(c[C_TAU_MU], c[C_TAU_MU_OPP]) > 0.0
    for lo in range(0, bx.shape[0], _BLOCK):
        cnt = min(_BLOCK, bx.shape[0] - lo)
        _angle_pass(bx, by, lo, cnt, rob, c, px, py, t, h, ang)  # eqs. 8, 11, 12
        _catchers(t, h, 0, n, cnt, sel, 0)  # eq. 8
        _catchers(t, h, n, n + m, cnt, sel, 1)
        _terms(cnt, px, py, ang, sel, c, tau_ok, blk)
        if full:
            _store(lo, cnt, n, blk, sel, res, catcher)
        else:
            _copy_row(blk, 2 * GSS, res[0, 0, lo:lo + cnt])
        for k in range(cnt):
            i = lo + k
            x, y = px[k], py[k]
            goal = 1 if (x > hl and abs(y) < hg) else (-1 if (x < -hl and abs(y) < hg) else 0)
            if full:
                in_goal[i] = goal
            if goal != 0:  # eq. 4
                q0, q1 = (1.0, 0.0) if goal == 1 else (0.0, 1.0)
                if full:
                    for row in range(P_TEAM):
                        res[row, 0, i] = np.nan
                        res[row, 1, i] = np.nan
                    res[P_CATCH, 0, i] = np.nan
                    res[P_TEAM, 0, i], res[P_TEAM, 1, i] = q0, q1
                res[gss_at, 0, i] = q0 - q1


def score_rows(bx: FloatArray, by: FloatArray, own: FloatArray, opp: FloatArray, c: FloatArray,
               res: FloatArray, catcher: np.ndarray, in_goal: np.ndarray) -> None:
    """Eqs. 3–16 for N ball positions into ``res`` (ROWS, 2, N), ``catcher``, ``in_goal``.

    ``own`` (n, 3) and ``opp`` (m, 3) are poses, n, m ≥ 1; ``c`` the constants
    (``C_*``). Column 0 of each row is the own team's term, column 1 the opponents'.
    Eq. 4: a ball beyond a goal line between the posts (``in_goal`` +1 in the attacked
    goal, −1 in the own one, else 0) decides the segment: P(own) = 1 and P(opp) = 0 or
    the reverse, GSS ±1, the terms of eqs. 7–16 NaN (the catchers, the opponents'
    P(catch) and GSS row as computed).

    Per block of positions: the angles (:func:`_angle_pass`), each team's catcher
    (:func:`_catchers`) and the terms (:func:`_terms`), each a loop over the positions
    on vectors; then eq. 4 where a ball is in a goal.
    """
    _rows(bx, by, own, opp, c, res, catcher, in_goal, True)


def gss_rows(bx: FloatArray, by: FloatArray, own: FloatArray, opp: FloatArray, c: FloatArray,
             out: FloatArray) -> None:
    """Write the GSS alone (eqs. 3–16, eq. 4) for N ball positions into ``out`` (1, 1, N).

    :func:`score_rows`'s GSS row, the same bits, without storing the other terms (a
    decision needs only the GSS of its points).
    """
    _rows(bx, by, own, opp, c, out, np.empty((2, 0), dtype=np.int64), np.empty(0, dtype=np.int8),
          False)


def reach_rows(bx: FloatArray, by: FloatArray, robots: FloatArray, v: float, omega: float,
               t: FloatArray, heading: FloatArray) -> None:
    """Eq. 8 for every robot (n, 3) and ball position (N,) into ``t`` and ``heading`` (n, N)."""
    for j in range(robots.shape[0]):
        for i in range(bx.shape[0]):
            t[j, i], heading[j, i] = _reach(bx[i], by[i], robots[j, 0], robots[j, 1],
                                            robots[j, 2], v, omega)


def own_atan2_rows(y: FloatArray, x: FloatArray, out: FloatArray) -> None:
    """``out[i] = _atan2(y[i], x[i])`` (the scorer's arc tangent, for ``gss bench``)."""
    for i in range(x.shape[0]):
        out[i] = _atan2(y[i], x[i])
