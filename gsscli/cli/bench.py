"""`gss bench`: the speed figures, measured here and now, each beside its target."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from gsscli.cli import jsonout
from gsscli.cli.edge import command, echo, guarded

DEFAULT_SITUATIONS = Path("configs/situations")
DEFAULT_TOURNAMENT = Path("tournaments/paper-table1.yaml")


@command(epilog="Examples:\n\n  gss bench\n\n  gss bench --json --quick\n\n"
         "  gss bench --baseline-ref 160ad0b --check")
@guarded
def bench(
    situations: Annotated[Path, typer.Option(
        help="Folder of situation files (or one file) to time decisions on.")] =
        DEFAULT_SITUATIONS,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    quick: Annotated[bool, typer.Option(
        help="Fewer repeats; no full match, mc-priority match or tournament.")] = False,
    pin: Annotated[bool, typer.Option(help="Pin the process to one core.")] = True,
    baseline_ref: Annotated[str | None, typer.Option(
        help="Also time the full match with this git revision's code, interleaved "
             "with this code's, and report the speed-up.")] = None,
    tournament: Annotated[Path, typer.Option(
        help="Tournament timed on 2 and 1 workers (Table 1).")] = DEFAULT_TOURNAMENT,
    check: Annotated[bool, typer.Option(
        help="Exit with code 1 when a measured figure misses its target.")] = False,
    rounds: Annotated[int, typer.Option(
        min=1, max=50, help="Runs of the full match and of the tournament on each worker "
                            "count; their medians are the figures.")] = 3,
) -> None:
    """Measure decision time, GSS evaluations/s, `gss decide` start-up, match and tournament speed.

    Every figure is printed beside its target (issue 12) with PASS or FAIL. The full
    match runs on one core (the process pins itself; --no-pin does not); the
    tournament on all cores. On a terminal, each stage is named on stderr as it starts.
    """
    from gsscli import bench as b
    from gsscli.errors import ExpectationFailed

    paths = _situation_files(situations)
    if not quick:
        _check_tournament(tournament)
    # a mistyped revision fails now, not after the other figures
    commit = None if baseline_ref is None else b.baseline_commit(baseline_ref)
    cpu = b.pin_one_core() if pin else None
    reps = 40 if quick else 300
    pairs_cli = 3 if quick else 7
    stages: list[tuple[str, str, Callable[[], Any]]] = [
        ("decisions", f"GSS decisions: {len(paths)} situation(s) × {reps}",
         lambda: b.bench_decisions(paths, reps)),
        ("mc_priority", f"mc-priority decisions: {len(paths)} situation(s) × {reps}",
         lambda: b.bench_mc_priority(paths, reps)),
        ("gss", "GSS evaluations/s: a decision grid and 100k points",
         lambda: b.bench_gss(paths, reps)),
        ("floor", "the arc tangent's floor", lambda: b.bench_floor(paths)),
        ("kernels", "", b.kernel_build),
        ("cli", f"`gss decide` start-up beside `import numpy`: {pairs_cli} rounds",
         lambda: b.bench_cli(paths[0], pairs_cli)),
    ]
    if not quick:
        stages += [("simulator", "", b.simulator_build),
                   ("match", f"the full match (2 × 600 s) on one core, {rounds} time(s)",
                    lambda: b.bench_match(rounds)),
                   ("table1", f"{tournament} on 2 workers and on 1, in turn, {rounds} "
                              "time(s) each", lambda: b.bench_tournament(tournament,
                                                                         rounds=rounds))]
    if baseline_ref is not None:
        pairs = 1 if quick else 3
        stages.append(("baseline", f"this code against {baseline_ref}'s: {pairs} "
                       "interleaved pair(s) of matches and decisions",
                       lambda: b.bench_baseline(baseline_ref, pairs, commit)))
    res: dict[str, Any] = {"pinned_cpu": cpu}
    total, named, start = sum(1 for _, label, _ in stages if label), 0, time.perf_counter()
    for key, label, measure in stages:
        if label:
            named += 1
            _say(f"gss bench [{named}/{total}, {time.perf_counter() - start:.0f} s]: {label}")
        res[key] = measure()
    res["verdicts"] = b.verdicts(res)
    if as_json:
        typer.echo(jsonout.dumps(res))
    else:
        _render(res)
    failed = [v["figure"] for v in res["verdicts"] if not v["pass"]]
    if check and failed:
        raise ExpectationFailed(f"speed targets missed: {', '.join(failed)}")


def _say(line: str) -> None:
    """Name a stage on stderr, on a terminal only.

    Plain lines, no live display: a refreshing spinner would run a thread beside the
    code being timed.
    """
    if _on_terminal():
        echo(line, err=True)


def _figure(value: float) -> str:
    """Format a measured figure as printed: 9.61 M, 3270 (not 3.27e+03), 0.346."""
    if abs(value) >= 1e5:
        return f"{value / 1e6:.2f} M"
    return f"{value:.0f}" if abs(value) >= 1e3 else f"{value:.3g}"


def _runs(times: list[float] | None) -> str:
    """`` (median of 2.90, 3.40, 2.97 s)`` for several runs, nothing for one."""
    if not times or len(times) < 2:
        return ""
    return " (median of " + ", ".join(f"{t:.2f}" for t in times) + " s)"


def _target(row: dict[str, Any]) -> str:
    """Format a verdict row's target: ``<= 0.4 ms``, ``>= 10 M /s``."""
    big = abs(row["target"]) >= 1e5
    tgt = f"{row['target'] / 1e6:.0f} M" if big else f"{row['target']:g}"
    return f"{row['op']} {tgt} {row['unit']}"


def _on_terminal() -> bool:
    return sys.stderr.isatty()


def _situation_files(situations: Path) -> list[Path]:
    """Return the situation files ``--situations`` names (a folder's ``*.yaml``, or one)."""
    from gsscli.errors import ConfigError

    if not situations.exists():
        raise ConfigError(f"{situations}: no such folder or file (--situations; the default "
                          f"is {DEFAULT_SITUATIONS}, relative to the folder gss runs in: run "
                          "gss bench in a gsscli checkout, or name the situations)")
    paths = sorted(situations.glob("*.yaml")) if situations.is_dir() else [situations]
    if not paths:
        raise ConfigError(f"{situations}: no situation files (*.yaml) found")
    return paths


def _check_tournament(path: Path) -> None:
    """Fail at once on a ``--tournament`` file that `gss tournament` would refuse."""
    from gsscli.errors import ConfigError
    from gsscli.tournament.config import load_tournament_config

    if not path.is_file():
        raise ConfigError(f"{path}: no such tournament file (--tournament; the default is "
                          f"{DEFAULT_TOURNAMENT}, relative to the folder gss runs in)")
    load_tournament_config(path)


def _render(res: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    con = Console()
    t = Table(title="Decision time (in-process, median)")
    t.add_column("situation")
    t.add_column("grid", justify="right")
    t.add_column("ms", justify="right")
    for r in res["decisions"]:
        t.add_row(Text(str(r["situation"])), f"{r['grid'][0]}×{r['grid'][1]}",
                  f"{r['decision_ms']:.2f}")
    con.print(t)
    v = Table(title="Figures and targets")
    for col in ("figure", "measured", "target", "verdict"):
        v.add_column(col, justify="right" if col != "figure" else "left")
    for row in res.get("verdicts", []):
        v.add_row(Text(row["what"]), f"{_figure(row['value'])} {row['unit']}", _target(row),
                  Text("PASS", "green") if row["pass"] else Text("FAIL", "bold red"))
    con.print(v)
    _render_bounds(con, [row for row in res.get("verdicts", []) if "bound" in row])
    _render_notes(con, res)


def _render_bounds(con: Any, bounded: list[dict[str, Any]]) -> None:
    """Print the verdicts that carry a bound: target, bound, whether it is within reach."""
    from rich.table import Table
    from rich.text import Text

    if not bounded:
        return
    b = Table(title="Bounds measured in this run (how: the lines below)")
    for col in ("figure", "target", "bound here", "target within reach"):
        b.add_column(col, justify="right" if col != "figure" else "left")
    for row in bounded:
        side = "≤" if row["op"] == ">=" else "≥"  # the bound is on the target's side
        b.add_row(Text(row["what"]), _target(row), f"{side} {_figure(row['bound'])} {row['unit']}",
                  Text("yes") if row["reachable"] else Text("no", "bold red"))
    con.print(b)


def _render_notes(con: Any, res: dict[str, Any]) -> None:
    """Print the lines under the tables: the floor, the build, start-up, match, baseline."""
    from rich.text import Text

    if "floor" in res:
        f = res["floor"]
        con.print(Text(f"floor: the scorer's {f['atan2_per_position']:.0f} arc tangents a ball "
                       f"position ({f['atan2_ns']:.2f} ns each, its own, vectorised; the C "
                       f"library's: {f['libm_atan2_ns']:.1f} ns) alone allow at most "
                       f"{f['max_evals_per_s'] / 1e6:.1f} M evaluations/s on this CPU"))
    for key, what in (("kernels", "decision kernels"), ("simulator", "simulator step")):
        if key in res:
            k = res[key]
            built = (f"ahead of time for {k['cpu']} ({k['module']})" if k["build"] == "aot"
                     else "by Numba's just-in-time compiler, for this CPU")
            con.print(Text(f"{what}: compiled {built}"))
    c = res["cli"]
    numpy_s = f", `import numpy` {c['numpy_median_s']:.3f} s" if "numpy_median_s" in c else ""
    con.print(Text(f"`{c['command']}`: {c['median_s']:.3f} s median{numpy_s}"))
    if "stack_ratio" in c:
        con.print(Text(f"  the least a command that reads YAML and validates it with pydantic "
                       f"takes here (import numpy, yaml, pydantic; one model, one document; "
                       f"no gsscli): {c['stack_median_s']:.3f} s, {c['stack_ratio']:.2f}× "
                       "`import numpy`"))
    if "match" in res:
        m = res["match"]
        con.print(f"full match: {m['wall_s']:.2f} s{_runs(m.get('wall_runs_s'))} for "
                  f"{m['duration_s']:.0f} simulated s "
                  f"({m['decisions']} decisions took {m['decision_s']:.2f} s; "
                  f"{m['step_us']:.1f} µs per step besides; before the runs, a warm-up "
                  f"of 2 × 1 s of the match, {m['warm_up_s']:.2f} s)")
    if "baseline" in res:
        bl = res["baseline"]
        con.print(Text(f"baseline {bl['ref']}: full match old " +
                       ", ".join(f"{x:.2f}" for x in bl["old_wall_s"]) + " s, new " +
                       ", ".join(f"{x:.2f}" for x in bl["new_wall_s"]) + " s"))
        if "decision_speedup" in bl:
            con.print(Text(f"baseline {bl['ref']}: GSS decision "
                           f"{bl['decision_speedup']:.2f}× faster (old " +
                           ", ".join(f"{x:.2f}" for x in bl["old_decision_ms"]) + " ms, new " +
                           ", ".join(f"{x:.2f}" for x in bl["new_decision_ms"]) +
                           f" ms), evaluations/s {bl['evals_grid_speedup']:.2f}× on a grid, "
                           f"{bl['evals_100k_speedup']:.2f}× on 100k points"))
    if "table1" in res:
        _render_tournament(con, res["table1"])
    if res.get("pinned_cpu") is not None:
        con.print(f"[dim]pinned to CPU {res['pinned_cpu']}[/dim]")


def _render_tournament(con: Any, tb: dict[str, Any]) -> None:
    """Print the tournament's lines: its runs, their split, the speed-up's bound."""
    from rich.text import Text

    con.print(Text(f"{tb['tournament']}: {tb['workers_2_s']:.2f} s on 2 workers"
                   f"{_runs(tb.get('workers_2_runs_s'))}, "
                   f"{tb.get('workers_1_s', float('nan')):.2f} s on 1"
                   f"{_runs(tb.get('workers_1_runs_s'))}"))
    if "matches_speedup" in tb:
        con.print(Text(f"  of which matches {tb['workers_2_matches_s']:.2f} s (the busiest "
                       f"worker) and {tb['workers_1_matches_s']:.2f} s, the rest (start-up, "
                       f"hand-overs, summary, exit) {tb['workers_2_fixed_s']:.2f} and "
                       f"{tb['workers_1_fixed_s']:.2f} s; without the rest the speed-up "
                       f"would be {tb['matches_speedup']:.2f}× on this host"))
    if "speedup_bound" in tb:
        con.print(Text(f"  with the rest as measured, two workers playing exactly half "
                       f"each of one worker's matches would give {tb['speedup_bound']:.2f}×"))
