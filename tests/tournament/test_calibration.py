"""Calibration: scores by hand, the next-goal labels of a hand-made log, the split,
the fit's probability model against the scorer, and decision logs of a tournament."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from gsscli.configs.models import ModelParams
from gsscli.tournament.analysis.calibration import (
    brier,
    calibrate,
    log_loss,
    reliability,
    split_units,
)
from gsscli.tournament.analysis.calibration_data import (
    DecisionTable,
    decision_records,
    label_outcomes,
    read_decisions,
)
from gsscli.tournament.analysis.calibration_fit import Terms, fit_model, model_yaml, probabilities


def test_brier_and_log_loss_by_hand() -> None:
    p, y = np.array([0.5, 0.2]), np.array([1, 0])
    assert brier(p, y) == pytest.approx((0.25 + 0.04) / 2)
    assert log_loss(p, y) == pytest.approx(-(math.log(0.5) + math.log(0.8)) / 2)
    # a certain, wrong forecast costs -ln(eps), not infinity
    assert log_loss(np.array([0.0]), np.array([1])) == pytest.approx(-math.log(1e-6))


def test_reliability_bins_by_hand() -> None:
    p = np.array([0.05, 0.15, 0.12, 0.95, 1.0])
    y = np.array([0, 1, 0, 1, 1])
    bins = reliability(p, y, np.array(["a", "a", "b", "b", "b"]), bins=10, n_boot=50)
    assert [b["n"] for b in bins] == [1, 2, 0, 0, 0, 0, 0, 0, 0, 2]  # 1.0 in the last bin
    assert bins[1]["mean_p"] == pytest.approx(0.135) and bins[1]["freq"] == 0.5
    assert bins[2]["freq"] is None
    assert bins[9]["band"] == [1.0, 1.0]
    lo, hi = bins[1]["band"]
    assert 0.0 <= lo <= 0.5 <= hi <= 1.0


ROBOTS = [[-2.5, 0, 0], [-1, 1, 0], [-1, -1, 0], [0.5, 0, 0],
          [2.5, 0, math.pi], [1, 1, math.pi], [1, -1, math.pi], [-0.5, 0, math.pi]]


def _event(t: float, kind: str, **data: Any) -> dict[str, Any]:
    return {"t": t, "type": kind, **data, "ball": [0.2, 0.3], "robots": ROBOTS}


def _log(seed: int = 7, swap: bool = False) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    header = {"type": "header", "version": 1, "seed": seed, "swap_ends": swap,
              "teams": [{"name": "A", "strategy": "gss", "colour": None},
                        {"name": "B", "strategy": "greedy", "colour": None}],
              "robot_radius_m": [0.12] * 8}
    records = [
        {"t": 0.0, "type": "half", "half": 0, "attacks_plus": "A"},
        _event(1.0, "take", team="A", team_index=0, robot=1),
        _event(2.5, "kick", team="A", team_index=0, robot=1, kick="forward",
               target=[1.0, 0.5]),
        _event(10.0, "goal", team="B", team_index=1, robot=5),
        _event(20.0, "take", team="B", team_index=1, robot=5),
        _event(45.0, "goal", team="A", team_index=0, robot=2),
        _event(50.0, "take", team="A", team_index=0, robot=2),
        _event(52.0, "goal", team="B", team_index=1, robot=6),
        _event(60.0, "goal", team="A", team_index=0, robot=1),
        _event(61.0, "goal", team="A", team_index=0, robot=1),
        _event(90.0, "take", team="A", team_index=0, robot=3),
        {"t": 100.0, "type": "end", "score": [3, 2]},
    ]
    return header, records


def test_next_goal_within_h_labels_a_hand_made_log() -> None:
    header, records = _log()
    rows = decision_records(header, records, path=Path("hand.jsonl"), horizon_s=30.0)
    assert [r["t"] for r in rows] == [1.0, 20.0, 50.0, 90.0]
    assert [r["next_goal"] for r in rows] == ["opp", "opp", "opp", "none"]
    assert rows[0]["time_to_goal"] == pytest.approx(9.0)
    assert rows[1]["time_to_goal"] == pytest.approx(25.0)
    assert rows[2]["time_to_goal"] == pytest.approx(2.0)
    assert math.isnan(rows[3]["time_to_goal"])
    # goal differences within (t, t + 30]: at 50 s B scores once, A twice -> +1 for A
    assert [r["goal_diff"] for r in rows] == [-1, -1, 1, 0]
    assert [r["censored"] for r in rows] == [False, False, False, True]  # 90 + 30 > 100
    assert rows[0]["kick"] == "forward" and rows[0]["held_s"] == pytest.approx(1.5)
    # B's decisions are in B's frame: it attacks −x, so the ball (0.2, 0.3) is (−0.2, −0.3)
    assert (rows[1]["ball_x"], rows[1]["ball_y"]) == (-0.2, -0.3)
    assert rows[1]["own0_x"] == -2.5 and rows[1]["opp0_x"] == 2.5
    # a shorter horizon: the goal 9 s after the first decision is out of reach
    short = decision_records(header, records, path=Path("hand.jsonl"), horizon_s=5.0)
    assert short[0]["next_goal"] == "none" and short[2]["next_goal"] == "opp"


def test_label_outcomes_counts_goals_of_the_deciding_team_as_own() -> None:
    out = label_outcomes([0.0, 0.0], [100.0, 100.0], [(3.0, 1)], [1, 0], 10.0)
    assert out["next_goal"].tolist() == ["own", "opp"]
    assert out["goal_diff"].tolist() == [1, -1]
    # a goal of the next half (a new game segment) is not the next goal of this one
    late = label_outcomes([95.0], [100.0], [(110.0, 0)], [0], 30.0)
    assert late["next_goal"].tolist() == ["none"] and late["censored"].tolist() == [True]


def test_split_is_by_unit_deterministic_and_order_free() -> None:
    units = np.array([f"A vs B seed {k}" for k in range(9) for _ in range(3)])
    test = split_units(units)
    assert len(set(units[test].tolist())) == 3  # 9 units, a third held out
    for u in set(units.tolist()):  # every row of a unit on one side
        assert len(set(test[units == u].tolist())) == 1
    perm = np.random.default_rng(1).permutation(len(units))
    assert np.array_equal(split_units(units[perm]), test[perm])
    with pytest.raises(ValueError, match="at least 2"):
        split_units(np.array(["only", "only"]))


def test_fit_probabilities_are_the_scorers_terms() -> None:
    rows = []
    for seed in range(3):
        header, records = _log(seed=seed)
        rows += decision_records(header, records, path=Path(f"{seed}.jsonl"))
    table = DecisionTable.from_rows(rows)
    table.columns["split"] = np.array(["train"] * len(table))
    terms = Terms.from_table(table)
    p_own, p_opp = probabilities(terms, ModelParams().nu1_hz, ModelParams().tau_s)
    keep = ~table["censored"]
    assert np.allclose(p_own, table["p_own"][keep], atol=1e-12)
    assert np.allclose(p_opp, table["p_opp"][keep], atol=1e-12)
    # τ enters eq. 16, so another τ gives other numbers
    assert not np.allclose(probabilities(terms, 0.3, 3.0)[1], p_opp)


@pytest.fixture(scope="module")
def logged_tournament(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from gsscli.tournament.config import load_tournament_config
    from gsscli.tournament.runner import run_tournament

    d = tmp_path_factory.mktemp("calib")
    cfg_file = d / "t.yaml"
    cfg_file.write_text(yaml.safe_dump({
        "teams": [{"name": "GSS", "strategy": "gss"}, {"name": "Greedy", "strategy": "greedy"}],
        "pairings": [["GSS", "Greedy"]], "matches": 6, "seed": 5,
        "match": {"half_length_s": 60, "halves": 1}, "log": {"decisions": True}}))
    cfg = load_tournament_config(cfg_file)
    run_tournament(cfg, d / "out", workers=1)
    plain = cfg.model_copy(update={"log": type(cfg.log)(decisions=False)})
    run_tournament(plain, d / "plain", workers=1)
    return d


def test_tournament_keeps_a_decision_log_a_match_and_the_same_results(
        logged_tournament: Path) -> None:
    logs = sorted(p.name for p in (logged_tournament / "out" / "logs").iterdir())
    assert logs == [f"pairing0-match{m}.jsonl" for m in range(6)]
    assert not (logged_tournament / "plain" / "logs").exists()

    def results(folder: str) -> list[Any]:
        lines = (logged_tournament / folder / "results.jsonl").read_text().splitlines()
        recs = [json.loads(ln) for ln in lines]
        return sorted(json.dumps({k: v for k, v in r.items() if k != "timing"}, sort_keys=True)
                      for r in recs)

    assert results("out") == results("plain")
    text = (logged_tournament / "out" / "logs" / "pairing0-match0.jsonl").read_text()
    assert '"decision":' in text and '"type":"frame"' not in text


def test_calibrate_and_fit_on_a_tournament(logged_tournament: Path, tmp_path: Path) -> None:
    table = read_decisions([logged_tournament / "out"])
    assert set(table["split"].tolist()) == {"train", "test"}
    report = calibrate(table, n_boot=20)
    held = table.select((table["split"] == "test") & ~table["censored"])
    y = held["next_goal"] == "own"
    # the report's Brier is the one recomputed from the exported table
    assert report["brier"] == pytest.approx(brier(held["p_own"], y))
    assert report["n"] == len(held)
    assert report["brier_climatology"] == pytest.approx(
        brier(np.full(len(held), report["base_rate_train"]), y))
    csv = table.to_csv(tmp_path / "d.csv").read_text().splitlines()
    assert len(csv) == len(table) + 1 and csv[0].startswith("match,unit,t,")
    fit = fit_model(table, folds=2, n_boot=3)
    params = ModelParams(**yaml.safe_load(model_yaml(fit, ["x"], 30.0)))
    assert params.nu1_hz == pytest.approx(fit["constants"]["nu1_hz"]["value"], rel=1e-4)
