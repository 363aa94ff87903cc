r"""The per-sample work of the `mc-priority` baseline, as one compiled scalar kernel.

Steps 2-3 of :mod:`gsscli.strategies.mc_priority` (the strategy lives in the layer
above; this module takes plain arrays and floats and imports nothing of it): for
each candidate (kick l, heading h) and each of its N normal pairs z, the roll

.. math:: r = \max(\sigma_{r,l} z_0 + \mu_{r,l}, 0),\quad
          \theta = \sigma_{\theta,l} z_1 + (h + \mu_{\theta,l}),\quad
          p = b_0 + r\,(\cos\theta, \sin\theta),

classified, when it leaves the field, by the rules kernel
(:func:`gsscli.model.native.rules_kernel._path`: goal, own goal, out and rep(p)), then
per sample goal, safe, gain, pass, self-pass, value and clear line, and per candidate
the fractions of samples and the mean value.

Bit-identity with the numpy code it replaced (kept as the test oracle in
``tests/strategies/mc_priority_reference.py``): every operation in the numpy code's
order and association; eq. 8 times by :func:`gsscli.model.native.scorer_kernel._reach`;
np.minimum/np.maximum/np.clip by NaN-propagating helpers; the C library's cos, sin,
atan2 and asin (as :mod:`gsscli.model.libm`); the mean value by numpy's pairwise
summation (:func:`_pairwise`) plus the reduction's initial 0. The safety test of a
roll asks the opponents in table order, where the numpy code asked the most-often-near
first: the answer (unsafe if any near opponent is within the radius) is the same.

Compiled by :mod:`gsscli.model.native`; only that package and the tests import this
module. Helpers taking arrays are ``inline="always"`` (no per-call reference counting),
except :func:`_pairwise` (one call per candidate) and the rules kernel's.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.borrow import borrowed
from gsscli.model.native.layout import (
    G_HALF_LENGTH,
    G_HALF_WIDTH,
    K_MU_R,
    K_MU_THETA,
    K_SIGMA_R,
    K_SIGMA_THETA,
    M_CLEAR_X,
    M_HAS_GAIN,
    M_MARGIN,
    M_MIN_GAIN,
    M_OMEGA,
    M_PASS_AHEAD,
    M_RADIUS,
    M_REACH,
    M_V,
    O_BEARING,
    O_CLOSE,
    O_HALF_CONE,
    O_LB,
    O_NEAR,
    O_RHO,
    O_RX,
    O_RY,
    W_ANG,
    W_R,
    W_VALUE,
)
from gsscli.model.native.pairwise import _pairwise
from gsscli.model.native.rules_kernel import GOAL_AGAINST, GOAL_FOR, IN_PLAY, _clip01, _path
from gsscli.model.native.scalar import _inline, _max, _min, _wrap
from gsscli.model.native.scorer_kernel import reach_called as _reach

EXPORTS = {
    # z, kick, heading, kicks, b0, opp, rec, g, consts, opp_work, work, prob, finals, value
    "mc_priority_rows": ("void(f8[:, :, :], i8[:], f8[:], f8[:, :], f8[:], f8[:, :], "
                         "f8[:, :], f8[:], f8[:], f8[:, :], f8[:, :], f8[:, :], f8[:, :, :], "
                         "f8[:])"),
}


@_inline
def _prepare_opponents(bx: float, by: float, opp: FloatArray, radius: float,
                       ow: FloatArray) -> None:
    """Per opponent, once a decision: its offset, distance, bearing and cone from b0.

    A robot within 2 radius + 1 cm of b0 is ``close`` (always tested); the cone's
    half-angle is asin(radius / ρ) + 1e-6 (asin(1) + 1e-6 when close).
    """
    for i in range(opp.shape[0]):
        rx = opp[i, 0] - bx
        ry = opp[i, 1] - by
        rho = math.sqrt(rx * rx + ry * ry)
        close = rho < 2.0 * radius + 0.01
        s = 1.0 if close else radius / _max(rho, 1e-12)
        ow[i, O_RX], ow[i, O_RY], ow[i, O_RHO] = rx, ry, rho
        ow[i, O_BEARING] = math.atan2(ry, rx)
        ow[i, O_HALF_CONE] = (math.asin(s) if -1.0 <= s <= 1.0 else math.nan) + 1e-6
        ow[i, O_CLOSE] = 1.0 if close else 0.0


@_inline
def _near_rolls(ow: FloatArray, radius: float, lo: float, hi: float, longest: float) -> None:
    """Mark in ``ow[:, O_NEAR]`` the opponents that may come within ``radius`` of a roll.

    The candidate's rolls leave b0 at angles in [lo, hi] and are at most ``longest``
    long: an opponent is left out if it is farther than the longest roll + radius + 1 cm,
    or at least its cone's half-angle outside the arc; a close one is always kept.
    """
    mid = 0.5 * (lo + hi)
    half = 0.5 * (hi - lo)
    reach = longest + radius + 0.01
    for i in range(ow.shape[0]):
        off = abs(_wrap(ow[i, O_BEARING] - mid))
        near = off <= half + ow[i, O_HALF_CONE]
        near = near and ow[i, O_RHO] < reach
        near = near or ow[i, O_CLOSE] != 0.0
        ow[i, O_NEAR] = 1.0 if near else 0.0


@_inline
def _clear(bx: float, by: float, cx: float, cy: float, ow: FloatArray, r2: float) -> bool:
    """Whether the roll b0 → (cx, cy) stays at least √r2 from every near opponent centre."""
    dx = cx - bx
    dy = cy - by
    len2 = _max(dx * dx + dy * dy, 1e-18)
    for i in range(ow.shape[0]):
        if ow[i, O_NEAR] == 0.0:
            continue
        rx, ry = ow[i, O_RX], ow[i, O_RY]
        t = _clip01((rx * dx + ry * dy) / len2)  # the roll's nearest point
        ex = rx - t * dx
        ey = ry - t * dy
        if ex * ex + ey * ey < r2:
            return False
    return True


@_inline
def _fastest(px: float, py: float, robots: FloatArray, v: float, omega: float,
             prune: bool) -> float:
    """Smallest eq. 8 time of ``robots`` (n, 3) to (px, py), as np.min over them; inf if n = 0.

    With ``prune``, a robot whose distance term alone (its time's first term, the same
    bits as in :func:`_reach`; the turning term is ≥ 0 when ω_R > 0 and the headings
    are finite) is no less than the best time so far is skipped: its time could not
    lower the minimum.
    """
    t = math.inf
    for i in range(robots.shape[0]):
        dx = px - robots[i, 0]
        dy = py - robots[i, 1]
        if prune and math.sqrt(dx * dx + dy * dy) / v >= t:
            continue
        t = _min(t, _reach(px, py, robots[i, 0], robots[i, 1], robots[i, 2], v, omega)[0])
    return t


@_inline
def _lower(px: float, py: float, which: int, rec: FloatArray,
           kicker: tuple[float, float, float], v: float, margin: float) -> float:
    """Return a lower bound of :func:`_bound`: the smallest distance term |p − x| / v_R + margin."""
    if which == 1:
        dx = px - kicker[0]
        dy = py - kicker[1]
        return math.sqrt(dx * dx + dy * dy) / v + margin
    lo = math.inf
    for i in range(rec.shape[0]):
        dx = px - rec[i, 0]
        dy = py - rec[i, 1]
        lo = _min(lo, math.sqrt(dx * dx + dy * dy) / v)
    return lo + margin


@_inline
def _bound(which: int, px: float, py: float, rec: FloatArray,
           kicker: tuple[float, float, float], v: float, omega: float, margin: float,
           prune: bool) -> float:
    """Return the bound of a pass or self-pass: the fastest receiver's or kicker's time + margin.

    ``which`` 0: the pass (receivers), 1: the self-pass (the kicker's post-kick pose).
    """
    if which == 0:
        return _fastest(px, py, rec, v, omega, prune) + margin
    return _reach(px, py, kicker[0], kicker[1], kicker[2], v, omega)[0] + margin


@_inline
def _opponent_order(px: float, py: float, opp: FloatArray, ow: FloatArray, v: float) -> int:
    """Write the opponents' distance terms into ``ow[:, O_LB]``; return the smallest one's index."""
    first, lb_first = 0, math.inf
    for i in range(opp.shape[0]):
        dx = px - opp[i, 0]
        dy = py - opp[i, 1]
        ow[i, O_LB] = math.sqrt(dx * dx + dy * dy) / v
        if ow[i, O_LB] < lb_first:
            first, lb_first = i, ow[i, O_LB]
    return first


@_inline
def _start(which: int, asked: bool, px: float, py: float, rec: FloatArray,
           kicker: tuple[float, float, float], consts: FloatArray,
           prune: bool) -> tuple[bool, float, bool]:
    """Return a bound's state before the opponents: (still possibly true, value, exact).

    With ``prune`` the value is :func:`_lower`'s (not exact yet), else :func:`_bound`'s.
    """
    v, omega, margin = consts[M_V], consts[M_OMEGA], consts[M_MARGIN]
    if not asked:
        return False, math.nan, True
    if prune:
        x = _lower(px, py, which, rec, kicker, v, margin)
        return x <= math.inf, x, False
    x = _bound(which, px, py, rec, kicker, v, omega, margin, prune)
    return x <= math.inf, x, True


@_inline
def _settle(which: int, ok: bool, x: float, exact: bool, than: float, px: float, py: float,
            rec: FloatArray, kicker: tuple[float, float, float], consts: FloatArray,
            prune: bool) -> tuple[float, bool]:
    """Make a still-true bound exact if its lower value x is ≤ ``than`` (x cannot decide)."""
    if ok and not exact and than >= x:
        return _bound(which, px, py, rec, kicker, consts[M_V], consts[M_OMEGA],
                      consts[M_MARGIN], prune), True
    return x, exact


@_inline
def _beaten(px: float, py: float, asked: tuple[bool, bool], rec: FloatArray,
            kicker: tuple[float, float, float], opp: FloatArray, ow: FloatArray,
            consts: FloatArray, prune: bool) -> tuple[bool, bool]:
    """(pass, self-pass) of a stop point: x <= t_opp for x = the bound of each (:func:`_bound`).

    As numpy's comparison with np.min of the opponents' eq. 8 times (inf if there are
    none): x <= min_i t_i holds iff x <= t_i for every i (false with a NaN), so the
    opponents are asked one by one, the one of smallest distance term first, until
    both are false. With ``prune`` (every time is at least its distance term, the same
    bits as :func:`_reach`'s first term, and rounding is monotone) a bound starts from
    below (:func:`_lower`; then t_i < it means false) and is computed exactly only when
    that cannot decide; an opponent whose distance term is at least every still-true
    bound is skipped. Without opponents a lower value is as good as the exact one
    (both ≤ ∞ unless NaN, and with ``prune`` one is NaN only if the other is).
    """
    ok0, x0, e0 = _start(0, asked[0], px, py, rec, kicker, consts, prune)
    ok1, x1, e1 = _start(1, asked[1], px, py, rec, kicker, consts, prune)
    first = _opponent_order(px, py, opp, ow, consts[M_V])
    for q in range(opp.shape[0]):
        i = first if q == 0 else (q - 1 if q - 1 < first else q)
        lb = ow[i, O_LB]
        x0, e0 = _settle(0, ok0, x0, e0, lb, px, py, rec, kicker, consts, prune)
        x1, e1 = _settle(1, ok1, x1, e1, lb, px, py, rec, kicker, consts, prune)
        if prune and (not ok0 or lb >= x0) and (not ok1 or lb >= x1):
            continue
        t = _reach(px, py, opp[i, 0], opp[i, 1], opp[i, 2], consts[M_V], consts[M_OMEGA])[0]
        x0, e0 = _settle(0, ok0, x0, e0, t, px, py, rec, kicker, consts, prune)
        x1, e1 = _settle(1, ok1, x1, e1, t, px, py, rec, kicker, consts, prune)
        ok0 = ok0 and x0 <= t
        ok1 = ok1 and x1 <= t
        if not (ok0 or ok1):
            break
    return ok0, ok1


@_inline
def _draw(z: FloatArray, j: int, kicks: FloatArray, k: int, h: float,
          work: FloatArray) -> tuple[float, float, float]:
    """Candidate j's rolls (r, angle) into ``work``; their smallest and largest angle, longest r."""
    sr, mr = kicks[K_SIGMA_R, k], kicks[K_MU_R, k]
    st, base = kicks[K_SIGMA_THETA, k], h + kicks[K_MU_THETA, k]
    lo, hi, longest = math.inf, -math.inf, -math.inf
    for s in range(z.shape[1]):
        r = sr * z[j, s, 0]
        r += mr
        r = _max(r, 0.0)
        a = st * z[j, s, 1]
        a += base
        work[W_R, s], work[W_ANG, s] = r, a
        lo = a if s == 0 else _min(lo, a)
        hi = a if s == 0 else _max(hi, a)
        longest = r if s == 0 else _max(longest, r)
    return lo, hi, longest


@_inline
def _asked(code: int, fx: float, bx: float, consts: FloatArray) -> tuple[bool, bool]:
    """(pass_ok, self_ok) of a stop point before safety and times: not a goal, gain, ahead."""
    open_ = code != GOAL_FOR and code != GOAL_AGAINST
    beyond = fx > bx
    gain = fx >= bx + consts[M_MIN_GAIN] if consts[M_HAS_GAIN] != 0.0 else beyond
    self_ok = open_ and gain
    pass_ok = self_ok if consts[M_HAS_GAIN] != 0.0 else open_
    if consts[M_PASS_AHEAD] != 0.0:
        pass_ok = pass_ok and beyond
    return pass_ok, self_ok


@_inline
def _objectives(code: int, cx: float, cy: float, fx: float, fy: float, bx: float, by: float,
                kicker: tuple[float, float, float], opp: FloatArray, rec: FloatArray,
                ow: FloatArray, consts: FloatArray, prune: bool) -> tuple[bool, bool]:
    """(pass, self-pass) of one sample: stop point (fx, fy), roll end or crossing (cx, cy)."""
    pass_ok, self_ok = _asked(code, fx, bx, consts)
    if not (pass_ok or self_ok):
        return False, False
    radius = consts[M_RADIUS]
    if radius > 0 and not _clear(bx, by, cx, cy, ow, radius * radius):
        return False, False
    return _beaten(fx, fy, (pass_ok, self_ok), rec, kicker, opp, ow, consts, prune)


@_inline
def _prunable(heading: FloatArray, opp: FloatArray, rec: FloatArray, omega: float) -> bool:
    """Whether every eq. 8 time is at least its distance term: ω_R > 0, all headings finite."""
    ok = omega > 0.0
    for i in range(heading.shape[0]):
        ok = ok and math.isfinite(heading[i])
    for i in range(opp.shape[0]):
        ok = ok and math.isfinite(opp[i, 2])
    for i in range(rec.shape[0]):
        ok = ok and math.isfinite(rec[i, 2])
    return ok


def mc_priority_rows(z: FloatArray, kick: np.ndarray, heading: FloatArray, kicks: FloatArray,
                     b0: FloatArray, opp: FloatArray, rec: FloatArray, g: FloatArray,
                     consts: FloatArray, opp_work: FloatArray, work: FloatArray,
                     prob: FloatArray, finals: FloatArray, value: FloatArray) -> None:
    """Run steps 2-3 of mc-priority for C candidates × N samples.

    Parameters
    ----------
    z : (C, N, 2) the standard normal pairs; kick (C,), heading (C,) the candidates.
    kicks : (4, K) rows ``K_*`` of the kick table; b0 : (2,) the ball.
    opp : (m, 3) opponents' poses; rec : (n, 3) the receivers' poses.
    g : the rules kernels' field vector (``G_*``); consts : ``M_*``.
    opp_work : (m, 8) and work : (3, N) scratch (``O_*``, ``W_*``).
    prob : (C, 4) written: P(goal), P(pass), P(self-pass), P(clear line).
    finals : (C, N, 2) written: the stop points; value : (C,) written: the mean value.
    """
    # Views without reference counts (:mod:`gsscli.model.native.borrow`): the caller
    # holds every argument for the call.
    z, kick, heading, kicks, b0 = (borrowed(z), borrowed(kick), borrowed(heading),
                                   borrowed(kicks), borrowed(b0))
    opp, rec, g, consts = borrowed(opp), borrowed(rec), borrowed(g), borrowed(consts)
    opp_work, work, prob = borrowed(opp_work), borrowed(work), borrowed(prob)
    finals, value = borrowed(finals), borrowed(value)
    c, n = z.shape[0], z.shape[1]
    bx, by = b0[0], b0[1]
    hl, hw = g[G_HALF_LENGTH], g[G_HALF_WIDTH]
    reach, clear_x = consts[M_REACH], consts[M_CLEAR_X]
    radius = consts[M_RADIUS]
    prune = _prunable(heading, opp, rec, consts[M_OMEGA])
    if radius > 0:
        _prepare_opponents(bx, by, opp, radius, opp_work)
    for j in range(c):
        h = heading[j]
        lo, hi, longest = _draw(z, j, kicks, kick[j], h, work)
        if radius > 0:
            _near_rolls(opp_work, radius, lo, hi, longest)
        # The kicker pivots about the ball: after the kick it stands behind b0 facing h.
        kicker = (bx - reach * math.cos(h), by - reach * math.sin(h), h)
        goals, passes, selfs, clears = 0, 0, 0, 0
        for s in range(n):
            r, a = work[W_R, s], work[W_ANG, s]
            x = math.cos(a)
            x *= r
            x += bx
            y = math.sin(a)
            y *= r
            y += by
            # In the field: in play (no call); else the rules kernel's goal and rep().
            code, cx, cy, fx, fy = IN_PLAY, x, y, x, y
            if not (abs(x) <= hl and abs(y) <= hw):
                code, _, cx, cy, fx, fy = _path(bx, by, x, y, g)
            finals[j, s, 0], finals[j, s, 1] = fx, fy
            passed, selfp = _objectives(code, cx, cy, fx, fy, bx, by, kicker, opp, rec,
                                        opp_work, consts, prune)
            goals += code == GOAL_FOR
            passes += passed
            selfs += selfp
            clears += fx > clear_x and code != GOAL_AGAINST
            val = fx
            if code == GOAL_FOR:
                val = hl + 1.0
            elif code == GOAL_AGAINST:
                val = -hl - 5.0
            work[W_VALUE, s] = val
        prob[j, 0], prob[j, 1] = float(goals) / n, float(passes) / n
        prob[j, 2], prob[j, 3] = float(selfs) / n, float(clears) / n
        value[j] = (0.0 + _pairwise(work[W_VALUE], 0, n)) / n
