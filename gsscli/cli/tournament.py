"""``gss tournament`` (play a config-driven match series) and ``gss report`` (render it).

Exit codes of ``gss tournament``: 0 every expectation met (or none given), 1 an
expectation failed, 2 bad input, 3 the run did not finish (a worker died, a match
raised, strategy code crashed or exited, or a match timed out; finished matches are
kept, ``--resume`` plays the rest, and no expectation counts as met), 130
interrupted (Ctrl-C, SIGTERM or SIGHUP; likewise kept).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from gsscli.cli.edge import command, fail, guarded
from gsscli.cli.fast import plays_on_local_workers
from gsscli.cli.match import BudgetMemoryOpt, BudgetStepsOpt

if TYPE_CHECKING:
    from rich.console import Console, RenderableType

    from gsscli.tournament.config import TournamentConfig
    from gsscli.tournament.plan import TournamentPlan
    from gsscli.tournament.runner import RunOutcome

EXIT_EXPECTATION = 1
EXIT_INCOMPLETE = 3
EXIT_INTERRUPTED = 130
_SHOWN_ERRORS = 10

_TOURNAMENT_HELP = """
Examples:

    gss tournament tournaments/paper-table1.yaml

    gss tournament tournaments/ci-regression.yaml --out /tmp/ci --json

    gss tournament tournaments/paper-table1.yaml --executor dask --scheduler tcp://head:8786

    gss tournament tournaments/robustness.yaml --plan [--json]

Writes results.jsonl (a match a line, as it ends), manifest.json and summary.json
into the output folder (default: the config's `out`, else results/<config name>).
Exit codes: 0 expectations met (or none), 1 an expectation failed, 2 bad input,
3 unfinished (a worker died, a match raised, strategy code crashed or called
sys.exit, or a match ran past match_timeout_s), 130 interrupted (Ctrl-C, SIGTERM,
SIGHUP); after 3 or 130, `--resume` plays only the missing matches. A resume is
refused if the config changed, or (unless --force) the code: a plug-in's source,
gsscli, numpy or Python. The output folder must be new, empty or a tournament's.
"""


class _Live:
    """The progress bar and running score on a terminal (an Observer)."""

    def __init__(self, console: Console) -> None:
        self.console = console
        self.rows: list[dict[str, Any]] = []
        self._live: Any = None
        self._progress: Any = None
        self._task: Any = None

    def start(self, plan: TournamentPlan, records: Mapping[tuple[int, int], dict[str, Any]],
              todo: int) -> None:
        from rich.console import Group
        from rich.live import Live
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.rows = [{"title": f"{p.teams[0]} vs {p.teams[1]}", "done": 0,
                      "planned": p.matches, "wins": 0, "draws": 0, "losses": 0,
                      "goals_for": 0, "goals_against": 0} for p in plan.pairings]
        for rec in records.values():
            self._count(rec)
        self._progress = Progress(TextColumn("matches"), BarColumn(), MofNCompleteColumn(),
                                  TextColumn("elapsed"), TimeElapsedColumn(),
                                  TextColumn("ETA"), TimeRemainingColumn(),
                                  console=self.console)
        self._task = self._progress.add_task("play", total=plan.total,
                                             completed=plan.total - todo)
        self._live = Live(Group(_Score(self), self._progress), console=self.console,
                          refresh_per_second=4, transient=True)
        self._live.start()

    def _count(self, rec: dict[str, Any]) -> None:
        row = self.rows[rec["pairing"]]
        a, b = rec["score"]
        row["done"] += 1
        row["goals_for"] += a
        row["goals_against"] += b
        row["wins" if a > b else "losses" if a < b else "draws"] += 1

    def match_done(self, record: dict[str, Any]) -> None:
        self._count(record)
        self._progress.advance(self._task)

    def stop(self) -> None:
        if self._live is not None:
            self._live.stop()
            self.console.print(_Score(self))


class _Score:
    """Renders the running score afresh at each refresh."""

    def __init__(self, live: _Live) -> None:
        self.live = live

    def __rich__(self) -> RenderableType:
        from gsscli.tournament.analysis.report import running_table

        return running_table(self.live.rows)


class ExecutorKind(StrEnum):
    """Where ``--executor`` runs the matches."""

    local = "local"
    dask = "dask"


def _with_executor(cfg: TournamentConfig, kind: ExecutorKind | None,
                   scheduler: str | None) -> TournamentConfig:
    """Return ``cfg`` with ``--executor`` / ``--scheduler`` applied.

    ``--scheduler`` means dask; ``--executor`` without ``--scheduler`` keeps the
    config's address only for dask.
    """
    from pydantic import ValidationError

    from gsscli.tournament.config import Executor

    if kind is None and scheduler is None:
        return cfg
    chosen = kind.value if kind is not None else "dask"
    address = scheduler if scheduler is not None else (
        cfg.executor.address if chosen == "dask" else None)
    try:
        block = Executor(kind=chosen, address=address)
    except ValidationError as exc:  # a bad --scheduler
        raise fail(f"--scheduler {scheduler!r}: {exc.errors()[0]['msg']}; expected a "
                   "scheduler address such as tcp://host:8786") from None
    return cfg.model_copy(update={"executor": block})


def _default_out(config: Path, configured: str | None) -> Path:
    return Path(configured) if configured else Path("results") / config.stem


def _finish(outcome: RunOutcome, json_out: bool, console: Console) -> int:
    from gsscli.tournament.analysis.report import render

    summary = outcome.summary
    for problem in outcome.problems:
        typer.echo(f"warning: {problem}", err=True)
    if json_out:
        typer.echo(json.dumps({"status": outcome.status, "folder": str(outcome.folder),
                               **summary}, allow_nan=False))
    else:
        render(summary, console)
        console.print(f"\n{outcome.played} matches played in {outcome.wall_s:.1f} s on "
                      f"{outcome.workers} worker{'s' * (outcome.workers > 1)}; "
                      f"results in {outcome.folder}/", highlight=False, soft_wrap=True,
                      markup=False, emoji=False)
    for note in outcome.notes:
        typer.echo(f"note: {note}", err=True)
    for err in outcome.errors[:_SHOWN_ERRORS]:
        typer.echo(f"error: {err}", err=True)
    if len(outcome.errors) > _SHOWN_ERRORS:
        typer.echo(f"error: ... and {len(outcome.errors) - _SHOWN_ERRORS} more failed "
                   "match(es)", err=True)
    done, total = summary["matches_done"], summary["matches_total"]
    if outcome.status == "interrupted":
        typer.echo(f"interrupted: {done} of {total} matches are kept in {outcome.folder}/"
                   "results.jsonl; run again with --resume to play the rest", err=True)
        return EXIT_INTERRUPTED
    if outcome.status != "complete" or not summary["complete"]:
        why = "a worker process died" if outcome.status == "broken" else \
            f"{len(outcome.errors)} match(es) failed" if outcome.errors else "matches are missing"
        typer.echo(f"error: the tournament did not finish ({why}); {done} of {total} matches "
                   f"are kept in {outcome.folder}/results.jsonl; run again with --resume "
                   "to play the rest", err=True)
        if summary["expectations"]["given"]:
            typer.echo("error: the expect: bounds were not checked (that needs every match "
                       "played), so they do not pass", err=True)
        return EXIT_INCOMPLETE
    failed = summary["expectations"]["failures"]
    for msg in failed:
        typer.echo(f"expectation failed: {msg}", err=True)
    return EXIT_EXPECTATION if failed else 0


@command("tournament", epilog=_TOURNAMENT_HELP)
@guarded
def tournament(
    config: Annotated[Path, typer.Argument(help="Tournament config (YAML), e.g. "
                                           "tournaments/paper-table1.yaml.")],
    workers: Annotated[int | None, typer.Option(
        help="Worker processes (default: the config's, else all cores); 1 plays in "
             "this process. Capped at the cores (and the matches) unless --oversubscribe.",
        min=1, max=1024)] = None,
    oversubscribe: Annotated[bool, typer.Option(
        "--oversubscribe", help="Start --workers processes even if that is more than "
        "the cores.")] = False,
    out: Annotated[Path | None, typer.Option(
        help="Output folder (default: the config's `out`, else results/<config name>).")
    ] = None,
    resume: Annotated[bool, typer.Option(
        "--resume", help="Play only the matches missing from the output folder (same "
        "config and code only).")] = False,
    force: Annotated[bool, typer.Option(
        "--force", help="With --resume: resume even though the code changed since the "
        "run started (a plug-in's source, gsscli, numpy or Python); results may mix.")
    ] = False,
    seed: Annotated[int | None, typer.Option(
        help="Base seed (default: the config's); every match's seed derives from it.",
        min=0, max=2**63 - 1)] = None,
    json_out: Annotated[bool, typer.Option(
        "--json", help="No progress; print the summary as one JSON object.")] = False,
    budget_steps: BudgetStepsOpt = None,
    budget_memory_mb: BudgetMemoryOpt = None,
    executor: Annotated[ExecutorKind | None, typer.Option(
        help="Where matches run (default: the config's executor:, else local): local "
             "processes, or a Dask cluster (pip install 'gsscli[dask]'; docs/scale-out.md)."
    )] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="With --executor dask: the Dask scheduler's address (tcp://host:8786); "
             "without it a LocalCluster of --workers processes is started and closed.",
        metavar="ADDRESS")] = None,
    plan_only: Annotated[bool, typer.Option(
        "--plan", help="Print the expanded plan (variants, pairings, matches, seeds, the "
        "work against the budget) and play nothing; with --json as one JSON object.")
    ] = False,
) -> None:
    """Play every match of a tournament, in parallel, and report the statistics."""
    from gsscli.cli.tournament_views import check_flags, show_plan

    check_flags(force, resume, plan_only, out)
    if scheduler is not None and executor is ExecutorKind.local:
        raise fail("--scheduler is a Dask scheduler's address; it needs --executor dask")
    if plays_on_local_workers(workers, None if executor is None else executor.value,
                              scheduler, plan_only):
        from gsscli.tournament import forkserver

        # First, before the runner's imports: the workers' own imports and warm-up then
        # run beside them (tournament/forkserver.py). Usually started already, before
        # typer (cli/fast.py, forkserver_first); then this is free.
        forkserver.start()
    from rich.console import Console

    from gsscli.errors import EXIT_CRASH, StrategyCrash
    from gsscli.tournament import load_tournament_config, run_tournament
    from gsscli.tournament.stops import user_signals

    if plan_only:
        show_plan(load_tournament_config(config, seed=seed, max_steps=budget_steps,
                                          max_memory_mb=budget_memory_mb, budget_check=False),
                   json_out)
        return
    folder = out
    try:
        with user_signals():
            cfg = load_tournament_config(config, seed=seed, max_steps=budget_steps,
                                         max_memory_mb=budget_memory_mb)
            cfg = _with_executor(cfg, executor, scheduler)
            console = Console(highlight=False)
            observer = _Live(console) if console.is_terminal and not json_out else None
            folder = out if out is not None else _default_out(config, cfg.out)
            outcome = run_tournament(cfg, folder, workers=workers, resume=resume,
                                     observer=observer, config_file=str(config),
                                     force=force, oversubscribe=oversubscribe)
    except StrategyCrash as exc:
        raise fail(str(exc), EXIT_CRASH) from None
    except SystemExit as exc:  # plug-in code run while loading the config
        raise fail(f"strategy code called sys.exit({exc.code!r}) while the config was "
                   "loaded", EXIT_CRASH) from None
    except OSError as exc:
        raise fail(f"{folder}: cannot write the results ({exc.strerror or exc})") from None
    except KeyboardInterrupt:  # before play started or while summarising
        if folder is None:
            raise fail("interrupted", EXIT_INTERRUPTED) from None
        raise fail(f"interrupted; finished matches are in {folder}/results.jsonl, "
                   "--resume plays the rest", EXIT_INTERRUPTED) from None
    code = _finish(outcome, json_out, console)
    if code:
        raise typer.Exit(code)


class Format(StrEnum):
    """Output formats of `gss report`."""

    table = "table"
    json = "json"
    md = "md"
    csv = "csv"
    matches_csv = "matches-csv"


@command("report", epilog="Example:\n\n    gss report results/paper-table1 --plot gd.png")
@guarded
def report(
    folder: Annotated[Path, typer.Argument(help="A tournament's output folder.")],
    fmt: Annotated[Format, typer.Option("--format", help="Output format.")] = Format.table,
    plot: Annotated[Path | None, typer.Option(
        help="Also draw the goal differences per pairing to this image (PNG, SVG, PDF); "
             "a sweep's: the forest plot of its variants.")
    ] = None,
    match: Annotated[int | None, typer.Option(
        "--match", min=0, help="Instead, list one match's stats: N counts from 0 over "
        "all matches, pairing by pairing (replay it: gss replay FOLDER --match N).")
    ] = None,
) -> None:
    """Render a finished or partial tournament again from its output folder."""
    if match is not None:
        _report_match(folder, match, fmt)
        return
    from rich.console import Console

    from gsscli.tournament.analysis import report as rp

    _, summary = load_summary(folder)
    if fmt is Format.table:
        rp.render(summary, Console(highlight=False))
    else:
        writer = {Format.json: rp.to_json, Format.md: rp.to_markdown, Format.csv: rp.to_csv,
                  Format.matches_csv: rp.to_match_csv}[fmt]
        typer.echo(writer(summary), nl=fmt is Format.json)
    if plot is not None:
        from gsscli.cli.tournament_views import plots

        plots(summary, plot)


def _report_match(folder: Path, n: int, fmt: Format) -> None:
    """``gss report FOLDER --match N``: one match's seed, ends, score and stats."""
    from rich.console import Console
    from rich.text import Text

    from gsscli import api
    from gsscli.cli.match import stats_table

    info = api.tournament_match(folder, n)
    if fmt is Format.json:
        typer.echo(json.dumps(info, allow_nan=False))
        return
    if fmt is not Format.table:
        raise fail("--match prints a table or --format json")
    con = Console(highlight=False)
    a, b = info["teams"]
    con.print(Text(f"match {n}: pairing {info['pairing']} match {info['match']} — {a} vs {b}, "
                   f"seed {info['seed']}, swap_ends {str(info['swap_ends']).lower()}"))
    con.print(Text(f"event log: {info['log'] or 'not kept (gss replay re-plays the match)'}"))
    res = info["result"]
    if res is None:
        con.print("not played yet (gss tournament ... --resume plays it)")
        return
    con.print(stats_table(res))


def load_summary(folder: Path) -> tuple[Any, dict[str, Any]]:
    """Read a results folder: its plan and the summary of its results (warnings printed)."""
    from gsscli.tournament.folder import Folder
    from gsscli.tournament.results import read_results
    from gsscli.tournament.summary import summarize

    f = Folder(folder)
    plan, _ = f.plan()
    loaded = read_results(f.results_path, plan)
    for problem in loaded.problems:
        typer.echo(f"warning: {problem}", err=True)
    return plan, summarize(plan, loaded.records)
