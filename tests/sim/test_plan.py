"""The holder's plan and the ball contest, compiled, against the Python they replaced.

:func:`reference_execute_plan` is ``sim.behaviour.execute_plan`` and
:func:`reference_update_contest` ``sim.contest.update_contest`` as they were before
they were compiled (the fourth speed round), kept here as the oracles: random plans in
every phase, with and without kick times, at and around the phases' boundaries, and
random presses on a held ball must give the same world, the same plan and the same
answer, bit for bit.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from gsscli.sim import stepper
from gsscli.sim.config import MatchConfig
from gsscli.sim.contest import STEAL_EPS_S, update_contest
from gsscli.sim.plan import PHASES, plan_array, plan_update
from gsscli.sim.state import Phase, Plan, World, team_of, team_robots, wrap
from gsscli.strategies.base import Action
from tests.sim.sim_helpers import execute_plan, parked_world

_ACTION = Action((0.0, 0.0), 0.0, "forward")


def reference_execute_plan(world: World, consts, budget: float) -> bool:
    """``execute_plan`` in Python, as before it was compiled."""
    p = world.plan
    i = world.holder
    if p is None or i < 0:
        return False
    if p.phase is Phase.GRAB or p.phase is Phase.KICKING:
        world.vx[i] = world.vy[i] = 0.0
        return p.phase is Phase.KICKING and world.t >= p.until - 1e-9
    x0, y0 = world.x[i], world.y[i]
    if p.phase is Phase.DRIBBLE:
        dx, dy = p.spot_x - world.bx, p.spot_y - world.by
        d = math.hypot(dx, dy)
        speed = consts.dribble_speed[i]
        step = min(d, speed * budget)
        if d > 1e-12:
            world.x[i] += dx / d * step
            world.y[i] += dy / d * step
            world.bx += dx / d * step
            world.by += dy / d * step
        if step >= d - 1e-9:
            p.phase = Phase.PIVOT
            budget -= step / speed
        else:
            budget = 0.0
    if p.phase is Phase.PIVOT and budget > 0.0:
        err = wrap(p.heading - world.th[i])
        turn = min(abs(err), consts.omega[i] * budget)
        th = wrap(world.th[i] + math.copysign(turn, err))
        reach = consts.robot_r[i] + consts.ball_r
        world.th[i] = th
        world.x[i] = world.bx - reach * math.cos(th)
        world.y[i] = world.by - reach * math.sin(th)
        if turn >= abs(err) - 1e-9:
            p.phase = Phase.KICK
    world.vx[i] = (world.x[i] - x0) / consts.dt
    world.vy[i] = (world.y[i] - y0) / consts.dt
    if p.phase is Phase.KICK and p.kick_s > 0.0:
        p.phase, p.until = Phase.KICKING, world.t + p.kick_s
        return False
    return p.phase is Phase.KICK


def random_plan(rng: np.random.Generator, w: World, c, budget: float) -> None:
    """A holder anywhere, the ball at its front, a plan in any phase near its end or not,
    or at a phase's boundary (a step's walk or turn ± a nanometre or nanoradian)."""
    i = int(rng.integers(0, 8))
    w.x[i], w.y[i], w.th[i] = rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), rng.uniform(-4, 4)
    w.holder = i
    w.attach_ball(c)
    w.t = float(rng.uniform(0, 600))
    near = rng.random() < 0.5  # within a step of the spot / the heading / the end
    d = rng.uniform(0, 0.02) if near else rng.uniform(0, 1.5)
    ang = rng.uniform(-math.pi, math.pi)
    rot = rng.uniform(-0.06, 0.06) if near else rng.uniform(-4, 4)
    if rng.random() < 0.2:  # the 1e-9 tolerances: just inside, just outside
        eps = float(rng.choice([-2e-9, -5e-10, 5e-10, 2e-9]))
        if rng.random() < 0.5:  # the turn's end
            d, rot = 0.0, float(rng.choice([-1.0, 1.0])) * (c.omega[i] * budget + eps)
        else:  # the walk's end
            d = c.dribble_speed[i] * budget + eps
    until = w.t + (rng.uniform(-0.06, 0.06) if near else rng.uniform(-1, 1))
    w.plan = Plan(i, w.bx + d * math.cos(ang), w.by + d * math.sin(ang), w.th[i] + rot, 0,
                  _ACTION, phase=PHASES[int(rng.integers(0, len(PHASES)))],
                  kick_s=float(rng.choice([0.0, 0.7])), until=until)


def clone(w: World, cfg: MatchConfig) -> World:
    """A world of the same numbers (a deep copy would cut the attributes from the arrays)."""
    ref, _, _ = parked_world(cfg)
    for name in ("rob", "act", "ball", "ints", "sgn", "pen"):
        getattr(ref, name)[...] = getattr(w, name)
    ref.t, ref.plan = w.t, copy.copy(w.plan)
    return ref


def test_the_compiled_plan_is_the_python_plan_bit_for_bit():
    cfg = MatchConfig(teams=[{"name": "A", "strategy": "greedy",  # dribbles slower
                              "robot": {"speed_m_s": 0.4, "dribble_speed_m_s": 0.27}},
                             {"name": "B", "strategy": "greedy"}])
    rng = np.random.default_rng(12)
    seen: dict[tuple[Phase, Phase, bool], int] = {}
    for _ in range(3000):
        w, c, _ = parked_world(cfg)
        budget = c.dt * float(rng.choice([1.0, 0.5, 2.0]))
        random_plan(rng, w, c, budget)
        ref = clone(w, cfg)
        start = w.plan.phase
        got, want = execute_plan(w, c, budget), reference_execute_plan(ref, c, budget)
        assert got == want
        for name in ("rob", "ball", "ints"):
            assert np.array_equal(getattr(w, name), getattr(ref, name)), name
        assert (w.plan.phase, w.plan.until) == (ref.plan.phase, ref.plan.until)
        key = (start, w.plan.phase, got)
        seen[key] = seen.get(key, 0) + 1
    # Every transition happened: dribble → pivot → kick in one step, a kick time's
    # KICKING, a KICKING that ends, a grab held, a plan without a kick held.
    for key in [(Phase.DRIBBLE, Phase.DRIBBLE, False), (Phase.DRIBBLE, Phase.PIVOT, False),
                (Phase.DRIBBLE, Phase.KICK, True), (Phase.PIVOT, Phase.KICK, True),
                (Phase.PIVOT, Phase.KICKING, False), (Phase.KICKING, Phase.KICKING, True),
                (Phase.KICKING, Phase.KICKING, False), (Phase.GRAB, Phase.GRAB, False),
                (Phase.HOLD, Phase.HOLD, False), (Phase.KICK, Phase.KICK, True)]:
        assert seen.get(key, 0) > 10, key


def test_a_plan_array_round_trips_its_plan():
    p = Plan(3, 0.1, -0.2, 1.5, 0, _ACTION, phase=Phase.KICKING, kick_s=0.7, until=12.35,
             touch={6: 10.25, 4: 11.0})
    q = Plan(3, 0.0, 0.0, 0.0, 0, _ACTION, touch={5: 1.0})
    plan_update(q, plan_array(p))
    assert (q.phase, q.until, q.touch) == (p.phase, p.until, p.touch)


def _held(w: World, c, n_max: int) -> tuple[int, int, bool]:
    pl = plan_array(w.plan)
    out = stepper.held_steps(w, c, pl, 0, n_max, -1.0, np.zeros(2))
    plan_update(w.plan, pl)
    return out


@pytest.mark.parametrize(("phase", "until", "want"), [
    (Phase.GRAB, 0.0, (0, 0, False)),  # the grab is over at once: step() decides
    (Phase.GRAB, 0.3, (6, 0, False)),  # … after the 6 steps at t = 0 … 0.25 s
    (Phase.KICKING, 0.3, (7, 0, True)),  # the ball leaves in the step at t = 0.30 s
    (Phase.HOLD, 0.0, (10, 0, False)),  # nothing to stop for in 10 steps
])
def test_a_held_stretch_stops_where_python_is_needed(phase, until, want):
    w, c, _ = parked_world()
    w.holder = 1
    w.attach_ball(c)
    w.plan = Plan(1, w.bx, w.by, w.th[1], 0, _ACTION, phase=phase, until=until)
    assert _held(w, c, 10) == want


def reference_touching(world: World, consts, robot: int, now: float) -> bool:
    """``sim.contest.touching`` in Python, as before it was compiled."""
    if not world.active[robot] or now < world.no_take_until[robot]:
        return False
    dx, dy = world.bx - world.x[robot], world.by - world.y[robot]
    d = math.hypot(dx, dy)
    if d < 1e-12 or d > consts.robot_r[robot] + consts.ball_r + consts.take_margin:
        return False
    th = world.th[robot]
    return (dx * math.cos(th) + dy * math.sin(th)) / d >= consts.take_cos


def reference_update_contest(world: World, consts, now: float, steal_time: float):
    """``sim.contest.update_contest`` in Python, as before it was compiled."""
    plan, h = world.plan, world.holder
    if plan is None or h < 0:
        return None
    for j in team_robots(1 - team_of(h)):
        if reference_touching(world, consts, j, now):
            plan.touch.setdefault(j, now)
        else:
            plan.touch.pop(j, None)
    if not plan.touch:
        return None
    j, since = min(plan.touch.items(), key=lambda item: (item[1], item[0]))
    if now - since >= steal_time - STEAL_EPS_S:
        return j, now - since
    return None


def test_the_compiled_contest_is_the_python_contest_bit_for_bit():
    rng = np.random.default_rng(21)
    calls = {"steal": 0, "touch": 0, "none": 0}
    for _ in range(3000):
        w, c, cfg = parked_world()
        h = int(rng.integers(0, 8))
        w.holder = h
        w.x[h], w.y[h], w.th[h] = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-4, 4)
        w.attach_ball(c)
        w.t = float(rng.uniform(1, 100))
        now = w.t + c.dt
        touch = {}
        for j in team_robots(1 - team_of(h)):  # pressing the ball, at or near its front
            ang = rng.uniform(-math.pi, math.pi)
            d = c.robot_r[j] + c.ball_r + rng.uniform(-0.01, 1.5 * c.take_margin)
            w.x[j], w.y[j] = w.bx - d * math.cos(ang), w.by - d * math.sin(ang)
            w.th[j] = ang + rng.normal(0.0, 0.6)
            w.active[j] = rng.random() < 0.9
            w.no_take_until[j] = now + float(rng.choice([-1.0, 0.0, 1.0]))
            if rng.random() < 0.5:  # touching since: long ago, just now, at the limit
                touch[j] = float(now - rng.choice([0.0, 0.3, 1.0, 1.0 + 2e-10, 5.0]))
        w.plan = Plan(h, w.bx, w.by, w.th[h], 0, _ACTION, phase=Phase.GRAB, until=w.t + 1,
                      touch=touch)
        ref = clone(w, cfg)
        ref.plan.touch = dict(touch)
        steal = float(rng.choice([0.5, 1.0]))
        got, want = update_contest(w, c, now, steal), reference_update_contest(ref, c, now, steal)
        assert got == want
        assert w.plan.touch == ref.plan.touch
        calls["steal" if got else "touch" if w.plan.touch else "none"] += 1
    assert min(calls.values()) > 100, calls
