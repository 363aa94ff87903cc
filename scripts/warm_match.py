"""Warm figures of a match (default: the shipped one, GSS vs greedy), for before/after pairs.

Usage (run old and new in turn, a few times each; pinned to one core)::

    PYTHONPATH=<old tree> taskset -c 0 python scripts/warm_match.py
    PYTHONPATH=$PWD       taskset -c 0 python scripts/warm_match.py
    python scripts/warm_match.py --config configs/match-realistic.yaml --runs 5

Loads the compiled step once (``warm_up``, not counted), plays the match (the
config's seed) ``--runs`` times with :func:`gsscli.sim.bench.bench_match` and prints one JSON line:
the medians of its wall time, microseconds a step besides the decisions, decision
time and real-time factor. ``gss bench --baseline-ref REV`` compares whole processes
instead (start-up and warm-up apart); this is the quieter figure of the match alone.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from gsscli.sim.bench import bench_match, warm_up

FIGURES = ("wall_s", "step_us", "decision_s", "realtime_factor")


def main() -> None:
    """Warm up, play the shipped match ``--runs`` times, print the medians as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="matches timed (default 7)")
    parser.add_argument("--config", type=Path, default=None,
                        help="a match config (default: the shipped match)")
    args = parser.parse_args()
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    if args.config is not None and not args.config.is_file():
        parser.error(f"--config {args.config}: no such file")
    warm_up()
    played = [bench_match(args.config) for _ in range(args.runs)]
    print(json.dumps({k: statistics.median(r[k] for r in played) for k in FIGURES}))


if __name__ == "__main__":
    main()
