"""The compiled scorer and the obstacle walk against straightforward references (issue 12).

The library keeps one implementation of each computation, written for speed (the
scorer a compiled loop, gsscli/model/native). The references below are the plain
formulas of ``spec/gss.md`` as they stood before that work, kept here only; the fast
code must give the very same bits over random situations, including robots on the
ball, balls in a goal or on a goal centre, teams of different sizes and many
positions. The vectorised offset walk of the numpy kick choice (now the oracle of the
compiled one, tests/model/dribble_reference.py) is checked against the plain walk.

The arc tangent of eqs. 8, 11 and 12 is the kernels' own (``scalar._atan2``,
since the seventh round of issue 12), not the C library's: :func:`own_atan2` writes the
same operations in numpy, so that the bits can still be compared; that the arc tangent
itself is within 3 ulp of the C library's is tested in tests/model/test_native.py.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gsscli.model.geometry import FloatArray, norm2, wrap
from gsscli.model.native import scalar as sk
from gsscli.model.scoring import ModelContext, gss, gss_values, reach_times
from tests.model import dribble_reference


def own_atan2(y: FloatArray, x: FloatArray) -> FloatArray:
    """The kernels' arc tangent (:func:`gsscli.model.native.scalar._atan2`) in numpy.

    Each operation is an IEEE one (or a select), so numpy gives the kernel's bits.
    """
    y, x = np.broadcast_arrays(np.asarray(y, dtype=float), np.asarray(x, dtype=float))
    ax, ay = np.abs(x), np.abs(y)
    steep = ay > ax
    big, small = np.where(steep, ay, ax), np.where(steep, ax, ay)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = small / big
        reduced = t > sk._TAN_PI_8
        u = np.where(reduced, (t - 1.0) / (t + 1.0), t)
        z = u * u
        p = (((sk._P0 * z + sk._P1) * z + sk._P2) * z + sk._P3) * z + sk._P4
        q = ((((z + sk._Q0) * z + sk._Q1) * z + sk._Q2) * z + sk._Q3) * z + sk._Q4
        r = u + u * (z * p / q)
    r = r + np.where(reduced, sk._PI_4, 0.0)
    r = np.where(steep, sk._PI_2 - r, r)
    west = np.copysign(1.0, x) < 0.0
    r = np.where(west, np.pi - r, r)
    r = np.where(big == 0.0, np.where(west, np.pi, 0.0), r)
    r = r + (x - x) + (y - y)
    return np.copysign(r, y)


def _reference_gss(ctx: ModelContext, ball: FloatArray, own: FloatArray,
                   opp: FloatArray) -> dict[str, FloatArray]:
    """Eqs. 3–16, one array expression per term (the pre-issue-12 scorer)."""
    geo = ctx.geo
    rows = np.arange(len(ball))

    def reach(robots: FloatArray) -> tuple[FloatArray, FloatArray]:  # eq. 8
        dx = ball[None, :, 0] - robots[:, 0:1]
        dy = ball[None, :, 1] - robots[:, 1:2]
        dist = norm2(dx, dy)
        heading = np.where(dist < 1e-9, robots[:, 2:3], own_atan2(dy, dx))
        return dist / ctx.v + np.abs(wrap(heading - robots[:, 2:3])) / ctx.omega, heading

    def bearing(goal_x: float, attack: float) -> FloatArray:
        dx, dy = goal_x - ball[:, 0], -ball[:, 1]
        return np.where((dx == 0.0) & (dy == 0.0), attack, own_atan2(dy, dx))

    def opening(goal_x: float) -> FloatArray:
        a1 = own_atan2(geo.half_goal - ball[:, 1], goal_x - ball[:, 0])
        a2 = own_atan2(-geo.half_goal - ball[:, 1], goal_x - ball[:, 0])
        return np.abs(wrap(a1 - a2))

    def given_catch(t_f: FloatArray, t_a: FloatArray, phi: FloatArray, d: FloatArray,
                    mu: float, sigma: float) -> FloatArray:  # eqs. 9, 12, 13
        margin = t_f - t_a
        now = (np.clip(margin / ctx.t_hold, 0.0, 1.0) * np.clip(phi / sigma, 0.0, 1.0)
               * (mu >= d))
        later = np.clip(ctx.nu1 * margin * mu / d, 0.0, 1.0)
        return now + (1.0 - now) * later

    def after_rival(t_fr: FloatArray, mu: float, d: FloatArray) -> FloatArray:  # eq. 16
        with np.errstate(divide="ignore"):
            v = np.clip(ctx.tau * mu / (t_fr * d), 0.0, 1.0)
        return np.where(t_fr > 0.0, v, 1.0)

    t_own, h_own = reach(own)
    t_opp, h_opp = reach(opp)
    i_c, j_c = np.argmin(t_own, axis=0), np.argmin(t_opp, axis=0)
    t_c, t_co = t_own[i_c, rows], t_opp[j_c, rows]
    tot = t_c + t_co
    p_catch = np.where(tot > 0.0, t_co / np.where(tot > 0.0, tot, 1.0), 0.5)  # eq. 7
    t_f, t_fo = np.maximum(0.0, t_co - t_c), np.maximum(0.0, t_c - t_co)  # eq. 10
    t_a = np.abs(wrap(h_own[i_c, rows] - bearing(geo.half_length, 0.0))) / ctx.omega
    t_ao = np.abs(wrap(h_opp[j_c, rows] - bearing(-geo.half_length, np.pi))) / ctx.omega
    phi_opp, phi_own = opening(geo.half_length), opening(-geo.half_length)
    d_opp = np.maximum(norm2(geo.half_length - ball[:, 0], ball[:, 1]), 1e-12)
    d_own = np.maximum(norm2(geo.half_length + ball[:, 0], ball[:, 1]), 1e-12)
    ooo = given_catch(t_f, t_a, phi_opp, d_opp, ctx.mu_max, ctx.sigma_theta)
    ooa = after_rival(t_fo, ctx.mu_max, d_opp)
    oao = given_catch(t_fo, t_ao, phi_own, d_own, ctx.mu_max_opp, ctx.sigma_theta_opp)
    oaw = after_rival(t_f, ctx.mu_max_opp, d_own)
    p_own = p_catch * ooo + (1.0 - p_catch) * ooa  # eq. 6
    p_opp = (1.0 - p_catch) * oao + p_catch * oaw
    between_posts = np.abs(ball[:, 1]) < geo.half_goal  # eq. 4: beyond a goal line
    in_goal = ((ball[:, 0] > geo.half_length) & between_posts).astype(np.int8) - (
        (ball[:, 0] < -geo.half_length) & between_posts).astype(np.int8)
    scored = in_goal != 0
    p_own = np.where(in_goal == 1, 1.0, np.where(scored, 0.0, p_own))  # eq. 4
    p_opp = np.where(in_goal == -1, 1.0, np.where(scored, 0.0, p_opp))
    out = {"p_catch": p_catch, "t_catch": t_c, "t_catch_opp": t_co, "t_free": t_f,
           "t_free_opp": t_fo, "t_align": t_a, "t_align_opp": t_ao, "opening": phi_opp,
           "opening_opp": phi_own, "own_after_own": ooo, "own_after_opp": ooa,
           "opp_after_opp": oao, "opp_after_own": oaw}
    out = {k: np.where(scored, np.nan, v) for k, v in out.items()}
    out.update(gss=p_own - p_opp, p_own=p_own, p_opp=p_opp, catcher=i_c, catcher_opp=j_c,
               in_goal=in_goal)
    return out


def _random_robots(rng: np.random.Generator, n: int) -> FloatArray:
    return np.column_stack([rng.uniform(-3.0, 3.0, n), rng.uniform(-2.1, 2.1, n),
                            rng.uniform(-7.0, 7.0, n)])


@pytest.mark.parametrize("seed", range(12))
def test_scorer_gives_the_reference_bits(ctx: ModelContext, seed: int) -> None:
    rng = np.random.default_rng(seed)
    own = _random_robots(rng, int(rng.integers(1, 6)))
    opp = _random_robots(rng, int(rng.integers(1, 6)))
    n = int(rng.choice([1, 7, 1153, 2049, 5000]))  # one chunk, and several
    ball = rng.uniform([-3.3, -2.3], [3.3, 2.3], (n, 2))
    special = np.array([[2.7, 0.0], [-2.7, 0.0], [2.8, 0.1], [-2.9, -0.2], own[0, :2],
                        opp[-1, :2]])
    ball[: min(n, len(special))] = special[: min(n, len(special))]
    if seed % 3 == 0:  # a coarse lattice: zeros; a robot twice: exact ties (the first wins)
        ball = np.round(ball, 1)
        own[:, :2], opp[:, :2] = np.round(own[:, :2], 1), np.round(opp[:, :2], 1)
        own, opp = np.vstack([own, own[:1]]), np.vstack([opp[-1:], opp])
    if seed % 3 == 1:  # both teams on the ball: p_catch = 0.5
        opp[-1, :2] = own[0, :2]
    if seed % 4 == 1:  # another context: the rivals' kicks, other constants
        ctx = dataclasses.replace(ctx, mu_max_opp=1.1, sigma_theta_opp=0.4, tau=0.7,
                                  nu1=0.9, t_hold=1.5)
    got = gss(ctx, ball, own, opp)
    ref = _reference_gss(ctx, ball, own, opp)
    for name, want in ref.items():
        np.testing.assert_array_equal(getattr(got, name), want, err_msg=name, strict=True)
    # the decision's GSS-only path (gss_rows): the same bits, eq. 4's ±1 too
    np.testing.assert_array_equal(gss_values(ctx, ball, own, opp), ref["gss"], strict=True)


def test_no_positions_give_empty_terms(ctx: ModelContext) -> None:
    own, opp = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0.0, np.pi]])
    got = gss(ctx, np.empty((0, 2)), own, opp)
    for name, want in _reference_gss(ctx, np.empty((0, 2)), own, opp).items():
        np.testing.assert_array_equal(getattr(got, name), want, err_msg=name, strict=True)
    assert gss_values(ctx, np.empty((0, 2)), own, opp).shape == (0,)
    t, heading = reach_times(ctx, np.empty((0, 2)), own)
    assert t.shape == heading.shape == (1, 0)


def _reference_first_free_offset(base: FloatArray, cos_hw: FloatArray, beta: FloatArray,
                                 step: float, n_steps: int) -> np.ndarray:
    """Eq. 20's detour search, one opponent's run after another (pre-issue-12)."""
    n_o, n_b = cos_hw.shape
    lo = np.empty((n_o, n_b), dtype=np.int64)
    hi = np.empty((n_o, n_b), dtype=np.int64)
    for o in range(n_o):
        w = dribble_reference.c_acos(np.clip(cos_hw[o], -1.0, 1.0))
        centre = wrap(beta[o] + np.pi - base)
        none = cos_hw[o] >= 1.0
        lo[o] = np.where(none, 1, np.floor((centre - w) / step).astype(np.int64) + 1)
        hi[o] = np.where(none, 0, np.ceil((centre + w) / step).astype(np.int64) - 1)
    up, down = np.ones(n_b, dtype=np.int64), -np.ones(n_b, dtype=np.int64)
    for _ in range(n_o):
        for o in range(n_o):
            up = np.where((up >= lo[o]) & (up <= hi[o]), hi[o] + 1, up)
            down = np.where((down >= lo[o]) & (down <= hi[o]), lo[o] - 1, down)
    up_ok, down_ok = up <= n_steps, -down <= n_steps
    return np.where(up_ok & (~down_ok | (up <= -down)), up, np.where(down_ok, down, 0))


@pytest.mark.parametrize("seed", range(8))
def test_detour_search_gives_the_reference_offsets(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    n_o, n_b = int(rng.integers(1, 7)), int(rng.integers(1, 400))
    base = rng.uniform(-np.pi, np.pi, n_b)
    beta = rng.uniform(-np.pi, np.pi, (n_o, n_b))
    cos_hw = rng.uniform(-1.2, 1.3, (n_o, n_b))
    cos_hw[rng.random((n_o, n_b)) < 0.1] = -2.0  # an opponent on the point
    step, n_steps = np.radians(rng.choice([5.0, 7.0, 20.0])), int(rng.choice([3, 18, 25]))
    got = dribble_reference._first_free_offset(base, cos_hw, beta, step, n_steps)
    want = _reference_first_free_offset(base, cos_hw, beta, step, n_steps)
    np.testing.assert_array_equal(got, want)
    assert (got != 0).any() and (got < 0).any()  # both sides are exercised
