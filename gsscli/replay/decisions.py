"""A kick's decision data → what the replay viewer draws, for any strategy.

The log keeps each kick's decision record (``Action.info``) as the kicking team's
strategy wrote it, in that team's own frame. The strategy itself says how it is drawn:
its :meth:`~gsscli.strategies.base.Strategy.replay_view` turns a record into a
:class:`~gsscli.strategies.base.ReplayView` (layers of coloured cells or points, the
chosen point, facts, a table, notes). This module finds the strategy by the name the
log gives it (the registry: built-ins, installed plug-ins, ``module:Class``,
``file.py:Class``), asks it, and writes the answer in the world frame with compact
numbers::

    {"type": record's type, "ball": [m, m] or null,
     "layers": [{"kind": "polar", "centre": [m, m], "radii_mm": [...],
                 "headings_mrad": [...], "values": [thousandths or null, row-major
                 (radius, heading)], "label": str, "missing": str}
                | {"kind": "points", "x_mm": [...], "y_mm": [...],
                   "values": [thousandths or null]}],
     "chosen": [m, m] or null, "value": float or null,
     "legend": {"label": str, "range": [lo, hi] or null},
     "facts": [[label, text]], "table": {"columns", "rows", "highlight"} or null,
     "notes": [str]}

A strategy with no view (the default), or one that cannot be found, gives
``{"type": ...}`` (the viewer shows the kick's target); a record its strategy
cannot read gives ``{"type": ..., "unreadable": true}``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.errors import StrategyError
from gsscli.strategies.base import Strategy
from gsscli.strategies.plugins import get_strategy

__all__ = ["StrategyFinder", "world_decision"]

_UNREADABLE = (KeyError, IndexError, TypeError, ValueError)


class StrategyFinder:
    """Strategy classes by the name a log gives them, each looked up once.

    ``given`` maps names to classes the caller already has; a relative
    ``file.py:Class`` reference is tried against each of ``base_dirs`` (then the
    working directory). A name that cannot be resolved gives None.
    """

    def __init__(self, given: Mapping[str, type[Strategy]] | None = None,
                 base_dirs: Sequence[str | Path] = ()) -> None:
        self._found: dict[str, type[Strategy] | None] = dict(given or {})
        self._dirs: list[str | Path | None] = [*base_dirs, None]

    def __call__(self, name: str) -> type[Strategy] | None:
        """Return the strategy class called ``name`` (looked up once), or None."""
        if name not in self._found:
            self._found[name] = self._lookup(name)
        return self._found[name]

    def _lookup(self, name: str) -> type[Strategy] | None:
        for base in self._dirs:
            try:
                return get_strategy(name, base_dir=base)
            except StrategyError:
                continue
        return None


_DEFAULT_FINDER = StrategyFinder()


def world_decision(info: Mapping[str, Any], s: float,
                   kicks: Sequence[Mapping[str, Any]] | None = None,
                   strategy: str | type[Strategy] | None = None,
                   find: StrategyFinder | None = None) -> dict[str, Any]:
    """Return a strategy's decision record (its team's frame) as the viewer's world-frame view.

    Parameters
    ----------
    info : the record (``decision`` of a kick event).
    s : +1 when the team attacks +x (frames agree) and −1 when it attacks −x (the
        team's frame is the world turned by 180°: (x, y) ↦ (−x, −y), θ ↦ θ + π).
    kicks : the team's kick table as rows (``name``, ``mu_r``, ``mu_theta_deg``, …).
    strategy : the strategy that wrote it, a class or its name as the log gives it
        (default: the record's ``type``).
    find : resolves a name to its class (default: the strategy registry).
    """
    kind = str(info.get("type", "?"))
    if isinstance(strategy, type):
        cls: type[Strategy] | None = strategy
    else:
        cls = (find or _DEFAULT_FINDER)(strategy if strategy is not None else kind)
    if cls is None:
        return {"type": kind}
    try:
        view = cls.replay_view(info, kicks)
        if view is None:
            return {"type": kind}
        return {"type": kind, **_world_view(view, s)}
    except _UNREADABLE:
        # Decision data of another version: the replay still shows the kick's target.
        return {"type": kind, "unreadable": True}


def _world_view(view: Mapping[str, Any], s: float) -> dict[str, Any]:
    if not isinstance(view, Mapping):
        raise TypeError(f"replay_view returned {type(view).__name__}, not a mapping")
    legend = view.get("legend") or {}
    lo_hi = legend.get("range")
    table = view.get("table")
    return {
        "ball": _point(view.get("ball"), s),
        "layers": [_layer(layer, s) for layer in view.get("layers") or []],
        "chosen": _point(view.get("chosen"), s),
        "value": _number(view.get("value")),
        "legend": {"label": str(legend.get("label", "")),
                   "range": None if lo_hi is None else [float(lo_hi[0]), float(lo_hi[1])]},
        "facts": [[str(label), str(text)] for label, text in view.get("facts") or []],
        "table": None if table is None else {
            "columns": [str(c) for c in table.get("columns", [])],
            "rows": [[str(cell) for cell in row] for row in table.get("rows", [])],
            "highlight": None if table.get("highlight") is None else int(table["highlight"]),
        },
        "notes": [str(n) for n in view.get("notes") or []],
    }


def _layer(layer: Mapping[str, Any], s: float) -> dict[str, Any]:
    kind = layer["kind"]
    if kind == "polar":
        radii = _floats(layer["radii"])
        headings = _floats(layer["headings"]) + (0.0 if s > 0 else math.pi)
        return {"kind": "polar", "centre": _point(layer["centre"], s),
                "radii_mm": _ints(1000 * radii), "headings_mrad": _ints(1000 * headings),
                "values": _thousandths(layer["values"], len(radii) * len(headings)),
                "label": str(layer.get("label", "")), "missing": str(layer.get("missing", ""))}
    if kind == "points":
        x, y = _floats(layer["x"]), _floats(layer["y"])
        if len(x) != len(y):
            raise ValueError("points: x and y differ in length")
        return {"kind": "points", "x_mm": _ints(1000 * s * x), "y_mm": _ints(1000 * s * y),
                "values": _thousandths(layer["values"], len(x))}
    raise ValueError(f"unknown layer kind {kind!r}")


def _floats(values: Any) -> np.ndarray:
    a = np.asarray(values, dtype=np.float64)
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise ValueError("expected a list of finite numbers")
    return a


def _ints(a: np.ndarray) -> list[int]:
    out: list[int] = np.round(a).astype(np.int64).tolist()
    return out


def _thousandths(values: Any, n: int) -> list[int | None]:
    """Values in thousandths (ints); None (or a non-finite value) stays None."""
    a = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    if a.shape != (n,):
        raise ValueError(f"{a.size} values for {n} cells")
    ok = np.isfinite(a)
    ints = np.round(1000 * np.where(ok, a, 0.0)).astype(np.int64).tolist()
    return [v if good else None for v, good in zip(ints, ok.tolist(), strict=True)]


def _point(p: Any, s: float) -> list[float] | None:
    if p is None:
        return None
    x, y = (float(v) for v in p)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError("a point is not finite")
    return [round(s * x, 4), round(s * y, 4)]


def _number(v: Any) -> float | None:
    return None if v is None or not math.isfinite(float(v)) else float(v)
