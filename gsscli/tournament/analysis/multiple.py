"""Multiple comparisons: Holm's step-down adjustment of a family of p-values.

A round robin of :math:`k` teams tests :math:`k(k-1)/2` pairings at once; at 5 %
each, the chance that at least one "significant" result is noise grows with the
number of pairings. Holm's adjusted p-values control that family-wise error rate
at any level without assumptions on how the tests depend on each other.

References
----------
.. [8] S. Holm, "A simple sequentially rejective multiple test procedure",
   Scandinavian Journal of Statistics 6 (1979) 65–70.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["holm"]


def holm(p_values: Sequence[float | None]) -> list[float | None]:
    r"""Holm-adjusted p-values, in the order given.

    ``None`` (or NaN) entries stay ``None`` and do not count in the family.

    With the :math:`m` p-values sorted, :math:`p_{(1)} \le \dots \le p_{(m)}`,

    .. math::

        \tilde p_{(i)} = \max_{j \le i} \min\bigl(1,\ (m - j + 1)\, p_{(j)}\bigr),

    so rejecting every :math:`\tilde p \le \alpha` keeps the family-wise error rate at
    most :math:`\alpha`. Ties keep their input order (the result does not depend on it).
    """
    idx = [i for i, p in enumerate(p_values) if p is not None and not math.isnan(p)]
    out: list[float | None] = [None] * len(p_values)
    if not idx:
        return out
    p = np.array([float(p_values[i]) for i in idx])  # type: ignore[arg-type]
    if ((p < 0) | (p > 1)).any():
        raise ValueError(f"p-values must lie in [0, 1], got {p.tolist()}")
    m = p.size
    order = np.argsort(p, kind="stable")
    scaled = np.minimum(1.0, (m - np.arange(m)) * p[order])
    adjusted = np.maximum.accumulate(scaled)
    for rank, k in enumerate(order):
        out[idx[int(k)]] = float(adjusted[rank])
    return out
