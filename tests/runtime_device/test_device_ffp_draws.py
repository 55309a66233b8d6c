"""Lit and fogged draws through the public API reach both devices and draw the contract §11
values (the runtime accepts lighting, vertex blending and fog). Expected pixels are float64
evaluations of the formulas written out here."""

from __future__ import annotations

import pytest

from pyd3d9.constants import (D3DCULL_NONE, D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFVF_DIFFUSE,
                              D3DFVF_NORMAL, D3DFVF_SPECULAR, D3DFVF_XYZ, D3DFVF_XYZRHW,
                              D3DLIGHT_DIRECTIONAL, D3DPT_TRIANGLELIST, D3DRS_CULLMODE,
                              D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_LIGHTING, D3DRS_SHADEMODE,
                              D3DSHADE_FLAT)
from pyd3d9.structs import D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR
from pyd3d9.testing import draw_up, vertices
from pyd3d9.testing.harness import render_on

SIZE = 8
DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])


def unorm8(x: float) -> int:
    t = min(max(x, 0.0), 1.0) * 255 + 0.5
    assert abs(t - round(t)) > 1e-4, "expected value on a rounding boundary"
    return int(t)


def words(result):
    return result.raw.view("<u4").reshape(SIZE, SIZE)


@DEVICES
def test_lit_flat_triangle(devtype):
    """Directional light on a FLAT triangle: `Cd·Ld·(N·L)` per channel, alpha Cd.a."""
    fvf = D3DFVF_XYZ | D3DFVF_NORMAL

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 1)
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetLight(3, D3DLIGHT9(Type=D3DLIGHT_DIRECTIONAL, Diffuse=D3DCOLORVALUE(1, 0.5, 0.25, 1),
                                  Direction=D3DVECTOR(0.6, 0, 0.8)))
        dev.LightEnable(3, True)
        dev.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.9, 0.7, 0.3, 0.6)))
        rows = [(-1, 1, 0.5, 0, 0, -1), (3, 1, 0.5, 0, 0, -1), (-1, -3, 0.5, 0, 0, -1)]
        draw_up(dev, D3DPT_TRIANGLELIST, vertices(fvf, rows), fvf)

    ndl = 0.8                                # (0, 0, −1)·−(0.6, 0, 0.8)
    expected = (unorm8(0.6) << 24 | unorm8(0.9 * ndl) << 16 | unorm8(0.7 * 0.5 * ndl) << 8
                | unorm8(0.3 * 0.25 * ndl))
    assert expected == 0x99B8470F
    assert (words(render_on(devtype, scene, width=SIZE, height=SIZE, clear=0)) == expected).all()


@DEVICES
def test_specular_alpha_fog_of_pretransformed_vertices(devtype):
    """XYZRHW with FOGENABLE and no table mode: f = specular alpha (64/255), `rgb = f·c +
    (1 − f)·FOGCOLOR`, alpha from the diffuse."""
    fvf = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR
    grey, spec = 0xFF808080, 0x40000000

    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_FOGENABLE, 1)
        dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF3366CC)
        rows = [(0, 0, 0.5, 1, grey, spec), (16, 0, 0.5, 1, grey, spec), (0, 16, 0.5, 1, grey, spec)]
        draw_up(dev, D3DPT_TRIANGLELIST, vertices(fvf, rows), fvf)

    f = 64 / 255
    c = 128 / 255
    r, g, b = (unorm8(f * c + (1 - f) * k / 255) for k in (0x33, 0x66, 0xCC))
    expected = 0xFF000000 | r << 16 | g << 8 | b
    assert expected == 0xFF466DB9
    assert (words(render_on(devtype, scene, width=SIZE, height=SIZE, clear=0)) == expected).all()
