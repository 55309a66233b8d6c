"""2×2 quads, helper pixels and coarse derivatives (contract §10) on HAL: exact
`QuadRecord`s of hand-computed small triangles, and the quad path drawing exactly what the
span rasterizer draws (helpers are never written)."""

import numpy as np
import pytest

from packets_hal import TL, argb, packet, pixels32, state, surface
from pyd3d9.backend import VertexElement
from pyd3d9.hal.device import HalDevice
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
