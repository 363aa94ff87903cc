r"""The generalised sequential probability ratio test (GSPRT) on pentanomial counts.

The hypotheses are about the logistic Elo difference :math:`E` of team A over
team B (A's expected score per unit is :math:`s = 1/(1 + 10^{-E/400})`):

    H0: :math:`E = E_0` against H1: :math:`E = E_1` (:math:`E_0 < E_1`).

The likelihood of the observed counts :math:`n_i` (pentanomial: pairs scoring
:math:`a_i \in \{0, ¼, ½, ¾, 1\}`; trinomial: matches scoring 0, ½, 1) is
maximised over all distributions :math:`p` with mean :math:`s_0`, resp.
:math:`s_1`; the generalised log-likelihood ratio is

.. math::

    \mathrm{LLR} = \sum_i n_i \log\frac{p^{(1)}_i}{p^{(0)}_i},\qquad
    p^{(s)}_i = \frac{\hat p_i}{1 + x\,(a_i - s)},

where :math:`\hat p_i = n_i/N` and :math:`x` solves
:math:`\sum_i \hat p_i (a_i - s)/(1 + x (a_i - s)) = 0` (Van den Bergh's
multinomial MLE with a given mean, the formula of fishtest's ``LLR_logistic``).
As there, a zero count is replaced by ``1e-3`` before fitting, so the MLE stays in
the interior. The test accepts H1 once :math:`\mathrm{LLR} \ge \log((1-\beta)/\alpha)`
and H0 once :math:`\mathrm{LLR} \le \log(\beta/(1-\alpha))` (Wald's bounds).

Elo here is *logistic* Elo — the Elo of the score (the same scale as the
summary's ``elo``), not fishtest's normalised Elo.

References
----------
.. [6] A. Wald, *Sequential Analysis*, Wiley, 1947.
.. [7] M. Van den Bergh, "A practical introduction to the GSPRT", and
   "Support of the MLE for multinomial distributions with a given expectation",
   http://hardy.uhasselt.be/Fishtest/.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from gsscli.tournament.analysis.common import _ToDict
from gsscli.tournament.analysis.pentanomial import score_of_elo

__all__ = ["REGULARIZE", "SprtState", "llr", "mle_with_mean", "sprt_bounds", "sprt_decision",
           "sprt_walk"]

#: What a zero count becomes before the MLE (fishtest's ``regularize``).
REGULARIZE = 1e-3


def sprt_bounds(alpha: float, beta: float) -> tuple[float, float]:
    r"""Wald's (lower, upper) LLR bounds.

    :math:`\log(\beta/(1-\alpha))`, :math:`\log((1-\beta)/\alpha)`.
    """
    if not (0.0 < alpha < 1.0 and 0.0 < beta < 1.0 and alpha + beta < 1.0):
        raise ValueError(f"need 0 < alpha, beta and alpha + beta < 1, got {alpha}, {beta}")
    return math.log(beta / (1.0 - alpha)), math.log((1.0 - beta) / alpha)


def mle_with_mean(values: ArrayLike, probs: ArrayLike, s: float) -> np.ndarray:
    """Return the distribution on ``values`` closest (in likelihood) to ``probs`` with mean ``s``.

    ``probs`` must be positive and ``min(values) < s < max(values)``.
    """
    a = np.asarray(values, dtype=np.float64) - s
    p = np.asarray(probs, dtype=np.float64)
    if not a.min() < 0.0 < a.max():
        raise ValueError(f"the mean {s} must lie strictly inside the values")

    def secular(x: float) -> float:
        return float((p * a / (1.0 + x * a)).sum())

    # 1 + x a_i > 0 for all i: x in (-1/max a, -1/min a); secular is decreasing there.
    from scipy import optimize  # here: a summary without an SPRT does not need it

    lo, hi = -1.0 / a.max(), -1.0 / a.min()
    width = hi - lo
    x = optimize.brentq(secular, lo + 1e-12 * width, hi - 1e-12 * width, xtol=1e-15,
                        rtol=1e-15, maxiter=500)
    out = p / (1.0 + x * a)
    return np.asarray(out / out.sum(), dtype=np.float64)


def llr(counts: Sequence[float], elo0: float, elo1: float) -> float:
    """Return the GSPRT log-likelihood ratio of ``counts``, ``elo1`` against ``elo0``.

    ``counts``: five pentanomial or three trinomial counts, worst result first; Elo is
    logistic. No unit at all gives 0.
    """
    c = np.asarray(counts, dtype=np.float64)
    if c.size not in (3, 5) or (c < 0).any():
        raise ValueError(f"need 3 or 5 non-negative counts, got {list(counts)}")
    if c.sum() == 0:
        return 0.0
    c = np.where(c == 0.0, REGULARIZE, c)
    n = float(c.sum())
    values = np.linspace(0.0, 1.0, c.size)
    p_hat = c / n
    p0 = mle_with_mean(values, p_hat, score_of_elo(elo0))
    p1 = mle_with_mean(values, p_hat, score_of_elo(elo1))
    return float((c * (np.log(p1) - np.log(p0))).sum())


def sprt_decision(value: float, lower: float, upper: float) -> str:
    """``"H1"`` at or above ``upper``, ``"H0"`` at or below ``lower``, else ``"continue"``."""
    if value >= upper:
        return "H1"
    if value <= lower:
        return "H0"
    return "continue"


@dataclass(frozen=True)
class SprtState(_ToDict):
    """Where the test stands after ``units`` units in order.

    ``stopped_at`` is the (0-based) position of the unit at which the LLR first
    crossed a bound (no earlier than ``min_units - 1``), else None; ``llr``,
    ``counts`` and ``units`` are then those at that unit.
    """

    llr: float
    lower: float
    upper: float
    result: str
    units: int
    counts: tuple[int, ...]
    stopped_at: int | None
    elo0: float
    elo1: float
    alpha: float
    beta: float
    min_units: int


def sprt_walk(unit_classes: Iterable[int], n_classes: int, elo0: float, elo1: float,
              alpha: float, beta: float, min_units: int) -> SprtState:
    """Run the test over units in order (each a class index ``0 .. n_classes-1``).

    After every unit from the ``min_units``-th on, the LLR is compared with the
    bounds; the first crossing stops the test and later units are not looked at.
    This is the whole decision rule, so it depends on nothing but the order of units.
    """
    lower, upper = sprt_bounds(alpha, beta)
    counts = [0] * n_classes
    value, k, stopped = 0.0, 0, None
    for cls in unit_classes:
        counts[cls] += 1
        k += 1
        if k >= min_units:
            value = llr(counts, elo0, elo1)
            if sprt_decision(value, lower, upper) != "continue":
                stopped = k - 1
                break
    if stopped is None and k and k < min_units:
        value = llr(counts, elo0, elo1)
    result = "continue" if stopped is None else sprt_decision(value, lower, upper)
    return SprtState(value, lower, upper, result, k, tuple(counts), stopped, elo0, elo1,
                     alpha, beta, min_units)
