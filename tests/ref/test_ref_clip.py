"""REF transform, clipping and point size for transformed vertices (spec §5, §6; pipeline
contract §2–§4). With identity matrices and a 16x16 viewport, clip (x, y) maps to screen
((x + 1)·8, (1 − y)·8)."""

import struct

import numpy as np

from packets_ref import (A8R8G8B8, COLOR, D3DCOLOR, D16, FLOAT1, FLOAT3, LINELIST, POINTLIST,
                         POSITION, PSIZE, TRIANGLELIST, XYZ_DECL, XYZ_STRIDE, covered, packet,
                         pixels32, snapshot, surface, xyz_vertices)
from pyd3d9.backend import VertexElement
from pyd3d9.ref.device import RefDevice

SIZE = 16
RS_CULLMODE, RS_CLIPPING, RS_CLIPPLANEENABLE = 22, 136, 152
RS_POINTSIZE, RS_POINTSCALEENABLE, RS_POINTSCALE_A, RS_POINTSCALE_C = 154, 157, 158, 160
WHITE = 0xFFFFFFFF


def draw(verts, ptype, count, rs=None, ds=None, **kw):
    rt = surface(A8R8G8B8, SIZE, SIZE)
    state = snapshot(SIZE, SIZE, {RS_CULLMODE: 1, **(rs or {})}, **kw)
    n = RefDevice().draw(packet(xyz_vertices(verts), XYZ_DECL, XYZ_STRIDE, ptype, count, rt, state, ds=ds))
    return rt, n


def quad(z_top=0.5, z_bottom=0.5, c=WHITE, x0=-1.0, x1=1.0):
    a, b = (x0, 1.0, z_top, c), (x1, 1.0, z_top, c)
    cc, d = (x1, -1.0, z_bottom, c), (x0, -1.0, z_bottom, c)
    return [a, b, cc, a, cc, d]


def rect_set(x0, y0, x1, y1):
    return {(x, y) for x in range(x0, x1) for y in range(y0, y1)}


def translation(x, y, z):
    m = np.eye(4, dtype=np.float32)
    m[3, :3] = (x, y, z)
    return m


def test_identity_transform_maps_clip_to_screen():
    rt, n = draw([(-1, 1, 0.5, WHITE), (1, 1, 0.5, WHITE), (-1, -1, 0.5, WHITE)], TRIANGLELIST, 1)
    assert n == 136 and covered(rt) == {(x, y) for x in range(16) for y in range(16) if x + y < 16}


def test_world_view_projection_compose_in_order():
    # World moves +0.5 in x, view moves −0.25 in y, projection scales x by 0.5:
    # clip x = (x + 0.5)·0.5, clip y = y − 0.25.
    proj = np.diag([0.5, 1, 1, 1]).astype(np.float32)
    rt, n = draw(quad(), TRIANGLELIST, 2, world=translation(0.5, 0, 0), view=translation(0, -0.25, 0),
                 projection=proj)
    # x ∈ [−0.25, 0.75] → screen [6, 14); y ∈ [−1.25, 0.75] → screen [2, 18) clipped to 16.
    assert covered(rt) == rect_set(6, 2, 14, 16) and n == 8 * 14


def test_near_plane_clips_triangle_crossing_z0():
    ds = surface(D16, SIZE, SIZE)
    RefDevice().clear([(0, 0, SIZE, SIZE)], 2, 0, 1.0, 0, (), ds)
    rt, n = draw(quad(z_top=-0.5, z_bottom=0.5), TRIANGLELIST, 2, ds=ds)
    assert covered(rt) == rect_set(0, 8, 16, 16) and n == 128
    depth = ds.bits[:, :2 * SIZE].copy().view("<u2")
    assert depth[8, 0] == 0 and depth[7, 0] == 65535      # clipped edge at z = 0
    # Without clipping the whole quad is drawn and negative depth saturates to 0.
    rt, n = draw(quad(z_top=-0.5, z_bottom=0.5), TRIANGLELIST, 2, rs={RS_CLIPPING: 0})
    assert n == 256


def test_far_plane_clips():
    rt, n = draw(quad(z_top=0.5, z_bottom=1.5), TRIANGLELIST, 2)
    assert covered(rt) == rect_set(0, 0, 16, 8) and n == 128


def test_triangle_behind_the_eye_is_rejected():
    rt, n = draw(quad(z_top=-1, z_bottom=-0.1), TRIANGLELIST, 2)
    assert n == 0


def test_user_clip_plane_is_in_world_space():
    planes = {0: (1.0, 0.0, 0.0, 0.0)}                       # keep world x ≥ 0
    rt, n = draw(quad(), TRIANGLELIST, 2, rs={RS_CLIPPLANEENABLE: 1}, clip_planes=planes)
    assert covered(rt) == rect_set(8, 0, 16, 16)
    rt, n = draw(quad(), TRIANGLELIST, 2, rs={RS_CLIPPLANEENABLE: 1}, clip_planes=planes,
                 world=translation(-0.5, 0, 0))
    assert covered(rt) == rect_set(8, 0, 12, 16) and n == 64
    rt, n = draw(quad(), TRIANGLELIST, 2, rs={RS_CLIPPLANEENABLE: 2}, clip_planes=planes)
    assert n == 256                                           # plane 0 not enabled


def test_guard_band_clips_huge_triangles_fast():
    big = 1e5                              # 25 guard bands wide: clipped, then fully covering
    rt, n = draw([(-big, big, 0.5, WHITE), (big, big, 0.5, WHITE), (0, -big, 0.5, WHITE)], TRIANGLELIST, 1)
    assert n == 256
    # At 1e30 the float32 intersections of contract §3 lose the shape of the triangle; the
    # result is still a clipped polygon inside the guard band, each pixel drawn at most once.
    big = 1e30
    rt, n = draw([(-big, big, 0.5, WHITE), (big, big, 0.5, WHITE), (0, -big, 0.5, WHITE)], TRIANGLELIST, 1)
    assert n == len(covered(rt)) > 0
    # Entirely outside the guard band, or off to one side of the screen: nothing.
    rt, n = draw([(1e5, 0, 0.5, WHITE), (2e5, 0, 0.5, WHITE), (1e5, 1, 0.5, WHITE)], TRIANGLELIST, 1)
    assert n == 0
    rt, n = draw([(2, 0, 0.5, WHITE), (3, 0, 0.5, WHITE), (2, 1, 0.5, WHITE)], TRIANGLELIST, 1)
    assert n == 0


def test_lines_are_clipped():
    rt, n = draw([(-1, 0.03125, -1.0, WHITE), (1, 0.03125, 1.0, WHITE)], LINELIST, 1)
    # z crosses 0 at x = 0 → screen x = 8; row 7.75 rounds to 8.
    assert covered(rt) == {(x, 8) for x in range(8, 16)}


def test_points_outside_a_plane_are_dropped():
    rt, n = draw([(0, 0, -0.5, WHITE), (0, 0, 0.5, WHITE)], POINTLIST, 2)
    assert covered(rt) == {(8, 8)} and n == 1


def test_point_scale():
    # Si = 0.25, A = 1: Ss = 16 · 0.25 = 4 pixels.
    rt, n = draw([(0, 0, 0.5, WHITE)], POINTLIST, 1,
                 rs={RS_POINTSIZE: 0.25, RS_POINTSCALEENABLE: 1, RS_POINTSCALE_A: 1.0})
    assert covered(rt) == rect_set(6, 6, 10, 10)
    # C = 1 and eye distance 0.5: Ss = 4·sqrt(1 / 1.25) = 3.58 → h = 458 → pixels 7..9.
    rt, n = draw([(0, 0, 0.5, WHITE)], POINTLIST, 1,
                 rs={RS_POINTSIZE: 0.25, RS_POINTSCALEENABLE: 1, RS_POINTSCALE_A: 1.0,
                     RS_POINTSCALE_C: 1.0})
    assert covered(rt) == rect_set(7, 7, 10, 10)


def test_vertex_psize_overrides_pointsize():
    elements = (VertexElement(0, 0, FLOAT3, 0, POSITION, 0), VertexElement(0, 12, FLOAT1, 0, PSIZE, 0),
                VertexElement(0, 16, D3DCOLOR, 0, COLOR, 0))
    data = struct.pack("<4fI", 0, 0, 0.5, 2.0, WHITE)
    rt = surface(A8R8G8B8, SIZE, SIZE)
    RefDevice().draw(packet(data, elements, 20, POINTLIST, 1, rt, snapshot(SIZE, SIZE, {RS_POINTSIZE: 6.0})))
    assert covered(rt) == rect_set(7, 7, 9, 9)


def test_clipped_polygon_keeps_gouraud_colours():
    # Red top, black bottom; clipping the top half (z < 0) must not change the colour at a
    # pixel that is drawn (interpolation is linear in clip space, w = 1).
    verts = [(-1, 1, -0.5, 0xFFFF0000), (1, 1, -0.5, 0xFFFF0000), (1, -1, 0.5, 0xFF000000),
             (-1, 1, -0.5, 0xFFFF0000), (1, -1, 0.5, 0xFF000000), (-1, -1, 0.5, 0xFF000000)]
    clipped, _ = draw(verts, TRIANGLELIST, 2)
    unclipped, _ = draw(verts, TRIANGLELIST, 2, rs={RS_CLIPPING: 0})
    c, u = pixels32(clipped), pixels32(unclipped)
    assert c[12, 3] == u[12, 3] and (c[12, 3] >> 16) & 255 == 0x40     # 0.25·255 = 63.75 → 64


def test_viewport_depth_range():
    for (min_z, max_z, z, code) in ((0.2, 0.6, 0.5, 26214), (0.5, 0.5, 1.0, 32833), (0.0, 1.0, 0.0, 0)):
        ds = surface(D16, SIZE, SIZE)
        RefDevice().clear([(0, 0, SIZE, SIZE)], 2, 0, 1.0, 0, (), ds)
        rt, n = draw(quad(z, z), TRIANGLELIST, 2, ds=ds, viewport=(0, 0, SIZE, SIZE, min_z, max_z))
        assert n == 256 and int(ds.bits[5, 10:12].view("<u2")[0]) == code
