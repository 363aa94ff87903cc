r"""The filtered score (eq. 18): the expected ideal score where the ball really stops.

.. math:: \tilde\pi_m = E\left[GSS(rep(b))\right], \quad b \sim \text{kick } l(p_m)

Two estimators: a separable Gaussian low-pass filter over the polar grid (the
paper's, the default) and Monte Carlo sampling of the kick's PDF (seeded).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from gsscli.model import libm
from gsscli.model.draws import standard_normal
from gsscli.model.dribble import KickArrays, KickChoice
from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels
from gsscli.model.rules import GOAL_AGAINST, GOAL_FOR, ball_path
from gsscli.model.scoring import ModelContext, gss


@lru_cache(maxsize=256)
def _angular_kernel(n_theta: int, sigma: float) -> FloatArray:
    """K_θ of the grid's n_θ headings for σ_θ (read-only; once per pair)."""
    k = np.empty((n_theta, n_theta))
    kernels().angular_rows(sigma, k)
    k.setflags(write=False)
    return k


def gaussian_filter(
    ideal: FloatArray, kick: NDArray[np.intp], kicks: KickArrays, r_max: float
) -> FloatArray:
    r"""Eq. 18 by a Gaussian low-pass filter on the polar grid (the default).

    Each point takes the map filtered with the σ_r (along the radius) and σ_θ (along
    the heading, wrapping) of its own kick l(p_m), :math:`K_r \, \pi \, K_\theta^T`,
    computed only where that kick is the point's, in one fixed summation order
    (:func:`gsscli.model.native.filter_kernel.gaussian_rows`: the same bits on every
    machine). The radial kernel is cut at the grid's ends and renormalised (an
    interpretation: the paper does not say how the filter treats the edges).
    """
    n_r, n_t = ideal.shape
    src = np.ascontiguousarray(ideal, dtype=np.float64)
    out = src.copy()  # π where no kick applies
    sigma_r, sigma_theta = kicks.sigma_keys
    radial, kr = _radial_kernels(n_r, float(r_max), sigma_r)
    kt = _angular_kernels(n_t, sigma_theta)
    kernels().gaussian_rows(src, np.ascontiguousarray(kick, dtype=np.int64), radial, kr, kt,
                            out)
    return out


@lru_cache(maxsize=16)  # ≤ 16 × G × n_r² × 8 B (14 KB for 3 distinct σ_r and 24 radii)
def _radial_kernels(n_r: int, r_max: float, sigmas: tuple[float, ...]
                    ) -> tuple[NDArray[np.int64], FloatArray]:
    """Return each kick's radial kernel (K,) and the distinct K_r for outer radius ``r_max``.

    One K_r per distinct σ_r in ``sigmas`` (first appearance first), stacked (G, n_r,
    n_r), and for each kick the index of its own: kicks of equal σ_r have the same
    kernel, so the filter computes their rows of K_r·π once. Read-only, and kept: the
    grid's outer radius is max μ_r + v_D·(T_hold − t_held), the same float for every
    decision taken as the ball is reached (every decision of the shipped match, 397 of
    397; docs/performance.md, "Eighth round").
    """
    distinct = list(dict.fromkeys(sigmas))
    radial = np.array([distinct.index(s) for s in sigmas], dtype=np.int64)
    kr = np.empty((len(distinct), n_r, n_r))
    for g, sigma in enumerate(distinct):
        kernels().radial_rows(r_max, sigma, kr[g])
    radial.setflags(write=False)
    kr.setflags(write=False)
    return radial, kr


@lru_cache(maxsize=32)  # ≤ 32 × K × n_θ² × 8 B (4 MB for 7 kicks and 48 headings)
def _angular_kernels(n_theta: int, sigmas: tuple[float, ...]) -> FloatArray:
    """Return the K_θ of each σ_θ in ``sigmas``, stacked (read-only; once per kick table)."""
    kt = np.stack([_angular_kernel(n_theta, s) for s in sigmas])
    kt.setflags(write=False)
    return kt


def montecarlo_filter(
    ctx: ModelContext,
    kicks: KickArrays,
    choice: KickChoice,
    own: FloatArray,
    opp: FloatArray,
    n_samples: int,
    rng: np.random.Generator,
) -> FloatArray:
    """Eq. 18 by Monte Carlo: mean GSS(rep(·)) over ``n_samples`` kick outcomes per point.

    ``choice`` is each point's kick, axis and spot (eqs. 19–20, (P,) arrays). Each
    sample draws r ~ N(μ_r, σ_r²), θ ~ N(μ_θ, σ_θ²) relative to the robot's kick pose
    (at the spot, heading ``axis − μ_θ``) and rolls the ball from the spot. Returns
    (P,) values; points without a kick keep NaN (they are infeasible).
    """
    flat_k = choice.kick
    ok = flat_k >= 0
    out = np.full(flat_k.shape, np.nan)
    if not np.any(ok):
        return out
    k = flat_k[ok]
    sp = choice.spot[ok]
    kick_heading = choice.axis[ok] - kicks.mu_theta[k]
    n = len(k)
    r = kicks.mu_r[k][:, None] + kicks.sigma_r[k][:, None] * standard_normal(rng, (n, n_samples))
    th = kicks.mu_theta[k][:, None] + kicks.sigma_theta[k][:, None] * standard_normal(
        rng, (n, n_samples))
    ang = kick_heading[:, None] + th
    finals = np.stack([sp[:, 0:1] + r * libm.cos(ang), sp[:, 1:2] + r * libm.sin(ang)], axis=-1)
    starts = np.broadcast_to(sp[:, None, :], finals.shape).reshape(-1, 2)
    vals = _path_values(ctx, starts, finals.reshape(-1, 2), own, opp)
    out[ok] = vals.reshape(n, n_samples).mean(axis=1)
    return out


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
