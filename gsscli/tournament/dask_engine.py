"""The Dask engine: a tournament's matches on a ``distributed`` cluster (``--executor dask``).

The client (``gss tournament``) submits one task per match to a Dask scheduler — one it
is given (``--scheduler tcp://host:8786``, workers on any hosts) or a
``distributed.LocalCluster`` it starts and closes itself — and hands the runner
ordinary :class:`concurrent.futures.Future` objects, so the runner writes results,
drives the progress bar and handles Ctrl-C exactly as with the local engines. Workers
return records; they write nothing, so they need no shared disk.

Guarantees, as for the local engines:

- **Same results.** A match's seed comes from the plan and the client writes what
  workers return; before the first match every worker is checked to run the same
  gsscli sources and numpy, scipy and Python versions as the client (else refused).
- **A lost worker loses nothing.** Dask reschedules the tasks of a worker that dies;
  each of our futures is completed once, by the first outcome, so a re-run match is
  written once. A match that kills ``distributed.scheduler.allowed-failures`` + 1
  workers (default 4) ends the run as ``broken``, like a dying local worker.
- **Plug-in strategies are shipped.** The source of a ``file.py:Class`` strategy (and
  of the plug-in files its bases come from) travels with each task and is installed on
  the worker as the module the client loaded, so workers need not see the file. A
  ``module:Class`` or entry-point strategy must be installed on every worker; a worker
  that cannot load a team's strategy is found before play and the run is refused
  (ConfigError) naming the worker and the reason.
- **match_timeout_s.** A match runs in its own thread on the worker; at the deadline a
  :class:`MatchTimeout` is raised in it (the stop strategy code cannot catch as a crash,
  as SIGALRM does in a serial run). Code that does not return to Python (a C call, a
  long ``time.sleep``) or swallows the stop is abandoned :data:`GRACE_S` later: the
  match is reported as timed out and the worker is restarted through its nanny
  (the worker side is :mod:`gsscli.tournament.dask_worker`).
"""

from __future__ import annotations

import functools
import logging
import sys
import threading
import time
import types
import uuid
from collections.abc import Iterable
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from gsscli.errors import ConfigError
from gsscli.strategies.plugins import BUILTIN
from gsscli.tournament.config import TournamentConfig
from gsscli.tournament.dask_worker import GRACE_S, Shipped, StuckMatch, probe, run_remote
from gsscli.tournament.engines import MatchTask, Record, TaskFn
from gsscli.tournament.stops import MatchTimeout, signals_ignored

__all__ = ["GRACE_S", "DaskEngine", "Shipped", "StuckMatch", "dask_available",
           "install_hint", "plugin_teams", "run_remote", "shipped_sources"]

_INSTALL = ("pip install 'gsscli[dask]' (or: pip install 'distributed>=2024.1') to use "
            "--executor dask")


def install_hint() -> str:
    """How to get ``distributed``."""
    return _INSTALL


def dask_available() -> bool:
    """Whether ``distributed`` can be imported here."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


# ------------------------------------------------------------------ on the client

def _is_file_module(module: types.ModuleType) -> bool:
    """Tell whether ``module`` is a plug-in's own (not gsscli's, Python's or a package's)."""
    top = module.__name__.split(".")[0]
    file = getattr(module, "__file__", None)
    if top == "gsscli" or top in sys.stdlib_module_names or file is None:
        return False
    return "site-packages" not in Path(file).parts and "dist-packages" not in Path(file).parts


def shipped_sources(classes: Iterable[type]) -> Shipped:
    """Return the plug-in modules to send to workers for these strategy classes.

    The module of each class in their MROs loaded from a file outside gsscli, Python and installed
    packages, bases first (``module:Class`` references to modules of the working
    directory included; their packages' ``__init__`` is not — those must be installed).
    """
    seen: dict[str, tuple[str, str, str]] = {}
    for cls in classes:
        for klass in reversed(cls.__mro__):
            module = sys.modules.get(klass.__module__)
            if module is None or module.__name__ in seen or not _is_file_module(module):
                continue
            if "." in module.__name__:
                continue  # part of a package: must be installed on the workers
            file = str(module.__file__)
            try:
                source = Path(file).read_text(encoding="utf-8")
            except (OSError, UnicodeDecodeError):
                continue  # the workers' own check reports it
            seen[module.__name__] = (module.__name__, file, source)
    return tuple(seen.values())


def plugin_teams(cfg: TournamentConfig) -> tuple[Shipped, tuple[tuple[str, str, str | None],
                                                                 ...]]:
    """Return what to ship for ``cfg``'s plug-in strategies, and its plug-in teams.

    Each plug-in team as (name, reference, base directory) for the workers' check.
    """
    classes, teams = [], []
    for team in cfg.teams:
        if team.strategy.name in BUILTIN:
            continue
        classes.append(team.strategy.strategy_class())
        teams.append((team.name, team.strategy.name, getattr(team.strategy, "_base_dir", None)))
    return shipped_sources(classes), tuple(teams)


class DaskEngine:
    """Run match tasks on a Dask cluster.

    ``address`` (a running scheduler), or a ``LocalCluster`` of ``workers``
    single-threaded processes started here.

    ``slots`` (tasks kept submitted) is twice the cluster's worker threads, refreshed
    as workers come and go; ``workers`` is that thread count at the start.
    """

    def __init__(self, *, address: str | None = None, workers: int = 1,
                 match_timeout_s: float | None = None, shipped: Shipped = (),
                 teams: tuple[tuple[str, str, str | None], ...] = (),
                 start_timeout_s: float = 60.0) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ConfigError(f"executor: dask needs the distributed package; "
                              f"{_INSTALL}") from None
        self.match_timeout_s = match_timeout_s
        self.address = address
        self._shipped = shipped
        self._cluster: Any = None
        self._lock = threading.Lock()
        self._pending: dict[Any, Future[Record]] = {}
        self._closed = False
        try:
            if address is None:
                # Workers inherit SIGINT/SIGHUP ignored: Ctrl-C is the client's to handle.
                with signals_ignored():
                    self._cluster = LocalCluster(
                        n_workers=workers, threads_per_worker=1, processes=True,
                        # Its HTTP server on any free port, no dashboard (a second
                        # run on the machine would warn about port 8787).
                        dashboard_address=":0", scheduler_kwargs={"dashboard": False},
                        # Only CRITICAL: as the cluster closes, a worker's heartbeat can
                        # meet the scheduler's closed stream and log the traceback at
                        # ERROR (dask/distributed#7105, a race in Dask's shut-down; it
                        # reached a Ctrl-C's stderr in one CI run). A match's failure
                        # comes back through its future and is reported with its seed.
                        silence_logs=logging.CRITICAL)
                self.client: Any = Client(self._cluster, timeout=start_timeout_s)
            else:
                try:
                    self.client = Client(address, timeout=start_timeout_s)
                except (OSError, TimeoutError) as exc:
                    raise ConfigError(f"cannot reach the Dask scheduler at {address}: "
                                      f"{exc}") from None
            self._check_workers(teams, start_timeout_s)
        except BaseException:
            self._shutdown()
            raise
        self.workers = self._threads()
        self._slots_at = time.monotonic()
        self._slots = max(2, 2 * self.workers)

    # ---- set-up

    def _threads(self) -> int:
        return int(sum(self.client.nthreads().values()))

    def _check_workers(self, teams: tuple[tuple[str, str, str | None], ...],
                       wait_s: float) -> None:
        """Refuse workers that would give other results or cannot load a team's strategy."""
        from gsscli.tournament.folder import _gsscli_source_hash, versions

        try:
            self.client.wait_for_workers(1, timeout=wait_s)
        except TimeoutError:
            raise ConfigError(f"no Dask worker joined the scheduler at "
                              f"{self.address or 'the LocalCluster'} within {wait_s:g} s; "
                              "start workers (`dask worker tcp://...`)") from None
        reports = self.client.run(probe, self._shipped, teams)
        mine = versions()
        source = _gsscli_source_hash()
        problems: list[str] = []
        for worker, rep in sorted(reports.items()):
            theirs = rep["versions"]
            for key in ("gsscli", "python", "numpy", "scipy"):
                if theirs.get(key) != mine[key]:
                    problems.append(f"worker {worker}: {key} {theirs.get(key)}, "
                                    f"here {mine[key]}")
            if rep["gsscli_source"] != source:
                problems.append(f"worker {worker}: its gsscli sources differ from this "
                                "client's (install the same gsscli on every worker)")
            problems.extend(f"worker {worker}: {p}" for p in rep["problems"])
        if problems:
            shown = problems[:10] + ([f"... and {len(problems) - 10} more"]
                                     if len(problems) > 10 else [])
            raise ConfigError(["the Dask workers cannot play this tournament as this "
                               "machine would:", *shown,
                               "a file.py:Class strategy is shipped with the tasks, but "
                               "what it imports (and module:Class or installed strategies) "
                               "must be installed on every worker"])

    # ---- the Engine protocol

    @property
    def slots(self) -> int:
        """Return how many tasks to keep submitted (twice the cluster's threads)."""
        now = time.monotonic()
        if now - self._slots_at > 2.0:
            self._slots_at = now
            try:
                self._slots = max(2, 2 * self._threads())
            except Exception:  # the scheduler is busy or gone: keep the last count
                pass
        return self._slots

    @slots.setter
    def slots(self, value: int) -> None:
        self._slots = value
        self._slots_at = float("inf")  # fixed from now on

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        """Submit one match; the future completes once, with its first outcome."""
        fut: Future[Record] = Future()
        fut.set_running_or_notify_cancel()
        key = f"gss-match-p{task.spec.pairing}-m{task.spec.match}-{uuid.uuid4().hex[:8]}"
        remote = functools.partial(run_remote, fn, self._shipped, self.match_timeout_s)
        with self._lock:
            if self._closed:
                raise RuntimeError("the engine is closed")
            dfut = self.client.submit(remote, task, key=key, pure=False, retries=0)
            self._pending[dfut] = fut
        dfut.add_done_callback(self._done)
        return fut

    def _done(self, dfut: Any) -> None:
        """Complete our future, once, when a Dask future ends (in a client thread)."""
        with self._lock:
            fut = self._pending.pop(dfut, None)
        if fut is None or fut.done():
            return
        try:
            if dfut.status == "cancelled":
                fut.set_exception(BrokenProcessPool(f"{dfut.key} was cancelled"))
                return
            if dfut.status == "error":
                exc = dfut.exception()
                fut.set_exception(self._translate(exc, dfut))
                return
            fut.set_result(dfut.result())
        except BaseException as exc:  # the result could not be fetched
            if not fut.done():
                fut.set_exception(BrokenProcessPool(f"the outcome of {dfut.key} could not "
                                                    f"be read: {exc!r}"))
        finally:
            dfut.release()

    def _translate(self, exc: BaseException, dfut: Any) -> BaseException:
        from distributed import KilledWorker

        if isinstance(exc, StuckMatch):
            if exc.worker is not None:
                threading.Thread(target=self._restart, args=(exc.worker,),
                                 daemon=True).start()
            return MatchTimeout(exc.seconds)
        if isinstance(exc, KilledWorker):
            return BrokenProcessPool(f"workers kept dying while playing {dfut.key}: {exc}")
        tb = dfut.traceback()
        if tb is not None:
            import traceback

            from gsscli.tournament.engines import _RemoteTraceback

            text = "".join(traceback.format_exception(type(exc), exc, tb))
            exc.__cause__ = _RemoteTraceback(text)
        return exc

    def _restart(self, worker: str) -> None:
        try:
            self.client.restart_workers([worker], raise_for_error=False)
        except Exception:  # no nanny, or the worker is gone already
            pass

    def close(self) -> None:
        """Shut the client down (and the local cluster, if this engine started one)."""
        self._shutdown()

    def abort(self) -> None:
        """Drop the running matches and shut down (Ctrl-C)."""
        # Finished matches are on disk; the running ones are dropped (--resume replays).
        with self._lock:
            self._closed = True
            pending = dict(self._pending)
            self._pending.clear()
        for fut in pending.values():
            if not fut.done():
                fut.set_exception(BrokenProcessPool("the run was stopped"))
        try:
            self.client.cancel(list(pending), force=True)
        except Exception:  # the scheduler is gone
            pass
        self._shutdown()

    def _shutdown(self) -> None:
        self._closed = True
        client = getattr(self, "client", None)
        if client is not None:
            try:
                client.close(timeout=10)
            except Exception:
                pass
        if self._cluster is not None:
            try:
                self._cluster.close(timeout=20)
            except Exception:
                pass
            self._cluster = None

    def describe(self) -> str:
        """For the manifest: where the matches ran."""
        where = self.address or "a LocalCluster"
        return f"dask ({where}, {self.workers} worker thread(s))"
