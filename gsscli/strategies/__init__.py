"""Strategies by name. Built-ins register here; plug-ins come by ``module:attr``."""

from __future__ import annotations

from gsscli.strategies.base import Action, Strategy, StrategyParams, TeamContext, WorldView
from gsscli.strategies.greedy import GreedyStrategy
from gsscli.strategies.gss import GSSStrategy

BUILTIN: dict[str, type[Strategy]] = {
    GSSStrategy.name: GSSStrategy,
    GreedyStrategy.name: GreedyStrategy,
}


def get_strategy(name: str) -> type[Strategy]:
    """The strategy class registered under ``name`` (KeyError lists the known ones)."""
    try:
        return BUILTIN[name]
    except KeyError:
        known = ", ".join(sorted(BUILTIN))
        raise KeyError(f"unknown strategy '{name}' (known: {known})") from None


__all__ = [
    "BUILTIN",
    "Action",
    "GSSStrategy",
    "GreedyStrategy",
    "Strategy",
    "StrategyParams",
    "TeamContext",
    "WorldView",
    "get_strategy",
]
