"""The figures `gss bench` measures in this process: decisions, the scorer, the match."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from gsscli import api
from gsscli.model.decision import polar_grid
from gsscli.model.scoring import gss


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


def bench_match(rounds: int = 3) -> dict[str, Any]:
    """Measure wall time and real-time factor of the full-length GSS-vs-greedy match.

    The match is the shipped ``configs/match.yaml``, played by :mod:`gsscli.sim.bench`
    after a warm-up (2 × 1 s of the match: what a match loads on its first steps, little
    where the decision figures before it loaded the kernels; its time is ``warm_up_s``),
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
