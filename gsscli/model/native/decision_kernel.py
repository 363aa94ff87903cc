"""The decision map's grid (sec. 3.4) and eq. 21 with the choice, as compiled loops.

What :func:`gsscli.model.decision.decide` did with a dozen numpy calls on arrays of
n_r × n_θ points — the polar grid's points, eq. 17's goal crossings, π̂ and the best
point — in loops, with the same operations in the same order (so the same bits):
radius i is r_max·(i + 1)/n_r and a point b0 + r·(cos h, sin h) (the cosines and sines
given, the C library's); a roll into the attacked goal is worth 1, into the own −1;
π̂ = π̃ − ν₂·t_d where t_d < T_hold − t_held, else −1; the choice is the first point of
largest π̂, of least t_d among those (``np.argmin``'s first, a NaN first of all).

Compiled by :mod:`gsscli.model.native`; only that package imports this module.
"""

from __future__ import annotations

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.rules_kernel import GOAL_AGAINST, GOAL_FOR

EXPORTS = {
    # b0, r_max, cos_h, sin_h, radii, points
    "grid_rows": "void(f8[:], f8, f8[:], f8[:], f8[:], f8[:, :, :])",
    # filtered, t_d, remaining, nu2, score, feasible -> best
    "choice_rows": "i8(f8[:], f8[:], f8, f8, f8[:], b1[:])",
    # code, values
    "goal_rows": "void(i1[:], f8[:])",
}


def grid_rows(b0: FloatArray, r_max: float, cos_h: FloatArray, sin_h: FloatArray,
              radii: FloatArray, points: FloatArray) -> None:
    """Write the grid's radii (n_r,) and points (n_r, n_θ, 2) around the ball ``b0``."""
    n_r = radii.shape[0]
    for i in range(n_r):
        r = r_max * float(i + 1) / n_r  # r_max * np.arange(1, n_r + 1) / n_r
        radii[i] = r
        for t in range(cos_h.shape[0]):
            points[i, t, 0] = b0[0] + r * cos_h[t]
            points[i, t, 1] = b0[1] + r * sin_h[t]


def goal_rows(code: np.ndarray, values: FloatArray) -> None:
    """Eq. 17's goal crossings: ``values`` 1 where ``code`` is GOAL_FOR, −1 where GOAL_AGAINST.

    What ``values[code == GOAL_FOR] = 1.0`` and ``values[code == GOAL_AGAINST] = -1.0``
    did, in one loop (the two masks took longer than the rules kernel's loop itself).
    """
    for i in range(code.shape[0]):
        c = code[i]
        if c == GOAL_FOR:
            values[i] = 1.0
        elif c == GOAL_AGAINST:
            values[i] = -1.0


def choice_rows(filtered: FloatArray, t_d: FloatArray, remaining: float, nu2: float,
                score: FloatArray, feasible: np.ndarray) -> int:
    """Eq. 21 into ``score`` and ``feasible`` (P,); return the chosen point, −1 if a π̂ is NaN.

    On −1 the caller decides by sorting (π̂ is never NaN: the model's terms are finite).
    """
    n = score.shape[0]
    top = -np.inf
    for i in range(n):
        ok = t_d[i] < remaining
        feasible[i] = ok
        s = filtered[i] - nu2 * t_d[i] if ok else -1.0
        score[i] = s
        if s != s:
            return -1
        top = s if s > top else top
    best, bt = -1, np.inf
    for i in range(n):
        if score[i] == top:
            ti = t_d[i]
            if ti != ti:
                return i  # np.argmin: the first NaN
            if best < 0 or ti < bt:
                best, bt = i, ti
    return best
