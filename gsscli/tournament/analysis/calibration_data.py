"""Outcome data: one record per decision of a match log, labelled with the next goal.

A *decision* is a ``take`` event of the log (a robot gets the ball; its team's
strategy decides then). Its record holds

- who: ``match`` (the log's key), ``unit`` (the split unit: teams and seed, so the two
  ends of a paired seed stay together), ``t`` (s), ``half``, ``team``, ``team_index``,
  ``robot``, ``keeper``, ``strategy``;
- the situation in the deciding team's own frame (it attacks +x): ``ball_x``,
  ``ball_y``, ``own{i}_x/_y/_theta`` and ``opp{j}_x/_y/_theta`` (NaN for a robot a
  penalty removed);
- the GSS of that situation and its terms (eqs. 3–16, recomputed with the model
  given, by default the paper's constants): ``gss``, ``p_own``, ``p_opp``,
  ``p_catch``, ``t_catch`` … ``opp_after_own`` (spec/gss.md's output contract), and
  the distances (m) and angles (rad, |bearing| from the goal's axis) of the ball to
  the attacked goal (``d_goal_opp``, ``a_goal_opp``) and the own goal (``d_goal_own``,
  ``a_goal_own``);
- the chosen action: ``kick`` (its name, "" when the robot lost the ball first),
  ``target_x``, ``target_y`` (own frame), ``pi_hat`` (π̂ of the chosen point when the
  strategy logged a GSS decision map, else NaN), ``held_s`` (seconds from the take to
  the kick or to losing the ball);
- the outcome: ``next_goal`` — "own" or "opp", the team credited with the first goal
  in (t, t + H], or "none"; ``time_to_goal`` (s, NaN for none); ``goal_diff`` (own
  minus opponents' goals in (t, t + H]); ``censored`` — the half ended within H of the
  decision with no goal before: the horizon was cut short, so "none" is unknown (a goal
  in the next half belongs to a new game segment). Calibration drops censored rows.
"""

from __future__ import annotations

import csv
import hashlib
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from dataclasses import field as dc_field
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.configs.models import FieldConfig, KickTable, ModelParams, RobotConfig
from gsscli.configs.models import default_kick_table as _default_kicks
from gsscli.errors import LogFormatError
from gsscli.model.scoring import ModelContext, gss, make_context
from gsscli.sim.log import read_log

__all__ = [
    "DEFAULT_HORIZON_S",
    "TERMS",
    "DecisionTable",
    "collect_logs",
    "decision_records",
    "label_outcomes",
    "read_decisions",
    "split_units",
]

DEFAULT_HORIZON_S = 30.0
TEST_FRACTION = 1.0 / 3.0
N_TEAM = 4  # robots a team in the simulator's logs
TERMS = ("gss", "p_own", "p_opp", "p_catch", "t_catch", "t_catch_opp", "t_free",
         "t_free_opp", "t_align", "t_align_opp", "opening", "opening_opp", "own_after_own",
         "own_after_opp", "opp_after_opp", "opp_after_own")
_ENDS = ("kick", "hold", "take", "out", "goal", "kickoff", "half", "end")


def collect_logs(sources: Iterable[str | Path]) -> list[Path]:
    """Find the match logs of ``sources``.

    Log files as given, and for a folder (a tournament's results folder or any folder
    of logs) its ``logs/*.jsonl``, else its ``*.jsonl``.

    Raises
    ------
    LogFormatError
        A source that does not exist, or a folder holding no log.
    """
    found: list[Path] = []
    for src in sources:
        p = Path(src)
        if p.is_dir():
            logs = sorted((p / "logs").glob("*.jsonl")) if (p / "logs").is_dir() else []
            logs = logs or sorted(q for q in p.glob("*.jsonl") if q.name != "results.jsonl")
            if not logs:
                raise LogFormatError(f"{p}: no match logs (a results folder of a tournament "
                                     "with `log: {decisions: true}`, or .jsonl logs)",
                                     path=str(p))
            found.extend(logs)
        elif p.is_file():
            found.append(p)
        else:
            raise LogFormatError(f"{p}: no such file or folder", path=str(p))
    return found


def label_outcomes(times: Sequence[float], half_ends: Sequence[float],
                   goals: Sequence[tuple[float, int]], team: Sequence[int],
                   horizon_s: float) -> dict[str, np.ndarray]:
    """Label the next-goal outcome of decisions at ``times`` by ``team`` (0 or 1).

    Parameters
    ----------
    times : (N,) decision times (s); half_ends : (N,) the end of each one's half (s);
    goals : (time, scoring team index) of every goal; team : (N,) deciding teams;
    horizon_s : H.

    Returns
    -------
    ``next_goal`` (N,) str "own" / "opp" / "none"; ``time_to_goal`` (N,) s or NaN;
    ``goal_diff`` (N,) own minus opponents' goals in (t, min(t + H, half end)];
    ``censored`` (N,) bool (no goal in the window and t + H beyond the half's end).
    """
    g_t = np.array([g[0] for g in goals], dtype=np.float64)
    g_team = np.array([g[1] for g in goals], dtype=np.int64)
    n = len(times)
    nxt = np.full(n, "none", dtype=object)
    ttg = np.full(n, np.nan)
    diff = np.zeros(n, dtype=np.int64)
    cens = np.zeros(n, dtype=bool)
    for k, (t, end, me) in enumerate(zip(times, half_ends, team, strict=True)):
        stop = min(t + horizon_s, end)
        inside = (g_t > t) & (g_t <= stop)
        if np.any(inside):
            first = int(np.flatnonzero(inside)[np.argmin(g_t[inside])])
            nxt[k] = "own" if g_team[first] == me else "opp"
            ttg[k] = g_t[first] - t
            diff[k] = int(np.sum(g_team[inside] == me) - np.sum(g_team[inside] != me))
        else:
            cens[k] = t + horizon_s > end
    return {"next_goal": nxt, "time_to_goal": ttg, "goal_diff": diff, "censored": cens}


def _frame(robots: np.ndarray, ball: np.ndarray, s: float) -> tuple[np.ndarray, np.ndarray]:
    """World → the team's own frame (rotated by 180° when it attacks −x)."""
    if s > 0:
        return robots.copy(), ball.copy()
    r = robots.copy()
    r[:, 0:2] *= -1.0
    r[:, 2] = np.arctan2(np.sin(r[:, 2] + math.pi), np.cos(r[:, 2] + math.pi))
    return r, -ball


def _match_key(header: dict[str, Any], path: Path) -> tuple[str, str]:
    names = [t["name"] for t in header["teams"]]
    seed = header.get("seed")
    if seed is None:  # a log without a seed: its file is its own unit
        return str(path), str(path)
    swap = int(bool(header.get("swap_ends")))
    unit = f"{names[0]} vs {names[1]} seed {seed}"
    return f"{unit} swap {swap}", unit


def decision_records(header: dict[str, Any], records: list[dict[str, Any]],
                     *, path: Path, horizon_s: float = DEFAULT_HORIZON_S,
                     params: ModelParams | None = None, robot: RobotConfig | None = None,
                     kicks: KickTable | None = None) -> list[dict[str, Any]]:
    """Return the decision records (module docstring) of one parsed match log."""
    try:
        field = FieldConfig(**header["field"]) if "field" in header else FieldConfig()
    except Exception as exc:  # a header of another shape
        raise LogFormatError(f"{path}:1: header: 'field' is not a field config ({exc})",
                             path=str(path)) from None
    table = kicks or _default_kicks()
    ctx = make_context(field, robot or RobotConfig(), params or ModelParams(), table)
    names = [t["name"] for t in header["teams"]]
    strategies = [t["strategy"] for t in header["teams"]]
    match, unit = _match_key(header, path)
    try:
        return _scan(records, ctx, names, strategies, match, unit, horizon_s)
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise LogFormatError(f"{path}: a record is not of the log schema ({exc!r})",
                             path=str(path)) from None


@dataclass
class _Scan:
    """What a pass over a log knows at each record: ends, halves, goals, sent-off robots."""

    sign: list[float] = dc_field(default_factory=lambda: [1.0, -1.0])
    half: int = -1
    off: set[int] = dc_field(default_factory=set)
    rows: list[dict[str, Any]] = dc_field(default_factory=list)
    open_take: dict[str, Any] | None = None
    goals: list[tuple[float, int]] = dc_field(default_factory=list)
    half_of: list[int] = dc_field(default_factory=list)
    half_end: dict[int, float] = dc_field(default_factory=dict)

    def close_take(self, kind: str, rec: dict[str, Any], t: float) -> None:
        """End the open take at an event that ends a possession (a kick records it)."""
        take = self.open_take
        if kind not in _ENDS or take is None:
            return
        take["held_s"] = round(t - take["t"], 4)
        if kind == "kick" and int(rec["robot"]) == take["robot"]:
            _action(take, rec, self.sign[take["team_index"]])
        self.open_take = None

    def track(self, kind: str, rec: dict[str, Any], t: float, names: list[str]) -> None:
        """Follow halves (and which team attacks +x), goals and sendings-off."""
        if kind == "half":
            if self.half >= 0:
                self.half_end[self.half] = t
            self.half = int(rec["half"])
            plus = names.index(rec["attacks_plus"])
            self.sign = [1.0 if k == plus else -1.0 for k in (0, 1)]
        elif kind == "end":
            self.half_end[self.half] = t
        elif kind == "goal":
            self.goals.append((t, int(rec["team_index"])))
        elif kind == "penalty":
            self.off.add(int(rec["robot"]))
        elif kind == "return":
            self.off.discard(int(rec["robot"]))


def _scan(records: list[dict[str, Any]], ctx: ModelContext, names: list[str],
          strategies: list[str], match: str, unit: str,
          horizon_s: float) -> list[dict[str, Any]]:
    """Return one row per take of the ball in ``records``, labelled with its outcome."""
    st = _Scan()
    for rec in records:
        kind, t = rec["type"], float(rec.get("t", 0.0))
        st.close_take(kind, rec, t)
        if kind == "take":
            row = _situation(rec, ctx, st.sign, st.off, names, strategies, match, unit,
                             st.half)
            st.rows.append(row)
            st.half_of.append(st.half)
            st.open_take = row
        else:
            st.track(kind, rec, t, names)
    rows = st.rows
    last = max(st.half_end.values(), default=math.inf)
    ends = [st.half_end.get(h, last) for h in st.half_of]
    out = label_outcomes([r["t"] for r in rows], ends, st.goals,
                         [r["team_index"] for r in rows], horizon_s)
    for k, row in enumerate(rows):
        for key, col in out.items():
            v = col[k]
            row[key] = v.item() if isinstance(v, np.generic) else v
    return rows


def _situation(rec: dict[str, Any], ctx: ModelContext, sign: list[float], off: set[int],
               names: list[str], strategies: list[str], match: str, unit: str,
               half: int) -> dict[str, Any]:
    team = int(rec["team_index"])
    s = sign[team]
    world = np.asarray(rec["robots"], dtype=np.float64).reshape(-1, 3)
    ball_w = np.asarray(rec["ball"], dtype=np.float64).reshape(2)
    robots, ball = _frame(world, ball_w, s)
    own_idx = [i for i in range(team * N_TEAM, (team + 1) * N_TEAM) if i not in off]
    opp_idx = [i for i in range((1 - team) * N_TEAM, (2 - team) * N_TEAM) if i not in off]
    b = gss(ctx, ball, robots[own_idx], robots[opp_idx])
    robot = int(rec["robot"])
    row: dict[str, Any] = {
        "match": match, "unit": unit, "t": float(rec["t"]), "half": half,
        "team": names[team], "team_index": team, "robot": robot,
        "keeper": robot % N_TEAM == 0, "strategy": strategies[team],
        "ball_x": float(ball[0]), "ball_y": float(ball[1]),
    }
    for side, first in (("own", team * N_TEAM), ("opp", (1 - team) * N_TEAM)):
        for j in range(N_TEAM):
            i = first + j
            x, y, th = (robots[i] if i not in off else (np.nan, np.nan, np.nan))
            row[f"{side}{j}_x"], row[f"{side}{j}_y"], row[f"{side}{j}_theta"] = (
                float(x), float(y), float(th))
    for name in TERMS:
        row[name] = float(getattr(b, name)[0])
    geo = ctx.geo
    for key, gx in (("opp", geo.half_length), ("own", -geo.half_length)):
        dx, dy = gx - ball[0], -ball[1]
        row[f"d_goal_{key}"] = float(math.hypot(dx, dy))
        row[f"a_goal_{key}"] = float(abs(math.atan2(dy, abs(dx))))
    row.update(kick="", target_x=math.nan, target_y=math.nan, pi_hat=math.nan, held_s=math.nan)
    return row


def _action(row: dict[str, Any], kick: dict[str, Any], s: float) -> None:
    """Record the kick that ended the take: its name, target (own frame), π̂ of the choice."""
    row["kick"] = str(kick["kick"])
    tgt = kick.get("target")
    if tgt is not None:
        row["target_x"], row["target_y"] = s * float(tgt[0]), s * float(tgt[1])
    info = kick.get("decision")
    if isinstance(info, dict) and info.get("type") == "gss":
        score, best = info.get("score"), info.get("best")
        if isinstance(score, list) and isinstance(best, int) and score and score[0]:
            cols = len(score[0])
            row["pi_hat"] = float(score[best // cols][best % cols])


@dataclass
class DecisionTable:
    """Decision records as columns (``columns[name]`` an (N,) array)."""

    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def select(self, mask: np.ndarray) -> DecisionTable:
        """Return the rows where ``mask`` is true."""
        return DecisionTable({k: v[mask] for k, v in self.columns.items()})

    @classmethod
    def from_rows(cls, rows: Sequence[dict[str, Any]]) -> DecisionTable:
        """Build a table from records of the same keys."""
        if not rows:
            return cls({})
        return cls({k: np.array([r[k] for r in rows]) for k in rows[0]})

    def rows(self) -> Iterator[dict[str, Any]]:
        """Yield the table row by row, as records."""
        names = list(self.columns)
        for k in range(len(self)):
            yield {n: self.columns[n][k] for n in names}

    def to_csv(self, path: str | Path) -> Path:
        """Write the table as CSV (one header row; NaN as an empty cell)."""
        path = Path(path)
        with path.open("w", encoding="utf-8", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(self.columns))
            for row in self.rows():
                w.writerow([_cell(v) for v in row.values()])
        return path

    def to_dataframe(self) -> Any:
        """Return a pandas DataFrame (pandas is optional: ImportError when it is missing)."""
        import pandas as pd

        return pd.DataFrame(self.columns)


def _cell(v: Any) -> Any:
    if isinstance(v, float | np.floating):
        return "" if math.isnan(v) else repr(float(v))
    if isinstance(v, bool | np.bool_):
        return "true" if v else "false"
    return v.item() if isinstance(v, np.generic) else v


def read_decisions(sources: Iterable[str | Path], *, horizon_s: float = DEFAULT_HORIZON_S,
                   params: ModelParams | None = None) -> DecisionTable:
    """Read every decision record of the logs in ``sources`` (:func:`collect_logs`).

    With a ``split`` column ("train" / "test" by :func:`split_units`; all "train" when
    the logs hold a single unit).
    """
    rows: list[dict[str, Any]] = []
    for path in collect_logs(sources):
        header, records = read_log(path)
        rows.extend(decision_records(header, records, path=path, horizon_s=horizon_s,
                                     params=params))
    table = DecisionTable.from_rows(rows)
    if len(table):
        units = table["unit"]
        # one unit cannot be split: all "train" (calibrate then says it needs two)
        test = (split_units(units) if len(set(units.tolist())) > 1
                else np.zeros(len(units), dtype=bool))
        table.columns["split"] = np.where(test, "test", "train")
    return table


def unit_hash(unit: str) -> int:
    """Order split units stably: the first 8 bytes of SHA-256 of the unit's name."""
    return int.from_bytes(hashlib.sha256(unit.encode()).digest()[:8], "big")


def split_units(units: Sequence[str] | np.ndarray,
                test_fraction: float = TEST_FRACTION) -> np.ndarray:
    """Which rows are held out: a deterministic split by match.

    The distinct units (a log's teams and seed: both ends of a paired seed are one
    unit) are ordered by :func:`~.calibration_data.unit_hash` (SHA-256 of the name);
    the last ``max(1, round(n · test_fraction))`` of that order are the test units.
    The same logs always give the same split, whatever their order or location.

    Returns
    -------
    (N,) bool, True for a row of a test unit.

    Raises
    ------
    ValueError
        Fewer than two units: nothing to train on.
    """
    arr = np.asarray(units).astype(str)
    distinct = sorted(set(arr.tolist()), key=lambda u: (unit_hash(u), u))
    if len(distinct) < 2:
        raise ValueError(f"the logs hold {len(distinct)} match unit(s) (teams and seed); "
                         "a held-out split needs at least 2")
    n_test = min(len(distinct) - 1, max(1, round(len(distinct) * test_fraction)))
    test = set(distinct[len(distinct) - n_test:])
    return np.array([u in test for u in arr.tolist()], dtype=bool)
