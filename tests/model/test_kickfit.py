"""Kick fitting (gsscli.model.kickfit): trials drawn from the simulator's own kick
model (gsscli.sim.kickmodel.kick_stop) are recovered, and wrong fits are caught."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gsscli.configs.models import Kick
from gsscli.model.kickfit import KickFit, circular_sigma, fit_kick, polar_trials
from gsscli.sim.kickmodel import kick_stop

FORWARD = Kick(name="forward", mu_r=2.2, mu_theta_deg=0, sigma_r=0.78, sigma_theta_deg=14.6)
BACK = Kick(name="back", mu_r=0.9, mu_theta_deg=180, sigma_r=0.3, sigma_theta_deg=20)
HEAD = Kick(name="head-left", mu_r=1.2, mu_theta_deg=75, sigma_r=0.3, sigma_theta_deg=15)


def sim_trials(kick: Kick, n: int, rng: np.random.Generator) -> np.ndarray:
    """(5, n): x0, y0, heading (rad), x1, y1 of n kicks from random poses."""
    rows = []
    for _ in range(n):
        x0, y0 = rng.uniform(-2.5, 2.5), rng.uniform(-1.7, 1.7)
        h = rng.uniform(-math.pi, math.pi)
        _, _, x1, y1 = kick_stop(rng, kick, x0, y0, h)
        rows.append((x0, y0, h, x1, y1))
    return np.array(rows).T


def truth(k: Kick) -> tuple[float, float, float, float]:
    return k.mu_r, k.sigma_r, k.mu_theta, k.sigma_theta


def recovered(fit: KickFit, k: Kick, widths: float = 1.0) -> bool:
    """Every parameter within ``widths`` interval widths of its estimate (the angle
    compared on the circle)."""
    ok = True
    for est, true in zip((fit.mu_r, fit.sigma_r, fit.mu_theta, fit.sigma_theta), truth(k),
                         strict=True):
        err = est.value - true
        if est is fit.mu_theta:
            err = math.remainder(err, 2 * math.pi)
        ok &= abs(err) <= widths * (est.high - est.low)
    return ok


def test_polar_trials_are_relative_to_the_heading() -> None:
    # A robot facing +y kicks the ball 1 m to its left: that is −x in the field.
    r, th = polar_trials(np.array([1.0]), np.array([1.0]), np.array([math.pi / 2]),
                         np.array([0.0]), np.array([1.0]))
    assert r[0] == pytest.approx(1.0)
    assert th[0] == pytest.approx(math.pi / 2)


def test_circular_sigma_of_a_wrapped_normal_across_180() -> None:
    rng = np.random.default_rng(0)
    th = np.angle(np.exp(1j * rng.normal(math.pi, 0.3, 20_000)))
    # A linear std of angles around ±180° would be ~π; the circular one is σ.
    assert circular_sigma(th) == pytest.approx(0.3, rel=0.02)


@pytest.mark.parametrize(("seed", "kick"), list(enumerate([FORWARD, BACK, HEAD])),
                         ids=lambda k: getattr(k, "name", ""))
def test_simulated_trials_are_recovered_within_their_intervals(seed: int, kick: Kick) -> None:
    rng = np.random.default_rng(2007 + seed)
    a = sim_trials(kick, 400, rng)
    fit = fit_kick(*polar_trials(*a), rng)
    assert fit.n == 400
    # Within one interval width (≈ 4 standard errors): a right fit misses it with
    # probability ~1e-4 a parameter; the wrong fits below miss it by far.
    assert recovered(fit, kick)
    assert fit.normality_r > 0.001 and fit.normality_theta > 0.001


def test_bootstrap_intervals_cover_the_truth_about_95_percent_of_the_time() -> None:
    rng = np.random.default_rng(11)
    hits = np.zeros(4)
    reps = 120
    for _ in range(reps):
        fit = fit_kick(*polar_trials(*sim_trials(BACK, 50, rng)), rng, n_boot=500)
        mt = fit.mu_theta
        centre = mt.value + math.remainder(BACK.mu_theta - mt.value, 2 * math.pi)
        hits += [fit.mu_r.contains(BACK.mu_r), fit.sigma_r.contains(BACK.sigma_r),
                 mt.contains(centre), fit.sigma_theta.contains(BACK.sigma_theta)]
    # Percentile intervals of σ undercover a little at n = 50 (measured ~0.90-0.92).
    assert np.all(hits / reps >= 0.83), hits / reps
    assert np.all(hits / reps <= 0.995), hits / reps


def test_a_fit_in_degrees_instead_of_radians_is_not_recovered() -> None:
    rng = np.random.default_rng(5)
    fit = fit_kick(*polar_trials(*sim_trials(HEAD, 200, rng)), rng)
    assert recovered(fit, HEAD)
    wrong = Kick(name="x", mu_r=HEAD.mu_r, mu_theta_deg=HEAD.mu_theta_deg, sigma_r=HEAD.sigma_r,
                 sigma_theta_deg=math.radians(HEAD.sigma_theta_deg))  # σ_θ read as degrees
    assert not recovered(fit, wrong)


def test_angles_not_relative_to_the_heading_are_not_recovered() -> None:
    rng = np.random.default_rng(6)
    x0, y0, h, x1, y1 = sim_trials(HEAD, 200, rng)
    wrong = fit_kick(*polar_trials(x0, y0, np.zeros_like(h), x1, y1), rng)  # heading ignored
    assert not recovered(wrong, HEAD)
    assert recovered(fit_kick(*polar_trials(x0, y0, h, x1, y1), rng), HEAD)


def test_a_planted_outlier_is_flagged_and_the_robust_fit_drops_it() -> None:
    rng = np.random.default_rng(8)
    r, th = polar_trials(*sim_trials(FORWARD, 60, rng))
    r[7] = 9.0  # the ball rolled off the carpet
    fit = fit_kick(r, th, rng)
    assert fit.outliers[7]
    assert fit.robust is not None and fit.robust.n == 60 - fit.outliers.sum()
    assert fit.robust.mu_r.value < fit.mu_r.value
    assert abs(fit.robust.mu_r.value - FORWARD.mu_r) < abs(fit.mu_r.value - FORWARD.mu_r)


def test_the_bootstrap_is_seeded() -> None:
    r, th = polar_trials(*sim_trials(FORWARD, 30, np.random.default_rng(1)))
    a = fit_kick(r, th, np.random.default_rng(3))
    b = fit_kick(r, th, np.random.default_rng(3))
    assert a.sigma_r == b.sigma_r and a.mu_theta == b.mu_theta


def test_too_few_trials_are_refused() -> None:
    with pytest.raises(ValueError, match="at least 3"):
        fit_kick(np.array([1.0, 2.0]), np.array([0.0, 0.1]), np.random.default_rng(0))
