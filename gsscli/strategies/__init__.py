"""Strategies: what the robot holding the ball does with it.

One module a strategy (``gss``, ``mc_priority``, ``greedy``, ``random``) and a
registry (:mod:`gsscli.strategies.registry`) that finds them by name, loads plug-ins
(``module:Class``, ``file.py:Class`` or an entry point of ``gsscli.strategies``) and
validates a config's strategy block (:data:`StrategySpec`), and
:func:`check_strategy`, which a plug-in's author runs to test a strategy class on
sample views before a match does.
"""

from __future__ import annotations

from gsscli.strategies.base import Action, Strategy, StrategyParams, TeamContext, WorldView
from gsscli.strategies.check import check_strategy
from gsscli.strategies.greedy import GreedyStrategy
from gsscli.strategies.gss import GSSStrategy
from gsscli.strategies.mc_priority import MCPriorityParams, MCPriorityStrategy
from gsscli.strategies.random import RandomStrategy
from gsscli.strategies.registry import (
    BUILTIN,
    ENTRY_POINT_GROUP,
    StrategyBlock,
    StrategyError,
    StrategySpec,
    available_strategies,
    get_strategy,
    parse_strategy_spec,
)

__all__ = [
    "BUILTIN",
    "ENTRY_POINT_GROUP",
    "Action",
    "GSSStrategy",
    "GreedyStrategy",
    "MCPriorityParams",
    "MCPriorityStrategy",
    "RandomStrategy",
    "Strategy",
    "StrategyBlock",
    "StrategyError",
    "StrategyParams",
    "StrategySpec",
    "TeamContext",
    "WorldView",
    "available_strategies",
    "check_strategy",
    "get_strategy",
    "parse_strategy_spec",
]
