"""The command line's first and last steps (issue 12): a local tournament's forkserver
started before typer, and every command's exit without the interpreter's teardown.

Real processes where exits are concerned; nothing here is timed.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gsscli.cli import fast
from tests.cli.test_decide_startup import ENTRY, SHIPPED, TYPER, gss, outcome


@pytest.mark.parametrize(("argv", "started"), [
    (["tournament", "t.yaml"], True),
    (["tournament", "t.yaml", "--workers", "2", "--json"], True),
    (["tournament", "--workers=2", "t.yaml", "--out", "o"], True),
    (["tournament", "t.yaml", "--executor", "local"], True),
    (["tournament", "t.yaml", "--workers", "1"], False),
    (["tournament", "t.yaml", "--workers=1"], False),
    (["tournament", "t.yaml", "--workers", "01"], False),
    (["tournament", "t.yaml", "--plan"], False),
    (["tournament", "t.yaml", "--executor", "dask"], False),
    (["tournament", "t.yaml", "--executor=dask"], False),
    (["tournament", "t.yaml", "--scheduler", "tcp://h:8786"], False),
    (["tournament", "--help"], False),
    (["tournament", "t.yaml", "--", "--workers", "1"], True),  # after --: not options
    (["match", "configs/match.yaml"], False),
    (["decide", "s.yaml"], False),
    ([], False),
])
def test_the_forkserver_is_started_first_only_for_local_workers(
        monkeypatch: pytest.MonkeyPatch, argv: list[str], started: bool) -> None:
    from gsscli.tournament import forkserver

    calls: list[bool] = []
    monkeypatch.setattr(forkserver, "start", lambda: calls.append(True))
    monkeypatch.setattr(fast.os, "cpu_count", lambda: 2)
    fast.forkserver_first(argv)
    assert calls == [True] * started


@pytest.mark.parametrize(("workers", "executor", "scheduler", "plan", "local"), [
    (None, None, None, False, True),
    (2, "local", None, False, True),
    (1, None, None, False, False),
    (None, "dask", None, False, False),
    (None, None, "tcp://h:8786", False, False),  # a scheduler means Dask
    (None, None, None, True, False),
])
def test_what_plays_on_local_workers(monkeypatch: pytest.MonkeyPatch, workers: int | None,
                                     executor: str | None, scheduler: str | None,
                                     plan: bool, local: bool) -> None:
    # One rule for both starts (the early one from argv, the command's from its options).
    monkeypatch.setattr(fast.os, "cpu_count", lambda: 2)
    assert fast.plays_on_local_workers(workers, executor, scheduler, plan) is local
    monkeypatch.setattr(fast.os, "cpu_count", lambda: 1)
    assert fast.plays_on_local_workers(workers, executor, scheduler, plan) is False


def test_one_core_or_shell_completion_starts_no_forkserver(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from gsscli.tournament import forkserver

    calls: list[bool] = []
    monkeypatch.setattr(forkserver, "start", lambda: calls.append(True))
    monkeypatch.setattr(fast.os, "cpu_count", lambda: 1)
    fast.forkserver_first(["tournament", "t.yaml"])
    monkeypatch.setattr(fast.os, "cpu_count", lambda: 2)
    monkeypatch.setenv("_GSS_COMPLETE", "complete_bash")
    fast.forkserver_first(["tournament", "t.yaml"])
    assert calls == []


@pytest.mark.parametrize("args", [
    # a long output through a pipe: all of it arrives, then exit 0
    ["tournament", "tournaments/ci-regression.yaml", "--plan", "--json"],
    ["strategies"],
    ["validate", str(SHIPPED[0])],
    # user errors and usage errors: typer's messages and exit codes
    ["tournament", "no-such-file.yaml"],
    ["match", "configs/match.yaml", "--seed", "-3"],
    ["no-such-command"],
], ids=["plan-json", "strategies", "validate", "missing-file", "bad-option", "unknown"])
def test_a_command_exits_with_the_code_and_output_typer_gives(args: list[str]) -> None:
    fast_exit, typer_exit = gss(*args, entry=ENTRY), gss(*args, entry=TYPER)
    assert outcome(fast_exit) == outcome(typer_exit)
    if args[-1] == "--json":
        assert fast_exit.returncode == 0
        assert json.loads(fast_exit.stdout)["matches_total"] > 100


def test_a_local_tournament_plays_from_the_early_forkserver(tmp_path: Path) -> None:
    folder = tmp_path
    cfg = folder / "t.yaml"
    cfg.write_text("name: tiny\nteams:\n  - {name: A, strategy: greedy}\n"
                   "  - {name: B, strategy: gss}\npairings:\n  - teams: [A, B]\n"
                   "matches: 4\nseed: 3\nmatch: {half_length_s: 5, halves: 2}\n",
                   encoding="utf-8")
    done = gss("tournament", cfg, "--workers", "2", "--out", folder / "o", "--json")
    assert done.returncode == 0, done.stderr.decode()
    summary = json.loads(done.stdout)
    assert summary["matches_done"] == 4 and summary["complete"]
    lines = (folder / "o" / "results.jsonl").read_text(encoding="utf-8").splitlines()
    assert len(lines) == 4
