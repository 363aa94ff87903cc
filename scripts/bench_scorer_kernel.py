"""Time the scorer kernel alone (eqs. 3-16, no Python around it), in ball positions/s.

Usage::

    python scripts/bench_scorer_kernel.py             # this tree's build
    cd OLD_TREE && PYTHONPATH=. python /path/to/scripts/bench_scorer_kernel.py

Fixed robots (seeded), a decision grid's count of positions (1152) and 100k random
positions inside the field; the median of many calls, pinned to CPU 0. `gss bench`'s
evaluations/s go through :func:`gsscli.model.scoring.gss` (its Python too); this is the
compiled `score_rows` only, for comparing kernels (docs/performance.md, "Eighth round").
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from gsscli.model.native import kernels
from gsscli.model.native.layout import ROWS


def main() -> None:
    """Print the kernel's positions/s for 1152 and for 100k positions."""
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    k = kernels()
    rng = np.random.default_rng(3)
    own = np.column_stack([rng.uniform(-3, 3, (4, 2)), rng.uniform(-3, 3, 4)])
    opp = np.column_stack([rng.uniform(-3, 3, (4, 2)), rng.uniform(-3, 3, 4)])
    # v, ω, ν1, T_hold, half length, half goal, μ_max ×2, σ_θ ×2, τ·μ_max ×2
    c = np.array([0.3, 1.2, 0.5, 3.0, 2.7, 0.4, 4.0, 3.5, 0.2, 0.25, 0.9, 0.9])
    for n, repeats in ((1152, 2000), (100_000, 30)):
        ball = rng.uniform([-2.7, -1.8], [2.7, 1.8], (n, 2))
        res, catcher = np.empty((ROWS, 2, n)), np.empty((2, n), dtype=np.int64)
        in_goal = np.zeros(n, dtype=np.int8)
        bx, by = ball[:, 0], ball[:, 1]
        times = []
        for i in range(repeats + repeats // 10):
            t0 = time.perf_counter()
            k.score_rows(bx, by, own, opp, c, res, catcher, in_goal)
            if i >= repeats // 10:  # the first tenth warms up
                times.append(time.perf_counter() - t0)
        print(f"{n:>7} positions: {n / statistics.median(times) / 1e6:.2f} M/s")


if __name__ == "__main__":
    main()
