"""Tournaments: many seeded matches between strategies, and what they show.

:mod:`~gsscli.tournament.config` (the YAML file), :mod:`~gsscli.tournament.plan`
(matches and their seeds), :mod:`~gsscli.tournament.runner` (engines, durable
play, resume), :mod:`~gsscli.tournament.results` (``results.jsonl``),
:mod:`~gsscli.tournament.folder` (the output folder and its manifest),
:mod:`~gsscli.tournament.summary` (statistics) and
:mod:`~gsscli.tournament.expect` (CI bounds). Rendering is in :mod:`gsscli.report`.
"""

from __future__ import annotations

from gsscli.tournament.config import TournamentConfig, load_tournament_config
from gsscli.tournament.plan import TournamentPlan, make_plan
from gsscli.tournament.runner import RunOutcome, run_tournament

__all__ = [
    "RunOutcome",
    "TournamentConfig",
    "TournamentPlan",
    "load_tournament_config",
    "make_plan",
    "run_tournament",
]
