"""`gss bench` as a user meets it: bad options fail at once with one clear line (exit 2),
before anything is timed; a failing child command is a user error naming it; on a
terminal every stage is named on stderr as it starts.

The measurements themselves are stubbed here (no timed assertion; tests/test_bench.py
checks the verdicts)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from gsscli import bench
from gsscli.bench import processes
from gsscli.cli import app
from gsscli.cli import bench as cli_bench
from gsscli.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
SITUATION = ROOT / "configs" / "situations" / "open_goal.yaml"
runner = CliRunner()
Calls = list[tuple[str, Any, Any]]  # the stubbed measurements called: name, args, kwargs

FAKES: dict[str, Any] = {
    "bench_decisions": [{"situation": "s", "grid": [2, 3], "decision_ms": 0.3}],
    "bench_mc_priority": [{"situation": "s", "candidates": 5, "decision_ms": 0.5}],
    "bench_gss": {"grid_points": 6.0, "evals_per_s_grid": 2e7, "evals_per_s_100k": 2e7},
    "bench_floor": {"atan2_ns": 3.0, "libm_atan2_ns": 24.0, "atan2_per_position": 14.0,
                    "max_evals_per_s": 2.4e7},
    "kernel_build": {"build": "jit", "cpu": "host", "module": ""},
    "bench_cli": {"command": "gss decide s", "median_s": 0.29, "min_s": 0.28,
                  "numpy_median_s": 0.1, "ratio": 2.9, "stack_median_s": 0.23,
                  "stack_ratio": 2.25},
}


def _stub(monkeypatch: pytest.MonkeyPatch, fakes: dict[str, Any]) -> Calls:
    """Replace the measurements named in ``fakes`` by their values.

    Returns the calls, in order: (name, args, keyword args).
    """
    calls: Calls = []
    for name, value in fakes.items():
        def fake(*args: Any, _name: str = name, _value: Any = value, **kw: Any) -> Any:
            calls.append((_name, args, kw))
            return _value
        monkeypatch.setattr(bench, name, fake)
    return calls


@pytest.fixture
def timed(monkeypatch: pytest.MonkeyPatch) -> Calls:
    """Stub every measurement of a `--quick` bench; the calls made, in order."""
    return _stub(monkeypatch, FAKES)


FULL = {"simulator_build": {"build": "jit", "cpu": "host", "module": ""},
        "bench_match": {"wall_s": 0.3, "wall_runs_s": [0.3, 0.3], "duration_s": 1200.0,
                        "realtime_factor": 4000.0, "decisions": 5, "decision_s": 0.1,
                        "step_us": 6.0, "warm_up_s": 0.0},
        "bench_tournament": {"tournament": "t", "workers_2_s": 2.5, "workers_1_s": 4.8,
                             "workers_2_runs_s": [2.5, 2.5], "workers_1_runs_s": [4.8, 4.8],
                             "speedup": 1.92, "workers_2_matches_s": 2.2,
                             "workers_1_matches_s": 4.1, "workers_2_fixed_s": 0.3,
                             "workers_1_fixed_s": 0.7, "matches_speedup": 1.86,
                             "speedup_bound": 2.04}}


def _bench(*args: str) -> Any:
    # --no-pin: the bench would otherwise pin the test process to one core.
    return runner.invoke(app, ["bench", "--no-pin", "--situations", str(SITUATION), *args])


def test_a_mistyped_baseline_ref_fails_before_anything_is_timed(timed: Calls) -> None:
    res = _bench("--quick", "--baseline-ref", "no-such-revision-xyz")
    assert res.exit_code == 2, res.output
    assert res.stderr.strip().splitlines() == [
        f"error: --baseline-ref no-such-revision-xyz: no such revision in {ROOT} (a commit, "
        "branch or tag; `git log --oneline` lists them)"]
    assert not timed


def test_a_missing_tournament_file_fails_before_anything_is_timed(
        timed: Calls, tmp_path: Path) -> None:
    res = _bench("--tournament", str(tmp_path / "nope.yaml"))
    assert res.exit_code == 2, res.output
    assert "nope.yaml: no such tournament file (--tournament" in res.stderr
    assert "Traceback" not in res.output and not timed


def test_an_invalid_tournament_file_fails_with_its_line_before_anything_is_timed(
        timed: Calls, tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nteams: 3\n")
    res = _bench("--tournament", str(bad))
    assert res.exit_code == 2, res.output
    assert f"error: {bad}:2:8: teams:" in res.stderr and not timed


def _root_commit() -> str:
    git = ["git", "-C", str(ROOT)]
    if subprocess.run([*git, "rev-parse", "--is-shallow-repository"], capture_output=True,
                      text=True).stdout.strip() != "false":
        pytest.skip("needs the whole history (a shallow clone's first commit is a late one)")
    return subprocess.run([*git, "rev-list", "--max-parents=0", "HEAD"], capture_output=True,
                          text=True, check=True).stdout.split()[-1]


def test_a_revision_without_the_bench_is_refused_before_anything_is_timed(
        timed: Calls) -> None:
    first = _root_commit()  # the project's skeleton: no simulator, no bench
    res = _bench("--quick", "--baseline-ref", first)
    assert res.exit_code == 2, res.output
    assert "that revision has no gsscli/sim/bench.py" in res.stderr and not timed
    assert bench.baseline_commit("HEAD") == subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
        check=True).stdout.strip()


def test_a_failing_child_command_is_a_user_error_with_its_last_lines() -> None:
    code = "import sys; print('first'); sys.stderr.write('a\\nb\\nerror: the reason\\n'); " \
           "sys.exit(2)"
    with pytest.raises(ConfigError) as err:
        processes._wall([sys.executable, "-c", code], "`gss tournament t.yaml --workers 2`")
    assert err.value.lines == ["`gss tournament t.yaml --workers 2` failed (exit code 2)",
                               "  a", "  b", "  error: the reason"]
    assert processes._run([sys.executable, "-c", "print('out')"], "x") == "out\n"


def test_on_a_terminal_each_stage_is_named_on_stderr(
        timed: Calls, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cli_bench, "_on_terminal", lambda: True)
    res = _bench("--quick", "--json")
    assert res.exit_code == 0, res.output
    lines = res.stderr.strip().splitlines()
    assert [line.split("]: ")[1] for line in lines] == [
        "GSS decisions: 1 situation(s) × 40", "mc-priority decisions: 1 situation(s) × 40",
        "GSS evaluations/s: a decision grid and 100k points", "the arc tangent's floor",
        "`gss decide` start-up beside `import numpy`: 3 rounds"]
    assert [line.split(",")[0] for line in lines] == [f"gss bench [{i}/5" for i in range(1, 6)]
    assert [name for name, _, _ in timed] == list(FAKES)  # each stage ran, in order, once
    out = json.loads(res.stdout)  # stdout is the JSON alone
    assert out["cli"]["ratio"] == 2.9 and out["kernels"]["build"] == "jit"


def test_off_a_terminal_nothing_but_the_result_is_printed(timed: Calls) -> None:
    res = _bench("--quick", "--json")
    assert res.exit_code == 0, res.output
    assert res.stderr == "" and json.loads(res.stdout)["decisions"][0]["decision_ms"] == 0.3


def test_a_full_bench_runs_the_match_and_the_tournament_the_rounds_asked_for(
        timed: Calls, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _stub(monkeypatch, FULL)
    monkeypatch.setattr(cli_bench, "_on_terminal", lambda: True)
    res = _bench("--rounds", "2", "--tournament", str(ROOT / "tournaments/paper-table1.yaml"))
    assert res.exit_code == 0, res.output
    got = {name: (args, kw) for name, args, kw in calls}
    assert got["bench_match"] == ((2,), {}) and got["bench_tournament"][1] == {"rounds": 2}
    labels = [line.split("]: ")[1] for line in res.stderr.strip().splitlines()]
    assert labels[4:] == ["`gss decide` start-up beside `import numpy`: 7 rounds",
                          "the full match (2 × 600 s) on one core, 2 time(s)",
                          f"{ROOT / 'tournaments/paper-table1.yaml'} on 2 workers and on 1, "
                          "in turn, 2 time(s) each"]
    assert "2.50 s on 2 workers (median of 2.50, 2.50 s)" in res.stdout
    assert ("of which matches 2.20 s (the busiest worker) and 4.10 s, the rest (start-up, "
            "hand-overs, summary, exit) 0.30 and 0.70 s; without the rest the speed-up would "
            "be 1.86× on this host") in " ".join(res.stdout.split())
    assert ("with the rest as measured, two workers playing exactly half each of one "
            "worker's matches would give 2.04×") in " ".join(res.stdout.split())
    assert ("the least a command that reads YAML and validates it with pydantic takes here "
            "(import numpy, yaml, pydantic; one model, one document; no gsscli): 0.230 s, "
            "2.25× `import numpy`") in " ".join(res.stdout.split())
    assert "a warm-up of 2 × 1 s of the match, 0.00 s" in " ".join(res.stdout.split())
    bounds = res.stdout[res.stdout.index("Bounds measured in this run"):]
    rows = [[c.strip() for c in line.split("│")[2:5]]  # each row's first line
            for line in bounds.splitlines() if line.startswith("│") and line.split("│")[3].strip()]
    assert rows == [[">= 10 M /s", "≤ 24.00 M /s", "yes"],  # evaluations: the arc tangents
                    [">= 10 M /s", "≤ 24.00 M /s", "yes"],
                    ["<= 2 ×", "≥ 2.25 ×", "no"],  # gss decide: the stack
                    [">= 1.9 ×", "≤ 2.04 ×", "yes"]]  # the speed-up: its bound
    assert "Table 1 speed-up" in res.stdout and "PASS" in res.stdout


def test_a_real_time_factor_is_printed_as_a_plain_number(
        timed: Calls, monkeypatch: pytest.MonkeyPatch) -> None:
    _stub(monkeypatch, FULL)
    res = _bench("--rounds", "2", "--tournament", str(ROOT / "tournaments/paper-table1.yaml"))
    assert res.exit_code == 0, res.output
    assert "4000 × real time" in res.stdout and "e+03" not in res.stdout
    assert "20.00 M /s" in res.stdout and "0.3 ms" in res.stdout


def test_run_outside_a_checkout_it_says_where_the_situations_were_looked_for(
        timed: Calls, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["bench", "--no-pin", "--quick"])
    assert res.exit_code == 2, res.output
    assert res.stderr.startswith("error: configs/situations: no such folder or file "
                                 "(--situations; the default is configs/situations")
    assert not timed
