"""Where a kicked ball ends: goal crossings and the referee's rep() (eqs. 17–18).

Functions over arrays of segments b0 → p, each one compiled loop
(:mod:`gsscli.model.native.rules_kernel`). The replacement spots
follow ``spec/rules.md`` ("Ball out"); the decision map uses them with the own team
as last toucher, the simulator's referee with whichever team touched the ball last.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gsscli.model.geometry import FloatArray, Geometry
from gsscli.model.native import kernels

# Outcome codes of a ball path.
IN_PLAY = 0
GOAL_FOR = 1  # crossed the goal line at +x between the posts
GOAL_AGAINST = -1  # crossed the goal line at −x between the posts
OUT = 2  # crossed a side line or an end line outside the posts

# Which line an out ball crossed.
LINE_NONE = 0
LINE_SIDE = 1
LINE_END_PLUS = 2  # end line at x = +L/2
LINE_END_MINUS = 3  # end line at x = −L/2


@dataclass(frozen=True)
class PathOutcome:
    """Result of rolling the ball along segments b0 → p.

    Attributes
    ----------
    code : (N,) int — IN_PLAY, GOAL_FOR, GOAL_AGAINST or OUT.
    line : (N,) int — the line crossed first (LINE_*), LINE_NONE when in play.
    crossing : (N, 2) — the point where the first line was crossed (p when in play).
    final : (N, 2) — where play continues: p in play, rep(p) when out, p for goals.
    """

    code: NDArray[np.int8]
    line: NDArray[np.int8]
    crossing: FloatArray
    final: FloatArray


def field_vector(geo: Geometry) -> FloatArray:
    """Return the rules kernels' field vector (``layout.G_*``) of ``geo`` (read-only)."""
    return geo.kernel_vector


def _starts(b0: FloatArray) -> FloatArray:
    return np.asarray(b0, dtype=np.float64).reshape(-1, 2)


def first_crossing(
    geo: Geometry, b0: FloatArray, p: FloatArray
) -> tuple[NDArray[np.int8], FloatArray]:
    """First field line crossed by each segment ``b0 → p``.

    Parameters
    ----------
    b0 : (2,) or (N, 2) start points (m); p : (N, 2) end points (m).

    Returns
    -------
    line : (N,) LINE_* code of the first line crossed (LINE_NONE if p is in the field)
    crossing : (N, 2) crossing point (p where no line is crossed)

    The lines in the order side +y, side −y, end +x, end −x, the first on a tie
    (:func:`gsscli.model.native.rules_kernel.crossing_rows`).
    """
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    line = np.empty(len(p), dtype=np.int8)
    crossing = np.empty((len(p), 2))
    kernels().crossing_rows(_starts(b0), p, field_vector(geo), line, crossing)
    return line, crossing


def replacement(
    geo: Geometry,
    line: NDArray[np.int8],
    crossing: FloatArray,
    toucher_attacks_plus: NDArray[np.bool_] | bool,
) -> FloatArray:
    """Referee's replacement spot for balls that crossed ``line`` at ``crossing``.

    ``toucher_attacks_plus``: the last team to touch the ball attacks +x. The rules
    (``spec/rules.md``): side line → throw-in line of that side, ``out_shift`` towards
    the toucher's own goal, clipped to the end margins; end line of the goal the
    toucher attacks → halfway point of the throw-in line on that side; end line of
    the toucher's own goal → corner point of the throw-in line on that side.
    Rows with LINE_NONE are returned unchanged.
    """
    line = np.asarray(line, dtype=np.int8).reshape(-1)
    crossing = np.asarray(crossing, dtype=np.float64).reshape(-1, 2)
    att = np.ascontiguousarray(np.broadcast_to(np.asarray(toucher_attacks_plus, dtype=bool),
                                               line.shape))
    out = np.empty((len(line), 2))
    kernels().replacement_rows(line, crossing, att, field_vector(geo), out)
    return out


def ball_path(geo: Geometry, b0: FloatArray, p: FloatArray) -> PathOutcome:
    """Classify the free roll ``b0 → p`` for the own team (attacking +x, last toucher).

    Implements the goal test and rep() of ``spec/gss.md`` ("Where a kicked ball
    ends"): a segment that first crosses the attacked goal line between the posts
    scores (value 1), the own goal line between the posts concedes (−1); otherwise
    an out target is replaced by rep(p) with the own team as last toucher
    (:func:`gsscli.model.native.rules_kernel.path_rows`).
    """
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    n = len(p)
    code, line = np.empty(n, dtype=np.int8), np.empty(n, dtype=np.int8)
    crossing, final = np.empty((n, 2)), np.empty((n, 2))
    kernels().path_rows(_starts(b0), p, field_vector(geo), code, line, crossing, final)
    return PathOutcome(code=code, line=line, crossing=crossing, final=final)
