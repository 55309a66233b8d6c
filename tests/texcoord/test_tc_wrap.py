"""D3DRS_WRAPn (contract §14) on both devices: per primitive, each wrapped component of
vertices 1 and 2 moves by whole units to within ½ of vertex 0's, before clipping.

Pretransformed triangles with rhw = 1 make interpolation linear; at pixels where the
barycentrics are exact halves and quarters every float32 step is exact, so the expected
values are hand sums of the adjusted vertex values.
"""

import numpy as np
import pytest

from pyd3d9.constants import (D3DCULL_NONE, D3DFMT_INDEX16, D3DFVF_TEX1, D3DFVF_TEX2, D3DFVF_XYZ,
                              D3DFVF_XYZRHW, D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                              D3DRS_CULLMODE, D3DRS_WRAP0, D3DRS_WRAP1, D3DTS_PROJECTION,
                              D3DTSS_TEXCOORDINDEX, D3DWRAP_U, D3DWRAP_V)
from pyd3d9.testing import HeadlessDevice, vertices
from tc_helpers import DEVICES, capture

POS = [(0.0, 0.0, 0.5, 1.0), (4.0, 0.0, 0.5, 1.0), (0.0, 4.0, 0.5, 1.0)]
#: u: 0.875, 3.125 (d = 2.25: moves by 2 to 1.125), 0.5 (d = -0.375: stays);
#: v: 0.125, 0.25 (stays), 0.875 (d = 0.75: moves by 1 to -0.125).
UV = [(0.875, 0.125), (3.125, 0.25), (0.5, 0.875)]
VERTS = [p + uv for p, uv in zip(POS, UV)]
FVF = D3DFVF_XYZRHW | D3DFVF_TEX1


def _wrap(state, value):
    return lambda dev: dev.SetRenderState(state, value)


@pytest.mark.parametrize("devtype", DEVICES)
def test_wrap_u_and_v(devtype):
    seen = capture(devtype, FVF, VERTS, _wrap(D3DRS_WRAP0, D3DWRAP_U | D3DWRAP_V))
    # pixel (2, 0): l = (½, ½, 0); pixel (0, 2): l = (½, 0, ½); pixel (1, 1): (½, ¼, ¼)
    np.testing.assert_array_equal(seen.coord(0, 2, 0), np.float32([1.0, 0.1875]))
    np.testing.assert_array_equal(seen.coord(0, 0, 2), np.float32([0.6875, 0.0]))
    np.testing.assert_array_equal(seen.coord(0, 1, 1), np.float32([0.84375, 0.09375]))
    assert seen.white(1, 1)


@pytest.mark.parametrize("devtype", DEVICES)
def test_wrap_off_and_u_only(devtype):
    off = capture(devtype, FVF, VERTS)
    np.testing.assert_array_equal(off.coord(0, 2, 0), np.float32([2.0, 0.1875]))
    u_only = capture(devtype, FVF, VERTS, _wrap(D3DRS_WRAP0, D3DWRAP_U))
    np.testing.assert_array_equal(u_only.coord(0, 0, 2), np.float32([0.6875, 0.5]))
    np.testing.assert_array_equal(u_only.coord(0, 2, 0), np.float32([1.0, 0.1875]))


@pytest.mark.parametrize("devtype", DEVICES)
def test_wrap_state_follows_the_source_set(devtype):
    """Stage 0 reading set 1 is wrapped by WRAP1, not WRAP0."""
    verts = [p + (0.0, 0.0) + uv for p, uv in zip(POS, UV)]

    def setup(dev, wrap0, wrap1):
        dev.SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, 1)
        dev.SetRenderState(D3DRS_WRAP0, wrap0)
        dev.SetRenderState(D3DRS_WRAP1, wrap1)
    wrapped = capture(devtype, D3DFVF_XYZRHW | D3DFVF_TEX2, verts, lambda d: setup(d, 0, D3DWRAP_U))
    np.testing.assert_array_equal(wrapped.coord(0, 2, 0), np.float32([1.0, 0.1875]))
    not_wrapped = capture(devtype, D3DFVF_XYZRHW | D3DFVF_TEX2, verts, lambda d: setup(d, 3, 0))
    np.testing.assert_array_equal(not_wrapped.coord(0, 2, 0), np.float32([2.0, 0.1875]))


@pytest.mark.parametrize("devtype", DEVICES)
def test_shared_vertex_is_wrapped_per_primitive(devtype):
    """Indexed triangles (0, 1, 2) and (1, 3, 2): in the second, vertex 1's own u = 3.125 is
    the reference, so vertex 3's u = 3.0 and vertex 2's 0.5 (→ 3.5) are judged against it."""
    pos = POS + [(4.0, 4.0, 0.5, 1.0)]
    uv = UV + [(3.0, 0.25)]
    verts = vertices(FVF, [p + t for p, t in zip(pos, uv)])
    at_3_3 = []

    def stage(layout, values, ddx, ddy):
        at_3_3.extend(float(r[-2]) for r in values if (r[0], r[1]) == (3, 3))
        return [np.ones((len(values), 4), np.float32)]

    with HeadlessDevice(devtype, 8, 8, depth=None) as hd:
        dev = hd.device
        dev._backend.pixel_stage_override = stage
        dev.SetRenderState(D3DRS_WRAP0, D3DWRAP_U)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        idx = np.array([0, 1, 2, 1, 3, 2], np.uint16)
        hd.draw(lambda d: (d.SetFVF(FVF), d.DrawIndexedPrimitiveUP(
            D3DPT_TRIANGLELIST, 0, 4, 2, idx, D3DFMT_INDEX16, verts, verts.dtype.itemsize)))
        _, rgba = hd.read()
    # pixel (3, 3) lies in the second triangle: l = (e(3→2), e(2→1), e(1→3)) / A with
    # v1 (4, 0), v3 (4, 4), v2 (0, 4): l = (¼, ½, ¼) → u = ¼·3.125 + ½·3.0 + ¼·3.5 = 3.15625.
    # Had the first triangle's adjustment of vertex 1 (to 1.125) stuck, it would be 1.15625.
    assert 3.15625 in at_3_3 and 1.15625 not in at_3_3
    assert (rgba[3, 3] == 255).all()


@pytest.mark.parametrize("devtype", DEVICES)
def test_wrap_happens_before_clipping(devtype):
    """A perspective triangle cut by the near plane: with WRAP0 it draws exactly what the
    hand-adjusted coordinates draw with WRAP0 off (clip vertices interpolate the adjusted
    values, every fan piece alike)."""
    proj = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, -0.5, 0]], np.float32)
    pos = [(-0.75, 0.75, 1.0), (2.0, 0.5, 2.0), (0.25, -1.5, 0.25)]      # vertex 2 nearer than the near plane

    def draw(uv, wrap):
        def setup(dev):
            dev.SetTransform(D3DTS_PROJECTION, proj)
            dev.SetRenderState(D3DRS_WRAP0, wrap)
        return capture(devtype, D3DFVF_XYZ | D3DFVF_TEX1, [p + t for p, t in zip(pos, uv)], setup)
    wrapped = draw([(0.9375, 0.125), (0.0625, 0.875), (2.25, -0.75)], D3DWRAP_U | D3DWRAP_V)
    by_hand = draw([(0.9375, 0.125), (1.0625, -0.125), (1.25, 0.25)], 0)
    assert len(wrapped.all_rows) > 8 and wrapped.all_rows == by_hand.all_rows
    assert (wrapped.rgba == by_hand.rgba).all() and (wrapped.rgba == 255).any()


@pytest.mark.parametrize("devtype", DEVICES)
def test_odd_strip_triangle_wraps_against_its_first_rasterized_vertex(devtype):
    """Strip triangle 1 is (v2, v1, v3) (spec §4), so v2 (u = 0.875) is its reference: v1's
    0.25 becomes 1.25 and v3's 0.125 becomes 1.125. At pixel (3, 2), l = (¼, ½, ¼) gives
    u = 1.125; against v1 it would be 0.125, as triangle 0 (reference v0, u = 0) also gives."""
    pos = [(0.0, 0.0), (4.0, 0.0), (0.0, 4.0), (4.0, 4.0)]
    u = [0.0, 0.25, 0.875, 0.125]
    values = []

    def colour(layout, rows):
        values.extend(float(r[-2]) for r in rows if (r[0], r[1]) == (3, 2))
        return np.ones((len(rows), 4), np.float32)
    capture(devtype, FVF, [p + (0.5, 1.0, t, 0.0) for p, t in zip(pos, u)],
            _wrap(D3DRS_WRAP0, D3DWRAP_U), primitive=D3DPT_TRIANGLESTRIP, colour=colour)
    assert 1.125 in values and set(values) <= {1.125, 0.125}
