"""The strategy interface: the only thing in which two simulated teams differ.

A strategy sees the world in its own team's frame (attacking +x; the simulator
turns the field by 180° for the team attacking −x) and returns a ball control
action, BCA = (Δx, Δθ, kick) (paper eq. 2), for the robot that holds the ball.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Literal, TypedDict

import numpy as np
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
    held_s : how long it has held it; time_s : match clock. A
    :class:`~gsscli.model.possession.Possession` (what the model decides about) with
    the clock.
    """

    time_s: float = 0.0


@dataclass(frozen=True)
class Action:
    """A ball control action in the team's own frame.

    displacement : (Δx, Δy) from the ball to the spot the robot kicks from (m);
    rotation : Δθ, the turn relative to the holder's current heading (rad);
    kick : the kick's name in the team's table;
    target : where the strategy means the ball to stop (m), if it has one;
    info : compact decision data for replays and reports (only when asked).
    """

    displacement: tuple[float, float]
    rotation: float
    kick: str
    target: tuple[float, float] | None = None
    info: dict[str, Any] | None = None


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

    def __init__(self, team: TeamContext, params: StrategyParams | None = None) -> None:
        self.team = team
        self.params = params if params is not None else self.Params()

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
