"""`gss score` / `gss decide` of a situation with `uncertainty:`: expectations over
seeded noisy views, their spread, and the noise-free choice beside the chosen one."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from gsscli.api import load_situation
from gsscli.cli import app
from gsscli.configs.perception import Uncertainty
from gsscli.model.perception import noisy_poses
from gsscli.model.scoring import gss
from tests.conftest import SITUATIONS

runner = CliRunner()
FIG2B = SITUATIONS / "fig2b_leading_pass.yaml"


def noisy(tmp_path: Path, block: str, src: Path = FIG2B) -> Path:
    p = tmp_path / "noisy.yaml"
    p.write_text(src.read_text(encoding="utf-8") + f"uncertainty: {block}\n", encoding="utf-8")
    return p


def run(*args: str) -> dict:
    res = runner.invoke(app, list(args))
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_score_is_the_expectation_over_the_seeded_views(tmp_path: Path) -> None:
    block = ("{ball_sigma_m: 0.2, position_sigma_m: 0.1, heading_sigma_deg: 10, samples: 30, "
             "seed: 7}")
    out = run("score", str(noisy(tmp_path, block)), "--json")
    sit = load_situation(FIG2B)
    unc = Uncertainty(ball_sigma_m=0.2, position_sigma_m=0.1, heading_sigma_deg=10, samples=30,
                      seed=7)
    balls, owns, opps = noisy_poses(np.random.default_rng(7), unc, sit.ball, sit.own,
                                    sit.opponents, 30)
    by_hand = [float(gss(sit.team.model, b[None], o, q).gss[0])
               for b, o, q in zip(balls, owns, opps, strict=True)]
    assert out["gss"] == pytest.approx(np.mean(by_hand), abs=1e-12)
    u = out["uncertainty"]
    assert u["std"]["gss"] == pytest.approx(np.std(by_hand), abs=1e-12)
    assert u["samples"] == 30 and u["seed"] == 7
    assert u["noise_free"]["gss"] == run("score", str(FIG2B), "--json")["gss"] != out["gss"]
    assert run("score", str(noisy(tmp_path, block)), "--json") == out  # seeded


def test_decide_compares_the_choice_with_the_noise_free_one(tmp_path: Path) -> None:
    exact = run("decide", str(FIG2B), "--json")
    block = ("{ball_sigma_m: 0.3, position_sigma_m: 0.3, heading_sigma_deg: 30, samples: 40, "
             "seed: 1}")
    out = run("decide", str(noisy(tmp_path, block)), "--json")
    u = out["uncertainty"]
    assert u["noise_free"]["target"] == exact["target"]
    assert u["noise_free"]["score"] == exact["score"]
    # Measured: with this much noise the leading pass loses to a safer point.
    assert u["same_choice"] is False and u["target_distance_m"] > 0.1
    assert out["score"] >= u["noise_free_expected_score"]
    assert u["expected_gain"] == pytest.approx(out["score"] - u["noise_free_expected_score"])
    assert u["score_std"] > 0
    text = runner.invoke(app, ["decide", str(noisy(tmp_path, block))])
    assert text.exit_code == 0, text.output
    assert "Choice under uncertainty" in text.stdout and "Noise-free choice" in text.stdout


def test_zero_noise_gives_the_noise_free_decision(tmp_path: Path) -> None:
    exact = run("decide", str(FIG2B), "--json")
    out = run("decide", str(noisy(tmp_path, "{samples: 2}")), "--json")
    assert out["uncertainty"]["same_choice"] is True
    assert out["target"] == exact["target"]
    assert out["score"] == pytest.approx(exact["score"], abs=1e-12)


@pytest.mark.parametrize(("block", "field"), [
    ("{samples: 0}", "uncertainty.samples"),
    ("{ball_sigma_m: -1}", "uncertainty.ball_sigma_m"),
    ("{heading_sigma: 5}", "uncertainty"),
    ("{samples: 20000}", "uncertainty.samples"),
])
def test_a_bad_uncertainty_block_exits_2_naming_the_field(tmp_path: Path, block: str,
                                                          field: str) -> None:
    res = runner.invoke(app, ["score", str(noisy(tmp_path, block))])
    assert res.exit_code == 2, res.output
    assert field in res.stderr and "Traceback" not in res.output
