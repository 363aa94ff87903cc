"""results.jsonl read warily, written durably; expectations checked against known values.

Records here are built by hand (no simulator): what matters is what the reader
accepts, what it reports and skips, and what the summary and checks make of it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gsscli.tournament.analysis.stats import summarize_pairing
from gsscli.tournament.config import Expect, TournamentConfig
from gsscli.tournament.expect import check_expect
from gsscli.tournament.plan import MatchSpec, TournamentPlan, make_plan
from gsscli.tournament.results import (
    ResultsWriter,
    make_record,
    read_results,
    rewrite_results,
    without_timing,
)
from gsscli.tournament.summary import summarize


def plan(**kw: Any) -> TournamentPlan:
    data: dict[str, Any] = {"teams": [{"name": "A", "strategy": "gss"},
                                      {"name": "B", "strategy": "greedy"}],
                            "pairings": [{"teams": ["A", "B"],
                                          "expect": {"min_mean_goal_diff": 1.0}}],
                            "matches": 4, "seed": 9}
    data.update(kw)
    return make_plan(TournamentConfig.model_validate(data))


def record(spec: MatchSpec, score: tuple[int, int], wall: float = 0.1) -> dict[str, Any]:
    result = {"teams": ["A", "B"], "strategies": ["gss", "greedy"], "score": list(score),
              "half_scores": [list(score)], "duration_s": 60.0, "stats": {"A": {}, "B": {}},
              "seed": spec.seed, "events_count": 3, "swap_ends": spec.swap_ends}
    return make_record(spec, result, {"wall_s": wall, "worker": 1})


def write_lines(path: Path, lines: list[str], end: str = "\n") -> None:
    path.write_text("\n".join(lines) + end, encoding="utf-8")


def test_round_trip_and_canonical_rewrite(tmp_path: Path) -> None:
    p = plan()
    path = tmp_path / "results.jsonl"
    specs = p.specs()
    with ResultsWriter(path) as w:
        for s in reversed(specs):  # finishing order is not match order
            w.write(record(s, (2, s.match)))
    loaded = read_results(path, p)
    assert not loaded.problems and sorted(loaded.records) == [(0, m) for m in range(4)]
    rewrite_results(path, loaded)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert [json.loads(x)["match"] for x in lines] == [0, 1, 2, 3]
    assert not (tmp_path / "rejected.jsonl").exists()


def test_corrupt_and_truncated_lines_are_reported_and_skipped(tmp_path: Path) -> None:
    p = plan()
    path = tmp_path / "results.jsonl"
    s0, s1, s2, s3 = p.specs()
    good = json.dumps(record(s0, (3, 1)))
    wrong_seed = dict(record(s1, (0, 0)), seed=s1.seed + 1)
    wrong_teams = dict(record(s2, (5, 0)), teams=["A", "C"])
    bool_match = dict(record(s3, (1, 0)), match=True)
    truncated = json.dumps(record(s3, (9, 0)))[:40]
    write_lines(path, [good, "not json at all", json.dumps([1, 2]), json.dumps(wrong_seed),
                       json.dumps(wrong_teams), json.dumps(bool_match),
                       json.dumps(dict(record(s0, (0, 7)))), "", truncated], end="")
    loaded = read_results(path, p)
    assert list(loaded.records) == [(0, 0)]
    assert loaded.records[(0, 0)]["score"] == [3, 1]  # the first record of a match wins
    assert loaded.partial_tail
    lines = {int(msg.split(":")[1]): msg for msg in loaded.problems}
    assert sorted(lines) == [2, 3, 4, 5, 6, 7, 9]
    assert "not valid JSON" in lines[2] and "not a JSON object" in lines[3]
    assert "another config or base seed" in lines[4]
    assert "are not pairing 0's" in lines[5]
    assert "'match' is missing or not a non-negative integer" in lines[6]
    assert "a different record of pairing 0 match 0 than line 1" in lines[7]
    assert "not valid JSON" in lines[9] and lines[9].startswith(f"{path}:9: ")
    # The summary only ever sees the one valid match.
    s = summarize(p, loaded.records)
    assert s["matches_done"] == 1 and s["pairings"][0]["summary"]["goals_for"] == 3


def test_identical_duplicate_is_silently_deduped(tmp_path: Path) -> None:
    p = plan()
    path = tmp_path / "results.jsonl"
    s0 = p.specs()[0]
    write_lines(path, [json.dumps(record(s0, (1, 0), wall=0.1)),
                       json.dumps(record(s0, (1, 0), wall=0.7))])  # timing differs only
    loaded = read_results(path, p)
    assert not loaded.problems and len(loaded.records) == 1


def test_writer_ends_a_cut_line_before_appending(tmp_path: Path) -> None:
    p = plan()
    path = tmp_path / "results.jsonl"
    s0, s1 = p.specs()[:2]
    path.write_text(json.dumps(record(s0, (1, 0))) + "\n" + '{"pairing": 0, "ma',
                    encoding="utf-8")
    with ResultsWriter(path) as w:
        w.write(record(s1, (2, 2)))
    loaded = read_results(path, p)
    assert sorted(loaded.records) == [(0, 0), (0, 1)]
    assert len(loaded.problems) == 1 and ":2: not valid JSON" in loaded.problems[0]
    rewrite_results(path, loaded)
    rejected = [json.loads(x) for x in (tmp_path / "rejected.jsonl").read_text().splitlines()]
    assert rejected == [{"file": "results.jsonl", "line": 2, "reason": rejected[0]["reason"],
                         "text": '{"pairing": 0, "ma'}]
    assert len(path.read_text().splitlines()) == 2


def test_out_of_plan_indices_are_rejected(tmp_path: Path) -> None:
    p = plan()
    path = tmp_path / "results.jsonl"
    bad_pairing = dict(record(p.specs()[0], (1, 0)), pairing=3)
    bad_match = dict(record(p.specs()[0], (1, 0)), match=99)
    write_lines(path, [json.dumps(bad_pairing), json.dumps(bad_match)])
    loaded = read_results(path, p)
    assert not loaded.records
    assert "pairing 3 does not exist" in loaded.problems[0]
    assert "match 99 does not exist" in loaded.problems[1]


def test_summary_of_a_paired_pairing_matches_stats_directly() -> None:
    p = plan()
    scores = [(3, 1), (2, 2), (0, 1), (4, 0)]
    records = {(0, s.match): record(s, sc) for s, sc in zip(p.specs(), scores, strict=True)}
    out = summarize(p, records)["pairings"][0]
    direct = summarize_pairing([3, 2, 0, 4], [1, 2, 1, 0], pair_ids=[0, 0, 1, 1],
                               rng=np.random.default_rng(0)).to_dict()
    for key in ("wins", "draws", "losses", "mean_diff", "ci_t", "p_value", "win_rate_ci",
                "n_units"):
        assert out["summary"][key] == direct[key], key
    assert out["summary"]["mean_diff"] == pytest.approx(5 / 4)
    assert [m["score"] for m in out["matches"]] == [list(s) for s in scores]
    assert out["passed"] is True  # min_mean_goal_diff 1.0 <= 1.25
    assert without_timing(records[(0, 0)]).keys() == records[(0, 0)].keys() - {"timing"}


# --- expectations -------------------------------------------------------------------


TABLE1_A = np.array([9, 9, 10, 7, 10, 8, 9, 10, 10, 8])
TABLE1_B = np.array([0, 1, 0, 0, 1, 0, 0, 2, 0, 1])  # differences sum to 85: mean 8.5


def table1_summary() -> Any:
    return summarize_pairing(TABLE1_A, TABLE1_B, rng=np.random.default_rng(1))


def test_expect_passes_and_fails_with_measured_value_and_bound() -> None:
    s = table1_summary()
    assert s.mean_diff == pytest.approx(8.5)
    ok = check_expect(Expect(min_mean_goal_diff=8.0, min_win_rate=1.0, max_p_value=0.01,
                             min_goal_diff_ci_low=7.0), s, 0, ("GSS", "MC"))
    assert [c.ok for c in ok] == [True, True, True, True]
    bad = check_expect(Expect(min_mean_goal_diff=9.0, max_p_value=0.001), s, 0, ("GSS", "MC"))
    assert [c.ok for c in bad] == [False, False]
    assert bad[0].message() == ("GSS vs MC: mean goal difference 8.50 < 9.00 "
                                "(min_mean_goal_diff)")
    # 10 of 10 positive: Wilcoxon's exact p = 2 / 2**10.
    assert bad[1].measured == pytest.approx(0.001953125)
    assert "p-value 0.00195 > 0.001 (max_p_value; wilcoxon test)" in bad[1].message()


def test_a_significant_loss_never_passes_max_p_value() -> None:
    s = summarize_pairing(TABLE1_B, TABLE1_A, rng=np.random.default_rng(1))  # A loses all
    (c,) = check_expect(Expect(max_p_value=0.05), s, 0, ("A", "B"))
    assert c.measured == pytest.approx(0.001953125) and not c.ok
    assert "does not favour A" in c.message()


def test_interval_bound_uses_the_chosen_interval() -> None:
    s = table1_summary()
    (t,) = check_expect(Expect(min_goal_diff_ci_low=0.0), s, 0, ("A", "B"))
    (b,) = check_expect(Expect(min_goal_diff_ci_low=0.0, interval="bootstrap"), s, 0,
                        ("A", "B"))
    assert t.measured == pytest.approx(s.ci_t[0]) and b.measured == pytest.approx(
        s.ci_bootstrap[0])
    one = summarize_pairing([3], [0], rng=np.random.default_rng(0))  # no t interval from 1
    (u,) = check_expect(Expect(min_goal_diff_ci_low=0.0), one, 0, ("A", "B"))
    assert u.measured is None and not u.ok and "undefined" in u.message()


def test_no_match_fails_every_bound() -> None:
    checks = check_expect(Expect(min_mean_goal_diff=0.0, max_p_value=1.0), None, 0, ("A", "B"))
    assert [c.ok for c in checks] == [False, False]
    assert all("no match was played" in c.message() for c in checks)
