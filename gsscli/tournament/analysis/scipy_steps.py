"""scipy.stats's intervals and tests as scipy 1.17 computes them, on scipy.special alone.

A tournament's summary needs five of scipy.stats's routines; importing scipy.stats costs
~0.7 s of CPU, which a tournament's parent took from its workers (docs/performance.md,
"Thirteenth session"). These are the same computations in scipy's own order of
operations, on the functions of ``scipy.special`` that scipy.stats itself calls, so
that their results are scipy.stats's to the bit (tests/tournament/test_stats.py
compares them with ``==``). :mod:`.stats` checks the inputs and calls them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy import special
from scipy.special import _ufuncs as _scu

from gsscli.tournament.analysis.common import FloatArray

__all__ = ["WILCOXON_PERMUTATION_MAX", "bca_interval", "binomtest_half", "t_interval",
           "wilcoxon_p"]

#: With tied magnitudes and at most this many non-zero differences, ``scipy.stats.wilcoxon``
#: (``method="auto"``, scipy ≥ 1.15) takes its p-value from the exact permutation
#: distribution over all 2^m sign patterns (2^13 < its 9999 resamples); above it, the
#: normal approximation.
WILCOXON_PERMUTATION_MAX = 13


def t_interval(a: FloatArray, confidence: float) -> tuple[float, float]:
    """``scipy.stats.t.interval(confidence, n - 1, loc=mean, scale=sem(a))`` (n ≥ 2)."""
    mean = float(a.mean())
    sem = float(np.std(a, ddof=1) / a.size**0.5)  # scipy.stats.sem's
    if sem == 0.0:
        return mean, mean
    # scipy.stats.t.interval's: ppf(q) = stdtrit(df, q) * scale + loc at both tails
    df = float(a.size - 1)
    lo = special.stdtrit(df, (1.0 - confidence) / 2) * sem + mean
    hi = special.stdtrit(df, (1.0 + confidence) / 2) * sem + mean
    return float(lo), float(hi)


def bca_interval(a: FloatArray, rng: np.random.Generator, n_resamples: int,
                 confidence: float) -> tuple[float, float]:
    """``scipy.stats.bootstrap((a,), np.mean, method="BCa")``'s interval, from ``rng``'s draws.

    ``a`` has two or more values, not all equal.
    """
    # scipy.stats.bootstrap((a,), np.mean, method="BCa", vectorized=True, rng=rng), step
    # by step as scipy 1.17 computes it (tests/tournament/test_stats.py compares the bits).
    n = a.size
    theta_b = np.mean(a[rng.integers(0, n, (n_resamples, n), dtype=np.int64)], axis=-1)
    theta = np.mean(a)
    # bias correction z0: the bootstrap distribution's "mean" percentile of the estimate
    below = np.count_nonzero(theta_b < theta) + np.count_nonzero(theta_b <= theta)
    z0 = special.ndtri(np.float64(below) / (2 * n_resamples))
    # acceleration from the jackknife (Efron & Tibshirani eq. 14.15)
    keep = ~np.eye(n, dtype=bool)
    theta_i = np.mean(a[np.broadcast_to(np.arange(n), (n, n))[keep].reshape(n, n - 1)],
                      axis=-1)
    u = (n - 1.0) * (np.mean(theta_i, keepdims=True) - theta_i)
    accel = 1 / 6 * (np.sum(u**3) / float(n)**3) / (np.sum(u**2) / float(n)**2)**(3 / 2)
    z_alpha = float(special.ndtri((1 - confidence) / 2))
    ends = []
    for z in (z_alpha, -z_alpha):
        num = z0 + z
        ends.append(special.ndtr(z0 + num / (1 - accel * num)))
    lo, hi = _quantile_linear(np.sort(theta_b), np.array(ends))
    return float(lo), float(hi)


def _quantile_linear(y: FloatArray, p: FloatArray) -> FloatArray:
    """Return the quantiles ``p`` of the sorted ``y`` (Hyndman & Fan's type 7).

    ``scipy.stats.quantile``'s default, ``method="linear"``, in scipy's order of operations.
    """
    n = np.float64(y.size)
    jg = p * n + (1 - p)
    jp1 = jg // 1
    j = jp1 - 1
    g = jg % 1
    g[j < 0] = 0
    j = np.clip(j, 0.0, n - 1)
    jp1 = np.clip(jp1, 0.0, n - 1)
    out: FloatArray = (1 - g) * y[j.astype(np.int64)] + g * y[jp1.astype(np.int64)]
    return out


def _binom(what: str, k: float, n: int) -> float:
    """scipy.stats.binom's pmf / cdf / sf at ``k`` for ``p = 1/2``, with its edge cases."""
    if what == "pmf":
        return float(np.clip(_scu._binom_pmf(k, n, 0.5), 0, 1)) \
            if 0 <= k <= n and k == math.floor(k) else 0.0
    if k < 0:
        return 0.0 if what == "cdf" else 1.0
    if k >= n:
        return 1.0 if what == "cdf" else 0.0
    fn = _scu._binom_cdf if what == "cdf" else _scu._binom_sf
    return float(np.clip(fn(math.floor(k), n, 0.5), 0, 1))


def binomtest_half(k: int, n: int) -> float:
    """``scipy.stats.binomtest(k, n, 0.5).pvalue``, two-sided, in scipy 1.17's steps.

    The other tail holds the outcomes no more likely than ``k`` (within a relative
    1e-7), found by a binary search on the pmf from the mode outwards.
    """
    d = _binom("pmf", k, n)
    rerr = 1 + 1e-7
    if k == 0.5 * n:
        return 1.0
    if k < 0.5 * n:
        ix = _search(lambda x: -_binom("pmf", x, n), -d * rerr, math.ceil(0.5 * n), n)
        y = n - ix + int(d * rerr == _binom("pmf", ix, n))
        p = _binom("cdf", k, n) + _binom("sf", n - y, n)
    else:
        ix = _search(lambda x: _binom("pmf", x, n), d * rerr, 0, math.floor(0.5 * n))
        p = _binom("cdf", ix, n) + _binom("sf", k - 1, n)
    return min(1.0, p)


def _search(a: Callable[[int], float], d: float, lo: int, hi: int) -> int:
    """Return the ``i`` in ``[lo, hi]`` with ``a(i) <= d < a(i + 1)`` for an ascending ``a``."""
    while lo < hi:
        mid = lo + (hi - lo) // 2
        midval = a(mid)
        if midval < d:
            lo = mid + 1
        elif midval > d:
            hi = mid - 1
        else:
            return mid
    return lo if a(lo) <= d else lo - 1


def wilcoxon_p(d: FloatArray) -> float:
    """``scipy.stats.wilcoxon(d, zero_method="wilcox").pvalue`` for non-zero ``d`` (two-sided).

    scipy's three ways: with tied magnitudes and at most :data:`WILCOXON_PERMUTATION_MAX`
    differences the exact permutation test over all sign patterns (vectorised here;
    scipy's own call evaluates the statistic pattern by pattern in Python), without ties
    and at most 50 the exact null distribution, otherwise the normal approximation with
    the tie correction.
    """
    ranks, ties = _average_ranks(np.abs(d))
    w_plus = float(np.sum((d > 0) * ranks))
    m = d.size
    if ties.max() > 1 and m <= WILCOXON_PERMUTATION_MAX:
        # every sign pattern of |d| (2^m <= 8192, scipy's "exact" permutation test)
        signs = (np.arange(2**m)[:, None] >> np.arange(m)) & 1
        null = np.sum(signs * ranks, axis=-1)
        gamma = abs(np.finfo(np.float64).eps * 100 * w_plus)
        below = np.count_nonzero(null <= w_plus + gamma) / float(2**m)
        above = np.count_nonzero(null >= w_plus - gamma) / float(2**m)
        return float(np.clip(min(below, above) * 2, 0.0, 1.0))
    if ties.max() == 1 and m <= 50:  # scipy's exact null distribution of W+
        pmf = _wilcoxon_pmf(m)
        mean = m * (m + 1) / 4
        lo, hi = math.floor(w_plus), math.ceil(w_plus)
        sf = pmf[lo:].sum() if lo <= mean else 1 - pmf[:lo].sum()
        cdf = pmf[:hi + 1].sum() if hi <= mean else 1 - pmf[hi + 1:].sum()
        return float(np.clip(2 * min(sf, cdf), 0, 1))
    # the normal approximation with the tie correction, no continuity correction
    count = float(m)
    se = count * (count + 1.0) * (2.0 * count + 1.0)
    se = math.sqrt((se - float(np.sum(ties**3.0 - ties)) / 2) / 24)
    z = (w_plus - count * (count + 1.0) * 0.25) / se
    return float(2 * special.ndtr(-abs(z)))


def _average_ranks(x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Average ranks of ``x`` (1-based) and the size of each tie group, one per group."""
    order = np.argsort(x, kind="mergesort")
    xs = x[order]
    starts = np.flatnonzero(np.r_[True, xs[1:] != xs[:-1]])
    sizes = np.diff(np.r_[starts, xs.size])
    ranks = np.empty(x.size, dtype=np.float64)
    ranks[order] = np.repeat(starts + (sizes + 1) / 2, sizes)  # exact: halves
    return ranks, sizes.astype(np.float64)


def _wilcoxon_pmf(n: int) -> FloatArray:
    """P(W+ = r), r = 0 … n(n+1)/2, with no ties (scipy's recursion, the same sums)."""
    c = np.ones(1, dtype=np.float64)
    for k in range(1, n + 1):
        prev = c
        c = np.zeros(k * (k + 1) // 2 + 1, dtype=np.float64)
        c[:prev.size] = prev * 0.5
        c[-prev.size:] += prev * 0.5
    return c
