"""Pictures drawn through effects with fixed-function passes, on both devices.

Each scene creates its effect on the device it is given and runs the course's loop
(Begin, BeginPass, set parameters, CommitChanges, draw, EndPass, End).  Expected pixels are
computed by hand; REF and HAL must also agree exactly (and draw something).
"""

import numpy as np

from d3dx import D3DXCreateEffect, D3DXVECTOR4
from pyd3d9 import *  # noqa: F403
from pyd3d9.testing import assert_devices_match, draw_up, render_on, vertices

RHW = D3DFVF_XYZRHW | D3DFVF_DIFFUSE

FLAT_FX = r"""
float4 g_color = {1, 0, 0, 0.5};
float4 g_add = {0, 1, 0, 0};
technique Flat
{
    pass Base
    {
        Lighting = false;
        CullMode = None;
        ZEnable = false;
        TextureFactor = g_color;
        ColorOp[0] = SelectArg1;  ColorArg1[0] = TFactor;
        AlphaOp[0] = SelectArg1;  AlphaArg1[0] = TFactor;
    }
    pass Add
    {
        AlphaBlendEnable = true;
        SrcBlend = One;
        DestBlend = One;
        TextureFactor = g_add;
    }
}
"""


def _quad(dev, x0, x1, color=0xFFFFFFFF):
    draw_up(dev, D3DPT_TRIANGLESTRIP, vertices(RHW, [
        (x0, 0, 0, 1, color), (x1, 0, 0, 1, color), (x0, 16, 0, 1, color),
        (x1, 16, 0, 1, color)]), RHW)


def flat_scene(dev):
    fx, _ = D3DXCreateEffect(dev, FLAT_FX, None, None, 0, None)
    passes = fx.Begin(0)
    for i in range(passes):
        fx.BeginPass(i)
        fx.SetVector("g_color", D3DXVECTOR4(1, 0, 0, 0.5))
        fx.CommitChanges()
        _quad(dev, 0, 8)                                  # left half: red (+ green)
        fx.SetVector("g_color", D3DXVECTOR4(0, 0, 1, 1))
        fx.CommitChanges()
        _quad(dev, 8, 16)                                 # right half: blue (+ green)
        fx.EndPass()
    fx.End()
    _quad(dev, 12, 16, 0xFF204060)                        # after End: the device's defaults
    fx.Release()


def test_flat_effect_pixels(devtype):
    img = render_on(devtype, flat_scene, width=16, height=16, depth=None)
    # TFACTOR from float4(1, 0, 0, 0.5): A = trunc(0.5 * 255) = 127; pass Add adds
    # float4(0, 1, 0, 0) = 0x0000FF00 with ONE/ONE
    assert img.pixel(3, 5) == 0x7FFFFF00
    assert img.pixel(9, 5) == 0xFF00FFFF
    # End restored the stage states (MODULATE of TEXTURE and DIFFUSE, no texture: diffuse)
    # and the blend state (off)
    assert img.pixel(14, 5) == 0xFF204060


def test_flat_effect_ref_equals_hal(tmp_path):
    assert_devices_match(flat_scene, out_dir=tmp_path, width=16, height=16, depth=None)


LIT_FX = r"""
float4x4 g_world;
float4x4 g_view;
float4x4 g_proj;
float4 g_light = {1, 0.5, 0, 1};
float3 g_dir = {0, 0, 1};
technique Lit
{
    pass P0
    {
        Lighting = true;
        CullMode = None;
        Ambient = 0;
        LightEnable[0] = true;
        LightType[0] = Directional;
        LightDiffuse[0] = g_light;
        LightDirection[0] = g_dir;
        MaterialDiffuse = {1, 1, 1, 1};
        MaterialAmbient = {0, 0, 0, 0};
        WorldTransform[0] = g_world;
        ViewTransform = g_view;
        ProjectionTransform = g_proj;
        ColorOp[0] = SelectArg1;  ColorArg1[0] = Diffuse;
    }
}
"""

XYZN = D3DFVF_XYZ | D3DFVF_NORMAL


def lit_scene(dev):
    fx, _ = D3DXCreateEffect(dev, LIT_FX, None, None, 0, None)
    eye = np.eye(4, dtype=np.float32)
    for name in ("g_world", "g_view", "g_proj"):
        fx.SetMatrix(name, eye)
    fx.Begin(0)
    fx.BeginPass(0)
    # facing the light: N = (0, 0, -1) against direction (0, 0, 1): N.L = 1
    draw_up(dev, D3DPT_TRIANGLELIST, vertices(XYZN, [
        (-1, -1, 0.5, 0, 0, -1), (-1, 1, 0.5, 0, 0, -1), (0, -1, 0.5, 0, 0, -1)]), XYZN)
    fx.SetVector("g_dir", D3DXVECTOR4(0, 0, -1, 0))     # now from behind: N.L = -1, black
    fx.CommitChanges()
    draw_up(dev, D3DPT_TRIANGLELIST, vertices(XYZN, [
        (1, 1, 0.5, 0, 0, -1), (1, -1, 0.5, 0, 0, -1), (0, 1, 0.5, 0, 0, -1)]), XYZN)
    fx.EndPass()
    fx.End()
    fx.Release()


def test_lit_effect_pixels(devtype):
    img = render_on(devtype, lit_scene, width=16, height=16, depth=None, clear=0xFF0000FF)
    # diffuse = light (1, 0.5, 0) * material 1 * N.L 1; 0.5 -> 128 (x255 +0.5, truncated)
    assert img.pixel(2, 8) == 0xFFFF8000
    assert img.pixel(13, 8) == 0xFF000000                 # lit from behind: no diffuse
    assert img.pixel(8, 1) == 0xFF0000FF                  # not covered: the clear colour


def test_lit_effect_ref_equals_hal(tmp_path):
    assert_devices_match(lit_scene, out_dir=tmp_path, width=16, height=16, depth=None)


ASM_FX = r"""
technique Shaded
{
    pass P0
    {
        CullMode = None;
        VertexShader = asm {
            vs_2_0
            dcl_position v0
            mov oPos, v0
        };
        PixelShader = NULL;
    }
}
"""


def test_asm_shader_state_and_its_release(dev):
    fx, _ = D3DXCreateEffect(dev, ASM_FX, None, None, 0, None)
    fx.Begin(0)
    fx.BeginPass(0)
    vs = dev.GetVertexShader()
    assert vs is not None and vs.GetFunction() == \
        fx.GetPassDesc(fx.GetPass(fx.GetTechnique(0), 0)).pVertexShaderFunction
    fx.EndPass()
    fx.End()
    assert dev.GetVertexShader() is None                  # End restored NULL
    assert vs.Release() == 1                              # the effect holds the shader
    assert fx.Release() == 0
