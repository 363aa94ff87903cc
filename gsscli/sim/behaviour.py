"""The base behaviour every team runs: roles, positioning, goalkeeper, ball holding.

Only what a robot does *with* the ball comes from the team's strategy; everything
here is shared, as in the paper's experiment (both teams ran the same UChile code
but for the strategy module):

- **Roles.** Of a team's field players, the one with the smallest eq. 8 time to the
  ball is the *attacker* (it keeps the role unless another is faster by
  ``role_hysteresis_s``, so roles do not flicker); of the others the one nearer the
  support spot supports, the other defends.
- **Attacker** walks to the ball (to where a rolling ball will be when it gets
  there), turning first so that the ball arrives at its front.
- **Supporter** waits ahead of the ball on the far side; **defender** stands on the
  line from the own goal to the ball, outside the own penalty area.
- **Goalkeeper** keeps on the line from its goal's centre to the ball and goes for
  a ball inside its penalty area (then its team's strategy, or a plain clearance,
  decides the kick).
- Field players never walk into their own penalty area (the illegal defender rule).

Targets are computed in the team's own frame (attacking +x) and turned into the
world frame with ``World.sign``. All of it runs once per step for 8 robots, so it is
compiled (:mod:`gsscli.sim.jit`) over the world's arrays: :func:`step_robots` is one
call per step; what a strategy decides (:func:`make_plan`) stays Python, and the
holder's plan is executed by :mod:`gsscli.sim.plan`.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.configs.models import KickTable
from gsscli.sim.ball import _roll_ball, _take_candidate
from gsscli.sim.dynamics import _drive, _wrap
from gsscli.sim.jit import hypot, njit
from gsscli.sim.state import (
    ATT0,
    BVX,
    BVY,
    BX,
    BY,
    HOLDER,
    K_AREA_MARGIN,
    K_AX,
    K_AY,
    K_BALL_R,
    K_DECEL,
    K_DEFEND_FRAC,
    K_DT,
    K_FACE_DIST,
    K_HL,
    K_HW,
    K_KEEPER_DIST,
    K_KEEPER_MARGIN,
    K_MAX_R,
    K_ROLE_HYST,
    K_SUPPORT_AHEAD,
    K_SUPPORT_SIDE,
    N_TEAM,
    OMEGA,
    RADIUS,
    SPEED,
    TAU,
    TH,
    VX,
    VY,
    Consts,
    Phase,
    Plan,
    World,
    X,
    Y,
    team_of,
    wrap,
)
from gsscli.strategies.base import Action


def reach_time(world: World, consts: Consts, robot: int, px: float, py: float) -> float:
    """Eq. 8: time for ``robot`` to reach (px, py), turning first (s)."""
    return float(_reach_time(world.rob, consts.rr, robot, px, py))


@njit(export="f8(f8[:, ::1], f8[:, ::1], i8, f8, f8)")
def _reach_time(rob: np.ndarray, rr: np.ndarray, robot: int, px: float, py: float) -> float:
    """Eq. 8 (see :func:`reach_time`)."""
    dx, dy = px - rob[X, robot], py - rob[Y, robot]
    d = hypot(dx, dy)
    if d < 1e-9:
        return 0.0
    turn = (math.atan2(dy, dx) - rob[TH, robot] + math.pi) % TAU - math.pi
    return d / rr[SPEED, robot] + abs(turn) / rr[OMEGA, robot]


@njit
def _ball_speed(ball: np.ndarray, ints: np.ndarray) -> float:
    """Return the free ball's speed (m/s): 0.0 when it is held or at rest."""
    bvx, bvy = ball[BVX], ball[BVY]
    return hypot(bvx, bvy) if ints[HOLDER] < 0 and (bvx != 0.0 or bvy != 0.0) else 0.0


@njit
def _intercept(rob: np.ndarray, ball: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int,
               speed: float) -> tuple[float, float, float]:
    """Where ``robot`` can meet the ball and how long it takes (eq. 8 time).

    ``speed``: :func:`_ball_speed` (once a step: the behaviour moves no ball). For a
    rolling ball two fixed-point rounds of "where will the ball be when I get there"
    — enough for a decelerating ball, and it makes the robot that a pass is meant for
    the one that goes for it.
    """
    x, y, th = rob[X, robot], rob[Y, robot], rob[TH, robot]
    v, om = rr[SPEED, robot], rr[OMEGA, robot]
    bx, by, bvx, bvy = ball[BX], ball[BY], ball[BVX], ball[BVY]
    decel = k[K_DECEL]
    px, py, t = bx, by, 0.0
    for r in range(3 if speed > 0.0 else 1):
        if r:
            tt = min(t, speed / decel)
            dd = (speed * tt - 0.5 * decel * tt * tt) / speed
            px, py = bx + bvx * dd, by + bvy * dd
        dx, dy = px - x, py - y
        d = hypot(dx, dy)
        if d < 1e-9:
            t = 0.0
        else:
            turn = (math.atan2(dy, dx) - th + math.pi) % TAU - math.pi
            t = d / v + abs(turn) / om  # eq. 8
    return px, py, t


@njit
def _choose_attacker(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                     k: np.ndarray, rr: np.ndarray, team: int, speed: float
                     ) -> tuple[int, float, float]:
    """Return the team's attacker and where it will meet the ball.

    The attacker is the field player with the smallest eq. 8 time to the ball, unless
    the current one is within ``role_hysteresis_s`` of it; a global index, −1 when its
    goalkeeper holds the ball.
    """
    h = ints[HOLDER]
    if h >= 0 and h // N_TEAM == team:
        return (-1 if h % N_TEAM == 0 else h), ball[BX], ball[BY]
    best, best_t, best_px, best_py = -1, math.inf, ball[BX], ball[BY]
    cur = ints[ATT0 + team]
    cur_t, cur_px, cur_py = math.inf, best_px, best_py
    for i in range(team * N_TEAM + 1, (team + 1) * N_TEAM):  # the field players
        if not act[i]:
            continue
        px, py, t = _intercept(rob, ball, k, rr, i, speed)
        if t < best_t:
            best, best_t, best_px, best_py = i, t, px, py
        if i == cur:
            cur_t, cur_px, cur_py = t, px, py
    if cur_t < math.inf and cur_t <= best_t + k[K_ROLE_HYST]:
        return cur, cur_px, cur_py
    return best, best_px, best_py


@njit
def _chase(rob: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int, px: float,
           py: float) -> None:
    """Walk to (px, py), where the ball can be met, so that it ends at the robot's front."""
    dx, dy = px - rob[X, robot], py - rob[Y, robot]
    d = hypot(dx, dy)
    if d < 1e-9:
        return
    stop = rr[RADIUS, robot] + k[K_BALL_R]
    heading = math.atan2(dy, dx)
    f = max(d - stop, 0.0) / d
    _drive(rob, k, rr, robot, rob[X, robot] + dx * f, rob[Y, robot] + dy * f, heading, k[K_DT])


@njit
def _go_to(rob: np.ndarray, ball: np.ndarray, k: np.ndarray, rr: np.ndarray, robot: int,
           tx: float, ty: float) -> None:
    """Walk to a position (world frame), facing the way when far and the ball when near."""
    dx, dy = tx - rob[X, robot], ty - rob[Y, robot]
    d = hypot(dx, dy)
    if d > k[K_FACE_DIST]:
        heading = math.atan2(dy, dx)
    else:
        heading = math.atan2(ball[BY] - rob[Y, robot], ball[BX] - rob[X, robot])
        if d < 0.01 and abs(_wrap(heading - rob[TH, robot])) < 0.05:
            rob[VX, robot] = 0.0
            rob[VY, robot] = 0.0
            return  # in place: no jitter
    _drive(rob, k, rr, robot, tx, ty, heading, k[K_DT])


@njit
def _outside_area(k: np.ndarray, x: float, y: float, r: float) -> tuple[float, float]:
    """Move a team-frame target out of the own penalty area (with the robot's radius)."""
    if x < -k[K_AX] + r + k[K_AREA_MARGIN] and abs(y) < k[K_AY] + r:
        x = -k[K_AX] + r + k[K_AREA_MARGIN]
    return x, y


@njit
def _support_spots(k: np.ndarray, bx: float, by: float) -> tuple[float, float, float, float]:
    """Team-frame support and defence spots (sx, sy, dx, dy) for a ball at (bx, by)."""
    r = k[K_MAX_R]
    hl, hw = k[K_HL], k[K_HW]
    side = -math.copysign(k[K_SUPPORT_SIDE], by)
    sx = min(max(bx + k[K_SUPPORT_AHEAD], -k[K_AX] + r + 0.3), hl - 0.4)
    sy = min(max(side, -hw + r), hw - r)
    gx = -hl
    dx = gx + k[K_DEFEND_FRAC] * (bx - gx)
    dy = k[K_DEFEND_FRAC] * by
    dx = min(dx, max(bx - 0.3, -hl + r))
    sx, sy = _outside_area(k, sx, sy, r)
    dx, dy = _outside_area(k, dx, dy, r)
    return sx, sy, dx, dy


@njit
def _keeper_wants_ball(ball: np.ndarray, ints: np.ndarray, sgn: np.ndarray, k: np.ndarray,
                       robot: int) -> bool:
    """Tell whether the ball is free (or an opponent's) and in the keeper's area plus a margin."""
    h = ints[HOLDER]
    if h >= 0 and h // N_TEAM == robot // N_TEAM:
        return False
    s = sgn[robot // N_TEAM]
    bx, by = s * ball[BX], s * ball[BY]
    m = k[K_KEEPER_MARGIN]
    return bx < -k[K_AX] + m and abs(by) < k[K_AY] + m and bx > -k[K_HL] - 0.05


@njit
def _keeper(rob: np.ndarray, ball: np.ndarray, ints: np.ndarray, sgn: np.ndarray,
            k: np.ndarray, rr: np.ndarray, robot: int, speed: float) -> None:
    """Guard the line from the own goal's centre to the ball; clear balls in the area.

    ``speed``: the ball's speed (:func:`_ball_speed`).
    """
    if _keeper_wants_ball(ball, ints, sgn, k, robot):
        px, py, _ = _intercept(rob, ball, k, rr, robot, speed)
        _chase(rob, k, rr, robot, px, py)
        return
    s = sgn[robot // N_TEAM]
    bx, by = s * ball[BX], s * ball[BY]
    gx = -k[K_HL]
    dx, dy = bx - gx, by
    d = hypot(dx, dy)
    kd = k[K_KEEPER_DIST]
    if d < 1e-9:
        tx, ty = gx + kd, 0.0
    else:
        tx, ty = gx + kd * dx / d, kd * dy / d
    tx = max(tx, gx + rr[RADIUS, robot] * 0.5)
    _go_to(rob, ball, k, rr, robot, s * tx, s * ty)


@njit
def _others(act: np.ndarray, goalkeeper: int, att: int, holder: int) -> tuple[int, int, int]:
    """Find the team's active field players but the attacker and the holder, in index order.

    Returns the first two (−1 where there are fewer; at most two are placed) and how
    many: scalars, not an array, so that a step allocates nothing.
    """
    o0, o1, n = -1, -1, 0
    for i in range(goalkeeper + 1, goalkeeper + N_TEAM):
        if act[i] and i != att and i != holder:
            if n == 0:
                o0 = i
            elif n == 1:
                o1 = i
            n += 1
    return o0, o1, n


@njit
def _behave(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
            sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, team: int, speed: float) -> None:
    """Run one step of the base behaviour for every active robot of ``team`` but the holder.

    The attacker chases; of the others (at most two are placed) the pair of support
    and defence spots with the shorter total walk is taken, a lone one defends when
    the ball is in the own half; the keeper keeps its line. ``speed``: the ball's speed
    (:func:`_ball_speed`).
    """
    att, px, py = _choose_attacker(rob, act, ball, ints, k, rr, team, speed)
    ints[ATT0 + team] = att
    s = sgn[team]
    goalkeeper = team * N_TEAM
    holder = ints[HOLDER]
    o0, o1, n = _others(act, goalkeeper, att, holder)
    if n:
        sx, sy, dx, dy = _support_spots(k, s * ball[BX], s * ball[BY])
        if n == 1:
            # One player left: defend when the ball is in the own half, else support.
            if s * ball[BX] < 0:
                _go_to(rob, ball, k, rr, o0, s * dx, s * dy)
            else:
                _go_to(rob, ball, k, rr, o0, s * sx, s * sy)
        else:
            p0x, p0y = s * rob[X, o0], s * rob[Y, o0]
            p1x, p1y = s * rob[X, o1], s * rob[Y, o1]
            d_keep = hypot(p0x - sx, p0y - sy) + hypot(p1x - dx, p1y - dy)
            d_swap = hypot(p0x - dx, p0y - dy) + hypot(p1x - sx, p1y - sy)
            if d_keep <= d_swap:
                _go_to(rob, ball, k, rr, o0, s * sx, s * sy)
                _go_to(rob, ball, k, rr, o1, s * dx, s * dy)
            else:
                _go_to(rob, ball, k, rr, o0, s * dx, s * dy)
                _go_to(rob, ball, k, rr, o1, s * sx, s * sy)
    if act[goalkeeper] and goalkeeper != holder:
        _keeper(rob, ball, ints, sgn, k, rr, goalkeeper, speed)
    if att >= 0 and att != holder:
        _chase(rob, k, rr, att, px, py)


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:, ::1], "
             "f8[:, ::1], f8)")
def _step_robots(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                 sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, posts: np.ndarray,
                 t: float) -> int:
    """One step of everything but the holder: both teams' behaviour, then the free ball.

    Returns the robot that takes the ball now (−1: none), which the match loop then
    gives to its team's strategy.
    """
    speed = _ball_speed(ball, ints)
    _behave(rob, act, ball, ints, sgn, k, rr, 0, speed)
    _behave(rob, act, ball, ints, sgn, k, rr, 1, speed)
    if ints[HOLDER] >= 0:
        return -1
    _roll_ball(rob, act, ball, ints, k, rr, posts)
    return _take_candidate(rob, act, ball, ints, k, rr, t)


def step_robots(world: World, consts: Consts) -> int:
    """Run :func:`_step_robots` on ``world``: behaviour of both teams, the free ball rolls.

    Returns the robot that can take the ball now (−1: none).
    """
    return int(_step_robots(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                            consts.rr, consts.post_xyr, world.t))


def make_plan(world: World, robot: int, action: Action, kicks: KickTable,
              kick_time_s: float = 0.0) -> Plan:
    """Turn a team-frame :class:`Action` into a world-frame :class:`Plan` for ``robot``.

    The kick keeps the kicker busy for its ``duration_s``, else ``kick_time_s``.
    """
    s = world.sign[team_of(robot)]
    dx, dy = action.displacement
    names = [k.name for k in kicks.kicks]
    kick = names.index(action.kick) if action.kick in names else -1
    ok = kick >= 0 and all(map(math.isfinite, (dx, dy, action.rotation)))
    if not ok:
        # The strategy found no feasible kick: hold and let the referee call it.
        return Plan(robot, world.bx, world.by, world.th[robot], -1, action, phase=Phase.HOLD)
    busy = kicks.kicks[kick].duration_s
    return Plan(robot, world.bx + s * dx, world.by + s * dy,
                wrap(world.th[robot] + action.rotation), kick, action,
                kick_s=kick_time_s if busy is None else busy)


def clearance(world: World, consts: Consts, robot: int, kicks: KickTable) -> Action:
    """Return the keeper's plain clearance: turn away from the own goal, longest kick."""
    s = world.sign[team_of(robot)]
    longest = max(kicks.kicks, key=lambda k: k.mu_r)
    # From the own goal's centre to the ball:
    away = math.atan2(world.by, world.bx + s * consts.half_length)
    rot = wrap(away - longest.mu_theta - world.th[robot])
    return Action(displacement=(0.0, 0.0), rotation=rot, kick=longest.name)
