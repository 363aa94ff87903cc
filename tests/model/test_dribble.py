"""Eqs. 19–20 as values: :class:`KickChoice` and the obstacle search's return value
(it gives new axes and leaves the straight ones it was given as they were)."""

from __future__ import annotations

import numpy as np

from gsscli.configs.models import ModelParams, default_kick_table
from gsscli.model.dribble import (
    KickArrays,
    KickChoice,
    _avoid_obstacles,
    _Axes,
    _Targets,
    kick_per_point,
)
from gsscli.model.geometry import norm2, wrap
from gsscli.model.scoring import ModelContext

KICKS = KickArrays.from_table(default_kick_table())
PARAMS = ModelParams()


def _straight(ctx: ModelContext, points: np.ndarray) -> tuple[_Targets, _Axes]:
    base = np.arctan2(points[:, 1], points[:, 0])
    d_m = norm2(points[:, 0], points[:, 1])
    rot = wrap(base[:, None] - KICKS.mu_theta[None, :])
    t_d = np.abs(d_m[:, None] - KICKS.mu_r[None, :]) / ctx.v + np.abs(rot) / ctx.omega
    axis = np.repeat(base[:, None], len(KICKS.names), axis=1)
    return _Targets(np.zeros(2), points, base, d_m), _Axes(t_d, axis, rot)


def test_the_obstacle_search_returns_new_axes_and_leaves_its_input_alone(
    ctx: ModelContext,
) -> None:
    # An opponent halfway along the straight path to a point 2 m ahead blocks the long
    # kicks there; a point to the side stays free.
    points = np.array([[2.0, 0.0], [0.0, -1.5]])
    opp = np.array([[1.0, 0.0, np.pi]])
    targets, straight = _straight(ctx, points)
    before = [a.copy() for a in (straight.dribble_time, straight.axis, straight.rotation)]
    out = _avoid_obstacles(ctx, PARAMS, KICKS, 0.0, targets, opp, straight)
    for a, b in zip(before, (straight.dribble_time, straight.axis, straight.rotation),
                    strict=True):
        np.testing.assert_array_equal(a, b)
    forward = KICKS.names.index("forward")
    # The blocked forward kick of point 0 moved off the straight axis (a detour) ...
    assert out.axis[0, forward] != straight.axis[0, forward]
    assert out.dribble_time[0, forward] > straight.dribble_time[0, forward]
    # ... and point 1, unblocked, kept its straight axes.
    np.testing.assert_array_equal(out.axis[1], straight.axis[1])
    np.testing.assert_array_equal(out.dribble_time[1], straight.dribble_time[1])


def test_nothing_blocked_gives_the_straight_axes_back(ctx: ModelContext) -> None:
    points = np.array([[2.0, 0.0], [0.0, -1.5]])
    targets, straight = _straight(ctx, points)
    far = np.array([[-2.0, 1.5, 0.0]])  # behind the ball, off every path
    assert _avoid_obstacles(ctx, PARAMS, KICKS, 0.0, targets, far, straight) is straight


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
