"""Pentanomial counts, score and Elo of paired matches, against hand counts and scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as sps

from gsscli.tournament.analysis.pentanomial import (
    PENTANOMIAL_VALUES,
    elo_of_score,
    pentanomial,
    score_elo,
)
from gsscli.tournament.analysis.stats import summarize_pairing

# Seven seeds, (end 1, end 2) from A's view: WW, WD, DW, WL, LW, DD, LD.
_SCORE = {"W": (2, 0), "D": (1, 1), "L": (0, 3)}
_PAIRS = ["WW", "WD", "DW", "WL", "LW", "DD", "LD"]
GOALS_A = [_SCORE[r][0] for p in _PAIRS for r in p]
GOALS_B = [_SCORE[r][1] for p in _PAIRS for r in p]


def test_counts_of_hand_made_pairs() -> None:
    # The first seven pairs above: WW, WD, DW, WL, LW, DD, LD -> LL 0, LD 1,
    # DD+WL 3, WD 2, WW 1.
    s = summarize_pairing(GOALS_A, GOALS_B, pair_ids=np.repeat(np.arange(7), 2),
                          rng=np.random.default_rng(0))
    assert s.pentanomial == (0, 1, 3, 2, 1)
    assert s.trinomial == (3, 5, 6)  # per match: L, D, W
    assert s.score_model == "pentanomial"


def test_a_pair_missing_a_match_is_left_out() -> None:
    ids = [0, 0, 1, 1, 2]
    s = summarize_pairing([1, 1, 0, 0, 5], [0, 0, 1, 1, 0], pair_ids=ids,
                          rng=np.random.default_rng(0))
    assert s.pentanomial == (1, 0, 0, 0, 1)
    assert s.score == pytest.approx(0.5)


def test_score_and_interval_against_scipy_normal() -> None:
    rng = np.random.default_rng(3)
    pair = rng.choice(PENTANOMIAL_VALUES, size=40, p=[0.05, 0.1, 0.3, 0.3, 0.25])
    est = score_elo(pair, PENTANOMIAL_VALUES)
    counts = np.array(pentanomial(pair))
    values = np.array(PENTANOMIAL_VALUES)
    mean = float((counts * values).sum() / 40)
    var = float((counts * (values - mean) ** 2).sum() / 40)  # per pair, as fastchess
    lo, hi = sps.norm.interval(0.95, loc=mean, scale=math.sqrt(var / 40))
    assert est.score == pytest.approx(mean)
    assert (est.score_lo, est.score_hi) == pytest.approx((lo, hi))
    assert est.elo == pytest.approx(-400 * math.log10(1 / mean - 1))
    assert (est.elo_lo, est.elo_hi) == pytest.approx((elo_of_score(lo), elo_of_score(hi)))
    assert est.interval == "two-sided"


def test_pairs_narrow_the_interval_when_ends_agree() -> None:
    # Ends agree (WW or LL): per pair the spread is that of the matches, but there
    # are half as many units; with the ends disagreeing (WL) the pair variance is 0
    # around 0.5 and the pentanomial interval is far narrower than the trinomial one.
    ids = np.repeat(np.arange(20), 2)
    a, b = np.tile([1, 0], 20), np.tile([0, 1], 20)
    paired = summarize_pairing(a, b, pair_ids=ids, rng=np.random.default_rng(0))
    unpaired = summarize_pairing(a, b, rng=np.random.default_rng(0))
    assert paired.pentanomial == (0, 0, 20, 0, 0)
    assert unpaired.score_ci[0] < 0.4
    # Zero variance at 0.5: a point interval (no perfect record).
    assert paired.score_ci == pytest.approx((0.5, 0.5))


def test_a_perfect_record_gets_a_labelled_one_sided_bound() -> None:
    ids = np.repeat(np.arange(10), 2)
    s = summarize_pairing(np.full(20, 5), np.zeros(20), pair_ids=ids,
                          rng=np.random.default_rng(0))
    assert s.pentanomial == (0, 0, 0, 0, 10)
    assert s.elo_interval == "one-sided lower"
    lo, hi = s.elo_ci
    # P(10 of 10 WW | s) <= s**10: the bound solves s**10 = 0.05.
    assert lo == pytest.approx(elo_of_score(0.05 ** (1 / 10)))
    assert hi == math.inf and lo < s.elo
    assert s.to_dict()["elo_ci"] == [pytest.approx(lo), None]
    null = summarize_pairing(np.zeros(20), np.full(20, 5), pair_ids=ids,
                             rng=np.random.default_rng(0))
    assert null.elo_interval == "one-sided upper" and null.elo_ci[0] == -math.inf
    assert null.elo_ci[1] == pytest.approx(-lo)


def test_pentanomial_refuses_pairs_of_other_sizes() -> None:
    with pytest.raises(ValueError):
        pentanomial([1 / 3])
