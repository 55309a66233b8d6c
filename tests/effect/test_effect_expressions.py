"""State values computed from parameters (D3DX's preshaders): operators, swizzles,
intrinsics, conditionals and casts, evaluated again after a parameter changes.

Expected values are worked out by hand (float32 where it matters, bits() of the result)."""

import pytest

from d3dx import D3DXFX_DONOTSAVESTATE, D3DXVECTOR4
from pyd3d9 import *  # noqa: F403

from fx_helpers import bits, f32, make

SRC = r"""
float g_a = 3;
int g_i = 5;
bool g_on = true;
float4 g_v = {0.5, 1.5, 0.25, 2};
float4x4 g_m = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
technique T
{
    pass P
    {
        FogStart = max(g_a, 2) * 0.5;
        FogEnd = g_v.y + g_v.w;
        FogDensity = g_on ? 0.25 : 0.75;
        PointSize = abs(-g_a) + saturate(3);
        AlphaRef = g_i % 3 + (g_i << 1);
        BlendFactor = g_v;
        Ambient = g_i | 0x00FF0000;
        StencilRef = (int)(g_a * 3.7);
        TweenFactor = dot(g_v.xyz, float3(1, 1, 1));
        PointSize_Min = lerp(0, 10, 0.25);
        DepthBias = -g_a / 4;
        PointScale_A = g_m[1].z;
        StencilMask = g_i > 4 && g_on;
        PointScale_B = clamp(g_a, 0, 1) + pow(2, 3) - sqrt(16);
    }
}
"""


def _read(dev):
    rs = dev.GetRenderState
    return {name: rs(state) for name, state in (
        ("FogStart", D3DRS_FOGSTART), ("FogEnd", D3DRS_FOGEND), ("FogDensity", D3DRS_FOGDENSITY),
        ("PointSize", D3DRS_POINTSIZE), ("AlphaRef", D3DRS_ALPHAREF),
        ("BlendFactor", D3DRS_BLENDFACTOR), ("Ambient", D3DRS_AMBIENT),
        ("StencilRef", D3DRS_STENCILREF), ("TweenFactor", D3DRS_TWEENFACTOR),
        ("PointSize_Min", D3DRS_POINTSIZE_MIN), ("DepthBias", D3DRS_DEPTHBIAS),
        ("PointScale_A", D3DRS_POINTSCALE_A), ("StencilMask", D3DRS_STENCILMASK),
        ("PointScale_B", D3DRS_POINTSCALE_B))}


def test_expressions_of_parameters(dev):
    fx = make(dev, SRC)
    fx.Begin(D3DXFX_DONOTSAVESTATE)
    fx.BeginPass(0)
    assert _read(dev) == {
        "FogStart": bits(1.5), "FogEnd": bits(3.5), "FogDensity": bits(0.25),
        "PointSize": bits(4.0),
        "AlphaRef": 5 % 3 + (5 << 1),                     # 12
        # (0.5, 1.5, 0.25, 2) as a colour: R = 127, G = B... clamp 1 -> 255, B = 63, A = 255
        "BlendFactor": (255 << 24) | (127 << 16) | (255 << 8) | 63,
        "Ambient": 0x00FF0005,
        "StencilRef": int(f32(f32(3.0) * f32(3.7))),      # 11.1 -> 11
        "TweenFactor": bits(2.25), "PointSize_Min": bits(2.5), "DepthBias": bits(-0.75),
        "PointScale_A": bits(7.0),                        # row 1 of the matrix, .z
        "StencilMask": 1,
        "PointScale_B": bits(1.0 + 8.0 - 4.0),
    }
    fx.SetFloat("g_a", 1.5)
    fx.SetInt("g_i", 4)
    fx.SetBool("g_on", False)
    fx.SetVector("g_v", D3DXVECTOR4(1, 0, -1, 0.5))
    fx.CommitChanges()
    assert _read(dev) == {
        "FogStart": bits(1.0), "FogEnd": bits(0.5), "FogDensity": bits(0.75),
        "PointSize": bits(2.5),
        "AlphaRef": 4 % 3 + (4 << 1),                     # 9
        "BlendFactor": (127 << 24) | (255 << 16) | (0 << 8) | 0,
        "Ambient": 0x00FF0004,
        "StencilRef": int(f32(f32(1.5) * f32(3.7))),      # 5.55 -> 5
        "TweenFactor": bits(0.0), "PointSize_Min": bits(2.5), "DepthBias": bits(-0.375),
        "PointScale_A": bits(7.0),
        "StencilMask": 0,
        "PointScale_B": bits(1.0 + 8.0 - 4.0),
    }
    fx.EndPass()
    fx.End()
    fx.Release()


@pytest.mark.parametrize("value, expected", [
    ("1 + 2 * 3", 7), ("(1 + 2) * 3", 9), ("7 / 2", 3), ("-7 / 2", -3 & 0xFFFFFFFF),
    ("0x10 | 0x01", 0x11), ("~0 & 0xFF", 0xFF), ("3 > 2 ? 4 : 5", 4), ("!false", 1),
])
def test_constant_expressions_fold(dev, value, expected):
    fx = make(dev, f"technique T {{ pass P {{ StencilRef = {value}; }} }}")
    fx.Begin(D3DXFX_DONOTSAVESTATE)
    fx.BeginPass(0)
    assert dev.GetRenderState(D3DRS_STENCILREF) == expected
    fx.EndPass()
    fx.End()
    fx.Release()
