"""Playing tournaments with the real simulator (short matches): bit-identical results
whatever the workers or finishing order, nothing finished lost to a killed worker, a
killed parent or Ctrl-C, --resume completing to the uninterrupted result, and the
exit codes of `gss tournament`."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import Future
from functools import partial
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.tournament import load_tournament_config, run_tournament
from gsscli.tournament.runner import MatchTask, TaskFn, play_task
from tests.tournament.slow_plugin import SLOW

ROOT = Path(__file__).resolve().parents[2]

CONFIG = """\
name: tiny
teams:
  - {{name: GSS, strategy: gss}}
  - {{name: Greedy, strategy: "{other}"}}
pairings:
  - teams: [GSS, Greedy]
{expect}matches: {matches}
seed: 4
match: {{half_length_s: {half}, halves: 2}}
"""

runner = CliRunner()


def config(tmp: Path, matches: int = 6, half: int = 30, expect: str = "",
           name: str = "t.yaml", other: str = "greedy") -> Path:
    path = tmp / name
    path.write_text(CONFIG.format(matches=matches, half=half, expect=expect, other=other),
                    encoding="utf-8")
    return path


def lines(folder: Path) -> list[dict[str, object]]:
    """results.jsonl without the timing part, in file order."""
    out = []
    for line in (folder / "results.jsonl").read_text(encoding="utf-8").splitlines():
        rec = json.loads(line)
        rec.pop("timing")
        out.append(rec)
    return out


def by_key(recs: list[dict[str, object]]) -> dict[tuple[object, object], dict[str, object]]:
    return {(r["pairing"], r["match"]): r for r in recs}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A 6-match tournament played in this process, uninterrupted: (config, folder)."""
    tmp = tmp_path_factory.mktemp("ref")
    cfg_path = config(tmp)
    outcome = run_tournament(load_tournament_config(cfg_path), tmp / "out", workers=1)
    assert outcome.status == "complete" and outcome.played == 6
    return cfg_path, tmp / "out"


class ReverseEngine:
    """Takes every task, then completes them last-first on one thread.

    Each completion waits until the one before it is written (``written``, released by
    :class:`Order`): two futures done by the time the runner looks come to it as one
    set, in no set order, so the finishing order would not be the one written.
    """

    def __init__(self, n: int, written: threading.Semaphore) -> None:
        self.slots = n
        self.written = written
        self.jobs: list[tuple[TaskFn, MatchTask, Future[dict[str, object]]]] = []

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[dict[str, object]]:
        fut: Future[dict[str, object]] = Future()
        self.jobs.append((fn, task, fut))
        if len(self.jobs) == self.slots:
            threading.Thread(target=self._run, daemon=True).start()
        return fut

    def _run(self) -> None:
        for fn, task, fut in reversed(self.jobs):
            fut.set_result(fn(task))
            if not self.written.acquire(timeout=120):  # pragma: no cover - a hang
                return

    def close(self) -> None:
        pass

    def abort(self) -> None:
        pass


class Order:
    """An observer noting the order matches were written in (and releasing ``written``)."""

    def __init__(self) -> None:
        self.seen: list[int] = []
        self.written = threading.Semaphore(0)

    def start(self, *args: object) -> None:
        pass

    def match_done(self, record: dict[str, object]) -> None:
        self.seen.append(int(record["match"]))  # type: ignore[call-overload]
        self.written.release()

    def stop(self) -> None:
        pass


def test_results_identical_across_workers_and_finishing_order(
        reference: tuple[Path, Path], tmp_path: Path) -> None:
    cfg_path, ref = reference
    cfg = load_tournament_config(cfg_path)
    two = run_tournament(cfg, tmp_path / "two", workers=2)
    assert two.status == "complete" and two.workers == 2
    order = Order()
    rev = run_tournament(cfg, tmp_path / "rev", engine=ReverseEngine(6, order.written),
                         observer=order)
    assert rev.status == "complete" and rev.played == 6
    assert order.seen == [5, 4, 3, 2, 1, 0]
    expected = lines(ref)
    assert [(r["pairing"], r["match"]) for r in expected] == [(0, m) for m in range(6)]
    assert lines(tmp_path / "two") == expected
    assert lines(tmp_path / "rev") == expected
    summary = (ref / "summary.json").read_bytes()
    assert (tmp_path / "two" / "summary.json").read_bytes() == summary
    assert (tmp_path / "rev" / "summary.json").read_bytes() == summary
    # The paired design: both ends of a seed, the seed recorded for a replay.
    assert expected[0]["seed"] == expected[1]["seed"] != expected[2]["seed"]
    assert [r["swap_ends"] for r in expected[:2]] == [False, True]


def _die_at(match: int, task: MatchTask) -> dict[str, object]:
    if task.spec.match == match:
        os._exit(7)  # a worker killed mid-match
    return play_task(task)


def _counted(calls: list[int], task: MatchTask) -> dict[str, object]:
    calls.append(task.spec.match)
    return play_task(task)


class Todo:
    """An observer noting how many matches a run said it would play."""

    def __init__(self) -> None:
        self.todo: list[int] = []

    def start(self, plan: object, records: object, todo: int) -> None:
        self.todo.append(todo)

    def match_done(self, record: object) -> None:
        pass

    def stop(self) -> None:
        pass


def test_resume_of_a_finished_run_plays_no_match(reference: tuple[Path, Path],
                                                 tmp_path: Path) -> None:
    cfg_path, ref = reference
    out = tmp_path / "done"
    shutil.copytree(ref, out)
    before = (out / "results.jsonl").read_bytes()  # timing included: nothing re-run
    calls: list[int] = []
    todo = Todo()
    outcome = run_tournament(load_tournament_config(cfg_path), out, workers=1, resume=True,
                             task_fn=partial(_counted, calls), observer=todo)
    assert outcome.status == "complete" and outcome.played == 0
    assert calls == [] and todo.todo == [0]
    assert (out / "results.jsonl").read_bytes() == before
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["runs"][-1]["status"] == "complete"


def test_killed_worker_keeps_finished_matches_and_resume_completes(
        reference: tuple[Path, Path], tmp_path: Path) -> None:
    cfg_path, ref = reference
    cfg = load_tournament_config(cfg_path)
    out = tmp_path / "out"
    broken = run_tournament(cfg, out, workers=2, task_fn=partial(_die_at, 5))
    assert broken.status == "broken"
    kept = by_key(lines(out))
    expected = by_key(lines(ref))
    assert (0, 5) not in kept
    assert all(kept[k] == expected[k] for k in kept)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "broken"
    calls: list[int] = []
    resumed = run_tournament(cfg, out, workers=1, resume=True,
                             task_fn=partial(_counted, calls))
    assert resumed.status == "complete" and resumed.played == 6 - len(kept)
    # Only the missing matches are played again, not every match (de-duplication
    # would hide a full replay from ``played``).
    assert sorted(calls) == sorted(m for m in range(6) if (0, m) not in kept)
    assert lines(out) == lines(ref)
    manifest = json.loads((out / "manifest.json").read_text())
    assert [r["status"] for r in manifest["runs"]] == ["broken", "complete"]


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["kill", "ctrl-c"])
def test_stopped_run_keeps_results_and_resume_matches_uninterrupted(
        tmp_path: Path, sig: signal.Signals) -> None:
    (tmp_path / "slow.py").write_text(SLOW, encoding="utf-8")
    cfg_path = config(tmp_path, matches=16, half=60, other="slow.py:Slow")
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "gsscli", "tournament", str(cfg_path), "--out", str(out),
         "--workers", "2", "--json"], cwd=tmp_path, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        results = out / "results.jsonl"
        while time.monotonic() < deadline and proc.poll() is None:
            if results.exists() and results.read_bytes().count(b"\n") >= 2:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the run ended before it could be stopped"
        os.killpg(proc.pid, sig)  # the whole group, as a terminal's Ctrl-C does
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    if sig == signal.SIGINT:
        assert proc.returncode == 130, stderr
        summary = json.loads(stdout)
        assert summary["status"] == "interrupted" and not summary["complete"]
        assert 2 <= summary["matches_done"] < 16
        assert "run again with --resume" in stderr
        assert "Traceback" not in stderr
    else:
        assert proc.returncode == -signal.SIGKILL
        with (out / "results.jsonl").open("ab") as fh:
            fh.write(b'{"pairing": 0, "match": 15, "sco')  # a write torn by the crash
    done = len(lines(out)) if sig == signal.SIGINT else None
    assert done is None or done < 16
    result = runner.invoke(app, ["tournament", str(cfg_path), "--out", str(out), "--resume",
                                 "--workers", "1", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["complete"]
    if sig == signal.SIGKILL:
        assert "not valid JSON (a truncated or corrupt line) — skipped" in result.stderr
        assert (out / "rejected.jsonl").exists()
    uninterrupted = run_tournament(load_tournament_config(cfg_path), tmp_path / "ref",
                                   workers=1)
    assert uninterrupted.status == "complete"
    assert lines(out) == lines(tmp_path / "ref")
    assert (out / "summary.json").read_bytes() == (tmp_path / "ref" / "summary.json").read_bytes()


# --- exit codes and the folder's guard ----------------------------------------------------


def test_unmeetable_expectation_exits_1_and_names_the_bound(tmp_path: Path) -> None:
    expect = "    expect: {min_mean_goal_diff: 50, max_p_value: 0.5}\n"
    cfg_path = config(tmp_path, matches=2, half=20, expect=expect)
    result = runner.invoke(app, ["tournament", str(cfg_path), "--out", str(tmp_path / "o"),
                                 "--workers", "1", "--json"])
    assert result.exit_code == 1, result.output
    fails = [ln for ln in result.stderr.splitlines() if ln.startswith("expectation failed:")]
    assert any("mean goal difference" in ln and "< 50.00 (min_mean_goal_diff)" in ln
               for ln in fails), result.stderr
    summary = json.loads(result.stdout)
    assert summary["expectations"]["passed"] is False
    assert summary["pairings"][0]["checks"][0]["limit"] == 50


def test_met_expectation_exits_0_and_prints_the_table(tmp_path: Path) -> None:
    expect = "    expect: {min_mean_goal_diff: -50}\n"
    cfg_path = config(tmp_path, matches=2, half=20, expect=expect)
    result = runner.invoke(app, ["tournament", str(cfg_path), "--out", str(tmp_path / "o"),
                                 "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert "GSS's score first" in result.stdout and "p-value" in result.stdout
    assert "pass GSS vs Greedy: mean goal difference" in result.stdout


def test_folder_guard_and_resume_of_a_finished_run(reference: tuple[Path, Path],
                                                   tmp_path: Path) -> None:
    cfg_path, ref = reference
    args = ["tournament", str(cfg_path), "--out", str(ref), "--workers", "1", "--json"]
    again = runner.invoke(app, args)
    assert again.exit_code == 2 and "already holds a tournament" in again.stderr
    noop = runner.invoke(app, [*args, "--resume"])
    assert noop.exit_code == 0, noop.output
    assert json.loads(noop.stdout)["matches_done"] == 6
    other = config(tmp_path, half=31)
    refused = runner.invoke(app, ["tournament", str(other), "--out", str(ref), "--resume"])
    assert refused.exit_code == 2
    assert "made by a different config" in refused.stderr and "refusing to resume" in \
        refused.stderr
    seeded = runner.invoke(app, [*args, "--resume", "--seed", "5"])
    assert seeded.exit_code == 2 and "different config" in seeded.stderr


def test_bad_input_exits_2_without_traceback(tmp_path: Path) -> None:
    missing = runner.invoke(app, ["tournament", str(tmp_path / "nope.yaml")])
    assert missing.exit_code == 2 and "no such file" in missing.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text(CONFIG.format(matches=0, half=30, expect="", other="greedy"), encoding="utf-8")
    result = runner.invoke(app, ["tournament", str(bad)])
    assert result.exit_code == 2 and ":7:" in result.stderr and "matches" in result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_progress_display_counts_matches_and_score() -> None:
    import io

    from rich.console import Console

    from gsscli.cli.tournament import _Live
    from gsscli.tournament.config import TournamentConfig
    from gsscli.tournament.plan import make_plan

    plan = make_plan(TournamentConfig.model_validate(
        {"teams": [{"name": "GSS", "strategy": "gss"}, {"name": "Greedy", "strategy": "greedy"}],
         "pairings": [["GSS", "Greedy"]], "matches": 4}))
    console = Console(file=io.StringIO(), force_terminal=True, width=120)
    live = _Live(console)
    earlier = {(0, 0): {"pairing": 0, "match": 0, "score": [3, 1]}}  # a resumed run
    live.start(plan, earlier, todo=3)
    live.match_done({"pairing": 0, "match": 1, "score": [0, 2]})
    live.stop()
    text = console.file.getvalue()  # type: ignore[attr-defined]
    assert "2/4" in text and "1-0-1" in text and "3-3" in text  # the final score table
    assert "ETA" in text and "elapsed" in text


def test_a_second_run_on_the_same_folder_is_refused(tmp_path: Path) -> None:
    """Two runs appending to one results.jsonl would interleave; the folder lock
    refuses the second with a clear message (the first holds it here)."""
    from gsscli.errors import ConfigError
    from gsscli.tournament.folder import Folder

    out = tmp_path / "t"
    with Folder(out).lock():
        with pytest.raises(ConfigError, match="another gss tournament"):
            with Folder(out).lock():
                pass
    with Folder(out).lock():  # released: usable again
        pass
