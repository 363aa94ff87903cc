r"""Score and Elo of paired matches: the pentanomial model of chess-engine testing.

In the paired design each seed is played twice, ends swapped. The two matches of a
seed are not independent (the seed favours one side on both ends), so the unit is
the *pair*: its score is the mean of its two match scores (win 1, draw ½, loss 0),
one of five values ``0, ¼, ½, ¾, 1``. The pentanomial counts are the number of
pairs at each value, in the order

    ``LL``, ``LD`` (a loss and a draw, either end), ``DD + WL`` (two draws, or a win
    and a loss), ``WD``, ``WW``

— exactly fastchess's, OpenBench's and fishtest's ``pentanomial``. The score is the
mean pair score, its variance the empirical variance *of pair scores*; a trinomial
model (the three match results treated as independent) ignores that the two ends
of a seed agree more often than chance and over-states the variance.

Without pairing (``paired: false``) every match is its own unit and the model is
the trinomial one: counts ``L``, ``D``, ``W`` at scores ``0, ½, 1``.

Intervals are the normal approximation every one of those tools uses:
:math:`\hat s \pm z\,\hat\sigma/\sqrt N`, mapped through the logistic Elo
:math:`-400\log_{10}(1/s - 1)`. A perfect (or null) record has
:math:`\hat\sigma = 0` and an infinite Elo: it gets a *one-sided* bound instead,
labelled as such (see :func:`score_elo`).

References
----------
.. [5] M. Van den Bergh, "Comments on normalized Elo", and the fishtest
   statistics notes, http://hardy.uhasselt.be/Fishtest/ (pentanomial model, GSPRT).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from gsscli.tournament.analysis.common import _ToDict, _z

__all__ = ["PENTANOMIAL_LABELS", "ScoreElo", "elo_of_score", "pair_scores", "pentanomial",
           "score_elo", "score_of_elo", "trinomial"]

#: The five classes of a seed pair, in the order of ``pentanomial``.
PENTANOMIAL_LABELS = ("LL", "LD", "DD+WL", "WD", "WW")


def elo_of_score(s: float) -> float:
    """Logistic Elo of an expected score ``s`` in [0, 1]; ±inf at the ends."""
    if s <= 0.0:
        return -math.inf
    if s >= 1.0:
        return math.inf
    return -400.0 * math.log10(1.0 / s - 1.0)


def score_of_elo(elo: float) -> float:
    """Return the expected score of a logistic Elo difference, :math:`1/(1 + 10^{-E/400})`."""
    return 1.0 / (1.0 + 10.0 ** (-elo / 400.0))


def match_scores(goals_a: ArrayLike, goals_b: ArrayLike) -> np.ndarray:
    """Per match: 1 a win of A, ½ a draw, 0 a loss."""
    d = np.asarray(goals_a, dtype=np.float64) - np.asarray(goals_b, dtype=np.float64)
    return np.asarray(0.5 * (np.sign(d) + 1.0), dtype=np.float64)


def pair_scores(scores: ArrayLike, pair_ids: ArrayLike) -> np.ndarray:
    """Mean match score per pair, pairs in the sorted order of their ids."""
    s = np.asarray(scores, dtype=np.float64).ravel()
    ids = np.asarray(pair_ids).ravel()
    if ids.shape != s.shape:
        raise ValueError(f"pair_ids has {ids.size} entries for {s.size} matches")
    _, inverse = np.unique(ids, return_inverse=True)
    return np.asarray(np.bincount(inverse, weights=s) / np.bincount(inverse), dtype=np.float64)


def pentanomial(pair_score: ArrayLike) -> tuple[int, int, int, int, int]:
    """Count the pairs scoring 0, ¼, ½, ¾, 1: (LL, LD, DD+WL, WD, WW).

    ``pair_score`` holds the mean score of each two-match pair; a pair of any other
    size (or a score off the quarter grid) raises ``ValueError``.
    """
    q = np.asarray(pair_score, dtype=np.float64).ravel() * 4.0
    k = np.rint(q)
    if not np.allclose(q, k) or ((k < 0) | (k > 4)).any():
        raise ValueError("pentanomial counts need pairs of exactly two matches")
    c = np.bincount(k.astype(np.int64), minlength=5)
    return (int(c[0]), int(c[1]), int(c[2]), int(c[3]), int(c[4]))


def trinomial(scores: ArrayLike) -> tuple[int, int, int]:
    """Count the matches lost, drawn, won: (L, D, W)."""
    k = np.rint(np.asarray(scores, dtype=np.float64).ravel() * 2.0).astype(np.int64)
    c = np.bincount(k, minlength=3)
    return (int(c[0]), int(c[1]), int(c[2]))


@dataclass(frozen=True)
class ScoreElo(_ToDict):
    """Score and logistic Elo (A minus B) of ``n`` units with their interval.

    ``interval`` says what ``(lo, hi)`` is: ``"two-sided"`` (the normal interval),
    ``"one-sided lower"`` (a perfect record: ``hi`` is +inf, ``lo`` a one-sided bound
    at ``confidence``) or ``"one-sided upper"`` (a null record). ``elo`` is the
    estimate; for a perfect or null record it is the clipped score
    :math:`1 - 1/(2N)` (resp. :math:`1/(2N)`, as if half a unit had gone the other
    way) and ``clipped`` is set — the interval is never clipped.
    """

    model: str
    counts: tuple[int, ...]
    n: int
    score: float
    score_sd: float
    score_lo: float
    score_hi: float
    elo: float
    elo_lo: float
    elo_hi: float
    interval: str
    clipped: bool
    confidence: float


def score_elo(unit_scores: Sequence[float] | np.ndarray, values: Sequence[float],
              confidence: float = 0.95) -> ScoreElo:
    r"""Score and Elo from per-unit scores (pair scores or match scores).

    ``values`` are the possible unit scores (five for pentanomial, three for
    trinomial); the model's name follows from their number. With :math:`N` units,
    mean :math:`\hat s` and per-unit variance :math:`\hat\sigma^2 = \frac1N\sum
    (s_i - \hat s)^2` (the multinomial MLE, as in fastchess), the interval is
    :math:`\hat s \pm z\,\hat\sigma/\sqrt N`, clipped to [0, 1] (an end at 0 or 1 is
    an infinite Elo).

    A perfect record (every unit at the top score) has :math:`\hat\sigma = 0`; the
    probability of it is at most :math:`p_{\mathrm{top}}^N \le s^N`, so
    :math:`s \ge (1-c)^{1/N}` is a one-sided bound at confidence :math:`c`, and the
    upper end is +inf; likewise a null record gets an upper bound
    :math:`1 - (1-c)^{1/N}`.
    """
    s = np.asarray(unit_scores, dtype=np.float64).ravel()
    model = {5: "pentanomial", 3: "trinomial"}[len(values)]
    grid = np.asarray(values, dtype=np.float64)
    k = np.rint(s * (len(values) - 1)).astype(np.int64)
    counts = tuple(int(c) for c in np.bincount(k, minlength=len(values))) if s.size else \
        (0,) * len(values)
    n = int(s.size)
    if n == 0:
        nan = math.nan
        return ScoreElo(model, counts, 0, nan, nan, nan, nan, nan, nan, nan, "two-sided",
                        False, confidence)
    mean = float(s.mean())
    sd = float(s.std())  # ddof=0: the multinomial MLE of the per-unit variance
    top, bottom = float(grid.max()), float(grid.min())
    eps = 0.5 / n
    if mean >= top:
        _z(confidence)
        lo = (1.0 - confidence) ** (1.0 / n)
        return ScoreElo(model, counts, n, mean, sd, lo, 1.0, elo_of_score(1.0 - eps),
                        elo_of_score(lo), math.inf, "one-sided lower", True, confidence)
    if mean <= bottom:
        _z(confidence)
        hi = 1.0 - (1.0 - confidence) ** (1.0 / n)
        return ScoreElo(model, counts, n, mean, sd, 0.0, hi, elo_of_score(eps),
                        -math.inf, elo_of_score(hi), "one-sided upper", True, confidence)
    half = _z(confidence) * sd / math.sqrt(n)
    lo, hi = max(0.0, mean - half), min(1.0, mean + half)
    return ScoreElo(model, counts, n, mean, sd, lo, hi, elo_of_score(mean), elo_of_score(lo),
                    elo_of_score(hi), "two-sided", False, confidence)


PENTANOMIAL_VALUES = (0.0, 0.25, 0.5, 0.75, 1.0)
TRINOMIAL_VALUES = (0.0, 0.5, 1.0)
