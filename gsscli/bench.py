"""Benchmarks behind `gss bench`.

Decision time (GSS and `mc-priority`), GSS throughput, CLI start-up, matches.

Figures are medians over repeats on the calling process; pin it to one core
(:func:`pin_one_core`) to measure "one core of this machine". Each figure has a
target (:data:`TARGETS`, issue 12) and :func:`verdicts` says PASS or FAIL for each;
comparisons (``gss decide`` against ``import numpy``, this code against an older
revision) are interleaved in one run so that a busy machine slows both alike.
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
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from gsscli import api
from gsscli.errors import ConfigError
from gsscli.model.decision import polar_grid
from gsscli.model.scoring import gss

_ALL_CPUS = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
_CHECKOUT = Path(__file__).resolve().parent.parent  # a git checkout's root, run from one

# figure: (comparison, target, unit, what)
TARGETS: dict[str, tuple[str, float, str, str]] = {
    "match_realtime": (">=", 5000.0, "× real time", "full shipped match, one core"),
    "match_speedup": (">=", 4.0, "×", "full match vs the baseline revision, same run"),
    "decision_ms": ("<=", 0.4, "ms", "GSS decision, median over the shipped situations"),
    "mc_priority_ms": ("<=", 0.8, "ms", "mc-priority decision, median over the situations"),
    "evals_grid": (">=", 10e6, "/s", "GSS evaluations on a decision grid"),
    "evals_100k": (">=", 10e6, "/s", "GSS evaluations on 100k points"),
    "decide_vs_numpy": ("<=", 2.0, "×", "`gss decide` start to exit / `import numpy`"),
    "table1_s": ("<=", 3.0, "s", "Table 1: 10 full matches, 2 workers"),
    "workers_speedup": (">=", 1.9, "×", "Table 1 speed-up, 1 → 2 workers"),
}


def figures(res: dict[str, Any]) -> dict[str, float]:
    """Pick the figures that have targets out of a ``gss bench`` result."""
    out: dict[str, float] = {}
    if res.get("decisions"):
        out["decision_ms"] = statistics.median(r["decision_ms"] for r in res["decisions"])
    if "gss" in res:
        out["evals_grid"] = res["gss"]["evals_per_s_grid"]
        out["evals_100k"] = res["gss"]["evals_per_s_100k"]
    if "cli" in res and "ratio" in res["cli"]:
        out["decide_vs_numpy"] = res["cli"]["ratio"]
    if "match" in res:
        out["match_realtime"] = res["match"]["realtime_factor"]
    if "baseline" in res:
        out["match_speedup"] = res["baseline"]["speedup"]
    if res.get("mc_priority"):
        mc = sorted(r["decision_ms"] for r in res["mc_priority"])
        out["mc_priority_ms"] = mc[len(mc) // 2]
    if "table1" in res:
        out["table1_s"] = res["table1"]["workers_2_s"]
        if "workers_1_s" in res["table1"]:
            out["workers_speedup"] = res["table1"]["speedup"]
    return out


def verdicts(res: dict[str, Any]) -> list[dict[str, Any]]:
    """Every measured figure beside its target, with ``pass`` True or False."""
    rows = []
    for name, value in figures(res).items():
        op, target, unit, what = TARGETS[name]
        ok = value >= target if op == ">=" else value <= target
        rows.append({"figure": name, "what": what, "value": value, "op": op,
                     "target": target, "unit": unit, "pass": bool(ok)})
    return rows


def pin_one_core() -> int | None:
    """Pin this process to one CPU (Linux); returns the CPU or None if not possible."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    return cpu


def _median_time(fn: Callable[[], Any], repeats: int, warmup: int = 5) -> float:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def bench_decisions(paths: list[Path], repeats: int = 200) -> list[dict[str, Any]]:
    """Median in-process decision time per situation, at the situation's grid."""
    rows = []
    for p in paths:
        sit = api.load_situation(p)
        if sit.holder is None:
            continue
        t = _median_time(lambda sit=sit: api.decide(sit), repeats)  # type: ignore[misc]
        params = sit.team.params
        rows.append({"situation": sit.name, "grid": [params.grid_radii, params.grid_headings],
                     "decision_ms": t * 1e3})
    return rows


def bench_mc_priority(paths: list[Path], repeats: int = 200) -> list[dict[str, Any]]:
    """Time the built-in `mc-priority` (default parameters) deciding each situation.

    The median in-process decision time per situation, on its team and kick table.
    """
    from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, WorldView

    rows = []
    for p in paths:
        sit = api.load_situation(p)
        if sit.holder is None:
            continue
        strategy = MCPriorityStrategy(sit.team, MCPriorityParams())
        view = WorldView(ball=np.asarray(sit.ball, dtype=float),
                         own=np.asarray(sit.own, dtype=float),
                         opponents=np.asarray(sit.opponents, dtype=float), holder=sit.holder)
        decide = partial(strategy.decide, view, np.random.default_rng(0))
        t = _median_time(decide, repeats)
        rows.append({"situation": sit.name, "candidates": len(strategy.candidates(view)[0]),
                     "decision_ms": t * 1e3})
    return rows


def bench_gss(paths: list[Path], repeats: int = 200) -> dict[str, float]:
    """GSS evaluations per second: on a decision map's points, and on a large batch."""
    sit = api.load_situation(paths[0])
    ctx = sit.team.model
    p = sit.team.params
    _, _, pts = polar_grid(sit.ball, 3.4, p.grid_radii, p.grid_headings)
    grid = pts.reshape(-1, 2)
    t_grid = _median_time(lambda: gss(ctx, grid, sit.own, sit.opponents), repeats)
    rng = np.random.default_rng(0)
    big = rng.uniform([-2.7, -1.8], [2.7, 1.8], (100_000, 2))
    t_big = _median_time(lambda: gss(ctx, big, sit.own, sit.opponents), 10, warmup=1)
    return {"grid_points": float(len(grid)), "evals_per_s_grid": len(grid) / t_grid,
            "evals_per_s_100k": len(big) / t_big}


def kernel_build() -> dict[str, str]:
    """Which build of the compiled decision kernels this process runs (the figures depend on it).

    ``build`` is ``aot`` (the extension module, ``module`` its file name, ``cpu`` the
    level it was built for, read from its name) or ``jit`` (Numba's, for this CPU).
    """
    from gsscli.model.native import kernels

    return _build_of(getattr(kernels(), "__file__", None))


def simulator_build() -> dict[str, str]:
    """Which build of the compiled simulator step this process runs, as :func:`kernel_build`."""
    from gsscli.sim import jit

    return _build_of(getattr(jit.EXTENSION, "__file__", None))


def _build_of(path: str | None) -> dict[str, str]:
    from gsscli.model.native import level_of

    if not path:
        return {"build": "jit", "cpu": "host", "module": ""}
    return {"build": "aot", "cpu": level_of(path) or "generic", "module": Path(path).name}


def bench_floor(paths: list[Path]) -> dict[str, float]:
    """Time the scorer's arc tangents alone: a floor under any evaluation of eqs. 6–16.

    Each ball position needs one atan2 per robot (eq. 8), one per team for the bearing
    (eq. 11) and two per team for the posts (eq. 12): the scorer's own, vectorised
    (``atan2_ns``), timed over 100k random arguments beside the C library's
    (``libm_atan2_ns``), which the scorer called until the seventh round.
    """
    from gsscli.model.native import kernels

    sit = api.load_situation(paths[0])
    per_position = len(sit.own) + len(sit.opponents) + 6
    rng = np.random.default_rng(0)
    y, x, out = rng.normal(size=100_000), rng.normal(size=100_000), np.empty(100_000)
    k = kernels()
    own = _median_time(lambda: k.own_atan2_rows(y, x, out), 20, warmup=2) / len(out) * 1e9
    libm = _median_time(lambda: k.atan2_rows(y, x, out), 20, warmup=2) / len(out) * 1e9
    return {"atan2_ns": own, "libm_atan2_ns": libm, "atan2_per_position": float(per_position),
            "max_evals_per_s": 1e9 / (own * per_position)}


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


def bench_cli(path: Path, repeats: int = 7) -> dict[str, Any]:
    """Wall time of `gss decide PATH` from process start to exit, beside `import numpy`.

    The two are run in turn (decide, numpy, decide, …) after one warm-up of each;
    ``ratio`` is the median of the pairwise ratios.
    """
    exe = shutil.which("gss")
    cmd = [exe, "decide", str(path)] if exe else [sys.executable, "-m", "gsscli", "decide",
                                                   str(path)]
    ref = [sys.executable, "-c", "import numpy"]
    what = f"`gss decide {path}`"
    _wall(cmd, what)
    _wall(ref, "`import numpy`")
    times, base = [], []
    for _ in range(repeats):
        times.append(_wall(cmd, what))
        base.append(_wall(ref, "`import numpy`"))
    return {"command": " ".join(["gss", "decide", str(path)]),
            "median_s": statistics.median(times), "min_s": min(times),
            "numpy_median_s": statistics.median(base),
            "ratio": statistics.median(a / b for a, b in zip(times, base, strict=True))}


def bench_match(rounds: int = 3) -> dict[str, Any]:
    """Measure wall time and real-time factor of the full-length GSS-vs-greedy match.

    The match is the shipped ``configs/match.yaml``, played by :mod:`gsscli.sim.bench`
    after a warm-up (loading the compiled step; its time is reported as ``warm_up_s``),
    ``rounds`` times: the figures are those of the run of median wall time, and
    ``wall_runs_s`` lists every run's (a busy host slows single runs unevenly).
    """
    from gsscli.sim.bench import bench_match as run
    from gsscli.sim.bench import warm_up

    warm = warm_up()
    runs = [run() for _ in range(max(1, rounds))]
    out = sorted(runs, key=lambda r: float(r["wall_s"]))[(len(runs) - 1) // 2]
    out["wall_runs_s"] = [float(r["wall_s"]) for r in runs]
    out["warm_up_s"] = warm
    return out


_MATCH_SNIPPET = (
    "import json, gsscli.sim.bench as b\n"
    "getattr(b, 'warm_up', lambda: 0)()\n"
    "print(json.dumps(b.bench_match()['wall_s']))\n"
)


def _match_wall(root: Path, what: str = "the full match") -> float:
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = _run([sys.executable, "-c", _MATCH_SNIPPET], what, env=env, cwd=root)
    return float(json.loads(out.strip().splitlines()[-1]))


_DECISION_SNIPPET = (
    "import json, pathlib, statistics, gsscli.bench as b\n"
    "paths = sorted(pathlib.Path('configs/situations').glob('*.yaml'))\n"
    "d = b.bench_decisions(paths, 100)\n"
    "g = b.bench_gss(paths, 100)\n"
    "print(json.dumps([statistics.median(r['decision_ms'] for r in d),"
    " g['evals_per_s_grid'], g['evals_per_s_100k']]))\n"
)


def _decision_figures(root: Path, what: str = "the decision figures") -> list[float]:
    env = {**os.environ, "PYTHONPATH": str(root)}
    out = _run([sys.executable, "-c", _DECISION_SNIPPET], what, env=env, cwd=root)
    figures: list[float] = json.loads(out.strip().splitlines()[-1])
    return figures


def _ratio(old: list[float], new: list[float]) -> float:
    return statistics.median(a / b for a, b in zip(old, new, strict=True))


#: What the old side of :func:`bench_baseline` runs (``_MATCH_SNIPPET``, ``_DECISION_SNIPPET``).
_BASELINE_NEEDS = ("gsscli/sim/bench.py", "gsscli/bench.py", "configs/situations")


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
    for needed in _BASELINE_NEEDS:
        if subprocess.run(["git", "-C", str(_CHECKOUT), "cat-file", "-e", f"{commit}:{needed}"],
                          capture_output=True).returncode != 0:
            raise ConfigError(f"--baseline-ref {ref}: that revision has no {needed}, which "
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
    (:func:`busiest_worker_s`): ``workers_N_matches_s``, the busiest worker's matches,
    and ``workers_N_fixed_s``, the rest of the wall time (medians); ``matches_speedup``
    is the median ratio of the rounds' matches alone, the speed-up a tournament with
    no start-up or end would reach on this host.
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
                busiest = busiest_worker_s(Path(tmp) / "out" / "results.jsonl")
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
    return out


def busiest_worker_s(results: Path) -> float | None:
    """Return the matches' own time of the busiest worker of a tournament run, in s.

    Each ``results.jsonl`` record's ``timing`` holds its match's ``wall_s`` and the
    ``worker`` (process id) that played it; the sum of the worker with the most is
    how long the matches kept the run going. The run's wall time less it is the part
    no worker count shortens (start-up, hand-overs, the summary, exit), and the ratio
    of two runs' sums is the speed-up the matches alone would give, their slow-down
    side by side on this host included. None if the file is missing or has no timing.
    """
    try:
        lines = results.read_text(encoding="utf-8").splitlines()
    except OSError:
        return None
    per_worker: dict[Any, float] = {}
    for line in lines:
        timing = json.loads(line).get("timing") or {}
        if "wall_s" in timing:
            who = timing.get("worker")
            per_worker[who] = per_worker.get(who, 0.0) + float(timing["wall_s"])
    return max(per_worker.values()) if per_worker else None
