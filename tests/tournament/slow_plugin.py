"""The source of a plug-in strategy, ``Slow``, for the tests that stop a run part-way.

Greedy, sleeping 0.15 s when a match builds it: the results are greedy's, and every
match lasts at least 0.15 s on any host. A 2 × 60 s match alone is ~40 ms on this code,
so a run of short matches could be over before a signal sent after its first or second
result lands (docs/testing.md).
"""

SLOW = '''
import time
from gsscli.strategies.greedy import GreedyStrategy

class Slow(GreedyStrategy):
    """Greedy, with each match taking at least 0.15 s of wall time (same results)."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        time.sleep(0.15)
'''
