"""The shipped situations choose what their comments say (paper Fig. 2 and friends)."""

from __future__ import annotations

import math

import numpy as np

from gsscli import api
from gsscli.model.scoring import gss
from tests.conftest import SITUATIONS


def _decide(name: str) -> tuple[api.Situation, api.DecisionMap]:
    sit = api.load_situation(SITUATIONS / f"{name}.yaml")
    return sit, api.decide(sit)


def test_open_goal_shoots() -> None:
    _, dm = _decide("open_goal")
    a = dm.action()
    assert a.goal, a
    assert a.kick == "forward"


def test_fig2a_kicks_out_of_the_field_to_where_the_partner_is() -> None:
    sit, dm = _decide("fig2a_out_of_field")
    a = dm.action()
    assert a.out_of_field and not a.goal
    # Replaced on our side's throw-in line (y = −1.4), 1 m towards our goal.
    assert a.replaced[1] == -1.4
    np.testing.assert_allclose(a.replaced[0], sit.ball[0] - 1.0, atol=0.05)
    # There our partner (robot 2) is the catcher, and the out-kick beats every point
    # the goalkeeper (robot 0) would catch — the "possible but risky" pass.
    b = gss(sit.team.model, np.array([a.replaced]), sit.own, sit.opponents)
    assert b.catcher[0] == 2
    pts = dm.points.reshape(-1, 2)
    keeper = gss(sit.team.model, pts, sit.own, sit.opponents).catcher == 0
    in_play = dm.code.ravel() == 0
    assert (keeper & in_play).any()
    assert dm.score.ravel()[keeper & in_play].max() < a.score


def test_fig2b_prefers_a_leading_pass_to_a_direct_pass() -> None:
    sit, dm = _decide("fig2b_leading_pass")
    a = dm.action()
    receiver = sit.own[2, :2]
    target = np.array(a.target)
    assert not a.out_of_field and not a.goal
    # The receiver catches it (eqs. 7–8) ...
    b = gss(sit.team.model, target[None, :], sit.own, sit.opponents)
    assert b.catcher[0] == 2
    # ... at a point ahead of it — nearer the attacked goal, not at its feet.
    goal = np.array([2.7, 0.0])
    assert np.linalg.norm(goal - target) < np.linalg.norm(goal - receiver) - 0.15
    assert np.linalg.norm(target - receiver) > 0.2
    # The direct pass (the grid point nearest the receiver) scores clearly lower.
    pts = dm.points.reshape(-1, 2)
    direct = int(np.argmin(np.linalg.norm(pts - receiver, axis=1)))
    assert dm.score.ravel()[direct] < a.score - 0.05


def test_defensive_clearance_clears_the_defensive_third() -> None:
    sit, dm = _decide("defensive_clearance")
    a = dm.action()
    field_length = sit.team.field.length_m
    end = np.array(a.replaced)
    assert end[0] > -field_length / 6
    assert np.linalg.norm(end - sit.ball) > 1.5
    assert a.kick == "forward"
    assert not a.own_goal


def test_every_shipped_situation_has_a_feasible_choice() -> None:
    for path in sorted(SITUATIONS.glob("*.yaml")):
        sit = api.load_situation(path)
        dm = api.decide(sit)
        a = dm.action()
        assert a.feasible, path
        assert math.isfinite(a.score) and -1.0 <= a.score <= 1.0


def test_near_goal_push_keeps_the_ball_instead_of_shooting() -> None:
    """The documented quirk (docs/model.md): a free ball ahead beats a shot here."""
    _, dm = _decide("near_goal_push")
    a = dm.action()
    assert not a.goal and not a.out_of_field
    shot = dm.best_of(dm.code == 1)
    assert shot is not None and shot.score < a.score
