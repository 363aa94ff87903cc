"""The Gymnasium environment gsscli/Soccer4v4-v0 (extra [gym]; skipped without it)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import gsscli.env  # noqa: E402  (registers the id)
from gsscli.env.soccer import OBS_SIZE, Soccer4v4Env  # noqa: E402
from gsscli.sim import play_match  # noqa: E402
from gsscli.strategies import GreedyStrategy  # noqa: E402


def test_the_id_is_registered_by_an_entry_point_string():
    spec = gym.spec(gsscli.env.ENV_ID)
    assert spec.entry_point == "gsscli.env.soccer:Soccer4v4Env"
    env = gym.make("gsscli/Soccer4v4-v0", opponent="random", half_length_s=20.0)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (OBS_SIZE,) and env.observation_space.contains(obs)
    env.close()


def test_it_passes_gymnasiums_checker():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("gsscli/Soccer4v4-v0", opponent="greedy", half_length_s=30.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # The one recommendation we do not follow: Box actions in SI units, not [-1, 1].
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space.*")
        check_env(env.unwrapped)


def _episode(env, seed, actions_seed):
    env.action_space.seed(actions_seed)
    obs, _ = env.reset(seed=seed)
    trace, rewards, done = [obs], [], False
    while not done:
        obs, r, done, trunc, info = env.step(env.action_space.sample())
        assert not trunc and env.observation_space.contains(obs)
        trace.append(obs)
        rewards.append(r)
    return np.array(trace), rewards, info


def test_the_same_seed_gives_the_same_episode_and_rewards_sum_to_the_goal_difference():
    env = Soccer4v4Env(opponent="mc-priority", half_length_s=60.0)
    a, ra, info = _episode(env, 3, 9)
    b, rb, _ = _episode(env, 3, 9)
    assert np.array_equal(a, b) and ra == rb
    c, _, _ = _episode(env, 4, 9)
    assert not np.array_equal(a[: len(c)], c[: len(a)])
    assert sum(ra) == info["score"][0] - info["score"][1]
    assert len(ra) > 10 and info["time_s"] == 120.0


@pytest.mark.parametrize("team", [0, 1])
def test_an_agent_acting_as_greedy_plays_the_simulators_match(team):
    """Deciding through the environment is deciding in the match: an agent that returns
    what `greedy` would gives exactly the match greedy vs greedy of the same seed."""
    env = Soccer4v4Env(opponent="greedy", half_length_s=120.0, team=team)
    env.reset(seed=11)
    inner = env.unwrapped
    greedy = GreedyStrategy(inner._slot.team)
    done, goals = False, 0.0
    while not done:
        view = inner._slot.pending
        a = greedy.decide(view, np.random.default_rng(0))
        # float64 (step takes any array-like): the match is then the same to the bit
        action = {"displacement": np.array(a.displacement),
                  "rotation": np.array([a.rotation]), "kick": inner.kick_names.index(a.kick)}
        _, r, done, _, _ = env.step(action)
        goals += r
    got = inner._match.result()
    seed = inner._match.seed
    want = play_match(inner.config, seed)
    assert got.score == want.score and got.half_scores == want.half_scores
    assert got.stats == want.stats and got.events_count == want.events_count
    assert goals == want.score[team] - want.score[1 - team]


def test_observation_marks_sent_off_robots_and_the_holder():
    env = Soccer4v4Env(opponent="greedy")
    obs, _ = env.reset(seed=2)
    view = env.unwrapped._slot.pending
    assert obs[34 + view.holder] == 1.0 and obs[34:38].sum() == 1.0
    assert obs[12:16].tolist() == [float(v) for v in view.own_active]
    assert obs[0:3] == pytest.approx(view.own[0], abs=1e-5)
    assert obs[32:34] == pytest.approx(view.ball, abs=1e-5)


def test_a_bad_action_is_refused():
    env = Soccer4v4Env(opponent="greedy", half_length_s=20.0)
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step({"displacement": [np.nan, 0.0], "rotation": [0.0], "kick": 0})
    with pytest.raises(ValueError):
        env.step({"displacement": [0.0, 0.0], "rotation": [0.0], "kick": 99})
