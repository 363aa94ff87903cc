"""Check a strategy class before a match does: :func:`check_strategy`, for plug-in authors.

Like Gymnasium's ``check_env``: it checks the class (what :func:`get_strategy` checks
when a config names it), builds an instance for a default :class:`TeamContext`, asks
it to decide on a handful of sample views (:class:`WorldView`) — a kick-off, the
attacking corner, the own penalty area near the holding limit, the goalkeeper holding
the ball, the ball on the side line, teams with robots sent off, only the opposing
goalkeeper left — and
checks every returned :class:`Action`. It stops at the first problem and raises
:class:`~gsscli.errors.StrategyError` saying what is wrong and on which view; it
returns the class when everything passed.

>>> from gsscli.strategies import GreedyStrategy, check_strategy
>>> check_strategy(GreedyStrategy) is GreedyStrategy
True

On the command line: ``gss strategies --check path/to/file.py:Class``.
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from gsscli.errors import StrategyError
from gsscli.model.team import TeamContext
from gsscli.strategies.base import Action, Strategy, StrategyParams, WorldView
from gsscli.strategies.plugins import check_strategy_class, describe_exception

__all__ = ["SampleView", "check_strategy", "sample_views"]


@dataclass(frozen=True)
class SampleView:
    """One situation :func:`check_strategy` asks a strategy to decide on."""

    name: str
    view: WorldView


def _robot(x: float, y: float, heading_deg: float) -> list[float]:
    return [x, y, math.radians(heading_deg)]


def _holding(ball: tuple[float, float], heading_deg: float, gap: float) -> list[float]:
    """Return a robot holding ``ball``: behind it by ``gap`` along ``heading_deg``."""
    h = math.radians(heading_deg)
    return [ball[0] - gap * math.cos(h), ball[1] - gap * math.sin(h), h]


def _view(ball: tuple[float, float], own: list[list[float]], opponents: list[list[float]],
          holder: int, held_s: float = 0.0, time_s: float = 0.0,
          own_active: list[bool] | None = None,
          opponents_active: list[bool] | None = None) -> WorldView:
    return WorldView(ball=np.array(ball, dtype=np.float64),
                     own=np.array(own, dtype=np.float64).reshape(-1, 3),
                     opponents=np.array(opponents, dtype=np.float64).reshape(-1, 3),
                     holder=holder, held_s=held_s, time_s=time_s,
                     own_active=None if own_active is None else np.array(own_active),
                     opponents_active=None if opponents_active is None
                     else np.array(opponents_active))


def sample_views(team: TeamContext) -> list[SampleView]:
    """Return the views :func:`check_strategy` uses, on ``team``'s field (own frame, +x attacks).

    The goalkeeper is ``own[0]`` (and ``opponents[0]``) in every view; the holder stands
    one robot radius plus the ball's behind the ball, facing it.
    """
    hl, hw = team.field.half_length, team.field.half_width
    gap = team.robot.radius_m + team.field.ball_radius_m
    hold = team.referee.hold_limit_s
    keeper = _robot(-hl + 0.1, 0.0, 0.0)
    their_keeper = _robot(hl - 0.1, 0.0, 180.0)
    views: list[SampleView] = []

    b = (0.0, 0.0)
    views.append(SampleView("kick-off: the ball on the centre spot", _view(
        b, [keeper, _robot(-1.2, 0.6, 0), _robot(-1.2, -0.6, 0), _holding(b, 0.0, gap)],
        [their_keeper, _robot(1.0, 0.5, 180), _robot(1.0, -0.5, 180), _robot(0.6, 0.0, 180)],
        holder=3)))

    b = (hl - 0.25, hw - 0.25)
    views.append(SampleView("attacking corner, facing the goal line", _view(
        b, [keeper, _robot(0.5, 0.0, 0), _holding(b, 30.0, gap), _robot(1.5, -0.8, 45)],
        [their_keeper, _robot(hl - 0.6, 0.4, 180), _robot(hl - 1.0, hw - 0.6, 200),
         _robot(0.0, 0.0, 180)], holder=2, held_s=1.0, time_s=300.0)))

    b = (-hl + 0.7, -0.3)
    views.append(SampleView("own penalty area, almost at the holding limit", _view(
        b, [keeper, _holding(b, 180.0, gap), _robot(-1.0, 0.8, 0), _robot(0.2, -0.5, 0)],
        [their_keeper, _robot(b[0] + 0.3, b[1] + 0.2, 200), _robot(-1.2, 0.0, 180),
         _robot(-0.5, -1.0, 150)], holder=1, held_s=0.95 * hold, time_s=599.0)))

    b = (-hl + 0.3, 0.1)
    views.append(SampleView("the goalkeeper holds the ball", _view(
        b, [_holding(b, 0.0, gap), _robot(-1.0, 0.8, 0), _robot(-1.0, -0.8, 0),
            _robot(0.3, 0.0, 0)],
        [their_keeper, _robot(-1.2, 0.3, 180), _robot(-0.8, -0.6, 180),
         _robot(0.5, 0.0, 180)], holder=0)))

    b = (0.4, -hw + 0.05)
    views.append(SampleView("the ball on the side line, the holder facing out", _view(
        b, [keeper, _robot(-0.5, 0.0, 0), _holding(b, -90.0, gap), _robot(1.2, 0.3, 0)],
        [their_keeper, _robot(0.6, -hw + 0.4, 120), _robot(-0.4, -0.6, 180),
         _robot(1.0, 0.8, 180)], holder=2, held_s=2.0)))

    # Sent-off robots keep their rows (as in a match), marked inactive, off the carpet.
    def bench(k: int) -> list[float]:
        return _robot(-0.4 - 0.35 * k, -(hw + 0.5), 0.0)

    b = (0.8, 0.4)
    views.append(SampleView("robots sent off: 2 own robots against 3", _view(
        b, [keeper, _holding(b, 10.0, gap), bench(2), bench(3)],
        [their_keeper, _robot(1.5, 0.2, 180), bench(2), _robot(0.0, -0.9, 180)], holder=1,
        time_s=700.0, own_active=[True, True, False, False],
        opponents_active=[True, True, False, True])))

    b = (1.5, -0.5)
    views.append(SampleView("only the opposing goalkeeper left, the holder in the last row",
                            _view(b, [keeper, bench(1), _robot(-0.5, 0.5, 0),
                                      _holding(b, 0.0, gap)],
                                  [their_keeper, bench(1), bench(2), bench(3)], holder=3,
                                  held_s=0.5, own_active=[True, False, True, True],
                                  opponents_active=[True, False, False, False])))
    return views


# ------------------------------------------------------------------ the checks

def _is_real(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _real_pair(v: Any) -> bool:
    try:
        return len(v) == 2 and all(_is_real(x) and math.isfinite(x) for x in v)
    except TypeError:
        return False


def action_problem(action: Any, team: TeamContext) -> str | None:
    """Say what is wrong with ``action`` as ``team``'s decision (None if nothing).

    A valid :class:`Action` has a finite (Δx, Δy) of two real numbers, a finite real
    Δθ, a ``kick`` that names a kick of the team's table (or ``None``/``""``: hold the
    ball, no feasible kick), a ``target`` of two finite numbers or None, and ``info``
    None or a mapping.
    """
    if not isinstance(action, Action):
        return (f"decide() returned {type(action).__name__}, not a "
                "gsscli.strategies.Action")
    if not _real_pair(action.displacement):
        return (f"Action.displacement must be two finite numbers (Δx, Δy) in metres, got "
                f"{action.displacement!r}")
    if not (_is_real(action.rotation) and math.isfinite(action.rotation)):
        return f"Action.rotation must be a finite number (radians), got {action.rotation!r}"
    names = team.kicks.names()
    if action.kick not in (None, "") and (not isinstance(action.kick, str)
                                          or action.kick not in names):
        return (f"Action.kick {action.kick!r} is not a kick of the team's table "
                f"({', '.join(names)}; or None to hold the ball)")
    if action.target is not None and not _real_pair(action.target):
        return f"Action.target must be None or two finite numbers (m), got {action.target!r}"
    if action.info is not None and not isinstance(action.info, Mapping):
        return f"Action.info must be None or a dict, got {type(action.info).__name__}"
    return None


def _info_problem(info: Any) -> str | None:
    """Check the decision record is standard JSON: it goes into match logs as JSON."""
    if info is None:
        return None
    try:
        json.dumps(info, allow_nan=False)
    except (TypeError, ValueError) as exc:
        return (f"Action.info (with record=True) must be plain JSON data — dicts, lists, "
                f"str, finite numbers, bools, None — for the match log: {exc}")
    return None


def _snapshot(view: WorldView) -> tuple[Any, ...]:
    return (view.ball.copy(), view.own.copy(), view.opponents.copy(), view.holder,
            view.held_s, view.time_s)


def _same(a: tuple[Any, ...], b: tuple[Any, ...]) -> bool:
    return all(np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y
               for x, y in zip(a, b, strict=True))


def _key(action: Action) -> str:
    """Return an action's content, for comparing two runs (info included, NaN-safe: no JSON)."""
    return repr((tuple(action.displacement), action.rotation, action.kick, action.target,
                 action.info))


def _params(cls: type[Strategy], params: StrategyParams | Mapping[str, Any] | None,
            ref: str) -> StrategyParams:
    if isinstance(params, BaseModel):
        return params
    try:
        return cls.Params.model_validate(dict(params or {}))
    except ValidationError as exc:
        missing = [".".join(map(str, e["loc"])) for e in exc.errors() if e["type"] == "missing"]
        if params is None and missing:
            raise StrategyError(
                f"strategy '{ref}': {cls.__name__}.Params has no default for "
                f"{', '.join(missing)}; give every parameter a default, or pass "
                "params={...} to check_strategy") from None
        first = exc.errors()[0]
        where = ".".join(map(str, first["loc"])) or "Params"
        raise StrategyError(f"strategy '{ref}': {cls.__name__}.Params: {where}: "
                            f"{first['msg']}") from None


def _call(ref: str, what: str, fn: Callable[[], Any]) -> Any:
    try:
        return fn()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # a plug-in's exception, or its sys.exit()
        raise StrategyError(f"strategy '{ref}': {what} raised "
                            f"{describe_exception(exc)}") from exc


def check_strategy(cls: Any, *, team: TeamContext | None = None,
                   params: StrategyParams | Mapping[str, Any] | None = None, seed: int = 0,
                   ref: str | None = None) -> type[Strategy]:
    """Check that ``cls`` is a strategy a match can use, as Gymnasium's ``check_env`` does.

    Parameters
    ----------
    cls : the strategy class (a subclass of :class:`gsscli.strategies.Strategy`).
    team : the team it plays for (default: ``TeamContext()``, the shipped field, robot,
        rules and AIBO ERS-7 kick table).
    params : its parameters, a ``Params`` instance or a mapping (default: ``Params()``,
        so every parameter needs a default).
    seed : seed of the Generators passed to ``decide``.
    ref : how to name the strategy in messages (default: the class's name).

    Returns
    -------
    type[Strategy]
        ``cls``, when every check passed.

    Raises
    ------
    StrategyError
        At the first problem, saying what is wrong (and on which sample view): ``cls``
        is not a usable class (not a ``Strategy`` subclass, ``decide`` not implemented or
        with another signature, ``Params`` not a pydantic model), its parameters do not
        validate, constructing it or ``decide`` raises (or calls ``sys.exit``), ``decide``
        returns something other than a valid :class:`Action` (:func:`action_problem`)
        or, with ``record=True``, an ``info`` that is not plain JSON, changes the view it
        was given, or gives different actions for the same views and the same seeded
        ``numpy.random.Generator`` (randomness must come only from ``rng``).
    """
    name: str = ref or str(getattr(cls, "__name__", repr(cls)))
    cls = check_strategy_class(cls, name)
    team = team if team is not None else TeamContext()
    p = _params(cls, params, name)
    views = sample_views(team)
    # Two fresh instances, the same views and seeds: the same actions.
    first, second = (_play(cls, team, p, views, seed, name) for _ in range(2))
    for (view_name, record, a), (_, _, b) in zip(first, second, strict=True):
        if a != b:
            raise StrategyError(
                f"strategy '{name}': decide() is not deterministic: the same view "
                f"('{view_name}'{', record=True' if record else ''}) and the same seeded "
                f"Generator gave {a} and then {b}; draw random numbers only from the `rng` "
                "argument (not `random` or `np.random`), and keep no state that depends on "
                "anything else")
    return cls


def _play(cls: type[Strategy], team: TeamContext, params: StrategyParams,
          views: list[SampleView], seed: int, name: str) -> list[tuple[str, bool, str]]:
    """One fresh instance decides on every view (without and with ``record``).

    Each action is checked, and so is the view after it; returns the actions, each as
    its :func:`_key`.
    """
    strategy = _call(name, f"{cls.__name__}(team, params)", partial(cls, team, params))
    actions = []
    for k, sample in enumerate(views):
        for record in (False, True):
            before = _snapshot(sample.view)
            rng = np.random.default_rng([seed, k])
            action = _call(name, f"decide() on the view '{sample.name}'",
                           partial(strategy.decide, sample.view, rng, record=record))
            problem = action_problem(action, team) or (
                _info_problem(action.info) if record else None)
            if problem is not None:
                raise StrategyError(f"strategy '{name}': on the view '{sample.name}'"
                                    f"{' (record=True)' if record else ''}: {problem}")
            if not _same(before, _snapshot(sample.view)):
                raise StrategyError(f"strategy '{name}': decide() changed the view it "
                                    f"was given ('{sample.name}'); treat the view as "
                                    "read-only (copy an array before changing it)")
            actions.append((sample.name, record, _key(action)))
    return actions
