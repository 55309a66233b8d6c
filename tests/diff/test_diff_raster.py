"""REF == HAL, exactly: transforms, pre-transformed vertices, clipping, viewport, culling,
fill and shade modes, lines and points."""

import math

import numpy as np
import pytest
from d3dx.math import D3DXVECTOR3, D3DXMatrixLookAtLH, D3DXMatrixPerspectiveFovLH, D3DXMatrixRotationY

from pyd3d9.constants import *
from pyd3d9.structs import D3DVIEWPORT9
from pyd3d9.testing import draw_up, vertices
from pyd3d9.testing.matrices import look_at_lh, perspective_fov_lh, rotation_y, translation

SIZE = dict(width=32, height=32)
RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE


def _camera():
    """World/view/projection (d3dx math) of a camera looking at the origin from (1, 2, -4)."""
    return (D3DXMatrixRotationY(0.6),
            D3DXMatrixLookAtLH(D3DXVECTOR3(1.0, 2.0, -4.0), D3DXVECTOR3(0.0, 0.0, 0.0), D3DXVECTOR3(0.0, 1.0, 0.0)),
            D3DXMatrixPerspectiveFovLH(math.pi / 4, 1.0, 1.0, 20.0))


def _cube_triangles():
    """The 12 triangles of a unit cube with per-vertex colours, as XYZ|DIFFUSE rows."""
    corners = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    colours = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFF00, 0xFF00FFFF, 0xFFFF00FF, 0xFFFFFFFF, 0xFF808080]
    rows = []
    for a, b, c, d in faces:
        for i in (a, b, c, a, c, d):
            rows.append((*corners[i], colours[i]))
    return vertices(XYZ_DIFFUSE, rows)


CUBE = _cube_triangles()


def _transformed(dev, world, view, proj):
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetTransform(D3DTS_WORLD, world)
    dev.SetTransform(D3DTS_VIEW, view)
    dev.SetTransform(D3DTS_PROJECTION, proj)


@pytest.mark.parametrize("cull", [D3DCULL_NONE, D3DCULL_CW, D3DCULL_CCW], ids=["none", "cw", "ccw"])
def test_cube_transformed(d3d9_compare, cull):
    def scene(dev):
        _transformed(dev, *_camera())
        dev.SetRenderState(D3DRS_CULLMODE, cull)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_cube_hand_written_matrices(d3d9_compare):
    world = rotation_y(-1.1) @ translation(0.2, -0.1, 0.5)
    view = look_at_lh((-2, 1.5, -3), (0, 0, 0), (0, 1, 0))
    proj = perspective_fov_lh(1.2, 1.0, 0.5, 10.0)

    def scene(dev):
        _transformed(dev, world, view, proj)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_near_far_clipping(d3d9_compare):
    """A camera inside the cube with a near plane cutting it and a far plane close by."""
    def scene(dev):
        _transformed(dev, rotation_y(0.3), look_at_lh((0.2, 0.3, -1.6), (0, 0, 0), (0, 1, 0)),
                     perspective_fov_lh(1.4, 1.0, 0.9, 2.4))
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_guard_band_big_triangles(d3d9_compare):
    """Triangles whose corners lie far outside the viewport but inside the guard band, and
    ones crossing the guard band (clipped by it)."""
    tris = vertices(XYZ_DIFFUSE, [(-300, -200, 0.5, 0xFFFF0000), (500, -250, 0.2, 0xFF00FF00),
                                  (10, 700, 0.9, 0xFF0000FF),
                                  (-5000, 0.5, 0.3, 0xFFFFFFFF), (0.3, 9000, 0.3, 0xFF00FFFF),
                                  (4000, -3000, 0.6, 0xFFFF00FF)])

    def scene(dev):
        _transformed(dev, np.eye(4), np.eye(4), np.eye(4))
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, tris, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_user_clip_planes(d3d9_compare):
    def scene(dev):
        _transformed(dev, *_camera())
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetClipPlane(0, [1.0, 0.3, 0.0, 0.2])
        dev.SetClipPlane(2, [0.0, -1.0, 0.5, 0.4])
        dev.SetRenderState(D3DRS_CLIPPLANEENABLE, D3DCLIPPLANE0 | D3DCLIPPLANE2)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_clipping_off(d3d9_compare):
    """CLIPPING FALSE with every vertex in front of the camera (w > 0): no near/far clip."""
    def scene(dev):
        _transformed(dev, np.eye(4), look_at_lh((0.5, 0.5, -5), (0, 0, 0), (0, 1, 0)),
                     perspective_fov_lh(0.9, 1.0, 4.5, 5.5))
        dev.SetRenderState(D3DRS_CLIPPING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("vp", [(4, 6, 20, 14, 0.0, 1.0), (0, 0, 32, 32, 0.25, 0.5), (10, 10, 40, 40, 0.5, 0.5),
                                (20, 3, 30, 30, 0.0, 1.0)],
                         ids=["offset", "minmaxz", "degenerate-z", "past-the-target"])
def test_viewport(d3d9_compare, vp):
    def scene(dev):
        dev.SetViewport(D3DVIEWPORT9(*vp))
        dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.84, 0)      # clipped to the viewport
        _transformed(dev, *_camera())
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


TRIS = vertices(RHW_DIFFUSE, [(1.3, 2.7, 0.2, 1.0, 0xFFFF0000), (29.6, 5.1, 0.8, 0.5, 0xFF00FF00),
                              (12.2, 30.9, 0.5, 2.0, 0xFF0000FF),
                              (30.5, 30.2, 0.1, 1.0, 0x80FFFF00), (3.5, 16.0, 0.9, 1.0, 0x40FF00FF),
                              (20.25, 1.75, 0.4, 0.25, 0xFF00FFFF),
                              (5, 5, 0.3, 1, 0xFFFFFFFF), (5, 25, 0.3, 1, 0xFF000000), (25, 25, 0.3, 1, 0xFF808080)])


@pytest.mark.parametrize("fill", [D3DFILL_POINT, D3DFILL_WIREFRAME, D3DFILL_SOLID], ids=["point", "wire", "solid"])
@pytest.mark.parametrize("shade", [D3DSHADE_FLAT, D3DSHADE_GOURAUD], ids=["flat", "gouraud"])
def test_fill_and_shade(d3d9_compare, fill, shade):
    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_FILLMODE, fill)
        dev.SetRenderState(D3DRS_SHADEMODE, shade)
        draw_up(dev, D3DPT_TRIANGLELIST, TRIS, RHW_DIFFUSE)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("pt", [D3DPT_TRIANGLESTRIP, D3DPT_TRIANGLEFAN], ids=["strip", "fan"])
def test_flat_provoking_vertex(d3d9_compare, pt):
    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        draw_up(dev, pt, TRIS[:7], RHW_DIFFUSE)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("lastpixel", [0, 1])
def test_lines(d3d9_compare, lastpixel):
    rng = np.random.default_rng(3 + lastpixel)
    rows = [(x, y, z, 1.0, c) for (x, y), z, c in zip(rng.uniform(-3, 35, (40, 2)), rng.uniform(0, 1, 40),
                                                         rng.integers(0, 2 ** 32, 40, dtype=np.uint64))]
    rows += [(4, 4, 0.5, 1, 0xFFFFFFFF), (20, 4, 0.5, 1, 0xFFFFFFFF), (7, 7, 0.5, 1, 0xFF00FF00),
             (7, 20, 0.5, 1, 0xFF00FF00), (8.5, 8.5, 0.5, 1, 0xFFFF0000), (18.5, 18.5, 0.5, 1, 0xFF0000FF)]
    lines = vertices(RHW_DIFFUSE, [(x, y, z, w, int(c)) for x, y, z, w, c in rows])

    def scene(dev):
        dev.SetRenderState(D3DRS_LASTPIXEL, lastpixel)
        draw_up(dev, D3DPT_LINELIST, lines, RHW_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_transformed_lines_and_points_clipped(d3d9_compare):
    def scene(dev):
        _transformed(dev, *_camera())
        dev.SetRenderState(D3DRS_POINTSIZE, 3.0)
        draw_up(dev, D3DPT_LINESTRIP, CUBE[:18], XYZ_DIFFUSE)
        draw_up(dev, D3DPT_POINTLIST, CUBE[18:], XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("size,lo,hi", [(1.0, 1.0, 64.0), (2.5, 1.0, 64.0), (6.0, 1.0, 4.0), (0.5, 2.0, 64.0)],
                         ids=["1", "2.5", "clamped-max", "clamped-min"])
def test_point_size(d3d9_compare, size, lo, hi):
    pts = vertices(RHW_DIFFUSE, [(x + 0.3 * (x % 3), y, 0.5, 1.0, 0xFF000000 | (x * 7919 + y * 104729) & 0xFFFFFF)
                                 for x in range(3, 32, 7) for y in range(2, 32, 9)])

    def scene(dev):
        dev.SetRenderState(D3DRS_POINTSIZE, size)
        dev.SetRenderState(D3DRS_POINTSIZE_MIN, lo)
        dev.SetRenderState(D3DRS_POINTSIZE_MAX, hi)
        draw_up(dev, D3DPT_POINTLIST, pts, RHW_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_point_scale(d3d9_compare):
    def scene(dev):
        _transformed(dev, *_camera())
        dev.SetRenderState(D3DRS_POINTSCALEENABLE, 1)
        dev.SetRenderState(D3DRS_POINTSIZE, 0.08)
        dev.SetRenderState(D3DRS_POINTSCALE_A, 0.0)
        dev.SetRenderState(D3DRS_POINTSCALE_B, 0.0)
        dev.SetRenderState(D3DRS_POINTSCALE_C, 1.0)
        draw_up(dev, D3DPT_POINTLIST, CUBE, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


def test_perspective_correct_interpolation(d3d9_compare):
    """A floor plane receding into the distance: colours must follow perspective."""
    floor = vertices(XYZ_DIFFUSE, [(-2, -1, 0.5, 0xFFFF0000), (2, -1, 0.5, 0xFF00FF00), (-2, -1, 30, 0xFF0000FF),
                                   (2, -1, 30, 0xFFFFFFFF)])

    def scene(dev):
        _transformed(dev, np.eye(4), np.eye(4), perspective_fov_lh(1.3, 1.0, 0.25, 40.0))
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLESTRIP, floor, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


# Found by the random soups: a sliver covering no pixel centre still draws its edges.
def test_wireframe_sliver_without_covered_centres(d3d9_compare):
    sliver = vertices(RHW_DIFFUSE, [(8.128549, 4.9269247, 0.7870969, 3.8592246, 0xE2B174C9),
                                    (8.987918, 10.213465, 0.19161625, 0.7082837, 0x12C2B186),
                                    (8.904026, 11.338382, 0.8023642, 1.993573, 0xA90D0CDB)])

    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
        draw_up(dev, D3DPT_TRIANGLELIST, sliver, RHW_DIFFUSE)
    d3d9_compare(scene, width=16, height=16, count_samples=True)
