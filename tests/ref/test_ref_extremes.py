"""REF at the numerical extremes (DESIGN §4; pipeline contract §3–§8): every case has a
defined result, raises nothing and warns nothing. Also colour inputs: specular, defaults,
out-of-range and NaN colours."""

import struct
import warnings

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, COLOR, D16, D24S8, FLOAT3, FLOAT4, POSITION, POSITIONT,
                         TL_DECL, TL_STRIDE, TRIANGLELIST, XYZ_DECL, XYZ_STRIDE, covered, packet,
                         pixels32, snapshot, surface, tl_vertices, xyz_vertices)
from pyd3d9.backend import VertexElement
from pyd3d9.ref.device import RefDevice

SIZE = 16
NAN, INF = float("nan"), float("inf")
WHITE = 0xFFFFFFFF
RS_CULLMODE, RS_CLIPPING, RS_SPECULARENABLE = 22, 136, 29


@pytest.fixture(autouse=True)
def no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def draw_tl(verts, count=None, rs=None, ds=None):
    rt = surface(A8R8G8B8, SIZE, SIZE)
    state = snapshot(SIZE, SIZE, {RS_CULLMODE: 1, **(rs or {})})
    data = tl_vertices(verts)
    n = RefDevice().draw(packet(data, TL_DECL, TL_STRIDE, TRIANGLELIST, count or len(verts) // 3, rt, state, ds=ds))
    return rt, n


def draw_xyz(verts, rs=None, projection=None, ds=None):
    rt = surface(A8R8G8B8, SIZE, SIZE)
    state = snapshot(SIZE, SIZE, {RS_CULLMODE: 1, **(rs or {})}, projection=projection)
    n = RefDevice().draw(packet(xyz_vertices(verts), XYZ_DECL, XYZ_STRIDE, TRIANGLELIST,
                                len(verts) // 3, rt, state, ds=ds))
    return rt, n


GOOD_TL = [(0, 0, 0.5, 1, WHITE), (4, 0, 0.5, 1, WHITE), (0, 4, 0.5, 1, WHITE)]


@pytest.mark.parametrize("clipping", [0, 1])
@pytest.mark.parametrize("bad", [NAN, INF, -INF, 1e30, -1e30])
def test_pretransformed_bad_positions_drop_only_their_triangle(bad, clipping):
    for i in range(3):
        for axis in range(4):
            if clipping and axis == 2 and abs(bad) == 1e30:
                continue        # a finite z far outside [0, 1] is z-clipped: test_ref_tlclip
            tri = [list(v) for v in GOOD_TL]
            tri[i][axis] = bad
            rt, n = draw_tl([tuple(v) for v in tri] + GOOD_TL, count=2, rs={RS_CLIPPING: clipping})
            # A huge z or rhw is still finite: the triangle is drawn (z saturates without
            # clipping; with clipping rhw = 1e30 is inside both z planes and rhw = -1e30 has
            # no homogeneous form, so neither is z-clipped, contract §3).
            drawn_anyway = axis in (2, 3) and abs(bad) == 1e30
            assert n == (20 if drawn_anyway else 10)


def test_tiny_coordinates_snap_to_zero():
    rt, n = draw_tl([(1e-30, 1e-30, 0.5, 1, WHITE), (4, 1e-30, 0.5, 1, WHITE), (1e-30, 4, 0.5, 1, WHITE)])
    assert n == 10 and (0, 0) in covered(rt)


def test_zero_rhw_falls_back_to_linear_interpolation():
    rt, n = draw_tl([(0, 0, 0.5, 0.0, 0xFFFF0000), (8, 0, 0.5, 0.0, 0xFF000000), (0, 8, 0.5, 0.0, 0xFF000000)])
    assert n == 36 and pixels32(rt)[0, 2] == 0xFFBF0000      # as with rhw = 1


@pytest.mark.parametrize("bad", [NAN, INF, -INF])
def test_transformed_non_finite_positions_drop_the_triangle(bad):
    for clipping in (1, 0):
        for axis in range(3):
            v = [-1.0, 1.0, 0.5]
            v[axis] = bad
            tri = [tuple(v) + (WHITE,), (1, 1, 0.5, WHITE), (-1, -1, 0.5, WHITE)]
            rt, n = draw_xyz(tri, rs={RS_CLIPPING: clipping})
            # NaN: dropped before clipping. Inf: without clipping dropped at once; with
            # clipping the intersection with the guard band or near plane is NaN
            # (in + 0·inf), and a non-finite clipped vertex drops the triangle.
            assert n == 0


def perspective(zn, zf):
    """D3DXMatrixPerspectiveFovLH-style projection with a 90° fov and aspect 1."""
    m = np.zeros((4, 4), np.float32)
    m[0, 0] = m[1, 1] = 1.0
    m[2, 2] = zf / (zf - zn)
    m[2, 3] = 1.0
    m[3, 2] = -zn * zf / (zf - zn)
    return m


@pytest.mark.parametrize("zn, zf, d", [(1e-6, 1.0, 0.5), (1.0, 1e7, 2.0), (1e-6, 10.0, 2.0)])
def test_extreme_near_far_ratios(zn, zf, d):
    # A quad at eye depth d covering the view at that depth: every pixel drawn, depth within
    # a few float32 steps of the exact value (barycentric weights do not sum to exactly 1).
    ds = surface(D24S8, SIZE, SIZE)
    RefDevice().clear([(0, 0, SIZE, SIZE)], 2, 0, 1.0, 0, (), ds)
    q = [(-d, d, d, WHITE), (d, d, d, WHITE), (d, -d, d, WHITE), (-d, d, d, WHITE), (d, -d, d, WHITE), (-d, -d, d, WHITE)]
    rt, n = draw_xyz(q, projection=perspective(zn, zf), ds=ds)
    assert n == 256
    codes = set((ds.bits[:, :4 * SIZE].copy().view("<u4") >> 8).ravel().tolist())
    expected = round((zf / (zf - zn)) * (1 - zn / d) * 0xFFFFFF)
    assert all(abs(c - expected) <= 8 for c in codes)


def test_w_near_zero_and_negative():
    proj = perspective(0.1, 100.0)
    # A triangle passing through the eye plane (w = 0) and behind it (w < 0).
    tri = [(-1, 0, -1.0, WHITE), (1, 0, 1e-7, WHITE), (0, 1, 5.0, WHITE)]
    rt, n = draw_xyz(tri, projection=proj)
    assert n == len(covered(rt))
    rt, n = draw_xyz(tri, projection=proj, rs={RS_CLIPPING: 0})
    assert n == 0                               # w ≤ 0 at a vertex without clipping: dropped
    behind = [(-1, 0, -1.0, WHITE), (1, 0, -2.0, WHITE), (0, 1, -3.0, WHITE)]
    assert draw_xyz(behind, projection=proj)[1] == 0


def test_depth_exactly_zero_and_one():
    ds = surface(D16, SIZE, SIZE)
    RefDevice().clear([(0, 0, SIZE, SIZE)], 2, 0, 0.0, 0, (), ds)
    _, n = draw_tl([(0, 0, 0.0, 1, WHITE), (4, 0, 0.0, 1, WHITE), (0, 4, 0.0, 1, WHITE)], ds=ds)
    assert n == 10                                        # 0 ≤ 0 passes LESSEQUAL
    RefDevice().clear([(0, 0, SIZE, SIZE)], 2, 0, 1.0, 0, (), ds)
    _, n = draw_tl([(0, 0, 1.0, 1, WHITE), (4, 0, 1.0, 1, WHITE), (0, 4, 1.0, 1, WHITE)], ds=ds)
    assert n == 10 and int(ds.bits[0, :2].view("<u2")[0]) == 65535
    _, n = draw_tl([(0, 0, 7.0, 1, WHITE), (4, 0, 7.0, 1, WHITE), (0, 4, -3.0, 1, WHITE)], ds=ds,
                   rs={RS_CLIPPING: 0})
    assert n == 10                                        # out-of-range z saturates


FLOAT_COLOUR_DECL = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(0, 16, FLOAT4, 0, COLOR, 0),
                     VertexElement(0, 32, FLOAT4, 0, COLOR, 1))


def draw_float_colours(diffuse, specular, rs=None):
    verts = [(0, 0), (4, 0), (0, 4)]
    data = b"".join(struct.pack("<12f", x, y, 0.5, 1, *diffuse, *specular) for x, y in verts)
    rt = surface(A8R8G8B8, SIZE, SIZE)
    RefDevice().draw(packet(data, FLOAT_COLOUR_DECL, 48, TRIANGLELIST, 1, rt,
                            snapshot(SIZE, SIZE, {RS_CULLMODE: 1, **(rs or {})})))
    return int(pixels32(rt)[0, 0])


def test_colours_outside_range_and_nan_saturate():
    assert draw_float_colours((2.0, -1.0, NAN, 0.5), (0, 0, 0, 1)) == 0x80FF0000
    assert draw_float_colours((INF, -INF, 0.25, NAN), (0, 0, 0, 1)) == 0x00FF0040


def test_specular_enable_adds_and_saturates():
    diffuse, specular = (0.5, 0.75, 0.0, 1.0), (0.25, 0.5, 0.2, 0.0)
    assert draw_float_colours(diffuse, specular) == 0xFF80BF00
    assert draw_float_colours(diffuse, specular, rs={RS_SPECULARENABLE: 1}) == 0xFFBFFF33


def test_missing_colours_default_white_and_black():
    decl = (VertexElement(0, 0, FLOAT3, 0, POSITION, 0),)
    data = struct.pack("<9f", -1, 1, 0.5, 1, 1, 0.5, -1, -1, 0.5)
    rt = surface(A8R8G8B8, SIZE, SIZE)
    RefDevice().draw(packet(data, decl, 12, TRIANGLELIST, 1, rt,
                            snapshot(SIZE, SIZE, {RS_CULLMODE: 1, RS_SPECULARENABLE: 1})))
    assert int(pixels32(rt)[0, 0]) == 0xFFFFFFFF


def test_huge_pretransformed_triangle_costs_only_the_target():
    big = 1.6e7                                       # just under the 2^24 limit (contract §4)
    rt, n = draw_tl([(-big, -big, 0.5, 1, WHITE), (big, -big, 0.5, 1, WHITE), (0, big, 0.5, 1, WHITE)])
    assert n == 256
    rt, n = draw_tl([(5e5, 5e5, 0.5, 1, WHITE), (9e5, 5e5, 0.5, 1, WHITE), (5e5, 9e5, 0.5, 1, WHITE)])
    assert n == 0


