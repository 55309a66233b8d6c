"""D3DXMatrix*: Windows' results, independent float64 constructions and the edge cases."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from d3dx.math import *
from pyd3d9.errors import InvalidCallError

MAT = D3DXMATRIX(10, 5, 7, 8, 11, 20, 16, 33, 19, -21, 30, 43, 2, 3, -4, -40)
MAT2 = D3DXMATRIX(1, 5, -8, -4, 2, 6, -7, -3, 3, 7, -6, -2, 4, 8, -5, -1)
PLANE = D3DXPLANE(-3, -1, 4, 7)
Q = D3DXQUATERNION(1, -4, 7, -11)
R = D3DXQUATERNION(0.87, 0.65, 0.43, 0.21)
AT, AXIS = D3DXVECTOR3(-2, 13, -9), D3DXVECTOR3(1, -3, 7)
EYE, LAST = D3DXVECTOR3(8, -5, 5.75), D3DXVECTOR3(9.7, -8.6, 1.3)
ANGLE = D3DX_PI / 3


def close(got, want, rtol=1e-5, atol=1e-5):
    np.testing.assert_allclose(np.asarray(got, dtype=np.float64), np.asarray(want, np.float64),
                               rtol=rtol, atol=atol)


def rows(*values):
    return np.array(values, dtype=np.float64).reshape(4, 4)


# --- values measured on Windows -----------------------------------------------------------
def test_basic_windows_values():
    assert D3DXMatrixDeterminant(MAT) == -147888.0
    close(D3DXMatrixMultiply(MAT, MAT2), rows(73, 193, -197, -77, 231, 551, -489, -169,
                                              239, 523, -400, -116, -164, -320, 187, 31))
    close(D3DXMatrixMultiplyTranspose(MAT, MAT2), np.asarray(D3DXMatrixMultiply(MAT, MAT2)).T)
    close(D3DXMatrixTranspose(MAT), np.asarray(MAT).T)
    close(D3DXMatrixScaling(0.69, 0.53, 4.11), np.diag([0.69, 0.53, 4.11, 1]), rtol=1e-7)
    close(D3DXMatrixTranslation(0.69, 0.53, 4.11)[12:15], (0.69, 0.53, 4.11), rtol=1e-7)
    inv, det = D3DXMatrixInverse(MAT)
    assert det == -147888.0
    close(inv, rows(16067 / 73944, -10165 / 147888, -2729 / 147888, -1631 / 49296,
                    -565 / 36972, 2723 / 73944, -1073 / 73944, 289 / 24648,
                    -389 / 2054, 337 / 4108, 181 / 4108, 317 / 4108,
                    163 / 5688, -101 / 11376, -73 / 11376, -127 / 3792), rtol=1e-6)


def test_singular_inverse_is_none_with_its_determinant():
    assert D3DXMatrixInverse(MAT2) == (None, 0.0)
    assert D3DXMatrixInverse(D3DXMATRIX(*range(16))) == (None, 0.0)
    assert D3DXMatrixInverse(None) == (None, 0.0)


def test_rotations_windows_values():
    h = np.sqrt(3) / 2
    close(D3DXMatrixRotationX(ANGLE), rows(1, 0, 0, 0, 0, .5, h, 0, 0, -h, .5, 0, 0, 0, 0, 1))
    close(D3DXMatrixRotationY(ANGLE), rows(.5, 0, -h, 0, 0, 1, 0, 0, h, 0, .5, 0, 0, 0, 0, 1))
    close(D3DXMatrixRotationZ(ANGLE), rows(.5, h, 0, 0, -h, .5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1))
    close(D3DXMatrixRotationAxis(AXIS, ANGLE)[:12],
          (0.508475, 0.763805, 0.397563, 0, -0.814652, 0.576271, -0.065219, 0,
           -0.278919, -0.290713, 0.915254, 0))
    close(D3DXMatrixRotationQuaternion(Q)[:12],
          (-129, -162, -74, 0, 146, -99, -78, 0, 102, -34, -33, 0))
    close(D3DXMatrixRotationYawPitchRoll(3 * ANGLE / 5, ANGLE, 3 * ANGLE / 17)[:12],
          (0.888777, 0.091875, -0.449037, 0, 0.351713, 0.491487, 0.796705, 0,
           0.293893, -0.866025, 0.404509, 0))


def test_view_and_projection_windows_values():
    close(D3DXMatrixLookAtLH(EYE, AT, AXIS),
          rows(-0.822465, -0.409489, -0.394803, 0, -0.555856, 0.431286, 0.710645, 0,
               -0.120729, 0.803935, -0.582335, 0, 4.494634, 0.809719, 10.060076, 1))
    close(D3DXMatrixLookAtRH(EYE, AT, AXIS),
          rows(0.822465, -0.409489, 0.394803, 0, 0.555856, 0.431286, -0.710645, 0,
               0.120729, 0.803935, 0.582335, 0, -4.494634, 0.809719, -10.060076, 1))
    close(D3DXMatrixOrthoLH(2.5, 7.4, -3.2, -9.8),
          rows(0.8, 0, 0, 0, 0, 0.270270, 0, 0, 0, 0, -0.151515, 0, 0, 0, -0.484848, 1))
    close(D3DXMatrixOrthoRH(2.5, 7.4, -3.2, -9.8),
          rows(0.8, 0, 0, 0, 0, 0.270270, 0, 0, 0, 0, 0.151515, 0, 0, 0, -0.484848, 1))
    lh = D3DXMatrixOrthoOffCenterLH(0.2, 0.75, -2.4, 8.7, 9.3, -12.6)
    close(lh, rows(3.636364, 0, 0, 0, 0, 0.180180, 0, 0, 0, 0, -0.045662, 0,
                   -1.727272, -0.567568, 0.424658, 1))
    rh = np.asarray(D3DXMatrixOrthoOffCenterRH(0.2, 0.75, -2.4, 8.7, 9.3, -12.6))
    close(rh[2, 2], 0.045662)
    close(np.delete(rh.ravel(), 10), np.delete(np.asarray(lh).ravel(), 10))
    close(D3DXMatrixPerspectiveFovLH(0.2, 0.75, -2.4, 8.7),
          rows(13.288858, 0, 0, 0, 0, 9.966644, 0, 0, 0, 0, 0.783784, 1, 0, 0, 1.881081, 0))
    close(D3DXMatrixPerspectiveFovRH(0.2, 0.75, -2.4, 8.7),
          rows(13.288858, 0, 0, 0, 0, 9.966644, 0, 0, 0, 0, -0.783784, -1, 0, 0, 1.881081, 0))
    close(D3DXMatrixPerspectiveLH(0.2, 0.75, -2.4, 8.7),
          rows(-24, 0, 0, 0, 0, -6.4, 0, 0, 0, 0, 0.783784, 1, 0, 0, 1.881081, 0))
    close(D3DXMatrixPerspectiveRH(0.2, 0.75, -2.4, 8.7),
          rows(-24, 0, 0, 0, 0, -6.4, 0, 0, 0, 0, -0.783784, -1, 0, 0, 1.881081, 0))
    close(D3DXMatrixPerspectiveOffCenterLH(0.2, 0.75, -2.4, 8.7, 3.2, -16.9),
          rows(11.636364, 0, 0, 0, 0, 0.576577, 0, 0, -1.727273, -0.567568, 0.840796, 1,
               0, 0, -2.690547, 0))
    close(D3DXMatrixPerspectiveOffCenterRH(0.2, 0.75, -2.4, 8.7, 3.2, -16.9),
          rows(11.636364, 0, 0, 0, 0, 0.576577, 0, 0, 1.727273, 0.567568, -0.840796, -1,
               0, 0, -2.690547, 0))


def test_reflect_shadow_windows_values():
    close(D3DXMatrixReflect(PLANE),
          rows(0.307692, -0.230769, 0.923077, 0, -0.230769, 0.923077, 0.307693, 0,
               0.923077, 0.307693, -0.230769, 0, 1.615385, 0.538462, -2.153846, 1))
    close(D3DXMatrixShadow(D3DXVECTOR4(9.6, 8.5, 7.4, 6.3), PLANE),
          rows(12.786773, 5.000961, 4.353778, 3.706595, 1.882715, 8.805615, 1.451259, 1.235532,
               -7.530860, -6.667949, 1.333590, -4.942127,
               -13.179006, -11.668910, -10.158816, -1.510094))


def test_transformation_windows_values():
    close(D3DXMatrixTransformation(AT, Q, None, EYE, R, LAST),
          rows(-0.2148, 1.3116, 0.4752, 0, 0.9504, -0.8836, 0.9244, 0,
               1.0212, 0.1936, -1.3588, 0, 18.2985, -29.624001, 15.683499, 1))
    affine = np.asarray(D3DXMatrixAffineTransformation(3.56, AT, Q, AXIS))
    close(affine, rows(-459.239990, -576.719971, -263.440002, 0, 519.760010, -352.440002,
                       -277.679993, 0, 363.119995, -121.040001, -117.479996, 0,
                       -1239, 667, 567, 1))
    close(np.asarray(D3DXMatrixAffineTransformation(3.56, None, Q, AXIS))[3], (1, -3, 7, 1))
    c, p = D3DXVECTOR2(3, 4), D3DXVECTOR2(-6, 7)
    close(D3DXMatrixAffineTransformation2D(20, c, ANGLE, p),
          rows(10, 17.320507, 0, 0, -17.320507, 10, 0, 0, 0, 0, 1, 0, -1.035898, 6.401924, 0, 1))
    close(np.asarray(D3DXMatrixAffineTransformation2D(20, c, ANGLE, None))[3],
          (4.964102, -0.598076, 0, 1))
    close(np.asarray(D3DXMatrixAffineTransformation2D(20, None, ANGLE, p))[3], (-6, 7, 0, 1))
    close(np.asarray(D3DXMatrixAffineTransformation2D(-20, None, 5 * D3DX_PI / 4, None))[:2, :2],
          [[14.142133, 14.142133], [-14.142133, 14.142133]])
    close(D3DXMatrixTransformation2D(D3DXVECTOR2(9, -5), 5 * D3DX_PI / 4, D3DXVECTOR2(12, -3),
                                     c, ANGLE, p),
          rows(-4.245192, 7.647113, 0, 0, -0.147116, 8.745192, 0, 0, 0, 0, 1, 0,
               45.265373, -13.401899, 0, 1))
    close(D3DXMatrixTransformation2D(D3DXVECTOR2(9, -5), 5 * D3DX_PI / 4, None, None, ANGLE, p),
          rows(0.5, 0.866025, 0, 0, -0.866025, 0.5, 0, 0, 0, 0, 1, 0, -6, 7, 0, 1))
    close(D3DXMatrixTransformation2D(None, 5 * D3DX_PI / 4, None, None, ANGLE, None),
          rows(0.5, 0.866025, 0, 0, -0.866025, 0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1))
    assert D3DXMatrixIsIdentity(D3DXMatrixTransformation(None, None, None, None, None, None))


DECOMPOSE_CASES = [
    ((-0.9238790, 0.2705984, -0.2705984, 0, -0.2705984, 0.03806049, 0.9619395, 0,
      0.2705984, 0.9619395, 0.03806049, 0, -5, 0, 10, 1),
     (1, 1, 1), (0, 0.693520, 0.693520, 0.195091), (-5, 0, 10)),
    ((-2.255813, 1.302327, 1.488371, 0, 1.302324, -0.7209296, 2.604651, 0,
      1.488373, 2.60465, -0.02325551, 0, 1, 2, 3, 1),
     (3, 3, 3), (0.352180, 0.616316, 0.704361, 0), (1, 2, 3)),
    ((2.427051, 0, -1.763355, 0, 0, 3, 0, 0, 1.763355, 0, 2.427051, 0, 5, 5, 5, 1),
     (3, 3, 3), (0, 0.309017, 0, 0.951057), (5, 5, 5)),
    ((-0.9238790, 0.2705984, -0.2705984, 0, -0.5411968, 0.07612098, 1.9238790, 0,
      0.8117952, 2.8858185, 0.11418147, 0, -5, 0, 10, 1),
     (1, 2, 3), (0, 0.693520, 0.693520, 0.195091), (-5, 0, 10)),
    ((0.7156004, -0.6612288, -0.2251499, 0, -0.5098283, -0.7147621, 0.4787385, 0,
      -0.4774843, -0.2277977, -0.8485972, 0, -5, 0, 10, 1),
     (1, 1, 1), (0.905395, -0.323355, -0.194013, 0.195091), (-5, 0, 10)),
    ((0.06554436, -0.9617381, 0.2660144, 0, -0.6873012, -0.2367795, -0.6866967, 0,
      0.7234092, -0.1378230, -0.6765233, 0, -5, 0, 10, 1),
     (1, 1, 1), (0.703358, -0.586131, 0.351679, -0.195091), (-5, 0, 10)),
    ((7.121047, 5.883487, 11.81843, 0, -5.883487, -10.60660, 8.8252320, 0,
      11.81843, -8.825232, -2.727645, 0, -5, 0, 2, 1),
     (15, 15, 15), (0.768714, 0, 0.512476, 0.382684), (-5, 0, 2)),
]


@pytest.mark.parametrize("elements, scale, rotation, translation", DECOMPOSE_CASES)
def test_decompose_windows_values(elements, scale, rotation, translation):
    s, q, t = D3DXMatrixDecompose(D3DXMATRIX(*elements))
    close(s, scale, atol=1e-4)
    close(q, rotation, atol=1e-4)
    close(t, translation, atol=1e-6)


def test_decompose_zero_scale_is_invalid_call():
    m = D3DXMATRIX(0, 0, 0, 0, 4, -10.6066, 8.825232, 0, 5, -8.825232, 2.727645, 0, -5, 6, 3, 1)
    with pytest.raises(InvalidCallError, match="zero"):
        D3DXMatrixDecompose(m)


def test_is_identity():
    assert D3DXMatrixIsIdentity(D3DXMatrixIdentity())
    assert not D3DXMatrixIsIdentity(D3DXMATRIX())
    near = D3DXMatrixIdentity()
    near._11 = 1.0000001
    assert not D3DXMatrixIsIdentity(near)
    assert not D3DXMatrixIsIdentity(None)
    assert D3DXMatrixIsIdentity(np.eye(4))


# --- extremes and degenerate input --------------------------------------------------------
def test_inverse_of_huge_and_tiny_scales():
    inv, det = D3DXMatrixInverse(D3DXMatrixScaling(1e20, 1e20, 1e20))
    assert det == np.inf                                    # 1e60 does not fit a float32
    close(inv, np.diag([1e-20, 1e-20, 1e-20, 1.0]), rtol=1e-6, atol=0)
    assert D3DXMatrixInverse(D3DXMatrixScaling(1e-20, 1e-20, 1e-20)) == (None, 0.0)
    inv, det = D3DXMatrixInverse(D3DXMatrixScaling(1e-10, 1e-10, 1e-10))
    assert det == float(np.float32(1e-30)) or det == pytest.approx(1e-30, rel=1e-6)
    close(inv, np.diag([1e10, 1e10, 1e10, 1.0]), rtol=1e-6, atol=0)


def test_look_at_degenerate_gives_zero_rows():
    m = np.asarray(D3DXMatrixLookAtLH(D3DXVECTOR3(1, 2, 3), D3DXVECTOR3(1, 2, 3),
                                      D3DXVECTOR3(0, 1, 0)))
    assert np.all(m[:3, :3] == 0) and m[3, 3] == 1
    m = np.asarray(D3DXMatrixLookAtLH(D3DXVECTOR3(0, 0, 0), D3DXVECTOR3(0, 5, 0),
                                      D3DXVECTOR3(0, 1, 0)))
    assert np.all(m[:3, 0] == 0) and np.all(m[:3, 1] == 0)


def test_projection_with_equal_planes_divides_by_zero():
    m = np.asarray(D3DXMatrixPerspectiveFovLH(1.0, 1.0, 2.0, 2.0))
    assert np.isinf(m[2, 2]) and np.isinf(m[3, 2])


def test_gimbal_lock_yaw_pitch_roll():
    # At pitch = π/2 yaw and roll turn about the same axis: only their difference matters.
    a = D3DXMatrixRotationYawPitchRoll(0.7, D3DX_PI / 2, 0.2)
    b = D3DXMatrixRotationYawPitchRoll(0.5, D3DX_PI / 2, 0.0)
    close(a, b, atol=1e-6)
    s, q, t = D3DXMatrixDecompose(a)
    close(s, (1, 1, 1), atol=1e-6)
    close(D3DXMatrixRotationQuaternion(q), a, atol=1e-6)
    close(q, D3DXQuaternionRotationYawPitchRoll(0.7, D3DX_PI / 2, 0.2), atol=1e-6)


# --- independent float64 constructions --------------------------------------------------
angles = st.floats(-6.25, 6.25, width=32)
coords = st.floats(-100, 100, allow_nan=False, width=32)


def rodrigues(axis, a):
    """Column-vector rotation matrix of angle a about unit axis, transposed for row vectors."""
    x, y, z = axis / np.linalg.norm(axis)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    r = np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k
    m = np.eye(4)
    m[:3, :3] = r.T
    return m


@settings(max_examples=40, deadline=None)
@given(angles, angles, angles)
def test_rotations_against_rodrigues(yaw, pitch, roll):
    f = lambda v: float(np.float32(v))   # noqa: E731 - the float32 the C FLOAT holds
    close(D3DXMatrixRotationX(pitch), rodrigues(np.array([1.0, 0, 0]), f(pitch)), atol=1e-6)
    close(D3DXMatrixRotationY(yaw), rodrigues(np.array([0, 1.0, 0]), f(yaw)), atol=1e-6)
    close(D3DXMatrixRotationZ(roll), rodrigues(np.array([0, 0, 1.0]), f(roll)), atol=1e-6)
    want = (rodrigues(np.array([0, 0, 1.0]), f(roll)) @ rodrigues(np.array([1.0, 0, 0]), f(pitch))
            @ rodrigues(np.array([0, 1.0, 0]), f(yaw)))
    close(D3DXMatrixRotationYawPitchRoll(yaw, pitch, roll), want, atol=1e-6)
    axis = np.array([f(yaw) + 7, f(pitch), f(roll)])
    close(D3DXMatrixRotationAxis(axis, roll), rodrigues(axis, f(roll)), atol=1e-6)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-10, 10, width=32), min_size=16, max_size=16))
def test_inverse_and_determinant_against_linalg(elements):
    m = D3DXMATRIX(*elements)
    a = np.asarray(m, dtype=np.float64)
    det = np.linalg.det(a)
    assert D3DXMatrixDeterminant(m) == pytest.approx(det, rel=1e-5, abs=1e-3)
    inv, got_det = D3DXMatrixInverse(m)
    assert got_det == D3DXMatrixDeterminant(m)
    if abs(det) > 1e-2:
        close(inv, np.linalg.inv(a), rtol=1e-4, atol=1e-4 * np.abs(np.linalg.inv(a)).max())


@settings(max_examples=30, deadline=None)
@given(coords, coords, coords, st.floats(0.125, 3.0, width=32), st.floats(0.5, 2, width=32),
       st.floats(0.125, 10, width=32), st.floats(20, 1000, width=32))
def test_view_projection_against_definitions(x, y, z, fov, aspect, zn, zf):
    eye = np.array([x, y, z], np.float32).astype(np.float64)
    at = eye + [1.0, 2.0, 3.0]
    view = np.asarray(D3DXMatrixLookAtLH(eye, at, (0, 1, 0)), dtype=np.float64)
    # The eye maps to the origin and the view direction to +z.
    close(np.append(eye, 1) @ view, (0, 0, 0, 1), atol=1e-3)
    d = np.append(at - eye, 0) @ view
    close(d[:3] / np.linalg.norm(d[:3]), (0, 0, 1), atol=1e-5)
    proj = np.asarray(D3DXMatrixPerspectiveFovLH(fov, aspect, zn, zf), dtype=np.float64)
    zn32, zf32 = float(np.float32(zn)), float(np.float32(zf))
    for depth, want in ((zn32, 0.0), (zf32, 1.0)):
        h = np.array([0, 0, depth, 1.0]) @ proj
        assert h[2] / h[3] == pytest.approx(want, abs=1e-5)
    ortho = np.asarray(D3DXMatrixOrthoOffCenterRH(-1, 3, -2, 5, zn, zf), dtype=np.float64)
    close(np.array([-1, -2, -zn32, 1.0]) @ ortho, (-1, -1, 0, 1), atol=1e-5)
    close(np.array([3, 5, -zf32, 1.0]) @ ortho, (1, 1, 1, 1), atol=1e-5)


def test_reflect_and_shadow_geometry():
    plane = D3DXPlaneNormalize(D3DXPLANE(1, 2, 2, -3))      # n = (1, 2, 2)/3, d = -1
    p = np.array([4.0, -1.0, 2.0, 1.0])
    reflected = p @ np.asarray(D3DXMatrixReflect(D3DXPLANE(1, 2, 2, -3)), np.float64)
    dist = np.asarray(plane)[:3] @ p[:3] + plane.d
    close(reflected[:3], p[:3] - 2 * dist * np.asarray(plane)[:3], atol=1e-5)
    light = np.array([0.0, 10.0, 0.0, 1.0])                 # a point light above y = 0
    shadow = np.asarray(D3DXMatrixShadow(light, D3DXPLANE(0, 1, 0, 0)), np.float64)
    h = np.array([1.0, 5.0, 2.0, 1.0]) @ shadow
    close(h[:3] / h[3], (2.0, 0.0, 4.0), atol=1e-5)          # the ray from the light, at y = 0


def test_null_inputs():
    assert D3DXMatrixMultiply(None, MAT) is None and D3DXMatrixTranspose(None) is None
    assert D3DXMatrixRotationAxis(None, 1.0) is None
    assert D3DXMatrixLookAtLH(None, AT, AXIS) is None and D3DXMatrixReflect(None) is None
    with pytest.raises(InvalidCallError, match="pM"):
        D3DXMatrixMultiply(np.zeros(15), MAT)
