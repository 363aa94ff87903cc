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
world frame with ``World.sign``.
"""

from __future__ import annotations

import math

from gsscli.configs.models import KickTable
from gsscli.sim.config import BehaviourConfig
from gsscli.sim.dynamics import drive
from gsscli.sim.state import (
    TAU,
    Consts,
    Phase,
    Plan,
    World,
    is_keeper,
    team_of,
    team_robots,
    wrap,
)
from gsscli.strategies.base import Action


def reach_time(world: World, consts: Consts, robot: int, px: float, py: float) -> float:
    """Eq. 8: time for ``robot`` to reach (px, py), turning first (s)."""
    dx, dy = px - world.x[robot], py - world.y[robot]
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return 0.0
    turn = (math.atan2(dy, dx) - world.th[robot] + math.pi) % TAU - math.pi
    return d / consts.speed[robot] + abs(turn) / consts.omega[robot]


def ball_ahead(world: World, consts: Consts, t: float) -> tuple[float, float]:
    """Where the free ball will be after ``t`` seconds of free rolling."""
    s = math.hypot(world.bvx, world.bvy)
    if s <= 0.0 or world.holder >= 0:
        return world.bx, world.by
    t = min(t, s / consts.decel)
    d = (s * t - 0.5 * consts.decel * t * t) / s
    return world.bx + world.bvx * d, world.by + world.bvy * d


def intercept(world: World, consts: Consts, robot: int) -> tuple[float, float, float]:
    """Where ``robot`` can meet the ball and how long it takes (eq. 8 time).

    For a rolling ball two fixed-point rounds of "where will the ball be when I get
    there" (:func:`ball_ahead`) — enough for a decelerating ball, and it makes the
    robot that a pass is meant for the one that goes for it. Inlined (this is the
    hottest function of the simulator); same arithmetic as :func:`reach_time`.
    """
    x, y, th = world.x[robot], world.y[robot], world.th[robot]
    v, om = consts.speed[robot], consts.omega[robot]
    bx, by, bvx, bvy = world.bx, world.by, world.bvx, world.bvy
    moving = world.holder < 0 and (bvx != 0.0 or bvy != 0.0)
    s = math.hypot(bvx, bvy) if moving else 0.0
    px, py, t = bx, by, 0.0
    for k in range(3 if moving else 1):
        if k:
            tt = min(t, s / consts.decel)
            dd = (s * tt - 0.5 * consts.decel * tt * tt) / s
            px, py = bx + bvx * dd, by + bvy * dd
        dx, dy = px - x, py - y
        d = math.hypot(dx, dy)
        if d < 1e-9:
            t = 0.0
        else:
            turn = (math.atan2(dy, dx) - th + math.pi) % TAU - math.pi
            t = d / v + abs(turn) / om
    return px, py, t


def choose_attacker(world: World, consts: Consts, behaviour: BehaviourConfig,
                    team: int) -> tuple[int, float, float]:
    """Return the team's attacker and where it will meet the ball.

    The attacker is a global index; −1 when its goalkeeper holds the ball.
    """
    h = world.holder
    if h >= 0 and team_of(h) == team:
        return (-1 if is_keeper(h) else h), world.bx, world.by
    best, best_t, best_p = -1, math.inf, (world.bx, world.by)
    cur = world.attacker[team]
    cur_t, cur_p = math.inf, best_p
    for i in team_robots(team)[1:]:  # the field players
        if not world.active[i]:
            continue
        px, py, t = intercept(world, consts, i)
        if t < best_t:
            best, best_t, best_p = i, t, (px, py)
        if i == cur:
            cur_t, cur_p = t, (px, py)
    if cur_t < math.inf and cur_t <= best_t + behaviour.role_hysteresis_s:
        return cur, cur_p[0], cur_p[1]
    return best, best_p[0], best_p[1]


def chase(world: World, consts: Consts, robot: int, px: float, py: float) -> None:
    """Walk to (px, py), where the ball can be met, so that it ends at the robot's front."""
    dx, dy = px - world.x[robot], py - world.y[robot]
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return
    stop = consts.robot_r[robot] + consts.ball_r
    heading = math.atan2(dy, dx)
    k = max(d - stop, 0.0) / d
    drive(world, consts, robot, world.x[robot] + dx * k, world.y[robot] + dy * k, heading,
          consts.dt)


def go_to(world: World, consts: Consts, behaviour: BehaviourConfig, robot: int, tx: float,
          ty: float) -> None:
    """Walk to a position (world frame), facing the way when far and the ball when near."""
    dx, dy = tx - world.x[robot], ty - world.y[robot]
    d = math.hypot(dx, dy)
    if d > behaviour.approach_face_dist_m:
        heading = math.atan2(dy, dx)
    else:
        heading = math.atan2(world.by - world.y[robot], world.bx - world.x[robot])
        if d < 0.01 and abs(wrap(heading - world.th[robot])) < 0.05:
            world.vx[robot] = world.vy[robot] = 0.0
            return  # in place: no jitter
    drive(world, consts, robot, tx, ty, heading, consts.dt)


def _outside_area(consts: Consts, behaviour: BehaviourConfig, x: float, y: float,
                  r: float) -> tuple[float, float]:
    """Move a team-frame target out of the own penalty area (with the robot's radius)."""
    if x < -consts.area_x + r + behaviour.area_margin_m and abs(y) < consts.area_y + r:
        x = -consts.area_x + r + behaviour.area_margin_m
    return x, y


def support_spots(consts: Consts, behaviour: BehaviourConfig, bx: float,
                  by: float) -> list[tuple[float, float]]:
    """Team-frame support and defence spots for a ball at (bx, by) (team frame)."""
    r = max(consts.robot_r)
    side = -math.copysign(behaviour.support_side_m, by)
    sx = min(max(bx + behaviour.support_ahead_m, -consts.area_x + r + 0.3),
             consts.half_length - 0.4)
    sy = min(max(side, -consts.half_width + r), consts.half_width - r)
    gx = -consts.half_length
    dx = gx + behaviour.defend_fraction * (bx - gx)
    dy = behaviour.defend_fraction * by
    dx = min(dx, max(bx - 0.3, -consts.half_length + r))
    return [_outside_area(consts, behaviour, sx, sy, r),
            _outside_area(consts, behaviour, dx, dy, r)]


def keeper_wants_ball(world: World, consts: Consts, behaviour: BehaviourConfig, robot: int) -> bool:
    """Tell whether the ball is free (or an opponent's) and in the keeper's area plus a margin."""
    if world.holder >= 0 and team_of(world.holder) == team_of(robot):
        return False
    s = world.sign[team_of(robot)]
    bx, by = s * world.bx, s * world.by
    m = behaviour.keeper_clear_margin_m
    return (bx < -consts.area_x + m and abs(by) < consts.area_y + m
            and bx > -consts.half_length - 0.05)


def keeper(world: World, consts: Consts, behaviour: BehaviourConfig, robot: int) -> None:
    """Guard the line from the own goal's centre to the ball; clear balls in the area."""
    if keeper_wants_ball(world, consts, behaviour, robot):
        px, py, _ = intercept(world, consts, robot)
        chase(world, consts, robot, px, py)
        return
    s = world.sign[team_of(robot)]
    bx, by = s * world.bx, s * world.by
    gx = -consts.half_length
    dx, dy = bx - gx, by
    d = math.hypot(dx, dy)
    kd = behaviour.keeper_distance_m
    tx, ty = (gx + kd, 0.0) if d < 1e-9 else (gx + kd * dx / d, kd * dy / d)
    tx = max(tx, gx + consts.robot_r[robot] * 0.5)
    go_to(world, consts, behaviour, robot, s * tx, s * ty)


def behave(world: World, consts: Consts, behaviour: BehaviourConfig, team: int) -> None:
    """Run one step of the base behaviour for every active robot of ``team`` but the holder.

    The ball holder's plan is run by :func:`execute_plan`. Keeping field players out
    of their own penalty area is done after contacts, by the match loop.
    """
    att, px, py = choose_attacker(world, consts, behaviour, team)
    world.attacker[team] = att
    s = world.sign[team]
    goalkeeper = team_robots(team)[0]
    holder, active = world.holder, world.active
    others = [i for i in team_robots(team)[1:] if active[i] and i != att and i != holder]
    if others:
        spots = support_spots(consts, behaviour, s * world.bx, s * world.by)
        if len(others) == 1:
            # One player left: defend when the ball is in the own half, else support.
            order = [1 if s * world.bx < 0 else 0]
        else:
            p0 = (s * world.x[others[0]], s * world.y[others[0]])
            p1 = (s * world.x[others[1]], s * world.y[others[1]])
            d_keep = math.dist(p0, spots[0]) + math.dist(p1, spots[1])
            d_swap = math.dist(p0, spots[1]) + math.dist(p1, spots[0])
            order = [0, 1] if d_keep <= d_swap else [1, 0]
        for i, k in zip(others, order, strict=False):
            tx, ty = spots[k]
            go_to(world, consts, behaviour, i, s * tx, s * ty)
    if active[goalkeeper] and goalkeeper != holder:
        keeper(world, consts, behaviour, goalkeeper)
    if att >= 0 and att != holder:
        chase(world, consts, att, px, py)


def make_plan(world: World, robot: int, action: Action, kicks: KickTable) -> Plan:
    """Turn a team-frame :class:`Action` into a world-frame :class:`Plan` for ``robot``."""
    s = world.sign[team_of(robot)]
    dx, dy = action.displacement
    names = [k.name for k in kicks.kicks]
    kick = names.index(action.kick) if action.kick in names else -1
    ok = kick >= 0 and all(map(math.isfinite, (dx, dy, action.rotation)))
    if not ok:
        # The strategy found no feasible kick: hold and let the referee call it.
        return Plan(robot, world.bx, world.by, world.th[robot], -1, action, phase=Phase.HOLD)
    return Plan(robot, world.bx + s * dx, world.by + s * dy,
                wrap(world.th[robot] + action.rotation), kick, action)


def clearance(world: World, consts: Consts, robot: int, kicks: KickTable) -> Action:
    """Return the keeper's plain clearance: turn away from the own goal, longest kick."""
    s = world.sign[team_of(robot)]
    longest = max(kicks.kicks, key=lambda k: k.mu_r)
    # From the own goal's centre to the ball:
    away = math.atan2(world.by, world.bx + s * consts.half_length)
    rot = wrap(away - longest.mu_theta - world.th[robot])
    return Action(displacement=(0.0, 0.0), rotation=rot, kick=longest.name)


def execute_plan(world: World, consts: Consts, budget: float) -> bool:
    """Advance the holder's plan by ``budget`` seconds; True when it is time to kick.

    Dribbling moves robot and ball together at v_R (omnidirectional walk), the turn
    pivots the robot about the ball at ω_R, so an unobstructed plan takes exactly
    the dribbling time t_d of eq. 20.
    """
    p = world.plan
    i = world.holder
    if p is None or i < 0:
        return False
    x0, y0 = world.x[i], world.y[i]
    if p.phase is Phase.DRIBBLE:
        dx, dy = p.spot_x - world.bx, p.spot_y - world.by
        d = math.hypot(dx, dy)
        step = min(d, consts.speed[i] * budget)
        if d > 1e-12:
            world.x[i] += dx / d * step
            world.y[i] += dy / d * step
            world.bx += dx / d * step
            world.by += dy / d * step
        if step >= d - 1e-9:
            p.phase = Phase.PIVOT
            budget -= step / consts.speed[i]
        else:
            budget = 0.0
    if p.phase is Phase.PIVOT and budget > 0.0:
        err = wrap(p.heading - world.th[i])
        turn = min(abs(err), consts.omega[i] * budget)
        th = wrap(world.th[i] + math.copysign(turn, err))
        reach = consts.robot_r[i] + consts.ball_r
        world.th[i] = th
        world.x[i] = world.bx - reach * math.cos(th)
        world.y[i] = world.by - reach * math.sin(th)
        if turn >= abs(err) - 1e-9:
            p.phase = Phase.KICK
    world.vx[i] = (world.x[i] - x0) / consts.dt
    world.vy[i] = (world.y[i] - y0) / consts.dt
    return p.phase is Phase.KICK
