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


def drive(w: World, c: Consts, i: int, tx: float, ty: float, heading: float,
          budget: float) -> None:
    """Turn robot ``i`` towards ``heading``, then walk towards (tx, ty) with the time left."""
    x0, y0, th = w.x[i], w.y[i], w.th[i]
    err = wrap(heading - th)
    om = c.omega[i]
    turn_t = abs(err) / om
    if turn_t >= budget:
        w.th[i] = wrap(th + math.copysign(om * budget, err))
        rest = 0.0
    else:
        w.th[i] = heading
        rest = budget - turn_t
    if rest > 0.0:
        dx, dy = tx - x0, ty - y0
        d = math.hypot(dx, dy)
        if d > 1e-12:
            step = min(d, c.speed[i] * rest)
            w.x[i] = x0 + dx / d * step
            w.y[i] = y0 + dy / d * step
    w.vx[i] = (w.x[i] - x0) / c.dt
    w.vy[i] = (w.y[i] - y0) / c.dt


@functools.lru_cache(maxsize=64)
def _pairs(active: tuple[bool, ...], radius: tuple[float, ...]
           ) -> tuple[list[int], list[tuple[int, int, float]]]:
    """Active robots and their pairs with contact distances (cached: the set rarely
    changes, and rebuilding it every step was a tenth of the step's cost)."""
    act = [i for i in range(N_ROBOTS) if active[i]]
    return act, [(i, j, radius[i] + radius[j]) for a, i in enumerate(act) for j in act[a + 1:]]


def separate(w: World, c: Consts) -> bool:
    """One pass of contact resolution; True if anything moved.

    Overlapping robots are pushed apart (half each); then robots standing on the held
    ball are pushed clear of it (the held ball counts as part of its holder, so no
    robot walks through a dribbled ball). Call it with :func:`constrain` until
    nothing moves (``match.settle``).
    """
    x, y, r = w.x, w.y, c.robot_r
    act, pairs = _pairs(tuple(w.active), r)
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
    h = w.holder
    if h >= 0:
        w.attach_ball(c)
        for j in act:
            if j == h:
                continue
            dx, dy = x[j] - w.bx, y[j] - w.by
            dmin = r[j] + c.ball_r
            d2 = dx * dx + dy * dy
            if d2 < dmin * dmin - 1e-12 and d2 > 1e-18:
                d = math.sqrt(d2)
                x[j] = w.bx + dx / d * dmin
                y[j] = w.by + dy / d * dmin
                moved = True
    return moved


def constrain(w: World, c: Consts, margin: float) -> bool:
    """After contacts: every robot on the carpet and out of the goals, the held ball
    on the carpet too, every field player but the ball holder out of its own penalty
    area. True if a robot was moved."""
    moved = False
    xs, ys, hl, holder = w.x, w.y, c.half_length, w.holder
    for i in range(N_ROBOTS):
        if not w.active[i]:
            continue
        x, y = xs[i], ys[i]
        lim_y = c.carpet_y - c.robot_r[i]
        if not (-hl < x < hl and -lim_y < y < lim_y):  # near an edge: the full test
            confine(w, c, i)
        if i == holder:
            _ball_on_carpet(w, c, i)
        elif i & 3 and abs(xs[i]) >= c.area_x:
            keep_out_of_area(w, c, i, margin)
        if xs[i] != x or ys[i] != y:
            moved = True
    return moved


def _ball_on_carpet(w: World, c: Consts, i: int) -> None:
    """Shift holder ``i`` so that the ball at its front stays on the carpet (matters
    only with the out rule off: otherwise the ball is out long before)."""
    reach = c.robot_r[i] + c.ball_r
    fx = w.x[i] + reach * math.cos(w.th[i])
    fy = w.y[i] + reach * math.sin(w.th[i])
    lx, ly = c.carpet_x - c.ball_r, c.carpet_y - c.ball_r
    w.x[i] -= fx - min(max(fx, -lx), lx)
    w.y[i] -= fy - min(max(fy, -ly), ly)


def confine(w: World, c: Consts, i: int) -> None:
    """Keep robot ``i`` on the carpet and out of the goals."""
    r = c.robot_r[i]
    x, y = w.x[i], w.y[i]
    if -c.half_length < x < c.half_length and -c.carpet_y + r < y < c.carpet_y - r:
        return  # the common case: well inside
    lim_x, lim_y = c.carpet_x - r, c.carpet_y - r
    x = min(max(w.x[i], -lim_x), lim_x)
    y = min(max(w.y[i], -lim_y), lim_y)
    ax, ay = abs(x), abs(y)
    if ax > c.half_length and ay < c.half_goal + r:
        # Inside a goal: leave by the shorter way, back over the line or out sideways.
        if ax - c.half_length <= c.half_goal + r - ay:
            x = math.copysign(c.half_length, x)
        else:
            y = math.copysign(c.half_goal + r, y if y != 0.0 else 1.0)
    w.x[i], w.y[i] = x, y


def in_own_area(w: World, c: Consts, i: int) -> bool:
    """Robot ``i``'s centre is in its own team's penalty area."""
    xt = w.sign[team_of(i)] * w.x[i]
    return -c.half_length <= xt <= -c.area_x and abs(w.y[i]) <= c.area_y


def keep_out_of_area(w: World, c: Consts, i: int, margin: float) -> None:
    """Move field player ``i`` to the nearest point just outside its own penalty area."""
    if is_keeper(i) or not in_own_area(w, c, i):
        return
    s = w.sign[team_of(i)]
    xt, y = s * w.x[i], w.y[i]
    to_front = -c.area_x + margin - xt
    to_side = c.area_y + margin - abs(y)
    if to_front <= to_side:
        w.x[i] = s * (-c.area_x + margin)
    else:
        w.y[i] = math.copysign(c.area_y + margin, y if y != 0.0 else 1.0)


def _bounce(w: World, nx: float, ny: float, ovx: float, ovy: float, e: float) -> None:
    """Reflect the ball's velocity relative to an obstacle moving at (ovx, ovy)."""
    vn = (w.bvx - ovx) * nx + (w.bvy - ovy) * ny
    if vn < 0.0:
        w.bvx -= (1.0 + e) * vn * nx
        w.bvy -= (1.0 + e) * vn * ny


def _obstacles(w: World, c: Consts) -> list[tuple[float, float, float, int]]:
    """Discs the ball can hit: (x, y, contact radius, robot index or −1 for a post)."""
    rb = c.ball_r
    obs = [(w.x[j], w.y[j], c.robot_r[j] + rb, j)
           for j in range(N_ROBOTS) if w.active[j] and j != w.immune]
    obs += c.posts
    return obs


def push_ball(w: World, c: Consts) -> None:
    """Robots that walked into the free ball push it out of their disc (and kick it
    along with their own velocity); each contact is a touch."""
    for j in range(N_ROBOTS):
        if not w.active[j] or j == w.immune:
            continue
        dx, dy = w.bx - w.x[j], w.by - w.y[j]
        dmin = c.robot_r[j] + c.ball_r
        d2 = dx * dx + dy * dy
        if d2 >= dmin * dmin:
            continue
        d = math.sqrt(d2)
        if d < 1e-9:
            dx, dy, d = math.cos(w.th[j]), math.sin(w.th[j]), 1.0
        nx, ny = dx / d, dy / d
        w.bx, w.by = w.x[j] + nx * dmin, w.y[j] + ny * dmin
        _bounce(w, nx, ny, w.vx[j], w.vy[j], c.e_robot)
        w.last_touch = j


def roll_ball(w: World, c: Consts) -> None:
    """Advance the free ball by one step: constant deceleration, swept bounces."""
    if w.immune >= 0:
        j = w.immune
        clear = c.robot_r[j] + c.ball_r + 1e-3
        if (w.bx - w.x[j]) ** 2 + (w.by - w.y[j]) ** 2 > clear * clear:
            w.immune = -1
    push_ball(w, c)
    s = math.hypot(w.bvx, w.bvy)
    if s <= 0.0:
        return
    y_start = w.by
    a, tau = c.decel, c.dt
    obs = _obstacles(w, c)
    for _ in range(4):  # at most a few bounces in one step
        ux, uy = w.bvx / s, w.bvy / s
        s_end = s - a * tau
        dist = (s + s_end) * 0.5 * tau if s_end > 0.0 else s * s / (2.0 * a)
        hit_f, hit = 2.0, None
        for ox, oy, rho, j in obs:
            mx, my = w.bx - ox, w.by - oy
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
        if hit is None or hit_f > 1.0:
            w.bx += ux * dist
            w.by += uy * dist
            s = max(s_end, 0.0)
            w.bvx, w.bvy = ux * s, uy * s
            break
        ox, oy, rho, j = hit
        travel = hit_f * dist
        w.bx += ux * travel
        w.by += uy * travel
        s_c = math.sqrt(max(s * s - 2.0 * a * travel, 0.0))
        tau -= (s - s_c) / a
        w.bvx, w.bvy = ux * s_c, uy * s_c
        nx, ny = (w.bx - ox) / rho, (w.by - oy) / rho
        if j >= 0:
            _bounce(w, nx, ny, w.vx[j], w.vy[j], c.e_robot)
            w.last_touch = j
        else:
            _bounce(w, nx, ny, 0.0, 0.0, c.e_post)
        s = math.hypot(w.bvx, w.bvy)
        if s <= 1e-9 or tau <= 1e-9:
            break
    if abs(w.bx) > c.half_length:
        _goal_walls(w, c, y_start)
    _carpet_walls(w, c)


def _goal_walls(w: World, c: Consts, y_start: float) -> None:
    """Behind a goal line, the goal's side walls (y = ±w/2) reflect the ball, from
    inside and outside (reached only with goal/out rules off: otherwise play stops
    when the ball crosses the line)."""
    inside = c.half_goal - c.ball_r
    outside = c.half_goal + c.ball_r
    was_in = abs(y_start) < c.half_goal
    ay = abs(w.by)
    if was_in and ay > inside:
        w.by = math.copysign(2 * inside - ay, w.by)
        w.bvy = -w.bvy * c.e_post
    elif not was_in and ay < outside:
        w.by = math.copysign(2 * outside - ay, w.by if w.by != 0.0 else y_start)
        w.bvy = -w.bvy * c.e_post


def _carpet_walls(w: World, c: Consts) -> None:
    """Reflect the ball at the carpet's edge (reached only with goal/out rules off)."""
    lx, ly = c.carpet_x - c.ball_r, c.carpet_y - c.ball_r
    if abs(w.bx) > lx:
        w.bx = math.copysign(2 * lx - abs(w.bx), w.bx)
        w.bvx = -w.bvx * c.e_post
    if abs(w.by) > ly:
        w.by = math.copysign(2 * ly - abs(w.by), w.by)
        w.bvy = -w.bvy * c.e_post


def launch(w: World, c: Consts, i: int, r: float, angle: float) -> None:
    """Kick: the ball leaves robot ``i``'s front at sqrt(2 a r) along ``angle`` (world)."""
    v0 = math.sqrt(2.0 * c.decel * max(r, 0.0))
    w.bvx, w.bvy = v0 * math.cos(angle), v0 * math.sin(angle)
    w.holder = -1
    w.plan = None
    w.immune = i  # a side or back kick passes through the kicker's own disc
    w.last_touch = i
    w.no_take_until[i] = w.t + c.kick_cooldown
