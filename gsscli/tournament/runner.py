"""Play a tournament's matches on an engine, durably, and summarise them.

An *engine* runs match tasks and hands back futures (:class:`Engine`): in this
process (:class:`SerialEngine`, one worker) or on a pool of processes
(:class:`ProcessEngine`); a distributed engine needs only the same three methods.
The parent alone writes: each finished match is appended to ``results.jsonl``
and fsynced before the next result is looked at, so a Ctrl-C, a killed worker or
a killed parent never loses a finished match, and ``--resume`` plays only what is
missing. Results do not depend on the engine: every match's seed comes from the
plan (:mod:`gsscli.tournament.plan`) and the parent writes what workers return.

Hostile strategy code cannot end a run quietly: whatever it raises — SystemExit and
KeyboardInterrupt included — is a :class:`~gsscli.errors.StrategyCrash` of that match
(the simulator guards every call into strategy code), and a match running longer than
:func:`match_timeout` is stopped (its worker killed and replaced) and reported. Either
way the run ends with status ``errors`` and the CLI exits 3. Ctrl-C, SIGTERM and SIGHUP
to the parent raise :class:`~gsscli.errors.UserInterrupt` (:func:`user_signals`),
which the guard lets through: the run ends ``interrupted``. Workers exit when the
parent does, even by kill -9 (they watch a lifeline pipe).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import pickle
import signal
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from multiprocessing.connection import wait as wait_ready
from pathlib import Path
from types import FrameType
from typing import Any, Protocol

from gsscli.errors import StopFromOutside, StrategyCrash, UserInterrupt
from gsscli.sim.config import MatchConfig
from gsscli.tournament.config import TournamentConfig
from gsscli.tournament.folder import Folder, now_iso
from gsscli.tournament.plan import MatchSpec, TournamentPlan, make_plan
from gsscli.tournament.results import ResultsWriter, make_record, read_results, rewrite_results
from gsscli.tournament.summary import summarize

__all__ = ["Engine", "MatchTask", "MatchTimeout", "Observer", "ProcessEngine", "RunOutcome",
           "SerialEngine", "default_workers", "match_timeout", "play_task", "run_tournament",
           "user_signals"]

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


class MatchTimeout(StopFromOutside):
    """A match ran longer than ``match_timeout_s`` and was stopped."""

    def __init__(self, seconds: float) -> None:
        super().__init__(seconds)
        self.seconds = seconds

    def __str__(self) -> str:
        return (f"still running after {self.seconds:g} s of wall time (match_timeout_s); "
                "stopped — a strategy that hangs or is far too slow?")


def match_timeout(cfg: TournamentConfig) -> float:
    """The wall-time limit of one match: ``match_timeout_s``, else the match's simulated
    length (a strategy slower than real time could not play a real match), at least 60 s."""
    if cfg.match_timeout_s is not None:
        return float(cfg.match_timeout_s)
    return max(60.0, cfg.match.halves * cfg.match.half_length_s)


# ---------------------------------------------------------------- signals

def _raise_interrupt(signum: int, frame: FrameType | None) -> None:
    raise UserInterrupt(signal.Signals(signum).name)


@contextmanager
def user_signals() -> Iterator[None]:
    """Ctrl-C, SIGTERM (CI cancelling a job) and SIGHUP (the terminal closing) raise
    :class:`~gsscli.errors.UserInterrupt` here, so the run stops as for Ctrl-C and strategy
    code cannot be blamed for it. A signal that is ignored (``nohup``) stays ignored; off
    the main thread nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old: dict[int, Any] = {}
    for sig, default in ((signal.SIGINT, signal.default_int_handler),
                         (signal.SIGTERM, signal.SIG_DFL),
                         (getattr(signal, "SIGHUP", None), signal.SIG_DFL)):
        if sig is not None and signal.getsignal(sig) in (default, signal.SIG_DFL):
            old[sig] = signal.signal(sig, _raise_interrupt)
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


@contextmanager
def _alarm(seconds: float | None) -> Iterator[None]:
    """Raise MatchTimeout in this (main) thread after ``seconds`` of wall time."""
    if not seconds or threading.current_thread() is not threading.main_thread() \
            or not hasattr(signal, "setitimer"):
        yield
        return

    def ring(signum: int, frame: FrameType | None) -> None:
        raise MatchTimeout(seconds)

    old = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


# ---------------------------------------------------------------- engines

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
    """Runs each task in this process when it is submitted (``--workers 1``).

    A match over ``match_timeout_s`` is stopped by SIGALRM (main thread only); code
    stuck inside a C extension, or strategy code that swallows the stop, cannot be
    stopped this way — use workers > 1, whose processes are killed.
    """

    slots = 1

    def __init__(self, match_timeout_s: float | None = None) -> None:
        self.match_timeout_s = match_timeout_s

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        fut: Future[Record] = Future()
        try:
            with _alarm(self.match_timeout_s):
                record = fn(task)
        except KeyboardInterrupt:  # a signal to this process (strategy code's are crashes)
            raise
        except BaseException as exc:  # a bug in one match is reported, the others go on
            fut.set_exception(exc)
        else:
            fut.set_result(record)
        return fut

    def close(self) -> None:
        pass

    def abort(self) -> None:
        pass


@contextmanager
def _sigint_ignored() -> Iterator[None]:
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


class _RemoteTraceback(Exception):
    def __init__(self, tb: str) -> None:
        super().__init__(tb)
        self.tb = tb

    def __str__(self) -> str:
        return self.tb


def _watch_parent(lifeline: Connection) -> None:
    """Exit this worker the moment the parent is gone: nothing is ever sent on the
    lifeline, so ``recv`` returns only by EOF, when the parent's end is closed — by the
    parent closing the engine or by the parent dying (kill -9 included)."""
    try:
        lifeline.recv()
    except BaseException:  # EOF is the expected way out
        pass
    os._exit(70)


def _worker_main(conn: Connection, lifeline: Connection) -> None:
    """A worker: play the tasks that come down ``conn`` and send back each outcome."""
    for sig in (signal.SIGINT, signal.SIGHUP):  # only the parent decides about these
        signal.signal(sig, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(lifeline,), daemon=True).start()
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        fn, task = job
        try:
            reply: tuple[bool, Any, str | None] = (True, fn(task), None)
        except BaseException as exc:  # whatever happened, the parent reports it
            tb = "".join(traceback.format_exception(exc))
            try:
                pickle.dumps(exc)
            except Exception:
                exc = RuntimeError(f"{type(exc).__name__}: {exc}")
            reply = (False, exc, tb)
        conn.send(reply)


@dataclass
class _Worker:
    proc: Any
    conn: Connection
    job: tuple[Future[Record], str] | None = None
    deadline: float | None = None


class ProcessEngine:
    """A pool of ``workers`` processes (forkserver where available, else spawn).

    Not fork: the parent runs a progress thread, and forking a threaded process can
    deadlock a child on a lock held by another thread. Ctrl-C reaches the whole
    process group, but only the parent decides what to do about it, so workers
    ignore SIGINT and SIGHUP: from birth under forkserver (children inherit the
    server's dispositions, and the server is started with them ignored, before it
    imports anything a keypress could interrupt), from their first line under spawn.

    Each worker runs one task at a time, so the parent knows which match runs where
    and since when: a match running over ``match_timeout_s`` has its worker killed (its
    future gets :class:`MatchTimeout`) and a fresh worker takes its place. Workers
    watch a lifeline pipe from the parent and exit when it closes, so a parent killed
    by kill -9 leaves no worker behind (and the forkserver and resource tracker, which
    end when their last client is gone, follow).
    """

    def __init__(self, workers: int, match_timeout_s: float | None = None) -> None:
        method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        self._ctx: Any = mp.get_context(method)
        if method == "forkserver":
            from multiprocessing import forkserver, resource_tracker

            self._ctx.set_forkserver_preload(["gsscli.tournament.runner"])  # imported once
            with _sigint_ignored():
                resource_tracker.ensure_running()
                forkserver.ensure_running()
        self.slots = 2 * workers  # a queued task per worker keeps every core busy
        self.match_timeout_s = match_timeout_s
        self._life_r, self._life_w = self._ctx.Pipe(duplex=False)
        self._wake_r, self._wake_w = self._ctx.Pipe(duplex=False)
        self._lock = threading.Lock()
        self._queue: deque[tuple[TaskFn, MatchTask, Future[Record]]] = deque()
        self._stopping = False
        self._workers = [self._spawn() for _ in range(workers)]
        self._thread = threading.Thread(target=self._manage, name="gss-engine", daemon=True)
        self._thread.start()

    def _spawn(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        proc = self._ctx.Process(target=_worker_main, args=(child, self._life_r),
                                 name="gss-worker", daemon=True)
        proc.start()
        child.close()
        return _Worker(proc, parent)

    def submit(self, fn: TaskFn, task: MatchTask, /) -> Future[Record]:
        fut: Future[Record] = Future()
        with self._lock:
            if self._stopping:
                raise RuntimeError("the engine is closed")
            self._queue.append((fn, task, fut))
        self._wake_w.send_bytes(b"!")
        return fut

    # The manager thread alone talks to the workers.
    def _assign(self) -> None:
        for w in self._workers:
            if w.job is not None or not self._queue:
                continue
            while self._queue:
                fn, task, fut = self._queue.popleft()
                if fut.set_running_or_notify_cancel():
                    break
            else:
                return
            what = f"pairing {task.spec.pairing} match {task.spec.match}"
            try:
                w.conn.send((fn, task))
            except (OSError, ValueError) as exc:  # the worker is gone: its sentinel tells
                fut.set_exception(BrokenProcessPool(f"a worker could not take {what}: {exc}"))
                continue
            except Exception as exc:  # the task does not pickle
                fut.set_exception(exc)
                continue
            w.job = (fut, what)
            w.deadline = (None if self.match_timeout_s is None
                          else time.monotonic() + self.match_timeout_s)

    def _replace(self, w: _Worker) -> None:
        if w.proc.is_alive():
            w.proc.kill()
        w.proc.join(5)
        w.conn.close()
        if not self._stopping:
            self._workers[self._workers.index(w)] = self._spawn()

    def _step(self) -> None:
        with self._lock:
            self._assign()
            busy = [w for w in self._workers if w.job is not None]
            objs: list[Any] = [self._wake_r, *(w.conn for w in busy),
                               *(w.proc.sentinel for w in self._workers)]
        deadlines = [w.deadline for w in busy if w.deadline is not None]
        timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
        ready = set(wait_ready(objs, timeout))
        with self._lock:
            if self._wake_r in ready:
                while self._wake_r.poll():
                    self._wake_r.recv_bytes()
            for w in list(self._workers):
                if w.job is not None and w.conn in ready:
                    try:
                        ok, value, tb = w.conn.recv()
                    except (EOFError, OSError):
                        pass  # it died: its sentinel says so below
                    except Exception as exc:  # an outcome that does not unpickle here
                        w.job[0].set_exception(RuntimeError(
                            f"the outcome of {w.job[1]} could not be read: {exc!r}"))
                        w.job = w.deadline = None
                        continue
                    else:
                        fut, _ = w.job
                        w.job = w.deadline = None
                        if ok:
                            fut.set_result(value)
                        else:
                            if tb:
                                value.__cause__ = _RemoteTraceback(tb)
                            fut.set_exception(value)
                        continue
                if w.proc.sentinel in ready or (w.conn in ready and not w.proc.is_alive()):
                    w.proc.join(5)
                    if w.job is not None:
                        fut, what = w.job
                        fut.set_exception(BrokenProcessPool(
                            f"a worker process died (exit code {w.proc.exitcode}) while "
                            f"playing {what}"))
                    self._replace(w)
                elif w.job is not None and w.deadline is not None \
                        and time.monotonic() >= w.deadline:
                    fut, _ = w.job
                    assert self.match_timeout_s is not None
                    fut.set_exception(MatchTimeout(self.match_timeout_s))
                    self._replace(w)

    def _manage(self) -> None:
        while not self._stopping:
            try:
                self._step()
            except Exception as exc:  # never leave futures hanging on a manager bug
                with self._lock:
                    self._fail_all(BrokenProcessPool(f"the engine failed: {exc!r}"))
                    self._stopping = True

    def _fail_all(self, exc: BaseException) -> None:
        for w in self._workers:
            if w.job is not None:
                w.job[0].set_exception(exc)
                w.job = None
        while self._queue:
            _, _, fut = self._queue.popleft()
            if fut.set_running_or_notify_cancel():
                fut.set_exception(exc)

    def _stop_manager(self) -> None:
        with self._lock:
            self._stopping = True
        try:
            self._wake_w.send_bytes(b"!")
        except OSError:
            pass
        if self._thread is not threading.current_thread():
            self._thread.join()

    def _release(self) -> None:
        for conn in (self._life_w, self._life_r, self._wake_r, self._wake_w):
            conn.close()

    def close(self) -> None:
        self._stop_manager()
        for w in self._workers:
            try:
                w.conn.send(None)
            except OSError:
                pass
        for w in self._workers:
            w.proc.join(10)
            if w.proc.is_alive():
                w.proc.kill()
                w.proc.join(5)
            w.conn.close()
        self._release()

    def abort(self) -> None:
        # Finished matches are on disk already; the running ones are lost and
        # --resume replays them.
        self._stop_manager()
        for w in self._workers:
            if w.proc.is_alive():
                w.proc.kill()
        for w in self._workers:
            w.proc.join(5)
            w.conn.close()
        with self._lock:
            for _, _, fut in self._queue:
                fut.cancel()
            self._queue.clear()
        self._release()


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
    """How a run ended. ``status``: ``complete``, ``interrupted`` (Ctrl-C, SIGTERM,
    SIGHUP), ``broken`` (a worker died) or ``errors`` (some match raised, strategy code
    crashed or a match timed out; see ``errors``). ``notes``: what the run adjusted
    (workers capped at the cores or the matches, a forced resume)."""

    status: str
    summary: dict[str, Any]
    folder: Path
    played: int
    wall_s: float
    workers: int
    problems: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _error_text(spec: MatchSpec, exc: BaseException, teams: str = "") -> str:
    where = (f"pairing {spec.pairing}{teams} match {spec.match} (seed {spec.seed}, "
             f"swap_ends {spec.swap_ends})")
    if isinstance(exc, StrategyCrash | MatchTimeout):  # one line: what, where, when
        return f"{where}: {exc}"
    head = f"{where} raised {type(exc).__name__}: {exc}"
    cause = exc.__cause__  # a worker's traceback travels as the cause
    tb = str(cause) if cause is not None else "".join(traceback.format_exception(exc))
    return f"{head}\n{tb.rstrip()}"


def _play(todo: list[MatchSpec], configs: Mapping[int, MatchConfig], engine: Engine,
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
            except BrokenProcessPool as exc:
                broken = True
                errors.append(f"pairing {spec.pairing} match {spec.match}: {exc}")
                continue
            except UserInterrupt:
                raise
            except BaseException as exc:  # even SystemExit: never a silent exit 0
                a, b = (t.name for t in configs[spec.pairing].teams)
                errors.append(_error_text(spec, exc, f" ({a} vs {b})"))
                continue
            writer.write(record)
            observer.match_done(record)
        if broken:
            engine.abort()
            return "broken"
    return "errors" if errors else "complete"


def _workers(asked: int | None, cfg: TournamentConfig, todo: int, oversubscribe: bool,
             notes: list[str]) -> int:
    """How many workers to start: as asked (else the config's, else all cores), but no
    more than the cores unless ``oversubscribe``, and no more than the matches to play."""
    cores = default_workers()
    n = asked or cfg.workers or cores
    where = "--workers" if asked else "the config's workers:"
    if n > cores and not oversubscribe:
        notes.append(f"{where} {n} is more than the {cores} core(s) this process may use; "
                     f"using {cores} (--oversubscribe starts {n})")
        n = cores
    if 0 < todo < n:
        if asked or cfg.workers:
            notes.append(f"{where} {n}: only {todo} match(es) to play; using {todo}")
        n = todo
    return max(1, n)


def run_tournament(cfg: TournamentConfig, out: str | Path, *, workers: int | None = None,
                   resume: bool = False, engine: Engine | None = None,
                   observer: Observer | None = None, config_file: str | None = None,
                   task_fn: TaskFn = play_task, force: bool = False,
                   oversubscribe: bool = False) -> RunOutcome:
    """Play every match of ``cfg`` not yet in ``out`` and summarise the folder.

    Parameters
    ----------
    cfg
        The tournament (:func:`~gsscli.tournament.config.load_tournament_config`).
    out
        The output folder; created if missing.
    workers
        Processes (default: ``cfg.workers``, else all cores); 1 plays in this process.
        Capped at the cores this process may use (and at the matches to play) with a
        note in ``RunOutcome.notes``, unless ``oversubscribe``.
    resume
        Complete the tournament already in ``out`` (refused if another config made it,
        or if the code changed since: strategies' sources, gsscli, numpy, Python).
    force
        With ``resume``: resume even though the code changed (noted in the manifest).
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
        KeyboardInterrupt (or SIGTERM, SIGHUP) during play is caught: the outcome is
        ``interrupted``. Strategy code that raises, exits or outlives
        :func:`match_timeout` makes that match an error (status ``errors``).

    Raises
    ------
    ConfigError
        If ``out`` cannot be used (another tournament, another config, changed code,
        files gsscli did not write).
    """
    start = time.perf_counter()
    observer = observer or _Quiet()
    plan = make_plan(cfg)
    folder = Folder(out)
    notes: list[str] = []
    timeout = match_timeout(cfg)
    with folder.lock():
        manifest = folder.prepare(cfg, plan, resume=resume, workers=workers or cfg.workers,
                                  config_file=config_file, force=force, notes=notes)
        loaded = read_results(folder.results_path, plan)
        todo = [s for s in plan.specs() if (s.pairing, s.match) not in loaded.records]
        n_workers = _workers(workers, cfg, len(todo), oversubscribe, notes)
        manifest["runs"][-1]["workers"] = n_workers
        configs = {i: cfg.match_config(a, b) for i, (a, b) in enumerate(cfg.team_pairs())}
        errors: list[str] = []
        try:
            return _run(plan, folder, manifest, loaded, todo, configs, n_workers, timeout,
                        engine, observer, task_fn, errors, notes, start)
        except BaseException:  # a second Ctrl-C while summarising, a full disk, a bug
            folder.finish(manifest, "interrupted", 0)
            raise


def _run(plan: TournamentPlan, folder: Folder, manifest: dict[str, Any], loaded: Any,
         todo: list[MatchSpec], configs: Mapping[int, MatchConfig], n_workers: int,
         timeout: float, engine: Engine | None, observer: Observer, task_fn: TaskFn,
         errors: list[str], notes: list[str], start: float) -> RunOutcome:
    status = "complete"
    observer.start(plan, loaded.records, len(todo))
    try:
        if todo:
            with ResultsWriter(folder.results_path) as writer, user_signals():
                try:
                    if engine is None:
                        engine = (SerialEngine(timeout) if n_workers == 1
                                  else ProcessEngine(n_workers, timeout))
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
                      n_workers, loaded.problems, errors, notes)
