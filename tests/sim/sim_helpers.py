"""Helpers for the simulator tests: a world with every robot parked out of the way."""

from __future__ import annotations

from typing import Any

from gsscli.sim.config import MatchConfig
from gsscli.sim.plan import _execute_plan, plan_array, plan_update
from gsscli.sim.state import N_ROBOTS, Consts, World, make_consts, new_world


def config(a: str = "greedy", b: str = "greedy", **over: Any) -> MatchConfig:
    """A match config with two teams A and B and any top-level overrides."""
    return MatchConfig(teams=[{"name": "A", "strategy": a}, {"name": "B", "strategy": b}],
                       **over)


def parked_world(cfg: MatchConfig | None = None) -> tuple[World, Consts, MatchConfig]:
    """A world whose 8 robots stand in a row at y = −1.6 (in the field, outside both
    penalty areas, 0.5 m apart), facing +x; ball at rest on the centre spot."""
    cfg = cfg or config()
    c = make_consts(cfg)
    w = new_world()
    for i in range(N_ROBOTS):
        w.x[i], w.y[i], w.th[i] = -2.0 + 0.5 * i, -1.6, 0.0
    return w, c, cfg


def execute_plan(world: World, consts: Consts, budget: float) -> bool:
    """Advance the holder's plan by ``budget`` s with the compiled plan alone; True: kick now."""
    p, i = world.plan, world.holder
    if p is None or i < 0:
        return False
    pl = plan_array(p)
    kick = _execute_plan(world.rob, world.ball, consts.k, consts.rr, pl, i, world.t, budget)
    plan_update(p, pl)
    return bool(kick)
