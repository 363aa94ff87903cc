"""Figures of the scorer's callers, for the fourteenth session's before/after pairs.

Usage (pinned to one core; old and new tree in turn, each run from its own folder)::

    taskset -c 1 python scripts/scorer_calls.py
    cd OLD && PYTHONPATH=OLD taskset -c 1 python NEW/scripts/scorer_calls.py
    MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=67108864 \\
        taskset -c 1 python scripts/scorer_calls.py     # malloc's thresholds fixed

Prints one JSON line (docs/performance.md, "Fourteenth session"): a plug-in's
``self.gss`` on 1 and on 50 points (µs, min of 7 × 2000 calls); one decision of
``configs/situations/open_goal.yaml`` with the Monte Carlo filter (ms, min of 7 × 20);
``gss()`` on 100k random points: minor page faults and ms a call (20 calls, after one).
"""

from __future__ import annotations

import dataclasses
import json
import resource
import time
import timeit

import numpy as np

from gsscli import api
from gsscli.model.decision import decide
from gsscli.model.scoring import gss
from gsscli.strategies import WorldView
from gsscli.strategies.greedy import GreedyStrategy


def _best(fn: object, number: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=7)) / number  # type: ignore[arg-type]


def main() -> None:
    """Measure and print the figures."""
    sit = api.load_situation("configs/situations/open_goal.yaml")
    strategy = GreedyStrategy(sit.team, GreedyStrategy.Params())
    view = WorldView(ball=np.asarray(sit.ball, float), own=np.asarray(sit.own, float),
                     opponents=np.asarray(sit.opponents, float), holder=sit.holder)
    fifty = np.random.default_rng(0).uniform(-2, 2, (50, 2))
    mc_team = dataclasses.replace(
        sit.team, params=sit.team.params.model_copy(update={"filter": "montecarlo"}))
    holding = api._possession(sit)
    big = np.random.default_rng(0).uniform([-2.7, -1.8], [2.7, 1.8], (100_000, 2))
    gss(sit.team.model, big, sit.own, sit.opponents)
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    t0 = time.perf_counter()
    for _ in range(20):
        gss(sit.team.model, big, sit.own, sit.opponents)
    big_ms = (time.perf_counter() - t0) / 20 * 1e3
    faults = (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults) / 20
    print(json.dumps({
        "self_gss_1_us": round(_best(lambda: strategy.gss((1.0, 0.0), view), 2000) * 1e6, 2),
        "self_gss_50_us": round(_best(lambda: strategy.gss(fifty, view), 2000) * 1e6, 2),
        "mc_filter_decision_ms": round(_best(
            lambda: decide(mc_team, holding, np.random.default_rng(5)), 20) * 1e3, 2),
        "gss_100k_faults": faults, "gss_100k_ms": round(big_ms, 2)}))


if __name__ == "__main__":
    main()
