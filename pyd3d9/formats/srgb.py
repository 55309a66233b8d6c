"""sRGB ↔ linear, as SRGBTEXTURE (read) and SRGBWRITEENABLE (write) apply them (spec §7).

    to linear:  c ≤ 0.04045   ? c / 12.92    : ((c + 0.055) / 1.055) ^ 2.4
    to sRGB:    c ≤ 0.0031308 ? 12.92 · c    : 1.055 · c ^ (1/2.4) − 0.055

Both are evaluated in float64 and rounded once to float32.  float32 `pow` is not correctly
rounded and differs between libm builds and SIMD paths; going through float64 makes the
result (almost always the correctly rounded float32) the same on every machine, and both
devices call these functions, so they agree exactly.

No clamping is done here: out-of-range values follow the formulas (negative inputs take the
linear branch; NaN stays NaN) and the UNORM write rule clamps afterwards.
"""

from __future__ import annotations

import numpy as np

__all__ = ["srgb_to_linear", "linear_to_srgb"]


def srgb_to_linear(c) -> np.ndarray:
    """Decode sRGB-encoded values to linear, float32 in → float32 out (element-wise)."""
    c = np.asarray(c, dtype=np.float32).astype(np.float64)
    with np.errstate(invalid="ignore"):
        curve = np.power((np.maximum(c, 0.04045) + 0.055) / 1.055, 2.4)
    return np.where(c <= 0.04045, c / 12.92, curve).astype(np.float32)


def linear_to_srgb(c) -> np.ndarray:
    """Encode linear values as sRGB, float32 in → float32 out (element-wise)."""
    c = np.asarray(c, dtype=np.float32).astype(np.float64)
    with np.errstate(invalid="ignore"):
        curve = 1.055 * np.power(np.maximum(c, 0.0031308), 1.0 / 2.4) - 0.055
    return np.where(c <= 0.0031308, 12.92 * c, curve).astype(np.float32)
