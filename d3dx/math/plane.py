"""D3DXPlane*: planes a·x + b·y + c·z + d = 0 stored as (a, b, c, d).

A plane transforms as a row vector, ``P' = P·M``: to move a plane by a matrix
that moves points, pass the inverse transpose of that matrix (as the SDK says).
None (NULL) inputs give None, or 0.0 for the dot products.
"""

from __future__ import annotations

import numpy as np

from ._args import array_call, f32, floats, is_null, matrix, scalar
from .types import D3DXPLANE, D3DXVECTOR3

__all__ = ["D3DXPlaneDot", "D3DXPlaneDotCoord", "D3DXPlaneDotNormal", "D3DXPlaneScale",
           "D3DXPlaneNormalize", "D3DXPlaneIntersectLine", "D3DXPlaneFromPointNormal",
           "D3DXPlaneFromPoints", "D3DXPlaneTransform", "D3DXPlaneTransformArray"]


def _p(obj) -> np.ndarray:
    return floats(obj, 4, "pP")


def _out(values) -> D3DXPLANE:
    with np.errstate(all="ignore"):
        return D3DXPLANE._wrap(values)


def D3DXPlaneDot(pP, pV) -> float:
    """a·x + b·y + c·z + d·w for a D3DXVECTOR4.

    FLOAT D3DXPlaneDot(CONST D3DXPLANE *pP, CONST D3DXVECTOR4 *pV);

    Python: returns the float.
    """
    return 0.0 if is_null(pP, pV) else float(f32(_p(pP) @ floats(pV, 4, "pV")))


def D3DXPlaneDotCoord(pP, pV) -> float:
    """a·x + b·y + c·z + d: the signed distance (times |abc|) of the point pV.

    FLOAT D3DXPlaneDotCoord(CONST D3DXPLANE *pP, CONST D3DXVECTOR3 *pV);

    Python: returns the float.
    """
    return 0.0 if is_null(pP, pV) else float(f32(_p(pP) @ np.append(floats(pV, 3, "pV"), 1.0)))


def D3DXPlaneDotNormal(pP, pV) -> float:
    """a·x + b·y + c·z: the normal's dot product with the direction pV.

    FLOAT D3DXPlaneDotNormal(CONST D3DXPLANE *pP, CONST D3DXVECTOR3 *pV);

    Python: returns the float.
    """
    return 0.0 if is_null(pP, pV) else float(f32(_p(pP)[:3] @ floats(pV, 3, "pV")))


def D3DXPlaneScale(pP, s) -> D3DXPLANE | None:
    """All four coefficients times s.

    D3DXPLANE* D3DXPlaneScale(D3DXPLANE *pOut, CONST D3DXPLANE *pP, FLOAT s);

    Python: pOut is dropped; the result is returned as a new D3DXPLANE, or None when an input is
    None (D3DX returns NULL).
    """
    return None if pP is None else _out(_p(pP) * scalar(s, "s"))


def D3DXPlaneNormalize(pP) -> D3DXPLANE | None:
    """The plane divided by |(a, b, c)|; a zero normal gives (0, 0, 0, 0) as D3DX does.

    D3DXPLANE* D3DXPlaneNormalize(D3DXPLANE *pOut, CONST D3DXPLANE *pP);

    Python: pOut is dropped; the result is returned as a new D3DXPLANE, or None when an input is
    None (D3DX returns NULL).
    """
    if pP is None:
        return None
    plane = _p(pP)
    n = np.linalg.norm(plane[:3])
    return _out(plane / n if n > 0 else np.zeros(4))


def D3DXPlaneIntersectLine(pP, pV1, pV2) -> D3DXVECTOR3 | None:
    """Where the infinite line through pV1 and pV2 meets the plane; None when parallel.

    D3DXVECTOR3* D3DXPlaneIntersectLine(D3DXVECTOR3 *pOut, CONST D3DXPLANE *pP,
        CONST D3DXVECTOR3 *pV1, CONST D3DXVECTOR3 *pV2);

    Python: pOut is dropped; the result is returned as a new D3DXVECTOR3, or None when an input is
    None (D3DX returns NULL).
    """
    if is_null(pP, pV1, pV2):
        return None
    plane, v1 = _p(pP), floats(pV1, 3, "pV1")
    direction = floats(pV2, 3, "pV2") - v1
    dot = plane[:3] @ direction
    if dot == 0.0:
        return None
    return D3DXVECTOR3._wrap(v1 - direction * ((plane[:3] @ v1 + plane[3]) / dot))


def D3DXPlaneFromPointNormal(pPoint, pNormal) -> D3DXPLANE | None:
    """(n, -p·n): the plane through pPoint with normal pNormal (not normalised).

    D3DXPLANE* D3DXPlaneFromPointNormal(D3DXPLANE *pOut, CONST D3DXVECTOR3 *pPoint,
        CONST D3DXVECTOR3 *pNormal);

    Python: pOut is dropped; the result is returned as a new D3DXPLANE, or None when an input is
    None (D3DX returns NULL).
    """
    if is_null(pPoint, pNormal):
        return None
    n = floats(pNormal, 3, "pNormal")
    return _out(np.append(n, -(floats(pPoint, 3, "pPoint") @ n)))


def D3DXPlaneFromPoints(pV1, pV2, pV3) -> D3DXPLANE | None:
    """The plane through three points, normal normalize((v2 - v1) × (v3 - v1)) (0 if collinear).

    D3DXPLANE* D3DXPlaneFromPoints(D3DXPLANE *pOut, CONST D3DXVECTOR3 *pV1, CONST D3DXVECTOR3 *pV2,
        CONST D3DXVECTOR3 *pV3);

    Python: pOut is dropped; the result is returned as a new D3DXPLANE, or None when an input is
    None (D3DX returns NULL).
    """
    if is_null(pV1, pV2, pV3):
        return None
    v1 = floats(pV1, 3, "pV1")
    n = np.cross(floats(pV2, 3, "pV2") - v1, floats(pV3, 3, "pV3") - v1)
    length = np.linalg.norm(n)
    n = n / length if length > 0 else np.zeros(3)
    return _out(np.append(n, -(v1 @ n)))


def D3DXPlaneTransform(pP, pM) -> D3DXPLANE | None:
    """P·M (pass the inverse transpose of the point transform).

    D3DXPLANE* D3DXPlaneTransform(D3DXPLANE *pOut, CONST D3DXPLANE *pP, CONST D3DXMATRIX *pM);

    Python: pOut is dropped; the result is returned as a new D3DXPLANE, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pP, pM) else _out(_p(pP) @ matrix(pM, "pM"))


def D3DXPlaneTransformArray(*args, pOut=None):
    """D3DXPlaneTransform of every plane; float32 (n, 4).

    D3DXPLANE* D3DXPlaneTransformArray(D3DXPLANE *pOut, UINT OutStride, CONST D3DXPLANE *pP,
        UINT PStride, CONST D3DXMATRIX *pM, UINT n);

    Python: two call shapes: (pP, pM, n=None) on an (n, 4) array, or the C list without pOut,
    (OutStride, pP, PStride, pM, n), with an optional writable pOut= buffer; returns float32 (n,
    4).

    Call as ``(pP, pM, n=None)`` or with the C list ``(OutStride, pP, PStride, pM, n
    [, pOut=buffer])``, strides in bytes.
    """
    return array_call("D3DXPlaneTransformArray", args, 1, 4, 4,
                      lambda planes, m: planes @ matrix(m, "pM"), pOut=pOut)
