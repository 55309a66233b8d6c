"""Deferred, coalesced HAL draws (contract "Deferred draws (HAL)") draw what the draws one by
one draw, and what REF draws: every scene runs on REF, on HAL with `coalesce_draws` and on HAL
without, compared byte for byte, and the test says how many draws HAL held in one queue."""

import math

import numpy as np
from deferred_helpers import (CLEAR, assert_coalesced_match, declaration, index_buffer, perspective,
                              raw_buffer, render, translate, vertex_buffer)
from hypothesis import given, settings
from hypothesis import strategies as hs

from pyd3d9.constants import (D3DBLEND_INVSRCALPHA, D3DBLEND_SRCALPHA, D3DCMP_EQUAL, D3DCULL_CCW,
                              D3DCULL_NONE, D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_FLOAT3,
                              D3DDECLUSAGE_COLOR, D3DDECLUSAGE_POSITION, D3DDEVTYPE_HAL,
                              D3DFILL_WIREFRAME, D3DFOG_LINEAR, D3DFVF_DIFFUSE, D3DFVF_NORMAL,
                              D3DFVF_PSIZE, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DLIGHT_DIRECTIONAL,
                              D3DPT_POINTLIST, D3DPT_TRIANGLEFAN, D3DPT_TRIANGLELIST,
                              D3DPT_TRIANGLESTRIP, D3DRS_ALPHABLENDENABLE, D3DRS_CULLMODE,
                              D3DRS_DESTBLEND, D3DRS_FILLMODE, D3DRS_FOGCOLOR, D3DRS_FOGENABLE,
                              D3DRS_FOGEND, D3DRS_FOGSTART, D3DRS_FOGVERTEXMODE, D3DRS_LIGHTING,
                              D3DRS_POINTSCALE_A, D3DRS_POINTSCALE_B, D3DRS_POINTSCALEENABLE,
                              D3DRS_POINTSIZE, D3DRS_SHADEMODE, D3DRS_SRCBLEND, D3DRS_STENCILENABLE,
                              D3DRS_STENCILFUNC, D3DRS_STENCILPASS, D3DRS_STENCILREF, D3DRS_ZENABLE,
                              D3DRS_ZFUNC, D3DCMP_LESS, D3DSHADE_FLAT, D3DSTENCILOP_INCRSAT,
                              D3DTS_PROJECTION, D3DTS_VIEW, D3DTS_WORLD, D3DZB_TRUE,
                              D3DSTREAMSOURCE_INDEXEDDATA, D3DSTREAMSOURCE_INSTANCEDATA, D3DDECL_END)
from pyd3d9.hal.vertex import row_times_matrix
from pyd3d9.structs import D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR, D3DVERTEXELEMENT9
from pyd3d9.testing import vertices

XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
QUAD = [(-0.5, -0.5, 0.0, 0xFFFF0000), (-0.5, 0.5, 0.0, 0xFF00FF00), (0.5, 0.5, 0.0, 0xFF0000FF),
        (0.5, -0.5, 0.0, 0xFFFFFF00)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]


def _f(x: float) -> int:
    return int(np.array([x], np.float32).view(np.uint32)[0])


def _camera(dev):
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetTransform(D3DTS_VIEW, np.eye(4, dtype=np.float32))
    dev.SetTransform(D3DTS_PROJECTION, perspective())


def _quad_on_stream0(dev):
    """The camera, and the quad's vertex buffer on stream 0 (XYZ | DIFFUSE); returns its stride."""
    _camera(dev)
    vb, stride = vertex_buffer(dev, XYZ_DIFFUSE, QUAD)
    dev.SetFVF(XYZ_DIFFUSE)
    dev.SetStreamSource(0, vb, 0, stride)
    return stride


def test_indexed_draws_with_own_world_matrices_are_one_pass():
    """Depth-tested quads, each with its own world matrix, overlapping in depth."""
    def scene(dev):
        _quad_on_stream0(dev)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
        dev.SetIndices(index_buffer(dev, QUAD_INDICES))
        for i in range(6):
            dev.SetTransform(D3DTS_WORLD, translate(0.25 * (i - 2.5), 0.15 * (i % 3) - 0.1,
                                                    1.0 + 0.3 * ((i * 7) % 4), 0.8, 0.3 * i))
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
    assert_coalesced_match(scene, 6)


def test_blended_draws_of_different_buffers_and_primitive_types_keep_their_order():
    """Alpha-blended overlapping draws (order matters) from four vertex buffers as list,
    strip and fan: vertex data differs per draw, the world too."""
    def scene(dev):
        _camera(dev)
        dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
        dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
        dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)
        dev.SetFVF(XYZ_DIFFUSE)
        colours = (0x80FF0000, 0x6000FF00, 0xA00000FF, 0x50FFFFFF)
        kinds = ((D3DPT_TRIANGLELIST, [0, 1, 2, 0, 2, 3], 2), (D3DPT_TRIANGLESTRIP, [1, 2, 0, 3], 2),
                 (D3DPT_TRIANGLEFAN, [0, 1, 2, 3], 2), (D3DPT_TRIANGLELIST, [0, 1, 2], 1))
        for i, (colour, (ptype, order, count)) in enumerate(zip(colours, kinds)):
            rows = [(QUAD[k][0], QUAD[k][1], 0.0, colour ^ (k * 0x101010)) for k in order]
            vb, stride = vertex_buffer(dev, XYZ_DIFFUSE, rows)
            dev.SetStreamSource(0, vb, 0, stride)
            dev.SetTransform(D3DTS_WORLD, translate(0.2 * i - 0.3, 0.1 * i - 0.15, 1.5, 1.2, 0.2 * i))
            dev.DrawPrimitive(ptype, 0, count)
    assert_coalesced_match(scene, 4)


def test_index_ranges_and_base_vertex_differ_per_draw():
    """Three quads in one buffer, drawn through different index ranges and BaseVertexIndex."""
    def scene(dev):
        _camera(dev)
        rows = []
        for q in range(3):
            rows += [(x, y, 0.0, c ^ (0x3F << (8 * q))) for x, y, _, c in QUAD]
        vb, stride = vertex_buffer(dev, XYZ_DIFFUSE, rows)
        dev.SetFVF(XYZ_DIFFUSE)
        dev.SetStreamSource(0, vb, 0, stride)
        dev.SetIndices(index_buffer(dev, QUAD_INDICES + [4, 5, 6, 4, 6, 7]))
        calls = ((0, 0, 4, 0, 2), (4, 0, 4, 0, 2), (0, 4, 4, 6, 2), (8, 0, 4, 0, 1), (4, 4, 4, 6, 1))
        for i, (base, lo, n, start, count) in enumerate(calls):
            dev.SetTransform(D3DTS_WORLD, translate(0.3 * i - 0.6, 0.25 * (i % 2) - 0.1, 1.2, 0.7))
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, base, lo, n, start, count)
    assert_coalesced_match(scene, 5)


def test_clipped_flat_shaded_draws():
    """Quads crossing the near plane and the sides (clipped into fan pieces), flat shaded:
    primitive numbers and provoking vertices are offset per draw in the pass."""
    def scene(dev):
        _camera(dev)
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        vb, stride = vertex_buffer(dev, XYZ_DIFFUSE, [(x, y, z, c) for (x, y, _, c), z in
                                                      zip(QUAD, (-0.6, 0.2, 0.6, 1.8))])
        dev.SetFVF(XYZ_DIFFUSE)
        dev.SetStreamSource(0, vb, 0, stride)
        dev.SetIndices(index_buffer(dev, QUAD_INDICES))
        for i in range(4):
            dev.SetTransform(D3DTS_WORLD, translate(0.45 * i - 0.7, 0.2 - 0.15 * i, 0.9, 1.6, 0.5 * i))
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
    assert_coalesced_match(scene, 4)


def test_vertex_fog_and_wireframe_batch_with_own_worlds():
    """Linear vertex fog reads only the eye-space position: it batches; so does wireframe."""
    def scene(dev):
        _quad_on_stream0(dev)
        dev.SetRenderState(D3DRS_FOGENABLE, 1)
        dev.SetRenderState(D3DRS_FOGVERTEXMODE, D3DFOG_LINEAR)
        dev.SetRenderState(D3DRS_FOGSTART, _f(0.8))
        dev.SetRenderState(D3DRS_FOGEND, _f(2.6))
        dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF80C0FF)
        for i in range(5):
            dev.SetTransform(D3DTS_WORLD, translate(0.3 * i - 0.6, 0.2 * (i % 2) - 0.1, 0.9 + 0.4 * i, 0.9))
            dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
        dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
        for i in range(3):
            dev.SetTransform(D3DTS_WORLD, translate(0.4 * i - 0.4, -0.5, 1.0 + 0.5 * i, 0.5, 0.4))
            dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
    assert_coalesced_match(scene, 5)


def test_scaled_points_batch_with_own_worlds():
    """Point scaling reads the eye-space distance of each vertex: per-vertex worlds keep it."""
    def scene(dev):
        _camera(dev)
        dev.SetRenderState(D3DRS_POINTSIZE, _f(3.0))
        dev.SetRenderState(D3DRS_POINTSCALEENABLE, 1)
        dev.SetRenderState(D3DRS_POINTSCALE_A, _f(0.0))
        dev.SetRenderState(D3DRS_POINTSCALE_B, _f(0.02))
        fvf = XYZ_DIFFUSE | D3DFVF_PSIZE
        rows = [(x, y, 0.0, 0.05 + 0.02 * k, c) for k, (x, y, _, c) in enumerate(QUAD)]
        vb, stride = vertex_buffer(dev, fvf, rows)
        dev.SetFVF(fvf)
        dev.SetStreamSource(0, vb, 0, stride)
        for i in range(4):
            dev.SetTransform(D3DTS_WORLD, translate(0.3 * i - 0.45, 0.1 * i, 0.7 + 0.5 * i, 0.9))
            dev.DrawPrimitive(D3DPT_POINTLIST, 0, 4)
    assert_coalesced_match(scene, 4)


def test_stencil_counts_overlaps_in_draw_order():
    """INCRSAT stencil from overlapping draws, then a draw where stencil == 2: the count
    each pixel got from the queued pass decides the last draw (a state change ends the
    queue)."""
    def scene(dev):
        stride = _quad_on_stream0(dev)
        dev.SetRenderState(D3DRS_STENCILENABLE, 1)
        dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCRSAT)
        for i in range(4):
            dev.SetTransform(D3DTS_WORLD, translate(0.25 * i - 0.35, 0.1 * i - 0.15, 1.0, 1.1))
            dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
        dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_EQUAL)
        dev.SetRenderState(D3DRS_STENCILREF, 2)
        dev.SetTransform(D3DTS_WORLD, translate(0.0, 0.0, 1.0, 4.0))
        big = vertex_buffer(dev, XYZ_DIFFUSE, [(x, y, z, 0xFFFFFFFF) for x, y, z, _ in QUAD])[0]
        dev.SetStreamSource(0, big, 0, stride)
        dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
    words = assert_coalesced_match(scene, 4)
    assert (words == 0xFFFFFFFF).any()


def _lit(dev, world_per_draw: bool):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetTransform(D3DTS_VIEW, np.eye(4, dtype=np.float32))
    dev.SetTransform(D3DTS_PROJECTION, perspective())
    light = D3DLIGHT9(Type=D3DLIGHT_DIRECTIONAL, Diffuse=D3DCOLORVALUE(1.0, 0.9, 0.8, 1.0),
                      Direction=D3DVECTOR(0.3, -0.4, 1.0))
    dev.SetLight(0, light)
    dev.LightEnable(0, True)
    dev.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.9, 0.7, 0.5, 1.0),
                                 Ambient=D3DCOLORVALUE(0.1, 0.1, 0.1, 1.0)))
    fvf = D3DFVF_XYZ | D3DFVF_NORMAL
    dev.SetFVF(fvf)
    for i in range(3):
        rows = [(x, y, 0.0, 0.3 * x, 0.2 * y + 0.1 * i, -1.0) for x, y, _, _ in QUAD]
        vb, stride = vertex_buffer(dev, fvf, rows)
        dev.SetStreamSource(0, vb, 0, stride)
        turn = 0.6 * i if world_per_draw else 0.0
        dev.SetTransform(D3DTS_WORLD, translate(0.35 * i - 0.35 if world_per_draw else 0.0,
                                                0.0, 1.2, 0.9, turn))
        dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)


def test_lit_draws_with_own_worlds_are_not_coalesced():
    """Lighting transforms normals by the world matrix: such draws run one by one."""
    assert_coalesced_match(lambda dev: _lit(dev, True), 1)


def test_lit_draws_sharing_the_world_are_coalesced():
    """Lit draws of different buffers under one world matrix share a pass."""
    assert_coalesced_match(lambda dev: _lit(dev, False), 3)


def test_pretransformed_up_draws_keep_their_copies():
    """DrawPrimitiveUP copies the vertices at the call: changing the array afterwards does
    not change the queued draw."""
    fvf = D3DFVF_XYZRHW | D3DFVF_DIFFUSE

    def scene(dev):
        dev.SetFVF(fvf)
        verts = vertices(fvf, [(2.0, 2.0, 0.5, 1.0, 0xFFFF0000), (20.0, 3.0, 0.5, 1.0, 0xFF00FF00),
                               (4.0, 24.0, 0.5, 1.0, 0xFF0000FF)])
        for i in range(3):
            dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, verts, verts.dtype.itemsize)
            verts["position"][:, 0] += 5.0
            verts["diffuse"] ^= 0x00404040
    assert_coalesced_match(scene, 3)


def _position_and_colour_streams(dev, colours):
    """The camera, a declaration of positions (stream 0, bound to the quad) and colours
    (stream 1); returns the colour buffer holding `colours`, not bound yet."""
    _camera(dev)
    dev.SetVertexDeclaration(declaration(dev, [
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(1, 0, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0),
        D3DDECL_END()]))
    vb = raw_buffer(dev, np.array([(x, y, 0.0) for x, y, _, _ in QUAD], np.float32))
    dev.SetStreamSource(0, vb, 0, 12)
    return raw_buffer(dev, np.array(colours, np.uint32))


def test_instanced_draws_are_coalesced():
    """Instancing (INDEXEDDATA geometry, INSTANCEDATA colours and offsets) in queued draws."""
    def scene(dev):
        cb = _position_and_colour_streams(dev, [0xFFFF8000, 0xFF00FF80, 0xFF8000FF])
        dev.SetStreamSource(1, cb, 0, 4)
        dev.SetIndices(index_buffer(dev, QUAD_INDICES))
        for i, n in enumerate((3, 2, 1)):
            dev.SetStreamSourceFreq(0, D3DSTREAMSOURCE_INDEXEDDATA | n)
            dev.SetStreamSourceFreq(1, D3DSTREAMSOURCE_INSTANCEDATA | 1)
            dev.SetTransform(D3DTS_WORLD, translate(0.5 * i - 0.5, 0.2 * i - 0.2, 1.0 + 0.4 * i, 0.6))
            dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
        dev.SetStreamSourceFreq(0, 1)
        dev.SetStreamSourceFreq(1, 1)
    assert_coalesced_match(scene, 3)


def test_a_stream_unbound_in_one_draw_splits_the_pass():
    """Stream 1 (colours) unbound in the middle draw reads zeros there; the queue keeps all
    three draws and runs them as passes of equal attribute kinds, in order."""
    def scene(dev):
        cb = _position_and_colour_streams(dev, [0xFFFF8000, 0xFF00FF80, 0xFF8000FF, 0xFFFFFFFF])
        for i in range(3):
            dev.SetStreamSource(1, None if i == 1 else cb, 0, 4)
            dev.SetTransform(D3DTS_WORLD, translate(0.5 * i - 0.5, 0.0, 1.0, 0.45))
            dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
    words = assert_coalesced_match(scene, 3)
    assert (words == 0x00000000).any()          # the middle quad: colour (0, 0, 0, 0)


def test_a_cull_mode_change_ends_the_queue():
    """A state the key reads (CULLMODE) changes between draws: the queue runs first."""
    def scene(dev):
        _quad_on_stream0(dev)
        for i in range(4):
            dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CCW if i % 2 else D3DCULL_NONE)
            dev.SetTransform(D3DTS_WORLD, translate(0.4 * i - 0.6, 0.0, 1.0, 0.6, math.pi * (i // 2)))
            dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
    assert_coalesced_match(scene, 1)


def test_coalescing_off_draws_each_call_at_once():
    """With `coalesce_draws` False nothing is queued (the helper asserts 0), same picture."""
    def scene(dev):
        _quad_on_stream0(dev)
        dev.SetTransform(D3DTS_WORLD, translate(0.0, 0.0, 1.0))
        dev.DrawPrimitive(D3DPT_TRIANGLEFAN, 0, 2)
    raw, longest = render(D3DDEVTYPE_HAL, scene, coalesce=False)
    assert longest == 0 and (raw.view("<u4") != CLEAR).any()


@settings(max_examples=60)
@given(hs.lists(hs.floats(-4, 4, width=32), min_size=16, max_size=16),
       hs.lists(hs.floats(-4, 4, width=32), min_size=16, max_size=16),
       hs.lists(hs.floats(-3, 3, width=32), min_size=12, max_size=12))
def test_per_row_matrices_give_the_bits_of_one_matrix_at_a_time(m1, m2, p):
    """`row_times_matrix` with a matrix per row is, bit for bit, each row times its matrix."""
    a = np.array(m1, np.float32).reshape(4, 4)
    b = np.array(m2, np.float32).reshape(4, 4)
    rows = np.concatenate([np.array(p, np.float32).reshape(3, 4)] * 2)
    per_row = np.repeat(np.stack([a, b]), 3, axis=0)
    got = row_times_matrix(rows, per_row)
    want = np.concatenate([row_times_matrix(rows[:3], a), row_times_matrix(rows[3:], b)])
    assert got.tobytes() == want.tobytes()
    # and the left-to-right float32 sum of the contract, written out for one element
    s = np.float32(rows[4, 0] * b[0, 2]) + np.float32(rows[4, 1] * b[1, 2])
    s = np.float32(s + np.float32(rows[4, 2] * b[2, 2]))
    s = np.float32(s + np.float32(rows[4, 3] * b[3, 2]))
    assert got[4, 2].tobytes() == s.tobytes()
