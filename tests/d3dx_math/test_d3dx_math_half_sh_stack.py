"""D3DXFLOAT16 and its conversions, the spherical-harmonic helpers, ID3DXMatrixStack."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from d3dx.math import *
from pyd3d9.com import ReleasedObjectError
from pyd3d9.errors import D3D_OK, InvalidCallError

# Windows results (Wine's record): input bits, the two answers Windows builds give, and
# the float each of those halves decodes to (identical on every build).
FLOAT16_CASES = [
    (0x479C4000, 0x7C00, 0x7CE2, 0x47800000, 0x479C4000),    # 80000.0
    (0x477FDF00, 0x7BFF, 0x7BFF, 0x477FE000, 0x477FE000),    # 65503.0
    (0x477FE000, 0x7BFF, 0x7BFF, 0x477FE000, 0x477FE000),    # 65504.0
    (0x477FF000, 0x7BFF, 0x7C00, 0x477FE000, 0x47800000),    # 65520.0
    (0x477FF100, 0x7C00, 0x7C00, 0x47800000, 0x47800000),    # 65521.0
    (0x477FFE00, 0x7C00, 0x7C00, 0x47800000, 0x47800000),    # 65534.0
    (0x477FFF00, 0x7C00, 0x7C00, 0x47800000, 0x47800000),    # 65535.0
    (0x47800000, 0x7C00, 0x7C00, 0x47800000, 0x47800000),    # 65536.0
    (0xC79C4000, 0xFC00, 0xFCE2, 0xC7800000, 0xC79C4000),    # -80000.0
    (0xC77FDF00, 0xFBFF, 0xFBFF, 0xC77FE000, 0xC77FE000),
    (0xC77FE000, 0xFBFF, 0xFBFF, 0xC77FE000, 0xC77FE000),
    (0xC77FF000, 0xFBFF, 0xFC00, 0xC77FE000, 0xC7800000),
    (0xC77FF100, 0xFC00, 0xFC00, 0xC7800000, 0xC7800000),
    (0xC77FFE00, 0xFC00, 0xFC00, 0xC7800000, 0xC7800000),
    (0xC77FFF00, 0xFC00, 0xFC00, 0xC7800000, 0xC7800000),
    (0xC7800000, 0xFC00, 0xFC00, 0xC7800000, 0xC7800000),
    (0x7F800000, 0x7C00, 0x7FFF, 0x47800000, 0x47FFE000),    # INF
    (0xFF800000, 0xFFFF, 0xFFFF, 0xC7FFE000, 0xC7FFE000),    # -INF
    (0x7FC00000, 0x7FFF, 0xFFFF, 0x47FFE000, 0xC7FFE000),    # NaN
    (0xFFC00000, 0xFFFF, 0xFFFF, 0xC7FFE000, 0xC7FFE000),    # -NaN
    (0x00000000, 0x0000, 0x0000, 0x00000000, 0x00000000),
    (0x80000000, 0x8000, 0x8000, 0x80000000, 0x80000000),
    (0x330007FF, 0x0000, 0x0000, 0x00000000, 0x00000000),    # 2.9809595e-08
    (0xB30007FF, 0x8000, 0x8000, 0x80000000, 0x80000000),
    (0x33000800, 0x0001, 0x0000, 0x33800000, 0x00000000),    # 2.9809598e-08
    (0xB3000800, 0x8001, 0x8000, 0xB3800000, 0x80000000),
    (0x33C00000, 0x0002, 0x0001, 0x34000000, 0x33800000),    # 8.9406967e-08
]


def bits_to_float(b):
    return np.array(b, dtype=np.uint32).view(np.float32)


def test_float16_windows_values():
    data = np.array(FLOAT16_CASES, dtype=np.uint64)
    halves = D3DXFloat32To16Array(bits_to_float(data[:, 0]))
    assert halves.dtype == np.uint16
    for got, (_, one, two, _, _) in zip(halves, FLOAT16_CASES):
        assert got in (one, two)
    for column, decoded in ((1, 3), (2, 4)):
        got = D3DXFloat16To32Array(data[:, column].astype(np.uint16))
        np.testing.assert_array_equal(got.view(np.uint32), data[:, decoded].astype(np.uint32))


def test_float16_arrays_equal_scalars_and_all_halves_round_trip():
    every = np.arange(65536, dtype=np.uint16)
    values = D3DXFloat16To32Array(every)
    np.testing.assert_array_equal(D3DXFloat32To16Array(values), every)
    sample = values[::997]
    assert [float(D3DXFLOAT16.from_bits(int(b))) for b in every[::997]] == sample.tolist()
    assert [D3DXFLOAT16(float(v)).value for v in sample] == every[::997].tolist()
    assert D3DXFloat32To16Array([1.0, 2.0, 3.0], 2).tolist() == [0x3C00, 0x4000]
    assert D3DXFloat16To32Array([D3DXFLOAT16(0.5), D3DXFLOAT16(-2)]).tolist() == [0.5, -2.0]
    assert D3DXFloat16To32Array(b"\x00\x3c\x00\xc0").tolist() == [1.0, -2.0]
    assert D3DXFloat32To16Array(None) is None


def test_float16_magnitudes():
    got = D3DXFloat32To16Array([1e20, -1e20, 1e-20, -1e-20, 6.1035156e-5, 5.9604645e-8])
    assert got.tolist() == [0x7FFF, 0xFFFF, 0x0000, 0x8000, 0x0400, 0x0001]
    assert float(D3DXFLOAT16(1e20)) == 131008.0


@settings(max_examples=60, deadline=None)
@given(st.floats(-60000, 60000, width=32))
def test_float16_rounds_to_nearest_in_normal_range(x):
    got = float(D3DXFLOAT16(x))
    if abs(x) >= 2.0 ** -14:
        ulp = 2.0 ** (np.floor(np.log2(abs(x))) - 10)
        assert abs(got - x) <= ulp / 2
        assert got == float(np.float16(x))                  # IEEE agrees where it is finite


def test_float16_types():
    h = D3DXFLOAT16(1.5)
    assert h.value == 0x3E00 and float(h) == 1.5 and h == D3DXFLOAT16(h)
    assert D3DXFLOAT16(0.0) != D3DXFLOAT16(-0.0)            # C++ compares the WORDs
    v = D3DXVECTOR3_16F(D3DXVECTOR3(1, -2, 0.5))
    assert np.asarray(v).tolist() == [0x3C00, 0xC000, 0x3800]
    assert v.y == D3DXFLOAT16(-2) and D3DXVECTOR3(v) == D3DXVECTOR3(1, -2, 0.5)
    v.z = 4.0
    assert D3DXVECTOR3(v).z == 4.0
    assert D3DXVECTOR4_16F(v, D3DXFLOAT16(1)) == D3DXVECTOR4_16F(1, -2, 4, 1)
    assert D3DXVECTOR2(D3DXVECTOR2_16F(0.1, 3)) == D3DXVECTOR2(float(np.float16(0.1)), 3)
    assert [float(x) for x in D3DXVECTOR2_16F(1, 2)] == [1.0, 2.0]
    with pytest.raises(InvalidCallError):
        D3DXFLOAT16.from_bits(0x10000)


# --- spherical harmonics --------------------------------------------------------------
SH_DIRECTION_123 = [
    2.82094806e-01, -9.77205038e-01, 1.46580756e+00, -4.88602519e-01, 2.18509698e+00,
    -6.55529118e+00, 8.20018101e+00, -3.27764559e+00, -1.63882279e+00, 1.18008721e+00,
    1.73436680e+01, -4.02200317e+01, 4.70202179e+01, -2.01100159e+01, -1.30077515e+01,
    6.49047947e+00, -1.50200577e+01, 1.06207848e+01, 1.17325661e+02, -2.40856750e+02,
    2.71657288e+02, -1.20428375e+02, -8.79942474e+01, 5.84143143e+01, -4.38084984e+00,
    2.49425201e+01, -1.49447693e+02, 7.82781296e+01, 7.47791748e+02, -1.42768787e+03,
    1.57461914e+03, -7.13843933e+02, -5.60843811e+02, 4.30529724e+02, -4.35889091e+01,
    -2.69116650e+01,
]


@pytest.mark.parametrize("order", range(0, 8))
def test_sh_eval_direction_windows_values(order):
    got = D3DXSHEvalDirection(order, D3DXVECTOR3(1, 2, 3))
    assert got.shape == (order * order,) and got.dtype == np.float32
    if D3DXSH_MINORDER <= order <= D3DXSH_MAXORDER:
        np.testing.assert_allclose(got, SH_DIRECTION_123[:order * order], rtol=3e-7)
    else:
        assert not got.any()                                # D3DX writes nothing


def test_sh_basis_is_orthonormal_on_the_sphere():
    # Gauss-Legendre in cos θ times a uniform grid in φ integrates these exactly.
    nodes, weights = np.polynomial.legendre.leggauss(12)
    phis = np.arange(24) * (2 * np.pi / 24)
    gram = np.zeros((36, 36))
    for z, w in zip(nodes, weights):
        r = np.sqrt(1 - z * z)
        for phi in phis:
            y = D3DXSHEvalDirection(6, (r * np.cos(phi), r * np.sin(phi), z)).astype(np.float64)
            gram += w * (2 * np.pi / 24) * np.outer(y, y)
    np.testing.assert_allclose(gram, np.eye(36), atol=2e-6)


def test_sh_add_scale_dot_windows_values():
    a, b = np.arange(49) + 1.0, np.arange(49) + 0.5
    for order, want in enumerate([0.5, 0.5, 25.0, 262.5, 1428.0, 5362.5, 15873.0, 39812.5]):
        assert D3DXSHDot(order, a, b) == want
    for order in range(8):
        np.testing.assert_array_equal(D3DXSHAdd(order, a, b), (a + b)[:order * order])
        np.testing.assert_array_equal(D3DXSHScale(order, np.arange(49.0), 5.0),
                                      5.0 * np.arange(order * order))
    with pytest.raises(InvalidCallError, match="needs 16"):
        D3DXSHAdd(4, a[:10], b)
    assert D3DXSHDot(2, None, b) == 0.0 and D3DXSHAdd(2, a, None) is None


ROTATE_Z_PI_3 = [
    1.00999999e+00, 4.47776222e+00, 3.00999999e+00, 2.64288902e-01, 5.29788828e+00,
    9.94186401e+00, 7.01000023e+00, -1.19981313e+00, -8.84378910e+00, -1.00100021e+01,
    7.49403954e+00, 1.81380157e+01, 1.30100002e+01, -3.39596605e+00, -1.70399418e+01,
    -1.60099983e+01, -3.01642971e+01, -1.80100040e+01, 1.04222422e+01, 2.90662193e+01,
    2.10100002e+01, -6.32417059e+00, -2.79681454e+01, -2.40099983e+01, 2.22609901e+00,
    -1.81805649e+01, -4.38245506e+01, -2.80100040e+01, 1.40824928e+01, 4.27264709e+01,
    3.10100002e+01, -9.98442554e+00, -4.16283989e+01, -3.40099945e+01, 5.88635778e+00,
    4.05303307e+01,
]
ROTATE_Z_MINUS_PI_3 = [
    1.00999999e+00, -2.46776247e+00, 3.00999999e+00, 3.74571109e+00, -1.03078899e+01,
    -3.93186426e+00, 7.01000023e+00, 9.20981312e+00, -1.66213632e-01, -1.00099983e+01,
    -1.85040436e+01, -6.12801695e+00, 1.30100002e+01, 1.74059658e+01, 2.02993774e+00,
    -1.60100021e+01, 1.31543026e+01, -1.80099964e+01, -2.94322472e+01, -9.05622101e+00,
    2.10100002e+01, 2.83341694e+01, 4.95813942e+00, -2.40100021e+01, -2.72360916e+01,
    4.41905823e+01, 1.68145580e+01, -2.80099964e+01, -4.30924988e+01, -1.27164736e+01,
    3.10100002e+01, 4.19944229e+01, 8.61839294e+00, -3.40100021e+01, -4.08963470e+01,
    -4.52030993e+00,
]


@pytest.mark.parametrize("angle, table", [(D3DX_PI / 3, ROTATE_Z_PI_3),
                                          (-D3DX_PI / 3, ROTATE_Z_MINUS_PI_3)])
@pytest.mark.parametrize("order", range(0, 8))
def test_sh_rotate_z_windows_values(angle, table, order):
    got = D3DXSHRotateZ(order, angle, np.arange(49) + 1.01)
    n = min(max(order, 2), 6) ** 2                          # orders are clamped to 2 … 6
    assert got.shape == (n,)
    np.testing.assert_allclose(got, table[:n], rtol=2e-5, atol=2e-5)


@settings(max_examples=25, deadline=None)
@given(st.floats(-3, 3, width=32), st.floats(-1, 1, width=32), st.floats(-3, 3, width=32))
def test_sh_rotate_z_rotates_the_evaluated_direction(angle, z, phi):
    r = np.sqrt(1 - np.float64(z) ** 2)
    d = np.array([r * np.cos(phi), r * np.sin(phi), z])
    rotated = D3DXMatrixRotationZ(angle)
    d2 = np.append(d, 0) @ np.asarray(rotated, np.float64)
    # Rotating the coefficients by angle equals evaluating at the direction that
    # D3DXMatrixRotationZ(angle) turns d into.
    np.testing.assert_allclose(D3DXSHRotateZ(6, angle, D3DXSHEvalDirection(6, d)),
                               D3DXSHEvalDirection(6, d2[:3]), atol=2e-5)


# --- the matrix stack -------------------------------------------------------------------
def test_matrix_stack_push_pop_load_like_windows():
    m1, m2 = D3DXMATRIX(*range(1, 17)), D3DXMATRIX(*range(17, 33))
    stack = D3DXCreateMatrixStack(0)
    assert D3DXMatrixIsIdentity(stack.GetTop())
    assert stack.Pop() == D3D_OK                            # popping the last one is fine
    assert stack.Push() == D3D_OK and D3DXMatrixIsIdentity(stack.GetTop())
    stack.Push()
    stack.LoadMatrix(m1)
    assert stack.GetTop() == m1
    stack.Push()
    assert stack.GetTop() == m1
    stack.LoadMatrix(m2)
    stack.Push()
    stack.LoadIdentity()
    assert D3DXMatrixIsIdentity(stack.GetTop())
    stack.Pop()
    assert stack.GetTop() == m2
    stack.Pop()
    assert stack.GetTop() == m1
    stack.Pop()
    stack.Pop()
    assert D3DXMatrixIsIdentity(stack.GetTop())
    with pytest.raises(InvalidCallError):
        stack.RotateAxisLocal(None, 2.0)
    with pytest.raises(InvalidCallError):
        stack.LoadMatrix(None)
    assert stack.AddRef() == 2 and stack.Release() == 1 and stack.Release() == 0
    with pytest.raises(ReleasedObjectError):
        stack.GetTop()


def test_matrix_stack_multiplication_order():
    m = D3DXMatrixRotationYawPitchRoll(0.3, 0.2, 0.1) * D3DXMatrixTranslation(1, 2, 3)
    cases = [
        ("MultMatrix", (m,), m),
        ("RotateAxis", ((1, 2, 3), 0.7), D3DXMatrixRotationAxis((1, 2, 3), 0.7)),
        ("RotateYawPitchRoll", (0.4, -0.5, 0.6), D3DXMatrixRotationYawPitchRoll(0.4, -0.5, 0.6)),
        ("Scale", (2, 3, 4), D3DXMatrixScaling(2, 3, 4)),
        ("Translate", (5, 6, 7), D3DXMatrixTranslation(5, 6, 7)),
    ]
    base = D3DXMatrixRotationX(0.9) * D3DXMatrixTranslation(-1, 0, 2)
    for name, args, factor in cases:
        stack = D3DXCreateMatrixStack(0)
        stack.LoadMatrix(base)
        assert getattr(stack, name)(*args) == D3D_OK
        np.testing.assert_allclose(np.asarray(stack.GetTop()), np.asarray(base * factor),
                                   atol=1e-5)
        stack.LoadMatrix(base)
        getattr(stack, name + "Local")(*args)
        np.testing.assert_allclose(np.asarray(stack.GetTop()), np.asarray(factor * base),
                                   atol=1e-5)
    with pytest.raises(InvalidCallError, match="Flags"):
        D3DXCreateMatrixStack(-1)
