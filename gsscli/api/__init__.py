"""The Python API: situations, matches, tournaments, and their data for analysis.

>>> from gsscli.api import load_situation, score, decide
>>> sit = load_situation("configs/situations/open_goal.yaml")
>>> score(sit)["gss"]                                          # doctest: +SKIP
>>> dm = decide(sit); dm.action().kick, dm.score.shape         # doctest: +SKIP

>>> from gsscli.api import play_match, run_tournament, load_results, load_log
>>> play_match("configs/match.yaml", seed=7, log="m.jsonl")["score"]   # doctest: +SKIP
>>> load_log("m.jsonl", frame=True).actions                # doctest: +SKIP (pandas)

The dictionaries returned by :func:`score` and :func:`decision_dict` are the JSON
output contract of ``spec/gss.md`` (plain floats, radians, field frame);
:func:`play_match` returns what ``gss match --json`` prints, :func:`run_tournament`
what ``gss tournament --json`` prints. DataFrames (``frame=True``) need pandas, the
optional extra ``gsscli[analysis]``.
"""

from __future__ import annotations

import importlib
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gsscli.configs.perception import Uncertainty
from gsscli.configs.reader import NodeIndex
from gsscli.configs.situation import read_situation, situation_spec
from gsscli.errors import ConfigError
from gsscli.model.decision import BallControlAction, DecisionMap
from gsscli.model.decision import decide as _decide
from gsscli.model.possession import Possession
from gsscli.model.rules import GOAL_FOR
from gsscli.model.scoring import GSSBreakdown, gss
from gsscli.model.situation import Situation

if TYPE_CHECKING:
    from gsscli.api.play import (
        load_results,
        play_match,
        replay_tournament_match,
        run_tournament,
        tournament_match,
    )
    from gsscli.model.uncertainty import ExpectedDecision
    from gsscli.sim.logdata import ACTION_COLUMNS, MatchLog, load_log

# Matches, tournaments and logs are imported on first use: the simulator costs ~0.1 s
# (~0.3 s more with GSSCLI_NATIVE=jit: Numba), and `gss score` / `gss decide` never need it.
_LAZY = {
    "load_results": "gsscli.api.play", "play_match": "gsscli.api.play",
    "replay_tournament_match": "gsscli.api.play", "run_tournament": "gsscli.api.play",
    "tournament_match": "gsscli.api.play", "ACTION_COLUMNS": "gsscli.sim.logdata",
    "MatchLog": "gsscli.sim.logdata", "load_log": "gsscli.sim.logdata",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # looked up once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))

__all__ = [
    "ACTION_COLUMNS",
    "DecisionMap",
    "MatchLog",
    "Situation",
    "breakdown",
    "decide",
    "decide_uncertain",
    "decision_dict",
    "expected_score",
    "load_log",
    "load_results",
    "load_situation",
    "play_match",
    "replay_tournament_match",
    "run_tournament",
    "score",
    "situation_from_data",
    "tournament_match",
    "uncertain_decision_dict",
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
    """GSS of the situation and its breakdown, as the JSON contract's dict.

    With ``uncertainty:`` every number is the expectation over the noisy views (the
    terms over the views whose ball is in play) and ``uncertainty`` holds the spread
    and the noise-free score (:func:`expected_score`).
    """
    if sit.uncertainty is not None:
        return expected_score(sit)
    return _score_of(breakdown(sit))


def _score_of(b: GSSBreakdown) -> dict[str, Any]:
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


def expected_score(sit: Situation) -> dict[str, Any]:
    """:func:`score` as expectations over ``sit.uncertainty``'s noisy views.

    ``uncertainty``: the σ's, samples and seed; ``std`` (standard deviation over the
    views) and ``range_5_95`` of gss, p_own and p_opp; ``in_goal_fraction``; and
    ``noise_free``, the score of the situation as written.
    """
    from gsscli.model.uncertainty import sampled_scores  # only with `uncertainty:`

    unc = sit.uncertainty
    assert unc is not None
    runs = [_score_of(b) for b in sampled_scores(sit.team, unc, sit.ball, sit.own,
                                                 sit.opponents)]
    exact = _score_of(breakdown(sit))
    out: dict[str, Any] = dict(exact)
    spread: dict[str, float] = {}
    span: dict[str, list[float]] = {}
    for k in ("gss", "p_own", "p_opp"):
        v = np.array([r[k] for r in runs])
        out[k], spread[k] = float(v.mean()), float(v.std())
        span[k] = [float(np.quantile(v, 0.05)), float(np.quantile(v, 0.95))]
    in_play = [r for r in runs if not r["in_goal"]]
    if not exact["in_goal"]:
        for k in _TERMS:  # over the views with the ball in play (none in play: as written)
            out[k] = float(np.mean([r[k] for r in in_play])) if in_play else exact[k]
    out["uncertainty"] = {**unc.sigmas(), "samples": unc.samples, "seed": unc.seed,
                          "std": spread, "range_5_95": span,
                          "in_goal_fraction": 1.0 - len(in_play) / len(runs),
                          "noise_free": exact}
    return out


def _possession(sit: Situation) -> Possession:
    if sit.holder is None:
        raise ConfigError(
            f"{sit.path or sit.name}: holder: no robot holds the ball; add `holder: <index "
            "into own>` to decide", path=sit.path,
        )
    return Possession(ball=sit.ball, own=sit.own, opponents=sit.opponents,
                      holder=sit.holder, held_s=sit.held_s)


def decide(sit: Situation, rng: np.random.Generator | None = None) -> DecisionMap:
    """Build the decision map for the situation's holder (ConfigError if it names none).

    The situation as written, noise-free; :func:`decide_uncertain` averages over its
    ``uncertainty:``.
    """
    return _decide(sit.team, _possession(sit), rng)


def decide_uncertain(sit: Situation, rng: np.random.Generator | None = None
                     ) -> ExpectedDecision:
    """Build the decision map averaged over the situation's ``uncertainty:``.

    ConfigError if it has none or names no holder; see :mod:`gsscli.model.uncertainty`.
    """
    from gsscli.model.uncertainty import expected_decision  # only with `uncertainty:`

    if sit.uncertainty is None:
        raise ConfigError(f"{sit.path or sit.name}: uncertainty: the situation has no "
                          "`uncertainty:` block", path=sit.path)
    return expected_decision(sit.team, _possession(sit), sit.uncertainty, rng)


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


def uncertain_decision_dict(ed: ExpectedDecision, unc: Uncertainty, top: int = 3
                            ) -> dict[str, Any]:
    """Return :func:`decision_dict` of the choice under uncertainty.

    Its ``score``, ``filtered`` and ``ideal`` are expectations over the views, with
    ``uncertainty``: the σ's, the spread of π̂ at the choice, the noise-free choice
    (``noise_free``, as in :func:`action_dict`) and how the two compare.
    """
    out = decision_dict(ed.expected, top)
    e, n = ed.expected, ed.noise_free
    exp_score, std = e.score.ravel(), ed.score_std.ravel()
    a, b = e.points.reshape(-1, 2)[e.best], n.points.reshape(-1, 2)[n.best]
    out["uncertainty"] = {
        **unc.sigmas(), "samples": unc.samples, "seed": unc.seed,
        "score_std": float(std[e.best]),
        "noise_free": action_dict(n.action()),
        "noise_free_expected_score": float(exp_score[n.best]),
        "noise_free_score_std": float(std[n.best]),
        "choice_noise_free_score": float(n.score.ravel()[e.best]),
        "same_choice": e.best == n.best,
        "same_kick": e.action().kick == n.action().kick,
        "target_distance_m": float(np.hypot(*(a - b))),
        "expected_gain": float(exp_score[e.best] - exp_score[n.best]),
    }
    return out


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
