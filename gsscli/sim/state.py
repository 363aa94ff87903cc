"""The simulator's mutable world state and the flat constants it is stepped with.

Indexing: 8 robots, global index ``i`` in 0..7; team :func:`team_of` (0 = team A,
the config's first team, robots 0–3), :func:`is_keeper` (the first of each team). Positions are in
the *world* frame (origin at the centre spot, goals at x = ±L/2); each team's
direction of attack is ``World.sign[team]`` (+1 attacks +x). A team's own frame
is the world frame times ``sign`` — (x, y, θ) → (s·x, s·y, θ + (s < 0)·π) — which
is its own inverse.

Hot paths run on plain Python floats: with 8 robots, list indexing beats numpy's
per-call overhead by an order of magnitude (measured; see the bench in ``match``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from gsscli.model.geometry import Geometry
from gsscli.model.scoring import make_geometry
from gsscli.sim.config import MatchConfig
from gsscli.strategies.base import Action, WorldView

N_TEAM = 4
N_ROBOTS = 2 * N_TEAM
TAU = 2.0 * math.pi


def wrap(a: float) -> float:
    """Angle into [−π, π) (scalar, fast)."""
    return (a + math.pi) % TAU - math.pi


def team_of(robot: int) -> int:
    """Return the team (0 or 1) of global robot index ``robot``."""
    return robot // N_TEAM


def is_keeper(robot: int) -> bool:
    """Tell whether global robot index ``robot`` is its team's goalkeeper."""
    return robot % N_TEAM == 0


@dataclass(frozen=True)
class Consts:
    """Flat floats for the step loop (SI units, radians), built from a MatchConfig."""

    dt: float
    half_length: float  # L/2
    half_width: float  # W/2
    half_goal: float
    carpet_x: float  # |x| limit of the carpet
    carpet_y: float
    area_x: float  # |x| of the penalty area's front line (L/2 − depth)
    area_y: float  # half width of the penalty area
    circle_r: float
    ball_r: float
    robot_r: tuple[float, ...]  # per robot (8)
    speed: tuple[float, ...]  # v_R per robot
    omega: tuple[float, ...]  # ω_R per robot
    decel: float
    e_robot: float
    e_post: float
    post_r: float
    take_margin: float
    take_cos: float  # cos of the take half-angle
    take_speed: float
    kick_cooldown: float
    geo: Geometry  # world-frame geometry for rules.first_crossing / replacement
    posts: tuple[tuple[float, float, float, int], ...]  # (x, y, contact radius, −1)


def make_consts(cfg: MatchConfig) -> Consts:
    """Build the step loop's constants from ``cfg``."""
    f, ph = cfg.field, cfg.physics
    robots = [cfg.teams[team_of(i)].robot for i in range(N_ROBOTS)]
    return Consts(
        dt=cfg.dt_s,
        half_length=f.half_length,
        half_width=f.half_width,
        half_goal=f.half_goal,
        carpet_x=f.half_length + f.border_end_m,
        carpet_y=f.half_width + f.border_side_m,
        area_x=f.half_length - f.penalty_area_depth_m,
        area_y=f.penalty_area_width_m / 2,
        circle_r=f.centre_circle_diameter_m / 2,
        ball_r=f.ball_radius_m,
        robot_r=tuple(r.radius_m for r in robots),
        speed=tuple(r.speed_m_s for r in robots),
        omega=tuple(r.turn_rate_rad_s for r in robots),
        decel=ph.ball_deceleration_m_s2,
        e_robot=ph.restitution_robot,
        e_post=ph.restitution_post,
        post_r=ph.post_radius_m,
        take_margin=ph.take_margin_m,
        take_cos=math.cos(math.radians(ph.take_angle_deg)),
        take_speed=ph.take_speed_m_s,
        kick_cooldown=ph.kick_cooldown_s,
        geo=make_geometry(f, cfg.referee),
        posts=tuple((sx * f.half_length, sy * f.half_goal, ph.post_radius_m + f.ball_radius_m, -1)
                    for sx in (1.0, -1.0) for sy in (1.0, -1.0)) if ph.post_radius_m > 0 else (),
    )


class Phase(Enum):
    """Where the ball holder is in executing its :class:`Plan`."""

    DRIBBLE = "dribble"  # walk with the ball to the kick spot
    PIVOT = "pivot"  # turn about the ball to the kick heading
    KICK = "kick"  # lined up: kick now
    HOLD = "hold"  # no kick (the strategy found none): hold until the referee calls it


@dataclass
class Plan:
    """The ball holder's ball control action, executed phase by phase.

    ``phase`` (:class:`Phase`): dribble the ball to (spot_x, spot_y), pivot about the
    ball to ``heading``, kick; or hold. ``action`` is what the strategy returned (team
    frame).
    """

    robot: int
    spot_x: float
    spot_y: float
    heading: float
    kick: int  # index into the team's kick table, −1: no kick (hold until called)
    action: Action
    phase: Phase = Phase.DRIBBLE


@dataclass
class World:
    """Everything that changes during a match (world frame, m, s, rad)."""

    x: list[float]
    y: list[float]
    th: list[float]
    vx: list[float] = field(default_factory=lambda: [0.0] * N_ROBOTS)  # last step's velocity
    vy: list[float] = field(default_factory=lambda: [0.0] * N_ROBOTS)
    active: list[bool] = field(default_factory=lambda: [True] * N_ROBOTS)
    penalised_until: list[float] = field(default_factory=lambda: [0.0] * N_ROBOTS)
    no_take_until: list[float] = field(default_factory=lambda: [0.0] * N_ROBOTS)
    attacker: list[int] = field(default_factory=lambda: [-1, -1])  # per team
    bx: float = 0.0
    by: float = 0.0
    bvx: float = 0.0
    bvy: float = 0.0
    holder: int = -1
    hold_start: float = 0.0
    last_touch: int = -1  # robot that touched the ball last (−1: nobody yet)
    immune: int = -1  # the kicker, which the ball passes through until it is clear
    plan: Plan | None = None
    t: float = 0.0
    half: int = 0
    sign: list[float] = field(default_factory=lambda: [1.0, -1.0])
    score: list[int] = field(default_factory=lambda: [0, 0])

    def pose(self, robot: int) -> tuple[float, float, float]:
        """Return (x, y, θ) of ``robot`` (m, m, rad)."""
        return self.x[robot], self.y[robot], self.th[robot]

    def attach_ball(self, consts: Consts) -> None:
        """Put the ball at the holder's front (contact distance)."""
        i = self.holder
        d = consts.robot_r[i] + consts.ball_r
        self.bx = self.x[i] + d * math.cos(self.th[i])
        self.by = self.y[i] + d * math.sin(self.th[i])
        self.bvx = self.bvy = 0.0


def new_world() -> World:
    """Return a world with every robot and the ball at the origin, at rest."""
    z = [0.0] * N_ROBOTS
    return World(x=list(z), y=list(z), th=list(z))


def team_robots(team: int) -> range:
    """Return the global indices of ``team``'s robots, the goalkeeper first."""
    return range(team * N_TEAM, (team + 1) * N_TEAM)


def view_for(world: World, team: int) -> tuple[WorldView, list[int]]:
    """Return the team's :class:`WorldView` (own frame) and the global index of each ``own`` row.

    Every robot keeps its row for the whole match (``own[k]`` is the team's robot k,
    the goalkeeper ``own[0]``); a robot sent off stays, marked False in
    ``own_active`` / ``opponents_active``.
    """
    s = world.sign[team]
    flip = math.pi if s < 0 else 0.0
    own_idx = list(team_robots(team))
    opp_idx = list(team_robots(1 - team))

    def rows(idx: list[int]) -> np.ndarray:
        return np.array([[s * world.x[i], s * world.y[i], wrap(world.th[i] + flip)] for i in idx],
                        dtype=np.float64).reshape(-1, 3)

    holder = own_idx.index(world.holder) if world.holder in own_idx else -1
    view = WorldView(
        ball=np.array([s * world.bx, s * world.by]),
        own=rows(own_idx),
        opponents=rows(opp_idx),
        holder=holder,
        held_s=max(0.0, world.t - world.hold_start) if holder >= 0 else 0.0,
        time_s=world.t,
        own_active=np.array([world.active[i] for i in own_idx], dtype=bool),
        opponents_active=np.array([world.active[i] for i in opp_idx], dtype=bool),
    )
    return view, own_idx
