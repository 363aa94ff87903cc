"""Which modules of :mod:`gsscli.model.native` hold kernels (each with an ``EXPORTS`` table).

Its own module so that the loader (the package) and the builder
(:mod:`gsscli.model.native.build`) read one list without importing each other.
"""

from __future__ import annotations

__all__ = ["KERNEL_MODULES"]

KERNEL_MODULES = (
    "scorer_kernel", "filter_kernel", "rules_kernel", "dribble_kernel", "libm_kernel",
    "mc_priority_kernel", "mc_candidates_kernel", "decision_kernel",
    "random_kernel")
