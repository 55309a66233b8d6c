"""Bit-exact float32 <-> D3DXFLOAT16 conversion kernels (vectorized, numpy only).

D3DX's 16-bit float is *not* IEEE binary16 at the top of its range: every
Windows version decodes exponent field 31 as an ordinary finite exponent, so
0x7C00 reads back as 65536.0 and 0x7FFF as 131008.0 — there is no infinity
and no NaN.  The encoder matches that decoder:

* normal results round to nearest, ties to even (65520.0 -> 0x7C00, 80000.0 -> 0x7CE2);
* results below 2**-14 are denormalised by shifting the 24-bit significand right,
  dropping the bits shifted out, then rounding the 13 guard bits to nearest-even
  (2.9809595e-08 = 0x330007FF -> 0x0000 but 0x33000800 -> 0x0001);
* anything that would round past 131008 — and ±Inf — saturates to 0x7FFF / 0xFFFF;
* NaN becomes 0x7FFF or 0xFFFF according to its sign bit.

Windows itself answers two ways for a few inputs (the "32-bit math" builds of
XP/Vista/7 saturate Inf to 0x7FFF, later ones write 0x7C00 for 80000.0); for every
value in Wine's record of both (tests/math.c, test_D3DXFloat_Array) the result here
equals one of the two, and the decoder agrees with both exactly.
"""

from __future__ import annotations

import numpy as np


def float_to_half_bits(values) -> np.ndarray:
    """float32 values (any shape) -> uint16 D3DXFLOAT16 bit patterns."""
    with np.errstate(over="ignore", invalid="ignore"):
        f = np.asarray(values, dtype=np.float64).astype(np.float32)
    bits = f.view(np.uint32).astype(np.int64)
    sign = ((bits >> 16) & 0x8000).astype(np.int64)
    exp = (bits >> 23) & 0xFF
    mant = bits & 0x7FFFFF
    is_nan = (exp == 0xFF) & (mant != 0)
    # Significand with the hidden bit, and how far right it must move so that its
    # top 11 bits become the half's (implicit bit +) 10-bit mantissa, 13 guard bits below.
    sig = np.where(exp == 0, mant, mant | 0x800000)
    half_exp = exp - 127 + 15                       # biased half exponent if normal
    shift = np.clip(1 - half_exp, 0, 31)            # extra right shift for denormals
    shifted = sig >> shift
    guard = shifted & 0x1FFF
    kept = shifted >> 13
    round_up = (guard > 0x1000) | ((guard == 0x1000) & ((kept & 1) == 1))
    kept = kept + round_up
    # Normal: (biased exponent << 10) + mantissa, letting a mantissa carry bump the exponent.
    normal = (np.maximum(half_exp, 1) << 10) + kept - 0x400
    magnitude = np.where(half_exp >= 1, normal, kept)
    magnitude = np.where((exp == 0xFF) | (magnitude > 0x7FFF), 0x7FFF, magnitude)
    magnitude = np.where(is_nan, 0x7FFF, magnitude)
    return (sign | magnitude).astype(np.uint16)


def half_bits_to_float(bits) -> np.ndarray:
    """uint16 D3DXFLOAT16 bit patterns -> float32; exponent 31 is finite (no Inf/NaN)."""
    h = np.asarray(bits, dtype=np.uint16).astype(np.int64)
    sign = np.where(h & 0x8000, -1.0, 1.0)
    exp = (h >> 10) & 0x1F
    mant = (h & 0x3FF).astype(np.float64)
    value = np.where(exp == 0, mant * 2.0 ** -24, (1024.0 + mant) * np.exp2(exp - 25.0))
    return (sign * value).astype(np.float32)
