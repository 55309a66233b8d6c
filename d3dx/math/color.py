"""D3DXColor*: colour arithmetic on (r, g, b, a) floats, and D3DXFresnelTerm.

Nothing clamps: channels may leave [0, 1] (HDR values and negative results
survive) until a D3DXCOLOR is turned into a D3DCOLOR DWORD.  Negative,
AdjustSaturation and AdjustContrast leave alpha alone; the others act on all
four channels.  None (NULL) inputs give None.
"""

from __future__ import annotations

import numpy as np

from ._args import f32, floats, is_null, scalar
from .types import D3DXCOLOR

__all__ = ["D3DXColorNegative", "D3DXColorAdd", "D3DXColorSubtract", "D3DXColorScale",
           "D3DXColorModulate", "D3DXColorLerp", "D3DXColorAdjustSaturation",
           "D3DXColorAdjustContrast", "D3DXFresnelTerm"]

#: The luminance weights of D3DXColorAdjustSaturation.
_GREY = np.array([0.2125, 0.7154, 0.0721])


def _c(obj, name: str) -> np.ndarray:
    return floats(obj, 4, name)


def _out(values) -> D3DXCOLOR:
    with np.errstate(all="ignore"):
        return D3DXCOLOR._wrap(values)


def D3DXColorNegative(pC) -> D3DXCOLOR | None:
    """(1 - r, 1 - g, 1 - b, a).

    D3DXCOLOR* D3DXColorNegative(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    if pC is None:
        return None
    c = _c(pC, "pC")
    return _out(np.append(1.0 - c[:3], c[3]))


def D3DXColorAdd(pC1, pC2) -> D3DXCOLOR | None:
    """c1 + c2, all channels.

    D3DXCOLOR* D3DXColorAdd(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC1, CONST D3DXCOLOR *pC2);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pC1, pC2) else _out(_c(pC1, "pC1") + _c(pC2, "pC2"))


def D3DXColorSubtract(pC1, pC2) -> D3DXCOLOR | None:
    """c1 - c2, all channels.

    D3DXCOLOR* D3DXColorSubtract(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC1, CONST D3DXCOLOR *pC2);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pC1, pC2) else _out(_c(pC1, "pC1") - _c(pC2, "pC2"))


def D3DXColorScale(pC, s) -> D3DXCOLOR | None:
    """c·s, all channels.

    D3DXCOLOR* D3DXColorScale(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC, FLOAT s);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    return None if pC is None else _out(_c(pC, "pC") * scalar(s, "s"))


def D3DXColorModulate(pC1, pC2) -> D3DXCOLOR | None:
    """The channelwise product (alpha too).

    D3DXCOLOR* D3DXColorModulate(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC1, CONST D3DXCOLOR *pC2);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pC1, pC2) else _out(_c(pC1, "pC1") * _c(pC2, "pC2"))


def D3DXColorLerp(pC1, pC2, s) -> D3DXCOLOR | None:
    """c1 + s·(c2 - c1), all channels.

    D3DXCOLOR* D3DXColorLerp(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC1, CONST D3DXCOLOR *pC2, FLOAT s);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    if is_null(pC1, pC2):
        return None
    c1, c2 = _c(pC1, "pC1"), _c(pC2, "pC2")
    return _out(c1 + scalar(s, "s") * (c2 - c1))


def D3DXColorAdjustSaturation(pC, s) -> D3DXCOLOR | None:
    """grey + s·(c - grey) with grey = 0.2125r + 0.7154g + 0.0721b; alpha kept.

    D3DXCOLOR* D3DXColorAdjustSaturation(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC, FLOAT s);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    if pC is None:
        return None
    c = _c(pC, "pC")
    grey = c[:3] @ _GREY
    return _out(np.append(grey + scalar(s, "s") * (c[:3] - grey), c[3]))


def D3DXColorAdjustContrast(pC, c) -> D3DXCOLOR | None:
    """0.5 + c·(x - 0.5) per colour channel; alpha kept.

    D3DXCOLOR* D3DXColorAdjustContrast(D3DXCOLOR *pOut, CONST D3DXCOLOR *pC, FLOAT c);

    Python: pOut is dropped; the result is returned as a new D3DXCOLOR, or None when an input is
    None (D3DX returns NULL).
    """
    if pC is None:
        return None
    col = _c(pC, "pC")
    return _out(np.append(0.5 + scalar(c, "c") * (col[:3] - 0.5), col[3]))


def D3DXFresnelTerm(CosTheta, RefractionIndex) -> float:
    """The unpolarised Fresnel reflectance for an incidence cosine and a refraction index.

    FLOAT D3DXFresnelTerm(FLOAT CosTheta, FLOAT RefractionIndex);

    Python: returns the float.

    With g = sqrt(n² + c² - 1): F = ½·((g - c)/(g + c))²·(1 + ((c(g + c) - 1)/(c(g - c) + 1))²).
    For total internal reflection (n² + c² < 1) g is NaN and so is the result, as in D3DX.
    """
    c = scalar(CosTheta, "CosTheta")
    n = scalar(RefractionIndex, "RefractionIndex")
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.sqrt(np.float64(n * n + c * c - 1.0))
        a = (g - c) / (g + c)
        b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
        return float(f32(0.5 * a * a * (1.0 + b * b)))
