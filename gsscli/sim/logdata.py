"""Match event logs as analysis data: one row a kick (in the spirit of SPADL).

:func:`load_log` reads a log (``gss match --log``, a tournament's kept log) into a
:class:`MatchLog` of plain records, or of pandas DataFrames (``frame=True``; pandas is
the optional extra ``gsscli[analysis]``). ``gsscli.api.load_log`` is this function.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gsscli.sim.log import read_log

__all__ = ["ACTION_COLUMNS", "MatchLog", "data_frame", "kick_actions", "load_log"]


def data_frame(rows: list[dict[str, Any]], columns: list[str] | None = None) -> Any:
    """``rows`` as a pandas DataFrame (ImportError naming the extra without pandas)."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("frame=True needs pandas: pip install 'gsscli[analysis]'") from None
    return pd.DataFrame(rows, columns=columns)


#: The columns of :attr:`MatchLog.actions`, one row per kick (in the spirit of SPADL).
ACTION_COLUMNS = ["time_s", "half", "team", "team_index", "robot", "kick", "start_x",
                  "start_y", "target_x", "target_y", "end_x", "end_y", "on_target",
                  "outcome", "outcome_robot"]


@dataclass
class MatchLog:
    """A match event log read by :func:`load_log`.

    header : the log's header (teams, field, seed, ...; :mod:`gsscli.sim.log`).
    events : every record but the header and frames (kicks, takes, goals, outs,
        penalties, ...), world frame, as logged.
    actions : one row per kick (:data:`ACTION_COLUMNS`): the match clock ``time_s``,
        ``half`` (0-based), the kicker's ``team`` (name) and ``team_index`` (0 = A),
        ``robot`` (global index 0–7), ``kick`` (name), where the ball started
        (``start_x/y``, m, world frame), the strategy's intended stop (``target_x/y``,
        None if it gave none), where the drawn free roll would stop (``end_x/y``),
        ``on_target`` (that roll enters the attacked goal) and ``outcome``: what ended
        the kick — ``goal``, ``own_goal``, ``out``, ``pass`` (a team-mate took it, no
        opponent touched it on the way), ``self_pass`` (the kicker took it again,
        likewise), ``recovered`` (the own team took it after an opponent touched it),
        ``lost`` (an opponent took it), ``penalty`` (the kicker's team was penalised
        first) or ``none`` (the half ended); ``outcome_robot`` the robot that took it
        or scored (None otherwise).
    frames : the ``frame`` records (positions over time), if any.

    With ``frame=True`` the three lists are pandas DataFrames.
    """

    header: dict[str, Any]
    events: Any
    actions: Any
    frames: Any


def _kick_outcome(ev: dict[str, Any], kick: dict[str, Any]) -> tuple[str, Any] | None:
    """Return how event ``ev`` ends the open ``kick`` (outcome, robot), or None if not."""
    kind = ev.get("type")
    own = ev.get("team_index") == kick["team_index"]
    if kind == "take":
        return ("self_pass" if ev.get("self_pass") else "pass" if "pass_from" in ev
                else "recovered" if own else "lost", ev.get("robot"))
    if kind == "goal":
        return ("goal" if own else "own_goal", ev.get("robot"))
    if kind == "out":
        return ("out", None)
    if kind == "penalty" and own:
        return ("penalty", None)
    if kind in ("kickoff", "end"):
        return ("none", None)
    return None


def kick_actions(events: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Return one row a kick of ``events`` (log records, header and frames left out).

    :data:`ACTION_COLUMNS`, the outcome from the event that ended the kick.
    """
    rows: list[dict[str, Any]] = []
    open_kick: dict[str, Any] | None = None
    half = 0

    def close(outcome: str, robot: Any = None) -> None:
        nonlocal open_kick
        if open_kick is not None:
            open_kick["outcome"], open_kick["outcome_robot"] = outcome, robot
            rows.append(open_kick)
            open_kick = None

    for ev in events:
        kind = ev.get("type")
        if kind == "half":
            close("none")
            half = int(ev.get("half", half))
        elif kind == "kick":
            close("none")
            ball, target, end = ev.get("ball") or [None, None], ev.get("target"), \
                ev.get("end") or [None, None]
            open_kick = {
                "time_s": ev.get("t"), "half": half, "team": ev.get("team"),
                "team_index": ev.get("team_index"), "robot": ev.get("robot"),
                "kick": ev.get("kick"), "start_x": ball[0], "start_y": ball[1],
                "target_x": None if target is None else target[0],
                "target_y": None if target is None else target[1],
                "end_x": end[0], "end_y": end[1], "on_target": ev.get("on_target"),
            }
        elif open_kick is not None and (ended := _kick_outcome(ev, open_kick)) is not None:
            close(*ended)
    close("none")
    return rows


def load_log(path: str | Path, *, frame: bool = False) -> MatchLog:
    """Read a match event log (``gss match --log``, or a tournament's kept log).

    Returns a :class:`MatchLog` of plain records (``frame=True``: DataFrames, which
    need pandas, ``gsscli[analysis]``). LogFormatError if it is not a match log.
    """
    header, records = read_log(path)
    events = [r for r in records if r.get("type") != "frame"]
    frames = [r for r in records if r.get("type") == "frame"]
    actions = kick_actions(events)
    if frame:
        flat_frames = [{"t": r.get("t"), "ball_x": r["ball"][0], "ball_y": r["ball"][1],
                        "holder": r.get("holder"),
                        **{f"r{i}_{c}": v for i, pose in enumerate(r.get("robots") or [])
                           for c, v in zip(("x", "y", "theta"), pose, strict=False)}}
                       for r in frames]
        return MatchLog(header, data_frame([{k: v for k, v in e.items()
                                         if k not in ("robots", "decision")} for e in events]),
                        data_frame(actions, ACTION_COLUMNS), data_frame(flat_frames))
    return MatchLog(header, events, actions, frames)


