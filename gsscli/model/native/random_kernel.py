"""numpy's standard normal draws from a PCG64 generator, compiled: the same numbers, faster.

``numpy.random.Generator(PCG64).standard_normal`` draws each number by numpy's
ziggurat (``random_standard_normal`` in ``numpy/random/src/distributions/
distributions.c``) from the bit generator's 64-bit outputs, one call through a
function pointer each. :func:`standard_normal_pcg64` runs the same two algorithms in
one loop, with the generator's 128-bit state in four local 64-bit words:

- PCG64 (O'Neill's ``pcg_setseq_128_xsl_rr_64``, numpy's default bit generator):
  state ← state · M + inc (mod 2¹²⁸), then the output is the state's two halves
  XORed and rotated right by its top 6 bits;
- the ziggurat: the low 8 bits of an output pick a layer i, the next bit the sign,
  the next 52 the magnitude m; x = m · WI[i] is taken when m < KI[i] (99.3 % of
  draws); else layer 0 samples the tail beyond NOR_R (two uniforms, ``log1p``), and
  the other layers accept x when a uniform under the layer's edge lies below
  exp(−x²/2). The uniforms are ``(output >> 11) · 2⁻⁵³``, numpy's ``next_double``.

The tables are numpy's (:mod:`gsscli.model.native.ziggurat`), ``exp`` and ``log1p``
the C library's, as numpy's; so the draws and the generator's state after them are
numpy's bit for bit (``tests/model/test_random_kernel.py``). Wrapped by
:func:`gsscli.model.draws.standard_normal`, which hands every other bit generator
to numpy.

Compiled by :mod:`gsscli.model.native`; only that package and the tests import this
module.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic
from numpy.typing import NDArray

from gsscli.model.geometry import FloatArray
from gsscli.model.native.scalar import _inline, _jit
from gsscli.model.native.ziggurat import FI, KI, NOR_INV_R, NOR_R, WI

EXPORTS = {
    # state (state_hi, state_lo, inc_hi, inc_lo), out
    "standard_normal_pcg64": "void(u8[:], f8[:])",
}

# Every constant a uint64: Numba types uint64 ∘ int64 as float64.
_MUL_HI = np.uint64(2549297995355413924)  # PCG's default 128-bit multiplier, high word
_MUL_LO = np.uint64(4865540595714422341)  # and low word
_LOW52 = np.uint64(0x000FFFFFFFFFFFFF)
_LOW8 = np.uint64(0xFF)
_0 = np.uint64(0)
_1 = np.uint64(1)
_8 = np.uint64(8)
_11 = np.uint64(11)
_58 = np.uint64(58)
_63 = np.uint64(63)
_64 = np.uint64(64)
_TWO_M53 = 1.0 / 9007199254740992.0  # numpy's next_double: 53 bits over 2**53


def _mul_high_ir(typingctx: object, a: types.Type, b: types.Type) -> tuple[object, object]:
    """Return the high 64 bits of the 128-bit product a · b of two uint64 (one multiply)."""
    def codegen(context: object, builder: ir.IRBuilder, signature: object,
                args: tuple[ir.Value, ir.Value]) -> ir.Value:
        wide = ir.IntType(128)
        product = builder.mul(builder.zext(args[0], wide), builder.zext(args[1], wide))
        return builder.trunc(builder.lshr(product, ir.Constant(wide, 64)), ir.IntType(64))

    return types.uint64(types.uint64, types.uint64), codegen


#: Numba's intrinsic, typed Any: called with two uint64, it is one 64 × 64 → 128-bit multiply.
_mul_high: Any = intrinsic(_mul_high_ir)


@_inline
def _next(sh: np.uint64, sl: np.uint64, ih: np.uint64,
          il: np.uint64) -> tuple[np.uint64, np.uint64, np.uint64]:
    """One PCG64 step from state (sh, sl) with increment (ih, il): the new state, its output."""
    hi = _mul_high(sl, _MUL_LO) + sh * _MUL_LO + sl * _MUL_HI
    lo = sl * _MUL_LO + il
    hi = hi + ih + (_1 if lo < il else _0)
    v = hi ^ lo
    rot = hi >> _58  # the state's top 6 bits (state >> 122)
    return hi, lo, (v >> rot) | (v << ((_64 - rot) & _63))


@_inline
def _layer(r: np.uint64) -> tuple[np.uint64, np.uint64, float]:
    """Split a 64-bit output: its layer i (low 8 bits), magnitude m (52 bits), x = ±m·WI[i].

    The sign (the 9th bit) as a factor ±1.0, the same bits as negating: a branch on a
    random bit would be mispredicted every other draw. m converted as a signed integer
    (exact below 2**52; the unsigned conversion is slower).
    """
    idx = r & _LOW8
    r = r >> _8
    rabs = (r >> _1) & _LOW52
    return idx, rabs, np.int64(rabs) * WI[idx] * (1.0 - 2.0 * np.int64(r & _1))


@_jit
def _refused(sh: np.uint64, sl: np.uint64, ih: np.uint64, il: np.uint64, idx: np.uint64,
             rabs: np.uint64, x: float) -> tuple[np.uint64, np.uint64, float]:
    """Finish a draw that layer ``idx``'s quick test refused (0.7 % of draws): the new state, x.

    Layer 0 samples the tail beyond NOR_R; another layer accepts x if a uniform under
    its edge lies below exp(−x²/2), else the draw starts again from a new output.
    Out of line, so that the loop of quick acceptances stays short.
    """
    while True:
        if idx == _0:  # the tail beyond NOR_R
            while True:
                sh, sl, u = _next(sh, sl, ih, il)
                xx = -NOR_INV_R * math.log1p(-(np.int64(u >> _11) * _TWO_M53))
                sh, sl, u = _next(sh, sl, ih, il)
                yy = -math.log1p(-(np.int64(u >> _11) * _TWO_M53))
                if yy + yy > xx * xx:
                    break
            return sh, sl, (-(NOR_R + xx) if (rabs >> _8) & _1 else NOR_R + xx)
        sh, sl, u = _next(sh, sl, ih, il)  # under layer i's edge?
        edge = (FI[idx - _1] - FI[idx]) * (np.int64(u >> _11) * _TWO_M53) + FI[idx]
        if edge < math.exp(-0.5 * x * x):
            return sh, sl, x
        sh, sl, r = _next(sh, sl, ih, il)  # drawn again
        idx, rabs, x = _layer(r)
        if rabs < KI[idx]:
            return sh, sl, x


def standard_normal_pcg64(state: NDArray[np.uint64], out: FloatArray) -> None:
    """Fill ``out`` with standard normal draws, advancing the PCG64 ``state`` in place.

    ``state`` is (state_hi, state_lo, inc_hi, inc_lo); the draws are those
    ``Generator(PCG64).standard_normal(len(out))`` gives from that state.
    """
    sh, sl, ih, il = state[0], state[1], state[2], state[3]
    for k in range(out.shape[0]):
        sh, sl, r = _next(sh, sl, ih, il)
        idx, rabs, x = _layer(r)
        if rabs >= KI[idx]:  # 0.7 % of draws
            sh, sl, x = _refused(sh, sl, ih, il, idx, rabs, x)
        out[k] = x
    state[0], state[1] = sh, sl
