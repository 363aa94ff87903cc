"""The typer application, shared options and the error edge."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Annotated, Any, TypeVar

import typer

from gsscli import __version__

app = typer.Typer(
    name="gss",
    help=(
        "Probabilistic decision making for robot soccer: score game situations with the "
        "Game Situation Score, see which kick a robot should make and why, play simulated "
        "4 vs 4 matches and tournaments between strategies."
    ),
    no_args_is_help=True,
    add_completion=False,
    context_settings={"help_option_names": ["-h", "--help"]},
    pretty_exceptions_enable=False,
)

F = TypeVar("F", bound=Callable[..., Any])

EXIT_BAD_INPUT = 2


def fail(lines: list[str] | str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``error:`` lines on stderr and return the Exit to raise."""
    if isinstance(lines, str):
        lines = [lines]
    for ln in lines:
        typer.echo(f"error: {ln}", err=True)
    return typer.Exit(code)


def guarded(fn: F) -> F:
    """Turn user errors raised inside a command into clean messages and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from gsscli.loading import ConfigError

        try:
            return fn(*args, **kwargs)
        except ConfigError as err:
            raise fail(err.lines or [str(err)]) from None
        except BrokenPipeError:  # `gss ... | head`
            sys.stderr.close()
            raise typer.Exit(0) from None

    return wrapper  # type: ignore[return-value]


def _version(value: bool) -> None:
    if value:
        typer.echo(f"gsscli {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option("--version", "-V", help="Print the version and exit.", callback=_version,
                     is_eager=True),
    ] = False,
) -> None:
    """gss — the Game Situation Score toolkit."""


def main() -> None:
    """Console-script entry point."""
    # Importing the command modules registers their commands on `app`.
    from gsscli.cli import commands  # noqa: F401

    app()
