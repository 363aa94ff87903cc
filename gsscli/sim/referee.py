"""The referee (``spec/rules.md``): goals, kick-offs, ball out, holding, illegal defender.

Each rule is switched and tuned by :class:`gsscli.configs.models.RefereeConfig`. Every
function here inspects or rearranges a :class:`~gsscli.sim.state.World` and returns
what it called as a small :class:`Call` (or None); the match loop counts and logs
the calls. Ball-out spots come from :func:`gsscli.model.rules.first_crossing` and
:func:`gsscli.model.rules.replacement` with the team that touched the ball last — the
same code the decision map uses for rep().
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gsscli.configs.models import RefereeConfig
from gsscli.model.rules import LINE_END_MINUS, LINE_END_PLUS, LINE_SIDE, first_crossing, replacement
from gsscli.sim.dynamics import in_own_area
from gsscli.sim.state import N_ROBOTS, N_TEAM, Consts, World, is_keeper, team_of, team_robots


@dataclass(frozen=True)
class Call:
    """A referee decision.

    ``team`` is the team it is for (goal) or against (the rest); ``robot`` a global
    index or −1; ``data`` extra fields for the log.
    """

    kind: str  # "goal", "out", "hold", "penalty", "return"
    team: int
    robot: int = -1
    data: dict[str, Any] = field(default_factory=dict)


def _release(world: World) -> None:
    world.holder = -1
    world.plan = None
    world.bvx = world.bvy = 0.0


def kickoff_positions(consts: Consts, kicking: bool) -> list[tuple[float, float, float]]:
    """Team-frame kick-off poses of a team's 4 robots (keeper first), in the own half.

    The kicking team's first field player stands just behind the ball on the centre
    spot, facing it (the only robot inside the centre circle); the others keep
    outside the circle.
    """
    hl, hw = consts.half_length, consts.half_width
    keeper = (-hl + 0.25, 0.0, 0.0)
    if kicking:
        taker = (-(consts.robot_r[0] + consts.ball_r), 0.0, 0.0)
        return [keeper, taker, (-0.25 * hl, 0.55 * hw, 0.0), (-0.5 * hl, -0.3 * hw, 0.0)]
    front = -(consts.circle_r + max(consts.robot_r) + 0.1)
    return [keeper, (front, 0.0, 0.0), (-0.3 * hl, 0.5 * hw, 0.0), (-0.55 * hl, -0.3 * hw, 0.0)]


def bench_pose(consts: Consts, robot: int) -> tuple[float, float, float]:
    """Where a removed robot waits: off the carpet beside its own half (world frame)."""
    k = robot % N_TEAM
    side = 1.0 if team_of(robot) == 0 else -1.0
    return (-side * (0.4 + 0.35 * k), side * (consts.carpet_y + 0.3), 0.0)


def kickoff(world: World, consts: Consts, kicking_team: int) -> None:
    """Place every active robot for a kick-off and the ball on the centre spot."""
    for team in (0, 1):
        s = world.sign[team]
        poses = kickoff_positions(consts, team == kicking_team)
        for i, (x, y, th) in zip(team_robots(team), poses, strict=True):
            if not world.active[i]:
                continue
            world.x[i], world.y[i] = s * x, s * y
            world.th[i] = th if s > 0 else th - math.pi
            world.vx[i] = world.vy[i] = 0.0
    world.bx = world.by = 0.0
    _release(world)
    world.immune = -1
    world.last_touch = -1
    world.attacker = [-1, -1]


def check_ball(world: World, consts: Consts, referee: RefereeConfig, x0: float,
               y0: float) -> Call | None:
    """Goal or out for the ball's move (x0, y0) → its position now; None if in play.

    Goal: the centre crosses a goal line between the posts. Out: it crosses a side
    line or an end line outside the posts; the ball is replaced against the team
    that touched it last and robots within ``step_back_m`` step back.
    """
    if abs(world.bx) <= consts.half_length and abs(world.by) <= consts.half_width:
        return None
    line_a, cross_a = first_crossing(consts.geo, np.array([x0, y0]),
                                     np.array([[world.bx, world.by]]))
    line = int(line_a[0])
    cx, cy = float(cross_a[0, 0]), float(cross_a[0, 1])
    end = line in (LINE_END_PLUS, LINE_END_MINUS)
    if end and abs(cy) < consts.half_goal:
        if not referee.goals:
            return None  # the goal mouth is open; the ball rolls on inside the goal
        plus = line == LINE_END_PLUS
        scorer = 0 if (world.sign[0] > 0) == plus else 1
        return Call("goal", scorer, world.last_touch, {"crossing": [cx, cy]})
    if not referee.ball_out:
        return None
    toucher = team_of(world.last_touch) if world.last_touch >= 0 else 0
    spot = replacement(consts.geo, line_a, cross_a, world.sign[toucher] > 0)
    place_ball(world, consts, referee, float(spot[0, 0]), float(spot[0, 1]))
    return Call("out", toucher, world.last_touch, {
        "line": "side" if line == LINE_SIDE else "end",
        "crossing": [cx, cy],
        "replaced": [world.bx, world.by],
    })


def place_ball(world: World, consts: Consts, referee: RefereeConfig, x: float, y: float) -> None:
    """Put the ball at rest at (x, y) and step back robots closer than ``step_back_m``."""
    _release(world)
    world.bx, world.by = x, y
    world.immune = -1
    d_min = referee.step_back_m
    for i in range(N_ROBOTS):
        if not world.active[i]:
            continue
        dx, dy = world.x[i] - x, world.y[i] - y
        d = math.hypot(dx, dy)
        if d >= d_min:
            continue
        if d < 1e-9:
            dx, dy, d = -math.cos(world.th[i]), -math.sin(world.th[i]), 1.0
        world.x[i], world.y[i] = x + dx / d * d_min, y + dy / d * d_min


def check_holding(world: World, referee: RefereeConfig,
                  cooldown: float | None = None) -> Call | None:
    """Take the ball from a robot that has held it longer than ``hold_limit_s``."""
    i = world.holder
    if not referee.holding or i < 0 or world.t - world.hold_start <= referee.hold_limit_s:
        return None
    held = world.t - world.hold_start
    _release(world)
    world.no_take_until[i] = world.t + (referee.hold_cooldown_s if cooldown is None else cooldown)
    return Call("hold", team_of(i), i, {"held_s": held})


def check_illegal_defenders(world: World, consts: Consts, referee: RefereeConfig) -> list[Call]:
    """Remove field players standing in their own penalty area for the penalty time."""
    if not referee.illegal_defender:
        return []
    calls = []
    for i in range(N_ROBOTS):
        if is_keeper(i) or abs(world.x[i]) < consts.area_x or not world.active[i] \
                or not in_own_area(world, consts, i):
            continue
        if world.holder == i:
            _release(world)  # the ball drops where it is
        pos = [world.x[i], world.y[i]]
        remove(world, consts, i, world.t + referee.illegal_defender_penalty_s)
        calls.append(Call("penalty", team_of(i), i,
                          {"reason": "illegal_defender", "at": pos,
                           "until": world.penalised_until[i]}))
    return calls


def remove(world: World, consts: Consts, robot: int, until: float) -> None:
    """Take ``robot`` off the field until ``until`` (s)."""
    world.active[robot] = False
    world.penalised_until[robot] = until
    world.x[robot], world.y[robot], world.th[robot] = bench_pose(consts, robot)
    world.vx[robot] = world.vy[robot] = 0.0
    if world.attacker[team_of(robot)] == robot:
        world.attacker[team_of(robot)] = -1


def return_robots(world: World, consts: Consts) -> list[Call]:
    """Bring back removed robots whose time is up.

    They return on the halfway line, at the side line farther from the ball, in their
    own half, facing into the field.
    """
    calls = []
    for i in range(N_ROBOTS):
        if world.active[i] or world.t < world.penalised_until[i]:
            continue
        s = world.sign[team_of(i)]
        side = -1.0 if world.by > 0 else 1.0
        world.active[i] = True
        world.x[i] = -s * consts.robot_r[i]
        world.y[i] = side * consts.half_width
        world.th[i] = -side * math.pi / 2
        world.no_take_until[i] = world.t
        calls.append(Call("return", team_of(i), i))
    return calls


def restore_all(world: World) -> None:
    """Half time: every removed robot is back (kick-off placement follows)."""
    for i in range(N_ROBOTS):
        world.active[i] = True
        world.penalised_until[i] = 0.0
        world.no_take_until[i] = 0.0
