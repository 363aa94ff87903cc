r"""Fit a kick's parameters Π_l = (μ_r, μ_θ, σ_r, σ_θ) from measured trials.

Each trial is a kick from ball position b₀ by a robot with heading θ₀ that stopped
the ball at b₁. Its polar coordinates relative to the kicker are

.. math:: r = |b_1 - b_0|, \qquad \theta = wrap(\angle(b_1 - b_0) - \theta_0),

the model's r ~ N(μ_r, σ_r²) and θ ~ N(μ_θ, σ_θ²) (paper sec. 3.2, ``spec/kicks.md``).

Estimators (n trials of one kick):

- μ_r, σ_r: sample mean and standard deviation (ddof = 1).
- μ_θ: circular mean, angle of :math:`\bar z = \frac1n\sum e^{i\theta_k}`.
- σ_θ: from the mean resultant length :math:`\bar R = |\bar z|`, bias-corrected for
  small n (:math:`\hat\rho^2 = \frac{n}{n-1}(\bar R^2 - \frac1n)`); for a wrapped
  normal ρ = exp(−σ²/2), so :math:`\hat\sigma_\theta = \sqrt{-\ln \hat\rho^2}`.
  Angles near ±180° (a back kick) are handled: nothing is averaged linearly.
- 95% intervals: percentile bootstrap over ``n_boot`` resamples of the trials,
  drawn from the ``rng`` given (seeded by the caller), one array expression.
- Normality: Shapiro–Wilk of r and of θ − μ_θ (wrapped), p-values (n ≥ 3).
- Outliers: a trial whose r or θ − μ_θ has a modified z-score
  :math:`|0.6745 (x - \tilde x) / MAD| > 3.5` (Iglewicz & Hoaglin, 1993; median
  x̃ and median absolute deviation MAD of that kick's trials) is flagged, and the
  fit is repeated without the flagged trials (:attr:`KickFit.robust`).

References
----------
Mardia & Jupp, *Directional Statistics* (2000), sec. 2.3 (circular mean, R̄).
Iglewicz & Hoaglin, *How to Detect and Handle Outliers* (1993), modified z-score.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy import stats

from gsscli.configs.models import Kick, KickTable
from gsscli.configs.trials import TrialSet
from gsscli.model.geometry import FloatArray

__all__ = [
    "MIN_TRIALS",
    "OUTLIER_Z",
    "Estimate",
    "KickFit",
    "TableFit",
    "circular_sigma",
    "fit_kick",
    "fit_table",
    "polar_trials",
]

#: Fewer trials leave σ and the normality test undefined.
MIN_TRIALS = 3
#: The modified z-score beyond which a trial is flagged (Iglewicz & Hoaglin).
OUTLIER_Z = 3.5
_MAD_TO_SIGMA = 0.6745  # the normal's MAD / σ
# σ_θ when the angles carry no direction at all (ρ̂ ≤ 0): the kick table's upper bound.
_UNIFORM_SIGMA = math.pi
_CHUNK_DRAWS = 4_000_000


def polar_trials(x0: FloatArray, y0: FloatArray, heading: FloatArray, x1: FloatArray,
                 y1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(r m, θ rad in (−π, π]) of each trial relative to its kicker; arrays of shape (n,)."""
    dx, dy = x1 - x0, y1 - y0
    theta = np.angle(np.exp(1j * (np.arctan2(dy, dx) - heading)))
    return np.hypot(dx, dy), theta


def _circ_mean(theta: FloatArray) -> FloatArray:
    """Circular mean over the last axis (rad)."""
    z: FloatArray = np.angle(np.mean(np.exp(1j * theta), axis=-1))
    return z


def circular_sigma(theta: FloatArray) -> FloatArray:
    """σ_θ estimate over the last axis (rad), small-sample corrected (module docstring)."""
    n = theta.shape[-1]
    r2 = np.abs(np.mean(np.exp(1j * theta), axis=-1)) ** 2
    rho2 = n / (n - 1) * (r2 - 1.0 / n)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.sqrt(-np.log(np.clip(rho2, 1e-300, 1.0)))
    out: FloatArray = np.where(rho2 > 0, np.minimum(s, _UNIFORM_SIGMA), _UNIFORM_SIGMA)
    return out


def _estimates(r: FloatArray, theta: FloatArray) -> FloatArray:
    """(μ_r, σ_r, μ_θ, σ_θ) over the last axis; shape (..., 4)."""
    return np.stack([r.mean(axis=-1), r.std(axis=-1, ddof=1), _circ_mean(theta),
                     circular_sigma(theta)], axis=-1)


@dataclass(frozen=True)
class Estimate:
    """One parameter: its estimate and percentile-bootstrap interval (same unit)."""

    value: float
    low: float
    high: float

    def contains(self, x: float) -> bool:
        """Tell whether ``x`` lies in the interval (ends included)."""
        return self.low <= x <= self.high


@dataclass(frozen=True)
class KickFit:
    """The fit of one kick (m, rad).

    ``normality_r`` / ``normality_theta``: Shapiro–Wilk p-values (small: not normal).
    ``outliers``: boolean mask over the trials given, flagged by the rule above;
    ``robust``: the fit without them (None when nothing is flagged or too few remain).
    """

    n: int
    mu_r: Estimate
    sigma_r: Estimate
    mu_theta: Estimate
    sigma_theta: Estimate
    normality_r: float
    normality_theta: float
    outliers: npt.NDArray[np.bool_]
    robust: KickFit | None = None
    confidence: float = 0.95


def _bootstrap(r: FloatArray, theta: FloatArray, rng: np.random.Generator, n_boot: int,
               confidence: float) -> FloatArray:
    """(4, 2) percentile intervals of the four estimates."""
    # Resampled in chunks of at most ~4M draws, so a large trial file stays small in memory.
    chunk = max(1, _CHUNK_DRAWS // r.size)
    parts = []
    for start in range(0, n_boot, chunk):
        idx = rng.integers(0, r.size, size=(min(chunk, n_boot - start), r.size))
        parts.append(_estimates(r[idx], theta[idx]))
    est = np.concatenate(parts)  # (n_boot, 4)
    centre = _circ_mean(theta)
    # The circular mean's replicates, unwrapped around the full-sample mean so that an
    # interval across ±180° (a back kick) is not torn in two.
    est[:, 2] = centre + np.angle(np.exp(1j * (est[:, 2] - centre)))
    a = (1.0 - confidence) / 2
    out: FloatArray = np.quantile(est, [a, 1.0 - a], axis=0).T
    return out


def _shapiro(x: FloatArray) -> float:
    if x.size < MIN_TRIALS or np.ptp(x) == 0:
        return float("nan")
    return float(stats.shapiro(x).pvalue)


def _flag(x: FloatArray) -> npt.NDArray[np.bool_]:
    """Flag outliers: modified z-score |0.6745 (x − median) / MAD| > OUTLIER_Z."""
    med = np.median(x)
    mad = np.median(np.abs(x - med))
    if mad == 0:
        return np.zeros(x.shape, dtype=bool)
    out: npt.NDArray[np.bool_] = np.abs(_MAD_TO_SIGMA * (x - med) / mad) > OUTLIER_Z
    return out


def fit_kick(r: FloatArray, theta: FloatArray, rng: np.random.Generator, *,
             n_boot: int = 2000, confidence: float = 0.95, robust: bool = True) -> KickFit:
    """Fit one kick from its trials' polar coordinates (shape (n,), m and rad).

    Raises
    ------
    ValueError
        Fewer than :data:`MIN_TRIALS` trials.
    """
    n = int(r.size)
    if n < MIN_TRIALS:
        raise ValueError(f"{n} trial(s); at least {MIN_TRIALS} are needed to fit σ and "
                         "test normality")
    est = _estimates(r, theta)
    ci = _bootstrap(r, theta, rng, n_boot, confidence)
    dev = np.angle(np.exp(1j * (theta - est[2])))
    out = _flag(r) | _flag(dev)
    again = None
    if robust and out.any() and (~out).sum() >= MIN_TRIALS:
        again = fit_kick(r[~out], theta[~out], rng, n_boot=n_boot, confidence=confidence,
                         robust=False)
    e = [Estimate(float(est[j]), float(ci[j, 0]), float(ci[j, 1])) for j in range(4)]
    return KickFit(n=n, mu_r=e[0], sigma_r=e[1], mu_theta=e[2], sigma_theta=e[3],
                   normality_r=_shapiro(r), normality_theta=_shapiro(dev), outliers=out,
                   robust=again, confidence=confidence)


@dataclass(frozen=True)
class TableFit:
    """Every kick of a trial file fitted; ``table`` is the kick table written.

    ``fits`` maps each kick name to its fit over all its good trials; the table
    holds those fits, or each kick's robust fit when ``drop_outliers``.
    """

    fits: dict[str, KickFit]
    table: KickTable
    drop_outliers: bool
    lines: dict[str, tuple[int, ...]]  # the file line of each kick's trials, in order


def _row(name: str, f: KickFit, drop: bool) -> Kick:
    """Return the kick table row of a fit (degrees in the file; bounds checked by Kick)."""
    used = f.robust if drop and f.robust is not None else f
    flagged = int(f.outliers.sum())
    what = ("dropped" if used is not f else "kept") if flagged else ""
    note = (f"n={used.n}; {round(100 * f.confidence)}% bootstrap intervals: "
            f"mu_r [{used.mu_r.low:.3f}, {used.mu_r.high:.3f}] m, "
            f"mu_theta [{math.degrees(used.mu_theta.low):.2f}, "
            f"{math.degrees(used.mu_theta.high):.2f}] deg, "
            f"sigma_r [{used.sigma_r.low:.3f}, {used.sigma_r.high:.3f}] m, "
            f"sigma_theta [{math.degrees(used.sigma_theta.low):.2f}, "
            f"{math.degrees(used.sigma_theta.high):.2f}] deg; Shapiro-Wilk p: "
            f"r {used.normality_r:.3g}, theta {used.normality_theta:.3g}"
            + (f"; {flagged} outlier(s) flagged (|modified z| > {OUTLIER_Z}), {what}"
               if flagged else ""))
    return Kick(name=name, mu_r=round(used.mu_r.value, 4),
                mu_theta_deg=round(math.degrees(used.mu_theta.value), 3),
                sigma_r=round(used.sigma_r.value, 4),
                sigma_theta_deg=round(math.degrees(used.sigma_theta.value), 3),
                status="measured", n=used.n, note=note)


def fit_table(trials: TrialSet, rng: np.random.Generator, *, name: str,
              source: str | None = None, n_boot: int = 2000, confidence: float = 0.95,
              drop_outliers: bool = False) -> TableFit:
    """Fit every kick of ``trials`` (in the order kicks first appear) into a table.

    Raises
    ------
    ValueError
        A kick has too few trials, or its fit is outside a kick table's bounds
        (σ_r = 0: every trial stopped at one distance); the message names the kick.
    """
    r, theta = polar_trials(trials.x0, trials.y0, trials.heading, trials.x1, trials.y1)
    fits: dict[str, KickFit] = {}
    lines: dict[str, tuple[int, ...]] = {}
    rows: list[Kick] = []
    for kick in trials.names():
        sel = trials.select(kick)
        lines[kick] = tuple(ln for ln, s in zip(trials.lines, sel, strict=True) if s)
        try:
            fits[kick] = fit_kick(r[sel], theta[sel], rng, n_boot=n_boot,
                                  confidence=confidence)
            rows.append(_row(kick, fits[kick], drop_outliers))
        except ValueError as exc:
            text = str(exc).splitlines()[-1] if "validation error" in str(exc) else str(exc)
            raise ValueError(f"kick '{kick}': {text.strip()}") from None
    src = source or f"fitted from {Path(trials.path).name} ({len(trials.kick)} trials)"
    table = KickTable(name=name, source=src, kicks=rows)
    return TableFit(fits=fits, table=table, drop_outliers=drop_outliers, lines=lines)
