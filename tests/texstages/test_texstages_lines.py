"""Textured lines and points (contract §10, §13): a line's LOD comes from its quad
neighbours along the line (ddy = 0 for an x-major line), a point's derivatives are 0."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DPT_LINELIST, D3DPT_POINTLIST,
                              D3DSAMP_MIPFILTER, D3DTEXF_POINT)
from pyd3d9.testing import draw_up, vertices
from ts_helpers import base_states, fvf, render_rgba8, texture

# A 32×32 chain whose levels are solid colours, so the colour drawn names the level.
LEVEL_COLOURS = [0xFF102030, 0xFF405060, 0xFF708090, 0xFFA0B0C0, 0xFFD0E0F0, 0xFF00FF00]
LEVELS = [np.full((32 >> k, 32 >> k), c, dtype=np.uint32) for k, c in enumerate(LEVEL_COLOURS)]


def scene(primitive, rows):
    def run(d):
        base_states(d)
        tex = texture(d, None, levels=LEVELS)
        d.SetTexture(0, tex)
        d.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_POINT)
        draw_up(d, primitive, vertices(fvf(1), rows), fvf(1))
        d.SetTexture(0, None)
        tex.Release()
    return run


def rgba(c: int) -> tuple:
    return ((c >> 16) & 255, (c >> 8) & 255, c & 255, c >> 24)


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_line_lod_comes_from_the_pixels_along_it(devtype):
    """u runs 0 … 2 over 16 pixels: ddx(u)·32 = 4 texels per pixel, log2 4 = 2: level 2."""
    rows = [(0.0, 3.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.0, 0.25),
            (16.0, 3.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 2.0, 0.25)]
    res = render_rgba8(devtype, scene(D3DPT_LINELIST, rows), width=16, height=8)
    drawn = res.rgba[3]
    assert (drawn == rgba(LEVEL_COLOURS[2])).all(), drawn


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_points_read_level_0(devtype):
    rows = [(2.0, 2.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.3, 0.6),
            (5.0, 6.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.7, 0.1)]
    res = render_rgba8(devtype, scene(D3DPT_POINTLIST, rows), width=8, height=8)
    assert tuple(res.rgba[2, 2]) == rgba(LEVEL_COLOURS[0])
    assert tuple(res.rgba[6, 5]) == rgba(LEVEL_COLOURS[0])
    assert tuple(res.rgba[0, 0]) == (0, 0, 0, 255)
