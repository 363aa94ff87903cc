"""The numpy per-decision evaluation of `mc-priority` that the compiled kernel replaced.

:func:`evaluate` is :meth:`gsscli.strategies.mc_priority.MCPriorityStrategy.evaluate`
(steps 1-3) as it stood before the kernel (revision 69a2b91), with its helpers of
``gsscli/strategies/mc_priority_samples.py`` (:func:`_clear_of`, :func:`_near_rolls`,
:func:`_pose_times`, :func:`_columns`) and :func:`_fastest`, kept in the tests only: the
kernel (:mod:`gsscli.model.native.mc_priority_kernel`) must give its very bits
(tests/strategies/test_mc_priority_kernel.py). :func:`candidates` is step 1 as numpy
code, as it stood before its own kernel (:mod:`gsscli.model.native.mc_candidates_kernel`,
revision 04e9caa), and :func:`evaluate` calls it, so step 1 is compared too.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gsscli.model import libm
from gsscli.model.geometry import FloatArray, norm2, wrap
from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, ball_path
from gsscli.model.scoring import ModelContext, reach_times
from gsscli.strategies.base import WorldView
from gsscli.strategies.mc_priority import MCPriorityStrategy
from gsscli.strategies.mc_priority_record import Evaluation


def candidates(self: MCPriorityStrategy,
               view: WorldView) -> tuple[NDArray[np.intp], FloatArray, FloatArray]:
    """Feasible (kick, heading) pairs: kick (C,), heading (C,), rotation (C,) (step 1)."""
    n_dir, mu_theta = self.p.n_dir, self.team.kick_arrays.mu_theta
    fixed = 2.0 * np.pi * np.arange(n_dir) / n_dir
    if self.p.aimed:
        gx, quarter = self.team.model.geo.half_length, self.team.field.goal_width_m / 4.0
        own = np.asarray(view.own, dtype=np.float64).reshape(-1, 3)
        mates = own[[i for i in range(1, len(own)) if i != view.holder], :2]
        lead = mates + np.array([self.p.lead_m, 0.0])
        pts = np.concatenate([[[gx, 0.0], [gx, quarter], [gx, -quarter]], mates, lead])
        headings = np.empty((len(mu_theta), n_dir + len(pts)))
        headings[:, :n_dir] = fixed
        bx, by = float(view.ball[0]), float(view.ball[1])
        toward = libm.arctan2(pts[:, 1] - by, pts[:, 0] - bx)
        np.subtract(toward[None, :], mu_theta[:, None], out=headings[:, n_dir:])
    else:
        headings = np.tile(fixed, (len(mu_theta), 1))
    rot = wrap(headings - float(view.own[view.holder, 2]))
    turn_t = np.abs(rot) / self.team.model.omega
    ok = turn_t <= self.team.model.t_hold - view.held_s
    if ok.all():
        k_idx = np.repeat(np.arange(len(mu_theta)), headings.shape[1])
        return k_idx, headings.ravel(), rot.ravel()
    if not np.any(ok):
        ok = turn_t == turn_t.min()
    k_idx, h_idx = np.nonzero(ok)
    return k_idx.astype(np.intp), headings[k_idx, h_idx], rot[k_idx, h_idx]


def evaluate(self: MCPriorityStrategy, view: WorldView, rng: np.random.Generator,
             stats: dict[str, int] | None = None) -> Evaluation:
    """Sample every candidate ``n_samples`` times and score the objectives (steps 1-3).

    ``stats``, if given, counts what the samples met (goals, own goals, outs, unsafe
    rolls, passes, self-passes): the only addition to the code the kernel replaced.

    All per-sample work is on flat (C·N,) arrays, sample s belonging to candidate
    s // N; safety and who reaches the ball are asked only of the samples that could
    still count as a pass or a self-pass.
    """
    view = view.active_only()  # sent-off robots neither pass nor intercept
    ctx, ka, p = self.team.model, self.team.kick_arrays, self.p
    geo = ctx.geo
    b0 = np.asarray(view.ball, dtype=np.float64).reshape(2)
    bx, by = float(b0[0]), float(b0[1])
    kick, heading, rotation = candidates(self, view)  # step 1
    c, n = len(kick), p.n_samples

    # Step 2: r ~ N(mu_r, sigma_r^2) clipped at 0, theta ~ N(mu_theta, sigma_theta^2)
    # relative to the heading; all C x N (r, theta) pairs from one generator call.
    z = rng.standard_normal((c, n, 2))
    r = ka.sigma_r[kick, None] * z[..., 0]
    r += ka.mu_r[kick, None]
    np.maximum(r, 0.0, out=r)
    ang = ka.sigma_theta[kick, None] * z[..., 1]
    ang += (heading + ka.mu_theta[kick])[:, None]
    # p = b0 + r (cos, sin)(h + theta): rows x and y of xy (2, C·N), sample s of
    # candidate s // N; rep() below turns it into the stop point in place.
    xy = np.empty((2, c * n))
    x, y = xy
    libm.cos(ang.ravel(), out=x)
    x *= r.ravel()
    x += bx
    libm.sin(ang.ravel(), out=y)
    y *= r.ravel()
    y += by
    # The scorer's goal and rep() rules, asked only of the rolls that leave the
    # field (rules.ball_path classifies each roll on its own).
    leave = np.flatnonzero(~geo.in_field(xy.T))
    goal_at = own_goal_at = leave[:0]
    crossing = xy
    if len(leave):
        path = ball_path(geo, b0, xy[:, leave].T)
        goal_at = leave[path.code == GOAL_FOR]
        own_goal_at = leave[path.code == GOAL_AGAINST]
        if p.intercept_radius_m > 0:
            crossing = xy.copy()
            crossing[:, leave] = path.crossing.T
        xy[:, leave] = path.final.T
    fx = xy[0]

    # Step 3, per sample: goal, safe, gain, pass, self-pass, value, clear line.
    open_ = np.ones(c * n, dtype=bool)  # neither a goal nor an own goal
    open_[goal_at] = False
    open_[own_goal_at] = False
    beyond = fx > bx
    gain = beyond if p.min_gain_m is None else fx >= bx + p.min_gain_m
    self_ok = open_ & gain
    pass_ok = open_ if p.min_gain_m is None else self_ok
    if p.pass_ahead:
        pass_ok = pass_ok & beyond
    ask = np.flatnonzero(pass_ok | self_ok)
    asked = len(ask)
    if p.intercept_radius_m > 0:  # safe: no opponent centre near the roll
        near = _near_rolls(b0, view.opponents, p.intercept_radius_m, ang.min(axis=1),
                           ang.max(axis=1), r.max(axis=1))
        ask = ask[_clear_of(_columns(crossing, ask), b0, view.opponents,
                             p.intercept_radius_m, np.take(near, ask // n, axis=1))]
    pts, cand = _columns(xy, ask), ask // n
    # Eq. 8 times of the fastest opponent and receiver to the stop points (two calls:
    # one (6, P) call would hold more memory than BYTES_PER_SAMPLE allows).
    t_opp = _fastest(ctx, pts, view.opponents)
    t_rec = _fastest(ctx, pts, self.receivers(view))
    margin = p.pass_margin_s
    passed = pass_ok[ask] & (t_rec + margin <= t_opp)
    # The kicker pivots about the ball (``sim.plan._execute_plan``), so after
    # the kick it stands behind b0 facing h.
    reach = self.team.robot.radius_m + self.team.field.ball_radius_m
    kicker = np.empty((3, c))  # one pose a candidate, then one a sample
    kicker[0] = bx - reach * libm.cos(heading)
    kicker[1] = by - reach * libm.sin(heading)
    kicker[2] = heading
    kicker = _columns(kicker, cand)
    selfp = self_ok[ask] & (_pose_times(ctx, pts, kicker) + margin <= t_opp)
    clear = fx > -geo.half_length / 3.0
    clear[own_goal_at] = False
    value = fx.copy()
    value[goal_at] = geo.half_length + 1.0
    value[own_goal_at] = -geo.half_length - 5.0
    if stats is not None:
        for key, count in (("goal", len(goal_at)), ("own_goal", len(own_goal_at)),
                           ("out", len(leave) - len(goal_at) - len(own_goal_at)),
                           ("unsafe", asked - len(ask)), ("pass", int(passed.sum())),
                           ("self_pass", int(selfp.sum()))):
            stats[key] = stats.get(key, 0) + count

    # Fractions of samples: exact counts over N, as a mean of 0/1 values is.
    counts = np.empty((c, 4))
    counts[:, 0] = np.bincount(goal_at // n, minlength=c)
    counts[:, 1] = np.bincount(cand[passed], minlength=c)
    counts[:, 2] = np.bincount(cand[selfp], minlength=c)
    counts[:, 3] = clear.reshape(c, n).sum(axis=1)
    return Evaluation(kick=kick, heading=heading, rotation=rotation, prob=counts / n,
                      finals=xy.T.reshape(c, n, 2),
                      value=value.reshape(c, n).mean(axis=1))


def _fastest(ctx: ModelContext, points: FloatArray, robots: FloatArray) -> FloatArray:
    """Smallest eq. 8 time of ``robots`` (n, 3) to each point (P, 2); inf if n = 0."""
    if len(robots) == 0:
        return np.full(len(points), np.inf)
    t, _ = reach_times(ctx, points, np.asarray(robots, dtype=np.float64).reshape(-1, 3))
    fastest: FloatArray = t.min(axis=0)
    return fastest


def _columns(rows: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
    """Gather the columns ``idx`` of ``rows`` (k, S) into an array (P, k), a row a sample."""
    out = np.empty((len(rows), len(idx)))
    for i, row in enumerate(rows):
        np.take(row, idx, out=out[i])
    return out.T


def _clear_of(ends: FloatArray, b0: FloatArray, robots: FloatArray, radius: float,
              near: NDArray[np.bool_] | None = None) -> NDArray[np.bool_]:
    """Tell for each roll b0 → ends[i] (P, 2) whether it stays clear of the robots.

    Clear: every robot centre (m, 3) at least ``radius`` from it; a (P,) bool array
    (all True if m = 0). ``near`` (m, P), if given, says which (robot, roll) pairs need
    the test; the others are known to be clear (:func:`_near_rolls`). Robots are taken
    most-often-near first, and a roll already found unsafe is not tested again.
    """
    rob = np.asarray(robots, dtype=np.float64).reshape(-1, 3)
    out = np.ones(len(ends), dtype=bool)
    if len(rob) == 0:
        return out
    if near is None:
        near = np.ones((len(rob), len(ends)), dtype=bool)
    dx, dy = ends[:, 0] - b0[0], ends[:, 1] - b0[1]
    len2 = np.maximum(dx * dx + dy * dy, 1e-18)
    for i in np.argsort(-near.sum(axis=1), kind="stable"):
        roll = np.flatnonzero(near[i] & out)
        rx, ry = rob[i, 0] - b0[0], rob[i, 1] - b0[1]
        dxi, dyi = dx[roll], dy[roll]
        t = np.clip((rx * dxi + ry * dyi) / len2[roll], 0.0, 1.0)  # nearest point
        ex, ey = rx - t * dxi, ry - t * dyi
        out[roll[ex * ex + ey * ey < radius * radius]] = False
    return out


def _near_rolls(b0: FloatArray, robots: FloatArray, radius: float, lo: FloatArray,
                hi: FloatArray, longest: FloatArray) -> NDArray[np.bool_]:
    """Which robots (m, 3) may come within ``radius`` of a roll of each candidate: (m, C).

    Candidate j's rolls leave b0 at angles in [lo[j], hi[j]] and are at most
    ``longest[j]`` long. A robot at distance ρ and bearing β from b0 is farther than
    ``radius`` from all of them if ρ exceeds the longest roll by ``radius``, or if β is
    at least asin(radius / ρ) outside that arc (robots within 2 radius + 1 cm of b0 are
    always tested). The margins (1e-6 rad, 1 cm) are far above rounding, so a pair left
    out is one the exact test in :func:`_clear_of` would pass.
    """
    rob = np.asarray(robots, dtype=np.float64).reshape(-1, 3)
    rx, ry = rob[:, 0] - b0[0], rob[:, 1] - b0[1]
    rho = norm2(rx, ry)
    close = rho < 2.0 * radius + 0.01
    half_cone = libm.arcsin(np.where(close, 1.0, radius / np.maximum(rho, 1e-12))) + 1e-6
    off = np.abs(wrap(libm.arctan2(ry, rx)[:, None] - 0.5 * (lo + hi)[None, :]))
    near = off <= 0.5 * (hi - lo)[None, :] + half_cone[:, None]
    near &= rho[:, None] < longest[None, :] + radius + 0.01
    near |= close[:, None]
    return near


def _pose_times(ctx: ModelContext, points: FloatArray, poses: FloatArray) -> FloatArray:
    """Eq. 8 time from ``poses[i]`` (P, 3) to ``points[i]`` (P, 2), row by row.

    The same formula as :func:`gsscli.model.scoring.reach_times`, which pairs every robot
    with every point; here each sample has its own kicker pose (its candidate's
    heading), and the pairwise form would cost n_dir times more.
    """
    dx, dy = points[:, 0] - poses[:, 0], points[:, 1] - poses[:, 1]
    dist = norm2(dx, dy)
    turn = np.abs(wrap(libm.arctan2(dy, dx) - poses[:, 2]))
    t: FloatArray = dist / ctx.v + np.where(dist < 1e-9, 0.0, turn) / ctx.omega
    return t
