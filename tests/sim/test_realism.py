"""The simulator's realism options (issue 13): grab time, kick time, dribble speed and
contested held balls. Each changes what it should and nothing else; all are off by
default; with all of them on a match is still deterministic, and the invariants
checker knows the new states (grabbing, kicking, being stolen)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
from gsscli.model.dribble import KickArrays, kick_per_point
from gsscli.model.scoring import make_context
from gsscli.sim import load_match_config, play_match
from gsscli.sim.invariants import InvariantError, check_world
from gsscli.sim.log import MemoryLog
from gsscli.sim.match import Match
from gsscli.sim.state import Phase, Plan, make_consts
from gsscli.strategies.base import Action
from tests.sim.sim_helpers import config, execute_plan, parked_world

ROOT = Path(__file__).resolve().parents[2]
ALL_ON = {"grab_time_s": 0.8, "kick_time_s": 0.6, "contest": True, "steal_time_s": 1.0}
SLOW = {"dribble_speed_m_s": 0.27}


def short(half: float = 60.0, physics: dict | None = None, **over):
    return config("gss", "greedy", half_length_s=half, physics=physics or {}, **over)


def events(cfg, seed: int, kind: str | None = None) -> list[dict]:
    log = MemoryLog()
    play_match(cfg, seed, log=log)
    return [r for r in log.records if kind is None or r.get("type") == kind]


def kicks(cfg, seeds=(1, 2, 3)) -> int:
    total = 0
    for seed in seeds:
        st = play_match(cfg, seed).stats
        total += sum(s["kicks"] for s in st.values())
    return total


# ---------------------------------------------------------------- off by default


def test_every_option_is_off_by_default_and_the_ideal_preset_plays_as_no_preset():
    ideal = load_match_config(ROOT / "configs" / "match.yaml")
    ph = ideal.physics
    assert (ph.grab_time_s, ph.kick_time_s, ph.contest) == (0.0, 0.0, False)
    assert all(t.robot.dribble_speed == t.robot.speed_m_s for t in ideal.teams)
    # the dump of a config that uses no option is the one from before they existed
    assert not {"grab_time_s", "kick_time_s", "contest", "steal_time_s"} & set(ph.model_dump())
    assert "dribble_speed_m_s" not in RobotConfig().model_dump()
    assert "duration_s" not in default_kick_table().kicks[0].model_dump()
    cfg = short(20.0)
    preset = cfg.model_copy(update={"physics": load_match_config(
        ROOT / "configs" / "match-realistic.yaml").physics.model_copy(update={
            "grab_time_s": 0.0, "kick_time_s": 0.0, "contest": False})})
    assert [r for r in events(cfg, 4)] == [r for r in events(preset, 4)]
    result = play_match(cfg, 4)
    assert all("steals" not in s for s in result.stats.values())


# ---------------------------------------------------------------- grab time


def test_grab_time_holds_the_taker_still_with_the_holding_clock_running():
    cfg = short(30.0, {"grab_time_s": 0.8})
    match = Match(cfg, np.random.default_rng(5), None, False, True, False)
    seen: list[tuple[float, float]] = []
    for team in (0, 1):
        strat = match.strategies[team]
        inner = strat.decide

        def spy(view, rng, *, record=False, _inner=inner):
            seen.append((view.held_s, view.time_s))
            return _inner(view, rng, record=record)

        strat.decide = spy  # type: ignore[method-assign]
    grabbing = 0
    for _ in match.steps(5):  # debug=True: the invariants hold at every step
        w = match.w
        if w.holder >= 0 and w.plan is not None and w.plan.phase is Phase.GRAB:
            grabbing += 1
            assert w.vx[w.holder] == 0.0 and w.vy[w.holder] == 0.0
    assert grabbing > 0 and seen
    # every decision comes 0.8 s (to the step) after the take: the holding clock ran
    assert all(held == pytest.approx(0.8, abs=1e-6) for held, _ in seen)


def test_grab_time_makes_the_kicks_per_match_fall():
    assert kicks(short(physics={"grab_time_s": 0.8})) < kicks(short())


# ---------------------------------------------------------------- kick time


@pytest.mark.parametrize(("physics", "table_s"), [
    ({"kick_time_s": 0.5}, None),  # for all kicks
    ({}, 0.5),  # per kick, from the kick table
])
def test_a_kick_time_delays_the_balls_departure_by_exactly_that(physics, table_s):
    base = short(20.0)
    cfg = short(20.0, physics)
    if table_s is not None:
        table = default_kick_table()
        timed = table.model_copy(update={"kicks": [
            k.model_copy(update={"duration_s": table_s}) for k in table.kicks]})
        teams = [t.model_copy(update={"kicks": timed}) for t in cfg.teams]
        cfg = cfg.model_copy(update={"teams": teams})
    first = events(base, 2, "kick")[0]
    late = events(cfg, 2, "kick")[0]
    assert (late["robot"], late["kick"]) == (first["robot"], first["kick"])
    assert late["t"] == pytest.approx(first["t"] + 0.5, abs=1e-9)
    before = [r for r in events(base, 2) if r.get("t", 0.0) < first["t"]]
    assert before == [r for r in events(cfg, 2) if r.get("t", 0.0) < first["t"]]


def test_a_kick_tables_duration_overrides_the_physics_kick_time():
    cfg = short(20.0, {"kick_time_s": 0.5})
    table = default_kick_table()
    instant = table.model_copy(update={"kicks": [
        k.model_copy(update={"duration_s": 0.0}) for k in table.kicks]})
    cfg = cfg.model_copy(update={"teams": [t.model_copy(update={"kicks": instant})
                                           for t in cfg.teams]})
    assert events(cfg, 2, "kick")[0]["t"] == events(short(20.0), 2, "kick")[0]["t"]


# ---------------------------------------------------------------- dribble speed


@pytest.mark.parametrize("dribble", [None, 0.2])
def test_the_holder_dribbles_at_the_dribble_speed_and_walkers_keep_theirs(dribble):
    robot = {"speed_m_s": 0.4} | ({} if dribble is None else {"dribble_speed_m_s": dribble})
    cfg = config()
    cfg = cfg.model_copy(update={"teams": [t.model_copy(update={"robot": RobotConfig(**robot)})
                                           for t in cfg.teams]})
    w, c, cfg = parked_world(cfg)
    assert c.speed == make_consts(config()).speed  # walking is unchanged
    w.holder = 1
    w.attach_ball(c)
    w.plan = Plan(1, w.bx + 1.0, w.by, 0.0, 0, Action((1.0, 0.0), 0.0, "forward"))
    x0 = w.x[1]
    assert not execute_plan(w, c, c.dt)
    assert w.x[1] - x0 == pytest.approx((dribble or 0.4) * c.dt, abs=1e-12)


def test_eq20_divides_the_walk_by_the_dribble_speed_and_reduces_to_the_paper():
    kicks = KickArrays.from_table(default_kick_table())
    pts = np.array([[3.0, 0.5], [1.0, -1.0], [-0.5, 0.2]])

    def t_d(robot: RobotConfig) -> np.ndarray:
        ctx = make_context(FieldConfig(), robot, ModelParams(), default_kick_table())
        c = kick_per_point(ctx, ModelParams(), kicks, np.zeros(2), 0.3, pts, np.empty((0, 3)))
        walk_s = c.dribble_time - np.abs(c.rotation) / ctx.omega
        return np.stack([c.dribble_time, walk_s * robot.dribble_speed])

    paper = t_d(RobotConfig())
    assert np.array_equal(t_d(RobotConfig(dribble_speed_m_s=0.4)), paper)  # v_D = v_R
    slow = t_d(RobotConfig(dribble_speed_m_s=0.2))
    assert np.all(slow[0] > paper[0])
    np.testing.assert_allclose(slow[1], paper[1], atol=1e-12)  # the same walk, metres


def test_a_slower_dribble_slows_the_match_holders():
    fast = short(30.0)
    slow = fast.model_copy(update={"teams": [t.model_copy(update={"robot": RobotConfig(**SLOW)})
                                             for t in fast.teams]})
    assert events(slow, 3) != events(fast, 3)


# ---------------------------------------------------------------- contest


def test_contested_balls_are_taken_counted_and_logged_and_never_without_contest():
    on = short(60.0, {"contest": True})
    total_steals = 0
    for seed in (1, 2):
        log = MemoryLog()
        result = play_match(on, seed, log=log, debug=True)
        steals = [r for r in log.records if r.get("type") == "steal"]
        counted = {name: s["steals"] for name, s in result.stats.items()}
        assert sum(counted.values()) == len(steals)
        for name in counted:
            assert counted[name] == sum(1 for r in steals if r["team"] == name)
        for r in steals:
            takes = [x for x in log.records if x.get("type") == "take" and x["t"] == r["t"]]
            assert takes and takes[0]["robot"] == r["robot"] != r["robot_from"]
            assert r["robot"] // 4 != r["robot_from"] // 4
            assert r["touched_s"] >= 0.5 - 1e-9
        total_steals += len(steals)
    assert total_steals > 0
    off = short(60.0)
    for seed in (1, 2):
        assert not events(off, seed, "steal")
        assert all("steals" not in s for s in play_match(off, seed).stats.values())


# ---------------------------------------------------------------- determinism


def test_every_option_on_is_deterministic_and_keeps_the_invariants():
    cfg = short(60.0, ALL_ON)
    cfg = cfg.model_copy(update={"teams": [t.model_copy(update={"robot": RobotConfig(**SLOW)})
                                           for t in cfg.teams]})
    logs = []
    for seed in (7, 7):
        log = MemoryLog()
        play_match(cfg, seed, log=log, debug=True)
        logs.append(log.lines())
    assert logs[0] == logs[1]
    assert any('"type":"steal"' in x for x in logs[0])


def test_the_shipped_realistic_match_is_deterministic_and_kicks_less():
    realistic = load_match_config(ROOT / "configs" / "match-realistic.yaml")
    ideal = load_match_config(ROOT / "configs" / "match.yaml")
    a, b = play_match(realistic, 1), play_match(realistic, 1)
    assert a.to_dict() == b.to_dict()

    def n(r):
        return sum(s["kicks"] for s in r.stats.values())

    assert n(a) < n(play_match(ideal, 1))


# ---------------------------------------------------------------- invariants


def _holder(physics: dict | None = None, phase: Phase = Phase.DRIBBLE, **plan):
    w, c, cfg = parked_world(config(physics=physics or {}))
    w.holder = 1
    w.attach_ball(c)
    w.plan = Plan(1, w.bx, w.by, 0.0, 0, Action((0.0, 0.0), 0.0, "forward"), phase=phase,
                  **plan)
    return w, c, cfg


@pytest.mark.parametrize(("physics", "phase", "plan", "breach", "ok"), [
    ({"grab_time_s": 0.8}, Phase.GRAB, {"until": 0.8}, None, True),
    ({}, Phase.GRAB, {"until": 0.8}, None, False),  # grabbing without a grab time
    ({"grab_time_s": 0.8}, Phase.GRAB, {"until": 1.5}, None, False),  # too long
    ({"grab_time_s": 0.8}, Phase.GRAB, {"until": 0.8}, "move", False),  # moves
    ({"kick_time_s": 0.5}, Phase.KICKING, {"until": 0.5, "kick_s": 0.5}, None, True),
    ({}, Phase.KICKING, {"until": 0.5, "kick_s": 0.5}, None, False),  # no kick time
    ({"kick_time_s": 0.5}, Phase.KICKING, {"until": 0.5, "kick_s": 0.5}, "late", False),
    ({"contest": True}, Phase.DRIBBLE, {"touch": {5: 0.0}}, None, True),
    ({}, Phase.DRIBBLE, {"touch": {5: 0.0}}, None, False),  # contest off
    ({"contest": True}, Phase.DRIBBLE, {"touch": {2: 0.0}}, None, False),  # team-mate
    ({"contest": True}, Phase.DRIBBLE, {"touch": {5: 0.0}}, "late", False),  # overdue
])
def test_the_invariant_checker_knows_grabbing_kicking_and_being_stolen(
        physics, phase, plan, breach, ok):
    w, c, cfg = _holder(physics, phase, **plan)
    w.t = 0.3
    if breach == "move":
        w.vx[1] = 0.1
    if breach == "late":
        w.t = 1.3
    if ok:
        check_world(w, c, cfg)
    else:
        with pytest.raises(InvariantError):
            check_world(w, c, cfg)
