"""Pass states reach the device exactly, Begin/End save and restore them, CommitChanges
applies what changed, and a state manager receives the calls instead of the device.

Every expected value is the D3D9 enumerant the state's value names (D3DCULL_CW is 2, ...),
read back through the device's own Get* calls.
"""

import numpy as np
import pytest

from d3dx import (D3DXFX_DONOTSAVESAMPLERSTATE, D3DXFX_DONOTSAVESHADERSTATE,
                  D3DXFX_DONOTSAVESTATE, ID3DXEffectStateManager)
from pyd3d9 import *  # noqa: F403
from pyd3d9.errors import E_FAIL, D3DError

from fx_helpers import bits, make

PASS_SRC = r"""
float4x4 g_world;
float g_fog = 0.25;
int g_cull = 2;
float4 g_color = {1, 0.5, 0.25, 1};
texture g_tex;
sampler g_samp = sampler_state { Texture = <g_tex>; MinFilter = Linear; AddressU = Clamp; };
float g_ends[3] = {10, 20, 30};
int g_which = 1;
technique T
{
    pass P0
    {
        ZEnable = false;
        ZFunc = LessEqual;
        CullMode = g_cull;
        FillMode = Wireframe;
        ShadeMode = Flat;
        AlphaBlendEnable = true;
        SrcBlend = SrcAlpha;
        DestBlend = InvSrcAlpha;
        BlendOp = RevSubtract;
        ColorWriteEnable = Red | Green;
        StencilFunc = NotEqual;
        StencilPass = IncrSat;
        FogTableMode = Linear;
        FogStart = g_fog * 2;
        FogEnd = g_ends[g_which];
        Ambient = 0x00102030;
        TextureFactor = float4(1, 0, 0, 1);
        ColorOp[1] = Modulate2x;
        ColorArg1[1] = Texture | Complement;
        TexCoordIndex[1] = CameraSpaceNormal | 1;
        BumpEnvMat00[1] = 0.5;
        Sampler[2] = (g_samp);
        MagFilter[3] = Anisotropic;
        MipMapLodBias[3] = -1.5;
        WorldTransform[1] = g_world;
        ViewTransform = float4x4(2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1);
        LightEnable[2] = true;
        LightType[2] = Spot;
        LightDiffuse[2] = g_color;
        LightPosition[2] = float3(1, 2, 3);
        LightDirection[2] = float3(0, 0, 1);
        LightRange[2] = 100;
        LightTheta[2] = 0.5;
        LightPhi[2] = 1;
        LightFalloff[2] = 1;
        LightAttenuation0[2] = 1;
        MaterialDiffuse = {1, 0, 0, 1};
        MaterialPower = 8;
        VertexShaderConstantF[3] = float4(1, 2, 3, 4);
        VertexShaderConstant4[10] = g_world;
        PixelShaderConstantB[1] = true;
        PixelShaderConstantI[2] = int4(5, 6, 7, 8);
        FVF = 0x142;
    }
}
"""


def _matrix(dev, state):
    return np.asarray(dev.GetTransform(state), np.float32).reshape(4, 4)


def test_every_kind_of_state_reaches_the_device(dev):
    fx = make(dev, PASS_SRC)
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    fx.SetTexture("g_tex", tex)
    world = np.arange(16, dtype=np.float32).reshape(4, 4)
    fx.SetMatrix("g_world", world)
    assert fx.Begin(0) == 1
    fx.BeginPass(0)
    rs = dev.GetRenderState
    assert rs(D3DRS_ZENABLE) == D3DZB_FALSE and rs(D3DRS_ZFUNC) == D3DCMP_LESSEQUAL
    assert rs(D3DRS_CULLMODE) == D3DCULL_CW and rs(D3DRS_FILLMODE) == D3DFILL_WIREFRAME
    assert rs(D3DRS_SHADEMODE) == D3DSHADE_FLAT and rs(D3DRS_ALPHABLENDENABLE) == 1
    assert rs(D3DRS_SRCBLEND) == D3DBLEND_SRCALPHA and rs(D3DRS_DESTBLEND) == D3DBLEND_INVSRCALPHA
    assert rs(D3DRS_BLENDOP) == D3DBLENDOP_REVSUBTRACT
    assert rs(D3DRS_COLORWRITEENABLE) == D3DCOLORWRITEENABLE_RED | D3DCOLORWRITEENABLE_GREEN
    assert rs(D3DRS_STENCILFUNC) == D3DCMP_NOTEQUAL and rs(D3DRS_STENCILPASS) == D3DSTENCILOP_INCRSAT
    assert rs(D3DRS_FOGTABLEMODE) == D3DFOG_LINEAR
    assert rs(D3DRS_FOGSTART) == bits(0.5) and rs(D3DRS_FOGEND) == bits(20.0)
    assert rs(D3DRS_AMBIENT) == 0x00102030 and rs(D3DRS_TEXTUREFACTOR) == 0xFFFF0000
    tss = dev.GetTextureStageState
    assert tss(1, D3DTSS_COLOROP) == D3DTOP_MODULATE2X
    assert tss(1, D3DTSS_COLORARG1) == D3DTA_TEXTURE | D3DTA_COMPLEMENT
    assert tss(1, D3DTSS_TEXCOORDINDEX) == D3DTSS_TCI_CAMERASPACENORMAL | 1
    assert tss(1, D3DTSS_BUMPENVMAT00) == bits(0.5)
    assert dev.GetSamplerState(2, D3DSAMP_MINFILTER) == D3DTEXF_LINEAR
    assert dev.GetSamplerState(2, D3DSAMP_ADDRESSU) == D3DTADDRESS_CLAMP
    assert dev.GetSamplerState(3, D3DSAMP_MAGFILTER) == D3DTEXF_ANISOTROPIC
    assert dev.GetSamplerState(3, D3DSAMP_MIPMAPLODBIAS) == bits(-1.5)
    got = dev.GetTexture(2)
    assert got is tex
    got.Release()
    assert (_matrix(dev, D3DTS_WORLDMATRIX(1)) == world).all()
    view = np.diag([2, 2, 2, 1]).astype(np.float32)
    view[3, :3] = [1, 2, 3]
    assert (_matrix(dev, D3DTS_VIEW) == view).all()
    assert dev.GetLightEnable(2) == 128          # D3D9 reads an enabled light back as 128
    light = dev.GetLight(2)
    assert light.Type == D3DLIGHT_SPOT
    assert (light.Diffuse.r, light.Diffuse.g, light.Diffuse.b, light.Diffuse.a) == (1, 0.5, 0.25, 1)
    assert (light.Position.x, light.Position.y, light.Position.z) == (1, 2, 3)
    assert (light.Range, light.Theta, light.Phi, light.Falloff, light.Attenuation0) == \
        (100, 0.5, 1, 1, 1)
    mat = dev.GetMaterial()
    assert (mat.Diffuse.r, mat.Diffuse.g, mat.Diffuse.b, mat.Diffuse.a, mat.Power) == (1, 0, 0, 1, 8)
    assert list(dev.GetVertexShaderConstantF(3, 1)) == [1, 2, 3, 4]
    assert list(dev.GetVertexShaderConstantF(10, 4)) == list(range(16))
    assert list(dev.GetPixelShaderConstantB(1, 1)) == [1]
    assert list(dev.GetPixelShaderConstantI(2, 1)) == [5, 6, 7, 8]
    assert dev.GetFVF() == 0x142
    fx.EndPass()
    fx.End()
    fx.Release()
    assert tex.Release() == 0


def test_commit_changes_applies_changed_parameters_only(dev):
    fx = make(dev, PASS_SRC)
    fx.Begin(D3DXFX_DONOTSAVESTATE)
    fx.BeginPass(0)
    fx.SetInt("g_cull", 3)
    fx.SetInt("g_which", 2)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)    # a constant state: CommitChanges keeps off
    assert dev.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CW      # not before CommitChanges
    fx.CommitChanges()
    assert dev.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CCW
    assert dev.GetRenderState(D3DRS_FOGEND) == bits(30.0)
    assert dev.GetRenderState(D3DRS_ZFUNC) == D3DCMP_ALWAYS
    fx.SetInt("g_which", 3)                             # out of bounds: skipped, D3D_OK
    assert fx.CommitChanges() == D3D_OK
    assert dev.GetRenderState(D3DRS_FOGEND) == bits(30.0)
    fx.SetInt("g_which", -1)                            # -1 selects element 0
    fx.CommitChanges()
    assert dev.GetRenderState(D3DRS_FOGEND) == bits(10.0)
    fx.EndPass()
    fx.SetInt("g_which", 5)
    with pytest.raises(D3DError) as err:                # BeginPass fails with E_FAIL
        fx.BeginPass(0)
    assert err.value.hresult == E_FAIL
    fx.EndPass()
    fx.End()
    fx.Release()


SAVE_SRC = r"""
texture g_tex;
sampler g_samp = sampler_state { Texture = <g_tex>; MinFilter = Point; };
technique T
{
    pass P0 { CullMode = None; Lighting = false; MinFilter[0] = Anisotropic;
              VertexShaderConstantF[0] = float4(9, 9, 9, 9); }
    pass P1 { FogEnable = true; VertexShader = asm { vs_2_0
                  dcl_position v0
                  mov oPos, v0 };
              Sampler[1] = (g_samp); }
}
"""


def _snapshot(dev):
    vs = dev.GetVertexShader()
    if vs is not None:
        vs.Release()
    return (dev.GetRenderState(D3DRS_CULLMODE), dev.GetRenderState(D3DRS_LIGHTING),
            dev.GetRenderState(D3DRS_FOGENABLE), dev.GetSamplerState(0, D3DSAMP_MINFILTER),
            dev.GetSamplerState(1, D3DSAMP_MINFILTER), vs,
            list(dev.GetVertexShaderConstantF(0, 1)))


@pytest.mark.parametrize("flags, restored", [
    (0, "all"),
    (D3DXFX_DONOTSAVESTATE, "none"),
    (D3DXFX_DONOTSAVESHADERSTATE, "no shaders"),
    (D3DXFX_DONOTSAVESAMPLERSTATE, "no samplers"),
])
def test_end_restores_what_begin_saved(dev, flags, restored):
    fx = make(dev, SAVE_SRC)
    before = _snapshot(dev)
    assert before == (D3DCULL_CCW, 1, 0, D3DTEXF_POINT, D3DTEXF_POINT, None, [0, 0, 0, 0])
    passes = fx.Begin(flags)
    for i in range(passes):
        fx.BeginPass(i)
        fx.EndPass()
    during = _snapshot(dev)
    assert during[:5] == (D3DCULL_NONE, 0, 1, D3DTEXF_ANISOTROPIC, D3DTEXF_POINT)
    assert during[5] is not None and during[6] == [9, 9, 9, 9]
    fx.End()
    after = _snapshot(dev)
    if restored == "all":
        assert after == before
    elif restored == "none":
        assert after == during
    elif restored == "no shaders":
        assert after[:5] == before[:5] and after[5:] == during[5:]
    else:
        assert after[:3] == before[:3] and after[3] == D3DTEXF_ANISOTROPIC
        assert after[5:] == before[5:]
    fx.Release()


def test_begin_pass_needs_begin_and_one_pass_at_a_time(dev):
    fx = make(dev, SAVE_SRC)
    with pytest.raises(InvalidCallError):
        fx.BeginPass(0)
    fx.Begin(0)
    with pytest.raises(InvalidCallError):
        fx.BeginPass(2)
    fx.BeginPass(0)
    with pytest.raises(InvalidCallError):
        fx.BeginPass(1)
    fx.EndPass()
    with pytest.raises(D3DError) as err:
        fx.EndPass()
    assert err.value.hresult == E_FAIL
    assert fx.End() == D3D_OK and fx.End() == D3D_OK
    with pytest.raises(InvalidCallError):
        fx.Begin(0x100)
    fx.Release()


class Recorder(ID3DXEffectStateManager):
    """Logs every call; forwards nothing."""

    def __init__(self):
        self.calls = []
        self.refs = 1

    def AddRef(self):
        self.refs += 1
        return self.refs

    def Release(self):
        self.refs -= 1
        return self.refs

    def _log(name):
        def call(self, *args):
            self.calls.append((name,) + args)
            return D3D_OK
        return call

    SetTransform = _log("SetTransform")
    SetMaterial = _log("SetMaterial")
    SetLight = _log("SetLight")
    LightEnable = _log("LightEnable")
    SetRenderState = _log("SetRenderState")
    SetTexture = _log("SetTexture")
    SetTextureStageState = _log("SetTextureStageState")
    SetSamplerState = _log("SetSamplerState")
    SetNPatchMode = _log("SetNPatchMode")
    SetFVF = _log("SetFVF")
    SetVertexShader = _log("SetVertexShader")
    SetVertexShaderConstantF = _log("SetVertexShaderConstantF")
    SetVertexShaderConstantI = _log("SetVertexShaderConstantI")
    SetVertexShaderConstantB = _log("SetVertexShaderConstantB")
    SetPixelShader = _log("SetPixelShader")
    SetPixelShaderConstantF = _log("SetPixelShaderConstantF")
    SetPixelShaderConstantI = _log("SetPixelShaderConstantI")
    SetPixelShaderConstantB = _log("SetPixelShaderConstantB")


MANAGER_SRC = r"""
int g_cull = 1;
float g_point = 2;
texture g_tex;
sampler g_samp = sampler_state { Texture = <g_tex>; AddressV = Mirror; };
technique T
{
    pass P0
    {
        CullMode = g_cull;
        PointSize = g_point;
        Lighting = true;
        Sampler[0] = (g_samp);
        LightType[1] = Point;
        LightRange[1] = g_point;
        MaterialPower = 3;
    }
}
"""


def test_state_manager_gets_the_calls_instead_of_the_device(dev):
    fx = make(dev, MANAGER_SRC)
    manager = Recorder()
    fx.SetStateManager(manager)
    assert manager.refs == 2
    fx.Begin(D3DXFX_DONOTSAVESTATE)
    fx.BeginPass(0)
    names = [c[0] for c in manager.calls]
    assert manager.calls[:3] == [("SetRenderState", D3DRS_CULLMODE, D3DCULL_NONE),
                                 ("SetRenderState", D3DRS_POINTSIZE, bits(2.0)),
                                 ("SetRenderState", D3DRS_LIGHTING, 1)]
    assert manager.calls[3:5] == [("SetTexture", 0, None),
                                  ("SetSamplerState", 0, D3DSAMP_ADDRESSV, D3DTADDRESS_MIRROR)]
    assert names[5:] == ["SetLight", "SetMaterial"]
    light = manager.calls[5][2]
    assert manager.calls[5][1] == 1 and light.Type == D3DLIGHT_POINT and light.Range == 2.0
    assert manager.calls[6][1].Power == 3.0
    assert dev.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CCW        # the device untouched
    manager.calls.clear()
    fx.CommitChanges()                  # nothing changed: the sampler's states only if dirty
    assert manager.calls == []
    fx.SetFloat("g_point", 4.0)
    fx.CommitChanges()
    assert [c[:2] for c in manager.calls] == [("SetRenderState", D3DRS_POINTSIZE), ("SetLight", 1)]
    assert manager.calls[0][2] == bits(4.0) and manager.calls[1][2].Range == 4.0
    fx.EndPass()
    fx.End()
    fx.SetStateManager(None)
    assert manager.refs == 1
    fx.Release()


def test_is_parameter_used(dev):
    fx = make(dev, MANAGER_SRC + "float unused;")
    t = fx.GetTechnique(0)
    assert fx.IsParameterUsed("g_cull", t) is True
    assert fx.IsParameterUsed("g_tex", t) is True          # through the sampler
    assert fx.IsParameterUsed("unused", t) is False
    fx.Release()
