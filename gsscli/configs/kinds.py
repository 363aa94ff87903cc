"""The kinds of config file `gss validate` knows, and how to tell them apart.

A kind is a name, the set of top-level keys its schema allows, and a function that
fully loads and checks a file of that kind (raising ConfigError). Later modules
(match, tournament) register their kinds with :func:`register_kind`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from gsscli.configs.models import FieldConfig, KickTable, ModelParams, RefereeConfig, RobotConfig
from gsscli.configs.reader import load_yaml
from gsscli.configs.validation import load_model
from gsscli.errors import ConfigError


@dataclass(frozen=True)
class Kind:
    name: str
    keys: frozenset[str]
    required: frozenset[str]
    check: Callable[[Path], Any]
    description: str


KINDS: dict[str, Kind] = {}


def register_kind(name: str, model: type[BaseModel], check: Callable[[Path], Any] | None = None,
                  description: str = "") -> None:
    """Register a kind whose top-level schema is ``model``."""
    keys = frozenset(f.alias or n for n, f in model.model_fields.items())
    required = frozenset(f.alias or n for n, f in model.model_fields.items() if f.is_required())
    KINDS[name] = Kind(
        name, keys, required,
        check if check is not None else (lambda p: load_model(model, p)),
        description or (model.__doc__ or "").strip().splitlines()[0],
    )


def _check_situation(p: Path) -> Any:
    from gsscli.configs.situation import load_situation

    return load_situation(p)


def _check_strategy(p: Path) -> Any:
    from gsscli.strategies.registry import load_strategy_file

    return load_strategy_file(p)


def _builtin() -> None:
    from gsscli.configs.situation import SituationFile

    register_kind("field", FieldConfig)
    register_kind("referee", RefereeConfig)
    register_kind("robot", RobotConfig)
    register_kind("model", ModelParams)
    register_kind("kicks", KickTable, description="A kick table")
    register_kind("situation", SituationFile, _check_situation, "A game situation")
    from gsscli.sim.config import MatchConfig, load_match_config

    register_kind("match", MatchConfig, load_match_config, "A match between two teams")
    import gsscli.tournament.config  # noqa: F401  (registers the "tournament" kind)
    from gsscli.strategies.registry import StrategyBlock

    register_kind("strategy", StrategyBlock, _check_strategy,
                  "A strategy block (strategy name and its parameters)")


_builtin()


def detect_kind(path: Path, data: Any) -> Kind:
    """The kind whose schema shares the most top-level keys with ``data``.

    Required keys weigh double, so that a situation (``ball``) or a kick table
    (``kicks``) is recognised even with a misspelt key beside it.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level, "
                          f"got {type(data).__name__}", path=str(path))
    keys = set(data)

    def weight(k: Kind) -> int:
        return len(keys & k.keys) + len(keys & k.required)

    best = max(KINDS.values(), key=weight)
    if weight(best) == 0:
        names = ", ".join(KINDS)
        raise ConfigError(f"{path}: cannot tell which kind of config this is (none of its keys "
                          f"belongs to a known kind: {names}); pass --kind", path=str(path))
    return best


def validate_file(path: str | Path, kind: str | None = None) -> Kind:
    """Fully check one file; returns its kind, raises ConfigError on any problem."""
    p = Path(path)
    if kind is not None:
        if kind not in KINDS:
            raise ConfigError(f"unknown kind '{kind}' (known: {', '.join(KINDS)})")
        k = KINDS[kind]
    else:
        data, _ = load_yaml(p)
        k = detect_kind(p, data)
    k.check(p)
    return k
