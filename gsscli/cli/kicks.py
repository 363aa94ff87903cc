"""`gss kicks show` and `gss kicks fit`.

`gss kicks show` prints a kick table and, with ``--plot``, its μ ± σ regions (paper
Fig. 1a); `gss kicks fit` turns measured trials into a kick table, with intervals and
checks.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from gsscli.cli import jsonout
from gsscli.cli.edge import command, fail, guarded

if TYPE_CHECKING:
    from gsscli.configs.models import KickTable
    from gsscli.configs.trials import TrialSet
    from gsscli.model.kickfit import Estimate, KickFit, TableFit
    from gsscli.plotting import KickTrials

# Bad rows printed before the rest are only counted.
_SHOWN_PROBLEMS = 20

_SHOW_EXAMPLE = (
    "Examples:\n\n  gss kicks show kick_tables/aibo_ers7.yaml\n\n"
    "  gss kicks show kick_tables/aibo_ers7.yaml --plot kicks.png\n\n"
    "  gss kicks show my_table.yaml --trials trials.csv --plot kicks.png"
)
_FIT_EXAMPLE = """
Examples:

    gss kicks fit trials.csv -o kick_tables/my_robot.yaml --plot fit.png

    gss kicks fit trials.csv -o my_robot.yaml --json --drop-outliers

The CSV needs the columns kick,x0_m,y0_m,heading_deg,x1_m,y1_m (ball before the
kick, the robot's heading then, where the ball stopped; extra columns are ignored).
Bad rows are reported with their line number and left out. A trial is flagged as an
outlier when its distance or angle has |modified z| = |0.6745 (x − median) / MAD|
> 3.5 within its kick; the table holds the fit over all good trials unless
--drop-outliers is given (then the fit without the flagged ones).
"""


def _print_problems(problems: tuple[str, ...]) -> None:
    for line in problems[:_SHOWN_PROBLEMS]:
        typer.echo(f"warning: {line} (row left out)", err=True)
    if len(problems) > _SHOWN_PROBLEMS:
        typer.echo(f"warning: ... and {len(problems) - _SHOWN_PROBLEMS} more bad rows",
                   err=True)


def _trial_points(trials: TrialSet) -> KickTrials:
    """Each kick's stop points in its kicker's frame, with the fit's outlier flags."""
    import numpy as np

    from gsscli.model.kickfit import MIN_TRIALS, fit_kick, polar_trials

    r, th = polar_trials(trials.x0, trials.y0, trials.heading, trials.x1, trials.y1)
    out: dict[str, Any] = {}
    for name in trials.names():
        sel = trials.select(name)
        flags = np.zeros(int(sel.sum()), dtype=bool)
        if sel.sum() >= MIN_TRIALS:  # flags only; the bootstrap is not needed here
            flags = fit_kick(r[sel], th[sel], np.random.default_rng(0), n_boot=1).outliers
        out[name] = (r[sel] * np.cos(th[sel]), r[sel] * np.sin(th[sel]), flags)
    return out


def _plot(table: KickTable, plot: Path, trials: KickTrials | None) -> None:
    from gsscli.cli.core import literal_plot_text
    from gsscli.plotting import kicks_figure, save

    try:
        with literal_plot_text():
            save(kicks_figure(table, trials=trials), plot)
    except OSError as exc:
        raise fail(f"{plot}: cannot write the picture ({exc.strerror or exc})") from None


@command("show", epilog=_SHOW_EXAMPLE)
@guarded
def show(
    table: Annotated[Path, typer.Argument(help="Kick table YAML (see kick_tables/).",
                                          show_default=False)],
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="Draw each kick's μ ± σ region around a robot (Fig. 1a) to this PNG.")]
        = None,
    trials: Annotated[Path | None, typer.Option(
        "--trials", help="A trial CSV (as for `gss kicks fit`) to overlay on the --plot.")]
        = None,
) -> None:
    """Show a kick table, and optionally draw where each kick stops the ball."""
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    from gsscli.configs.models import KickTable
    from gsscli.configs.validation import load_model

    kt = load_model(KickTable, table)
    points = None
    if trials is not None:
        if plot is None:
            raise fail("--trials is drawn on the picture: give --plot PATH too")
        from gsscli.configs.trials import read_trials

        ts = read_trials(trials)
        _print_problems(ts.problems)
        points = _trial_points(ts)
    # Names, notes and the source are the user's text: literal (Text), never markup.
    t = Table(title=Text(f"Kick table {kt.name}", style="bold"),
              caption=None if kt.source is None else Text(kt.source, style="table.caption"))
    # A fitted table's notes (its intervals) are long: printed under the table instead.
    fitted = any(k.n is not None for k in kt.kicks)
    cols = ("kick", "μ_r (m)", "μ_θ (°)", "σ_r (m)", "σ_θ (°)", *(("n",) if fitted else ()),
            "status", *(() if fitted else ("note",)))
    for col in cols:
        t.add_column(col, justify="left" if col in ("kick", "status", "note") else "right")
    for k in kt.kicks:
        n = ("" if k.n is None else str(k.n),) if fitted else ()
        note = () if fitted else (Text(k.note or ""),)
        t.add_row(Text(k.name), f"{k.mu_r:.2f}", f"{k.mu_theta_deg:+.1f}", f"{k.sigma_r:.2f}",
                  f"{k.sigma_theta_deg:.1f}", *n, Text(k.status), *note)
    con = Console()
    con.print(t)
    for k in kt.kicks if fitted else ():
        if k.note:
            con.print(Text(f"{k.name}: {k.note}"))
    if plot is not None:
        _plot(kt, plot, points)
        con.print(Text(f"picture: {plot}"))


def _est(e: Estimate, deg: bool = False) -> dict[str, float]:
    f = math.degrees if deg else float
    return {"value": f(e.value), "low": f(e.low), "high": f(e.high)}


def _fit_dict(f: KickFit, lines: tuple[int, ...]) -> dict[str, Any]:
    return {
        "n": f.n,
        "mu_r": _est(f.mu_r), "sigma_r": _est(f.sigma_r),
        "mu_theta_deg": _est(f.mu_theta, True), "sigma_theta_deg": _est(f.sigma_theta, True),
        "shapiro_p_r": f.normality_r, "shapiro_p_theta": f.normality_theta,
        "outlier_lines": [ln for ln, o in zip(lines, f.outliers, strict=True) if o],
    }


def fit_report(res: TableFit, trials: TrialSet, out: Path) -> dict[str, Any]:
    """Return the JSON of `gss kicks fit`: per kick the fit of all trials and the robust one."""
    kicks = {}
    for name, f in res.fits.items():
        d = _fit_dict(f, res.lines[name])
        d["robust"] = None if f.robust is None else _fit_dict(
            f.robust, tuple(ln for ln, o in zip(res.lines[name], f.outliers, strict=True)
                            if not o))
        d["written"] = "robust" if res.drop_outliers and f.robust is not None else "all"
        kicks[name] = d
    return {"table": str(out), "trials": trials.path, "good_rows": len(trials.kick),
            "bad_rows": list(trials.problems), "confidence": 0.95,
            "outlier_rule": "|0.6745 (x - median) / MAD| > 3.5 for r or theta, per kick",
            "kicks": kicks}


def _ci(e: Estimate, deg: bool = False, digits: int = 2) -> str:
    f = math.degrees if deg else float
    return f"{f(e.value):.{digits}f} [{f(e.low):.{digits}f}, {f(e.high):.{digits}f}]"


def _render_fit(res: TableFit, rep: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    t = Table(title=Text(f"Kick fit from {rep['trials']} (95% bootstrap intervals)",
                         style="bold"))
    for col in ("kick", "n", "μ_r (m)", "σ_r (m)", "μ_θ (°)", "σ_θ (°)", "Shapiro p (r, θ)",
                "outliers (lines)"):
        t.add_column(col, justify="left" if col in ("kick", "outliers (lines)") else "right")
    for name, f in res.fits.items():
        for label, g in ((name, f), ("  without outliers", f.robust)):
            if g is None:
                continue
            lines = rep["kicks"][name]["outlier_lines"]
            t.add_row(Text(label), str(g.n), _ci(g.mu_r), _ci(g.sigma_r, digits=3),
                      _ci(g.mu_theta, True, 1), _ci(g.sigma_theta, True, 1),
                      f"{g.normality_r:.3f}, {g.normality_theta:.3f}",
                      ", ".join(map(str, lines)) if g is f else "")
    con = Console()
    con.print(t)
    con.print("normality: Shapiro–Wilk p-values; below 0.05 the Gaussian model is doubtful")
    con.print(f"outliers: {rep['outlier_rule']}; "
              + ("the table holds the fit without them (--drop-outliers)" if res.drop_outliers
                 else "the table holds the fit over all good trials (see --drop-outliers)"))
    con.print(Text(f"kick table: {rep['table']} ({len(res.fits)} kicks, status measured)"))


def _write_table(table: KickTable, out: Path, trials: Path) -> None:
    import yaml

    head = (f"# Kick table fitted by `gss kicks fit {trials.name}` (gsscli): each kick's\n"
            "# note gives its n, 95% bootstrap intervals and Shapiro-Wilk p-values.\n")
    body = yaml.safe_dump(table.model_dump(mode="json", exclude_none=True), sort_keys=False,
                          allow_unicode=True, width=100)
    try:
        out.write_text(head + body, encoding="utf-8")
    except OSError as exc:
        raise fail(f"{out}: cannot write the kick table ({exc.strerror or exc})") from None


@command("fit", epilog=_FIT_EXAMPLE)
@guarded
def fit(
    trials: Annotated[Path, typer.Argument(help="Trial CSV: kick,x0_m,y0_m,heading_deg,"
                                           "x1_m,y1_m.", show_default=False)],
    out: Annotated[Path, typer.Option("--out", "-o", help="The kick table YAML to write.",
                                      show_default=False)],
    as_json: Annotated[bool, typer.Option("--json", help="Print the fit as one JSON object.")]
        = False,
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="Draw the fitted table with the trials over it (Fig. 1a) to this PNG.")]
        = None,
    drop_outliers: Annotated[bool, typer.Option(
        "--drop-outliers", help="Write the fit without the flagged outliers.")] = False,
    name: Annotated[str | None, typer.Option(
        help="The table's name (default: the output file's name).")] = None,
    seed: Annotated[int, typer.Option(min=0, max=2**63 - 1,
                                      help="Seed of the bootstrap's generator.")] = 0,
    bootstrap: Annotated[int, typer.Option(min=100, max=100_000,
                                           help="Bootstrap resamples.")] = 2000,
) -> None:
    """Fit a kick table from measured trials: μ and σ per kick, intervals, checks."""
    import numpy as np

    from gsscli.configs.trials import read_trials
    from gsscli.model.kickfit import fit_table

    ts = read_trials(trials)
    _print_problems(ts.problems)
    try:
        res = fit_table(ts, np.random.default_rng(seed), name=(name or out.stem)[:120],
                        n_boot=bootstrap, drop_outliers=drop_outliers)
    except ValueError as exc:
        raise fail(f"{trials}: {exc}") from None
    _write_table(res.table, out, trials)
    if plot is not None:
        pts = {}
        from gsscli.model.kickfit import polar_trials

        r, th = polar_trials(ts.x0, ts.y0, ts.heading, ts.x1, ts.y1)
        for k, f in res.fits.items():
            sel = ts.select(k)
            pts[k] = (r[sel] * np.cos(th[sel]), r[sel] * np.sin(th[sel]), f.outliers)
        _plot(res.table, plot, pts)
    rep = fit_report(res, ts, out)
    if plot is not None:
        rep["plot"] = str(plot)
    if as_json:
        typer.echo(jsonout.dumps(rep))
        return
    _render_fit(res, rep)
    if plot is not None:
        typer.echo(f"picture: {plot}")
