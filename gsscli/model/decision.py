r"""The decision map (paper sec. 3.4) and the choice of a ball control action (eqs. 17–21).

For the robot holding the ball at :math:`b_0` with heading :math:`\theta_0`:

1. a polar grid of objective points :math:`p_m` around :math:`b_0`;
2. ideal scores :math:`\pi_m = GSS(rep(p_m))` (eq. 17), with goal crossings;
3. for each point the kick of least dribbling time (eqs. 19–20), using the
   obstacle-avoiding axis when the straight one is blocked (:mod:`gsscli.model.dribble`);
4. filtered scores :math:`\tilde\pi_m` — the expected π where the ball really stops
   (eq. 18), by a Gaussian filter on the polar grid or by Monte Carlo
   (:mod:`gsscli.model.filters`);
5. final scores :math:`\hat\pi_m = \tilde\pi_m - \nu_2 t_d` when feasible, −1 otherwise
   (eq. 21); the largest wins, ties to the shorter dribble.

Every step is an array computation over all M points (and kicks) at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numpy.typing import NDArray

from gsscli.model.dribble import KickArrays, KickChoice, kick_per_point
from gsscli.model.filters import gaussian_filter, montecarlo_filter
from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels
from gsscli.model.possession import Possession
from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, OUT, ball_path
from gsscli.model.scoring import ModelContext, gss_values
from gsscli.model.team import TeamContext

__all__ = [
    "BallControlAction",
    "DecisionMap",
    "KickArrays",
    "KickChoice",
    "Possession",
    "decide",
    "gaussian_filter",
    "ideal_scores",
    "kick_per_point",
    "montecarlo_filter",
    "polar_grid",
]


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
    order : (M,) flat indices, best first (computed when first asked for).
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

    @cached_property
    def order(self) -> NDArray[np.intp]:
        """Flat indices, best first: largest π̂, ties to the shorter dribble, then grid order."""
        order: NDArray[np.intp] = np.lexsort((self.dribble_time.ravel(), -self.score.ravel()))
        return order

    def action(self, flat_index: int | None = None) -> BallControlAction:
        """Return the ball control action for a grid point (default: the chosen one)."""
        i = self.best if flat_index is None else int(flat_index)
        n_r, n_t = self.score.shape
        if not 0 <= i < n_r * n_t:
            raise ValueError(f"flat index {i} is outside the grid's {n_r * n_t} points")
        ir, it = divmod(i, n_t)
        # .item(): a Python float (or int) straight from the array, the same value as
        # float() of the element, without the numpy scalar in between
        k = self.kick.item(ir, it)
        code = self.code.item(ir, it)
        return BallControlAction(
            target=(self.points.item(ir, it, 0), self.points.item(ir, it, 1)),
            kick=self.kick_names[k] if k >= 0 else "",
            kick_index=k,
            displacement=(self.spot.item(ir, it, 0) - self.ball.item(0),
                          self.spot.item(ir, it, 1) - self.ball.item(1)),
            rotation=self.rotation.item(ir, it),
            dribble_time=self.dribble_time.item(ir, it),
            score=self.score.item(ir, it),
            filtered=self.filtered.item(ir, it),
            ideal=self.ideal.item(ir, it),
            goal=code == GOAL_FOR,
            own_goal=code == GOAL_AGAINST,
            out_of_field=code == OUT,
            replaced=(self.replaced.item(ir, it, 0), self.replaced.item(ir, it, 1)),
            axis=self.axis.item(ir, it),
            feasible=bool(self.feasible.item(ir, it)),
            flat_index=i,
        )

    def best_of(self, mask: NDArray[np.bool_]) -> BallControlAction | None:
        """Return the best feasible point among ``mask`` (grid-shaped), or None."""
        sel = (mask & self.feasible).ravel()
        if not sel.any():
            return None
        for i in self.order:
            if sel[i]:
                return self.action(int(i))
        return None  # pragma: no cover - sel.any() guarantees a hit

    def alternatives(self, k: int, min_separation_m: float = 0.25) -> list[BallControlAction]:
        """Return the next ``k`` best points after the choice.

        Each is at least ``min_separation_m`` from the ones listed before it, so that
        the list shows different options rather than the chosen point's neighbours.
        """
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
    headings, cos_h, sin_h = _headings(n_theta)
    radii, pts = np.empty(n_r), np.empty((n_r, n_theta, 2))
    # radius i: r_max·(i + 1)/n_r; points ball + radius·(cos, sin)(heading)
    kernels().grid_rows(np.asarray(ball, dtype=np.float64).reshape(2), float(r_max), cos_h,
                        sin_h, radii, pts)
    return radii, headings.copy(), pts


@lru_cache(maxsize=64)
def _headings(n_theta: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the grid's headings (n_θ,) with their cosines and sines, once per n_θ."""
    headings = 2.0 * np.pi * np.arange(n_theta) / n_theta
    # The C library's cosine and sine (as the compiled kernels use): numpy's own SIMD
    # versions on some CPUs differ in the last bit, and the grid must not.
    cos_h = np.array([math.cos(h) for h in headings.tolist()])
    sin_h = np.array([math.sin(h) for h in headings.tolist()])
    out = headings, cos_h, sin_h
    for a in out:
        a.setflags(write=False)
    return out


def ideal_scores(
    ctx: ModelContext, b0: FloatArray, points: FloatArray, own: FloatArray, opp: FloatArray
) -> tuple[FloatArray, NDArray[np.int8], FloatArray]:
    """π = GSS(rep(p)) (eq. 17) with goal crossings worth ±1, for (P, 2) points."""
    val, code, final, _ = _ideal_and_now(ctx, b0, points, own, opp)
    return val, code, final


def _ideal_and_now(
    ctx: ModelContext, b0: FloatArray, points: FloatArray, own: FloatArray, opp: FloatArray
) -> tuple[FloatArray, NDArray[np.int8], FloatArray, float]:
    """Return :func:`ideal_scores` plus GSS at b0 itself, in one scorer call.

    The scorer has a fixed cost, worth sharing; it scores every replaced point, those
    of goal crossings too (each position's score is its own, so the others' are the
    same bits), and eq. 17's ±1 then overwrites those: cheaper than picking out the
    points in play and putting their scores back.
    """
    path = ball_path(ctx.geo, b0, points)
    n = len(points)
    balls = np.empty((n + 1, 2))
    balls[:n] = path.final
    balls[n] = b0
    g = gss_values(ctx, balls, own, opp)
    val = g[:n]
    kernels().goal_rows(path.code, val)  # eq. 17: GOAL_FOR 1, GOAL_AGAINST −1
    return val, path.code, path.final, float(g[n])


def decide(
    team: TeamContext, view: Possession, rng: np.random.Generator | None = None
) -> DecisionMap:
    """Build the decision map for the robot ``view.own[view.holder]`` and choose.

    Parameters
    ----------
    team : the holder's team: model constants (``team.model``), decision-map settings
        (``team.params``) and its kicks (``team.kick_arrays``).
    view : the ball, both teams' poses (own frame, m, rad), the holder and how long it
        has held the ball.
    rng : Generator for the Monte Carlo filter (default: seeded from ``params.mc_seed``).
    """
    ctx, params, kicks = team.model, team.params, team.kick_arrays
    holder = view.holder
    b0 = np.asarray(view.ball, dtype=np.float64).reshape(2)
    own = np.asarray(view.own, dtype=np.float64).reshape(-1, 3)
    opp = np.asarray(view.opponents, dtype=np.float64).reshape(-1, 3)
    theta0 = float(own[holder, 2])
    remaining = ctx.t_hold - view.held_s
    r_max = kicks.longest + ctx.v_dribble * max(remaining, 0.0)
    n_r, n_t = params.grid_radii, params.grid_headings
    radii, headings, pts = polar_grid(b0, r_max, n_r, n_t)
    flat = pts.reshape(-1, 2)

    ideal, code, final, gss_now = _ideal_and_now(ctx, b0, flat, own, opp)  # eq. 17
    choice = kick_per_point(ctx, params, kicks, b0, theta0, flat, opp)  # eqs. 19–20
    t_d = choice.dribble_time
    shape = (n_r, n_t)
    ideal_g, kick_g = ideal.reshape(shape), choice.kick.reshape(shape)
    if params.filter == "gaussian":
        filtered = gaussian_filter(ideal_g, kick_g, kicks, r_max)  # eq. 18
    else:
        gen = rng if rng is not None else np.random.default_rng(params.mc_seed)
        mc = montecarlo_filter(ctx, kicks, choice, own, opp, params.mc_samples, gen)  # eq. 18
        filtered = mc.reshape(shape)
    t_d_g = t_d.reshape(shape)
    score, feasible = np.empty(shape), np.empty(shape, dtype=np.bool_)
    # eq. 21: π̂ = π̃ − ν₂·t_d where t_d < T_hold − t_held, else −1; and the best point
    best = kernels().choice_rows(filtered.reshape(-1), t_d, float(remaining), float(ctx.nu2),
                                 score.reshape(-1), feasible.reshape(-1))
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
        axis=choice.axis.reshape(shape),
        spot=choice.spot.reshape(n_r, n_t, 2),
        rotation=choice.rotation.reshape(shape),
        feasible=feasible,
        kick_names=kicks.names,
        # −1: a π̂ is NaN (never, the model's terms being finite); the sort then decides
        best=best if best >= 0 else int(np.lexsort((t_d, -score.ravel()))[0]),
        gss_now=gss_now,
    )
