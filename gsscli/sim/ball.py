r"""The free ball: it rolls with constant deceleration, bounces, and can be taken or kicked.

A kick of distance r starts the ball at :math:`\sqrt{2 a r}`; integrated exactly per
step it stops at r when nothing is in the way. It bounces (restitution e, relative to
the obstacle's velocity) off robots and the goal posts, found by a swept-circle test
so that it cannot tunnel through a post in one step; with the referee's goal/out
rules off the carpet edge acts as a wall. Compiled like the rest of the step
(:mod:`gsscli.sim.jit`); :mod:`gsscli.sim.dynamics` re-exports the World-level
functions.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.sim.jit import hypot, njit
from gsscli.sim.state import (
    BVX,
    BVY,
    BX,
    BY,
    HOLDER,
    IMMUNE,
    K_BALL_R,
    K_CX,
    K_CY,
    K_DECEL,
    K_DT,
    K_E_POST,
    K_E_ROBOT,
    K_HG,
    K_HL,
    K_TAKE_COS,
    K_TAKE_MARGIN,
    K_TAKE_SPEED,
    LAST_TOUCH,
    N_ROBOTS,
    NO_TAKE,
    RADIUS,
    TH,
    VX,
    VY,
    Consts,
    World,
    X,
    Y,
)


@njit
def _bounce(ball: np.ndarray, nx: float, ny: float, ovx: float, ovy: float,
            restitution: float) -> None:
    """Reflect the ball's velocity relative to an obstacle moving at (ovx, ovy)."""
    vn = (ball[BVX] - ovx) * nx + (ball[BVY] - ovy) * ny
    if vn < 0.0:
        ball[BVX] -= (1.0 + restitution) * vn * nx
        ball[BVY] -= (1.0 + restitution) * vn * ny


@njit
def _push_ball(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
               k: np.ndarray, rr: np.ndarray) -> None:
    """Let robots that walked into the free ball push it out of their disc.

    They kick it along with their own velocity; each contact is a touch.
    """
    for j in range(N_ROBOTS):
        if not act[j] or j == ints[IMMUNE]:
            continue
        dx, dy = ball[BX] - rob[X, j], ball[BY] - rob[Y, j]
        dmin = rr[RADIUS, j] + k[K_BALL_R]
        d2 = dx * dx + dy * dy
        if d2 >= dmin * dmin:
            continue
        d = math.sqrt(d2)
        if d < 1e-9:
            dx, dy, d = math.cos(rob[TH, j]), math.sin(rob[TH, j]), 1.0
        nx, ny = dx / d, dy / d
        ball[BX], ball[BY] = rob[X, j] + nx * dmin, rob[Y, j] + ny * dmin
        _bounce(ball, nx, ny, rob[VX, j], rob[VY, j], k[K_E_ROBOT])
        ints[LAST_TOUCH] = j


@njit(export="void(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[:, ::1], f8[:, ::1])")
def _roll_ball(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
               k: np.ndarray, rr: np.ndarray, posts: np.ndarray) -> None:
    """Advance the free ball by one step (see :func:`roll_ball`)."""
    _release_immune(rob, ball, ints, k, rr)
    _push_ball(rob, act, ball, ints, k, rr)
    s = hypot(ball[BVX], ball[BVY])
    if s <= 0.0:
        return
    y_start = ball[BY]
    _roll(rob, act, ball, ints, k, rr, posts, s)
    if abs(ball[BX]) > k[K_HL]:
        _goal_walls(ball, k, y_start)
    _carpet_walls(ball, k)


def roll_ball(world: World, consts: Consts) -> None:
    """Advance the free ball by one step: constant deceleration, swept bounces."""
    _roll_ball(world.rob, world.act, world.ball, world.ints, consts.k, consts.rr,
               consts.post_xyr)


@njit
def _release_immune(rob: np.ndarray, ball: np.ndarray, ints: np.ndarray, k: np.ndarray,
                    rr: np.ndarray) -> None:
    """End the kicker's immunity once the ball is clear of its disc (by 1 mm)."""
    j = ints[IMMUNE]
    if j >= 0:
        clear = rr[RADIUS, j] + k[K_BALL_R] + 1e-3
        if (ball[BX] - rob[X, j]) ** 2 + (ball[BY] - rob[Y, j]) ** 2 > clear * clear:
            ints[IMMUNE] = -1


@njit
def _roll(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray, k: np.ndarray,
          rr: np.ndarray, posts: np.ndarray, s: float) -> None:
    """Roll the ball at speed ``s`` (m/s) for one step, bouncing off what it hits.

    The obstacles are the active robots but the kicker while the ball is inside its
    disc, then the posts; ``_first_hit`` finds the first one met.
    """
    a, tau = k[K_DECEL], k[K_DT]
    for _ in range(4):  # at most a few bounces in one step
        ux, uy = ball[BVX] / s, ball[BVY] / s
        s_end = s - a * tau
        dist = (s + s_end) * 0.5 * tau if s_end > 0.0 else s * s / (2.0 * a)
        hit_f, hit = _first_hit(ball[BX], ball[BY], ux, uy, dist, rob, act, ints, k, rr, posts)
        if hit < 0 or hit_f > 1.0:
            ball[BX] += ux * dist
            ball[BY] += uy * dist
            s = max(s_end, 0.0)
            ball[BVX], ball[BVY] = ux * s, uy * s
            break
        ox, oy, rho = _obstacle(rob, k, rr, posts, hit)
        travel = hit_f * dist
        ball[BX] += ux * travel
        ball[BY] += uy * travel
        s_c = math.sqrt(max(s * s - 2.0 * a * travel, 0.0))
        tau -= (s - s_c) / a
        ball[BVX], ball[BVY] = ux * s_c, uy * s_c
        nx, ny = (ball[BX] - ox) / rho, (ball[BY] - oy) / rho
        if hit < N_ROBOTS:
            _bounce(ball, nx, ny, rob[VX, hit], rob[VY, hit], k[K_E_ROBOT])
            ints[LAST_TOUCH] = hit
        else:
            _bounce(ball, nx, ny, 0.0, 0.0, k[K_E_POST])
        s = hypot(ball[BVX], ball[BVY])
        if s <= 1e-9 or tau <= 1e-9:
            break


@njit
def _obstacle(rob: np.ndarray, k: np.ndarray, rr: np.ndarray, posts: np.ndarray,
              o: int) -> tuple[float, float, float]:
    """Return disc ``o`` the ball can hit: x, y, contact radius; robots 0 … 7, then posts.

    Read afresh at each bounce: nothing a bounce changes moves a disc (no allocation
    in a step).
    """
    if o < N_ROBOTS:
        return rob[X, o], rob[Y, o], rr[RADIUS, o] + k[K_BALL_R]
    p = o - N_ROBOTS
    return posts[p, 0], posts[p, 1], posts[p, 2]


@njit
def _first_hit(bx: float, by: float, ux: float, uy: float, dist: float, rob: np.ndarray,
               act: np.ndarray, ints: np.ndarray, k: np.ndarray, rr: np.ndarray,
               posts: np.ndarray) -> tuple[float, int]:
    """Find the first obstacle the ball at (bx, by) meets rolling ``dist`` m along (ux, uy).

    The obstacles (:func:`_obstacle`) are the active robots but the immune kicker, then
    the posts, in that order. Returns the fraction of ``dist`` travelled before the
    contact (2.0 and −1 when none is in reach) and the obstacle hit (a swept-circle test).
    """
    hit_f, hit = 2.0, -1
    for o in range(N_ROBOTS + len(posts)):
        if o < N_ROBOTS and (not act[o] or o == ints[IMMUNE]):
            continue
        ox, oy, rho = _obstacle(rob, k, rr, posts, o)
        mx, my = bx - ox, by - oy
        reach = dist + rho
        mm = mx * mx + my * my
        if mm > reach * reach:
            continue
        bq = mx * ux + my * uy  # half of the linear coefficient, per unit distance
        if bq >= 0.0:
            continue  # moving away
        cq = mm - rho * rho
        disc = bq * bq - cq
        if disc < 0.0:
            continue
        f = (-bq - math.sqrt(disc)) / dist if cq > 0.0 else 0.0
        if f < hit_f:
            hit_f, hit = f, o
    return hit_f, hit


@njit
def _goal_walls(ball: np.ndarray, k: np.ndarray, y_start: float) -> None:
    """Reflect the ball off a goal's side walls (y = ±w/2) behind its goal line.

    From inside and outside (reached only with goal/out rules off: otherwise play
    stops when the ball crosses the line).
    """
    inside = k[K_HG] - k[K_BALL_R]
    outside = k[K_HG] + k[K_BALL_R]
    was_in = abs(y_start) < k[K_HG]
    ay = abs(ball[BY])
    if was_in and ay > inside:
        ball[BY] = math.copysign(2 * inside - ay, ball[BY])
        ball[BVY] = -ball[BVY] * k[K_E_POST]
    elif not was_in and ay < outside:
        ball[BY] = math.copysign(2 * outside - ay, ball[BY] if ball[BY] != 0.0 else y_start)
        ball[BVY] = -ball[BVY] * k[K_E_POST]


@njit
def _carpet_walls(ball: np.ndarray, k: np.ndarray) -> None:
    """Reflect the ball at the carpet's edge (reached only with goal/out rules off)."""
    lx, ly = k[K_CX] - k[K_BALL_R], k[K_CY] - k[K_BALL_R]
    if abs(ball[BX]) > lx:
        ball[BX] = math.copysign(2 * lx - abs(ball[BX]), ball[BX])
        ball[BVX] = -ball[BVX] * k[K_E_POST]
    if abs(ball[BY]) > ly:
        ball[BY] = math.copysign(2 * ly - abs(ball[BY]), ball[BY])
        ball[BVY] = -ball[BVY] * k[K_E_POST]


def launch(world: World, consts: Consts, robot: int, r: float, angle: float) -> None:
    """Kick: the ball leaves ``robot``'s front at sqrt(2 a r) along ``angle`` (world)."""
    v0 = math.sqrt(2.0 * consts.decel * max(r, 0.0))
    world.bvx, world.bvy = v0 * math.cos(angle), v0 * math.sin(angle)
    world.holder = -1
    world.plan = None
    world.immune = robot  # a side or back kick passes through the kicker's own disc
    world.last_touch = robot
    world.rob[NO_TAKE, robot] = world.t + consts.kick_cooldown


@njit
def _take_candidate(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                    k: np.ndarray, rr: np.ndarray, t: float) -> int:
    """Find the robot that takes the free, slow ball now (−1: none).

    The nearest active robot with the ball at its front (within ``take_margin_m`` of
    contact and ``take_angle_deg`` of its heading), not in its kick cooldown, not the
    kicker the ball is still passing through.
    """
    if ints[HOLDER] >= 0 or hypot(ball[BVX], ball[BVY]) > k[K_TAKE_SPEED]:
        return -1
    best, best_d = -1, math.inf
    for i in range(N_ROBOTS):
        if not act[i] or t < rob[NO_TAKE, i] or i == ints[IMMUNE]:
            continue
        dx, dy = ball[BX] - rob[X, i], ball[BY] - rob[Y, i]
        d = hypot(dx, dy)
        if d > rr[RADIUS, i] + k[K_BALL_R] + k[K_TAKE_MARGIN] or d < 1e-12:
            continue
        if (dx * math.cos(rob[TH, i]) + dy * math.sin(rob[TH, i])) / d < k[K_TAKE_COS]:
            continue
        if d < best_d:
            best, best_d = i, d
    return best
