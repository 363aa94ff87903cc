r"""The Gaussian filter of eq. 18 on the polar grid: a compiled kernel, one summation order.

For each point the map filtered with its own kick's kernels,
:math:`\tilde\pi = K_r \, \pi \, K_\theta^T`, evaluated only where that kick is
the point's: first :math:`A = K_r \pi` for each kick in use, then one dot product
of a row of :math:`A` with a row of :math:`K_\theta` for each point. Every sum runs
in increasing index order, so the result is the same on every machine (a BLAS matrix
product's order depends on the CPU it runs on).

Compiled by :mod:`gsscli.model.native`; only that package imports this module.
"""

from __future__ import annotations

import numba
import numpy as np

from gsscli.model.geometry import FloatArray

_jit = numba.njit(cache=False, error_model="numpy")

EXPORTS = {
    "gaussian_rows": "void(f8[:, :], i8[:, :], f8[:, :, :], f8[:, :, :], i8[:], f8[:, :])",
}


@_jit
def _radial_pass(kr: FloatArray, ideal: FloatArray, out: FloatArray) -> None:
    """``out`` = K_r · π, each sum over the radii in increasing order."""
    n_r, n_t = ideal.shape
    for i in range(n_r):
        for s in range(n_t):
            out[i, s] = 0.0
        for j in range(n_r):
            w = kr[i, j]
            for s in range(n_t):
                out[i, s] += w * ideal[j, s]


def gaussian_rows(ideal: FloatArray, kick: np.ndarray, kr: FloatArray, kt: FloatArray,
                  used: np.ndarray, out: FloatArray) -> None:
    """Eq. 18 by the Gaussian filter into ``out`` (n_r, n_θ), which holds π on entry.

    ``kick`` (n_r, n_θ) is each point's kick l(p_m) (−1: none, π kept); ``kr``
    (U, n_r, n_r) and ``kt`` (U, n_θ, n_θ) the radial and angular kernels (rows
    normalised) of the U kicks ``used`` that occur in ``kick``, in that order.
    """
    n_r, n_t = ideal.shape
    a = np.empty((n_r, n_t))
    for u in range(used.shape[0]):
        k = used[u]
        _radial_pass(kr[u], ideal, a)
        for i in range(n_r):
            for t in range(n_t):
                if kick[i, t] == k:
                    acc = 0.0
                    for s in range(n_t):
                        acc += a[i, s] * kt[u, t, s]
                    out[i, t] = acc
