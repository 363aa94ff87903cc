r"""Which kick for each objective point, and how to line it up (eqs. 19–20).

For an objective point :math:`p_m` and a kick :math:`l`, the robot holding the ball
walks with it along an axis through :math:`p_m` until it stands :math:`\mu_{r,l}`
before it, and turns so that its heading plus :math:`\mu_{\theta,l}` points along
the axis:

.. math:: t_d(l, m) = \frac{|\Delta x_{m,l}|}{v_D} + \frac{|\Delta\theta_{m,l}|}{\omega_R}
          \qquad l(p_m) = \arg\min_l t_d(l, m)

with v_D the robot's dribbling speed (``dribble_speed_m_s``; by default v_R, the
paper's equation; docs/model.md).

The axis is the straight one b0 → p_m unless an opponent blocks the kick path;
then the nearest free axis (±δ, ±2δ, … up to ±90°) is used. The computation is one
compiled loop over the points (:mod:`gsscli.model.native.dribble_kernel`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from gsscli.configs.models import KickTable, ModelParams
from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels
from gsscli.model.scoring import ModelContext


@dataclass(frozen=True)
class KickArrays:
    """A kick table as arrays (K,): names, μ_r (m), μ_θ, σ_r (m), σ_θ (rad)."""

    names: tuple[str, ...]
    mu_r: FloatArray
    mu_theta: FloatArray
    sigma_r: FloatArray
    sigma_theta: FloatArray

    # Figures of the table a decision needs each time, built once (the arrays are the
    # table's and are not changed in place).
    @cached_property
    def longest(self) -> float:
        """The longest mean kick, max μ_r (m): the grid reaches v_D·(T_hold − t_held) beyond it."""
        return float(self.mu_r.max())

    @cached_property
    def sigma_keys(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """σ_r and σ_θ as tuples: the keys of the Gaussian filter's kernel caches."""
        return tuple(self.sigma_r.tolist()), tuple(self.sigma_theta.tolist())

    @classmethod
    def from_table(cls, table: KickTable) -> KickArrays:
        """Build the arrays of ``table`` (angles in rad)."""
        return cls(
            names=tuple(k.name for k in table.kicks),
            mu_r=np.array([k.mu_r for k in table.kicks]),
            mu_theta=np.array([k.mu_theta for k in table.kicks]),
            sigma_r=np.array([k.sigma_r for k in table.kicks]),
            sigma_theta=np.array([k.sigma_theta for k in table.kicks]),
        )


@dataclass(frozen=True)
class KickChoice:
    """Eqs. 19–20 for (P,) objective points: the kick l(p) of each and how to line it up.

    Attributes
    ----------
    kick : (P,) index of l(p) into the kick table (−1 if no kick has a free axis).
    dribble_time : (P,) t_d(l(p), p) in s (inf if none).
    axis : (P,) kick axis angle (rad).
    spot : (P, 2) where the robot kicks from (μ_r,l before p on the axis).
    rotation : (P,) Δθ, the turn the kick needs (rad).
    """

    kick: NDArray[np.intp]
    dribble_time: FloatArray
    axis: FloatArray
    spot: FloatArray
    rotation: FloatArray


def kick_per_point(
    ctx: ModelContext,
    params: ModelParams,
    kicks: KickArrays,
    b0: FloatArray,
    theta0: float,
    points: FloatArray,
    opp: FloatArray,
) -> KickChoice:
    """Eqs. 19–20 for (P, 2) points: the kick of least dribbling time and its axis.

    On the straight axis b0 → p the robot walks |d_m − μ_r,l| and turns
    wrap(angle(p − b0) − μ_θ,l − θ0); when an opponent blocks that path, the nearest
    free axis through p (±δ, ±2δ, …) is used instead, walking to the spot μ_r,l
    before p on it; no free axis: t_d = ∞. One compiled loop over the points
    (:func:`gsscli.model.native.dribble_kernel.kick_choice`).

    Returns
    -------
    KickChoice
        Per point: l(p), t_d, the axis, the kick spot and Δθ.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    opp = np.asarray(opp, dtype=np.float64).reshape(-1, 3)
    n = len(points)
    kick = np.empty(n, dtype=np.int64)
    t_d, axis, rotation = np.empty(n), np.empty(n), np.empty(n)
    spot = np.empty((n, 2))
    consts = np.array([ctx.v_dribble, ctx.omega, params.block_radius_m,
                       params.avoid_step_deg, params.avoid_max_deg], dtype=np.float64)
    kernels().kick_choice(points, np.asarray(b0, dtype=np.float64).reshape(2), float(theta0),
                          opp, kicks.mu_r, kicks.mu_theta, consts, kick, t_d, axis, spot,
                          rotation)
    return KickChoice(kick=kick, dribble_time=t_d, axis=axis, spot=spot, rotation=rotation)
