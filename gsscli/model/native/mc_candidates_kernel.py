r"""Step 1 of the `mc-priority` baseline, compiled: each candidate's heading and turn.

For kick l of the table and heading k of a candidate row (:meth:`gsscli.strategies.
mc_priority.MCPriorityStrategy.candidates`): the fixed headings :math:`2\pi k / n_{dir}`,
then the aimed ones, :math:`\operatorname{atan2}(p_y - b_y, p_x - b_x) - \mu_{\theta,l}`
for each aim point p; the rotation :math:`\Delta\theta = wrap(h - \theta_0)` and the
turning time :math:`|\Delta\theta| / \omega_R`. The numpy code it replaced did the same
operations in the same order (the C library's atan2, :func:`gsscli.model.geometry.wrap`'s
formula), so the same bits; one call instead of some twenty numpy calls of 1-2 µs each.

Compiled by :mod:`gsscli.model.native`; only that package and the tests import this
module.
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.scalar import _wrap

EXPORTS = {
    # fixed, mu_theta, pts, b0, theta0, omega, headings, rot, turn
    "mc_headings": ("void(f8[:], f8[:], f8[:, :], f8[:], f8, f8, f8[:, :], f8[:, :], "
                    "f8[:, :])"),
}


def mc_headings(fixed: FloatArray, mu_theta: FloatArray, pts: FloatArray, b0: FloatArray,
                theta0: float, omega: float, headings: FloatArray, rot: FloatArray,
                turn: FloatArray) -> None:
    """Write the (K, n_dir + T) candidates' headings, rotations and turning times.

    ``fixed`` (n_dir,) the fixed headings, ``mu_theta`` (K,) the kicks' mean angles,
    ``pts`` (T, 2) the aim points (none: fixed headings only), ``b0`` the ball,
    ``theta0`` the kicker's heading, ``omega`` its turning speed.
    """
    n_dir, n_kicks, n_pts = fixed.shape[0], mu_theta.shape[0], pts.shape[0]
    toward = np.empty(n_pts)  # the directions to the aim points, once
    for t in range(n_pts):
        toward[t] = math.atan2(pts[t, 1] - b0[1], pts[t, 0] - b0[0])
    for k in range(n_kicks):
        for j in range(n_dir + n_pts):
            h = fixed[j] if j < n_dir else toward[j - n_dir] - mu_theta[k]
            headings[k, j] = h
            r = _wrap(h - theta0)
            rot[k, j] = r
            turn[k, j] = abs(r) / omega
