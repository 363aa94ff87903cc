"""Holm's adjusted p-values (hand-computed, and a brute-force definition), p_holm in a
round robin's summary, and Bradley–Terry differences against an independent fit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import optimize

from gsscli.tournament.analysis.multiple import holm
from gsscli.tournament.analysis.ratings import bradley_terry
from gsscli.tournament.plan import PairingPlan, TournamentPlan
from gsscli.tournament.summary import summarize


def test_holm_hand_computed() -> None:
    # Sorted: 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, 0.04·1 = 0.04 -> max 0.06.
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])
    assert holm([None, 0.02, float("nan")]) == [None, pytest.approx(0.02), None]


def _holm_brute(p: list[float]) -> list[float]:
    # Closed testing with Bonferroni: adj_i = max over j ranked at or before i of
    # min(1, (m - rank_j) p_j), ranks from 0 in ascending order (stable).
    m = len(p)
    order = sorted(range(m), key=lambda i: (p[i], i))
    rank = {i: r for r, i in enumerate(order)}
    return [max(min(1.0, (m - rank[j]) * p[j]) for j in range(m) if rank[j] <= rank[i])
            for i in range(m)]


@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=12))
def test_holm_equals_its_definition(p: list[float]) -> None:
    assert holm(p) == pytest.approx(_holm_brute(p))


def _record(plan: TournamentPlan, pairing: int, match: int, score: tuple[int, int]) -> dict:
    spec = plan.spec(pairing, match)
    p = plan.pairings[pairing]
    return {"pairing": pairing, "match": match, "unit": spec.unit, "seed": spec.seed,
            "swap_ends": spec.swap_ends, "teams": list(p.teams),
            "strategies": list(p.strategies), "score": list(score), "stats": {}}


def test_round_robin_summary_has_holm_p_values() -> None:
    teams = ("A", "B", "C")
    pairs = [("A", "B"), ("A", "C"), ("B", "C")]
    plan = TournamentPlan("rr", 1, True, True, teams, tuple(
        PairingPlan(i, p, ("x", "y"), 24, None) for i, p in enumerate(pairs)))
    rng = np.random.default_rng(5)
    margin = {0: 1, 1: 2, 2: 0}
    records = {}
    for i in range(3):
        for m in range(24):
            a = int(rng.integers(0, 3)) + margin[i]
            records[(i, m)] = _record(plan, i, m, (a, int(rng.integers(0, 3))))
    s = summarize(plan, records)
    raw = [p["summary"]["p_value"] for p in s["pairings"]]
    assert [p["summary"]["p_holm"] for p in s["pairings"]] == pytest.approx(holm(raw))
    assert all(p["summary"]["p_holm"] >= r for p, r in zip(s["pairings"], raw, strict=True))
    bt = s["bradley_terry"]
    assert len(bt["covariance"]) == 3 and len(bt["differences"]) == 3


def _bt_reference_se(wins: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Independent fit: theta_0 fixed at 0, scipy minimisation, and the observed
    information by finite differences of the log-likelihood; the variance of
    theta_i - theta_0 is then the inverse's diagonal (Elo scale)."""
    k = wins.shape[0]

    def nll(free: np.ndarray) -> float:
        th = np.concatenate([[0.0], free])
        d = th[:, None] - th[None, :]
        return float(-(wins * (d - np.logaddexp(0.0, d))).sum())

    res = optimize.minimize(nll, np.zeros(k - 1), method="BFGS", options={"gtol": 1e-10})
    h, x0 = 1e-4, res.x
    hess = np.zeros((k - 1, k - 1))
    for i in range(k - 1):
        for j in range(k - 1):
            e_i, e_j = np.eye(k - 1)[i] * h, np.eye(k - 1)[j] * h
            hess[i, j] = (nll(x0 + e_i + e_j) - nll(x0 + e_i - e_j) - nll(x0 - e_i + e_j)
                          + nll(x0 - e_i - e_j)) / (4 * h * h)
    scale = 400 / math.log(10)
    return scale * x0, scale * np.sqrt(np.diag(np.linalg.inv(hess)))


def test_bradley_terry_differences_against_an_independent_fit() -> None:
    wins = np.array([[0, 7, 9], [4, 0, 6], [2, 5, 0]], dtype=float)
    bt = bradley_terry(["A", "B", "C"], wins)
    ref_diff, ref_se = _bt_reference_se(wins)  # theta_i - theta_A for i = B, C
    got = {(d["a"], d["b"]): d for d in bt.differences}
    for i, team in enumerate(["B", "C"]):
        d = got[("A", team)]
        assert d["diff"] == pytest.approx(-ref_diff[i], rel=1e-4)
        assert d["se"] == pytest.approx(ref_se[i], rel=1e-3)
        assert d["lo"] < d["diff"] < d["hi"]
    cov = np.array(bt.covariance)
    assert np.allclose(cov, cov.T) and np.allclose(cov.sum(axis=1), 0.0, atol=1e-6)
