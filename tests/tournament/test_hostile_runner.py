"""Hostile strategy code and hostile surroundings of a tournament run (issue 9):
sys.exit / BaseException from a plug-in, a real Ctrl-C told apart from a
KeyboardInterrupt raised by strategy code, a plug-in that hangs (match_timeout_s),
a parent killed by kill -9 or SIGHUP (no process left behind, manifest not left
"running"), --resume after a code change, foreign files in --out, and --workers
capped at the cores."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.tournament import load_tournament_config, run_tournament
from gsscli.tournament.runner import default_workers

runner = CliRunner()

PLUGIN = '''\
import os, sys, time
from pathlib import Path
from gsscli.strategies import Action, Strategy


class Fine(Strategy):
    def decide(self, view, rng, *, record=False):
        return Action((0.0, 0.0), 0.0, "forward")


class Exit0(Strategy):
    def decide(self, view, rng, *, record=False):
        sys.exit(0)


class RaiseSystemExit(Strategy):
    def decide(self, view, rng, *, record=False):
        raise SystemExit


class Interrupt(Strategy):
    def decide(self, view, rng, *, record=False):
        raise KeyboardInterrupt


class GenExit(Strategy):
    def decide(self, view, rng, *, record=False):
        raise GeneratorExit


class InitExit(Strategy):
    def __init__(self, team, params=None):
        sys.exit(0)

    def decide(self, view, rng, *, record=False):
        return Action((0.0, 0.0), 0.0, "forward")


class Boom(Strategy):
    def decide(self, view, rng, *, record=False):
        raise ValueError("boom")


class ReturnsNone(Strategy):
    def decide(self, view, rng, *, record=False):
        return None


class Slow(Strategy):
    """Spends its time in strategy code and says so (a marker file), so that a signal
    sent then lands inside decide()."""

    def decide(self, view, rng, *, record=False):
        Path(os.environ["GSS_TEST_MARK"]).touch()
        time.sleep(0.2)
        return Action((0.0, 0.0), 0.0, "forward")


class Hang(Strategy):
    def decide(self, view, rng, *, record=False):
        mark = os.environ.get("GSS_TEST_MARK")
        if mark:
            Path(mark).touch()
        time.sleep(10**6)
'''

TOURNAMENT = """\
name: hostile
teams:
  - {{name: A, strategy: "plugin.py:{cls}"}}
  - {{name: B, strategy: greedy}}
  - {{name: C, strategy: greedy}}
pairings:
  - teams: [B, C]
  - teams: [A, B]
    expect: {{min_mean_goal_diff: -100}}
matches: {matches}
{extra}match: {{half_length_s: {half}}}
"""

MATCH = """\
teams:
  - {{name: A, strategy: "plugin.py:{cls}"}}
  - {{name: B, strategy: greedy}}
half_length_s: {half}
"""


def tournament_file(tmp: Path, cls: str, matches: int = 2, half: float = 10,
                    extra: str = "", name: str = "t.yaml") -> Path:
    (tmp / "plugin.py").write_text(PLUGIN, encoding="utf-8")
    path = tmp / name
    path.write_text(TOURNAMENT.format(cls=cls, matches=matches, half=half, extra=extra),
                    encoding="utf-8")
    return path


def match_file(tmp: Path, cls: str, half: float = 10) -> Path:
    (tmp / "plugin.py").write_text(PLUGIN, encoding="utf-8")
    path = tmp / "m.yaml"
    path.write_text(MATCH.format(cls=cls, half=half), encoding="utf-8")
    return path


def manifest(folder: Path) -> dict[str, object]:
    data: dict[str, object] = json.loads((folder / "manifest.json").read_text())
    return data


# --- strategy code that exits or raises ----------------------------------------------------

ESCAPES = [
    ("Exit0", "called sys.exit(0) during decide at t="),
    ("RaiseSystemExit", "called sys.exit() during decide at t="),
    ("Interrupt", "raised KeyboardInterrupt (plugin.py:"),
    ("GenExit", "raised GeneratorExit (plugin.py:"),
    ("InitExit", "called sys.exit(0) while being created"),
    ("Boom", "raised ValueError: boom (plugin.py:"),
    ("ReturnsNone", "returned NoneType, not an Action, during decide at t="),
]


@pytest.mark.parametrize(("cls", "said"), ESCAPES, ids=[c for c, _ in ESCAPES])
def test_match_with_escaping_strategy_exits_3_naming_it(tmp_path: Path, cls: str,
                                                        said: str) -> None:
    result = runner.invoke(app, ["match", str(match_file(tmp_path, cls))])
    assert result.exit_code == 3, result.output
    errors = [ln for ln in result.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1, result.stderr
    assert f"strategy 'plugin.py:{cls}' (team A) {said}" in errors[0]
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize(("cls", "said"), [ESCAPES[0], ESCAPES[2], ESCAPES[4], ESCAPES[5]],
                         ids=["exit0", "keyboard-interrupt", "init-exit", "exception"])
def test_tournament_with_escaping_strategy_exits_3_and_checks_nothing(
        tmp_path: Path, cls: str, said: str, workers: int) -> None:
    out = tmp_path / "out"
    result = runner.invoke(app, ["tournament", str(tournament_file(tmp_path, cls)), "--out",
                                 str(out), "--workers", str(workers), "--json"])
    assert result.exit_code == 3, result.output
    crashes = [ln for ln in result.stderr.splitlines()
               if f"strategy 'plugin.py:{cls}' (team A) {said}" in ln]
    assert len(crashes) == 2 and all("pairing 1 (A vs B) match" in ln for ln in crashes)
    assert "expect: bounds were not checked" in result.stderr
    assert "Traceback" not in result.stderr
    summary = json.loads(result.stdout)
    assert summary["status"] == "errors" and summary["matches_done"] == 2  # B vs C played
    assert manifest(out)["status"] == "errors"


def _sigint_inside_strategy(tmp: Path, args: list[str]) -> subprocess.CompletedProcess[str]:
    """Run ``gss args``, wait until the Slow strategy is inside decide(), send SIGINT
    to the parent alone (a user's Ctrl-C), and return the finished process."""
    mark = tmp / "mark"
    mark.unlink(missing_ok=True)
    env = {**os.environ, "GSS_TEST_MARK": str(mark)}
    proc = subprocess.Popen([sys.executable, "-m", "gsscli", *args], cwd=tmp, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not mark.exists() and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        assert mark.exists() and proc.poll() is None, proc.stderr.read() if proc.stderr else ""
        time.sleep(0.05)  # well inside the 0.2 s the strategy sleeps
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)


def test_ctrl_c_inside_strategy_code_is_an_interrupt_not_a_crash(tmp_path: Path) -> None:
    cfg = tournament_file(tmp_path, "Slow", matches=4, half=60)
    done = _sigint_inside_strategy(tmp_path, ["tournament", str(cfg), "--out", "out",
                                              "--workers", "1", "--json"])
    assert done.returncode == 130, done.stderr
    assert json.loads(done.stdout)["status"] == "interrupted"
    assert "run again with --resume" in done.stderr and "StrategyCrash" not in done.stderr
    assert manifest(tmp_path / "out")["status"] == "interrupted"
    match = _sigint_inside_strategy(tmp_path, ["match", str(match_file(tmp_path, "Slow", 60))])
    assert match.returncode == 130, match.stderr
    assert "interrupted" in match.stderr and "strategy 'plugin.py:Slow'" not in match.stderr


# --- hung strategies and a dying parent ------------------------------------------------------


def _session_processes(sid: int) -> list[int]:
    """Live (not zombie) processes of session ``sid``."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if fields[0] != "Z" and int(fields[3]) == sid:
            pids.append(int(entry.name))
    return pids


def _gone(sid: int, within: float = 15.0) -> list[int]:
    deadline = time.monotonic() + within
    while (left := _session_processes(sid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    return left


@pytest.mark.parametrize("workers", [1, 2])
def test_a_hanging_strategy_is_stopped_at_match_timeout(tmp_path: Path, workers: int) -> None:
    cfg = tournament_file(tmp_path, "Hang", extra="match_timeout_s: 1.5\n")
    proc = subprocess.Popen(
        [sys.executable, "-m", "gsscli", "tournament", str(cfg), "--out", "out", "--workers",
         str(workers), "--json"], cwd=tmp_path, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 3, stderr
    timeouts = [ln for ln in stderr.splitlines()
                if "pairing 1 (A vs B)" in ln and "still running after 1.5 s" in ln]
    assert len(timeouts) == 2, stderr
    assert json.loads(stdout)["matches_done"] == 2  # the other pairing was played
    assert _gone(proc.pid) == []


def _hup_not_ignored() -> None:  # pragma: no cover - runs in the child
    # gsscli keeps an ignored SIGHUP ignored (nohup), by design: a suite run under nohup
    # would hand the child an ignored SIGHUP, and the parent would rightly play on.
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGHUP], ids=["kill-9", "hup"])
def test_a_dying_parent_leaves_no_process_behind(tmp_path: Path, sig: signal.Signals) -> None:
    """Workers stuck in strategy code (the Hang plug-in, no timeout in sight) must
    still go when the parent does; so must the forkserver and the resource tracker."""
    cfg = tournament_file(tmp_path, "Hang", matches=4, extra="match_timeout_s: 3600\n")
    mark = tmp_path / "mark"
    proc = subprocess.Popen(
        [sys.executable, "-m", "gsscli", "tournament", str(cfg), "--out", "out", "--workers",
         "2", "--json"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, start_new_session=True, env={**os.environ, "GSS_TEST_MARK": str(mark)},
        preexec_fn=_hup_not_ignored)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None and not mark.exists():
            time.sleep(0.02)
        assert proc.poll() is None and mark.exists(), "no worker reached the plug-in"
        assert len(_session_processes(proc.pid)) >= 4  # parent, forkserver, tracker, workers
        os.kill(proc.pid, sig)  # the parent alone
        stdout, stderr = proc.communicate(timeout=60)
        left = _gone(proc.pid)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
    assert left == [], f"left behind: {left}"
    if sig == signal.SIGHUP:
        assert proc.returncode == 130, stderr
        assert json.loads(stdout)["status"] == "interrupted"
        assert manifest(tmp_path / "out")["status"] == "interrupted"


def test_match_timeout_is_validated_and_not_part_of_the_config_hash(tmp_path: Path) -> None:
    for bad in ("0", "-1", "1e9", "soon", "true"):
        cfg = tournament_file(tmp_path, "Fine", extra=f"match_timeout_s: {bad}\n")
        result = runner.invoke(app, ["validate", str(cfg)])
        assert result.exit_code == 2 and "match_timeout_s" in result.stderr, (bad, result.output)
    from gsscli.tournament.config import config_hash

    plain = load_tournament_config(tournament_file(tmp_path, "Fine"))
    timed = load_tournament_config(tournament_file(tmp_path, "Fine",
                                                   extra="match_timeout_s: 30\n"))
    assert timed.match_timeout_s == 30 and plain.match_timeout_s is None
    assert config_hash(plain) == config_hash(timed)


# --- resume after a code change -------------------------------------------------------------


def test_resume_refuses_changed_plugin_source_unless_forced(tmp_path: Path) -> None:
    cfg = tournament_file(tmp_path, "Fine", matches=4)
    out = tmp_path / "out"
    first = run_tournament(load_tournament_config(cfg), out, workers=1)
    assert first.status == "complete"
    code = manifest(out)["code"]
    assert isinstance(code, dict)
    assert str((tmp_path / "plugin.py").resolve()) in code["teams"]["A"]["files"]
    assert code["teams"]["B"]["files"] == {} and code["gsscli_source"].startswith("sha256:")
    args = ["tournament", str(cfg), "--out", str(out), "--workers", "1", "--json", "--resume"]
    assert runner.invoke(app, args).exit_code == 0  # unchanged: resumes (nothing to play)
    with (tmp_path / "plugin.py").open("a", encoding="utf-8") as fh:
        fh.write("\n# a different strategy now\n")
    refused = runner.invoke(app, args)
    assert refused.exit_code == 2, refused.output
    assert "the code changed" in refused.stderr and "plugin.py changed" in refused.stderr
    assert "--force" in refused.stderr
    forced = runner.invoke(app, [*args, "--force"])
    assert forced.exit_code == 0, forced.output
    assert "resuming although the code changed" in forced.stderr
    runs = manifest(out)["runs"]
    assert isinstance(runs, list) and "plugin.py changed" in runs[-1]["forced"][0]
    assert runner.invoke(app, args).exit_code == 0  # the forced code is now the recorded one


def test_resume_refuses_other_library_versions(tmp_path: Path) -> None:
    cfg = tournament_file(tmp_path, "Fine", matches=2)
    out = tmp_path / "out"
    run_tournament(load_tournament_config(cfg), out, workers=1)
    data = manifest(out)
    data["numpy_version"] = "0.0.1"
    data["python_version"] = "2.7.18"
    (out / "manifest.json").write_text(json.dumps(data), encoding="utf-8")
    refused = runner.invoke(app, ["tournament", str(cfg), "--out", str(out), "--resume"])
    assert refused.exit_code == 2, refused.output
    assert "numpy 0.0.1 ->" in refused.stderr and "python 2.7.18 ->" in refused.stderr
    del data["code"]  # a manifest of an older gsscli
    data["numpy_version"], data["python_version"] = manifest(out)["numpy_version"], \
        manifest(out)["python_version"]
    (out / "manifest.json").write_text(json.dumps(data), encoding="utf-8")
    old = runner.invoke(app, ["tournament", str(cfg), "--out", str(out), "--resume"])
    assert old.exit_code == 2 and "records no code hashes" in old.stderr


# --- the output folder and the workers ------------------------------------------------------


def test_foreign_files_in_out_are_never_overwritten(tmp_path: Path) -> None:
    cfg = tournament_file(tmp_path, "Fine")
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text('{"mine": true}\n', encoding="utf-8")
    result = runner.invoke(app, ["tournament", str(cfg), "--out", str(out), "--workers", "1"])
    assert result.exit_code == 2, result.output
    assert "holds files but no manifest.json (summary.json)" in result.stderr
    assert (out / "summary.json").read_text() == '{"mine": true}\n'
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]  # no trace left
    empty = tmp_path / "empty"
    empty.mkdir()
    ok = runner.invoke(app, ["tournament", str(cfg), "--out", str(empty), "--workers", "1"])
    assert ok.exit_code == 0, ok.output


def test_workers_are_capped_at_the_cores_unless_oversubscribed(tmp_path: Path) -> None:
    cfg = load_tournament_config(tournament_file(tmp_path, "Fine", matches=4))
    cores = default_workers()
    capped = run_tournament(cfg, tmp_path / "a", workers=1000)
    assert capped.status == "complete"
    assert capped.workers == min(cores, 8)
    assert any("--workers 1000 is more than" in n and "--oversubscribe" in n
               for n in capped.notes), capped.notes
    over = run_tournament(cfg, tmp_path / "b", workers=1000, oversubscribe=True)
    assert over.status == "complete" and over.workers == 8  # one per match, no more
    assert any("only 8 match(es)" in n for n in over.notes), over.notes
    cli = runner.invoke(app, ["tournament", str(tmp_path / "t.yaml"), "--out",
                              str(tmp_path / "c"), "--workers", "1000", "--json"])
    assert cli.exit_code == 0, cli.output
    assert f"note: --workers 1000 is more than the {cores} core(s)" in cli.stderr
