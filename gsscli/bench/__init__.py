"""Benchmarks behind `gss bench`.

Decision time (GSS and `mc-priority`), GSS throughput, CLI start-up, matches.

Figures are medians over repeats on the calling process; pin it to one core
(:func:`pin_one_core`) to measure "one core of this machine". Each figure has a
target (:data:`TARGETS`, issue 12) and :func:`verdicts` says PASS or FAIL for each;
comparisons (``gss decide`` against ``import numpy``, this code against an older
revision) are interleaved in one run so that a busy machine slows both alike.

Two modules: :mod:`gsscli.bench.inprocess` times what runs in this process (the
decisions, the scorer, the full match), :mod:`gsscli.bench.processes` what runs in
child processes (``gss decide``'s start-up, an older revision, a tournament).
"""

from __future__ import annotations

import os
import statistics
from typing import Any

from gsscli.bench.inprocess import (
    bench_decisions,
    bench_floor,
    bench_gss,
    bench_match,
    bench_mc_priority,
    kernel_build,
    simulator_build,
)
from gsscli.bench.processes import baseline_commit, bench_baseline, bench_cli, bench_tournament

__all__ = ["TARGETS", "baseline_commit", "bench_baseline", "bench_cli", "bench_decisions",
           "bench_floor", "bench_gss", "bench_match", "bench_mc_priority", "bench_tournament",
           "bounds", "figures", "kernel_build", "pin_one_core", "simulator_build", "verdicts"]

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


def bounds(res: dict[str, Any]) -> dict[str, float]:
    """Return what this run measured as the most each figure could reach here, where it can.

    On the side its target is: a figure judged ``>=`` cannot exceed its bound, one judged
    ``<=`` cannot go below it. The evaluations/s: the scorer's arc tangents alone
    (``floor.max_evals_per_s``); ``gss decide``: numpy, yaml and pydantic with one
    validated model, nothing of gsscli's (``cli.stack_ratio``); the speed-up: two
    workers each playing exactly half of one worker's matches, with the tournament's
    start-up and end as measured (``table1.speedup_bound``).
    """
    out: dict[str, float] = {}
    if "floor" in res:
        out["evals_grid"] = out["evals_100k"] = res["floor"]["max_evals_per_s"]
    if "stack_ratio" in res.get("cli", {}):
        out["decide_vs_numpy"] = res["cli"]["stack_ratio"]
    if "speedup_bound" in res.get("table1", {}):
        out["workers_speedup"] = res["table1"]["speedup_bound"]
    return out


def verdicts(res: dict[str, Any]) -> list[dict[str, Any]]:
    """Every measured figure beside its target, with ``pass`` True or False.

    Where the run measured a bound (:func:`bounds`), the row has it as ``bound``, and
    ``reachable`` says whether the target lies on the bound's reachable side.
    """
    rows = []
    limits = bounds(res)
    for name, value in figures(res).items():
        op, target, unit, what = TARGETS[name]
        row = {"figure": name, "what": what, "value": value, "op": op, "target": target,
               "unit": unit, "pass": _meets(value, op, target)}
        if name in limits:  # a figure at its bound would just meet the target
            row["bound"] = limits[name]
            row["reachable"] = _meets(limits[name], op, target)
        rows.append(row)
    return rows


def _meets(value: float, op: str, target: float) -> bool:
    """Tell whether ``value`` meets ``target`` in the direction ``op`` (``>=`` or ``<=``)."""
    return bool(value >= target if op == ">=" else value <= target)


def pin_one_core() -> int | None:
    """Pin this process to one CPU (Linux); returns the CPU or None if not possible."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    return cpu
