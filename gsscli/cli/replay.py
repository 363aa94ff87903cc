"""`gss replay`: a match log → one self-contained HTML replay.

`gss kicks show` lives in :mod:`gsscli.cli.kicks`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from gsscli.cli.edge import command, fail, guarded

_REPLAY_EXAMPLE = """
Examples:

    gss match configs/match.yaml --log match.jsonl --decisions
    gss replay match.jsonl -o match.html

writes match.html: open it in any browser (it needs no network). Click a kick in
the event list to see the decision map its robot evaluated. Without --decisions the
log has no decision data and the replay shows each kick's target only.

    gss replay results/ci-regression --match 3 -o m3.html

replays match 3 of a tournament (from its kept log, or by re-playing it).
"""


@command("replay", epilog=_REPLAY_EXAMPLE)
@guarded
def replay(
    log: Annotated[Path, typer.Argument(help="Match event log (JSON Lines) from "
                                        "`gss match --log`, or a tournament's results "
                                        "folder (with --match).", show_default=False)],
    out: Annotated[Path, typer.Option("--out", "-o", help="The HTML file to write.",
                                      show_default=False)],
    title: Annotated[str | None, typer.Option(
        help="Page title (default: teams, strategies and seed).")] = None,
    match: Annotated[int | None, typer.Option(
        "--match", min=0, help="With a results folder: the match to replay, counting from "
        "0 over all matches, pairing by pairing (as `gss report FOLDER --match N`).")
    ] = None,
) -> None:
    """Turn a match log into one self-contained HTML replay, with the decision behind every kick.

    Given a tournament's results folder and --match N, it replays match N from its
    kept event log (`log: {events: true}` in the tournament config), or else by
    playing the match again from its seed (deterministic: the same match) and says
    which.
    """
    from gsscli.errors import LogFormatError
    from gsscli.replay import build_replay

    if log.is_dir():
        if match is None:
            raise fail(f"{log}: is a directory; for a tournament's results folder give "
                       "--match N to replay one of its matches")
        from gsscli import api

        try:
            path, how = api.replay_tournament_match(log, match, out, title=title)
        except LogFormatError as exc:
            raise fail(str(exc)) from None
        except OSError as exc:
            raise fail(f"{out}: cannot write the replay ({exc.strerror or exc})") from None
        typer.echo(f"{how}")
        typer.echo(f"replay: {path} ({path.stat().st_size / 1e6:.1f} MB) — open it in a "
                   "browser")
        return
    if match is not None:
        raise fail("--match needs a tournament's results folder, not a log file")
    try:
        path = build_replay(log, out, title=title)
    except LogFormatError as exc:  # not a readable match log
        raise fail(str(exc) if str(exc).startswith(str(log)) else f"{log}: {exc}") from None
    except OSError as exc:
        raise fail(f"{out}: cannot write the replay ({exc.strerror or exc})") from None
    size = path.stat().st_size
    typer.echo(f"replay: {path} ({size / 1e6:.1f} MB) — open it in a browser")

