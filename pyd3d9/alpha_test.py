"""Which scale the alpha test compares on, shared by both devices (contract §8.1).

On a fixed-point render target 0 the incoming alpha is first brought to the 8-bit scale
(`unorm8`) and compared with ALPHAREF as an integer. A floating-point target keeps alpha
outside [0, 1], and the test sees that value: colour 0's float32 alpha, unclamped, is
compared with ALPHAREF / 255 in float32 (native drivers: an alpha of 1.5 fails EQUAL 255).
"""

from __future__ import annotations

import numpy as np

from .formats import format_info


def float_alpha_test(render_targets) -> bool:
    """True when render target 0 (a SurfaceMemory, or None) has a floating-point format."""
    target0 = tuple(render_targets or ())[:1]
    return bool(target0) and target0[0] is not None and format_info(target0[0].format).is_float


def float_alpha_ref(alpha_ref: int) -> np.float32:
    """ALPHAREF (already cut to 8 bits) on the float scale: float32(ref) / 255 in float32."""
    return np.float32(alpha_ref) / np.float32(255.0)
