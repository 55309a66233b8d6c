"""HAL's texture stages interpolate the diffuse and specular colours only where some stage
can read them (`TextureStages.diffuse_rows` / `specular_rows`): every way a cascade reads
them — an argument, BLENDDIFFUSEALPHA, CURRENT before a stage has written it, a disabled
alpha op, a cascade that writes only TEMP, SPECULARENABLE after the cascade — against REF
(contract §13), and where the result is the diffuse itself, against that colour."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DRS_SPECULARENABLE, D3DRS_TEXTUREFACTOR, D3DSAMP_MAGFILTER,
                              D3DSAMP_MINFILTER, D3DTA_CURRENT, D3DTA_DIFFUSE, D3DTA_SPECULAR,
                              D3DTA_TEMP, D3DTA_TEXTURE, D3DTA_TFACTOR, D3DTEXF_POINT, D3DTOP_ADD,
                              D3DTOP_BLENDDIFFUSEALPHA, D3DTOP_DISABLE, D3DTOP_MODULATE,
                              D3DTOP_SELECTARG1, D3DTSS_ALPHAARG1, D3DTSS_ALPHAARG2,
                              D3DTSS_ALPHAOP, D3DTSS_COLORARG1, D3DTSS_COLORARG2, D3DTSS_COLOROP,
                              D3DTSS_RESULTARG)
from pyd3d9.testing import assert_devices_match
from ts_helpers import base_states, draw_quad, quad, texture

DIFFUSE = 0x80C04020            # a, r, g, b = 128, 192, 64, 32
SPECULAR = 0xFF102030


def _stage(colour_op, c1, c2=D3DTA_CURRENT, alpha_op=D3DTOP_SELECTARG1, a1=D3DTA_TEXTURE,
           a2=D3DTA_CURRENT, result=D3DTA_CURRENT):
    return {D3DTSS_COLOROP: colour_op, D3DTSS_COLORARG1: c1, D3DTSS_COLORARG2: c2,
            D3DTSS_ALPHAOP: alpha_op, D3DTSS_ALPHAARG1: a1, D3DTSS_ALPHAARG2: a2,
            D3DTSS_RESULTARG: result}


TEXEL_ONLY = _stage(D3DTOP_SELECTARG1, D3DTA_TEXTURE)
CASCADES = {
    "texel only": [TEXEL_ONLY],
    "texel only, specular added": [TEXEL_ONLY],
    "diffuse argument later": [TEXEL_ONLY, _stage(D3DTOP_MODULATE, D3DTA_CURRENT, D3DTA_DIFFUSE)],
    "blend diffuse alpha": [_stage(D3DTOP_BLENDDIFFUSEALPHA, D3DTA_TEXTURE, D3DTA_TFACTOR)],
    "current in the first stage": [_stage(D3DTOP_MODULATE, D3DTA_TEXTURE, D3DTA_CURRENT)],
    "alpha op disabled": [_stage(D3DTOP_SELECTARG1, D3DTA_TEXTURE, alpha_op=D3DTOP_DISABLE)],
    "specular argument": [TEXEL_ONLY, _stage(D3DTOP_ADD, D3DTA_CURRENT, D3DTA_SPECULAR)],
    "only temp written": [_stage(D3DTOP_SELECTARG1, D3DTA_TEXTURE, result=D3DTA_TEMP)],
    "temp then current": [_stage(D3DTOP_SELECTARG1, D3DTA_TEXTURE, result=D3DTA_TEMP),
                          _stage(D3DTOP_ADD, D3DTA_TEMP, D3DTA_CURRENT)],
}


def _scene(name):
    texels = np.random.default_rng(7).integers(0, 2 ** 32, size=(4, 4), dtype=np.uint64)

    def scene(d):
        base_states(d)
        d.SetRenderState(D3DRS_TEXTUREFACTOR, 0x40306090)
        d.SetRenderState(D3DRS_SPECULARENABLE, int("specular added" in name))
        tex = texture(d, texels.astype(np.uint32))
        d.SetTexture(0, tex)
        d.SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_POINT)
        d.SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_POINT)
        for s, states in enumerate(CASCADES[name]):
            for state, value in states.items():
                d.SetTextureStageState(s, state, value)
        draw_quad(d, quad(0, 0, 8, 8, diffuse=DIFFUSE, specular=SPECULAR))
        d.SetTexture(0, None)
        tex.Release()
    return scene


@pytest.mark.parametrize("name", sorted(CASCADES))
def test_cascade_reading_colours_matches_ref(name, tmp_path):
    assert_devices_match(_scene(name), out_dir=tmp_path, width=8, height=8, depth=None,
                         clear=0x5A3C1E77)


def test_cascade_writing_only_temp_gives_the_diffuse():
    cmp = assert_devices_match(_scene("only temp written"), width=8, height=8, depth=None,
                               clear=0x5A3C1E77)
    assert (cmp.hal.rgba.reshape(-1, 4) == [192, 64, 32, 128]).all()


def test_disabled_alpha_op_keeps_the_diffuse_alpha():
    cmp = assert_devices_match(_scene("alpha op disabled"), width=8, height=8, depth=None,
                               clear=0x5A3C1E77)
    assert (cmp.hal.rgba[..., 3] == 128).all()


def test_cascade_of_constants_reads_no_varying():
    """TFACTOR alone: no colour and no coordinate is read, the stage still covers the quad."""
    def scene(d):
        base_states(d)
        d.SetRenderState(D3DRS_TEXTUREFACTOR, 0x40306090)
        for state, value in _stage(D3DTOP_SELECTARG1, D3DTA_TFACTOR, a1=D3DTA_TFACTOR).items():
            d.SetTextureStageState(0, state, value)
        draw_quad(d, quad(0, 0, 8, 8, diffuse=DIFFUSE, specular=SPECULAR))
    cmp = assert_devices_match(scene, width=8, height=8, depth=None, clear=0x5A3C1E77)
    assert (cmp.hal.rgba.reshape(-1, 4) == [0x30, 0x60, 0x90, 0x40]).all()
