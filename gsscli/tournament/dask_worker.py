"""What Dask workers run for a tournament (:mod:`gsscli.tournament.dask_engine`).

One match under its time limit, after installing the plug-in sources the client shipped,
and the check a worker answers before play.

A match runs in a thread of its own; at ``timeout_s`` a stop (a
:class:`~gsscli.errors.StopFromOutside`, which the simulator's guard lets through) is
raised inside it, and if it has not ended :data:`GRACE_S` later it is abandoned as a
:class:`StuckMatch`, whose worker the client then restarts.
"""

from __future__ import annotations

import ctypes
import linecache
import sys
import threading
import types
from pathlib import Path
from typing import Any

from gsscli.errors import StopFromOutside
from gsscli.tournament.engines import MatchTask, Record, TaskFn
from gsscli.tournament.stops import MatchTimeout

__all__ = ["GRACE_S", "Shipped", "StuckMatch", "probe", "run_remote"]

#: Seconds a match may go on after its stop before it is abandoned (and its worker
#: restarted).
GRACE_S = 5.0

#: Plug-in modules to install on workers: (module name, file, source), bases first.
Shipped = tuple[tuple[str, str, str], ...]

class _Stop(StopFromOutside):
    """Raised asynchronously in a match's thread at its deadline.

    Argument-free, as ``PyThreadState_SetAsyncExc`` instantiates it.
    """


class StuckMatch(MatchTimeout):
    """A match that did not stop within :data:`GRACE_S` of its deadline.

    Its thread is abandoned and ``worker`` (an address) must be restarted.
    """

    def __init__(self, seconds: float, worker: str | None) -> None:
        super().__init__(seconds)
        self.args = (seconds, worker)
        self.worker = worker


# ------------------------------------------------------------------ on the workers

_installed: set[str] = set()
_install_lock = threading.Lock()


def _install(shipped: Shipped) -> None:
    """Make the shipped plug-in modules importable in this worker.

    Under the names the client gave them (the strategy loader finds a plug-in file's
    module by that name).
    """
    with _install_lock:
        for name, file, source in shipped:
            if name in _installed or name in sys.modules:
                continue
            module = types.ModuleType(name)
            module.__file__ = file
            linecache.cache[file] = (len(source), None, source.splitlines(True), file)
            sys.modules[name] = module  # before exec, as the loader does
            folder = str(Path(file).parent)
            # As the loader does: its folder is searched while it is imported (where
            # the worker has that folder: on the client's machine).
            added = Path(folder).is_dir() and folder not in sys.path
            if added:
                sys.path.insert(0, folder)
            try:
                exec(compile(source, file, "exec"), module.__dict__)
            except BaseException:
                del sys.modules[name]
                raise
            finally:
                if added and folder in sys.path:
                    sys.path.remove(folder)
            _installed.add(name)


def _worker_address() -> str | None:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except Exception:  # not on a worker (a test calling the task directly)
        return None


def _raise_in(thread: threading.Thread, exc: type[BaseException]) -> None:
    if thread.ident is not None:
        ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread.ident),
                                                   ctypes.py_object(exc))


def run_remote(fn: TaskFn, shipped: Shipped, timeout_s: float | None,
               task: MatchTask) -> Record:
    """Run one match on a Dask worker.

    Install the shipped plug-ins, then play the match in a thread of its own under
    ``timeout_s`` (see the module doc).
    """
    _install(shipped)
    box: dict[str, Any] = {}

    def play() -> None:
        try:
            box["record"] = fn(task)
        except BaseException as exc:  # handed to the task thread below
            box["error"] = exc

    thread = threading.Thread(target=play, name="gss-match", daemon=True)
    thread.start()
    thread.join(timeout_s)
    if thread.is_alive():
        assert timeout_s is not None
        _raise_in(thread, _Stop)
        thread.join(GRACE_S)
        if thread.is_alive():
            raise StuckMatch(timeout_s, _worker_address())
    if "error" in box:
        if isinstance(box["error"], _Stop):
            assert timeout_s is not None
            raise MatchTimeout(timeout_s) from None
        raise box["error"]
    record: Record = box["record"]
    return record


def probe(shipped: Shipped, teams: tuple[tuple[str, str, str | None], ...]) -> dict[str, Any]:
    """On a worker: its versions and whether it can load each team's strategy."""
    from gsscli.strategies import get_strategy
    from gsscli.tournament.folder import _gsscli_source_hash, versions

    out: dict[str, Any] = {"versions": versions(), "gsscli_source": _gsscli_source_hash(),
                           "problems": []}
    try:
        _install(shipped)
    except BaseException as exc:
        names = ", ".join(f"{team} ({ref})" for team, ref, _ in teams)
        out["problems"].append(f"team {names}: importing the shipped plug-in source failed: "
                               f"{type(exc).__name__}: {exc}")
        return out
    for team, ref, base in teams:
        try:
            get_strategy(ref, base_dir=base)
        except BaseException as exc:
            out["problems"].append(f"team {team}: {exc}")
    return out
