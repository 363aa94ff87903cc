"""``gss calibrate`` (does the GSS predict goals?) and ``gss fit-model`` (learn ν1, ν2, τ).

Both read match logs with decision records — log files, folders of them, or a
tournament's results folder played with ``log: {decisions: true}`` — and split them
by match into training and held-out sets (docs/calibration.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from gsscli.cli.edge import command, fail, guarded

SourcesArg = Annotated[list[Path], typer.Argument(
    help="Match logs (.jsonl), folders of logs, or tournament results folders.")]
HorizonOpt = Annotated[float, typer.Option(
    "--horizon", min=0.1, max=3600.0,
    help="H, seconds: the outcome is the team that scores the next goal within H.")]
TableOpt = Annotated[Path | None, typer.Option(
    "--table", help="Also export the decision table (one row a decision) as CSV.")]


def _read(sources: list[Path], horizon: float, table: Path | None) -> Any:
    from gsscli.tournament.analysis.calibration_data import read_decisions

    data = read_decisions(sources, horizon_s=horizon)
    if not len(data):
        raise fail("the logs hold no decision (no robot ever took the ball)")
    if table is not None:
        try:
            data.to_csv(table)
        except OSError as exc:
            raise fail(f"{table}: cannot write the table ({exc.strerror or exc})") from None
        typer.echo(f"table: {table} ({len(data)} decisions)", err=True)
    return data


def _line(name: str, b: dict[str, Any]) -> str:
    return (f"{name}: Brier {b['brier']:.4f} (climatology {b['brier_climatology']:.4f}, "
            f"baseline {b['brier_baseline']:.4f}; skill {b['brier_skill']:+.3f}), log loss "
            f"{b['log_loss']:.4f} (climatology {b['log_loss_climatology']:.4f}, baseline "
            f"{b['log_loss_baseline']:.4f}); mean forecast {b['mean_forecast']:.3f}, "
            f"observed {b['base_rate_test']:.3f}")


@command("calibrate", epilog="Example:\n\n    gss calibrate results/calibration-data "
         "--json --plot reliability.png")
@guarded
def calibrate(
    sources: SourcesArg,
    horizon: HorizonOpt = 30.0,
    json_out: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
    plot: Annotated[Path | None, typer.Option(
        help="Draw the reliability diagram to this image (PNG, SVG, PDF).")] = None,
    table: TableOpt = None,
    bins: Annotated[int, typer.Option(min=2, max=100, help="Reliability bins.")] = 10,
    bootstrap: Annotated[int, typer.Option(
        min=10, max=100_000, help="Bootstrap draws (whole matches) for the bands.")] = 200,
) -> None:
    """Check p_own and p_opp against the next goal within H, on held-out matches.

    Brier score and log loss beside climatology and a logistic baseline, reliability
    bins with bootstrap bands, and the rank correlation of GSS with the goal difference.
    """
    from gsscli.cli.jsonout import dumps
    from gsscli.tournament.analysis.calibration import calibrate as run

    data = _read(sources, horizon, table)
    try:
        report = run(data, bins=bins, n_boot=bootstrap)
    except ValueError as exc:
        raise fail(str(exc)) from None
    report["horizon_s"] = horizon
    if plot is not None:
        from gsscli.tournament.analysis.calibration_plot import plot_reliability

        try:
            plot_reliability(report, plot)
        except OSError as exc:
            raise fail(f"{plot}: cannot write the plot ({exc.strerror or exc})") from None
        typer.echo(f"plot: {plot}", err=True)
    if json_out:
        typer.echo(dumps(report, indent=1))
        return
    m = report["matches"]
    typer.echo(f"held-out: {report['n']} decisions of {m['test']} matches "
               f"(training: {report['n_train']} of {m['train']}); H = {horizon:g} s")
    typer.echo(_line("p_own", report))
    typer.echo(_line("p_opp", report["opp"]))
    sp = report["spearman"]
    typer.echo(f"Spearman ρ(GSS, goal difference in H) = {sp['rho']:+.3f} "
               f"(p = {sp['p_value']:.2g}, n = {sp['n']})")


@command("fit-model", epilog="Example:\n\n    gss fit-model results/calibration-data "
         "-o configs/fitted_model.yaml")
@guarded
def fit_model(
    sources: SourcesArg,
    out: Annotated[Path, typer.Option("-o", "--out", help="The model config to write.")],
    horizon: HorizonOpt = 30.0,
    folds: Annotated[int, typer.Option(min=2, max=100, help="Cross-validation folds "
                                       "(by match, over the training matches).")] = 5,
    bootstrap: Annotated[int, typer.Option(min=0, max=10_000, help=(
        "Bootstrap refits (whole matches) for the intervals."))] = 50,
    nu2: Annotated[bool, typer.Option("--nu2/--no-nu2", help=(
        "Fit ν2 too (the dribble-time shift of docs/calibration.md)."))] = True,
    json_out: Annotated[bool, typer.Option("--json", help="Print the fit as JSON.")] = False,
    table: TableOpt = None,
) -> None:
    """Fit ν1, τ (and ν2) by maximum likelihood of the next goal within H.

    On the training matches; cross-validate by match; score the held-out matches
    before and after; write a model config (ModelParams) with the fitted constants.
    """
    from gsscli.cli.jsonout import dumps
    from gsscli.tournament.analysis.calibration_fit import fit_model as run
    from gsscli.tournament.analysis.calibration_fit import model_yaml

    data = _read(sources, horizon, table)
    try:
        fit = run(data, folds=folds, n_boot=bootstrap, fit_nu2=nu2)
    except ValueError as exc:
        raise fail(str(exc)) from None
    text = model_yaml(fit, [str(s) for s in sources], horizon)
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise fail(f"{out}: cannot write the model ({exc.strerror or exc})") from None
    if json_out:
        typer.echo(dumps(fit, indent=1))
        return
    typer.echo(text.rstrip())
    cv = fit["cv"]
    typer.echo(f"cross-validated log loss ({len(cv['folds'])} folds): paper "
               f"{cv['mean_paper']['log_loss']:.4f}, fitted {cv['mean_fitted']['log_loss']:.4f}")
    typer.echo(f"model: {out}", err=True)
