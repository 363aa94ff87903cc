"""The Python API: load a situation, score it, decide it, get the map back as arrays.

>>> from gsscli.api import load_situation, score, decide
>>> sit = load_situation("configs/situations/open_goal.yaml")
>>> score(sit)["gss"]                                          # doctest: +SKIP
>>> dm = decide(sit); dm.action().kick, dm.score.shape         # doctest: +SKIP

The dictionaries returned by :func:`score` and :func:`decision_dict` are the JSON
output contract of ``spec/gss.md`` (plain floats, radians, field frame).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.configs.reader import NodeIndex
from gsscli.configs.situation import read_situation, situation_spec
from gsscli.errors import ConfigError
from gsscli.model.decision import BallControlAction, DecisionMap
from gsscli.model.decision import decide as _decide
from gsscli.model.possession import Possession
from gsscli.model.rules import GOAL_FOR
from gsscli.model.scoring import GSSBreakdown, gss
from gsscli.model.situation import Situation

__all__ = [
    "DecisionMap",
    "Situation",
    "breakdown",
    "decide",
    "decision_dict",
    "load_situation",
    "score",
    "situation_from_data",
]



def load_situation(path: str | Path) -> Situation:
    """Load, validate and resolve a situation file (ConfigError on any user error)."""
    return Situation.from_spec(read_situation(path))


def situation_from_data(data: Any, *, path: str | Path | None = None,
                        index: NodeIndex | None = None,
                        base_dir: Path | None = None) -> Situation:
    """Build a situation from plain data (a parsed situation file); ConfigError if invalid."""
    return Situation.from_spec(situation_spec(data, path=path, index=index, base_dir=base_dir))


_TERMS = (
    "p_catch", "t_catch", "t_catch_opp", "t_free", "t_free_opp", "t_align", "t_align_opp",
    "opening", "opening_opp", "own_after_own", "own_after_opp", "opp_after_opp",
    "opp_after_own",
)


def breakdown(sit: Situation) -> GSSBreakdown:
    """GSS terms for the situation's ball position (arrays of length 1)."""
    return gss(sit.team.model, sit.ball[None, :], sit.own, sit.opponents)


def score(sit: Situation) -> dict[str, Any]:
    """GSS of the situation and its breakdown, as the JSON contract's dict."""
    b = breakdown(sit)
    out: dict[str, Any] = {
        "gss": float(b.gss[0]),
        "p_own": float(b.p_own[0]),
        "p_opp": float(b.p_opp[0]),
        "in_goal": bool(b.in_goal[0] != 0),
    }
    if b.in_goal[0] == 0:
        for k in _TERMS:
            out[k] = float(getattr(b, k)[0])
        # Robot indices, kept apart so that every top-level number is a float.
        out["catchers"] = {"own": int(b.catcher[0]), "opp": int(b.catcher_opp[0])}
    return out


def decide(sit: Situation, rng: np.random.Generator | None = None) -> DecisionMap:
    """Build the decision map for the situation's holder (ConfigError if it names none)."""
    if sit.holder is None:
        raise ConfigError(
            f"{sit.path or sit.name}: holder: no robot holds the ball; add `holder: <index "
            "into own>` to decide", path=sit.path,
        )
    view = Possession(ball=sit.ball, own=sit.own, opponents=sit.opponents,
                      holder=sit.holder, held_s=sit.held_s)
    return _decide(sit.team, view, rng)


def _num(v: float) -> float | None:
    """JSON has no inf/NaN: non-finite numbers (an infinite dribble) become null."""
    return float(v) if math.isfinite(v) else None


def action_dict(a: BallControlAction) -> dict[str, Any]:
    return {
        "target": [a.target[0], a.target[1]],
        "kick": a.kick or None,
        "score": a.score,
        "filtered": _num(a.filtered),
        "ideal": a.ideal,
        "dribble_time": _num(a.dribble_time),
        "displacement": [a.displacement[0], a.displacement[1]],
        "rotation": a.rotation,
        "out_of_field": a.out_of_field,
        "replaced": [a.replaced[0], a.replaced[1]],
        "goal": a.goal,
        "own_goal": a.own_goal,
        "feasible": a.feasible,
        "axis": a.axis,
    }


def decision_dict(dm: DecisionMap, top: int = 3) -> dict[str, Any]:
    """Return the chosen BCA and ``top`` alternatives, as the JSON contract's dict."""
    out = action_dict(dm.action())
    out["gss_now"] = dm.gss_now
    out["alternatives"] = [action_dict(a) for a in dm.alternatives(top)]
    shot = dm.best_of(dm.code == GOAL_FOR)
    out["best_shot"] = None if shot is None else action_dict(shot)
    out["grid"] = {"radii": len(dm.radii), "headings": len(dm.headings),
                   "r_max": float(dm.radii[-1]),
                   "feasible_points": int(dm.feasible.sum())}
    return out
