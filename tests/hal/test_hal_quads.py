"""2×2 quads, helper pixels and coarse derivatives (contract §10) on HAL: exact
`QuadRecord`s of hand-computed small triangles, lines and points, wireframe and point fill
as the lines and points of their edges and vertices, and the quad path drawing exactly
what the span rasterizer draws for every primitive (helpers are never written)."""

import numpy as np
import pytest

from packets_hal import TL, argb, packet, pixels32, state, surface
from pyd3d9.backend import VertexElement
from pyd3d9.constants import (D3DCMP_ALWAYS, D3DFILL_POINT, D3DFILL_WIREFRAME, D3DFOG_LINEAR,
                              D3DPT_LINELIST, D3DPT_LINESTRIP, D3DPT_POINTLIST,
                              D3DPT_TRIANGLEFAN, D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                              D3DRS_ALPHABLENDENABLE, D3DRS_CCW_STENCILPASS, D3DRS_DEPTHBIAS,
                              D3DRS_DESTBLEND, D3DRS_FILLMODE, D3DRS_FOGCOLOR, D3DRS_FOGENABLE,
                              D3DRS_FOGEND, D3DRS_FOGSTART, D3DRS_FOGTABLEMODE, D3DRS_LASTPIXEL,
                              D3DRS_POINTSIZE, D3DRS_SCISSORTESTENABLE, D3DRS_SHADEMODE,
                              D3DRS_SLOPESCALEDEPTHBIAS, D3DRS_SRCBLEND, D3DRS_STENCILENABLE,
                              D3DRS_STENCILFUNC, D3DRS_STENCILPASS, D3DRS_TWOSIDEDSTENCILMODE,
                              D3DRS_ZENABLE, D3DSHADE_FLAT, D3DSTENCILOP_DECR, D3DSTENCILOP_INCR)
from pyd3d9.hal.device import HalDevice
from pyd3d9.hal.keys import make_key
from pyd3d9.hal.options import HalOptions
from pyd3d9.hal.quads import derivatives

# POSITIONT float4, D3DCOLOR, TEXCOORD0 float2
TL_UV = TL + (VertexElement(0, 20, 1, 0, 5, 0),)
F = np.float32
COLOUR = argb(255, 51, 102, 153)


def _tri(scale=4.0, z=(0.5, 0.5, 0.5)):
    """(0,0), (s,0), (0,s) with uv = position / s (an affine gradient of 1/s per pixel)."""
    return [(0.0, 0.0, z[0], 1.0, COLOUR, 0.0, 0.0), (scale, 0.0, z[1], 1.0, COLOUR, 1.0, 0.0),
            (0.0, scale, z[2], 1.0, COLOUR, 0.0, 1.0)]


def _quads(verts, w=8, h=8, rs=None, **kw):
    rt = surface(21, w, h)
    pkt = packet(4, len(verts) // 3, state(w, h, {7: 0, **(rs or {})}, **kw), rt, verts=verts,
                 layout="ffffcff", elements=TL_UV)
    return HalDevice().quads(pkt), pkt.varyings


def _weights(px, py, s):
    """Contract §5 barycentrics of (0,0), (s,0), (0,s) at pixel (px, py), A = s²·256²."""
    a = (s * 256) ** 2
    e0 = (0 - s * 256) * (py * 256 - 0) - (s * 256 - 0) * (px * 256 - s * 256)
    e1 = (0 - 0) * (py * 256 - s * 256) - (0 - s * 256) * (px * 256 - 0)
    e2 = (s * 256 - 0) * (py * 256 - 0) - 0
    return [F(float(e) / float(a)) for e in (e0, e1, e2)]


def _expected_values(px, py, s, layout, z=(0.5, 0.5, 0.5)):
    """The varyings at (px, py), written out with float32 scalars as contract §5 says."""
    l0, l1, l2 = _weights(px, py, s)
    out = np.zeros(layout.width, F)
    out[0], out[1] = px, py
    out[2] = (l0 * F(z[0]) + l1 * F(z[1])) + l2 * F(z[2])
    out[3] = F(1) / ((l0 * F(1) + l1 * F(1)) + l2 * F(1))
    q = [l0 * F(1), l1 * F(1), l2 * F(1)]
    ssum = (q[0] + q[1]) + q[2]
    diffuse = [F(51) / F(255), F(102) / F(255), F(153) / F(255), F(255) / F(255)]
    uv = [(F(0), F(0)), (F(1), F(0)), (F(0), F(1))]
    per_vertex = {("COLOR", 0): [diffuse] * 3, ("COLOR", 1): [[F(0), F(0), F(0), F(1)]] * 3,
                  ("TEXCOORD", 0): uv}
    for (sem, idx), vals in per_vertex.items():
        sl = layout.slice(sem, idx)
        for c in range(sl.stop - sl.start):
            out[sl.start + c] = ((q[0] * vals[0][c] + q[1] * vals[1][c]) + q[2] * vals[2][c]) / ssum
    return out


def test_small_triangle_quads_masks_values_and_derivatives():
    """Triangle (0,0), (4,0), (0,4): top edge y = 0 and left edge x = 0 are in, the
    diagonal x + y = 4 is out, so 10 pixels in three quads; quad (2,2) covers nothing."""
    records, layout = _quads(_tri())
    assert [(r.primitive, r.piece, r.qx, r.qy, r.mask) for r in records] == [
        (0, 0, 0, 0, (True, True, True, True)),
        (0, 0, 2, 0, (True, True, True, False)),
        (0, 0, 0, 2, (True, True, True, False))]
    for r in records:
        assert r.values.dtype == np.float32 and r.values.shape == (4, layout.width)
        for i, (dx, dy) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
            assert np.array_equal(r.values[i], _expected_values(r.qx + dx, r.qy + dy, 4, layout))
    uv = layout.slice("TEXCOORD", 0)
    values = np.stack([r.values for r in records])
    ddx, ddy = derivatives(values)
    # the affine gradient: u = x/4, v = y/4 exactly, helpers extrapolating it
    assert (ddx[:, uv] == np.array([0.25, 0.0], F)).all()
    assert (ddy[:, uv] == np.array([0.0, 0.25], F)).all()
    helper = records[1].values[3]                 # pixel (3, 1), outside the triangle
    assert helper[uv.start] == F(0.75) and helper[uv.start + 1] == F(0.25)
    assert _weights(3, 1, 4)[0] == F(0.0)         # on the excluded diagonal: l0 = 0


def test_helpers_outside_triangle_extrapolate():
    """Quad (4,0) of triangle (0,0),(5,0),(0,5): pixel (5,0) lies beyond the vertex, its
    weight l0 is negative, and its u = 5/5·… extrapolates the gradient exactly."""
    records, layout = _quads(_tri(5.0), w=8, h=8)
    quad = next(r for r in records if (r.qx, r.qy) == (4, 0))
    assert quad.mask == (True, False, False, False)
    assert _weights(5, 1, 5)[0] < 0
    for i, (dx, dy) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
        assert np.array_equal(quad.values[i], _expected_values(4 + dx, dy, 5, layout))


def test_quads_at_the_target_and_scissor_edge():
    """Pixels outside the covered-pixel rect are helpers: a 3×3 target cuts x = 3 and y = 3,
    a scissor from (1, 1) cuts the first column and row; values are unchanged."""
    records, layout = _quads(_tri(), w=3, h=3)
    assert [(r.qx, r.qy, r.mask) for r in records] == [
        (0, 0, (True, True, True, True)), (2, 0, (True, False, True, False)),
        (0, 2, (True, True, False, False))]
    records, _ = _quads(_tri(), w=8, h=8, rs={174: 1}, scissor=(1, 1, 8, 8))
    assert [(r.qx, r.qy, r.mask) for r in records] == [
        (0, 0, (False, False, False, True)), (2, 0, (False, False, True, False)),
        (0, 2, (False, True, False, False))]
    for r in records:
        for i, (dx, dy) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
            assert np.array_equal(r.values[i], _expected_values(r.qx + dx, r.qy + dy, 4, layout))


def test_quads_in_primitive_then_row_order_and_culled_triangles_absent():
    verts = _tri() + [(x + 4.0, y + 4.0, z, w, c, u, v) for x, y, z, w, c, u, v in _tri()]
    records, _ = _quads(verts)
    assert [(r.primitive, r.qx, r.qy) for r in records] == [
        (0, 0, 0), (0, 2, 0), (0, 0, 2), (1, 4, 4), (1, 6, 4), (1, 4, 6)]
    records, _ = _quads(verts, rs={22: 2})       # CULL_CW drops the clockwise (A > 0) ones
    assert records == []


def test_clipped_triangle_pieces_are_numbered():
    """A triangle clipped into a quadrilateral (contract §3) reports its fan pieces 0 and 1."""
    v = [(0.0, 0.0, 0.5, 1.0, COLOUR, 0.0, 0.0), (8.0, 0.0, 0.5, 1.0, COLOUR, 1.0, 0.0),
         (0.0, 8.0, 1.5, 1.0, COLOUR, 0.0, 1.0)]
    records, _ = _quads(v)
    assert {r.piece for r in records} == {0, 1}
    assert all(r.primitive == 0 for r in records)
    pieces = [r.piece for r in records]
    assert pieces == sorted(pieces)


@pytest.mark.parametrize("rs", [{}, {27: 1, 19: 5, 20: 6}, {174: 1}, {9: 1}, {23: 4, 14: 1}])
def test_quad_path_draws_what_the_span_path_draws(rs):
    """The quad path (forced by `HalOptions.always_quads`) writes the same bits and counts:
    helper pixels reach no test and no target."""
    rng = np.random.default_rng(len(rs))
    verts = [(float(rng.uniform(-3, 19)), float(rng.uniform(-3, 19)), float(rng.uniform(0, 1)),
              float(rng.uniform(0.5, 2)), argb(*(int(v) for v in rng.integers(0, 256, 4))),
              float(rng.uniform(0, 1)), float(rng.uniform(0, 1))) for _ in range(30)]
    out = []
    for quads in (False, True):
        rt, ds = surface(21, 16, 16), surface(75, 16, 16)
        dev = HalDevice(options=HalOptions(always_quads=quads))
        dev.clear([(0, 0, 16, 16)], 7, 0xFF000000, 1.0, 0, (rt, None, None, None), ds)
        n = dev.draw(packet(4, 10, state(16, 16, {7: 1, **rs}, scissor=(2, 3, 13, 11)), rt, ds,
                            verts=verts, layout="ffffcff", elements=TL_UV))
        out.append((n, rt.bits.tobytes(), ds.bits.tobytes()))
    assert out[0][0] > 0 and out[0] == out[1]


def test_flat_shading_replaces_colours_only():
    """D3DSHADE_FLAT takes COLOR from the provoking vertex (v0 of a list) and keeps the
    texture coordinates interpolated (contract §5: SHADEMODE applies to colours)."""
    verts = _tri()
    verts[1] = verts[1][:4] + (argb(255, 255, 0, 0),) + verts[1][5:]
    flat, layout = _quads(verts, rs={9: 1})
    smooth, _ = _quads(verts)
    diffuse, uv = layout.slice("COLOR", 0), layout.slice("TEXCOORD", 0)
    first = np.array([51, 102, 153, 255], F) / F(255)
    for f, s in zip(flat, smooth):
        assert (f.values[:, diffuse] == first).all()
        assert np.array_equal(f.values[:, uv], s.values[:, uv])
    assert not all(np.array_equal(s.values[:, diffuse], np.tile(first, (4, 1))) for s in smooth)


# ---- lines and points ------------------------------------------------------------------

QUAD = ((0, 0), (1, 0), (0, 1), (1, 1))


def _records(prim, count, verts, w=8, h=8, rs=None, **kw):
    pkt = packet(prim, count, state(w, h, {D3DRS_ZENABLE: 0, **(rs or {})}, **kw), surface(21, w, h),
                 verts=verts, layout="ffffcff", elements=TL_UV)
    return HalDevice().quads(pkt), pkt.varyings


def _line_values(px, py, t, v0, v1, layout):
    """Contract §6 at a pixel with parameter t (float32): l0 = 1 − t, l1 = t, every varying
    ``(q0·a0 + q1·a1) / s`` with q_i = l_i·rhw_i; depth l0·z0 + l1·z1; w = 1/s."""
    l0, l1 = F(1) - t, t
    q0, q1 = l0 * F(v0[3]), l1 * F(v1[3])
    ssum = q0 + q1
    out = np.zeros(layout.width, F)
    out[0], out[1], out[2], out[3] = px, py, l0 * F(v0[2]) + l1 * F(v1[2]), F(1) / ssum
    colour = [F(51) / F(255), F(102) / F(255), F(153) / F(255), F(1)]
    per_vertex = {("COLOR", 0): (colour, colour), ("COLOR", 1): ([F(0), F(0), F(0), F(1)],) * 2,
                  ("TEXCOORD", 0): ((F(v0[5]), F(v0[6])), (F(v1[5]), F(v1[6])))}
    for (sem, idx), (a0, a1) in per_vertex.items():
        sl = layout.slice(sem, idx)
        for c in range(sl.stop - sl.start):
            out[sl.start + c] = (q0 * a0[c] + q1 * a1[c]) / ssum
    return out


# (endpoints, expected line pixels (contract §6, LASTPIXEL TRUE), major axis 0 = x, 1 = y)
LINES = [
    # x-major (0,1) → (4,3): dx = 1024, dy = 512; py = floor(1.5 + px/2)
    (((0.0, 1.0), (4.0, 3.0)), [(0, 1), (1, 2), (2, 2), (3, 3), (4, 3)], 0),
    # y-major (1,0) → (2,4): dx = 256, dy = 1024; px = floor(1.5 + py/4)
    (((1.0, 0.0), (2.0, 4.0)), [(1, 0), (1, 1), (2, 2), (2, 3), (2, 4)], 1),
]


@pytest.mark.parametrize("ends, pixels, axis", LINES)
def test_line_quads_one_per_pixel_with_extrapolated_helpers(ends, pixels, axis):
    """Every line pixel is the one fragment of its own quad (two pixels in quad (2,2) make
    two quads); the helpers take t = (m·256 − a0)/da of their own major coordinate m,
    beyond the last pixel too (t = 5/4), so the derivative across the major axis is
    t's step 1/4 and the other one 0."""
    (x0, y0), (x1, y1) = ends
    v0 = (x0, y0, 0.25, 1.0, COLOUR, 0.0, 0.0)
    v1 = (x1, y1, 0.75, 2.0, COLOUR, 1.0, 2.0)
    records, layout = _records(D3DPT_LINELIST, 1, [v0, v1])
    assert [(r.primitive, r.piece, r.qx, r.qy) for r in records] == [
        (0, 0, x & ~1, y & ~1) for x, y in pixels]
    for r, (x, y) in zip(records, pixels):
        assert r.mask == tuple((r.qx + dx, r.qy + dy) == (x, y) for dx, dy in QUAD)
        for i, (dx, dy) in enumerate(QUAD):
            m = (r.qx + dx, r.qy + dy)[axis]
            t = F(m / 4)                              # (m·256 − 0) / 1024, exact
            assert np.array_equal(r.values[i], _line_values(r.qx + dx, r.qy + dy, t, v0, v1, layout))
    assert records[-1].values[1 + axis, axis] == 5     # a helper beyond the end: t = 5/4
    ddx, ddy = derivatives(np.stack([r.values for r in records]))
    along, across = (ddx, ddy) if axis == 0 else (ddy, ddx)
    assert (across[:, 4:] == 0).all() and (across[:, axis] == 0).all()
    assert (along[:, axis] == 1).all()


def test_point_quads_cover_the_square_with_vertex_values():
    """A size-3 point at (2, 2): h = 384, pixels 1..3 in x and y (128 ≤ p·256 < 896), in the
    quads (0,0), (2,0), (0,2), (2,2); every pixel carries the vertex's values, so the
    derivatives of all varyings but the pixel position are 0."""
    v = (2.0, 2.0, 0.375, 0.5, COLOUR, 0.25, -3.0)
    records, layout = _records(D3DPT_POINTLIST, 1, [v], rs={D3DRS_POINTSIZE: 3.0})
    covered = lambda x, y: 1 <= x <= 3 and 1 <= y <= 3
    assert [(r.qx, r.qy) for r in records] == [(0, 0), (2, 0), (0, 2), (2, 2)]
    psize = layout.offset("PSIZE")
    uv = layout.slice("TEXCOORD", 0)
    for r in records:
        assert r.mask == tuple(covered(r.qx + dx, r.qy + dy) for dx, dy in QUAD)
        for i, (dx, dy) in enumerate(QUAD):
            row = r.values[i]
            assert (row[0], row[1], row[2], row[3]) == (r.qx + dx, r.qy + dy, F(0.375), F(2.0))
            assert row[psize] == 3.0 and tuple(row[uv]) == (F(0.25), F(-3.0))
            assert tuple(row[layout.slice("COLOR", 0)]) == (F(51) / F(255), F(102) / F(255),
                                                            F(153) / F(255), F(1))
    ddx, ddy = derivatives(np.stack([r.values for r in records]))
    assert (ddx[:, 0] == 1).all() and (ddy[:, 1] == 1).all()
    assert not ddx[:, 1:].any() and not ddy[:, 0].any() and not ddy[:, 2:].any()


def test_point_quads_are_cut_by_the_rect():
    """A size-2 point at (0, 0) covers pixels −1..0; only pixel (0, 0) is inside the target,
    so one quad with one fragment; a scissor from (1, 1) leaves none."""
    v = (0.0, 0.0, 0.5, 1.0, COLOUR, 0.0, 0.0)
    records, _ = _records(D3DPT_POINTLIST, 1, [v], rs={D3DRS_POINTSIZE: 2.0})
    assert [(r.qx, r.qy, r.mask) for r in records] == [(0, 0, (True, False, False, False))]
    records, _ = _records(D3DPT_POINTLIST, 1, [v], rs={D3DRS_POINTSIZE: 2.0, D3DRS_SCISSORTESTENABLE: 1},
                          scissor=(1, 1, 8, 8))
    assert records == []


TRIANGLE = [(0.5, 0.5, 0.25, 1.0, COLOUR, 0.0, 0.0), (6.5, 2.0, 0.5, 2.0, argb(255, 255, 0, 0), 1.0, 0.0),
            (2.0, 7.0, 0.75, 0.5, argb(0, 0, 255, 0), 0.0, 1.0)]


def _strip_primitive(records):
    return [(r.piece, r.qx, r.qy, r.mask, r.values.tobytes()) for r in records]


@pytest.mark.parametrize("flat", [False, True])
def test_wireframe_quads_are_the_quads_of_its_edges(flat):
    """Contract §5, §10: a wireframe triangle's quads are those of the lines v0→v1, v1→v2,
    v2→v0, in that order (under FLAT every edge has the triangle's provoking colours, v0's:
    the lines are given v0's colour on both ends)."""
    rs = {D3DRS_SHADEMODE: D3DSHADE_FLAT} if flat else {}
    wire, _ = _records(D3DPT_TRIANGLELIST, 1, TRIANGLE, rs={D3DRS_FILLMODE: D3DFILL_WIREFRAME, **rs})
    v0, v1, v2 = TRIANGLE if not flat else [v[:4] + TRIANGLE[0][4:5] + v[5:] for v in TRIANGLE]
    edges = [_records(D3DPT_LINELIST, 1, [a, b], rs=rs)[0] for a, b in ((v0, v1), (v1, v2), (v2, v0))]
    assert all(edges) and all(r.primitive == 0 for r in wire)
    assert _strip_primitive(wire) == _strip_primitive(edges[0] + edges[1] + edges[2])


def test_point_fill_quads_are_the_quads_of_its_vertices():
    """Contract §5, §10: a point-filled triangle's quads are those of its three vertices as
    points, in vertex order."""
    rs = {D3DRS_POINTSIZE: 2.0}
    filled, _ = _records(D3DPT_TRIANGLELIST, 1, TRIANGLE, rs={D3DRS_FILLMODE: D3DFILL_POINT, **rs})
    points, _ = _records(D3DPT_POINTLIST, 3, TRIANGLE, rs=rs)
    assert len(points) == 5 and {r.primitive for r in points} == {0, 1, 2}
    assert all(r.primitive == 0 for r in filled)
    assert _strip_primitive(filled) == _strip_primitive(points)


def test_derivatives_key_bit_reaches_lines_and_points():
    """The key bit that selects the quad rasterizer is kept for every primitive class (a
    sampler that needs LOD sets it whatever is drawn)."""
    for prim, rs in ((D3DPT_LINELIST, {}), (D3DPT_POINTLIST, {}),
                     (D3DPT_TRIANGLELIST, {D3DRS_FILLMODE: D3DFILL_WIREFRAME}),
                     (D3DPT_TRIANGLELIST, {D3DRS_FILLMODE: D3DFILL_POINT})):
        pkt = packet(prim, 1, state(8, 8, rs), surface(21, 8, 8), verts=TRIANGLE,
                     layout="ffffcff", elements=TL_UV)
        assert make_key(pkt, 4, derivatives=True).derivatives
        assert not make_key(pkt, 4).derivatives


#: (primitive type, fill mode, primitive count) drawn from 30 vertices
PICTURE_PRIMITIVES = [(D3DPT_TRIANGLELIST, None, 10), (D3DPT_LINELIST, None, 15),
                      (D3DPT_LINESTRIP, None, 29), (D3DPT_POINTLIST, None, 30),
                      (D3DPT_TRIANGLESTRIP, D3DFILL_WIREFRAME, 28),
                      (D3DPT_TRIANGLEFAN, D3DFILL_POINT, 28)]
PICTURE_STATES = [{}, {D3DRS_ALPHABLENDENABLE: 1, D3DRS_SRCBLEND: 5, D3DRS_DESTBLEND: 6},
                  {D3DRS_SCISSORTESTENABLE: 1, D3DRS_SHADEMODE: D3DSHADE_FLAT, D3DRS_LASTPIXEL: 0},
                  {D3DRS_FOGENABLE: 1, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR, D3DRS_FOGSTART: 0.2,
                   D3DRS_FOGEND: 0.9, D3DRS_FOGCOLOR: 0x00336699, D3DRS_DEPTHBIAS: 0.05,
                   D3DRS_SLOPESCALEDEPTHBIAS: 0.5},
                  {D3DRS_STENCILENABLE: 1, D3DRS_STENCILFUNC: D3DCMP_ALWAYS,
                   D3DRS_STENCILPASS: D3DSTENCILOP_INCR, D3DRS_TWOSIDEDSTENCILMODE: 1,
                   D3DRS_CCW_STENCILPASS: D3DSTENCILOP_DECR}]


@pytest.mark.parametrize("prim, fill, count", PICTURE_PRIMITIVES)
@pytest.mark.parametrize("rs", PICTURE_STATES)
def test_quad_path_draws_what_the_span_path_draws_for_every_primitive(prim, fill, count, rs):
    """Lines, points, wireframe and point fill through the quad path (`always_quads`) write
    the same colour, depth and stencil bits and occlusion counts as the span path."""
    rng = np.random.default_rng(count + len(rs))
    verts = [(float(rng.uniform(-3, 19)), float(rng.uniform(-3, 19)), float(rng.uniform(0, 1)),
              float(rng.uniform(0.5, 2)), argb(*(int(v) for v in rng.integers(0, 256, 4))),
              float(rng.uniform(0, 1)), float(rng.uniform(0, 1))) for _ in range(30)]
    states = {D3DRS_ZENABLE: 1, D3DRS_POINTSIZE: 3.0, **({D3DRS_FILLMODE: fill} if fill else {}), **rs}
    out = []
    for quads in (False, True):
        rt, ds = surface(21, 16, 16), surface(75, 16, 16)
        dev = HalDevice(options=HalOptions(always_quads=quads))
        dev.clear([(0, 0, 16, 16)], 7, 0xFF000000, 1.0, 0, (rt, None, None, None), ds)
        n = dev.draw(packet(prim, count, state(16, 16, states, scissor=(2, 3, 13, 11)), rt, ds,
                            verts=verts, layout="ffffcff", elements=TL_UV))
        out.append((n, rt.bits.tobytes(), ds.bits.tobytes()))
    assert out[0][0] > 20 and (pixels32(rt) != 0xFF000000).sum() > 20
    assert out[0] == out[1]
