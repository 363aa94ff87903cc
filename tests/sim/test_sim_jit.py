"""The compiled simulator against Python: its hypot is CPython's, bit for bit, and a
compiled step gives exactly the numbers the formulas give."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gsscli.sim import behaviour as bh
from gsscli.sim import jit
from gsscli.sim.jit import hypot
from tests.sim.sim_helpers import parked_world


def _hypots(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The compiled hypot (the extension's, or Numba's with GSSCLI_NATIVE=jit) over pairs."""
    return np.array([hypot(x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)])


@pytest.mark.parametrize("scale", [1e-300, 1e-7, 1e-3, 1.0, 9.0, 1e5, 1e307])
def test_compiled_hypot_equals_python_math_hypot_bit_for_bit(scale):
    rng = np.random.default_rng(7)
    a, b = rng.normal(0, scale, 100_000), rng.normal(0, scale, 100_000)
    a[:10], b[10:20], a[20:30] = 0.0, 0.0, b[20:30]  # zeros and equal legs
    expected = np.array([math.hypot(x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)])
    assert np.array_equal(_hypots(a, b), expected)  # exact, not approx


def _near_midpoints(k: float, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Legs (x, y), x in [0.5, 1) and y tiny, whose root is x + k·ulp(x) to ~1e-9 ulp:
    k = ±0.5 puts it next to a midpoint between two floats (y² = 2k·x·ulp(x))."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.5, 1.0, n)
    y = np.sqrt(np.abs(2.0 * k * x * np.spacing(x)) * (1.0 + rng.uniform(-1e-9, 1e-9, n)))
    return x, y


@pytest.mark.parametrize("k", [0.5, -0.5, 1.5, -1.5, 1.0])
@pytest.mark.parametrize("binade", [-40, 0, 7])
def test_compiled_hypot_near_rounding_midpoints_is_cpythons(k, binade):
    # the hard cases for a fast root: within ~1e-9 ulp of a midpoint (k = ±0.5, ±1.5),
    # which the compiled hypot must round as CPython does; both legs scaled by 2^binade
    # (exactly) so that every branch of its scaling runs
    x, y = _near_midpoints(k, 20_000, seed=int(10 * k) + 100 + binade)
    x, y = np.ldexp(x, binade), np.ldexp(y, binade)
    expected = np.array([math.hypot(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)])
    assert np.array_equal(_hypots(x, y), expected)


def test_the_fast_root_leaves_the_near_midpoint_cases_to_cpythons_algorithm():
    # _rounded_norm: the correctly rounded root where it can tell, 0.0 (undecided) within
    # 2^-20 ulp of a midpoint; compiled just in time, else its Python (exact fma)
    f = jit._rounded_norm if jit.EXTENSION is None else jit._rounded_norm.py_func
    for k, decided in ((0.5, False), (-0.5, False), (1.0, True), (0.25, True)):
        x, y = _near_midpoints(k, 300, seed=3)
        for a, b in zip(x.tolist(), y.tolist(), strict=True):
            r = f(a, b)
            assert (r > 0.0) == decided, (a, b)
            if decided:
                assert r == math.hypot(a, b)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(0.5, 1.0, 3000), rng.uniform(0.0, 1.0, 3000)  # max(x, y) in [0.5, 1)
    roots = [f(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)]
    assert sum(r > 0.0 for r in roots) >= 2990  # undecided about one in 10⁶
    assert all(r == math.hypot(a, b) for r, a, b in zip(roots, x, y, strict=True) if r > 0.0)


def test_compiled_hypot_special_values():
    assert hypot(0.0, 0.0) == 0.0
    assert hypot(-3.0, 4.0) == 5.0
    assert hypot(math.inf, math.nan) == math.inf
    assert math.isnan(hypot(math.nan, 1.0))
    # the largest exponents take the C library's frexp/ldexp path, as before (their
    # scale 2^-1023 or 2^-1024 is subnormal)
    for a, b in ((1e308, 1e308), (1.7e308, 1.0), (4.5e307, -3e307), (2.0 ** 1022, 2.0 ** 1021),
                 (2.2250738585072014e-308, 1e-310)):
        assert hypot(a, b) == math.hypot(a, b)


def test_compiled_reach_time_is_eq8_exactly():
    w, c, _ = parked_world()
    w.x[2], w.y[2], w.th[2] = 0.3, -0.2, 2.5
    px, py = 1.1, 0.7
    d = math.hypot(px - 0.3, py + 0.2)
    turn = (math.atan2(py + 0.2, px - 0.3) - 2.5 + math.pi) % (2 * math.pi) - math.pi
    assert bh.reach_time(w, c, 2, px, py) == d / c.speed[2] + abs(turn) / c.omega[2]
