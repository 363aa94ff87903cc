"""Where a pairing's sequential test (SPRT) stops, from its records in seed order.

A pairing with an ``sprt:`` block (:class:`~gsscli.tournament.config.Sprt`) is
decided by :func:`~gsscli.tournament.analysis.sprt.sprt_walk` over its seeds *in
seed order*: seed 0, 1, 2, ... each counted once all its matches (both ends in the
paired design) are in; the walk stops at the first gap. The test stops at the
first seed, no earlier than the ``min_seeds``-th, at which the log-likelihood ratio
crosses a bound: that seed and every seed before it are *counted*; any seed after
it is not, even if its matches were played (workers may have started them before
the stop was known; their records stay in ``results.jsonl`` but enter no
statistic). So what counts, and the decision, depend only on the seeds' results,
never on the number of workers or the order matches finish in.

:class:`SprtGate` is the same rule kept up to date one record at a time — the
runner asks it whether to schedule more of a pairing; :func:`sprt_state` is the
rule over a finished set of records (the summary).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from gsscli.tournament.analysis.sprt import SprtState, llr, sprt_bounds, sprt_decision, sprt_walk
from gsscli.tournament.plan import PairingPlan, TournamentPlan

__all__ = ["SprtGate", "counted", "sprt_state", "unit_class"]

Key = tuple[int, int]


def _score(rec: Mapping[str, Any]) -> int:
    """Twice the match score of team A: 2 a win, 1 a draw, 0 a loss."""
    a, b = rec["score"]
    return 2 if a > b else 1 if a == b else 0


def _per_unit(plan: TournamentPlan) -> int:
    return 2 if plan.paired else 1


def unit_class(plan: TournamentPlan, recs: list[Mapping[str, Any]]) -> int:
    """Return the class of a whole unit.

    Its pentanomial index (0 LL … 4 WW) in the paired design — the sum of the two ends' doubled
    scores — else the trinomial one (0 L, 1 D, 2 W).
    """
    return sum(_score(r) for r in recs)


def _units(plan: TournamentPlan, p: PairingPlan) -> int:
    return -(-p.matches // _per_unit(plan))


def sprt_state(plan: TournamentPlan, p: PairingPlan,
               records: Mapping[Key, Mapping[str, Any]]) -> SprtState | None:
    """Return the test of pairing ``p`` over the whole seeds of ``records``.

    In seed order, up to the first missing one (None if ``p`` has no ``sprt:``).
    """
    if p.sprt is None:
        return None
    k = _per_unit(plan)

    def classes() -> Any:
        for u in range(_units(plan, p)):
            recs = [records.get((p.index, m)) for m in range(u * k, min((u + 1) * k, p.matches))]
            if any(r is None for r in recs):
                return
            yield unit_class(plan, recs)  # type: ignore[arg-type]

    s = p.sprt
    return sprt_walk(classes(), 2 * k + 1, s.elo0, s.elo1, s.alpha, s.beta, s.min_seeds)


def counted(plan: TournamentPlan, p: PairingPlan, state: SprtState | None) -> int:
    """How many of ``p``'s matches count: all, or those up to the seed the test stopped at."""
    if state is None or state.stopped_at is None:
        return p.matches
    return min(p.matches, (state.stopped_at + 1) * _per_unit(plan))


class SprtGate:
    """The test of every pairing with an ``sprt:``, updated record by record.

    :meth:`add` takes each record as it is written; :meth:`stopped` says whether the
    pairing's test has stopped (then nothing more of it needs playing). Equivalent to
    :func:`sprt_state` over the same records, whatever the order they came in.
    """

    def __init__(self, plan: TournamentPlan,
                 records: Mapping[Key, Mapping[str, Any]] | None = None) -> None:
        self.plan = plan
        self._k = _per_unit(plan)
        self._seen: dict[Key, int] = {}
        self._next: dict[int, int] = {}
        self._counts: dict[int, list[int]] = {}
        self._stopped: dict[int, int] = {}
        for p in plan.pairings:
            if p.sprt is not None:
                sprt_bounds(p.sprt.alpha, p.sprt.beta)
                self._next[p.index] = 0
                self._counts[p.index] = [0] * (2 * self._k + 1)
        for rec in (records or {}).values():
            self.add(rec)

    def stopped(self, pairing: int) -> bool:
        """Tell whether the pairing's test has stopped (schedule no more of it)."""
        return pairing in self._stopped

    def stopped_at(self, pairing: int) -> int | None:
        """Return the seed (unit) at which the pairing's test stopped, else None."""
        return self._stopped.get(pairing)

    def add(self, rec: Mapping[str, Any]) -> None:
        """Take a played match into its pairing's test (in seed order, as seeds complete)."""
        i = int(rec["pairing"])
        if i not in self._next or i in self._stopped:
            return
        self._seen[(i, int(rec["match"]))] = _score(rec)
        p = self.plan.pairings[i]
        assert p.sprt is not None
        while i not in self._stopped and self._next[i] < _units(self.plan, p):
            u = self._next[i]
            ms = range(u * self._k, min((u + 1) * self._k, p.matches))
            if any((i, m) not in self._seen for m in ms):
                break
            counts = self._counts[i]
            counts[sum(self._seen.pop((i, m)) for m in ms)] += 1
            self._next[i] = u + 1
            if u + 1 >= p.sprt.min_seeds:
                lower, upper = sprt_bounds(p.sprt.alpha, p.sprt.beta)
                value = llr(counts, p.sprt.elo0, p.sprt.elo1)
                if sprt_decision(value, lower, upper) != "continue":
                    self._stopped[i] = u
