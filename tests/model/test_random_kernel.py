"""The compiled standard normal draws are numpy's, draw for draw (gsscli.model.draws).

:func:`gsscli.model.draws.standard_normal` must give what
``Generator.standard_normal`` gives from the same state — the same bits, in the same
order — and leave the generator in the same state, so that a match drawing through it
is the match numpy would have played. Ziggurat layers and the rare paths (a draw
refused under a layer's edge, the tail beyond 3.65) are counted, so that the test
shows they were met.
"""

from __future__ import annotations

import sys
import threading

import numba
import numpy as np
import pytest

from gsscli.model.draws import standard_normal
from gsscli.model.native import kernels, random_kernel
from gsscli.model.native.ziggurat import KI, NOR_R


def _words(rng: np.random.Generator) -> np.ndarray:
    s = rng.bit_generator.state["state"]
    low = (1 << 64) - 1
    return np.array([s["state"] >> 64, s["state"] & low, s["inc"] >> 64, s["inc"] & low],
                    dtype=np.uint64)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def test_a_million_draws_are_numpys_and_meet_every_layer_and_the_tail() -> None:
    mine, theirs = np.random.default_rng(2026), np.random.default_rng(2026)
    raw = np.random.default_rng(2026).bit_generator.random_raw(1_000_000)
    got = standard_normal(mine, 1_000_000)
    want = theirs.standard_normal(1_000_000)
    assert _same(got, want)
    assert mine.bit_generator.state == theirs.bit_generator.state
    assert mine.random() == theirs.random()  # and the next draw of another kind too
    # The paths taken: every layer, refusals (more raw outputs than draws), the tail.
    layers = raw & np.uint64(0xFF)
    assert len(np.unique(layers)) == 256
    assert (np.abs(want) > NOR_R).sum() > 100
    magnitude = (raw >> np.uint64(9)) & np.uint64(0x000FFFFFFFFFFFFF)
    refused = magnitude >= KI[layers]
    assert refused.sum() > 1000


@pytest.mark.parametrize("shape", [0, 1, 7, (161, 64, 2), (3, 0, 2), (2, 5)])
def test_every_shape_and_seed_gives_numpys_numbers_and_state(shape: int | tuple[int, ...]) -> None:
    for seed in range(30):
        mine, theirs = np.random.default_rng(seed), np.random.default_rng(seed)
        mine.random(seed % 3)  # some generators with a draw behind them
        theirs.random(seed % 3)
        got = standard_normal(mine, shape)
        assert _same(got, theirs.standard_normal(shape))
        assert mine.bit_generator.state == theirs.bit_generator.state


def test_a_spawned_generator_and_a_buffered_32_bit_draw_are_kept() -> None:
    child = np.random.default_rng(7).spawn(2)[1]
    twin = np.random.default_rng(7).spawn(2)[1]
    child.integers(0, 10, dtype=np.uint32)  # leaves a buffered 32-bit half
    twin.integers(0, 10, dtype=np.uint32)
    assert _same(standard_normal(child, 999), twin.standard_normal(999))
    assert child.bit_generator.state == twin.bit_generator.state
    assert child.integers(0, 2**31, dtype=np.uint32) == twin.integers(0, 2**31, dtype=np.uint32)


@pytest.mark.parametrize("bits", [np.random.Philox, np.random.MT19937, np.random.SFC64,
                                  np.random.PCG64DXSM])
def test_other_bit_generators_are_drawn_by_numpy(bits: type) -> None:
    mine, theirs = np.random.Generator(bits(5)), np.random.Generator(bits(5))
    assert _same(standard_normal(mine, (40, 3)), theirs.standard_normal((40, 3)))
    assert str(mine.bit_generator.state) == str(theirs.bit_generator.state)


def test_the_kernel_advances_the_state_words_as_pcg64_does() -> None:
    rng = np.random.default_rng(99)
    words, out = _words(rng), np.empty(500)
    kernels().standard_normal_pcg64(words, out)
    rng.standard_normal(500)
    assert np.array_equal(words, _words(rng))


def test_just_in_time_gives_the_bits_of_the_ahead_of_time_build() -> None:
    jit = numba.njit(random_kernel.EXPORTS["standard_normal_pcg64"], error_model="numpy")(
        random_kernel.standard_normal_pcg64)
    rng = np.random.default_rng(3)
    a_words, b_words = _words(rng), _words(rng)
    a, b = np.empty(200_000), np.empty(200_000)
    jit(a_words, a)
    kernels().standard_normal_pcg64(b_words, b)
    assert _same(a, b) and np.array_equal(a_words, b_words)


def test_threads_sharing_a_generator_draw_disjoint_numbers() -> None:
    # The draw holds the bit generator's lock: two threads never get the same state.
    # A switch interval of 1 µs makes threads swap inside nearly every call.
    rng = np.random.default_rng(11)
    out: list[np.ndarray] = []

    def draw() -> None:
        for _ in range(2000):
            out.append(standard_normal(rng, 8))

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        threads = [threading.Thread(target=draw) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(interval)
    all_draws = np.concatenate(out)
    want = np.random.default_rng(11).standard_normal(len(all_draws))
    assert np.array_equal(np.sort(all_draws), np.sort(want))
