"""The compiled rules kernels against the numpy functions they replaced (issue 12).

The references below are :mod:`gsscli.model.rules` as it stood before the kernels
(revision aefda91), kept here only; the kernels must give the very same bits over
random segments, from one start or many, ending on lines, on the start, in goals.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from gsscli.model import rules
from gsscli.model.geometry import FloatArray, Geometry
from gsscli.model.rules import (
    GOAL_AGAINST,
    GOAL_FOR,
    IN_PLAY,
    LINE_END_MINUS,
    LINE_END_PLUS,
    LINE_NONE,
    LINE_SIDE,
    OUT,
    PathOutcome,
)

GEO = Geometry(2.7, 1.8, 0.4, 1.6, 1.7, 1.0, 0.3, 0.3, 0.3)


def ref_first_crossing(
    geo: Geometry, b0: FloatArray, p: FloatArray
) -> tuple[NDArray[np.int8], FloatArray]:
    b0 = np.broadcast_to(np.asarray(b0, dtype=np.float64), p.shape)
    d = p - b0
    n = len(p)
    hl, hw = geo.half_length, geo.half_width
    # Parameter t in [0, 1] along the segment where each line is met, ∞ if it is not:
    # rows in the order side +y, side −y, end +x, end −x (the first wins a tie).
    t_all = np.full((4, n), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for row, (axis, limit) in enumerate(((1, hw), (1, -hw), (0, hl), (0, -hl))):
            beyond = p[:, axis] > limit if limit > 0 else p[:, axis] < limit
            if beyond.any():
                t = np.clip((limit - b0[:, axis]) / d[:, axis], 0.0, 1.0)
                np.copyto(t_all[row], t, where=beyond)
    t_all[np.isnan(t_all)] = 0.0
    t = np.array(t_all[0])  # the least t, as np.argmin: the first row on a tie
    which = np.zeros(n, dtype=np.intp)
    for row in range(1, 4):
        which[t_all[row] < t] = row
        np.minimum(t, t_all[row], out=t)
    out = np.isfinite(t)
    tt = np.where(out, t, 1.0)
    crossing = np.empty((n, 2))
    np.add(b0[:, 0], tt * d[:, 0], out=crossing[:, 0])
    np.add(b0[:, 1], tt * d[:, 1], out=crossing[:, 1])
    line_of = np.array([LINE_SIDE, LINE_SIDE, LINE_END_PLUS, LINE_END_MINUS], dtype=np.int8)
    line = np.where(out, line_of[which], LINE_NONE).astype(np.int8)
    return line, crossing


def ref_replacement(
    geo: Geometry,
    line: NDArray[np.int8],
    crossing: FloatArray,
    toucher_attacks_plus: NDArray[np.bool_] | bool,
) -> FloatArray:
    att = np.broadcast_to(np.asarray(toucher_attacks_plus, dtype=bool), line.shape)
    own_dir = np.where(att, -1.0, 1.0)  # direction of the toucher's own goal along x
    xt = geo.throw_in_x
    out = np.array(crossing, dtype=np.float64)
    side = line == LINE_SIDE
    if side.any():
        out[side, 0] = np.clip(crossing[side, 0] + own_dir[side] * geo.out_shift, -xt, xt)
    # End line at +x: attacked by the toucher if att, else it is its own end line.
    end = line == LINE_END_PLUS
    if end.any():
        out[end, 0] = np.where(att[end], 0.0, xt)
    end = line == LINE_END_MINUS
    if end.any():
        out[end, 0] = np.where(att[end], -xt, 0.0)
    crossed = line != LINE_NONE
    out[crossed, 1] = np.where(crossing[crossed, 1] >= 0, geo.throw_in_y, -geo.throw_in_y)
    return out


def ref_ball_path(geo: Geometry, b0: FloatArray, p: FloatArray) -> PathOutcome:
    p = np.asarray(p, dtype=np.float64).reshape(-1, 2)
    b0 = np.asarray(b0, dtype=np.float64)
    n = len(p)
    code = np.full(n, IN_PLAY, dtype=np.int8)
    line = np.full(n, LINE_NONE, dtype=np.int8)
    crossing = p.copy()
    final = p.copy()
    # The field is convex: a roll that ends inside it never left it, so only the
    # targets outside the lines need the crossing geometry.
    leaving = ~geo.in_field(p)
    if not np.any(leaving):
        return PathOutcome(code=code, line=line, crossing=crossing, final=final)
    starts = b0[leaving] if b0.ndim == 2 else b0
    ln, cr = ref_first_crossing(geo, starts, p[leaving])
    between_posts = np.abs(cr[:, 1]) < geo.half_goal
    goal_for = (ln == LINE_END_PLUS) & between_posts
    goal_against = (ln == LINE_END_MINUS) & between_posts
    out = (ln != LINE_NONE) & ~goal_for & ~goal_against
    sub = np.full(len(ln), IN_PLAY, dtype=np.int8)
    sub[goal_for] = GOAL_FOR
    sub[goal_against] = GOAL_AGAINST
    sub[out] = OUT
    fin = np.where(out[:, None], ref_replacement(geo, np.where(out, ln, LINE_NONE), cr, True),
                   p[leaving])
    code[leaving], line[leaving], crossing[leaving], final[leaving] = sub, ln, cr, fin
    return PathOutcome(code=code, line=line, crossing=crossing, final=final)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    if a.dtype.kind == "f":
        return a.dtype == b.dtype and np.array_equal(a.view(np.int64), b.view(np.int64))
    return a.dtype == b.dtype and np.array_equal(a, b)


@pytest.mark.parametrize("trial", range(60))
def test_the_rules_kernels_give_the_reference_bits(trial: int) -> None:
    rng = np.random.default_rng(trial)
    n = 400
    many = trial % 2 == 0
    b0 = (rng.uniform([-2.7, -1.8], [2.7, 1.8], (n, 2)) if many
          else rng.uniform([-2.7, -1.8], [2.7, 1.8], 2))
    p = rng.uniform([-5.0, -4.0], [5.0, 4.0], (n, 2))
    p[:20] = np.round(p[:20] * 2) / 2  # on lines and corners
    p[20:30] = b0[20:30] if many else b0  # zero-length rolls
    p[30:40, 0] = rng.choice([-3.0, 3.0], 10)  # towards the goals
    p[30:40, 1] = rng.uniform(-0.5, 0.5, 10)
    got, want = rules.ball_path(GEO, b0, p), ref_ball_path(GEO, b0, p)
    for field in ("code", "line", "crossing", "final"):
        assert _same(getattr(got, field), getattr(want, field)), field
    line, cross = rules.first_crossing(GEO, b0, p)
    ref_line, ref_cross = ref_first_crossing(GEO, b0, p)
    assert _same(line, ref_line) and _same(cross, ref_cross)
    att = rng.integers(0, 2, n).astype(bool) if trial % 3 else bool(trial % 4)
    assert _same(rules.replacement(GEO, line, cross, att),
                 ref_replacement(GEO, ref_line, ref_cross, att))
    assert set(np.unique(got.code)) <= {IN_PLAY, GOAL_FOR, GOAL_AGAINST, OUT}
