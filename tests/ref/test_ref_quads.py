"""REF's 2×2 quads, helper pixels and derivatives (pipeline contract §10), seen through
`RefDevice.quads` and through `pixel_stage_override`. Expected values are hand-computed:
the triangles have power-of-two areas in fixed point, so every barycentric and every
interpolated value below is exact."""

import struct

import numpy as np

from packets_ref import (A8R8G8B8, COLOR, D16, FLOAT1, FLOAT2, FLOAT3, FLOAT4, LINELIST, POINTLIST, POSITIONT,
                         TEXCOORD, TRIANGLELIST, packet, pixels32, snapshot, surface)
from pyd3d9.backend import VertexElement
from pyd3d9.constants import (D3DCMP_ALWAYS, D3DRS_POINTSIZE, D3DRS_SCISSORTESTENABLE,
                              D3DRS_SHADEMODE, D3DRS_ZENABLE, D3DRS_ZFUNC, D3DSHADE_FLAT)
from pyd3d9.ref.device import RefDevice

# POSITIONT, FLOAT4 diffuse, FLOAT2 texcoord 0: layout POSITION 0-3, COLOR0 4-7, COLOR1 8-11
# (the default specular (0, 0, 0, 1)), TEXCOORD0 12-13 (width 14).
DECL = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(0, 16, FLOAT4, 0, COLOR, 0),
        VertexElement(0, 32, FLOAT2, 0, TEXCOORD, 0))
STRIDE = 40
T, F = True, False


def data(verts):
    """(x, y, z, rhw, (r, g, b, a), (u, v)) rows → bytes."""
    return b"".join(struct.pack("<4f4f2f", x, y, z, rhw, *c, *uv) for x, y, z, rhw, c, uv in verts)


def right_triangle(side):
    """(0,0)–(side,0)–(0,side), clockwise; red 0→1 along x, green 0→1 along y, blue 0.25;
    texcoord u = 0→side/2 along x, v = 0→−side/4 along y; z 0.5, rhw 1."""
    return [(0, 0, 0.5, 1, (0, 0, 0.25, 1), (0, 0)),
            (side, 0, 0.5, 1, (1, 0, 0.25, 1), (side / 2, 0)),
            (0, side, 0.5, 1, (0, 1, 0.25, 1), (0, -side / 4))]


def expected_row(x, y, side):
    """Hand value of the layout at pixel centre (x, y): l1 = x/side, l2 = y/side, s = 1."""
    return [x, y, 0.5, 1, x / side, y / side, 0.25, 1, 0, 0, 0, 1, x / 2, -y / 4]


def tri_packet(verts, rt, state, ds=None):
    return packet(data(verts), DECL, STRIDE, TRIANGLELIST, len(verts) // 3, rt, state, ds=ds)


def check_record(rec, qx, qy, mask, side):
    assert (rec.primitive, rec.piece, rec.qx, rec.qy, rec.mask) == (0, 0, qx, qy, mask)
    assert rec.values.dtype == np.float32 and rec.values.shape == (4, 14)
    rows = [expected_row(qx + ox, qy + oy, side) for ox, oy in ((0, 0), (1, 0), (0, 1), (1, 1))]
    np.testing.assert_array_equal(rec.values, np.array(rows, np.float32))


def test_affine_gradient_quads_and_extrapolated_helpers():
    # 8-pixel right triangle: covered iff x, y ≥ 0 and x + y < 8 (the hypotenuse is neither
    # top nor left). Quads with qx + qy ≤ 4 are full; those with qx + qy = 6 miss their
    # bottom-right pixel (x + y = 8), a helper whose values extrapolate exactly.
    rt = surface(A8R8G8B8, 16, 16)
    records = RefDevice().quads(tri_packet(right_triangle(8), rt, snapshot(16, 16)))
    order = [(qx, qy) for qy in (0, 2, 4, 6) for qx in (0, 2, 4, 6) if qx + qy <= 6]
    assert [(r.qx, r.qy) for r in records] == order
    for rec in records:
        mask = (T, T, T, T) if rec.qx + rec.qy <= 4 else (T, T, T, F)
        check_record(rec, rec.qx, rec.qy, mask, 8)
    # Derivatives per §10 are the exact gradient: d(red)/dx = 1/8, d(green)/dy = 1/8,
    # du/dx = 1/2, dv/dy = −1/4, every other column's derivative 0 except x, y themselves.
    rec = records[-1]
    ddx = rec.values[1] - rec.values[0]
    ddy = rec.values[2] - rec.values[0]
    np.testing.assert_array_equal(ddx, np.array([1, 0, 0, 0, 0.125, 0, 0, 0, 0, 0, 0, 0, 0.5, 0], np.float32))
    np.testing.assert_array_equal(ddy, np.array([0, 1, 0, 0, 0, 0.125, 0, 0, 0, 0, 0, 0, 0, -0.25], np.float32))
    assert not pixels32(rt).any()                       # quads() draws nothing


def test_quads_at_the_target_edge_have_helpers_outside_it():
    # A 7×7 target inside a 16-pixel triangle: column 7 and row 7 are outside the
    # covered-pixel rect, so quads at qx = 6 or qy = 6 have helpers there.
    rt = surface(A8R8G8B8, 7, 7)
    records = RefDevice().quads(tri_packet(right_triangle(16), rt, snapshot(7, 7)))
    assert [(r.qx, r.qy) for r in records] == [(qx, qy) for qy in (0, 2, 4, 6) for qx in (0, 2, 4, 6)]
    for rec in records:
        mask = (T, rec.qx < 6, rec.qy < 6, rec.qx < 6 and rec.qy < 6)
        check_record(rec, rec.qx, rec.qy, mask, 16)


def test_quads_at_the_scissor_edge():
    # Scissor (1, 1)–(4, 4): the four quads touching it, covered only inside [1, 4)².
    rt = surface(A8R8G8B8, 8, 8)
    state = snapshot(8, 8, {D3DRS_SCISSORTESTENABLE: 1}, scissor=(1, 1, 4, 4))
    records = RefDevice().quads(tri_packet(right_triangle(16), rt, state))
    masks = {(0, 0): (F, F, F, T), (2, 0): (F, F, T, T), (0, 2): (F, T, F, T), (2, 2): (T, T, T, T)}
    assert [(r.qx, r.qy) for r in records] == list(masks)
    for rec in records:
        check_record(rec, rec.qx, rec.qy, masks[(rec.qx, rec.qy)], 16)


def test_helpers_are_never_written():
    # (0.5, 0.5)–(1.75, 0.5)–(0.5, 1.75) covers the centre (1, 1) only: the quad (0, 0)
    # with mask (F, F, F, T). Even a pixel stage that colours all four pixels writes
    # exactly one pixel of colour and depth, and counts one sample.
    verts = [(0.5, 0.5, 0.25, 1, (1, 1, 1, 1), (0, 0)), (1.75, 0.5, 0.25, 1, (1, 1, 1, 1), (0, 0)),
             (0.5, 1.75, 0.25, 1, (1, 1, 1, 1), (0, 0))]
    rt, ds = surface(A8R8G8B8, 4, 4), surface(D16, 4, 4)
    rt.bits[...] = 0x11
    ds.bits[...] = 0xFF
    state = snapshot(4, 4, {D3DRS_ZENABLE: 1, D3DRS_ZFUNC: D3DCMP_ALWAYS})
    pk = tri_packet(verts, rt, state, ds)
    dev = RefDevice()
    records = dev.quads(pk)
    assert [(r.qx, r.qy, r.mask) for r in records] == [(0, 0, (F, F, F, T))]
    seen = []

    def stage(layout, values, ddx, ddy):
        seen.append(values.shape)
        return [np.tile(np.float32([0, 0, 1, 1]), (len(values), 1))]

    dev.pixel_stage_override = stage
    assert dev.draw(pk) == 1
    assert seen == [(4, 14)]                              # helpers ran the stage
    expect = np.full((4, 4), 0x11111111, np.uint32)
    expect[1, 1] = 0xFF0000FF
    np.testing.assert_array_equal(pixels32(rt), expect)
    depth = ds.bits[:4, :8].copy().view("<u2")
    expect_depth = np.full((4, 4), 0xFFFF, np.uint16)
    expect_depth[1, 1] = 16384                            # trunc(0.25·65535 + 0.5)
    np.testing.assert_array_equal(depth, expect_depth)


def test_clipped_fan_pieces_share_the_primitive_index():
    # Pretransformed, CLIPPING TRUE: z 0.5, 0.5, 1.5 at (0,0), (8,0), (0,8) is cut at z = 1
    # (y = 4) into the fan (0,0)(8,0)(4,4) and (0,0)(4,4)(0,4) (contract §3): pieces 0 and 1
    # of primitive 0 covering x + y < 8, y < 4 once each; depth 0.5 + y/8 exactly.
    verts = [(0, 0, 0.5, 1, (1, 1, 1, 1), (0, 0)), (8, 0, 0.5, 1, (1, 1, 1, 1), (0, 0)),
             (0, 8, 1.5, 1, (1, 1, 1, 1), (0, 0))]
    records = RefDevice().quads(tri_packet(verts, surface(A8R8G8B8, 16, 16), snapshot(16, 16)))
    assert {(r.primitive, r.piece) for r in records} == {(0, 0), (0, 1)}
    assert [r.piece for r in records] == sorted(r.piece for r in records)
    covered = []
    for rec in records:
        for i, m in enumerate(rec.mask):
            if m:
                x, y = rec.qx + (i & 1), rec.qy + (i >> 1)
                covered.append((x, y))
                assert rec.values[i, 2] == np.float32(0.5 + y / 8)
    assert sorted(covered) == sorted((x, y) for y in range(4) for x in range(8 - y))


def test_line_quads_derive_along_the_line_only():
    # x-major line (0, 1) → (8, 1), red 0 → 1: t = px/8 at each column, whatever the row,
    # so ddx(red) = 1/8 and ddy(red) = 0; every line pixel is the one fragment of its quad.
    verts = [(0, 1, 0.5, 1, (0, 0, 0, 1), (0, 0)), (8, 1, 0.5, 1, (1, 0, 0, 1), (0, 0))]
    rt = surface(A8R8G8B8, 16, 4)
    calls = []

    def stage(layout, values, ddx, ddy):
        calls.append((values.copy(), ddx[0].copy(), ddy[0].copy()))
        return [values[:, 4:8]]

    dev = RefDevice()
    dev.pixel_stage_override = stage
    pk = packet(data(verts), DECL, STRIDE, LINELIST, 1, rt, snapshot(16, 4))
    assert dev.draw(pk) == 9                            # LASTPIXEL TRUE: columns 0..8
    assert len(calls) == 9
    for k, (values, ddx, ddy) in enumerate(calls):
        qx = k & ~1
        np.testing.assert_array_equal(values[:, 4], np.float32([qx / 8, (qx + 1) / 8] * 2))
        assert ddx[4] == np.float32(0.125) and ddy[4] == 0 and ddy[0] == 0 and ddy[1] == 1
    records = dev.quads(pk)                             # the same quads, one per line pixel
    assert [(r.primitive, r.qx, r.qy, r.mask) for r in records] == [
        (0, k & ~1, 0, (False, False, k % 2 == 0, k % 2 == 1)) for k in range(9)]
    for r, (values, _ddx, _ddy) in zip(records, calls):
        np.testing.assert_array_equal(r.values, values)
    row = pixels32(rt)[1]
    assert [int(row[x]) >> 16 & 0xFF for x in range(9)] == [int(x / 8 * 255 + 0.5) for x in range(9)]
    assert not pixels32(rt)[[0, 2, 3]].any() and not row[9:].any()


def test_point_quads_have_zero_derivatives():
    # A size-2 point at (2, 2) covers pixels 1..2 in x and y: four quads with one, two or
    # four covered pixels, every varying equal on all pixels (derivatives 0).
    verts = [(2, 2, 0.5, 1, (0.5, 0.25, 1, 1), (3, 4))]
    rt = surface(A8R8G8B8, 4, 4)
    calls = []

    def stage(layout, values, ddx, ddy):
        calls.append((ddx[0].copy(), ddy[0].copy()))
        return [values[:, 4:8]]

    dev = RefDevice()
    dev.pixel_stage_override = stage
    assert dev.draw(packet(data(verts), DECL, STRIDE, POINTLIST, 1, rt,
                           snapshot(4, 4, {D3DRS_POINTSIZE: 2.0}))) == 4
    assert len(calls) == 4
    for ddx, ddy in calls:
        assert ddx[0] == 1 and ddy[1] == 1 and not ddx[2:].any() and not ddy[2:].any()
    # (0.5, 0.25, 1, 1) → B 255, G trunc(63.75 + 0.5) = 64, R 128, A 255
    expect = np.zeros((4, 4), np.uint32)
    expect[1:3, 1:3] = 0xFF8040FF
    np.testing.assert_array_equal(pixels32(rt), expect)



def test_layout_order_and_flat_shading_of_colours_only():
    # Declared TEXCOORD1 (FLOAT3) before TEXCOORD0 (FLOAT1), two texture stages running:
    # the layout puts stage 0's set 0 (1 float, column 12) before stage 1's set 1 (3 floats,
    # columns 13-15). SHADEMODE FLAT takes diffuse and specular from the provoking vertex
    # 0, and still interpolates the texcoords.
    decl = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(0, 16, FLOAT4, 0, COLOR, 0),
            VertexElement(0, 32, FLOAT3, 0, TEXCOORD, 1), VertexElement(0, 44, FLOAT1, 0, TEXCOORD, 0))
    rows = [((0, 0, 0.5, 1), (0.5, 0.25, 0.75, 1), (0, 0, 1), (0,)),
            ((8, 0, 0.5, 1), (1, 0, 0, 1), (8, 0, 1), (2,)),
            ((0, 8, 0.5, 1), (0, 1, 0, 0), (0, 4, 1), (-4,))]
    raw = b"".join(struct.pack("<4f4f3f1f", *p, *c, *t1, *t0) for p, c, t1, t0 in rows)
    state = snapshot(16, 16, {D3DRS_SHADEMODE: D3DSHADE_FLAT})
    state.tss[1, 1] = 4                      # stage 1 COLOROP MODULATE: the cascade has two stages
    pk = packet(raw, decl, 48, TRIANGLELIST, 1, surface(A8R8G8B8, 16, 16), state)
    assert [(v.semantic, v.index, v.components) for v in pk.varyings] == [
        ("POSITION", 0, 4), ("COLOR", 0, 4), ("COLOR", 1, 4), ("TEXCOORD", 0, 1), ("TEXCOORD", 1, 3)]
    rec = RefDevice().quads(pk)[5]           # quads (0..6, 0), (0, 2), then (2, 2): all covered
    assert (rec.qx, rec.qy, rec.mask) == (2, 2, (T, T, T, T))
    # Pixel (3, 2): l1 = 3/8, l2 = 2/8: t0 = 2·3/8 − 4·2/8 = −0.25, t1 = (3, 1, 1).
    np.testing.assert_array_equal(rec.values[1], np.float32(
        [3, 2, 0.5, 1, 0.5, 0.25, 0.75, 1, 0, 0, 0, 1, -0.25, 3, 1, 1]))
