"""Contested held balls (``physics.contest``): an opponent touching the held ball takes it.

An opponent *touches* the held ball when it could take a free ball there: the ball at
its front, within ``take_margin_m`` of contact and ``take_angle_deg`` of its heading,
and the robot is allowed to take (not in a cooldown). Contact resolution keeps robots
off the held ball, so an opponent walking at it stands exactly in contact. Each
opponent's touch is timed from when it began (``Plan.touch``); one that has touched
for ``steal_time_s`` without a break takes the ball (the longest toucher first, the
lower index on a tie).

Compiled (:mod:`gsscli.sim.jit`): :func:`_contest` runs in the held ball's compiled
stretches (:func:`gsscli.sim.stepper.held_steps`) over the plan's array, where the
touches are the entries ``P_TOUCH + j`` (NaN: robot j is not touching);
:func:`update_contest` is the same function for one step from Python (``Match.steal``).
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.sim.jit import hypot, njit
from gsscli.sim.plan import P_TOUCH, plan_array, plan_update
from gsscli.sim.state import (
    BX,
    BY,
    HOLDER,
    K_BALL_R,
    K_TAKE_COS,
    K_TAKE_MARGIN,
    N_TEAM,
    NO_TAKE,
    RADIUS,
    TH,
    Consts,
    World,
    X,
    Y,
)

__all__ = ["STEAL_EPS_S", "update_contest"]

#: Tolerance on "touched for steal_time_s" (the clock advances in steps of dt).
STEAL_EPS_S = 1e-9


@njit
def _touching(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, k: np.ndarray,
              rr: np.ndarray, robot: int, now: float) -> bool:
    """Whether ``robot`` touches the ball at its front at ``now`` as a take would need."""
    if not act[robot] or now < rob[NO_TAKE, robot]:
        return False
    dx, dy = ball[BX] - rob[X, robot], ball[BY] - rob[Y, robot]
    d = hypot(dx, dy)
    if d < 1e-12 or d > rr[RADIUS, robot] + k[K_BALL_R] + k[K_TAKE_MARGIN]:
        return False
    th = rob[TH, robot]
    return (dx * math.cos(th) + dy * math.sin(th)) / d >= k[K_TAKE_COS]


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[:, ::1], f8[::1], f8, f8)")
def _contest(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
             k: np.ndarray, rr: np.ndarray, pl: np.ndarray, now: float,
             steal_time: float) -> int:
    """Time the opponents touching the held ball at ``now``; return the one that takes it, or −1.

    ``pl``: the holder's plan array, its touches (``P_TOUCH + j``) updated in place.
    """
    first = (1 - ints[HOLDER] // N_TEAM) * N_TEAM
    best, best_since = -1, math.inf
    for j in range(first, first + N_TEAM):
        if _touching(rob, act, ball, k, rr, j, now):
            if math.isnan(pl[P_TOUCH + j]):
                pl[P_TOUCH + j] = now  # a touch begins
        else:
            pl[P_TOUCH + j] = math.nan
        since = pl[P_TOUCH + j]
        if since < best_since:  # the earliest touch, the lower index on a tie
            best, best_since = j, since
    if best >= 0 and now - best_since >= steal_time - STEAL_EPS_S:
        return best
    return -1


def update_contest(world: World, consts: Consts, now: float,
                   steal_time: float) -> tuple[int, float] | None:
    """Time the opponents touching the held ball at time ``now`` (s).

    Returns (robot, touched s) of the opponent that takes the ball now, or None.
    """
    plan, h = world.plan, world.holder
    if plan is None or h < 0:
        return None
    pl = plan_array(plan)
    j = int(_contest(world.rob, world.act, world.ball, world.ints, consts.k, consts.rr, pl, now,
                     steal_time))
    plan_update(plan, pl)
    return None if j < 0 else (j, now - plan.touch[j])
