"""A plug-in strategy in ten lines: pass to the teammate farthest up the field."""
import math

from gsscli.strategies import Action, Strategy, StrategyParams


class PassForward(Strategy):
    """Kick the ball to the teammate farthest up the field."""

    class Params(StrategyParams):
        kick: str = "forward"  # a kick of the team's table

    def decide(self, view, rng, *, record=False):
        on = view.own_active if view.own_active is not None else [True] * len(view.own)
        mate = max((r for i, r in enumerate(view.own) if i != view.holder and on[i]),
                   key=lambda r: r[0])  # a sent-off robot keeps its row, marked inactive
        aim = math.atan2(mate[1] - view.ball[1], mate[0] - view.ball[0])
        return Action((0.0, 0.0), aim - view.own[view.holder][2], self.params.kick)
