"""Benchmarks behind `gss bench`.

Decision time (GSS and `mc-priority`), GSS throughput, CLI start-up, matches.

Figures are medians over repeats on the calling process; pin it to one core
(:func:`pin_one_core`) to measure "one core of this machine".
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from gsscli import api
from gsscli.model.decision import polar_grid
from gsscli.model.scoring import gss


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


def bench_cli(path: Path, repeats: int = 7) -> dict[str, Any]:
    """Wall time of `gss decide PATH` from process start to exit (median)."""
    exe = shutil.which("gss")
    cmd = [exe, "decide", str(path)] if exe else [sys.executable, "-m", "gsscli", "decide",
                                                   str(path)]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return {"command": " ".join(["gss", "decide", str(path)]),
            "median_s": statistics.median(times), "min_s": min(times)}


def bench_match() -> dict[str, Any]:
    """Measure wall time and real-time factor of one full-length GSS-vs-greedy match.

    The match is the shipped ``configs/match.yaml``, played by :mod:`gsscli.sim.bench`.
    """
    from gsscli.sim.bench import bench_match as run

    return run()
