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
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

FloatArray = NDArray[np.float64]

#: Below this many units (matches or pairs) with a non-zero difference, the sign test
#: rather than the Wilcoxon test gives a pairing's primary p-value.
WILCOXON_MIN_UNITS = 10
#: Elo points per unit of natural log-strength, :math:`400 / \ln 10`.
ELO_PER_NAT = 400.0 / math.log(10.0)


def _z(confidence: float) -> float:
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    return float(stats.norm.ppf(0.5 + confidence / 2.0))


def _jsonable(v: Any) -> Any:
    """Plain JSON value: tuples and arrays become lists, NaN and ±inf become ``None``."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, tuple | list):
        return [_jsonable(x) for x in v]
    if isinstance(v, bool | int | str) or v is None:
        return v
    f = float(v)
    return f if math.isfinite(f) else None


class _ToDict:
    """Mixin giving a dataclass a ``to_dict()`` of plain JSON values."""

    def to_dict(self) -> dict[str, Any]:
        # asdict() wants a dataclass instance; every subclass is one.
        return {k: _jsonable(v) for k, v in asdict(self).items()}  # type: ignore[call-overload]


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
    r"""Student-t interval of the mean, :math:`\bar x \pm t_{n-1,\,1-\alpha/2}\, s/\sqrt n`.

    Fewer than two values give ``(nan, nan)`` (no variance estimate); zero sample
    variance gives the degenerate ``(mean, mean)``.
    """
    a = np.asarray(x, dtype=np.float64).ravel()
    if a.size < 2:
        return math.nan, math.nan
    mean = float(a.mean())
    sd = float(a.std(ddof=1))
    if sd == 0.0:
        return mean, mean
    _z(confidence)
    half = float(stats.t.ppf(0.5 + confidence / 2.0, a.size - 1)) * sd / math.sqrt(a.size)
    return mean - half, mean + half


def mean_ci_bootstrap(
    x: ArrayLike,
    rng: np.random.Generator,
    n_resamples: int = 10_000,
    confidence: float = 0.95,
) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean [2]_.

    All resamples are drawn at once as an ``(n_resamples, n)`` index array, so the
    result depends only on the state of ``rng`` (memory ``8 * n_resamples * n`` bytes).
    An empty sample gives ``(nan, nan)``.
    """
    a = np.asarray(x, dtype=np.float64).ravel()
    _z(confidence)
    if a.size == 0:
        return math.nan, math.nan
    idx = rng.integers(0, a.size, size=(n_resamples, a.size))
    means = a[idx].mean(axis=1)
    alpha = 1.0 - confidence
    lo, hi = np.quantile(means, [alpha / 2.0, 1.0 - alpha / 2.0])
    return float(lo), float(hi)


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
    return float(stats.binomtest(int((d > 0).sum()), int(d.size), 0.5).pvalue)


def wilcoxon_test(diffs: ArrayLike) -> float:
    """Two-sided Wilcoxon signed-rank p-value (``scipy.stats.wilcoxon``).

    ``zero_method="wilcox"``: zero differences are dropped before ranking. If no
    difference is non-zero there is no evidence either way and the p-value is ``1.0``.
    """
    d = _nonzero(diffs)
    if d.size == 0:
        return 1.0
    return float(stats.wilcoxon(d, zero_method="wilcox").pvalue)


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
    ci_t: tuple[float, float]
    ci_bootstrap: tuple[float, float]
    win_rate: float
    win_rate_ci: tuple[float, float]
    p_wilcoxon: float
    p_sign: float
    p_value: float
    test_name: str
    elo: float
    elo_ci: tuple[float, float]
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
    intervals and both tests use the per-pair mean goal differences, and the Wilson
    and Elo intervals use ``n_units`` pairs with ``win_rate * n_units`` successes.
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
    elo = elo_difference(win_rate, n_units, confidence)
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
        ci_t=mean_ci_t(units, confidence),
        ci_bootstrap=mean_ci_bootstrap(units, rng, confidence=confidence),
        win_rate=win_rate,
        win_rate_ci=wilson_interval(win_rate * n_units, n_units, confidence),
        p_wilcoxon=p_wil,
        p_sign=p_sign,
        p_value=p_wil if use_wilcoxon else p_sign,
        test_name="wilcoxon" if use_wilcoxon else "sign",
        elo=elo.elo,
        elo_ci=(elo.lo, elo.hi),
        elo_clamped=elo.clamped,
        confidence=confidence,
    )
