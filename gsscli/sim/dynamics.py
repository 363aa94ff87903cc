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

All functions mutate the :class:`~gsscli.sim.state.World` they are given; they use
plain floats (8 robots: cheaper than numpy per call).
"""

from __future__ import annotations

import functools
import math

from gsscli.sim.state import N_ROBOTS, Consts, World, is_keeper, team_of, wrap


def drive(world: World, consts: Consts, robot: int, tx: float, ty: float, heading: float,
          budget: float) -> None:
    """Turn ``robot`` towards ``heading``, then walk towards (tx, ty) with the time left."""
    x0, y0, th = world.x[robot], world.y[robot], world.th[robot]
    err = wrap(heading - th)
    om = consts.omega[robot]
    turn_t = abs(err) / om
    if turn_t >= budget:
        world.th[robot] = wrap(th + math.copysign(om * budget, err))
        rest = 0.0
    else:
        world.th[robot] = heading
        rest = budget - turn_t
    if rest > 0.0:
        dx, dy = tx - x0, ty - y0
        d = math.hypot(dx, dy)
        if d > 1e-12:
            step = min(d, consts.speed[robot] * rest)
            world.x[robot] = x0 + dx / d * step
            world.y[robot] = y0 + dy / d * step
    world.vx[robot] = (world.x[robot] - x0) / consts.dt
    world.vy[robot] = (world.y[robot] - y0) / consts.dt


@functools.lru_cache(maxsize=64)
def _pairs(active: tuple[bool, ...], radius: tuple[float, ...]
           ) -> tuple[list[int], list[tuple[int, int, float]]]:
    """Return the active robots and their pairs with contact distances (m).

    Cached: the set rarely changes, and rebuilding it every step was a tenth of the
    step's cost.
    """
    act = [i for i in range(N_ROBOTS) if active[i]]
    return act, [(i, j, radius[i] + radius[j]) for a, i in enumerate(act) for j in act[a + 1:]]


def separate(world: World, consts: Consts) -> bool:
    """One pass of contact resolution; True if anything moved.

    Overlapping robots are pushed apart (half each); then robots standing on the held
    ball are pushed clear of it (the held ball counts as part of its holder, so no
    robot walks through a dribbled ball). Call it with :func:`constrain` until
    nothing moves (``match.settle``).
    """
    x, y, r = world.x, world.y, consts.robot_r
    act, pairs = _pairs(tuple(world.active), r)
    moved = False
    for i, j, dmin in pairs:
        dx = x[j] - x[i]
        if dx >= dmin or dx <= -dmin:
            continue  # cheap reject: most pairs are far apart along x
        dy = y[j] - y[i]
        d2 = dx * dx + dy * dy
        if d2 >= dmin * dmin:
            continue
        d = math.sqrt(d2)
        if d < 1e-9:  # coincident: split along x, lower index to −x
            dx, dy, d = 1.0, 0.0, 1.0
            d2 = 0.0
        push = 0.5 * (dmin - math.sqrt(d2)) / d
        x[i] -= dx * push
        y[i] -= dy * push
        x[j] += dx * push
        y[j] += dy * push
        moved = True
    h = world.holder
    if h >= 0:
        world.attach_ball(consts)
        for j in act:
            if j == h:
                continue
            dx, dy = x[j] - world.bx, y[j] - world.by
            dmin = r[j] + consts.ball_r
            d2 = dx * dx + dy * dy
            if d2 < dmin * dmin - 1e-12 and d2 > 1e-18:
                d = math.sqrt(d2)
                x[j] = world.bx + dx / d * dmin
                y[j] = world.by + dy / d * dmin
                moved = True
    return moved


def constrain(world: World, consts: Consts, margin: float) -> bool:
    """Put every robot back where it may stand, after contacts; True if one was moved.

    Every robot on the carpet and out of the goals, the held ball on the carpet too,
    every field player but the ball holder out of its own penalty area.
    """
    moved = False
    xs, ys, hl, holder = world.x, world.y, consts.half_length, world.holder
    for i in range(N_ROBOTS):
        if not world.active[i]:
            continue
        x, y = xs[i], ys[i]
        lim_y = consts.carpet_y - consts.robot_r[i]
        if not (-hl < x < hl and -lim_y < y < lim_y):  # near an edge: the full test
            confine(world, consts, i)
        if i == holder:
            _ball_on_carpet(world, consts, i)
        elif i & 3 and abs(xs[i]) >= consts.area_x:
            keep_out_of_area(world, consts, i, margin)
        if xs[i] != x or ys[i] != y:
            moved = True
    return moved


def _ball_on_carpet(world: World, consts: Consts, robot: int) -> None:
    """Shift the holder ``robot`` so that the ball at its front stays on the carpet.

    This matters only with the out rule off: otherwise the ball is out long before.
    """
    reach = consts.robot_r[robot] + consts.ball_r
    fx = world.x[robot] + reach * math.cos(world.th[robot])
    fy = world.y[robot] + reach * math.sin(world.th[robot])
    lx, ly = consts.carpet_x - consts.ball_r, consts.carpet_y - consts.ball_r
    world.x[robot] -= fx - min(max(fx, -lx), lx)
    world.y[robot] -= fy - min(max(fy, -ly), ly)


def confine(world: World, consts: Consts, robot: int) -> None:
    """Keep ``robot`` on the carpet and out of the goals."""
    r = consts.robot_r[robot]
    x, y = world.x[robot], world.y[robot]
    hl, cy = consts.half_length, consts.carpet_y
    if -hl < x < hl and -cy + r < y < cy - r:
        return  # the common case: well inside
    lim_x, lim_y = consts.carpet_x - r, consts.carpet_y - r
    x = min(max(world.x[robot], -lim_x), lim_x)
    y = min(max(world.y[robot], -lim_y), lim_y)
    ax, ay = abs(x), abs(y)
    if ax > consts.half_length and ay < consts.half_goal + r:
        # Inside a goal: leave by the shorter way, back over the line or out sideways.
        if ax - consts.half_length <= consts.half_goal + r - ay:
            x = math.copysign(consts.half_length, x)
        else:
            y = math.copysign(consts.half_goal + r, y if y != 0.0 else 1.0)
    world.x[robot], world.y[robot] = x, y


def in_own_area(world: World, consts: Consts, robot: int) -> bool:
    """Whether the centre of ``robot`` is in its own team's penalty area."""
    xt = world.sign[team_of(robot)] * world.x[robot]
    return -consts.half_length <= xt <= -consts.area_x and abs(world.y[robot]) <= consts.area_y


def keep_out_of_area(world: World, consts: Consts, robot: int, margin: float) -> None:
    """Move field player ``robot`` to the nearest point just outside its own penalty area."""
    if is_keeper(robot) or not in_own_area(world, consts, robot):
        return
    s = world.sign[team_of(robot)]
    xt, y = s * world.x[robot], world.y[robot]
    to_front = -consts.area_x + margin - xt
    to_side = consts.area_y + margin - abs(y)
    if to_front <= to_side:
        world.x[robot] = s * (-consts.area_x + margin)
    else:
        world.y[robot] = math.copysign(consts.area_y + margin, y if y != 0.0 else 1.0)


def _bounce(world: World, nx: float, ny: float, ovx: float, ovy: float, restitution: float) -> None:
    """Reflect the ball's velocity relative to an obstacle moving at (ovx, ovy)."""
    vn = (world.bvx - ovx) * nx + (world.bvy - ovy) * ny
    if vn < 0.0:
        world.bvx -= (1.0 + restitution) * vn * nx
        world.bvy -= (1.0 + restitution) * vn * ny


# (x, y, contact radius, robot index or -1 for a post), all in m but the index.
_Obstacle = tuple[float, float, float, int]


def _obstacles(world: World, consts: Consts) -> list[_Obstacle]:
    """Discs the ball can hit: (x, y, contact radius, robot index or −1 for a post)."""
    rb = consts.ball_r
    obs = [(world.x[j], world.y[j], consts.robot_r[j] + rb, j)
           for j in range(N_ROBOTS) if world.active[j] and j != world.immune]
    obs += consts.posts
    return obs


def push_ball(world: World, consts: Consts) -> None:
    """Let robots that walked into the free ball push it out of their disc.

    They kick it along with their own velocity; each contact is a touch.
    """
    for j in range(N_ROBOTS):
        if not world.active[j] or j == world.immune:
            continue
        dx, dy = world.bx - world.x[j], world.by - world.y[j]
        dmin = consts.robot_r[j] + consts.ball_r
        d2 = dx * dx + dy * dy
        if d2 >= dmin * dmin:
            continue
        d = math.sqrt(d2)
        if d < 1e-9:
            dx, dy, d = math.cos(world.th[j]), math.sin(world.th[j]), 1.0
        nx, ny = dx / d, dy / d
        world.bx, world.by = world.x[j] + nx * dmin, world.y[j] + ny * dmin
        _bounce(world, nx, ny, world.vx[j], world.vy[j], consts.e_robot)
        world.last_touch = j


def roll_ball(world: World, consts: Consts) -> None:
    """Advance the free ball by one step: constant deceleration, swept bounces."""
    _release_immune(world, consts)
    push_ball(world, consts)
    s = math.hypot(world.bvx, world.bvy)
    if s <= 0.0:
        return
    y_start = world.by
    _roll(world, consts, s)
    if abs(world.bx) > consts.half_length:
        _goal_walls(world, consts, y_start)
    _carpet_walls(world, consts)


def _release_immune(world: World, consts: Consts) -> None:
    """End the kicker's immunity once the ball is clear of its disc (by 1 mm)."""
    if world.immune >= 0:
        j = world.immune
        clear = consts.robot_r[j] + consts.ball_r + 1e-3
        if (world.bx - world.x[j]) ** 2 + (world.by - world.y[j]) ** 2 > clear * clear:
            world.immune = -1


def _roll(world: World, consts: Consts, s: float) -> None:
    """Roll the ball at speed ``s`` (m/s) for one step, bouncing off what it hits."""
    a, tau = consts.decel, consts.dt
    obs = _obstacles(world, consts)
    for _ in range(4):  # at most a few bounces in one step
        ux, uy = world.bvx / s, world.bvy / s
        s_end = s - a * tau
        dist = (s + s_end) * 0.5 * tau if s_end > 0.0 else s * s / (2.0 * a)
        hit_f, hit = _first_hit(world.bx, world.by, ux, uy, dist, obs)
        if hit is None or hit_f > 1.0:
            world.bx += ux * dist
            world.by += uy * dist
            s = max(s_end, 0.0)
            world.bvx, world.bvy = ux * s, uy * s
            break
        ox, oy, rho, j = hit
        travel = hit_f * dist
        world.bx += ux * travel
        world.by += uy * travel
        s_c = math.sqrt(max(s * s - 2.0 * a * travel, 0.0))
        tau -= (s - s_c) / a
        world.bvx, world.bvy = ux * s_c, uy * s_c
        nx, ny = (world.bx - ox) / rho, (world.by - oy) / rho
        if j >= 0:
            _bounce(world, nx, ny, world.vx[j], world.vy[j], consts.e_robot)
            world.last_touch = j
        else:
            _bounce(world, nx, ny, 0.0, 0.0, consts.e_post)
        s = math.hypot(world.bvx, world.bvy)
        if s <= 1e-9 or tau <= 1e-9:
            break


def _first_hit(bx: float, by: float, ux: float, uy: float, dist: float,
               obs: list[_Obstacle]) -> tuple[float, _Obstacle | None]:
    """Find the first obstacle the ball at (bx, by) meets rolling ``dist`` m along (ux, uy).

    Returns the fraction of ``dist`` travelled before the contact (2.0 and None
    when none is in reach) and the obstacle hit (a swept-circle test).
    """
    hit_f, hit = 2.0, None
    for ox, oy, rho, j in obs:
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
            hit_f, hit = f, (ox, oy, rho, j)
    return hit_f, hit


def _goal_walls(world: World, consts: Consts, y_start: float) -> None:
    """Reflect the ball off a goal's side walls (y = ±w/2) behind its goal line.

    From inside and outside (reached only with goal/out rules off: otherwise play
    stops when the ball crosses the line).
    """
    inside = consts.half_goal - consts.ball_r
    outside = consts.half_goal + consts.ball_r
    was_in = abs(y_start) < consts.half_goal
    ay = abs(world.by)
    if was_in and ay > inside:
        world.by = math.copysign(2 * inside - ay, world.by)
        world.bvy = -world.bvy * consts.e_post
    elif not was_in and ay < outside:
        world.by = math.copysign(2 * outside - ay, world.by if world.by != 0.0 else y_start)
        world.bvy = -world.bvy * consts.e_post


def _carpet_walls(world: World, consts: Consts) -> None:
    """Reflect the ball at the carpet's edge (reached only with goal/out rules off)."""
    lx, ly = consts.carpet_x - consts.ball_r, consts.carpet_y - consts.ball_r
    if abs(world.bx) > lx:
        world.bx = math.copysign(2 * lx - abs(world.bx), world.bx)
        world.bvx = -world.bvx * consts.e_post
    if abs(world.by) > ly:
        world.by = math.copysign(2 * ly - abs(world.by), world.by)
        world.bvy = -world.bvy * consts.e_post


def launch(world: World, consts: Consts, robot: int, r: float, angle: float) -> None:
    """Kick: the ball leaves ``robot``'s front at sqrt(2 a r) along ``angle`` (world)."""
    v0 = math.sqrt(2.0 * consts.decel * max(r, 0.0))
    world.bvx, world.bvy = v0 * math.cos(angle), v0 * math.sin(angle)
    world.holder = -1
    world.plan = None
    world.immune = robot  # a side or back kick passes through the kicker's own disc
    world.last_touch = robot
    world.no_take_until[robot] = world.t + consts.kick_cooldown
