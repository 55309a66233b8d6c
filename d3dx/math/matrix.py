"""D3DXMatrix*: the matrix functions of d3dx9math.h (formulas: spec §9).

Row-vector convention: ``D3DXMatrixMultiply(A, B)`` is A·B, so A acts first, and
translation lives in _41.._43.  Every function returns a new D3DXMATRIX (the C
out-parameter); arguments are rounded to float32 on entry, the arithmetic is
float64 and the result is rounded once.

Documented differences from D3DX's own float32 evaluation:

* ``D3DXMatrixInverse`` uses the cofactor expansion in float64 (exact for small
  integer entries), so integer-valued singular matrices give a determinant of
  exactly 0, as in D3DX.  A matrix is
  singular (inverse ``None``) when its determinant rounds to 0 in float32 — also
  when it merely underflows, e.g. a uniform scale of 1e-20 (det 1e-80), which
  D3DX also rejects.  The determinant is returned as float32 (±inf if it
  overflows, e.g. for a 1e20 scale), but the inverse is computed from the exact
  float64 value, so such matrices still invert to the right numbers where a
  float32 implementation would produce inf/NaN.
* Degenerate inputs are passed through the formulas untouched, as D3DX does:
  ``D3DXMatrixLookAtLH`` with eye == at, or up parallel to the view direction,
  normalises a zero vector to zero and returns a matrix with zero rows; the
  projections with zn == zf or a zero width divide by zero (±inf/NaN entries).
"""

from __future__ import annotations

import numpy as np

from pyd3d9.errors import InvalidCallError

from ._args import f32, floats, is_null, matrix, scalar
from ._rotation import matrix_from_quaternion, quaternion_from_matrix
from .types import D3DXMATRIX, D3DXQUATERNION, D3DXVECTOR3

__all__ = [
    "D3DXMatrixIdentity", "D3DXMatrixIsIdentity", "D3DXMatrixDeterminant", "D3DXMatrixDecompose",
    "D3DXMatrixTranspose", "D3DXMatrixMultiply", "D3DXMatrixMultiplyTranspose",
    "D3DXMatrixInverse", "D3DXMatrixScaling", "D3DXMatrixTranslation", "D3DXMatrixRotationX",
    "D3DXMatrixRotationY", "D3DXMatrixRotationZ", "D3DXMatrixRotationAxis",
    "D3DXMatrixRotationQuaternion", "D3DXMatrixRotationYawPitchRoll", "D3DXMatrixTransformation",
    "D3DXMatrixTransformation2D", "D3DXMatrixAffineTransformation",
    "D3DXMatrixAffineTransformation2D", "D3DXMatrixLookAtLH", "D3DXMatrixLookAtRH",
    "D3DXMatrixPerspectiveLH", "D3DXMatrixPerspectiveRH", "D3DXMatrixPerspectiveFovLH",
    "D3DXMatrixPerspectiveFovRH", "D3DXMatrixPerspectiveOffCenterLH",
    "D3DXMatrixPerspectiveOffCenterRH", "D3DXMatrixOrthoLH", "D3DXMatrixOrthoRH",
    "D3DXMatrixOrthoOffCenterLH", "D3DXMatrixOrthoOffCenterRH", "D3DXMatrixShadow",
    "D3DXMatrixReflect",
]


def _out(m: np.ndarray) -> D3DXMATRIX:
    with np.errstate(all="ignore"):
        return D3DXMATRIX._wrap(m)


# --- kernels (float64 4×4) ----------------------------------------------------------------
def _cofactor_inverse(a: np.ndarray):
    """(adjugate, determinant) by the Laplace expansion over complementary 2×2 minors."""
    s0 = a[0, 0] * a[1, 1] - a[1, 0] * a[0, 1]
    s1 = a[0, 0] * a[1, 2] - a[1, 0] * a[0, 2]
    s2 = a[0, 0] * a[1, 3] - a[1, 0] * a[0, 3]
    s3 = a[0, 1] * a[1, 2] - a[1, 1] * a[0, 2]
    s4 = a[0, 1] * a[1, 3] - a[1, 1] * a[0, 3]
    s5 = a[0, 2] * a[1, 3] - a[1, 2] * a[0, 3]
    c0 = a[2, 0] * a[3, 1] - a[3, 0] * a[2, 1]
    c1 = a[2, 0] * a[3, 2] - a[3, 0] * a[2, 2]
    c2 = a[2, 0] * a[3, 3] - a[3, 0] * a[2, 3]
    c3 = a[2, 1] * a[3, 2] - a[3, 1] * a[2, 2]
    c4 = a[2, 1] * a[3, 3] - a[3, 1] * a[2, 3]
    c5 = a[2, 2] * a[3, 3] - a[3, 2] * a[2, 3]
    det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0
    adj = np.array([
        [a[1, 1] * c5 - a[1, 2] * c4 + a[1, 3] * c3, -a[0, 1] * c5 + a[0, 2] * c4 - a[0, 3] * c3,
         a[3, 1] * s5 - a[3, 2] * s4 + a[3, 3] * s3, -a[2, 1] * s5 + a[2, 2] * s4 - a[2, 3] * s3],
        [-a[1, 0] * c5 + a[1, 2] * c2 - a[1, 3] * c1, a[0, 0] * c5 - a[0, 2] * c2 + a[0, 3] * c1,
         -a[3, 0] * s5 + a[3, 2] * s2 - a[3, 3] * s1, a[2, 0] * s5 - a[2, 2] * s2 + a[2, 3] * s1],
        [a[1, 0] * c4 - a[1, 1] * c2 + a[1, 3] * c0, -a[0, 0] * c4 + a[0, 1] * c2 - a[0, 3] * c0,
         a[3, 0] * s4 - a[3, 1] * s2 + a[3, 3] * s0, -a[2, 0] * s4 + a[2, 1] * s2 - a[2, 3] * s0],
        [-a[1, 0] * c3 + a[1, 1] * c1 - a[1, 2] * c0, a[0, 0] * c3 - a[0, 1] * c1 + a[0, 2] * c0,
         -a[3, 0] * s3 + a[3, 1] * s1 - a[3, 2] * s0, a[2, 0] * s3 - a[2, 1] * s1 + a[2, 2] * s0],
    ])
    return adj, det


def inverse_or_none(a: np.ndarray):
    """(inverse or None, float32 determinant): None when the determinant rounds to 0."""
    adj, det = _cofactor_inverse(a)
    det32 = float(f32(det))
    if det32 == 0.0:
        return None, det32
    return adj / det, det32


def _translation(t) -> np.ndarray:
    m = np.eye(4)
    m[3, :3] = t
    return m


def _scaling(s) -> np.ndarray:
    return np.diag([s[0], s[1], s[2], 1.0])


def rotation_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.eye(4)
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, s, -s, c
    return m


def rotation_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.eye(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, -s, s, c
    return m


def rotation_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.eye(4)
    m[0, 0], m[0, 1], m[1, 0], m[1, 1] = c, s, -s, c
    return m


def rotation_axis(axis: np.ndarray, a: float) -> np.ndarray:
    """Rotation by ``a`` about normalize(axis) (a zero axis leaves cos(a) on the diagonal)."""
    n = np.linalg.norm(axis)
    x, y, z = axis / n if n > 0 else np.zeros(3)
    c, s = np.cos(a), np.sin(a)
    t = 1.0 - c
    m = np.eye(4)
    m[0, :3] = (t * x * x + c, t * x * y + s * z, t * x * z - s * y)
    m[1, :3] = (t * x * y - s * z, t * y * y + c, t * y * z + s * x)
    m[2, :3] = (t * x * z + s * y, t * y * z - s * x, t * z * z + c)
    return m


def yaw_pitch_roll(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """RotZ(roll)·RotX(pitch)·RotY(yaw): roll first, then pitch, then yaw."""
    return rotation_z(roll) @ rotation_x(pitch) @ rotation_y(yaw)


def _inverse_rotation(r: np.ndarray) -> np.ndarray:
    """R⁻¹ for the scaling rotation of D3DXMatrixTransformation.

    For a unit quaternion's matrix this is the transpose; a non-unit quaternion is
    not normalised (spec §12 item 20), so the true inverse is used, and the
    transpose only if that matrix is singular.
    """
    inv, _ = inverse_or_none(r)
    return r.T if inv is None else inv


def transformation(sc, sq, s, rc, rq, t) -> np.ndarray:
    """T(-sc)·R(sq)⁻¹·S·R(sq)·T(sc - rc)·R(rq)·T(rc + t) (float64 arguments, none NULL)."""
    r_sq = matrix_from_quaternion(sq)
    return (_translation(-sc) @ _inverse_rotation(r_sq) @ _scaling(s) @ r_sq
            @ _translation(sc - rc) @ matrix_from_quaternion(rq) @ _translation(rc + t))


def _plane_unit(plane: np.ndarray) -> np.ndarray:
    """The plane divided by |(a, b, c)| (the zero normal stays zero)."""
    n = np.linalg.norm(plane[:3])
    return plane / n if n > 0 else np.zeros(4)


def _z_quaternion(angle: float) -> np.ndarray:
    return np.array([0.0, 0.0, np.sin(angle / 2), np.cos(angle / 2)])


def _opt(obj, k: int, name: str, default) -> np.ndarray:
    """An optional pointer argument: NULL means ``default``."""
    return np.asarray(default, dtype=np.float64) if obj is None else floats(obj, k, name)


_NO_ROTATION = (0.0, 0.0, 0.0, 1.0)


# --- the API ------------------------------------------------------------------------------
def D3DXMatrixIdentity() -> D3DXMATRIX:
    """The identity matrix.

    D3DXMATRIX* D3DXMatrixIdentity(D3DXMATRIX *pOut);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(np.eye(4))


def D3DXMatrixIsIdentity(pM) -> bool:
    """True when every element equals the identity's exactly; False for NULL.

    BOOL D3DXMatrixIsIdentity(CONST D3DXMATRIX *pM);

    Python: returns True or False.
    """
    return False if pM is None else bool(np.array_equal(matrix(pM, "pM"), np.eye(4)))


def D3DXMatrixDeterminant(pM) -> float:
    """The determinant (cofactor expansion), as a float32 value.

    FLOAT D3DXMatrixDeterminant(CONST D3DXMATRIX *pM);

    Python: returns the float.
    """
    return float(f32(_cofactor_inverse(matrix(pM, "pM"))[1]))


def D3DXMatrixInverse(pM):
    """``(inverse, determinant)``; the inverse is None when the matrix is singular (D3DX: NULL).

    D3DXMATRIX* D3DXMatrixInverse(D3DXMATRIX *pOut, FLOAT *pDeterminant, CONST D3DXMATRIX *pM);

    Python: pOut and pDeterminant are returned as a tuple (inverse, determinant); inverse is None
    where D3DX returns NULL (a singular matrix).
    """
    if pM is None:
        return None, 0.0
    inv, det = inverse_or_none(matrix(pM, "pM"))
    return (None if inv is None else _out(inv)), det


def D3DXMatrixTranspose(pM) -> D3DXMATRIX | None:
    """Mᵀ.

    D3DXMATRIX* D3DXMatrixTranspose(D3DXMATRIX *pOut, CONST D3DXMATRIX *pM);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return None if pM is None else _out(matrix(pM, "pM").T)


def D3DXMatrixMultiply(pM1, pM2) -> D3DXMATRIX | None:
    """M1·M2: M1 is applied first.

    D3DXMATRIX* D3DXMatrixMultiply(D3DXMATRIX *pOut, CONST D3DXMATRIX *pM1, CONST D3DXMATRIX *pM2);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pM1, pM2) else _out(matrix(pM1, "pM1") @ matrix(pM2, "pM2"))


def D3DXMatrixMultiplyTranspose(pM1, pM2) -> D3DXMATRIX | None:
    """(M1·M2)ᵀ, the form shader constants often want.

    D3DXMATRIX* D3DXMatrixMultiplyTranspose(D3DXMATRIX *pOut, CONST D3DXMATRIX *pM1,
        CONST D3DXMATRIX *pM2);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return None if is_null(pM1, pM2) else _out((matrix(pM1, "pM1") @ matrix(pM2, "pM2")).T)


def D3DXMatrixDecompose(pM):
    """``(scale, rotation, translation)`` of an affine matrix.

    HRESULT D3DXMatrixDecompose(D3DXVECTOR3 *pOutScale, D3DXQUATERNION *pOutRotation,
        D3DXVECTOR3 *pOutTranslation, CONST D3DXMATRIX *pM);

    Python: the three out-parameters are returned as a tuple (scale, rotation, translation) in C
    order; the HRESULT is not returned (a failure raises).

    scale = the lengths of rows 1-3, translation = row 4, rotation = the quaternion
    of the rows divided by their lengths.  A zero-length row raises InvalidCallError
    (D3DX returns D3DERR_INVALIDCALL).  A mirroring matrix (negative determinant)
    is not detected, as in D3DX: its scale stays positive and its "rotation" comes
    from a reflection.
    """
    m = matrix(pM, "pM")
    scale = np.linalg.norm(m[:3, :3], axis=1)
    if np.any(f32(scale) == 0.0):
        raise InvalidCallError("D3DXMatrixDecompose: pM has a zero-length row 1-3 "
                               "(zero scale), which has no rotation")
    rot = quaternion_from_matrix(m[:3, :3] / scale[:, None])
    return D3DXVECTOR3._wrap(scale), D3DXQUATERNION._wrap(rot), D3DXVECTOR3._wrap(m[3, :3])


def D3DXMatrixScaling(sx, sy, sz) -> D3DXMATRIX:
    """diag(sx, sy, sz, 1).

    D3DXMATRIX* D3DXMatrixScaling(D3DXMATRIX *pOut, FLOAT sx, FLOAT sy, FLOAT sz);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(_scaling([scalar(sx, "sx"), scalar(sy, "sy"), scalar(sz, "sz")]))


def D3DXMatrixTranslation(x, y, z) -> D3DXMATRIX:
    """The identity with (x, y, z) in row 4.

    D3DXMATRIX* D3DXMatrixTranslation(D3DXMATRIX *pOut, FLOAT x, FLOAT y, FLOAT z);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(_translation([scalar(x, "x"), scalar(y, "y"), scalar(z, "z")]))


def D3DXMatrixRotationX(Angle) -> D3DXMATRIX:
    """Rotation about x: _22 = c, _23 = s, _32 = -s, _33 = c.

    D3DXMATRIX* D3DXMatrixRotationX(D3DXMATRIX *pOut, FLOAT Angle);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(rotation_x(scalar(Angle, "Angle")))


def D3DXMatrixRotationY(Angle) -> D3DXMATRIX:
    """Rotation about y: _11 = c, _13 = -s, _31 = s, _33 = c.

    D3DXMATRIX* D3DXMatrixRotationY(D3DXMATRIX *pOut, FLOAT Angle);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(rotation_y(scalar(Angle, "Angle")))


def D3DXMatrixRotationZ(Angle) -> D3DXMATRIX:
    """Rotation about z: _11 = c, _12 = s, _21 = -s, _22 = c.

    D3DXMATRIX* D3DXMatrixRotationZ(D3DXMATRIX *pOut, FLOAT Angle);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(rotation_z(scalar(Angle, "Angle")))


def D3DXMatrixRotationAxis(pV, Angle) -> D3DXMATRIX | None:
    """Rotation by Angle about the normalised axis pV.

    D3DXMATRIX* D3DXMatrixRotationAxis(D3DXMATRIX *pOut, CONST D3DXVECTOR3 *pV, FLOAT Angle);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return None if pV is None else _out(rotation_axis(floats(pV, 3, "pV"), scalar(Angle, "Angle")))


def D3DXMatrixRotationQuaternion(pQ) -> D3DXMATRIX | None:
    """The matrix of the quaternion, not normalised (spec §12 item 20).

    D3DXMATRIX* D3DXMatrixRotationQuaternion(D3DXMATRIX *pOut, CONST D3DXQUATERNION *pQ);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return None if pQ is None else _out(matrix_from_quaternion(floats(pQ, 4, "pQ")))


def D3DXMatrixRotationYawPitchRoll(Yaw, Pitch, Roll) -> D3DXMATRIX:
    """RotZ(Roll)·RotX(Pitch)·RotY(Yaw).  At Pitch = ±π/2 (gimbal lock) yaw and roll both turn
    about the same world axis; the matrix is still exact.

    D3DXMATRIX* D3DXMatrixRotationYawPitchRoll(D3DXMATRIX *pOut, FLOAT Yaw, FLOAT Pitch,
        FLOAT Roll);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _out(yaw_pitch_roll(scalar(Yaw, "Yaw"), scalar(Pitch, "Pitch"), scalar(Roll, "Roll")))


def D3DXMatrixTransformation(pScalingCenter, pScalingRotation, pScaling, pRotationCenter,
                             pRotation, pTranslation) -> D3DXMATRIX:
    """Scale about a centre along rotated axes, rotate about a centre, translate.

    D3DXMATRIX* D3DXMatrixTransformation(D3DXMATRIX *pOut, CONST D3DXVECTOR3 *pScalingCenter,
        CONST D3DXQUATERNION *pScalingRotation, CONST D3DXVECTOR3 *pScaling,
        CONST D3DXVECTOR3 *pRotationCenter, CONST D3DXQUATERNION *pRotation,
        CONST D3DXVECTOR3 *pTranslation);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.

    ``T(-sc)·R(sq)⁻¹·S·R(sq)·T(sc - rc)·R(r)·T(rc + t)``; any NULL argument is the
    identity part (zero centre, no rotation, unit scale, no translation).  The
    quaternions are not normalised.
    """
    return _out(transformation(_opt(pScalingCenter, 3, "pScalingCenter", (0, 0, 0)),
                               _opt(pScalingRotation, 4, "pScalingRotation", _NO_ROTATION),
                               _opt(pScaling, 3, "pScaling", (1, 1, 1)),
                               _opt(pRotationCenter, 3, "pRotationCenter", (0, 0, 0)),
                               _opt(pRotation, 4, "pRotation", _NO_ROTATION),
                               _opt(pTranslation, 3, "pTranslation", (0, 0, 0))))


def D3DXMatrixTransformation2D(pScalingCenter, ScalingRotation, pScaling, pRotationCenter,
                               Rotation, pTranslation) -> D3DXMATRIX:
    """D3DXMatrixTransformation in the xy plane: 2D centres, scale and translation, angles about z.

    D3DXMATRIX* D3DXMatrixTransformation2D(D3DXMATRIX *pOut, CONST D3DXVECTOR2 *pScalingCenter,
        FLOAT ScalingRotation, CONST D3DXVECTOR2 *pScaling, CONST D3DXVECTOR2 *pRotationCenter,
        FLOAT Rotation, CONST D3DXVECTOR2 *pTranslation);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    def xyz(obj, name, default):
        return np.append(_opt(obj, 2, name, default), 0.0)

    scaling = np.append(_opt(pScaling, 2, "pScaling", (1, 1)), 1.0)
    return _out(transformation(xyz(pScalingCenter, "pScalingCenter", (0, 0)),
                               _z_quaternion(scalar(ScalingRotation, "ScalingRotation")),
                               scaling,
                               xyz(pRotationCenter, "pRotationCenter", (0, 0)),
                               _z_quaternion(scalar(Rotation, "Rotation")),
                               xyz(pTranslation, "pTranslation", (0, 0))))


def D3DXMatrixAffineTransformation(Scaling, pRotationCenter, pRotation,
                                   pTranslation) -> D3DXMATRIX:
    """``S·T(-rc)·R(q)·T(rc)·T(t)`` with a uniform scale; NULL parts are the identity.

    D3DXMATRIX* D3DXMatrixAffineTransformation(D3DXMATRIX *pOut, FLOAT Scaling,
        CONST D3DXVECTOR3 *pRotationCenter, CONST D3DXQUATERNION *pRotation,
        CONST D3DXVECTOR3 *pTranslation);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    s = scalar(Scaling, "Scaling")
    rc = _opt(pRotationCenter, 3, "pRotationCenter", (0, 0, 0))
    q = _opt(pRotation, 4, "pRotation", _NO_ROTATION)
    t = _opt(pTranslation, 3, "pTranslation", (0, 0, 0))
    return _out(_scaling((s, s, s)) @ _translation(-rc) @ matrix_from_quaternion(q)
                @ _translation(rc + t))


def D3DXMatrixAffineTransformation2D(Scaling, pRotationCenter, Rotation,
                                     pTranslation) -> D3DXMATRIX:
    """The 2D affine transformation: uniform xy scale, rotation about z around a 2D centre.

    D3DXMATRIX* D3DXMatrixAffineTransformation2D(D3DXMATRIX *pOut, FLOAT Scaling,
        CONST D3DXVECTOR2 *pRotationCenter, FLOAT Rotation, CONST D3DXVECTOR2 *pTranslation);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    s = scalar(Scaling, "Scaling")
    rc = np.append(_opt(pRotationCenter, 2, "pRotationCenter", (0, 0)), 0.0)
    t = np.append(_opt(pTranslation, 2, "pTranslation", (0, 0)), 0.0)
    return _out(_scaling((s, s, 1.0)) @ _translation(-rc)
                @ rotation_z(scalar(Rotation, "Rotation")) @ _translation(rc + t))


def _look_at(pEye, pAt, pUp, right_handed: bool) -> D3DXMATRIX | None:
    if is_null(pEye, pAt, pUp):
        return None
    eye, at, up = floats(pEye, 3, "pEye"), floats(pAt, 3, "pAt"), floats(pUp, 3, "pUp")

    def unit(v):
        n = np.linalg.norm(v)
        return v / n if n > 0 else np.zeros(3)

    z = unit(at - eye)
    x = unit(np.cross(up, z))
    y = np.cross(z, x)
    if right_handed:
        x, z = -x, -z
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    m[3, :3] = (-x @ eye, -y @ eye, -z @ eye)
    return _out(m)


def D3DXMatrixLookAtLH(pEye, pAt, pUp) -> D3DXMATRIX | None:
    """Left-handed view: z = norm(at - eye), x = norm(up × z), y = z × x.

    D3DXMATRIX* D3DXMatrixLookAtLH(D3DXMATRIX *pOut, CONST D3DXVECTOR3 *pEye,
        CONST D3DXVECTOR3 *pAt, CONST D3DXVECTOR3 *pUp);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return _look_at(pEye, pAt, pUp, right_handed=False)


def D3DXMatrixLookAtRH(pEye, pAt, pUp) -> D3DXMATRIX | None:
    """Right-handed view: the LH matrix with the x and z columns negated.

    D3DXMATRIX* D3DXMatrixLookAtRH(D3DXMATRIX *pOut, CONST D3DXVECTOR3 *pEye,
        CONST D3DXVECTOR3 *pAt, CONST D3DXVECTOR3 *pUp);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    return _look_at(pEye, pAt, pUp, right_handed=True)


def _projection(xs, ys, x_off, y_off, zn, zf, right_handed: bool, perspective: bool):
    """The shared layout of the eight projection matrices (spec §9).

    The off-centre terms are a shear in row 3 for perspective (applied before the
    divide by w) and a shift in row 4 for orthographic projections.
    """
    zn, zf = np.float64(zn), np.float64(zf)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = xs, ys
    sign = -1.0 if right_handed else 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        if perspective:
            m[2, 0], m[2, 1] = x_off, y_off
            m[2, 2], m[2, 3], m[3, 2] = sign * zf / (zf - zn), sign, zn * zf / (zn - zf)
        else:
            m[3, 0], m[3, 1] = x_off, y_off
            m[2, 2], m[3, 2], m[3, 3] = sign / (zf - zn), zn / (zn - zf), 1.0
    return _out(m)


def _floats(*pairs):
    return [scalar(value, name) for value, name in pairs]


def _div(a, b):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.float64(a) / np.float64(b)


def _perspective(w, h, zn, zf, rh):
    w, h, zn, zf = _floats((w, "w"), (h, "h"), (zn, "zn"), (zf, "zf"))
    return _projection(_div(2 * zn, w), _div(2 * zn, h), 0.0, 0.0, zn, zf, rh, True)


def D3DXMatrixPerspectiveLH(w, h, zn, zf) -> D3DXMATRIX:
    """Left-handed perspective for a view volume w × h at the near plane.

    D3DXMATRIX* D3DXMatrixPerspectiveLH(D3DXMATRIX *pOut, FLOAT w, FLOAT h, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _perspective(w, h, zn, zf, False)


def D3DXMatrixPerspectiveRH(w, h, zn, zf) -> D3DXMATRIX:
    """Right-handed perspective: _33 = zf/(zn - zf), _34 = -1.

    D3DXMATRIX* D3DXMatrixPerspectiveRH(D3DXMATRIX *pOut, FLOAT w, FLOAT h, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _perspective(w, h, zn, zf, True)


def _perspective_fov(fovy, aspect, zn, zf, rh):
    fovy, aspect, zn, zf = _floats((fovy, "fovy"), (aspect, "Aspect"), (zn, "zn"), (zf, "zf"))
    ys = _div(1.0, np.tan(fovy / 2))
    return _projection(_div(ys, aspect), ys, 0.0, 0.0, zn, zf, rh, True)


def D3DXMatrixPerspectiveFovLH(fovy, Aspect, zn, zf) -> D3DXMATRIX:
    """Left-handed perspective from a vertical field of view: yS = cot(fovy/2), xS = yS/Aspect.

    D3DXMATRIX* D3DXMatrixPerspectiveFovLH(D3DXMATRIX *pOut, FLOAT fovy, FLOAT Aspect, FLOAT zn,
        FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _perspective_fov(fovy, Aspect, zn, zf, False)


def D3DXMatrixPerspectiveFovRH(fovy, Aspect, zn, zf) -> D3DXMATRIX:
    """Right-handed perspective from a vertical field of view.

    D3DXMATRIX* D3DXMatrixPerspectiveFovRH(D3DXMATRIX *pOut, FLOAT fovy, FLOAT Aspect, FLOAT zn,
        FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _perspective_fov(fovy, Aspect, zn, zf, True)


def _off_center(l, r, b, t, zn, zf, rh, perspective):
    l, r, b, t, zn, zf = _floats((l, "l"), (r, "r"), (b, "b"), (t, "t"), (zn, "zn"), (zf, "zf"))
    if perspective:
        sign = 1.0 if rh else -1.0      # LH: (l + r)/(l - r); RH: (l + r)/(r - l)
        return _projection(_div(2 * zn, r - l), _div(2 * zn, t - b), sign * _div(l + r, r - l),
                           sign * _div(t + b, t - b), zn, zf, rh, True)
    return _projection(_div(2.0, r - l), _div(2.0, t - b), _div(l + r, l - r),
                       _div(t + b, b - t), zn, zf, rh, False)


def D3DXMatrixPerspectiveOffCenterLH(l, r, b, t, zn, zf) -> D3DXMATRIX:
    """Left-handed perspective for the near-plane window [l, r] × [b, t].

    D3DXMATRIX* D3DXMatrixPerspectiveOffCenterLH(D3DXMATRIX *pOut, FLOAT l, FLOAT r, FLOAT b,
        FLOAT t, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _off_center(l, r, b, t, zn, zf, False, True)


def D3DXMatrixPerspectiveOffCenterRH(l, r, b, t, zn, zf) -> D3DXMATRIX:
    """Right-handed off-centre perspective.

    D3DXMATRIX* D3DXMatrixPerspectiveOffCenterRH(D3DXMATRIX *pOut, FLOAT l, FLOAT r, FLOAT b,
        FLOAT t, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _off_center(l, r, b, t, zn, zf, True, True)


def _ortho(w, h, zn, zf, rh):
    w, h, zn, zf = _floats((w, "w"), (h, "h"), (zn, "zn"), (zf, "zf"))
    return _projection(_div(2.0, w), _div(2.0, h), 0.0, 0.0, zn, zf, rh, False)


def D3DXMatrixOrthoLH(w, h, zn, zf) -> D3DXMATRIX:
    """Left-handed orthographic: _11 = 2/w, _22 = 2/h, _33 = 1/(zf - zn), _43 = zn/(zn - zf).

    D3DXMATRIX* D3DXMatrixOrthoLH(D3DXMATRIX *pOut, FLOAT w, FLOAT h, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _ortho(w, h, zn, zf, False)


def D3DXMatrixOrthoRH(w, h, zn, zf) -> D3DXMATRIX:
    """Right-handed orthographic: _33 = 1/(zn - zf).

    D3DXMATRIX* D3DXMatrixOrthoRH(D3DXMATRIX *pOut, FLOAT w, FLOAT h, FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _ortho(w, h, zn, zf, True)


def D3DXMatrixOrthoOffCenterLH(l, r, b, t, zn, zf) -> D3DXMATRIX:
    """Left-handed orthographic for the box [l, r] × [b, t] × [zn, zf].

    D3DXMATRIX* D3DXMatrixOrthoOffCenterLH(D3DXMATRIX *pOut, FLOAT l, FLOAT r, FLOAT b, FLOAT t,
        FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _off_center(l, r, b, t, zn, zf, False, False)


def D3DXMatrixOrthoOffCenterRH(l, r, b, t, zn, zf) -> D3DXMATRIX:
    """Right-handed off-centre orthographic.

    D3DXMATRIX* D3DXMatrixOrthoOffCenterRH(D3DXMATRIX *pOut, FLOAT l, FLOAT r, FLOAT b, FLOAT t,
        FLOAT zn, FLOAT zf);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX.
    """
    return _off_center(l, r, b, t, zn, zf, True, False)


def D3DXMatrixShadow(pLight, pPlane) -> D3DXMATRIX | None:
    """Flattens geometry onto the plane as seen from the light (L.w = 0: directional).

    D3DXMATRIX* D3DXMatrixShadow(D3DXMATRIX *pOut, CONST D3DXVECTOR4 *pLight,
        CONST D3DXPLANE *pPlane);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).

    With P the plane normalised by |abc| and d = P·L, M[i][j] = d·δij - P[i]·L[j].
    """
    if is_null(pLight, pPlane):
        return None
    light, plane = floats(pLight, 4, "pLight"), _plane_unit(floats(pPlane, 4, "pPlane"))
    return _out(plane @ light * np.eye(4) - np.outer(plane, light))


def D3DXMatrixReflect(pPlane) -> D3DXMATRIX | None:
    """Mirror in the plane: I - 2·n·nᵀ above, -2d·n in row 4 (plane normalised first).

    D3DXMATRIX* D3DXMatrixReflect(D3DXMATRIX *pOut, CONST D3DXPLANE *pPlane);

    Python: pOut is dropped; the result is returned as a new D3DXMATRIX, or None when an input is
    None (D3DX returns NULL).
    """
    if pPlane is None:
        return None
    plane = _plane_unit(floats(pPlane, 4, "pPlane"))
    m = np.eye(4)
    m[:3, :3] -= 2.0 * np.outer(plane[:3], plane[:3])
    m[3, :3] = -2.0 * plane[3] * plane[:3]
    return _out(m)
