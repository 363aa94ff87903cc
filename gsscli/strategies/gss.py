"""The GSS strategy: maximise the expected Game Situation Score (paper sec. 3.4–3.5)."""

from __future__ import annotations

from typing import Any

import numpy as np

from gsscli.decision import DecisionMap, decide
from gsscli.strategies.base import Action, Strategy, StrategyParams, WorldView


class GSSParams(StrategyParams):
    """Parameters of the GSS strategy; the model's constants come from the team's
    ``ModelParams`` (``configs/model.yaml``)."""


class GSSStrategy(Strategy):
    name = "gss"
    description = "Decision map maximising the expected Game Situation Score (the paper's method)"
    Params = GSSParams

    def decision_map(self, view: WorldView, rng: np.random.Generator) -> DecisionMap:
        t = self.team
        return decide(
            t.model, t.params, t.kick_arrays, view.ball, view.own, view.opponents,
            view.holder, view.held_s, rng=rng,
        )

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        dm = self.decision_map(view, rng)
        a = dm.action()
        info: dict[str, Any] | None = None
        if record:
            info = compact_map(dm)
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
