"""``results.jsonl``: one finished match a line, appended durably, read back warily.

A line is a JSON object with ``pairing`` and ``match`` (indices), ``unit`` (seed
index), ``variant`` (a sweep's variant; absent without a sweep), ``seed``,
``swap_ends``, ``teams``, ``strategies``, ``score`` (team A first),
``half_scores``, ``duration_s``, ``stats``, ``events_count`` — all of it
reproducible — and ``timing`` (wall time, worker, finish time), the only part that
depends on the clock. Lines are appended as matches finish; once a tournament is
complete the file is rewritten in (pairing, match) order, so two runs of one config
give the same file whatever the number of workers.

Reading never trusts the file: a line that is not valid JSON (e.g. cut short by a
crash), lacks a field, has a wrong type, or does not belong to the tournament's
plan (another seed, other teams, an index out of range) is reported as
``file:line: reason`` and skipped; so is a second, different record of a match
already read. Nothing unverified is mixed into a summary. A file gsscli cannot
have written (a device or folder, too large, a line too long or deep, binary, or
more than :data:`MAX_SKIPPED` unusable lines) is refused whole: a
:class:`~gsscli.errors.LogFormatError` (:mod:`gsscli.configs.jsonfile`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from gsscli.configs.jsonfile import RESULTS, iter_jsonl
from gsscli.configs.reader import shown
from gsscli.errors import LogFormatError
from gsscli.tournament.plan import MatchSpec, TournamentPlan

__all__ = ["MAX_SKIPPED", "Loaded", "ResultsWriter", "busiest_worker_s", "make_record",
           "read_results", "rewrite_results", "without_timing"]

Key = tuple[int, int]

#: More lines to skip than this and the file is refused whole (each crash cuts one).
MAX_SKIPPED = 100


def make_record(spec: MatchSpec, result: dict[str, Any], timing: dict[str, Any]) -> dict[str, Any]:
    """Build the line for ``spec``: its indices, then the match result, then ``timing``."""
    variant = {} if spec.variant is None else {"variant": spec.variant}  # absent: no sweep
    return {"pairing": spec.pairing, "match": spec.match, "unit": spec.unit, **variant,
            **result, "timing": timing}


def without_timing(record: dict[str, Any]) -> dict[str, Any]:
    """``record`` without its clock-dependent part."""
    return {k: v for k, v in record.items() if k != "timing"}


def busiest_worker_s(records: Iterable[dict[str, Any]]) -> float | None:
    """Return the busiest worker's matches: the largest sum of ``wall_s`` by ``worker``, s.

    Both are in each record's ``timing``; the sum is how long the matches kept a run
    going, and the run's wall time less it the part that no worker count shortens
    (start-up, hand-overs, the summary, exit: ``gss bench``). None if no record has a
    ``wall_s``.
    """
    per_worker: dict[Any, float] = {}
    for rec in records:
        timing = rec.get("timing")
        if isinstance(timing, dict) and isinstance(timing.get("wall_s"), int | float):
            who = timing.get("worker")
            per_worker[who] = per_worker.get(who, 0.0) + float(timing["wall_s"])
    return max(per_worker.values(), default=None)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _problem(rec: Any, plan: TournamentPlan | None) -> str | None:
    """Say why ``rec`` cannot be used, or return None."""
    if not isinstance(rec, dict):
        return "not a JSON object"
    problem = _shape_problem(rec)
    if problem is not None or plan is None:
        return problem
    return _plan_problem(rec, plan)


def _shape_problem(rec: dict[str, Any]) -> str | None:
    """Say which field of ``rec`` is missing or of the wrong type, or return None."""
    for key in ("pairing", "match", "seed"):
        if not _is_int(rec.get(key)) or rec[key] < 0:
            return f"'{key}' is missing or not a non-negative integer"
    teams, score = rec.get("teams"), rec.get("score")
    if not (isinstance(teams, list) and len(teams) == 2 and all(isinstance(t, str) for t in teams)):
        return "'teams' is missing or not two names"
    if not (isinstance(score, list) and len(score) == 2 and all(_is_int(g) and g >= 0
                                                                for g in score)):
        return "'score' is missing or not two goal counts"
    if not isinstance(rec.get("stats"), dict):
        return "'stats' is missing or not an object"
    if not isinstance(rec.get("swap_ends"), bool):
        return "'swap_ends' is missing or not true/false"
    return None


def _plan_problem(rec: dict[str, Any], plan: TournamentPlan) -> str | None:
    """Say why the well-formed ``rec`` is not a match of ``plan``, or return None."""
    if rec["pairing"] >= len(plan.pairings):
        return f"pairing {rec['pairing']} does not exist (the plan has {len(plan.pairings)})"
    p = plan.pairings[rec["pairing"]]
    if rec["match"] >= p.matches:
        return f"match {rec['match']} does not exist (pairing {p.index} has {p.matches})"
    if tuple(rec["teams"]) != p.teams:
        return f"teams {rec['teams']} are not pairing {p.index}'s {list(p.teams)}"
    if rec.get("variant") != p.variant:
        return (f"variant {shown(rec.get('variant'))} is not pairing {p.index}'s "
                f"{shown(p.variant)}")
    spec = plan.spec(p.index, rec["match"])
    if rec["seed"] != spec.seed or rec["swap_ends"] != spec.swap_ends:
        return (f"seed {rec['seed']} / swap_ends {rec['swap_ends']} are not this "
                f"tournament's ({spec.seed} / {spec.swap_ends}): another config or base seed")
    return None


@dataclass
class Loaded:
    """What :func:`read_results` found.

    ``records`` maps (pairing, match) to the first valid record of that match;
    ``problems`` are ``file:line: reason`` messages; ``rejected`` keeps each skipped
    line as (line number, reason, raw text); ``partial_tail`` is set when the file
    does not end with a newline (its last write was cut short).
    """

    records: dict[Key, dict[str, Any]] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    rejected: list[tuple[int, str, str]] = field(default_factory=list)
    partial_tail: bool = False


def read_results(path: str | Path, plan: TournamentPlan | None = None) -> Loaded:
    """Read ``results.jsonl`` robustly (see the module doc); a missing file is empty.

    Raises
    ------
    LogFormatError
        The file is not one gsscli can have written: not a regular file, beyond the
        limits of :data:`gsscli.configs.jsonfile.RESULTS`, a line too long, too
        deep or not text, or more than :data:`MAX_SKIPPED` lines to skip.
    """
    path = Path(path)
    out = Loaded()
    first_line: dict[Key, int] = {}
    for line in iter_jsonl(path, RESULTS, missing_ok=True):
        out.partial_tail = line.last_torn
        rec = line.value
        reason = ("not valid JSON (a truncated or corrupt line)" if line.problem is not None
                  else _problem(rec, plan))
        if reason is None:
            key = (rec["pairing"], rec["match"])
            if key in out.records:
                if without_timing(out.records[key]) == without_timing(rec):
                    continue  # the same match written twice: harmless
                reason = (f"a different record of pairing {key[0]} match {key[1]} "
                          f"than line {first_line[key]}; kept the first")
            else:
                out.records[key], first_line[key] = rec, line.no
                continue
        if len(out.rejected) == MAX_SKIPPED:
            # Crashes cut at most one line each: this is not this tournament's file.
            first_no, first_reason, _ = out.rejected[0]
            raise LogFormatError([f"{path}: more than {MAX_SKIPPED} lines cannot be used; "
                                  "not a results file of this tournament",
                                  f"{path}:{first_no}: (the first) {first_reason}"], path=path)
        out.problems.append(f"{path}:{line.no}: {reason} — skipped")
        out.rejected.append((line.no, reason, line.text))
    return out


def _sync(fh: IO[bytes]) -> None:
    fh.flush()
    os.fsync(fh.fileno())


class ResultsWriter:
    """Appends records to ``results.jsonl``, each flushed and fsynced before returning.

    So a finished match survives a crash of this process the moment it is written.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._fh: IO[bytes] = self.path.open("ab")
        if self._fh.tell() > 0:
            with self.path.open("rb") as check:
                check.seek(-1, os.SEEK_END)
                if check.read(1) != b"\n":
                    # A write cut short: end that line so the next record stands alone
                    # (the stub is then reported as corrupt and skipped).
                    self._fh.write(b"\n")
                    _sync(self._fh)

    def write(self, record: dict[str, Any]) -> None:
        """Append one record as one line, durably."""
        line = json.dumps(record, allow_nan=False, separators=(",", ":")) + "\n"
        self._fh.write(line.encode("utf-8"))
        _sync(self._fh)

    def close(self) -> None:
        """Close the file (every record is on disk already)."""
        self._fh.close()

    def __enter__(self) -> ResultsWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _atomic_write(path: Path, lines: Iterable[str]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("wb") as fh:
        for line in lines:
            fh.write(line.encode("utf-8"))
        _sync(fh)
    os.replace(tmp, path)


def rewrite_results(path: str | Path, loaded: Loaded) -> None:
    """Rewrite ``results.jsonl`` with its valid records in (pairing, match) order.

    Skipped lines are not lost: they are appended to ``rejected.jsonl`` beside it as
    ``{"line", "reason", "text"}`` objects.
    """
    path = Path(path)
    if loaded.rejected:
        with (path.parent / "rejected.jsonl").open("ab") as fh:
            for no, reason, text in loaded.rejected:
                obj = {"file": path.name, "line": no, "reason": reason, "text": text}
                fh.write((json.dumps(obj, allow_nan=False) + "\n").encode("utf-8"))
            _sync(fh)
    _atomic_write(path, (json.dumps(loaded.records[k], allow_nan=False, separators=(",", ":"))
                         + "\n" for k in sorted(loaded.records)))
