"""The referee (``spec/rules.md``): goals, kick-offs, ball out, holding, illegal defender.

Each rule is switched and tuned by :class:`gsscli.configs.models.RefereeConfig`. Every
function here inspects or rearranges a :class:`~gsscli.sim.state.World` and returns
what it called as a small :class:`Call` (or None); the match loop counts and logs
the calls. Ball-out spots come from :func:`gsscli.model.rules.first_crossing` and
:func:`gsscli.model.rules.replacement` with the team that touched the ball last — the
same code the decision map uses for rep().

What the referee looks at every step — is the ball past a line, is a removed robot's
time up, has the holder held too long, is a field player in its own penalty area —
is compiled (:mod:`gsscli.sim.jit`; ``_ball_outside``, ``_returning``,
``_holding_due``, ``_illegal_defenders``), so that the match loop asks all of it in
its one compiled call per step (:mod:`gsscli.sim.stepper`) and runs the Python here
only in a step where a rule has something to call. The functions below use the same
compiled checks, so each rule's condition is written once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gsscli.configs.models import RefereeConfig
from gsscli.model.rules import LINE_END_MINUS, LINE_END_PLUS, LINE_SIDE, first_crossing, replacement
from gsscli.sim.dynamics import _in_own_area
from gsscli.sim.jit import njit
from gsscli.sim.state import (
    BX,
    BY,
    HOLDER,
    K_AX,
    K_HL,
    K_HW,
    N_ROBOTS,
    N_TEAM,
    Consts,
    World,
    X,
    team_of,
    team_robots,
)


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


@njit(export="b1(f8[::1], f8[::1])")
def _ball_outside(ball: np.ndarray, k: np.ndarray) -> bool:
    """Whether the ball's centre is past a side or an end line (a goal or out to check)."""
    return not (abs(ball[BX]) <= k[K_HL] and abs(ball[BY]) <= k[K_HW])


def check_ball(world: World, consts: Consts, referee: RefereeConfig, x0: float,
               y0: float) -> Call | None:
    """Goal or out for the ball's move (x0, y0) → its position now; None if in play.

    Goal: the centre crosses a goal line between the posts. Out: it crosses a side
    line or an end line outside the posts; the ball is replaced against the team
    that touched it last and robots within ``step_back_m`` step back.
    """
    if not _ball_outside(world.ball, consts.k):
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


@njit(export="b1(i8[::1], f8, f8, b1, f8)")
def _holding_due(ints: np.ndarray, t: float, hold_start: float, on: bool,
                 limit: float) -> bool:
    """Whether the holding rule (``on``) takes the ball: held longer than ``limit`` s."""
    return on and ints[HOLDER] >= 0 and not (t - hold_start <= limit)


def check_holding(world: World, referee: RefereeConfig,
                  cooldown: float | None = None) -> Call | None:
    """Take the ball from a robot that has held it longer than ``hold_limit_s``."""
    if not _holding_due(world.ints, float(world.t), float(world.hold_start),
                        bool(referee.holding), float(referee.hold_limit_s)):
        return None
    i = world.holder
    held = world.t - world.hold_start
    _release(world)
    world.no_take_until[i] = world.t + (referee.hold_cooldown_s if cooldown is None else cooldown)
    return Call("hold", team_of(i), i, {"held_s": held})


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], f8[::1])")
def _illegal_defenders(rob: np.ndarray, act: np.ndarray, sgn: np.ndarray,
                       k: np.ndarray) -> int:
    """Return the active field players with their centre in their own penalty area (bits 1 << i)."""
    found = 0
    for i in range(N_ROBOTS):
        if i % N_TEAM == 0 or abs(rob[X, i]) < k[K_AX] or not act[i] \
                or not _in_own_area(rob, sgn, k, i):
            continue
        found |= 1 << i
    return found


def check_illegal_defenders(world: World, consts: Consts, referee: RefereeConfig) -> list[Call]:
    """Remove field players standing in their own penalty area for the penalty time."""
    if not referee.illegal_defender:
        return []
    found = _illegal_defenders(world.rob, world.act, world.sgn, consts.k)
    calls = []
    for i in range(N_ROBOTS):
        if not found >> i & 1:  # (removing one robot does not change another's test)
            continue
        if world.holder == i:
            _release(world)  # the ball drops where it is
        pos = [float(world.x[i]), float(world.y[i])]
        remove(world, consts, i, world.t + referee.illegal_defender_penalty_s)
        calls.append(Call("penalty", team_of(i), i,
                          {"reason": "illegal_defender", "at": pos,
                           "until": float(world.penalised_until[i])}))
    return calls


def remove(world: World, consts: Consts, robot: int, until: float) -> None:
    """Take ``robot`` off the field until ``until`` (s)."""
    world.active[robot] = False
    world.penalised_until[robot] = until
    world.x[robot], world.y[robot], world.th[robot] = bench_pose(consts, robot)
    world.vx[robot] = world.vy[robot] = 0.0
    if world.attacker[team_of(robot)] == robot:
        world.attacker[team_of(robot)] = -1


@njit(export="i8(b1[::1], f8[::1], f8)")
def _returning(act: np.ndarray, pen: np.ndarray, t: float) -> int:
    """Return the removed robots whose penalty is over at time ``t`` (bits 1 << i)."""
    due = 0
    for i in range(N_ROBOTS):
        if not (act[i] or t < pen[i]):
            due |= 1 << i
    return due


def return_robots(world: World, consts: Consts) -> list[Call]:
    """Bring back removed robots whose time is up.

    They return on the halfway line, at the side line farther from the ball, in their
    own half, facing into the field.
    """
    due = _returning(world.act, world.pen, float(world.t))
    calls = []
    for i in range(N_ROBOTS):
        if not due >> i & 1:  # (bringing one back does not change another's test)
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
