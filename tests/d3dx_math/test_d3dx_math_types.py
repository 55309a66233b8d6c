"""The D3DX types: C fields, C++ constructors and operators, numpy and pyd3d9 interplay."""

import numpy as np
import pytest

import d3dx.math
from d3dx.math import *
from pyd3d9.errors import InvalidCallError
from pyd3d9.structs import D3DCOLORVALUE, D3DMATRIX, D3DVECTOR, as_color_value, as_matrix, as_vector


def test_star_import_exports_the_header():
    names = set(d3dx.math.__all__)
    for name in ("D3DXVECTOR3", "D3DXMATRIX", "D3DXMatrixLookAtLH", "D3DXVec3TransformCoordArray",
                 "D3DXQuaternionSquadSetup", "D3DXPlaneIntersectLine", "D3DXColorAdjustContrast",
                 "D3DXFresnelTerm", "D3DXFloat32To16Array", "D3DXSHRotateZ", "D3DXCreateMatrixStack",
                 "D3DX_PI", "D3DXToRadian", "D3DXVECTOR4_16F", "ID3DXMatrixStack"):
        assert name in names
    assert len(names) == len(d3dx.math.__all__)
    assert all(hasattr(d3dx.math, n) for n in names)


def test_vector_fields_constructors_and_numpy():
    v = D3DXVECTOR3(1, 2, 3)
    assert (v.x, v.y, v.z) == (1.0, 2.0, 3.0)
    v.y = 0.1
    assert v.y == float(np.float32(0.1))                     # stored as a C FLOAT
    assert D3DXVECTOR3() == D3DXVECTOR3(0, 0, 0)
    assert D3DXVECTOR3(v) == v and D3DXVECTOR3(v) is not v
    assert D3DXVECTOR3(D3DVECTOR(4, 5, 6)) == D3DXVECTOR3(4, 5, 6)
    assert D3DXVECTOR3(np.array([4.0, 5.0, 6.0])) == D3DXVECTOR3((4, 5, 6))
    a = np.asarray(v)
    assert a.dtype == np.float32 and a.shape == (3,)
    assert list(v) == [1.0, float(np.float32(0.1)), 3.0] and len(v) == 3 and v[2] == 3.0
    v[0] = 7
    assert v.x == 7.0
    assert D3DXVECTOR4(D3DXVECTOR3(1, 2, 3), 4) == D3DXVECTOR4(1, 2, 3, 4)
    assert repr(D3DXVECTOR2(0.5, -2)) == "D3DXVECTOR2(0.5, -2.0)"
    with pytest.raises(InvalidCallError, match="D3DXVECTOR3"):
        D3DXVECTOR3(1, 2)
    with pytest.raises(TypeError):
        hash(v)


def test_vector_operators_follow_cpp():
    a, b = D3DXVECTOR3(1, 2, 3), D3DXVECTOR3(4, 5, 6)
    assert a + b == D3DXVECTOR3(5, 7, 9) and b - a == D3DXVECTOR3(3, 3, 3)
    assert -a == D3DXVECTOR3(-1, -2, -3) and +a == a
    assert a * 2 == 2 * a == D3DXVECTOR3(2, 4, 6)
    # Division multiplies by the float32 reciprocal, as d3dx9math.inl does.
    third = np.float32(1) / np.float32(3)
    assert (a / 3).z == float(np.float32(3) * third)
    assert a != b and not (a == b)
    c = a
    c += b
    assert c is a and a == D3DXVECTOR3(5, 7, 9)
    c *= 0.5
    c -= D3DXVECTOR3(0.5, 0.5, 0.5)
    c /= 2
    assert a == D3DXVECTOR3(1, 1.5, 2)
    with pytest.raises(TypeError):
        D3DXVECTOR3(1, 2, 3) + D3DXVECTOR2(1, 2)
    with pytest.raises(TypeError):
        D3DXVECTOR3(1, 2, 3) * D3DXVECTOR3(1, 2, 3)


def test_float32_arithmetic_rounds_like_c():
    big = D3DXVECTOR2(3e38, 1)
    with np.errstate(all="ignore"):
        assert (big * 2).x == np.inf
    assert (D3DXVECTOR2(1e-30, 0) * 1e-30).x == 0.0
    assert (D3DXVECTOR2(0.1, 0) + D3DXVECTOR2(0.2, 0)).x == float(np.float32(0.1) + np.float32(0.2))


def test_matrix_fields_rows_and_operators():
    m = D3DXMATRIX(*range(1, 17))
    assert (m._11, m._14, m._41, m._44) == (1.0, 4.0, 13.0, 16.0)
    assert m.m[1][2] == 7.0 and m(1, 2) == 7.0
    m.m[1][2] = 70
    assert m._23 == 70.0
    m._23 = 7
    a = np.asarray(m)
    assert a.dtype == np.float32 and a.shape == (4, 4) and a[3, 0] == 13
    assert D3DXMATRIX(a) == m and D3DXMATRIX(a.ravel()) == m and D3DXMATRIX(m) == m
    assert list(m) == [float(i) for i in range(1, 17)] and len(m) == 16
    assert D3DXMATRIX() == D3DXMATRIX(np.zeros((4, 4)))
    i = D3DXMatrixIdentity()
    assert m * i == m and i @ m == m
    p = m * D3DXMatrixTranslation(1, 2, 3)
    assert p == D3DXMatrixMultiply(m, D3DXMatrixTranslation(1, 2, 3))
    assert m * 2 == 2 * m == m + m and (m - m) == D3DXMATRIX()
    assert -m == m * -1
    n = D3DXMATRIX(m)
    n *= i
    n @= i
    n *= 0.5
    n /= 0.5
    n += m
    n -= m
    assert n == m
    with pytest.raises(InvalidCallError):
        D3DXMATRIX(1, 2, 3)
    with pytest.raises(InvalidCallError):
        D3DXMATRIX(np.zeros((3, 3)))


def test_quaternion_plane_color_types():
    q = D3DXQUATERNION(1, 2, 3, 4)
    assert (q.x, q.w) == (1.0, 4.0)
    assert q * D3DXQUATERNION(0, 0, 0, 1) == q and q * 2 == D3DXQUATERNION(2, 4, 6, 8)
    p = D3DXPLANE(1, 2, 3, 4)
    assert (p.a, p.b, p.c, p.d) == (1.0, 2.0, 3.0, 4.0)
    assert p * 2 == D3DXPLANE(2, 4, 6, 8) and -p == D3DXPLANE(-1, -2, -3, -4)
    with pytest.raises(TypeError):
        p + p                                               # no plane + plane in C++
    c = D3DXCOLOR(0.1, 0.2, 0.3, 0.4)
    assert (c.r, c.g, c.b, c.a) == tuple(float(np.float32(x)) for x in (0.1, 0.2, 0.3, 0.4))
    assert c + c == c * 2 and D3DXCOLOR(D3DCOLORVALUE(0.1, 0.2, 0.3, 0.4)) == c


def test_color_dword_conversions():
    c = D3DXCOLOR(0x80FF4000)
    assert (c.a, c.r, c.g, c.b) == tuple(float(np.float32(np.float32(v) * np.float32(1 / 255)))
                                         for v in (0x80, 0xFF, 0x40, 0x00))
    assert int(c) == 0x80FF4000 and c.to_d3dcolor() == 0x80FF4000
    for dword in (0, 0xFFFFFFFF, 0x12345678, 0x01FE7F80):
        assert int(D3DXCOLOR(dword)) == dword
    # Clamp, then (DWORD)(x·255 + 0.5): 0.5 → 128, out of range clamps, NaN → 0.
    assert int(D3DXCOLOR(0.5, -1.0, 2.0, 1.0)) == 0xFF80_00FF
    assert int(D3DXCOLOR(0.498, 0.0, 0.0, 0.0)) == 0x007F0000
    assert int(D3DXCOLOR(float("nan"), 0, 0, 1)) == 0xFF000000
    assert hex(D3DXCOLOR(1, 0, 0, 1)) == "0xffff0000"
    with pytest.raises(InvalidCallError, match="DWORD"):
        D3DXCOLOR(0x1_0000_0000)


def test_pyd3d9_accepts_the_d3dx_types():
    m = D3DXMatrixTranslation(1, 2, 3)
    np.testing.assert_array_equal(as_matrix(m), np.asarray(m))
    assert as_vector(D3DXVECTOR3(1, 2, 3)) == D3DVECTOR(1.0, 2.0, 3.0)
    assert as_color_value(D3DXCOLOR(1, 0.5, 0.25, 0)) == D3DCOLORVALUE(1.0, 0.5, 0.25, 0.0)
    # And the other way: D3DX functions take pyd3d9 structs.
    d3dm = D3DMATRIX.from_array(np.asarray(m))
    assert D3DXMatrixMultiply(d3dm, m) == m * m
    assert D3DXVec3Length(D3DVECTOR(3, 4, 0)) == 5.0


def test_header_constants_and_macros():
    assert D3DX_PI == float(np.float32(np.pi)) and D3DX_1BYPI == float(np.float32(1 / np.pi))
    assert D3DXToRadian(180) == pytest.approx(D3DX_PI, rel=1e-7)
    assert D3DXToDegree(D3DX_PI) == pytest.approx(180.0, rel=1e-7)
    assert D3DXToRadian(90) == float(np.float32(90) * np.float32(D3DX_PI / 180))
    assert D3DX_16F_MAX == float(D3DXFLOAT16.from_bits(0x7BFF))
    assert D3DX_16F_MIN == float(D3DXFLOAT16.from_bits(0x0400)) == 2.0 ** -14
    assert D3DX_16F_EPSILON == float(np.float32(4.8875809e-4))
    assert (D3DX_16F_DIG, D3DX_16F_MANT_DIG, D3DX_16F_MAX_10_EXP, D3DX_16F_MAX_EXP) == (3, 11, 4, 15)
    assert (D3DX_16F_MIN_10_EXP, D3DX_16F_MIN_EXP, D3DX_16F_RADIX, D3DX_16F_ROUNDS) == (-4, -14, 2, 1)
    assert D3DXMATRIXA16 is D3DXMATRIX and D3DXMATRIXA16(*range(16))._44 == 15.0


def test_extreme_magnitudes_in_the_types():
    assert int(D3DXCOLOR(1e20, -1e20, 1e-20, 1.0)) == 0xFFFF0000
    assert D3DXCOLOR(1e40, 0, 0, 0).r == np.inf                  # a C FLOAT store overflows
    m = D3DXMatrixScaling(1e20, 1e-20, 1.0)
    assert (m * m)._11 == np.inf and (m * m)._22 == float(np.float32(1e-40))
    assert (D3DXVECTOR3(1e20, 0, 0) / 1e-20).x == np.inf


def test_field_name_keywords():
    assert D3DXVECTOR3(y=2) == D3DXVECTOR3(0, 2, 0)
    assert D3DXMATRIX(_11=1, _22=1, _33=1, _44=1) == D3DXMatrixIdentity()
    assert D3DXCOLOR(r=1, a=1) == D3DXCOLOR(1, 0, 0, 1)
    assert D3DXPLANE(b=1, d=-2) == D3DXPLANE(0, 1, 0, -2)
    with pytest.raises(InvalidCallError, match="field names x, y, z"):
        D3DXVECTOR3(1, z=2)
    with pytest.raises(InvalidCallError, match="field names"):
        D3DXQUATERNION(a=1)
    assert LPD3DXMATRIXSTACK is ID3DXMatrixStack
