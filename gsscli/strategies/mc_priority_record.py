"""`mc-priority`'s decision data.

The candidates of one decision and their probabilities (:class:`Evaluation`), the choice, the
compact record logged per kick (:func:`compact`) and the replay view drawn from it
(:func:`candidates_view`). The strategy itself is :mod:`gsscli.strategies.mc_priority`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gsscli.model.geometry import FloatArray
from gsscli.strategies.base import PointsLayer, ReplayView, WorldView

#: Objectives in priority order; the column order of :attr:`Evaluation.prob`.
OBJECTIVES = ("shoot", "pass", "self-pass", "clear")


@dataclass(frozen=True)
class Evaluation:
    """All candidates of one decision and their objective probabilities.

    Attributes
    ----------
    kick : (C,) index into the team's kick table.
    heading : (C,) heading h the robot turns to (rad, own frame).
    rotation : (C,) Δθ = wrap(h − θ0) (rad).
    prob : (C, 4) fraction of samples achieving shoot, pass, self-pass, clear line.
    finals : (C, N, 2) stop points of the samples (m), rep() applied.
    value : (C,) mean value of the samples (m; :mod:`gsscli.strategies.mc_priority`, item 3).
    """

    kick: NDArray[np.intp]
    heading: FloatArray
    rotation: FloatArray
    prob: FloatArray
    finals: FloatArray
    value: FloatArray


@dataclass(frozen=True)
class Choice:
    """The chosen candidate: its index into the :class:`Evaluation` and objective."""

    index: int
    objective: str



def compact(ev: Evaluation, ch: Choice, kick_names: tuple[str, ...],
            view: WorldView) -> dict[str, Any]:
    """Decision data small enough to log per kick, enough for a replay to draw it.

    ``candidates`` rows are ``[kick index, heading (rad), P(shoot), P(pass),
    P(self-pass), P(clear line)]`` (3 decimals); ``values`` their mean values (m, 3
    decimals); ``chosen`` indexes them.
    """
    rows = np.column_stack([ev.kick, np.round(ev.heading, 4), np.round(ev.prob, 3)])
    return {
        "type": "mc-priority",
        "ball": [round(float(v), 4) for v in view.ball],
        "objective": ch.objective,
        "objectives": list(OBJECTIVES),
        "kicks": list(kick_names),
        "candidates": [[int(r[0]), *map(float, r[1:])] for r in rows],
        "values": [round(float(v), 3) for v in ev.value],
        "chosen": ch.index,
    }


def candidates_view(record: Mapping[str, Any],
                    kicks: Sequence[Mapping[str, Any]] | None) -> ReplayView:
    """Return a logged :func:`compact` record as a replay view.

    Each candidate is drawn at its mean stop point b0 + μ_r,l (cos, sin)(h + μ_θ,l),
    coloured by the probability of the chosen objective; that needs the kick table's
    μ_r and μ_θ, so without it the candidates are only listed (the table).
    """
    objectives = [str(o) for o in record["objectives"]]
    names = [str(n) for n in record["kicks"]]
    rows = [[float(v) for v in row] for row in record.get("candidates") or []]
    if any(len(row) != 2 + len(objectives) for row in rows):
        raise ValueError("a candidate row does not have one P per objective")
    objective = record.get("objective")
    j = objectives.index(objective) if objective in objectives else 0
    chosen = record.get("chosen")
    c = int(chosen) if isinstance(chosen, int) and 0 <= chosen < len(rows) else None
    p = [row[2 + j] for row in rows]
    view: ReplayView = {
        "value": None if c is None else p[c],
        "legend": {"label": f"P({objectives[j]}) of each candidate", "range": [0.0, 1.0]},
        "table": {
            "columns": ["objective", "best P", "chosen P"],
            "rows": [[o, f"{max((row[2 + q] for row in rows), default=0.0):.3f}",
                      "—" if c is None else f"{rows[c][2 + q]:.3f}"]
                     for q, o in enumerate(objectives)],
            "highlight": j,
        },
        "notes": [f"The robot sampled the outcome of {len(rows)} candidates (kick × heading) "
                  "and took the first objective, in priority order, whose best candidate "
                  "was likely enough; then, within it, the best candidate (by mean value "
                  "or by probability, as the team's parameters say)."],
    }
    if c is not None:
        kick = names[int(rows[c][0])] if 0 <= int(rows[c][0]) < len(names) else "?"
        view["facts"] = [
            ("objective", f"{objectives[j]}, P = {p[c]:.3f}"),
            ("aim", f"turn to {math.degrees(rows[c][1]):.0f}° (0° faces the opponents' "
                    f"goal), {kick}"),
        ]
        values = record.get("values")
        if isinstance(values, list) and len(values) == len(rows) \
                and isinstance(values[c], int | float) and not isinstance(values[c], bool):
            view["facts"].append(("mean value", f"x = {float(values[c]):.2f} m (a goal "
                                                "counts L/2 + 1)"))
    by_name = {str(k["name"]): k for k in kicks or []}
    if "ball" in record:
        view["ball"] = [float(v) for v in record["ball"]]
    if "ball" in record and names and all(n in by_name for n in names):
        bx, by = view["ball"]
        xs, ys = [], []
        for row in rows:
            k = by_name[names[int(row[0])]]
            aim = row[1] + math.radians(float(k["mu_theta_deg"]))
            xs.append(bx + float(k["mu_r"]) * math.cos(aim))
            ys.append(by + float(k["mu_r"]) * math.sin(aim))
        layer: PointsLayer = {"kind": "points", "x": xs, "y": ys, "values": p}
        view["layers"] = [layer]
        view["chosen"] = None if c is None else [xs[c], ys[c]]
    else:
        view["notes"].append("The kick table is not in the log: candidates are listed, "
                             "not drawn.")
    return view
