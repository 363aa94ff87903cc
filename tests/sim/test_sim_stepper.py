"""The one compiled call per step (sim/stepper.py) against the Python it replaced.

The referee's compiled checks are compared with the rules written out here in plain
Python (spec/rules.md) on crafted and random states, rule by rule and at each rule's
boundary; the compiled step with the sequence it replaced (behaviour, then contacts);
and a whole match gated by the checks with the same match refereed every step.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from gsscli.configs.models import RefereeConfig
from gsscli.sim import behaviour as bh
from gsscli.sim import jit, jitcache, stepper, stretches
from gsscli.sim import match as match_module
from gsscli.sim import referee as rf
from gsscli.sim.dynamics import settle
from gsscli.sim.log import MemoryLog
from gsscli.sim.match import _Match
from gsscli.sim.state import N_ROBOTS, Plan, World, make_consts, new_world
from gsscli.strategies.base import Action
from tests.sim.sim_helpers import config, parked_world

REF = RefereeConfig()
BITS = {"ball": stepper.DUE_BALL, "return": stepper.DUE_RETURN, "hold": stepper.DUE_HOLD,
        "illegal": stepper.DUE_ILLEGAL}


# ------------------------------------------------- the rules, written out in Python


def ref_ball_outside(w: World, c) -> bool:
    return not (abs(w.bx) <= c.half_length and abs(w.by) <= c.half_width)


def ref_returning(w: World) -> list[int]:
    return [i for i in range(N_ROBOTS) if not w.active[i] and w.t >= w.penalised_until[i]]


def ref_holding(w: World, ref: RefereeConfig) -> bool:
    return ref.holding and w.holder >= 0 and w.t - w.hold_start > ref.hold_limit_s


def ref_illegal(w: World, c, ref: RefereeConfig) -> list[int]:
    out = []
    for i in range(N_ROBOTS):
        xt = w.sign[i // 4] * w.x[i]  # the team's own frame: its own goal at −L/2
        in_area = -c.half_length <= xt <= -c.area_x and abs(w.y[i]) <= c.area_y
        if ref.illegal_defender and i % 4 != 0 and w.active[i] and in_area:
            out.append(i)
    return out


def ref_due(w: World, c, ref: RefereeConfig) -> int:
    return ((stepper.DUE_BALL if ref_ball_outside(w, c) else 0)
            | (stepper.DUE_RETURN if ref_returning(w) else 0)
            | (stepper.DUE_HOLD if ref_holding(w, ref) else 0)
            | (stepper.DUE_ILLEGAL if ref_illegal(w, c, ref) else 0))


def random_state(rng: np.random.Generator, w: World, c) -> None:
    """Robots anywhere on the carpet, many near the penalty areas; some removed; a
    holder near its time limit; the ball near or past the lines."""
    w.t = float(rng.uniform(10.0, 100.0))
    w.sign = [1.0, -1.0] if rng.random() < 0.5 else [-1.0, 1.0]
    for i in range(N_ROBOTS):
        if rng.random() < 0.5:  # around an area's corner
            w.x[i] = rng.choice([-1.0, 1.0]) * (c.area_x + rng.normal(0.0, 0.1))
            w.y[i] = rng.choice([-1.0, 1.0]) * (c.area_y + rng.normal(0.0, 0.1))
        else:
            w.x[i] = rng.uniform(-c.carpet_x, c.carpet_x)
            w.y[i] = rng.uniform(-c.carpet_y, c.carpet_y)
        w.th[i] = rng.uniform(-math.pi, math.pi)
        w.active[i] = rng.random() < 0.8
        w.penalised_until[i] = 0.0 if w.active[i] else w.t + rng.choice([-0.5, 0.0, 0.5])
    w.bx = rng.uniform(-1.0, 1.0) * (c.half_length + 0.1)
    w.by = rng.uniform(-1.0, 1.0) * (c.half_width + 0.1)
    if rng.random() < 0.5:
        h = int(rng.integers(N_ROBOTS))
        w.active[h] = True
        w.holder = h
        w.plan = Plan(h, w.bx, w.by, w.th[h], 0, Action((0.0, 0.0), 0.0, "forward"))
        w.hold_start = w.t - REF.hold_limit_s + rng.choice([-0.1, 0.0, 0.1])


# ------------------------------------------------- each rule, crafted


def test_ball_on_a_line_is_in_play_and_just_past_it_is_due():
    w, c, _ = parked_world()
    for bx, by, due in [(c.half_length, 0.0, False), (np.nextafter(c.half_length, 9), 0.0, True),
                        (0.0, -c.half_width, False), (0.0, np.nextafter(-c.half_width, -9), True),
                        (-c.half_length - 0.2, 0.1, True), (1.0, 1.0, False)]:
        w.bx, w.by = float(bx), float(by)
        assert stepper.referee_due(w, c) == (stepper.DUE_BALL if due else 0), (bx, by)


def test_removed_robot_is_due_back_when_its_time_is_up_not_before():
    w, c, _ = parked_world()
    w.t = 50.0
    w.active[6], w.penalised_until[6] = False, 50.0
    assert stepper.referee_due(w, c) == stepper.DUE_RETURN
    w.penalised_until[6] = np.nextafter(50.0, 99.0)
    assert stepper.referee_due(w, c) == 0
    w.active[6] = True  # an active robot is never due back, whatever its old penalty
    w.penalised_until[6] = 10.0
    assert stepper.referee_due(w, c) == 0


def test_holding_is_due_only_past_the_limit_and_only_with_the_rule_on():
    w, c, _ = parked_world()
    w.t, w.holder, w.hold_start = 10.0, 2, 7.0  # held exactly the 3 s limit
    assert stepper.referee_due(w, c) == 0
    w.hold_start = np.nextafter(7.0, 0.0)
    assert stepper.referee_due(w, c) == stepper.DUE_HOLD
    off = make_consts(config(referee={"holding": False}))
    longer = make_consts(config(referee={"hold_limit_s": 5.0}))
    assert stepper.referee_due(w, off) == 0
    assert stepper.referee_due(w, longer) == 0
    w.holder = -1
    assert stepper.referee_due(w, c) == 0


@pytest.mark.parametrize("sign_a", [1.0, -1.0])
def test_illegal_defender_is_due_for_a_field_player_in_its_own_area_only(sign_a):
    w, c, _ = parked_world()
    w.sign = [sign_a, -sign_a]
    own_a = -sign_a * (c.half_length - 0.1)  # inside A's own area, 0.1 m from its goal line
    w.x[0], w.y[0] = own_a, 0.0  # A's keeper: allowed
    w.x[5], w.y[5] = own_a, 0.3  # B's field player in A's area: B attacks it, allowed
    assert stepper.referee_due(w, c) == 0
    w.x[2], w.y[2] = own_a, c.area_y  # A field player on the area's side line: inside
    assert stepper.referee_due(w, c) == stepper.DUE_ILLEGAL
    w.y[2] = np.nextafter(c.area_y, 9.0)
    assert stepper.referee_due(w, c) == 0
    w.y[2] = 0.0
    w.x[2] = -sign_a * c.area_x  # on the area's front line: inside
    assert stepper.referee_due(w, c) == stepper.DUE_ILLEGAL
    w.active[2] = False
    w.penalised_until[2] = w.t + 5.0
    assert stepper.referee_due(w, c) == 0
    w.active[2] = True
    off = make_consts(config(referee={"illegal_defender": False}))
    assert stepper.referee_due(w, off) == 0


# ------------------------------------------------- random states


@pytest.mark.parametrize("seed", range(3))
def test_compiled_checks_equal_the_rules_written_out_on_random_states(seed):
    rng = np.random.default_rng(seed)
    w, c, _ = parked_world()
    seen = 0
    for _ in range(400):
        random_state(rng, w, c)
        due = stepper.referee_due(w, c)
        assert due == ref_due(w, c, REF)
        seen |= due
        # Each Python rule picks exactly the robots its compiled check found.
        assert rf._illegal_defenders(w.rob, w.act, w.sgn, c.k) == sum(
            1 << i for i in ref_illegal(w, c, REF))
        assert rf._returning(w.act, w.pen, w.t) == sum(1 << i for i in ref_returning(w))
    assert seen == 15, "every rule was due at least once"


@pytest.mark.parametrize("seed", range(3))
def test_python_referee_does_nothing_exactly_when_nothing_is_due(seed):
    rng = np.random.default_rng(100 + seed)
    kinds = {"goal": "ball", "out": "ball", "return": "return", "hold": "hold",
             "penalty": "illegal"}
    seen = 0
    for _ in range(150):
        log = MemoryLog()
        m = _Match(config(), np.random.default_rng(0), log, False, False, False)
        w, c = m.w, m.c
        random_state(rng, w, c)
        m.settle()  # as after a step: only a holder can stand in its own area
        x0, y0 = 0.9 * w.bx, 0.9 * w.by  # the ball came from inside the lines
        due = stepper.referee_due(w, c)
        before = [a.copy() for a in (w.rob, w.act, w.ball, w.ints, w.pen)]
        m.referee(x0, y0)
        called = [r["type"] for r in log.records]
        if due == 0:
            assert called == []
            after = (w.rob, w.act, w.ball, w.ints, w.pen)
            assert all(np.array_equal(a, b) for a, b in zip(before, after, strict=True))
            continue
        seen |= due
        if due & stepper.DUE_BALL:
            assert called[0] in ("goal", "out")
        else:  # every rule that was due made its call
            assert {BITS[kinds[k]] for k in called} >= {b for b in BITS.values() if due & b}
    assert seen == 15, "every rule was due at least once"


# ------------------------------------------------- the step


def copy_world(w: World) -> World:
    out = new_world()
    for name in ("rob", "act", "ball", "ints", "sgn", "pen"):
        getattr(out, name)[...] = getattr(w, name)
    out.t, out.hold_start, out.plan = w.t, w.hold_start, w.plan
    return out


def test_compiled_step_equals_behaviour_then_contacts_bit_for_bit():
    cfg = config("gss", "greedy", half_length_s=20.0)
    m = _Match(cfg, np.random.default_rng(4), None, False, False, False)
    c, margin = m.c, cfg.behaviour.area_margin_m
    takes = 0
    original = m.step

    def checked_step() -> None:
        w = m.w
        if w.holder < 0:  # (the holder's plan runs first in Python, the same either way)
            ref, new = copy_world(w), copy_world(w)
            taker = bh.step_robots(ref, c)
            if taker < 0:
                settle(ref, c, margin)
            due = stepper.step(new, c)
            expected = stepper.TAKE + taker if taker >= 0 else ref_due(ref, c, cfg.referee)
            assert due == expected
            for name in ("rob", "act", "ball", "ints"):
                assert np.array_equal(getattr(ref, name), getattr(new, name)), name
            nonlocal takes
            takes += taker >= 0
        original()

    m.step = checked_step  # type: ignore[method-assign]
    for _ in m.steps(4):  # every step through step() (run() plays free-ball stretches)
        pass
    assert takes > 0


@pytest.mark.parametrize(("frames", "seed", "physics"), [
    (0.0, 5, {}), (0.1, 6, {}), (0.1, 7, {"grab_time_s": 0.8, "kick_time_s": 0.7}),
    (0.1, 8, {"grab_time_s": 0.8, "kick_time_s": 0.7, "contest": True, "steal_time_s": 1.0})])
def test_stretches_play_the_same_match_as_step_by_step(frames, seed, physics):
    # run() plays a free ball and the holder's plan in compiled stretches (sim/stretches.py;
    # with a grab and kick times too; with ball contests, the free ball only); the match,
    # its log and the final world must be those of one step() after another.
    cfg = config("gss", "greedy", half_length_s=60.0, physics=physics)
    cfg = cfg.model_copy(update={"log": cfg.log.model_copy(update={"frame_interval_s": frames})})
    played = []
    for every_step in (True, False):
        log = MemoryLog()
        m = _Match(cfg, np.random.default_rng(seed), log, False, False, False)
        stretches = 0
        for _ in m.steps(seed, every_step=every_step):
            stretches += 1
        played.append((m, log.records, stretches))
    (one, rec1, n1), (two, rec2, n2) = played
    assert n2 < n1, "some stretches were longer than one step"
    assert rec1 == rec2
    assert one.result() == two.result()
    for name in ("rob", "act", "ball", "ints", "pen"):
        assert np.array_equal(getattr(one.w, name), getattr(two.w, name)), name
    assert one.w.t == two.w.t


@pytest.mark.parametrize(("watch", "played"), [(-1, 20), (0, 1), (1, 20)])
def test_a_stretch_stops_once_the_other_team_has_touched_the_kick(watch, played):
    # The match's first touch of a rolling kick by the other team (kick_touched) is
    # Python's to note: a stretch watching team 0's kick stops after the step that
    # leaves the last touch with robot 5 (team 1); one not watching, or watching
    # team 1's own kick, rolls on.
    w, c, _ = parked_world()
    w.bvx, w.last_touch = 0.3, 5
    before = np.zeros(2)
    n, due = stepper.quiet_steps(w, c, 0, 20, watch, before)
    assert (n, due) == (played, 0)
    assert w.bx > 0.0 and (played > 1 or before[0] == 0.0)  # the ball before the last step


def test_settle_due_is_settle_then_the_referee_look():
    w, c, cfg = parked_world()
    w.x[3], w.y[3] = w.x[2] + 0.05, w.y[2]  # overlapping
    w.x[1], w.y[1] = -c.half_length + 0.2, 0.0  # in its own area
    ref = copy_world(w)
    settle(ref, c, cfg.behaviour.area_margin_m)
    due = stepper.settle_due(w, c)
    assert np.array_equal(ref.rob, w.rob)
    assert due == ref_due(ref, c, cfg.referee)


@pytest.mark.parametrize(("toucher", "passed"), [(5, False), (3, True), (-1, True)])
def test_step_remembers_an_opponents_touch_after_a_kick_before_the_take(toucher, passed):
    log = MemoryLog()
    m = _Match(config(), np.random.default_rng(0), log, False, False, False)
    rf.kickoff(m.w, m.c, 0)  # robot 1 stands at the ball, facing it: it takes it this step
    m.last_kick, m.kick_touched = 2, False  # robot 2's kick rolled to it ...
    m.w.last_touch = toucher  # ... touched last by robot 5 (B), 3 (A) or nobody
    m.step()
    take = [r for r in log.records if r["type"] == "take"]
    assert [r["robot"] for r in take] == [1]
    assert take[0].get("pass_from") == (2 if passed else None)
    assert m.tally[0].passes_received == int(passed)


# ------------------------------------------------- a whole match


class _EveryStep:
    """The stepper, but the referee is asked to look every step (as before the gate)."""

    TAKE = stepper.TAKE

    @staticmethod
    def step(w: World, c) -> int:
        due = stepper.step(w, c)  # any bit below TAKE makes the match loop call the referee
        return due if due >= stepper.TAKE else due | stepper.DUE_BALL

    @staticmethod
    def settle_due(w: World, c) -> int:
        return stepper.settle_due(w, c) | stepper.DUE_BALL

    @staticmethod
    def quiet_steps(w: World, c, k0, n_max, watch, before) -> tuple[int, int]:
        n, due = stepper.quiet_steps(w, c, k0, 1, watch, before)  # one step, then look
        return n, due if due >= stepper.TAKE else due | stepper.DUE_BALL

    @staticmethod
    def held_steps(w: World, c, pl, k0, n_max, steal, before) -> tuple[int, int, bool]:
        n, due, kick = stepper.held_steps(w, c, pl, k0, 1, steal, before)  # one, then look
        return n, due if kick or due >= stepper.TAKE else due | stepper.DUE_BALL, kick


def test_match_refereed_only_when_due_equals_the_match_refereed_every_step(monkeypatch):
    cfg = config("random", "random", half_length_s=120.0,
                 referee={"hold_limit_s": 1.0, "illegal_defender_penalty_s": 2.0})
    gated = MemoryLog()
    ra = match_module.play_match(cfg, 2, log=gated)
    monkeypatch.setattr(match_module, "stepper", _EveryStep)
    monkeypatch.setattr(stretches, "stepper", _EveryStep)
    every = MemoryLog()
    rb = match_module.play_match(cfg, 2, log=every)
    assert gated.lines() == every.lines()
    assert ra == rb
    kinds = {r["type"] for r in gated.records}
    assert {"out", "hold", "penalty", "return"} <= kinds  # every per-step rule made a call


# ------------------------------------------------- the cache


def test_every_module_with_compiled_functions_is_in_the_cache_hash():
    sim = Path(jit.__file__).parent
    compiled = {p.name for p in sim.glob("*.py") if re.search(r"^@njit", p.read_text(), re.M)}
    assert compiled <= set(jitcache.COMPILED_SOURCES)
    assert {"referee.py", "stepper.py"} <= compiled
