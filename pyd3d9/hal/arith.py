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

    `fmax` returns the number when one operand is NaN, so NaN becomes 0; adding +0 turns
    the −0 that `fmax(−0, 0)` may return into +0 and changes nothing else."""
    out = np.fmax(np.asarray(x, dtype=np.float32), _F0)
    if not isinstance(out, np.ndarray):           # a 0-d input gives a numpy scalar
        return np.asarray(np.fmin(out, _F1) + _F0, dtype=np.float32)
    np.fmin(out, _F1, out=out)
    out += _F0
    return out
