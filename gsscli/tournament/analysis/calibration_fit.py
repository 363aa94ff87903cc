r"""Learn the model's constants from play: ν1, τ (and ν2) by maximum likelihood.

The GSS terms as a probability model of the next goal within H
---------------------------------------------------------------
For a decision, the parameter-free inputs of eqs. 7–16 are kept in its record
(p_catch, t_f, t'_f, t_a, t'_a, φ', φ, d', d); μ_max, σ̄_θ and T_hold are the
shipped constants. Given θ = (ν1, τ), eqs. 9, 12, 13, 16 and 6 give p_own(θ) and
p_opp(θ) exactly as :func:`gsscli.model.scoring.gss` does (each term clipped into
[0, 1] as this project's reading fixes). The outcome has three classes — own scores
next within H, the opponents do, nobody does — so the model needs
p_own + p_opp ≤ 1, which the paper's terms do not guarantee. **The link**:

.. math::

    s = p_{own} + p_{opp}, \quad
    (q_{own}, q_{opp}) = (p_{own}, p_{opp}) / \max(1, s), \quad
    q_{none} = 1 - q_{own} - q_{opp}

and every q is floored at ε = 1e-6 (then renormalised) so that the likelihood is
finite. ν2 does not enter GSS(S); eq. 21 subtracts ν2·t_d from a GSS, a difference
p_own − p_opp. Read as a statement about outcomes, a decision that holds the ball
t_d seconds (``held_s``) moves ν2·t_d of that difference to the opponents, half from
each side: p_own − ν2·t_d/2, p_opp + ν2·t_d/2 (clipped into [0, 1]) before the
link. The log-likelihood is maximised over log ν1, log τ and ν2 ≥ 0 (Nelder–Mead:
the clips make it piecewise smooth), from the paper's values.

Uncertainty and validation
--------------------------
Intervals are 95% percentile intervals of a bootstrap that resamples whole training
units (matches) and refits. Cross-validation is k-fold by unit over the training
matches: fitted on k − 1 folds, scored (log loss, Brier of p_own and p_opp) on the
left-out fold. The test matches (the calibration's held-out set) are scored before
(paper's constants) and after (fitted).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import optimize

from gsscli.configs.models import KickTable, ModelParams, default_kick_table
from gsscli.tournament.analysis.calibration import EPS, brier
from gsscli.tournament.analysis.calibration_data import DecisionTable, unit_hash

__all__ = ["Terms", "fit_constants", "fit_model", "probabilities"]

_NEEDED = ("p_catch", "t_free", "t_free_opp", "t_align", "t_align_opp", "opening",
           "opening_opp", "d_goal_opp", "d_goal_own", "held_s")


@dataclass(frozen=True)
class Terms:
    """The parameter-free inputs of eqs. 6–16 for N decisions, and the outcomes.

    Arrays are (N,); ``y`` is 0 (own next), 1 (opponents next) or 2 (none);
    ``unit`` the split unit of each row.
    """

    p_catch: np.ndarray
    t_free: np.ndarray
    t_free_opp: np.ndarray
    t_align: np.ndarray
    t_align_opp: np.ndarray
    opening: np.ndarray
    opening_opp: np.ndarray
    d_opp_goal: np.ndarray
    d_own_goal: np.ndarray
    held_s: np.ndarray
    y: np.ndarray
    unit: np.ndarray
    mu_max: float
    sigma_theta: float
    t_hold: float

    @classmethod
    def from_table(cls, table: DecisionTable, kicks: KickTable | None = None,
                   t_hold: float = ModelParams().hold_time_s) -> Terms:
        """Uncensored rows with every term finite (a ball in a goal has none)."""
        kicks = kicks or default_kick_table()
        cols = {k: np.asarray(table[k], dtype=np.float64) for k in _NEEDED}
        cols["held_s"] = np.nan_to_num(cols["held_s"], nan=0.0)
        ok = ~np.asarray(table["censored"], dtype=bool)
        for v in cols.values():
            ok &= np.isfinite(v)
        y = np.select([np.asarray(table["next_goal"]) == "own",
                       np.asarray(table["next_goal"]) == "opp"], [0, 1], 2)
        return cls(
            p_catch=cols["p_catch"][ok], t_free=cols["t_free"][ok],
            t_free_opp=cols["t_free_opp"][ok], t_align=cols["t_align"][ok],
            t_align_opp=cols["t_align_opp"][ok], opening=cols["opening"][ok],
            opening_opp=cols["opening_opp"][ok], d_opp_goal=cols["d_goal_opp"][ok],
            d_own_goal=cols["d_goal_own"][ok], held_s=cols["held_s"][ok], y=y[ok],
            unit=np.asarray(table["unit"]).astype(str)[ok],
            mu_max=kicks.mu_max, sigma_theta=kicks.mean_sigma_theta, t_hold=t_hold)

    def take(self, mask: np.ndarray) -> Terms:
        """Return the decisions where ``mask`` is true."""
        arrays = {k: getattr(self, k)[mask] for k in (*_FIELDS, "y", "unit")}
        return Terms(**arrays, mu_max=self.mu_max, sigma_theta=self.sigma_theta,
                     t_hold=self.t_hold)


_FIELDS = ("p_catch", "t_free", "t_free_opp", "t_align", "t_align_opp", "opening",
           "opening_opp", "d_opp_goal", "d_own_goal", "held_s")


def _given_catch(margin: np.ndarray, opening: np.ndarray, d: np.ndarray, nu1: float,
                 mu_max: float, sigma_theta: float, t_hold: float) -> np.ndarray:
    now = (np.clip(margin / t_hold, 0.0, 1.0) * np.clip(opening / sigma_theta, 0.0, 1.0)
           * (mu_max >= d))  # eq. 12
    later = np.clip(nu1 * margin * mu_max / d, 0.0, 1.0)  # eq. 13
    return np.asarray(now + (1.0 - now) * later)  # eq. 9


def _after_rival(t_free_rival: np.ndarray, d: np.ndarray, tau: float,
                 mu_max: float) -> np.ndarray:
    with np.errstate(divide="ignore"):
        v = np.clip(tau * mu_max / (t_free_rival * d), 0.0, 1.0)  # eq. 16
    return np.where(t_free_rival > 0.0, v, 1.0)


def probabilities(terms: Terms, nu1: float, tau: float,
                  nu2: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Return p_own and p_opp (eqs. 6–16) of every decision under (ν1, τ).

    With the ν2·t_d shift of the module docstring (ν2 = 0: none, the GSS of the situation).
    """
    c = terms
    own_own = _given_catch(c.t_free - c.t_align, c.opening, c.d_opp_goal, nu1, c.mu_max,
                           c.sigma_theta, c.t_hold)
    own_opp = _after_rival(c.t_free_opp, c.d_opp_goal, tau, c.mu_max)
    opp_opp = _given_catch(c.t_free_opp - c.t_align_opp, c.opening_opp, c.d_own_goal, nu1,
                           c.mu_max, c.sigma_theta, c.t_hold)
    opp_own = _after_rival(c.t_free, c.d_own_goal, tau, c.mu_max)
    p_own = c.p_catch * own_own + (1.0 - c.p_catch) * own_opp  # eq. 6
    p_opp = (1.0 - c.p_catch) * opp_opp + c.p_catch * opp_own
    if nu2:
        shift = 0.5 * nu2 * c.held_s
        p_own, p_opp = np.clip(p_own - shift, 0.0, 1.0), np.clip(p_opp + shift, 0.0, 1.0)
    return p_own, p_opp


def link(p_own: np.ndarray, p_opp: np.ndarray, eps: float = EPS) -> np.ndarray:
    """(N, 3) class probabilities (own, opp, none) of the module docstring's link."""
    s = np.maximum(1.0, p_own + p_opp)
    q = np.column_stack([p_own / s, p_opp / s, np.maximum(0.0, 1.0 - (p_own + p_opp) / s)])
    q = np.maximum(q, eps)
    return np.asarray(q / q.sum(axis=1, keepdims=True))


def nll(terms: Terms, nu1: float, tau: float, nu2: float = 0.0) -> float:
    """Mean negative log-likelihood (nats a decision) of the outcomes."""
    q = link(*probabilities(terms, nu1, tau, nu2))
    return float(-np.mean(np.log(q[np.arange(len(q)), terms.y])))


def fit_constants(terms: Terms, start: ModelParams | None = None,
                  fit_nu2: bool = True) -> dict[str, float]:
    """Maximum-likelihood (ν1, τ[, ν2]) on ``terms``, from ``start`` (the paper's)."""
    start = start or ModelParams()
    x0 = [np.log(start.nu1_hz), np.log(start.tau_s)] + ([start.nu2_hz] if fit_nu2 else [])

    def f(x: np.ndarray) -> float:
        nu1, tau = float(np.exp(np.clip(x[0], -12, 4.6))), float(np.exp(np.clip(x[1], -12, 8)))
        nu2 = abs(float(x[2])) if fit_nu2 else 0.0  # |·| keeps ν2 ≥ 0 for Nelder–Mead
        return nll(terms, nu1, tau, nu2)

    res = optimize.minimize(f, np.array(x0), method="Nelder-Mead",
                            options={"xatol": 1e-4, "fatol": 1e-7, "maxiter": 2000})
    x = res.x
    return {"nu1_hz": float(np.exp(np.clip(x[0], -12, 4.6))),
            "tau_s": float(np.exp(np.clip(x[1], -12, 8))),
            "nu2_hz": abs(float(x[2])) if fit_nu2 else start.nu2_hz,
            "nll": float(res.fun)}


def _score(terms: Terms, c: dict[str, float], with_nu2: bool) -> dict[str, float]:
    nu2 = c["nu2_hz"] if with_nu2 else 0.0
    p_own, p_opp = probabilities(terms, c["nu1_hz"], c["tau_s"], nu2)
    return {"log_loss": nll(terms, c["nu1_hz"], c["tau_s"], nu2),
            "brier_own": brier(p_own, terms.y == 0), "brier_opp": brier(p_opp, terms.y == 1)}


def _folds(units: np.ndarray, k: int) -> np.ndarray:
    distinct = sorted(set(units.tolist()), key=lambda u: (unit_hash(u), u))
    fold = {u: i % k for i, u in enumerate(distinct)}
    return np.array([fold[u] for u in units.tolist()])


def fit_model(table: DecisionTable, *, folds: int = 5, n_boot: int = 50, seed: int = 0,
              fit_nu2: bool = True) -> dict[str, Any]:
    """Fit on the training rows of ``table`` (its ``split``).

    Cross-validate by unit, bootstrap intervals, and score the test rows before and
    after.

    Returns
    -------
    ``constants`` {name: {value, ci}}, ``paper`` (the start), ``cv`` (per fold and
    mean, paper vs fitted), ``test`` {before, after} (log loss, Brier of p_own and
    p_opp on the held-out matches, each with ν2 as fitted and without it: the GSS
    of the situation alone), ``n_train``, ``n_test``, ``units_train``.
    """
    paper_p = ModelParams()
    paper = {"nu1_hz": paper_p.nu1_hz, "tau_s": paper_p.tau_s, "nu2_hz": paper_p.nu2_hz}
    is_test = np.asarray(table["split"]) == "test"
    train = Terms.from_table(table.select(~is_test))
    test = Terms.from_table(table.select(is_test))
    if not len(train.y) or not len(test.y):
        raise ValueError("no uncensored decisions in the training or the test matches")
    best = fit_constants(train, paper_p, fit_nu2)
    fold_of = _folds(train.unit, max(2, min(folds, len(set(train.unit.tolist())))))
    cv: list[dict[str, Any]] = []
    for f in sorted(set(fold_of.tolist())):
        inner = fit_constants(train.take(fold_of != f), paper_p, fit_nu2)
        left = train.take(fold_of == f)
        cv.append({"fold": int(f), "n": len(left.y), "fitted": inner,
                   "paper": _score(left, paper, False), "after": _score(left, inner, True)})
    rng = np.random.default_rng(seed)
    units = np.array(sorted(set(train.unit.tolist())))
    rows_of = {u: np.flatnonzero(train.unit == u) for u in units}
    boots: list[dict[str, float]] = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(units), len(units))
        idx = np.concatenate([rows_of[units[i]] for i in pick])
        boots.append(fit_constants(train.take(idx), paper_p, fit_nu2))
    names = ["nu1_hz", "tau_s"] + (["nu2_hz"] if fit_nu2 else [])
    constants = {}
    for n in names:
        vals = np.array([b[n] for b in boots]) if boots else np.array([best[n]])
        constants[n] = {"value": best[n], "paper": paper[n],
                        "ci": [float(np.quantile(vals, 0.025)), float(np.quantile(vals, 0.975))]}
    keys = ("log_loss", "brier_own", "brier_opp")
    mean = {k: float(np.mean([c["paper"][k] for c in cv])) for k in keys}
    mean_after = {k: float(np.mean([c["after"][k] for c in cv])) for k in keys}
    return {
        "constants": constants, "nll_train": best["nll"], "n_train": len(train.y),
        "n_test": len(test.y), "units_train": len(units), "bootstrap": n_boot,
        "cv": {"folds": cv, "mean_paper": mean, "mean_fitted": mean_after},
        "test": {"before": _score(test, paper, False),
                 "after": _score(test, best, True),
                 "after_without_nu2": _score(test, best, False)},
    }


def model_yaml(fit: dict[str, Any], sources: list[str], horizon_s: float) -> str:
    """Write a model config (``ModelParams``) with the fitted constants.

    As comments: their intervals and the held-out scores.
    """
    c = fit["constants"]
    values = {k: float(f"{v['value']:.6g}") for k, v in c.items()}
    ModelParams(**values)  # a valid model config, or a bug here
    before, after = fit["test"]["before"], fit["test"]["after"]
    lines = [
        "# Model constants fitted by `gss fit-model` (maximum likelihood of the next goal",
        f"# within H = {horizon_s:g} s; docs/calibration.md). Anything not set is the paper's.",
        f"# Data: {', '.join(sources)}; {fit['n_train']} training decisions from "
        f"{fit['units_train']} units,",
        f"# {fit['n_test']} held-out decisions. Intervals: 95% bootstrap over matches "
        f"({fit['bootstrap']} refits).",
        f"# Held-out log loss {before['log_loss']:.4f} (paper) -> {after['log_loss']:.4f} "
        f"(fitted); Brier p_own {before['brier_own']:.4f} -> {after['brier_own']:.4f},",
        f"# p_opp {before['brier_opp']:.4f} -> {after['brier_opp']:.4f} (the fitted Brier "
        "includes the ν2·t_d shift).",
    ]
    for k, v in c.items():
        lo, hi = v["ci"]
        lines.append(f"{k}: {values[k]:<12g}  # paper {v['paper']:g}; 95% [{lo:.4g}, {hi:.4g}]")
    return "\n".join(lines) + "\n"
