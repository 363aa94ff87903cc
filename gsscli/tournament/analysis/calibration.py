r"""Does the GSS predict goals? p_own and p_opp against next-goal outcomes.

The forecasts are the model's own terms: p_own = P(the deciding team scores next) and
p_opp = P(the opponents do) of eq. 6, per decision (:mod:`.calibration_data`). The
event is "that team scores the next goal within H seconds" (``next_goal``); censored
decisions (the half ended first) are left out.

.. math::

    \mathrm{BS} = \frac{1}{N}\sum_i (p_i - y_i)^2, \qquad
    \mathrm{LL} = -\frac{1}{N}\sum_i y_i \ln p_i + (1 - y_i) \ln(1 - p_i)

with p clipped into [ε, 1 − ε], ε = 1e-6, for the log loss. Every figure is computed
on **held-out matches only** (:func:`split_units`); the two references are fitted on
the training matches: *climatology* (the training base rate, one number) and a
*baseline* logistic model of the distance and angle of the ball to both goals.

References
----------
G. W. Brier. Verification of forecasts expressed in terms of probability. Monthly
Weather Review 78(1), 1950. — A. H. Murphy, R. L. Winkler. Reliability diagrams.
Applied Statistics 26(1), 1977.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import optimize, stats

from gsscli.tournament.analysis.calibration_data import DecisionTable, split_units

__all__ = [
    "BASELINE_FEATURES",
    "EPS",
    "brier",
    "calibrate",
    "fit_logistic",
    "log_loss",
    "reliability",
    "split_units",
]

EPS = 1e-6
BASELINE_FEATURES = ("d_goal_opp", "a_goal_opp", "d_goal_own", "a_goal_own")


def brier(p: np.ndarray, y: np.ndarray) -> float:
    """Mean squared difference of forecasts ``p`` and outcomes ``y`` ∈ {0, 1}."""
    p, y = np.asarray(p, dtype=np.float64), np.asarray(y, dtype=np.float64)
    return float(np.mean((p - y) ** 2))


def log_loss(p: np.ndarray, y: np.ndarray, eps: float = EPS) -> float:
    """Return the mean negative log-likelihood (nats) of outcomes ``y`` under ``p``.

    The forecasts ``p`` are clipped into [eps, 1 − eps].
    """
    p = np.clip(np.asarray(p, dtype=np.float64), eps, 1.0 - eps)
    y = np.asarray(y, dtype=np.float64)
    return float(-np.mean(y * np.log(p) + (1.0 - y) * np.log1p(-p)))


def reliability(p: np.ndarray, y: np.ndarray, groups: np.ndarray, *, bins: int = 10,
                n_boot: int = 200, rng: np.random.Generator | None = None,
                level: float = 0.95) -> list[dict[str, Any]]:
    """Reliability-diagram bins: equal-width on [0, 1], the last one closed.

    Each bin gives ``lo``, ``hi``, ``n``, ``mean_p`` (mean forecast), ``freq`` (observed
    frequency) and ``band`` [lo, hi]: the ``level`` percentile interval of ``freq``
    under a bootstrap that resamples whole matches (``groups``), since the decisions of
    one match are not independent. Empty bins have None for the numbers.
    """
    rng = rng or np.random.default_rng(0)
    p, y = np.asarray(p, dtype=np.float64), np.asarray(y, dtype=np.float64)
    idx = np.minimum((p * bins).astype(np.int64), bins - 1)
    g_names, g = np.unique(np.asarray(groups).astype(str), return_inverse=True)
    k = len(g_names)
    # Per match × bin: events and counts, so that a bootstrap draw is a weighted sum.
    hits = np.zeros((k, bins))
    cnt = np.zeros((k, bins))
    np.add.at(hits, (g, idx), y)
    np.add.at(cnt, (g, idx), 1.0)
    draws = rng.integers(0, k, size=(n_boot, k))
    w = np.zeros((n_boot, k))
    np.add.at(w, (np.arange(n_boot)[:, None], draws), 1.0)
    bh, bc = w @ hits, w @ cnt
    with np.errstate(invalid="ignore", divide="ignore"):
        boot = bh / bc
    a = (1.0 - level) / 2.0
    out: list[dict[str, Any]] = []
    for b in range(bins):
        m = idx == b
        n = int(np.sum(m))
        col = boot[:, b][np.isfinite(boot[:, b])]
        band = ([float(np.quantile(col, a)), float(np.quantile(col, 1.0 - a))]
                if n and len(col) else [None, None])
        out.append({"lo": b / bins, "hi": (b + 1) / bins, "n": n,
                    "mean_p": float(np.mean(p[m])) if n else None,
                    "freq": float(np.mean(y[m])) if n else None, "band": band})
    return out


def _features(table: DecisionTable, mean: np.ndarray | None = None,
              sd: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = np.column_stack([np.asarray(table[f], dtype=np.float64) for f in BASELINE_FEATURES])
    mean = x.mean(axis=0) if mean is None else mean
    sd = x.std(axis=0) if sd is None else sd
    sd = np.where(sd > 0, sd, 1.0)
    return np.column_stack([np.ones(len(x)), (x - mean) / sd]), mean, sd


def fit_logistic(x: np.ndarray, y: np.ndarray, l2: float = 1e-4) -> np.ndarray:
    """Fit a logistic model P(y = 1) = σ(x · w) and return its coefficients w.

    By maximum likelihood with a small ridge penalty ``l2`` on the non-intercept weights (it keeps a
    separable training set finite). ``x`` (N, k) includes the intercept column.
    """
    y = np.asarray(y, dtype=np.float64)
    pen = np.full(x.shape[1], l2)
    pen[0] = 0.0

    def nll(w: np.ndarray) -> tuple[float, np.ndarray]:
        z = x @ w
        # log(1 + e^z) − y z, stable for large |z|
        val = float(np.sum(np.logaddexp(0.0, z) - y * z) / len(y) + np.sum(pen * w * w))
        grad = x.T @ (1.0 / (1.0 + np.exp(-z)) - y) / len(y) + 2.0 * pen * w
        return val, grad

    res = optimize.minimize(nll, np.zeros(x.shape[1]), jac=True, method="L-BFGS-B")
    return np.asarray(res.x, dtype=np.float64)


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return np.asarray(0.5 * (1.0 + np.tanh(0.5 * z)), dtype=np.float64)


def _scores(p: np.ndarray, y: np.ndarray, base: float, p_base: np.ndarray) -> dict[str, Any]:
    clim = np.full(len(y), base)
    bs, bs_c = brier(p, y), brier(clim, y)
    return {
        "brier": bs, "brier_climatology": bs_c, "brier_baseline": brier(p_base, y),
        "brier_skill": 1.0 - bs / bs_c if bs_c > 0 else None,
        "log_loss": log_loss(p, y), "log_loss_climatology": log_loss(clim, y),
        "log_loss_baseline": log_loss(p_base, y),
        "base_rate_train": base, "base_rate_test": float(np.mean(y)),
        "mean_forecast": float(np.mean(p)),
    }


def calibrate(table: DecisionTable, *, bins: int = 10, n_boot: int = 200,
              seed: int = 0) -> dict[str, Any]:
    """Build the calibration report of a decision table with a ``split`` column.

    Returns
    -------
    A JSON-ready dict: the p_own figures at the top level (``brier``,
    ``brier_climatology``, ``brier_baseline``, ``log_loss`` and their references,
    ``n`` test decisions, ``bins``), the same for p_opp under ``opp``, the split
    (``matches``, ``n_train``), ``horizon_s`` if known, and ``spearman``: the rank
    correlation of GSS with the goal difference of the next H seconds (test rows).

    Raises
    ------
    ValueError
        No uncensored test or training decision.
    """
    keep = ~np.asarray(table["censored"], dtype=bool)
    data = table.select(keep)
    test = np.asarray(data["split"]) == "test"
    train, held = data.select(~test), data.select(test)
    if not len(train) or not len(held):
        raise ValueError("no uncensored decisions in the training or the test matches "
                         "(a held-out split needs logs of at least two seeds)")
    rng = np.random.default_rng(seed)
    xt, mean, sd = _features(train)
    xh, _, _ = _features(held, mean, sd)
    report: dict[str, Any] = {
        "n": len(held), "n_train": len(train),
        "matches": {"train": len(set(train["match"].tolist())),
                    "test": len(set(held["match"].tolist()))},
        "censored_dropped": int(np.sum(~keep)),
    }
    for side, col in (("own", "p_own"), ("opp", "p_opp")):
        y_tr = (np.asarray(train["next_goal"]) == side).astype(np.float64)
        y = (np.asarray(held["next_goal"]) == side).astype(np.float64)
        w = fit_logistic(xt, y_tr)
        p = np.asarray(held[col], dtype=np.float64)
        block = _scores(p, y, float(np.mean(y_tr)), _sigmoid(xh @ w))
        block["n"] = len(held)
        block["baseline_coef"] = dict(zip(("intercept", *BASELINE_FEATURES),
                                          (float(v) for v in w), strict=True))
        block["bins"] = reliability(p, y, np.asarray(held["match"]), bins=bins,
                                    n_boot=n_boot, rng=rng)
        if side == "own":
            report.update(block)
        else:
            report["opp"] = block
    g = np.asarray(held["gss"], dtype=np.float64)
    d = np.asarray(held["goal_diff"], dtype=np.float64)
    rho = stats.spearmanr(g, d)
    report["spearman"] = {"rho": _num(rho.statistic), "p_value": _num(rho.pvalue),
                          "n": len(held)}
    return report


def _num(v: Any) -> float | None:
    f = float(v)
    return None if math.isnan(f) else f
