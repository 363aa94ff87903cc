"""World invariants, checked after every step in debug mode (``play_match(debug=True)``).

- every number is finite;
- the ball is on the carpet or in a goal;
- at most one holder, an active robot with the ball at its front;
- no two active robots overlap by more than ``OVERLAP_TOL_M``;
- no active field player stands in its own penalty area (with the illegal
  defender rule on, the referee removes one that enters it at once; without it,
  only the ball holder can be carried in by its dribble).
"""

from __future__ import annotations

import math

from gsscli.errors import InvariantError
from gsscli.sim.config import MatchConfig
from gsscli.sim.dynamics import in_own_area
from gsscli.sim.state import N_ROBOTS, Consts, World, is_keeper

OVERLAP_TOL_M = 0.03
"""Largest robot–robot penetration tolerated: contact resolution is iterative and a
field player held at its penalty area's edge can be squeezed a little."""


def check_world(w: World, c: Consts, cfg: MatchConfig) -> None:
    """Raise :class:`InvariantError` naming the first broken invariant."""

    def fail(msg: str) -> None:
        raise InvariantError(f"t={w.t:.2f}s: {msg}")

    values = [w.bx, w.by, w.bvx, w.bvy, *w.x, *w.y, *w.th, *w.vx, *w.vy]
    if not all(math.isfinite(v) for v in values):
        fail("a position or velocity is not finite")
    in_goal = abs(w.bx) > c.half_length and abs(w.by) < c.half_goal
    on_carpet = abs(w.bx) <= c.carpet_x + 1e-9 and abs(w.by) <= c.carpet_y + 1e-9
    if not (on_carpet or in_goal):
        fail(f"ball off the carpet at ({w.bx:.3f}, {w.by:.3f})")
    if w.holder >= 0:
        i = w.holder
        if not w.active[i]:
            fail(f"holder {i} is not on the field")
        reach = c.robot_r[i] + c.ball_r
        fx = w.x[i] + reach * math.cos(w.th[i])
        fy = w.y[i] + reach * math.sin(w.th[i])
        if math.hypot(fx - w.bx, fy - w.by) > 1e-6:
            fail(f"held ball is not at holder {i}'s front")
        if w.plan is None or w.plan.robot != i:
            fail(f"holder {i} has no plan of its own")
    act = [i for i in range(N_ROBOTS) if w.active[i]]
    for a, i in enumerate(act):
        for j in act[a + 1:]:
            gap = math.hypot(w.x[i] - w.x[j], w.y[i] - w.y[j]) - c.robot_r[i] - c.robot_r[j]
            if gap < -OVERLAP_TOL_M:
                fail(f"robots {i} and {j} overlap by {-gap:.3f} m")
    for i in act:
        if is_keeper(i) or not in_own_area(w, c, i):
            continue
        if cfg.referee.illegal_defender or i != w.holder:
            fail(f"field player {i} is in its own penalty area")
