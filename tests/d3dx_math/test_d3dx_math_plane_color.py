"""D3DXPlane*, D3DXColor* and D3DXFresnelTerm."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from d3dx.math import *

PLANE = D3DXPLANE(-3, -1, 4, 7)
MAT = D3DXMATRIX(10, 5, 7, 8, 11, 20, 16, 33, 19, -21, 30, 43, 2, 3, -4, -40)


def close(got, want, rtol=1e-5, atol=1e-5):
    np.testing.assert_allclose(np.asarray(got, dtype=np.float64), want, rtol=rtol, atol=atol)


def test_plane_windows_values():
    assert D3DXPlaneDot(PLANE, D3DXVECTOR4(2, 5, -6, 11)) == 42.0
    assert D3DXPlaneDotCoord(PLANE, D3DXVECTOR3(2, 5, -6)) == -28.0
    assert D3DXPlaneDotNormal(PLANE, D3DXVECTOR3(2, 5, -6)) == -35.0
    close(D3DXPlaneFromPointNormal(D3DXVECTOR3(11, 13, 15), D3DXVECTOR3(17, 31, 24)),
          (17, 31, 24, -950))
    close(D3DXPlaneFromPoints(D3DXVECTOR3(1, 2, 3), D3DXVECTOR3(1, -6, -5),
                              D3DXVECTOR3(83, 74, 65)),
          (0.085914, -0.704492, 0.704492, -0.790406))
    close(D3DXPlaneIntersectLine(PLANE, D3DXVECTOR3(9, 6, 3), D3DXVECTOR3(2, 5, 8)),
          (20 / 3, 17 / 3, 14 / 3))
    assert D3DXPlaneIntersectLine(PLANE, D3DXVECTOR3(11, 13, 15), D3DXVECTOR3(17, 31, 24)) is None
    close(D3DXPlaneNormalize(PLANE), np.array([-3, -1, 4, 7]) / np.sqrt(26), rtol=1e-6)
    assert list(D3DXPlaneNormalize(D3DXPLANE(0, 0, 0, 4.3))) == [0.0] * 4
    close(D3DXPlaneTransform(PLANE, MAT), (49, -98, 55, -165))
    close(D3DXPlaneScale(PLANE, 0.5), (-1.5, -0.5, 2, 3.5))


def test_plane_transform_array_windows_values_and_scalar_agreement():
    i = np.arange(5, dtype=np.float32)
    planes = np.stack([i, 5 - i, i, 5 - i], axis=1)
    m = D3DXMATRIX(*range(1, 17))
    got = D3DXPlaneTransformArray(planes, m)
    close(got, [[90, 100, 110, 120], [82, 92, 102, 112], [74, 84, 94, 104], [66, 76, 86, 96],
                [58, 68, 78, 88]])
    np.testing.assert_array_equal(got, [np.asarray(D3DXPlaneTransform(p, m)) for p in planes])
    np.testing.assert_array_equal(D3DXPlaneTransformArray(16, planes, 16, m, 5), got)


def test_plane_nulls_and_extremes():
    assert D3DXPlaneDot(None, (1, 2, 3, 4)) == 0.0 and D3DXPlaneDotCoord(PLANE, None) == 0.0
    assert D3DXPlaneNormalize(None) is None and D3DXPlaneIntersectLine(None, (0, 0, 0),
                                                                        (1, 1, 1)) is None
    close(D3DXPlaneNormalize(D3DXPLANE(1e20, 0, 0, 1e20)), (1, 0, 0, 1), rtol=1e-7)
    close(D3DXPlaneNormalize(D3DXPLANE(0, 1e-20, 0, 2e-20)), (0, 1, 0, 2), rtol=1e-7)
    # Collinear points: the normal normalises to zero, so the plane is all zero.
    assert list(D3DXPlaneFromPoints((0, 0, 0), (1, 1, 1), (2, 2, 2))) == [0.0] * 4


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-50, 50, width=32), min_size=9, max_size=9))
def test_plane_through_points_contains_them(c):
    p1, p2, p3 = (np.array(c[i:i + 3], np.float32) for i in (0, 3, 6))
    n = np.cross((p2 - p1).astype(np.float64), (p3 - p1).astype(np.float64))
    if np.linalg.norm(n) < 1e-1:
        return
    plane = D3DXPlaneFromPoints(p1, p2, p3)
    for p in (p1, p2, p3):
        assert abs(D3DXPlaneDotCoord(plane, p)) < 1e-3
    close(np.asarray(plane)[:3], n / np.linalg.norm(n), atol=1e-5)
    a, b = p1 + n, p1 - 2 * n                               # a segment across the plane
    close(D3DXPlaneIntersectLine(plane, a, b), p1, atol=1e-2 * (1 + np.abs(p1).max()))


def test_color_windows_values():
    color = D3DXCOLOR(0.2, 0.75, 0.41, 0.93)
    c1, c2 = D3DXCOLOR(0.6, 0.55, 0.23, 0.82), D3DXCOLOR(0.3, 0.5, 0.76, 0.11)
    close(D3DXColorAdd(c1, c2), (0.9, 1.05, 0.99, 0.93))
    close(D3DXColorAdjustContrast(color, 0.3), (0.41, 0.575, 0.473, 0.93))
    close(D3DXColorAdjustSaturation(color, 0.3), (0.486028, 0.651028, 0.549028, 0.93))
    close(D3DXColorLerp(color, c1, 0.3), (0.32, 0.69, 0.356, 0.897))
    close(D3DXColorModulate(c1, c2), (0.18, 0.275, 0.1748, 0.0902))
    close(D3DXColorNegative(color), (0.8, 0.25, 0.59, 0.93))
    close(D3DXColorNegative(D3DXCOLOR(0.2, 1.75, 0.41, 0.93)), (0.8, -0.75, 0.59, 0.93))
    close(D3DXColorNegative(D3DXCOLOR(0.2, -0.75, 0.41, 0.93)), (0.8, 1.75, 0.59, 0.93))
    close(D3DXColorScale(color, 0.3), (0.06, 0.225, 0.123, 0.279))
    close(D3DXColorSubtract(color, c2), (-0.1, 0.25, -0.35, 0.82))
    assert D3DXColorAdd(None, c2) is None and D3DXColorNegative(None) is None


def test_saturation_zero_is_grey_and_one_is_identity():
    c = D3DXCOLOR(0.9, 0.1, 0.4, 0.5)
    grey = 0.2125 * np.float32(0.9) + 0.7154 * np.float32(0.1) + 0.0721 * np.float32(0.4)
    close(D3DXColorAdjustSaturation(c, 0.0), (grey, grey, grey, 0.5), rtol=1e-6)
    close(D3DXColorAdjustSaturation(c, 1.0), c, rtol=1e-6)
    close(D3DXColorAdjustContrast(c, 0.0), (0.5, 0.5, 0.5, 0.5))


def test_fresnel_term():
    assert D3DXFresnelTerm(0.5, 1.5) == pytest.approx(8.91867128e-02, rel=2e-7)
    # Normal incidence: ((n - 1)/(n + 1))², and grazing incidence reflects everything.
    assert D3DXFresnelTerm(1.0, 1.5) == pytest.approx(0.04, rel=1e-6)
    assert D3DXFresnelTerm(0.0, 1.33) == pytest.approx(1.0, rel=1e-6)
    with np.errstate(all="ignore"):
        assert np.isnan(D3DXFresnelTerm(0.1, 0.5))          # total internal reflection


@settings(max_examples=40, deadline=None)
@given(st.floats(0.015625, 1.0, width=32), st.floats(1.015625, 3.0, width=32))
def test_fresnel_against_polarised_average(cos_i, n):
    c, n = np.float64(np.float32(cos_i)), np.float64(np.float32(n))
    cos_t = np.sqrt(1 - (1 - c * c) / (n * n))               # Snell
    rs = ((c - n * cos_t) / (c + n * cos_t)) ** 2
    rp = ((cos_t - n * c) / (cos_t + n * c)) ** 2
    assert D3DXFresnelTerm(cos_i, n) == pytest.approx((rs + rp) / 2, rel=1e-5, abs=1e-7)
