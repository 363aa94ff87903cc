"""The ``gss`` command line: a thin typer layer over the library.

:mod:`gsscli.cli.commands` holds the table of commands (``"module:function"`` strings,
resolved when the app is built); a command parses its arguments, calls one library
function and renders the result. User errors (:class:`gsscli.errors.GssError`)
become one or two lines on stderr and the exit code :mod:`gsscli.errors` gives them.

Nothing is imported here: a plain ``gss decide FILE...`` runs without typer
(:mod:`gsscli.cli.fast`), every other command line builds the typer app. A
``gss tournament`` that will play on local workers starts their forkserver first,
before typer is imported; every command ends without the interpreter's teardown
(:func:`gsscli.cli.fast.exit_now`).
"""

from __future__ import annotations

import os
import sys
from typing import Any

__all__ = ["app", "build_app", "main"]


def single_threaded_blas() -> None:
    """Ask numpy's OpenBLAS for one thread, unless the user chose a number.

    Set before numpy is imported. On import, OpenBLAS starts a thread per further core
    that spins for ~0.1 s (``perf``: ``blas_thread_server``) though no command of
    ``gss`` calls a threaded BLAS routine; a tournament's parent and forkserver each
    burnt that much of the other core, which its workers needed
    (docs/performance.md, "Tenth round").
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main() -> None:
    """Console-script entry point (``gss``, ``python -m gsscli``)."""
    single_threaded_blas()
    from gsscli.cli.fast import exit_now, forkserver_first, run

    forkserver_first(sys.argv[1:])
    code = run(sys.argv[1:])
    if code is not None:
        exit_now(code)
    from gsscli.cli.commands import main as typer_main

    try:
        typer_main()
    except SystemExit as done:  # typer's standalone mode ends every command so
        if done.code is None or type(done.code) is int:
            exit_now(done.code or 0)
        raise


def __getattr__(name: str) -> Any:
    # `from gsscli.cli import app` gives the built application (every command).
    if name in ("app", "build_app"):
        from gsscli.cli.commands import build_app

        return build_app() if name == "app" else build_app
    raise AttributeError(name)
