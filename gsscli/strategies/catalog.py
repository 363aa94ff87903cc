"""What `gss strategies` lists: each strategy with its description and parameters."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from gsscli.strategies.base import Strategy
from gsscli.strategies.plugins import BUILTIN, StrategyError, get_strategy, installed_entry_points


@dataclass(frozen=True)
class ParamInfo:
    """One parameter of a strategy, for listings: name, type, default, bounds, help."""

    name: str
    type: str
    required: bool
    default: Any
    bounds: str
    description: str


@dataclass(frozen=True)
class StrategyInfo:
    """A strategy that can be named in a config, for ``gss strategies``."""

    name: str
    description: str
    source: str
    params: tuple[ParamInfo, ...]
    error: str | None = None


def _type_name(annotation: Any) -> str:
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def describe_params(params: type[BaseModel]) -> tuple[ParamInfo, ...]:
    """Return the fields of a strategy's ``Params`` model as :class:`ParamInfo` rows."""
    ops: list[tuple[str, Callable[[Any], Any]]] = [
        ("ge", lambda v: f"≥ {v}"), ("gt", lambda v: f"> {v}"),
        ("le", lambda v: f"≤ {v}"), ("lt", lambda v: f"< {v}")]
    rows = []
    for name, f in params.model_fields.items():
        bounds = [fmt(getattr(m, op)) for m in f.metadata for op, fmt in ops
                  if getattr(m, op, None) is not None]
        default = None if f.is_required() else f.get_default(call_default_factory=True)
        rows.append(ParamInfo(name=f.alias or name, type=_type_name(f.annotation),
                              required=f.is_required(), default=default, bounds=", ".join(bounds),
                              description=f.description or ""))
    return tuple(rows)


def _summary(cls: type[Strategy]) -> str:
    text = cls.description or (inspect.getdoc(cls) or "").strip()
    return text.splitlines()[0] if text else ""


def available_strategies() -> list[StrategyInfo]:
    """List the built-ins, then the installed entry-point plug-ins.

    A plug-in that fails to load is listed with its error instead of its parameters.
    """
    out = [StrategyInfo(name, _summary(cls), "built-in", describe_params(cls.Params))
           for name, cls in BUILTIN.items()]
    for name, ep in sorted(installed_entry_points().items()):
        dist = getattr(ep.dist, "name", None) or "?"
        source = f"plug-in {ep.value} ({dist})"
        if name in BUILTIN:
            out.append(StrategyInfo(name, "", source, (), error="shadowed by the built-in "
                                    "of the same name"))
            continue
        try:
            cls = get_strategy(name)
        except StrategyError as err:
            out.append(StrategyInfo(name, "", source, (), error=str(err)))
            continue
        out.append(StrategyInfo(name, _summary(cls), source, describe_params(cls.Params)))
    return out
