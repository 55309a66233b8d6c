"""D3DXVec2/3/4: Windows' own results, independent float64 formulas, edge cases, arrays."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from d3dx.math import *
from pyd3d9.errors import InvalidCallError
from pyd3d9.structs import D3DVECTOR, D3DVIEWPORT9

M16 = D3DXMATRIX(*range(1, 17))
VIEW = D3DXMATRIX(10, 5, 7, 8, 11, 20, 16, 33, 19, -21, 30, 43, 2, 3, -4, -40)
WORLD = D3DXMATRIX(21, 2, 3, 4, 5, 23, 7, 8, -8, -7, 25, -5, -4, -3, -2, 27)
VIEWPORT = D3DVIEWPORT9(X=10, Y=5, Width=800, Height=680, MinZ=0.2, MaxZ=0.9)

finite = st.floats(-1e3, 1e3, allow_nan=False, width=32)


def close(got, want, rtol=1e-5, atol=1e-5):
    np.testing.assert_allclose(np.asarray(got, dtype=np.float64), want, rtol=rtol, atol=atol)


# --- values measured on Windows (Wine's d3dx9 math tests record them) -----------------
def test_vec2_windows_values():
    u, v, w, x = D3DXVECTOR2(3, 4), D3DXVECTOR2(-7, 9), D3DXVECTOR2(4, -3), D3DXVECTOR2(2, -11)
    close(D3DXVec2Add(u, v), (-4, 13))
    close(D3DXVec2BaryCentric(u, v, w, 2, 5), (-12, -21))
    close(D3DXVec2CatmullRom(u, v, w, x, -6.5), (5820.25, -3654.5625))
    assert D3DXVec2CCW(u, v) == 55.0
    assert D3DXVec2Dot(u, v) == 15.0
    close(D3DXVec2Hermite(u, v, w, x, -6.5), (2604.625, -4533.0))
    assert D3DXVec2Length(u) == 5.0 and D3DXVec2LengthSq(u) == 25.0
    close(D3DXVec2Lerp(u, v, -6.5), (68, -28.5))
    close(D3DXVec2Maximize(u, v), (3, 9))
    close(D3DXVec2Minimize(u, v), (-7, 4))
    close(D3DXVec2Normalize(u), (0.6, 0.8), rtol=1e-7)
    close(D3DXVec2Scale(u, -6.5), (-19.5, -26))
    close(D3DXVec2Subtract(u, v), (10, -5))
    close(D3DXVec2Transform(u, M16), (36, 44, 52, 60))
    close(D3DXVec2TransformCoord(u, M16), (0.6, 11 / 15), rtol=1e-7)
    close(D3DXVec2TransformNormal(u, M16), (23, 30))


def test_vec3_windows_values():
    u, v = D3DXVECTOR3(9, 6, 2), D3DXVECTOR3(2, -3, -4)
    w, x = D3DXVECTOR3(3, -5, 7), D3DXVECTOR3(4, 1, 11)
    close(D3DXVec3Add(u, v), (11, 3, -2))
    close(D3DXVec3BaryCentric(u, v, w, 2, 5), (-35, -67, 15))
    close(D3DXVec3CatmullRom(u, v, w, x, -6.5), (1458, 22.1875, 4141.375))
    close(D3DXVec3Cross(u, v), (-18, 40, -39))
    assert D3DXVec3Dot(u, v) == -8.0
    close(D3DXVec3Hermite(u, v, w, x, -6.5), (-6045.75, -6650, 1358.875))
    assert D3DXVec3Length(u) == 11.0 and D3DXVec3LengthSq(u) == 121.0
    close(D3DXVec3Lerp(u, v, -6.5), (54.5, 64.5, 41))
    close(D3DXVec3Maximize(u, v), (9, 6, 2))
    close(D3DXVec3Minimize(u, v), (2, -3, -4))
    close(D3DXVec3Normalize(u), (9 / 11, 6 / 11, 2 / 11), rtol=1e-7)
    close(D3DXVec3Scale(u, -6.5), (-58.5, -39, -13))
    close(D3DXVec3Subtract(u, v), (7, 9, 6))
    close(D3DXVec3Transform(u, M16), (70, 88, 106, 124))
    close(D3DXVec3TransformCoord(u, M16), (70 / 124, 88 / 124, 106 / 124), rtol=1e-7)
    close(D3DXVec3TransformNormal(u, M16), (57, 74, 91))
    proj = D3DXMatrixPerspectiveFovLH(D3DX_PI / 4, 20 / 17, 1, 1000)
    close(D3DXVec3Project(u, VIEWPORT, proj, VIEW, WORLD), (1135.721924, 147.086914, 0.153412))
    close(D3DXVec3Unproject(u, VIEWPORT, proj, VIEW, WORLD), (-2.913411, 1.593215, 0.380724))


def test_vec4_windows_values():
    u, v = D3DXVECTOR4(1, 2, 4, 10), D3DXVECTOR4(-3, 4, -5, 7)
    w, x = D3DXVECTOR4(4, 6, -2, 1), D3DXVECTOR4(6, -7, 8, -9)
    close(D3DXVec4Add(u, v), (-2, 6, -1, 17))
    close(D3DXVec4BaryCentric(u, v, w, 2, 5), (8, 26, -44, -41))
    close(D3DXVec4CatmullRom(u, v, w, x, -6.5), (2754.625, 2367.5625, 1060.1875, 131.3125))
    close(D3DXVec4Cross(u, v, w), (390, -393, -316, 166))
    assert D3DXVec4Dot(u, v) == 55.0
    close(D3DXVec4Hermite(u, v, w, x, -6.5), (1224.625, 3461.625, -4758.875, -5781.5))
    assert D3DXVec4Length(u) == 11.0 and D3DXVec4LengthSq(u) == 121.0
    close(D3DXVec4Lerp(u, v, -6.5), (27, -11, 62.5, 29.5))
    close(D3DXVec4Maximize(u, v), (1, 4, 4, 10))
    close(D3DXVec4Minimize(u, v), (-3, 2, -5, 7))
    close(D3DXVec4Normalize(u), (1 / 11, 2 / 11, 4 / 11, 10 / 11), rtol=1e-7)
    close(D3DXVec4Scale(u, -6.5), (-6.5, -13, -26, -65))
    close(D3DXVec4Subtract(u, v), (4, -2, 9, 3))
    close(D3DXVec4Transform(u, M16), (177, 194, 211, 228))


def _array_inputs():
    i = np.arange(5, dtype=np.float32)
    return np.stack([i, 5 - i, i, 5 - i], axis=1)        # x = z = i, y = w = 5 - i


def test_array_windows_values():
    vecs = _array_inputs()
    close(D3DXVec2TransformCoordArray(vecs[:, :2], M16),
          [[6.78571403e-01, 7.85714269e-01], [6.53846204e-01, 7.69230783e-01], [0.625, 0.75],
           [5.90909123e-01, 7.27272749e-01], [5.49999952e-01, 6.99999928e-01]], rtol=1e-6)
    close(D3DXVec2TransformNormalArray(vecs[:, :2], M16),
          [[25, 30], [21, 26], [17, 22], [13, 18], [9, 14]])
    close(D3DXVec3TransformCoordArray(vecs[:, :3], M16),
          [[6.78571403e-01, 7.85714269e-01, 8.92857075e-01],
           [6.71874940e-01, 7.81249940e-01, 8.90624940e-01],
           [6.66666627e-01, 7.77777731e-01, 8.88888836e-01],
           [6.62499964e-01, 7.74999976e-01, 8.87499928e-01],
           [6.59090877e-01, 7.72727251e-01, 8.86363566e-01]], rtol=1e-6)
    close(D3DXVec3TransformNormalArray(vecs[:, :3], M16),
          [[25, 30, 35], [30, 36, 42], [35, 42, 49], [40, 48, 56], [45, 54, 63]])
    close(D3DXVec2TransformArray(vecs[:, :2], M16),
          [[38, 44, 50, 56], [34, 40, 46, 52], [30, 36, 42, 48], [26, 32, 38, 44],
           [22, 28, 34, 40]])
    close(D3DXVec3TransformArray(vecs[:, :3], M16),
          [[38, 44, 50, 56], [43, 50, 57, 64], [48, 56, 64, 72], [53, 62, 71, 80],
           [58, 68, 78, 88]])
    close(D3DXVec4TransformArray(vecs, M16),
          [[90, 100, 110, 120], [82, 92, 102, 112], [74, 84, 94, 104], [66, 76, 86, 96],
           [58, 68, 78, 88]])
    proj = D3DXMatrixPerspectiveFovLH(D3DX_PI / 4, 20 / 17, 1, 1000)
    close(D3DXVec3ProjectArray(vecs[:, :3], VIEWPORT, proj, VIEW, WORLD),
          [[1.08955420e+03, -2.26590622e+02, 2.15272754e-01],
           [1.06890344e+03, 1.03085144e+02, 1.83049560e-01],
           [1.05177905e+03, 3.76462280e+02, 1.56329080e-01],
           [1.03734888e+03, 6.06827393e+02, 1.33812696e-01],
           [1.02502356e+03, 8.03591248e+02, 1.14580572e-01]], rtol=2e-6)
    close(D3DXVec3UnprojectArray(vecs[:, :3], VIEWPORT, proj, VIEW, WORLD),
          [[-6.12403107e+00, 3.22536016e+00, 6.20571136e-01],
           [-3.80710936e+00, 2.04657936e+00, 4.46894377e-01],
           [-2.92283988e+00, 1.59668946e+00, 3.80609393e-01],
           [-2.45622563e+00, 1.35928988e+00, 3.45631927e-01],
           [-2.16789746e+00, 1.21259713e+00, 3.24018806e-01]], rtol=2e-6)


# --- NULL and edge cases ---------------------------------------------------------------
def test_null_arguments_follow_d3dx():
    v = D3DXVECTOR3(1, 2, 3)
    assert D3DXVec3Add(None, v) is None and D3DXVec3Cross(v, None) is None
    assert D3DXVec3Length(None) == 0.0 and D3DXVec3Dot(None, v) == 0.0
    assert D3DXVec2CCW(None, None) == 0.0 and D3DXVec4LengthSq(None) == 0.0
    assert D3DXVec3TransformCoord(v, None) is None
    assert D3DXVec3Project(None, VIEWPORT, None, None, None) is None


@pytest.mark.parametrize("dim", [2, 3, 4])
def test_normalize_zero_is_zero(dim):
    normalize = {2: D3DXVec2Normalize, 3: D3DXVec3Normalize, 4: D3DXVec4Normalize}[dim]
    assert list(normalize([0.0] * dim)) == [0.0] * dim


def test_extreme_magnitudes():
    big, tiny = D3DXVECTOR3(1e20, 1e20, 1e20), D3DXVECTOR3(1e-20, 0, 0)
    # The squares overflow/underflow float32, the results do not.
    assert D3DXVec3Length(big) == pytest.approx(np.sqrt(3) * float(np.float32(1e20)), rel=1e-7)
    close(D3DXVec3Normalize(big), [1 / np.sqrt(3)] * 3, rtol=1e-7)
    assert list(D3DXVec3Normalize(tiny)) == [1.0, 0.0, 0.0]
    assert D3DXVec3Length(tiny) == float(np.float32(1e-20))
    # A result that cannot be a float32 is inf, as the FLOAT return forces.
    assert D3DXVec3LengthSq(big) == np.inf and D3DXVec3Dot(big, -big) == -np.inf
    # 1e-40 is a float32 denormal and survives; 1e-60 underflows to 0.
    assert D3DXVec3LengthSq(tiny) == float(np.float32(np.float32(1e-20) ** 2.0))
    assert D3DXVec3LengthSq(tiny) > 0.0
    assert D3DXVec3LengthSq(D3DXVECTOR3(1e-30, 0, 0)) == 0.0
    close(D3DXVec3Cross(big, D3DXVECTOR3(1e-20, 0, 0)), (0, 1, -1), rtol=1e-6)


def test_transform_coord_with_zero_w_divides():
    m = D3DXMATRIX(np.diag([1.0, 1.0, 1.0, 0.0]))
    with np.errstate(all="ignore"):
        got = np.asarray(D3DXVec3TransformCoord(D3DXVECTOR3(1, 0, 0), m))
    assert got[0] == np.inf and np.isnan(got[1])


def test_unproject_singular_matrix_is_none():
    zero = D3DXMATRIX()
    assert D3DXVec3Unproject(D3DXVECTOR3(1, 2, 3), VIEWPORT, zero, None, None) is None
    assert D3DXVec3UnprojectArray(np.ones((3, 3)), VIEWPORT, zero, None, None) is None


def test_null_matrices_and_viewport_in_project():
    v = D3DXVECTOR3(0.5, -0.25, 0.75)
    close(D3DXVec3Project(v, None, None, None, None), v)
    close(D3DXVec3Project(v, VIEWPORT, None, None, None),
          (10 + 1.5 * 400, 5 + 1.25 * 340, 0.2 + 0.75 * 0.7))


def test_accepts_structs_sequences_and_arrays():
    want = D3DXVec3Cross(D3DXVECTOR3(1, 2, 3), D3DXVECTOR3(4, 5, 6))
    assert D3DXVec3Cross(D3DVECTOR(1, 2, 3), (4, 5, 6)) == want
    assert D3DXVec3Cross(np.array([1.0, 2, 3]), [4, 5, 6]) == want
    with pytest.raises(InvalidCallError, match="pV1"):
        D3DXVec3Cross([1, 2], [4, 5, 6])
    with pytest.raises(InvalidCallError, match="s must be a number"):
        D3DXVec3Scale(want, "2")


# --- independent float64 formulas (hypothesis) -------------------------------------------
vec3 = st.tuples(finite, finite, finite)
vec4 = st.tuples(finite, finite, finite, finite)


def f64(v):
    return np.asarray(np.float32(v), dtype=np.float64)


@settings(max_examples=40, deadline=None)
@given(vec3, vec3, vec3, vec3, st.floats(-2, 2, width=32))
def test_vec3_against_float64_formulas(a, b, c, d, s):
    A, B, C, D = map(f64, (a, b, c, d))
    close(D3DXVec3Cross(a, b), [A[1] * B[2] - A[2] * B[1], A[2] * B[0] - A[0] * B[2],
                                A[0] * B[1] - A[1] * B[0]], rtol=1e-6, atol=1e-3)
    assert D3DXVec3Dot(a, b) == pytest.approx(float(np.float32(A @ B)), rel=1e-6, abs=1e-6)
    close(D3DXVec3Lerp(a, b, s), A * (1 - s) + B * s, rtol=1e-5, atol=1e-3)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    close(D3DXVec3Hermite(a, b, c, d, s), h00 * A + h10 * B + h01 * C + h11 * D,
          rtol=1e-5, atol=1e-2)
    # Catmull-Rom is the Hermite spline with tangents (v2 - v0)/2 and (v3 - v1)/2.
    close(D3DXVec3CatmullRom(a, b, c, d, s),
          h00 * B + h10 * (C - A) / 2 + h01 * C + h11 * (D - B) / 2, rtol=1e-5, atol=1e-2)
    n = np.linalg.norm(A)
    close(D3DXVec3Normalize(a), A / n if n else A, rtol=1e-6, atol=1e-7)


@settings(max_examples=30, deadline=None)
@given(vec4, vec4, vec4)
def test_vec4_cross_is_orthogonal_determinant(a, b, c):
    A, B, C = map(f64, (a, b, c))
    # Component i is the cofactor of e_i in det[e; a; b; c].
    want = [np.linalg.det(np.stack([np.eye(4)[i], A, B, C])) for i in range(4)]
    close(D3DXVec4Cross(a, b, c), want, rtol=1e-4, atol=1e-1)


@settings(max_examples=30, deadline=None)
@given(st.lists(vec3, min_size=1, max_size=8), st.lists(finite, min_size=16, max_size=16))
def test_arrays_equal_scalar_functions(vectors, elements):
    m = D3DXMATRIX(*elements)
    arr = np.array(vectors, dtype=np.float32)
    with np.errstate(all="ignore"):
        pairs = [(D3DXVec3TransformCoordArray, D3DXVec3TransformCoord),
                 (D3DXVec3TransformNormalArray, D3DXVec3TransformNormal),
                 (D3DXVec3TransformArray, D3DXVec3Transform)]
        for array_form, scalar_form in pairs:
            got = array_form(arr, m)
            want = np.array([np.asarray(scalar_form(v, m)) for v in arr])
            np.testing.assert_array_equal(got, want)
        got = D3DXVec2TransformCoordArray(arr[:, :2], m)
        np.testing.assert_array_equal(got, [np.asarray(D3DXVec2TransformCoord(v, m))
                                            for v in arr[:, :2]])


def test_project_arrays_equal_scalars():
    vecs = _array_inputs()[:, :3]
    proj = D3DXMatrixPerspectiveFovLH(D3DX_PI / 4, 20 / 17, 1, 1000)
    got = D3DXVec3ProjectArray(vecs, VIEWPORT, proj, VIEW, WORLD)
    np.testing.assert_array_equal(got, [np.asarray(D3DXVec3Project(v, VIEWPORT, proj, VIEW, WORLD))
                                        for v in vecs])
    back = D3DXVec3UnprojectArray(got, VIEWPORT, proj, VIEW, WORLD)
    close(back, vecs, rtol=1e-3, atol=1e-3)


def test_c_shaped_array_call_with_strides():
    vecs = _array_inputs()                                  # 16-byte records, as in Wine's test
    want = D3DXVec3TransformCoordArray(vecs[:, :3], M16)
    got = D3DXVec3TransformCoordArray(16, vecs, 16, M16, 5)
    np.testing.assert_array_equal(got, want)
    raw = vecs.tobytes()                                    # a vertex buffer's bytes work too
    np.testing.assert_array_equal(D3DXVec3TransformCoordArray(12, raw, 16, M16, 5), want)
    out = np.full((7, 4), -1.0, dtype=np.float32)           # and the output can be scattered
    D3DXVec3TransformCoordArray(16, vecs, 16, M16, 5, pOut=out[1:])
    np.testing.assert_array_equal(out[1:6, :3], want)
    assert np.all(out[0] == -1) and np.all(out[1:6, 3] == -1) and np.all(out[6] == -1)
    np.testing.assert_array_equal(D3DXVec3TransformCoordArray(vecs[:, :3], M16, 2), want[:2])


def test_bad_array_calls_raise_invalid_call():
    with pytest.raises(InvalidCallError, match="stride"):
        D3DXVec3TransformCoordArray(16, np.zeros((5, 4)), 8, M16, 5)
    with pytest.raises(InvalidCallError, match="need"):
        D3DXVec3TransformCoordArray(16, np.zeros((2, 4)), 16, M16, 5)
    with pytest.raises(InvalidCallError, match="only 2"):
        D3DXVec3TransformCoordArray(np.zeros((2, 3)), M16, 3)
    with pytest.raises(InvalidCallError, match="shape"):
        D3DXVec3TransformCoordArray(np.zeros((2, 4)), M16)
