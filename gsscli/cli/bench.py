"""`gss bench`: the speed figures, measured here and now."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from gsscli.cli import jsonout
from gsscli.cli.edge import command, guarded

DEFAULT_SITUATIONS = Path("configs/situations")


@command(epilog="Examples:\n\n  gss bench\n\n  gss bench --json --quick")
@guarded
def bench(
    situations: Annotated[Path, typer.Option(
        help="Folder of situation files (or one file) to time decisions on.")] =
        DEFAULT_SITUATIONS,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    quick: Annotated[bool, typer.Option(help="Fewer repeats, and no full match.")] = False,
    pin: Annotated[bool, typer.Option(help="Pin the process to one core.")] = True,
) -> None:
    """Measure decision time, GSS evaluations per second, `gss decide` start-up and match speed.

    Targets: a decision ≤ 2 ms (median), an `mc-priority` decision ≤ 3 ms,
    ≥ 2 million GSS evaluations/s,
    `gss decide` end to end ≤ 0.8 s, a full match ≥ 400× real time.
    """
    from gsscli import bench as b
    from gsscli.errors import ConfigError

    paths = sorted(situations.glob("*.yaml")) if situations.is_dir() else [situations]
    if not paths:
        raise ConfigError(f"{situations}: no situation files (*.yaml) found")
    cpu = b.pin_one_core() if pin else None
    reps = 40 if quick else 300
    res: dict[str, Any] = {"pinned_cpu": cpu}
    res["decisions"] = b.bench_decisions(paths, reps)
    res["mc_priority"] = b.bench_mc_priority(paths, reps)
    res["gss"] = b.bench_gss(paths, reps)
    res["cli"] = b.bench_cli(paths[0], 3 if quick else 7)
    match_bench = getattr(b, "bench_match", None)
    if match_bench is not None and not quick:
        res["match"] = match_bench()
    if as_json:
        typer.echo(jsonout.dumps(res))
        return
    _render(res)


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
    med = sorted(r["decision_ms"] for r in res["decisions"])[len(res["decisions"]) // 2]
    g = res["gss"]
    con.print(f"decision median over situations: [bold]{med:.2f} ms[/bold] (target ≤ 2 ms)")
    if res.get("mc_priority"):
        mc = sorted(r["decision_ms"] for r in res["mc_priority"])
        con.print(f"mc-priority decision median over situations: [bold]{mc[len(mc) // 2]:.2f} "
                  f"ms[/bold] (default parameters; target ≤ 3 ms)")
    con.print(f"GSS evaluations/s: [bold]{g['evals_per_s_grid'] / 1e6:.2f} M[/bold] on a "
              f"{int(g['grid_points'])}-point map, {g['evals_per_s_100k'] / 1e6:.2f} M on 100k "
              "points (target ≥ 2 M)")
    c = res["cli"]
    con.print(Text.assemble(f"`{c['command']}` end to end: ", (f"{c['median_s']:.3f} s", "bold"),
                            f" median (min {c['min_s']:.3f} s; target ≤ 0.8 s)"))
    if "match" in res:
        m = res["match"]
        con.print(f"full match: [bold]{m['wall_s']:.2f} s[/bold] for {m['duration_s']:.0f} "
                  f"simulated s = {m['realtime_factor']:.0f}× real time (target ≥ 400×)")
    if res.get("pinned_cpu") is not None:
        con.print(f"[dim]pinned to CPU {res['pinned_cpu']}[/dim]")
