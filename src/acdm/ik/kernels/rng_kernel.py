"""numpy's ``default_rng(entropy).random(n)`` inside compiled code, bit for bit.

Each IK target's start points are offset by ``default_rng([seed, index]).random(n)``
(:func:`acdm.ik.ranges.offsets`): a ``SeedSequence`` hashed into a ``PCG64`` state.
Creating a Generator from Python costs tens of microseconds, more than a whole
compiled IK solve, so the compiled solver reproduces both algorithms (numpy's
``bit_generator.pyx`` and ``pcg64.h``): the same draws, the same answers as the
reference solver. Tested against numpy.

Arithmetic is on uint64 (32-bit words masked), the 128-bit PCG state as two halves.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import jit, jit_callee

__all__ = ["pcg64_seed", "random_into"]

U64 = np.uint64
M32 = U64(0xFFFFFFFF)
INIT_A, MULT_A = U64(0x43B0D7E5), U64(0x931E8875)
INIT_B, MULT_B = U64(0x8B51F9DD), U64(0x58F38DED)
MIX_L, MIX_R = U64(0xCA01F9DD), U64(0x4973F715)
MUL_HI, MUL_LO = U64(2549297995355413924), U64(4865540595714422341)
S16, S32, S11, S58, S64M = U64(16), U64(32), U64(11), U64(58), U64(63)
POOL = 4


@jit_callee
def _hashmix(value: np.uint64, h: NDArray[np.uint64]) -> np.uint64:
    value = (value ^ h[0]) & M32
    h[0] = (h[0] * MULT_A) & M32
    value = (value * h[0]) & M32
    mixed: np.uint64 = value ^ (value >> S16)
    return mixed


@jit_callee
def _mix(x: np.uint64, y: np.uint64) -> np.uint64:
    r = ((MIX_L * x) - (MIX_R * y)) & M32
    return r ^ (r >> S16)


@jit_callee
def _mul64(a: np.uint64, b: np.uint64) -> tuple[np.uint64, np.uint64]:
    """Full product ``a · b`` as ``(high, low)`` 64-bit halves."""
    a0, a1 = a & M32, a >> S32
    b0, b1 = b & M32, b >> S32
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> S32) + (p01 & M32) + (p10 & M32)
    high = p11 + (p01 >> S32) + (p10 >> S32) + (mid >> S32)
    return high, (mid << S32) | (p00 & M32)


@jit_callee
def _step(st: NDArray[np.uint64]) -> None:
    """``state ← state · MULT + inc`` (mod 2¹²⁸); ``st`` = state hi, lo, inc hi, lo."""
    hi, lo = _mul64(st[1], MUL_LO)
    hi = hi + st[0] * MUL_LO + st[1] * MUL_HI
    lo2 = lo + st[3]
    carry = U64(1) if lo2 < lo else U64(0)
    st[0] = hi + st[2] + carry
    st[1] = lo2


@jit_callee
def pcg64_seed(words: NDArray[np.uint64], st: NDArray[np.uint64]) -> None:
    """``st`` (4 uint64: state hi, lo, inc hi, lo) of ``PCG64(SeedSequence(entropy))``
    for the entropy given as 32-bit words (``words``)."""
    pool = np.zeros(POOL, dtype=np.uint64)
    h = np.empty(1, dtype=np.uint64)
    h[0] = INIT_A
    m = words.shape[0]
    for i in range(POOL):
        pool[i] = _hashmix(words[i] if i < m else U64(0), h)
    for src in range(POOL):
        for dst in range(POOL):
            if src != dst:
                pool[dst] = _mix(pool[dst], _hashmix(pool[src], h))
    for src in range(POOL, m):
        for dst in range(POOL):
            pool[dst] = _mix(pool[dst], _hashmix(words[src], h))
    hb = INIT_B
    out = np.empty(8, dtype=np.uint64)
    for k in range(8):
        v = pool[k % POOL] ^ hb
        hb = (hb * MULT_B) & M32
        v = (v * hb) & M32
        out[k] = v ^ (v >> S16)
    seed_hi, seed_lo = out[0] | (out[1] << S32), out[2] | (out[3] << S32)
    inc_hi, inc_lo = out[4] | (out[5] << S32), out[6] | (out[7] << S32)
    # pcg_setseq_128_srandom_r: state 0, inc = (initseq << 1) | 1, step, += seed, step
    st[0], st[1] = U64(0), U64(0)
    st[2] = (inc_hi << U64(1)) | (inc_lo >> S64M)
    st[3] = (inc_lo << U64(1)) | U64(1)
    _step(st)
    lo = st[1] + seed_lo
    carry = U64(1) if lo < st[1] else U64(0)
    st[0] = st[0] + seed_hi + carry
    st[1] = lo
    _step(st)


@jit_callee
def _next_double(st: NDArray[np.uint64]) -> float:
    _step(st)
    x = st[0] ^ st[1]
    r = st[0] >> S58
    out = (x >> r) | (x << ((U64(64) - r) & S64M)) if r != U64(0) else x
    return float(out >> S11) * (1.0 / 9007199254740992.0)


@jit(None)
def random_into(words: NDArray[np.uint64], out: NDArray[np.float64]) -> None:
    """``out[:] = default_rng(entropy).random(len(out))`` (entropy as 32-bit words)."""
    st = np.empty(4, dtype=np.uint64)
    pcg64_seed(words, st)
    for k in range(out.shape[0]):
        out[k] = _next_double(st)
