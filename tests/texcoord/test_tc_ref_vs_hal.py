"""REF's scalar texture coordinates equal HAL's vectorised ones bit for bit (contract §14):
random TEXCOORDINDEX sets and generation modes on three stages, texture matrices and
TEXTURETRANSFORMFLAGS, NORMALIZENORMALS / LOCALVIEWER, WRAPn bits, world and view
matrices, vertex blending, and triangle lists, strips, fans and lines. Every row the pixel
stage sees is compared, and every example must draw something."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A32B32G32R32F,
                              D3DFVF_NORMAL, D3DFVF_TEX2, D3DFVF_TEXCOORDSIZE3, D3DFVF_XYZ,
                              D3DFVF_XYZRHW, D3DPT_LINELIST, D3DPT_TRIANGLEFAN,
                              D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                              D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS, D3DRS_WRAP0, D3DRS_WRAP1,
                              D3DRS_WRAP2, D3DTOP_MODULATE, D3DTS_PROJECTION, D3DTS_TEXTURE0,
                              D3DTS_VIEW, D3DTS_WORLD, D3DTSS_COLOROP, D3DTSS_TEXCOORDINDEX,
                              D3DTSS_TEXTURETRANSFORMFLAGS)
from pyd3d9.varyings import TEXCOORD
from tc_helpers import capture

small = st.floats(-2.0, 2.0, width=32)
coord = st.floats(-3.0, 3.0, width=32)
matrix = st.lists(small, min_size=16, max_size=16).map(lambda v: np.array(v, np.float32).reshape(4, 4))
tci = st.sampled_from([0, 1, 2, 3, 0x10000, 0x20000, 0x30000, 0x40000, 0x20001, 0x50000])
flags = st.sampled_from([0, 1, 2, 3, 4, 5, 0x102, 0x103, 0x104, 0x101])
#: Six vertices spread over the 8×8 target: every list, strip and fan of them covers pixels.
XY = [(-0.9, 0.9), (0.9, 0.8), (-0.8, -0.9), (0.85, -0.85), (0.0, 0.95), (-0.95, 0.0)]
PRIMITIVES = (D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP, D3DPT_TRIANGLEFAN, D3DPT_LINELIST)


def _rotation_view(angle, shift):
    c, s = np.cos(angle), np.sin(angle)
    view = np.array([[c, 0, -s, 0], [0, 1, 0, 0], [s, 0, c, 0], [0, 0, 0, 1]])
    view[3, :3] = shift
    return view


@st.composite
def scenes(draw):
    pretransformed = draw(st.booleans()) and draw(st.booleans())          # one in four
    scale = draw(st.tuples(*[st.floats(0.5, 2.0)] * 3))
    world = np.diag(scale + (1.0,))
    world[3, :3] = draw(st.tuples(small, small, small))
    view = _rotation_view(draw(st.floats(-1.0, 1.0)), draw(st.tuples(small, small, st.floats(0.0, 3.0))))
    proj = np.linalg.inv(world @ view)       # clip ≈ model position: the triangles stay on screen
    stages = [(draw(tci), draw(flags), draw(matrix)) for _ in range(3)]
    wraps = draw(st.tuples(*[st.integers(0, 15)] * 3))
    rs = {D3DRS_NORMALIZENORMALS: draw(st.integers(0, 1)), D3DRS_LOCALVIEWER: draw(st.integers(0, 1))}
    primitive = draw(st.sampled_from(PRIMITIVES))
    verts = []
    for x, y in XY:
        z = draw(st.floats(0.125, 0.875, width=32))
        position = ((x + 1) * 4, (1 - y) * 4, z, 1.0) if pretransformed else (x, y, z)
        normal = () if pretransformed else draw(st.tuples(small, small, small))
        sets = draw(st.tuples(coord, coord, coord, coord, coord))
        verts.append(position + normal + sets)
    return pretransformed, world, view, proj, stages, wraps, rs, primitive, verts


def last_coordinate(layout, values):
    """The colour (c0, c1, c2, 0.5) of the last stage varying's first three floats (0 where
    it has fewer, or there is none); alpha 0.5 marks the pixels written."""
    out = np.zeros((len(values), 4), np.float32)
    out[:, 3] = 0.5
    if layout.varyings[-1].semantic == TEXCOORD:
        at = layout.offsets[-1]
        width = min(3, layout.width - at)
        out[:, :width] = values[:, at:at + width]
    return out


def _draw(devtype, scene, **kw):
    pretransformed, world, view, proj, stages, wraps, rs, primitive, verts = scene
    fvf = (D3DFVF_XYZRHW if pretransformed else D3DFVF_XYZ | D3DFVF_NORMAL) | D3DFVF_TEX2 \
        | D3DFVF_TEXCOORDSIZE3(1)

    def setup(dev):
        dev.SetTransform(D3DTS_WORLD, world)
        dev.SetTransform(D3DTS_VIEW, view)
        dev.SetTransform(D3DTS_PROJECTION, proj)
        for s, (index, ttff, m) in enumerate(stages):
            dev.SetTextureStageState(s, D3DTSS_COLOROP, D3DTOP_MODULATE)
            dev.SetTextureStageState(s, D3DTSS_TEXCOORDINDEX, index)
            dev.SetTextureStageState(s, D3DTSS_TEXTURETRANSFORMFLAGS, ttff)
            dev.SetTransform(D3DTS_TEXTURE0 + s, m)
        for state, bits in zip((D3DRS_WRAP0, D3DRS_WRAP1, D3DRS_WRAP2), wraps):
            dev.SetRenderState(state, bits)
        for state, value in rs.items():
            dev.SetRenderState(state, value)
    return capture(devtype, fvf, verts, setup, primitive=primitive, **kw)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_texcoords_ref_equals_hal(scene):
    """Triangles: every row the pixel stage sees (helper pixels included) is the same.
    Lines: HAL's line rows carry no helper pixels yet, so the comparison is of the covered
    pixels, whose colour is the last stage's coordinate in a float32 target."""
    kw = {"fmt": D3DFMT_A32B32G32R32F, "colour": last_coordinate}
    ref, hal = _draw(D3DDEVTYPE_REF, scene, **kw), _draw(D3DDEVTYPE_HAL, scene, **kw)
    assert ref.layouts == hal.layouts
    if scene[7] != D3DPT_LINELIST:
        assert ref.row_bytes == hal.row_bytes
    assert np.array_equal(ref.raw, hal.raw)
    alpha = ref.raw.view(np.float32).reshape(8, 8, 4)[:, :, 3]
    assert (alpha == 0.5).sum() >= 3 and len(ref.row_bytes) >= 3       # the draw wrote pixels


def test_the_scenes_carry_texture_coordinates():
    """A scene of the kind above has its three stage varyings (the comparison is of them)."""
    scene = (False, np.eye(4), np.eye(4), np.eye(4),
             [(1, 0x104, np.eye(4, dtype=np.float32)), (0x30000, 3, np.eye(4, dtype=np.float32)),
              (0x40000, 0, np.eye(4, dtype=np.float32))],
             (1, 2, 3), {}, D3DPT_TRIANGLESTRIP,
             [(x, y, 0.5, 0.0, 0.0, -1.0, 0.25, 0.5, 0.125, 0.75, 1.0) for x, y in XY])
    seen = _draw(D3DDEVTYPE_REF, scene)
    assert [(v.index, v.components) for v in seen.layout if v.semantic == TEXCOORD] == \
        [(0, 4), (1, 3), (2, 2)]
