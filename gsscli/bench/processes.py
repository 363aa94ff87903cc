"""The figures `gss bench` measures in child processes: start-up, an older revision, a tournament.

A child that fails is a :class:`~gsscli.errors.ConfigError` naming it (:func:`_run`).
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from gsscli.errors import ConfigError
from gsscli.tournament.folder import RESULTS
from gsscli.tournament.results import busiest_worker_s, read_results

_ALL_CPUS = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
_CHECKOUT = Path(__file__).resolve().parents[2]  # a git checkout's root, run from one


def _run(cmd: list[str], what: str, **kw: Any) -> str:
    """Run a child process of the bench and return its stdout.

    A failure is a :class:`~gsscli.errors.ConfigError` naming ``what`` with the last
    lines the child wrote on stderr (an error in ``--tournament``'s file, an old
    revision that cannot run here), not an internal error.
    """
    proc = subprocess.run(cmd, stdout=kw.pop("stdout", subprocess.PIPE), stderr=subprocess.PIPE,
                          text=True, **kw)
    if proc.returncode != 0:
        tail = proc.stderr.strip().splitlines()[-6:]
        raise ConfigError([f"{what} failed (exit code {proc.returncode})",
                           *(f"  {line}" for line in tail)])
    return proc.stdout or ""


def _wall(cmd: list[str], what: str, **kw: Any) -> float:
    t0 = time.perf_counter()
    _run(cmd, what, stdout=subprocess.DEVNULL, **kw)
    return time.perf_counter() - t0


#: The least a command that reads a YAML config and validates it with pydantic (as every
#: ``gss`` command does: the project's configs are pydantic models, ``configs/``) imports
#: and does: numpy for the model, yaml, pydantic, one small model built and one document
#: validated. Nothing of gsscli's: its time beside ``import numpy`` is a floor under
#: ``gss decide``'s ratio.
_STACK_SNIPPET = (
    "import numpy, pydantic, yaml\n"
    "class Ball(pydantic.BaseModel):\n"
    "    x: float\n"
    "    y: float\n"
    "Ball.model_validate(yaml.safe_load('{x: 1.1, y: -0.4}'))\n"
)


def bench_cli(path: Path, repeats: int = 7) -> dict[str, Any]:
    """Wall time of `gss decide PATH` from process start to exit, beside `import numpy`.

    Three commands run in turn (decide, numpy, the stack, decide, …) after one warm-up
    of each; ``ratio`` is the median of the rounds' decide / numpy ratios. The stack
    (:data:`_STACK_SNIPPET`: numpy, yaml, pydantic and one validated model, no gsscli)
    gives ``stack_median_s`` and ``stack_ratio`` (its median ratio to numpy), the
    least any command that validates a YAML config with pydantic takes here.
    """
    exe = shutil.which("gss")
    cmd = [exe, "decide", str(path)] if exe else [sys.executable, "-m", "gsscli", "decide",
                                                   str(path)]
    ref = [sys.executable, "-c", "import numpy"]
    stack = [sys.executable, "-c", _STACK_SNIPPET]
    what, what_stack = f"`gss decide {path}`", "`import numpy, yaml, pydantic` and one model"
    _wall(cmd, what)
    _wall(ref, "`import numpy`")
    _wall(stack, what_stack)
    times, base, least = [], [], []
    for _ in range(repeats):
        times.append(_wall(cmd, what))
        base.append(_wall(ref, "`import numpy`"))
        least.append(_wall(stack, what_stack))
    return {"command": " ".join(["gss", "decide", str(path)]),
            "median_s": statistics.median(times), "min_s": min(times),
            "numpy_median_s": statistics.median(base),
            "ratio": _ratio(times, base),
            "stack_median_s": statistics.median(least),
            "stack_ratio": _ratio(least, base)}


_MATCH_SNIPPET = (
    "import json, gsscli.sim.bench as b\n"
    "getattr(b, 'warm_up', lambda: 0)()\n"
    "print(json.dumps(b.bench_match()['wall_s']))\n"
)


def _child_json(snippet: str, root: Path, what: str) -> Any:
    """Run ``snippet`` in a fresh process on the tree ``root``; return its last line's JSON."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = _run([sys.executable, "-c", snippet], what, env=env, cwd=root)
    return json.loads(out.strip().splitlines()[-1])


def _match_wall(root: Path, what: str = "the full match") -> float:
    return float(_child_json(_MATCH_SNIPPET, root, what))


_DECISION_SNIPPET = (
    "import json, pathlib, statistics, gsscli.bench as b\n"
    "paths = sorted(pathlib.Path('configs/situations').glob('*.yaml'))\n"
    "d = b.bench_decisions(paths, 100)\n"
    "g = b.bench_gss(paths, 100)\n"
    "print(json.dumps([statistics.median(r['decision_ms'] for r in d),"
    " g['evals_per_s_grid'], g['evals_per_s_100k']]))\n"
)


def _decision_figures(root: Path, what: str = "the decision figures") -> list[float]:
    return [float(v) for v in _child_json(_DECISION_SNIPPET, root, what)]


def _ratio(old: list[float], new: list[float]) -> float:
    return statistics.median(a / b for a, b in zip(old, new, strict=True))


#: What the old side of :func:`bench_baseline` runs (``_MATCH_SNIPPET``, ``_DECISION_SNIPPET``):
#: one path of each group (``gsscli.bench`` was a module before it was a package).
_BASELINE_NEEDS = (("gsscli/sim/bench.py",), ("gsscli/bench.py", "gsscli/bench/__init__.py"),
                   ("configs/situations",))


def baseline_commit(ref: str) -> str:
    """Return the commit ``ref`` names in this code's git checkout (ConfigError if none).

    Checked before anything is timed, so that a mistyped ``--baseline-ref`` fails at
    once rather than after the other figures.
    """
    try:
        found = subprocess.run(["git", "-C", str(_CHECKOUT), "rev-parse", "--verify", "--quiet",
                                f"{ref}^{{commit}}"], capture_output=True, text=True)
        inside = found.returncode == 0 or subprocess.run(
            ["git", "-C", str(_CHECKOUT), "rev-parse", "--is-inside-work-tree"],
            capture_output=True, text=True).returncode == 0
    except OSError as exc:
        raise ConfigError(f"--baseline-ref {ref}: git cannot be run here ({exc})") from None
    if not inside:
        raise ConfigError(f"--baseline-ref {ref}: {_CHECKOUT} is not a git checkout; time an old "
                          "revision from a clone of gsscli")
    if found.returncode != 0:
        raise ConfigError(f"--baseline-ref {ref}: no such revision in {_CHECKOUT} (a commit, "
                          "branch or tag; `git log --oneline` lists them)")
    commit = found.stdout.strip()
    # The old side imports these from its own tree; one it lacked would be this code's
    # (the editable install finds what the tree on PYTHONPATH does not have).
    for group in _BASELINE_NEEDS:
        if not any(subprocess.run(["git", "-C", str(_CHECKOUT), "cat-file", "-e",
                                   f"{commit}:{needed}"], capture_output=True).returncode == 0
                   for needed in group):
            raise ConfigError(f"--baseline-ref {ref}: that revision has no {group[0]}, which "
                              "the comparison runs; choose a later one")
    return commit


def bench_baseline(ref: str, repeats: int = 3, commit: str | None = None) -> dict[str, Any]:
    """Time this code against git revision ``ref``, interleaved in one run.

    ``ref`` is exported with ``git archive`` into a temporary folder. Each side plays
    the full shipped match in a fresh process (old, new, old, new …), and times the
    GSS decision (median over the shipped situations) and its evaluations/s, also in
    fresh processes in turn; each ratio is the median of the pairwise ratios old/new.
    ``commit``: :func:`baseline_commit`'s answer for ``ref`` when already asked.
    """
    here = _CHECKOUT
    commit = commit or baseline_commit(ref)
    with tempfile.TemporaryDirectory(prefix="gss-bench-") as tmp:
        archive = subprocess.run(["git", "-C", str(here), "archive", commit], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        old, new = [], []
        old_d: list[list[float]] = []
        new_d: list[list[float]] = []
        for _ in range(repeats):
            old.append(_match_wall(Path(tmp), f"the full match with {ref}'s code"))
            new.append(_match_wall(here))
            old_d.append(_decision_figures(Path(tmp), f"the decision figures of {ref}'s code"))
            new_d.append(_decision_figures(here))
    col = [[r[i] for r in rows] for rows in (old_d, new_d) for i in range(3)]
    return {"ref": ref, "commit": commit, "old_wall_s": old, "new_wall_s": new,
            "speedup": _ratio(old, new),
            "old_decision_ms": col[0], "new_decision_ms": col[3],
            "decision_speedup": _ratio(col[0], col[3]),
            "evals_grid_speedup": _ratio(col[4], col[1]),
            "evals_100k_speedup": _ratio(col[5], col[2])}


def bench_tournament(path: Path, workers: tuple[int, ...] = (2, 1),
                     rounds: int = 3) -> dict[str, Any]:
    """Wall time of ``gss tournament PATH`` (start to exit) on 2 and on 1 worker(s).

    ``rounds`` rounds, the worker counts in turn within each (2, 1, 2, 1, …), so that
    a busy spell slows both alike; ``workers_N_s`` is the median of ``workers_N_runs_s``
    and ``speedup`` the median of the rounds' ratios. Run on all CPUs even when this
    process is pinned to one.

    Each run is also split in two from its ``results.jsonl``
    (:func:`~gsscli.tournament.results.busiest_worker_s`): ``workers_N_matches_s``, the
    busiest worker's matches, and ``workers_N_fixed_s``, the rest of the wall time
    (medians); ``matches_speedup`` is the median ratio of the rounds' matches alone,
    the speed-up a tournament with no start-up or end would reach on this host;
    ``speedup_bound`` the median over the rounds of T₁ / (R₂ + M₁ / 2) (T₁ the 1-worker
    run, M₁ its matches, R₂ the 2-worker run's rest): the speed-up if two workers
    played exactly half each of what one plays, their start-up and end as measured.
    """
    exe = shutil.which("gss")
    base = [exe] if exe else [sys.executable, "-m", "gsscli"]
    out: dict[str, Any] = {"tournament": str(path), "rounds": max(1, rounds)}

    def unpin() -> None:  # pragma: no cover - runs in the child
        if _ALL_CPUS is not None:
            os.sched_setaffinity(0, _ALL_CPUS)

    runs: dict[int, list[float]] = {n: [] for n in workers}
    played: dict[int, list[float]] = {n: [] for n in workers}
    for _ in range(max(1, rounds)):
        for n in workers:
            with tempfile.TemporaryDirectory(prefix="gss-bench-") as tmp:
                runs[n].append(_wall([*base, "tournament", str(path), "--out",
                                      str(Path(tmp) / "out"), "--workers", str(n)],
                                     f"`gss tournament {path} --workers {n}`",
                                     preexec_fn=unpin))
                busiest = busiest_worker_s(read_results(Path(tmp) / "out" / RESULTS).records
                                           .values())
                if busiest is not None:
                    played[n].append(busiest)
    for n, times in runs.items():
        out[f"workers_{n}_s"] = statistics.median(times)
        out[f"workers_{n}_runs_s"] = times
        if len(played[n]) == len(times):
            out[f"workers_{n}_matches_s"] = statistics.median(played[n])
            out[f"workers_{n}_fixed_s"] = statistics.median(
                t - m for t, m in zip(times, played[n], strict=True))
    if 1 in runs and 2 in runs:
        out["speedup"] = _ratio(runs[1], runs[2])
        if "workers_1_matches_s" in out and "workers_2_matches_s" in out:
            out["matches_speedup"] = _ratio(played[1], played[2])
            # Amdahl: 1 worker's run over 2 workers' rest plus exactly half 1 worker's
            # matches, per round: the most two workers could give with that rest.
            out["speedup_bound"] = statistics.median(
                t1 / (t2 - m2 + m1 / 2)
                for t1, t2, m1, m2 in zip(runs[1], runs[2], played[1], played[2], strict=True))
    return out
