"""What the forkserver loads once, before it forks the tournament's workers.

:data:`gsscli.tournament.forkserver.PRELOAD` names this module as the
forkserver's preload. Importing it imports what a worker runs (the engine's worker
loop, the match task, and with them the simulator and its compiled step — not the
runner, whose statistics import scipy.special, ~0.2 s the workers never need) and plays
two seconds of the shipped match (importing its strategies and loading the decision
kernels; with ``GSSCLI_NATIVE=jit``, loading every compiled function of the simulator
step from Numba's on-disk cache, or compiling them once per install). Each worker is
then forked from a process that has all of it in memory, instead of importing and
loading it again (about 0.4 s per worker on an idle machine, 0.9 s with the JIT; a
worker that replaces a killed one gains the same).

The warm-up draws from its own generator and writes nothing, so no result depends
on it; should it fail, the workers load the code themselves as before.
"""

from __future__ import annotations

from gsscli.tournament import engines as _engines  # noqa: F401  (the workers' loop)
from gsscli.tournament import tasks as _tasks  # noqa: F401  (what they play)


def _warm() -> None:
    from gsscli.sim.bench import warm_up

    try:
        warm_up()
    except Exception:  # pragma: no cover - the workers then load the code themselves
        pass


_warm()
