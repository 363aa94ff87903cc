"""The replay document and page: hand-made logs with known answers (frames, the
world-frame turn of a team's decision data, outcomes), real simulated logs (every
GSS kick's chosen grid point is its logged target), the self-contained HTML and the
`gss replay` command. The page in a browser: ``test_browser.py``."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.models import default_kick_table
from gsscli.replay import LogFormatError, ReplayRecorder, build_replay, encode_replay
from gsscli.replay.build import render_html
from gsscli.replay.decisions import world_decision
from gsscli.sim import load_match_config, play_match
from gsscli.sim.log import SCHEMA_VERSION, JsonlWriter, MemoryLog

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


# ---- a tiny log, by hand ------------------------------------------------------------
def _robots(dx: float = 0.0) -> list[list[float]]:
    return [[-2.4 + dx, 0.0, 0.0], [-1.0, 0.5, 0.1], [-1.0, -0.5, -0.1], [-0.5, 0.0, 0.0],
            [2.4, 0.0, 3.142], [1.0, 0.5, 3.0], [1.0, -0.5, -3.0], [0.5, 0.0, 3.142]]


def _header(**kw: Any) -> dict[str, Any]:
    h = {"type": "header", "version": SCHEMA_VERSION,
         "teams": [{"name": "A", "strategy": "gss", "colour": "red"},
                   {"name": "B", "strategy": "mc-priority", "colour": None}],
         "field": {"length_m": 5.4, "width_m": 3.6}, "robot_radius_m": [0.12] * 8,
         "ball_radius_m": 0.042, "post_radius_m": 0.02, "dt_s": 0.05, "half_length_s": 600,
         "halves": 2, "seed": 7, "swap_ends": False, "frame_interval_s": 0.1,
         "kicks": {"A": default_kick_table().names(), "B": default_kick_table().names()}}
    h.update(kw)
    return h


def _frame(t: float, ball: tuple[float, float], holder: int | None = None,
           off: list[int] | None = None, dx: float = 0.0) -> dict[str, Any]:
    rec: dict[str, Any] = {"t": t, "type": "frame", "ball": list(ball), "robots": _robots(dx),
                           "holder": holder}
    if off:
        rec["off"] = off
    return rec


def _ev(t: float, kind: str, team: int | None, **kw: Any) -> dict[str, Any]:
    rec: dict[str, Any] = {"t": t, "type": kind}
    if team is not None:
        rec["team"], rec["team_index"] = "AB"[team], team
    rec.update(kw)
    rec.setdefault("ball", [0.0, 0.0])
    rec.setdefault("robots", _robots())
    return rec


# A 2×2 decision map in the team's own frame: radii 0.5, 1.0 m; headings 0, π/2.
GSS_INFO = {"type": "gss", "ball": [0.3, -0.2], "radii": [0.5, 1.0],
            "headings": [0.0, math.pi / 2], "score": [[0.1, -1.0], [0.3, 0.2]],
            "best": 2, "gss_now": 0.05}


def _tiny_log() -> list[dict[str, Any]]:
    """Half 1 (A attacks +x), a pass A#1 → A#2, an out, a penalty, half 2 (B attacks
    +x... A attacks −x) with a kick whose decision data are in A's turned frame."""
    return [
        _header(),
        _ev(0.0, "half", None, half=0, attacks_plus="A", robots=[[0.0, 0.0, 0.0]] * 8),
        _ev(0.0, "kickoff", 0, reason="half"),
        _frame(0.1, (0.0, 0.0), holder=None),
        _ev(0.1, "take", 0, robot=1),
        _frame(0.2, (0.01, 0.0), holder=1, dx=0.001),
        _ev(0.2, "kick", 0, robot=1, kick="forward", ball=[0.01, 0.0], target=[0.81, 0.0],
            r=0.8, angle=0.0, end=[0.81, 0.0], on_target=False, decision=GSS_INFO),
        _frame(0.3, (0.3, 0.0)),
        _ev(0.35, "take", 0, robot=2, pass_from=1),
        _ev(0.4, "kick", 0, robot=2, kick="back", ball=[0.8, 0.0], target=None, r=0.9,
            angle=3.14, end=[-0.1, 0.0], on_target=False),
        _ev(0.5, "out", 0, robot=2, line="side", crossing=[0.5, 1.8], replaced=[-0.5, 1.4],
            ball=[-0.5, 1.4]),
        _ev(0.6, "penalty", 1, robot=5, reason="illegal_defender", until=30.6),
        _frame(0.7, (-0.5, 1.4), off=[5]),
        _ev(0.75, "return", 1, robot=5),
        _frame(0.8, (-0.5, 1.4)),
        _ev(0.8, "half", None, half=1, attacks_plus="B"),
        _ev(0.8, "kickoff", 1, reason="half"),
        _ev(0.85, "take", 0, robot=3),
        _ev(0.9, "kick", 0, robot=3, kick="forward", ball=[-0.3, 0.2], target=[-1.3, 0.2],
            r=1.0, angle=3.14, end=[-1.2, 0.25], on_target=False, decision=GSS_INFO),
        _ev(1.2, "goal", 0, robot=3, own_goal=False, crossing=[-2.7, 0.1], score=[1, 0]),
        _ev(1.2, "kickoff", 1, reason="goal"),
        _ev(1.3, "end", None, score=[1, 0]),
    ]


def _undelta(col: list[int]) -> np.ndarray:
    return np.cumsum(np.asarray(col, dtype=np.int64))


def test_timeline_decodes_to_the_logged_states_in_mm() -> None:
    log = _tiny_log()
    doc = encode_replay(log[0], log[1:])
    tl = doc["timeline"]
    states = [r for r in log[1:] if r["type"] != "half"]  # a half has no state of its own
    assert tl["n"] == len(states)
    np.testing.assert_array_equal(_undelta(tl["t_ms"]), [round(r["t"] * 1000) for r in states])
    np.testing.assert_array_equal(_undelta(tl["ball_x"]),
                                  [round(r["ball"][0] * 1000) for r in states])
    for i in range(8):
        np.testing.assert_array_equal(_undelta(tl["x"][i]),
                                      [round(r["robots"][i][0] * 1000) for r in states])
        np.testing.assert_array_equal(_undelta(tl["th"][i]),
                                      [round(r["robots"][i][2] * 1000) for r in states])


def test_events_point_at_their_states_and_halves_at_the_kickoff() -> None:
    log = _tiny_log()
    doc = encode_replay(log[0], log[1:])
    evs = doc["events"]
    assert [e["type"] for e in evs] == [r["type"] for r in log[1:] if r["type"] != "frame"]
    t_ms = _undelta(doc["timeline"]["t_ms"])
    for e in evs:
        assert t_ms[e["i"]] == round(e["t"] * 1000)
    half0, kickoff0 = evs[0], evs[1]
    assert half0["i"] == kickoff0["i"] == 0  # not the all-zero pre-kick-off snapshot
    assert doc["halves"] == [{"t": 0.0, "half": 0, "attacks_plus": 0},
                             {"t": 0.8, "half": 1, "attacks_plus": 1}]
    assert doc["duration_s"] == pytest.approx(1.3)


def test_holder_and_removed_robots_follow_frames_and_events() -> None:
    log = _tiny_log()
    doc = encode_replay(log[0], log[1:])
    tl, evs = doc["timeline"], doc["events"]
    by = {(e["type"], e["t"]): e["i"] for e in evs}
    assert tl["holder"][by[("take", 0.1)]] == 1
    assert tl["holder"][by[("kick", 0.2)]] == -1
    assert tl["off"][by[("penalty", 0.6)]] == 1 << 5
    assert tl["off"][by[("return", 0.75)]] == 0
    frame_07 = by[("penalty", 0.6)] + 1
    assert tl["off"][frame_07] == 1 << 5 and tl["holder"][frame_07] == -1


def test_kick_outcomes_name_what_became_of_the_ball() -> None:
    log = _tiny_log()
    kicks = [e for e in encode_replay(log[0], log[1:])["events"] if e["type"] == "kick"]
    assert kicks[0]["outcome"] == "pass received by A #2"
    assert kicks[1]["outcome"] == "out over the side line"
    assert kicks[2]["outcome"] == "GOAL"
    assert kicks[0]["outcome_i"] > kicks[0]["i"]


def test_gss_decision_in_the_frame_of_a_team_attacking_minus_x_is_turned() -> None:
    log = _tiny_log()
    kicks = [e for e in encode_replay(log[0], log[1:])["events"] if e["type"] == "kick"]
    first, last = kicks[0]["decision"], kicks[2]["decision"]
    # First half: A attacks +x, frames agree.
    assert first["type"] == "gss" and first["ball"] == [0.3, -0.2]
    grid = first["layers"][0]
    assert grid["kind"] == "polar" and grid["centre"] == [0.3, -0.2]
    assert grid["headings_mrad"] == [0, 1571]
    assert grid["radii_mm"] == [500, 1000]
    assert grid["values"] == [100, None, 300, 200]  # −1: infeasible
    # The chosen point is grid point 2, (r, θ) = (1.0, 0) from the ball.
    assert first["chosen"] == pytest.approx([1.3, -0.2]) and first["value"] == 0.3
    assert ["GSS now", "+0.050"] in first["facts"]
    assert ["chosen π̂", "+0.300 — the best of 3 feasible points"] in first["facts"]
    # Second half: A attacks −x; (x, y) ↦ (−x, −y), θ ↦ θ + π.
    assert last["ball"] == [-0.3, 0.2]
    turned = last["layers"][0]
    assert turned["centre"] == [-0.3, 0.2]
    assert turned["headings_mrad"] == [3142, 4712]
    assert turned["values"] == grid["values"]
    # Its chosen point, (r, θ) = (1.0, π) from (−0.3, 0.2), is where A's target lies.
    assert last["chosen"] == pytest.approx(kicks[2]["target"], abs=1e-3)


def test_mc_priority_candidates_are_drawn_at_their_mean_stop_points() -> None:
    table = default_kick_table()
    names = table.names()
    fwd, back = names.index("forward"), names.index("back")
    info = {"type": "mc-priority", "ball": [1.0, 0.5], "objective": "pass",
            "objectives": ["shoot", "pass", "self-pass", "clear"], "kicks": names,
            "candidates": [[fwd, 0.0, 0.1, 0.7, 0.0, 1.0], [back, math.pi / 2, 0.0, 0.2, 0.5, 0.4]],
            "chosen": 0}
    rows = [k.model_dump() for k in table.kicks]
    d = world_decision(info, -1.0, rows, "mc-priority")
    assert d["ball"] == [-1.0, -0.5]
    dots = d["layers"][0]
    # forward: 2.2 m along θ = π from (−1, −0.5); back (μ_θ = 180°) at heading 3π/2: +y.
    assert dots["kind"] == "points"
    assert dots["x_mm"] == [-3200, -1000] and dots["y_mm"] == [-500, 400]
    assert dots["values"] == [700, 200]  # P(pass), the chosen objective
    assert d["chosen"] == pytest.approx([-3.2, -0.5]) and d["value"] == 0.7
    assert d["legend"] == {"label": "P(pass) of each candidate", "range": [0.0, 1.0]}
    assert d["table"]["rows"] == [["shoot", "0.100", "0.100"], ["pass", "0.700", "0.700"],
                                  ["self-pass", "0.500", "0.000"], ["clear", "1.000", "1.000"]]
    assert d["table"]["highlight"] == 1
    assert ["objective", "pass, P = 0.700"] in d["facts"]
    # No kick table: listed, not drawn.
    bare = world_decision(info, 1.0, None, "mc-priority")
    assert bare["layers"] == [] and bare["chosen"] is None and bare["table"] == d["table"]


def test_unknown_or_unreadable_decisions_keep_just_their_type() -> None:
    assert world_decision({"type": "greedy", "target": [1, 2]}, 1.0) == {"type": "greedy"}
    assert world_decision({"no": "type"}, -1.0) == {"type": "?"}
    garbled = {"type": "gss", "radii": "x"}
    assert world_decision(garbled, 1.0) == {"type": "gss", "unreadable": True}
    # The strategy that wrote it reads it: a record of an unknown shape is unreadable.
    assert world_decision({"type": "new", "x": 1}, 1.0, None, "mc-priority") == \
        {"type": "new", "unreadable": True}
    assert world_decision(GSS_INFO, 1.0, None, "no-such-strategy") == {"type": "gss"}


def test_kick_tables_come_from_the_header_the_caller_or_the_default() -> None:
    log = _tiny_log()
    doc = encode_replay(log[0], log[1:])
    assert [k["name"] for k in doc["header"]["kick_tables"]["A"]] == default_kick_table().names()
    hdr = _header(kicks={"A": ["zap"], "B": ["zap"]})
    assert encode_replay(hdr, log[1:])["header"]["kick_tables"] == {}
    mine = default_kick_table().model_copy(update={"name": "mine"})
    assert "A" in encode_replay(hdr, log[1:], kick_tables={"A": mine})["header"]["kick_tables"]


@pytest.mark.parametrize("header, message", [
    ({"type": "frame"}, "not a header"),
    (_header(version=99), "version 99"),
])
def test_bad_headers_are_refused(header: dict[str, Any], message: str) -> None:
    with pytest.raises(LogFormatError, match=message):
        encode_replay(header, [])


def test_a_malformed_record_is_named() -> None:
    log = _tiny_log()
    del log[4]["robots"]
    with pytest.raises(LogFormatError, match=r"record 5 \(take\)"):
        encode_replay(log[0], log[1:])


# ---- the page -----------------------------------------------------------------------
def _data_block(html: str) -> Any:
    m = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', html,
                  re.S)
    assert m is not None
    return json.loads(m.group(1))


def test_page_is_self_contained_and_carries_the_document() -> None:
    log = _tiny_log()
    doc = encode_replay(log[0], log[1:])
    html = render_html(doc)
    assert _data_block(html) == json.loads(json.dumps(doc))
    lowered = html.lower()
    for external in ("http://", "https://", "<link", "@import", "src=", "href=", "url(",
                     "fetch(", "xmlhttprequest"):
        assert external not in lowered, external
    assert "__data__" not in lowered and "/*__js__*/" not in lowered


def test_team_names_cannot_break_out_of_the_page() -> None:
    evil = "</script><script>alert(1)</script>"
    log = _tiny_log()
    log[0] = _header(teams=[{"name": evil, "strategy": "gss", "colour": "red"},
                            {"name": "B", "strategy": "x", "colour": "blue"}])
    for r in log[1:]:
        if r.get("team") == "A":
            r["team"] = evil
        if r.get("attacks_plus") == "A":
            r["attacks_plus"] = evil
    html = render_html(encode_replay(log[0], log[1:]))
    assert html.count("</script>") == 2  # the data block and the viewer, nothing else
    assert _data_block(html)["header"]["teams"][0]["name"] == evil
    assert "<title>&lt;/script&gt;" in html


# ---- real logs ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def short_log() -> MemoryLog:
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    cfg = cfg.model_copy(update={"half_length_s": 60.0})
    log = MemoryLog()
    play_match(cfg, 5, log=log, record_decisions=True)
    return log


def test_every_gss_kick_aims_at_its_decision_maps_best_point(short_log: MemoryLog) -> None:
    """Over both halves (ends swap): the turned map's best point is the logged target."""
    doc = encode_replay(short_log.records[0], short_log.records[1:])
    kicks = [e for e in doc["events"]
             if e["type"] == "kick" and e.get("decision", {}).get("type") == "gss"]
    halves = {e["t"] >= 60.0 for e in kicks}
    assert len(kicks) >= 10 and halves == {False, True}
    for e in kicks:
        d = e["decision"]
        grid = d["layers"][0]
        r = np.asarray(grid["radii_mm"])[:, None] / 1000
        h = np.asarray(grid["headings_mrad"])[None, :] / 1000
        cells = np.stack([grid["centre"][0] + r * np.cos(h),
                          grid["centre"][1] + r * np.sin(h)], axis=-1).reshape(-1, 2)
        k = int(np.argmin(np.hypot(*(cells - d["chosen"]).T)))  # the chosen cell
        assert tuple(cells[k]) == pytest.approx(tuple(e["target"]), abs=3e-3), e["t"]
        assert tuple(d["chosen"]) == pytest.approx(tuple(e["target"]), abs=3e-3), e["t"]
        values = grid["values"]
        assert values[k] == round(1000 * d["value"])
        assert max(v for v in values if v is not None) == values[k]


def test_file_and_records_give_the_same_replay(short_log: MemoryLog, tmp_path: Path) -> None:
    path = tmp_path / "m.jsonl"
    with JsonlWriter(path) as w:
        for r in short_log.records:
            w.emit(r)
    a = build_replay(path, tmp_path / "a.html")
    b = build_replay(short_log.records, tmp_path / "b.html")
    assert a.read_bytes() == b.read_bytes()


def test_recorder_passes_records_on_and_writes_the_replay(tmp_path: Path) -> None:
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    cfg = cfg.model_copy(update={"half_length_s": 10.0})
    inner = MemoryLog()
    rec = ReplayRecorder(then=inner)
    play_match(cfg, 1, log=rec, record_decisions=True)
    assert rec.records == inner.records
    out = rec.write(tmp_path / "r.html", kick_tables={t.name: t.kicks for t in cfg.teams})
    assert _data_block(out.read_text(encoding="utf-8"))["timeline"]["n"] > 100


@pytest.mark.slow
def test_a_full_match_replay_stays_under_5_mb(tmp_path: Path) -> None:
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    log = MemoryLog()
    play_match(cfg, log=log, record_decisions=True)
    out = build_replay(log.records, tmp_path / "full.html")
    assert out.stat().st_size < 5_000_000
    doc = _data_block(out.read_text(encoding="utf-8"))
    assert doc["duration_s"] == pytest.approx(1200.0)
    assert doc["timeline"]["n"] >= 12_000


# ---- the command --------------------------------------------------------------------
def test_gss_replay_writes_the_page(short_log: MemoryLog, tmp_path: Path) -> None:
    path = tmp_path / "m.jsonl"
    path.write_text("\n".join(short_log.lines()) + "\n", encoding="utf-8")
    out = tmp_path / "m.html"
    res = runner.invoke(app, ["replay", str(path), "-o", str(out), "--title", "My match"])
    assert res.exit_code == 0, res.output
    assert out.exists() and "replay:" in res.stdout
    html = out.read_text(encoding="utf-8")
    assert "<title>My match" in html


@pytest.mark.parametrize("content, message", [
    (None, "no such file"),
    ("", "not a match log"),
    ('{"type": "frame"}\n', "not a match log"),
    ("not json\n", "not a JSON line"),
    (json.dumps(_header(version=2)) + "\n", "version 2"),
])
def test_gss_replay_reports_bad_logs_in_one_line(tmp_path: Path, content: str | None,
                                                 message: str) -> None:
    path = tmp_path / "bad.jsonl"
    if content is not None:
        path.write_text(content, encoding="utf-8")
    res = runner.invoke(app, ["replay", str(path), "-o", str(tmp_path / "x.html")])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
    assert str(path) in lines[0]
    assert "Traceback" not in res.output


def test_gss_kicks_show_lists_the_table() -> None:
    res = runner.invoke(app, ["kicks", "show", str(ROOT / "kick_tables" / "aibo_ers7.yaml")])
    assert res.exit_code == 0, res.output
    for k in default_kick_table().kicks:
        assert k.name in res.stdout
    assert "2.20" in res.stdout and "14.6" in res.stdout and "measured" in res.stdout


def test_gss_kicks_show_reports_a_bad_table(tmp_path: Path) -> None:
    bad = tmp_path / "t.yaml"
    bad.write_text("name: x\nkicks:\n  - {name: a, mu_r: -1, mu_theta_deg: 0, sigma_r: 1, "
                   "sigma_theta_deg: 5}\n", encoding="utf-8")
    res = runner.invoke(app, ["kicks", "show", str(bad)])
    assert res.exit_code == 2
    assert "mu_r" in res.stderr and str(bad) in res.stderr


def test_gss_match_replay(tmp_path: Path) -> None:
    help_text = runner.invoke(app, ["match", "--help"]).output
    assert "--replay" in help_text
    cfg = tmp_path / "match.yaml"
    cfg.write_text((ROOT / "configs" / "match.yaml").read_text(encoding="utf-8")
                   .replace("half_length_s: 600", "half_length_s: 20"), encoding="utf-8")
    out = tmp_path / "m.html"
    res = runner.invoke(app, ["match", str(cfg), "--replay", str(out)])
    assert res.exit_code == 0, res.output
    doc = _data_block(out.read_text(encoding="utf-8"))
    assert any("decision" in e for e in doc["events"] if e["type"] == "kick")
