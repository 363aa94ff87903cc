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

A team's strategy in a match or tournament config is one of these names, or a
plug-in as 'package.module:Class' or 'path/to/file.py:Class' (see the README):

    strategy: mc-priority
    strategy: {strategy: mc-priority, shoot_threshold: 0.6}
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
    as_json: Annotated[bool, typer.Option("--json", help="Print the list as JSON.")] = False,
) -> None:
    """List the available strategies (built-in and installed plug-ins) and their parameters."""
    from dataclasses import asdict

    from gsscli.strategies.registry import available_strategies

    infos = available_strategies()
    if as_json:
        typer.echo(json.dumps([asdict(i) for i in infos], default=str, allow_nan=False))
        return
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    table = Table(show_header=True, header_style="bold", show_lines=True)
    table.add_column("strategy", style="bold", no_wrap=True)
    table.add_column("description")
    table.add_column("parameters (default, bounds)")
    for info in infos:
        source = "" if info.source == "built-in" else f"\n[dim]{escape(info.source)}[/dim]"
        if info.error is not None:
            table.add_row(escape(info.name),
                          f"[red]cannot be used:[/red] {escape(info.error)}{source}", "")
            continue
        params = "\n".join(escape(_param_line(p)) for p in info.params) or "—"
        table.add_row(escape(info.name), escape(info.description) + source, params)
    Console().print(table)
