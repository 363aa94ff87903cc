"""Warm figures of the shipped match (GSS vs greedy, 2 × 600 s), for before/after pairs.

Usage (run old and new in turn, a few times each; pinned to one core)::

    PYTHONPATH=<old tree> taskset -c 0 python scripts/warm_match.py
    PYTHONPATH=$PWD       taskset -c 0 python scripts/warm_match.py

Loads the compiled step once (``warm_up``, not counted), plays the shipped match
``--runs`` times with :func:`gsscli.sim.bench.bench_match` and prints one JSON line:
the medians of its wall time, microseconds a step besides the decisions, decision
time and real-time factor. ``gss bench --baseline-ref REV`` compares whole processes
instead (start-up and warm-up apart); this is the quieter figure of the match alone.
"""

from __future__ import annotations

import argparse
import json
import statistics

from gsscli.sim.bench import bench_match, warm_up

FIGURES = ("wall_s", "step_us", "decision_s", "realtime_factor")


def main() -> None:
    """Warm up, play the shipped match ``--runs`` times, print the medians as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="matches timed (default 7)")
    runs = parser.parse_args().runs
    if runs < 1:
        parser.error("--runs must be at least 1")
    warm_up()
    played = [bench_match() for _ in range(runs)]
    print(json.dumps({k: statistics.median(r[k] for r in played) for k in FIGURES}))


if __name__ == "__main__":
    main()
