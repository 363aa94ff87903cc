"""The model's constants for one team in one situation, as plain floats (:class:`ModelContext`).

Its own module so that the scorer (:mod:`gsscli.model.scoring`, which builds it from
the configs with ``make_context``) and its compiled inner pass
(:mod:`gsscli.model.native.scorer_kernel`, through its constants)
both read the one definition.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from gsscli.model.geometry import FloatArray, Geometry

__all__ = ["ModelContext"]


@dataclass(frozen=True)
class ModelContext:
    """Everything the scorer needs, as plain floats (SI units, radians).

    Built once per situation/team from the validated configs by :func:`make_context`.
    """

    geo: Geometry
    v: float  # v_R, m/s
    omega: float  # ω_R, rad/s
    nu1: float  # Hz, eq. 13
    nu2: float  # Hz, eq. 21
    tau: float  # s, eq. 16
    t_hold: float  # s, eqs. 12 and 21
    mu_max: float  # own team's longest mean kick, m
    sigma_theta: float  # own team's mean angular spread σ̄_θ, rad
    mu_max_opp: float
    sigma_theta_opp: float
    v_dribble: float  # the holder's speed with the ball, m/s (eq. 20; = v_R in the paper)

    @cached_property
    def kernel_constants(self) -> FloatArray:
        """The scorer kernel's constants vector (``native.layout.C_*``): built once, read-only.

        :func:`gsscli.model.scoring.gss` and ``gss_values`` pass it on every call.
        """
        c = np.array([self.v, self.omega, self.nu1, self.t_hold, self.geo.half_length,
                      self.geo.half_goal, self.mu_max, self.mu_max_opp, self.sigma_theta,
                      self.sigma_theta_opp, self.tau * self.mu_max, self.tau * self.mu_max_opp])
        c.setflags(write=False)
        return c
