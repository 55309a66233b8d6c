"""The contract's shared array definitions for HAL's stages (docs/pipeline-contract.md).

Kept in one module so that the vertex, lighting, fog and pixel stages all saturate with the
very same rule.
"""

from __future__ import annotations

import numpy as np

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)


def saturate(x: np.ndarray) -> np.ndarray:
    """Contract `sat`: NaN → 0, else clamp to [0, 1], −0 → +0 (float32)."""
    return np.where(np.isnan(x) | (x <= _F0), _F0, np.minimum(x, _F1)).astype(np.float32)
