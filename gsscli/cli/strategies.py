"""``gss strategies``: the strategies a config can name, with their parameters."""

from __future__ import annotations

import json
from typing import Annotated, Any

import typer

from gsscli.cli.edge import command, guarded

_EXAMPLE = """
Examples:

    gss strategies

    gss strategies --json

    gss strategies examples/plugin_helpers.py:LeadingPass   # a plug-in's parameters

    gss strategies --check my_strategy.py:MyStrategy

A team's strategy in a match or tournament config is one of these names, or a
plug-in as 'package.module:Class' or 'path/to/file.py:Class' (see the README):

    strategy: mc-priority
    strategy: {strategy: mc-priority, shoot_threshold: 0.6}

--check imports the plug-in (so runs its code), builds it with its default
parameters and asks it to decide on a handful of sample situations: it names the
first problem (exit 2) or prints OK.
"""


def _param_line(p: Any) -> str:
    default = "required" if p.required else (
        json.dumps(p.default, allow_nan=False)
        if isinstance(p.default, bool | str) or p.default is None
        else str(p.default))
    return (f"{p.name}: {p.type} = {default}" + (f" ({p.bounds})" if p.bounds else "")
            + (f" — {p.description}" if p.description else ""))


@command("strategies", epilog=_EXAMPLE)
@guarded
def strategies(
    refs: Annotated[list[str] | None, typer.Argument(
        metavar="[STRATEGY]...", help="Show only these: names, 'file.py:Class' or "
        "'module:Class' plug-ins (imported, so their code runs).", show_default=False)
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the list as JSON.")] = False,
    check: Annotated[list[str] | None, typer.Option(
        "--check", metavar="STRATEGY",
        help="Instead of listing, check a strategy ('file.py:Class', 'module:Class' or a "
             "name) on sample situations, as gsscli.strategies.check_strategy does; "
             "repeatable.")] = None,
) -> None:
    """List the available strategies (built-in and installed plug-ins) and their parameters."""
    from dataclasses import asdict

    from gsscli.strategies.registry import available_strategies

    if check:
        _check(check)
        return

    infos = _named(refs) if refs else available_strategies()
    if as_json:
        typer.echo(json.dumps([asdict(i) for i in infos], default=str, allow_nan=False))
        return
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    # Names, descriptions and errors come from plug-ins: literal Text, never markup.
    table = Table(show_header=True, header_style="bold", show_lines=True)
    table.add_column("strategy", style="bold", no_wrap=True)
    table.add_column("description")
    table.add_column("parameters (default, bounds)")
    for info in infos:
        source = Text() if info.source == "built-in" else Text.assemble("\n", (info.source, "dim"))
        if info.error is not None:
            table.add_row(Text(info.name),
                          Text.assemble(("cannot be used:", "red"), " ", info.error, source), "")
            continue
        params = "\n".join(_param_line(p) for p in info.params) or "—"
        table.add_row(Text(info.name), Text.assemble(info.description, source), Text(params))
    Console().print(table)


def _named(refs: list[str]) -> list[Any]:
    """Return the listing of the strategies ``refs`` names (StrategyError: `guarded` prints it)."""
    from gsscli.strategies import get_strategy
    from gsscli.strategies.catalog import StrategyInfo, _summary, describe_params
    from gsscli.strategies.plugins import BUILTIN

    out = []
    for ref in refs:
        cls = get_strategy(ref)
        source = "built-in" if ref in BUILTIN else f"plug-in {ref}"
        out.append(StrategyInfo(ref, _summary(cls), source, describe_params(cls.Params)))
    return out


def _check(refs: list[str]) -> None:
    """``--check``: each strategy through check_strategy; the first problem is exit 2."""
    from gsscli.strategies import check_strategy, get_strategy
    from gsscli.strategies.base import TeamContext
    from gsscli.strategies.check import sample_views

    n = len(sample_views(TeamContext()))
    for ref in refs:
        check_strategy(get_strategy(ref), ref=ref)  # StrategyError: `guarded` prints it
        typer.echo(f"OK  {ref}: a valid strategy class; valid, deterministic actions on "
                   f"{n} sample views, which it left unchanged")
