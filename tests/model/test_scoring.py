"""The GSS scorer (eqs. 3–16): hand-computed values and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from gsscli.model.geometry import rotate_pi
from gsscli.model.scoring import ModelContext, gss, reach_times, swapped

V = 0.40
OMEGA = math.radians(120)
SIGMA_BAR = math.radians((14.6 + 8 + 15 + 15 + 12 + 12 + 20) / 7)  # 13.8° (eq. 12)


def test_eq8_time_to_reach_includes_turning(ctx: ModelContext) -> None:
    # Robot at the origin facing +y, ball 1 m along +x:
    # walk 1 / 0.4 = 2.5 s, turn 90° / 120°/s = 0.75 s  →  3.25 s.
    t, heading = reach_times(ctx, np.array([[1.0, 0.0]]), np.array([[0.0, 0.0, math.pi / 2]]))
    assert t[0, 0] == np.float64(2.5 + 0.75)
    assert heading[0, 0] == 0.0


def test_eq8_robot_at_the_ball_does_not_turn(ctx: ModelContext) -> None:
    t, heading = reach_times(ctx, np.array([[0.5, 0.5]]), np.array([[0.5, 0.5, 2.0]]))
    assert t[0, 0] == 0.0
    assert heading[0, 0] == 2.0  # keeps its own heading (eq. 11 reads it)


def test_gss_worked_example(ctx: ModelContext) -> None:
    # Own robot (0, 0) facing +x, opponent (2.5, 0) facing −x, ball (1, 0).
    own = np.array([[0.0, 0.0, 0.0]])
    opp = np.array([[2.5, 0.0, math.pi]])
    b = gss(ctx, np.array([[1.0, 0.0]]), own, opp)
    t_c = 1.0 / V  # 2.5 s, no turn (eq. 8)
    t_co = 1.5 / V  # 3.75 s, already facing the ball
    p_catch = t_co / (t_c + t_co)  # eq. 7: 0.6
    t_f = t_co - t_c  # eq. 10: 1.25 s; the opponents' free time is 0
    phi = 2 * math.atan(0.4 / 1.7)  # posts (2.7, ±0.4) seen from (1, 0): 0.4622 rad
    d_opp_goal, d_own_goal = 1.7, 3.7
    now = (t_f / 3.0) * min(phi / SIGMA_BAR, 1.0) * (2.2 >= d_opp_goal)  # eq. 12: 0.4167
    later = 0.3 * t_f * 2.2 / d_opp_goal  # eq. 13: 0.4853
    own_after_own = now + (1 - now) * later  # eq. 9: 0.6998
    own_after_opp = 1.0  # eq. 16 with t'_f = 0
    opp_after_opp = 0.0  # no free time: now = later = 0
    opp_after_own = 0.3 * 2.2 / (t_f * d_own_goal)  # eq. 16: 0.1427
    p_own = p_catch * own_after_own + (1 - p_catch) * own_after_opp  # eq. 6
    p_opp = (1 - p_catch) * opp_after_opp + p_catch * opp_after_own
    assert b.t_catch[0] == np.float64(t_c)
    assert b.t_catch_opp[0] == np.float64(t_co)
    np.testing.assert_allclose(b.p_catch, [0.6], rtol=1e-12)
    np.testing.assert_allclose(b.t_free, [1.25], rtol=1e-12)
    np.testing.assert_allclose(b.t_free_opp, [0.0], atol=1e-12)
    np.testing.assert_allclose(b.t_align, [0.0], atol=1e-12)
    np.testing.assert_allclose(b.opening, [phi], rtol=1e-12)
    np.testing.assert_allclose(b.own_after_own, [own_after_own], rtol=1e-12)
    np.testing.assert_allclose(b.own_after_opp, [own_after_opp], rtol=1e-12)
    np.testing.assert_allclose(b.opp_after_opp, [opp_after_opp], atol=1e-12)
    np.testing.assert_allclose(b.opp_after_own, [opp_after_own], rtol=1e-12)
    np.testing.assert_allclose(b.gss, [p_own - p_opp], rtol=1e-12)  # 0.7342
    assert abs(b.gss[0] - 0.7342) < 1e-4


def test_eq11_aligning_time_counts_the_turn_to_the_goal(ctx: ModelContext) -> None:
    # Own robot walks up from below: arrives at (0, 0) heading +90°; the attacked goal
    # centre (2.7, 0) lies at 0°, so it must turn 90°: 0.75 s.
    b = gss(ctx, np.array([[0.0, 0.0]]), np.array([[0.0, -1.0, math.pi / 2]]),
            np.array([[-2.0, 1.5, 0.0]]))
    np.testing.assert_allclose(b.t_align, [0.75], rtol=1e-12)


def test_gss_worked_example_with_an_aligning_time(ctx: ModelContext) -> None:
    # Own robot (1, −0.5) facing +y walks 0.5 m up to the ball (1, 0): 1.25 s, and
    # arrives heading +90°; the attacked goal centre (2.7, 0) lies at 0°, so t_a =
    # 90° / 120°/s = 0.75 s (eq. 11). Opponent (−0.2, 0) facing +x: 1.2 m, 3.0 s; it
    # arrives heading 0° and must turn 180° to its goal (−2.7, 0): t'_a = 1.5 s.
    own = np.array([[1.0, -0.5, math.pi / 2]])
    opp = np.array([[-0.2, 0.0, 0.0]])
    b = gss(ctx, np.array([[1.0, 0.0]]), own, opp)
    t_c, t_co = 0.5 / V, 1.2 / V
    t_f = t_co - t_c  # eq. 10: 1.75 s
    t_a, t_ao = 0.75, 1.5
    phi = 2 * math.atan(0.4 / 1.7)  # > σ̄_θ: the opening factor is 1
    d_opp_goal, d_own_goal = 1.7, 3.7
    now = ((t_f - t_a) / 3.0) * min(phi / SIGMA_BAR, 1.0) * 1.0  # eq. 12: 1/3
    later = 0.3 * (t_f - t_a) * 2.2 / d_opp_goal  # eq. 13: 0.3882
    own_after_own = now + (1 - now) * later  # eq. 9: 0.5922
    opp_after_own = 0.3 * 2.2 / (t_f * d_own_goal)  # eq. 16: 0.1019
    p_catch = t_co / (t_c + t_co)  # eq. 7: 0.7059
    p_own = p_catch * own_after_own + (1 - p_catch) * 1.0  # eq. 6 (eq. 16, t'_f = 0)
    p_opp = p_catch * opp_after_own  # the opponents' margin 0 − 1.5 s < 0: no score
    np.testing.assert_allclose(b.t_align, [t_a], rtol=1e-12)
    np.testing.assert_allclose(b.t_align_opp, [t_ao], rtol=1e-12)
    np.testing.assert_allclose(b.t_free, [t_f], rtol=1e-12)
    assert now == pytest.approx(1.0 / 3.0) and 0.0 < later < 1.0  # both terms count
    np.testing.assert_allclose(b.own_after_own, [own_after_own], rtol=1e-12)
    assert abs(b.own_after_own[0] - 0.5922) < 1e-4
    np.testing.assert_allclose(b.opp_after_opp, [0.0], atol=1e-12)
    np.testing.assert_allclose(b.opp_after_own, [opp_after_own], rtol=1e-12)
    np.testing.assert_allclose(b.gss, [p_own - p_opp], rtol=1e-12)
    assert abs(b.gss[0] - 0.6401) < 1e-4


def test_eq12_13_the_opponents_aligning_time_mirrors_ours(ctx: ModelContext) -> None:
    # The mirror image of the case above: the opponent (−1, 0.5) facing −y reaches the
    # ball (−1, 0) in 1.25 s heading −90°, and turns 90° to face the own goal (−2.7, 0):
    # t'_a = 0.75 s; own robot (0.2, 0) facing −x: 3.0 s. Its own_after_own is the
    # opponents' opp_after_opp: 1/3 + 2/3 · 0.3 · 1.0 · 2.2 / 1.7.
    b = gss(ctx, np.array([[-1.0, 0.0]]), np.array([[0.2, 0.0, math.pi]]),
            np.array([[-1.0, 0.5, -math.pi / 2]]))
    margin = 3.0 - 1.25 - 0.75
    expected = margin / 3.0 + (1 - margin / 3.0) * (0.3 * margin * 2.2 / 1.7)
    np.testing.assert_allclose(b.t_align_opp, [0.75], rtol=1e-12)
    np.testing.assert_allclose(b.t_free_opp, [1.75], rtol=1e-12)
    np.testing.assert_allclose(b.opp_after_opp, [expected], rtol=1e-12)


def test_eq12_13_aligning_longer_than_free_time_gives_no_score(ctx: ModelContext) -> None:
    # Own robot (1.5, 0) facing −x reaches the ball (1, 0) in 1.25 s facing away from
    # the attacked goal: t_a = 180° / 120°/s = 1.5 s. Opponent (0.2, 0) facing +x: 2.0 s.
    # t_f = 0.75 s < t_a, so neither an immediate shot (eq. 12) nor a later one
    # (eq. 13) is possible.
    b = gss(ctx, np.array([[1.0, 0.0]]), np.array([[1.5, 0.0, math.pi]]),
            np.array([[0.2, 0.0, 0.0]]))
    np.testing.assert_allclose(b.t_free, [0.75], rtol=1e-12)
    np.testing.assert_allclose(b.t_align, [1.5], rtol=1e-12)
    assert b.own_after_own[0] == 0.0


def test_eq12_goal_out_of_reach_gives_no_immediate_shot(ctx: ModelContext) -> None:
    # From x = −1 the goal is 3.7 m away > μ_max = 2.2 m: the step u is 0, so
    # own_after_own is only the eq. 13 "later" term.
    own = np.array([[-1.2, 0.0, 0.0]])
    opp = np.array([[-2.5, 1.5, 0.0]])
    b = gss(ctx, np.array([[-1.0, 0.0]]), own, opp)
    later = min(0.3 * (b.t_free[0] - b.t_align[0]) * 2.2 / 3.7, 1.0)
    np.testing.assert_allclose(b.own_after_own, [later], rtol=1e-12)


def test_eq4_ball_in_a_goal(ctx: ModelContext) -> None:
    own = np.array([[0.0, 0.0, 0.0]])
    opp = np.array([[1.0, 0.0, math.pi]])
    b = gss(ctx, np.array([[2.8, 0.1], [-2.8, -0.2], [2.8, 0.6]]), own, opp)
    assert b.gss[0] == 1.0 and b.p_own[0] == 1.0 and b.p_opp[0] == 0.0
    assert b.gss[1] == -1.0 and b.p_opp[1] == 1.0
    assert np.isnan(b.p_catch[0]) and np.isnan(b.p_catch[1])
    assert b.in_goal.tolist() == [1, -1, 0]  # behind the line beside the post: in play
    assert -1.0 < b.gss[2] < 1.0


def test_both_catchers_at_the_ball_split_the_catch(ctx: ModelContext) -> None:
    b = gss(ctx, np.array([[0.0, 0.0]]), np.array([[0.0, 0.0, 0.0]]),
            np.array([[0.0, 0.0, math.pi]]))
    assert b.p_catch[0] == 0.5


def test_catcher_is_the_fastest_robot_not_the_nearest(ctx: ModelContext) -> None:
    # Robot 0 is nearer (0.5 m) but faces away (turn 180° = 1.5 s): 2.75 s;
    # robot 1 is 0.8 m away facing the ball: 2.0 s.
    own = np.array([[0.5, 0.0, 0.0], [-0.8, 0.0, 0.0]])
    b = gss(ctx, np.array([[0.0, 0.0]]), own, np.array([[2.0, 1.0, 0.0]]))
    assert b.catcher[0] == 1
    np.testing.assert_allclose(b.t_catch, [2.0])


# --- invariants over random situations -------------------------------------------------

coord_x = st.floats(-2.7, 2.7, allow_nan=False)
coord_y = st.floats(-1.8, 1.8, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
pose = st.tuples(coord_x, coord_y, angle)
team = st.lists(pose, min_size=1, max_size=4)


@settings(max_examples=200, deadline=None)
@given(team, team, st.lists(st.tuples(coord_x, coord_y), min_size=1, max_size=20))
def test_gss_is_a_finite_probability_difference(
    own: list[tuple[float, float, float]], opp: list[tuple[float, float, float]],
    balls: list[tuple[float, float]],
) -> None:
    from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
    from gsscli.model.scoring import make_context

    c = make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table())
    b = gss(c, np.array(balls), np.array(own), np.array(opp))
    assert np.all(np.isfinite(b.gss))
    assert np.all((b.gss >= -1.0) & (b.gss <= 1.0))
    for p in (b.p_own, b.p_opp, b.p_catch):
        assert np.all((p >= 0.0) & (p <= 1.0))
    np.testing.assert_allclose(b.gss, b.p_own - b.p_opp, atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(team, team, st.lists(st.tuples(coord_x, coord_y), min_size=1, max_size=20))
# Found by hypothesis: the ball exactly on the own goal's centre has no bearing to it.
@example(own=[(0.0, 1.0, 0.0)], opp=[(0.0, 0.0, 0.0)], balls=[(-2.7, 0.0)])
def test_turning_the_field_and_swapping_teams_negates_gss(
    own: list[tuple[float, float, float]], opp: list[tuple[float, float, float]],
    balls: list[tuple[float, float]],
) -> None:
    from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
    from gsscli.model.scoring import make_context

    c = make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table())
    o, p, b = np.array(own), np.array(opp), np.array(balls)
    g = gss(c, b, o, p).gss
    g_mirror = gss(swapped(c), rotate_pi(b), rotate_pi(p), rotate_pi(o)).gss
    np.testing.assert_allclose(g_mirror, -g, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(team, team, st.tuples(coord_x, coord_y), st.floats(0.0, 0.3), angle, angle)
def test_an_extra_opponent_next_to_the_ball_never_raises_p_catch(
    own: list[tuple[float, float, float]], opp: list[tuple[float, float, float]],
    ball: tuple[float, float], dist: float, where: float, heading: float,
) -> None:
    from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
    from gsscli.model.scoring import make_context

    c = make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table())
    b = np.array([ball])
    extra = [ball[0] + dist * math.cos(where), ball[1] + dist * math.sin(where), heading]
    before = gss(c, b, np.array(own), np.array(opp)).p_catch[0]
    after = gss(c, b, np.array(own), np.array([*opp, extra])).p_catch[0]
    assert after <= before + 1e-15


def test_eq12_factors_clip_at_one_and_the_opening_off_the_axis(ctx: ModelContext) -> None:
    from gsscli.configs.models import (
        FieldConfig,
        ModelParams,
        RefereeConfig,
        RobotConfig,
        default_kick_table,
    )
    from gsscli.model.scoring import make_context

    # ν1 = 0.01 Hz keeps eq. 13's "later" term below 1, so that eq. 12 shows.
    slow = make_context(FieldConfig(), RobotConfig(), ModelParams(nu1_hz=0.01),
                        default_kick_table())

    # Ball (2.5, 1.2), own robot at it facing the goal centre, opponent far away:
    # the posts (2.7, ±0.4) seen from the ball span atan2(−0.8, 0.2) − atan2(−1.6, 0.2)
    # = 6.9° < σ̄_θ, so eq. 12's opening factor is 6.9° / 13.8° (not clipped to 1),
    # and the time factor (t_f − t_a) / T_hold > 1 is clipped to 1.
    ball = np.array([[2.5, 1.2]])
    face = math.atan2(-1.2, 0.2)
    b = gss(slow, ball, np.array([[2.5, 1.2, face]]), np.array([[-2.5, -1.5, 0.0]]))
    phi = math.atan2(-0.8, 0.2) - math.atan2(-1.6, 0.2)
    np.testing.assert_allclose(b.opening, [phi], rtol=1e-12)
    assert b.t_free[0] - b.t_align[0] > 3.0
    d = math.hypot(0.2, 1.2)
    now = 1.0 * (phi / SIGMA_BAR) * 1.0
    later = 0.01 * (b.t_free[0] - b.t_align[0]) * 2.2 / d
    assert 0.0 < later < 1.0 and 0.0 < now < 1.0
    np.testing.assert_allclose(b.own_after_own, [now + (1 - now) * later], rtol=1e-12)
    # Opponents' catcher and opening are reported too.
    assert b.catcher_opp[0] == 0
    np.testing.assert_allclose(b.opening_opp, [abs(math.atan2(0.4 - 1.2, -5.2)
                                                   - math.atan2(-0.4 - 1.2, -5.2))])
    # Both catchers close: t_c + t'_c = 0.25 + 0.5 s < 1 s, still p = t'_c / (t_c + t'_c).
    b = gss(ctx, np.array([[0.0, 0.0]]), np.array([[-0.1, 0.0, 0.0]]),
            np.array([[0.2, 0.0, math.pi]]))
    np.testing.assert_allclose(b.p_catch, [2 / 3], rtol=1e-12)
    # The referee config reaches the geometry (rep()'s out shift).
    c = make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table(),
                     referee=RefereeConfig(out_shift_m=0.5))
    assert c.geo.out_shift == 0.5


def test_the_breakdown_is_read_only_and_each_field_is_its_positions_term(ctx: ModelContext
                                                                         ) -> None:
    # its fields are views made when read: each must be the same term, position by
    # position, as scoring the positions one at a time, and none can be rebound
    rng = np.random.default_rng(4)
    balls = rng.uniform([-2.5, -1.7], [2.5, 1.7], (7, 2))
    balls[0] = (2.8, 0.1)  # in the attacked goal: eq. 4, terms NaN
    own = np.array([[-2.5, 0.0, 0.0], [0.3, 0.4, 1.0]])
    opp = np.array([[2.5, 0.0, math.pi], [-0.2, -0.5, 2.0], [1.0, 1.0, -1.0]])
    b = gss(ctx, balls, own, opp)
    assert b.in_goal.tolist() == [1, 0, 0, 0, 0, 0, 0]
    for i in range(len(balls)):
        one = gss(ctx, balls[i], own, opp)
        for name in type(b).FIELDS:
            np.testing.assert_array_equal(getattr(b, name)[i:i + 1], getattr(one, name))
    assert b.catcher.dtype == np.int64 and b.catcher_opp.max() < len(opp)
    with pytest.raises(AttributeError, match="read-only"):
        b.gss = np.zeros(7)  # type: ignore[misc]
    assert repr(b).startswith("GSSBreakdown(gss=array(") and "in_goal=" in repr(b)
