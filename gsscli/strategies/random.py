"""`random`: a feasible ball control action at random — the sanity floor (spec/baselines.md).

A kick drawn uniformly from the team's table and a heading drawn uniformly among
those the holder can turn to within its remaining holding time (turning in place at
ω_R, so the reachable headings are an arc of half-width min(π, ω_R · (T_hold −
t_held)) around the current one), both from the match's Generator.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.strategies.base import Action, Strategy, StrategyParams, WorldView


class RandomParams(StrategyParams):
    """`random` has no parameters."""


class RandomStrategy(Strategy):
    """Uniformly random kick and reachable heading."""

    name = "random"
    description = "A uniformly random kick and heading among those feasible in the holding time"
    Params = RandomParams

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        """Draw a kick and a heading reachable in the holding time left, uniformly."""
        kicks = self.team.kicks.kicks
        model = self.team.model
        remaining = max(model.t_hold - view.held_s, 0.0)
        half_arc = min(math.pi, model.omega * remaining)
        k = kicks[int(rng.integers(len(kicks)))]
        rot = float(rng.uniform(-half_arc, half_arc)) if half_arc > 0 else 0.0
        aim = float(view.own[view.holder, 2]) + rot + k.mu_theta
        bx, by = float(view.ball[0]), float(view.ball[1])
        target = (bx + k.mu_r * math.cos(aim), by + k.mu_r * math.sin(aim))
        info = {"type": "random", "kick": k.name, "rotation": round(rot, 4)} if record else None
        return Action(displacement=(0.0, 0.0), rotation=rot, kick=k.name, target=target,
                      info=info)
