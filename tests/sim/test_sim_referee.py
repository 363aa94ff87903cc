"""Every referee rule on a constructed state (spec/rules.md, "Referee")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gsscli.configs.models import RefereeConfig
from gsscli.sim import referee as rf
from gsscli.sim.log import MemoryLog
from gsscli.sim.match import _Match
from gsscli.sim.state import N_ROBOTS, Plan
from gsscli.strategies.base import Action
from tests.sim.sim_helpers import config, parked_world

REF = RefereeConfig()


def roll(w, x0: float, y0: float, x1: float, y1: float, toucher: int) -> None:
    """The ball moved (x0, y0) → (x1, y1) in the last step, last touched by ``toucher``."""
    w.bx, w.by = x1, y1
    w.bvx, w.bvy = (x1 - x0) / 0.05, (y1 - y0) / 0.05
    w.last_touch = toucher


# ---------------------------------------------------------------- goals


@pytest.mark.parametrize(("sign_a", "scorer"), [(1.0, 0), (-1.0, 1)])
def test_goal_between_the_posts_is_for_the_team_attacking_that_goal(sign_a, scorer):
    w, c, _ = parked_world()
    w.sign = [sign_a, -sign_a]
    roll(w, 2.65, 0.1, 2.75, 0.1, toucher=5)
    call = rf.check_ball(w, c, REF, 2.65, 0.1)
    assert call is not None and call.kind == "goal"
    assert call.team == scorer
    assert call.data["crossing"] == pytest.approx([2.7, 0.1])


def test_crossing_the_end_line_outside_the_posts_is_out_not_goal():
    w, c, _ = parked_world()
    roll(w, 2.65, 0.45, 2.75, 0.45, toucher=1)  # just outside the post at y = 0.4
    call = rf.check_ball(w, c, REF, 2.65, 0.45)
    assert call is not None and call.kind == "out" and call.data["line"] == "end"


def test_goal_rule_off_lets_the_ball_into_the_goal():
    w, c, _ = parked_world()
    roll(w, 2.65, 0.0, 2.75, 0.0, toucher=1)
    assert rf.check_ball(w, c, RefereeConfig(goals=False), 2.65, 0.0) is None


# ---------------------------------------------------------------- ball out


@pytest.mark.parametrize(("toucher", "expected"), [
    # A (robot 1) attacks +x: 1 m towards its own goal (−x) from the crossing at x = 1.0.
    (1, (0.0, 1.4)),
    # B (robot 5) attacks −x, own goal at +x: x = 2.0, clipped to the end margin 1.7.
    (5, (1.7, 1.4)),
])
def test_side_line_out_is_replaced_on_the_throw_in_line_against_the_last_toucher(
        toucher, expected):
    w, c, _ = parked_world()
    roll(w, 1.0, 1.75, 1.0, 1.85, toucher)
    call = rf.check_ball(w, c, REF, 1.0, 1.75)
    assert call is not None and call.kind == "out" and call.data["line"] == "side"
    assert call.team == toucher // 4
    assert (w.bx, w.by) == pytest.approx(expected)
    assert (w.bvx, w.bvy) == (0.0, 0.0)


def test_side_line_shift_is_configurable_and_side_of_crossing_is_kept():
    w, c, _ = parked_world(config(referee={"out_shift_m": 0.5}))
    roll(w, -0.2, -1.75, -0.2, -1.85, toucher=1)
    rf.check_ball(w, c, RefereeConfig(out_shift_m=0.5), -0.2, -1.75)
    assert (w.bx, w.by) == pytest.approx((-0.7, -1.4))


@pytest.mark.parametrize(("toucher", "y", "expected"), [
    (1, 0.9, (0.0, 1.4)),     # A attacks the +x goal: halfway point of the throw-in line
    (5, 0.9, (1.7, 1.4)),     # B defends the +x goal: corner point, 1 m from that end line
    (5, -0.9, (1.7, -1.4)),
    (1, -0.9, (0.0, -1.4)),
])
def test_end_line_out_cases(toucher, y, expected):
    w, c, _ = parked_world()
    roll(w, 2.65, y, 2.75, y, toucher)
    call = rf.check_ball(w, c, REF, 2.65, y)
    assert call is not None and call.kind == "out" and call.data["line"] == "end"
    assert (w.bx, w.by) == pytest.approx(expected)


def test_end_line_cases_follow_the_ends_after_half_time():
    w, c, _ = parked_world()
    w.sign = [-1.0, 1.0]  # A now attacks −x, so the +x end line is A's own
    roll(w, 2.65, 0.9, 2.75, 0.9, toucher=1)
    rf.check_ball(w, c, REF, 2.65, 0.9)
    assert (w.bx, w.by) == pytest.approx((1.7, 1.4))


def test_robots_near_the_replaced_ball_step_back():
    w, c, _ = parked_world()
    w.x[2], w.y[2] = 0.1, 1.3  # 0.14 m from the spot (0, 1.4) where the ball will go
    roll(w, 1.0, 1.75, 1.0, 1.85, toucher=1)
    rf.check_ball(w, c, REF, 1.0, 1.75)
    assert math.hypot(w.x[2] - w.bx, w.y[2] - w.by) == pytest.approx(REF.step_back_m)
    # the direction from the ball is kept
    assert math.atan2(w.y[2] - 1.4, w.x[2]) == pytest.approx(math.atan2(-0.1, 0.1))


def test_out_rule_off_leaves_the_ball_alone():
    w, c, _ = parked_world()
    roll(w, 1.0, 1.75, 1.0, 1.85, toucher=1)
    assert rf.check_ball(w, c, RefereeConfig(ball_out=False), 1.0, 1.75) is None
    assert (w.bx, w.by) == (1.0, 1.85)


def test_out_drops_the_ball_from_a_robot_that_dribbled_it_over_the_line():
    w, c, _ = parked_world()
    w.holder, w.plan = 1, Plan(1, 0, 0, 0, 0, Action((0.0, 0.0), 0.0, "forward"))
    roll(w, 1.0, 1.75, 1.0, 1.85, toucher=1)
    rf.check_ball(w, c, REF, 1.0, 1.75)
    assert w.holder == -1 and w.plan is None


# ---------------------------------------------------------------- holding


def test_holding_past_the_limit_takes_the_ball_and_bars_the_robot():
    w, _c, _ = parked_world()
    w.t, w.holder, w.hold_start = 10.0, 2, 6.9
    w.plan = Plan(2, 0, 0, 0, 0, Action((0.0, 0.0), 0.0, "forward"))
    call = rf.check_holding(w, REF)
    assert call is not None and call.kind == "hold" and call.team == 0 and call.robot == 2
    assert call.data["held_s"] == pytest.approx(3.1)
    assert w.holder == -1 and w.plan is None
    assert w.no_take_until[2] == pytest.approx(10.0 + REF.hold_cooldown_s)


def test_holding_up_to_the_limit_is_allowed_and_the_rule_can_be_off():
    w, _c, _ = parked_world()
    w.t, w.holder, w.hold_start = 10.0, 2, 7.0
    assert rf.check_holding(w, REF) is None
    w.hold_start = 5.0
    assert rf.check_holding(w, RefereeConfig(holding=False)) is None
    assert rf.check_holding(w, RefereeConfig(hold_limit_s=6.0)) is None


# ---------------------------------------------------------------- illegal defender


def test_field_player_in_its_own_penalty_area_is_removed_for_the_penalty_time():
    w, c, _ = parked_world()
    w.t = 100.0
    w.x[2], w.y[2] = -2.3, 0.2      # A field player in A's own area (A attacks +x)
    w.x[0], w.y[0] = -2.5, 0.0      # A's keeper may be there
    w.x[6], w.y[6] = -2.3, -0.3     # B field player in A's area: B's attacking area, legal
    calls = rf.check_illegal_defenders(w, c, REF)
    assert [(k.kind, k.team, k.robot) for k in calls] == [("penalty", 0, 2)]
    assert not w.active[2] and w.active[0] and w.active[6]
    assert w.penalised_until[2] == pytest.approx(130.0)
    assert not c.geo.in_field(np.array([w.x[2], w.y[2]]))  # off the field


def test_removed_robot_returns_at_the_halfway_line_by_the_far_side_line():
    w, c, _ = parked_world()
    w.t = 100.0
    w.x[6], w.y[6] = 2.3, 0.0       # B's own area is at +x
    rf.check_illegal_defenders(w, c, REF)
    w.by = 0.5                      # ball in the +y half
    w.t = 129.9
    assert rf.return_robots(w, c) == []
    w.t = 130.0
    back = rf.return_robots(w, c)
    assert [(k.kind, k.robot) for k in back] == [("return", 6)]
    assert w.active[6]
    assert w.y[6] == pytest.approx(-c.half_width)       # the side away from the ball
    assert w.x[6] > 0 and abs(w.x[6]) < 0.2             # B's half, at the halfway line


def test_illegal_defender_rule_off():
    w, c, _ = parked_world()
    w.x[2], w.y[2] = -2.3, 0.2
    assert rf.check_illegal_defenders(w, c, RefereeConfig(illegal_defender=False)) == []


# ---------------------------------------------------------------- kick-off


@pytest.mark.parametrize("kicking", [0, 1])
@pytest.mark.parametrize("sign_a", [1.0, -1.0])
def test_kickoff_places_teams_in_their_halves_and_only_the_kicker_in_the_circle(kicking, sign_a):
    w, c, _ = parked_world()
    w.sign = [sign_a, -sign_a]
    w.bx, w.by, w.holder = 1.0, 1.0, 3
    rf.kickoff(w, c, kicking)
    assert (w.bx, w.by, w.holder) == (0.0, 0.0, -1)
    circle = c.circle_r
    for i in range(N_ROBOTS):
        team = i // 4
        own_half_x = w.sign[team] * w.x[i]
        assert own_half_x < 0, f"robot {i} not in its own half"
        in_circle = math.hypot(w.x[i], w.y[i]) < circle + c.robot_r[i]
        assert in_circle == (team == kicking and i % 4 == 1)
    taker = kicking * 4 + 1
    # the taker faces the ball with it at its front: it takes it at the first step
    fx = w.x[taker] + (c.robot_r[taker] + c.ball_r) * math.cos(w.th[taker])
    fy = w.y[taker] + (c.robot_r[taker] + c.ball_r) * math.sin(w.th[taker])
    assert (fx, fy) == pytest.approx((0.0, 0.0), abs=1e-9)


def _match(**over):
    cfg = config(**over)
    log = MemoryLog()
    m = _Match(cfg, np.random.default_rng(0), log, False, False, False)
    m.seed = 0
    return m, log


def test_goal_is_counted_and_the_team_that_conceded_kicks_off():
    m, log = _match()
    w = m.w
    rf.kickoff(w, m.c, 0)
    roll(w, -2.65, 0.0, -2.75, 0.0, toucher=5)  # B scores in A's goal (A attacks +x)
    m.referee(-2.65, 0.0)
    kinds = [(r["type"], r.get("team")) for r in log.records]
    assert kinds == [("goal", "B"), ("kickoff", "A")]
    assert w.score == [0, 1] and m.tally[1].goals == 1
    assert (w.bx, w.by) == (0.0, 0.0)


def test_own_goal_counts_for_the_other_team_and_is_flagged():
    m, log = _match()
    rf.kickoff(m.w, m.c, 0)
    roll(m.w, -2.65, 0.0, -2.75, 0.0, toucher=2)  # A puts it in its own goal
    m.referee(-2.65, 0.0)
    goal = log.records[0]
    assert goal["team"] == "B" and goal["own_goal"] is True
    assert m.tally[0].own_goals_conceded == 1 and m.tally[1].goals == 1


def test_each_call_is_counted_for_its_team():
    m, log = _match()
    w = m.w
    rf.kickoff(w, m.c, 0)
    roll(w, 1.0, 1.75, 1.0, 1.85, toucher=5)
    m.referee(1.0, 1.75)
    w.t = 50.0
    w.x[7], w.y[7] = 2.3, 0.1                    # B field player in B's own area
    m.referee(w.bx, w.by)
    w.holder, w.hold_start = 1, 40.0
    w.plan = Plan(1, 0, 0, 0, 0, Action((0.0, 0.0), 0.0, "forward"))
    m.referee(w.bx, w.by)
    a, b = m.tally
    assert (b.balls_out, b.illegal_defender_calls, a.holding_calls) == (1, 1, 1)
    assert (a.balls_out, a.illegal_defender_calls, b.holding_calls) == (0, 0, 0)
    assert [r["type"] for r in log.records] == ["out", "penalty", "hold"]
    assert all(len(r["robots"]) == 8 and len(r["ball"]) == 2 for r in log.records)
