"""The constants and macros of d3dx9math.h.

D3DX_PI is the C ``(FLOAT) 3.141592654f``, i.e. the float32 nearest π held as a
Python float, so ``D3DX_PI / 4`` means what ``D3DX_PI / 4.0f`` means in C once the
result is stored in a FLOAT parameter.
"""

from __future__ import annotations

import numpy as np

from ._args import scalar

__all__ = ["D3DX_PI", "D3DX_1BYPI", "D3DXToRadian", "D3DXToDegree",
           "D3DX_16F_DIG", "D3DX_16F_EPSILON", "D3DX_16F_MANT_DIG", "D3DX_16F_MAX",
           "D3DX_16F_MAX_10_EXP", "D3DX_16F_MAX_EXP", "D3DX_16F_MIN", "D3DX_16F_MIN_10_EXP",
           "D3DX_16F_MIN_EXP", "D3DX_16F_RADIX", "D3DX_16F_ROUNDS"]

D3DX_PI = float(np.float32(3.141592654))
D3DX_1BYPI = float(np.float32(0.318309886))


def D3DXToRadian(degree) -> float:
    """degree·(D3DX_PI/180), the C macro.

    #define D3DXToRadian(degree) ((degree) * (D3DX_PI / 180.0f))

    Python: a function returning a float.
    """
    return float(np.float32(scalar(degree, "degree")) * np.float32(D3DX_PI / 180.0))


def D3DXToDegree(radian) -> float:
    """radian·(180/D3DX_PI), the C macro.

    #define D3DXToDegree(radian) ((radian) * (180.0f / D3DX_PI))

    Python: a function returning a float.
    """
    return float(np.float32(scalar(radian, "radian")) * np.float32(180.0 / D3DX_PI))


# The D3DXFLOAT16 limits as the header states them (IEEE binary16 figures; the D3DX
# converter itself also encodes values up to 131008, see d3dx.math.float16).
D3DX_16F_DIG = 3
D3DX_16F_EPSILON = float(np.float32(4.8875809e-4))
D3DX_16F_MANT_DIG = 11
D3DX_16F_MAX = 65504.0
D3DX_16F_MAX_10_EXP = 4
D3DX_16F_MAX_EXP = 15
D3DX_16F_MIN = float(np.float32(6.1035156e-5))
D3DX_16F_MIN_10_EXP = -4
D3DX_16F_MIN_EXP = -14
D3DX_16F_RADIX = 2
D3DX_16F_ROUNDS = 1
