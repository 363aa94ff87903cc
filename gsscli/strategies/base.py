"""The strategy interface: the only thing in which two simulated teams differ.

A strategy sees the world in its own team's frame (attacking +x; the simulator
turns the field by 180° for the team attacking −x) and returns a ball control
action, BCA = (Δx, Δθ, kick) (paper eq. 2), for the robot that holds the ball.
"""

from __future__ import annotations

import functools
import math
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal, TypedDict

import numpy as np
from numpy.typing import NDArray
from pydantic import ConfigDict

from gsscli.configs.models import NumbersOnly
from gsscli.model.possession import Possession
from gsscli.model.team import TeamContext


class StrategyParams(NumbersOnly):
    """Base of every strategy's parameter block.

    Strict, like all configs: unknown keys, NaN/inf and booleans for numbers are
    refused.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


@dataclass(frozen=True)
class WorldView(Possession):
    """The world as one team sees it, in its own frame (m, rad).

    ball : (2,); own : (n, 3) own robots (x, y, θ), index 0 the goalkeeper;
    opponents : (m, 3); holder : index into ``own`` of the robot with the ball;
    held_s : how long it has held it (s); time_s : match clock (s). A
    :class:`~gsscli.model.possession.Possession` (what the model decides about) with
    the clock.

    In a match every robot keeps its index for the whole match: ``own[k]`` is always
    the team's robot k (0 the goalkeeper), ``opponents[k]`` the opponents' robot k,
    and a robot sent off stays in its row, marked False in ``own_active`` /
    ``opponents_active`` (its pose is where it waits, off the field: ignore it). None
    (the default, for views built by hand) means every robot is on the field.
    :meth:`active_only` gives the view with the sent-off rows left out, which is what
    the GSS model (:func:`gsscli.model.decision.decide`) expects.
    """

    time_s: float = 0.0
    own_active: NDArray[np.bool_] | None = None
    opponents_active: NDArray[np.bool_] | None = None

    @property
    def all_active(self) -> bool:
        """Every robot of both teams is on the field."""
        return ((self.own_active is None or bool(self.own_active.all()))
                and (self.opponents_active is None or bool(self.opponents_active.all())))

    def active_only(self) -> WorldView:
        """Return this view without the sent-off robots (the view itself if nobody is off).

        Rows are renumbered and ``holder`` with them (−1 if the holder itself is off).
        """
        if self.all_active:
            return self
        own_on = (np.ones(len(self.own), dtype=bool) if self.own_active is None
                  else np.asarray(self.own_active, dtype=bool))
        opp_on = (np.ones(len(self.opponents), dtype=bool) if self.opponents_active is None
                  else np.asarray(self.opponents_active, dtype=bool))
        holder = (int(np.count_nonzero(own_on[:self.holder]))
                  if 0 <= self.holder < len(own_on) and own_on[self.holder] else -1)
        return WorldView(ball=self.ball, own=self.own[own_on].reshape(-1, 3),
                         opponents=self.opponents[opp_on].reshape(-1, 3), holder=holder,
                         held_s=self.held_s, time_s=self.time_s)


@dataclass(frozen=True)
class Action:
    """A ball control action in the team's own frame.

    displacement : (Δx, Δy) from the ball to the spot the robot kicks from (m);
    rotation : Δθ, the turn relative to the holder's current heading (rad);
    kick : the kick's name in the team's table, or :data:`NO_KICK` (``""``) to hold
        the ball (displacement and rotation are then ignored) until the referee calls
        it;
    target : where the strategy means the ball to stop (m), if it has one;
    info : compact decision data for replays and reports (only when asked).
    """

    displacement: tuple[float, float]
    rotation: float
    kick: str
    target: tuple[float, float] | None = None
    info: dict[str, Any] | None = None


#: ``Action.kick`` for "no kick": the holder keeps the ball until the referee calls it.
NO_KICK = ""


class PolarLayer(TypedDict, total=False):
    """A map over a polar grid around ``centre``: one cell per (radius, heading)."""

    kind: Literal["polar"]
    centre: Sequence[float]  # (x, y), m
    radii: Sequence[float]  # m, increasing
    headings: Sequence[float]  # rad
    values: Sequence[float | None]  # row-major (radius, heading); None: no value (grey)
    label: str  # the value's name, for the hover read-out (e.g. "π̂")
    missing: str  # what a None cell means (e.g. "infeasible")


class PointsLayer(TypedDict, total=False):
    """Candidate points, each a dot coloured by its value (the largest drawn on top)."""

    kind: Literal["points"]
    x: Sequence[float]  # m
    y: Sequence[float]  # m
    values: Sequence[float | None]


class ReplayView(TypedDict, total=False):
    """How one decision is drawn in a replay (:meth:`Strategy.replay_view`).

    Positions are in the deciding team's own frame, as in its :class:`WorldView`; the
    replay turns them into the world frame. Every key is optional.

    ball : (x, y) where the decision was made (the dribble to the kick spot starts here).
    layers : drawn under the kick's marks, in order, coloured by ``legend``'s scale.
    chosen : (x, y) the point the strategy chose (default: the kick's target).
    value : the chosen point's value, marked on the legend.
    legend : ``{"label": str, "range": [lo, hi] or None}``; None: from the layers' values.
    facts : ``[label, text]`` pairs shown beside the kick's own facts.
    table : ``{"columns": [str], "rows": [[str]], "highlight": row index or None}``.
    notes : paragraphs of plain text explaining the decision.
    """

    ball: Sequence[float]
    layers: list[PolarLayer | PointsLayer]
    chosen: Sequence[float] | None
    value: float | None
    legend: dict[str, Any]
    facts: list[tuple[str, str]]
    table: dict[str, Any]
    notes: list[str]


class Strategy(ABC):
    """Decides what the ball holder does. Subclasses set ``name`` and ``Params``."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    Params: ClassVar[type[StrategyParams]] = StrategyParams

    #: The view of the current (latest) decision: set whenever ``decide`` is called,
    #: so :meth:`gss` and :meth:`aim` need no view argument inside ``decide``.
    view: WorldView | None = None

    def __init__(self, team: TeamContext, params: StrategyParams | None = None) -> None:
        self.team = team
        self.params = params if params is not None else self.Params()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        fn = cls.__dict__.get("decide")
        if fn is None or getattr(fn, "__isabstractmethod__", False) \
                or getattr(fn, "_remembers_view", False):
            return

        @functools.wraps(fn)
        def decide(self: Strategy, view: WorldView, *args: Any, **kw: Any) -> Any:
            self.view = view  # for self.gss() / self.aim() without a view
            return fn(self, view, *args, **kw)

        decide._remembers_view = True  # type: ignore[attr-defined]
        cls.decide = decide  # type: ignore[method-assign]

    # ---- helpers for strategy authors ------------------------------------------------
    def _view_or_current(self, view: WorldView | None) -> WorldView:
        v = view if view is not None else self.view
        if v is None:
            raise ValueError("no view: pass one, or call this from inside decide()")
        return v

    def gss(self, points: Any, view: WorldView | None = None) -> NDArray[np.float64]:
        """Return the team's Game Situation Score at ``points`` (own frame, m).

        One value in [−1, 1] per point, with the robots of ``view`` (default: the view of
        the current decision) where they stand; sent-off robots are left out.

        ``points`` is one (x, y) or an (N, 2) array; returns an (N,) array.
        """
        from gsscli.model.scoring import gss_values  # the GSS alone: gss()'s bits, no terms

        v = self._view_or_current(view).active_only()
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        return gss_values(self.team.model, pts, v.own, v.opponents)

    def decision_map(self, view: WorldView, rng: np.random.Generator | None = None) -> Any:
        """Build the paper's decision map for ``view``'s holder.

        A :class:`gsscli.model.decision.DecisionMap`: every objective point's π, π̃, π̂,
        kick and dribble; ``.action()`` the best one); sent-off robots left out.
        ``rng`` feeds the Monte Carlo filter (pass ``decide``'s to stay reproducible).
        """
        from gsscli.model.decision import decide

        return decide(self.team, view.active_only(), rng)

    def aim(self, view: WorldView | None, point: Sequence[float], kick: str, *,
            dribble: bool = True) -> Action:
        """Return the :class:`Action` that sends ``kick``'s mean stop point to ``point``.

        ``point`` is in the own frame (m); the kick's mean deviation μ_θ is allowed for.

        The holder turns so that its heading plus μ_θ points from the ball at
        ``point``; with ``dribble`` (the default) it first walks the ball along that
        line until ``point`` is the kick's mean distance μ_r away (backwards if it is
        nearer than μ_r), so the mean stop point is ``point`` itself. Without
        ``dribble`` it kicks from where it stands and the mean stop point is μ_r along
        the line (the Action's ``target``). ``view`` None: the current decision's.
        """
        from gsscli.model.geometry import wrap_scalar

        v = self._view_or_current(view)
        names = self.team.kicks.names()
        if kick not in names:
            raise ValueError(f"kick {kick!r} is not in the team's table ({', '.join(names)})")
        k = self.team.kicks.kicks[names.index(kick)]
        bx, by = float(v.ball[0]), float(v.ball[1])
        px, py = float(point[0]), float(point[1])
        direction = math.atan2(py - by, px - bx)
        c, s = math.cos(direction), math.sin(direction)
        if dribble:
            walk = math.hypot(px - bx, py - by) - k.mu_r
            displacement, target = (walk * c, walk * s), (px, py)
        else:
            displacement, target = (0.0, 0.0), (bx + k.mu_r * c, by + k.mu_r * s)
        heading = direction - k.mu_theta
        rotation = wrap_scalar(heading - float(v.own[v.holder, 2]))
        return Action(displacement=displacement, rotation=rotation, kick=kick, target=target)

    @abstractmethod
    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        """Choose the BCA for ``view.own[view.holder]``; ``record`` asks for ``info``."""

    @classmethod
    def replay_view(
        cls, record: Mapping[str, Any], kicks: Sequence[Mapping[str, Any]] | None = None
    ) -> ReplayView | None:
        """How a decision record of this strategy is drawn in a replay (``gss replay``).

        Parameters
        ----------
        record : the ``info`` of an :class:`Action` this strategy returned with
            ``record=True``, as logged with the kick (JSON data, the team's own frame).
        kicks : the team's kick table as rows (``name``, ``mu_r`` m, ``mu_theta_deg``,
            ``sigma_r`` m, ``sigma_theta_deg``) when the log or the caller knows it.

        Returns
        -------
        ReplayView or None
            What to draw; None (the default) shows the kick's target only. A record
            this method cannot read may raise KeyError, IndexError, TypeError or
            ValueError: the replay then says the decision data could not be read.
        """
        return None


def turn_in_place(view: WorldView, heading: float) -> float:
    """Δθ (rad, wrapped) that turns the holder to ``heading``."""
    from gsscli.model.geometry import wrap_scalar

    return wrap_scalar(heading - float(view.own[view.holder, 2]))
