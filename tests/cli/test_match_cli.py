"""`gss match` through the CLI: the printed result, --json, --log, and user errors."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.sim.log import read_log

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

SHORT = """\
teams:
  - {name: Reds, strategy: gss}
  - {name: Blues, strategy: greedy}
half_length_s: 20
"""


def short_config(tmp_path: Path) -> Path:
    p = tmp_path / "short.yaml"
    p.write_text(SHORT)
    return p


def test_shipped_config_plays_a_full_match_as_json():
    res = runner.invoke(app, ["match", str(ROOT / "configs" / "match.yaml"), "--json"])
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    assert d["teams"] == ["GSS", "Greedy"] and d["duration_s"] == 1200.0
    assert len(d["score"]) == 2 and d["seed"] == 1
    for name in d["teams"]:
        s = d["stats"][name]
        assert sum(s["kicks_by_type"].values()) == s["kicks"] > 0
        assert s["goals"] == d["score"][d["teams"].index(name)]


def test_text_output_shows_the_score_and_every_stat(tmp_path):
    res = runner.invoke(app, ["match", str(short_config(tmp_path)), "--seed", "3"])
    assert res.exit_code == 0, res.output
    first = res.stdout.strip().splitlines()[0]
    assert "Reds" in first and "Blues" in first and "–" in first
    for label in ("goals", "shots on goal", "passes received", "possession", "balls out",
                  "holding calls", "illegal defender calls", "kicks: forward"):
        assert label in res.stdout
    assert "40 s simulated" in res.stdout and "seed 3" in res.stdout


def test_seed_option_and_log_file(tmp_path):
    cfg = short_config(tmp_path)
    log = tmp_path / "out" / "m.jsonl"
    log.parent.mkdir()
    a = runner.invoke(app, ["match", str(cfg), "--seed", "5", "--json", "--log", str(log),
                            "--decisions"])
    b = runner.invoke(app, ["match", str(cfg), "--seed", "5", "--json"])
    c = runner.invoke(app, ["match", str(cfg), "--seed", "6", "--json"])
    assert a.exit_code == b.exit_code == c.exit_code == 0, a.output + b.output + c.output
    assert a.stdout == b.stdout
    assert json.loads(c.stdout)["seed"] == 6
    header, records = read_log(log)
    assert header["seed"] == 5 and [t["name"] for t in header["teams"]] == ["Reds", "Blues"]
    events = [r for r in records if r["type"] != "frame"]
    assert len(events) == json.loads(a.stdout)["events_count"]
    assert any(r["type"] == "kick" and "decision" in r for r in events)


def test_user_errors_are_one_line_each_and_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.replace("greedy", "greedyy"))
    res = runner.invoke(app, ["match", str(bad)])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"error: {bad}:3:") and "greedyy" in res.stderr
    assert "Traceback" not in res.output
    missing = runner.invoke(app, ["match", str(tmp_path / "none.yaml")])
    assert missing.exit_code == 2 and "no such file" in missing.stderr
    unwritable = runner.invoke(app, ["match", str(short_config(tmp_path)), "--log",
                                     str(tmp_path / "no" / "dir" / "m.jsonl")])
    assert unwritable.exit_code == 2 and "cannot write the log" in unwritable.stderr


def test_help_has_an_example():
    res = runner.invoke(app, ["match", "--help"])
    assert res.exit_code == 0
    assert "gss match configs/match.yaml" in res.stdout and "--log" in res.stdout
