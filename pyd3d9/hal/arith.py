"""The contract's shared array definitions for HAL's stages (docs/pipeline-contract.md).

Kept in one module so that the vertex, lighting, fog and pixel stages all saturate with the
very same rule.
"""

from __future__ import annotations

import numpy as np

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)


def saturate(x: np.ndarray) -> np.ndarray:
    """Contract `sat`: NaN → 0, else clamp to [0, 1], −0 → +0 (float32).

    `clip` (the fastest clamp) keeps NaN, and may keep −0: adding +0 turns −0 into +0 and
    changes nothing else, and the NaN that are left become 0."""
    out = np.clip(np.asarray(x, dtype=np.float32), _F0, _F1)
    if not isinstance(out, np.ndarray):           # a 0-d input gives a numpy scalar
        return np.asarray(_F0 if np.isnan(out) else out + _F0, dtype=np.float32)
    out += _F0
    nan = np.isnan(out)
    if nan.any():
        out[nan] = _F0
    return out
