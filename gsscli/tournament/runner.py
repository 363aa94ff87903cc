"""Play a tournament's matches on an engine, durably, and summarise them.

An *engine* runs match tasks and hands back futures (:class:`Engine`): in this
process (:class:`SerialEngine`, one worker) or on a pool of processes
(:class:`ProcessEngine`); a distributed engine needs only the same three methods.
The parent alone writes: each finished match is appended to ``results.jsonl``
and fsynced before the next result is looked at, so a Ctrl-C, a killed worker or
a killed parent never loses a finished match, and ``--resume`` plays only what is
missing. Results do not depend on the engine: every match's seed comes from the
plan (:mod:`gsscli.tournament.plan`) and the parent writes what workers return.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from gsscli.sim.config import MatchConfig
from gsscli.tournament.budget import check_tournament
from gsscli.tournament.config import TournamentConfig
from gsscli.tournament.folder import Folder, now_iso
from gsscli.tournament.plan import MatchSpec, TournamentPlan, make_plan
from gsscli.tournament.results import ResultsWriter, make_record, read_results, rewrite_results
from gsscli.tournament.summary import summarize

__all__ = ["Engine", "MatchTask", "Observer", "ProcessEngine", "RunOutcome", "SerialEngine",
           "default_workers", "play_task", "run_tournament"]

Record = dict[str, Any]


@dataclass(frozen=True)
class MatchTask:
    """What a worker needs to play one match (picklable)."""

    spec: MatchSpec
    config: MatchConfig


def play_task(task: MatchTask) -> Record:
    """Play one match; return its ``results.jsonl`` record (timing under ``timing``)."""
    from gsscli.sim.match import play_match

    start = time.perf_counter()
    result = play_match(task.config, task.spec.seed, swap_ends=task.spec.swap_ends)
    timing = {"wall_s": round(time.perf_counter() - start, 3), "worker": os.getpid(),
              "finished": now_iso()}
    return make_record(task.spec, result.to_dict(), timing)


TaskFn = Callable[[MatchTask], Record]


class Engine(Protocol):
    """Where matches run. ``slots`` is how many tasks to keep submitted at once."""

    slots: int

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        """Start ``fn(task)``; the future holds its record or its exception."""
        ...

    def close(self) -> None:
        """Release the engine after the last result."""
        ...

    def abort(self) -> None:
        """Stop now: drop queued tasks and stop running ones (Ctrl-C, a broken pool)."""
        ...


class SerialEngine:
    """Runs each task in this process when it is submitted (``--workers 1``)."""

    slots = 1

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        fut: Future[Record] = Future()
        try:
            fut.set_result(fn(task))
        except Exception as exc:  # a bug in one match is reported, the others go on
            fut.set_exception(exc)
        return fut

    def close(self) -> None:
        pass

    def abort(self) -> None:
        pass


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


class ProcessEngine:
    """A pool of ``workers`` processes (forkserver where available, else spawn).

    Not fork: the parent runs a progress thread, and forking a threaded process can
    deadlock a child on a lock held by another thread. Ctrl-C reaches the whole
    process group, but only the parent decides what to do about it, so workers
    ignore SIGINT: from birth under forkserver (children inherit the server's
    dispositions, and the server is started with SIGINT ignored, before it imports
    anything a keypress could interrupt), from their initializer under spawn.
    """

    def __init__(self, workers: int) -> None:
        method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(method)
        if method == "forkserver":
            from multiprocessing import forkserver, resource_tracker

            ctx.set_forkserver_preload(["gsscli.tournament.runner"])  # imported once
            with _sigint_ignored():
                resource_tracker.ensure_running()
                forkserver.ensure_running()
        self.slots = 2 * workers  # a queued task per worker keeps every core busy
        self._pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=signal.signal,
                                         initargs=(signal.SIGINT, signal.SIG_IGN))

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        return self._pool.submit(fn, task)

    def close(self) -> None:
        self._pool.shutdown(wait=True)

    def abort(self) -> None:
        # The executor has no way to stop a running task; terminating its processes
        # (a private attribute, read defensively) is the only one. Finished matches
        # are on disk already; the running ones are lost and --resume replays them.
        processes = list((getattr(self._pool, "_processes", None) or {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            if p.is_alive():
                p.terminate()
        for p in processes:
            p.join(timeout=5)


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


class Observer(Protocol):
    """Progress callbacks (the CLI's progress bar); all optional in effect."""

    def start(self, plan: TournamentPlan, records: Mapping[tuple[int, int], Record],
              todo: int) -> None: ...

    def match_done(self, record: Record) -> None: ...

    def stop(self) -> None: ...


class _Quiet:
    def start(self, plan: TournamentPlan, records: Mapping[tuple[int, int], Record],
              todo: int) -> None:
        pass

    def match_done(self, record: Record) -> None:
        pass

    def stop(self) -> None:
        pass


@dataclass
class RunOutcome:
    """How a run ended. ``status``: ``complete``, ``interrupted`` (Ctrl-C, SIGTERM),
    ``broken`` (a worker died) or ``errors`` (some match raised; see ``errors``)."""

    status: str
    summary: dict[str, Any]
    folder: Path
    played: int
    wall_s: float
    workers: int
    problems: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


def _error_text(spec: MatchSpec, exc: BaseException) -> str:
    head = (f"pairing {spec.pairing} match {spec.match} (seed {spec.seed}, swap_ends "
            f"{spec.swap_ends}) raised {type(exc).__name__}: {exc}")
    cause = exc.__cause__  # a worker's traceback travels as the cause
    tb = str(cause) if cause is not None else "".join(traceback.format_exception(exc))
    return f"{head}\n{tb.rstrip()}"


def _play(todo: Iterable[MatchSpec], configs: Mapping[int, MatchConfig], engine: Engine,
          writer: ResultsWriter, observer: Observer, errors: list[str],
          task_fn: TaskFn) -> str:
    """Keep ``engine`` fed until ``todo`` is done; write each result as it arrives."""
    pending: dict[Future[Record], MatchSpec] = {}
    queue = iter(todo)
    broken = False
    while True:
        while len(pending) < engine.slots and (spec := next(queue, None)) is not None:
            pending[engine.submit(task_fn, MatchTask(spec, configs[spec.pairing]))] = spec
        if not pending:
            break
        done, _ = wait(pending, return_when=FIRST_COMPLETED)
        for fut in done:
            spec = pending.pop(fut)
            try:
                record = fut.result()
            except BrokenProcessPool:
                broken = True
                continue
            except Exception as exc:
                errors.append(_error_text(spec, exc))
                continue
            writer.write(record)
            observer.match_done(record)
        if broken:
            engine.abort()
            return "broken"
    return "errors" if errors else "complete"


def run_tournament(cfg: TournamentConfig, out: str | Path, *, workers: int | None = None,
                   resume: bool = False, engine: Engine | None = None,
                   observer: Observer | None = None, config_file: str | None = None,
                   task_fn: TaskFn = play_task) -> RunOutcome:
    """Play every match of ``cfg`` not yet in ``out`` and summarise the folder.

    Parameters
    ----------
    cfg
        The tournament (:func:`~gsscli.tournament.config.load_tournament_config`).
    out
        The output folder; created if missing.
    workers
        Processes (default: ``cfg.workers``, else all cores); 1 plays in this process.
    resume
        Complete the tournament already in ``out`` (refused if another config made it).
    engine
        Where to run matches instead (a distributed engine, a test's engine).
    observer
        Progress callbacks.
    task_fn
        The function an engine runs per match (default :func:`play_task`).

    Returns
    -------
    RunOutcome
        Its ``summary`` covers every valid record in ``results.jsonl``. A
        KeyboardInterrupt during play is caught: the outcome is ``interrupted``.

    Raises
    ------
    ConfigError
        If ``out`` cannot be used (another tournament, another config).
    BudgetError
        If the tournament needs more than ``cfg.budget`` allows (nothing is played).
    """
    start = time.perf_counter()
    observer = observer or _Quiet()
    check_tournament(cfg)
    plan = make_plan(cfg)
    folder = Folder(out)
    n_workers = workers or cfg.workers or default_workers()
    with folder.lock():
        manifest = folder.prepare(cfg, plan, resume=resume, workers=n_workers,
                                  config_file=config_file)
        loaded = read_results(folder.results_path, plan)
        # Lazily: a plan of millions of matches is never held as a list.
        todo = (s for s in plan.specs() if (s.pairing, s.match) not in loaded.records)
        n_todo = plan.total - len(loaded.records)  # read_results keeps only planned matches
        configs = {i: cfg.match_config(a, b) for i, (a, b) in enumerate(cfg.team_pairs())}
        errors: list[str] = []
        status = "complete"
        observer.start(plan, loaded.records, n_todo)
        try:
            if n_todo:
                n_workers = min(n_workers, n_todo)
                with ResultsWriter(folder.results_path) as writer:
                    try:
                        if engine is None:
                            engine = (SerialEngine() if n_workers == 1
                                      else ProcessEngine(n_workers))
                        status = _play(todo, configs, engine, writer, observer, errors, task_fn)
                        engine.close()
                    except KeyboardInterrupt:
                        status = "interrupted"
                        if engine is not None:
                            engine.abort()
        finally:
            observer.stop()
        final = read_results(folder.results_path, plan)
        summary = summarize(plan, final.records)
        played = len(final.records) - len(loaded.records)
        if status == "complete" and summary["complete"]:
            rewrite_results(folder.results_path, final)
        folder.write_summary(summary)
        folder.finish(manifest, status if summary["complete"] or status != "complete"
                      else "incomplete", played)
        return RunOutcome(status, summary, folder.path, played, time.perf_counter() - start,
                          n_workers, loaded.problems, errors)
