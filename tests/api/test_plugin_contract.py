"""The plug-in contract (issue 15): stable robot indices with active flags, validated
actions, a plug-in's stdout kept off the command's, and the Strategy helpers."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest
from typer.testing import CliRunner

from gsscli import api
from gsscli.cli import app
from gsscli.errors import StrategyCrash
from gsscli.model.decision import decide
from gsscli.sim.config import MatchConfig
from gsscli.sim.log import MemoryLog
from gsscli.strategies import Action, GreedyStrategy, GSSStrategy, TeamContext
from gsscli.strategies.base import WorldView

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


class Recorder(GreedyStrategy):
    """Greedy, recording every view it is given (time, own-frame rows, flags)."""

    seen: ClassVar[list[WorldView]] = []

    def decide(self, view: WorldView, rng: np.random.Generator, *,
               record: bool = False) -> Action:
        type(self).seen.append(view)
        return super().decide(view, rng, record=record)


def test_robots_keep_their_index_across_a_sending_off():
    Recorder.seen = []
    rec = "tests.api.test_plugin_contract:Recorder"
    cfg = MatchConfig(teams=[{"name": "GSS", "strategy": "gss"},
                             {"name": "Rec", "strategy": rec}], seed=7)
    log = MemoryLog()
    api.play_match(cfg, log=log)
    events = [r for r in log.records if r["type"] not in ("header", "frame")]
    assert {e["team_index"] for e in events if e["type"] == "penalty"} == {0, 1}
    views = {round(v.time_s, 4): v for v in Recorder.seen}
    off: set[int] = set()
    sign, checked, with_off = 1.0, 0, 0
    for e in events:
        if e["type"] == "half":
            sign = 1.0 if e["attacks_plus"] == "Rec" else -1.0
            off.clear()
        elif e["type"] == "penalty":
            off.add(e["robot"])
        elif e["type"] == "return":
            off.discard(e["robot"])
        elif e["type"] == "take" and e["team_index"] == 1 and e["t"] in views:
            view = views[e["t"]]  # the goalkeeper's clearances ask no strategy
            assert view.own.shape == (4, 3) and view.opponents.shape == (4, 3)
            assert view.own_active.tolist() == [4 + k not in off for k in range(4)]
            assert view.opponents_active.tolist() == [k not in off for k in range(4)]
            for k in range(4):  # own[k] is always robot 4 + k (own frame)
                if 4 + k not in off:
                    x, y, _ = e["robots"][4 + k]
                    assert view.own[k, :2] == pytest.approx([sign * x, sign * y], abs=2e-3)
            assert view.holder == e["robot"] - 4
            checked += 1
            with_off += bool(off)
    assert checked > 50 and with_off > 0  # decisions were made with robots off


def _plugin_config(tmp_path: Path, body: str, seed: int = 5) -> Path:
    (tmp_path / "bad.py").write_text(
        "import math\nfrom gsscli.strategies import Action, GreedyStrategy\n\n\n"
        "class Bad(GreedyStrategy):\n"
        "    def decide(self, view, rng, *, record=False):\n"
        "        a = super().decide(view, rng, record=record)\n"
        f"        {body}\n")
    cfg = tmp_path / "m.yaml"
    cfg.write_text("teams:\n  - {name: Reds, strategy: greedy}\n"
                   "  - {name: Plug, strategy: bad.py:Bad}\n"
                   f"half_length_s: 60\nseed: {seed}\n")
    return cfg


@pytest.mark.parametrize(("body", "shown"), [
    ("return Action(a.displacement, a.rotation, 'lob')", "'lob'"),
    ("return Action(a.displacement, float('nan'), a.kick)", "nan"),
    ("return Action((0.0, math.inf), a.rotation, a.kick)", "inf"),
    ("return Action(a.displacement, a.rotation, None)", "None"),
    ("return Action(None, a.rotation, a.kick)", "None"),
    ("return Action(a.displacement, '0.5', a.kick)", "'0.5'"),
    ("return Action(a.displacement, True, a.kick)", "True"),
    ("return Action(a.displacement, a.rotation, a.kick, target=(1.0, float('nan')))", "nan"),
    ("return None", "NoneType"),
])
def test_a_bad_action_ends_the_match_with_exit_3_and_one_message(tmp_path, body, shown):
    res = runner.invoke(app, ["match", str(_plugin_config(tmp_path, body)), "--json"])
    assert res.exit_code == 3, res.output
    assert res.stdout == ""
    msg = res.stderr.strip()
    assert len(msg.splitlines()) == 1, msg
    for part in ("strategy 'bad.py:Bad'", "team Plug", "seed 5", "t=", shown):
        assert part in msg, (part, msg)


def test_holding_on_purpose_is_not_a_bad_action(tmp_path):
    res = runner.invoke(app, ["match", str(_plugin_config(
        tmp_path, "return Action((math.nan, 0.0), math.nan, '')")), "--json"])
    assert res.exit_code == 0, res.output
    stats = json.loads(res.stdout)["stats"]["Plug"]
    assert stats["kicks"] == 0 and stats["no_kick_decisions"] == stats["decisions"] > 0


def test_a_plugins_print_never_reaches_stdout(tmp_path):
    cfg = _plugin_config(tmp_path, "print('chatty', view.time_s); return a")
    (tmp_path / "bad.py").write_text((tmp_path / "bad.py").read_text().replace(
        "class Bad", "print('at import')\n\n\nclass Bad").replace(
        "    def decide", "    def __init__(self, *a, **k):\n        print('created')\n"
        "        super().__init__(*a, **k)\n\n    def decide"))
    res = runner.invoke(app, ["match", str(cfg), "--json"])
    assert res.exit_code == 0, res.output
    json.loads(res.stdout)  # nothing but the JSON
    assert "chatty" in res.stderr and "created" in res.stderr


def test_api_play_match_raises_strategy_crash(tmp_path):
    with pytest.raises(StrategyCrash, match=r"kick 'lob'.*t=\d+\.\d\d s.*seed 5"):
        api.play_match(_plugin_config(tmp_path, "return Action((0, 0), 0.0, 'lob')"))


# ---- helpers ---------------------------------------------------------------------

TEAM = TeamContext()
VIEW = WorldView(ball=np.array([0.5, 0.2]),
                 own=np.array([[-2.6, 0.0, 0.0], [0.38, 0.2, 0.0], [1.2, -0.8, 0.3],
                               [1.9, 0.4, math.pi]]),
                 opponents=np.array([[2.6, 0.0, math.pi], [1.5, 0.6, math.pi],
                                     [0.95, 0.05, math.pi], [0.0, -1.0, 0.0]]),
                 holder=1, held_s=0.5, time_s=10.0,
                 own_active=np.array([True, True, True, False]),
                 opponents_active=np.array([True, True, False, True]))


def test_active_only_drops_the_sent_off_rows():
    on = VIEW.active_only()
    assert on.own.tolist() == VIEW.own[[0, 1, 2]].tolist()
    assert on.opponents.tolist() == VIEW.opponents[[0, 1, 3]].tolist()
    assert on.holder == 1 and on.held_s == 0.5


def test_gss_helper_is_the_models_gss_without_the_sent_off_robots():
    s = GSSStrategy(TEAM)
    pts = np.array([[1.0, 0.0], [2.0, 0.5], [-1.0, 0.3]])
    from gsscli.model.scoring import gss

    on = VIEW.active_only()
    want = gss(TEAM.model, pts, on.own, on.opponents).gss
    assert s.gss(pts, VIEW) == pytest.approx(want)
    # the same bits as the model's scorer (the helper computes the GSS alone)
    np.testing.assert_array_equal(s.gss(pts, VIEW), want, strict=True)
    # inside decide(), the current view is used
    s.decide(VIEW, np.random.default_rng(0))
    assert s.gss(pts) == pytest.approx(want)
    assert s.gss((1.0, 0.0)).shape == (1,)


def test_decision_map_helper_is_the_papers_map():
    s = GreedyStrategy(TEAM)
    dm = s.decision_map(VIEW, np.random.default_rng(1))
    ref = decide(TEAM, VIEW.active_only(), np.random.default_rng(1))
    assert dm.best == ref.best and np.array_equal(dm.score, ref.score)
    a = GSSStrategy(TEAM).decide(VIEW, np.random.default_rng(1))
    assert a.kick == dm.action().kick and a.target == dm.action().target


@pytest.mark.parametrize("kick", [k.name for k in TEAM.kicks.kicks])
@pytest.mark.parametrize("point", [(2.0, 1.0), (0.9, -0.4), (-1.5, 1.2)])
def test_aim_sends_the_kicks_mean_to_the_point(kick, point):
    a = GreedyStrategy(TEAM).aim(VIEW, point, kick)
    k = next(k for k in TEAM.kicks.kicks if k.name == kick)
    spot = VIEW.ball + np.array(a.displacement)
    heading = VIEW.own[VIEW.holder, 2] + a.rotation  # as the simulator executes it
    mean = spot + k.mu_r * np.array([math.cos(heading + k.mu_theta),
                                     math.sin(heading + k.mu_theta)])
    assert mean == pytest.approx(point, abs=1e-9)
    assert a.target == pytest.approx(point) and a.kick == kick
    assert -math.pi <= a.rotation < math.pi
    still = GreedyStrategy(TEAM).aim(VIEW, point, kick, dribble=False)
    assert still.displacement == (0.0, 0.0) and still.rotation == pytest.approx(a.rotation)


def test_aim_refuses_a_kick_not_in_the_table():
    with pytest.raises(ValueError, match="lob"):
        GreedyStrategy(TEAM).aim(VIEW, (1.0, 1.0), "lob")


def test_worked_example_plays_and_uses_the_helpers():
    from gsscli.sim import load_match_config

    cfg = load_match_config(ROOT / "examples" / "plugin_helpers_match.yaml")
    log = MemoryLog()
    res = api.play_match(cfg, log=log, record_decisions=True)
    kinds = [r.get("decision", {}).get("type") for r in log.records if r["type"] == "kick"
             and r["team_index"] == 0]
    assert "leading-pass" in kinds and None in kinds  # both branches were taken
    assert res["stats"]["LeadingPass"]["passes_received"] > 0


def test_builtin_strategies_ignore_sent_off_robots():
    from gsscli.strategies import get_strategy

    for name in ("gss", "mc-priority", "greedy", "random"):
        s = get_strategy(name)(TEAM)
        full = s.decide(VIEW, np.random.default_rng(3))
        on = s.decide(VIEW.active_only(), np.random.default_rng(3))
        assert full == on, name
    mc = get_strategy("mc-priority")(TEAM)
    full_ev = mc.evaluate(VIEW, np.random.default_rng(3))  # type: ignore[attr-defined]
    on_ev = mc.evaluate(VIEW.active_only(), np.random.default_rng(3))  # type: ignore[attr-defined]
    assert np.array_equal(full_ev.prob, on_ev.prob)
