r"""Replay a match's GSS decisions and time them: per-decision figures for before/after pairs.

Usage (pinned to one core; two revisions in turn, each checked out into the same folder,
because the same code run from two folders differed by up to ~10 % on this machine:
docs/performance.md, "Eighteenth session"; ``$R`` is this checkout, whose copy of the
script runs)::

    git worktree add /tmp/ab OLD
    for i in 1 2 3 4 5; do for rev in OLD NEW; do
        git -C /tmp/ab checkout -q --detach $rev
        (cd /tmp/ab && PYTHONPATH=/tmp/ab taskset -c 1 \
            python $R/scripts/decision_replay.py --label $rev)
    done; done

Loads the compiled code once (``warm_up``), plays the shipped match (GSS vs greedy, seed
``--seed``) and records the view of every GSS decision, then times
:func:`gsscli.model.decision.decide` over all of them ``--passes`` times and plays
``--matches`` more full matches. Prints one JSON line: the least and the median pass
(µs a decision), the least match (s), the number of decisions. Not a test: the figures
depend on the machine.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

import gsscli.strategies.gss as gss_strategy
from gsscli.sim.bench import bench_match, warm_up


def main() -> None:
    """Record one match's GSS decisions, time them and a few matches, print JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1, help="the match's seed (default 1)")
    parser.add_argument("--passes", type=int, default=15, help="passes over the decisions")
    parser.add_argument("--matches", type=int, default=3, help="full matches timed")
    parser.add_argument("--label", default="", help="a name for this run, printed back")
    args = parser.parse_args()
    if args.passes < 1 or args.matches < 0:
        parser.error("--passes must be at least 1 and --matches at least 0")
    warm_up()
    decide = gss_strategy.decide
    seen: list[tuple[Any, Any]] = []

    def record(team: Any, view: Any, rng: Any = None) -> Any:
        seen.append((team, view))
        return decide(team, view, rng)

    gss_strategy.decide = record  # type: ignore[assignment]
    try:
        bench_match(None, seed=args.seed)
    finally:
        gss_strategy.decide = decide
    passes = []
    for _ in range(args.passes):
        t0 = time.perf_counter()
        for team, view in seen:
            decide(team, view)
        passes.append(1e6 * (time.perf_counter() - t0) / len(seen))
    walls = [bench_match(None, seed=args.seed)["wall_s"] for _ in range(args.matches)]
    print(json.dumps({"label": args.label, "decisions": len(seen),
                      "decide_min_us": round(min(passes), 1),
                      "decide_median_us": round(statistics.median(passes), 1),
                      "match_min_s": round(min(walls), 4) if walls else None}))


if __name__ == "__main__":
    main()
