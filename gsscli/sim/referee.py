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
    """A referee decision. ``team`` is the team it is for (goal) or against (the
    rest); ``robot`` a global index or −1; ``data`` extra fields for the log."""

    kind: str  # "goal", "out", "hold", "penalty", "return"
    team: int
    robot: int = -1
    data: dict[str, Any] = field(default_factory=dict)


def _release(w: World) -> None:
    w.holder = -1
    w.plan = None
    w.bvx = w.bvy = 0.0


def kickoff_positions(c: Consts, kicking: bool) -> list[tuple[float, float, float]]:
    """Team-frame kick-off poses of a team's 4 robots (keeper first), in the own half.

    The kicking team's first field player stands just behind the ball on the centre
    spot, facing it (the only robot inside the centre circle); the others keep
    outside the circle.
    """
    hl, hw = c.half_length, c.half_width
    keeper = (-hl + 0.25, 0.0, 0.0)
    if kicking:
        taker = (-(c.robot_r[0] + c.ball_r), 0.0, 0.0)
        return [keeper, taker, (-0.25 * hl, 0.55 * hw, 0.0), (-0.5 * hl, -0.3 * hw, 0.0)]
    front = -(c.circle_r + max(c.robot_r) + 0.1)
    return [keeper, (front, 0.0, 0.0), (-0.3 * hl, 0.5 * hw, 0.0), (-0.55 * hl, -0.3 * hw, 0.0)]


def bench_pose(c: Consts, i: int) -> tuple[float, float, float]:
    """Where a removed robot waits: off the carpet beside its own half (world frame)."""
    k = i % N_TEAM
    side = 1.0 if team_of(i) == 0 else -1.0
    return (-side * (0.4 + 0.35 * k), side * (c.carpet_y + 0.3), 0.0)


def kickoff(w: World, c: Consts, kicking_team: int) -> None:
    """Place every active robot for a kick-off and the ball on the centre spot."""
    for team in (0, 1):
        s = w.sign[team]
        poses = kickoff_positions(c, team == kicking_team)
        for i, (x, y, th) in zip(team_robots(team), poses, strict=True):
            if not w.active[i]:
                continue
            w.x[i], w.y[i] = s * x, s * y
            w.th[i] = th if s > 0 else th - math.pi
            w.vx[i] = w.vy[i] = 0.0
    w.bx = w.by = 0.0
    _release(w)
    w.immune = -1
    w.last_touch = -1
    w.attacker = [-1, -1]


def check_ball(w: World, c: Consts, ref: RefereeConfig, x0: float, y0: float) -> Call | None:
    """Goal or out for the ball's move (x0, y0) → its position now; None if in play.

    Goal: the centre crosses a goal line between the posts. Out: it crosses a side
    line or an end line outside the posts; the ball is replaced against the team
    that touched it last and robots within ``step_back_m`` step back.
    """
    if abs(w.bx) <= c.half_length and abs(w.by) <= c.half_width:
        return None
    line_a, cross_a = first_crossing(c.geo, np.array([x0, y0]), np.array([[w.bx, w.by]]))
    line = int(line_a[0])
    cx, cy = float(cross_a[0, 0]), float(cross_a[0, 1])
    end = line in (LINE_END_PLUS, LINE_END_MINUS)
    if end and abs(cy) < c.half_goal:
        if not ref.goals:
            return None  # the goal mouth is open; the ball rolls on inside the goal
        plus = line == LINE_END_PLUS
        scorer = 0 if (w.sign[0] > 0) == plus else 1
        return Call("goal", scorer, w.last_touch, {"crossing": [cx, cy]})
    if not ref.ball_out:
        return None
    toucher = team_of(w.last_touch) if w.last_touch >= 0 else 0
    spot = replacement(c.geo, line_a, cross_a, w.sign[toucher] > 0)
    place_ball(w, c, ref, float(spot[0, 0]), float(spot[0, 1]))
    return Call("out", toucher, w.last_touch, {
        "line": "side" if line == LINE_SIDE else "end",
        "crossing": [cx, cy],
        "replaced": [w.bx, w.by],
    })


def place_ball(w: World, c: Consts, ref: RefereeConfig, x: float, y: float) -> None:
    """Put the ball at rest at (x, y) and step back robots closer than ``step_back_m``."""
    _release(w)
    w.bx, w.by = x, y
    w.immune = -1
    d_min = ref.step_back_m
    for i in range(N_ROBOTS):
        if not w.active[i]:
            continue
        dx, dy = w.x[i] - x, w.y[i] - y
        d = math.hypot(dx, dy)
        if d >= d_min:
            continue
        if d < 1e-9:
            dx, dy, d = -math.cos(w.th[i]), -math.sin(w.th[i]), 1.0
        w.x[i], w.y[i] = x + dx / d * d_min, y + dy / d * d_min


def check_holding(w: World, ref: RefereeConfig, cooldown: float | None = None) -> Call | None:
    """Take the ball from a robot that has held it longer than ``hold_limit_s``."""
    i = w.holder
    if not ref.holding or i < 0 or w.t - w.hold_start <= ref.hold_limit_s:
        return None
    held = w.t - w.hold_start
    _release(w)
    w.no_take_until[i] = w.t + (ref.hold_cooldown_s if cooldown is None else cooldown)
    return Call("hold", team_of(i), i, {"held_s": held})


def check_illegal_defenders(w: World, c: Consts, ref: RefereeConfig) -> list[Call]:
    """Remove field players standing in their own penalty area for the penalty time."""
    if not ref.illegal_defender:
        return []
    calls = []
    for i in range(N_ROBOTS):
        if is_keeper(i) or abs(w.x[i]) < c.area_x or not w.active[i] \
                or not in_own_area(w, c, i):
            continue
        if w.holder == i:
            _release(w)  # the ball drops where it is
        pos = [w.x[i], w.y[i]]
        remove(w, c, i, w.t + ref.illegal_defender_penalty_s)
        calls.append(Call("penalty", team_of(i), i,
                          {"reason": "illegal_defender", "at": pos,
                           "until": w.penalised_until[i]}))
    return calls


def remove(w: World, c: Consts, i: int, until: float) -> None:
    """Take robot ``i`` off the field until ``until`` (s)."""
    w.active[i] = False
    w.penalised_until[i] = until
    w.x[i], w.y[i], w.th[i] = bench_pose(c, i)
    w.vx[i] = w.vy[i] = 0.0
    if w.attacker[team_of(i)] == i:
        w.attacker[team_of(i)] = -1


def return_robots(w: World, c: Consts) -> list[Call]:
    """Bring back removed robots whose time is up: on the halfway line, at the side
    line farther from the ball, in their own half, facing into the field."""
    calls = []
    for i in range(N_ROBOTS):
        if w.active[i] or w.t < w.penalised_until[i]:
            continue
        s = w.sign[team_of(i)]
        side = -1.0 if w.by > 0 else 1.0
        w.active[i] = True
        w.x[i] = -s * c.robot_r[i]
        w.y[i] = side * c.half_width
        w.th[i] = -side * math.pi / 2
        w.no_take_until[i] = w.t
        calls.append(Call("return", team_of(i), i))
    return calls


def restore_all(w: World) -> None:
    """Half time: every removed robot is back (kick-off placement follows)."""
    for i in range(N_ROBOTS):
        w.active[i] = True
        w.penalised_until[i] = 0.0
        w.no_take_until[i] = 0.0
