"""The paper's figures as commands: each writes a readable PNG with a title, axes in
metres and a colour bar that says what it shows. The PNGs also go to
``$GSS_ARTEFACT_DIR`` when it is set — look at them."""

from __future__ import annotations

import os
import shutil
import struct
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from gsscli import api
from gsscli.cli import app
from gsscli.configs.models import Kick, KickTable, default_kick_table
from gsscli.plotting import decision_figure, heatmap_figure, kicks_figure

ROOT = Path(__file__).resolve().parents[2]
SITUATIONS = ROOT / "configs" / "situations"
KICK_TABLE = ROOT / "kick_tables" / "aibo_ers7.yaml"
runner = CliRunner()


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert head[12:16] == b"IHDR"
    w, h = struct.unpack(">II", head[16:24])
    return int(w), int(h)


def _keep(path: Path) -> None:
    if d := os.environ.get("GSS_ARTEFACT_DIR"):
        Path(d).mkdir(parents=True, exist_ok=True)
        shutil.copy(path, Path(d) / path.name)


def _check_png(path: Path) -> None:
    w, h = _png_size(path)
    assert 800 <= w <= 2400 and 600 <= h <= 2000, (w, h)
    assert path.stat().st_size > 20_000  # a picture, not an empty canvas
    _keep(path)


def _check_figure(fig: Any) -> None:
    """Title, axes in metres, a labelled colour bar."""
    import matplotlib.pyplot as plt

    ax, cbar = fig.axes[0], fig.axes[-1]
    assert len(fig.axes) == 2
    assert ax.get_title()
    assert "(m)" in ax.get_xlabel() and "(m)" in ax.get_ylabel()
    assert cbar.get_ylabel(), "the colour bar must say what it shows"
    plt.close(fig)


@pytest.mark.parametrize("cmd, name", [
    (["kicks", "show", str(KICK_TABLE), "--plot"], "kicks_aibo_ers7.png"),
    (["score", str(SITUATIONS / "fig2b_leading_pass.yaml"), "--heatmap"], "heatmap_fig2b.png"),
    (["decide", str(SITUATIONS / "fig2a_out_of_field.yaml"), "--plot"], "decide_fig2a.png"),
    (["decide", str(SITUATIONS / "fig2b_leading_pass.yaml"), "--plot"], "decide_fig2b.png"),
])
def test_figure_commands_write_pngs(tmp_path: Path, cmd: list[str], name: str) -> None:
    out = tmp_path / name
    res = runner.invoke(app, [*cmd, str(out)])
    assert res.exit_code == 0, res.output
    _check_png(out)


def test_kicks_figure_has_a_region_per_kick() -> None:
    from matplotlib.patches import Wedge

    table = default_kick_table()
    fig = kicks_figure(table)
    wedges = [p for p in fig.axes[0].patches if isinstance(p, Wedge)]
    assert len(wedges) == len(table.kicks)
    # forward: μ ± σ = 2.20 ± 0.78 m, 0 ± 14.6°
    fwd = wedges[table.names().index("forward")]
    assert fwd.r == pytest.approx(2.98) and fwd.width == pytest.approx(1.56)
    assert (fwd.theta1, fwd.theta2) == pytest.approx((-14.6, 14.6))
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any(lb.startswith("forward") and "measured" in lb for lb in labels)
    _check_figure(fig)


def test_kicks_figure_frames_a_one_kick_table() -> None:
    table = KickTable(name="one", kicks=[Kick(name="k", mu_r=0.5, mu_theta_deg=-120,
                                               sigma_r=0.1, sigma_theta_deg=10)])
    fig = kicks_figure(table)
    x0, x1 = fig.axes[0].get_xlim()
    y0, y1 = fig.axes[0].get_ylim()
    mx, my = 0.5 * -0.5, 0.5 * -(3 ** 0.5) / 2
    assert x0 < mx < x1 and y0 < my < y1 and x0 < 0 < x1 and y0 < 0 < y1
    _check_figure(fig)


def test_heatmap_and_decision_figures_are_labelled() -> None:
    sit = api.load_situation(SITUATIONS / "fig2b_leading_pass.yaml")
    _check_figure(heatmap_figure(sit, resolution_m=0.1))
    dm = api.decide(sit)
    _check_figure(decision_figure(dm, sit.team.field, sit.own, sit.opponents,
                                  sit.team.robot.radius_m, "decision map"))


def test_decision_figure_marks_each_alternative() -> None:
    sit = api.load_situation(SITUATIONS / "fig2b_leading_pass.yaml")
    dm = api.decide(sit)
    fig = decision_figure(dm, sit.team.field, sit.own, sit.opponents,
                          sit.team.robot.radius_m, "decision map", top=3)
    marked = [tuple(line.get_xydata()[0]) for line in fig.axes[0].get_lines()
              if line.get_markeredgecolor() == "orange"]
    assert marked == [pytest.approx(a.target) for a in dm.alternatives(3)]
    assert len(marked) == 3
    _check_figure(fig)


def test_a_plot_that_cannot_be_written_is_a_clean_error(tmp_path: Path) -> None:
    res = runner.invoke(app, ["kicks", "show", str(KICK_TABLE), "--plot",
                              str(tmp_path / "missing" / "k.png")])
    assert res.exit_code == 2
    assert res.stderr.startswith("error: ") and "Traceback" not in res.output
