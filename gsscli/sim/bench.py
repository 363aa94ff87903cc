"""Speed of the simulator: wall time of one full match and its real-time factor.

Used by ``gss bench`` (``gsscli.bench.bench_match`` calls :func:`bench_match`) and
runnable alone: ``python -m gsscli.sim.bench [--profile]``. Not a timed test — the
figures depend on the machine.
"""

from __future__ import annotations

import cProfile
import pstats
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.sim.config import MatchConfig, load_match_config
from gsscli.sim.match import _Match


def default_config() -> MatchConfig:
    """Build the shipped example's match: GSS against greedy, 2 × 600 s, seed 1."""
    return MatchConfig(teams=[{"name": "GSS", "strategy": "gss"},
                              {"name": "Greedy", "strategy": "greedy"}], seed=1)


def warm_up() -> float:
    """Play 2 × 1 s of the shipped match: loads what a match needs first; wall s."""
    t0 = time.perf_counter()
    cfg = default_config().model_copy(update={"half_length_s": 1.0})
    _Match(cfg, np.random.default_rng(0), None, False, False, False).run(0)
    return time.perf_counter() - t0


def bench_match(config: MatchConfig | str | Path | None = None, seed: int | None = None,
                *, profile: bool = False, top: int = 12) -> dict[str, Any]:
    """Play one match in this process and time it.

    The first call in a process also loads what a match needs first (the strategies,
    the decision kernels; with ``GSSCLI_NATIVE=jit`` the simulator from Numba's cache);
    :func:`warm_up` does that first so that the figure is the steady speed.

    Returns
    -------
    dict with ``wall_s``, ``duration_s`` (simulated), ``realtime_factor`` (simulated
    seconds per wall second), ``decisions`` and ``decision_s`` (time inside the
    strategies), ``step_us`` (mean wall time of one step outside the strategies),
    ``score``, ``decision_ms_median`` (per strategy); with ``profile`` also
    ``profile``: the ``top`` functions by own time (cProfile slows the run, so its
    ``wall_s`` is not the figure to quote).
    """
    if config is None:
        cfg = default_config()
    elif isinstance(config, MatchConfig):
        cfg = config
    else:
        cfg = load_match_config(config)
    used = cfg.seed if seed is None else seed
    match = _Match(cfg, np.random.default_rng(used), None, False, False, cfg.swap_ends)
    spent = [0.0, 0]
    per_team: list[list[float]] = [[], []]
    inner = match.decide

    def timed_decide(i: int) -> None:
        t0 = time.perf_counter()
        inner(i)
        dt = time.perf_counter() - t0
        spent[0] += dt
        spent[1] += 1
        per_team[i // 4].append(dt)

    match.decide = timed_decide  # type: ignore[method-assign]
    prof = cProfile.Profile() if profile else None
    start = time.perf_counter()
    if prof is not None:
        prof.enable()
    result = match.run(used)
    if prof is not None:
        prof.disable()
    wall = time.perf_counter() - start
    steps = round(result.duration_s / cfg.dt_s)
    out: dict[str, Any] = {
        "wall_s": wall,
        "duration_s": result.duration_s,
        "realtime_factor": result.duration_s / wall,
        "decisions": spent[1],
        "decision_s": spent[0],
        "step_us": 1e6 * (wall - spent[0]) / steps,
        "score": list(result.score),
        "decision_ms_median": {cfg.teams[t].strategy.name: 1e3 * float(np.median(per_team[t]))
                               for t in (0, 1) if per_team[t]},
    }
    if prof is not None:
        stats = pstats.Stats(prof)
        rows = sorted(stats.stats.items(), key=lambda kv: kv[1][2], reverse=True)  # type: ignore[attr-defined]
        out["profile"] = [
            {"function": f"{Path(f).name}:{line}({name})", "calls": nc, "own_s": tt, "cum_s": ct}
            for (f, line, name), (_, nc, tt, ct, _) in rows[:top]
        ]
    return out


def main(argv: list[str] | None = None) -> None:
    """``python -m gsscli.sim.bench [CONFIG] [--profile]``: print the figures."""
    args = sys.argv[1:] if argv is None else argv
    profile = "--profile" in args
    paths = [a for a in args if not a.startswith("--")]
    res = bench_match(paths[0] if paths else None, profile=profile)
    print(f"full match: {res['wall_s']:.2f} s wall for {res['duration_s']:.0f} simulated s = "
          f"{res['realtime_factor']:.0f}x real time; {res['decisions']} decisions took "
          f"{res['decision_s']:.2f} s; {res['step_us']:.0f} us per step besides")
    for row in res.get("profile", []):
        print(f"  {row['own_s']:7.3f} s own {row['cum_s']:7.3f} s cum {row['calls']:>8} "
              f"{row['function']}")


if __name__ == "__main__":
    main()
