"""Pictures drawn through effects with fixed-function passes, on both devices.

Each scene creates its effect on the device it is given and runs the course's loop
(Begin, BeginPass, set parameters, CommitChanges, draw, EndPass, End).  Expected pixels are
computed by hand; REF and HAL must also agree exactly (and draw something).
"""

import numpy as np

from d3dx import D3DXCreateEffect, D3DXGetShaderConstantTable, D3DXVECTOR4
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


LAMBERT_FX = r"""
float4x4 mvp;
float4 ldir;
float4 lcolor, acolor;
float4 v_obj_color;
struct s_input  { float4 pos : POSITION; float3 nor : NORMAL; };
struct s_output { float4 pos : POSITION; float3 nor : TEXCOORD0; };
s_output vs_simple( s_input i )
{
    s_output o;
    o.pos = mul( i.pos, mvp );
    o.nor = i.nor;
    return o;
}
float4 ps_lambert( s_output i ) : COLOR
{
    float3 N = normalize( i.nor );
    float3 L = normalize( ldir.xyz );
    float3 diffuse = max( 0, dot( -L, N ) ) * lcolor.rgb;
    return float4( (acolor.rgb + diffuse) * v_obj_color.rgb, 1 );
}
technique lambert
{
    pass p0
    {
        CullMode = None;
        VertexShader = compile vs_2_0 vs_simple();
        PixelShader = compile ps_2_0 ps_lambert();
    }
}
"""

DECL = [D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_NORMAL, 0),
        D3DDECL_END()]


def lambert_scene(dev):
    fx, _ = D3DXCreateEffect(dev, LAMBERT_FX, None, None, 0, None)
    decl = dev.CreateVertexDeclaration(DECL)
    dev.SetVertexDeclaration(decl)
    fx.SetMatrix("mvp", np.eye(4, dtype=np.float32))
    fx.SetVector("ldir", D3DXVECTOR4(0, 0, 1, 0))
    fx.SetVector("lcolor", D3DXVECTOR4(0.5, 0.5, 0.5, 1))
    fx.SetVector("acolor", D3DXVECTOR4(0.25, 0.25, 0.25, 1))
    fx.SetVector("v_obj_color", D3DXVECTOR4(1, 0.5, 0, 1))
    left = np.array([[-1, -1, 0.5, 0, 0, -1], [-1, 1, 0.5, 0, 0, -1], [0, -1, 0.5, 0, 0, -1]],
                    np.float32)
    right = np.array([[1, 1, 0.5, 0, 0, -1], [1, -1, 0.5, 0, 0, -1], [0, 1, 0.5, 0, 0, -1]],
                     np.float32)
    index = np.array([0, 1, 2], np.uint16)
    for p in range(fx.Begin(0)):
        fx.BeginPass(p)
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, index, D3DFMT_INDEX16, left, 24)
        fx.SetVector("v_obj_color", D3DXVECTOR4(0, 1, 1, 1))
        fx.CommitChanges()
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, index, D3DFMT_INDEX16, right, 24)
        fx.EndPass()
    fx.End()
    decl.Release()
    fx.Release()


def test_compiled_shader_effect_pixels_on_ref():
    """The course's Lambert rule through an effect (REF runs shaders; HAL does not yet):
    N = (0, 0, -1) against the light's direction (0, 0, 1): max(0, -L.N) = 1, so the colour
    is (0.25 + 0.5) * v_obj_color: (1, 0.5, 0) -> 0.75, 0.375, 0 -> 191, 96, 0 (x255 +0.5,
    truncated); after SetVector + CommitChanges (0, 1, 1) -> 0, 191, 191."""
    img = render_on(D3DDEVTYPE_REF, lambert_scene, width=8, height=8, depth=None)
    assert img.pixel(1, 4) == 0xFFBF6000
    assert img.pixel(6, 4) == 0xFF00BFBF
    assert img.pixel(3, 1) == 0xFF000000                  # between the triangles: the clear


def test_compiled_shader_constants_come_from_the_parameters(dev):
    fx, _ = D3DXCreateEffect(dev, LAMBERT_FX, None, None, 0, None)
    m = np.arange(16, dtype=np.float32).reshape(4, 4)
    fx.SetMatrix("mvp", m)
    fx.SetVector("lcolor", D3DXVECTOR4(0.5, 0.25, 1, 1))
    fx.Begin(0)
    fx.BeginPass(0)
    vs_table = D3DXGetShaderConstantTable(
        fx.GetPassDesc(fx.GetPass(fx.GetTechnique(0), 0)).pVertexShaderFunction)
    reg = vs_table.GetConstantDesc("mvp")[0].RegisterIndex
    # mul(pos, mvp) with a column_major mvp: register k holds column k of the matrix
    assert np.array_equal(np.array(dev.GetVertexShaderConstantF(reg, 4)).reshape(4, 4), m.T)
    ps_table = D3DXGetShaderConstantTable(
        fx.GetPassDesc(fx.GetPass(fx.GetTechnique(0), 0)).pPixelShaderFunction)
    reg = ps_table.GetConstantDesc("lcolor")[0].RegisterIndex
    assert list(dev.GetPixelShaderConstantF(reg, 1)) == [0.5, 0.25, 1, 1]
    fx.SetVector("lcolor", D3DXVECTOR4(1, 1, 0, 0))
    fx.CommitChanges()
    assert list(dev.GetPixelShaderConstantF(reg, 1)) == [1, 1, 0, 0]
    fx.EndPass()
    fx.End()
    fx.Release()


BOUND_FX = r"""
float4 tint = {1, 1, 1, 1};
float4 vs(float4 p : POSITION, uniform float scale) : POSITION
{
    return float4(p.xy * scale, p.zw);
}
float4 ps(uniform float3 c, uniform bool half_it) : COLOR
{
    return float4(half_it ? c * 0.5 : c, 1) * tint;
}
technique T
{
    pass P
    {
        CullMode = None;
        VertexShader = compile vs_2_0 vs(0.5);
        PixelShader = compile ps_2_0 ps(float3(1, 0.5, 0), false);
    }
}
"""


def bound_scene(dev):
    fx, _ = D3DXCreateEffect(dev, BOUND_FX, None, None, 0, None)
    decl = dev.CreateVertexDeclaration([
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
        D3DDECL_END()])
    dev.SetVertexDeclaration(decl)
    quad = np.array([[-1, -1, 0.5], [-1, 1, 0.5], [1, -1, 0.5], [1, 1, 0.5]], np.float32)
    fx.Begin(0)
    fx.BeginPass(0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 12)
    fx.EndPass()
    fx.End()
    decl.Release()
    fx.Release()


def test_compile_arguments_bind_the_uniform_parameters():
    """vs(0.5) halves the full-target quad to the middle 4x4 pixels; ps((1, 0.5, 0), false)
    gives (1, 0.5, 0): 0.5 -> 128."""
    img = render_on(D3DDEVTYPE_REF, bound_scene, width=8, height=8, depth=None)
    inside = [img.pixel(x, y) for y in range(2, 6) for x in range(2, 6)]
    assert inside == [0xFFFF8000] * 16
    assert img.pixel(1, 1) == 0xFF000000 and img.pixel(6, 6) == 0xFF000000


def test_a_compile_argument_may_read_a_parameter(dev):
    """`compile ps_2_0 ps(k)` with a global k (fxc accepts it): the shader reads k."""
    src = ("float k = 0.25;\nfloat4 ps(uniform float a) : COLOR { return a; }\n"
           "technique T { pass P { PixelShader = compile ps_2_0 ps(k * 2); } }\n")
    fx, _ = D3DXCreateEffect(dev, src, None, None, 0, None)
    code = fx.GetPassDesc(fx.GetPass(fx.GetTechnique(0), 0)).pPixelShaderFunction
    table = D3DXGetShaderConstantTable(code)
    assert table.GetConstantDesc("k")[0].Name == "k"
    fx.SetFloat("k", 0.75)
    fx.Begin(0)
    fx.BeginPass(0)
    reg = table.GetConstantDesc("k")[0].RegisterIndex
    assert dev.GetPixelShaderConstantF(reg, 1)[0] == 0.75
    fx.EndPass()
    fx.End()
    fx.Release()


def test_parameters_used_by_compiled_shaders(dev):
    fx, _ = D3DXCreateEffect(dev, LAMBERT_FX + "float unused;", None, None, 0, None)
    t = fx.GetTechnique(0)
    assert [fx.IsParameterUsed(n, t) for n in ("mvp", "ldir", "v_obj_color", "unused")] == \
        [True, True, True, False]
    fx.Release()
