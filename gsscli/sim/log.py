"""The match event log: JSON Lines, one object per line, enough to replay a match.

Schema (version 1)
------------------
All positions are in the **world frame** (origin at the centre spot, goals at
x = ±L/2; team A attacks +x in the first half unless ``swap_ends``), metres,
rounded to 1 mm; angles in radians (3 decimals); ``t`` is the match clock in
seconds (it runs on across halves). Robot indices are global: 0–3 team A (0 its
goalkeeper), 4–7 team B (4 its goalkeeper). ``team`` is a team *name*;
``team_index`` 0 (A) or 1 (B).

Line 1, ``{"type": "header", ...}``: ``version``, ``teams`` ([{name, strategy,
colour}] ×2), ``field`` (the FieldConfig as a mapping, ``*_m`` keys),
``robot_radius_m`` ([8]), ``ball_radius_m``, ``post_radius_m``, ``dt_s``,
``half_length_s``, ``halves``, ``seed`` (or null), ``swap_ends``,
``frame_interval_s`` and ``kicks`` ({team name: [kick names]}).

Then, in time order, records with ``t`` and ``type``:

- ``frame`` — every ``frame_interval_s`` of sim time (0: none): ``ball`` [x, y],
  ``robots`` [[x, y, θ] ×8], ``holder`` (robot index or null), ``off`` (indices of
  removed robots, omitted when none).
- ``half`` — a half starts: ``half`` (0-based), ``attacks_plus`` (name of the team
  attacking +x).
- ``kickoff`` — ``team`` kicks off; ``reason`` "half" or "goal".
- ``take`` — ``robot`` of ``team`` takes the ball; ``pass_from`` (robot index) when
  a team-mate's kick reached it untouched by an opponent, ``self_pass`` true when
  its own kick did.
- ``kick`` — ``robot``, ``kick`` (name), ``ball`` (where the kick starts),
  ``target`` (the strategy's intended stop, world frame, or null), ``r`` and
  ``angle`` (the drawn distance, m, and world direction, rad), ``end`` (where a
  free roll would stop), ``on_target`` (that free roll would enter the attacked
  goal), ``decision`` (the strategy's ``Action.info`` when decisions are recorded).
- ``goal`` — for ``team``; ``robot`` the last toucher; ``own_goal``; ``crossing``
  [x, y]; ``score`` [A, B] after it.
- ``out`` — against ``team`` (the last toucher's); ``line`` "side" or "end";
  ``crossing`` and ``replaced`` [x, y].
- ``hold`` — the referee took the ball from ``robot`` after ``held_s`` seconds.
- ``penalty`` — ``robot`` removed; ``reason`` "illegal_defender"; ``until`` (s).
- ``return`` — a removed ``robot`` is back.
- ``end`` — ``score`` [A, B].

Event records (all but ``frame``) also carry ``ball`` and ``robots`` as in frames.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any, Protocol

from gsscli.configs.jsonfile import MATCH_LOG, iter_jsonl
from gsscli.configs.reader import short_repr
from gsscli.errors import LogFormatError

SCHEMA_VERSION = 1


class EventSink(Protocol):
    """Where the match loop sends records (dicts of plain JSON data)."""

    def emit(self, record: dict[str, Any]) -> None:
        """Take one record."""


class MemoryLog:
    """Keeps the records in a list (tests, in-process analysis)."""

    def __init__(self) -> None:
        self.records: list[dict[str, Any]] = []

    def emit(self, record: dict[str, Any]) -> None:
        """Keep ``record``."""
        self.records.append(record)

    def lines(self) -> list[str]:
        """Return the records as they would be written, one JSON string each."""
        return [dumps(r) for r in self.records]


class JsonlWriter:
    """Writes each record as one line to a text stream or a file path."""

    def __init__(self, target: str | Path | IO[str]) -> None:
        if isinstance(target, str | Path):
            self._fh: IO[str] = Path(target).open("w", encoding="utf-8")
            self._owned = True
        else:
            self._fh, self._owned = target, False

    def emit(self, record: dict[str, Any]) -> None:
        """Write ``record`` as one line."""
        self._fh.write(dumps(record))
        self._fh.write("\n")

    def close(self) -> None:
        """Close the file this writer opened, or flush a stream it was given."""
        if self._owned:
            self._fh.close()
        else:
            self._fh.flush()

    def __enter__(self) -> JsonlWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def dumps(record: dict[str, Any]) -> str:
    """Compact, key-order-preserving JSON (the log is compared byte for byte)."""
    return json.dumps(record, separators=(",", ":"), allow_nan=False)


def iter_log(path: str | Path) -> Iterator[dict[str, Any]]:
    """Yield the records of a log file, header first, each checked to be an object.

    Read within :data:`gsscli.configs.jsonfile.MATCH_LOG`'s limits (64 MB, a line up
    to 1 MB, 64 levels of nesting): a log of ten full matches with decisions fits.

    Raises
    ------
    LogFormatError
        ``file[:line]: message`` for a missing, unreadable or non-regular file, one
        beyond the limits, and a line that is not a JSON object (a torn last line too).
    """
    for line in iter_jsonl(path, MATCH_LOG):
        if line.problem is not None:
            cut = " — cut short?" if line.last_torn else ""
            raise LogFormatError(f"{path}:{line.no}: not a JSON line ({line.problem}){cut}",
                                 path=str(path))
        if not isinstance(line.value, dict):
            raise LogFormatError(f"{path}:{line.no}: not a log record (a JSON "
                                 f"{type(line.value).__name__}, not an object)", path=str(path))
        yield line.value


def header_problem(header: dict[str, Any]) -> str | None:
    """Why ``header`` is not a version-:data:`SCHEMA_VERSION` log header, or None.

    Checks what readers rely on: ``type``, ``version``, two ``teams`` with a name and
    a strategy, and ``robot_radius_m`` (one number a robot).
    """
    if header.get("type") != "header":
        return "not a match log (the first line is not a header)"
    if header.get("version") != SCHEMA_VERSION:
        return (f"log schema version {short_repr.repr(header.get('version'))} is not supported "
                f"(this gsscli reads version {SCHEMA_VERSION})")
    teams = header.get("teams")
    if not (isinstance(teams, list) and len(teams) == 2 and all(
            isinstance(t, dict) and isinstance(t.get("name"), str)
            and isinstance(t.get("strategy"), str)
            and isinstance(t.get("colour"), str | None) for t in teams)):
        return "header: 'teams' must be two objects with a 'name' and a 'strategy'"
    radii = header.get("robot_radius_m")
    if not (isinstance(radii, list) and 0 < len(radii) <= 64 and all(
            isinstance(r, int | float) and not isinstance(r, bool) for r in radii)):
        return "header: 'robot_radius_m' must be a list of numbers, one a robot"
    for key in ("kicks", "field"):
        if key in header and not isinstance(header[key], dict):
            return f"header: '{key}' must be an object"
    return None


def read_log(path: str | Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Return the header and the other records of a log file.

    Raises
    ------
    LogFormatError
        If the file is not a gsscli match log (see :func:`iter_log`; no header
        first, or a header of another shape).
    """
    records = list(iter_log(path))
    if not records:
        raise LogFormatError(f"{path}: not a match log (the file is empty)", path=str(path))
    if (problem := header_problem(records[0])) is not None:
        raise LogFormatError(f"{path}:1: {problem}", path=str(path))
    return records[0], records[1:]
