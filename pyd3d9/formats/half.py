"""IEEE 754 half precision (float16) as 16-bit patterns, for R16F…A16B16G16R16F and FLOAT16
vertex data.

numpy's float16 is the conversion: float32 → float16 rounds to nearest, ties to even;
magnitudes that round past 65504 become ±inf; values below the smallest subnormal (2⁻²⁴)
flush towards ±0 by the same rounding; NaN stays NaN (a quiet NaN, sign kept).
float16 → float32 is exact.  A float64 input is first rounded to float32, the pipeline's
precision, so the result never depends on which float type the caller held.
"""

from __future__ import annotations

import numpy as np

__all__ = ["float_to_half_bits", "half_bits_to_float"]


def float_to_half_bits(x) -> np.ndarray:
    """The float16 bit patterns (uint16) of `x`, rounded to float32 first."""
    with np.errstate(over="ignore"):          # overflow to ±inf is the defined result
        return np.asarray(x, dtype=np.float32).astype(np.float16).view(np.uint16)


def half_bits_to_float(bits) -> np.ndarray:
    """float32 values of the float16 bit patterns `bits` (any integer array; low 16 bits used)."""
    return (np.asarray(bits).astype(np.uint16)).view(np.float16).astype(np.float32)
