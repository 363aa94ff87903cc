"""Scores and decisions under perception uncertainty (gsscli.model.uncertainty)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gsscli.api import load_situation
from gsscli.configs.perception import Uncertainty
from gsscli.model.decision import decide
from gsscli.model.perception import noisy_poses
from gsscli.model.possession import Possession
from gsscli.model.uncertainty import expected_decision, sampled_scores
from tests.conftest import SITUATIONS

UNC = Uncertainty(ball_sigma_m=0.2, position_sigma_m=0.15, heading_sigma_deg=15, samples=4,
                  seed=3)


def fig2b() -> tuple[object, Possession]:
    sit = load_situation(SITUATIONS / "fig2b_leading_pass.yaml")
    assert sit.holder is not None
    return sit, Possession(ball=sit.ball, own=sit.own, opponents=sit.opponents,
                           holder=sit.holder, held_s=sit.held_s)


def test_the_expected_map_is_the_mean_of_the_maps_of_the_noisy_views() -> None:
    sit, view = fig2b()
    ed = expected_decision(sit.team, view, UNC)  # type: ignore[attr-defined]
    balls, owns, opps = noisy_poses(np.random.default_rng(UNC.seed), UNC, view.ball,
                                    view.own, view.opponents, UNC.samples)
    maps = [decide(sit.team, dataclasses.replace(view, ball=b, own=o, opponents=q))  # type: ignore[attr-defined]
            for b, o, q in zip(balls, owns, opps, strict=True)]
    scores = np.stack([m.score for m in maps])
    np.testing.assert_allclose(ed.expected.score, scores.mean(axis=0), atol=1e-12)
    np.testing.assert_allclose(ed.score_std, scores.std(axis=0), atol=1e-9)
    assert ed.expected.best == int(np.argmax(scores.mean(axis=0)))
    # The noise-free map is the situation as written, untouched.
    assert ed.noise_free.score == pytest.approx(decide(sit.team, view).score)  # type: ignore[attr-defined]


def test_zero_noise_leaves_the_decision_as_it_is() -> None:
    sit, view = fig2b()
    ed = expected_decision(sit.team, view, Uncertainty(samples=2))  # type: ignore[attr-defined]
    assert ed.expected.best == ed.noise_free.best
    # Equal up to rounding: a mean of equal numbers, headings wrapped once more.
    np.testing.assert_allclose(ed.expected.score, ed.noise_free.score, atol=1e-12)
    assert np.all(ed.score_std < 1e-6)


def test_sampled_scores_are_seeded() -> None:
    sit, _ = fig2b()
    args = (sit.ball, sit.own, sit.opponents)  # type: ignore[attr-defined]
    a = [float(b.gss[0]) for b in sampled_scores(sit.team, UNC, *args)]  # type: ignore[attr-defined]
    b = [float(b.gss[0]) for b in sampled_scores(sit.team, UNC, *args)]  # type: ignore[attr-defined]
    c = [float(b.gss[0]) for b in sampled_scores(sit.team, UNC.model_copy(update={"seed": 4}),  # type: ignore[attr-defined]
                                                 *args)]
    assert a == b and a != c and len(set(a)) == UNC.samples
