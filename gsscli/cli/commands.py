"""Imports every command module so that each registers its commands on the app."""

from __future__ import annotations

import importlib
import importlib.util

# Command modules, in the order `gss --help` lists them.
_MODULES = ["core", "match", "tournament", "replay", "strategies", "bench"]

for _name in _MODULES:
    # Skip a module that is not there (yet); a module that is there but fails to
    # import is a bug and must raise.
    if importlib.util.find_spec(f"gsscli.cli.{_name}") is not None:
        importlib.import_module(f"gsscli.cli.{_name}")
