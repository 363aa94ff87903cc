"""The strategy interface: the only thing in which two simulated teams differ.

A strategy sees the world in its own team's frame (attacking +x; the simulator
turns the field by 180° for the team attacking −x) and returns a ball control
action, BCA = (Δx, Δθ, kick) (paper eq. 2), for the robot that holds the ball.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from gsscli.model.possession import Possession
from gsscli.model.team import TeamContext


class StrategyParams(BaseModel):
    """Base of every strategy's parameter block (strict, like all configs)."""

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


def turn_in_place(view: WorldView, heading: float) -> float:
    """Δθ (rad, wrapped) that turns the holder to ``heading``."""
    from gsscli.model.geometry import wrap_scalar

    return wrap_scalar(heading - float(view.own[view.holder, 2]))
