"""What follows the stages (contract §7, §13): the specular add, then fog; and the
projective divide of D3DTTFF_PROJECTED before sampling."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DFOG_LINEAR, D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_FOGEND,
                              D3DRS_FOGSTART, D3DRS_FOGTABLEMODE, D3DRS_SHADEMODE,
                              D3DRS_SPECULARENABLE, D3DSHADE_FLAT, D3DTA_TEXTURE,
                              D3DTSS_ALPHAARG1, D3DTSS_ALPHAOP, D3DTSS_COLORARG1,
                              D3DTSS_COLOROP, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3,
                              D3DTTFF_PROJECTED)
from test_texstages_bump import COLOURS, floats_of
from test_texstages_ops import DEVICES, S, T, assert_bits, one_pixel, sat
from ts_helpers import base_states, draw_quad, quad, render_floats, texture, unit

F = np.float32
SELECT_TEXTURE = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_ALPHAOP: 2,
                  D3DTSS_ALPHAARG1: D3DTA_TEXTURE}


def fbits(x: float) -> int:
    return int(np.float32(x).view(np.uint32))


def _specular_on(d):
    d.SetRenderState(D3DRS_SPECULARENABLE, 1)


FOG_COLOUR = 0x00C02040


def _fog_on(d):
    """Table z-fog, LINEAR from 0 to 1: the quad's z = 0.5 gives f = 0.5."""
    d.SetRenderState(D3DRS_FOGENABLE, 1)
    d.SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_LINEAR)
    d.SetRenderState(D3DRS_FOGSTART, fbits(0.0))
    d.SetRenderState(D3DRS_FOGEND, fbits(1.0))
    d.SetRenderState(D3DRS_FOGCOLOR, FOG_COLOUR)


@pytest.mark.parametrize("devtype", DEVICES)
def test_specular_is_added_after_the_last_stage(devtype):
    got = one_pixel(devtype, [SELECT_TEXTURE], extra=_specular_on)
    assert_bits(got, tuple(sat(T[c] + S[c]) for c in range(3)) + (T[3],))


@pytest.mark.parametrize("devtype", DEVICES)
def test_fog_follows_the_specular_add(devtype):
    got = one_pixel(devtype, [SELECT_TEXTURE], extra=lambda d: (_specular_on(d), _fog_on(d)))
    fog, f = unit(FOG_COLOUR), F(0.5)
    lit = [sat(T[c] + S[c]) for c in range(3)]
    want = tuple(sat(f * lit[c] + (F(1) - f) * fog[c]) for c in range(3)) + (T[3],)
    assert_bits(got, want)


def _projected_scene(q: float):
    """Set 0 holds (u·q, v·q, q) with (u, v) running over the 4×4 texture's texel centres;
    PROJECTED | COUNT3 divides by q again."""
    def run(d):
        base_states(d)
        d.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        tex = texture(d, COLOURS.astype(np.uint32))
        d.SetTexture(0, tex)
        for state, value in SELECT_TEXTURE.items():
            d.SetTextureStageState(0, state, value)
        d.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_PROJECTED | D3DTTFF_COUNT3)
        draw_quad(d, quad(0, 0, 4, 4, uv=((0, 0), (q, q)), extra=(q,)))
        d.SetTexture(0, None)
        tex.Release()
    return run


@pytest.mark.parametrize("devtype", DEVICES)
def test_projected_coordinates_are_divided_before_sampling(devtype):
    got = render_floats(devtype, _projected_scene(4.0))
    assert np.array_equal(got.view(np.uint32), floats_of(COLOURS).view(np.uint32))
