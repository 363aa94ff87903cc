"""`gss report` and analysis.report: the Table-1-like per-match table, the summary with
intervals and p-value, the round-robin cross table and ratings, the JSON, Markdown
and CSV writers, the plot, and partial or damaged folders. Folders are built by hand
from known scores, so every figure is checkable."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.tournament.analysis.report import CSV_COLUMNS, running_table, to_csv, to_markdown
from gsscli.tournament.config import TournamentConfig
from gsscli.tournament.folder import Folder
from gsscli.tournament.plan import make_plan
from gsscli.tournament.results import ResultsWriter, make_record
from gsscli.tournament.summary import summarize

runner = CliRunner()

# The paper's Table 1 shape: GSS wins all 10, mean goal difference 8.5.
TABLE1 = [(9, 0), (9, 1), (10, 0), (7, 0), (10, 1), (8, 0), (9, 0), (10, 2), (10, 0), (8, 1)]


def build(folder: Path, data: dict[str, Any], scores: dict[int, list[tuple[int, int]]]) -> Any:
    """A tournament folder as `gss tournament` leaves it, with the given scores."""
    cfg = TournamentConfig.model_validate(data)
    plan = make_plan(cfg)
    Folder(folder).prepare(cfg, plan, resume=False, workers=1, config_file=None)
    with ResultsWriter(folder / "results.jsonl") as w:
        for p in plan.pairings:
            for m, (a, b) in enumerate(scores.get(p.index, [])):
                spec = plan.spec(p.index, m)
                result = {"teams": list(p.teams), "strategies": list(p.strategies),
                          "score": [a, b], "half_scores": [[a, b]], "duration_s": 1.0,
                          "stats": {}, "seed": spec.seed, "events_count": 0,
                          "swap_ends": spec.swap_ends}
                w.write(make_record(spec, result, {"wall_s": 0.0, "worker": 0}))
    return plan


def table1_folder(tmp_path: Path, n: int = 10) -> Path:
    folder = tmp_path / "t1"
    build(folder, {"name": "Table 1", "teams": [{"name": "GSS", "strategy": "gss"},
                                                 {"name": "MC", "strategy": "greedy"}],
                   "pairings": [{"teams": ["GSS", "MC"],
                                 "expect": {"min_mean_goal_diff": 9.0}}],
                   "matches": 10, "paired": False, "seed": 1}, {0: TABLE1[:n]})
    return folder


def report(*args: str | Path) -> Any:
    result = runner.invoke(app, ["report", *map(str, args)])
    assert result.exit_code == 0, result.output
    return result


def test_table_is_like_the_paper_s_with_intervals_and_p(tmp_path: Path) -> None:
    out = report(table1_folder(tmp_path)).stdout
    assert "GSS's score first" in out
    rows = [ln for ln in out.splitlines() if ln.startswith("│") and "→" in ln]
    assert len(rows) == 10
    cells = [[c.strip() for c in r.strip("│").split("│")] for r in rows]
    assert [(int(c[3]), int(c[4])) for c in cells] == TABLE1  # GSS first, in match order
    assert "10 – 0 – 0" in out and "+8.50" in out
    assert "p-value (Wilcoxon signed-rank, two-sided)" in out and "0.00195" in out
    assert "[0.72, 1.00]" in out  # Wilson interval of 10 of 10
    assert "FAIL GSS vs MC: mean goal difference 8.50 < 9.00 (min_mean_goal_diff)" in out


def test_json_is_the_summary_and_csv_and_md_agree(tmp_path: Path) -> None:
    folder = table1_folder(tmp_path)
    data = json.loads(report(folder, "--format", "json").stdout)
    s = data["pairings"][0]["summary"]
    assert (s["wins"], s["goals_for"], s["goals_against"]) == (10, 90, 5)
    assert s["mean_diff"] == pytest.approx(8.5) and s["test_name"] == "wilcoxon"
    rows = list(csv.DictReader(io.StringIO(report(folder, "--format", "csv").stdout)))
    assert list(rows[0]) == CSV_COLUMNS and len(rows) == 1
    assert float(rows[0]["mean_diff"]) == pytest.approx(8.5)
    assert float(rows[0]["ci_t_lo"]) == pytest.approx(s["ci_t"][0])
    assert rows[0]["expect_passed"] == "False"
    md = report(folder, "--format", "md").stdout
    assert md.startswith("# Table 1\n")
    assert "| match | seed | ends (1st half) | GSS | MC | diff |" in md
    assert "| 8 | " in md and "| 10 | 2 | +8 |" in md
    assert "- **FAIL**: GSS vs MC: mean goal difference 8.50 < 9.00" in md


def test_partial_and_corrupt_folder_is_reported_not_mixed(tmp_path: Path) -> None:
    folder = table1_folder(tmp_path, n=4)
    with (folder / "results.jsonl").open("a", encoding="utf-8") as fh:
        fh.write('{"pairing": 0, "match": 4, "score": [1\n')
    result = report(folder, "--format", "json")
    assert f"warning: {folder / 'results.jsonl'}:5: not valid JSON" in result.stderr
    data = json.loads(result.stdout)
    assert (data["matches_done"], data["matches_total"], data["complete"]) == (4, 10, False)
    assert "partial: 4 of 10 matches" in report(folder).stdout


def test_round_robin_cross_table_and_ratings(tmp_path: Path) -> None:
    folder = tmp_path / "rr"
    teams = [{"name": n, "strategy": "greedy"} for n in ("A", "B", "C")]
    # A-B: 2-0, 1-1; A-C: 3-0, 0-1; B-C: 1-0, 2-0 (pairings in team order, paired design).
    plan = build(folder, {"teams": teams, "round_robin": True, "matches": 2, "seed": 2},
                 {0: [(2, 0), (1, 1)], 1: [(3, 0), (0, 1)], 2: [(1, 0), (2, 0)]})
    assert [p.teams for p in plan.pairings] == [("A", "B"), ("A", "C"), ("B", "C")]
    data = json.loads(report(folder, "--format", "json").stdout)
    ct = data["cross_table"]
    assert ct["wins"] == [[0, 1, 1], [0, 0, 2], [1, 0, 0]]
    assert ct["goal_diff"][0] == [0, 2, 2]
    bt = data["bradley_terry"]
    assert bt["teams"] == ["A", "B", "C"] and sum(bt["rating"]) == pytest.approx(0.0, abs=1e-6)
    assert bt["rating"][2] < min(bt["rating"][0], bt["rating"][1])  # C won 1 of 4
    out = report(folder).stdout
    assert "Cross table" in out and "1-1-0 (+2)" in out and "Bradley–Terry" in out
    md = to_markdown(data)
    assert "## Cross table" in md and "## Bradley–Terry ratings" in md


def test_plot_draws_a_png(tmp_path: Path) -> None:
    png = tmp_path / "gd.png"
    result = report(table1_folder(tmp_path), "--plot", png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert "picture:" in result.stderr


def test_plot_axes_and_interval(tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gsscli.tournament.analysis.plots import plot_goal_differences

    folder = table1_folder(tmp_path)
    data = json.loads(report(folder, "--format", "json").stdout)
    captured: list[Any] = []
    original = plt.close
    plt.close = lambda fig=None: captured.append(fig)
    try:
        plot_goal_differences(data, tmp_path / "x.png")
    finally:
        plt.close = original
    ax, intervals = captured[0].axes  # the histogram, and its intervals on their own axis
    assert "goal difference" in intervals.get_xlabel() and ax.get_ylabel() == "matches"
    labels = [t.get_text() for t in intervals.get_legend().get_texts()]
    lo, hi = data["pairings"][0]["summary"]["ci_t"]
    assert f"95% interval (t) [{lo:+.2f}, {hi:+.2f}]" in labels
    assert not intervals.patches  # no bar among the intervals
    heights = sorted(int(p.get_height()) for p in ax.patches)
    assert sum(heights) == 10  # one bar a goal difference, counting matches
    original(captured[0])


def test_report_errors_exit_2(tmp_path: Path) -> None:
    result = runner.invoke(app, ["report", str(tmp_path / "nothing")])
    assert result.exit_code == 2 and "no such folder" in result.stderr
    result = runner.invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2 and "no manifest.json" in result.stderr
    empty = tmp_path / "empty"
    build(empty, {"teams": [{"name": "A", "strategy": "gss"}, {"name": "B", "strategy": "gss"}],
                  "pairings": [["A", "B"]], "matches": 2}, {})
    assert "no match played yet" in report(empty).stdout
    result = runner.invoke(app, ["report", str(empty), "--plot", str(tmp_path / "p.png")])
    assert result.exit_code == 2 and "nothing to plot" in result.stderr


def test_summary_is_deterministic_and_csv_handles_unplayed(tmp_path: Path) -> None:
    plan = build(tmp_path / "d", {"teams": [{"name": "A", "strategy": "gss"},
                                            {"name": "B", "strategy": "gss"},
                                            {"name": "C", "strategy": "gss"}],
                                  "pairings": [["A", "B"], ["B", "C"]], "matches": 2}, {})
    empty = summarize(plan, {})
    rows = list(csv.DictReader(io.StringIO(to_csv(empty))))
    assert [r["matches_done"] for r in rows] == ["0", "0"] and rows[0]["mean_diff"] == ""
    assert json.dumps(summarize(plan, {})) == json.dumps(empty)


def test_running_table_counts() -> None:
    from rich.console import Console

    console = Console(file=io.StringIO(), width=100)
    console.print(running_table([{"title": "A vs B", "done": 4, "planned": 10, "wins": 3,
                                  "draws": 0, "losses": 1, "goals_for": 9,
                                  "goals_against": 3}]))
    text = console.file.getvalue()  # type: ignore[attr-defined]
    assert "4/10" in text and "3-0-1" in text and "+1.50" in text


def test_paired_round_robin_rates_each_seed_as_one_game(tmp_path: Path) -> None:
    """The two ends-swapped matches of a seed are not independent games: Bradley–Terry
    takes their summed score as one game, while the cross table stays per match."""
    import numpy as np

    from gsscli.tournament.analysis.ratings import bradley_terry

    folder = tmp_path / "rr2"
    teams = [{"name": n, "strategy": "greedy"} for n in ("A", "B", "C")]
    # Per seed (two matches): A-B 1-0 + 0-3 = 1-3 → B; A-C 2-0 + 1-1 = 3-1 → A;
    # B-C 0-1 + 0-1 = 0-2 → C. One game each: B beat A, A beat C, C beat B.
    build(folder, {"teams": teams, "round_robin": True, "matches": 2, "seed": 5},
          {0: [(1, 0), (0, 3)], 1: [(2, 0), (1, 1)], 2: [(0, 1), (0, 1)]})
    data = json.loads(report(folder, "--format", "json").stdout)
    assert data["cross_table"]["wins"][0] == [0, 1, 1]  # per match, A beat B once
    unit_wins = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]], dtype=float)
    expected = bradley_terry(["A", "B", "C"], unit_wins)
    assert data["bradley_terry"]["rating"] == pytest.approx(list(expected.rating))
    assert data["bradley_terry_unit"] == "seed (both ends)"
