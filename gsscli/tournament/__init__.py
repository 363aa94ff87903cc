"""Tournaments: many seeded matches between strategies, and what they show.

:mod:`~gsscli.tournament.config` (the YAML file), :mod:`~gsscli.tournament.plan`
(matches and their seeds), :mod:`~gsscli.tournament.runner` (durable play, resume),
:mod:`~gsscli.tournament.engines` (where matches run: this process or a pool of
workers), :mod:`~gsscli.tournament.stops` (signals, match timeouts),
:mod:`~gsscli.tournament.results` (``results.jsonl``),
:mod:`~gsscli.tournament.folder` (the output folder and its manifest),
:mod:`~gsscli.tournament.summary` (statistics) and
:mod:`~gsscli.tournament.expect` (CI bounds).
Rendering is in :mod:`gsscli.tournament.analysis.report`.

The names below are loaded on first use, so that importing the config module (as
``gss validate`` does) does not import the runner and scipy with it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from gsscli.tournament.config import TournamentConfig, load_tournament_config
    from gsscli.tournament.plan import TournamentPlan, make_plan
    from gsscli.tournament.runner import RunOutcome, run_tournament

_WHERE = {
    "TournamentConfig": "config",
    "load_tournament_config": "config",
    "TournamentPlan": "plan",
    "make_plan": "plan",
    "RunOutcome": "runner",
    "run_tournament": "runner",
}

__all__ = [
    "RunOutcome",
    "TournamentConfig",
    "TournamentPlan",
    "load_tournament_config",
    "make_plan",
    "run_tournament",
]


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module 'gsscli.tournament' has no attribute {name!r}")
    return getattr(importlib.import_module(f"gsscli.tournament.{_WHERE[name]}"), name)
