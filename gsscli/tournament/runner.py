"""Play a tournament's matches on an engine, durably, and summarise them.

An *engine* (:mod:`gsscli.tournament.engines`) runs match tasks and hands back
futures (:class:`Engine`): in this process (:class:`SerialEngine`, one worker) or
on a pool of processes (:class:`ProcessEngine`); a distributed engine needs only the
same three methods.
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

import json
import time
import traceback
from collections.abc import Iterable, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

from gsscli.errors import ConfigError, StrategyCrash, UserInterrupt
from gsscli.sim.config import MatchConfig
from gsscli.tournament.budget import check_tournament
from gsscli.tournament.config import Executor, TournamentConfig, TournamentLog
from gsscli.tournament.engines import (
    Engine,
    MatchTask,
    ProcessEngine,
    Record,
    SerialEngine,
    TaskFn,
    default_workers,
    log_name,
    play_task,
)
from gsscli.tournament.folder import Folder
from gsscli.tournament.plan import MatchSpec, TournamentPlan, make_plan
from gsscli.tournament.results import Loaded, ResultsWriter, read_results, rewrite_results
from gsscli.tournament.stops import MatchTimeout, match_timeout, user_signals

if TYPE_CHECKING:
    from gsscli.tournament.sequential import SprtGate

__all__ = ["Engine", "MatchTask", "MatchTimeout", "Observer", "ProcessEngine", "RunOutcome",
           "SerialEngine", "TaskFn", "default_workers", "match_timeout", "play_task",
           "run_tournament", "user_signals"]


class Observer(Protocol):
    """Progress callbacks (the CLI's progress bar); all optional in effect."""

    def start(self, plan: TournamentPlan, records: Mapping[tuple[int, int], Record],
              todo: int) -> None:
        """Begin: ``records`` are the matches already played, ``todo`` those to play."""

    def match_done(self, record: Record) -> None:
        """Take the record of a match just finished."""

    def stop(self) -> None:
        """End the progress display (the run is over or stopped)."""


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
    """How a run ended.

    ``status``: ``complete``, ``interrupted`` (Ctrl-C, SIGTERM,
    SIGHUP), ``broken`` (a worker died) or ``errors`` (some match raised, strategy code
    crashed or a match timed out; see ``errors``). ``notes``: what the run adjusted
    (workers capped at the cores or the matches, a forced resume).
    """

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


def _play(todo: Iterable[MatchSpec], configs: Mapping[int, MatchConfig], engine: Engine,
          writer: ResultsWriter, observer: Observer, errors: list[str],
          task_fn: TaskFn, logs: TournamentLog | None = None, log_dir: Path | None = None,
          gate: SprtGate | None = None) -> str:
    """Keep ``engine`` fed until ``todo`` is done; write each result as it arrives.

    With ``logs`` wanted, each match logs to ``log_dir/logs/pairing<P>-match<M>.jsonl``;
    with a ``gate``, a pairing whose SPRT has stopped is scheduled no more.
    """
    pending: dict[Future[Record], MatchSpec] = {}
    queue = iter(todo)
    broken = False
    while True:
        while len(pending) < engine.slots and (spec := next(queue, None)) is not None:
            task = _task(spec, configs[spec.pairing], logs, log_dir)
            pending[engine.submit(task_fn, task)] = spec
        _import_statistics()  # the first time: while the first matches play, not before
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
                v = "" if spec.variant is None else f", variant {spec.variant}"
                errors.append(_error_text(spec, exc, f" ({a} vs {b}{v})"))
                continue
            writer.write(record)
            if gate is not None:  # a stopped SPRT: `todo` skips the rest of that pairing
                gate.add(record)
            observer.match_done(record)
        if broken:
            engine.abort()
            return "broken"
    return "errors" if errors else "complete"


def _sprt_gate(plan: TournamentPlan, records: Mapping[Any, Record]) -> SprtGate | None:
    """Return the SPRT gate of a plan with an ``sprt:`` pairing, else None (nothing to stop)."""
    if all(p.sprt is None for p in plan.pairings):
        return None
    from gsscli.tournament.sequential import SprtGate

    return SprtGate(plan, records)


def _import_statistics() -> None:
    """Import the summary's statistics (with scipy.special: ~0.2 s of CPU).

    Not before the first matches are handed to the workers, which would wait for it
    (the parent's imports are the tournament's start-up since the workers' forkserver
    loads in less: docs/performance.md, "Eleventh round"), but beside them. Called
    after every hand-over; once imported, an import is a dictionary lookup.
    """
    import gsscli.tournament.summary  # noqa: F401


def _task(spec: MatchSpec, config: MatchConfig, logs: TournamentLog | None,
          folder: Path | None) -> MatchTask:
    """Build the task of one match, with the log its tournament keeps (``log:``)."""
    if logs is None or folder is None or not logs.wanted():
        return MatchTask(spec, config)
    return MatchTask(spec, config, log=str(folder / log_name(spec.pairing, spec.match)),
                     decisions=logs.decisions, frames=logs.events)


def _workers(asked: int | None, cfg: TournamentConfig, todo: int, oversubscribe: bool,
             notes: list[str]) -> int:
    """Return how many workers to start.

    As asked (else the config's, else all cores), but no more than the cores unless
    ``oversubscribe``, and no more than the matches to play.
    """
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


def _check_dask(executor: Executor) -> None:
    from gsscli.tournament.dask_engine import dask_available, install_hint

    if not dask_available():
        raise ConfigError(f"executor: dask needs the distributed package; {install_hint()}")


def _make_engine(cfg: TournamentConfig, n_workers: int, timeout: float) -> Engine:
    """Make the engine of ``cfg.executor``: local (serial or processes) or Dask."""
    if cfg.executor.kind == "dask":
        from gsscli.tournament.dask_engine import DaskEngine, plugin_teams

        shipped, teams = plugin_teams(cfg)
        return DaskEngine(address=cfg.executor.address, workers=max(1, n_workers),
                          match_timeout_s=timeout, shipped=shipped, teams=teams)
    return SerialEngine(timeout) if n_workers == 1 else ProcessEngine(n_workers, timeout)


def _describe(engine: Engine) -> str:
    """Where the matches ran, for the manifest."""
    describe = getattr(engine, "describe", None)
    return describe() if callable(describe) else "local"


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
    BudgetError
        If the tournament needs more than ``cfg.budget`` allows (nothing is played).
    """
    start = time.perf_counter()
    observer = observer or _Quiet()
    check_tournament(cfg)
    plan = make_plan(cfg)
    folder = Folder(out)
    notes: list[str] = []
    timeout = match_timeout(cfg)
    if cfg.executor.kind == "dask":
        _check_dask(cfg.executor)
    with folder.lock():
        manifest = folder.prepare(cfg, plan, resume=resume, workers=workers or cfg.workers,
                                  config_file=config_file, force=force, notes=notes)
        loaded = read_results(folder.results_path, plan)
        # Pairings with an `sprt:` stop being scheduled once their test stops, decided
        # in seed order (gsscli.tournament.sequential): asked as each spec is drawn.
        gate = _sprt_gate(plan, loaded.records)
        # Lazily: a plan of millions of matches is never held as a list.
        todo = (s for s in plan.specs() if (s.pairing, s.match) not in loaded.records
                and (gate is None or not gate.stopped(s.pairing)))
        n_todo = plan.total - len(loaded.records)  # read_results keeps only planned matches
        if cfg.executor.address is None:
            n_workers = _workers(workers, cfg, n_todo, oversubscribe, notes)
        else:  # the cluster's workers play; counted when connected
            n_workers = 0
            if workers or cfg.workers:
                notes.append(f"workers {workers or cfg.workers} not used: the workers of "
                             f"the Dask scheduler {cfg.executor.address} play")
        manifest["runs"][-1]["workers"] = n_workers
        configs = {i: cfg.match_config(cfg.team(p.teams[0]), cfg.team(p.teams[1]), v)
                   for i, (p, v) in enumerate(cfg.cells())}
        errors: list[str] = []
        try:
            return _run(plan, folder, manifest, loaded, todo, n_todo, configs, n_workers, timeout,
                        engine, observer, task_fn, errors, notes, start, cfg, gate)
        except BaseException:  # a second Ctrl-C while summarising, a full disk, a bug
            folder.finish(manifest, "interrupted", 0)
            raise


def _counted_only(loaded: Loaded, summary: dict[str, Any], notes: list[str]) -> Loaded:
    """Return ``loaded`` without the matches played past a pairing's SPRT stop.

    How many there are depends on the workers (matches already running when the test stopped),
    so they leave results.jsonl — which stays the same whatever the workers — for
    rejected.jsonl, with the reason.
    """
    needed = {p["index"]: (p["matches_needed"], p["sprt"]) for p in summary["pairings"]}
    keep: dict[tuple[int, int], Record] = {}
    beyond: list[tuple[int, str, str]] = []
    for key, rec in sorted(loaded.records.items()):
        limit, sprt = needed[key[0]]
        if key[1] < limit:
            keep[key] = rec
            continue
        why = (f"played after the SPRT of pairing {key[0]} stopped at seed "
               f"{sprt['stopped_at_seed']} ({sprt['result']}); not counted")
        beyond.append((0, why, json.dumps(rec, allow_nan=False, separators=(",", ":"))))
    if beyond:
        notes.append(f"{len(beyond)} match(es) played past an SPRT stop are not counted; "
                     "moved to rejected.jsonl")
    return Loaded(keep, loaded.problems, [*loaded.rejected, *beyond], loaded.partial_tail)


def _run(plan: TournamentPlan, folder: Folder, manifest: dict[str, Any], loaded: Any,
         todo: Iterable[MatchSpec], n_todo: int, configs: Mapping[int, MatchConfig],
         n_workers: int,
         timeout: float, engine: Engine | None, observer: Observer, task_fn: TaskFn,
         errors: list[str], notes: list[str], start: float,
         cfg: TournamentConfig, gate: SprtGate | None = None) -> RunOutcome:
    status = "complete"
    observer.start(plan, loaded.records, n_todo)
    try:
        if n_todo:
            with ResultsWriter(folder.results_path) as writer, user_signals():
                try:
                    if engine is None:
                        engine = _make_engine(cfg, n_workers, timeout)
                        n_workers = getattr(engine, "workers", n_workers)
                        manifest["runs"][-1].update(
                            workers=n_workers, executor=_describe(engine))
                    status = _play(todo, configs, engine, writer, observer, errors, task_fn,
                                   cfg.log, folder.path.resolve(), gate)
                    engine.close()
                except KeyboardInterrupt:
                    status = "interrupted"
                    if engine is not None:
                        engine.abort()
    finally:
        observer.stop()
    from gsscli.tournament.summary import summarize

    final = read_results(folder.results_path, plan)
    summary = summarize(plan, final.records)
    played = len(final.records) - len(loaded.records)
    if status == "complete" and summary["complete"]:
        rewrite_results(folder.results_path, _counted_only(final, summary, notes))
    folder.write_summary(summary)
    folder.finish(manifest, status if summary["complete"] or status != "complete"
                  else "incomplete", played)
    return RunOutcome(status, summary, folder.path, played, time.perf_counter() - start,
                      n_workers, loaded.problems, errors, notes)
