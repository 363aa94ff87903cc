r"""`mc-priority`: Monte Carlo kick selection over prioritised objectives.

A *reconstruction* of the "probabilistic kick selection" of the paper's reference
[1], which could not be found; the paper describes it in one sentence only (MonteCarlo
sampling of each kick's outcome, probabilities of prioritised objectives — passing,
self-passing, shooting and clearing). This module implements the reading written out
in ``spec/baselines.md``; ``docs/baselines.md`` lists which choices are ours.

For the robot holding the ball at :math:`b_0` with heading :math:`\theta_0`:

1. **Candidates** c = (l, h): every kick l of the team's table after turning in place
   to each of ``n_dir`` headings :math:`h_k = 2\pi k / n_{dir}` (own frame, k = 0
   faces the opposite goal line); the kick's direction is :math:`h + \mu_{\theta,l}`.
   A candidate whose turning time :math:`|wrap(h - \theta_0)| / \omega_R` exceeds
   the remaining holding time :math:`T_{hold} - t_{held}` is dropped.
2. **Samples**: N final positions per candidate,

   .. math::

       r \sim \mathcal N(\mu_{r,l}, \sigma_{r,l}^2),\quad
       \theta \sim \mathcal N(\mu_{\theta,l}, \sigma_{\theta,l}^2),\quad
       p = b_0 + \max(r, 0)\,(\cos(h + \theta), \sin(h + \theta)),

   rolled from :math:`b_0` through the scorer's goal and rep() rules
   (:func:`gsscli.model.rules.ball_path`), all C × N at once, from the match's Generator.
3. **Objectives**, each the fraction of a candidate's samples achieving it (a
   sample's *final* point is rep(p) for an out ball, p otherwise):

   - shoot: the roll enters the opposite goal;
   - pass: not a goal, and some teammate other than the kicker reaches the final
     point (eq. 8 time) at least ``pass_margin_s`` before every opponent;
   - self-pass: not a goal, the final point is ahead of :math:`b_0` (greater x) and
     the kicker, from its post-kick pose, beats every opponent by ``pass_margin_s``;
   - clear: the final point has x > −L/6 and the roll is not an own goal.
4. **Priority**: shoot if the best shoot probability reaches ``shoot_threshold``;
   else pass (``pass_threshold``); else self-pass (``self_pass_threshold``); else
   clear with the candidate of highest clear probability. Within the chosen
   objective the highest probability wins, ties to the shorter turn.

References
----------
.. [1] Cited by the paper as the "decision making system proposed in [1]
   (probabilistic kick selection)"; not found. See ``spec/baselines.md``.
.. [2] P. Guerrero, J. Ruiz-del-Solar, G. Díaz. Probabilistic Decision Making in
   Robot Soccer. RoboCup 2007, LNAI 5001, Springer, 2008.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from gsscli.model.geometry import FloatArray, norm2, wrap
from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, ball_path
from gsscli.model.scoring import ModelContext, reach_times
from gsscli.strategies.base import (
    Action,
    PointsLayer,
    ReplayView,
    Strategy,
    StrategyParams,
    WorldView,
)

#: Objectives in priority order; the column order of :attr:`Evaluation.prob`.
OBJECTIVES = ("shoot", "pass", "self-pass", "clear")

Unit = Annotated[float, Field(ge=0, le=1)]


class MCPriorityParams(StrategyParams):
    """Thresholds and counts of `mc-priority` (``configs/mc_priority.yaml``)."""

    n_dir: Annotated[int, Field(ge=1, le=360, description="headings tried around the circle")] \
        = 16
    n_samples: Annotated[int, Field(ge=1, le=4096, description="Monte Carlo samples per "
                                    "candidate (kick × heading)")] = 64
    pass_margin_s: Annotated[float, Field(ge=0, le=10, description="a (self-)pass needs the "
                                          "receiver this much earlier than every opponent")] = 0.5
    shoot_threshold: Annotated[Unit, Field(description="shoot if P(goal) reaches this")] = 0.5
    pass_threshold: Annotated[Unit, Field(description="else pass if P(pass) reaches this")] = 0.6
    self_pass_threshold: Annotated[Unit, Field(description="else self-pass if P(self-pass) "
                                               "reaches this; else clear")] = 0.6
    pass_ahead: Annotated[bool, Field(description="count a pass only if the ball stops ahead "
                                      "of b0 (greater x), as a self-pass must; not in the "
                                      "spec, off by default")] = False


#: Peak bytes per sample (candidate × Monte Carlo draw) of one decision, measured
#: with tracemalloc in a 4 vs 4 situation (~315) and rounded up; see
#: :func:`decision_bytes`.
BYTES_PER_SAMPLE = 330


def decision_bytes(params: MCPriorityParams, n_kicks: int) -> int:
    """Estimate the peak memory of one decision from above (bytes).

    Every one of the ``n_dir × n_kicks`` candidates feasible, ``n_samples`` draws each,
    all at once (:meth:`MCPriorityStrategy.evaluate` holds them as (C, N) arrays).
    """
    return params.n_dir * n_kicks * params.n_samples * BYTES_PER_SAMPLE


@dataclass(frozen=True)
class Evaluation:
    """All candidates of one decision and their objective probabilities.

    Attributes
    ----------
    kick : (C,) index into the team's kick table.
    heading : (C,) heading h the robot turns to (rad, own frame).
    rotation : (C,) Δθ = wrap(h − θ0) (rad).
    prob : (C, 4) fraction of samples achieving shoot, pass, self-pass, clear.
    finals : (C, N, 2) final points of the samples (m), rep() applied.
    """

    kick: NDArray[np.intp]
    heading: FloatArray
    rotation: FloatArray
    prob: FloatArray
    finals: FloatArray


@dataclass(frozen=True)
class Choice:
    """The chosen candidate: its index into the :class:`Evaluation` and objective."""

    index: int
    objective: str


class MCPriorityStrategy(Strategy):
    """Monte Carlo kick selection over prioritised objectives (reconstruction of [1])."""

    name = "mc-priority"
    description = ("Monte Carlo kick outcomes, prioritised objectives shoot > pass > "
                   "self-pass > clear (a reconstruction of the paper's [1])")
    Params = MCPriorityParams

    @property
    def p(self) -> MCPriorityParams:
        """The strategy's parameters, typed."""
        assert isinstance(self.params, MCPriorityParams)
        return self.params

    def candidates(self, view: WorldView) -> tuple[NDArray[np.intp], FloatArray, FloatArray]:
        """Feasible (kick, heading) pairs: kick (C,), heading (C,), rotation (C,).

        If no heading can be reached in the remaining holding time, the nearest ones
        are kept (a late kick beats a holding call).
        """
        n_dir, n_kicks = self.p.n_dir, len(self.team.kicks.kicks)
        headings = 2.0 * np.pi * np.arange(n_dir) / n_dir
        rot = wrap(headings - float(view.own[view.holder, 2]))
        turn_t = np.abs(rot) / self.team.model.omega
        ok = turn_t <= self.team.model.t_hold - view.held_s
        if not np.any(ok):
            ok = turn_t == turn_t.min()
        h_idx = np.flatnonzero(ok)
        kick = np.repeat(np.arange(n_kicks), len(h_idx))
        h = np.tile(h_idx, n_kicks)
        return kick.astype(np.intp), headings[h], rot[h]

    def evaluate(self, view: WorldView, rng: np.random.Generator) -> Evaluation:
        """Sample every candidate ``n_samples`` times and score the four objectives."""
        view = view.active_only()  # sent-off robots neither pass nor intercept
        ctx, ka = self.team.model, self.team.kick_arrays
        b0 = np.asarray(view.ball, dtype=np.float64).reshape(2)
        kick, heading, rotation = self.candidates(view)
        c, n = len(kick), self.p.n_samples
        z = rng.standard_normal((c, n, 2))
        r = np.maximum(ka.mu_r[kick, None] + ka.sigma_r[kick, None] * z[..., 0], 0.0)
        ang = (heading + ka.mu_theta[kick])[:, None] + ka.sigma_theta[kick, None] * z[..., 1]
        ends = np.stack([b0[0] + r * np.cos(ang), b0[1] + r * np.sin(ang)], axis=-1)
        path = ball_path(ctx.geo, b0, ends.reshape(-1, 2))
        final, code = path.final, path.code
        goal, own_goal = code == GOAL_FOR, code == GOAL_AGAINST
        play = ~(goal | own_goal)

        margin = self.p.pass_margin_s
        t_opp = _fastest(ctx, final, view.opponents)
        mates = np.delete(view.own, view.holder, axis=0)
        passed = play & (_fastest(ctx, final, mates) + margin <= t_opp)
        if self.p.pass_ahead:
            passed &= final[:, 0] > b0[0]
        # The kicker pivots about the ball (``sim.behaviour.execute_plan``), so after
        # the kick it stands behind b0 facing h; one pose per distinct heading.
        reach = self.team.robot.radius_m + self.team.field.ball_radius_m
        h_s = np.repeat(heading, n)
        kicker = np.stack([b0[0] - reach * np.cos(h_s), b0[1] - reach * np.sin(h_s), h_s], axis=1)
        t_self = _pose_times(ctx, final, kicker)
        selfp = play & (final[:, 0] > b0[0]) & (t_self + margin <= t_opp)
        clear = ~own_goal & (final[:, 0] > -ctx.geo.half_length / 3.0)

        hits = np.stack([goal, passed, selfp, clear], axis=-1).reshape(c, n, 4)
        return Evaluation(kick=kick, heading=heading, rotation=rotation,
                          prob=hits.mean(axis=1), finals=final.reshape(c, n, 2))

    def choose(self, ev: Evaluation) -> Choice:
        """Apply the priority rule with the thresholds (spec item 4)."""
        thresholds = (self.p.shoot_threshold, self.p.pass_threshold, self.p.self_pass_threshold)
        j = next((j for j, th in enumerate(thresholds) if ev.prob[:, j].max() >= th), 3)
        # Highest probability first, then the shorter turn, then candidate order.
        order = np.lexsort((np.abs(ev.rotation), -ev.prob[:, j]))
        return Choice(index=int(order[0]), objective=OBJECTIVES[j])

    def decide(
        self, view: WorldView, rng: np.random.Generator, *, record: bool = False
    ) -> Action:
        """Turn and kick as the chosen candidate says (steps 1-4 of the module doc)."""
        ev = self.evaluate(view, rng)
        ch = self.choose(ev)
        i = ch.index
        k = int(ev.kick[i])
        ka = self.team.kick_arrays
        aim = float(ev.heading[i] + ka.mu_theta[k])
        bx, by = float(view.ball[0]), float(view.ball[1])
        target = (bx + float(ka.mu_r[k]) * np.cos(aim), by + float(ka.mu_r[k]) * np.sin(aim))
        info = compact(ev, ch, ka.names, view) if record else None
        return Action(displacement=(0.0, 0.0), rotation=float(ev.rotation[i]), kick=ka.names[k],
                      target=(float(target[0]), float(target[1])), info=info)

    @classmethod
    def replay_view(
        cls, record: Mapping[str, Any], kicks: Sequence[Mapping[str, Any]] | None = None
    ) -> ReplayView | None:
        """Draw the candidates (:func:`compact`) at their mean stop points, by P(objective)."""
        return candidates_view(record, kicks)


def _fastest(ctx: ModelContext, points: FloatArray, robots: FloatArray) -> FloatArray:
    """Smallest eq. 8 time of ``robots`` (n, 3) to each point (P, 2); inf if n = 0."""
    if len(robots) == 0:
        return np.full(len(points), np.inf)
    t, _ = reach_times(ctx, points, np.asarray(robots, dtype=np.float64).reshape(-1, 3))
    fastest: FloatArray = t.min(axis=0)
    return fastest


def _pose_times(ctx: ModelContext, points: FloatArray, poses: FloatArray) -> FloatArray:
    """Eq. 8 time from ``poses[i]`` (P, 3) to ``points[i]`` (P, 2), row by row.

    The same formula as :func:`gsscli.model.scoring.reach_times`, which pairs every robot
    with every point; here each sample has its own kicker pose (its candidate's
    heading), and the pairwise form would cost n_dir times more.
    """
    dx, dy = points[:, 0] - poses[:, 0], points[:, 1] - poses[:, 1]
    dist = norm2(dx, dy)
    turn = np.abs(wrap(np.arctan2(dy, dx) - poses[:, 2]))
    t: FloatArray = dist / ctx.v + np.where(dist < 1e-9, 0.0, turn) / ctx.omega
    return t


def compact(ev: Evaluation, ch: Choice, kick_names: tuple[str, ...],
            view: WorldView) -> dict[str, Any]:
    """Decision data small enough to log per kick, enough for a replay to draw it.

    ``candidates`` rows are ``[kick index, heading (rad), P(shoot), P(pass),
    P(self-pass), P(clear)]`` (3 decimals); ``chosen`` indexes them.
    """
    rows = np.column_stack([ev.kick, np.round(ev.heading, 4), np.round(ev.prob, 3)])
    return {
        "type": "mc-priority",
        "ball": [round(float(v), 4) for v in view.ball],
        "objective": ch.objective,
        "objectives": list(OBJECTIVES),
        "kicks": list(kick_names),
        "candidates": [[int(r[0]), *map(float, r[1:])] for r in rows],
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
                  "was likely enough; then that objective's most probable candidate."],
    }
    if c is not None:
        kick = names[int(rows[c][0])] if 0 <= int(rows[c][0]) < len(names) else "?"
        view["facts"] = [
            ("objective", f"{objectives[j]}, P = {p[c]:.3f}"),
            ("aim", f"turn to {math.degrees(rows[c][1]):.0f}° (0° faces the opponents' "
                    f"goal), {kick}"),
        ]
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
