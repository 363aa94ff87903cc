"""Where a kicked ball ends (goal crossings and rep(), eqs. 17–18), as compiled kernels.

For each segment b0 → p: the first field line it crosses, the referee's replacement
spot when it went out, and the outcome code — the arithmetic of the numpy functions
these replaced, step for step (``spec/rules.md``, "Ball out"). The outcome and line
codes are those of :mod:`gsscli.model.rules`.

Compiled by :mod:`gsscli.model.native`; only that package imports this module.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.layout import (
    G_HALF_GOAL,
    G_HALF_LENGTH,
    G_HALF_WIDTH,
    G_OUT_SHIFT,
    G_THROW_IN_X,
    G_THROW_IN_Y,
)
from gsscli.model.native.scalar import _jit

# Outcome and line codes, as gsscli.model.rules.
IN_PLAY, GOAL_FOR, GOAL_AGAINST, OUT = 0, 1, -1, 2
LINE_NONE, LINE_SIDE, LINE_END_PLUS, LINE_END_MINUS = 0, 1, 2, 3

EXPORTS = {
    "crossing_rows": "void(f8[:, :], f8[:, :], f8[:], i1[:], f8[:, :])",
    "replacement_rows": "void(i1[:], f8[:, :], b1[:], f8[:], f8[:, :])",
    "path_rows": "void(f8[:, :], f8[:, :], f8[:], i1[:], i1[:], f8[:, :], f8[:, :])",
}


@_jit
def _clip01(t: float) -> float:
    """``np.clip(t, 0, 1)``: NaN stays NaN."""
    lo = t if (t >= 0.0 or t != t) else 0.0
    return lo if (lo <= 1.0 or lo != lo) else 1.0


@_jit
def _line_t(p: float, b: float, d: float, limit: float) -> float:
    """Where along the segment (t in [0, 1]) a line at ``limit`` is met; ∞ if p is not beyond it."""
    beyond = p > limit if limit > 0 else p < limit
    if not beyond:
        return math.inf
    t = _clip01((limit - b) / d)
    return 0.0 if t != t else t


@_jit
def _first_crossing(bx: float, by: float, px: float, py: float,
                    g: FloatArray) -> tuple[int, float, float]:
    """Return the first line crossed by b → p (LINE_*, LINE_NONE if p is inside), and where.

    The lines in the order side +y, side −y, end +x, end −x; the first wins a tie.
    """
    dx, dy = px - bx, py - by
    hl, hw = g[G_HALF_LENGTH], g[G_HALF_WIDTH]
    t = _line_t(py, by, dy, hw)
    which = 0
    for row in range(1, 4):
        if row == 1:
            tr = _line_t(py, by, dy, -hw)
        elif row == 2:
            tr = _line_t(px, bx, dx, hl)
        else:
            tr = _line_t(px, bx, dx, -hl)
        if tr < t:
            which = row
        t = t if (t <= tr or t != t) else tr
    out = math.isfinite(t)
    tt = t if out else 1.0
    line = LINE_NONE
    if out:
        line = LINE_SIDE if which < 2 else (LINE_END_PLUS if which == 2 else LINE_END_MINUS)
    return line, bx + tt * dx, by + tt * dy


@_jit
def _replacement(line: int, cx: float, cy: float, attacks_plus: bool,
                 g: FloatArray) -> tuple[float, float]:
    """Return the referee's spot for a ball that crossed ``line`` at (cx, cy) (spec/rules.md).

    The last toucher attacks +x when ``attacks_plus``: a side line gives the throw-in
    line of that side, ``out_shift`` towards the toucher's own goal (clipped to the end
    margins); the end line it attacks, the halfway point of the throw-in line; its own
    end line, the corner point. LINE_NONE returns (cx, cy).
    """
    if line == LINE_NONE:
        return cx, cy
    xt = g[G_THROW_IN_X]
    x = cx
    if line == LINE_SIDE:
        own_dir = -1.0 if attacks_plus else 1.0
        x = cx + own_dir * g[G_OUT_SHIFT]
        x = x if (x >= -xt or x != x) else -xt
        x = x if (x <= xt or x != x) else xt
    elif line == LINE_END_PLUS:
        x = 0.0 if attacks_plus else xt
    elif line == LINE_END_MINUS:
        x = -xt if attacks_plus else 0.0
    return x, g[G_THROW_IN_Y] if cy >= 0 else -g[G_THROW_IN_Y]


def crossing_rows(b0: FloatArray, p: FloatArray, g: FloatArray, line: np.ndarray,
                  crossing: FloatArray) -> None:
    """First line crossed by each segment b0 → p (``b0`` (1, 2) or (N, 2), ``p`` (N, 2))."""
    one = b0.shape[0] == 1
    for i in range(p.shape[0]):
        j = 0 if one else i
        line[i], crossing[i, 0], crossing[i, 1] = _first_crossing(
            b0[j, 0], b0[j, 1], p[i, 0], p[i, 1], g)


def replacement_rows(line: np.ndarray, crossing: FloatArray, attacks_plus: np.ndarray,
                     g: FloatArray, out: FloatArray) -> None:
    """Write the replacement spots of balls that crossed ``line`` at ``crossing`` (N,)."""
    for i in range(line.shape[0]):
        out[i, 0], out[i, 1] = _replacement(line[i], crossing[i, 0], crossing[i, 1],
                                            attacks_plus[i], g)


@_jit
def _path(bx: float, by: float, px: float, py: float,
          g: FloatArray) -> tuple[int, int, float, float, float, float]:
    """Classify one free roll b0 → p for the own team (attacking +x, last toucher).

    Returns (code, line, crossing x, crossing y, final x, final y): a roll that ends
    inside the (convex) field never left it (in play, crossing and final p).
    Otherwise the first line crossed decides: the attacked goal line between the
    posts scores, the own one concedes (final p), any other crossing is out and play
    goes on at rep(p).
    """
    if abs(px) <= g[G_HALF_LENGTH] and abs(py) <= g[G_HALF_WIDTH]:
        return IN_PLAY, LINE_NONE, px, py, px, py
    ln, cx, cy = _first_crossing(bx, by, px, py, g)
    between_posts = abs(cy) < g[G_HALF_GOAL]
    if ln == LINE_END_PLUS and between_posts:
        return GOAL_FOR, ln, cx, cy, px, py
    if ln == LINE_END_MINUS and between_posts:
        return GOAL_AGAINST, ln, cx, cy, px, py
    if ln != LINE_NONE:
        fx, fy = _replacement(ln, cx, cy, True, g)
        return OUT, ln, cx, cy, fx, fy
    return IN_PLAY, ln, cx, cy, px, py


def path_rows(b0: FloatArray, p: FloatArray, g: FloatArray, code: np.ndarray, line: np.ndarray,
              crossing: FloatArray, final: FloatArray) -> None:
    """Classify the free rolls b0 → p for the own team (:func:`_path`, row by row)."""
    one = b0.shape[0] == 1
    for i in range(p.shape[0]):
        j = 0 if one else i
        code[i], line[i], crossing[i, 0], crossing[i, 1], final[i, 0], final[i, 1] = _path(
            b0[j, 0], b0[j, 1], p[i, 0], p[i, 1], g)
