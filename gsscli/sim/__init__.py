"""The built-in 4 vs 4 kinematic simulator with a referee (``spec/rules.md``).

Both teams run the same base behaviour; only the strategy — what the robot holding
the ball does with it — differs, as in the paper's experiment (UChile HL-SIM).

Modules: :mod:`~gsscli.sim.config` (MatchConfig), :mod:`~gsscli.sim.state` (the
world), :mod:`~gsscli.sim.dynamics` (kinematics, ball, contacts),
:mod:`~gsscli.sim.behaviour` (roles, goalkeeper, the holder's plan),
:mod:`~gsscli.sim.referee` (rules), :mod:`~gsscli.sim.match` (the loop,
:func:`play_match`), :mod:`~gsscli.sim.log` (the JSON Lines event log and its
schema), :mod:`~gsscli.sim.result`, :mod:`~gsscli.sim.invariants` (debug checks),
:mod:`~gsscli.sim.bench` (speed).

Which readings of the spec are this simulator's own, what it measured and the
model's pathology in play: ``docs/simulator.md``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from gsscli.sim.config import MatchConfig, StrategySpec, TeamConfig, load_match_config
from gsscli.sim.result import MatchResult

if TYPE_CHECKING:
    from gsscli.sim.match import play_match

__all__ = [
    "MatchConfig",
    "MatchResult",
    "StrategySpec",
    "TeamConfig",
    "load_match_config",
    "play_match",
]


def __getattr__(name: str) -> Any:
    # The match loop (and the compiled step it loads, or with GSSCLI_NATIVE=jit Numba:
    # ~0.3 s) on first use: a tournament's parent reads match configs but never plays.
    if name != "play_match":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = importlib.import_module("gsscli.sim.match").play_match
    globals()[name] = value  # looked up once
    return value
