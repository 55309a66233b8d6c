"""A vertex shader before vs_3_0 that never writes oFog fogs by its specular alpha, sat(oD1.w)
(contract §17 "Vertex-shader outputs"), on both devices; a written oFog still wins."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A32B32G32R32F, D3DFOG_NONE,
                              D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_FOGTABLEMODE,
                              D3DRS_FOGVERTEXMODE)
from sd_helpers import clip_quad, draw_strip, render, shaders

DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
XYZ_DIFFUSE = 0x42          # D3DFVF_XYZ | D3DFVF_DIFFUSE
BLUE_PS = "ps_2_0\ndef c0, 0, 0, 1, 1\nmov oC0, c0\n"
F32 = np.float32


def _fogged_pixels(devtype, vs) -> np.ndarray:
    """The (8, 8, 4) float pixels of a blue quad with fog on (both modes NONE), green fog."""
    def scene(dev, keep):
        shaders(dev, keep, vs, BLUE_PS)
        dev.SetRenderState(D3DRS_FOGENABLE, 1)
        dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF00FF00)
        dev.SetRenderState(D3DRS_FOGVERTEXMODE, D3DFOG_NONE)
        dev.SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_NONE)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    words = render(scene, devtype, fmt=D3DFMT_A32B32G32R32F)[0]
    return words.view(np.float32).reshape(8, 8, 4)


def _blend(f) -> tuple:
    """Contract §11.4: rgb = sat(f·rgb + (1 − f)·fog) for blue rgb and green fog, float32."""
    f, g = F32(f), F32(1) - F32(f)
    return (F32(0), min(max(f * F32(0) + g * F32(1), F32(0)), F32(1)), f * F32(1) + g * F32(0),
            F32(1))


@DEVICES
@pytest.mark.parametrize("alpha, f", [(0.3, 0.3), (1.5, 1.0), (-0.5, 0.0)])
def test_unwritten_oFog_fogs_by_specular_alpha(devtype, alpha, f):
    """oD1.w saturated per vertex is the fog factor (1.5 → 1: no fog; −0.5 → 0: all fog).
    Interpolating the constant 0.3 may move it by an ulp at some pixels (§11.4 sat-s it at
    the pixel), hence 2 ulps; REF and HAL agree bit for bit."""
    vs = f"vs_2_0\ndef c0, 0, 0, 0, {alpha}\ndcl_position v0\nmov oPos, v0\nmov oD1, c0\n"
    px = _fogged_pixels(devtype, vs)
    expected = np.broadcast_to(np.array(_blend(f), np.float32), px.shape)
    np.testing.assert_array_max_ulp(px, expected, maxulp=2)
    other = D3DDEVTYPE_HAL if devtype == D3DDEVTYPE_REF else D3DDEVTYPE_REF
    np.testing.assert_array_equal(px, _fogged_pixels(other, vs))


@DEVICES
def test_written_oFog_wins_over_specular_alpha(devtype):
    vs = ("vs_2_0\ndef c0, 0, 0, 0, 0.3\ndef c1, 0.75, 0, 0, 0\ndcl_position v0\n"
          "mov oPos, v0\nmov oD1, c0\nmov oFog, c1.x\n")
    px = _fogged_pixels(devtype, vs)
    np.testing.assert_array_equal(px, np.broadcast_to(np.array(_blend(0.75), np.float32), px.shape))


@DEVICES
def test_neither_oFog_nor_oD1_written_fogs_everything(devtype):
    px = _fogged_pixels(devtype, "vs_2_0\ndcl_position v0\nmov oPos, v0\n")
    np.testing.assert_array_equal(px, np.broadcast_to(np.array(_blend(0.0), np.float32), px.shape))
