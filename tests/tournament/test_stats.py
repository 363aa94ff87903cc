"""Tests for analysis.stats and analysis.ratings: hand-computed values, scipy cross-checks,
paper scenarios."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import stats as sps

from gsscli.tournament.analysis.ratings import bradley_terry, cross_table
from gsscli.tournament.analysis.stats import (
    ELO_PER_NAT,
    elo_difference,
    mean_ci_bootstrap,
    mean_ci_t,
    sign_test,
    summarize_pairing,
    wilcoxon_test,
    wilson_interval,
)

Z95 = 1.959963984540054  # norm.ppf(0.975)

# Paper, Table 1: 10 matches, A won all, mean goal difference 8.5.
TABLE1_DIFFS = np.array([9, 8, 10, 7, 9, 8, 9, 8, 10, 7])  # sum 85 -> mean 8.5
TABLE1_B = np.array([0, 1, 0, 0, 1, 0, 0, 2, 0, 1])
TABLE1_A = TABLE1_B + TABLE1_DIFFS


# --- Wilson -------------------------------------------------------------------------


def test_wilson_10_of_10() -> None:
    # p = 1: centre = (1 + z²/20)/(1 + z²/10), half = (z²/20)/(1 + z²/10)
    # -> lo = 1/(1 + z²/10) = 10/(10 + z²) ≈ 0.72246, hi = 1.
    lo, hi = wilson_interval(10, 10)
    assert lo == pytest.approx(10 / (10 + Z95**2))
    assert lo == pytest.approx(0.72246, abs=1e-5)
    assert hi == pytest.approx(1.0)


def test_wilson_7_of_10() -> None:
    # p = 0.7, n = 10, z² ≈ 3.8415: denom = 1.38415, centre = (0.7 + 0.19207)/1.38415
    # ≈ 0.64449, half = z/denom · sqrt(0.021 + 0.0096) ≈ 1.41601 · 0.17493 ≈ 0.24771
    # -> (0.39678, 0.89221).
    z2 = Z95**2
    denom = 1 + z2 / 10
    centre = (0.7 + z2 / 20) / denom
    half = Z95 / denom * math.sqrt(0.7 * 0.3 / 10 + z2 / 400)
    lo, hi = wilson_interval(7, 10)
    assert (lo, hi) == pytest.approx((centre - half, centre + half))
    assert (lo, hi) == pytest.approx((0.39678, 0.89221), abs=1e-5)


def test_wilson_draws_count_half_and_empty() -> None:
    # 6 wins + 2 draws of 10 is the same proportion as 7 of 10.
    assert wilson_interval(6 + 0.5 * 2, 10) == pytest.approx(wilson_interval(7, 10))
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


@given(st.integers(1, 500), st.floats(0.0, 1.0))
def test_wilson_contains_estimate_within_unit(n: int, frac: float) -> None:
    s = frac * n
    lo, hi = wilson_interval(s, n)
    assert 0.0 <= lo <= s / n + 1e-12
    assert s / n - 1e-12 <= hi <= 1.0


# --- t and bootstrap intervals -------------------------------------------------------


def test_mean_ci_t_hand() -> None:
    # x = 1..5: mean 3, s = sqrt(2.5), half = t_{4,0.975} · s / sqrt(5) ≈ 2.7764 · 0.7071.
    half = sps.t.ppf(0.975, 4) * math.sqrt(2.5) / math.sqrt(5)
    assert mean_ci_t([1, 2, 3, 4, 5]) == pytest.approx((3 - half, 3 + half))
    assert half == pytest.approx(1.96324, abs=1e-5)


def test_mean_ci_t_degenerate() -> None:
    assert all(math.isnan(v) for v in mean_ci_t([4.0]))
    assert mean_ci_t([2.0, 2.0, 2.0]) == (2.0, 2.0)


def test_bootstrap_deterministic_and_contains_mean() -> None:
    x = np.random.default_rng(123).normal(2.0, 3.0, size=25)
    first = mean_ci_bootstrap(x, np.random.default_rng(42))
    second = mean_ci_bootstrap(x, np.random.default_rng(42))
    other = mean_ci_bootstrap(x, np.random.default_rng(43))
    assert first == second
    assert first != other
    assert first[0] < x.mean() < first[1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_bootstrap_confidence_level_by_hand(seed: int) -> None:
    # 20 zeros and 20 ones: a resample's mean is Binomial(40, 1/2) / 40, whose CDF at
    # 13, 14, 15 is 0.019, 0.040, 0.077 (and symmetric at 26, 25, 24). So the 2.5 %
    # and 97.5 % points (95 %) are 14/40 and 26/40, the 5 % and 95 % points (90 %)
    # 15/40 and 25/40, each ≥ 4 standard errors of a 10 000-resample CDF from the edge.
    assert sps.binom.cdf([13, 14, 15], 40, 0.5) == pytest.approx([0.0192, 0.0403, 0.0769],
                                                                   abs=1e-4)
    x = [0.0] * 20 + [1.0] * 20
    assert mean_ci_bootstrap(x, np.random.default_rng(seed)) == (0.35, 0.65)
    assert mean_ci_bootstrap(x, np.random.default_rng(seed), confidence=0.95) == (0.35, 0.65)
    assert mean_ci_bootstrap(x, np.random.default_rng(seed), confidence=0.90) == (0.375, 0.625)
    # summarize_pairing reports the 95 % interval (here the units are the 0/1 diffs).
    s = summarize_pairing(np.array(x), np.zeros(40), rng=np.random.default_rng(seed))
    assert s.confidence == 0.95 and s.ci_bootstrap == (0.35, 0.65)


def test_bootstrap_constant_sample() -> None:
    assert mean_ci_bootstrap([5.0] * 6, np.random.default_rng(0)) == (5.0, 5.0)


# --- tests -----------------------------------------------------------------------


def test_sign_test_10_of_10() -> None:
    assert sign_test([1] * 10) == pytest.approx(2 * 0.5**10)
    assert 2 * 0.5**10 == 0.001953125
    # Zeros are dropped.
    assert sign_test([1] * 10 + [0, 0]) == pytest.approx(0.001953125)
    assert sign_test([0, 0, 0]) == 1.0


def _wilcoxon_by_enumeration(d: np.ndarray) -> float:
    """Exact two-sided signed-rank p-value: every one of the 2^m sign patterns of the
    ranks of the m non-zero |d| is equally likely under H0."""
    d = d[d != 0]
    ranks = sps.rankdata(np.abs(d))
    w = ranks[d > 0].sum()
    signs = (np.arange(2 ** d.size)[:, None] >> np.arange(d.size)) & 1
    w_all = signs @ ranks
    return min(1.0, 2.0 * min(np.mean(w_all <= w), np.mean(w_all >= w)))


def test_wilcoxon_by_hand() -> None:
    # d = 1, -2, 3, 4, 5: W- = 2. Sign patterns (of 32) with W- ≤ 2: {}, {1}, {2} -> 3;
    # two-sided p = 2 · 3/32 = 0.1875.
    assert wilcoxon_test([1, -2, 3, 4, 5]) == pytest.approx(0.1875)
    assert wilcoxon_test([-1, -2, -3, -4, -5]) == pytest.approx(2 / 32)
    # Zeros are dropped before ranking (zero_method="wilcox"): the same p-value.
    assert wilcoxon_test([0, 1, -2, 0, 3, 4, 5]) == pytest.approx(0.1875)


@pytest.mark.parametrize("n", [5, 7, 10, 12])
def test_wilcoxon_agrees_with_exact_enumeration(n: int) -> None:
    rng = np.random.default_rng(n)
    for _ in range(4):
        # Distinct magnitudes (no ties), random signs, and two zeros to drop.
        d = rng.permutation(np.arange(1, n + 1)) * rng.choice([-1, 1], n)
        d = np.concatenate([d, [0, 0]]).astype(float)
        assert wilcoxon_test(d) == pytest.approx(_wilcoxon_by_enumeration(d), rel=1e-9)


def _scipy_wilcoxon(d: np.ndarray) -> float:
    d = d[d != 0]
    return 1.0 if d.size == 0 else float(sps.wilcoxon(d, zero_method="wilcox").pvalue)


def test_wilcoxon_with_ties_is_scipys_p_value_exactly() -> None:
    # Goal differences tie: scipy then runs its exact permutation test (n <= 13), which
    # wilcoxon_test runs vectorised. The p-values must be scipy's to the bit, with ties,
    # zeros and half goals (paired units), up to n = 13 and past it (the normal approximation).
    rng = np.random.default_rng(2007)
    cases = [rng.integers(-4, 7, int(rng.integers(2, 12))).astype(float) for _ in range(40)]
    cases += [rng.integers(-8, 9, int(rng.integers(2, 12))) / 2.0 for _ in range(20)]
    cases += [np.array([3, 3, 1, 2, 2, -1, 4, 5, 3, 1, 2, 6], dtype=float),  # 12, ties
              np.array([2, 2, 1, 3, -1, 4, 2, 5, 1, 3, 2, 6, 7], dtype=float),  # 13, ties
              np.array([1, 1, 2, 3, -2, 4, 5, 1, 6, 2, 3, 7, 8, 2], dtype=float)]  # 14: approx
    for d in cases:
        assert wilcoxon_test(d) == _scipy_wilcoxon(d), d


def test_the_summary_imports_no_scipy_stats() -> None:
    # scipy.stats costs ~0.7 s of CPU to import, which a tournament's parent took from its
    # workers (docs/performance.md, "Thirteenth session"); scipy.special is enough.
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", "import sys, gsscli.tournament.summary\n"
                          "print(sorted(m for m in ('scipy.stats', 'scipy.sparse', "
                          "'scipy.optimize', 'scipy.special') if m in sys.modules))"],
                         capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "['scipy.special']"


# --- the same bits as scipy.stats ---------------------------------------------------
# The statistics are computed on scipy.special in scipy 1.17's own steps; these compare
# them with scipy.stats bit for bit (==, not approx) on many samples. An older scipy
# computed some of them in other steps (its bootstrap took np.percentile's quantiles).

SCIPY_1_17 = pytest.mark.skipif(
    tuple(int(v) for v in __import__("scipy").__version__.split(".")[:2]) < (1, 17),
    reason="the statistics follow scipy 1.17's steps; an older scipy.stats differs in bits")


def _samples(seed: int, count: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        n = int(rng.integers(1, 61))
        kind = rng.integers(3)
        if kind == 0:  # goal differences: many ties
            x = rng.integers(-6, 9, n).astype(float)
        elif kind == 1:  # pair means: halves
            x = rng.integers(-12, 17, n) / 2.0
        else:  # no ties
            x = rng.normal(1.0, 2.0, n)
        out.append(x)
    return out


@SCIPY_1_17
def test_t_interval_is_scipys_bit_for_bit() -> None:
    for x in _samples(1, 300):
        if x.size < 2 or np.std(x) == 0:
            continue
        for conf in (0.95, 0.9, 0.99, 0.5):
            lo, hi = sps.t.interval(conf, x.size - 1, loc=float(x.mean()), scale=sps.sem(x))
            assert mean_ci_t(x, conf) == (float(lo), float(hi))


@SCIPY_1_17
@pytest.mark.parametrize("seed", range(3))
def test_bca_bootstrap_is_scipys_bit_for_bit(seed: int) -> None:
    for i, x in enumerate(_samples(10 + seed, 40)):
        if np.all(x == x[0]):
            continue
        res = sps.bootstrap((x,), np.mean, n_resamples=2000, confidence_level=0.95,
                            method="BCa", vectorized=True, rng=np.random.default_rng(i))
        got = mean_ci_bootstrap(x, np.random.default_rng(i), n_resamples=2000)
        assert got == tuple(float(v) for v in res.confidence_interval), x


@SCIPY_1_17
def test_sign_test_is_binomtest_bit_for_bit() -> None:
    for m in range(1, 81):
        for k in range(m + 1):
            d = np.r_[np.ones(k), -np.ones(m - k)]
            assert sign_test(d) == sps.binomtest(k, m, 0.5).pvalue, (k, m)


@SCIPY_1_17
def test_wilcoxon_is_scipys_bit_for_bit() -> None:
    slow = 0  # scipy's permutation test (ties, at most 13) is a Python loop: a few suffice
    paths = set()
    for x in _samples(2, 400):
        d = x[x != 0]
        tied = np.unique(np.abs(d)).size < d.size
        if d.size == 0 or (tied and d.size <= 13 and (slow := slow + 1) > 12):
            continue
        paths.add("permutation" if tied and d.size <= 13 else "normal" if tied or d.size > 50
                  else "exact")
        assert wilcoxon_test(x) == _scipy_wilcoxon(d), d
    assert paths == {"permutation", "normal", "exact"}


def test_the_normal_quantile_is_scipys() -> None:
    from gsscli.tournament.analysis.common import _z

    for conf in (0.5, 0.8, 0.9, 0.95, 0.975, 0.99, 0.999, 1e-9, 1 - 1e-9):
        assert _z(conf) == float(sps.norm.ppf(0.5 + conf / 2.0))


def test_strong_connectivity_is_scipys() -> None:
    from scipy import sparse
    from scipy.sparse.csgraph import connected_components

    from gsscli.tournament.analysis.ratings import _strongly_connected

    rng = np.random.default_rng(5)
    seen = set()
    for _ in range(500):
        k = int(rng.integers(1, 7))
        w = rng.integers(0, 3, (k, k)) * (rng.random((k, k)) < 0.4)
        np.fill_diagonal(w, 0)
        n_comp, _ = connected_components(sparse.csr_array(w > 0), directed=True,
                                         connection="strong")
        assert _strongly_connected(w.astype(float)) is (int(n_comp) == 1), w
        seen.add(int(n_comp) == 1)
    assert seen == {True, False}


def test_wilcoxon_no_nonzero_is_one() -> None:
    assert wilcoxon_test([0, 0, 0]) == 1.0
    assert wilcoxon_test([]) == 1.0


# --- Elo -----------------------------------------------------------------------


def test_elo_values() -> None:
    assert elo_difference(0.5, 100).elo == pytest.approx(0.0)
    # s = 0.75: -400 log10(1/0.75 - 1) = -400 log10(1/3) = 400 log10 3 ≈ 190.85.
    est = elo_difference(0.75, 1000)
    assert est.elo == pytest.approx(400 * math.log10(3))
    assert est.elo == pytest.approx(190.85, abs=0.01)
    assert est.lo < est.elo < est.hi
    assert not est.clamped


def test_elo_perfect_record_is_clamped_and_finite() -> None:
    # s = 1, n = 10 -> clipped to 1 - 1/20 = 0.95 -> 400 log10(19) ≈ 511.5.
    est = elo_difference(1.0, 10)
    assert est.clamped
    assert est.elo == pytest.approx(400 * math.log10(19))
    assert all(math.isfinite(v) for v in (est.elo, est.lo, est.hi))
    assert est.lo < est.elo == est.hi
    # The clip is monotone: a worse record never gets a higher upper bound.
    assert elo_difference(0.9, 10).hi <= est.hi


# --- summarize_pairing -----------------------------------------------------------


def test_table1_unpaired_end_to_end() -> None:
    s = summarize_pairing(TABLE1_A, TABLE1_B, rng=np.random.default_rng(1))
    assert (s.n, s.n_units, s.wins, s.draws, s.losses) == (10, 10, 10, 0, 0)
    assert s.mean_diff == pytest.approx(8.5)
    assert s.goals_for - s.goals_against == 85
    assert s.win_rate == 1.0
    # 10 non-zero units -> Wilcoxon; all positive, so its exact p equals the sign test's.
    assert s.test_name == "wilcoxon"
    assert s.p_value == pytest.approx(0.001953125)
    assert s.p_sign == pytest.approx(0.001953125)
    assert s.ci_t[0] > 0.0
    assert s.ci_bootstrap[0] <= 8.5 <= s.ci_bootstrap[1]
    assert s.win_rate_ci == pytest.approx(wilson_interval(10, 10))
    assert s.elo_clamped


def test_table1_paired_design_uses_sign_test() -> None:
    # The same 10 matches as 5 seeds x 2 ends: 5 units < 10 -> sign test,
    # p = 2 · 0.5**5 = 0.0625, the smallest a 5-pair sign test can give.
    ids = np.repeat(np.arange(5), 2)
    s = summarize_pairing(TABLE1_A, TABLE1_B, pair_ids=ids, rng=np.random.default_rng(1))
    assert (s.n, s.n_units, s.paired) == (10, 5, True)
    assert s.test_name == "sign"
    assert s.p_value == pytest.approx(0.0625)
    assert s.ci_t[0] > 0.0


def test_pair_ids_use_per_pair_means() -> None:
    # 10 seeds; A wins one end 3-0 and loses the other 0-1. Per match: 10 W, 10 L, the
    # sign test sees 10+ / 10- -> p = 1. Per pair the mean difference is always +1:
    # 10 of 10 positive -> p = 2 · 0.5**10, and the t interval is the point (1, 1).
    goals_a = np.tile([3, 0], 10)
    goals_b = np.tile([0, 1], 10)
    rng = np.random.default_rng(0)
    unpaired = summarize_pairing(goals_a, goals_b, rng=rng)
    assert unpaired.p_sign == pytest.approx(1.0)
    # Ids need not be contiguous integers.
    ids = [f"seed{i}" for i in range(10) for _ in range(2)][::-1]
    paired = summarize_pairing(goals_a, goals_b, pair_ids=ids, rng=rng)
    assert (paired.wins, paired.losses, paired.n, paired.n_units) == (10, 10, 20, 10)
    assert paired.p_sign == pytest.approx(0.001953125)
    assert paired.p_wilcoxon == pytest.approx(0.001953125)
    assert paired.ci_t == (1.0, 1.0)
    assert paired.ci_bootstrap == (1.0, 1.0)
    assert paired.mean_diff == pytest.approx(unpaired.mean_diff)


def test_summary_deterministic_and_json() -> None:
    ids = [0, 0, 1, 1]
    a = summarize_pairing([2, 1, 0, 3], [1, 1, 2, 0], pair_ids=ids, rng=np.random.default_rng(7))
    b = summarize_pairing([2, 1, 0, 3], [1, 1, 2, 0], pair_ids=ids, rng=np.random.default_rng(7))
    assert a == b
    one = summarize_pairing([1], [0], rng=np.random.default_rng(7))
    d = one.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["ci_t"] == [None, None]
    assert isinstance(d["wins"], int) and isinstance(d["elo"], float)


def test_summary_rejects_bad_input() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError):
        summarize_pairing([1, 2], [0], rng=rng)
    with pytest.raises(ValueError):
        summarize_pairing([], [], rng=rng)
    with pytest.raises(ValueError):
        summarize_pairing([1, 2], [0, 0], pair_ids=[0], rng=rng)


# --- Bradley–Terry and cross tables ---------------------------------------------------


def test_bt_two_teams_three_of_four() -> None:
    # MLE: pi_A / pi_B = 3 -> rating diff = 400/ln10 · ln 3 = 400 log10 3.
    # Information: n p q = 4 · 0.75 · 0.25 = 0.75 on the Laplacian [[1,-1],[-1,1]];
    # its pseudo-inverse gives var(theta_A) = 1/(4 · 0.75) = 1/3.
    bt = bradley_terry(["A", "B"], np.array([[0, 3], [1, 0]]))
    assert bt.rating[0] - bt.rating[1] == pytest.approx(400 * math.log10(3), abs=1e-6)
    assert sum(bt.rating) == pytest.approx(0.0, abs=1e-9)
    assert bt.se[0] == pytest.approx(ELO_PER_NAT * math.sqrt(1 / 3))
    assert bt.converged and not bt.regularized
    assert bt.rating_lo[0] < bt.rating[0] < bt.rating_hi[0]


def test_bt_transitive_order() -> None:
    wins = np.array([[0, 3, 3], [1, 0, 3], [1, 1, 0]], dtype=float)
    bt = bradley_terry(["A", "B", "C"], wins)
    assert bt.rating[0] > bt.rating[1] > bt.rating[2]
    assert not bt.regularized


def test_bt_won_everything_is_finite_and_flagged() -> None:
    # A beat B and C 4-0; B and C drew each other twice (1 win each as halves).
    wins = np.array([[0, 4, 4], [0, 0, 1], [0, 1, 0]], dtype=float)
    bt = bradley_terry(["A", "B", "C"], wins)
    assert bt.regularized and bt.converged
    assert all(math.isfinite(v) for v in bt.rating + bt.rating_lo + bt.rating_hi)
    assert bt.rating[0] > bt.rating[1] == pytest.approx(bt.rating[2])
    json.dumps(bt.to_dict(), allow_nan=False)


def test_cross_table_shapes_and_bt_input() -> None:
    teams = ["A", "B", "C"]
    results = [("A", "B", 3, 1), ("B", "A", 2, 2), ("C", "A", 0, 1), ("B", "C", 0, 2)]
    ct = cross_table(teams, results)
    np.testing.assert_array_equal(ct.wins, [[0, 1, 1], [0, 0, 0], [0, 1, 0]])
    np.testing.assert_array_equal(ct.draws, [[0, 1, 0], [1, 0, 0], [0, 0, 0]])
    np.testing.assert_array_equal(ct.losses, ct.wins.T)
    # A vs B: 3-1 and 2-2 -> A scored 5, B scored 3; A vs C 1-0; B vs C 0-2.
    np.testing.assert_array_equal(ct.goals, [[0, 5, 1], [3, 0, 0], [0, 2, 0]])
    np.testing.assert_array_equal(ct.goal_diff, -ct.goal_diff.T)
    assert ct.goal_diff[0, 1] == 2
    np.testing.assert_array_equal(ct.bt_wins, [[0, 1.5, 1], [0.5, 0, 0], [0, 1, 0]])
    json.dumps(ct.to_dict())
    # A lost no match, but the 2-2 draw is half a win for B: A->C->B->A is a cycle
    # of (partial) wins, so the MLE is finite without the prior.
    assert not bradley_terry(teams, ct.bt_wins).regularized
    assert bradley_terry(teams, ct.wins).regularized  # without draws A won everything
    with pytest.raises(KeyError):
        cross_table(teams, [("A", "Z", 1, 0)])
    with pytest.raises(ValueError):
        cross_table(teams, [("A", "A", 1, 0)])


def test_bt_solves_score_equations() -> None:
    # At the MLE each team's wins equal its expected wins: W_i = sum_j n_ij P(i beats j).
    wins = np.array([[0, 5, 2, 7], [3, 0, 4, 1.5], [6, 2, 0, 3], [1, 4.5, 5, 0]])
    bt = bradley_terry(["A", "B", "C", "D"], wins)
    theta = np.array(bt.log_strength)
    p = 1 / (1 + np.exp(theta[None, :] - theta[:, None]))
    expected = ((wins + wins.T) * p).sum(axis=1)  # diagonal of wins is 0
    np.testing.assert_allclose(expected, wins.sum(axis=1), rtol=1e-8)
    assert not bt.regularized


def test_cross_table_empty_results() -> None:
    ct = cross_table(["A", "B"], iter([]))
    assert ct.wins.shape == (2, 2)
    assert not ct.wins.any()
