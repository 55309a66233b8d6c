"""D3DXQuaternion*: the quaternion functions of d3dx9math.h.

Quaternions are (x, y, z, w).  The behaviours that differ from textbook
quaternion algebra are D3DX's own and are kept (spec §9 and §12 item 20):

* ``D3DXQuaternionMultiply(q1, q2)`` is the Hamilton product q2·q1 ("q1, then q2"),
  matching ``D3DXMatrixMultiply`` of the two rotation matrices.
* Nothing normalises its input: ``D3DXQuaternionSlerp`` of non-unit quaternions
  whose dot product exceeds 0.999 (in magnitude) is the signed lerp
  ``(1 - t)·q1 ± t·q2``; for nearly equal unit quaternions (1 - |dot| <= 0.001)
  it is also that lerp, not renormalised.  A negative dot flips q2 (shortest arc).
* ``D3DXQuaternionLn`` of a quaternion with |w| >= 1 is (x, y, z, 0); otherwise
  (x, y, z)·θ/sin θ with θ = acos(w) and sin θ = sqrt(1 - w²) — as Windows does,
  also for non-unit input (Wine uses |(x, y, z)| there).
* ``D3DXQuaternionExp`` reads only (x, y, z).
* ``D3DXQuaternionInverse`` is conjugate/|q|²: the zero quaternion gives NaNs.
* ``D3DXQuaternionToAxisAngle`` returns the axis unnormalised and 2·acos(w), which
  is NaN for |w| > 1 (acos out of its domain), as the C library's acosf gives, and
  like D3DX loses precision for tiny angles (acos is ill-conditioned near w = 1).
"""

from __future__ import annotations

import numpy as np

from ._args import f32, floats, is_null, matrix, scalar
from ._rotation import quaternion_axis, quaternion_from_matrix, quaternion_yaw_pitch_roll
from .types import D3DXQUATERNION, D3DXVECTOR3, qmul

__all__ = [
    "D3DXQuaternionLength", "D3DXQuaternionLengthSq", "D3DXQuaternionDot",
    "D3DXQuaternionIdentity", "D3DXQuaternionIsIdentity", "D3DXQuaternionConjugate",
    "D3DXQuaternionToAxisAngle", "D3DXQuaternionRotationMatrix", "D3DXQuaternionRotationAxis",
    "D3DXQuaternionRotationYawPitchRoll", "D3DXQuaternionMultiply", "D3DXQuaternionNormalize",
    "D3DXQuaternionInverse", "D3DXQuaternionLn", "D3DXQuaternionExp", "D3DXQuaternionSlerp",
    "D3DXQuaternionSquad", "D3DXQuaternionSquadSetup", "D3DXQuaternionBaryCentric",
]

_IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def _q(obj, name: str) -> np.ndarray:
    return floats(obj, 4, name)


def _out(values) -> D3DXQUATERNION:
    with np.errstate(all="ignore"):
        return D3DXQUATERNION._wrap(values)


# --- kernels (float64 (4,)) ---------------------------------------------------------------
def _ln(q):
    w = q[3]
    if abs(w) >= 1.0:
        return np.append(q[:3], 0.0)
    theta = np.arccos(w)
    return np.append(q[:3] * (theta / np.sqrt(1.0 - w * w)), 0.0)


def _exp(q):
    theta = np.linalg.norm(q[:3])
    if theta == 0.0:
        return _IDENTITY.copy()
    return np.append(q[:3] * (np.sin(theta) / theta), np.cos(theta))


def _inverse(q):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.array([-q[0], -q[1], -q[2], q[3]]) / np.dot(q, q)


def _slerp(q1, q2, t):
    dot = np.dot(q1, q2)
    if dot < 0.0:
        q2, dot = -q2, -dot
    if 1.0 - dot > 0.001:
        theta = np.arccos(dot)
        s = np.sin(theta)
        return (np.sin((1.0 - t) * theta) / s) * q1 + (np.sin(t * theta) / s) * q2
    return (1.0 - t) * q1 + t * q2


def _nearest(reference, q):
    """q or -q, whichever lies on the reference's side (|r + q| >= |r - q|)."""
    return -q if np.dot(reference, q) < 0.0 else q


def _control_point(prev, here, following):
    """here·exp(-(ln(here⁻¹·following) + ln(here⁻¹·prev))/4), in D3DX multiplication order."""
    inv = _inverse(here)
    tangent = _ln(qmul(inv, following)) + _ln(qmul(inv, prev))
    return qmul(here, _exp(-0.25 * tangent))


# --- the API ------------------------------------------------------------------------------
def D3DXQuaternionLength(pQ) -> float:
    """|q| (4D); 0.0 for NULL.

    FLOAT D3DXQuaternionLength(CONST D3DXQUATERNION *pQ);

    Python: returns the float, 0.0 for a None (NULL) input.
    """
    return 0.0 if pQ is None else float(f32(np.linalg.norm(_q(pQ, "pQ"))))


def D3DXQuaternionLengthSq(pQ) -> float:
    """q·q; 0.0 for NULL.

    FLOAT D3DXQuaternionLengthSq(CONST D3DXQUATERNION *pQ);

    Python: returns the float, 0.0 for a None (NULL) input.
    """
    return 0.0 if pQ is None else float(f32(np.sum(_q(pQ, "pQ") ** 2)))


def D3DXQuaternionDot(pQ1, pQ2) -> float:
    """The 4D dot product; 0.0 if either is NULL.

    FLOAT D3DXQuaternionDot(CONST D3DXQUATERNION *pQ1, CONST D3DXQUATERNION *pQ2);

    Python: returns the float, 0.0 for a None (NULL) input.
    """
    return 0.0 if is_null(pQ1, pQ2) else float(f32(np.dot(_q(pQ1, "pQ1"), _q(pQ2, "pQ2"))))


def D3DXQuaternionIdentity() -> D3DXQUATERNION:
    """(0, 0, 0, 1).

    D3DXQUATERNION* D3DXQuaternionIdentity(D3DXQUATERNION *pOut);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION.
    """
    return _out(_IDENTITY)


def D3DXQuaternionIsIdentity(pQ) -> bool:
    """True for exactly (0, 0, 0, 1); False for NULL.

    BOOL D3DXQuaternionIsIdentity(CONST D3DXQUATERNION *pQ);

    Python: returns True or False.
    """
    return False if pQ is None else bool(np.array_equal(_q(pQ, "pQ"), _IDENTITY))


def D3DXQuaternionConjugate(pQ) -> D3DXQUATERNION | None:
    """(-x, -y, -z, w).

    D3DXQUATERNION* D3DXQuaternionConjugate(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if pQ is None else _out(_q(pQ, "pQ") * (-1.0, -1.0, -1.0, 1.0))


def D3DXQuaternionToAxisAngle(pQ):
    """``(axis, angle)``: axis = (x, y, z) as stored (not normalised), angle = 2·acos(w).

    void D3DXQuaternionToAxisAngle(CONST D3DXQUATERNION *pQ, D3DXVECTOR3 *pAxis, FLOAT *pAngle);

    Python: pAxis and pAngle are returned as a tuple (axis, angle).
    """
    if pQ is None:
        return None, 0.0
    q = _q(pQ, "pQ")
    with np.errstate(invalid="ignore"):
        angle = 2.0 * np.arccos(q[3])
    return D3DXVECTOR3._wrap(q[:3]), float(f32(angle))


def D3DXQuaternionRotationMatrix(pM) -> D3DXQUATERNION | None:
    """The quaternion of the upper 3×3 (trace > 0, else the largest-diagonal branch).

    D3DXQUATERNION* D3DXQuaternionRotationMatrix(D3DXQUATERNION *pOut, CONST D3DXMATRIX *pM);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if pM is None else _out(quaternion_from_matrix(matrix(pM, "pM")))


def D3DXQuaternionRotationAxis(pV, Angle) -> D3DXQUATERNION | None:
    """(sin(Angle/2)·normalize(pV), cos(Angle/2)); a zero axis gives (0, 0, 0, cos).

    D3DXQUATERNION* D3DXQuaternionRotationAxis(D3DXQUATERNION *pOut, CONST D3DXVECTOR3 *pV,
        FLOAT Angle);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    if pV is None:
        return None
    return _out(quaternion_axis(floats(pV, 3, "pV"), scalar(Angle, "Angle")))


def D3DXQuaternionRotationYawPitchRoll(Yaw, Pitch, Roll) -> D3DXQUATERNION:
    """The quaternion of D3DXMatrixRotationYawPitchRoll (roll, then pitch, then yaw).

    D3DXQUATERNION* D3DXQuaternionRotationYawPitchRoll(D3DXQUATERNION *pOut, FLOAT Yaw,
        FLOAT Pitch, FLOAT Roll);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION.
    """
    return _out(quaternion_yaw_pitch_roll(scalar(Yaw, "Yaw"), scalar(Pitch, "Pitch"),
                                          scalar(Roll, "Roll")))


def D3DXQuaternionMultiply(pQ1, pQ2) -> D3DXQUATERNION | None:
    """The rotation q1 followed by q2: the Hamilton product q2·q1.

    D3DXQUATERNION* D3DXQuaternionMultiply(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ1,
        CONST D3DXQUATERNION *pQ2);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if is_null(pQ1, pQ2) else _out(qmul(_q(pQ1, "pQ1"), _q(pQ2, "pQ2")))


def D3DXQuaternionNormalize(pQ) -> D3DXQUATERNION | None:
    """q/|q|; the zero quaternion stays zero.

    D3DXQUATERNION* D3DXQuaternionNormalize(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    if pQ is None:
        return None
    q = _q(pQ, "pQ")
    n = np.linalg.norm(q)
    return _out(q / n if n > 0 else np.zeros(4))


def D3DXQuaternionInverse(pQ) -> D3DXQUATERNION | None:
    """conjugate(q)/|q|² (NaN for the zero quaternion).

    D3DXQUATERNION* D3DXQuaternionInverse(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if pQ is None else _out(_inverse(_q(pQ, "pQ")))


def D3DXQuaternionLn(pQ) -> D3DXQUATERNION | None:
    """The logarithm of a unit quaternion: (θ·axis, 0); (x, y, z, 0) when |w| >= 1.

    D3DXQUATERNION* D3DXQuaternionLn(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if pQ is None else _out(_ln(_q(pQ, "pQ")))


def D3DXQuaternionExp(pQ) -> D3DXQUATERNION | None:
    """exp of the pure quaternion (x, y, z): (sin θ·v/θ, cos θ) with θ = |v|; w is ignored.

    D3DXQUATERNION* D3DXQuaternionExp(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    return None if pQ is None else _out(_exp(_q(pQ, "pQ")))


def D3DXQuaternionSlerp(pQ1, pQ2, t) -> D3DXQUATERNION | None:
    """Spherical interpolation along the shorter arc; the lerp when 1 - |dot| <= 0.001.

    D3DXQUATERNION* D3DXQuaternionSlerp(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ1,
        CONST D3DXQUATERNION *pQ2, FLOAT t);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    if is_null(pQ1, pQ2):
        return None
    return _out(_slerp(_q(pQ1, "pQ1"), _q(pQ2, "pQ2"), scalar(t, "t")))


def D3DXQuaternionSquad(pQ1, pA, pB, pC, t) -> D3DXQUATERNION | None:
    """Slerp(Slerp(q1, c, t), Slerp(a, b, t), 2t(1 - t)): the spline from q1 to c.

    D3DXQUATERNION* D3DXQuaternionSquad(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ1,
        CONST D3DXQUATERNION *pA, CONST D3DXQUATERNION *pB, CONST D3DXQUATERNION *pC, FLOAT t);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    if is_null(pQ1, pA, pB, pC):
        return None
    t = scalar(t, "t")
    q1, a, b, c = _q(pQ1, "pQ1"), _q(pA, "pA"), _q(pB, "pB"), _q(pC, "pC")
    return _out(_slerp(_slerp(q1, c, t), _slerp(a, b, t), 2.0 * t * (1.0 - t)))


def D3DXQuaternionSquadSetup(pQ0, pQ1, pQ2, pQ3):
    """``(a, b, c)``: the inner control points for D3DXQuaternionSquad between q1 and q2.

    void D3DXQuaternionSquadSetup(D3DXQUATERNION *pAOut, D3DXQUATERNION *pBOut, D3DXQUATERNION *pCOut, CONST D3DXQUATERNION *pQ0, CONST D3DXQUATERNION *pQ1, CONST D3DXQUATERNION *pQ2, CONST D3DXQUATERNION *pQ3);

    Python: the three out-parameters are returned as a tuple (a, b, c).

    q0, q2 and q3 are first flipped onto the side of their predecessor (q3 against the
    flipped q2) so the curve takes the shortest path, then
    a = q1·exp(-(ln(q1⁻¹q2) + ln(q1⁻¹q0))/4), b = the same around q2, c = q2,
    with the products in D3DXQuaternionMultiply order.  (The MSDN page writes Exp(q1)
    where the inverse is meant.)  Inputs should be unit quaternions.
    """
    if is_null(pQ0, pQ1, pQ2, pQ3):
        return None, None, None
    q1 = _q(pQ1, "pQ1")
    q0 = _nearest(q1, _q(pQ0, "pQ0"))
    q2 = _nearest(q1, _q(pQ2, "pQ2"))
    q3 = _nearest(q2, _q(pQ3, "pQ3"))
    return (_out(_control_point(q0, q1, q2)), _out(_control_point(q1, q2, q3)), _out(q2))


def D3DXQuaternionBaryCentric(pQ1, pQ2, pQ3, f, g) -> D3DXQUATERNION | None:
    """Slerp(Slerp(q1, q2, f + g), Slerp(q1, q3, f + g), g/(f + g)); NaN when f + g = 0.

    D3DXQUATERNION* D3DXQuaternionBaryCentric(D3DXQUATERNION *pOut, CONST D3DXQUATERNION *pQ1,
        CONST D3DXQUATERNION *pQ2, CONST D3DXQUATERNION *pQ3, FLOAT f, FLOAT g);

    Python: pOut is dropped; the result is returned as a new D3DXQUATERNION, or None when an input
    is None (D3DX returns NULL).
    """
    if is_null(pQ1, pQ2, pQ3):
        return None
    f, g = scalar(f, "f"), scalar(g, "g")
    q1, q2, q3 = _q(pQ1, "pQ1"), _q(pQ2, "pQ2"), _q(pQ3, "pQ3")
    with np.errstate(divide="ignore", invalid="ignore"):
        weight = np.float64(g) / np.float64(f + g)
    return _out(_slerp(_slerp(q1, q2, f + g), _slerp(q1, q3, f + g), weight))
