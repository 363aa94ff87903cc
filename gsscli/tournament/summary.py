"""The statistics of a (finished or partial) tournament, as plain JSON-able data.

:func:`summarize` turns the plan and the valid records into the content of
``summary.json``; ``gss report`` renders the same data. Nothing here depends on
the clock, so two runs of one config give the same summary.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from gsscli.tournament.analysis.ratings import bradley_terry, cross_table
from gsscli.tournament.analysis.stats import PairingSummary, summarize_pairing
from gsscli.tournament.expect import Check, check_expect
from gsscli.tournament.plan import PairingPlan, TournamentPlan, bootstrap_rng

__all__ = ["SUMMARY_VERSION", "failures", "summarize"]

SUMMARY_VERSION = 1
Key = tuple[int, int]


def _pairing(plan: TournamentPlan, p: PairingPlan,
             records: Mapping[Key, dict[str, Any]]) -> dict[str, Any]:
    recs = [records[(p.index, m)] for m in range(p.matches) if (p.index, m) in records]
    matches = [{"match": r["match"], "unit": r.get("unit"), "seed": r["seed"],
                "swap_ends": r["swap_ends"], "score": list(r["score"])} for r in recs]
    summary: PairingSummary | None = None
    if recs:
        ga = np.array([r["score"][0] for r in recs])
        gb = np.array([r["score"][1] for r in recs])
        units = [plan.spec(p.index, r["match"]).unit for r in recs] if plan.paired else None
        summary = summarize_pairing(ga, gb, pair_ids=units, rng=bootstrap_rng(plan.seed, *p.teams))
    checks: list[Check] = [] if p.expect is None else \
        check_expect(p.expect, summary, p.index, p.teams)
    return {
        "index": p.index,
        "teams": list(p.teams),
        "strategies": list(p.strategies),
        "matches_planned": p.matches,
        "matches_done": len(recs),
        "complete": len(recs) == p.matches,
        "matches": matches,
        "summary": None if summary is None else summary.to_dict(),
        "expect": None if p.expect is None else p.expect.model_dump(mode="json"),
        "checks": [c.to_dict() for c in checks],
        "passed": None if p.expect is None else all(c.ok for c in checks),
    }


def _ratings(plan: TournamentPlan, records: Mapping[Key, dict[str, Any]]) -> dict[str, Any]:
    results = [(r["teams"][0], r["teams"][1], r["score"][0], r["score"][1])
               for _, r in sorted(records.items())]
    ct = cross_table(plan.teams, results)
    played = (ct.wins + ct.draws + ct.losses).sum() > 0
    # Bradley–Terry wants independent games. In the paired design the two
    # ends-swapped matches of a seed are not independent, so each seed is one game,
    # decided by the goals of both matches together (the cross table stays per match).
    units: dict[tuple[int, int], list[int]] = {}
    for (pairing, match), r in sorted(records.items()):
        unit = plan.spec(pairing, match).unit
        g = units.setdefault((pairing, unit), [0, 0])
        g[0] += int(r["score"][0])
        g[1] += int(r["score"][1])
    games = [(*plan.pairings[p].teams, a, b) for (p, _), (a, b) in sorted(units.items())]
    bt = bradley_terry(plan.teams, cross_table(plan.teams, games).bt_wins) if played else None
    return {"cross_table": ct.to_dict(), "bradley_terry": None if bt is None else bt.to_dict(),
            "bradley_terry_unit": "seed (both ends)" if plan.paired else "match"}


def summarize(plan: TournamentPlan, records: Mapping[Key, dict[str, Any]]) -> dict[str, Any]:
    """Summarise the tournament.

    Per pairing W/D/L, goals, the mean goal difference with t and bootstrap
    intervals, the win rate with its Wilson interval, the paired test, the Elo
    difference, and each expectation's check; for a round robin also the cross table
    and Bradley–Terry ratings (one game per independent unit: a match, or in the
    paired design a seed's two matches together).

    ``records`` are valid records keyed by (pairing, match) (see
    :func:`gsscli.tournament.results.read_results`); missing matches are simply not
    counted, and ``complete`` says whether any is missing.
    """
    pairings = [_pairing(plan, p, records) for p in plan.pairings]
    done = sum(p["matches_done"] for p in pairings)
    checks = [c for p in pairings for c in p["checks"]]
    out: dict[str, Any] = {
        "version": SUMMARY_VERSION,
        "name": plan.name,
        "seed": plan.seed,
        "paired": plan.paired,
        "round_robin": plan.round_robin,
        "teams": list(plan.teams),
        "matches_done": done,
        "matches_total": plan.total,
        "complete": done == plan.total,
        "pairings": pairings,
        "expectations": {
            "given": any(p.expect is not None for p in plan.pairings),
            "passed": all(c["ok"] for c in checks),
            "failures": [c["message"] for c in checks if not c["ok"]],
        },
        "cross_table": None,
        "bradley_terry": None,
    }
    if plan.round_robin:
        out.update(_ratings(plan, records))
    return out


def failures(summary: Mapping[str, Any]) -> list[str]:
    """Return the failed expectations of a summary, one message each."""
    return list(summary["expectations"]["failures"])
