"""User clip planes 6 and 7: MaxUserClipPlanes is 8 on both devices (pyd3d9/caps.py), and
the planes past the sixth clip exactly as the first six do, with and without a vertex shader."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DRS_CLIPPLANEENABLE
from pyd3d9.errors import InvalidCallError
from sd_helpers import clip_quad, draw_strip, render, shaders

DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
RED, BLACK = 0xFFFF0000, 0xFF000000
XYZ_DIFFUSE = 0x42          # D3DFVF_XYZ | D3DFVF_DIFFUSE


def _clipped(devtype, vs):
    """The 8×8 picture of a red clip-space quad with plane 6 = (1, 0, 0, 0) (keeps x ≥ 0)
    and plane 7 = (0, 1, 0, 0) (keeps y ≥ 0) enabled."""
    def scene(dev, keep):
        if vs:
            shaders(dev, keep, "vs_2_0\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmov oD0, v1\n")
        dev.SetClipPlane(6, [1.0, 0.0, 0.0, 0.0])
        dev.SetClipPlane(7, [0.0, 1.0, 0.0, 0.0])
        dev.SetRenderState(D3DRS_CLIPPLANEENABLE, 1 << 6 | 1 << 7)   # d3d9types.h names bits 0-5 only
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    return render(scene, devtype)[0]


@DEVICES
@pytest.mark.parametrize("vs", [False, True], ids=["fixed-function", "vertex-shader"])
def test_planes_six_and_seven_clip(devtype, vs):
    """Clip x ≥ 0 is screen x ≥ 4 and clip y ≥ 0 is screen y ≤ 4 (viewport 8×8); the pixel
    centres on the cut edges (column 4 is a left edge, row 4 a bottom edge) follow the
    top-left rule: columns 4..7 of rows 0..3 are drawn, nothing else. With identity
    transforms the fixed-function (world-space) planes are the clip-space ones."""
    px = _clipped(devtype, vs)
    expected = np.full((8, 8), BLACK, np.uint32)
    expected[0:4, 4:8] = RED
    np.testing.assert_array_equal(px, expected)


@DEVICES
def test_eight_planes_in_the_caps_and_the_ninth_refused(devtype):
    """GetDeviceCaps reports 8; SetClipPlane / GetClipPlane take 0..7 and refuse 8."""
    def scene(dev, keep):
        assert dev.GetDeviceCaps().MaxUserClipPlanes == 8
        dev.SetClipPlane(7, [0.25, -1.0, 2.0, 0.5])
        assert dev.GetClipPlane(7) == [0.25, -1.0, 2.0, 0.5]
        with pytest.raises(InvalidCallError, match="MaxUserClipPlanes"):
            dev.SetClipPlane(8, [0.0, 0.0, 0.0, 0.0])
    render(scene, devtype)
