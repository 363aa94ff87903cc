r"""The simulator's kick model: where a kick would stop the ball if it rolled freely.

A kick ``l`` from a robot with heading θ₀ at ball position b draws its stopping
point in polar coordinates around the ball (paper sec. 3.2; ``spec/kicks.md``),

.. math:: r \\sim \\max(0, \\mathcal N(\\mu_{r,l}, \\sigma_{r,l}^2)), \\qquad
          \\alpha = \\theta_0 + \\mathcal N(\\mu_{\\theta,l}, \\sigma_{\\theta,l}^2),

and the ball is launched towards b + r (cos α, sin α). The match loop rolls it
there (robots and posts may stop it earlier); ``gss kicks fit`` estimates the
same four parameters back from measured stops.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.configs.models import Kick

__all__ = ["kick_stop"]


def kick_stop(rng: np.random.Generator, kick: Kick, bx: float, by: float,
              heading: float) -> tuple[float, float, float, float]:
    """One kick's outcome: (r m, world angle α rad, stop x m, stop y m).

    Draws exactly two normals from ``rng`` (r first, then the angle): the match's
    stream of random numbers depends on this order.
    """
    r = max(0.0, float(rng.normal(kick.mu_r, kick.sigma_r)))
    ang = heading + float(rng.normal(kick.mu_theta, kick.sigma_theta))
    return r, ang, bx + r * math.cos(ang), by + r * math.sin(ang)
