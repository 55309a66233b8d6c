"""Exact conversions between float32 values and n-bit normalized integers.

The binding rule (spec §11.10) for writing a float to an n-bit UNORM field is
**NaN → 0, clamp to [0, 1], × (2ⁿ − 1), + 0.5, truncate**.  Both devices and the runtime
quantize through :func:`float_to_unorm`, so they agree bit for bit.

Precision: the input is first rounded to float32 (the pipeline's precision, DESIGN §4); the
rule is then applied *exactly*, as if with real numbers, to that float32 value:

* for M = 2ⁿ − 1 < 2¹⁶ in float64: a float32 x in [0, 1] is m · 2⁻ᵏ (m < 2²⁴, k ≥ 23), so
  x · M is exact (< 2⁴⁰ significant) and x · M + 0.5 is a multiple of 2⁻ᵏ below 2¹⁷; its
  rounding error (≤ 2⁻³⁷, or ≤ 2⁻⁵⁰ once k ≥ 37 makes it < 8.5) is smaller than its distance
  to the next integer (≥ 2⁻ᵏ), and for k ≥ 42 it is below 0.75 anyway, so the floor is exact;
* for wider fields (24- and 32-bit depth) that argument fails, so it is done in integers:
  ``floor(m·M·2⁻ᵏ + 0.5) = (m·M + 2ᵏ⁻¹) >> k``, which fits 64 bits for M < 2³².

The tests compare both paths with exact rational arithmetic.

Reading is ``v / (2ⁿ − 1)`` rounded once to float32 (computed in float64, which for n ≤ 24
gives the correctly rounded float32 quotient).  So for every n ≤ 24 and every code v,
``float_to_unorm(unorm_to_float(v, n), n) == v``.

Signed (SNORM, the bump formats) uses M = 2ⁿ⁻¹ − 1: reading is ``max(v / M, -1)`` (so both
−2ⁿ⁻¹ and −M read −1, as D3D10 defines it; D3D9 documents only "−1 to +1"), writing is NaN → 0,
clamp to [−1, 1], × M, round half away from zero — the UNORM rule applied to |x| with the sign
put back, so it is symmetric and round-trips every code except −2ⁿ⁻¹ (which writes back as −M).
"""

from __future__ import annotations

import numpy as np

__all__ = ["float_to_unorm", "unorm_to_float", "float_to_snorm", "snorm_to_float",
           "round_half_up_scaled", "saturate"]


def saturate(x) -> np.ndarray:
    """float32 copy of `x` with NaN → 0 and values clamped to [0, 1] (−0 becomes +0)."""
    x = np.asarray(x, dtype=np.float32)
    x = np.where(np.isnan(x), np.float32(0), x)
    return np.clip(x, np.float32(0), np.float32(1)) + np.float32(0)


def round_half_up_scaled(x01: np.ndarray, scale: int) -> np.ndarray:
    """``floor(x · scale + 0.5)`` computed exactly, for float32 x in [0, 1], 1 ≤ scale < 2³².

    Returns uint32 for scale < 2¹⁶ (computed in float64, which is exact there: see the module
    docstring), else uint64 (computed in integers).
    """
    if scale < 1 << 16:
        x64 = np.asarray(x01, dtype=np.float32).astype(np.float64)
        return np.floor(x64 * float(scale) + 0.5).astype(np.uint32)
    bits = np.asarray(x01, dtype=np.float32).view(np.uint32).astype(np.uint64) & np.uint64(0x7FFFFFFF)
    exponent = bits >> np.uint64(23)
    mantissa = bits & np.uint64(0x7FFFFF)
    normal = exponent > 0
    m = np.where(normal, mantissa | np.uint64(0x800000), mantissa)
    # x = m · 2^-k; for x ≤ 1, k ≥ 23.  k ≥ 63 means x·scale < 2^-6: the result is 0, and
    # capping k at 63 gives exactly that while keeping the shifts inside 64 bits.
    k = np.where(normal, np.uint64(150) - exponent, np.uint64(149))
    k = np.minimum(k, np.uint64(63))
    half = np.left_shift(np.uint64(1), k - np.uint64(1))
    return (m * np.uint64(scale) + half) >> k


def float_to_unorm(x, bits: int) -> np.ndarray:
    """The spec §11.10 rule: NaN → 0, clamp, × (2ⁿ − 1), + 0.5, truncate.  Returns uint32."""
    return round_half_up_scaled(saturate(x), (1 << bits) - 1).astype(np.uint32, copy=False)


def unorm_to_float(v, bits: int) -> np.ndarray:
    """``v / (2ⁿ − 1)`` as float32."""
    return (np.asarray(v, dtype=np.float64) / float((1 << bits) - 1)).astype(np.float32)


def float_to_snorm(x, bits: int) -> np.ndarray:
    """NaN → 0, clamp to [−1, 1], × (2ⁿ⁻¹ − 1), round half away from zero.

    Returns the two's-complement field as uint32 (only the low `bits` bits set).
    """
    x = np.asarray(x, dtype=np.float32)
    x = np.where(np.isnan(x), np.float32(0), x)
    x = np.clip(x, np.float32(-1), np.float32(1))
    magnitude = round_half_up_scaled(np.abs(x), (1 << (bits - 1)) - 1).astype(np.int64)
    signed = np.where(x < 0, -magnitude, magnitude)
    return (signed & ((1 << bits) - 1)).astype(np.uint32)


def snorm_to_float(v, bits: int) -> np.ndarray:
    """The two's-complement field `v` (low `bits` bits) as ``max(s / (2ⁿ⁻¹ − 1), −1)`` float32."""
    v = np.asarray(v, dtype=np.int64) & ((1 << bits) - 1)
    s = np.where(v >= (1 << (bits - 1)), v - (1 << bits), v)
    return np.maximum(s / float((1 << (bits - 1)) - 1), -1.0).astype(np.float32)
