"""HAL clipping and the numerical extremes: defined results, no crash, no stray writes."""

import warnings

import numpy as np
import pytest
from packets_hal import XYZ, argb, draw, packet, pixels32, state, surface

W = H = 16
WHITE = 0xFFFFFFFF


def xyz(x, y, z, c=WHITE):
    return (x, y, z, c)


def perspective(near, far):
    """A left-handed D3DX-style perspective projection with 90° fov."""
    q = far / (far - near)
    m = np.zeros((4, 4), np.float32)
    m[0, 0] = m[1, 1] = 1.0
    m[2, 2], m[2, 3], m[3, 2] = q, 1.0, -q * near
    return m


def run(verts, rs=None, prim=4, count=None, **kw):
    rt = surface(21, W, H)
    n = draw(packet(prim, count or len(verts) // 3, state(W, H, {7: 0, **(rs or {})}, **kw), rt,
                    verts=verts, layout="fffc", elements=XYZ))
    return n, pixels32(rt)


def test_near_plane_clips_triangle_partly_behind():
    n, p = run([xyz(-0.8, -0.8, -0.5), xyz(0.8, -0.8, 0.5), xyz(0.0, 0.8, 0.5)])
    assert 0 < n < 100 and p[14, 13] != 0 and p[14, 2] == 0


def test_far_plane_rejects_and_inside_accepts():
    assert run([xyz(-1, -1, 1.5), xyz(1, -1, 1.5), xyz(0, 1, 1.5)])[0] == 0
    assert run([xyz(-1, -1, 0.5), xyz(1, -1, 0.5), xyz(0, 1, 0.5)])[0] > 0


def test_clipping_off_keeps_geometry_beyond_far():
    assert run([xyz(-1, -1, 1.5), xyz(1, -1, 1.5), xyz(0, 1, 1.5)], {136: 0})[0] > 0


def test_user_clip_plane_in_world_space():
    full = [xyz(-1, -1, 0.5), xyz(1, 1, 0.5), xyz(1, -1, 0.5), xyz(-1, -1, 0.5), xyz(-1, 1, 0.5), xyz(1, 1, 0.5)]
    n, p = run(full, {152: 1}, clip_planes=[(1.0, 0.0, 0.0, 0.0)])     # keep x ≥ 0
    assert n == 128 and (p[:, 8:] != 0).all() and (p[:, :8] == 0).all()
    world = np.eye(4, dtype=np.float32)
    world[3, 0] = 0.5                                   # shift the geometry right: plane stays put
    n, p = run(full, {152: 1}, clip_planes=[(1.0, 0.0, 0.0, -0.25)], world=world)
    assert (p[:, 10:] != 0).all() and (p[:, :10] == 0).all()   # world x ≥ 0.25 is pixel 10


def test_clipped_pieces_keep_order_and_flat_colour():
    red, green = argb(255, 255, 0, 0), argb(255, 0, 255, 0)
    verts = [xyz(-3, -0.5, 0.5, red), xyz(3, -0.5, 0.5, green), xyz(0, 0.9, 0.5, green)]
    n, p = run(verts, {9: 1, 22: 1}, proj=np.eye(4, dtype=np.float32))
    assert n > 0 and set(np.unique(p[p != 0])) == {red}


def test_perspective_scene_near_and_far_extremes():
    proj = perspective(1e-6, 10.0)
    verts = [xyz(-1, -1, 1e-7), xyz(1, -1, 2.0), xyz(0, 1, 2.0)]
    n, _ = run(verts, proj=proj)
    assert n > 0
    proj = perspective(1.0, 1e7)
    assert run([xyz(-1, -1, 5.0), xyz(1, -1, 5.0), xyz(0, 1, 5.0)], proj=proj)[0] > 0


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 1e30, -1e30, 1e-30])
def test_extreme_vertex_values_transformed(bad):
    verts = [xyz(bad, -1, 0.5), xyz(1, -1, 0.5), xyz(0, 1, 0.5)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for rs in ({}, {136: 0}):
            n, p = run(verts, rs)
            assert n == (p != 0).sum()


@pytest.mark.parametrize("w", [0.0, -1.0, 1e-30, -1e-30])
def test_w_zero_and_negative(w):
    proj = np.eye(4, dtype=np.float32)
    proj[3, 3] = w
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        n, p = run([xyz(-1, -1, 0), xyz(1, -1, 0), xyz(0, 1, 0)], proj=proj)
        assert n == (p != 0).sum()
        n, _ = run([xyz(-1, -1, 0), xyz(1, -1, 0), xyz(0, 1, 0)], {136: 0}, proj=proj)
        assert n == 0


def test_pretransformed_extremes_and_huge_triangles():
    rt = surface(21, W, H)
    s = state(W, H, {7: 0})
    big = 2.0 ** 23
    verts = [(-big, -1, 0.5, 1, WHITE), (big, -1, 0.5, 1, WHITE), (0, big, 0.5, 1, WHITE)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert draw(packet(4, 1, s, rt, verts=verts)) == 256
        rt = surface(21, W, H)
        verts[0] = (-2.0 ** 25, -1, 0.5, 1, WHITE)         # beyond 2^24: dropped
        assert draw(packet(4, 1, s, rt, verts=verts)) == 0
        nan_verts = [(np.nan, 0, 0.5, 1, WHITE), (8, 0, 0.5, 1, WHITE), (0, 8, 0.5, 1, WHITE)]
        assert draw(packet(4, 1, s, rt, verts=nan_verts)) == 0
        lines = [(-big, 3, 0.5, 1, WHITE), (big, 3.2, 0.5, 1, WHITE)]
        assert draw(packet(2, 1, s, rt, verts=lines)) == W


def test_far_outside_guard_band_is_clipped_exactly():
    verts = [xyz(-1e6, -1, 0.5), xyz(1e6, -1, 0.5), xyz(0, 1e6, 0.5)]
    n, p = run(verts)
    assert n == (p != 0).sum() and n > 0


def test_depth_exactly_zero_and_one_and_colours_out_of_range():
    from pyd3d9.backend import VertexElement
    rt, ds = surface(21, 4, 4), surface(80, 4, 4)
    els = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(0, 16, 3, 0, 10, 0))
    s = state(4, 4)
    from pyd3d9.hal.device import HalDevice
    HalDevice().clear([(0, 0, 4, 4)], 2, 0, 1.0, 0, (rt, None, None, None), ds)
    verts = [(-1, -1, 0.0, 1, -2.0, 5.0, np.nan, 0.5), (9, -1, 1.0, 1, -2.0, 5.0, np.nan, 0.5),
             (-1, 9, 0.0, 1, -2.0, 5.0, np.nan, 0.5)]
    assert draw(packet(4, 1, s, rt, ds, verts=verts, layout="ffffffff", elements=els)) == 16
    assert pixels32(rt)[0, 0] == argb(128, 0, 255, 0)


def test_many_sub_pixel_and_sliver_triangles():
    rng = np.random.default_rng(5)
    rt = surface(21, 64, 64)
    c = rng.uniform(0, 64, (20000, 1, 2))
    pts = (c + rng.uniform(-0.3, 0.3, (20000, 3, 2))).reshape(-1, 2)
    verts = [(x, y, 0.5, 1.0, WHITE) for x, y in pts]
    verts += [(0, 0, 0.5, 1, WHITE), (60, 0.001, 0.5, 1, WHITE), (60, 0.002, 0.5, 1, WHITE)]
    n = draw(packet(4, len(verts) // 3, state(64, 64, {7: 0}), rt, verts=verts))
    assert 0 < n < 20000


def _scalar_sutherland_hodgman(verts, planes):
    """Contract §3 written plainly, one polygon and one vertex at a time (the test oracle)."""
    poly = list(verts)
    for plane in planes:
        if not poly:
            break
        d = [plane(v[None, :])[0] for v in poly]
        out = []
        for k in range(len(poly)):
            j = (k + 1) % len(poly)
            if d[k] >= 0:
                out.append(poly[k])
            if (d[k] >= 0) != (d[j] >= 0):
                i, o = (k, j) if d[k] >= 0 else (j, k)
                t = d[i] / (d[i] - d[o])
                out.append(poly[i] + t * (poly[o] - poly[i]))
        poly = out
    return poly


def test_vectorized_clipper_equals_scalar_sutherland_hodgman():
    from pyd3d9.hal.clip import clip, clip_planes
    rng = np.random.default_rng(7)
    n = 400
    table = np.zeros((3 * n, 13), np.float32)
    table[:, 0:3] = rng.uniform(-2.5, 2.5, (3 * n, 3))
    table[:, 3] = rng.uniform(-0.5, 2.0, 3 * n)
    table[:, 4:12] = rng.uniform(0, 1, (3 * n, 8))
    s = state(W, H, {152: 3}, clip_planes=[(1.0, 0.5, 0.0, 0.2), (-0.3, 1.0, 0.2, 0.5)])
    planes = clip_planes(s, 2, 2)                 # a 2×2 viewport: the guard band planes bite
    prims = np.arange(3 * n, dtype=np.int64).reshape(n, 3)
    res, _ = clip(table, prims, np.arange(n, dtype=np.int64), planes)
    expect = []
    for p in range(n):
        poly = _scalar_sutherland_hodgman([table[i] for i in prims[p]], planes)
        expect += [np.stack([poly[0], poly[i], poly[i + 1]]) for i in range(1, len(poly) - 1)]
    got = [res.table[r] for r in res.prims]
    assert len(got) == len(expect) > n // 4
    assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(got, expect))


def test_line_clipped_at_near_plane():
    n, p = run([xyz(-1, 0.01, -1.0), xyz(1, 0.01, 1.0)], {16: 0}, prim=2, count=1)
    assert n == 8 and (p[8, 8:] != 0).all() and (p[8, :8] == 0).all()


def test_line_clipped_away_by_two_planes():
    """A line outside the near plane at one end and the guard band at the other, whose
    pieces inside each plane do not meet, draws nothing (and does not crash); a line drawn
    with it still draws."""
    gx = 32768.0 / (W / 2)
    dead = [xyz(0.0, 0.0, -1.0), xyz(2 * gx, 0.0, 0.5)]
    n, p = run(dead, prim=2, count=1)
    assert n == 0 and (p == 0).all()
    n, p = run(dead + [xyz(-1.0, 0.0, 0.5), xyz(1.0, 0.0, 0.5)], prim=2, count=2)
    assert n == W and (p[8] != 0).all()
