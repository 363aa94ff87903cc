r"""`mc-priority`: Monte Carlo kick selection over prioritised objectives.

A *reconstruction* of the "probabilistic kick selection" of the paper's reference
[1], which could not be found; the paper describes it in one sentence only (MonteCarlo
sampling of each kick's outcome, probabilities of prioritised objectives — passing,
self-passing, shooting and clearing). This module implements the *second reading*
written out in ``spec/baselines.md``; the first reading stays reachable by parameters
(:data:`FIRST_READING`). ``docs/baselines.md`` lists which choices are ours.

For the robot holding the ball at :math:`b_0` with heading :math:`\theta_0` (own
frame, attacking +x; L the field length, W the goal width):

1. **Candidates** c = (l, h): every kick l of the team's table, turned in place to
   each of ``n_dir`` fixed headings :math:`h_k = 2\pi k / n_{dir}` and, with
   ``aimed``, to the headings that send the kick's mean direction
   :math:`h + \mu_{\theta,l}` at the opposite goal's centre, at the centre ± W/4, at
   each field teammate (not the kicker, not the goalkeeper) and at each such teammate
   ``lead_m`` up the field. A candidate whose turning time
   :math:`|wrap(h - \theta_0)| / \omega_R` exceeds the remaining holding time is
   dropped (none left: the nearest headings are kept).
2. **Samples**: N final positions per candidate,

   .. math::

       r \sim \mathcal N(\mu_{r,l}, \sigma_{r,l}^2),\quad
       \theta \sim \mathcal N(\mu_{\theta,l}, \sigma_{\theta,l}^2),\quad
       p = b_0 + \max(r, 0)\,(\cos(h + \theta), \sin(h + \theta)),

   rolled from :math:`b_0` through the scorer's goal and rep() rules
   (:func:`gsscli.model.rules.ball_path`), all C × N at once, from the match's Generator.
3. **Per sample** (its *stop point* is rep(p) for an out ball, p otherwise):

   - goal: the roll enters the opposite goal;
   - safe: no opponent centre closer than ``intercept_radius_m`` to the roll
     :math:`b_0 \to` stop (or line crossing); radius 0 switches the check off;
   - gain: the stop point is at least ``min_gain_m`` further up the field than
     :math:`b_0` (``None``: no gain needed for a pass, a self-pass needs x > b0_x);
   - pass: not a goal, safe, gain, and a receiver (``receivers``: ``field`` players
     other than the kicker, or ``all`` teammates, the goalkeeper too) reaches the
     stop point (eq. 8 time) at least ``pass_margin_s`` before every opponent;
   - self-pass: not a goal, safe, gain, and the kicker, from its post-kick pose,
     beats every opponent by ``pass_margin_s``;
   - value: the stop point's x; a goal counts L/2 + 1, an own goal −L/2 − 5;
   - clear line: the stop point has x > −L/6 and the roll is not an own goal.
4. **Priority**: shoot with the candidate of highest P(goal) if that reaches
   ``shoot_threshold``; else, among candidates whose P(pass) reaches
   ``pass_threshold``, the best by ``rank_by`` (mean ``value`` or ``probability``);
   else the same with P(self-pass) and ``self_pass_threshold``; else clear: the
   candidate of highest mean value (``clear_by: value``) or of highest P(clear line)
   (``clear_by: line``). Ties go to the shorter turn, then to table order.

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
from typing import Annotated, Any, Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from gsscli.model.draws import standard_normal
from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels
from gsscli.model.native.layout import (
    K_MU_R,
    K_MU_THETA,
    K_SIGMA_R,
    K_SIGMA_THETA,
    M_CLEAR_X,
    M_HAS_GAIN,
    M_MARGIN,
    M_MIN_GAIN,
    M_OMEGA,
    M_PASS_AHEAD,
    M_RADIUS,
    M_REACH,
    M_V,
    N_KICK_ROWS,
    N_MC,
    N_OPP_COLS,
    N_WORK,
)
from gsscli.model.rules import field_vector
from gsscli.strategies.base import Action, ReplayView, Strategy, StrategyParams, WorldView
from gsscli.strategies.mc_priority_record import (
    OBJECTIVES,
    Choice,
    Evaluation,
    candidates_view,
    compact,
)

Unit = Annotated[float, Field(ge=0, le=1)]


class MCPriorityParams(StrategyParams):
    """Thresholds, counts and rules of `mc-priority` (``configs/mc_priority.yaml``).

    The defaults are the second reading with the thresholds frozen by the tuning run
    ``tournaments/tune-mc-priority.yaml``; :data:`FIRST_READING` switches back.
    """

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
    aimed: Annotated[bool, Field(description="also try the headings aimed at the goal "
                                 "(centre, ± W/4), each field teammate and its lead")] = True
    lead_m: Annotated[float, Field(ge=0, le=5, description="aim this far up the field of "
                                   "each teammate, too (m)")] = 0.5
    intercept_radius_m: Annotated[float, Field(ge=0, le=2, description="a roll passing an "
                                               "opponent centre closer than this is not "
                                               "safe (m; 0: no check)")] = 0.2
    min_gain_m: Annotated[float | None, Field(ge=0, le=5, description="a (self-)pass must "
                                              "stop this much further up the field (m; "
                                              "null: first reading)")] = 0.5
    rank_by: Annotated[Literal["value", "probability"], Field(
        description="within pass and self-pass: highest mean value or highest "
                    "probability")] = "value"
    receivers: Annotated[Literal["field", "all"], Field(
        description="who may receive a pass: field players other than the kicker, or "
                    "all teammates (the goalkeeper too)")] = "field"
    clear_by: Annotated[Literal["value", "line"], Field(
        description="clear with the highest mean value, or the highest P(x > −L/6, "
                    "not an own goal)")] = "value"


#: The first reading of the paper's sentence (fixed headings, passes valued by
#: probability alone, anyone a receiver, any stop past −L/6 a clearance), with its
#: thresholds: ``MCPriorityParams(**FIRST_READING)`` plays as mc-priority did before
#: the second reading.
FIRST_READING: dict[str, Any] = {
    "shoot_threshold": 0.5, "pass_threshold": 0.6, "self_pass_threshold": 0.6,
    "aimed": False, "intercept_radius_m": 0.0, "min_gain_m": None, "rank_by": "probability",
    "receivers": "all", "clear_by": "line",
}

#: Peak bytes per sample (candidate × Monte Carlo draw) of one decision, measured
#: with tracemalloc in a 4 vs 4 situation and rounded up; see :func:`decision_bytes`.
#: Since the per-sample work moved into one compiled pass
#: (:mod:`gsscli.model.native.mc_priority_kernel`), a decision holds two (C, N, 2)
#: float arrays: the normal draws z and the stop points (``Evaluation.finals``);
#: 32.2 measured (the budget test's situation, the same for every rule set: the
#: kernel's scratch is one (3, N) and one (m, 8) array, and a few hundred bytes that
#: its pairwise sum allocates and frees per candidate). Before, the numpy code needed
#: ~176 (first reading: every sample asked who reaches it) or ~100 (second reading).
BYTES_PER_SAMPLE = 36

#: Most aimed headings a kick gets in a 4 vs 4 match: the goal's three points, and
#: three field teammates and their leads when the goalkeeper kicks.
MAX_AIMED = 9


def decision_bytes(params: MCPriorityParams, n_kicks: int) -> int:
    """Estimate the peak memory of one decision from above (bytes).

    Every one of the ``(n_dir + aimed) × n_kicks`` candidates feasible, ``n_samples``
    draws each, all at once (:meth:`MCPriorityStrategy.evaluate` holds their draws and
    stop points as (C, N, 2) arrays).
    """
    headings = params.n_dir + (MAX_AIMED if params.aimed else 0)
    return headings * n_kicks * params.n_samples * BYTES_PER_SAMPLE


def _teammates(view: WorldView, first: int) -> FloatArray:
    """Poses (n, 3) of own robots ``first``, ``first + 1``, … other than the holder."""
    own = np.asarray(view.own, dtype=np.float64).reshape(-1, 3)
    h = view.holder  # −1 when the holder is off (WorldView.active_only)
    return own[first:] if h < first else np.concatenate((own[first:h], own[h + 1:]))


class _Inputs(NamedTuple):
    """What the kernels take that only the team and the parameters set."""

    consts: FloatArray  # the constants M_*
    kick_rows: FloatArray  # the kick table as rows K_*
    field: FloatArray  # the rules kernels' field vector G_*
    fixed: FloatArray  # the fixed headings 2πk / n_dir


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

    def receivers(self, view: WorldView) -> FloatArray:
        """Poses (n, 3) of the teammates that may receive a pass."""
        return _teammates(view, 1 if self.p.receivers == "field" else 0)

    def aim_points(self, view: WorldView) -> FloatArray:
        """Points (T, 2) the aimed headings send a kick's mean direction at.

        The goal's centre and centre ± W/4, each field teammate, each one ``lead_m`` ahead.
        """
        gx, quarter = self.team.model.geo.half_length, self.team.field.goal_width_m / 4.0
        mates = _teammates(view, 1)[:, :2]  # field teammates: not the goalkeeper (0)
        pts = np.empty((3 + 2 * len(mates), 2))
        pts[:3, 0] = gx
        pts[:3, 1] = (0.0, quarter, -quarter)
        pts[3:3 + len(mates)] = mates
        np.add(mates, (self.p.lead_m, 0.0), out=pts[3 + len(mates):])
        return pts

    def candidates(self, view: WorldView) -> tuple[NDArray[np.intp], FloatArray, FloatArray]:
        """Feasible (kick, heading) pairs: kick (C,), heading (C,), rotation (C,) (step 1).

        Kick-major, each kick's fixed headings before its aimed ones; headings,
        rotations and turning times in one compiled call
        (:mod:`gsscli.model.native.mc_candidates_kernel`). If no candidate can be
        reached in the remaining holding time, the nearest ones are kept (a late kick
        beats a holding call).
        """
        mu_theta = self.team.kick_arrays.mu_theta
        fixed = self._inputs().fixed
        pts = self.aim_points(view) if self.p.aimed else np.empty((0, 2))
        shape = (len(mu_theta), len(fixed) + len(pts))
        headings, rot, turn_t = np.empty(shape), np.empty(shape), np.empty(shape)
        kernels().mc_headings(fixed, mu_theta, pts, np.asarray(view.ball, dtype=np.float64),
                              float(view.own[view.holder, 2]), self.team.model.omega,
                              headings, rot, turn_t)
        ok = turn_t <= self.team.model.t_hold - view.held_s
        if ok.all():  # the usual case: every candidate, in the same (row-major) order
            k_idx = np.repeat(np.arange(shape[0]), shape[1])
            return k_idx, headings.reshape(-1), rot.reshape(-1)
        if not np.any(ok):
            ok = turn_t == turn_t.min()
        k_idx, h_idx = np.nonzero(ok)
        return k_idx.astype(np.intp), headings[k_idx, h_idx], rot[k_idx, h_idx]

    def evaluate(self, view: WorldView, rng: np.random.Generator) -> Evaluation:
        """Sample every candidate ``n_samples`` times and score the objectives (steps 1-3).

        Step 1 here; the C × N normal pairs of step 2 as one ``rng.standard_normal``
        call would draw them (:func:`gsscli.model.draws.standard_normal`); the rest
        of steps 2-3 in one compiled pass over candidates and samples
        (:mod:`gsscli.model.native.mc_priority_kernel`), which asks safety and who
        reaches the ball only of the samples that could still count as a pass or a
        self-pass.
        """
        view = view.active_only()  # sent-off robots neither pass nor intercept
        p = self.p
        b0 = np.array(view.ball, dtype=np.float64).reshape(2)  # float64, C-ordered
        kick, heading, rotation = self.candidates(view)  # step 1
        c, n = len(kick), p.n_samples
        # Step 2: r ~ N(mu_r, sigma_r^2) clipped at 0, theta ~ N(mu_theta, sigma_theta^2)
        # relative to the heading; all C x N (r, theta) pairs from one generator call.
        z = standard_normal(rng, (c, n, 2))  # numpy's draws, compiled (model.draws)
        opp = np.array(view.opponents, dtype=np.float64).reshape(-1, 3)
        inputs = self._inputs()
        prob, finals, value = np.empty((c, 4)), np.empty((c, n, 2)), np.empty(c)
        kernels().mc_priority_rows(
            z, kick.astype(np.int64, copy=False), heading, inputs.kick_rows, b0, opp,
            self.receivers(view), inputs.field, inputs.consts, np.empty((len(opp), N_OPP_COLS)),
            np.empty((N_WORK, n)), prob, finals, value)
        return Evaluation(kick=kick, heading=heading, rotation=rotation, prob=prob,
                          finals=finals, value=value)

    def _inputs(self) -> _Inputs:
        """Return the kernels' inputs that only the team and the parameters set, built once.

        Read, never written, by the kernels; rebuilt if ``team`` or ``params`` is replaced.
        """
        cached = self.__dict__.get("_inputs_cache")
        if cached is not None and cached[0] is self.team and cached[1] is self.params:
            return cached[2]
        ctx, p = self.team.model, self.p
        consts = np.empty(N_MC)
        consts[[M_V, M_OMEGA, M_RADIUS, M_MARGIN, M_REACH, M_CLEAR_X]] = (
            ctx.v, ctx.omega, p.intercept_radius_m, p.pass_margin_s,
            self.team.robot.radius_m + self.team.field.ball_radius_m,
            -ctx.geo.half_length / 3.0)
        consts[M_MIN_GAIN] = 0.0 if p.min_gain_m is None else p.min_gain_m
        consts[M_HAS_GAIN] = p.min_gain_m is not None
        consts[M_PASS_AHEAD] = p.pass_ahead
        inputs = _Inputs(consts=consts, kick_rows=self._kick_rows(), field=field_vector(ctx.geo),
                         fixed=2.0 * np.pi * np.arange(p.n_dir) / p.n_dir)
        self.__dict__["_inputs_cache"] = (self.team, self.params, inputs)
        return inputs

    def _kick_rows(self) -> FloatArray:
        """Return the kick table as the kernel's (4, K) rows ``K_*``."""
        ka = self.team.kick_arrays
        rows = np.empty((N_KICK_ROWS, len(ka.mu_r)))
        rows[K_MU_R], rows[K_SIGMA_R] = ka.mu_r, ka.sigma_r
        rows[K_MU_THETA], rows[K_SIGMA_THETA] = ka.mu_theta, ka.sigma_theta
        return rows

    def choose(self, ev: Evaluation) -> Choice:
        """Apply the priority rule with the thresholds (step 4)."""
        p = self.p
        thresholds = (p.shoot_threshold, p.pass_threshold, p.self_pass_threshold)
        best = ev.prob.max(axis=0).tolist()
        j = next((j for j, th in enumerate(thresholds) if best[j] >= th), 3)
        by_value = (p.rank_by == "value") if j in (1, 2) else (j == 3 and p.clear_by == "value")
        key = ev.value if by_value else ev.prob[:, j]
        if j in (1, 2) and by_value:
            key = np.where(ev.prob[:, j] >= thresholds[j], key, -np.inf)
        # Highest key first, then the shorter turn, then candidate (table) order.
        tied = np.flatnonzero(key == key.max())
        if len(tied) == 1:  # the usual case; the tie rule below costs ~4 µs
            return Choice(index=int(tied[0]), objective=OBJECTIVES[j])
        return Choice(index=int(tied[np.argmin(np.abs(ev.rotation[tied]))]),
                      objective=OBJECTIVES[j])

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
        target = (bx + float(ka.mu_r[k]) * math.cos(aim), by + float(ka.mu_r[k]) * math.sin(aim))
        info = compact(ev, ch, ka.names, view) if record else None
        return Action(displacement=(0.0, 0.0), rotation=float(ev.rotation[i]), kick=ka.names[k],
                      target=(float(target[0]), float(target[1])), info=info)

    @classmethod
    def replay_view(
        cls, record: Mapping[str, Any], kicks: Sequence[Mapping[str, Any]] | None = None
    ) -> ReplayView | None:
        """Draw the candidates (:func:`compact`) at their mean stop points, by P(objective)."""
        return candidates_view(record, kicks)

