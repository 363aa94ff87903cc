"""The GSS strategy's ``shoot_margin`` (item 8's remedy): off by default, the paper's
choice is kept; on, the near-goal push becomes a shot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from gsscli.api import load_situation
from gsscli.model.rules import GOAL_FOR, ball_path
from gsscli.strategies.base import WorldView
from gsscli.strategies.gss import GSSParams, GSSStrategy

SITUATION = Path(__file__).resolve().parents[2] / "configs" / "situations" / "near_goal_push.yaml"


def _decide(margin: float | None):
    s = load_situation(SITUATION)
    params = GSSParams() if margin is None else GSSParams(shoot_margin=margin)
    strat = GSSStrategy(s.team, params)
    view = WorldView(ball=s.ball, own=s.own, opponents=s.opponents, holder=s.holder or 0)
    action = strat.decide(view, np.random.default_rng(0), record=True)
    dm = strat.decision_map(view, np.random.default_rng(0))
    return action, dm, s


def _scores(action, s) -> bool:
    assert action.target is not None
    return bool(ball_path(s.team.model.geo, s.ball, np.array([action.target])).code[0] == GOAL_FOR)


def test_default_keeps_the_papers_choice_the_push():
    action, dm, s = _decide(None)
    best = dm.action()
    assert action.kick == best.kick and action.target == pytest.approx(best.target)
    assert not _scores(action, s)
    assert action.info is not None and action.info["best"] == dm.best


def test_a_margin_larger_than_the_gap_makes_it_shoot_and_a_smaller_one_does_not():
    _, dm, s = _decide(None)
    shot = dm.best_of(dm.code == GOAL_FOR)
    assert shot is not None
    gap = dm.action().score - shot.score
    assert gap > 0
    small, _, _ = _decide(gap * 0.5)
    assert not _scores(small, s)
    big, _, _ = _decide(gap + 0.01)
    assert _scores(big, s)
    assert big.kick == shot.kick and big.info is not None
    assert big.info["best"] == shot.flat_index


def test_margin_is_validated():
    with pytest.raises(ValidationError):
        GSSParams(shoot_margin=-0.1)
