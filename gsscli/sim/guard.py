"""Guarding calls into strategy code: what a crash says, and what an action must be.

Whatever strategy code raises — SystemExit included — becomes one
:class:`~gsscli.errors.StrategyCrash` line naming the strategy, its team and when
(:func:`crash`); an action is checked before the simulator uses it
(:func:`bad_action`): exit 3 on the command line.
"""

from __future__ import annotations

import math
import numbers
import sys
import traceback
from contextlib import redirect_stdout
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.errors import StopFromOutside, StrategyCrash, StrategyError
from gsscli.sim.config import MatchConfig
from gsscli.strategies.base import NO_KICK, Action, Strategy

__all__ = ["bad_action", "build_strategies", "crash"]

def _what_it_did(exc: BaseException) -> str:
    """Describe ``exc``: ``called sys.exit(0)``, ``raised ValueError: boom (plugin.py:12)``."""
    if isinstance(exc, SystemExit):
        return "called sys.exit()" if exc.code is None else f"called sys.exit({exc.code!r})"
    text = str(exc).strip().splitlines()
    what = f"raised {type(exc).__name__}" + (f": {text[0][:200]}" if text else "")
    frames = traceback.extract_tb(exc.__traceback__)
    if frames:
        where = frames[-1]
        what += f" ({Path(where.filename).name}:{where.lineno})"
    return what


def crash(cfg: MatchConfig, team: int, when: str, exc: BaseException | str) -> StrategyCrash:
    """Strategy code of ``team`` raised ``exc`` (or tried to exit): one line saying so."""
    t = cfg.teams[team]
    what = exc if isinstance(exc, str) else _what_it_did(exc)
    return StrategyCrash(f"strategy '{t.strategy.name}' (team {t.name}) {what} {when}")


def _real(v: Any) -> bool:
    """Tell whether ``v`` is a finite real number (bool is not one)."""
    if type(v) is float:  # the common case, without the ABC check below
        return math.isfinite(v)
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(float(v))


def bad_action(action: Any, kick_names: list[str]) -> str | None:
    """Return what is wrong with a strategy's return value as an :class:`Action`, or None.

    The kick must be one of the team's table or ``""`` (hold, no kick; displacement
    and rotation are then ignored); otherwise displacement must be two finite
    numbers, rotation a finite number; target None or two finite numbers.
    """
    if not isinstance(action, Action):
        return f"returned {type(action).__name__}, not an Action,"
    kick = action.kick
    if not isinstance(kick, str):
        return f"returned an Action whose kick is {kick!r} ({type(kick).__name__}, not a name),"
    if kick != NO_KICK:
        if kick not in kick_names:
            return (f"returned an Action whose kick {kick!r} is not in the team's kick table "
                    f"({', '.join(kick_names)}; \"\" holds the ball),")
        d = action.displacement
        if not (isinstance(d, tuple | list | np.ndarray) and len(d) == 2
                and all(_real(v) for v in d)):
            return f"returned an Action whose displacement is {d!r}, not two finite numbers (m),"
        if not _real(action.rotation):
            return (f"returned an Action whose rotation is {action.rotation!r}, not a finite "
                    "number (rad),")
    t = action.target
    if t is not None and not (isinstance(t, tuple | list | np.ndarray) and len(t) == 2
                              and all(_real(v) for v in t)):
        return f"returned an Action whose target is {t!r}, not None or two finite numbers (m),"
    if action.info is not None and not isinstance(action.info, dict):
        return f"returned an Action whose info is {type(action.info).__name__}, not a dict,"
    return None


def build_strategies(cfg: MatchConfig) -> list[Strategy]:
    """Create both teams' strategies; whatever their code raises is a StrategyCrash."""
    from gsscli.strategies import TeamContext

    strategies: list[Strategy] = []
    for k, team in enumerate(cfg.teams):
        ctx = TeamContext(field=cfg.field, referee=cfg.referee, robot=team.robot,
                          params=cfg.model, kicks=team.kicks,
                          kicks_opp=cfg.teams[1 - k].kicks)
        try:  # strategy code: whatever it raises, even SystemExit, is a StrategyCrash
            cls = team.strategy.strategy_class()
            with redirect_stdout(sys.stderr):  # a plug-in's print never reaches stdout
                strategies.append(cls(ctx, team.strategy.build_params()))
        except (StopFromOutside, StrategyError):
            raise
        except BaseException as exc:
            raise crash(cfg, k, "while being created", exc) from exc
    return strategies
