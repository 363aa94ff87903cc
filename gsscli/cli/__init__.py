"""The ``gss`` command line: a thin typer layer over the library.

Each command module registers its commands on :data:`app`; a command parses its
arguments, calls one library function and renders the result. User errors
(:class:`gsscli.configs.reader.ConfigError`) become one or two lines on stderr and exit 2.
"""

from __future__ import annotations

from gsscli.cli.app import app, main

__all__ = ["app", "main"]
