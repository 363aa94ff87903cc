"""The simulator's mutable world state and the flat constants it is stepped with.

Indexing: 8 robots, global index ``i`` in 0..7; team :func:`team_of` (0 = team A,
the config's first team, robots 0–3), :func:`is_keeper` (the first of each team). Positions are in
the *world* frame (origin at the centre spot, goals at x = ±L/2); each team's
direction of attack is ``World.sign[team]`` (+1 attacks +x). A team's own frame
is the world frame times ``sign`` — (x, y, θ) → (s·x, s·y, θ + (s < 0)·π) — which
is its own inverse.

The per-step work (behaviour, contacts, the rolling ball) is compiled
(:mod:`gsscli.sim.jit`), so the world keeps its numbers in a few small numpy arrays
that the compiled functions read and write in place: ``World.rob`` (rows
``X, Y, TH, VX, VY, NO_TAKE`` × 8 robots), ``World.act`` (active flags),
``World.ball`` (``BX, BY, BVX, BVY``), ``World.ints`` (``HOLDER, IMMUNE, LAST_TOUCH,
ATT0, ATT1``), ``World.sgn`` and ``World.pen`` (penalised until); the attributes
(``world.x``, ``world.bx``, ``world.holder`` …) are views of, or properties over,
those arrays. The constants come as arrays too (``Consts.k``, indexed by the ``K_*``
names; ``Consts.rr``, rows ``RADIUS, SPEED, OMEGA, DRIBBLE_V``; ``Consts.ref``, the referee's
``R_*``). See docs/performance.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TypeVar

import numpy as np

from gsscli.model.geometry import Geometry
from gsscli.model.scoring import make_geometry
from gsscli.sim.config import MatchConfig
from gsscli.strategies.base import Action, WorldView

N_TEAM = 4
N_ROBOTS = 2 * N_TEAM
TAU = 2.0 * math.pi

# Rows of World.rob, entries of World.ball and World.ints.
X, Y, TH, VX, VY, NO_TAKE = range(6)
BX, BY, BVX, BVY = range(4)
HOLDER, IMMUNE, LAST_TOUCH, ATT0 = range(4)
# Rows of Consts.rr.
RADIUS, SPEED, OMEGA, DRIBBLE_V = range(4)
# Entries of Consts.k: the field, the physics, then the base behaviour.
(K_DT, K_HL, K_HW, K_HG, K_CX, K_CY, K_AX, K_AY, K_CIRCLE, K_BALL_R, K_DECEL, K_E_ROBOT,
 K_E_POST, K_TAKE_MARGIN, K_TAKE_COS, K_TAKE_SPEED, K_MAX_R, K_ROLE_HYST, K_FACE_DIST,
 K_SUPPORT_SIDE, K_SUPPORT_AHEAD, K_DEFEND_FRAC, K_KEEPER_MARGIN, K_KEEPER_DIST,
 K_AREA_MARGIN, K_KEEPER_CLEAR) = range(26)
N_K = 26
# Entries of Consts.ref: the referee's per-step rules, for the compiled checks.
R_HOLDING, R_HOLD_LIMIT, R_ILLEGAL = range(3)


_Angle = TypeVar("_Angle", float, np.ndarray)


def wrap(a: _Angle) -> _Angle:
    """Angle into [−π, π) (a float, or an array element by element: numpy's remainder)."""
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
    k: np.ndarray  # (N_K,) the floats above and the base behaviour's, for compiled code
    rr: np.ndarray  # (4, 8) robot_r, speed, omega, dribble_speed
    post_xyr: np.ndarray  # (n_posts, 3) x, y, contact radius
    ref: np.ndarray  # (3,) holding on, hold_limit_s, illegal_defender on (R_* entries)
    dribble_speed: tuple[float, ...] = ()  # per robot: walking with the ball (default v_R)


def make_consts(cfg: MatchConfig) -> Consts:
    """Build the step loop's constants from ``cfg``."""
    f, ph, b = cfg.field, cfg.physics, cfg.behaviour
    robots = [cfg.teams[team_of(i)].robot for i in range(N_ROBOTS)]
    robot_r = tuple(r.radius_m for r in robots)
    k = np.zeros(N_K)
    k[[K_DT, K_HL, K_HW, K_HG, K_CX, K_CY, K_AX, K_AY, K_CIRCLE, K_BALL_R, K_DECEL, K_E_ROBOT,
       K_E_POST, K_TAKE_MARGIN, K_TAKE_COS, K_TAKE_SPEED, K_MAX_R]] = [
        cfg.dt_s, f.half_length, f.half_width, f.half_goal, f.half_length + f.border_end_m,
        f.half_width + f.border_side_m, f.half_length - f.penalty_area_depth_m,
        f.penalty_area_width_m / 2, f.centre_circle_diameter_m / 2, f.ball_radius_m,
        ph.ball_deceleration_m_s2, ph.restitution_robot, ph.restitution_post, ph.take_margin_m,
        math.cos(math.radians(ph.take_angle_deg)), ph.take_speed_m_s, max(robot_r)]
    k[[K_ROLE_HYST, K_FACE_DIST, K_SUPPORT_SIDE, K_SUPPORT_AHEAD, K_DEFEND_FRAC,
       K_KEEPER_MARGIN, K_KEEPER_DIST, K_AREA_MARGIN, K_KEEPER_CLEAR]] = [
        b.role_hysteresis_s, b.approach_face_dist_m, b.support_side_m, b.support_ahead_m,
        b.defend_fraction, b.keeper_clear_margin_m, b.keeper_distance_m, b.area_margin_m,
        1.0 if b.keeper_ball == "clear" else 0.0]
    posts = tuple((sx * f.half_length, sy * f.half_goal, ph.post_radius_m + f.ball_radius_m, -1)
                  for sx in (1.0, -1.0) for sy in (1.0, -1.0)) if ph.post_radius_m > 0 else ()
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
        robot_r=robot_r,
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
        posts=posts,
        k=k,
        rr=np.array([robot_r, [r.speed_m_s for r in robots], [r.turn_rate_rad_s for r in robots],
                     [r.dribble_speed for r in robots]]),
        post_xyr=np.array([p[:3] for p in posts], dtype=np.float64).reshape(-1, 3),
        ref=np.array([float(cfg.referee.holding), cfg.referee.hold_limit_s,
                      float(cfg.referee.illegal_defender)]),
        dribble_speed=tuple(r.dribble_speed for r in robots),
    )


class Phase(Enum):
    """Where the ball holder is in executing its :class:`Plan`."""

    DRIBBLE = "dribble"  # walk with the ball to the kick spot
    PIVOT = "pivot"  # turn about the ball to the kick heading
    KICK = "kick"  # lined up: kick now
    HOLD = "hold"  # no kick (the strategy found none): hold until the referee calls it
    GRAB = "grab"  # just took the ball: holds still until ``until`` (physics.grab_time_s)
    KICKING = "kicking"  # kicking: holds still, the ball leaves at ``until`` (kick time)


@dataclass
class Plan:
    """The ball holder's ball control action, executed phase by phase.

    ``phase`` (:class:`Phase`): dribble the ball to (spot_x, spot_y), pivot about the
    ball to ``heading``, kick; or hold. ``action`` is what the strategy returned (team
    frame). With the realism options (``PhysicsConfig``) a take starts with a GRAB
    plan (the strategy decides at ``until``), a kick of ``kick_s`` > 0 s passes through
    KICKING, and ``touch`` holds each opponent touching the held ball and since when
    (s; ``physics.contest``).
    """

    robot: int
    spot_x: float
    spot_y: float
    heading: float
    kick: int  # index into the team's kick table, −1: no kick (hold until called)
    action: Action
    phase: Phase = Phase.DRIBBLE
    kick_s: float = 0.0  # how long the kick keeps the kicker busy (s)
    until: float = 0.0  # end of the GRAB or KICKING phase (s)
    touch: dict[int, float] = field(default_factory=dict)


def _float_slot(i: int) -> property:
    """Make a float attribute stored in ``World.ball[i]``."""

    def get(self: World) -> float:
        out: float = self.ball.item(i)  # a Python float, faster than float(self.ball[i])
        return out

    def put(self: World, v: float) -> None:
        self.ball[i] = v

    return property(get, put)


def _int_slot(i: int) -> property:
    """Make an int attribute stored in ``World.ints[i]``."""

    def get(self: World) -> int:
        out: int = self.ints.item(i)
        return out

    def put(self: World, v: int) -> None:
        self.ints[i] = v

    return property(get, put)


class World:
    """Everything that changes during a match (world frame, m, s, rad).

    The numbers the compiled step reads and writes live in small arrays (module
    docstring); ``x, y, th, vx, vy, no_take_until`` are views of ``rob``'s rows,
    ``active`` is ``act``, ``penalised_until`` is ``pen``, and ``bx … attacker, sign``
    are properties over ``ball``, ``ints`` and ``sgn``.
    """

    def __init__(self, x: list[float], y: list[float], th: list[float]) -> None:
        self.rob = np.zeros((6, N_ROBOTS))
        self.rob[X], self.rob[Y], self.rob[TH] = x, y, th
        self.x, self.y, self.th, self.vx, self.vy, self.no_take_until = self.rob
        self.act = np.ones(N_ROBOTS, dtype=np.bool_)
        self.active = self.act
        self.ball = np.zeros(4)
        self.ints = np.array([-1, -1, -1, -1, -1], dtype=np.int64)
        self.sgn = np.array([1.0, -1.0])
        self.pen = np.zeros(N_ROBOTS)  # penalised until (s), read by the compiled referee
        self.penalised_until = self.pen
        self.hold_start = 0.0
        self.plan: Plan | None = None
        self.t = 0.0
        self.half = 0
        self.score: list[int] = [0, 0]

    bx, by, bvx, bvy = _float_slot(BX), _float_slot(BY), _float_slot(BVX), _float_slot(BVY)
    holder, immune, last_touch = _int_slot(HOLDER), _int_slot(IMMUNE), _int_slot(LAST_TOUCH)

    @property
    def attacker(self) -> np.ndarray:
        """Each team's attacker (global index, −1: none); a view, writable."""
        return self.ints[ATT0:ATT0 + 2]

    @attacker.setter
    def attacker(self, v: list[int]) -> None:
        self.ints[ATT0:ATT0 + 2] = v

    @property
    def sign(self) -> list[float]:
        """Each team's direction of attack (+1: +x)."""
        out: list[float] = self.sgn.tolist()
        return out

    @sign.setter
    def sign(self, v: list[float]) -> None:
        self.sgn[:] = v

    def pose(self, robot: int) -> tuple[float, float, float]:
        """Return (x, y, θ) of ``robot`` (m, m, rad)."""
        return float(self.x[robot]), float(self.y[robot]), float(self.th[robot])

    def attach_ball(self, consts: Consts) -> None:
        """Put the ball at the holder's front (contact distance)."""
        i = self.holder
        d = consts.robot_r[i] + consts.ball_r
        th = float(self.th[i])
        self.bx = float(self.x[i]) + d * math.cos(th)
        self.by = float(self.y[i]) + d * math.sin(th)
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
    own_idx, opp_idx = team_robots(team), team_robots(1 - team)
    # Every robot's pose in the team's frame, all eight at once: the same elementwise
    # IEEE operations, so the same bits, as robot by robot.
    poses = np.empty((N_ROBOTS, 3))
    np.multiply(world.x, s, out=poses[:, 0])
    np.multiply(world.y, s, out=poses[:, 1])
    poses[:, 2] = wrap(world.th + (math.pi if s < 0 else 0.0))
    h = world.holder
    holder = h - own_idx.start if h in own_idx else -1
    view = WorldView(
        ball=np.array([s * world.bx, s * world.by]),
        own=poses[own_idx.start:own_idx.stop],
        opponents=poses[opp_idx.start:opp_idx.stop],
        holder=holder,
        held_s=max(0.0, world.t - world.hold_start) if holder >= 0 else 0.0,
        time_s=world.t,
        own_active=world.active[own_idx.start:own_idx.stop].copy(),
        opponents_active=world.active[opp_idx.start:opp_idx.stop].copy(),
    )
    return view, list(own_idx)
