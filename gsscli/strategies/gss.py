"""The GSS strategy: maximise the expected Game Situation Score (paper sec. 3.4–3.5)."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from gsscli.model.decision import DecisionMap, decide
from gsscli.model.rules import GOAL_FOR
from gsscli.strategies.base import Action, Strategy, StrategyParams, WorldView


class GSSParams(StrategyParams):
    """Parameters of the GSS strategy; the model's constants come from the team's
    ``ModelParams`` (``configs/model.yaml``).

    ``shoot_margin`` is a remedy for a quirk of the model, off by default (0, the
    paper's rule: always the point of largest π̂). Near the goal a free ball that the
    own team reaches first scores almost as high as a goal (eq. 13 saturates), so the
    map often prefers a short push to the robot itself over a shot, whose filtered
    value loses the part of its spread that ends beside the posts. With a margin m > 0
    the robot shoots whenever the best feasible shot (a target whose roll enters the
    attacked goal) scores at least π̂_best − m. Measured in the simulator (full
    matches against ``greedy``): faithful +1.75 goals a match, ``shoot_margin: 0.4``
    +6.0; details in ``docs/simulator.md`` and ``docs/model.md``.
    """

    shoot_margin: Annotated[float, Field(ge=0.0, le=2.0)] = 0.0


class GSSStrategy(Strategy):
    name = "gss"
    description = "Decision map maximising the expected Game Situation Score (the paper's method)"
    Params = GSSParams

    def decision_map(self, view: WorldView, rng: np.random.Generator) -> DecisionMap:
        return decide(self.team, view, rng)

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        dm = self.decision_map(view, rng)
        a = dm.action()
        margin = self.params.shoot_margin if isinstance(self.params, GSSParams) else 0.0
        if margin > 0.0 and not a.goal:
            shot = dm.best_of(dm.code == GOAL_FOR)
            if shot is not None and shot.score >= a.score - margin:
                a = shot
        info: dict[str, Any] | None = None
        if record:
            info = compact_map(dm)
            info["best"] = a.flat_index  # the choice, after any shoot_margin override
        return Action(
            displacement=a.displacement, rotation=a.rotation, kick=a.kick,
            target=a.target, info=info,
        )


def compact_map(dm: DecisionMap) -> dict[str, Any]:
    """A decision map small enough to log per kick: grid, final scores (3 decimals)."""
    return {
        "type": "gss",
        "ball": [round(float(v), 4) for v in dm.ball],
        "radii": [round(float(r), 4) for r in dm.radii],
        "headings": [round(float(h), 5) for h in dm.headings],
        "score": np.round(dm.score, 3).tolist(),
        "best": int(dm.best),
        "gss_now": round(dm.gss_now, 4),
    }
