"""The typer application and its table of commands."""

from __future__ import annotations

import functools
import importlib
import sys
from typing import Annotated, Any

import typer

from gsscli import __version__


def _version(value: bool) -> None:
    if value:
        typer.echo(f"gsscli {__version__}")
        raise typer.Exit(0)


def _root(
    version: Annotated[
        bool,
        typer.Option("--version", "-V", help="Print the version and exit.", callback=_version,
                     is_eager=True),
    ] = False,
) -> None:
    """Gss — the Game Situation Score toolkit."""


def _new_app() -> typer.Typer:
    """Return the root application: its help, ``--version`` and settings, no command yet."""
    app = typer.Typer(
        name="gss",
        help=(
            "Probabilistic decision making for robot soccer: score game situations with the "
            "Game Situation Score, see which kick a robot should make and why, play "
            "simulated 4 vs 4 matches and tournaments between strategies."
        ),
        no_args_is_help=True,
        add_completion=False,
        context_settings={"help_option_names": ["-h", "--help"]},
        pretty_exceptions_enable=False,
    )
    app.callback()(_root)
    return app


_app = _new_app()


# Every command, in the order `gss --help` lists them: name -> "module:function".
# Resolved when the app is built, as plug-in strategies are; importing a command
# module registers nothing.
COMMANDS: dict[str, str] = {
    "score": "gsscli.cli.core:score",
    "decide": "gsscli.cli.core:decide",
    "validate": "gsscli.cli.core:validate",
    "match": "gsscli.cli.match:match",
    "tournament": "gsscli.cli.tournament:tournament",
    "report": "gsscli.cli.tournament:report",
    "calibrate": "gsscli.cli.calibrate:calibrate",
    "fit-model": "gsscli.cli.calibrate:fit_model",
    "power": "gsscli.cli.power:power",
    "replay": "gsscli.cli.replay:replay",
    "strategies": "gsscli.cli.strategies:strategies",
    "schema": "gsscli.cli.schema:schema",
    "bench": "gsscli.cli.bench:bench",
}
# Command groups: name -> (help, {sub-command: "module:function"}).
GROUPS: dict[str, tuple[str, dict[str, str]]] = {
    "kicks": ("Kick tables: where a kick stops the ball (μ, σ in polar coordinates).",
              {"show": "gsscli.cli.kicks:show", "fit": "gsscli.cli.kicks:fit"}),
    "cache": ("The compiled code gsscli keeps on disk: list it, remove old versions' builds.",
              {"show": "gsscli.cli.cache:show", "clean": "gsscli.cli.cache:clean"}),
}


def resolve(ref: str) -> Any:
    """Return the object a ``"module:attr"`` string names."""
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


def _register(target: typer.Typer, name: str, ref: str) -> None:
    from gsscli.cli.edge import last_resort

    fn = resolve(ref)
    _, options = getattr(fn, "__gss_command__", (None, {}))
    target.command(name, **options)(last_resort(fn))


@functools.cache
def build_app(only: str | None = None) -> typer.Typer:
    """Build the ``gss`` application with every command of :data:`COMMANDS` and :data:`GROUPS`.

    ``only``: that command of :data:`COMMANDS` alone (no group), for a command line that
    runs it — ``gss NAME ...`` parses and behaves the same, without importing every other
    command's module.
    """
    if only is not None:
        one = _new_app()
        _register(one, only, COMMANDS[only])
        return one
    for name, ref in COMMANDS.items():
        _register(_app, name, ref)
    for group, (help_text, commands) in GROUPS.items():
        sub = typer.Typer(name=group, help=help_text, no_args_is_help=True)
        for name, ref in commands.items():
            _register(sub, name, ref)
        _app.add_typer(sub, name=group)
    return _app


def main() -> None:
    """Run the typer application for ``sys.argv``.

    ``gss NAME ...`` for a command NAME of :data:`COMMANDS` builds that command alone.
    """
    name = sys.argv[1] if len(sys.argv) > 1 else None
    build_app(name if name in COMMANDS else None)()
