"""The filtered score (eq. 18) estimators called directly: the Monte Carlo filter's
goals, its kick poses and its points without a kick; the Gaussian filter leaves its
input alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gsscli.model.dribble import KickArrays, KickChoice
from gsscli.model.filters import gaussian_filter, montecarlo_filter
from gsscli.model.scoring import ModelContext, gss

TINY = 1e-9  # σ so small that every sample lands on the mean
# Kick 0 straight ahead, kick 1 60° to the left (μ_θ = +60°), both nearly exact.
KICKS = KickArrays(("straight", "left60"), np.array([1.5, 1.0]),
                   np.array([0.0, math.radians(60)]), np.array([TINY, TINY]),
                   np.array([TINY, TINY]))
OWN = np.array([[-2.5, 0.0, 0.0], [0.0, 0.0, 0.0]])
OPP = np.array([[2.5, 1.0, math.pi], [0.5, -1.0, math.pi]])


def _mc(ctx: ModelContext, kick: list[int], axis: list[float],
        spot: list[list[float]]) -> np.ndarray:
    return montecarlo_filter(ctx, KICKS, _choice(np.array(kick, dtype=np.intp),
                                                 np.array(axis), np.array(spot, dtype=float)),
                             OWN, OPP, 8, np.random.default_rng(0))


def _choice(kick: np.ndarray, axis: np.ndarray, spot: np.ndarray) -> KickChoice:
    # The Monte Carlo filter reads the kick, its axis and the spot (eq. 18).
    return KickChoice(kick, np.zeros(kick.shape), axis, spot, np.zeros(kick.shape))


def test_montecarlo_kicks_into_a_goal_score_plus_or_minus_one(ctx: ModelContext) -> None:
    # From (2, 0) along +x, 1.5 m: the ball crosses the attacked goal line at y = 0
    # (a goal, π = +1); from (−2, 0) along −x it enters the own goal (π = −1).
    out = _mc(ctx, [0, 0], [0.0, math.pi], [[2.0, 0.0], [-2.0, 0.0]])
    np.testing.assert_array_equal(out, [1.0, -1.0])


def test_montecarlo_in_play_is_the_gss_where_the_ball_stops(ctx: ModelContext) -> None:
    # Kick 1 (μ_θ = +60°) on the axis 30°: the robot faces 30° − 60° = −30° and the
    # ball rolls 1 m along the axis, to (cos 30°, sin 30°) from the spot.
    a = math.radians(30)
    out = _mc(ctx, [1, 0, -1], [a, 0.0, 0.0], [[0.0, 0.0], [-1.0, 0.5], [0.0, 0.0]])
    ends = np.array([[math.cos(a), math.sin(a)], [0.5, 0.5]])
    expected = gss(ctx, ends, OWN, OPP).gss
    np.testing.assert_allclose(out[:2], expected, atol=1e-6)
    assert math.isnan(out[2])  # no kick: infeasible, NaN


def test_montecarlo_without_any_kick_keeps_the_grid_shape(ctx: ModelContext) -> None:
    kick = np.full((2, 3), -1, dtype=np.intp)
    out = montecarlo_filter(ctx, KICKS, _choice(kick, np.zeros((2, 3)), np.zeros((2, 3, 2))),
                            OWN, OPP, 4, np.random.default_rng(0))
    assert out.shape == (2, 3) and np.all(np.isnan(out))


def test_gaussian_filter_does_not_change_its_input() -> None:
    rng = np.random.default_rng(1)
    ideal = rng.uniform(-1, 1, (6, 8))
    before = ideal.copy()
    kick = np.zeros((6, 8), dtype=np.intp)
    kick[0, :] = -1
    spread = KickArrays(("a",), np.array([1.0]), np.zeros(1), np.array([0.5]),
                        np.array([0.5]))
    out = gaussian_filter(ideal, kick, spread, 3.0)
    np.testing.assert_array_equal(ideal, before)
    np.testing.assert_array_equal(out[0], before[0])  # no kick: unfiltered
    assert not np.allclose(out[1:], before[1:])


@pytest.mark.parametrize("k", [0, 1])
def test_gaussian_filter_uses_each_points_own_kick(k: int) -> None:
    wide = KickArrays(("a", "b"), np.array([1.0, 1.0]), np.zeros(2), np.array([0.05, 0.8]),
                      np.array([0.01, 0.8]))
    ideal = np.zeros((10, 12))
    ideal[5, 6] = 1.0
    kick = np.full((10, 12), k, dtype=np.intp)
    out = gaussian_filter(ideal, kick, wide, 3.0)
    # The narrow kick (σ_r = 0.05 m against 0.3 m between radii) keeps the spike,
    # the wide one spreads it.
    assert (out[5, 6] > 0.99) == (k == 0)


def _plain_gaussian(ideal: np.ndarray, kick: np.ndarray, kicks: KickArrays,
                    r_max: float) -> np.ndarray:
    """Eq. 18 by the formulas of docs: K_r π K_θᵀ with each point's own kick, in numpy."""
    n_r, n_t = ideal.shape
    r = r_max * np.arange(1, n_r + 1) / n_r
    h = 2.0 * np.pi * np.arange(n_t) / n_t
    out = ideal.copy()
    for k in range(len(kicks.names)):
        if not np.any(kick == k):
            continue
        kr = np.exp(-0.5 * ((r[:, None] - r[None, :]) / kicks.sigma_r[k]) ** 2)
        kr /= kr.sum(axis=1, keepdims=True)
        d = (h[:, None] - h[None, :] + np.pi) % (2 * np.pi) - np.pi
        kt = np.exp(-0.5 * (d / kicks.sigma_theta[k]) ** 2)
        kt /= kt.sum(axis=1, keepdims=True)
        out[kick == k] = (kr @ ideal @ kt.T)[kick == k]
    return out


def test_gaussian_filter_follows_the_grid_radius_from_one_decision_to_the_next() -> None:
    # The radial kernels are kept per outer radius (a decision's grid reaches
    # max μ_r + v_D·(T_hold − t_held)): each radius must get its own, also when it
    # comes back after another one.
    rng = np.random.default_rng(8)
    kicks = KickArrays(("a", "b", "c"), np.array([1.0, 2.0, 1.0]), np.zeros(3),
                       np.array([0.2, 0.5, 0.35]), np.array([0.3, 0.1, 0.6]))
    ideal = rng.uniform(-1, 1, (12, 16))
    kick = rng.integers(-1, 3, (12, 16))
    for r_max in (2.0, 3.4, 2.0, 1.0 + 1e-12, 1.0):
        got = gaussian_filter(ideal, kick, kicks, r_max)
        np.testing.assert_allclose(got, _plain_gaussian(ideal, kick, kicks, r_max),
                                   rtol=1e-12, atol=1e-14)
