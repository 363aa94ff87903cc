"""`mc-priority`'s per-sample work (``gsscli.strategies.mc_priority``, steps 2-3): the
vectorised evaluation gives bit for bit what the code before the speed work (fe5fd23)
gave, and the safety pre-filter (:func:`_near_rolls`) never leaves out a roll that
passes an opponent within the radius.

Situations are in the team's own frame (attacking +x); index 0 of ``own`` is the
goalkeeper.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, TeamContext, WorldView
from gsscli.strategies.mc_priority import FIRST_READING
from tests.strategies import mc_priority_reference as mcp

TEAM = TeamContext()
REACH = TEAM.robot.radius_m + TEAM.field.ball_radius_m
PI = math.pi


def holder_at(bx: float, by: float, heading: float) -> list[float]:
    return [bx - REACH * math.cos(heading), by - REACH * math.sin(heading), heading]


def view(ball: tuple[float, float], own: list[list[float]], opp: list[list[float]],
         holder: int = 1, held_s: float = 0.0, **active: np.ndarray) -> WorldView:
    return WorldView(ball=np.array(ball, dtype=float), own=np.array(own, dtype=float),
                     opponents=np.array(opp, dtype=float), holder=holder, held_s=held_s,
                     **active)


VIEWS = {
    "midfield": view((0.0, 0.0), [[-2.5, 0.3, 0], holder_at(0.0, 0.0, 0.0), [1.2, 0.9, PI],
                                  [-1.2, -0.9, 0]],
                     [[2.5, 0, PI], [1.0, -1.2, PI], [2.0, 1.5, PI], [-0.2, 1.6, 0]]),
    # Opponents pressing the ball in the own half: most rolls are unsafe.
    "pressed": view((-1.85, 0.35), [[-2.5, 0.0, 0], holder_at(-1.85, 0.35, 2.0),
                                    [0.5, 1.0, 0], [-0.5, -1.2, 0]],
                    [[2.45, 0, PI], [-1.45, 0.55, 3.5], [-1.6, -0.05, 2.6], [-1.0, 0.2, PI]]),
    # Late in the holding time: only the headings near the current one are left.
    "late": view((1.5, -1.2), [[-2.5, 0.0, 0], [0.2, 0.4, 0], holder_at(1.5, -1.2, -1.0),
                               [2.0, 1.0, 0]],
                 [[2.4, 0.1, PI], [1.9, -0.9, 2.0], [0.0, 0.0, PI]], holder=2, held_s=2.6),
    "sent-off": view((2.0, 0.1), [[-2.5, 0.0, 0], holder_at(2.0, 0.1, 0.3), [1.0, 1.0, 0],
                                  [0.5, -1.0, 0]],
                     [[2.4, 0.8, PI], [1.2, 0.45, -0.5], [-0.6, -0.7, PI], [-1.5, 0.1, PI]],
                     own_active=np.array([True, True, False, True]),
                     opponents_active=np.array([True, False, True, True])),
}
PARAMS = {"default": {}, "first-reading": FIRST_READING,
          "pass-ahead": {"pass_ahead": True, "n_samples": 17}}

# Recorded on fe5fd23 (before the evaluation was vectorised): the first 16 hex digits of
# the SHA-256 over the candidates' kick, heading, rotation, P(objective), mean value and
# every sample's stop point, seed 5. The six "default" and "pass-ahead" digests (aimed
# headings: arctan2 of the targets) re-recorded when the strategy's arctan2, cos, sin
# and arcsin moved to gsscli.model.libm (issue 12): fe5fd23 was recorded on a CPU where
# numpy's own AVX-512 versions of those functions differ from the C library's in the
# last bit; these are what the code before the change (aefda91) gives on an AVX2 CPU,
# where numpy calls the C library — now the same on every CPU.
RECORDED = [
    ("midfield", "default", "ad3ff1b1d83cdc4e"),
    ("midfield", "first-reading", "903698481174eea4"),
    ("midfield", "pass-ahead", "9900aba8db01056c"),
    ("pressed", "default", "bfd5a2dfe3494e83"),
    ("pressed", "first-reading", "9c8eff19e127cd2b"),
    ("pressed", "pass-ahead", "b65e3eb96d3a42ad"),
    ("late", "default", "6ff4e1e6ae383309"),
    ("late", "first-reading", "f43b5f9e49a857ad"),
    ("late", "pass-ahead", "77e395493f07f917"),
    ("sent-off", "default", "4a9d382a66c382f3"),
    ("sent-off", "first-reading", "0b02fe34e701e24c"),
    ("sent-off", "pass-ahead", "af8881ebf57daf9f"),
]


@pytest.mark.parametrize(("situation", "params", "digest"), RECORDED)
def test_the_evaluation_is_bit_for_bit_the_one_before_the_speed_work(
        situation: str, params: str, digest: str) -> None:
    s = MCPriorityStrategy(TEAM, MCPriorityParams(**PARAMS[params]))  # type: ignore[arg-type]
    rng = np.random.default_rng(5)
    ev = s.evaluate(VIEWS[situation], rng)
    h = hashlib.sha256()
    for a in (ev.kick, ev.heading, ev.rotation, ev.prob, ev.value, ev.finals):
        h.update(np.ascontiguousarray(a).tobytes())
    assert h.hexdigest()[:16] == digest
    # One generator call of C × N × 2 normal draws, as before.
    after = np.random.default_rng(5)
    after.standard_normal((len(ev.kick), s.p.n_samples, 2))
    assert rng.bit_generator.state == after.bit_generator.state


def _segment_distance(b0: np.ndarray, ends: np.ndarray, robot: np.ndarray) -> np.ndarray:
    """Distance from a point to each segment b0 → ends[i], by sampling 201 points of it.

    A reference from above: the sampled distance is never below the true one.
    """
    s = np.linspace(0.0, 1.0, 201)[None, :, None]
    pts = b0 + s * (ends - b0)[:, None, :]
    d: np.ndarray = np.sqrt(((pts - robot[:2]) ** 2).sum(axis=-1)).min(axis=1)
    return d


def test_the_safety_prefilter_keeps_every_roll_that_passes_near_a_robot() -> None:
    g = np.random.default_rng(3)
    b0 = np.array([0.4, -0.3])
    radius = 0.2
    n_cand, n = 40, 30
    centre = g.uniform(-PI, 2 * PI, n_cand)
    spread = g.uniform(0.0, 0.6, n_cand)
    ang = centre[:, None] + spread[:, None] * g.standard_normal((n_cand, n))
    r = np.maximum(g.uniform(0.2, 3.0, n_cand)[:, None]
                   + 0.3 * g.standard_normal((n_cand, n)), 0.0)
    ends = b0 + np.stack([r * np.cos(ang), r * np.sin(ang)], axis=-1)
    # Robots near the rolls: at random distances around the radius from random roll points,
    # and some close to b0.
    picks = g.integers(0, n_cand * n, 60)
    frac = g.uniform(0.0, 1.0, 60)[:, None]
    on_roll = b0 + frac * (ends.reshape(-1, 2)[picks] - b0)
    off = g.uniform(-PI, PI, 60)
    dist = radius * g.uniform(0.7, 1.3, 60)
    robots = np.column_stack([on_roll[:, 0] + dist * np.cos(off),
                              on_roll[:, 1] + dist * np.sin(off), np.zeros(60)])
    robots[:5, :2] = b0 + g.uniform(-0.35, 0.35, (5, 2))
    near = mcp._near_rolls(b0, robots, radius, ang.min(axis=1), ang.max(axis=1),
                           r.max(axis=1))
    flat = ends.reshape(-1, 2)
    cand = np.arange(n_cand * n) // n
    passes_near = 0
    for i, robot in enumerate(robots):
        within = _segment_distance(b0, flat, robot) < radius - 1e-6
        passes_near += int(within.sum())
        assert np.all(near[i, cand[within]]), i
    assert passes_near > 200  # the case the filter must not miss is well covered
    assert 0.1 < near.mean() < 0.8  # and it does leave pairs out
    # The exact test with the filter gives what it gives without.
    np.testing.assert_array_equal(
        mcp._clear_of(flat, b0, robots, radius, np.take(near, cand, axis=1)),
        mcp._clear_of(flat, b0, robots, radius))


def test_a_robot_beyond_every_roll_or_outside_every_arc_is_left_out() -> None:
    b0 = np.array([0.0, 0.0])
    lo, hi, longest = np.array([-0.1]), np.array([0.1]), np.array([1.0])
    robots = np.array([[1.5, 0.0, 0.0],    # straight ahead but beyond the longest roll
                       [0.0, 1.0, 0.0],    # outside the arc
                       [0.8, 0.15, 0.0],   # inside the widened arc, within reach
                       [0.05, 0.3, 0.0]])  # close to b0: always tested
    near = mcp._near_rolls(b0, robots, 0.2, lo, hi, longest)
    np.testing.assert_array_equal(near[:, 0], [False, False, True, True])
