r"""Kinematics: robots that turn then walk, contacts, and a rolling ball.

Robots are discs with pose (x, y, θ). In one step of length dt a robot first spends
time turning towards its wanted heading at ω_R, then walks (omnidirectionally)
towards its target at v_R with the time left, so the time to reach a point with the
heading pointing at it is exactly eq. 8 of the scorer,

.. math:: t = \frac{|b - x|}{v_R} + \frac{|wrap(\angle(b - x) - \theta)|}{\omega_R}.

The ball rolls with constant deceleration a: a kick of distance r starts at speed
:math:`\sqrt{2 a r}` and, integrated exactly per step, stops at r when nothing is in
the way. It bounces (restitution e, relative to the obstacle's velocity) off robots
and the goal posts, found by a swept-circle test so that it cannot tunnel through a
post in one step. With the referee's goal/out rules off the carpet edge acts as a
wall, so the ball always stays on the carpet.

The free ball is in :mod:`gsscli.sim.ball` (``roll_ball`` and ``launch`` are
re-exported here). Each computation is one compiled function (:mod:`gsscli.sim.jit`)
over the world's arrays (``rob``, ``act``, ``ball``, ``ints``, ``sgn``) and the constants' (``k``,
``rr``); the public functions without a leading underscore take a
:class:`~gsscli.sim.state.World` and :class:`~gsscli.sim.state.Consts` and mutate the
world in place.
"""

from __future__ import annotations

__all__ = ["confine", "constrain", "drive", "in_own_area", "keep_out_of_area", "launch",
           "roll_ball", "separate", "settle"]

import math

import numpy as np

from gsscli.sim.ball import launch, roll_ball
from gsscli.sim.jit import hypot, njit
from gsscli.sim.state import (
    BVX,
    BVY,
    BX,
    BY,
    HOLDER,
    K_AX,
    K_AY,
    K_BALL_R,
    K_CX,
    K_CY,
    K_DT,
    K_HG,
    K_HL,
    N_ROBOTS,
    OMEGA,
    RADIUS,
    SPEED,
    TAU,
    TH,
    VX,
    VY,
    Consts,
    World,
    X,
    Y,
)


@njit
def _wrap(a: float) -> float:
    """Angle into [−π, π) (as :func:`gsscli.sim.state.wrap`)."""
    return (a + math.pi) % TAU - math.pi


@njit(export="void(f8[:, ::1], f8[::1], f8[:, ::1], i8, f8, f8, f8, f8)")
def _drive(rob: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int, tx: float, ty: float,
           heading: float, budget: float) -> None:
    """Turn ``robot`` towards ``heading``, then walk towards (tx, ty) with the time left."""
    x0, y0, th = rob[X, robot], rob[Y, robot], rob[TH, robot]
    err = _wrap(heading - th)
    om = rr[OMEGA, robot]
    turn_t = abs(err) / om
    if turn_t >= budget:
        rob[TH, robot] = _wrap(th + math.copysign(om * budget, err))
        rest = 0.0
    else:
        rob[TH, robot] = heading
        rest = budget - turn_t
    if rest > 0.0:
        dx, dy = tx - x0, ty - y0
        d = hypot(dx, dy)
        if d > 1e-12:
            step = min(d, rr[SPEED, robot] * rest)
            rob[X, robot] = x0 + dx / d * step
            rob[Y, robot] = y0 + dy / d * step
    rob[VX, robot] = (rob[X, robot] - x0) / k[K_DT]
    rob[VY, robot] = (rob[Y, robot] - y0) / k[K_DT]


def drive(world: World, consts: Consts, robot: int, tx: float, ty: float, heading: float,
          budget: float) -> None:
    """Turn ``robot`` towards ``heading``, then walk towards (tx, ty) with the time left."""
    _drive(world.rob, consts.k, consts.rr, robot, tx, ty, heading, budget)


@njit
def _attach_ball(rob: np.ndarray, ball: np.ndarray, ints: np.ndarray, k: np.ndarray,
                 rr: np.ndarray) -> None:
    """Put the ball at the holder's front (as ``World.attach_ball``)."""
    i = ints[HOLDER]
    d = rr[RADIUS, i] + k[K_BALL_R]
    ball[BX] = rob[X, i] + d * math.cos(rob[TH, i])
    ball[BY] = rob[Y, i] + d * math.sin(rob[TH, i])
    ball[BVX] = 0.0
    ball[BVY] = 0.0


@njit(export="b1(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[:, ::1])")
def _separate(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
              k: np.ndarray, rr: np.ndarray) -> bool:
    """One pass of contact resolution (see :func:`separate`); True if anything moved."""
    moved = False
    for i in range(N_ROBOTS):
        if not act[i]:
            continue
        for j in range(i + 1, N_ROBOTS):
            if act[j] and _push_apart(rob, rr, i, j):
                moved = True
    if ints[HOLDER] >= 0:
        moved = _clear_held_ball(rob, act, ball, ints, k, rr) or moved
    return moved


@njit
def _push_apart(rob: np.ndarray, rr: np.ndarray, i: int, j: int) -> bool:
    """Push overlapping robots ``i`` and ``j`` apart, half each; True if they overlapped."""
    dmin = rr[RADIUS, i] + rr[RADIUS, j]
    dx = rob[X, j] - rob[X, i]
    if dx >= dmin or dx <= -dmin:
        return False  # cheap reject: most pairs are far apart along x
    dy = rob[Y, j] - rob[Y, i]
    d2 = dx * dx + dy * dy
    if d2 >= dmin * dmin:
        return False
    d = math.sqrt(d2)
    if d < 1e-9:  # coincident: split along x, lower index to −x
        dx, dy, d = 1.0, 0.0, 1.0
        d2 = 0.0
    push = 0.5 * (dmin - math.sqrt(d2)) / d
    rob[X, i] -= dx * push
    rob[Y, i] -= dy * push
    rob[X, j] += dx * push
    rob[Y, j] += dy * push
    return True


@njit
def _clear_held_ball(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                     k: np.ndarray, rr: np.ndarray) -> bool:
    """Put the held ball at its holder's front, push robots standing on it clear of it."""
    h = ints[HOLDER]
    _attach_ball(rob, ball, ints, k, rr)
    moved = False
    for j in range(N_ROBOTS):
        if j == h or not act[j]:
            continue
        dx, dy = rob[X, j] - ball[BX], rob[Y, j] - ball[BY]
        dmin = rr[RADIUS, j] + k[K_BALL_R]
        d2 = dx * dx + dy * dy
        if d2 < dmin * dmin - 1e-12 and d2 > 1e-18:
            d = math.sqrt(d2)
            rob[X, j] = ball[BX] + dx / d * dmin
            rob[Y, j] = ball[BY] + dy / d * dmin
            moved = True
    return moved


def separate(world: World, consts: Consts) -> bool:
    """One pass of contact resolution; True if anything moved.

    Overlapping robots are pushed apart (half each); then robots standing on the held
    ball are pushed clear of it (the held ball counts as part of its holder, so no
    robot walks through a dribbled ball). Call it with :func:`constrain` until
    nothing moves (``match.settle``).
    """
    return bool(_separate(world.rob, world.act, world.ball, world.ints, consts.k, consts.rr))


@njit(export="b1(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:, ::1], f8)")
def _constrain(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
               sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, margin: float) -> bool:
    """Put every robot back where it may stand (see :func:`constrain`)."""
    moved = False
    hl, holder = k[K_HL], ints[HOLDER]
    for i in range(N_ROBOTS):
        if not act[i]:
            continue
        x, y = rob[X, i], rob[Y, i]
        lim_y = k[K_CY] - rr[RADIUS, i]
        if not (-hl < x < hl and -lim_y < y < lim_y):  # near an edge: the full test
            _confine(rob, k, rr, i)
        if i == holder:
            _ball_on_carpet(rob, k, rr, i)
        elif i & 3 and abs(rob[X, i]) >= k[K_AX]:
            _keep_out_of_area(rob, sgn, k, i, margin)
        if rob[X, i] != x or rob[Y, i] != y:
            moved = True
    return moved


def constrain(world: World, consts: Consts, margin: float) -> bool:
    """Put every robot back where it may stand, after contacts; True if one was moved.

    Every robot on the carpet and out of the goals, the held ball on the carpet too,
    every field player but the ball holder out of its own penalty area.
    """
    return bool(_constrain(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                           consts.rr, margin))


@njit
def _ball_on_carpet(rob: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int) -> None:
    """Shift the holder ``robot`` so that the ball at its front stays on the carpet.

    This matters only with the out rule off: otherwise the ball is out long before.
    """
    reach = rr[RADIUS, robot] + k[K_BALL_R]
    fx = rob[X, robot] + reach * math.cos(rob[TH, robot])
    fy = rob[Y, robot] + reach * math.sin(rob[TH, robot])
    lx, ly = k[K_CX] - k[K_BALL_R], k[K_CY] - k[K_BALL_R]
    rob[X, robot] -= fx - min(max(fx, -lx), lx)
    rob[Y, robot] -= fy - min(max(fy, -ly), ly)


@njit(export="void(f8[:, ::1], f8[::1], f8[:, ::1], i8)")
def _confine(rob: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int) -> None:
    """Keep ``robot`` on the carpet and out of the goals."""
    r = rr[RADIUS, robot]
    x, y = rob[X, robot], rob[Y, robot]
    hl, cy, hg = k[K_HL], k[K_CY], k[K_HG]
    if -hl < x < hl and -cy + r < y < cy - r:
        return  # the common case: well inside
    lim_x, lim_y = k[K_CX] - r, k[K_CY] - r
    x = min(max(x, -lim_x), lim_x)
    y = min(max(y, -lim_y), lim_y)
    ax, ay = abs(x), abs(y)
    if ax > hl and ay < hg + r:
        # Inside a goal: leave by the shorter way, back over the line or out sideways.
        if ax - hl <= hg + r - ay:
            x = math.copysign(hl, x)
        else:
            y = math.copysign(hg + r, y if y != 0.0 else 1.0)
    rob[X, robot], rob[Y, robot] = x, y


def confine(world: World, consts: Consts, robot: int) -> None:
    """Keep ``robot`` on the carpet and out of the goals."""
    _confine(world.rob, consts.k, consts.rr, robot)


@njit(export="b1(f8[:, ::1], f8[::1], f8[::1], i8)")
def _in_own_area(rob: np.ndarray, sgn: np.ndarray, k: np.ndarray, robot: int) -> bool:
    """Whether the centre of ``robot`` is in its own team's penalty area."""
    xt = sgn[robot // 4] * rob[X, robot]
    return -k[K_HL] <= xt <= -k[K_AX] and abs(rob[Y, robot]) <= k[K_AY]


def in_own_area(world: World, consts: Consts, robot: int) -> bool:
    """Whether the centre of ``robot`` is in its own team's penalty area."""
    return bool(_in_own_area(world.rob, world.sgn, consts.k, robot))


@njit(export="void(f8[:, ::1], f8[::1], f8[::1], i8, f8)")
def _keep_out_of_area(rob: np.ndarray, sgn: np.ndarray, k: np.ndarray, robot: int,
                      margin: float) -> None:
    """Move field player ``robot`` to the nearest point just outside its own penalty area."""
    if robot % 4 == 0 or not _in_own_area(rob, sgn, k, robot):
        return
    s = sgn[robot // 4]
    xt, y = s * rob[X, robot], rob[Y, robot]
    to_front = -k[K_AX] + margin - xt
    to_side = k[K_AY] + margin - abs(y)
    if to_front <= to_side:
        rob[X, robot] = s * (-k[K_AX] + margin)
    else:
        rob[Y, robot] = math.copysign(k[K_AY] + margin, y if y != 0.0 else 1.0)


def keep_out_of_area(world: World, consts: Consts, robot: int, margin: float) -> None:
    """Move field player ``robot`` to the nearest point just outside its own penalty area."""
    _keep_out_of_area(world.rob, world.sgn, consts.k, robot, margin)


@njit(export="void(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:, ::1], f8)")
def _settle(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
            sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, margin: float) -> None:
    """Resolve contacts and the field's limits, alternately until nothing moves (≤ 8 rounds).

    A robot held by a limit — the carpet, its own penalty area — pushes its
    neighbour; the held ball follows its holder.
    """
    for _ in range(8):
        moved = _separate(rob, act, ball, ints, k, rr)
        moved = _constrain(rob, act, ball, ints, sgn, k, rr, margin) or moved
        if not moved:
            break
    if ints[HOLDER] >= 0:
        _attach_ball(rob, ball, ints, k, rr)


def settle(world: World, consts: Consts, margin: float) -> None:
    """Resolve contacts and the field's limits (:func:`separate`, :func:`constrain`).

    Alternately until nothing moves; ``margin`` is how far outside its own penalty
    area a field player is put back.
    """
    _settle(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k, consts.rr, margin)
