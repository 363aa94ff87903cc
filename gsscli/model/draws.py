"""Standard normal draws: numpy's numbers, compiled when the generator is a PCG64.

:func:`standard_normal` is ``rng.standard_normal(shape)`` — the same numbers in the
same order, and the generator in the same state after — drawn by
:func:`gsscli.model.native.random_kernel.standard_normal_pcg64` when ``rng`` runs on
numpy's default bit generator (:class:`numpy.random.PCG64`, what
``np.random.default_rng`` gives), and by numpy for any other bit generator. About 4 ns
a draw instead of numpy's ~11 ns (``docs/performance.md``, "Tenth round").
"""

from __future__ import annotations

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native import kernels

__all__ = ["standard_normal"]

_LOW64 = (1 << 64) - 1


def standard_normal(rng: np.random.Generator, shape: int | tuple[int, ...]) -> FloatArray:
    """Return ``rng.standard_normal(shape)``, advancing ``rng`` exactly as numpy would."""
    bit_generator = getattr(rng, "bit_generator", None)
    if type(bit_generator) is not np.random.PCG64:  # another bit generator, or a stand-in
        return rng.standard_normal(shape)
    out = np.empty(shape)
    with bit_generator.lock:  # numpy's own: no other thread draws in between
        full = bit_generator.state
        pcg = full["state"]
        s, inc = pcg["state"], pcg["inc"]
        words = np.array([s >> 64, s & _LOW64, inc >> 64, inc & _LOW64], dtype=np.uint64)
        kernels().standard_normal_pcg64(words, out.reshape(-1))
        pcg["state"] = (int(words[0]) << 64) | int(words[1])
        bit_generator.state = full
    return out
