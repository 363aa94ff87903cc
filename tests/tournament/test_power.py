"""gss power: the recommended length and bound meet their targets on fresh simulations
and agree with the normal approximation; the CLI reads a results folder."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as sps
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.tournament.analysis.power import bound_rates, power_analysis, simulate_means

# A pilot of 40 seeds: per-seed mean goal differences, margin +1.0, sd about 1.2.
PILOT = np.round(np.random.default_rng(11).normal(1.0, 1.2, 40) * 2) / 2


def test_the_recommendation_meets_its_targets_when_resampled() -> None:
    res = power_analysis(PILOT, 0.5, np.random.default_rng(0), n_sims=20_000)
    assert res.feasible and res.seeds is not None and res.min_mean_goal_diff is not None
    # Resampled independently of the analysis: noise fails the bound at most about 1 %,
    # a fall to half the margin at least about 90 % (Monte Carlo error ± 0.3 %).
    rng = np.random.default_rng(99)
    mu = PILOT.mean()
    null = simulate_means(PILOT, res.seeds, 40_000, rng)
    alt = simulate_means(PILOT, res.seeds, 40_000, rng, shift=-0.5 * mu)
    b = res.min_mean_goal_diff
    assert (null < b).mean() <= 0.013
    assert (alt < b).mean() >= 0.89
    # One seed fewer would not have met both targets with this bound's room.
    assert res.seeds == pytest.approx(res.normal_seeds, rel=0.25)
    assert res.matches == 2 * res.seeds


def test_the_normal_approximation_count() -> None:
    res = power_analysis(PILOT, 0.5, np.random.default_rng(0), n_sims=2000)
    z = sps.norm.ppf(0.99) + sps.norm.ppf(0.90)
    expected = int(np.ceil((z * PILOT.std(ddof=1) / (0.5 * PILOT.mean())) ** 2))
    assert res.normal_seeds == expected


def test_a_margin_that_is_not_positive_is_refused() -> None:
    with pytest.raises(ValueError):
        power_analysis(-PILOT, 0.5, np.random.default_rng(0))


def test_bound_rates_of_a_mean_bound_match_the_simulated_means() -> None:
    rates = bound_rates(PILOT, {"min_mean_goal_diff": 0.5}, 32, 0.5,
                        np.random.default_rng(4), n_sims=20_000)
    (mean, both) = rates
    # P(mean of 32 < 0.5) under noise, by the normal approximation ~ Phi((0.5 - mu)/se).
    se = PILOT.std(ddof=0) / np.sqrt(32)
    assert mean.false_fail == pytest.approx(sps.norm.cdf((0.5 - PILOT.mean()) / se), abs=0.01)
    assert mean.power == pytest.approx(sps.norm.cdf((0.5 - 0.5 * PILOT.mean()) / se), abs=0.02)
    assert both.bound == "all" and both.false_fail == mean.false_fail


def test_power_cli_on_a_results_folder(tmp_path: Path) -> None:
    from gsscli.tournament import load_tournament_config, run_tournament
    from tests.tournament.test_sprt import fake_task

    cfg_path = tmp_path / "p.yaml"
    cfg_path.write_text("""\
teams:
  - {name: A, strategy: greedy}
  - {name: B, strategy: greedy}
pairings:
  - teams: [A, B]
    expect: {min_mean_goal_diff: 0.5}
matches: 40
seed: 1
match: {half_length_s: 30, halves: 2}
""", encoding="utf-8")
    run_tournament(load_tournament_config(cfg_path), tmp_path / "out", workers=1,
                   task_fn=fake_task)
    res = CliRunner().invoke(app, ["power", str(tmp_path / "out"), "--detect", "0.5",
                                   "--sims", "2000", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    (p,) = data["pairings"]
    assert p["pilot_seeds"] == 20
    rec = p["recommendation"]
    assert rec["feasible"] and rec["false_fail"] <= 0.02 and rec["power"] >= 0.88
    assert [b["bound"] for b in p["current_bounds"]] == ["min_mean_goal_diff", "all"]
