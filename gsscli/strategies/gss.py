"""The GSS strategy: maximise the expected Game Situation Score (paper sec. 3.4–3.5)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Annotated, Any

import numpy as np
from pydantic import Field

from gsscli.model.decision import DecisionMap, decide
from gsscli.model.rules import GOAL_FOR
from gsscli.strategies.base import (
    Action,
    PolarLayer,
    ReplayView,
    Strategy,
    StrategyParams,
    WorldView,
)


class GSSParams(StrategyParams):
    """Parameters of the GSS strategy.

    The model's constants come from the team's ``ModelParams`` (``configs/model.yaml``).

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
    """The paper's strategy: the kick of largest expected GSS on the decision map (eq. 21)."""

    name = "gss"
    description = "Decision map maximising the expected Game Situation Score (the paper's method)"
    Params = GSSParams

    def decision_map(self, view: WorldView, rng: np.random.Generator | None = None
                     ) -> DecisionMap:
        """Build the decision map of ``view`` (:func:`gsscli.model.decision.decide`).

        Sent-off robots are left out.
        """
        return decide(self.team, view.active_only(), rng)

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        """Choose the best point of the decision map (or a shot, with ``shoot_margin``)."""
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


    @classmethod
    def replay_view(
        cls, record: Mapping[str, Any], kicks: Sequence[Mapping[str, Any]] | None = None
    ) -> ReplayView | None:
        """Draw the decision map (:func:`compact_map`) as a polar layer of π̂, the chosen point."""
        return map_view(record)


def map_view(record: Mapping[str, Any]) -> ReplayView:
    """Return a logged :func:`compact_map` as a replay view: π̂ over the polar grid."""
    ball = [float(v) for v in record["ball"]]
    radii = [float(r) for r in record["radii"]]
    headings = [float(h) for h in record["headings"]]
    rows = record["score"]
    if len(rows) != len(radii) or any(len(row) != len(headings) for row in rows):
        raise ValueError("score is not a radii × headings grid")
    # eq. 21 gives −1 to an infeasible point
    values = [None if v <= -1.0 else float(v) for row in rows for v in row]
    best = int(record["best"])
    chosen_value = values[best]
    r, h = radii[best // len(headings)], headings[best % len(headings)]
    chosen = [ball[0] + r * math.cos(h), ball[1] + r * math.sin(h)]
    feasible = [v for v in values if v is not None]
    if chosen_value is None:
        verdict = "infeasible"
    else:
        higher = sum(v > chosen_value for v in feasible)
        verdict = f"{chosen_value:+.3f}" + (f" ({higher} points higher)" if higher else
                                            f" — the best of {len(feasible)} feasible points")
    gss_now = record.get("gss_now")
    layer: PolarLayer = {"kind": "polar", "centre": ball, "radii": radii, "headings": headings,
                         "values": values, "label": "π̂", "missing": "infeasible"}
    return {
        "ball": ball,
        "layers": [layer],
        "chosen": chosen,
        "value": chosen_value,
        "legend": {"label": "final score π̂ of each point", "range": None},
        "facts": [("chosen π̂", verdict),
                  ("GSS now", "—" if gss_now is None else f"{float(gss_now):+.3f}")],
        "notes": [f"The robot scored {len(values)} objective points ({len(radii)} radii × "
                  f"{len(headings)} headings around the ball) by the final score π̂ = π̃ − "
                  "ν₂·t_d and kicked towards the best. Grey: infeasible (the robot cannot "
                  "line up a kick there within the holding time)."],
    }


def compact_map(dm: DecisionMap) -> dict[str, Any]:
    """Return a decision map small enough to log per kick: grid, final scores (3 decimals)."""
    return {
        "type": "gss",
        "ball": [round(float(v), 4) for v in dm.ball],
        "radii": [round(float(r), 4) for r in dm.radii],
        "headings": [round(float(h), 5) for h in dm.headings],
        "score": np.round(dm.score, 3).tolist(),
        "best": int(dm.best),
        "gss_now": round(dm.gss_now, 4),
    }
