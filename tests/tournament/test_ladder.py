"""The strength ladder of ``spec/baselines.md``: GSS beats `mc-priority`, which beats
`greedy`, which beats `random` — each step over many short seeded matches, every seed
played twice with ends swapped (the pair is the unit of the tests, ``tournament.analysis.stats``).

Slow (about a minute of one core) and run in CI. A step that does not hold is not
loosened and its baseline is not weakened: it stays here, ``xfail(strict=True)``, with
the measured figures, and ``docs/baselines.md`` ("What the ladder showed") says why.
"""

from __future__ import annotations

import numpy as np
import pytest

from gsscli.sim.config import MatchConfig
from gsscli.sim.match import play_match
from gsscli.tournament.analysis.stats import PairingSummary, summarize_pairing

SEEDS = range(20)  # 20 seeds × 2 ends = 40 matches a step
HALF_S = 120.0  # 2 × 120 s a match
ALPHA = 0.01


def ladder_step(a: str, b: str, seeds: range = SEEDS, half_s: float = HALF_S
                ) -> PairingSummary:
    """Play ``a`` (team A) against ``b`` on every seed with both ends; summarise."""
    cfg = MatchConfig.model_validate({
        "name": f"{a} vs {b}",
        "teams": [{"name": "A", "strategy": a}, {"name": "B", "strategy": b}],
        "half_length_s": half_s,
        "log": {"frame_interval_s": 0},
    })
    goals_a, goals_b, pair = [], [], []
    for seed in seeds:
        for swap in (False, True):
            r = play_match(cfg, 10_000 + seed, swap_ends=swap)
            goals_a.append(r.score[0])
            goals_b.append(r.score[1])
            pair.append(seed)
    return summarize_pairing(goals_a, goals_b, pair_ids=pair, rng=np.random.default_rng(0))


def describe(s: PairingSummary) -> str:
    lo, hi = s.ci_t
    return (f"{s.n} matches W{s.wins} D{s.draws} L{s.losses}, goals {s.goals_for}–"
            f"{s.goals_against}, mean difference {s.mean_diff:+.2f} a match "
            f"(95% t-interval over pairs {lo:+.2f} to {hi:+.2f}), "
            f"{s.test_name} p = {s.p_value:.2g}, sign p = {s.p_sign:.2g}")


MC_GREEDY_XFAIL = pytest.mark.xfail(strict=True, reason=(
    "mc-priority, implemented as spec/baselines.md says, loses to greedy: measured "
    "(20 seeds × 2 ends, 2 × 120 s) 40 matches W0 D1 L39, goals 0–172, mean difference "
    "−4.30 a match (95% t-interval −5.04 to −3.56), Wilcoxon p = 9e-5. The spec's pass "
    "objective has no direction, so 58% of its passes go backwards (to the keeper and "
    "defenders: the safest receivers), 28% of its decisions are its keeper's, 93% are in "
    "its own half, and only 0.1% offer P(shoot) ≥ 0.5 (it shot 3 times); greedy's long "
    "kicks at goal (706 on target) win the territory. See docs/baselines.md, 'What the "
    "ladder showed'."))


@pytest.mark.slow
@pytest.mark.parametrize(("a", "b"), [
    pytest.param("gss", "mc-priority", id="gss>mc-priority"),
    pytest.param("mc-priority", "greedy", id="mc-priority>greedy", marks=MC_GREEDY_XFAIL),
    pytest.param("greedy", "random", id="greedy>random"),
])
def test_ladder_step(a: str, b: str) -> None:
    s = ladder_step(a, b)
    assert s.n == 2 * len(SEEDS) and s.n_units == len(SEEDS)
    assert s.mean_diff > 0 and s.ci_t[0] > 0 and s.p_value < ALPHA, f"{a} vs {b}: {describe(s)}"
