"""Kinematics against the model: eq. 8 reach times, eq. 20 dribbling times, a ball
that stops where a free kick of distance r is meant to stop, bounces, contacts, and
kick outcomes drawn from the kick's Gaussians."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from gsscli.sim import behaviour as bh
from gsscli.sim.dynamics import constrain, drive, launch, roll_ball, separate
from gsscli.sim.log import MemoryLog
from gsscli.sim.match import _Match
from gsscli.sim.state import N_ROBOTS, Phase, Plan, view_for, wrap
from gsscli.strategies.base import Action
from tests.sim.sim_helpers import config, execute_plan, parked_world


def roll_until_rest(w, c, max_steps=10_000) -> int:
    for n in range(1, max_steps + 1):
        roll_ball(w, c)
        if w.bvx == 0.0 and w.bvy == 0.0:
            return n
    raise AssertionError("the ball never stopped")


@pytest.mark.parametrize("r", [0.3, 0.6, 1.2, 2.2, 3.5])
@pytest.mark.parametrize("angle", [0.0, 2.0, -2.9])
def test_free_kick_stops_at_its_distance(r, angle):
    w, c, _ = parked_world()
    for i in range(N_ROBOTS):
        w.active[i] = False  # nothing in the way
    x0, y0 = -0.5 * r * math.cos(angle), -0.5 * r * math.sin(angle)  # stays on the carpet
    w.bx, w.by = x0, y0
    launch(w, c, 1, r, angle)
    steps = roll_until_rest(w, c)
    # exact integration of constant deceleration: the free roll ends at r
    assert math.hypot(w.bx - x0, w.by - y0) == pytest.approx(r, abs=1e-9)
    assert math.atan2(w.by - y0, w.bx - x0) == pytest.approx(angle, abs=1e-9)
    t_stop = math.sqrt(2 * r / c.decel)  # v0 / a with v0 = sqrt(2 a r)
    assert steps == math.ceil(t_stop / c.dt - 1e-9)


def test_robot_reaches_a_point_in_eq8_time():
    w, c, _ = parked_world()
    w.x[1], w.y[1], w.th[1] = 0.0, 0.0, 0.0
    tx, ty = 1.0, 1.0
    expected = math.hypot(tx, ty) / c.speed[1] + (math.pi / 4) / c.omega[1]
    assert bh.reach_time(w, c, 1, tx, ty) == pytest.approx(expected)
    steps = 0
    while math.hypot(w.x[1] - tx, w.y[1] - ty) > 1e-9:
        drive(w, c, 1, tx, ty, math.atan2(ty - w.y[1], tx - w.x[1]), c.dt)
        steps += 1
        assert steps < 1000
    assert steps == math.ceil(expected / c.dt - 1e-9)
    assert w.th[1] == pytest.approx(math.pi / 4)


def test_speed_and_turn_limits_hold_in_every_step():
    w, c, _ = parked_world()
    for _ in range(40):
        x0, y0, th0 = w.pose(3)
        drive(w, c, 3, 2.0, 1.5, -2.5, c.dt)
        assert math.hypot(w.x[3] - x0, w.y[3] - y0) <= c.speed[3] * c.dt + 1e-12
        turned = abs((w.th[3] - th0 + math.pi) % (2 * math.pi) - math.pi)
        assert turned <= c.omega[3] * c.dt + 1e-12


def test_holder_executes_the_action_in_the_eq20_dribbling_time():
    w, c, _ = parked_world()
    i = 1
    w.x[i], w.y[i], w.th[i] = -0.5, 0.0, 0.0
    w.holder = i
    w.attach_ball(c)
    b0 = (w.bx, w.by)
    dx, dy, rot = 0.3, -0.4, 2.0
    w.plan = Plan(i, w.bx + dx, w.by + dy, w.th[i] + rot, 0, Action((dx, dy), rot, "forward"))
    t_d = math.hypot(dx, dy) / c.speed[i] + abs(rot) / c.omega[i]
    steps = 0
    while not execute_plan(w, c, c.dt):
        steps += 1
        assert steps < 1000
    assert (steps + 1) * c.dt == pytest.approx(t_d, abs=c.dt)  # kicks in the step it ends
    assert (w.bx, w.by) == pytest.approx((b0[0] + dx, b0[1] + dy))  # pivoted about the ball
    assert w.th[i] == pytest.approx(rot)


def test_plan_phases_run_dribble_pivot_kick_and_a_plan_without_a_kick_holds():
    w, c, _ = parked_world()
    i = 1
    w.x[i], w.y[i], w.th[i] = -0.5, 0.0, 0.0
    w.holder = i
    w.attach_ball(c)
    kicks = config().teams[0].kicks
    w.plan = bh.make_plan(w, i, Action((0.2, 0.0), 1.0, "forward"), kicks)
    seen = [w.plan.phase]
    while not execute_plan(w, c, c.dt):
        if w.plan.phase is not seen[-1]:
            seen.append(w.plan.phase)
    assert [*seen, w.plan.phase] == [Phase.DRIBBLE, Phase.PIVOT, Phase.KICK]
    # A kick the team's table does not have: the holder keeps the ball until called.
    w.plan = bh.make_plan(w, i, Action((0.2, 0.0), 1.0, "no-such-kick"), kicks)
    assert w.plan.phase is Phase.HOLD and w.plan.kick == -1
    pose = w.pose(i)
    assert not any(execute_plan(w, c, c.dt) for _ in range(200))
    assert w.pose(i) == pose


def test_ball_bounces_off_a_robot_and_never_passes_through():
    w, c, _ = parked_world()
    w.x[5], w.y[5] = 1.0, 0.0
    w.bx, w.by = 0.0, 0.0
    launch(w, c, 1, 3.0, 0.0)
    w.immune = -1
    closest = math.inf
    bounced = False
    for _ in range(200):
        roll_ball(w, c)
        closest = min(closest, math.hypot(w.bx - 1.0, w.by))
        bounced = bounced or w.bvx < 0
    assert closest >= c.robot_r[5] + c.ball_r - 1e-9
    assert bounced and w.bx < 1.0 - c.robot_r[5]
    assert w.last_touch == 5


def test_fast_ball_does_not_tunnel_through_a_post():
    w, c, _ = parked_world()
    post = (c.half_length, c.half_goal)
    w.bx, w.by = post[0] - 1.0, post[1]
    launch(w, c, 1, 3.0, 0.0)  # straight at the post, ~0.09 m a step
    w.immune = -1
    closest = math.inf
    for _ in range(100):
        roll_ball(w, c)
        closest = min(closest, math.hypot(w.bx - post[0], w.by - post[1]))
    assert closest >= c.post_r + c.ball_r - 1e-9
    assert w.bx < post[0]


def test_kicked_ball_passes_through_its_own_kicker():
    w, c, _ = parked_world()
    i = 1
    w.x[i], w.y[i], w.th[i] = 0.0, 0.0, 0.0
    w.holder = i
    w.attach_ball(c)
    launch(w, c, i, 1.0, math.pi)  # a back kick: through the kicker's disc
    roll_until_rest(w, c)
    assert w.bx == pytest.approx(c.robot_r[i] + c.ball_r - 1.0)


def test_walking_robot_pushes_a_resting_ball():
    w, c, _ = parked_world()
    w.x[2], w.y[2], w.th[2] = 0.0, 0.0, math.pi / 2  # walks along +x, facing +y
    w.bx, w.by = 0.2, 0.0
    for _ in range(5):
        drive(w, c, 2, 2.0, 0.0, math.pi / 2, c.dt)  # no turn needed: sideways walk
        w.th[2] = math.pi / 2
        roll_ball(w, c)
    assert w.bx > 0.2 and w.last_touch == 2
    assert math.hypot(w.bx - w.x[2], w.by - w.y[2]) >= c.robot_r[2] + c.ball_r - 1e-9


def test_separation_resolves_overlaps_and_keeps_robots_off_the_held_ball():
    w, c, _ = parked_world()
    w.x[1], w.y[1] = 0.0, 0.0
    w.x[5], w.y[5] = 0.1, 0.0
    separate(w, c)
    assert math.hypot(w.x[1] - w.x[5], w.y[1] - w.y[5]) == pytest.approx(2 * c.robot_r[1])
    assert (w.x[1] + w.x[5]) / 2 == pytest.approx(0.05)  # pushed half each
    w.holder, w.th[1] = 1, 0.0
    w.x[6], w.y[6] = w.x[1] + 0.25, 0.05  # standing on the held ball
    separate(w, c)
    assert math.hypot(w.x[6] - w.bx, w.y[6] - w.by) >= c.robot_r[6] + c.ball_r - 1e-9


def test_field_players_are_kept_out_of_their_own_penalty_area_but_not_the_holder():
    w, c, _ = parked_world()
    w.x[2], w.y[2] = -2.4, 0.1      # A's area (A attacks +x)
    w.x[3], w.y[3] = -2.3, -0.2     # A's holder
    w.holder = 3
    w.x[5], w.y[5] = 2.3, 0.3       # B's own area is at +x
    w.x[0], w.y[0] = -2.5, 0.0      # a keeper stays
    constrain(w, c, 0.02)
    assert w.x[2] == pytest.approx(-c.area_x + 0.02)
    assert (w.x[3], w.y[3]) == (-2.3, -0.2)
    assert w.x[5] == pytest.approx(c.area_x - 0.02)
    assert (w.x[0], w.y[0]) == (-2.5, 0.0)


def test_views_are_in_each_teams_own_frame():
    w, _c, _ = parked_world()
    w.bx, w.by = 0.7, -0.3
    w.x[5], w.y[5], w.th[5] = 1.0, 0.5, 0.25
    w.holder = 5
    view_b, idx_b = view_for(w, 1)
    assert idx_b == [4, 5, 6, 7]
    assert view_b.ball == pytest.approx([-0.7, 0.3])
    assert view_b.own[1] == pytest.approx([-1.0, -0.5, 0.25 - math.pi])
    assert view_b.holder == 1
    view_a, _ = view_for(w, 0)
    assert view_a.ball == pytest.approx([0.7, -0.3]) and view_a.holder == -1
    assert view_a.opponents[1] == pytest.approx([1.0, 0.5, 0.25])
    w.active[6] = False  # sent off: keeps its row, marked inactive (issue 15)
    view_b, idx_b = view_for(w, 1)
    assert idx_b == [4, 5, 6, 7] and len(view_b.own) == 4
    assert view_b.own_active.tolist() == [True, True, False, True]
    assert view_a.opponents_active is not None and view_b.holder == 1
    on = view_b.active_only()
    assert len(on.own) == 3 and on.own[2] == pytest.approx(view_b.own[3]) and on.holder == 1


def test_views_give_robot_by_robot_the_bits_of_the_scalar_formulas():
    """The view's poses, computed for all robots at once, are bit for bit s·x, s·y and
    state.wrap(θ + flip) robot by robot: a match's decisions read these bits."""
    rng = np.random.default_rng(5)
    w, _c, _ = parked_world()
    edges = [math.pi, -math.pi, 0.0, -0.0, 3 * math.pi, -2.5 * math.pi, 1e-17, math.tau]
    for trial in range(200):
        w.x[:] = rng.uniform(-3.5, 3.5, N_ROBOTS)
        w.y[:] = rng.uniform(-2.5, 2.5, N_ROBOTS)
        w.th[:] = rng.uniform(-7.0, 7.0, N_ROBOTS) if trial else edges
        for signs, team in itertools.product(([1.0, -1.0], [-1.0, 1.0]), (0, 1)):
            w.sign, s = signs, signs[team]
            view, idx = view_for(w, team)
            flip = math.pi if s < 0 else 0.0
            for rows, robots in ((view.own, idx), (view.opponents, [j for j in range(N_ROBOTS)
                                                                     if j not in idx])):
                want = [[s * w.x[j], s * w.y[j], wrap(w.th[j] + flip)] for j in robots]
                assert rows.tolist() == np.array(want).tolist()


def test_kick_outcomes_follow_the_kick_gaussians():
    cfg = config()
    log = MemoryLog()
    m = _Match(cfg, np.random.default_rng(11), log, False, False, False)
    w, c = m.w, m.c
    kick = next(k for k in cfg.teams[0].kicks.kicks if k.name == "head-left")
    idx = cfg.teams[0].kicks.names().index(kick.name)
    rs, angles = [], []
    for _ in range(3000):
        w.x[1], w.y[1], w.th[1] = 0.0, 0.0, 0.3
        w.holder = 1
        w.attach_ball(c)
        w.plan = Plan(1, w.bx, w.by, 0.3, idx, Action((0.0, 0.0), 0.0, kick.name), phase=Phase.KICK)
        m.kick()
        rs.append(log.records[-1]["r"])
        angles.append(log.records[-1]["angle"] - 0.3)
    rs_a, ang = np.array(rs), np.array(angles)
    n = len(rs_a)
    assert abs(rs_a.mean() - kick.mu_r) < 4 * kick.sigma_r / math.sqrt(n)
    assert abs(ang.mean() - kick.mu_theta) < 4 * kick.sigma_theta / math.sqrt(n)
    assert rs_a.std() == pytest.approx(kick.sigma_r, rel=0.08)
    assert ang.std() == pytest.approx(kick.sigma_theta, rel=0.08)
    assert m.tally[0].kicks_by_type == {"head-left": n}


def test_ball_inside_a_goal_stays_between_its_side_walls():
    w, c, _ = parked_world()
    w.bx, w.by = c.half_length + 0.15, 0.0
    launch(w, c, 1, 2.0, math.pi / 2)  # along the goal line, at its side wall
    w.immune = -1
    for _ in range(200):
        roll_ball(w, c)
        assert abs(w.by) <= c.half_goal - c.ball_r + 1e-9
        assert c.half_length < w.bx <= c.carpet_x - c.ball_r + 1e-9
