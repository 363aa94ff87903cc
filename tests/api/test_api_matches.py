"""gsscli.api for scripts: play_match, run_tournament, load_results, load_log, and the
per-match logs and replays of a tournament's results folder (issue 15)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gsscli import api
from gsscli.cli import app
from gsscli.sim.log import MemoryLog

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

MATCH = """\
teams:
  - {name: Reds, strategy: gss}
  - {name: Blues, strategy: mc-priority}
half_length_s: 60
seed: 2
"""

TOURNAMENT = """\
name: tiny
teams:
  - {name: GSS, strategy: gss}
  - {name: Greedy, strategy: greedy}
pairings: [[GSS, Greedy]]
matches: 4
seed: 3
match: {half_length_s: 30}
"""


@pytest.fixture
def match_cfg(tmp_path: Path) -> Path:
    p = tmp_path / "m.yaml"
    p.write_text(MATCH)
    return p


@pytest.mark.parametrize(("seed", "swap"), [(4, False), (9, True)])
def test_play_match_returns_what_gss_match_json_prints(match_cfg, seed, swap):
    res = runner.invoke(app, ["match", str(match_cfg), "--seed", str(seed), "--json",
                              "--swap-ends" if swap else "--no-swap-ends"])
    assert res.exit_code == 0, res.output
    got = api.play_match(match_cfg, seed=seed, swap_ends=swap)
    assert got == json.loads(res.stdout)
    assert got["seed"] == seed and got["swap_ends"] is swap
    assert api.play_match(match_cfg, seed=seed + 1, swap_ends=swap) != got


def test_load_log_gives_one_action_row_per_kick(match_cfg, tmp_path):
    log = tmp_path / "m.jsonl"
    res = api.play_match(match_cfg, log=log)
    m = api.load_log(log)
    assert m.header["teams"][0]["name"] == "Reds"
    kicks = [e for e in m.events if e["type"] == "kick"]
    assert len(m.actions) == len(kicks) == sum(s["kicks"] for s in res["stats"].values())
    assert all(e["type"] != "frame" for e in m.events) and m.frames
    for row, ev in zip(m.actions, kicks, strict=True):
        assert list(row) == api.ACTION_COLUMNS
        assert (row["time_s"], row["robot"], row["kick"]) == (ev["t"], ev["robot"], ev["kick"])
        assert [row["start_x"], row["start_y"]] == ev["ball"]
        assert [row["end_x"], row["end_y"]] == ev["end"]
    outcomes = [r["outcome"] for r in m.actions]
    goals = sum(res["score"])
    assert outcomes.count("goal") + outcomes.count("own_goal") == goals
    for team in ("Reds", "Blues"):  # a pass is a take by a team-mate
        assert sum(r["outcome"] == "pass" for r in m.actions if r["team"] == team) == \
            res["stats"][team]["passes_received"]
        assert sum(r["outcome"] == "self_pass" for r in m.actions if r["team"] == team) == \
            res["stats"][team]["self_passes"]


def _ev(t, kind, team=None, **kw):
    rec = {"t": t, "type": kind, **kw}
    if team is not None:
        rec["team_index"], rec["team"] = team, "AB"[team]
    return rec


def test_each_kick_gets_the_outcome_of_what_ended_it():
    events = [
        _ev(0, "half", half=0),
        _ev(1, "kick", 0, robot=1, kick="f", ball=[0, 0], target=None, end=[1, 0]),
        _ev(2, "take", 0, robot=2, pass_from=1),  # pass
        _ev(3, "kick", 0, robot=2, kick="f", ball=[1, 0], target=[2, 0], end=[2, 0]),
        _ev(4, "take", 1, robot=5),  # lost
        _ev(5, "kick", 1, robot=5, kick="f", ball=[2, 0], target=None, end=[3, 0]),
        _ev(6, "goal", 0, robot=5),  # the kicker's team conceded: own goal
        _ev(7, "kick", 0, robot=1, kick="f", ball=[0, 0], target=None, end=[1, 0]),
        _ev(8, "take", 0, robot=1, self_pass=True),  # self pass
        _ev(9, "kick", 0, robot=1, kick="f", ball=[0, 0], target=None, end=[9, 0]),
        _ev(10, "out", 0, robot=1),
        _ev(11, "kick", 1, robot=6, kick="f", ball=[0, 0], target=None, end=[-9, 0]),
        _ev(12, "goal", 1, robot=6),
        _ev(13, "kick", 1, robot=6, kick="f", ball=[0, 0], target=None, end=[0, 1]),
        _ev(14, "penalty", 0, robot=2),  # the other team's penalty: not the end
        _ev(14.5, "take", 1, robot=7),  # after a deflection off an opponent
        _ev(15, "kick", 1, robot=7, kick="f", ball=[0, 0], target=None, end=[0, 1]),
        _ev(16, "half", half=1),
    ]
    from gsscli.sim.logdata import kick_actions

    rows = kick_actions(events)
    assert [r["outcome"] for r in rows] == ["pass", "lost", "own_goal", "self_pass", "out",
                                            "goal", "recovered", "none"]
    assert rows[0]["outcome_robot"] == 2 and rows[1]["target_x"] == 2
    assert rows[-1]["half"] == 0 and rows[-1]["time_s"] == 15


def test_load_log_frames_need_pandas(match_cfg, tmp_path):
    pd = pytest.importorskip("pandas")
    log = tmp_path / "m.jsonl"
    api.play_match(match_cfg, log=log)
    plain, frames = api.load_log(log), api.load_log(log, frame=True)
    assert isinstance(frames.actions, pd.DataFrame)
    assert list(frames.actions.columns) == api.ACTION_COLUMNS
    want = pd.DataFrame(plain.actions, columns=api.ACTION_COLUMNS)
    pd.testing.assert_frame_equal(frames.actions, want)
    assert len(frames.events) == len(plain.events) and len(frames.frames) == len(plain.frames)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("t")
    cfg = tmp / "t.yaml"
    cfg.write_text(TOURNAMENT + "log: {events: true}\n")
    out = api.run_tournament(cfg, out=tmp / "out", workers=1)
    assert out["status"] == "complete" and out["matches_done"] == 4
    return tmp / "out"


def test_run_tournament_returns_what_gss_tournament_json_prints(tmp_path, folder):
    cfg = tmp_path / "t.yaml"
    cfg.write_text(TOURNAMENT)  # without logs: the same config hash, the same results
    res = runner.invoke(app, ["tournament", str(cfg), "--out", str(tmp_path / "cli"),
                              "--workers", "1", "--json"])
    assert res.exit_code == 0, res.output
    cli = json.loads(res.stdout)
    got = api.run_tournament(cfg, out=tmp_path / "api", workers=1)
    for d in (cli, got):
        d.pop("folder")
    assert got == cli
    kept = json.loads((folder / "manifest.json").read_text())["config_hash"]
    assert json.loads((tmp_path / "cli" / "manifest.json").read_text())["config_hash"] == kept
    assert (tmp_path / "cli" / "results.jsonl").read_text().count("\n") == 4


def test_tournament_keeps_each_matchs_event_log(folder):
    for n in range(4):
        info = api.tournament_match(folder, n)
        assert info["log"] is not None
        m = api.load_log(info["log"])
        assert m.header["seed"] == info["seed"] and m.header["swap_ends"] == info["swap_ends"]
        end = next(e for e in m.events if e["type"] == "end")
        assert end["score"] == info["result"]["score"]


def test_load_results_gives_flat_records(folder):
    rows = api.load_results(folder)
    lines = [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]
    assert [(r["pairing"], r["match"]) for r in rows] == [(0, m) for m in range(4)]
    for row, rec in zip(rows, lines, strict=True):
        assert (row["goals_a"], row["goals_b"]) == tuple(rec["score"])
        assert row["goal_diff"] == rec["score"][0] - rec["score"][1]
        assert row["a_kicks"] == rec["stats"]["GSS"]["kicks"]
        assert row["b_possession_share"] == rec["stats"]["Greedy"]["possession_share"]
        assert row["seed"] == rec["seed"] and row["strategy_b"] == "greedy"
    pd = pytest.importorskip("pandas")
    df = api.load_results(folder, frame=True)
    assert isinstance(df, pd.DataFrame) and len(df) == 4
    assert df["goal_diff"].tolist() == [r["goal_diff"] for r in rows]


def test_replay_from_a_kept_log_or_by_replaying_the_seed(folder, tmp_path):
    path, how = api.replay_tournament_match(folder, 1, tmp_path / "a.html")
    assert "kept log" in how and path.stat().st_size > 1000
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    shutil.rmtree(copy / "logs")
    path, how = api.replay_tournament_match(copy, 1, tmp_path / "b.html")
    assert "re-played" in how and "the same result" in how
    # the comparison is real: a record that is not what the seed plays is flagged
    lines = (copy / "results.jsonl").read_text().splitlines()
    rec = json.loads(lines[1])
    rec["score"] = [rec["score"][0] + 7, rec["score"][1]]
    lines[1] = json.dumps(rec)
    (copy / "results.jsonl").write_text("\n".join(lines) + "\n")
    _, how = api.replay_tournament_match(copy, 1, tmp_path / "c.html")
    assert "differs" in how


def test_replayed_match_is_the_kept_one(folder, tmp_path):
    """Re-playing from the plan's seed gives the kept log's events, bit for bit."""
    from gsscli.sim import play_match
    from gsscli.sim.log import read_log
    from gsscli.tournament.config import load_tournament_config

    cfg = tmp_path / "t.yaml"
    cfg.write_text(TOURNAMENT)
    t = load_tournament_config(cfg)
    info = api.tournament_match(folder, 2)
    log = MemoryLog()
    play_match(t.match_config(*t.team_pairs()[0]), info["seed"], swap_ends=info["swap_ends"],
               log=log)
    _, records = read_log(info["log"])
    assert records == log.records[1:]


def test_a_match_out_of_range_is_a_config_error(folder):
    from gsscli.errors import ConfigError

    with pytest.raises(ConfigError, match="no match 4"):
        api.tournament_match(folder, 4)
