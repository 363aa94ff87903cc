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
from gsscli.sim.state import N_TEAM, TAU, Consts, Plan, World, is_keeper, wrap
from gsscli.strategies.base import Action


def reach_time(w: World, c: Consts, i: int, px: float, py: float) -> float:
    """Eq. 8: time for robot ``i`` to reach (px, py), turning first (s)."""
    dx, dy = px - w.x[i], py - w.y[i]
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return 0.0
    turn = (math.atan2(dy, dx) - w.th[i] + math.pi) % TAU - math.pi
    return d / c.speed[i] + abs(turn) / c.omega[i]


def ball_ahead(w: World, c: Consts, t: float) -> tuple[float, float]:
    """Where the free ball will be after ``t`` seconds of free rolling."""
    s = math.hypot(w.bvx, w.bvy)
    if s <= 0.0 or w.holder >= 0:
        return w.bx, w.by
    t = min(t, s / c.decel)
    d = (s * t - 0.5 * c.decel * t * t) / s
    return w.bx + w.bvx * d, w.by + w.bvy * d


def intercept(w: World, c: Consts, i: int) -> tuple[float, float, float]:
    """Where robot ``i`` can meet the ball and how long it takes (eq. 8 time).

    For a rolling ball two fixed-point rounds of "where will the ball be when I get
    there" (:func:`ball_ahead`) — enough for a decelerating ball, and it makes the
    robot that a pass is meant for the one that goes for it. Inlined (this is the
    hottest function of the simulator); same arithmetic as :func:`reach_time`.
    """
    x, y, th = w.x[i], w.y[i], w.th[i]
    v, om = c.speed[i], c.omega[i]
    bx, by, bvx, bvy = w.bx, w.by, w.bvx, w.bvy
    moving = w.holder < 0 and (bvx != 0.0 or bvy != 0.0)
    s = math.hypot(bvx, bvy) if moving else 0.0
    px, py, t = bx, by, 0.0
    for k in range(3 if moving else 1):
        if k:
            tt = min(t, s / c.decel)
            dd = (s * tt - 0.5 * c.decel * tt * tt) / s
            px, py = bx + bvx * dd, by + bvy * dd
        dx, dy = px - x, py - y
        d = math.hypot(dx, dy)
        if d < 1e-9:
            t = 0.0
        else:
            turn = (math.atan2(dy, dx) - th + math.pi) % TAU - math.pi
            t = d / v + abs(turn) / om
    return px, py, t


def choose_attacker(w: World, c: Consts, b: BehaviourConfig,
                    team: int) -> tuple[int, float, float]:
    """The team's attacker (global index; −1 when its goalkeeper holds the ball) and
    where it will meet the ball."""
    h = w.holder
    if h >= 0 and h // N_TEAM == team:
        return (-1 if is_keeper(h) else h), w.bx, w.by
    best, best_t, best_p = -1, math.inf, (w.bx, w.by)
    cur = w.attacker[team]
    cur_t, cur_p = math.inf, best_p
    base = team * N_TEAM
    for i in range(base + 1, base + N_TEAM):
        if not w.active[i]:
            continue
        px, py, t = intercept(w, c, i)
        if t < best_t:
            best, best_t, best_p = i, t, (px, py)
        if i == cur:
            cur_t, cur_p = t, (px, py)
    if cur_t < math.inf and cur_t <= best_t + b.role_hysteresis_s:
        return cur, cur_p[0], cur_p[1]
    return best, best_p[0], best_p[1]


def chase(w: World, c: Consts, i: int, px: float, py: float) -> None:
    """Walk to (px, py), where the ball can be met, so that it ends at the robot's front."""
    dx, dy = px - w.x[i], py - w.y[i]
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return
    stop = c.robot_r[i] + c.ball_r
    heading = math.atan2(dy, dx)
    k = max(d - stop, 0.0) / d
    drive(w, c, i, w.x[i] + dx * k, w.y[i] + dy * k, heading, c.dt)


def go_to(w: World, c: Consts, b: BehaviourConfig, i: int, tx: float, ty: float) -> None:
    """Walk to a position (world frame), facing the way when far and the ball when near."""
    dx, dy = tx - w.x[i], ty - w.y[i]
    d = math.hypot(dx, dy)
    if d > b.approach_face_dist_m:
        heading = math.atan2(dy, dx)
    else:
        heading = math.atan2(w.by - w.y[i], w.bx - w.x[i])
        if d < 0.01 and abs(wrap(heading - w.th[i])) < 0.05:
            w.vx[i] = w.vy[i] = 0.0
            return  # in place: no jitter
    drive(w, c, i, tx, ty, heading, c.dt)


def _outside_area(c: Consts, b: BehaviourConfig, x: float, y: float,
                  r: float) -> tuple[float, float]:
    """A team-frame target moved out of the own penalty area (with the robot's radius)."""
    if x < -c.area_x + r + b.area_margin_m and abs(y) < c.area_y + r:
        x = -c.area_x + r + b.area_margin_m
    return x, y


def support_spots(c: Consts, b: BehaviourConfig, bx: float, by: float) -> list[tuple[float, float]]:
    """Team-frame support and defence spots for a ball at (bx, by) (team frame)."""
    r = max(c.robot_r)
    side = -math.copysign(b.support_side_m, by)
    sx = min(max(bx + b.support_ahead_m, -c.area_x + r + 0.3), c.half_length - 0.4)
    sy = min(max(side, -c.half_width + r), c.half_width - r)
    gx = -c.half_length
    dx = gx + b.defend_fraction * (bx - gx)
    dy = b.defend_fraction * by
    dx = min(dx, max(bx - 0.3, -c.half_length + r))
    return [_outside_area(c, b, sx, sy, r), _outside_area(c, b, dx, dy, r)]


def keeper_wants_ball(w: World, c: Consts, b: BehaviourConfig, i: int) -> bool:
    """The ball is free (or an opponent's) and inside the keeper's area plus a margin."""
    if w.holder >= 0 and w.holder // N_TEAM == i // N_TEAM:
        return False
    s = w.sign[i // N_TEAM]
    bx, by = s * w.bx, s * w.by
    m = b.keeper_clear_margin_m
    return bx < -c.area_x + m and abs(by) < c.area_y + m and bx > -c.half_length - 0.05


def keeper(w: World, c: Consts, b: BehaviourConfig, i: int) -> None:
    """Guard the line from the own goal's centre to the ball; clear balls in the area."""
    if keeper_wants_ball(w, c, b, i):
        px, py, _ = intercept(w, c, i)
        chase(w, c, i, px, py)
        return
    s = w.sign[i // N_TEAM]
    bx, by = s * w.bx, s * w.by
    gx = -c.half_length
    dx, dy = bx - gx, by
    d = math.hypot(dx, dy)
    kd = b.keeper_distance_m
    tx, ty = (gx + kd, 0.0) if d < 1e-9 else (gx + kd * dx / d, kd * dy / d)
    tx = max(tx, gx + c.robot_r[i] * 0.5)
    go_to(w, c, b, i, s * tx, s * ty)


def behave(w: World, c: Consts, b: BehaviourConfig, team: int) -> None:
    """One step of the base behaviour for every active robot of ``team`` except the
    ball holder (whose plan :func:`execute_plan` runs). Keeping field players out of
    their own penalty area is done after contacts, by the match loop."""
    att, px, py = choose_attacker(w, c, b, team)
    w.attacker[team] = att
    s = w.sign[team]
    base = team * N_TEAM
    holder, active = w.holder, w.active
    others = [i for i in range(base + 1, base + N_TEAM)
              if active[i] and i != att and i != holder]
    if others:
        spots = support_spots(c, b, s * w.bx, s * w.by)
        if len(others) == 1:
            # One player left: defend when the ball is in the own half, else support.
            order = [1 if s * w.bx < 0 else 0]
        else:
            p0 = (s * w.x[others[0]], s * w.y[others[0]])
            p1 = (s * w.x[others[1]], s * w.y[others[1]])
            d_keep = math.dist(p0, spots[0]) + math.dist(p1, spots[1])
            d_swap = math.dist(p0, spots[1]) + math.dist(p1, spots[0])
            order = [0, 1] if d_keep <= d_swap else [1, 0]
        for i, k in zip(others, order, strict=False):
            tx, ty = spots[k]
            go_to(w, c, b, i, s * tx, s * ty)
    if active[base] and base != holder:
        keeper(w, c, b, base)
    if att >= 0 and att != holder:
        chase(w, c, att, px, py)


def make_plan(w: World, i: int, action: Action, kicks: KickTable) -> Plan:
    """Turn a team-frame :class:`Action` into a world-frame :class:`Plan` for robot ``i``."""
    s = w.sign[i // N_TEAM]
    dx, dy = action.displacement
    names = [k.name for k in kicks.kicks]
    kick = names.index(action.kick) if action.kick in names else -1
    ok = kick >= 0 and all(map(math.isfinite, (dx, dy, action.rotation)))
    if not ok:
        # The strategy found no feasible kick: hold and let the referee call it.
        return Plan(i, w.bx, w.by, w.th[i], -1, action, phase=3)
    return Plan(i, w.bx + s * dx, w.by + s * dy, wrap(w.th[i] + action.rotation), kick, action)


def clearance(w: World, c: Consts, i: int, kicks: KickTable) -> Action:
    """The keeper's plain clearance: turn away from the own goal, longest kick."""
    s = w.sign[i // N_TEAM]
    longest = max(kicks.kicks, key=lambda k: k.mu_r)
    away = math.atan2(w.by, w.bx + s * c.half_length)  # from own goal centre to the ball
    rot = wrap(away - longest.mu_theta - w.th[i])
    return Action(displacement=(0.0, 0.0), rotation=rot, kick=longest.name)


def execute_plan(w: World, c: Consts, budget: float) -> bool:
    """Advance the holder's plan by ``budget`` seconds; True when it is time to kick.

    Dribbling moves robot and ball together at v_R (omnidirectional walk), the turn
    pivots the robot about the ball at ω_R, so an unobstructed plan takes exactly
    the dribbling time t_d of eq. 20.
    """
    p = w.plan
    i = w.holder
    if p is None or i < 0:
        return False
    x0, y0 = w.x[i], w.y[i]
    if p.phase == 0:
        dx, dy = p.spot_x - w.bx, p.spot_y - w.by
        d = math.hypot(dx, dy)
        step = min(d, c.speed[i] * budget)
        if d > 1e-12:
            w.x[i] += dx / d * step
            w.y[i] += dy / d * step
            w.bx += dx / d * step
            w.by += dy / d * step
        if step >= d - 1e-9:
            p.phase = 1
            budget -= step / c.speed[i]
        else:
            budget = 0.0
    if p.phase == 1 and budget > 0.0:
        err = wrap(p.heading - w.th[i])
        turn = min(abs(err), c.omega[i] * budget)
        th = wrap(w.th[i] + math.copysign(turn, err))
        reach = c.robot_r[i] + c.ball_r
        w.th[i] = th
        w.x[i] = w.bx - reach * math.cos(th)
        w.y[i] = w.by - reach * math.sin(th)
        if turn >= abs(err) - 1e-9:
            p.phase = 2
    w.vx[i] = (w.x[i] - x0) / c.dt
    w.vy[i] = (w.y[i] - y0) / c.dt
    return p.phase == 2
