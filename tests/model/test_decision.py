"""The decision map (eqs. 17–21): kicks per point, filters, feasibility, the choice."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
from gsscli.model.decision import decide
from gsscli.model.dribble import KickArrays, kick_per_point
from gsscli.model.filters import _angular_kernel, gaussian_filter
from gsscli.model.geometry import point_segment_distance
from gsscli.model.native import kernels
from gsscli.model.possession import Possession
from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, IN_PLAY, OUT
from gsscli.model.scoring import ModelContext, gss, make_context
from gsscli.model.team import TeamContext

KICKS = KickArrays.from_table(default_kick_table())
PARAMS = ModelParams()
TEAM = TeamContext()  # its model is the `ctx` fixture's
NAMES = list(KICKS.names)


def test_eq20_straight_axis_no_dribble_for_a_point_at_the_kick_distance(
    ctx: ModelContext,
) -> None:
    # Robot at the ball facing +x; a point 2.2 m straight ahead is the forward kick's
    # mean: no walk, no turn.
    c = kick_per_point(
        ctx, PARAMS, KICKS, np.zeros(2), 0.0, np.array([[2.2, 0.0]]), np.empty((0, 3))
    )
    kick, t_d, spot = c.kick, c.dribble_time, c.spot
    assert NAMES[kick[0]] == "forward"
    assert t_d[0] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(spot[0], [0.0, 0.0], atol=1e-12)


def test_eq19_picks_the_kick_of_least_dribbling_time(ctx: ModelContext) -> None:
    # Point 1 m straight ahead (eq. 20, v = 0.4 m/s, ω = 120°/s):
    #   forward       |1 − 2.2| / 0.4                  = 3.0 s
    #   soft-forward  |1 − 0.6| / 0.4                  = 1.0 s
    #   head-left     |1 − 1.2| / 0.4 + 75° / 120°/s   = 0.5 + 0.625 = 1.125 s
    #   side-left     |1 − 0.7| / 0.4 + 90° / 120°/s   = 0.75 + 0.75 = 1.5 s
    c = kick_per_point(
        ctx, PARAMS, KICKS, np.zeros(2), 0.0, np.array([[1.0, 0.0]]), np.empty((0, 3))
    )
    kick, t_d, rot = c.kick, c.dribble_time, c.rotation
    assert NAMES[kick[0]] == "soft-forward"
    assert t_d[0] == pytest.approx(1.0)
    assert rot[0] == pytest.approx(0.0)


def test_eq20_turn_uses_the_kick_angle(ctx: ModelContext) -> None:
    # Point 1.2 m to the left (+y): head-left (μ_θ = 75°) needs heading 15°, a 15° turn
    # = 0.125 s and no walk; side-left (90°) needs no turn but walks 0.5 m = 1.25 s.
    c = kick_per_point(
        ctx, PARAMS, KICKS, np.zeros(2), 0.0, np.array([[0.0, 1.2]]), np.empty((0, 3))
    )
    kick, t_d, rot = c.kick, c.dribble_time, c.rotation
    assert NAMES[kick[0]] == "head-left"
    assert t_d[0] == pytest.approx(0.125)
    assert rot[0] == pytest.approx(math.radians(15))


def _blocked(spot: np.ndarray, p: np.ndarray, opp: np.ndarray, radius: float) -> bool:
    d = point_segment_distance(opp[:, :2], spot[None, :], p[None, :])
    return bool(np.any(d < radius))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)), min_size=1, max_size=4),
    st.floats(-math.pi, math.pi),
)
def test_obstacle_avoiding_axis_agrees_with_brute_force(
    opps: list[tuple[float, float]], theta0: float
) -> None:
    """The analytic blocking cones give the same axis as checking every candidate axis
    by point–segment distances: the chosen axis is free, and every axis tried before it
    (0, +δ, −δ, +2δ, …) is blocked."""
    ctx = make_context(FieldConfig(), RobotConfig(), PARAMS, default_kick_table())
    opp = np.array([[x, y, 0.0] for x, y in opps])
    b0 = np.array([0.0, 0.0])
    rng = np.random.default_rng(len(opps))
    pts = rng.uniform(-2.0, 2.0, (40, 2))
    c = kick_per_point(ctx, PARAMS, KICKS, b0, theta0, pts, opp)
    kick, t_d, axis, spot = c.kick, c.dribble_time, c.axis, c.spot
    radius = PARAMS.block_radius_m
    step = math.radians(PARAMS.avoid_step_deg)
    order = [0] + [s * j for j in range(1, 19) for s in (1, -1)]
    v, omega = ctx.v, ctx.omega
    for i, p in enumerate(pts):
        # Eqs. 19–20 by brute force: every kick's first free axis in the search order,
        # its dribbling time, and the least of them.
        base = math.atan2(p[1], p[0])
        brute = math.inf
        for mu, mu_th in zip(KICKS.mu_r, KICKS.mu_theta, strict=True):
            for j in order:
                a = base + j * step
                s = p - mu * np.array([math.cos(a), math.sin(a)])
                if not _blocked(s, p, opp, radius):
                    turn = abs(float(np.angle(np.exp(1j * (a - mu_th - theta0)))))
                    brute = min(brute, float(np.hypot(*s)) / v + turn / omega)
                    break
        assert t_d[i] == pytest.approx(brute, abs=1e-9) or (np.isinf(t_d[i]) and
                                                            np.isinf(brute))
        if kick[i] < 0:
            # No kick has a free axis: check it for the straight axis of each kick.
            base = math.atan2(p[1], p[0])
            for mu in KICKS.mu_r:
                s = p - mu * np.array([math.cos(base), math.sin(base)])
                assert _blocked(s, p, opp, radius + 1e-9)
            continue
        mu = KICKS.mu_r[kick[i]]
        assert not _blocked(spot[i], p, opp, radius - 1e-9)
        k = round(float(np.angle(np.exp(1j * (axis[i] - base)))) / step)
        for earlier in order[: order.index(k)]:
            a = base + earlier * step
            s = p - mu * np.array([math.cos(a), math.sin(a)])
            assert _blocked(s, p, opp, radius + 1e-9)


def test_detour_reaches_the_full_90_degrees(ctx: ModelContext) -> None:
    # One kick (μ_r = 0.6 m straight ahead). The point p = (1, 0) has an opponent
    # 0.1502 m before it on the line to the ball: its disc (R = 0.15 m) covers every
    # axis within asin(0.15 / 0.1502) = 87.0° of the straight one, so the first free
    # axis of the search (±5°, ±10°, …) is +90° (+ wins the tie): the robot walks
    # with the ball to the spot (1, −0.6) and turns 90° (eq. 20).
    one = KickArrays(("k",), np.array([0.6]), np.array([0.0]), np.array([0.1]),
                     np.array([0.1]))
    p = np.array([[1.0, 0.0]])
    opp = np.array([[1.0 - 0.1502, 0.0, math.pi]])
    c = kick_per_point(ctx, PARAMS, one, np.zeros(2), 0.0, p, opp)
    kick, t_d, axis, spot, rot = c.kick, c.dribble_time, c.axis, c.spot, c.rotation
    assert kick[0] == 0
    assert axis[0] == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(spot[0], [1.0, -0.6], atol=1e-12)
    assert rot[0] == pytest.approx(math.pi / 2)
    assert t_d[0] == pytest.approx(math.hypot(1.0, 0.6) / 0.4 + 90.0 / 120.0)
    # The same point with the search cut to ±85°: no free axis, no kick.
    cut = PARAMS.model_copy(update={"avoid_max_deg": 85.0})
    c = kick_per_point(ctx, cut, one, np.zeros(2), 0.0, p, opp)
    kick, t_d = c.kick, c.dribble_time
    assert kick[0] == -1 and np.isinf(t_d[0])


LEFT60 = KickArrays(("left60",), np.array([1.0]), np.array([math.radians(60)]),
                    np.array([0.1]), np.array([0.1]))  # one kick, 60° to the LEFT only


@pytest.mark.parametrize("theta0_deg, point_deg, turn_deg", [
    (0, 60, 0),      # the kick's own direction: no turn
    (0, -60, -120),  # to the right: turn 120° right so that +60° points there
    (30, 60, -30),   # already turned 30° left: turn back 30°
    (-90, 0, 30),
])
def test_eq20_kick_angle_sign_with_an_asymmetric_table(
        ctx: ModelContext, theta0_deg: float, point_deg: float, turn_deg: float) -> None:
    # Δθ = wrap(angle(p − b0) − μ_θ − θ0): heading + μ_θ must point at p (eq. 20).
    a = math.radians(point_deg)
    p = np.array([[math.cos(a), math.sin(a)]])  # 1 m away = μ_r: no walk
    c = kick_per_point(
        ctx, PARAMS, LEFT60, np.zeros(2), math.radians(theta0_deg), p, np.empty((0, 3)))
    kick, t_d, axis, spot, rot = c.kick, c.dribble_time, c.axis, c.spot, c.rotation
    assert kick[0] == 0
    assert axis[0] == pytest.approx(a)  # the straight axis: nothing in the way
    assert rot[0] == pytest.approx(math.radians(turn_deg), abs=1e-12)
    assert t_d[0] == pytest.approx(abs(turn_deg) / 120.0, abs=1e-12)
    np.testing.assert_allclose(spot[0], [0.0, 0.0], atol=1e-12)


def test_eq20_kick_angle_sign_on_a_detour(ctx: ModelContext) -> None:
    # The 90° detour of test_detour_reaches_the_full_90_degrees with the +60° kick:
    # the axis points +90°, so the robot turns 90° − 60° = 30° (not 150°).
    one = KickArrays(("left60",), np.array([0.6]), np.array([math.radians(60)]),
                     np.array([0.1]), np.array([0.1]))
    opp = np.array([[1.0 - 0.1502, 0.0, math.pi]])
    c = kick_per_point(ctx, PARAMS, one, np.zeros(2), 0.0, np.array([[1.0, 0.0]]), opp)
    kick, t_d, axis, spot, rot = c.kick, c.dribble_time, c.axis, c.spot, c.rotation
    assert kick[0] == 0 and axis[0] == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(spot[0], [1.0, -0.6], atol=1e-12)
    assert rot[0] == pytest.approx(math.radians(30))
    assert t_d[0] == pytest.approx(math.hypot(1.0, 0.6) / 0.4 + 30.0 / 120.0)


def test_kernels_are_normalised_and_a_constant_map_stays_constant() -> None:
    kr = np.empty((24, 24))
    kernels().radial_rows(3.4, 0.3, kr)
    r = 3.4 * np.arange(1, 25) / 24
    want = np.exp(-0.5 * ((r[:, None] - r[None, :]) / 0.3) ** 2)
    np.testing.assert_allclose(kr, want / want.sum(axis=1, keepdims=True), rtol=1e-13)
    kt = _angular_kernel(48, math.radians(15))
    np.testing.assert_allclose(kr.sum(axis=1), 1.0)
    np.testing.assert_allclose(kt.sum(axis=1), 1.0)
    ideal = np.full((24, 48), 0.37)
    kick = np.zeros((24, 48), dtype=np.intp)
    np.testing.assert_allclose(gaussian_filter(ideal, kick, KICKS, 3.4), 0.37)


def test_gaussian_filter_wraps_around_the_circle() -> None:
    ideal = np.zeros((24, 48))
    ideal[:, 0] = 1.0  # a spike at heading 0 spreads to headings 47 and 1 alike
    kick = np.zeros((24, 48), dtype=np.intp)
    f = gaussian_filter(ideal, kick, KICKS, 3.4)
    np.testing.assert_allclose(f[:, 1], f[:, 47])
    assert np.all(f[:, 1] > 0)


def _open_situation() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    ball = np.array([-0.3, 0.2])
    own = np.array([[-2.5, 0.0, 0.0], [-0.4, 0.2, 0.0], [0.6, -1.0, 0.0], [-1.2, 1.0, 0.0]])
    opp = np.array([[2.5, 0.0, math.pi], [1.6, 1.2, math.pi], [1.4, -1.3, math.pi],
                    [0.8, 0.1, math.pi]])
    return ball, own, opp


def test_eq21_final_score_and_infeasible_points() -> None:
    ball, own, opp = _open_situation()
    dm = decide(TEAM, Possession(ball, own, opp, holder=1, held_s=2.0))
    remaining = 3.0 - 2.0
    feas = dm.dribble_time < remaining
    assert np.array_equal(feas, dm.feasible)
    assert np.all(dm.score[~feas] == -1.0)
    np.testing.assert_allclose(dm.score[feas], dm.filtered[feas] - 0.12 * dm.dribble_time[feas])
    assert (~feas).sum() > 0 and feas.sum() > 0
    # The grid reaches μ_max + v_R (T_hold − t_held) = 2.2 + 0.4 = 2.6 m.
    assert dm.radii[-1] == pytest.approx(2.6)


def test_nothing_is_feasible_when_the_holding_time_is_used_up() -> None:
    ball, own, opp = _open_situation()
    dm = decide(TEAM, Possession(ball, own, opp, holder=1, held_s=3.0))
    assert not dm.feasible.any()
    assert np.all(dm.score == -1.0)


def test_choice_is_the_maximum_with_ties_to_the_shorter_dribble() -> None:
    ball, own, opp = _open_situation()
    dm = decide(TEAM, Possession(ball, own, opp, holder=1))
    flat_score, flat_td = dm.score.ravel(), dm.dribble_time.ravel()
    best = dm.best
    assert flat_score[best] == flat_score.max()
    tied = np.flatnonzero(flat_score == flat_score.max())
    assert flat_td[best] == flat_td[tied].min()
    a = dm.action()
    assert a.score == flat_score.max()
    assert a.kick in NAMES


def test_montecarlo_filter_agrees_with_the_gaussian_one_where_no_dribbling_is_needed() -> None:
    """Both filters estimate E[π] under the kick's PDF (eq. 18). Where the robot kicks
    (nearly) from the ball (t_d < 0.2 s: the kick spot lies within 8 cm of b0, so the
    polar grid's axes are the PDF's axes), and the map is smooth (no opponent near the
    ball), they must agree up to Monte Carlo noise and the grid's discretisation.

    Tolerance: with N = 4000 samples the standard error of a mean of π ∈ [−1, 1]
    (observed spread ≲ 0.3) is ≲ 0.005; the polar grid samples the Gaussian at
    ≈ 0.1 m and 7.5° steps and truncates it at the grid's ends, which we bound at
    0.02 on a smooth map. So |MC − gaussian| ≤ 0.02 + 4 · SE."""
    ball, own, opp = _open_situation()
    gauss = decide(TEAM, Possession(ball, own, opp, holder=1))
    mc_params = PARAMS.model_copy(update={"filter": "montecarlo", "mc_samples": 4000})
    mc = decide(TeamContext(params=mc_params), Possession(ball, own, opp, holder=1),
                rng=np.random.default_rng(7))
    no_dribble = (gauss.dribble_time < 0.2) & (gauss.code == 0)
    assert no_dribble.sum() >= 20
    diff = np.abs(mc.filtered[no_dribble] - gauss.filtered[no_dribble])
    se = 0.3 / math.sqrt(4000)
    assert diff.max() <= 0.02 + 4 * se, diff.max()


def test_montecarlo_filter_is_deterministic_for_a_seed() -> None:
    ball, own, opp = _open_situation()
    p = PARAMS.model_copy(update={"filter": "montecarlo", "mc_samples": 32})
    team = TeamContext(params=p)
    a = decide(team, Possession(ball, own, opp, 1), np.random.default_rng(3))
    b = decide(team, Possession(ball, own, opp, 1), np.random.default_rng(3))
    c = decide(team, Possession(ball, own, opp, 1), np.random.default_rng(4))
    assert np.array_equal(a.filtered, b.filtered, equal_nan=True)
    assert not np.array_equal(a.filtered, c.filtered, equal_nan=True)


def test_alternatives_are_distinct_options() -> None:
    ball, own, opp = _open_situation()
    dm = decide(TEAM, Possession(ball, own, opp, holder=1))
    alts = dm.alternatives(4)
    pts = np.array([dm.action().target, *[a.target for a in alts]])
    d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    assert np.all(d[np.triu_indices(len(pts), 1)] >= 0.25)
    scores = [dm.action().score, *[a.score for a in alts]]
    assert scores == sorted(scores, reverse=True)
    # Exactly the requested number, and each one the best-scoring point at least
    # 0.25 m from every point listed before it (checked on the whole grid, not
    # through ``order``).
    assert len(alts) == 4
    flat_pts = dm.points.reshape(-1, 2)
    flat_score = dm.score.ravel()
    listed = [dm.action().flat_index]
    for alt in alts:
        far = np.all(np.hypot(*(flat_pts[:, None, :] - flat_pts[listed][None, :, :])
                              .transpose(2, 0, 1)) >= 0.25, axis=1)
        assert far[alt.flat_index]
        assert alt.score == flat_score[far].max()
        assert alt == dm.action(alt.flat_index)
        listed.append(alt.flat_index)
    assert dm.alternatives(0) == []
    assert dm.alternatives(1) == alts[:1]
    assert dm.alternatives(2) == alts[:2]


def test_decision_map_grid_scores_and_every_action_field(ctx: ModelContext) -> None:
    """Each array of the map against its definition, and ``action()`` against the
    arrays, for points in play, out, in either goal and infeasible."""
    ball, own, opp = _open_situation()
    dm = decide(TEAM, Possession(ball, own, opp, holder=1))  # held_s defaults to 0
    # Sec. 3.4 grid: radii up to μ_max + v_R T_hold = 2.2 + 0.4 · 3 = 3.4 m.
    assert dm.heading == own[1, 2]
    np.testing.assert_allclose(dm.radii, 3.4 * np.arange(1, 25) / 24)
    np.testing.assert_allclose(dm.headings, 2 * math.pi * np.arange(48) / 48)
    np.testing.assert_allclose(
        dm.points, ball + dm.radii[:, None, None] * np.stack(
            [np.cos(dm.headings), np.sin(dm.headings)], axis=-1)[None, :, :])
    # Eq. 17: ±1 for a goal, GSS at rep(p) otherwise; and GSS at b0 itself.
    codes = set(np.unique(dm.code).tolist())
    assert {GOAL_FOR, GOAL_AGAINST, OUT, IN_PLAY} <= codes
    assert np.all(dm.ideal[dm.code == GOAL_FOR] == 1.0)
    assert np.all(dm.ideal[dm.code == GOAL_AGAINST] == -1.0)
    play = (dm.code == IN_PLAY) | (dm.code == OUT)
    np.testing.assert_allclose(dm.ideal[play], gss(ctx, dm.replaced[play], own, opp).gss)
    assert dm.gss_now == gss(ctx, ball, own, opp).gss[0]
    # Eq. 18 with the default (Gaussian) filter.
    np.testing.assert_allclose(dm.filtered, gaussian_filter(dm.ideal, dm.kick, KICKS, 3.4))
    picks = [dm.best, int(np.flatnonzero(dm.code.ravel() == GOAL_FOR)[0]),
             int(np.flatnonzero(dm.code.ravel() == GOAL_AGAINST)[0]),
             int(np.flatnonzero(dm.code.ravel() == OUT)[-1]),
             int(np.flatnonzero(~dm.feasible.ravel())[0])]
    for i in picks:
        a = dm.action(i)
        ir, it = divmod(i, 48)
        k = int(dm.kick[ir, it])
        assert a.flat_index == i and a.kick_index == k
        assert a.kick == (KICKS.names[k] if k >= 0 else "")
        assert a.target == tuple(dm.points[ir, it])
        assert a.displacement == pytest.approx(tuple(dm.spot[ir, it] - ball), nan_ok=True)
        assert a.replaced == tuple(dm.replaced[ir, it])
        for name in ("rotation", "dribble_time", "score", "filtered", "ideal", "axis"):
            value = getattr(a, name)
            assert type(value) is float, name
            np.testing.assert_equal(value, float(getattr(dm, name)[ir, it]), err_msg=name)
        assert a.feasible is bool(dm.feasible[ir, it])
        code = int(dm.code[ir, it])
        assert (a.goal, a.own_goal, a.out_of_field) == (
            code == GOAL_FOR, code == GOAL_AGAINST, code == OUT)
    assert dm.action(picks[1]).goal and dm.action(picks[2]).own_goal
    assert dm.action(picks[3]).out_of_field and not dm.action(picks[4]).feasible
    # The holder's kick table has its "forward" kick first (index 0) somewhere.
    assert 0 in set(dm.kick.ravel().tolist())


def test_an_action_is_its_points_values_and_a_point_off_the_grid_is_refused() -> None:
    from gsscli.model.decision import decide as decide_map
    from gsscli.model.possession import Possession
    from gsscli.model.team import TeamContext

    team = TeamContext()
    view = Possession(ball=np.array([0.5, 0.2]),
                      own=np.array([[-2.5, 0.0, 0.0], [0.4, 0.2, 0.3], [1.0, -1.0, 0.0]]),
                      opponents=np.array([[2.4, 0.0, np.pi], [1.2, 0.4, 2.0]]), holder=1,
                      held_s=0.5)
    dm = decide_map(team, view)
    n_r, n_t = dm.score.shape
    for i in (0, dm.best, n_t + 3, n_r * n_t - 1):
        a = dm.action(i)
        ir, it = divmod(i, n_t)
        assert a.flat_index == i
        assert a.target == (float(dm.points[ir, it, 0]), float(dm.points[ir, it, 1]))
        assert a.displacement == (float(dm.spot[ir, it, 0] - dm.ball[0]),
                                  float(dm.spot[ir, it, 1] - dm.ball[1]))
        assert (a.score, a.filtered, a.ideal, a.rotation, a.axis) == (
            float(dm.score[ir, it]), float(dm.filtered[ir, it]), float(dm.ideal[ir, it]),
            float(dm.rotation[ir, it]), float(dm.axis[ir, it]))
        assert a.kick_index == int(dm.kick[ir, it]) and a.feasible == bool(dm.feasible[ir, it])
        assert type(a.score) is float and type(a.kick_index) is int
    assert dm.action() == dm.action(dm.best)
    for bad in (-1, n_r * n_t):
        with pytest.raises(ValueError, match="outside the grid"):
            dm.action(bad)
