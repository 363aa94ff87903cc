"""Whole matches: determinism, invariants every step, the log, the result, and the
statistical checks (no side bias, plausible full-length matches)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from gsscli.sim import load_match_config, play_match
from gsscli.sim.invariants import InvariantError, check_world
from gsscli.sim.log import MemoryLog, read_log
from gsscli.sim.state import Plan
from gsscli.strategies.base import Action
from gsscli.strategies.registry import parse_strategy_spec
from tests.sim.sim_helpers import config, parked_world

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "configs" / "match.yaml"
STAT_KEYS = {"goals", "shots_on_goal", "kicks_by_type", "passes_received",
             "possession_share", "balls_out", "holding_calls", "illegal_defender_calls"}


def short(a: str = "gss", b: str = "greedy", half: float = 30.0, **over):
    return config(a, b, half_length_s=half, **over)


# ---------------------------------------------------------------- determinism


def test_same_seed_gives_an_identical_log_and_another_seed_another_match():
    cfg = short(half=40.0)
    logs = []
    for seed in (3, 3, 4):
        log = MemoryLog()
        play_match(cfg, seed, log=log, record_decisions=True)
        logs.append(log.lines())
    assert logs[0] == logs[1]
    assert logs[0] != logs[2]
    kicks = [json.loads(x) for x in logs[0] if '"type":"kick"' in x]
    assert kicks, "no kick in 80 s"


def test_a_generator_and_its_seed_give_the_same_match():
    cfg = short(half=20.0)
    a, b = MemoryLog(), MemoryLog()
    ra = play_match(cfg, 9, log=a)
    rb = play_match(cfg, rng=np.random.default_rng(9), log=b)
    assert a.records[1:] == b.records[1:]  # the header names the seed (None for b)
    assert ra.score == rb.score and rb.seed is None and ra.seed == 9


def test_log_file_round_trips(tmp_path):
    cfg = short(half=15.0)
    mem = MemoryLog()
    play_match(cfg, 2, log=mem)
    path = tmp_path / "m.jsonl"
    play_match(cfg, 2, log=path)
    header, records = read_log(path)
    assert [header, *records] == mem.records
    assert path.read_text().splitlines() == mem.lines()


# ---------------------------------------------------------------- invariants


@pytest.mark.parametrize(("a", "b", "over"), [
    ("gss", "greedy", {}),
    ("gss", "gss", {"swap_ends": True}),
    ("random", "mc-priority", {}),
    ("random", "greedy", {"referee": {"goals": False, "ball_out": False, "holding": False,
                                      "illegal_defender": False}}),
    ("greedy", "random", {"behaviour": {"keeper_ball": "clear"}, "dt_s": 0.1}),
])
def test_invariants_hold_at_every_step(a, b, over):
    cfg = short(a, b, half=60.0, **over)
    for seed in (1, 2):
        play_match(cfg, seed, debug=True)  # raises InvariantError on the first breach


def test_the_invariant_checker_catches_each_breach():
    w, c, cfg = parked_world()
    check_world(w, c, cfg)  # the parked world is fine
    breaches = {
        "not finite": lambda: w.x.__setitem__(3, math.nan),
        "off the carpet": lambda: setattr(w, "by", 2.5),
        "overlap": lambda: (w.x.__setitem__(2, w.x[1] + 0.1), w.y.__setitem__(2, w.y[1])),
        "penalty area": lambda: (w.x.__setitem__(2, -2.4), w.y.__setitem__(2, 0.0)),
        "front": lambda: setattr(w, "holder", 1),
    }
    for words, breach in breaches.items():
        w, c, cfg = parked_world()
        breach()
        with pytest.raises(InvariantError):
            check_world(w, c, cfg)
        del words
    w, c, cfg = parked_world()
    w.holder = 1
    w.attach_ball(c)
    w.plan = Plan(1, w.bx, w.by, 0.0, 0, Action((0.0, 0.0), 0.0, "forward"))
    check_world(w, c, cfg)  # a proper holder is fine


# ---------------------------------------------------------------- result and log schema


def test_result_and_log_carry_what_replays_and_reports_need():
    cfg = short(half=30.0, log={"frame_interval_s": 0.2})
    log = MemoryLog()
    res = play_match(cfg, 5, log=log, record_decisions=True)
    d = json.loads(json.dumps(res.to_dict()))
    assert d["teams"] == ["A", "B"] and d["duration_s"] == 60.0
    assert len(d["score"]) == 2 and all(isinstance(g, int) for g in d["score"])
    assert set(d["stats"]) == {"A", "B"}
    for s in d["stats"].values():
        assert STAT_KEYS <= set(s)
    share = d["stats"]["A"]["possession_share"] + d["stats"]["B"]["possession_share"]
    assert share == pytest.approx(1.0, abs=1e-3)
    assert d["score"] == [d["stats"]["A"]["goals"], d["stats"]["B"]["goals"]]

    header, *rest = log.records
    assert header["type"] == "header" and [t["name"] for t in header["teams"]] == ["A", "B"]
    assert header["field"]["length_m"] == 5.4 and len(header["robot_radius_m"]) == 8
    frames = [r for r in rest if r["type"] == "frame"]
    events = [r for r in rest if r["type"] != "frame"]
    assert len(frames) == 300  # 60 s / 0.2 s
    assert np.diff([f["t"] for f in frames]) == pytest.approx(0.2)
    assert d["events_count"] == len(events)
    for r in rest:
        assert len(r["robots"]) == 8 and all(len(p) == 3 for p in r["robots"])
        assert len(r["ball"]) == 2
    assert [r["t"] for r in rest] == sorted(r["t"] for r in rest)
    types = {r["type"] for r in events}
    assert {"half", "kickoff", "take", "kick", "end"} <= types
    gss_kicks = [r for r in events if r["type"] == "kick" and r["team"] == "A"]
    assert gss_kicks and all(r["decision"]["type"] == "gss" for r in gss_kicks)
    kicks_logged = sum(1 for r in events if r["type"] == "kick" and r["team"] == "B")
    assert kicks_logged == sum(d["stats"]["B"]["kicks_by_type"].values())


def test_ends_swap_at_half_time_and_swap_ends_flips_the_first_half():
    for swap, first in ((False, "A"), (True, "B")):
        log = MemoryLog()
        play_match(short(half=5.0), 1, log=log, swap_ends=swap)
        halves = [r for r in log.records if r["type"] == "half"]
        assert [h["attacks_plus"] for h in halves] == [first, "B" if first == "A" else "A"]
        kickoffs = [r["team"] for r in log.records if r["type"] == "kickoff"]
        assert kickoffs[0] == "A"  # team A kicks off the first half either way


# ---------------------------------------------------------------- statistics


@pytest.mark.slow
def test_no_side_bias_one_strategy_against_itself():
    """GSS against GSS over 100 short matches, team A always starting at the −x end:
    the mean goal difference A − B has a 95% interval that contains 0 (kick-off
    order, robot indices and the frame rotation favour nobody)."""
    cfg = short("gss", "gss", half=60.0)
    gd = np.array([play_match(cfg, seed).goal_difference for seed in range(100)])
    half = 1.96 * gd.std(ddof=1) / math.sqrt(len(gd))
    assert np.count_nonzero(gd) >= 20, "too few decided matches: the test would say nothing"
    assert abs(gd.mean()) <= half, f"mean {gd.mean():.3f} ± {half:.3f}"


def _with_gss_params(cfg, **params):
    team = cfg.teams[0]
    spec = parse_strategy_spec({"strategy": "gss", **params})
    return cfg.model_copy(update={"teams": [team.model_copy(update={"strategy": spec}),
                                            cfg.teams[1]]})


@pytest.mark.slow
def test_full_length_default_matches_are_plausible():
    """The shipped config, full length (8 seeds): a realistic number of goals (not 0–0
    every time, not dozens), balls do go out, and GSS beats greedy — the faithful
    model modestly (its pathology, see gsscli.sim), with the documented remedy
    ``shoot_margin`` clearly."""
    cfg = load_match_config(SHIPPED)
    assert cfg.duration_s == 1200.0
    results = [play_match(cfg, seed) for seed in range(1, 9)]
    totals = [sum(r.score) for r in results]
    assert all(1 <= t <= 30 for t in totals), totals
    assert all(r.stats[n]["balls_out"] > 0 for r in results for n in r.teams)
    gd = [r.goal_difference for r in results]
    wins, losses = sum(g > 0 for g in gd), sum(g < 0 for g in gd)
    assert wins >= 2 * losses + 1 and np.mean(gd) >= 1.0, gd

    remedied = _with_gss_params(cfg, shoot_margin=0.4)
    gd_r = [play_match(remedied, seed).goal_difference for seed in range(1, 5)]
    assert min(gd_r) > 0 and np.mean(gd_r) >= 3.0, gd_r
