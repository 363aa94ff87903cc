"""The ``gss`` command line: a thin typer layer over the library.

:mod:`gsscli.cli.commands` holds the table of commands (``"module:function"`` strings,
resolved when the app is built); a command parses its arguments, calls one library
function and renders the result. User errors (:class:`gsscli.errors.GssError`)
become one or two lines on stderr and the exit code :mod:`gsscli.errors` gives them.
"""

from __future__ import annotations

from typing import Any

from gsscli.cli.commands import build_app, main

__all__ = ["app", "build_app", "main"]


def __getattr__(name: str) -> Any:
    # `from gsscli.cli import app` gives the built application (every command).
    if name == "app":
        return build_app()
    raise AttributeError(name)
