"""Stretches of steps in one compiled call, while nothing needs Python (a mixin of the match).

Most steps of a match call no strategy and no rule: the ball rolls free and nobody
takes it, or the holder dribbles and pivots towards its kick (or holds still in a
grab, an opponent pressing it). :class:`Stretches`
plays such steps in one compiled call each — a free ball with
:func:`gsscli.sim.stepper.quiet_steps`, the holder's plan with
:func:`gsscli.sim.stepper.held_steps` — and returns to Python at the first step that
needs it (a take, a kick, the end of a grab, anything for the referee, the other
team's first touch of a rolling kick), which it then finishes as ``Match.step``
finishes a step. The same compiled calls on the same values as step by step, so the
same bits: only the Python around each step is saved (docs/performance.md, "Fourth
round").
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gsscli.sim import stepper
from gsscli.sim.config import MatchConfig
from gsscli.sim.plan import plan_array, plan_update
from gsscli.sim.result import TeamTally
from gsscli.sim.state import Consts, World, team_of

__all__ = ["Stretches"]


class Stretches:
    """The stretches half of :class:`gsscli.sim.match._Match` (a mixin; it owns the state)."""

    cfg: MatchConfig
    c: Consts
    w: World
    tally: list[TeamTally]
    pos_team: int
    last_kick: int
    kick_touched: bool
    _before: np.ndarray  # (2,): the ball before the last step of a stretch
    # The match's own methods: one step, the holder's kick, the end of a step.
    step: Callable[[], None]
    kick: Callable[[], None]
    after_step: Callable[[int, float, float], None]

    def quiet_steps(self, k: int, n_max: int) -> int:
        """Play a free ball for up to ``n_max`` steps from step ``k``; return how many.

        For no holder (with ball contests too: nobody holds a ball to contest): stops
        after a take, anything for the referee, or a touch of a rolling kick by the
        other team. (With contests ``Match.after_step`` calls the referee every step;
        with a free ball and nothing due it has nothing to call.)
        """
        lk = self.last_kick
        watch = team_of(lk) if lk >= 0 and not self.kick_touched else -1
        n, due = stepper.quiet_steps(self.w, self.c, k, n_max, watch, self._before)
        self._finish(k, n, due)
        return n

    def held_steps(self, k: int, n_max: int) -> int:
        """Play the holder's plan for up to ``n_max`` steps from step ``k``; return how many.

        For a holder with a plan: stops after the step whose plan kicks (the kick is
        made here, then that step's compiled call), that has anything for the referee
        or, with ball contests, that ends with an opponent taking the ball (the steal is
        ``Match.after_step``'s); a step whose grab is over is played by ``step`` (the
        strategy decides).
        """
        w, plan = self.w, self.w.plan
        assert plan is not None
        pl = plan_array(plan)
        ph = self.cfg.physics
        steal = ph.steal_time_s if ph.contest else -1.0
        n, due, kick = stepper.held_steps(w, self.c, pl, k, n_max, steal, self._before)
        plan_update(plan, pl)
        if n == 0:
            self.step()
            return 1
        if kick:
            w.t = (k + n - 1) * self.cfg.dt_s
            self.kick()
            due = stepper.step(w, self.c)
        self._finish(k, n, due)
        return n

    def _finish(self, k: int, n: int, due: int) -> None:
        """Finish the last of ``n`` steps from ``k`` as ``Match.step`` does (its ``due``)."""
        if self.pos_team >= 0:
            tally = self.tally[self.pos_team]
            for _ in range(n - 1):  # one addition a step, as step() adds: the same sum
                tally.possession_s += self.c.dt
        self.w.t = (k + n - 1) * self.cfg.dt_s
        self.after_step(due, float(self._before[0]), float(self._before[1]))
