"""The baselines of ``spec/baselines.md``: `mc-priority` on constructed situations
(shoot, pass, self-pass, clear, thresholds), its candidates, sampling and records;
`random` and `greedy`; the shipped ``configs/mc_priority.yaml``.

Situations are in the team's own frame (attacking +x; goal line at x = 2.7, posts at
y = ±0.4, own defensive zone x < −0.9). The holder stands behind the ball at contact
distance, as the simulator puts it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from gsscli.configs.models import KickTable, default_kick_table
from gsscli.configs.reader import load_yaml
from gsscli.model.geometry import wrap
from gsscli.model.scoring import reach_times
from gsscli.strategies import (
    GreedyStrategy,
    MCPriorityParams,
    MCPriorityStrategy,
    RandomStrategy,
    TeamContext,
    WorldView,
    parse_strategy_spec,
)
from gsscli.strategies.mc_priority import FIRST_READING, OBJECTIVES, Evaluation
from gsscli.strategies.registry import MCPrioritySpec
from tests.strategies.mc_priority_reference import _pose_times

ROOT = Path(__file__).resolve().parents[2]
TEAM = TeamContext()
REACH = TEAM.robot.radius_m + TEAM.field.ball_radius_m
HALF_L = TEAM.field.half_length
PI = math.pi


def holder_at(bx: float, by: float, heading: float) -> list[float]:
    """The pose of a robot holding a ball at (bx, by) with the given heading."""
    return [bx - REACH * math.cos(heading), by - REACH * math.sin(heading), heading]


def view(ball: tuple[float, float], own: list[list[float]], opp: list[list[float]],
         holder: int = 1, held_s: float = 0.0) -> WorldView:
    return WorldView(ball=np.array(ball, dtype=float), own=np.array(own, dtype=float),
                     opponents=np.array(opp, dtype=float), holder=holder, held_s=held_s)


def mc(**params: float) -> MCPriorityStrategy:
    """The first reading (``FIRST_READING``): these tests pin its behaviour; the second
    reading's are in ``test_mc_priority.py``."""
    return MCPriorityStrategy(TEAM, MCPriorityParams(**{**FIRST_READING, **params}))


# The ball 1.1 m in front of the open goal, the holder facing it.
SHOOT = view((1.6, 0.0), [[-2.5, 0, 0], holder_at(1.6, 0.0, 0.0), [-1, 1, 0], [-1, -1, 0]],
             [[2.5, 0.0, PI], [0.5, 1.0, 0], [0.5, -1.0, 0], [-0.5, 0, 0]])
# Own half, the goal out of reach; two opponents on the holder; teammate 2 free ahead.
PASS = view((-1.0, -0.5), [[-2.5, 0, 0], holder_at(-1.0, -0.5, 0.0), [0.3, 1.0, PI],
                           [-2.0, -1.4, 0]],
            [[2.5, 0, PI], [-0.6, -0.5, PI], [-0.9, -0.1, -PI / 2], [-2.0, -1.2, 0]])
# Every teammate marked from the ball's side, free space ahead of the holder.
SELF = view((-1.0, 0.0), [[-2.55, 0, 0], holder_at(-1.0, 0.0, 0.0), [-2.4, 1.6, 0],
                          [-2.4, -1.6, 0]],
            [[-2.25, 0.0, PI], [-2.1, 1.45, PI], [-2.1, -1.45, PI], [-1.5, 0.3, 0]])
# The same with the fourth opponent closing in from ahead: a self-pass, but not a sure one.
SELF_CONTESTED = view(tuple(SELF.ball), SELF.own.tolist(),
                      [*SELF.opponents[:3].tolist(), [-0.6, 0.3, PI]])
# Pressed by three opponents in the own defensive zone, teammates far up the field.
CLEAR = view((-2.0, 0.6), [[-2.6, 0, 0], holder_at(-2.0, 0.6, PI), [2.4, 1.6, 0],
                           [2.4, -1.6, 0]],
             [[-2.4, 0.15, 0], [-1.7, 0.6, PI], [-2.0, 0.95, -PI / 2], [-2.0, 0.25, PI / 2]])


def decide(strategy: MCPriorityStrategy, v: WorldView, seed: int = 1
           ) -> tuple[Evaluation, int, str]:
    """Evaluation, chosen index and objective; ``decide`` with the same seed agrees."""
    ev = strategy.evaluate(v, np.random.default_rng(seed))
    ch = strategy.choose(ev)
    action = strategy.decide(v, np.random.default_rng(seed))
    k = int(ev.kick[ch.index])
    assert action.kick == TEAM.kicks.kicks[k].name
    assert action.rotation == pytest.approx(float(ev.rotation[ch.index]))
    return ev, ch.index, ch.objective


# --------------------------------------------------------------------- the four objectives

def test_shoots_when_the_goal_is_open_and_in_range() -> None:
    ev, i, objective = decide(mc(), SHOOT)
    assert objective == "shoot"
    assert ev.prob[i, 0] >= 0.5 and ev.prob[i, 0] == ev.prob[:, 0].max()
    # The kick is aimed between the posts.
    aim = ev.heading[i] + TEAM.kick_arrays.mu_theta[ev.kick[i]]
    y_at_line = SHOOT.ball[1] + (HALF_L - SHOOT.ball[0]) * math.tan(aim)
    assert math.cos(aim) > 0 and abs(y_at_line) < TEAM.field.half_goal


def test_passes_when_the_goal_is_out_of_reach_and_a_teammate_is_free() -> None:
    ev, i, objective = decide(mc(), PASS)
    assert ev.prob[:, 0].max() < 0.5  # no shot
    assert objective == "pass" and ev.prob[i, 1] >= 0.6
    # The free teammate (index 2) is the one that gets to the ball where it stops.
    mean_stop = ev.finals[i].mean(axis=0, keepdims=True)
    t, _ = reach_times(TEAM.model, mean_stop, PASS.own)
    t[PASS.holder] = np.inf
    assert int(np.argmin(t[:, 0])) == 2


def test_self_passes_into_free_space_ahead() -> None:
    ev, i, objective = decide(mc(), SELF)
    assert ev.prob[:, 1].max() < 0.6  # no pass on
    assert objective == "self-pass" and ev.prob[i, 2] >= 0.6
    assert np.all(ev.finals[i, :, 0] > SELF.ball[0] - 0.5)
    assert ev.finals[i, :, 0].mean() > SELF.ball[0]


def test_clears_when_pressed_in_the_own_zone() -> None:
    assert CLEAR.ball[0] < -HALF_L / 3  # inside the defensive zone
    ev, i, objective = decide(mc(), CLEAR)
    assert objective == "clear"
    assert ev.prob[i, 3] == ev.prob[:, 3].max() >= 0.8
    assert ev.finals[i, :, 0].mean() > -HALF_L / 3


@pytest.mark.parametrize(("v", "raised"), [
    pytest.param(SHOOT, "shoot_threshold", id="shoot"),
    pytest.param(PASS, "pass_threshold", id="pass"),
    pytest.param(SELF_CONTESTED, "self_pass_threshold", id="self-pass"),
])
def test_raising_a_threshold_above_the_situation_moves_to_the_next_objective(
    v: WorldView, raised: str
) -> None:
    base = mc()
    ev, _, before = decide(base, v)
    j = OBJECTIVES.index(before)
    best = float(ev.prob[:, j].max())
    assert best < 1.0, "the situation must leave room above its probability"
    higher = mc(**{raised: min(1.0, best + 0.01)})
    ev2, _, after = decide(higher, v)
    np.testing.assert_array_equal(ev2.prob, ev.prob)  # same draws, same probabilities
    # The next objective in priority order whose threshold the situation meets.
    th = [higher.p.shoot_threshold, higher.p.pass_threshold, higher.p.self_pass_threshold]
    expected = next((OBJECTIVES[k] for k in range(j + 1, 3) if ev.prob[:, k].max() >= th[k]),
                    "clear")
    assert after == expected != before


def _evaluation(prob: list[list[float]], rotation: list[float]) -> Evaluation:
    n = len(prob)
    return Evaluation(kick=np.zeros(n, dtype=np.intp), heading=np.zeros(n),
                      rotation=np.array(rotation), prob=np.array(prob),
                      finals=np.zeros((n, 1, 2)), value=np.zeros(n))


def test_priority_rule_by_hand() -> None:
    s = mc()  # thresholds 0.5, 0.6, 0.6
    #           shoot pass self clear
    ev = _evaluation([[0.50, 0.9, 0.9, 0.1],
                      [0.40, 0.9, 0.9, 1.0],
                      [0.50, 0.0, 0.0, 0.0]], [0.4, 0.0, -0.2])
    # Shoot reaches 0.5 twice: the tie goes to the shorter turn (candidate 2).
    assert (s.choose(ev).objective, s.choose(ev).index) == ("shoot", 2)
    ev = _evaluation([[0.49, 0.6, 0.9, 0.1], [0.0, 0.7, 0.0, 1.0]], [0.0, 0.5])
    assert (s.choose(ev).objective, s.choose(ev).index) == ("pass", 1)  # highest P(pass)
    ev = _evaluation([[0.49, 0.59, 0.6, 0.1], [0.0, 0.0, 0.6, 1.0]], [-0.3, 0.3])
    assert s.choose(ev).objective == "self-pass"  # a tie at 0.6: the first shorter turn
    assert s.choose(ev).index == 0
    ev = _evaluation([[0.49, 0.59, 0.59, 0.2], [0.0, 0.0, 0.0, 0.3], [0.0, 0.0, 0.0, 0.3]],
                     [0.0, -0.9, 0.5])
    assert (s.choose(ev).objective, s.choose(ev).index) == ("clear", 2)


# --------------------------------------------------------------------- candidates, sampling

def test_candidates_are_every_kick_times_every_reachable_heading() -> None:
    s = mc(n_dir=16)
    kick, heading, rotation = s.candidates(SHOOT)
    assert len(kick) == 16 * len(TEAM.kicks.kicks)
    np.testing.assert_allclose(np.unique(heading), 2 * np.pi * np.arange(16) / 16)
    np.testing.assert_allclose(rotation, wrap(heading - SHOOT.own[1, 2]))
    # With 0.5 s left the robot turns at most 60°: headings 0, ±22.5°, ±45° remain.
    late = view(tuple(SHOOT.ball), SHOOT.own.tolist(), SHOOT.opponents.tolist(),
                held_s=TEAM.params.hold_time_s - 0.5)
    _, _, rot = s.candidates(late)
    assert np.all(np.abs(rot) / TEAM.model.omega <= 0.5)
    assert len(np.unique(np.round(rot, 9))) == 5
    # No time at all: the nearest heading is kept rather than no kick.
    over = view(tuple(SHOOT.ball), [[0, 0, 0], holder_at(1.6, 0.0, 0.1), [0, 1, 0]],
                SHOOT.opponents.tolist(), held_s=5.0)
    _, _, rot = s.candidates(over)
    np.testing.assert_allclose(rot, -0.1)  # heading 0 is the nearest


def test_one_draw_of_candidates_times_samples_from_the_given_generator() -> None:
    s = mc(n_samples=32)
    rng = np.random.default_rng(7)
    ev = s.evaluate(SHOOT, rng)
    c = len(ev.kick)
    ref = np.random.default_rng(7)
    ref.standard_normal((c, 32, 2))
    assert rng.bit_generator.state == ref.bit_generator.state
    assert ev.prob.shape == (c, 4) and ev.finals.shape == (c, 32, 2)
    # Probabilities are fractions of the 32 samples.
    np.testing.assert_array_equal(ev.prob * 32, np.round(ev.prob * 32))


def test_same_seed_same_decision() -> None:
    a = mc().decide(PASS, np.random.default_rng(3), record=True)
    b = mc().decide(PASS, np.random.default_rng(3), record=True)
    assert a == b


def test_objective_invariants_on_every_candidate() -> None:
    for v in (SHOOT, PASS, SELF, CLEAR):
        ev = mc().evaluate(v, np.random.default_rng(0))
        assert np.all((ev.prob >= 0) & (ev.prob <= 1))
        # A self-pass needs the ball ahead: candidates whose samples all stop behind
        # the ball never self-pass.
        behind = np.all(ev.finals[..., 0] <= v.ball[0], axis=1)
        assert np.all(ev.prob[behind, 2] == 0)
        # A goal is not a pass, nor a self-pass.
        assert np.all(ev.prob[:, 0] + ev.prob[:, 1] <= 1 + 1e-12)
        assert np.all(ev.prob[:, 0] + ev.prob[:, 2] <= 1 + 1e-12)


def test_no_teammate_means_no_pass() -> None:
    alone = view((-1.0, 0.0), [holder_at(-1.0, 0.0, 0.0)], [[2.0, 1.5, PI]], holder=0)
    ev = mc().evaluate(alone, np.random.default_rng(0))
    assert np.all(ev.prob[:, 1] == 0) and ev.prob[:, 2].max() > 0.9


def test_an_own_goal_is_not_a_clearance() -> None:
    # Ball just in front of the own goal, forward kick turned to face it.
    v = view((-2.3, 0.0), [[-2.6, 1.0, 0], holder_at(-2.3, 0.0, PI)], [[0, 0, 0]])
    s = mc()
    ev = s.evaluate(v, np.random.default_rng(0))
    into_goal = (ev.kick == 0) & np.isclose(ev.heading, PI)
    assert ev.prob[into_goal, 3].item() < 0.2


def test_pose_times_are_eq8_times() -> None:
    rng = np.random.default_rng(0)
    pts = rng.uniform(-2, 2, (50, 2))
    poses = np.column_stack([rng.uniform(-2, 2, (50, 2)), rng.uniform(-PI, PI, 50)])
    t_all, _ = reach_times(TEAM.model, pts, poses)
    np.testing.assert_allclose(_pose_times(TEAM.model, pts, poses), np.diag(t_all))


def test_recorded_decision_is_compact_and_replayable() -> None:
    s = mc()
    a = s.decide(SHOOT, np.random.default_rng(1), record=True)
    info = a.info
    assert info is not None
    json.dumps(info)  # plain JSON values only
    assert info["type"] == "mc-priority" and info["objective"] == "shoot"
    assert info["objectives"] == list(OBJECTIVES)
    assert info["kicks"] == TEAM.kicks.names()
    row = info["candidates"][info["chosen"]]
    assert len(row) == 2 + len(OBJECTIVES)
    assert info["kicks"][row[0]] == a.kick
    assert wrap(row[1] - SHOOT.own[1, 2]) == pytest.approx(a.rotation, abs=1e-4)
    # The target is the aimed point, μ_r along heading + μ_θ.
    k = TEAM.kicks.kicks[row[0]]
    aim = row[1] + k.mu_theta
    assert a.target == pytest.approx((SHOOT.ball[0] + k.mu_r * math.cos(aim),
                                      SHOOT.ball[1] + k.mu_r * math.sin(aim)), abs=1e-3)
    assert s.decide(SHOOT, np.random.default_rng(1)).info is None


def test_shipped_config_repeats_the_spec_defaults() -> None:
    path = ROOT / "configs" / "mc_priority.yaml"
    spec = parse_strategy_spec(str(path))
    assert isinstance(spec, MCPrioritySpec)
    assert spec.build_params() == MCPriorityParams()
    data, _ = load_yaml(path)
    missing = set(MCPriorityParams.model_fields) - set(data)
    assert not missing, f"configs/mc_priority.yaml leaves out {sorted(missing)}"
    p = MCPriorityParams()  # spec/baselines.md; the tuned thresholds: test_mc_priority.py
    assert (p.n_dir, p.n_samples, p.pass_margin_s) == (16, 64, 0.5)
    assert p.pass_ahead is False


def test_pass_ahead_only_counts_passes_that_gain_ground() -> None:
    ev = mc(pass_ahead=True).evaluate(PASS, np.random.default_rng(1))
    ev0 = mc().evaluate(PASS, np.random.default_rng(1))
    assert np.all(ev.prob[:, 1] <= ev0.prob[:, 1])
    behind = np.all(ev.finals[..., 0] <= PASS.ball[0], axis=1)
    assert np.all(ev.prob[behind, 1] == 0) and np.any(ev0.prob[behind, 1] > 0)


# --------------------------------------------------------------------- random and greedy

def test_random_draws_a_feasible_kick_and_heading_uniformly() -> None:
    s = RandomStrategy(TEAM)
    rng = np.random.default_rng(11)
    remaining = 0.25
    late = view(tuple(SHOOT.ball), SHOOT.own.tolist(), SHOOT.opponents.tolist(),
                held_s=TEAM.params.hold_time_s - remaining)
    actions = [s.decide(late, rng) for _ in range(3000)]
    half_arc = TEAM.model.omega * remaining
    rots = np.array([a.rotation for a in actions])
    assert np.all(np.abs(rots) <= half_arc)
    assert stats.kstest(rots, stats.uniform(-half_arc, 2 * half_arc).cdf).pvalue > 1e-3
    names = TEAM.kicks.names()
    counts = np.array([sum(a.kick == n for a in actions) for n in names])
    assert stats.chisquare(counts).pvalue > 1e-3
    # With the whole holding time left every heading is reachable.
    rots = np.array([s.decide(SHOOT, rng).rotation for _ in range(2000)])
    assert rots.min() < -0.95 * PI and rots.max() > 0.95 * PI


def test_random_is_reproducible() -> None:
    s = RandomStrategy(TEAM)
    a = [s.decide(PASS, np.random.default_rng(5)) for _ in range(2)]
    assert a[0] == a[1]


@pytest.mark.parametrize("table", [default_kick_table(), KickTable(name="t", kicks=[
    {"name": "short", "mu_r": 0.5, "mu_theta_deg": 0, "sigma_r": 0.1, "sigma_theta_deg": 5},
    {"name": "side", "mu_r": 1.5, "mu_theta_deg": 90, "sigma_r": 0.2, "sigma_theta_deg": 10},
])], ids=["aibo", "side-kick-longest"])
def test_greedy_turns_to_the_goal_centre_with_the_longest_kick(table: KickTable) -> None:
    team = TeamContext(kicks=table)
    v = view((0.5, 1.0), [[-2.5, 0, 0], holder_at(0.5, 1.0, 2.0)], [[0, 0, 0]])
    a = GreedyStrategy(team).decide(v, np.random.default_rng(0))
    longest = max(table.kicks, key=lambda k: k.mu_r)
    assert a.kick == longest.name
    direction = v.own[1, 2] + a.rotation + longest.mu_theta
    to_goal = math.atan2(0.0 - 1.0, HALF_L - 0.5)
    assert wrap(direction - to_goal) == pytest.approx(0.0, abs=1e-12)
