"""``gss power``: seeds and bounds for a CI regression test, from a pilot run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from gsscli.cli.edge import command, fail, guarded

_HELP = """
Example:

    gss tournament tournaments/ci-regression.yaml --out /tmp/pilot
    gss power /tmp/pilot --detect 0.5

For each pairing: the fewest seeds, and the bound min_mean_goal_diff, with which
noise alone fails the build at most --false-fail of the time (default 1 %) while a
regression of the mean goal difference to FRACTION of the measured margin fails it
at least --power of the time (default 90 %). By simulation: the pilot's seeds are
resampled with replacement, shifted for the regression (docs/statistics.md). The
pairing's current expect: bounds are evaluated the same way at the pilot's length.
"""


def _units(p: dict[str, Any]) -> list[float]:
    """Per-seed mean goal difference of a pairing's counted matches, in seed order."""
    seeds: dict[int, list[int]] = {}
    for m in p["matches"]:
        unit = m["unit"] if m.get("unit") is not None else m["match"]
        seeds.setdefault(int(unit), []).append(m["score"][0] - m["score"][1])
    return [sum(d) / len(d) for _, d in sorted(seeds.items())]


@command("power", epilog=_HELP)
@guarded
def power(
    folder: Annotated[Path, typer.Argument(help="The pilot tournament's output folder.")],
    detect: Annotated[float, typer.Option(
        help="The regression to catch: the mean goal difference falling to this fraction "
             "of the measured margin (0.5: half of it).", min=0.0, max=0.99)] = 0.5,
    false_fail: Annotated[float, typer.Option(
        "--false-fail", help="Most a build may fail from noise alone.", min=1e-4,
        max=0.5)] = 0.01,
    power_: Annotated[float, typer.Option(
        "--power", help="Least a build must fail on the regression.", min=0.5,
        max=0.9999)] = 0.90,
    pairing: Annotated[int | None, typer.Option(
        help="Only this pairing (its index, from 0).", min=0)] = None,
    sims: Annotated[int, typer.Option(help="Simulated tournaments per world and length.",
                                      min=1000, max=1_000_000)] = 20_000,
    seed: Annotated[int, typer.Option(help="Seed of the simulation.", min=0)] = 0,
    json_out: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Seeds and bounds that make a CI regression test quiet and sharp, from a pilot run."""
    import numpy as np

    from gsscli.cli.tournament import load_summary
    from gsscli.tournament.analysis.power import bound_rates, power_analysis

    plan, summary = load_summary(folder)
    chosen = summary["pairings"] if pairing is None else \
        [p for p in summary["pairings"] if p["index"] == pairing]
    if not chosen:
        raise fail(f"no pairing {pairing} (the tournament has {len(summary['pairings'])})")
    per_seed = 2 if plan.paired else 1
    out: list[dict[str, Any]] = []
    for p in chosen:
        units = _units(p)
        entry: dict[str, Any] = {"index": p["index"], "teams": p["teams"],
                                 "pilot_seeds": len(units)}
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(p["index"],)))
        try:
            res = power_analysis(units, detect, rng, matches_per_seed=per_seed,
                                 false_fail=false_fail, power=power_, n_sims=sims)
        except ValueError as exc:
            entry["error"] = str(exc)
            out.append(entry)
            continue
        entry["recommendation"] = res.to_dict()
        if p["expect"]:
            entry["current_bounds"] = [r.to_dict() for r in bound_rates(
                units, p["expect"], len(units), detect, rng, n_sims=max(1000, sims // 5))]
        out.append(entry)
    if json_out:
        typer.echo(json.dumps({"folder": str(folder), "detect": detect, "pairings": out},
                              allow_nan=False))
        return
    _render(out, detect)


def _pct(v: float | None) -> str:
    return "–" if v is None else f"{100 * v:.1f} %"


def _render(out: list[dict[str, Any]], detect: float) -> None:
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    con = Console(highlight=False)
    for e in out:
        title = f"{e['teams'][0]} vs {e['teams'][1]} (pilot: {e['pilot_seeds']} seeds)"
        con.print(Text(title, style="bold"))
        if "error" in e:
            con.print(Text(f"  {e['error']}"))
            continue
        r = e["recommendation"]
        if not r["feasible"]:
            con.print(Text(f"  no length up to the search limit reaches "
                           f"{_pct(r['target_false_fail'])} / {_pct(r['target_power'])}"))
        else:
            lo, hi = r["feasible_range"]
            con.print(Text(
                f"  margin {r['margin']:+.3f} (sd per seed {r['sd']:.3f}); to catch a fall to "
                f"{detect:g} of it: {r['seeds']} seeds ({r['matches']} matches), "
                f"min_mean_goal_diff: {r['min_mean_goal_diff']:.2f} (any in "
                f"[{lo:+.3f}, {hi:+.3f}])\n"
                f"  false failures {_pct(r['false_fail'])}, power {_pct(r['power'])}; "
                f"normal approximation: {r['normal_seeds']} seeds"))
        if e.get("current_bounds"):
            t = Table(title=Text(f"current bounds at {e['pilot_seeds']} seeds"),
                      title_justify="left")
            for h in ("bound", "limit", "false failures", f"power (fall to {detect:g})"):
                t.add_column(h)
            for b in e["current_bounds"]:
                t.add_row(b["bound"], "" if b["limit"] is None else f"{b['limit']:g}",
                          _pct(b["false_fail"]), _pct(b["power"]))
            con.print(t)
