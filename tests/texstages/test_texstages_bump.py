"""BUMPENVMAP and BUMPENVMAPLUMINANCE (contract §13 "Bump mapping") on both devices: the
bump texel (du, dv) moves the next stage's coordinate through BUMPENVMAT, and the
luminance variant scales the next texel by sat(l·LSCALE + LOFFSET).

The next stage point-samples a 4×4 texture whose texels are all different; where each pixel
lands is computed here in float64 (the perturbed coordinates stay far from texel edges)."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DFMT_V8U8, D3DFMT_X8L8V8U8, D3DRS_SHADEMODE, D3DSHADE_FLAT,
                              D3DTA_TEXTURE, D3DTOP_BUMPENVMAP, D3DTOP_BUMPENVMAPLUMINANCE,
                              D3DTSS_ALPHAARG1, D3DTSS_ALPHAOP, D3DTSS_BUMPENVLOFFSET,
                              D3DTSS_BUMPENVLSCALE, D3DTSS_BUMPENVMAT00, D3DTSS_BUMPENVMAT01,
                              D3DTSS_BUMPENVMAT10, D3DTSS_BUMPENVMAT11, D3DTSS_COLORARG1,
                              D3DTSS_COLOROP)
from ts_helpers import base_states, draw_quad, quad, render_floats, texture, unit

F = np.float32
DEVICES = [pytest.param(2, id="REF"), pytest.param(1, id="HAL")]
COLOURS = np.array([[0xFF000000 | (0x10 * (4 * j + i) << 16) | ((0xF0 - 0x0C * (4 * j + i)) << 8)
                     | (0x30 + 5 * i) for i in range(4)] for j in range(4)], dtype=np.int64)
DU, DV = 64, -16                                   # signed bytes of the bump texel
MATRIX = (0.5, 0.25, -0.25, -1.0)                  # M00, M01, M10, M11


def fbits(x: float) -> int:
    return int(np.float32(x).view(np.uint32))


def scene(bump_texels, fmt, dtype, op, lscale=0.0, loffset=0.0, matrix=MATRIX):
    def run(d):
        base_states(d)
        d.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        bump = texture(d, bump_texels, fmt=fmt, dtype=dtype)
        colours = texture(d, COLOURS.astype(np.uint32))
        d.SetTexture(0, bump)
        d.SetTexture(1, colours)
        d.SetTextureStageState(0, D3DTSS_COLOROP, op)
        for state, m in zip((D3DTSS_BUMPENVMAT00, D3DTSS_BUMPENVMAT01, D3DTSS_BUMPENVMAT10,
                             D3DTSS_BUMPENVMAT11), matrix):
            d.SetTextureStageState(0, state, fbits(m))
        d.SetTextureStageState(0, D3DTSS_BUMPENVLSCALE, fbits(lscale))
        d.SetTextureStageState(0, D3DTSS_BUMPENVLOFFSET, fbits(loffset))
        d.SetTextureStageState(1, D3DTSS_COLOROP, 2)
        d.SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TEXTURE)
        d.SetTextureStageState(1, D3DTSS_ALPHAOP, 2)
        d.SetTextureStageState(1, D3DTSS_ALPHAARG1, D3DTA_TEXTURE)
        draw_quad(d, quad(0, 0, 4, 4, sets=2))
        d.SetTexture(0, None)
        d.SetTexture(1, None)
        bump.Release()
        colours.Release()
    return run


def landing() -> np.ndarray:
    """The 4×4 colour (D3DCOLOR) each pixel samples after the perturbation."""
    du, dv = DU / 127.0, DV / 127.0
    m00, m01, m10, m11 = MATRIX
    out = np.empty((4, 4), dtype=np.int64)
    for j in range(4):
        for i in range(4):
            x = ((i + 0.5) / 4 + (m00 * du + m10 * dv)) * 4
            y = ((j + 0.5) / 4 + (m01 * du + m11 * dv)) * 4
            assert min(x % 1, 1 - x % 1, y % 1, 1 - y % 1) > 0.1, "keep away from texel edges"
            out[j, i] = COLOURS[int(np.floor(y)) % 4, int(np.floor(x)) % 4]
    return out


def floats_of(colours: np.ndarray) -> np.ndarray:
    return np.array([[unit(int(c)) for c in row] for row in colours], dtype=F)


@pytest.mark.parametrize("devtype", DEVICES)
def test_bumpenvmap_moves_the_next_stage(devtype):
    texel = (DV & 0xFF) << 8 | (DU & 0xFF)
    got = render_floats(devtype, scene([[texel]], D3DFMT_V8U8, "<u2", D3DTOP_BUMPENVMAP))
    want = floats_of(landing())
    assert not np.array_equal(landing(), COLOURS)      # the perturbation moved every pixel
    assert np.array_equal(got.view(np.uint32), want.view(np.uint32))


@pytest.mark.parametrize("devtype", DEVICES)
def test_bumpenvmapluminance_scales_the_next_texel(devtype):
    lum = 0x80
    texel = lum << 16 | (DV & 0xFF) << 8 | (DU & 0xFF)
    lscale, loffset = 1.5, -0.25
    got = render_floats(devtype, scene([[texel]], D3DFMT_X8L8V8U8, "<u4",
                                       D3DTOP_BUMPENVMAPLUMINANCE, lscale, loffset))
    k = F(lum) / F(255) * F(lscale) + F(loffset)
    assert F(0) < k < F(1)
    want = floats_of(landing()) * k
    want = np.clip(want, 0, 1).astype(F)
    assert np.array_equal(got.view(np.uint32), want.view(np.uint32))


@pytest.mark.parametrize("devtype", DEVICES)
def test_bump_stage_passes_current_and_a_zero_matrix_moves_nothing(devtype):
    """With BUMPENVMAT all 0 the next stage samples at its own coordinate."""
    texel = (DV & 0xFF) << 8 | (DU & 0xFF)
    got = render_floats(devtype, scene([[texel]], D3DFMT_V8U8, "<u2", D3DTOP_BUMPENVMAP,
                                       matrix=(0.0, 0.0, 0.0, 0.0)))
    assert np.array_equal(got.view(np.uint32), floats_of(COLOURS).view(np.uint32))
