"""`gss kicks fit` and `gss kicks show --trials`: a trial file drawn from the
simulator's kick model is fitted into a valid kick table that recovers the truth."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.models import Kick, KickTable, default_kick_table
from gsscli.configs.validation import load_model
from gsscli.sim.kickmodel import kick_stop

runner = CliRunner()
TRUE = {k.name: k for k in default_kick_table().kicks if k.name in ("forward", "back",
                                                                    "side-left")}


def trial_file(tmp_path: Path, n: int = 120, seed: int = 18, extra: str = "") -> Path:
    rng = np.random.default_rng(seed)
    lines = ["kick,x0_m,y0_m,heading_deg,x1_m,y1_m,operator"]
    for k in TRUE.values():
        for _ in range(n):
            x0, y0, h = rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), rng.uniform(-180, 180)
            _, _, x1, y1 = kick_stop(rng, k, x0, y0, math.radians(h))
            lines.append(f"{k.name},{x0:.5f},{y0:.5f},{h:.4f},{x1:.5f},{y1:.5f},ana")
    p = tmp_path / "trials.csv"
    p.write_text("\n".join(lines) + "\n" + extra, encoding="utf-8")
    return p


def test_fit_writes_a_valid_measured_table_that_recovers_the_truth(tmp_path: Path) -> None:
    trials = trial_file(tmp_path, extra="forward,0,0,0,oops,1\n")
    out = tmp_path / "fitted.yaml"
    res = runner.invoke(app, ["kicks", "fit", str(trials), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    assert f"{trials}:{3 * 120 + 2}: x1_m: 'oops' is not a number" in res.stderr
    rep = json.loads(res.stdout)
    table = load_model(KickTable, out)  # a valid kick table
    assert table.name == "fitted" and table.source is not None and "trials.csv" in table.source
    assert table.names() == list(TRUE)
    for k in table.kicks:
        true: Kick = TRUE[k.name]
        fit = rep["kicks"][k.name]
        assert k.status == "measured" and k.n == 120 == fit["n"]
        assert 0 <= fit["shapiro_p_r"] <= 1 and 0 <= fit["shapiro_p_theta"] <= 1
        for key, truth in (("mu_r", true.mu_r), ("sigma_r", true.sigma_r),
                           ("mu_theta_deg", true.mu_theta_deg),
                           ("sigma_theta_deg", true.sigma_theta_deg)):
            e = fit[key]
            assert getattr(k, key) == pytest.approx(e["value"], abs=1e-3)
            err = e["value"] - truth
            if key == "mu_theta_deg":
                err = math.remainder(err, 360)
            # One interval width ≈ 4 standard errors (tests/model/test_kickfit.py).
            assert abs(err) <= e["high"] - e["low"], (k.name, key, e, truth)


def test_show_overlays_the_trials_on_the_table(tmp_path: Path) -> None:
    trials = trial_file(tmp_path, n=20)
    out, png = tmp_path / "t.yaml", tmp_path / "fit.png"
    assert runner.invoke(app, ["kicks", "fit", str(trials), "-o", str(out)]).exit_code == 0
    res = runner.invoke(app, ["kicks", "show", str(out), "--trials", str(trials),
                              "--plot", str(png)])
    assert res.exit_code == 0, res.output
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    assert "measured" in res.stdout


def test_trials_are_drawn_in_the_kickers_frame() -> None:
    from gsscli.cli.kicks import _trial_points
    from gsscli.configs.trials import TrialSet

    # A robot at (1, 1) facing +y kicks the ball to (0, 1): 1 m to its left.
    one = np.array([1.0] * 3)
    ts = TrialSet(path="x", kick=("a",) * 3, x0=one, y0=one, heading=np.full(3, math.pi / 2),
                  x1=np.zeros(3), y1=one, lines=(2, 3, 4), problems=())
    x, y, out = _trial_points(ts)["a"]
    assert x == pytest.approx([0, 0, 0], abs=1e-12) and y == pytest.approx([1, 1, 1])
    assert not out.any()


def test_a_file_without_good_rows_exits_2(tmp_path: Path) -> None:
    p = tmp_path / "bad.csv"
    p.write_text("kick,x0_m,y0_m,heading_deg,x1_m,y1_m\nforward,a,b,c,d,e\n", encoding="utf-8")
    res = runner.invoke(app, ["kicks", "fit", str(p), "-o", str(tmp_path / "t.yaml")])
    assert res.exit_code == 2, res.output
    assert "no usable trial row" in res.stderr and f"{p}:2:" in res.stderr
    assert not (tmp_path / "t.yaml").exists()


def test_a_kick_with_too_few_trials_exits_2(tmp_path: Path) -> None:
    p = tmp_path / "few.csv"
    p.write_text("kick,x0_m,y0_m,heading_deg,x1_m,y1_m\nforward,0,0,0,2,0\n"
                 "forward,0,0,0,2.1,0.1\n", encoding="utf-8")
    res = runner.invoke(app, ["kicks", "fit", str(p), "-o", str(tmp_path / "t.yaml")])
    assert res.exit_code == 2, res.output
    assert "kick 'forward'" in res.stderr and "at least 3" in res.stderr
