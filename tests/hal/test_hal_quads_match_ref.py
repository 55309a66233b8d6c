"""HAL's quad rasterizer against REF's (contract §10): both devices report the same
`QuadRecord`s for the same packet, and a `pixel_stage_override` sees the same rows, with
the same coarse derivatives, on both — for solid triangles, lines, strips, points,
wireframe and point-filled triangles, clipped or not. The packets are built once and
handed to both backends; REF is the independent scalar transcription of the same contract."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from packets_hal import TL, TL_SPEC, XYZ, argb, packet, state, surface
from pyd3d9.backend import VertexElement
from pyd3d9.constants import (D3DFILL_POINT, D3DFILL_WIREFRAME, D3DPT_LINELIST, D3DPT_LINESTRIP,
                              D3DPT_POINTLIST, D3DPT_TRIANGLEFAN, D3DPT_TRIANGLELIST,
                              D3DPT_TRIANGLESTRIP, D3DRS_CLIPPING, D3DRS_CLIPPLANEENABLE,
                              D3DRS_DEPTHBIAS,
                              D3DRS_FILLMODE, D3DRS_LASTPIXEL, D3DRS_POINTSIZE,
                              D3DRS_SCISSORTESTENABLE, D3DRS_SHADEMODE, D3DRS_SLOPESCALEDEPTHBIAS,
                              D3DRS_ZENABLE, D3DSHADE_FLAT)
from pyd3d9.hal.device import HalDevice
from pyd3d9.ref.device import RefDevice

W = H = 10
coords = st.floats(-3.0, 13.0, allow_nan=False, width=32)
vertex = st.tuples(coords, coords, st.floats(0.0, 1.0, width=32), st.floats(0.25, 4.0, width=32),
                   st.integers(0, 0xFFFFFFFF), st.integers(0, 0xFFFFFFFF))


def _packet(verts, rs=None):
    rows = [(x, y, z, rhw, c, s) for x, y, z, rhw, c, s in verts]
    return packet(4, len(verts) // 3, state(W, H, {7: 0, **(rs or {})}), surface(21, W, H),
                  verts=rows, layout="ffffcc", elements=TL_SPEC)


def _records(backend, pk):
    return [(r.primitive, r.piece, r.qx, r.qy, r.mask, r.values.tobytes())
            for r in backend.quads(pk)]


@settings(max_examples=40, deadline=None)
@given(verts=st.lists(vertex, min_size=3, max_size=12).map(lambda v: v[:len(v) // 3 * 3]),
       flat=st.booleans())
def test_quad_records_match(verts, flat):
    pk = _packet(verts, {9: 1} if flat else None)
    ref, hal = _records(RefDevice(), pk), _records(HalDevice(), pk)
    assert hal == ref


def test_quad_records_are_not_empty():
    """A triangle that covers pixels reports quads on both (the comparison above is not
    between two empty lists)."""
    verts = [(0.5, 0.5, 0.5, 1.0, argb(255, 255, 0, 0), 0), (7.5, 0.5, 0.25, 2.0, argb(255, 0, 255, 0), 0),
             (0.5, 6.5, 1.0, 0.5, argb(255, 0, 0, 255), 0)]
    pk = _packet(verts)
    ref = _records(RefDevice(), pk)
    assert len(ref) > 4 and any(not all(r[4]) for r in ref)      # quads with helper pixels
    assert _records(HalDevice(), pk) == ref


def _seen_by_override(backend, pk):
    """Every row (values, ddx, ddy) the override is called with, in call order: quads in
    record order on both devices (REF one quad per call, HAL whole batches)."""
    rows = []

    def stage(layout, values, ddx, ddy):
        rows.extend(np.concatenate([values, ddx, ddy], axis=1).tolist())
        return [np.tile(np.float32([0.5, 0.25, 1.0, 1.0]), (len(values), 1))]
    backend.pixel_stage_override = stage
    backend.draw(pk)
    return list(map(tuple, rows))


def test_override_sees_the_same_rows_and_derivatives():
    verts = [(0.5, 0.5, 0.5, 1.0, argb(255, 255, 0, 0), 0), (8.5, 1.5, 0.25, 2.0, argb(128, 0, 255, 0), 0),
             (1.5, 7.5, 1.0, 0.5, argb(0, 0, 0, 255), 0),
             (9.0, 9.0, 0.5, 1.0, argb(255, 255, 255, 0), 0), (3.0, 9.5, 0.5, 1.0, argb(255, 0, 0, 0), 0),
             (9.5, 2.0, 0.5, 4.0, argb(255, 9, 9, 9), 0)]
    ref = _seen_by_override(RefDevice(), _packet(verts))
    hal = _seen_by_override(HalDevice(), _packet(verts))
    assert len(ref) > 16 and len(ref) % 4 == 0
    assert hal == ref


# ---- lines, points, wireframe and point fill -----------------------------------------

#: POSITIONT, D3DCOLOR diffuse and specular, PSIZE (float1), TEXCOORD0 (float2).
TL_ALL = TL_SPEC + (VertexElement(0, 24, 0, 0, 4, 0), VertexElement(0, 28, 1, 0, 5, 0))
#: (primitive type, fill mode, vertices of n primitives)
PRIMITIVES = [(D3DPT_LINELIST, None, lambda n: 2 * n), (D3DPT_LINESTRIP, None, lambda n: n + 1),
              (D3DPT_POINTLIST, None, lambda n: n),
              (D3DPT_TRIANGLELIST, D3DFILL_WIREFRAME, lambda n: 3 * n),
              (D3DPT_TRIANGLESTRIP, D3DFILL_WIREFRAME, lambda n: n + 2),
              (D3DPT_TRIANGLEFAN, D3DFILL_POINT, lambda n: n + 2),
              (D3DPT_TRIANGLELIST, D3DFILL_POINT, lambda n: 3 * n)]
sizes = st.floats(0.0, 5.0, width=32)
tl_vertex = st.tuples(coords, coords, st.floats(-0.5, 1.5, width=32), st.floats(0.25, 4.0, width=32),
                      st.integers(0, 0xFFFFFFFF), st.integers(0, 0xFFFFFFFF), sizes,
                      st.floats(-4.0, 4.0, width=32), st.floats(-4.0, 4.0, width=32))


def _prim_packet(kind, n, verts, rs=None, scissor=None):
    prim, fill, _count = PRIMITIVES[kind]
    states = {D3DRS_ZENABLE: 0, D3DRS_POINTSIZE: 2.5, **({D3DRS_FILLMODE: fill} if fill else {}),
              **(rs or {})}
    return packet(prim, n, state(W, H, states, scissor=scissor), surface(21, W, H), verts=verts,
                  layout="ffffccfff", elements=TL_ALL)


def _draw_states(flat, lastpixel, scissor, clipping):
    rs = {D3DRS_LASTPIXEL: int(lastpixel), D3DRS_CLIPPING: int(clipping)}
    if flat:
        rs[D3DRS_SHADEMODE] = D3DSHADE_FLAT
    if scissor:
        rs[D3DRS_SCISSORTESTENABLE] = 1
    return rs


@settings(max_examples=60, deadline=None)
@given(kind=st.integers(0, len(PRIMITIVES) - 1), n=st.integers(1, 4), data=st.data(),
       flat=st.booleans(), lastpixel=st.booleans(), scissor=st.booleans(), clipping=st.booleans())
def test_line_and_point_quad_records_match(kind, n, data, flat, lastpixel, scissor, clipping):
    """Random lines, strips, points, wireframe and point fill (pretransformed; with CLIPPING
    z outside [0, 1] is clipped, contract §3): the same records on both devices."""
    verts = data.draw(st.lists(tl_vertex, min_size=PRIMITIVES[kind][2](n),
                               max_size=PRIMITIVES[kind][2](n)))
    pk = _prim_packet(kind, n, verts, _draw_states(flat, lastpixel, scissor, clipping),
                      scissor=(1, 2, 8, 9))
    assert _records(HalDevice(), pk) == _records(RefDevice(), pk)


def _fixed_vertices(count):
    """Vertices spread over the target (some beyond it, some with z outside [0, 1])."""
    rng = np.random.default_rng(count)
    return [(float(rng.uniform(-2, 12)), float(rng.uniform(-2, 12)), float(rng.uniform(-0.15, 1.15)),
             float(rng.uniform(0.5, 2.0)), argb(*(int(v) for v in rng.integers(0, 256, 4))),
             argb(*(int(v) for v in rng.integers(0, 256, 4))), float(rng.uniform(1.0, 4.0)),
             float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))) for _ in range(count)]


def _fixed_count(kind):
    return 16 if PRIMITIVES[kind][0] == D3DPT_POINTLIST else 6


@pytest.mark.parametrize("kind", range(len(PRIMITIVES)))
@pytest.mark.parametrize("flat", [False, True])
def test_line_and_point_records_are_not_empty_and_have_helpers(kind, flat):
    """The comparison above is not between empty lists: every primitive class reports
    quads with helper pixels, the same on both devices (clipped, scissored, flat or not)."""
    n = _fixed_count(kind)
    pk = _prim_packet(kind, n, _fixed_vertices(PRIMITIVES[kind][2](n)),
                      _draw_states(flat, True, True, True), scissor=(1, 1, 9, 9))
    ref = _records(RefDevice(), pk)
    assert len(ref) >= 8 and any(not all(r[4]) for r in ref) and all(any(r[4]) for r in ref)
    assert _records(HalDevice(), pk) == ref


def test_wireframe_records_carry_no_depth_bias():
    """Depth bias moves the depth the output merger tests, never the values of a record
    (QuadRecord z is before bias): with and without bias the records are equal."""
    verts = _fixed_vertices(6)
    plain = _records(HalDevice(), _prim_packet(3, 2, verts))
    biased = _prim_packet(3, 2, verts, {D3DRS_DEPTHBIAS: 0.25, D3DRS_SLOPESCALEDEPTHBIAS: 2.0})
    assert plain and _records(HalDevice(), biased) == plain == _records(RefDevice(), biased)


def test_clipped_transformed_lines_match():
    """Transformed lines (identity matrices: clip = (x, y, z, 1)) crossing the near and far
    planes and a user plane are clipped (contract §3) and rasterized in quads alike."""
    rng = np.random.default_rng(7)
    verts = [(float(rng.uniform(-1.2, 1.2)), float(rng.uniform(-1.2, 1.2)), float(rng.uniform(-0.6, 1.6)),
              argb(*(int(v) for v in rng.integers(0, 256, 4)))) for _ in range(24)]
    for prim, count in ((D3DPT_LINELIST, 12), (D3DPT_LINESTRIP, 23)):
        pk = packet(prim, count, state(W, H, {D3DRS_ZENABLE: 0, D3DRS_CLIPPLANEENABLE: 1, D3DRS_SHADEMODE: D3DSHADE_FLAT},
                                       clip_planes=[(1.0, 0.5, 0.0, 0.3)]),
                    surface(21, W, H), verts=verts, layout="fffc", elements=XYZ)
        ref = _records(RefDevice(), pk)
        assert len(ref) > 20 and len({r[0] for r in ref}) > 5
        assert _records(HalDevice(), pk) == ref


@pytest.mark.parametrize("kind", range(len(PRIMITIVES)))
def test_override_sees_the_same_line_and_point_rows(kind):
    """A pixel-stage override gets four rows per quad with their coarse derivatives on both
    devices for every primitive class (scissored, so helper pixels lie outside the rect)."""
    n = _fixed_count(kind)
    verts = _fixed_vertices(PRIMITIVES[kind][2](n))
    rs = _draw_states(True, False, True, True)
    ref = _seen_by_override(RefDevice(), _prim_packet(kind, n, verts, rs, scissor=(1, 1, 9, 9)))
    hal = _seen_by_override(HalDevice(), _prim_packet(kind, n, verts, rs, scissor=(1, 1, 9, 9)))
    assert len(ref) >= 32 and len(ref) % 4 == 0
    assert hal == ref


def test_override_rows_of_scissored_triangles():
    """Helper pixels of solid triangles outside the scissor rect keep their own pixel
    position (and so the derivatives of x and y are 1 and 0)."""
    verts = [(0.5, 0.5, 0.5, 1.0, argb(255, 255, 0, 0), 0), (8.5, 1.5, 0.25, 2.0, argb(128, 0, 255, 0), 0),
             (1.5, 7.5, 1.0, 0.5, argb(0, 0, 0, 255), 0)]

    def pk():
        return packet(4, 1, state(W, H, {7: 0, D3DRS_SCISSORTESTENABLE: 1}, scissor=(1, 1, 9, 9)),
                      surface(21, W, H), verts=verts, layout="ffffcc", elements=TL_SPEC)
    ref, hal = _seen_by_override(RefDevice(), pk()), _seen_by_override(HalDevice(), pk())
    assert len(ref) > 16 and hal == ref
    assert any(row[0] == 0 or row[1] == 0 for row in hal)          # helpers outside the rect
    w = pk().varyings.width                                         # rows: values, ddx, ddy
    assert all(row[w:w + 2] == (1.0, 0.0) and row[2 * w:2 * w + 2] == (0.0, 1.0) for row in hal)
