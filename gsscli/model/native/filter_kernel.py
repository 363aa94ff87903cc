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

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.scalar import _jit

EXPORTS = {
    # π contiguous (``::1``): the rows of K_r·π are loaded on vectors only at a known stride
    "gaussian_rows": "void(f8[:, ::1], i8[:, :], i8[:], f8[:, :, :], f8[:, :, :], f8[:, :])",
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
    """K_r (n_r, n_r): exp(−½((r_i − r_j)/σ_r)²) over the grid's radii r_i = r_max·(i + 1)/n_r.

    Cut at the grid's ends and renormalised (each row sums to 1).
    """
    n_r = k.shape[0]
    for i in range(n_r):
        ri = r_max * (i + 1) / n_r
        for j in range(n_r):
            z = (ri - r_max * (j + 1) / n_r) / sigma
            k[i, j] = math.exp(-0.5 * (z * z))
    _normalise_rows(k)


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
def _radial_row(kr_i: FloatArray, ideal: FloatArray, row: FloatArray) -> None:
    """Write row i of K_r · π into ``row``, given row i of K_r (``kr_i``); sums by radius."""
    n_r, n_t = ideal.shape
    for s in range(n_t):
        row[s] = 0.0
    for j in range(n_r):
        w = kr_i[j]
        for s in range(n_t):
            row[s] += w * ideal[j, s]


@_jit
def _four_dots(row: FloatArray, kt: FloatArray, k: int, at: np.ndarray, c: int
               ) -> tuple[float, float, float, float]:
    """Σ_s row[s]·K_θ[k, t, s] for the four headings t = at[c:c + 4], side by side.

    Four independent sums, each in increasing s: the bits of one after the other, in
    about the time of one (a single sum waits on each addition before the next).
    """
    t0, t1, t2, t3 = at[c], at[c + 1], at[c + 2], at[c + 3]
    a0 = a1 = a2 = a3 = 0.0
    for s in range(row.shape[0]):
        w = row[s]
        a0 += w * kt[k, t0, s]
        a1 += w * kt[k, t1, s]
        a2 += w * kt[k, t2, s]
        a3 += w * kt[k, t3, s]
    return a0, a1, a2, a3


@_jit
def _filtered_row(row: FloatArray, kt: FloatArray, k: int, at: np.ndarray, n: int,
                  out_i: FloatArray) -> None:
    """Write Σ_s row[s]·K_θ[k, t, s] into out_i[t] for the n headings t = at[:n].

    Four headings at a time (:func:`_four_dots`), then the rest one by one.
    """
    c = 0
    while c + 4 <= n:
        a0, a1, a2, a3 = _four_dots(row, kt, k, at, c)
        out_i[at[c]] = a0
        out_i[at[c + 1]] = a1
        out_i[at[c + 2]] = a2
        out_i[at[c + 3]] = a3
        c += 4
    for d in range(c, n):
        t = at[d]
        acc = 0.0
        for s in range(row.shape[0]):
            acc += row[s] * kt[k, t, s]
        out_i[t] = acc


@_jit
def _taken(kick: np.ndarray, n_k: int) -> np.ndarray:
    """Return whether some point takes kick k, for 0 ≤ k < n_k (a kick −1: none)."""
    taken = np.zeros(n_k, dtype=np.bool_)
    for i in range(kick.shape[0]):
        for t in range(kick.shape[1]):
            k = kick[i, t]
            if 0 <= k < n_k:
                taken[k] = True
    return taken


@_jit
def _headings_of(kick: np.ndarray, i: int, k: int, at: np.ndarray) -> int:
    """Write into ``at`` the headings t of radius i whose point takes kick k; return how many."""
    n = 0
    for t in range(kick.shape[1]):
        if kick[i, t] == k:
            at[n] = t
            n += 1
    return n


def gaussian_rows(ideal: FloatArray, kick: np.ndarray, radial: np.ndarray, kr: FloatArray,
                  kt: FloatArray, out: FloatArray) -> None:
    """Eq. 18 by the Gaussian filter into ``out`` (n_r, n_θ), which holds π on entry.

    ``kick`` (n_r, n_θ) is each point's kick l(p_m) (−1: none, π kept); ``kt``
    (K, n_θ, n_θ, from :func:`angular_rows`) the angular kernel of every kick of the
    table; ``kr`` (G, n_r, n_r, from :func:`radial_rows`, for the grid's outer radius)
    the distinct radial kernels and ``radial`` (K,) the one of each kick: kicks of
    equal σ_r share a K_r, and a row i of K_r·π is computed once for all of them (the
    same bits: the same kernel, the same sums). Kicks that no point takes are skipped.
    ``ideal`` (π) is C-contiguous, so that the rows of K_r·π run on vectors.
    """
    n_r, n_t = ideal.shape
    n_k = kt.shape[0]
    taken = _taken(kick, n_k)
    row = np.empty(n_t)  # row i of A = K_r·π
    at = np.empty(n_t, dtype=np.int64)  # the headings of row i whose point takes kick k
    for g in range(kr.shape[0]):
        for i in range(n_r):
            computed = False  # row i of this K_r·π, for the first kick that needs it
            for k in range(n_k):
                n = _headings_of(kick, i, k, at) if radial[k] == g and taken[k] else 0
                if n == 0:
                    continue  # kick k is not this kernel's, or no point of radius i takes it
                if not computed:
                    _radial_row(kr[g, i], ideal, row)
                    computed = True
                _filtered_row(row, kt, k, at, n, out[i])
