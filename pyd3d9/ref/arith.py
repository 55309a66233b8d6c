"""The contract's shared scalar definitions for REF's stages (docs/pipeline-contract.md).

Kept in one module so that the vertex, lighting, fog, raster, pixel and output-merger stages
all saturate with the very same rule.
"""

from __future__ import annotations

import numpy as np

_ZERO = np.float32(0.0)
_ONE = np.float32(1.0)


def sat(x):
    """Contract `sat`: 0 for NaN, else clamp to [0, 1] (float32 in, float32 out).

    −0 becomes +0, as `pyd3d9.formats.saturate` defines it, so that a float render target
    never stores a negative zero from a saturated colour.
    """
    if x != x or x <= _ZERO:
        return _ZERO
    if x > _ONE:
        return _ONE
    return x
