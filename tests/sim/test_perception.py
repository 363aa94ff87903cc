"""Perception noise in the simulator: a team's strategy decides on a noisy view drawn
from the match's generator; deterministic per seed; exact perception changes nothing."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from gsscli.configs.models import default_kick_table
from gsscli.configs.perception import Perception
from gsscli.model.perception import noisy_view
from gsscli.sim.config import MatchConfig, TeamConfig
from gsscli.sim.log import MemoryLog
from gsscli.sim.match import play_match
from gsscli.strategies.base import WorldView

NOISE = {"ball_sigma_m": 0.15, "position_sigma_m": 0.1, "heading_sigma_deg": 10.0}


def cfg(perception: dict[str, Any] | None, **over: Any) -> MatchConfig:
    gss: dict[str, Any] = {"name": "GSS", "strategy": "gss"}
    if perception is not None:
        gss["perception"] = perception
    return MatchConfig(teams=[gss, {"name": "Greedy", "strategy": "greedy"}],
                       half_length_s=60, **over)


def played(config: MatchConfig, seed: int = 3) -> list[str]:
    log = MemoryLog()
    play_match(config, seed, log=log, record_decisions=True)
    return [json.dumps(r, sort_keys=True) for r in log.records]


def test_a_match_with_noise_played_twice_is_identical() -> None:
    a, b = played(cfg(NOISE)), played(cfg(NOISE))
    assert a == b
    assert a != played(cfg(None))  # and the noise did change the match


def test_exact_perception_is_bit_identical_to_no_perception_block() -> None:
    zero = {"ball_sigma_m": 0.0, "position_sigma_m": 0.0, "heading_sigma_deg": 0.0}
    assert played(cfg(zero)) == played(cfg(None))


def test_a_team_without_perception_dumps_as_before() -> None:
    # Tournament config hashes (resumable result folders) must not change.
    t = TeamConfig(name="A", strategy="gss")
    assert "perception" not in t.model_dump() and "perception" not in t.model_dump_json()
    assert "n" not in default_kick_table().kicks[0].model_dump()
    noisy = TeamConfig(name="A", strategy="gss", perception=NOISE)
    assert noisy.model_dump()["perception"] == NOISE


@pytest.mark.parametrize("bad", [
    {"ball_sigma_m": -0.1}, {"position_sigma_m": 6.0}, {"heading_sigma_deg": 200},
    {"heading_sigma_deg": True}, {"ball_sigma_m": float("nan")}, {"ball_sigma": 0.1},
])
def test_perception_is_validated_and_bounded(bad: dict[str, Any]) -> None:
    with pytest.raises(ValidationError):
        TeamConfig(name="A", strategy="gss", perception=bad)


def view() -> WorldView:
    return WorldView(ball=np.array([1.0, -0.5]), own=np.array([[0.9, -0.5, 3.1], [-2.0, 0, 0]]),
                     opponents=np.array([[1.5, 0.0, math.pi]]), holder=0, held_s=0.5,
                     time_s=12.0)


def test_a_noisy_view_has_the_stated_spread_and_keeps_the_rest() -> None:
    rng = np.random.default_rng(0)
    p = Perception(**NOISE)
    views = [noisy_view(view(), p, rng) for _ in range(4000)]
    balls = np.array([v.ball for v in views])
    own = np.array([v.own for v in views])
    assert balls.std(axis=0) == pytest.approx([0.15, 0.15], rel=0.06)
    assert own[:, :, :2].std(axis=0) == pytest.approx(np.full((2, 2), 0.1), rel=0.06)
    dth = np.angle(np.exp(1j * (own[:, 0, 2] - 3.1)))  # wrapped around ±π
    assert dth.std() == pytest.approx(math.radians(10), rel=0.06)
    assert np.all(np.abs(own[:, :, 2]) <= math.pi)
    v = views[0]
    assert isinstance(v, WorldView) and (v.holder, v.held_s, v.time_s) == (0, 0.5, 12.0)


def test_exact_perception_draws_nothing() -> None:
    rng = np.random.default_rng(1)
    state = rng.bit_generator.state
    v = view()
    assert noisy_view(v, Perception(), rng) is v and noisy_view(v, None, rng) is v
    assert rng.bit_generator.state == state
