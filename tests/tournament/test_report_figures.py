"""`gss report --plot`: goal differences with their intervals on an axis of their own,
and for a round robin the cross table with the Bradley–Terry ratings (issue 14)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.tournament.analysis.plots import plot_goal_differences, plot_round_robin

runner = CliRunner()


def _tournament(tmp_path: Path, round_robin: bool) -> Path:
    cfg = {"teams": [{"name": "GSS", "strategy": "gss"}, {"name": "Greedy", "strategy": "greedy"},
                     {"name": "Random", "strategy": "random"}],
           "matches": 2, "seed": 1, "match": {"half_length_s": 10, "halves": 1}}
    if round_robin:
        cfg["round_robin"] = True
    else:
        cfg["pairings"] = [["GSS", "Greedy"]]
    path = tmp_path / "t.yaml"
    path.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "out"
    result = runner.invoke(app, ["tournament", str(path), "--out", str(out), "--workers", "1",
                                 "--json"])
    assert result.exit_code == 0, result.output
    return out


def _png(path: Path) -> bytes:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return data


def test_a_round_robin_report_draws_both_figures(tmp_path: Path) -> None:
    out = _tournament(tmp_path, round_robin=True)
    png = tmp_path / "gd.png"
    result = runner.invoke(app, ["report", str(out), "--plot", str(png)])
    assert result.exit_code == 0, result.output
    _png(png)
    _png(tmp_path / "gd-round-robin.png")
    assert f"picture: {tmp_path / 'gd-round-robin.png'}" in result.output


def test_pairings_only_draw_goal_differences(tmp_path: Path) -> None:
    import json

    out = _tournament(tmp_path, round_robin=False)
    summary = json.loads((out / "summary.json").read_text())
    with pytest.raises(ValueError, match="not a round robin"):
        plot_round_robin(summary, tmp_path / "rr.png")
    _png(plot_goal_differences(summary, tmp_path / "gd.png"))
    result = runner.invoke(app, ["report", str(out), "--plot", str(tmp_path / "x.png")])
    assert result.exit_code == 0, result.output
    assert not (tmp_path / "x-round-robin.png").exists()


def test_intervals_sit_on_their_own_axis(tmp_path: Path) -> None:
    import json

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = _tournament(tmp_path, round_robin=False)
    summary = json.loads((out / "summary.json").read_text())
    captured = []
    real = plt.subplots

    def spy(*args, **kwargs):  # type: ignore[no-untyped-def]
        fig, axes = real(*args, **kwargs)
        captured.append(axes)
        return fig, axes

    plt.subplots = spy
    try:
        plot_goal_differences(summary, tmp_path / "gd.png")
    finally:
        plt.subplots = real
    axes = captured[0][:, 0]
    assert len(axes) == 2  # one pairing: its histogram, then its intervals
    hist, intervals = axes
    assert hist.patches and not hist.lines[2:]  # bars and two lines, no error bars
    assert not intervals.patches and len(intervals.get_yticks()) >= 1
