r"""The decision map (paper sec. 3.4) and the choice of a ball control action (eqs. 17–21).

For the robot holding the ball at :math:`b_0` with heading :math:`\theta_0`:

1. a polar grid of objective points :math:`p_m` around :math:`b_0`;
2. ideal scores :math:`\pi_m = GSS(rep(p_m))` (eq. 17), with goal crossings;
3. for each point the kick of least dribbling time (eqs. 19–20), using the
   obstacle-avoiding axis when the straight one is blocked;
4. filtered scores :math:`\tilde\pi_m` — the expected π where the ball really stops
   (eq. 18), by a Gaussian filter on the polar grid or by Monte Carlo;
5. final scores :math:`\hat\pi_m = \tilde\pi_m - \nu_2 t_d` when feasible, −1 otherwise
   (eq. 21); the largest wins, ties to the shorter dribble.

Every step is an array computation over all M points (and kicks) at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from gsscli.config import KickTable, ModelParams
from gsscli.geometry import FloatArray, norm2, wrap
from gsscli.rules import GOAL_AGAINST, GOAL_FOR, OUT, ball_path
from gsscli.scoring import ModelContext, gss


@dataclass(frozen=True)
class KickArrays:
    """A kick table as arrays (K,): names, μ_r (m), μ_θ, σ_r (m), σ_θ (rad)."""

    names: tuple[str, ...]
    mu_r: FloatArray
    mu_theta: FloatArray
    sigma_r: FloatArray
    sigma_theta: FloatArray

    @classmethod
    def from_table(cls, table: KickTable) -> KickArrays:
        return cls(
            names=tuple(k.name for k in table.kicks),
            mu_r=np.array([k.mu_r for k in table.kicks]),
            mu_theta=np.array([k.mu_theta for k in table.kicks]),
            sigma_r=np.array([k.sigma_r for k in table.kicks]),
            sigma_theta=np.array([k.sigma_theta for k in table.kicks]),
        )


@dataclass(frozen=True)
class DecisionMap:
    """The whole decision map; grid arrays have shape (n_r, n_θ) unless noted.

    Attributes
    ----------
    radii : (n_r,) m; headings : (n_θ,) rad (field frame) of the grid around ``ball``.
    points : (n_r, n_θ, 2) objective points p_m.
    code : rules outcome (IN_PLAY, GOAL_FOR, GOAL_AGAINST, OUT) of the roll b0 → p_m.
    replaced : (n_r, n_θ, 2) rep(p_m) (= p_m when in the field or a goal).
    ideal, filtered, score : π, π̃, π̂.
    kick : index of l(p_m) into ``kick_names`` (−1 when no kick is possible).
    dribble_time : t_d(l(p_m), m) in s (inf when no free axis).
    axis : kick axis angle (rad); spot : (n_r, n_θ, 2) where the robot kicks from.
    rotation : Δθ (rad); feasible : t_d < T_hold − t_held.
    best : flat index of the chosen point.
    """

    ball: FloatArray
    heading: float
    radii: FloatArray
    headings: FloatArray
    points: FloatArray
    code: NDArray[np.int8]
    replaced: FloatArray
    ideal: FloatArray
    filtered: FloatArray
    score: FloatArray
    kick: NDArray[np.intp]
    dribble_time: FloatArray
    axis: FloatArray
    spot: FloatArray
    rotation: FloatArray
    feasible: NDArray[np.bool_]
    kick_names: tuple[str, ...]
    best: int
    gss_now: float
    order: NDArray[np.intp] = field(repr=False)  # flat indices, best first

    def action(self, flat_index: int | None = None) -> BallControlAction:
        """The ball control action for a grid point (default: the chosen one)."""
        i = self.best if flat_index is None else int(flat_index)
        ir, it = np.unravel_index(i, self.score.shape)
        k = int(self.kick[ir, it])
        spot = self.spot[ir, it]
        code = int(self.code[ir, it])
        return BallControlAction(
            target=(float(self.points[ir, it, 0]), float(self.points[ir, it, 1])),
            kick=self.kick_names[k] if k >= 0 else "",
            kick_index=k,
            displacement=(float(spot[0] - self.ball[0]), float(spot[1] - self.ball[1])),
            rotation=float(self.rotation[ir, it]),
            dribble_time=float(self.dribble_time[ir, it]),
            score=float(self.score[ir, it]),
            filtered=float(self.filtered[ir, it]),
            ideal=float(self.ideal[ir, it]),
            goal=code == GOAL_FOR,
            own_goal=code == GOAL_AGAINST,
            out_of_field=code == OUT,
            replaced=(float(self.replaced[ir, it, 0]), float(self.replaced[ir, it, 1])),
            axis=float(self.axis[ir, it]),
            feasible=bool(self.feasible[ir, it]),
            flat_index=i,
        )

    def best_of(self, mask: NDArray[np.bool_]) -> BallControlAction | None:
        """The best feasible point among ``mask`` (grid-shaped), or None."""
        sel = (mask & self.feasible).ravel()
        if not sel.any():
            return None
        for i in self.order:
            if sel[i]:
                return self.action(int(i))
        return None  # pragma: no cover - sel.any() guarantees a hit

    def alternatives(self, k: int, min_separation_m: float = 0.25) -> list[BallControlAction]:
        """The next ``k`` best points after the choice, each at least
        ``min_separation_m`` from the ones listed before it, so that the list shows
        different options rather than the chosen point's neighbours."""
        flat_pts = self.points.reshape(-1, 2)
        chosen: list[int] = [self.best]
        for i in self.order[1:]:
            if len(chosen) > k:
                break
            d = np.hypot(*(flat_pts[chosen] - flat_pts[i]).T)
            if np.all(d >= min_separation_m):
                chosen.append(int(i))
        return [self.action(i) for i in chosen[1:]]


@dataclass(frozen=True)
class BallControlAction:
    """BCA = (Δx, Δθ, kick) for one objective point, with its scores (eq. 2)."""

    target: tuple[float, float]
    kick: str
    kick_index: int
    displacement: tuple[float, float]
    rotation: float
    dribble_time: float
    score: float
    filtered: float
    ideal: float
    goal: bool
    own_goal: bool
    out_of_field: bool
    replaced: tuple[float, float]
    axis: float
    feasible: bool
    flat_index: int


def polar_grid(
    ball: FloatArray, r_max: float, n_r: int, n_theta: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Grid of sec. 3.4: n_r radii evenly in (0, r_max], n_θ headings around the circle.

    Returns radii (n_r,), headings (n_θ,), points (n_r, n_θ, 2).
    """
    radii = r_max * np.arange(1, n_r + 1) / n_r
    headings = 2.0 * np.pi * np.arange(n_theta) / n_theta
    pts = np.empty((n_r, n_theta, 2))
    pts[..., 0] = ball[0] + radii[:, None] * np.cos(headings)[None, :]
    pts[..., 1] = ball[1] + radii[:, None] * np.sin(headings)[None, :]
    return radii, headings, pts


def ideal_scores(
    ctx: ModelContext, b0: FloatArray, points: FloatArray, own: FloatArray, opp: FloatArray
) -> tuple[FloatArray, NDArray[np.int8], FloatArray]:
    """π = GSS(rep(p)) (eq. 17) with goal crossings worth ±1, for (P, 2) points."""
    val, code, final, _ = _ideal_and_now(ctx, b0, points, own, opp)
    return val, code, final


def _ideal_and_now(
    ctx: ModelContext, b0: FloatArray, points: FloatArray, own: FloatArray, opp: FloatArray
) -> tuple[FloatArray, NDArray[np.int8], FloatArray, float]:
    """:func:`ideal_scores` plus GSS at b0 itself, in one scorer call (it has a fixed
    cost of a few hundred numpy calls, worth sharing)."""
    path = ball_path(ctx.geo, b0, points)
    val = np.empty(len(points))
    goal = path.code == GOAL_FOR
    against = path.code == GOAL_AGAINST
    play = ~(goal | against)
    val[goal] = 1.0
    val[against] = -1.0
    g = gss(ctx, np.concatenate([path.final[play], b0[None, :]]), own, opp).gss
    val[play] = g[:-1]
    return val, path.code, path.final, float(g[-1])


def _block_cosines(rho: FloatArray, mu: FloatArray, radius: float) -> FloatArray:
    """Cosine of the half-width of the cone of axis directions blocked by one opponent.

    A kick path is the segment of length μ from the target p back to the kick spot,
    in direction α + π. An opponent at distance ρ from p, at angle β, lies within
    R = ``radius`` of that segment iff |wrap(α + π − β)| < w, where
    w = asin(R/ρ) when the segment reaches the tangent point (μ ≥ √(ρ² − R²)), else
    w = acos((ρ² + μ² − R²) / (2ρμ)) (only the spot's end can touch the disc), and no
    direction at all when that cosine is ≥ 1. Returned as cos w, because the test
    |wrap(d)| < w is cos d > cos w and needs no angle wrapping: cos(asin(R/ρ)) =
    √(ρ² − R²)/ρ. An opponent within R of p blocks every axis (−2); one that blocks
    none gets 2.

    Parameters
    ----------
    rho : distances from opponents to points; mu : kick distances, broadcast with rho.

    Returns
    -------
    cosines, of the broadcast shape.
    """
    r2 = radius * radius
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = 1.0 / rho
        rr = rho * rho - r2
        tangent = np.sqrt(np.maximum(rr, 0.0))
        # c_end(μ) = (ρ² − R² + μ²) / (2ρμ) falls to c_tan at μ = tangent and rises
        # after it, so cos w = c_end(min(μ, tangent)) covers both cases at once.
        mp = np.minimum(mu, tangent)
        c = (0.5 * rr * inv) / mp + mp * (0.5 * inv)
    c = np.minimum(c, 2.0)
    c[np.broadcast_to(rho <= radius, c.shape)] = -2.0
    return c


def kick_per_point(
    ctx: ModelContext,
    params: ModelParams,
    kicks: KickArrays,
    b0: FloatArray,
    theta0: float,
    points: FloatArray,
    opp: FloatArray,
) -> tuple[NDArray[np.intp], FloatArray, FloatArray, FloatArray, FloatArray]:
    """Eqs. 19–20 for (P, 2) points: the kick of least dribbling time and its axis.

    On the straight axis b0 → p the robot walks |d_m − μ_r,l| and turns
    wrap(angle(p − b0) − μ_θ,l − θ0); when an opponent blocks that path, the nearest
    free axis through p (±δ, ±2δ, …) is used instead, walking to the spot μ_r,l
    before p on it; no free axis: t_d = ∞.

    Returns
    -------
    kick : (P,) index of l(p) (−1 if no kick has a free axis)
    t_d : (P,) dribbling time (inf if none)
    axis : (P,) kick axis angle (rad); spot : (P, 2) kick spot; rotation : (P,) Δθ.
    """
    n_p = len(points)
    rel = points - b0
    base = np.arctan2(rel[:, 1], rel[:, 0])  # (P,)
    d_m = norm2(rel[:, 0], rel[:, 1])
    # Straight axis for every point and kick (eq. 20).
    walk = np.abs(d_m[:, None] - kicks.mu_r[None, :])  # (P, K)
    rot = wrap(base[:, None] - kicks.mu_theta[None, :] - theta0)
    t_d = walk / ctx.v + np.abs(rot) / ctx.omega
    axis = np.broadcast_to(base[:, None], t_d.shape).copy()

    if len(opp) and params.block_radius_m > 0:
        _avoid_obstacles(ctx, params, kicks, b0, theta0, points, opp, base, d_m, t_d, axis,
                         rot)

    best = np.argmin(t_d, axis=1)  # eq. 19 (ties: first kick in the table)
    rows = np.arange(n_p)
    t_best = t_d[rows, best]
    kick = np.where(np.isfinite(t_best), best, -1).astype(np.intp)
    ax = axis[rows, best]
    mu = kicks.mu_r[best]
    spot = np.stack([points[:, 0] - mu * np.cos(ax), points[:, 1] - mu * np.sin(ax)], axis=1)
    return kick, t_best, ax, spot, rot[rows, best]


def _avoid_obstacles(
    ctx: ModelContext, params: ModelParams, kicks: KickArrays, b0: FloatArray, theta0: float,
    points: FloatArray, opp: FloatArray, base: FloatArray, d_m: FloatArray,
    t_d: FloatArray, axis: FloatArray, rot: FloatArray,
) -> None:
    """Replace blocked straight axes by the nearest free one; updates t_d, axis, rot.

    The loops run over the few opponents and offset chunks, never over points: each
    step is one array operation over all points (kept innermost and below a few
    hundred kB, where numpy's temporaries are cheap).
    """
    qx = opp[:, 0:1] - points[None, :, 0]  # (O, P) opponent relative to p
    qy = opp[:, 1:2] - points[None, :, 1]
    rho = norm2(qx, qy)
    radius = params.block_radius_m
    # The straight kick path runs from p back towards b0 for μ_r,l. In that direction
    # an opponent sits at `along` metres, `h` to the side; the path comes within R of
    # it once it is longer than along − √(R² − h²) (and only if h < R and the near
    # end of that stretch lies ahead of p). So a kick is blocked iff its μ_r exceeds
    # the shortest such length over the opponents: one (O, P) computation, not
    # (K, O, P).
    along = -(qx * np.cos(base) + qy * np.sin(base))
    h2 = rho * rho - along * along
    reach = np.sqrt(np.maximum(radius * radius - h2, 0.0))
    first_contact = np.where((h2 < radius * radius) & (along + reach > 0), along - reach,
                             np.inf).min(axis=0)  # (P,)
    blocked = kicks.mu_r[None, :] > first_contact[:, None]  # (P, K)
    if not np.any(blocked):
        return
    t_straight = np.where(blocked, np.inf, t_d)
    t_d[blocked] = np.inf
    axis[blocked] = np.nan
    # An opponent standing on p blocks every axis: no search for those. And a detour
    # cannot beat a free kick of the same point that is already quicker: on any axis
    # the walk is at least |d_m − μ_r,l| (the spot lies on the circle of radius μ_r,l
    # around p), so those searches could not change l(p_m) or its t_d (eq. 19).
    hopeless = np.any(rho <= radius, axis=0)  # (P,)
    lower = np.abs(d_m[:, None] - kicks.mu_r[None, :]) / ctx.v
    best_free = np.min(t_straight, axis=1)
    pb, kb = np.nonzero(blocked & ~hopeless[:, None] & (lower < best_free[:, None]))
    if len(pb) == 0:
        return
    step = np.radians(params.avoid_step_deg)
    n_steps = int(np.floor(params.avoid_max_deg / params.avoid_step_deg + 1e-9))
    beta = np.arctan2(qy[:, pb], qx[:, pb])  # (O, B) direction from p to each opponent
    cos_hw = _block_cosines(rho[:, pb], kicks.mu_r[kb], radius)  # (O, B)
    k = _first_free_offset(base[pb], cos_hw, beta, step, n_steps)
    ok = k != 0
    pf, kf = pb[ok], kb[ok]
    alpha = base[pf] + k[ok] * step
    mu = kicks.mu_r[kf]
    walk = norm2(points[pf, 0] - mu * np.cos(alpha) - b0[0],
                 points[pf, 1] - mu * np.sin(alpha) - b0[1])
    r = wrap(alpha - kicks.mu_theta[kf] - theta0)
    axis[pf, kf] = alpha
    rot[pf, kf] = r
    t_d[pf, kf] = walk / ctx.v + np.abs(r) / ctx.omega  # eq. 20 on the detour


def _first_free_offset(
    base: FloatArray, cos_hw: FloatArray, beta: FloatArray, step: float, n_steps: int,
) -> NDArray[np.int64]:
    """First free axis offset k (axis = base + kδ) in the order +1, −1, +2, −2, …, ±n.

    Each opponent blocks the axes within its cone: an open interval of offsets
    (c − w, c + w)/δ, c = wrap(β + π − α₀) its centre relative to the straight axis α₀
    and w its half-width, so the blocked offsets of one opponent are a run of integers.
    Walking up from +1 (down from −1) past every run that contains the current offset
    finds the first free one on each side; the nearer wins, + on a tie. Returns 0 where
    no offset within ±n is free. Loops run over opponents only.
    """
    n_o, n_b = cos_hw.shape
    lo = np.empty((n_o, n_b), dtype=np.int64)
    hi = np.empty((n_o, n_b), dtype=np.int64)
    for o in range(n_o):
        c = cos_hw[o]
        w = np.arccos(np.clip(c, -1.0, 1.0))
        # The cone's axis: α with α + π pointing at the opponent.
        centre = wrap(beta[o] + np.pi - base)
        none = c >= 1.0  # this opponent blocks no axis of this pair
        lo[o] = np.where(none, 1, np.floor((centre - w) / step).astype(np.int64) + 1)
        hi[o] = np.where(none, 0, np.ceil((centre + w) / step).astype(np.int64) - 1)
    up = np.ones(n_b, dtype=np.int64)
    down = -np.ones(n_b, dtype=np.int64)
    # Each pass over the runs moves past at least one of them, so n_o passes suffice;
    # usually one or two do, and a pass that moves nothing ends the walk.
    for _ in range(n_o):
        moved = False
        for o in range(n_o):
            hit_up = (up >= lo[o]) & (up <= hi[o])
            hit_down = (down >= lo[o]) & (down <= hi[o])
            if hit_up.any():
                up = np.where(hit_up, hi[o] + 1, up)
                moved = True
            if hit_down.any():
                down = np.where(hit_down, lo[o] - 1, down)
                moved = True
        if not moved:
            break
    up_ok = up <= n_steps
    down_ok = -down <= n_steps
    return np.where(up_ok & (~down_ok | (up <= -down)), up, np.where(down_ok, down, 0))


@lru_cache(maxsize=256)
def _radial_kernel(r_max: float, n_r: int, sigma: float) -> FloatArray:
    r = r_max * np.arange(1, n_r + 1) / n_r
    k = np.exp(-0.5 * ((r[:, None] - r[None, :]) / sigma) ** 2)
    k /= k.sum(axis=1, keepdims=True)  # truncated at the grid's ends, renormalised
    k.setflags(write=False)
    return k


@lru_cache(maxsize=256)
def _angular_kernel(n_theta: int, sigma: float) -> FloatArray:
    h = 2.0 * np.pi * np.arange(n_theta) / n_theta
    d = wrap(h[:, None] - h[None, :])  # wraps around the circle
    k = np.exp(-0.5 * (d / sigma) ** 2)
    k /= k.sum(axis=1, keepdims=True)
    k.setflags(write=False)
    return k


def gaussian_filter(
    ideal: FloatArray, kick: NDArray[np.intp], kicks: KickArrays, r_max: float
) -> FloatArray:
    r"""Eq. 18 by a Gaussian low-pass filter on the polar grid (the default).

    Each point takes the map filtered with the σ_r (along the radius) and σ_θ (along
    the heading, wrapping) of its own kick l(p_m); one filtered map per distinct kick,
    each as two small matrix products :math:`K_r \, \pi \, K_\theta^T`. The radial
    kernel is cut at the grid's ends and renormalised (an interpretation: the paper
    does not say how the filter treats the edges).
    """
    n_r, n_t = ideal.shape
    out = np.array(ideal, copy=True)
    used = np.flatnonzero(np.bincount(kick[kick >= 0], minlength=len(kicks.names)))
    for k in used:  # the distinct kicks chosen (bincount: cheaper than np.unique here)
        kr = _radial_kernel(float(r_max), n_r, float(kicks.sigma_r[k]))
        kt = _angular_kernel(n_t, float(kicks.sigma_theta[k]))
        filt = kr @ ideal @ kt.T
        sel = kick == k
        out[sel] = filt[sel]
    return out


def montecarlo_filter(
    ctx: ModelContext,
    kicks: KickArrays,
    kick: NDArray[np.intp],
    axis: FloatArray,
    spot: FloatArray,
    own: FloatArray,
    opp: FloatArray,
    n_samples: int,
    rng: np.random.Generator,
) -> FloatArray:
    """Eq. 18 by Monte Carlo: mean GSS(rep(·)) over ``n_samples`` kick outcomes per point.

    Each sample draws r ~ N(μ_r, σ_r²), θ ~ N(μ_θ, σ_θ²) relative to the robot's kick
    pose (at ``spot``, heading ``axis − μ_θ``) and rolls the ball from the spot.
    Points without a kick keep NaN (they are infeasible).
    """
    flat_k = kick.ravel()
    ok = flat_k >= 0
    out = np.full(flat_k.shape, np.nan)
    if not np.any(ok):
        return out.reshape(kick.shape)
    k = flat_k[ok]
    sp = spot.reshape(-1, 2)[ok]
    kick_heading = axis.ravel()[ok] - kicks.mu_theta[k]
    n = len(k)
    r = kicks.mu_r[k][:, None] + kicks.sigma_r[k][:, None] * rng.standard_normal((n, n_samples))
    th = kicks.mu_theta[k][:, None] + kicks.sigma_theta[k][:, None] * rng.standard_normal(
        (n, n_samples)
    )
    ang = kick_heading[:, None] + th
    finals = np.stack([sp[:, 0:1] + r * np.cos(ang), sp[:, 1:2] + r * np.sin(ang)], axis=-1)
    starts = np.broadcast_to(sp[:, None, :], finals.shape).reshape(-1, 2)
    vals = _path_values(ctx, starts, finals.reshape(-1, 2), own, opp)
    out[ok] = vals.reshape(n, n_samples).mean(axis=1)
    return out.reshape(kick.shape)


def _path_values(
    ctx: ModelContext, starts: FloatArray, ends: FloatArray, own: FloatArray, opp: FloatArray
) -> FloatArray:
    """π of rolls starts[i] → ends[i] (goal ±1, else GSS at rep(end))."""
    path = ball_path(ctx.geo, starts, ends)
    val = np.where(path.code == GOAL_FOR, 1.0, np.where(path.code == GOAL_AGAINST, -1.0, 0.0))
    play = (path.code != GOAL_FOR) & (path.code != GOAL_AGAINST)
    if np.any(play):
        val[play] = gss(ctx, path.final[play], own, opp).gss
    return val


def decide(
    ctx: ModelContext,
    params: ModelParams,
    kicks: KickArrays,
    ball: FloatArray,
    own: FloatArray,
    opp: FloatArray,
    holder: int,
    held_s: float = 0.0,
    rng: np.random.Generator | None = None,
) -> DecisionMap:
    """Build the decision map for the robot ``own[holder]`` holding the ball and choose.

    Parameters
    ----------
    ctx, params, kicks : model constants, decision-map settings, the holder's kicks.
    ball : (2,) b0; own : (n, 3); opp : (m, 3), own frame (m, rad).
    holder : index into ``own``; held_s : time the ball has been held already (s).
    rng : Generator for the Monte Carlo filter (default: seeded from ``params.mc_seed``).
    """
    b0 = np.asarray(ball, dtype=np.float64).reshape(2)
    own = np.asarray(own, dtype=np.float64).reshape(-1, 3)
    opp = np.asarray(opp, dtype=np.float64).reshape(-1, 3)
    theta0 = float(own[holder, 2])
    remaining = ctx.t_hold - held_s
    r_max = float(kicks.mu_r.max()) + ctx.v * max(remaining, 0.0)
    n_r, n_t = params.grid_radii, params.grid_headings
    radii, headings, pts = polar_grid(b0, r_max, n_r, n_t)
    flat = pts.reshape(-1, 2)

    ideal, code, final, gss_now = _ideal_and_now(ctx, b0, flat, own, opp)
    kick, t_d, axis, spot, rot = kick_per_point(ctx, params, kicks, b0, theta0, flat, opp)
    shape = (n_r, n_t)
    ideal_g, kick_g = ideal.reshape(shape), kick.reshape(shape)
    if params.filter == "gaussian":
        filtered = gaussian_filter(ideal_g, kick_g, kicks, r_max)
    else:
        gen = rng if rng is not None else np.random.default_rng(params.mc_seed)
        filtered = montecarlo_filter(
            ctx, kicks, kick_g, axis.reshape(shape), spot, own, opp, params.mc_samples, gen
        )
    t_d_g = t_d.reshape(shape)
    feasible = t_d_g < remaining
    score = np.where(feasible, filtered - ctx.nu2 * t_d_g, -1.0)  # eq. 21
    # Best first: largest π̂, ties to the shorter dribble (then grid order).
    order = np.lexsort((t_d, -score.ravel()))
    return DecisionMap(
        ball=b0,
        heading=theta0,
        radii=radii,
        headings=headings,
        points=pts,
        code=code.reshape(shape),
        replaced=final.reshape(n_r, n_t, 2),
        ideal=ideal_g,
        filtered=filtered,
        score=score,
        kick=kick_g,
        dribble_time=t_d_g,
        axis=axis.reshape(shape),
        spot=spot.reshape(n_r, n_t, 2),
        rotation=rot.reshape(shape),
        feasible=feasible,
        kick_names=kicks.names,
        best=int(order[0]),
        gss_now=gss_now,
        order=order,
    )
