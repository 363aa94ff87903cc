"""The tournament's forkserver: started early, warmed once, workers forked from it.

Tournament workers (:class:`gsscli.tournament.engines.ProcessEngine`) are forked by
multiprocessing's forkserver, which first imports :mod:`gsscli.tournament.preload`
(the engine's worker loop, the simulator with its compiled step, the strategies).
That takes about half a second (a second while the simulator needed Numba).
:func:`start` starts the server — and so its imports — at once, and returns without
waiting: ``gss`` calls it first thing for a tournament on local workers, before typer
is imported (:func:`gsscli.cli.fast.forkserver_first`), and the command again before
it imports and plans the tournament itself, so that the two overlap on two cores.
Calling it again (the engine does) is free.

Only the standard library is imported here, so that calling :func:`start` early
costs nothing.
"""

from __future__ import annotations

import multiprocessing as mp
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["PRELOAD", "available", "signals_ignored", "start"]

#: What the forkserver imports before it forks the first worker.
PRELOAD = ["gsscli.tournament.preload"]


@contextmanager
def signals_ignored() -> Iterator[None]:
    """SIGINT and SIGHUP ignored (what helper processes started now inherit)."""
    try:
        old = {sig: signal.signal(sig, signal.SIG_IGN) for sig in (signal.SIGINT, signal.SIGHUP)}
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def available() -> bool:
    """Whether this platform has the forkserver start method (else workers are spawned)."""
    return "forkserver" in mp.get_all_start_methods()


def start() -> Any:
    """Start the forkserver (and the resource tracker) with SIGINT/SIGHUP ignored.

    The server is started with those signals ignored, before it imports anything a
    keypress could interrupt, and its children inherit that. Returns the forkserver
    context (``None`` where there is no forkserver).
    """
    if not available():
        return None
    from multiprocessing import forkserver, resource_tracker

    ctx: Any = mp.get_context("forkserver")
    ctx.set_forkserver_preload(PRELOAD)
    with signals_ignored():
        resource_tracker.ensure_running()
        forkserver.ensure_running()
    return ctx
