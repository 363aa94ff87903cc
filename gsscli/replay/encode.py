"""A match event log → the replay document the HTML viewer reads.

The document is plain JSON data (``version`` :data:`REPLAY_VERSION`)::

    {"format": "gsscli-replay", "version": 1, "title": str,
     "header": {teams, field, robot_radius_m, ball_radius_m, post_radius_m, dt_s,
                half_length_s, halves, seed, swap_ends, frame_interval_s, kicks,
                kick_tables: {team name: [{name, mu_r, mu_theta_deg, sigma_r,
                sigma_theta_deg}]} where known},
     "duration_s": float,
     "halves": [{"t": s, "half": k, "attacks_plus": team index}],
     "timeline": {...}, "events": [...]}

``timeline`` holds every state the log shows, in log order: each frame and each
event's own snapshot (an event happens between frames; its snapshot is the exact
state then). It is *columnar* and *delta-coded*: ``n`` states; ``t_ms`` (clock, ms),
``ball_x``/``ball_y`` (mm), ``x``/``y`` (mm) and ``th`` (mrad) as one list per robot;
every one of these lists stores the first value and then differences, so a slowly
moving robot costs a character or two a state. ``holder`` (robot index, −1 none) and
``off`` (bit i set: robot i removed) are stored plainly. A 20-minute match at 10 Hz
(12,000 frames × 8 robots) encodes to about 1 MB.

``events`` lists the log's events (not frames), each with ``i`` (its state in the
timeline), ``t``, ``type``, ``team`` (index or null), ``robot`` and a human ``text``;
positions in events are metres, as in the log. A kick also carries ``kick``,
``from`` (ball), ``target``, ``end`` (where a free roll would stop), ``on_target``,
``outcome`` (what became of it: the next take, goal or out) and ``decision``: the
strategy's decision data as its strategy draws it, in the **world frame** (the log
keeps it in the kicking team's own frame, which is the world turned by 180° for the
team attacking −x); its form: :mod:`gsscli.replay.decisions`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.configs.models import KickTable, default_kick_table
from gsscli.errors import LogFormatError
from gsscli.replay.decisions import StrategyFinder, world_decision
from gsscli.sim.log import SCHEMA_VERSION
from gsscli.strategies.base import Strategy

REPLAY_VERSION = 1

# Events whose snapshot shows a jump (a replaced ball, robots put in place): the
# viewer does not interpolate into them.
_JUMPS = frozenset({"kickoff", "out", "goal", "half", "penalty", "return", "hold"})
_SHOWN_HEADER_KEYS = (
    "teams", "field", "robot_radius_m", "ball_radius_m", "post_radius_m", "dt_s",
    "half_length_s", "halves", "seed", "swap_ends", "frame_interval_s", "kicks",
)
_DEFAULT_COLOURS = ("red", "blue")


def encode_replay(header: Mapping[str, Any], records: Iterable[Mapping[str, Any]],
                  title: str | None = None,
                  kick_tables: Mapping[str, KickTable] | None = None,
                  strategies: Mapping[str, type[Strategy]] | None = None,
                  base_dir: str | Path | None = None) -> dict[str, Any]:
    """Build the replay document from a log's header and its other records.

    Parameters
    ----------
    header : the log's first record (``type`` "header", schema version 1).
    records : the remaining records, in log order.
    title : shown above the field (default: "A vs B (strategies), seed s").
    kick_tables : each team's kick table by team name, for a log whose header does
        not carry them (``kick_tables``): the viewer draws a kick's μ ± σ region and
        a strategy's candidates from them. Missing both, a team whose kick names are
        those of the default table is taken to use it.
    strategies : each team's strategy class by team name; a team not given is looked
        up by the strategy name in the header (built-ins, installed plug-ins,
        ``module:Class``, or ``file.py:Class`` relative to ``base_dir`` or the working
        directory). Its :meth:`~gsscli.strategies.base.Strategy.replay_view` draws the
        team's decisions; one that cannot be found shows each kick's target.

    Raises
    ------
    LogFormatError
        If the header is missing or of another version, or a record lacks a field.
    """
    if header.get("type") != "header":
        raise LogFormatError("not a match log: the first record is not a header")
    if header.get("version") != SCHEMA_VERSION:
        raise LogFormatError(f"log schema version {header.get('version')!r} is not supported "
                             f"(this gsscli reads version {SCHEMA_VERSION})")
    teams = [dict(t) for t in header["teams"]]
    for k, team in enumerate(teams):
        team["colour"] = team.get("colour") or _DEFAULT_COLOURS[k]
    n_robots = len(header["robot_radius_m"])
    tables = _kick_tables(header, kick_tables)
    find = StrategyFinder(base_dirs=() if base_dir is None else (base_dir,))
    given = strategies or {}
    drawers = [given.get(t["name"]) or t.get("strategy") or None for t in teams]
    enc = _Encoder(teams, n_robots, tables, drawers, find)
    for n, rec in enumerate(records, 2):
        try:
            enc.add(rec)
        except (KeyError, IndexError, TypeError, ValueError) as exc:
            raise LogFormatError(f"record {n} ({rec.get('type', '?')}): malformed "
                                 f"({type(exc).__name__}: {exc})") from None
    if enc.n == 0:
        raise LogFormatError("the log has no frames or events to replay")
    _describe_outcomes(enc.events, teams, n_robots)
    hdr = {k: header[k] for k in _SHOWN_HEADER_KEYS if k in header}
    hdr["teams"] = teams
    hdr["kick_tables"] = tables
    if title is None:
        a, b = teams
        title = f"{a['name']} ({a['strategy']}) vs {b['name']} ({b['strategy']})"
        if header.get("seed") is not None:
            title += f", seed {header['seed']}"
    return {
        "format": "gsscli-replay",
        "version": REPLAY_VERSION,
        "title": title,
        "header": hdr,
        "duration_s": enc.t[-1] / 1000,
        "halves": enc.halves,
        "timeline": enc.timeline(),
        "events": enc.events,
    }


class _Encoder:
    """Accumulates timeline states and events, record by record."""

    def __init__(self, teams: list[dict[str, Any]], n_robots: int,
                 kick_tables: Mapping[str, list[dict[str, Any]]],
                 strategies: list[str | type[Strategy] | None], find: StrategyFinder) -> None:
        self.teams, self.n_robots, self.kick_tables = teams, n_robots, kick_tables
        self.strategies, self.find = strategies, find
        self.per_team = n_robots // 2
        self.t: list[int] = []
        self.ball: list[tuple[int, int]] = []
        self.poses: list[list[tuple[int, int, int]]] = []
        self.holder: list[int] = []
        self.off: list[int] = []
        self.events: list[dict[str, Any]] = []
        self.halves: list[dict[str, Any]] = []
        self.sign = [1.0, -1.0]  # +1: the team attacks +x now
        self.pending: list[dict[str, Any]] = []  # events waiting for the next state

    @property
    def n(self) -> int:
        return len(self.t)

    def team_index(self, name: str) -> int:
        for k, team in enumerate(self.teams):
            if team["name"] == name:
                return k
        raise ValueError(f"unknown team {name!r}")

    def push_state(self, rec: Mapping[str, Any], holder: int, off: int) -> int:
        self.t.append(round(float(rec["t"]) * 1000))
        bx, by = rec["ball"]
        self.ball.append((round(bx * 1000), round(by * 1000)))
        robots = rec["robots"]
        if len(robots) != self.n_robots:
            raise ValueError(f"{len(robots)} robots, the header has {self.n_robots}")
        self.poses.append([(round(x * 1000), round(y * 1000), round(th * 1000))
                           for x, y, th in robots])
        self.holder.append(holder)
        self.off.append(off)
        i = self.n - 1
        for ev in self.pending:
            ev["i"] = i
        self.pending.clear()
        return i

    def add(self, rec: Mapping[str, Any]) -> None:
        kind = rec["type"]
        prev_holder = self.holder[-1] if self.holder else -1
        prev_off = self.off[-1] if self.off else 0
        if kind == "frame":
            h = rec.get("holder")
            off = sum(1 << int(i) for i in rec.get("off", []))
            self.push_state(rec, -1 if h is None else int(h), off)
            return
        ev = self.event(rec)
        if kind == "half":
            # Its snapshot is the world before the kick-off places the robots (all at
            # the origin before the first half): show the kick-off's state instead.
            attacks = self.team_index(rec["attacks_plus"])
            self.sign = [1.0 if k == attacks else -1.0 for k in (0, 1)]
            self.halves.append({"t": float(rec["t"]), "half": int(rec["half"]),
                                "attacks_plus": attacks})
            self.pending.append(ev)
            self.events.append(ev)
            return
        holder = prev_holder
        if kind == "take":
            holder = int(rec["robot"])
        elif kind in ("kick", "goal", "out", "kickoff", "hold"):
            holder = -1
        off = prev_off
        if kind == "penalty":
            off |= 1 << int(rec["robot"])
        elif kind == "return":
            off &= ~(1 << int(rec["robot"]))
        if kind == "kick":
            self.kick_fields(ev, rec)
        ev["i"] = self.push_state(rec, holder, off)
        self.events.append(ev)

    def event(self, rec: Mapping[str, Any]) -> dict[str, Any]:
        kind = rec["type"]
        team = rec.get("team_index")
        if team is None and "team" in rec:
            team = self.team_index(rec["team"])
        ev: dict[str, Any] = {"i": -1, "t": float(rec["t"]), "type": kind,
                              "team": None if team is None else int(team)}
        if "robot" in rec and rec["robot"] is not None:
            ev["robot"] = int(rec["robot"])
        if kind in _JUMPS:
            ev["jump"] = True
        for key in ("pass_from", "self_pass", "own_goal", "crossing", "score", "line",
                    "replaced", "held_s", "reason", "until", "half"):
            if key in rec:
                ev[key] = rec[key]
        ev["text"] = self.text(rec, ev)
        return ev

    def who(self, robot: int | None) -> str:
        if robot is None or robot < 0:
            return "?"
        k = min(robot // self.per_team, 1)
        return f"{self.teams[k]['name']} #{robot - k * self.per_team}"

    def text(self, rec: Mapping[str, Any], ev: dict[str, Any]) -> str:
        """Return the event's line in the replay's event list."""
        robot = ev.get("robot")
        team = self.teams[ev["team"]]["name"] if ev["team"] is not None else ""
        if rec["type"] in ("kick", "goal", "out", "take"):
            return self._play_text(rec, robot, team)
        return self._referee_text(rec, robot, team)

    def _play_text(self, rec: Mapping[str, Any], robot: int | None, team: str) -> str:
        kind = rec["type"]
        if kind == "kick":
            return f"{self.who(robot)} kicks: {rec['kick']}"
        if kind == "goal":
            a, b = rec["score"]
            own = " (own goal)" if rec.get("own_goal") else ""
            return f"GOAL {team}{own}, {a}–{b}; last touch {self.who(robot)}"
        if kind == "out":
            return f"Out over the {rec['line']} line, off {self.who(robot)}"
        how = (" (pass)" if "pass_from" in rec
               else " (own kick)" if rec.get("self_pass") else "")
        return f"{self.who(robot)} takes the ball{how}"

    def _referee_text(self, rec: Mapping[str, Any], robot: int | None, team: str) -> str:
        kind = rec["type"]
        if kind == "penalty":
            return (f"Penalty: {self.who(robot)} removed (illegal defender) until "
                    f"{clock(float(rec['until']))}")
        if kind == "hold":
            return f"Holding: ball taken from {self.who(robot)} after {rec['held_s']:.1f} s"
        if kind == "return":
            return f"{self.who(robot)} returns"
        if kind == "kickoff":
            return f"Kick-off {team}" + (" after the goal" if rec.get("reason") == "goal" else "")
        if kind == "half":
            return f"Half {int(rec['half']) + 1}: {rec['attacks_plus']} attacks →"
        if kind == "end":
            a, b = rec["score"]
            return f"Full time {a}–{b}"
        return kind

    def kick_fields(self, ev: dict[str, Any], rec: Mapping[str, Any]) -> None:
        ev["kick"] = rec["kick"]
        ev["from"] = rec["ball"]
        ev["target"] = rec.get("target")
        ev["end"] = rec["end"]
        ev["on_target"] = bool(rec.get("on_target", False))
        team = ev["team"]
        info = rec.get("decision")
        if isinstance(info, Mapping):
            table = self.kick_tables.get(self.teams[team]["name"])
            ev["decision"] = world_decision(info, self.sign[team], table,
                                            self.strategies[team], self.find)


    def timeline(self) -> dict[str, Any]:
        """Return the states as delta-coded columns (see the module docstring)."""
        t = np.asarray(self.t, dtype=np.int64)
        ball = np.asarray(self.ball, dtype=np.int64).reshape(-1, 2)
        poses = np.asarray(self.poses, dtype=np.int64).reshape(-1, self.n_robots, 3)
        db = _deltas(ball)
        return {
            "n": self.n,
            "t_ms": _deltas(t),
            "ball_x": db[0],
            "ball_y": db[1],
            "x": _deltas(poses[:, :, 0]),
            "y": _deltas(poses[:, :, 1]),
            "th": _deltas(poses[:, :, 2]),
            "holder": self.holder,
            "off": self.off,
        }


def _kick_tables(header: Mapping[str, Any], given: Mapping[str, KickTable] | None
                 ) -> dict[str, list[dict[str, Any]]]:
    """Each team's kick table as plain rows (name, μ_r, μ_θ°, σ_r, σ_θ°), if known."""
    rows = ("name", "mu_r", "mu_theta_deg", "sigma_r", "sigma_theta_deg")
    out: dict[str, list[dict[str, Any]]] = {}
    in_header = header.get("kick_tables")
    default = default_kick_table()
    for team in header["teams"]:
        name = team["name"]
        if isinstance(in_header, Mapping) and name in in_header:
            table = in_header[name]
            kicks = table.get("kicks", []) if isinstance(table, Mapping) else table
            out[name] = [{k: row[k] for k in rows} for row in kicks]
            continue
        chosen = (given or {}).get(name)
        if chosen is None and header.get("kicks", {}).get(name) == default.names():
            chosen = default
        if chosen is not None:
            out[name] = [k.model_dump(include=set(rows)) for k in chosen.kicks]
    return out


def _describe_outcomes(events: list[dict[str, Any]], teams: list[dict[str, Any]],
                       n_robots: int) -> None:
    """Give each kick an ``outcome``: the next take, goal or out decides what it was."""
    per_team = n_robots // 2
    for p, ev in enumerate(events):
        if ev["type"] != "kick":
            continue
        ev["outcome"] = "the match ended before the ball stopped"
        for nxt in events[p + 1:]:
            outcome = _outcome(ev, nxt, teams, per_team)
            if outcome is None:
                continue
            ev["outcome"] = outcome
            ev["outcome_t"], ev["outcome_i"] = nxt["t"], nxt["i"]
            break


def _outcome(kick: dict[str, Any], nxt: dict[str, Any], teams: list[dict[str, Any]],
             per_team: int) -> str | None:
    """Say what event ``nxt`` makes of ``kick``, or None if it decides nothing."""
    kind = nxt["type"]
    if kind == "take":
        r = nxt["robot"]
        k = min(r // per_team, 1)
        who = f"{teams[k]['name']} #{r - k * per_team}"
        if r == kick["robot"]:
            return "the kicker took it again" + (" (own pass)" if nxt.get("self_pass") else "")
        if k != kick["team"]:
            return f"lost: {who} took it"
        if nxt.get("pass_from") == kick["robot"]:
            return f"pass received by {who}"
        return f"{who} took it after an opponent's touch"
    if kind == "goal":
        return ("GOAL" if nxt["team"] == kick["team"] and not nxt.get("own_goal")
                else "own goal" if nxt["team"] != kick["team"] else "goal")
    if kind == "out":
        return f"out over the {nxt.get('line', '?')} line"
    if kind in ("half", "end", "kickoff", "hold"):
        return "time ran out" if kind in ("half", "end") else kind
    return None


def _deltas(a: np.ndarray) -> Any:
    """Return the first value, then successive differences along axis 0 (ints).

    A 2-D ``a`` gives one list per column.
    """
    d = np.diff(a, axis=0, prepend=np.zeros((1, *a.shape[1:]), dtype=a.dtype))
    return d.T.tolist()


def clock(t: float) -> str:
    """Match clock ``m:ss`` of ``t`` seconds."""
    m, s = divmod(int(t), 60)
    return f"{m}:{s:02d}"
