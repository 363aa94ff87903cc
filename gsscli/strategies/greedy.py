"""`greedy`: turn to the opposite goal's centre and use the longest kick (spec/baselines.md)."""

from __future__ import annotations

import math

import numpy as np

from gsscli.strategies.base import Action, Strategy, StrategyParams, WorldView, turn_in_place


class GreedyParams(StrategyParams):
    """`greedy` has no parameters."""


class GreedyStrategy(Strategy):
    """Turn to the opposite goal's centre and use the longest kick (a baseline)."""

    name = "greedy"
    description = "Turn to the opposite goal's centre and use the longest kick"
    Params = GreedyParams

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        """Turn in place so that the longest kick aims at the goal's centre."""
        kicks = self.team.kicks.kicks
        longest = max(kicks, key=lambda k: k.mu_r)
        goal_x = self.team.field.half_length
        bx, by = float(view.ball[0]), float(view.ball[1])
        to_goal = math.atan2(-by, goal_x - bx)
        # Heading + μ_θ must point at the goal.
        rot = turn_in_place(view, to_goal - longest.mu_theta)
        target = (bx + longest.mu_r * math.cos(to_goal), by + longest.mu_r * math.sin(to_goal))
        info = {"type": "greedy", "target": list(target)} if record else None
        return Action(displacement=(0.0, 0.0), rotation=rot, kick=longest.name,
                      target=target, info=info)
