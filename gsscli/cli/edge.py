"""The CLI's error edge: user errors become ``error:`` lines and an exit code.

Exit codes come from :mod:`gsscli.errors` (one table for the whole tool). Command
modules mark their functions with :func:`command`; :mod:`gsscli.cli.commands` registers
them from its table.
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import typer

from gsscli.errors import EXIT_BAD_INPUT

F = TypeVar("F", bound=Callable[..., Any])


def command(name: str | None = None, **options: Any) -> Callable[[F], F]:
    """Attach typer ``command()`` options to a function; registration is the app's table."""

    def mark(fn: F) -> F:
        fn.__gss_command__ = (name, options)  # type: ignore[attr-defined]
        return fn

    return mark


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
        from gsscli.errors import ConfigError

        try:
            return fn(*args, **kwargs)
        except ConfigError as err:
            lines = err.lines or [str(err)]
            hint = _kind_hint(err, fn.__name__)
            if hint:
                typer.echo(hint, err=True)
            raise fail(lines) from None
        except BrokenPipeError:  # `gss ... | head`
            sys.stderr.close()
            raise typer.Exit(0) from None

    return wrapper  # type: ignore[return-value]


# Which kind of file each command reads, and which command reads each kind.
_COMMAND_KIND = {"score": "situation", "decide": "situation", "match": "match",
                 "tournament": "tournament", "show": "kicks"}
_KIND_COMMAND = {"situation": "gss score / gss decide", "match": "gss match",
                 "tournament": "gss tournament", "kicks": "gss kicks show"}


def _kind_hint(err: Exception, command: str) -> str | None:
    """When a file fails because it is another kind of config altogether, say so."""
    from pathlib import Path

    from gsscli.configs.reader import load_yaml
    from gsscli.errors import ConfigError

    path = getattr(err, "path", None)
    expected = _COMMAND_KIND.get(command)
    text = str(err)
    if path is None or expected is None or not ("unknown key" in text or "required" in text):
        return None
    try:
        from gsscli.configs.kinds import detect_kind

        data, _ = load_yaml(Path(path))
        kind = detect_kind(Path(path), data)
    except (ConfigError, OSError):
        return None
    if kind.name == expected:
        return None
    where = _KIND_COMMAND.get(kind.name, "gss validate")
    name = {"kicks": "kick table"}
    return (f"hint: {path} looks like a {name.get(kind.name, kind.name + ' config')}, not a "
            f"{name.get(expected, expected + ' config')} ({where} reads it)")


