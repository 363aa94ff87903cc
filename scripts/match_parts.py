"""Figures of whole matches and of the simulator's compiled calls, for before/after pairs.

Usage (pinned to one core; old and new tree in turn, each run from its own folder)::

    taskset -c 0 python scripts/match_parts.py
    cd OLD && PYTHONPATH=OLD taskset -c 0 python NEW/scripts/match_parts.py
    GSSCLI_NATIVE=jit taskset -c 0 python scripts/match_parts.py --hypot

Prints one JSON line (docs/performance.md, "Fifteenth session"). By default, after a
warm-up, it plays three full GSS vs mc-priority matches (seeds 3–5, Table 1's
pairing) and two GSS vs greedy (seeds 1–2, the shipped match) and gives each group's
wall time, the process's CPU time for all five, and the time spent inside the
simulator's compiled calls (``stepper.quiet_steps``, ``held_steps``, ``step``).
With ``--hypot`` (just in time only: the simulator's hypot called from a compiled
loop) it gives the ns a call of that tree's hypot over 2·10⁶ normal pairs, each call
waiting for the one before (latency) and not (throughput), the best of 5.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np


def _timed(acc: list[float], fn: Callable[..., Any]) -> Callable[..., Any]:
    def call(*args: Any) -> Any:
        t0 = time.perf_counter()
        out = fn(*args)
        acc[0] += time.perf_counter() - t0
        return out

    return call


def matches() -> dict[str, float]:
    """Play the five matches; return their times (s)."""
    import gsscli.sim.bench as bench
    from gsscli.sim import stepper
    from gsscli.sim.config import MatchConfig

    inside = [0.0]
    for name in ("quiet_steps", "held_steps", "step"):  # looked up at call time
        setattr(stepper, name, _timed(inside, getattr(stepper, name)))
    bench.warm_up()
    inside[0] = 0.0
    table1 = MatchConfig(teams=[{"name": "GSS", "strategy": "gss"},
                                {"name": "MC", "strategy": "mc-priority"}], seed=3)
    cpu, t0 = time.process_time(), time.perf_counter()
    for seed in (3, 4, 5):
        bench.bench_match(table1, seed=seed)
    t1 = time.perf_counter()
    for seed in (1, 2):
        bench.bench_match(None, seed=seed)
    t2 = time.perf_counter()
    return {"mc_priority_3_s": t1 - t0, "greedy_2_s": t2 - t1,
            "cpu_s": time.process_time() - cpu, "simulator_calls_s": inside[0]}


def hypot_ns() -> dict[str, float]:
    """Time this tree's compiled hypot from a compiled loop (ns a call)."""
    import numba

    from gsscli.sim import jit

    if jit.EXTENSION is not None:
        sys.exit("--hypot needs GSSCLI_NATIVE=jit (the extension's hypot is not callable "
                 "from a compiled loop)")
    hypot = jit.hypot

    @numba.njit
    def chain(a: np.ndarray, b: np.ndarray) -> float:
        acc = 0.0
        for i in range(len(a)):
            acc += hypot(a[i] + acc * 1e-300, b[i])  # the next call waits for this one
        return acc

    @numba.njit
    def each(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
        for i in range(len(a)):
            out[i] = hypot(a[i], b[i])

    rng = np.random.default_rng(1)
    n = 2_000_000
    a, b, out = rng.normal(0, 1, n), rng.normal(0, 1, n), np.empty(n)
    chain(a, b)
    each(a, b, out)

    def best(fn: Callable[[], object]) -> float:
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        return min(times) / n * 1e9

    return {"hypot_latency_ns": best(lambda: chain(a, b)),
            "hypot_throughput_ns": best(lambda: each(a, b, out))}


if __name__ == "__main__":
    print(json.dumps(hypot_ns() if "--hypot" in sys.argv[1:] else matches()))
