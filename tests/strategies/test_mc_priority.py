"""`mc-priority`, second reading (``spec/baselines.md``): aimed headings, safe / gain /
receivers per sample, the value ranking and the clear rule, the parameters, and the
first reading kept reachable — bit for bit — by :data:`FIRST_READING`.

Situations are in the team's own frame (attacking +x; goal line at x = 2.7, posts at
y = ±0.4); index 0 of ``own`` is the goalkeeper. The holder stands behind the ball at
contact distance, as the simulator puts it.
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from gsscli.configs.reader import load_yaml
from gsscli.sim.config import MatchConfig
from gsscli.sim.log import MemoryLog, dumps
from gsscli.sim.match import play_match
from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, TeamContext, WorldView
from gsscli.strategies import mc_priority as mcp
from gsscli.strategies.catalog import describe_params
from gsscli.strategies.mc_priority import FIRST_READING, Evaluation, decision_bytes
from gsscli.strategies.registry import MCPrioritySpec, parse_strategy_spec
from tests.strategies import mc_priority_reference as ref

ROOT = Path(__file__).resolve().parents[2]
TEAM = TeamContext()
REACH = TEAM.robot.radius_m + TEAM.field.ball_radius_m
HALF_L = TEAM.field.half_length
PI = math.pi


def holder_at(bx: float, by: float, heading: float) -> list[float]:
    return [bx - REACH * math.cos(heading), by - REACH * math.sin(heading), heading]


def view(ball: tuple[float, float], own: list[list[float]], opp: list[list[float]],
         holder: int = 1, held_s: float = 0.0) -> WorldView:
    return WorldView(ball=np.array(ball, dtype=float), own=np.array(own, dtype=float),
                     opponents=np.array(opp, dtype=float), holder=holder, held_s=held_s)


def mc(**params: object) -> MCPriorityStrategy:
    return MCPriorityStrategy(TEAM, MCPriorityParams(**params))  # type: ignore[arg-type]


# Midfield; teammate 2 ahead on the left, teammate 3 behind (a free defender).
MID = view((0.0, 0.0), [[-2.5, 0.3, 0], holder_at(0.0, 0.0, 0.0), [1.2, 0.9, PI],
                        [-1.2, -0.9, 0]],
           [[2.5, 0, PI], [1.0, -1.2, PI], [2.0, 1.5, PI], [-0.2, 1.6, 0]])


# ------------------------------------------------------------------ the first reading

# Recorded on the first-reading code (commit c34f983) before the second reading was
# written: 2 × 120 s, seed 11, frames off; score, kicks of A and B, and the SHA-256 of
# every log record but the header, for GSS vs mc-priority and mc-priority vs greedy.
# GSS vs mc-priority re-recorded when the Gaussian filter got one summation order
# (issue 12, docs/performance.md): until then the GSS team's filtered scores came from
# BLAS matrix products whose last bits depend on the CPU, and the match recorded at
# c34f983 ((3, 1), 42, 58, 70def0d4…) was reproduced on an AVX-512 machine, not on an
# AVX2 one. mc-priority vs greedy involves no GSS and is as recorded at c34f983.
FIRST_READING_RECORDED = [
    ("gss", "mc", (4, 0), 42, 57,
     "231aeb4626c9beee8b14233844121329e9643b7ebe871cfa52929fe07b884b0c"),
    ("mc", "greedy", (0, 5), 92, 28,
     "c7515ba65ba0d875f91f2c92041a8dfb4cb68e4e166a57772e3efe2419440446"),
]


@pytest.mark.parametrize(("a", "b", "score", "kicks_a", "kicks_b", "digest"),
                         FIRST_READING_RECORDED, ids=["gss-vs-mc", "mc-vs-greedy"])
def test_the_first_reading_reproduces_its_recorded_matches_bit_for_bit(
        a: str, b: str, score: tuple[int, int], kicks_a: int, kicks_b: int, digest: str
) -> None:
    first = {"strategy": "mc-priority", **FIRST_READING}
    cfg = MatchConfig.model_validate({
        "name": "first reading",
        "teams": [{"name": "A", "strategy": first if a == "mc" else a},
                  {"name": "B", "strategy": first if b == "mc" else b}],
        "half_length_s": 120.0, "log": {"frame_interval_s": 0}})
    log = MemoryLog()
    r = play_match(cfg, 11, log=log)
    assert (r.score, r.stats["A"]["kicks"], r.stats["B"]["kicks"]) == (score, kicks_a, kicks_b)
    text = "\n".join(dumps(x) for x in log.records if x["type"] != "header")
    assert hashlib.sha256(text.encode()).hexdigest() == digest


def test_first_reading_is_the_old_rule_set() -> None:
    p = MCPriorityParams(**FIRST_READING)
    assert (p.aimed, p.intercept_radius_m, p.min_gain_m, p.rank_by, p.receivers,
            p.clear_by) == (False, 0.0, None, "probability", "all", "line")
    assert (p.shoot_threshold, p.pass_threshold, p.self_pass_threshold) == (0.5, 0.6, 0.6)


# ------------------------------------------------------------------ candidates

def test_aimed_headings_send_each_kick_at_the_goal_and_the_field_teammates() -> None:
    s = mc(lead_m=0.5)
    kick, heading, _ = s.candidates(MID)
    n_kicks = len(TEAM.kicks.kicks)
    # 16 fixed + goal centre, ± W/4 + 2 field teammates + their leads, per kick.
    assert len(kick) == n_kicks * (16 + 3 + 2 + 2)
    quarter = TEAM.field.goal_width_m / 4
    targets = [(HALF_L, 0.0), (HALF_L, quarter), (HALF_L, -quarter), (1.2, 0.9),
               (-1.2, -0.9), (1.7, 0.9), (-0.7, -0.9)]
    mu = TEAM.kick_arrays.mu_theta
    for k in range(n_kicks):
        aims = np.sort(wrap_(heading[kick == k] + mu[k]))
        for tx, ty in targets:
            want = math.atan2(ty - MID.ball[1], tx - MID.ball[0])
            assert np.min(np.abs(wrap_(aims - want))) < 1e-9, (k, tx, ty)
    # Neither the goalkeeper (index 0) nor the kicker is aimed at.
    keeper = math.atan2(0.3 - MID.ball[1], -2.5 - MID.ball[0])
    forward = np.flatnonzero(kick == 0)
    assert np.min(np.abs(wrap_(heading[forward] - keeper))) > 0.1
    # Without `aimed`, only the fixed headings remain.
    k0, h0, _ = mc(aimed=False).candidates(MID)
    assert len(k0) == n_kicks * 16
    np.testing.assert_allclose(np.unique(h0), 2 * np.pi * np.arange(16) / 16)


def wrap_(a: np.ndarray | float) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def test_aimed_headings_out_of_turning_time_are_dropped() -> None:
    late = view(tuple(MID.ball), MID.own.tolist(), MID.opponents.tolist(),
                held_s=TEAM.params.hold_time_s - 0.3)
    _, _, rot = mc().candidates(late)
    assert len(rot) > 0 and np.all(np.abs(rot) / TEAM.model.omega <= 0.3 + 1e-12)


# ------------------------------------------------------------------ per-sample objectives

def test_an_opponent_on_the_roll_makes_a_pass_unsafe() -> None:
    # A teammate free 1.9 m ahead; an opponent 1 m out, 0.1 m off the line.
    own = [[-2.5, 0, 0], holder_at(0.0, 0.0, 0.0), [1.9, 0.0, 0.0], [-1.5, 1.5, 0]]
    opp = [[2.5, 1.0, PI], [1.0, 0.1, PI], [2.4, 1.6, PI], [2.4, -1.6, PI]]
    v = view((0.0, 0.0), own, opp)
    ev = mc(intercept_radius_m=0.2, min_gain_m=0.5).evaluate(v, np.random.default_rng(2))
    ev0 = mc(intercept_radius_m=0.0, min_gain_m=0.5).evaluate(v, np.random.default_rng(2))
    # The forward kick (kick 0) straight at the teammate: many of its rolls pass the
    # opponent's centre within 0.2 m.
    straight = np.flatnonzero((ev.kick == 0) & np.isclose(ev.heading, 0.0))[0]
    assert ev0.prob[straight, 1] > 0.35
    assert ev.prob[straight, 1] < 0.6 * ev0.prob[straight, 1]
    assert np.all(ev.prob[:, 1:3] <= ev0.prob[:, 1:3])
    np.testing.assert_array_equal(ev.prob[:, [0, 3]], ev0.prob[:, [0, 3]])


def test_clear_of_measures_distance_to_the_segment() -> None:
    b0 = np.array([0.0, 0.0])
    ends = np.array([[2.0, 0.0], [0.5, 0.0], [2.0, 2.0]])
    robot = np.array([[1.0, 0.15, 0.0]])
    np.testing.assert_array_equal(ref._clear_of(ends, b0, robot, 0.2), [False, True, True])
    np.testing.assert_array_equal(ref._clear_of(ends, b0, robot, 0.1), [True, True, True])
    assert ref._clear_of(ends, b0, np.zeros((0, 3)), 0.2).all()


def test_a_pass_must_gain_ground() -> None:
    ev = mc(min_gain_m=0.5).evaluate(MID, np.random.default_rng(1))
    ev0 = mc(min_gain_m=None).evaluate(MID, np.random.default_rng(1))
    short = np.all(ev.finals[..., 0] < MID.ball[0] + 0.5, axis=1)
    assert np.all(ev.prob[short, 1:3] == 0)
    assert np.any(ev0.prob[short, 1] > 0.5)  # the free defender behind was a "pass"
    gained = ev.finals[..., 0] >= MID.ball[0] + 0.5
    assert np.all(ev.prob[:, 1] <= gained.mean(axis=1) + 1e-12)


def test_the_goalkeeper_receives_only_with_receivers_all() -> None:
    # Only the goalkeeper is free; the field teammates are marked.
    own = [[-2.4, 0.0, 0.0], holder_at(-1.2, 0.0, PI), [0.5, 1.4, 0], [0.5, -1.4, 0]]
    opp = [[2.5, 0, PI], [0.6, 1.3, PI], [0.6, -1.3, PI], [-0.7, 0.2, PI]]
    v = view((-1.2, 0.0), own, opp)
    rules = {"min_gain_m": None, "intercept_radius_m": 0.0}
    field = mc(receivers="field", **rules).evaluate(v, np.random.default_rng(4))
    anyone = mc(receivers="all", **rules).evaluate(v, np.random.default_rng(4))
    assert anyone.prob[:, 1].max() >= 0.9 and field.prob[:, 1].max() < 0.5
    np.testing.assert_array_equal(mc(receivers="field").receivers(v), np.array(own[2:]))
    keeper_kicks = view((-1.2, 0.0), own, opp, holder=0)
    np.testing.assert_array_equal(mc(receivers="field").receivers(keeper_kicks),
                                  np.array(own[1:]))


def test_value_is_the_stop_x_with_goals_counted_beyond_the_line() -> None:
    shoot = view((2.2, 0.0), [[-2.5, 0, 0], holder_at(2.2, 0.0, 0.0), [0, 1, 0], [0, -1, 0]],
                 [[-2.0, 1.5, 0], [-1.0, 1.0, 0], [-1.0, -1.0, 0], [-0.5, 0, 0]])
    ev = mc().evaluate(shoot, np.random.default_rng(0))
    sure = ev.prob[:, 0] == 1.0
    assert np.any(sure)
    np.testing.assert_allclose(ev.value[sure], HALF_L + 1.0)
    # A candidate with no goal (nor own goal) has the mean stop x as its value.
    none = (ev.prob[:, 0] == 0) & (ev.prob[:, 3] == 1)
    np.testing.assert_allclose(ev.value[none], ev.finals[none, :, 0].mean(axis=1))
    # Right in front of the own goal, the back kick into it is worth −L/2 − 5.
    own_goal = view((-2.3, 0.0), [[-2.6, 1.0, 0], holder_at(-2.3, 0.0, 0.0)], [[0, 0, 0]])
    ev = mc().evaluate(own_goal, np.random.default_rng(0))
    back = (ev.kick == 6) & np.isclose(ev.heading, 0.0)
    assert ev.value[back].item() < -HALF_L


# ------------------------------------------------------------------ priority and ranking

def _evaluation(prob: list[list[float]], rotation: list[float], value: list[float]
                ) -> Evaluation:
    n = len(prob)
    return Evaluation(kick=np.zeros(n, dtype=np.intp), heading=np.zeros(n),
                      rotation=np.array(rotation), prob=np.array(prob),
                      finals=np.zeros((n, 1, 2)), value=np.array(value))


def test_rank_by_value_takes_the_best_value_among_the_likely_enough() -> None:
    s = mc(shoot_threshold=0.35, pass_threshold=0.6, self_pass_threshold=0.6)
    #                   shoot pass  self clear
    ev = _evaluation([[0.30, 0.95, 0.0, 1.0],     # sure, backwards
                      [0.10, 0.61, 0.0, 1.0],     # likely enough, far up
                      [0.00, 0.40, 0.0, 1.0]],    # further still, too risky
                     [0.0, 0.3, 0.0], [-1.0, 1.5, 2.0])
    assert (s.choose(ev).objective, s.choose(ev).index) == ("pass", 1)
    assert mc(rank_by="probability").choose(ev).index == 0
    # Self-pass the same way; a value tie goes to the shorter turn.
    ev = _evaluation([[0.0, 0.0, 0.7, 1.0], [0.0, 0.0, 0.9, 1.0], [0.0, 0.0, 0.6, 1.0]],
                     [0.5, -0.6, -0.2], [1.0, 1.0, 1.0])
    assert (s.choose(ev).objective, s.choose(ev).index) == ("self-pass", 2)
    # Shooting is by P(goal), not by value.
    ev = _evaluation([[0.40, 0.0, 0.0, 1.0], [0.36, 0.0, 0.0, 1.0]], [0.0, 0.0], [0.5, 3.0])
    assert (s.choose(ev).objective, s.choose(ev).index) == ("shoot", 0)


def test_the_clear_rule() -> None:
    ev = _evaluation([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.7]], [0.0, 0.0], [-0.5, 0.8])
    assert (mc(clear_by="value").choose(ev).objective, mc(clear_by="value").choose(ev).index) \
        == ("clear", 1)
    assert mc(clear_by="line").choose(ev).index == 0


# ------------------------------------------------------------------ parameters

def test_the_new_parameters_are_validated_and_listed() -> None:
    rows = {r.name: r for r in describe_params(MCPriorityParams)}
    for name in ("aimed", "lead_m", "intercept_radius_m", "min_gain_m", "rank_by",
                 "receivers", "clear_by"):
        assert name in rows and rows[name].description, name
    assert rows["lead_m"].bounds == "≥ 0, ≤ 5"
    assert rows["intercept_radius_m"].bounds == "≥ 0, ≤ 2"
    assert rows["min_gain_m"].bounds == "≥ 0, ≤ 5"
    for bad in ({"lead_m": -0.1}, {"intercept_radius_m": 3}, {"min_gain_m": -1},
                {"rank_by": "gain"}, {"receivers": "keeper"}, {"clear_by": "far"},
                {"aimed": "yes please"}, {"lead_m": True}):
        with pytest.raises(ValidationError):
            MCPriorityParams(**bad)  # type: ignore[arg-type]
    assert MCPriorityParams(min_gain_m=None).min_gain_m is None


def test_the_shipped_config_is_the_built_in_default_and_names_its_tuning_run() -> None:
    path = ROOT / "configs" / "mc_priority.yaml"
    spec = parse_strategy_spec(str(path))
    assert isinstance(spec, MCPrioritySpec)
    assert spec.build_params() == MCPriorityParams()
    data, _ = load_yaml(path)
    missing = set(MCPriorityParams.model_fields) - set(data)
    assert not missing, f"configs/mc_priority.yaml leaves out {sorted(missing)}"
    text = path.read_text(encoding="utf-8")
    assert "tournaments/tune-mc-priority.yaml" in text
    p = MCPriorityParams()  # the second reading, spec/baselines.md
    assert (p.aimed, p.lead_m, p.intercept_radius_m, p.min_gain_m, p.rank_by, p.receivers,
            p.clear_by) == (True, 0.5, 0.2, 0.5, "value", "field", "value")


def test_memory_estimate_counts_the_aimed_headings() -> None:
    p = MCPriorityParams(n_dir=10, n_samples=20)
    assert decision_bytes(p, 7) == (10 + mcp.MAX_AIMED) * 7 * 20 * mcp.BYTES_PER_SAMPLE
    assert decision_bytes(MCPriorityParams(n_dir=10, n_samples=20, aimed=False), 7) \
        == 10 * 7 * 20 * mcp.BYTES_PER_SAMPLE
    keeper_kicks = view((-2.0, 0.0), [holder_at(-2.0, 0.0, 0.0), [0, 1, 0], [0, -1, 0],
                                      [1, 0, 0]], [[2, 0, PI]], holder=0)
    assert len(mc().aim_points(keeper_kicks)) == mcp.MAX_AIMED


def test_the_record_holds_the_values() -> None:
    a = mc().decide(MID, np.random.default_rng(1), record=True)
    assert a.info is not None
    assert len(a.info["values"]) == len(a.info["candidates"])
    facts = dict(MCPriorityStrategy.replay_view(a.info)["facts"])  # type: ignore[index]
    assert "mean value" in facts
