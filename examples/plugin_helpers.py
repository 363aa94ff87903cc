"""A worked plug-in using the helpers every Strategy has: gss(), aim(), decision_map().

    gss match examples/plugin_helpers_match.yaml
    gss strategies examples/plugin_helpers.py:LeadingPass      # its parameters
    gss strategies --check examples/plugin_helpers.py:LeadingPass

`LeadingPass` looks at a spot a little ahead of every teammate on the field; if
the team's GSS (P(we score next) − P(they score next)) is clearly higher there than
where the ball is now, it passes there with its pass kick, aimed so that the kick's
*mean* stop point is the spot (``self.aim`` allows for the kick's μ_θ and walks the
ball to the right distance). Otherwise it does what the paper's method would: the
best point of the GSS decision map (``self.decision_map``).

What the contract guarantees (README, "Scripting and learning"):

- ``view.own[k]`` is always the team's robot k (0 the goalkeeper), also after a robot
  is sent off: it keeps its row and ``view.own_active[k]`` is False (likewise
  ``view.opponents_active``). Skip inactive robots; their pose is where they wait.
- The Action is checked: a kick not in the team's table (``""`` means hold), NaN,
  ``None`` or a wrong type end the match with exit 3 and a message naming the team,
  the strategy, the match's seed, the time and the value.
- ``print`` inside a strategy goes to stderr, never into ``--json`` output.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from gsscli.strategies import Action, Strategy, StrategyParams


class LeadingPass(Strategy):
    """Pass ahead of the teammate where the GSS is best; else the GSS decision map."""

    description = "Leading pass where the GSS is highest, else the paper's decision map"

    class Params(StrategyParams):
        kick: str = Field("forward", description="the kick used for passes (team table)")
        lead_m: Annotated[float, Field(ge=0, le=2, description="how far ahead of the "
                                       "teammate (+x) the pass goes, m")] = 0.3
        min_gain: Annotated[float, Field(ge=0, le=2, description="pass only if the GSS "
                                         "there beats the GSS at the ball by this much")] = 0.1
        max_walk_m: Annotated[float, Field(ge=0, le=5, description="pass only to "
                                           "teammates this close to the kick's mean "
                                           "distance, m")] = 0.5

    def decide(self, view, rng, *, record=False):
        p = self.params
        on = view.own_active if view.own_active is not None else np.ones(len(view.own), bool)
        kick = next(k for k in self.team.kicks.kicks if k.name == p.kick)
        ball = np.asarray(view.ball, dtype=float)
        # Field players on the field, ahead of the ball, at about the kick's distance
        # (the holder walks the ball the difference, and holding it costs time).
        mates = [k for k in range(1, len(view.own)) if k != view.holder and on[k]
                 and view.own[k, 0] > ball[0]
                 and abs(np.hypot(*(view.own[k, :2] - ball)) - kick.mu_r) < p.max_walk_m]
        if mates:
            spots = np.array([[view.own[k, 0] + p.lead_m, view.own[k, 1]] for k in mates])
            values = self.gss(spots)  # the team's GSS at each spot, this view's robots
            best = int(np.argmax(values))
            if values[best] >= self.gss(view.ball)[0] + p.min_gain:
                action = self.aim(view, spots[best], p.kick)
                info = {"type": "leading-pass", "mate": mates[best],
                        "gss": round(float(values[best]), 4)} if record else None
                return Action(action.displacement, action.rotation, action.kick,
                              target=action.target, info=info)
        a = self.decision_map(view, rng).action()  # the paper's choice
        return Action(a.displacement, a.rotation, a.kick, target=a.target)
