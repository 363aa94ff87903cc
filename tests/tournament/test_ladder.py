"""The strength ladder of ``spec/baselines.md``: GSS beats `mc-priority`, which beats
`greedy`, which beats `random` — each step over many short seeded matches, every seed
played twice with ends swapped (the pair is the unit of the tests, ``tournament.analysis.stats``).

Slow (about a minute of one core; 2 min 16 s wall on a busy machine) and run in CI. A
step that does not hold is not loosened and its baseline is not weakened: it stays
here, ``xfail(strict=True)``, with
the measured figures, and ``docs/baselines.md`` ("The ladder, second reading") says why.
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


# The second reading of mc-priority (spec/baselines.md, tuned on other seeds) is
# level with greedy and much closer to GSS than the first (0-1-39 vs greedy, −4.30).
# Neither step clears this test's α = 0.01 on these seeds; docs/baselines.md ("The
# ladder, second reading") has the full-length ladder on held-out seeds.
GSS_MC_XFAIL = pytest.mark.xfail(strict=True, reason=(
    "GSS beats the tuned second reading of mc-priority, but not at α = 0.01 in short "
    "matches: measured (20 seeds × 2 ends, 2 × 120 s) 40 matches W16 D20 L4, goals "
    "33–14, mean difference +0.47 a match (95% t-interval +0.08 to +0.87), Wilcoxon "
    "p = 0.031, sign p = 0.035. Full length (tournaments/ladder.yaml, base seed 90210): "
    "12-3-5, +0.95 [−0.12, +2.02], Wilcoxon p = 0.096."))
MC_GREEDY_XFAIL = pytest.mark.xfail(strict=True, reason=(
    "the tuned second reading of mc-priority only draws with greedy: measured (20 "
    "seeds × 2 ends, 2 × 120 s) 40 matches W10 D19 L11, goals 31–32, mean difference "
    "−0.03 a match (95% t-interval −0.44 to +0.39), Wilcoxon p = 0.97. Full length "
    "(tournaments/ladder.yaml, base seed 90210): 11-1-8, goals 79–77, +0.10 "
    "[−1.78, +1.98], p = 0.85. (The first reading lost 0-1-39, −4.30.) See "
    "docs/baselines.md, 'The ladder, second reading'."))


@pytest.mark.slow
@pytest.mark.parametrize(("a", "b"), [
    pytest.param("gss", "mc-priority", id="gss>mc-priority", marks=GSS_MC_XFAIL),
    pytest.param("mc-priority", "greedy", id="mc-priority>greedy", marks=MC_GREEDY_XFAIL),
    pytest.param("greedy", "random", id="greedy>random"),
])
def test_ladder_step(a: str, b: str) -> None:
    s = ladder_step(a, b)
    assert s.n == 2 * len(SEEDS) and s.n_units == len(SEEDS)
    assert s.mean_diff > 0 and s.ci_t[0] > 0 and s.p_value < ALPHA, f"{a} vs {b}: {describe(s)}"
