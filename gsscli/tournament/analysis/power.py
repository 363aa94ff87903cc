r"""Bounds from a power analysis.

How many seeds, and which bound on the mean goal difference, make a CI regression test both quiet
and sharp.

From a *pilot* run of a pairing we have its per-seed outcomes :math:`u_1..u_{n_0}`
(a seed's mean goal difference over its matches) with mean :math:`\mu`, the measured
margin. Two worlds are simulated by resampling seeds with replacement (a
nonparametric bootstrap of the pilot):

* **noise alone** — nothing changed: seeds are drawn from the pilot's outcomes as they
  are. A bound that fails here is a *false failure*.
* **a regression to a fraction** :math:`f` **of the margin** — every outcome shifted
  by :math:`-(1-f)\mu`, so the mean becomes :math:`f\mu` while the spread stays that
  of the pilot (a shift model). A bound that fails here *catches* the regression.

For each number of seeds :math:`n` the means of :math:`n` resampled seeds are
simulated in both worlds; the bound ``min_mean_goal_diff`` :math:`b` fails a build
when the mean is below :math:`b`. It is feasible when the noise world's
``false_fail`` quantile lies above the regression world's ``power`` quantile; the
smallest :math:`n` with a multiple of 0.01 strictly between them is recommended, with
:math:`b` that multiple nearest the middle, provided
its false-failure rate and power, re-estimated on fresh simulations, meet the
targets too (those are the figures reported, not the ones the bound was tuned on). The normal
approximation :math:`n \ge \bigl((z_{1-\mathrm{ff}} + z_{\mathrm{power}})\,\sigma /
((1-f)\mu)\bigr)^2` is reported beside it as a cross-check.

The pilot's spread is itself an estimate: with a pilot of :math:`n_0` seeds the
simulated rates are as good as the pilot is representative. Prefer a pilot at least
as long as the test it calibrates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats as sps

from gsscli.tournament.analysis.common import _ToDict
from gsscli.tournament.analysis.stats import (
    WILCOXON_MIN_UNITS,
    sign_test,
)

__all__ = ["BoundRates", "PowerResult", "bound_rates", "power_analysis", "simulate_means"]


def simulate_means(units: ArrayLike, n_seeds: int, n_sims: int, rng: np.random.Generator,
                   shift: float = 0.0) -> np.ndarray:
    """Return the means of ``n_sims`` resamples of ``n_seeds`` seeds, shape ``(n_sims,)``.

    Seeds are drawn with replacement from ``units``, each shifted by ``shift``.
    """
    u = np.asarray(units, dtype=np.float64).ravel()
    idx = rng.integers(0, u.size, size=(n_sims, n_seeds))
    return np.asarray(u[idx].mean(axis=1) + shift, dtype=np.float64)


@dataclass(frozen=True)
class PowerResult(_ToDict):
    """The recommendation for one pairing (``feasible`` False: none up to ``max_seeds``).

    ``seeds`` and ``matches`` (seeds × matches a seed) to play, the bound
    ``min_mean_goal_diff``, its ``false_fail`` rate (noise alone) and ``power`` (a
    regression to ``detect`` of ``margin``), both from fresh simulations;
    ``normal_seeds`` the normal approximation's count.
    """

    margin: float
    sd: float
    pilot_seeds: int
    detect: float
    target_false_fail: float
    target_power: float
    feasible: bool
    seeds: int | None
    matches: int | None
    min_mean_goal_diff: float | None
    feasible_range: tuple[float, float] | None
    false_fail: float | None
    power: float | None
    normal_seeds: int | None
    n_sims: int
    method: str


#: Simulated tournaments for the rates of ``max_p_value`` (each a scipy test).
P_VALUE_SIMS = 4000
#: Bounds are multiples of this (a round number with room on both sides).
BOUND_STEP = 0.01


def _normal_seeds(mu: float, sd: float, detect: float, ff: float, power: float) -> int | None:
    gap = (1.0 - detect) * mu
    if gap <= 0 or not math.isfinite(sd):
        return None
    z = float(sps.norm.ppf(1.0 - ff) + sps.norm.ppf(power))
    return max(2, math.ceil((z * sd / gap) ** 2))


def power_analysis(units: ArrayLike, detect: float, rng: np.random.Generator, *,
                   matches_per_seed: int = 2, false_fail: float = 0.01, power: float = 0.90,
                   n_sims: int = 20_000, min_seeds: int = 4,
                   max_seeds: int = 1000) -> PowerResult:
    """Seeds and ``min_mean_goal_diff`` bound for a pilot's per-seed ``units``.

    ``detect`` is the fraction of the measured margin a regression falls to (0.5:
    half the margin); the margin must be positive. Searches ``n`` from ``min_seeds``
    upwards (step 1 to 64, then 10 % steps) for the first feasible one.
    """
    u = np.asarray(units, dtype=np.float64).ravel()
    if u.size < 2:
        raise ValueError("a pilot needs at least 2 seeds")
    if not 0.0 <= detect < 1.0:
        raise ValueError(f"detect must be in [0, 1), got {detect}")
    mu, sd = float(u.mean()), float(u.std(ddof=1))
    if mu <= 0:
        raise ValueError(f"the pilot's margin is {mu:+.3g}: nothing to protect")
    shift = -(1.0 - detect) * mu
    n = min_seeds
    while n <= max_seeds:
        null = simulate_means(u, n, n_sims, rng)
        alt = simulate_means(u, n, n_sims, rng, shift)
        hi = float(np.quantile(null, false_fail))   # noise: mean < b at most ff of the time
        lo = float(np.quantile(alt, power))         # regression: mean < b at least `power`
        grid = [g for g in (BOUND_STEP * k for k in range(math.floor(lo / BOUND_STEP) + 1,
                                                          math.floor(hi / BOUND_STEP) + 1))
                if lo < g <= hi]
        if grid:  # a round bound with room on both sides
            mid = 0.5 * (lo + hi)
            b = round(float(min(grid, key=lambda g: abs(g - mid))), 2)
            # Checked again on fresh simulations: a bound at the edge of the room,
            # chosen on one set of simulations, must meet the targets on another too.
            ff = float((simulate_means(u, n, n_sims, rng) < b).mean())
            pw = float((simulate_means(u, n, n_sims, rng, shift) < b).mean())
            if ff <= false_fail and pw >= power:
                return PowerResult(mu, sd, int(u.size), detect, false_fail, power, True, n,
                                   n * matches_per_seed, b, (lo, hi), ff, pw,
                                   _normal_seeds(mu, sd, detect, false_fail, power), n_sims,
                                   "bootstrap of the pilot's seeds (shift model)")
        n = n + 1 if n < 64 else math.ceil(n * 1.1)
    return PowerResult(mu, sd, int(u.size), detect, false_fail, power, False, None, None, None,
                       None, None, None, _normal_seeds(mu, sd, detect, false_fail, power),
                       n_sims, "bootstrap of the pilot's seeds (shift model)")


@dataclass(frozen=True)
class BoundRates(_ToDict):
    """A bound's false-failure rate and power at ``seeds`` seeds.

    None: not a bound of this kind; ``all`` is every bound together, as the build sees
    them.
    """

    bound: str
    limit: float
    seeds: int
    false_fail: float
    power: float


def _primary_p(x: np.ndarray) -> float:
    # The summary's test; Wilcoxon by its normal approximation (scipy's exact test with
    # ties is a permutation test, far too slow for thousands of simulated tournaments).
    d = x[x != 0.0]
    if d.size < WILCOXON_MIN_UNITS:
        return sign_test(d)
    return float(sps.wilcoxon(d, zero_method="wilcox", method="approx").pvalue)


def _fails(x: np.ndarray, bound: str, limit: float) -> np.ndarray:
    """Tell per simulated tournament (row of ``x``) whether ``bound`` fails."""
    n = x.shape[1]
    mean = x.mean(axis=1)
    if bound == "min_mean_goal_diff":
        return np.asarray(mean < limit)
    if bound == "min_goal_diff_ci_low":  # the t interval, as mean_ci_t; undefined fails
        sem = x.std(axis=1, ddof=1) / math.sqrt(n)
        lo = np.where(sem > 0, mean - float(sps.t.ppf(0.975, n - 1)) * sem, mean)
        return np.asarray(~(lo >= limit))
    return np.array([not (_primary_p(row) <= limit and row.mean() > 0)
                     for row in x[:P_VALUE_SIMS]])


def bound_rates(units: ArrayLike, expect: Mapping[str, Any], seeds: int, detect: float,
                rng: np.random.Generator, n_sims: int = 4000) -> list[BoundRates]:
    """Return the false-failure rate and power of each goal-difference bound of ``expect``.

    Bounds: ``min_mean_goal_diff``, ``min_goal_diff_ci_low`` with the t interval,
    ``max_p_value``) at ``seeds`` seeds, by the same resampling; last the bounds
    together (``all``, as the build sees them, over the first :data:`P_VALUE_SIMS`
    tournaments when ``max_p_value`` is among them). ``min_win_rate`` and ``sprt`` are
    not simulated here.
    """
    u = np.asarray(units, dtype=np.float64).ravel()
    shift = -(1.0 - detect) * float(u.mean())
    kinds = [k for k in ("min_mean_goal_diff", "min_goal_diff_ci_low", "max_p_value")
             if expect.get(k) is not None]
    rates: dict[str, list[float]] = {k: [] for k in [*kinds, "all"]}
    for world_shift in (0.0, shift):
        x = u[rng.integers(0, u.size, size=(n_sims, seeds))] + world_shift
        fails = {k: _fails(x, k, float(expect[k])) for k in kinds}
        for k, f in fails.items():
            rates[k].append(float(f.mean()))
        m = min(f.size for f in fails.values())
        both = np.zeros(m, dtype=bool)
        for f in fails.values():
            both |= f[:m]
        rates["all"].append(float(both.mean()))
    out = [BoundRates(k, float(expect[k]), seeds, *rates[k]) for k in kinds]
    if kinds:
        out.append(BoundRates("all", math.nan, seeds, *rates["all"]))
    return out
