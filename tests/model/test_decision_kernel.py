"""The decision map's compiled grid and eq. 21 choice (gsscli/model/native/decision_kernel.py).

Against the numpy code they replaced (revision a393665 of gsscli/model/decision.py),
bit for bit: the polar grid's radii and points, π̂ and the chosen point — first of
largest π̂, then of least t_d, ``np.argmin``'s NaN first — and −1 when a π̂ is NaN.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gsscli.model.decision import polar_grid
from gsscli.model.native import kernels
from gsscli.model.native.build import jit_kernels


def _numpy_grid(ball: np.ndarray, r_max: float, n_r: int, n_t: int
                ) -> tuple[np.ndarray, np.ndarray]:
    radii = r_max * np.arange(1, n_r + 1) / n_r
    h = 2.0 * np.pi * np.arange(n_t) / n_t
    cos_h = np.array([math.cos(x) for x in h])
    sin_h = np.array([math.sin(x) for x in h])
    pts = np.empty((n_r, n_t, 2))
    pts[..., 0] = ball[0] + radii[:, None] * cos_h
    pts[..., 1] = ball[1] + radii[:, None] * sin_h
    return radii, pts


def _numpy_choice(filtered: np.ndarray, t_d: np.ndarray, remaining: float, nu2: float
                  ) -> tuple[np.ndarray, np.ndarray, int]:
    feasible = t_d < remaining
    with np.errstate(invalid="ignore"):  # ν₂ = 0 and t_d = ∞: NaN, not taken
        score = np.where(feasible, filtered - nu2 * t_d, -1.0)
    top = score.max()
    if np.isnan(top):
        return score, feasible, -1
    tied = np.flatnonzero(score == top)
    return score, feasible, int(tied[np.argmin(t_d[tied])])


@pytest.mark.parametrize("k", [kernels, jit_kernels], ids=["aot", "jit"])
def test_the_grid_is_the_numpy_grids_bits(k: object) -> None:
    rng = np.random.default_rng(4)
    for _ in range(30):
        ball = rng.uniform(-3, 3, 2)
        r_max, n_r, n_t = float(rng.uniform(0.1, 6.0)), int(rng.integers(1, 40)), int(
            rng.integers(1, 90))
        radii, _, pts = polar_grid(ball, r_max, n_r, n_t)
        want_r, want_p = _numpy_grid(ball, r_max, n_r, n_t)
        np.testing.assert_array_equal(radii, want_r, strict=True)
        np.testing.assert_array_equal(pts, want_p, strict=True)
        # the other build too, on the same inputs
        got_r, got_p = np.empty(n_r), np.empty((n_r, n_t, 2))
        _, cos_h, sin_h = (np.asarray(a) for a in _numpy_headings(n_t))
        k().grid_rows(ball, r_max, cos_h, sin_h, got_r, got_p)  # type: ignore[operator]
        np.testing.assert_array_equal(got_p, want_p)


def _numpy_headings(n_t: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    h = 2.0 * np.pi * np.arange(n_t) / n_t
    return h, np.array([math.cos(x) for x in h]), np.array([math.sin(x) for x in h])


def _run(k: object, filtered: np.ndarray, t_d: np.ndarray, remaining: float, nu2: float
         ) -> tuple[np.ndarray, np.ndarray, int]:
    score, feasible = np.empty(len(t_d)), np.empty(len(t_d), dtype=np.bool_)
    best = k().choice_rows(filtered, t_d, remaining, nu2, score, feasible)  # type: ignore[operator]
    return score, feasible, int(best)


@pytest.mark.parametrize("k", [kernels, jit_kernels], ids=["aot", "jit"])
def test_the_choice_is_the_numpy_choice_ties_included(k: object) -> None:
    rng = np.random.default_rng(9)
    for _ in range(300):
        n = int(rng.integers(1, 400))
        # few distinct values, so that π̂ and t_d tie often; inf: no free axis
        filtered = rng.integers(-3, 4, n) / 4.0
        t_d = np.where(rng.random(n) < 0.1, np.inf, rng.integers(0, 6, n) / 2.0)
        remaining, nu2 = float(rng.choice([0.0, 1.0, 2.5, 10.0])), float(
            rng.choice([0.0, 0.25, 1.0]))
        want = _numpy_choice(filtered, t_d, remaining, nu2)
        got = _run(k, filtered, t_d, remaining, nu2)
        np.testing.assert_array_equal(got[0], want[0], strict=True)
        np.testing.assert_array_equal(got[1], want[1], strict=True)
        assert got[2] == want[2]


def test_ties_go_to_the_shorter_dribble_then_to_grid_order() -> None:
    filtered = np.array([0.5, 0.9, 0.9, 0.9, 0.2])
    t_d = np.array([0.1, 2.0, 1.0, 1.0, 0.0])
    score, feasible, best = _run(kernels, filtered, t_d, 5.0, 0.0)
    assert best == 2  # π̂ 0.9 three times; t_d 1.0 twice: the first
    _, _, best = _run(kernels, filtered, t_d, 1.5, 0.0)
    assert best == 2  # point 1 (t_d 2.0 ≥ 1.5) is infeasible: π̂ = −1
    score, feasible, best = _run(kernels, filtered, t_d, 0.5, 0.1)
    assert feasible.tolist() == [True, False, False, False, True]
    assert score.tolist() == [0.5 - 0.1 * 0.1, -1.0, -1.0, -1.0, 0.2]
    assert best == 0


def test_a_nan_dribble_time_among_the_tied_is_chosen_first_and_a_nan_score_gives_minus_one(
) -> None:
    filtered = np.array([0.9, 0.9, 0.9])
    t_d = np.array([0.5, np.nan, 0.1])
    # NaN < remaining is False: point 1 is infeasible, π̂ −1; so no NaN π̂
    assert _run(kernels, filtered, t_d, 5.0, 0.0)[2] == 2
    # with ν₂ = 0 and a NaN π̃ the score is NaN: the caller sorts instead
    assert _run(kernels, np.array([0.1, np.nan]), np.array([0.0, 0.0]), 5.0, 0.0)[2] == -1
    # all infeasible: every π̂ is −1 and all tie; np.argmin's rule, the first NaN t_d
    t_d = np.array([0.5, np.nan, 0.3, np.nan])
    assert _numpy_choice(np.zeros(4), t_d, 0.1, 0.0)[2] == 1
    assert _run(kernels, np.zeros(4), t_d, 0.1, 0.0)[2] == 1


@pytest.mark.parametrize("k", [kernels, jit_kernels], ids=["aot", "jit"])
def test_goal_crossings_are_worth_plus_and_minus_one_and_nothing_else_changes(k: object
                                                                              ) -> None:
    # eq. 17: the codes of gsscli.model.rules, GOAL_FOR 1 and GOAL_AGAINST −1
    from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, IN_PLAY, OUT

    code = np.array([IN_PLAY, GOAL_FOR, GOAL_AGAINST, OUT, GOAL_FOR], dtype=np.int8)
    values = np.array([0.25, 0.5, -0.125, np.nan, -0.75])
    k().goal_rows(code, values)  # type: ignore[operator]
    np.testing.assert_array_equal(values, [0.25, 1.0, -1.0, np.nan, 1.0])
    rng = np.random.default_rng(5)
    code = rng.choice(np.array([IN_PLAY, GOAL_FOR, GOAL_AGAINST, OUT], dtype=np.int8), 500)
    values = rng.uniform(-1, 1, 500)
    want = values.copy()
    want[code == GOAL_FOR], want[code == GOAL_AGAINST] = 1.0, -1.0  # what the numpy code did
    k().goal_rows(code, values)  # type: ignore[operator]
    np.testing.assert_array_equal(values, want, strict=True)
