"""Eqs. 19–20 as values: :class:`KickChoice` and the obstacle search's return value
(the detours it found; the straight axes it was given stay as they were)."""

from __future__ import annotations

import numpy as np

from gsscli.configs.models import ModelParams, default_kick_table
from gsscli.model.dribble import KickArrays, KickChoice, kick_per_point
from gsscli.model.geometry import norm2, wrap
from gsscli.model.scoring import ModelContext
from tests.model.dribble_reference import _avoid_obstacles, _Detours, _Targets

KICKS = KickArrays.from_table(default_kick_table())
PARAMS = ModelParams()


def _straight(ctx: ModelContext, points: np.ndarray) -> tuple[_Targets, np.ndarray]:
    base = np.arctan2(points[:, 1], points[:, 0])
    d_m = norm2(points[:, 0], points[:, 1])
    rot = wrap(base[:, None] - KICKS.mu_theta[None, :])
    t_d = np.abs(d_m[:, None] - KICKS.mu_r[None, :]) / ctx.v + np.abs(rot) / ctx.omega
    return _Targets(np.zeros(2), points, base, d_m), t_d


def test_the_obstacle_search_returns_its_detours_and_leaves_its_input_alone(
    ctx: ModelContext,
) -> None:
    # An opponent halfway along the straight path to a point 2 m ahead blocks the long
    # kicks there; a point to the side stays free.
    points = np.array([[2.0, 0.0], [0.0, -1.5]])
    opp = np.array([[1.0, 0.0, np.pi]])
    targets, t_straight = _straight(ctx, points)
    before = t_straight.copy()
    found = _avoid_obstacles(ctx, PARAMS, KICKS, 0.0, targets, opp, t_straight)
    np.testing.assert_array_equal(t_straight, before)
    assert isinstance(found, _Detours)
    forward = KICKS.names.index("forward")
    assert found.blocked[0, forward] and not found.blocked[1].any()
    # The blocked forward kick of point 0 has a detour off the straight axis, slower.
    (j,) = np.flatnonzero((found.point == 0) & (found.kick == forward))
    assert found.axis[j] != 0.0
    assert found.dribble_time[j] > t_straight[0, forward]
    np.testing.assert_allclose(found.rotation[j], wrap(found.axis[j]))  # μ_θ = 0, θ0 = 0


def test_nothing_blocked_gives_no_detours(ctx: ModelContext) -> None:
    points = np.array([[2.0, 0.0], [0.0, -1.5]])
    targets, t_straight = _straight(ctx, points)
    far = np.array([[-2.0, 1.5, 0.0]])  # behind the ball, off every path
    assert _avoid_obstacles(ctx, PARAMS, KICKS, 0.0, targets, far, t_straight) is None


def test_kick_choice_fields_agree_with_each_other(ctx: ModelContext) -> None:
    rng = np.random.default_rng(2)
    points = rng.uniform(-2.0, 2.0, (50, 2))
    opp = np.array([[0.8, 0.2, 0.0], [-0.5, -0.9, 1.0]])
    c = kick_per_point(ctx, PARAMS, KICKS, np.zeros(2), 0.3, points, opp)
    assert isinstance(c, KickChoice)
    ok = c.kick >= 0
    assert ok.any() and np.all(np.isfinite(c.dribble_time[ok]))
    assert np.all(np.isinf(c.dribble_time[~ok]))
    # The spot lies μ_r of the chosen kick before the point, on the axis (eq. 20) ...
    mu = KICKS.mu_r[c.kick[ok]]
    back = points[ok] - mu[:, None] * np.stack([np.cos(c.axis[ok]), np.sin(c.axis[ok])], 1)
    np.testing.assert_allclose(c.spot[ok], back, atol=1e-12)
    # ... and the turn lines the kick up along it from θ0 = 0.3.
    np.testing.assert_allclose(c.rotation[ok],
                               wrap(c.axis[ok] - KICKS.mu_theta[c.kick[ok]] - 0.3), atol=1e-12)
