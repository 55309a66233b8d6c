"""Pretransformed vertices clipped against 0 ≤ z ≤ 1 when D3DRS_CLIPPING is TRUE
(contract §3, "Pretransformed vertices"), with exact pixels from an independent scalar rasterizer of
contract §5 (exact integers) over the polygon the homogeneous formula gives."""

from fractions import Fraction

import numpy as np
import pytest

from packets_hal import TL, argb, draw, packet, pixels32, state, surface
from pyd3d9.caps import device_caps
from pyd3d9.constants import D3DDEVTYPE_HAL, D3DPMISCCAPS_CLIPTLVERTS, D3DRS_CLIPPING

W = H = 20
GREEN = argb(255, 0, 255, 0)
CLEAR = 0xFF000000


def _snap(v: float) -> int:
    return int(np.floor(np.float64(np.float32(v)) * 256 + 0.5))


def covered(tri) -> set:
    """Pixels whose centre the triangle covers (contract §5: edge functions on 16.8 fixed
    point, top-left rule), by exact integer arithmetic, one pixel at a time."""
    (x0, y0), (x1, y1), (x2, y2) = [(_snap(x), _snap(y)) for x, y in tri]
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if area == 0:
        return set()
    pts = [(x0, y0), (x1, y1), (x2, y2)] if area > 0 else [(x0, y0), (x2, y2), (x1, y1)]
    out = set()
    for py in range(H):
        for px in range(W):
            ok = True
            for k in range(3):
                (ax, ay), (bx, by) = pts[k], pts[(k + 1) % 3]
                e = (bx - ax) * (py * 256 - ay) - (by - ay) * (px * 256 - ax)
                top_left = (ay == by and bx > ax) or by < ay
                ok &= e > 0 or (e == 0 and top_left)
            if ok:
                out.add((px, py))
    return out


def _picture(verts, rs, prim=4, count=1, elements=TL, layout="ffffc"):
    rt = surface(21, W, H)
    rt.bits[:] = 0
    rt.bits.view("<u4")[:] = CLEAR
    draw(packet(prim, count, state(W, H, {7: 0, **rs}), rt, verts=verts, elements=elements,
                layout=layout))
    img = pixels32(rt)
    return {(x, y) for y in range(H) for x in range(W) if img[y, x] != CLEAR}, img


def test_caps_report_clip_tl_verts():
    assert device_caps(D3DDEVTYPE_HAL).PrimitiveMiscCaps & D3DPMISCCAPS_CLIPTLVERTS


@pytest.mark.parametrize("z2", [1.5, -0.5], ids=["far", "near"])
def test_straddling_triangle_is_cut_where_the_plane_crosses(z2):
    """(0,0,½), (16,0,½), (0,16,z2) with rhw 1: the plane z = 1 (or 0) crosses both edges to
    v2 at t = ½, so the fan (v0, v1, (8,8)), (v0, (8,8), (0,8)) is drawn."""
    verts = [(0.0, 0.0, 0.5, 1.0, GREEN), (16.0, 0.0, 0.5, 1.0, GREEN), (0.0, 16.0, z2, 1.0, GREEN)]
    got, img = _picture(verts, {})
    want = covered([(0, 0), (16, 0), (8, 8)]) | covered([(0, 0), (8, 8), (0, 8)])
    assert got == want and len(want) > 40
    assert (img[0:8, 0:8] == GREEN).all() and (img[8:, :] == CLEAR).all()


def test_clipping_false_draws_the_whole_triangle():
    verts = [(0.0, 0.0, 0.5, 1.0, GREEN), (16.0, 0.0, 0.5, 1.0, GREEN), (0.0, 16.0, 1.5, 1.0, GREEN)]
    got, _ = _picture(verts, {D3DRS_CLIPPING: 0})
    assert got == covered([(0, 0), (16, 0), (0, 16)])


def test_clipping_false_clamps_depth():
    """Without clipping the whole triangle reaches the depth buffer, z clamped to 1."""
    rt, ds = surface(21, W, H), surface(82, W, H)          # D32F_LOCKABLE: z as stored
    from pyd3d9.hal.device import HalDevice
    dev = HalDevice()
    dev.clear([(0, 0, W, H)], 3, CLEAR, 1.0, 0, (rt, None, None, None), ds)
    verts = [(0.0, 0.0, 2.0, 1.0, GREEN), (16.0, 0.0, 2.0, 1.0, GREEN), (0.0, 16.0, 2.0, 1.0, GREEN)]
    n = dev.draw(packet(4, 1, state(W, H, {D3DRS_CLIPPING: 0, 23: 8}), rt, ds, verts=verts))
    assert n == len(covered([(0, 0), (16, 0), (0, 16)]))
    depth = ds.bits.view("<f4").reshape(H, W)
    assert (depth == 1.0).all()


def test_new_vertices_take_the_homogeneous_formula():
    """v2 with rhw ½ (w = 2): h2 = (0, 32, 3, 2); the far plane cuts v0→v2 at
    t = 0.5 / (0.5 + 1) and the new vertex is h·(1/h.w) in float32 — compared with the
    same arithmetic written out here, pixel set by the independent rasterizer."""
    f = np.float32
    v0, v1, v2 = (0.0, 0.0, 0.5, 1.0), (16.0, 0.0, 0.5, 1.0), (0.0, 16.0, 1.5, 0.5)

    def homog(v):
        w = f(1) / f(v[3])
        return [f(v[0]) * w, f(v[1]) * w, f(v[2]) * w, w]

    def cut(a, b):
        da, db = a[3] - a[2], b[3] - b[2]
        t = da / (da - db)
        h = [a[i] + t * (b[i] - a[i]) for i in range(4)]
        r = f(1) / h[3]
        return (float(h[0] * r), float(h[1] * r))
    h0, h1, h2 = homog(v0), homog(v1), homog(v2)
    i1, i2 = cut(h1, h2), cut(h0, h2)
    verts = [(*v, GREEN) for v in (v0, v1, v2)]
    got, _ = _picture(verts, {})
    want = covered([(0, 0), (16, 0), i1]) | covered([(0, 0), i1, i2])
    assert got == want
    assert got != covered([(0, 0), (16, 0), (0, 16)])


def test_rejected_accepted_and_unclippable():
    """All vertices beyond z = 1: nothing; all inside: the whole triangle; a vertex with a
    finite rhw ≤ 0 (no homogeneous form): drawn as without z clipping."""
    tri = [(0.0, 0.0), (16.0, 0.0), (0.0, 16.0)]
    full = covered(tri)
    assert _picture([(x, y, 1.25, 1.0, GREEN) for x, y in tri], {})[0] == set()
    assert _picture([(x, y, 0.0, 1.0, GREEN) for x, y in tri], {})[0] == full
    verts = [(0.0, 0.0, 1.5, 1.0, GREEN), (16.0, 0.0, 1.5, 0.0, GREEN), (0.0, 16.0, 0.5, -1.0, GREEN)]
    assert _picture(verts, {})[0] == _picture(verts, {D3DRS_CLIPPING: 0})[0] == full


def test_points_drawn_iff_inside_both_planes():
    verts = [(2.0, 2.0, 0.5, 1.0, GREEN), (8.0, 8.0, 1.5, 1.0, GREEN), (14.0, 14.0, -0.25, 1.0, GREEN),
             (5.0, 14.0, 1.0, 1.0, GREEN)]
    got, _ = _picture(verts, {154: 2.0}, prim=1, count=4)      # POINTSIZE 2
    assert got == {(1, 1), (2, 1), (1, 2), (2, 2), (4, 13), (5, 13), (4, 14), (5, 14)}


def test_line_is_cut_at_the_plane():
    """A horizontal line from z ½ to z 1½ ends where z = 1: at x = 8 (t = ½)."""
    verts = [(0.0, 3.0, 0.5, 1.0, GREEN), (16.0, 3.0, 1.5, 1.0, GREEN)]
    got, _ = _picture(verts, {}, prim=2, count=1)
    assert got == {(x, 3) for x in range(0, 9)}              # LASTPIXEL TRUE: x ≤ x1
    got, _ = _picture(verts, {D3DRS_CLIPPING: 0}, prim=2, count=1)
    assert got == {(x, 3) for x in range(0, 17)}
