"""Run one of the decision core's stages many times, for a sampling profiler to look at.

Usage (docs/performance.md, "Ninth round")::

    perf record -o d.data python scripts/profile_loop.py decide 10000
    perf report -i d.data --sort symbol             # the share of each kernel and libm call
    perf annotate -i d.data --stdio -s SYMBOL       # the instructions inside one of them

    python scripts/profile_loop.py kick 20000 --situation configs/situations/open_goal.yaml
    python scripts/profile_loop.py gss 30000        # the scorer on a decision grid
    python scripts/profile_loop.py mc-priority 6000

``decide`` is a whole GSS decision (:func:`gsscli.api.decide`), ``kick`` the kick choice
alone (eqs. 19–20, on the decision's grid), ``gss`` the scorer (:func:`gsscli.model.scoring.gss`)
on a 24 × 48 grid, ``mc-priority`` the baseline's decision. Prints the mean time a call.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from gsscli import api
from gsscli.model.decision import polar_grid
from gsscli.model.dribble import kick_per_point
from gsscli.model.scoring import gss


def _stage(what: str, path: str) -> Callable[[], object]:
    """Return a no-argument call of stage ``what`` on the situation at ``path``."""
    sit = api.load_situation(path)
    team = sit.team
    ctx, params, kicks = team.model, team.params, team.kick_arrays
    own = np.asarray(sit.own, dtype=float)
    opp = np.asarray(sit.opponents, dtype=float)
    if what == "decide":
        return lambda: api.decide(sit)
    if what == "gss":
        _, _, pts = polar_grid(sit.ball, 3.4, params.grid_radii, params.grid_headings)
        grid = pts.reshape(-1, 2)
        return lambda: gss(ctx, grid, own, opp)
    if what == "kick":
        if sit.holder is None:
            raise SystemExit(f"{path}: no holder")
        b0 = np.asarray(sit.ball, dtype=float)
        theta0 = float(own[sit.holder, 2])
        flat = api.decide(sit).points.reshape(-1, 2)  # the decision's own grid
        return lambda: kick_per_point(ctx, params, kicks, b0, theta0, flat, opp)
    from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, WorldView

    strategy = MCPriorityStrategy(team, MCPriorityParams())
    view = WorldView(ball=np.asarray(sit.ball, dtype=float), own=own, opponents=opp,
                     holder=sit.holder)
    rng = np.random.default_rng(0)
    return lambda: strategy.decide(view, rng)


def main() -> None:
    """Parse the arguments, warm up, run the stage ``n`` times and print its mean time."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["decide", "kick", "gss", "mc-priority"])
    parser.add_argument("n", type=int)
    parser.add_argument("--situation", default="configs/situations/fig2b_leading_pass.yaml")
    args = parser.parse_args()
    call = _stage(args.what, args.situation)
    for _ in range(20):
        call()
    t0 = time.perf_counter()
    for _ in range(args.n):
        call()
    print(f"{args.what}: {(time.perf_counter() - t0) / args.n * 1e6:.1f} us a call")


if __name__ == "__main__":
    main()
