"""Every ``--json`` output is standard JSON (issue 9 item 4): a strict parser, which
refuses ``NaN``, ``Infinity`` and ``-Infinity``, reads the output of score, decide,
match, tournament and report; and every ``json.dump(s)`` in gsscli refuses to write
non-finite numbers."""

from __future__ import annotations

import ast
import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.cli.jsonout import dumps, finite

ROOT = Path(__file__).resolve().parents[2]
SITUATIONS = sorted((ROOT / "configs" / "situations").glob("*.yaml"))
runner = CliRunner()


def _refuse(token: str) -> Any:
    raise ValueError(f"non-standard JSON token {token}")


def strict(text: str) -> Any:
    """Parse ``text`` as standard JSON only."""
    return json.loads(text, parse_constant=_refuse)


def ok(*args: str) -> Any:
    result = runner.invoke(app, list(args))
    assert result.exit_code == 0, result.output
    return strict(result.stdout)


def test_the_strict_parser_refuses_what_python_writes_for_nan() -> None:
    for bad in (json.dumps(float("nan")), json.dumps([float("inf")]),
                json.dumps({"x": -float("inf")})):
        with pytest.raises(ValueError, match="non-standard"):
            strict(bad)


def test_non_finite_numbers_become_null() -> None:
    data = {"a": float("nan"), "b": [1.5, float("inf"), (2, -float("inf"))], "c": "NaN"}
    assert finite(data) == {"a": None, "b": [1.5, None, [2, None]], "c": "NaN"}
    assert strict(dumps(data)) == {"a": None, "b": [1.5, None, [2, None]], "c": "NaN"}


@pytest.mark.parametrize("command", ["score", "decide"])
@pytest.mark.parametrize("situation", SITUATIONS, ids=lambda p: p.stem)
def test_score_and_decide_json_are_standard(command: str, situation: Path) -> None:
    assert isinstance(ok(command, str(situation), "--json"), dict)


def test_decide_without_a_feasible_kick_writes_null_not_nan(tmp_path: Path) -> None:
    # Every kick path is blocked (block radius 5 m): the chosen point has no kick, and
    # its dribble displacement and axis are undefined (NaN inside the library).
    path = tmp_path / "blocked.yaml"
    text = (ROOT / "configs" / "situations" / "open_goal.yaml").read_text(encoding="utf-8")
    text = text.replace("../../kick_tables/", f"{ROOT / 'kick_tables'}/")
    path.write_text(text + "model: {block_radius_m: 5.0}\n", encoding="utf-8")
    out = ok("decide", str(path), "--json")
    assert out["kick"] is None and out["displacement"] == [None, None] and out["axis"] is None


def _match_file(tmp_path: Path) -> Path:
    path = tmp_path / "m.yaml"
    path.write_text("teams: [{name: A, strategy: gss}, {name: B, strategy: greedy}]\n"
                    "half_length_s: 3\n", encoding="utf-8")
    return path


def test_match_json_is_standard(tmp_path: Path) -> None:
    out = ok("match", str(_match_file(tmp_path)), "--json", "--seed", "2")
    assert out["teams"] == ["A", "B"]


def test_tournament_and_report_json_are_standard(tmp_path: Path) -> None:
    cfg = tmp_path / "t.yaml"
    cfg.write_text("teams: [{name: A, strategy: gss}, {name: B, strategy: greedy}]\n"
                   "pairings: [[A, B]]\nmatches: 2\nmatch: {half_length_s: 3}\n",
                   encoding="utf-8")
    out = tmp_path / "out"
    summary = ok("tournament", str(cfg), "--out", str(out), "--workers", "1", "--json")
    assert summary["matches_done"] == 2
    # A single unit: intervals and p-values are undefined, and must not be NaN.
    assert ok("report", str(out), "--format", "json")["matches_done"] == 2
    for name in ("summary.json", "manifest.json"):
        strict((out / name).read_text(encoding="utf-8"))
    for line in (out / "results.jsonl").read_text(encoding="utf-8").splitlines():
        strict(line)


def _dump_calls() -> list[tuple[str, int, bool]]:
    found = []
    for path in sorted((ROOT / "gsscli").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                    and node.func.attr in ("dump", "dumps") \
                    and isinstance(node.func.value, ast.Name) and node.func.value.id == "json":
                strict_kw = any(k.arg == "allow_nan" and isinstance(k.value, ast.Constant)
                                and k.value.value is False for k in node.keywords)
                found.append((str(path.relative_to(ROOT)), node.lineno, strict_kw))
    return found


def test_every_json_dump_in_gsscli_refuses_nan() -> None:
    calls = _dump_calls()
    assert len(calls) >= 10  # the scan sees them
    assert [f"{f}:{n}" for f, n, ok_ in calls if not ok_] == []
