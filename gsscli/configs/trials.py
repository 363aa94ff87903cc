"""Kick trial files: where a robot's kicks stopped the ball, one trial a row (CSV).

A trial file is what a team records when it measures its kicks (``gss kicks fit``)::

    kick,x0_m,y0_m,heading_deg,x1_m,y1_m
    forward,0.00,0.00,0,2.31,0.12
    forward,0.00,0.00,90,-0.25,1.98

``kick`` names the kick; (x0_m, y0_m) is the ball before the kick, ``heading_deg``
the robot's heading at the kick (degrees, any frame — it only has to be the frame of
the positions), (x1_m, y1_m) where the ball stopped. Extra columns are ignored, as
are blank lines and lines starting with ``#``. A row that cannot be used (a missing
or non-numeric value, a ball that did not move) is reported with its line number and
left out; a file without a single good row is an error.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from gsscli.errors import ConfigError

__all__ = ["COLUMNS", "TrialSet", "read_trials"]

FloatArray = npt.NDArray[np.float64]

COLUMNS = ("kick", "x0_m", "y0_m", "heading_deg", "x1_m", "y1_m")
_NUMBERS = COLUMNS[1:]
# A stop closer than this to the start has no direction: the kick did not happen.
MIN_DISTANCE_M = 1e-6
# Larger than any field (models.MAX_FIELD_LENGTH_M): a typo, not a kick.
MAX_COORD_M = 1000.0
MAX_BYTES = 64 * 1024 * 1024


@dataclass(frozen=True)
class TrialSet:
    """The good rows of a trial file, as arrays of length n (m, rad).

    ``lines`` is each row's line number in the file; ``problems`` are the rows left
    out, as ``file:line: message`` lines.
    """

    path: str
    kick: tuple[str, ...]
    x0: FloatArray
    y0: FloatArray
    heading: FloatArray
    x1: FloatArray
    y1: FloatArray
    lines: tuple[int, ...]
    problems: tuple[str, ...]

    def names(self) -> list[str]:
        """Return the kicks in the order they first appear."""
        return list(dict.fromkeys(self.kick))

    def select(self, name: str) -> npt.NDArray[np.bool_]:
        """Mask of the rows of kick ``name``."""
        return np.array([k == name for k in self.kick], dtype=bool)


def _row(row: dict[str, str | None]) -> tuple[str, list[float]]:
    """One CSV row as (kick, numbers); ValueError says what is wrong with it."""
    kick = (row.get("kick") or "").strip()
    if not kick:
        raise ValueError("empty kick name")
    if len(kick) > 64:
        raise ValueError("kick name longer than 64 characters")
    values: list[float] = []
    for col in _NUMBERS:
        text = (row.get(col) or "").strip()
        if not text:
            raise ValueError(f"{col}: missing value")
        try:
            v = float(text)
        except ValueError:
            raise ValueError(f"{col}: {text[:40]!r} is not a number") from None
        if not math.isfinite(v):
            raise ValueError(f"{col}: {text[:40]!r} is not a finite number")
        if col != "heading_deg" and abs(v) > MAX_COORD_M:
            raise ValueError(f"{col}: {v:g} m is beyond ±{MAX_COORD_M:g} m")
        values.append(v)
    x0, y0, _, x1, y1 = values
    if math.hypot(x1 - x0, y1 - y0) < MIN_DISTANCE_M:
        raise ValueError("the ball did not move (x1, y1 = x0, y0): no direction to fit")
    return kick, values


def read_trials(path: str | Path) -> TrialSet:
    """Read a trial CSV; bad rows are kept in ``problems`` with their line number.

    Raises
    ------
    ConfigError
        The file cannot be read, lacks a required column, or has no good row.
    """
    p = Path(path)
    try:
        if p.stat().st_size > MAX_BYTES:
            raise ConfigError(f"{p}: larger than {MAX_BYTES // 2**20} MB; not a trial file",
                              path=str(p))
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read ({exc.strerror or exc})", path=str(p)) from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{p}: not UTF-8 text ({exc.reason} at byte {exc.start})",
                          path=str(p)) from None
    lines = [ln for ln in text.splitlines(keepends=True)]
    # Comments and blank lines keep their place so that line numbers stay the file's.
    kept = ["\n" if ln.lstrip().startswith("#") else ln for ln in lines]
    reader = csv.DictReader(kept)
    header = [h.strip() for h in (reader.fieldnames or [])]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ConfigError(f"{p}:{reader.line_num or 1}: missing column(s) {', '.join(missing)}; "
                          f"a trial file needs the header {','.join(COLUMNS)} (extra columns "
                          "are ignored)", path=str(p))
    reader.fieldnames = header
    kicks: list[str] = []
    rows: list[list[float]] = []
    where: list[int] = []
    problems: list[str] = []
    for row in reader:
        try:
            if None in row:  # more fields than the header has names: extra, ignored
                row.pop(None)
            kick, values = _row(row)
        except ValueError as exc:
            problems.append(f"{p}:{reader.line_num}: {exc}")
            continue
        kicks.append(kick)
        rows.append(values)
        where.append(reader.line_num)
    if not rows:
        raise ConfigError([f"{p}: no usable trial row (need {','.join(COLUMNS)})", *problems],
                          path=str(p))
    a = np.array(rows, dtype=np.float64)
    return TrialSet(path=str(p), kick=tuple(kicks), x0=a[:, 0], y0=a[:, 1],
                    heading=np.radians(a[:, 2]), x1=a[:, 3], y1=a[:, 4],
                    lines=tuple(where), problems=tuple(problems))
