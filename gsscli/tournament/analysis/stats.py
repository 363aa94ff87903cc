"""Statistics for tournaments: intervals, paired tests and Elo differences.

Pure functions over match scores; no I/O. A *pairing* is team A vs team B over ``n``
matches. In the default paired design every seed is played twice with ends swapped,
so the two matches of a seed share a ``pair_id`` and are not independent: tests and
intervals then use one unit per pair (the mean goal difference of its matches).
Ratings of many teams (cross tables, Bradley–Terry) are in :mod:`.ratings`.

References
----------
.. [1] E. B. Wilson, "Probable inference, the law of succession, and statistical
   inference", JASA 22 (1927) 209–212.
.. [2] B. Efron, R. Tibshirani, *An Introduction to the Bootstrap*, Chapman & Hall, 1993.
.. [3] A. E. Elo, *The Rating of Chessplayers, Past and Present*, Arco, 1978.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from gsscli.tournament.analysis.common import (  # noqa: F401  (re-exported)
    ELO_PER_NAT,
    FloatArray,
    _jsonable,
    _ToDict,
    _z,
)
from gsscli.tournament.analysis.pentanomial import (
    PENTANOMIAL_VALUES,
    TRINOMIAL_VALUES,
    ScoreElo,
    pair_scores,
    pentanomial,
    score_elo,
)
from gsscli.tournament.analysis.scipy_steps import (  # noqa: F401  (re-exported)
    WILCOXON_PERMUTATION_MAX,
    bca_interval,
    binomtest_half,
    t_interval,
    wilcoxon_p,
)

#: Below this many units (matches or pairs) with a non-zero difference, the sign test
#: rather than the Wilcoxon test gives a pairing's primary p-value.
WILCOXON_MIN_UNITS = 10
#: Below this many units the t interval is a pairing's default interval of the mean
#: goal difference (``ci``); from it on, the BCa bootstrap.
T_INTERVAL_BELOW = 20


def wilson_interval(successes: float, n: int, confidence: float = 0.95) -> tuple[float, float]:
    r"""Wilson score interval for a binomial proportion [1]_.

    Draws count as half a win when the caller passes ``successes = wins + 0.5 * draws``;
    the formula takes fractional successes unchanged. With :math:`\hat p = s/n`:

    .. math::

        \frac{\hat p + z^2/(2n)}{1 + z^2/n} \pm
        \frac{z}{1 + z^2/n}\sqrt{\frac{\hat p(1-\hat p)}{n} + \frac{z^2}{4n^2}}

    ``n == 0`` gives the uninformative ``(0.0, 1.0)``.
    """
    if n < 0 or not 0.0 <= successes <= n:
        raise ValueError(f"need 0 <= successes <= n, got successes={successes}, n={n}")
    if n == 0:
        return 0.0, 1.0
    z = _z(confidence)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def mean_ci_t(x: ArrayLike, confidence: float = 0.95) -> tuple[float, float]:
    r"""Return the Student-t interval of the mean.

    :math:`\bar x \pm t_{n-1,\,1-\alpha/2}\, s/\sqrt n` (``scipy.stats.t.interval``
    with the standard error ``scipy.stats.sem``).

    Fewer than two values give ``(nan, nan)`` (no variance estimate); zero sample
    variance gives the degenerate ``(mean, mean)``.
    """
    a = np.asarray(x, dtype=np.float64).ravel()
    _z(confidence)
    if a.size < 2:
        return math.nan, math.nan
    return t_interval(a, confidence)


def mean_ci_bootstrap(
    x: ArrayLike,
    rng: np.random.Generator,
    n_resamples: int = 10_000,
    confidence: float = 0.95,
) -> tuple[float, float]:
    """BCa bootstrap interval of the mean [2]_ (``scipy.stats.bootstrap``, ``method="BCa"``).

    The bias-corrected and accelerated interval corrects the percentile interval's
    under-coverage of skewed means at small samples. The resamples come from
    ``rng`` alone, so the result depends only on its state (memory about
    ``8 * n_resamples * n`` bytes). An empty sample gives ``(nan, nan)``; a constant
    one (the bootstrap distribution is a point) the degenerate ``(mean, mean)``.

    Computed as scipy 1.17's ``bootstrap`` computes it, from the same draws of ``rng``,
    on scipy.special alone: the same bits (tests/tournament/test_stats.py), without the
    ~0.7 s import of scipy.stats (docs/performance.md, "Thirteenth session").
    """
    a = np.asarray(x, dtype=np.float64).ravel()
    _z(confidence)
    if a.size == 0:
        return math.nan, math.nan
    if np.all(a == a[0]):
        return float(a[0]), float(a[0])
    return bca_interval(a, rng, n_resamples, confidence)


def _nonzero(diffs: ArrayLike) -> FloatArray:
    d = np.asarray(diffs, dtype=np.float64).ravel()
    return d[d != 0.0]


def sign_test(diffs: ArrayLike) -> float:
    r"""Two-sided exact binomial sign test of :math:`P(d > 0) = 1/2`; zeros are dropped.

    With :math:`k` positives among :math:`m` non-zero differences the p-value is
    ``scipy.stats.binomtest(k, m, 0.5).pvalue``; e.g. 10 of 10 gives
    :math:`2 \cdot 2^{-10}`. No non-zero difference gives ``1.0``.
    """
    d = _nonzero(diffs)
    if d.size == 0:
        return 1.0
    return binomtest_half(int((d > 0).sum()), int(d.size))


def wilcoxon_test(diffs: ArrayLike) -> float:
    """Two-sided Wilcoxon signed-rank p-value (``scipy.stats.wilcoxon``).

    ``zero_method="wilcox"``: zero differences are dropped before ranking. If no
    difference is non-zero there is no evidence either way and the p-value is ``1.0``.

    scipy 1.17's three ways, in its steps: with tied magnitudes and at most
    :data:`WILCOXON_PERMUTATION_MAX` differences (goal differences tie often), the exact
    permutation test over all sign patterns, vectorised (scipy's own call evaluates the
    statistic once per pattern in Python, 0.2 s for 10 differences and 1.5 s for 13);
    without ties and at most 50, the exact null distribution; otherwise the normal
    approximation with the tie correction. The same p-values, bit for bit
    (tests/tournament/test_stats.py), without importing scipy.stats.
    """
    d = _nonzero(diffs)
    if d.size == 0:
        return 1.0
    return wilcoxon_p(d)


@dataclass(frozen=True)
class EloEstimate(_ToDict):
    """Elo difference (A minus B) with its interval; ``clamped`` if a rate was clipped."""

    elo: float
    lo: float
    hi: float
    clamped: bool


def _elo(s: float) -> float:
    return -400.0 * math.log10(1.0 / s - 1.0)


def elo_difference(score_rate: float, n: int, confidence: float = 0.95) -> EloEstimate:
    r"""Elo difference implied by a score rate :math:`s` (wins + draws/2 per game) [3]_.

    .. math::

        \Delta_{\mathrm{Elo}} = -400 \log_{10}\left(\frac{1}{s} - 1\right)

    The interval is the Wilson interval of :math:`s` over ``n`` games mapped through
    the same (monotone) formula. A perfect or null record has an infinite Elo, so
    :math:`s` and both interval ends are clipped into :math:`[1/(2n),\, 1 - 1/(2n)]`
    — as if half a game had gone the other way — and ``clamped`` is set. The clip
    is monotone, so a better record never gets a lower bound. ``n == 0`` gives NaNs.
    """
    if n <= 0:
        return EloEstimate(math.nan, math.nan, math.nan, False)
    lo, hi = wilson_interval(score_rate * n, n, confidence)
    eps = 0.5 / n
    raw = (score_rate, lo, hi)
    s_c, lo_c, hi_c = (min(max(v, eps), 1.0 - eps) for v in raw)
    clamped = (s_c, lo_c, hi_c) != raw
    return EloEstimate(_elo(s_c), _elo(lo_c), _elo(hi_c), clamped)


@dataclass(frozen=True)
class PairingSummary(_ToDict):
    """Summary of A vs B; counts and goals per match, tests and intervals per unit.

    A *unit* is a match, or a pair of ends-swapped matches when ``paired``.
    ``test_name`` is ``"wilcoxon"`` or ``"sign"`` and names the test behind ``p_value``.
    ``ci`` is the default interval of the mean goal difference, the one named by
    ``ci_method`` (``"t"`` below :data:`T_INTERVAL_BELOW` units, else ``"bootstrap"``).

    ``score``, ``elo`` and their intervals come from the ``score_model``: the
    pentanomial counts of complete pairs when paired (``pentanomial``: LL, LD,
    DD+WL, WD, WW), the trinomial counts of matches otherwise (``trinomial``: L, D,
    W, always per match) — see :mod:`.pentanomial`. ``elo_interval`` says whether
    ``elo_ci`` is two-sided or a one-sided bound (a perfect or null record, whose
    other end is infinite, ``None`` in JSON); ``elo_clamped``: the record was
    perfect or null and ``elo`` is the clipped estimate (half a unit the other way).
    """

    n: int
    n_units: int
    paired: bool
    wins: int
    draws: int
    losses: int
    goals_for: int
    goals_against: int
    mean_diff: float
    ci: tuple[float, float]
    ci_method: str
    ci_t: tuple[float, float]
    ci_bootstrap: tuple[float, float]
    win_rate: float
    win_rate_ci: tuple[float, float]
    p_wilcoxon: float
    p_sign: float
    p_value: float
    test_name: str
    score_model: str
    pentanomial: tuple[int, int, int, int, int] | None
    trinomial: tuple[int, int, int]
    score: float
    score_ci: tuple[float, float]
    elo: float
    elo_ci: tuple[float, float]
    elo_interval: str
    elo_clamped: bool
    confidence: float


def _unit_means(values: FloatArray, pair_ids: ArrayLike) -> FloatArray:
    ids = np.asarray(pair_ids).ravel()
    if ids.shape != values.shape:
        raise ValueError(f"pair_ids has {ids.size} entries for {values.size} matches")
    _, inverse = np.unique(ids, return_inverse=True)
    sums = np.bincount(inverse, weights=values)
    counts = np.bincount(inverse)
    return np.asarray(sums / counts, dtype=np.float64)


def _score_model(diff: FloatArray, pair_ids: ArrayLike | None,
                 confidence: float) -> tuple[ScoreElo, tuple[int, int, int, int, int] | None]:
    scores = 0.5 * (np.sign(diff) + 1.0)
    if pair_ids is None:
        return score_elo(scores, TRINOMIAL_VALUES, confidence), None
    ids = np.asarray(pair_ids).ravel()
    _, inverse, sizes = np.unique(ids, return_inverse=True, return_counts=True)
    whole = sizes[inverse] == 2  # a pair missing a match is left out of the model
    ps = pair_scores(scores[whole], ids[whole]) if whole.any() else np.zeros(0)
    return score_elo(ps, PENTANOMIAL_VALUES, confidence), pentanomial(ps)


def summarize_pairing(
    goals_a: ArrayLike,
    goals_b: ArrayLike,
    *,
    pair_ids: ArrayLike | None = None,
    rng: np.random.Generator,
    confidence: float = 0.95,
) -> PairingSummary:
    r"""Summarise one pairing from A's point of view.

    ``goals_a`` and ``goals_b`` have shape ``(n,)``, one entry per match. W/D/L,
    goals, ``mean_diff`` and ``win_rate = (wins + draws/2) / n`` are per match.

    When ``pair_ids`` is given (same id = the ends-swapped matches of one seed,
    normally two), the two halves of a pair are dependent but pairs are
    independent, so the unit of analysis is the pair: the t and bootstrap
    intervals and both tests use the per-pair mean goal differences, the Wilson
    interval uses ``n_units`` pairs with ``win_rate * n_units`` successes, and the
    score and Elo come from the pentanomial counts of the complete pairs.
    (With equal pair sizes the mean of pair means equals ``mean_diff``.)

    The primary ``p_value`` is the Wilcoxon signed-rank test when at least
    ``WILCOXON_MIN_UNITS`` (10) units have a non-zero difference, else the exact sign
    test ("sign test for small samples"). Note that the sign test over :math:`m`
    units can never go below :math:`2^{1-m}`: five pairs give at best 0.0625.
    """
    ga = np.asarray(goals_a, dtype=np.float64).ravel()
    gb = np.asarray(goals_b, dtype=np.float64).ravel()
    if ga.shape != gb.shape:
        raise ValueError(f"goals_a has {ga.size} matches but goals_b has {gb.size}")
    if ga.size == 0:
        raise ValueError("a pairing needs at least one match")
    diff = ga - gb
    n = int(diff.size)
    wins, draws = int((diff > 0).sum()), int((diff == 0).sum())
    units = diff if pair_ids is None else _unit_means(diff, pair_ids)
    n_units = int(units.size)
    win_rate = (wins + 0.5 * draws) / n
    p_wil, p_sign = wilcoxon_test(units), sign_test(units)
    use_wilcoxon = int(np.count_nonzero(units)) >= WILCOXON_MIN_UNITS
    se, penta = _score_model(diff, pair_ids, confidence)
    ci_t = mean_ci_t(units, confidence)
    ci_boot = mean_ci_bootstrap(units, rng, confidence=confidence)
    method = "t" if n_units < T_INTERVAL_BELOW else "bootstrap"
    return PairingSummary(
        n=n,
        n_units=n_units,
        paired=pair_ids is not None,
        wins=wins,
        draws=draws,
        losses=n - wins - draws,
        goals_for=int(ga.sum()),
        goals_against=int(gb.sum()),
        mean_diff=float(diff.mean()),
        ci=ci_t if method == "t" else ci_boot,
        ci_method=method,
        ci_t=ci_t,
        ci_bootstrap=ci_boot,
        win_rate=win_rate,
        win_rate_ci=wilson_interval(win_rate * n_units, n_units, confidence),
        p_wilcoxon=p_wil,
        p_sign=p_sign,
        p_value=p_wil if use_wilcoxon else p_sign,
        test_name="wilcoxon" if use_wilcoxon else "sign",
        score_model=se.model,
        pentanomial=penta,
        trinomial=(n - wins - draws, draws, wins),
        score=se.score,
        score_ci=(se.score_lo, se.score_hi),
        elo=se.elo,
        elo_ci=(se.elo_lo, se.elo_hi),
        elo_interval=se.interval,
        elo_clamped=se.clipped,
        confidence=confidence,
    )
