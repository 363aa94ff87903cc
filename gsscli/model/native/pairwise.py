"""numpy's pairwise summation, compiled: a mean with the bits ``np.mean`` gives.

``np.add.reduce`` over a contiguous float64 row sums it pairwise
(``DOUBLE_pairwise_sum``, numpy/_core/src/umath/loops_utils.h.src): a kernel that
averages what numpy averaged (mc-priority's mean value of a candidate's samples) must
sum in the same order to give the same bits. Tested against ``np.add.reduce`` for
every length up to 600 (tests/strategies/test_mc_priority_kernel.py).
"""

from __future__ import annotations

import numpy as np

from gsscli.model.geometry import FloatArray
from gsscli.model.native.scalar import _jit

__all__ = ["PW_BLOCKSIZE", "_block_sum", "_pairwise"]


PW_BLOCKSIZE = 128  # numpy's PW_BLOCKSIZE (numpy/_core/src/umath/loops_utils.h.src)


@_jit
def _block_sum(a: FloatArray, start: int, n: int) -> float:
    """Numpy's pairwise sum of ``a[start:start + n]`` for n ≤ 128 (a leaf of :func:`_pairwise`).

    Fewer than 8: one by one from 0. Else eight partial sums over strides of 8, added
    as ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7)), then the n % 8 left one by one.
    """
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - n % 8:
        b = start + i
        r0 += a[b]
        r1 += a[b + 1]
        r2 += a[b + 2]
        r3 += a[b + 3]
        r4 += a[b + 4]
        r5 += a[b + 5]
        r6 += a[b + 6]
        r7 += a[b + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@_jit
def _pairwise(a: FloatArray, start: int, n: int) -> float:
    """Sum ``a[start:start + n]`` as numpy's ``DOUBLE_pairwise_sum`` does, bit for bit.

    Up to 128 elements: :func:`_block_sum`. More: split at n // 2 rounded down to a
    multiple of 8, the halves summed so (recursively) and added, left + right. The
    recursion (which ``numba.pycc`` cannot compile) runs on an explicit stack of
    pending ranges and of ``COMBINE`` marks (n = −1: add the two sums on top).
    """
    if n <= PW_BLOCKSIZE:
        return _block_sum(a, start, n)
    todo = np.empty((2, 192), dtype=np.int64)  # (start, n) of pending work; depth ≤ 63
    sums = np.empty(96)
    top, depth = 1, 0
    todo[0, 0], todo[1, 0] = start, n
    while top > 0:
        top -= 1
        s0, m = todo[0, top], todo[1, top]
        if m < 0:  # COMBINE: left + right
            depth -= 1
            sums[depth - 1] = sums[depth - 1] + sums[depth]
        elif m <= PW_BLOCKSIZE:
            sums[depth] = _block_sum(a, s0, m)
            depth += 1
        else:
            m2 = m // 2
            m2 -= m2 % 8
            todo[0, top], todo[1, top] = 0, -1  # after both halves
            todo[0, top + 1], todo[1, top + 1] = s0 + m2, m - m2  # the right half second
            todo[0, top + 2], todo[1, top + 2] = s0, m2  # the left half first
            top += 3
    return sums[0]
