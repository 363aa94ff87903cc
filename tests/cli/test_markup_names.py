"""Names are the user's text: printed literally by every command, never read as markup.

A team, kick, strategy, situation or tournament named ``[/]`` used to crash rich
(MarkupError traceback, exit 1 — the code of a failed expectation), and ``[red]X``
printed as ``X``. Here each command runs on configs full of such names, and the
names must come out exactly; and nothing unexpected may end as exit 1.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from gsscli.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()
WIDE = {"COLUMNS": "200"}  # no wrapping inside table cells

# Markup tags, a closing tag with nothing open, an emoji code, a trailing backslash.
KICK_NAMES = ["[/]", "[red]X", "[bold]", ":fire:", "bs\\", "[/bold]"]
TEAMS = ["[/]", "[red]X", "[bold]:fire:\\"]
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")


def _write(path: Path, data: dict[str, Any]) -> Path:
    path.write_text(yaml.safe_dump(data, allow_unicode=True, sort_keys=False))
    return path


def _kicks(tmp: Path) -> Path:
    shipped = yaml.safe_load((ROOT / "kick_tables" / "aibo_ers7.yaml").read_text())
    rows = [dict(k, name=n) for k, n in zip(shipped["kicks"], KICK_NAMES, strict=False)]
    rows[0]["note"] = "[italic]note[/]"
    return _write(tmp / "kicks.yaml", {"name": "[/]table", "source": "[red]src:fire:",
                                       "kicks": rows})


def _situation(tmp: Path) -> Path:
    _kicks(tmp)
    sit = yaml.safe_load((ROOT / "configs" / "situations" / "fig2b_leading_pass.yaml")
                         .read_text())
    sit.update(name="[/][red]sit", kicks="kicks.yaml")
    return _write(tmp / "sit.yaml", sit)


def _plugin_dir(tmp: Path) -> str:
    """The example plug-in in a folder whose name is markup: the strategy's display."""
    folder = tmp / "[red]plug"
    folder.mkdir()
    shutil.copy(ROOT / "examples" / "plugin_strategy.py", folder)
    return "[red]plug/plugin_strategy.py:PassForward"


def _match(tmp: Path) -> Path:
    _kicks(tmp)
    return _write(tmp / "match.yaml", {
        "name": "[/]match",
        "teams": [{"name": TEAMS[0], "strategy": "greedy", "kicks": "kicks.yaml"},
                  {"name": TEAMS[1], "strategy": {"strategy": _plugin_dir(tmp)}}],
        "half_length_s": 15, "seed": 2})


def _tournament(tmp: Path, expect: dict[str, float] | None = None) -> Path:
    _kicks(tmp)
    return _write(tmp / "tour.yaml", {
        "name": "[/]cup :fire:",
        "teams": [{"name": TEAMS[0], "strategy": "greedy", "kicks": "kicks.yaml"},
                  {"name": TEAMS[1], "strategy": "gss"},
                  {"name": TEAMS[2], "strategy": "random"}],
        "pairings": [{"teams": TEAMS[:2], **({"expect": expect} if expect else {})},
                     {"teams": TEAMS[1:]}],
        "matches": 2, "seed": 3, "match": {"half_length_s": 10}})


def _clean(res: Any, codes: tuple[int, ...] = (0,)) -> str:
    """The output of a run that ended as it should: no traceback, no rich error."""
    out = res.output
    assert res.exit_code in codes, out
    assert res.exception is None or isinstance(res.exception, SystemExit), res.exception
    assert "Traceback" not in out and "MarkupError" not in out, out
    return str(out)


def _has_all(out: str, names: list[str]) -> None:
    for n in names:
        assert n in out, f"{n!r} not printed literally in:\n{out}"
    assert "🔥" not in out  # ":fire:" is a name, not an emoji code


# ---- one command at a time -------------------------------------------------------------

def test_kicks_show(tmp_path: Path) -> None:
    out = _clean(runner.invoke(app, ["kicks", "show", str(_kicks(tmp_path))], env=WIDE))
    _has_all(out, [*KICK_NAMES, "Kick table [/]table", "[red]src:fire:", "[italic]note[/]"])


def test_score(tmp_path: Path) -> None:
    sit = _situation(tmp_path)
    out = _clean(runner.invoke(app, ["score", str(sit)], env=WIDE))
    _has_all(out, ["[/][red]sit"])


def test_decide_text_and_json(tmp_path: Path) -> None:
    sit = _situation(tmp_path)
    res = json.loads(_clean(runner.invoke(app, ["decide", str(sit), "--json", "--top", "5"])))
    chosen = [res["kick"], *(a["kick"] for a in res["alternatives"])]
    assert set(chosen) <= set(KICK_NAMES) and res["kick"] in KICK_NAMES
    out = _clean(runner.invoke(app, ["decide", str(sit), "--top", "5"], env=WIDE))
    _has_all(out, ["[/][red]sit", f"Choice: {res['kick']} to", *chosen])


def test_match_text_and_json(tmp_path: Path) -> None:
    cfg = _match(tmp_path)
    res = json.loads(_clean(runner.invoke(app, ["match", str(cfg), "--json"])))
    assert res["teams"] == TEAMS[:2]
    assert res["strategies"] == ["greedy", "[red]plug/plugin_strategy.py:PassForward"]
    used = set(res["stats"][TEAMS[0]]["kicks_by_type"])
    assert used and used <= set(KICK_NAMES)
    log = tmp_path / "[red]log:fire:.jsonl"
    out = _clean(runner.invoke(app, ["match", str(cfg), "--log", str(log)], env=WIDE))
    _has_all(out, [f"{TEAMS[0]} (greedy)", f"{TEAMS[1]} ([red]plug/plugin_strategy.py:"
                   "PassForward)", *(f"kicks: {k}" for k in used), f"log: {log}"])
    first = out.strip().splitlines()[0]
    assert TEAMS[0] in first and TEAMS[1] in first


def test_tournament_report_and_plain_formats(tmp_path: Path) -> None:
    cfg = _tournament(tmp_path, expect={"min_mean_goal_diff": -50.0})
    out_dir = tmp_path / "[red]out"
    out = _clean(runner.invoke(app, ["tournament", str(cfg), "--out", str(out_dir),
                                     "--workers", "1"], env=WIDE))
    _has_all(out, ["[/]cup :fire:", f"{TEAMS[0]} (greedy) vs {TEAMS[1]} (gss)",
                   f"{TEAMS[1]} vs {TEAMS[2]}: summary", f"{TEAMS[0]}'s score first",
                   f"pass {TEAMS[0]} vs {TEAMS[1]}", f"results in {out_dir}/"])
    # The running score table and the cross table / ratings hold the names too.
    rep = _clean(runner.invoke(app, ["report", str(out_dir)], env=WIDE))
    _has_all(rep, [*TEAMS, "[/]cup :fire:", f"{TEAMS[1]} → +x"])
    md = _clean(runner.invoke(app, ["report", str(out_dir), "--format", "md"]))
    _has_all(md, ["# [/]cup :fire:", f"## {TEAMS[0]} (greedy) vs {TEAMS[1]} (gss)"])
    summary = json.loads(_clean(runner.invoke(app, ["report", str(out_dir),
                                                    "--format", "json"])))
    assert summary["name"] == "[/]cup :fire:"
    assert [p["teams"] for p in summary["pairings"]] == [TEAMS[:2], TEAMS[1:]]
    rows = list(csv.DictReader(io.StringIO(_clean(runner.invoke(
        app, ["report", str(out_dir), "--format", "csv"])))))
    assert [(r["team_a"], r["team_b"]) for r in rows] == [tuple(TEAMS[:2]), tuple(TEAMS[1:])]
    js = json.loads(_clean(runner.invoke(app, ["tournament", str(cfg), "--out",
                                               str(tmp_path / "j"), "--workers", "1",
                                               "--json"])))
    assert js["name"] == "[/]cup :fire:" and js["pairings"][0]["teams"] == TEAMS[:2]


def test_a_failing_expectation_is_exit_1_and_names_the_pairing(tmp_path: Path) -> None:
    cfg = _tournament(tmp_path, expect={"min_mean_goal_diff": 50.0})
    res = runner.invoke(app, ["tournament", str(cfg), "--out", str(tmp_path / "o"),
                              "--workers", "1"], env=WIDE)
    out = _clean(res, codes=(1,))
    _has_all(out, [f"FAIL {TEAMS[0]} vs {TEAMS[1]}",
                   f"expectation failed: {TEAMS[0]} vs {TEAMS[1]}"])


def test_live_progress_on_a_terminal(tmp_path: Path) -> None:
    # FORCE_COLOR makes rich treat the runner's output as a terminal: the live
    # progress bar and running score table are drawn, with the names in them.
    cfg = _tournament(tmp_path)
    res = runner.invoke(app, ["tournament", str(cfg), "--out", str(tmp_path / "o"),
                              "--workers", "1"], env={**WIDE, "FORCE_COLOR": "1"})
    out = ANSI.sub("", _clean(res))
    assert "pairing" in out and "mean diff" in out  # the running table was shown
    _has_all(out, [f"{TEAMS[0]} vs {TEAMS[1]}", f"{TEAMS[1]} vs {TEAMS[2]}"])


def test_strategies_listing(monkeypatch: pytest.MonkeyPatch) -> None:
    from gsscli.strategies import catalog, registry

    infos = [catalog.StrategyInfo("[/]plug", "[red]desc :fire:", "plug-in [bold]x (dist)",
                                  (catalog.ParamInfo("[b]p", "float", False, 0.5, "≥ 0",
                                                     "[/]help"),)),
             catalog.StrategyInfo("[red]broken", "", "plug-in y (dist)", (),
                                  error="ImportError: [/] no module")]
    monkeypatch.setattr(registry, "available_strategies", lambda: infos)
    out = _clean(runner.invoke(app, ["strategies"], env=WIDE))
    _has_all(out, ["[/]plug", "[red]desc :fire:", "plug-in [bold]x (dist)", "[b]p: float",
                   "[/]help", "[red]broken", "ImportError: [/] no module"])


def test_bench_table(capsys: pytest.CaptureFixture[str]) -> None:
    from gsscli.cli.bench import _render

    _render({"decisions": [{"situation": "[/]sit:fire:", "grid": [2, 3], "decision_ms": 1.0}],
             "gss": {"evals_per_s_grid": 1e6, "grid_points": 6, "evals_per_s_100k": 1e6},
             "cli": {"command": "gss decide [/]x.yaml", "median_s": 0.1, "min_s": 0.1}})
    _has_all(capsys.readouterr().out, ["[/]sit:fire:", "gss decide [/]x.yaml"])


def test_a_real_process(tmp_path: Path) -> None:
    cfg = _match(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "gsscli", "match", str(cfg)],
                          capture_output=True, text=True, timeout=600, cwd=tmp_path,
                          env={**os.environ, **WIDE})
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr == ""
    _has_all(proc.stdout, [f"{TEAMS[0]} (greedy)", "[red]plug/plugin_strategy.py"])


# ---- the edge: nothing unexpected ends as exit 1 ----------------------------------------

def test_an_internal_error_is_exit_3_with_one_clear_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from rich.errors import MarkupError

    from gsscli.tournament.analysis import report as rp

    cfg = _tournament(tmp_path)
    out_dir = tmp_path / "o"
    _clean(runner.invoke(app, ["tournament", str(cfg), "--out", str(out_dir), "--workers",
                               "1", "--json"]))

    def broken(*args: Any, **kwargs: Any) -> None:
        raise MarkupError("closing tag '[/]' at position 0 has nothing to close")

    monkeypatch.setattr(rp, "render", broken)
    for args in (["report", str(out_dir)],
                 ["tournament", str(cfg), "--out", str(out_dir), "--resume"]):
        res = runner.invoke(app, args)
        assert res.exit_code == 3, res.output
        assert "internal error: MarkupError: closing tag '[/]'" in res.output
        assert "Traceback" not in res.output


@pytest.mark.parametrize(("body", "code", "words"), [
    ("raise ValueError('plug-in bug')", 3, ["ValueError", "plug-in bug"]),
    ("raise SystemExit(0)", 3, ["exit"]),
    ("raise SystemExit(1)", 3, ["exit"]),
])
def test_strategy_code_that_raises_or_exits_is_never_0_or_1(
        tmp_path: Path, body: str, code: int, words: list[str]) -> None:
    (tmp_path / "bad.py").write_text(
        "from gsscli.strategies import Strategy\n\n\n"
        "class Bad(Strategy):\n"
        "    def decide(self, view, rng, *, record=False):\n"
        f"        {body}\n")
    cfg = _write(tmp_path / "m.yaml", {"teams": [{"name": "[/]", "strategy": "bad.py:Bad"},
                                                 {"name": "B", "strategy": "greedy"}],
                                       "half_length_s": 10})
    proc = subprocess.run([sys.executable, "-m", "gsscli", "match", str(cfg)],
                          capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert proc.returncode == code, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    for w in words:
        assert w in proc.stderr, proc.stderr


def test_ctrl_c_is_130_and_library_errors_keep_their_codes(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from gsscli import api
    from gsscli.errors import ExpectationFailed, InvariantError

    sit = str(_situation(tmp_path))
    cases: list[tuple[BaseException, int, str]] = [
        (KeyboardInterrupt(), 130, "interrupted"),
        (InvariantError("ball inside a robot"), 3, "error: ball inside a robot"),
        (ExpectationFailed("margin too small"), 1, "error: margin too small"),
    ]
    for exc, code, line in cases:
        def raise_it(*args: Any, exc: BaseException = exc, **kwargs: Any) -> None:
            raise exc

        monkeypatch.setattr(api, "load_situation", raise_it)
        res = runner.invoke(app, ["score", sit])
        assert res.exit_code == code, (exc, res.output)
        assert line in res.output and "Traceback" not in res.output


def test_a_closed_pipe_is_not_a_crash(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # `gss score x.yaml | head -1`: rich answers a broken pipe with SystemExit(1).
    from gsscli import api

    def rich_on_broken_pipe(*args: Any, **kwargs: Any) -> None:
        try:
            raise BrokenPipeError(32, "Broken pipe")
        except BrokenPipeError:
            raise SystemExit(1) from None

    monkeypatch.setattr(api, "load_situation", rich_on_broken_pipe)
    res = runner.invoke(app, ["score", str(_situation(tmp_path))])
    assert res.exit_code == 0 and "internal error" not in res.output


def test_names_with_dollars_in_pictures(tmp_path: Path) -> None:
    # Matplotlib reads "$...$" as math: a name like "$\frac{$" failed to draw.
    kicks = yaml.safe_load(_kicks(tmp_path).read_text())
    kicks["kicks"][0]["name"] = "$\\frac{$"
    _write(tmp_path / "kicks.yaml", kicks)
    sit = yaml.safe_load((ROOT / "configs" / "situations" / "open_goal.yaml").read_text())
    sit.update(name="$\\frac{$ sit", kicks="kicks.yaml")
    sit_path = _write(tmp_path / "sit.yaml", sit)
    for args in (["decide", str(sit_path), "--plot", str(tmp_path / "d.png")],
                 ["kicks", "show", str(tmp_path / "kicks.yaml"), "--plot",
                  str(tmp_path / "k.png")]):
        out = _clean(runner.invoke(app, args, env=WIDE))
        assert "$\\frac{$" in out
        assert Path(args[-1]).stat().st_size > 0
