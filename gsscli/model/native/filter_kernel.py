r"""The Gaussian filter of eq. 18 on the polar grid: a compiled kernel, one summation order.

For each point the map filtered with its own kick's kernels,
:math:`\tilde\pi = K_r \, \pi \, K_\theta^T`, evaluated only where that kick is
the point's: first the rows of :math:`A = K_r \pi` that a kick's points need, then
one dot product of a row of :math:`A` with a row of :math:`K_\theta` for each point.
Every sum runs in increasing index order, so the result is the same on every
machine (a BLAS matrix product's order depends on the CPU it runs on).

Compiled by :mod:`gsscli.model.native`; only that package imports this module.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gsscli.model.geometry import FloatArray

_jit = numba.njit(cache=False, error_model="numpy")

EXPORTS = {
    "gaussian_rows": "void(f8[:, :], i8[:, :], f8, f8[:], f8[:, :, :], i8[:], f8[:, :])",
    "angular_rows": "void(f8, f8[:, :])",
    "radial_rows": "void(f8, f8, f8[:, :])",
}

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_INV_TWO_PI = 1.0 / _TWO_PI


@_jit
def _normalise_rows(k: FloatArray) -> None:
    """Divide each row by its sum (summed in increasing index order)."""
    for i in range(k.shape[0]):
        total = 0.0
        for j in range(k.shape[1]):
            total += k[i, j]
        for j in range(k.shape[1]):
            k[i, j] /= total


@_jit
def _radial_kernel(r_max: float, sigma: float, k: FloatArray) -> None:
    """K_r (n_r, n_r): exp(−½((r_i − r_j)/σ_r)²) over the grid's radii r_i = r_max·i/n_r.

    Cut at the grid's ends and renormalised (each row sums to 1).
    """
    n_r = k.shape[0]
    for i in range(n_r):
        ri = r_max * (i + 1) / n_r
        for j in range(n_r):
            z = (ri - r_max * (j + 1) / n_r) / sigma
            k[i, j] = math.exp(-0.5 * (z * z))
    _normalise_rows(k)


@_jit
def _has_kick(kick: np.ndarray, i: int, k: int) -> bool:
    """Whether some point of radius index i takes kick k."""
    for t in range(kick.shape[1]):
        if kick[i, t] == k:
            return True
    return False


def radial_rows(r_max: float, sigma: float, k: FloatArray) -> None:
    """K_r (n_r, n_r) of a grid of outer radius ``r_max`` for σ_r (as the filter uses it)."""
    _radial_kernel(r_max, sigma, k)


def angular_rows(sigma: float, k: FloatArray) -> None:
    """K_θ (n_θ, n_θ): exp(−½(wrap(h_t − h_s)/σ_θ)²) over the headings h_t = 2π·t/n_θ.

    Wraps around the circle; each row sums to 1.
    """
    n_t = k.shape[0]
    for t in range(n_t):
        for s in range(n_t):
            d = 2.0 * _PI * t / n_t - 2.0 * _PI * s / n_t
            d = d + math.floor((_PI - d) * _INV_TWO_PI) * _TWO_PI
            z = d / sigma
            k[t, s] = math.exp(-0.5 * (z * z))
    _normalise_rows(k)


@_jit
def _radial_row(kr: FloatArray, ideal: FloatArray, i: int, out: FloatArray) -> None:
    """Row i of K_r · π into ``out[i]``, each sum over the radii in increasing order."""
    n_r, n_t = ideal.shape
    for s in range(n_t):
        out[i, s] = 0.0
    for j in range(n_r):
        w = kr[i, j]
        for s in range(n_t):
            out[i, s] += w * ideal[j, s]


def gaussian_rows(ideal: FloatArray, kick: np.ndarray, r_max: float, sigma_r: FloatArray,
                  kt: FloatArray, used: np.ndarray, out: FloatArray) -> None:
    """Eq. 18 by the Gaussian filter into ``out`` (n_r, n_θ), which holds π on entry.

    ``kick`` (n_r, n_θ) is each point's kick l(p_m) (−1: none, π kept); ``r_max`` the
    grid's outer radius; ``sigma_r`` (U,) and ``kt`` (U, n_θ, n_θ, from
    :func:`angular_rows`) the σ_r and angular kernels of the U kicks ``used`` that
    occur in ``kick``, in that order.
    """
    n_r, n_t = ideal.shape
    a = np.empty((n_r, n_t))
    kr = np.empty((n_r, n_r))
    for u in range(used.shape[0]):
        k = used[u]
        _radial_kernel(r_max, sigma_r[u], kr)
        for i in range(n_r):
            if not _has_kick(kick, i, k):
                continue  # no point of this radius takes kick k: row i of K_r·π unused
            _radial_row(kr, ideal, i, a)
            for t in range(n_t):
                if kick[i, t] == k:
                    acc = 0.0
                    for s in range(n_t):
                        acc += a[i, s] * kt[u, t, s]
                    out[i, t] = acc
