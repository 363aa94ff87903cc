"""Angles, poses and field tests, as numpy array functions.

Frames: origin at the centre spot, +x towards the goal the viewing team attacks,
+y to its left (``spec/gss.md``, "Frame and units"). Angles in radians.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * np.pi


def wrap(a: ArrayLike) -> FloatArray:
    """Map angles into (−π, π].

    ``π`` stays ``π`` and ``−π`` becomes ``π``, so ``|wrap(a)|`` is symmetric.
    """
    a = np.array(a, dtype=np.float64)
    w: FloatArray = wrap_into(a, np.empty_like(a))
    return w if w.ndim else w[()]  # a scalar in, a numpy scalar out (as a ufunc does)


def wrap_into(a: FloatArray, tmp: FloatArray) -> FloatArray:
    """:func:`wrap` of the float64 array ``a`` in place (``tmp``: scratch of its shape).

    The one formula of :func:`wrap`, as ``out=`` steps for the hot paths:
    a + 2π·floor((π − a) / 2π) — floor is several times faster than np.mod on floats,
    and this form keeps π at π.
    """
    np.subtract(np.pi, a, out=tmp)
    np.multiply(tmp, 1.0 / TWO_PI, out=tmp)
    np.floor(tmp, out=tmp)
    np.multiply(tmp, TWO_PI, out=tmp)
    np.add(a, tmp, out=a)
    return a


def wrap_scalar(a: float) -> float:
    """Scalar :func:`wrap`."""
    return float(np.pi - (np.pi - a) % TWO_PI)


def norm2(x: FloatArray, y: FloatArray) -> FloatArray:
    """Return √(x² + y²).

    np.hypot guards against overflow and is several times slower, which the hot paths
    cannot afford for field-sized numbers.
    """
    r: FloatArray = np.sqrt(x * x + y * y)
    return r


def rotate_pi(poses: FloatArray) -> FloatArray:
    """Turn poses (…, 2 or 3) by 180° about the centre spot: (x, y, θ) → (−x, −y, θ+π)."""
    out = np.array(poses, dtype=np.float64, copy=True)
    out[..., 0] = -out[..., 0]
    out[..., 1] = -out[..., 1]
    if out.shape[-1] >= 3:
        out[..., 2] = wrap(out[..., 2] + np.pi)
    return out


def point_segment_distance(
    p: FloatArray, a: FloatArray, b: FloatArray
) -> FloatArray:
    """Distance from points ``p`` to segments ``a``–``b``; all (…, 2), broadcast."""
    ab = b - a
    ap = p - a
    den = np.einsum("...i,...i->...", ab, ab)
    t = np.einsum("...i,...i->...", ap, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[..., None] * ab
    diff = p - closest
    d: FloatArray = norm2(diff[..., 0], diff[..., 1])
    return d


@dataclass(frozen=True)
class Geometry:
    """Field dimensions as plain floats for the hot paths (m)."""

    half_length: float
    half_width: float
    half_goal: float
    throw_in_y: float  # |y| of the throw-in lines
    throw_in_x: float  # |x| of the throw-in lines' ends (1 m from the goal lines)
    out_shift: float  # side-line replacement shift against the last toucher
    border_side: float
    border_end: float
    goal_depth: float

    @cached_property
    def kernel_vector(self) -> FloatArray:
        """The rules kernels' field vector (``native.layout.G_*``): built once, read-only.

        :func:`gsscli.model.rules.field_vector` returns it; a decision needs it for
        every call of a rules kernel, and building it took longer than the lookup.
        """
        g = np.array([self.half_length, self.half_width, self.half_goal, self.throw_in_x,
                      self.throw_in_y, self.out_shift])  # G_HALF_LENGTH … G_OUT_SHIFT
        g.setflags(write=False)
        return g

    def in_field(self, xy: FloatArray) -> NDArray[np.bool_]:
        """Inside the lines (inclusive)."""
        return (np.abs(xy[..., 0]) <= self.half_length) & (
            np.abs(xy[..., 1]) <= self.half_width
        )
