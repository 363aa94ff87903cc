r"""The Game Situation Score, eqs. 3–16, vectorised over ball positions.

.. math::

    GSS(S) = P(\omega_g \mid S) - P(\omega'_g \mid S)

evaluated for N ball positions at once with the robots R fixed, exactly as written
out in ``spec/gss.md`` (items 1–10). Each step below carries the paper's equation
number. No Python loop runs over ball positions.

References
----------
P. Guerrero, J. Ruiz-del-Solar, G. Díaz. Probabilistic Decision Making in Robot
Soccer. RoboCup 2007: Robot Soccer World Cup XI, LNAI 5001, Springer, 2008.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import overload

import numpy as np
from numpy.typing import NDArray

from gsscli.configs.models import FieldConfig, KickTable, ModelParams, RefereeConfig, RobotConfig
from gsscli.model.context import ModelContext
from gsscli.model.geometry import FloatArray, Geometry
from gsscli.model.native import kernels
from gsscli.model.native.layout import (
    AFTER_RIVAL,
    ALIGN,
    CATCH,
    FREE,
    GIVEN_CATCH,
    GSS,
    OPENING,
    P_CATCH,
    P_TEAM,
    ROWS,
)


def make_geometry(field: FieldConfig, referee: RefereeConfig | None = None) -> Geometry:
    """Build the scorer's :class:`Geometry` of ``field`` under ``referee``'s rules."""
    referee = referee or RefereeConfig()
    return Geometry(
        half_length=field.half_length,
        half_width=field.half_width,
        half_goal=field.half_goal,
        throw_in_y=field.half_width - field.throw_in_inset_m,
        throw_in_x=field.half_length - field.throw_in_end_margin_m,
        out_shift=referee.out_shift_m,
        border_side=field.border_side_m,
        border_end=field.border_end_m,
        goal_depth=field.goal_depth_m,
    )


def make_context(
    field: FieldConfig,
    robot: RobotConfig,
    params: ModelParams,
    kicks: KickTable,
    kicks_opp: KickTable | None = None,
    referee: RefereeConfig | None = None,
) -> ModelContext:
    """Flatten the configs into a :class:`ModelContext`."""
    ko = kicks_opp or kicks
    return ModelContext(
        geo=make_geometry(field, referee),
        v=robot.speed_m_s,
        omega=robot.turn_rate_rad_s,
        nu1=params.nu1_hz,
        nu2=params.nu2_hz,
        tau=params.tau_s,
        t_hold=params.hold_time_s,
        mu_max=kicks.mu_max,
        sigma_theta=kicks.mean_sigma_theta,
        mu_max_opp=ko.mu_max,
        sigma_theta_opp=ko.mean_sigma_theta,
        v_dribble=robot.dribble_speed,
    )


def swapped(ctx: ModelContext) -> ModelContext:
    """Return the same context seen by the other team (its kick table becomes 'own')."""
    return ModelContext(
        **{
            **asdict(ctx),
            "geo": ctx.geo,
            "mu_max": ctx.mu_max_opp,
            "sigma_theta": ctx.sigma_theta_opp,
            "mu_max_opp": ctx.mu_max,
            "sigma_theta_opp": ctx.sigma_theta,
        }
    )


class _Row:
    """A field of :class:`GSSBreakdown`: row ``row`` of team ``team`` of the kernel's rows."""

    __slots__ = ("key",)

    def __init__(self, row: int, team: int) -> None:
        self.key = (row, team)

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> _Row: ...

    @overload
    def __get__(self, obj: GSSBreakdown, owner: type | None = None) -> FloatArray: ...

    def __get__(self, obj: GSSBreakdown | None, owner: type | None = None) -> FloatArray | _Row:
        if obj is None:
            return self
        out: FloatArray = obj.rows[self.key]  # a view, made when read
        return out


class GSSBreakdown:
    """GSS and its terms for N ball positions; every field is an (N,) array.

    The terms are NaN where the ball is in a goal (eq. 4 decides those alone). The
    fields are views of the scorer kernel's output (as before), made when read: making
    all nineteen up front (and a frozen dataclass's nineteen ``__setattr__``) took 58 %
    of a one-point :func:`gss` (docs/performance.md, "Fifteenth session").
    ``catcher``, ``catcher_opp``: indices into the own robots and the opponents;
    ``in_goal``: +1 ball in the attacked goal, −1 in the own goal, 0 in play.
    """

    __slots__ = ("catchers", "in_goal", "rows")

    FIELDS = ("gss", "p_own", "p_opp", "p_catch", "t_catch", "t_catch_opp", "catcher",
              "catcher_opp", "t_free", "t_free_opp", "t_align", "t_align_opp", "opening",
              "opening_opp", "own_after_own", "own_after_opp", "opp_after_opp",
              "opp_after_own", "in_goal")

    gss = _Row(GSS, 0)  # eq. 3
    p_own = _Row(P_TEAM, 0)
    p_opp = _Row(P_TEAM, 1)
    p_catch = _Row(P_CATCH, 0)
    t_catch = _Row(CATCH, 0)
    t_catch_opp = _Row(CATCH, 1)
    t_free = _Row(FREE, 0)
    t_free_opp = _Row(FREE, 1)
    t_align = _Row(ALIGN, 0)
    t_align_opp = _Row(ALIGN, 1)
    opening = _Row(OPENING, 0)
    opening_opp = _Row(OPENING, 1)
    own_after_own = _Row(GIVEN_CATCH, 0)
    own_after_opp = _Row(AFTER_RIVAL, 0)
    opp_after_opp = _Row(GIVEN_CATCH, 1)
    opp_after_own = _Row(AFTER_RIVAL, 1)

    rows: FloatArray  # (ROWS, 2, N): the kernel's rows (``layout``), both teams
    catchers: NDArray[np.int64]  # (2, N)
    in_goal: NDArray[np.int8]

    def __init__(self, rows: FloatArray, catchers: NDArray[np.int64],
                 in_goal: NDArray[np.int8]) -> None:
        object.__setattr__(self, "rows", rows)
        object.__setattr__(self, "catchers", catchers)
        object.__setattr__(self, "in_goal", in_goal)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"GSSBreakdown is read-only (cannot set {name!r})")

    @property
    def catcher(self) -> NDArray[np.int64]:
        """Index into the own robots of the catcher at each position."""
        return self.catchers[0]

    @property
    def catcher_opp(self) -> NDArray[np.int64]:
        """Index into the opponents of their catcher at each position."""
        return self.catchers[1]

    def __repr__(self) -> str:
        return "GSSBreakdown(" + ", ".join(f"{f}={getattr(self, f)!r}" for f in self.FIELDS) + ")"


def reach_times(
    ctx: ModelContext, ball: FloatArray, robots: FloatArray
) -> tuple[FloatArray, FloatArray]:
    r"""Time for each robot to reach each ball position (eq. 8), and its arrival heading.

    .. math:: t(b) = \frac{|b - x|}{v_R} + \frac{|wrap(\angle(b - x) - \theta)|}{\omega_R}

    Parameters
    ----------
    ball : (N, 2); robots : (n, 3) poses (x, y, θ).

    Returns
    -------
    t : (n, N) seconds; heading : (n, N) the heading a robot arrives with —
    angle(b − x), or its own θ when it already stands at the ball. Robots come
    first so that the long axis of ball positions is innermost (numpy is slow on
    short inner axes).
    """
    ball = np.asarray(ball, dtype=np.float64).reshape(-1, 2)
    robots = np.asarray(robots, dtype=np.float64).reshape(-1, 3)
    shape = (len(robots), len(ball))
    t, heading = np.empty(shape), np.empty(shape)
    kernels().reach_rows(ball[:, 0], ball[:, 1], robots, float(ctx.v), float(ctx.omega), t,
                         heading)
    return t, heading


def _inputs(ball: FloatArray, own: FloatArray, opp: FloatArray
            ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the scorer's inputs as float arrays (N, 2), (n, 3), (m, 3); n, m ≥ 1."""
    ball = np.asarray(ball, dtype=np.float64).reshape(-1, 2)
    own = np.asarray(own, dtype=np.float64).reshape(-1, 3)
    opp = np.asarray(opp, dtype=np.float64).reshape(-1, 3)
    if len(own) == 0 or len(opp) == 0:
        raise ValueError("the GSS needs at least one robot in each team")
    return ball, own, opp


def _score(ctx: ModelContext, ball: FloatArray, own: FloatArray, opp: FloatArray
           ) -> tuple[FloatArray, NDArray[np.int64], NDArray[np.int8]]:
    """Run the scorer kernel: its rows (ROWS, 2, N), the catchers (2, N) and eq. 4's codes."""
    ball, own, opp = _inputs(ball, own, opp)
    n = len(ball)
    res = np.empty((ROWS, 2, n))
    catcher = np.empty((2, n), dtype=np.int64)
    in_goal = np.zeros(n, dtype=np.int8)  # eq. 4, in the kernel
    if n:
        kernels().score_rows(ball[:, 0], ball[:, 1], own, opp, ctx.kernel_constants, res, catcher,
                             in_goal)
    return res, catcher, in_goal


def gss_values(ctx: ModelContext, ball: FloatArray, own: FloatArray, opp: FloatArray
               ) -> FloatArray:
    """GSS (eq. 3) only, for N ball positions: :func:`gss`'s ``gss`` without the breakdown.

    The same bits; the kernel stores the GSS row alone
    (:func:`gsscli.model.native.scorer_kernel.gss_rows`).
    """
    ball, own, opp = _inputs(ball, own, opp)
    n = len(ball)
    out = np.empty(n)
    if n:
        kernels().gss_rows(ball[:, 0], ball[:, 1], own, opp, ctx.kernel_constants,
                           out.reshape(1, 1, n))
    return out


def gss(
    ctx: ModelContext, ball: FloatArray, own: FloatArray, opp: FloatArray
) -> GSSBreakdown:
    """GSS for N ball positions with the robots fixed (eqs. 3–16).

    Parameters
    ----------
    ctx : model constants; ball : (N, 2) or (2,) ball positions in the own frame (m);
    own : (n, 3) own robots; opp : (m, 3) opponents (x, y, θ in m, m, rad);
    n, m ≥ 1.

    Returns
    -------
    GSSBreakdown with (N,) arrays; ``gss`` is in [−1, 1].

    Eqs. 3–16 are one compiled loop over the positions
    (:func:`gsscli.model.native.scorer_kernel.score_rows`), eq. 4 (a ball in a goal)
    included.
    """
    return GSSBreakdown(*_score(ctx, ball, own, opp))
