"""A plug-in strategy in ten lines: pass to the teammate farthest up the field."""
import math

from gsscli.strategies import Action, Strategy, StrategyParams


class PassForward(Strategy):
    """Kick the ball to the teammate farthest up the field."""

    class Params(StrategyParams):
        kick: str = "forward"  # a kick of the team's table

    def decide(self, view, rng, *, record=False):
        mate = max((r for i, r in enumerate(view.own) if i != view.holder  # on the field:
                    and (view.own_active is None or view.own_active[i])), key=lambda r: r[0])
        aim = math.atan2(mate[1] - view.ball[1], mate[0] - view.ball[0])
        return Action((0.0, 0.0), aim - view.own[view.holder][2], self.params.kick)
