"""State recording with D3D9's defaults: render, stage and sampler states, transforms,
viewport, scissor, clip planes, lights, material, bindings and shader constants."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError, NotFoundError
from pyd3d9.structs import (D3DCLIPSTATUS9, D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DMATRIX,
                            D3DVECTOR, D3DVERTEXELEMENT9, D3DVIEWPORT9, RECT)


def f(x):
    return struct.unpack("<I", struct.pack("<f", x))[0]


# spec §8.1, with auto depth-stencil (ZENABLE 1) and the device's MaxPointSize filled in below
RS_DEFAULTS = {
    7: 1, 8: 3, 9: 2, 14: 1, 15: 0, 16: 1, 19: 2, 20: 1, 22: 3, 23: 4, 24: 0, 25: 8, 26: 0, 27: 0,
    28: 0, 29: 0, 34: 0, 35: 0, 36: f(0.0), 37: f(1.0), 38: f(1.0), 48: 0, 52: 0, 53: 1, 54: 1,
    55: 1, 56: 8, 57: 0, 58: 0xFFFFFFFF, 59: 0xFFFFFFFF, 60: 0xFFFFFFFF,
    **{128 + i: 0 for i in range(8)}, 136: 1, 137: 1, 139: 0, 140: 0, 141: 1, 142: 1, 143: 0,
    145: 1, 146: 2, 147: 0, 148: 0, 151: 0, 152: 0, 154: f(1.0), 155: f(1.0), 156: 0, 157: 0,
    158: f(1.0), 159: f(0.0), 160: f(0.0), 161: 1, 162: 0xFFFFFFFF, 163: 0, 165: 0, 167: 0,
    168: 0xF, 170: f(0.0), 171: 1, 172: 3, 173: 1, 174: 0, 175: f(0.0), 176: 0, 178: f(1.0),
    179: f(1.0), 180: f(0.0), 181: f(0.0), 182: f(1.0), 183: f(0.0), 184: 0, 185: 0, 186: 1,
    187: 1, 188: 1, 189: 8, 190: 0xF, 191: 0xF, 192: 0xF, 193: 0xFFFFFFFF, 194: 0, 195: f(0.0),
    **{198 + i: 0 for i in range(8)}, 206: 0, 207: 2, 208: 1, 209: 1,
}


def test_render_state_defaults(device, devtype):
    expected = dict(RS_DEFAULTS)
    expected[166] = f(256.0)        # both devices: MaxPointSize 256 (spec §2)
    got = {state: device.GetRenderState(state) for state in expected}
    assert got == expected


def test_zenable_follows_auto_depth(make_device):
    assert make_device(EnableAutoDepthStencil=0).GetRenderState(D3DRS_ZENABLE) == 0


def test_stage_state_defaults(device):
    for stage in range(8):
        got = {t: device.GetTextureStageState(stage, t)
               for t in (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 22, 23, 24, 26, 27, 28, 32)}
        assert got == {1: 4 if stage == 0 else 1, 2: 2, 3: 1, 4: 2 if stage == 0 else 1, 5: 2,
                       6: 1, 7: 0, 8: 0, 9: 0, 10: 0, 11: stage, 22: 0, 23: 0, 24: 0, 26: 1,
                       27: 1, 28: 1, 32: 0}


def test_sampler_state_defaults(device):
    for sampler in list(range(16)) + [256, 257, 258, 259, 260]:
        got = [device.GetSamplerState(sampler, t) for t in range(1, 14)]
        assert got == [1, 1, 1, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0]
    with pytest.raises(InvalidCallError):
        device.GetSamplerState(16, 1)
    with pytest.raises(InvalidCallError):
        device.SetSamplerState(261, 1, 1)


def test_render_state_values(device):
    device.SetRenderState(D3DRS_FOGSTART, 0.25)
    assert device.GetRenderState(D3DRS_FOGSTART) == 0x3E800000
    device.SetRenderState(D3DRS_FOGEND, F2DW(-2.5))
    assert DW2F(device.GetRenderState(D3DRS_FOGEND)) == -2.5
    device.SetRenderState(D3DRS_DEPTHBIAS, np.float32(0.125))
    assert device.GetRenderState(D3DRS_DEPTHBIAS) == F2DW(0.125)
    device.SetRenderState(D3DRS_ZWRITEENABLE, True)
    assert device.GetRenderState(D3DRS_ZWRITEENABLE) == 1
    device.SetRenderState(D3DRS_LIGHTING, 7)
    assert device.GetRenderState(D3DRS_LIGHTING) == 7           # BOOL states are stored verbatim
    device.SetRenderState(D3DRS_ALPHAREF, 0x1FF)
    assert device.GetRenderState(D3DRS_ALPHAREF) == 0x1FF
    device.SetRenderState(D3DRS_STENCILREF, -1)
    assert device.GetRenderState(D3DRS_STENCILREF) == 0xFFFFFFFF
    with pytest.raises(InvalidCallError):
        device.SetRenderState(D3DRS_CULLMODE, 2.0)
    assert device.SetRenderState(3, 5) == D3D_OK
    assert device.GetRenderState(3) == 0
    assert device.GetRenderState(500) == 0


def test_stage_and_sampler_values(device):
    device.SetTextureStageState(1, D3DTSS_BUMPENVMAT01, 0.5)
    assert device.GetTextureStageState(1, D3DTSS_BUMPENVMAT01) == F2DW(0.5)
    device.SetTextureStageState(7, D3DTSS_COLOROP, D3DTOP_ADD)
    assert device.GetTextureStageState(7, D3DTSS_COLOROP) == D3DTOP_ADD
    with pytest.raises(InvalidCallError):
        device.SetTextureStageState(8, D3DTSS_COLOROP, D3DTOP_ADD)
    assert device.SetTextureStageState(0, 12, 5) == D3D_OK
    assert device.GetTextureStageState(0, 12) == 0
    device.SetSamplerState(257, D3DSAMP_MIPMAPLODBIAS, -1.5)
    assert DW2F(device.GetSamplerState(257, D3DSAMP_MIPMAPLODBIAS)) == -1.5
    device.SetSamplerState(256, D3DSAMP_SRGBTEXTURE, 5)
    assert device.GetSamplerState(256, D3DSAMP_SRGBTEXTURE) == 5   # verbatim
    assert device.GetSamplerState(0, D3DSAMP_SRGBTEXTURE) == 0


def test_transforms(device):
    ident = np.eye(4, dtype=np.float32)
    for t in (D3DTS_VIEW, D3DTS_PROJECTION, D3DTS_TEXTURE0, D3DTS_TEXTURE7, D3DTS_WORLDMATRIX(0),
              D3DTS_WORLDMATRIX(255)):
        assert np.array_equal(np.array(device.GetTransform(t)), ident)
    m = np.arange(16, dtype=np.float32).reshape(4, 4)
    device.SetTransform(D3DTS_WORLDMATRIX(3), m)
    device.SetTransform(D3DTS_VIEW, list(range(16)))
    device.SetTransform(D3DTS_TEXTURE2, D3DMATRIX.from_array(m))
    for t in (D3DTS_WORLDMATRIX(3), D3DTS_VIEW, D3DTS_TEXTURE2):
        assert np.array_equal(np.array(device.GetTransform(t)), m)
    assert np.array_equal(np.array(device.GetTransform(D3DTS_WORLD)), ident)
    scale = np.diag([2.0, 3.0, 4.0, 1.0]).astype(np.float32)
    device.MultiplyTransform(D3DTS_VIEW, scale)
    assert np.array_equal(np.array(device.GetTransform(D3DTS_VIEW)), m @ scale)
    for bad in (0, 1, 4, 15, 24, 255, 512):
        with pytest.raises(InvalidCallError):
            device.SetTransform(bad, ident)
    with pytest.raises(InvalidCallError):
        device.SetTransform(D3DTS_VIEW, [1, 2, 3])


def test_viewport_rules(device):
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ) == (0, 0, 64, 48, 0.0, 1.0)
    device.SetViewport(D3DVIEWPORT9(60, 40, 100, 100, 0.5, 0.25))   # larger, past, MaxZ < MinZ
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ) == (60, 40, 100, 100, 0.5, 0.25)
    for bad in (D3DVIEWPORT9(0, 0, 8, 8, 0.0, 1.5), D3DVIEWPORT9(0, 0, 8, 8, -0.5, 1.0),
                D3DVIEWPORT9(-1, 0, 8, 8, 0.0, 1.0), None):
        with pytest.raises(InvalidCallError):
            device.SetViewport(bad)
    assert device.GetViewport().X == 60


def test_scissor_and_clip_planes(device, devtype):
    r = device.GetScissorRect()
    assert (r.left, r.top, r.right, r.bottom) == (0, 0, 64, 48)
    device.SetScissorRect(RECT(1, 2, 30, 40))
    r = device.GetScissorRect()
    assert (r.left, r.top, r.right, r.bottom) == (1, 2, 30, 40)
    assert device.GetClipPlane(7) == [0.0, 0.0, 0.0, 0.0]
    device.SetClipPlane(2, (1.0, -2.0, 0.5, 3.0))
    assert device.GetClipPlane(2) == [1.0, -2.0, 0.5, 3.0]
    with pytest.raises(InvalidCallError):
        device.SetClipPlane(8, (0, 0, 0, 0))
    with pytest.raises(InvalidCallError):
        device.GetClipPlane(8)


def _light(**kw):
    base = dict(Type=D3DLIGHT_POINT, Diffuse=D3DCOLORVALUE(1, 0.5, 0.25, 1),
                Position=D3DVECTOR(1, 2, 3), Range=10.0, Attenuation0=1.0)
    base.update(kw)
    return D3DLIGHT9(**base)


def test_lights(device):
    with pytest.raises(InvalidCallError):
        device.GetLight(0)
    with pytest.raises(InvalidCallError):
        device.GetLightEnable(0)
    device.SetLight(1000, _light())
    got = device.GetLight(1000)
    assert (got.Type, got.Range, got.Diffuse.g, got.Position.z) == (1, 10.0, 0.5, 3.0)
    assert device.GetLightEnable(1000) == 0
    device.LightEnable(1000, True)
    assert device.GetLightEnable(1000) == 128
    device.LightEnable(7, 1)
    d = device.GetLight(7)
    assert (d.Type, d.Diffuse.r, d.Diffuse.a, d.Direction.z, d.Range) == (3, 1.0, 0.0, 1.0, 0.0)
    assert device.GetLightEnable(7) == 128
    for i in range(20):
        device.LightEnable(i, True)
    assert device.GetLightEnable(19) == 128
    for bad in (_light(Type=0), _light(Type=4), _light(Range=-1.0), _light(Range=2e19),
                _light(Type=D3DLIGHT_SPOT, Theta=1.0, Phi=0.5),
                _light(Type=D3DLIGHT_SPOT, Theta=0.5, Phi=4.0)):
        with pytest.raises(InvalidCallError):
            device.SetLight(3, bad)
    device.SetLight(3, _light(Type=D3DLIGHT_DIRECTIONAL, Range=-1.0))


def test_material(device):
    m = device.GetMaterial()
    assert (m.Diffuse.r, m.Power) == (0.0, 0.0)
    device.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.5, 0.25, 1, 1), Power=8.0))
    m = device.GetMaterial()
    assert (m.Diffuse.r, m.Diffuse.g, m.Power) == (0.5, 0.25, 8.0)
    with pytest.raises(InvalidCallError):
        device.SetMaterial(None)


def test_clip_status_and_npatch(device):
    device.SetClipStatus(D3DCLIPSTATUS9(ClipUnion=3, ClipIntersection=1))
    cs = device.GetClipStatus()
    assert (cs.ClipUnion, cs.ClipIntersection) == (3, 1)
    assert device.GetNPatchMode() == 0.0
    device.SetNPatchMode(2.5)
    assert device.GetNPatchMode() == 2.5


def test_textures(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for sampler in (0, 15, 256, 257, 260):
        device.SetTexture(sampler, tex)
        got = device.GetTexture(sampler)
        assert got is tex
        got.Release()
        device.SetTexture(sampler, None)
        assert device.GetTexture(sampler) is None
    with pytest.raises(InvalidCallError):
        device.SetTexture(16, tex)
    scratch = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SCRATCH)
    with pytest.raises(InvalidCallError):
        device.SetTexture(0, scratch)
    with pytest.raises(InvalidCallError):
        device.SetTexture(0, device.CreateVertexBuffer(16, 0, 0, D3DPOOL_MANAGED))


def test_fvf_and_declaration(device):
    assert device.GetFVF() == 0 and device.GetVertexDeclaration() is None
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    assert device.GetFVF() == 0x42
    decl = device.GetVertexDeclaration()
    assert decl.refcount == 1 and decl.fvf_source == 0x42 and device.refcount == 2
    again = device.GetVertexDeclaration()
    assert again is decl and decl.refcount == 2
    assert [(e.Stream, e.Offset, e.Type, e.Usage) for e in decl.GetDeclaration()] == \
        [(0, 0, 2, 0), (0, 12, 4, 10), (0xFF, 0, 17, 0)]
    decl.Release()
    assert decl.Release() == 0 and not decl._freed and device.refcount == 1
    assert device.SetFVF(0) == D3D_OK and device.GetFVF() == 0x42
    own = device.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, 0, 0),
                                          D3DDECL_END()])
    device.SetVertexDeclaration(own)
    assert device.GetFVF() == 0
    got = device.GetVertexDeclaration()
    assert got is own and own.refcount == 2
    got.Release()


def test_streams(device):
    vb = device.CreateVertexBuffer(256, 0, 0, D3DPOOL_MANAGED)
    assert device.GetStreamSource(0) == (None, 0, 0)
    device.SetStreamSource(15, vb, 16, 20)
    got = device.GetStreamSource(15)
    assert got == (vb, 16, 20) and vb.refcount == 2
    vb.Release()
    device.SetStreamSource(15, None, 0, 0)
    assert device.GetStreamSource(15) == (None, 16, 20)         # offset and stride kept
    for args in ((16, vb, 0, 12), (0, vb, 0, 512), (0, vb, 2, 12)):
        with pytest.raises(InvalidCallError):
            device.SetStreamSource(*args)
    assert device.GetStreamSourceFreq(1) == 1
    device.SetStreamSourceFreq(0, D3DSTREAMSOURCE_INDEXEDDATA | 4)
    device.SetStreamSourceFreq(1, D3DSTREAMSOURCE_INSTANCEDATA | 1)
    assert device.GetStreamSourceFreq(0) == 0x40000004
    assert device.GetStreamSourceFreq(1) == 0x80000001
    for args in ((0, D3DSTREAMSOURCE_INSTANCEDATA | 1), (1, 0), (1, 0xC0000001),
                 (16, 1)):
        with pytest.raises(InvalidCallError):
            device.SetStreamSourceFreq(*args)


def test_indices_and_shaders(device):
    ib = device.CreateIndexBuffer(64, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    device.SetIndices(ib)
    got = device.GetIndices()
    assert got is ib
    got.Release()
    device.SetIndices(None)
    assert device.GetIndices() is None
    vs = device.CreateVertexShader(np.array([0xFFFE0200, 0x0000FFFF], np.uint32))
    ps = device.CreatePixelShader(np.array([0xFFFF0200, 0x0000FFFF], np.uint32))
    device.SetVertexShader(vs)
    device.SetPixelShader(ps)
    assert device.GetVertexShader() is vs and device.GetPixelShader() is ps
    with pytest.raises(InvalidCallError):
        device.SetVertexShader(ps)
    with pytest.raises(InvalidCallError):
        device.SetPixelShader(vs)


def test_shader_constants(device):
    assert device.GetVertexShaderConstantF(255, 1) == [0.0, 0.0, 0.0, 0.0]
    device.SetVertexShaderConstantF(254, [1.5, 2, 3, 4, 5, 6, 7, 8], 2)
    assert device.GetVertexShaderConstantF(254, 2) == [1.5, 2, 3, 4, 5, 6, 7, 8]
    with pytest.raises(InvalidCallError):
        device.SetVertexShaderConstantF(255, [0] * 8, 2)
    with pytest.raises(InvalidCallError):
        device.SetVertexShaderConstantF(0, [0] * 3, 1)
    device.SetPixelShaderConstantF(223, np.ones(4, np.float32), 1)
    assert device.GetPixelShaderConstantF(223, 1) == [1.0] * 4
    with pytest.raises(InvalidCallError):
        device.SetPixelShaderConstantF(224, [0] * 4, 1)
    device.SetVertexShaderConstantI(15, [1, -2, 3, 4], 1)
    assert device.GetVertexShaderConstantI(15, 1) == [1, -2, 3, 4]
    with pytest.raises(InvalidCallError):
        device.SetPixelShaderConstantI(16, [0] * 4, 1)
    device.SetPixelShaderConstantB(14, [5, 0], 2)
    assert device.GetPixelShaderConstantB(14, 2) == [1, 0]
    with pytest.raises(InvalidCallError):
        device.GetVertexShaderConstantB(10, 7)


def test_software_vertex_processing_constants(make_device):
    sw = make_device(flags=D3DCREATE_SOFTWARE_VERTEXPROCESSING)
    sw.SetVertexShaderConstantF(8191, [1, 2, 3, 4], 1)
    assert sw.GetVertexShaderConstantF(8191, 1) == [1, 2, 3, 4]
    assert sw.GetSoftwareVertexProcessing() == 1
    with pytest.raises(InvalidCallError):
        sw.SetSoftwareVertexProcessing(False)
    mixed = make_device(flags=D3DCREATE_MIXED_VERTEXPROCESSING)
    assert mixed.GetSoftwareVertexProcessing() == 0
    mixed.SetVertexShaderConstantF(256, [0] * 4, 1)     # Windows: 8192 in either mode
    mixed.SetSoftwareVertexProcessing(True)
    assert mixed.GetSoftwareVertexProcessing() == 1
    mixed.SetVertexShaderConstantF(8191, [0] * 4, 1)
    with pytest.raises(InvalidCallError):
        mixed.SetVertexShaderConstantF(8192, [0] * 4, 1)


def test_targets(device):
    with pytest.raises(NotFoundError):
        device.GetRenderTarget(1)
    with pytest.raises(InvalidCallError):
        device.GetRenderTarget(4)
    with pytest.raises(InvalidCallError):
        device.SetRenderTarget(0, None)
    ds = device.GetDepthStencilSurface()
    with pytest.raises(InvalidCallError):
        device.SetRenderTarget(0, ds)
    device.SetDepthStencilSurface(None)
    with pytest.raises(NotFoundError):
        device.GetDepthStencilSurface()
    bb = device.GetBackBuffer(0, 0, 0)
    with pytest.raises(InvalidCallError):
        device.SetDepthStencilSurface(bb)
    device.SetDepthStencilSurface(ds)
    ds.Release()
    bb.Release()


def test_set_render_target_resets_viewport_and_scissor(device):
    rt = device.CreateRenderTarget(20, 10, D3DFMT_A8R8G8B8, 0, 0, True)
    device.SetViewport(D3DVIEWPORT9(1, 2, 3, 4, 0.25, 0.5))
    device.SetScissorRect(RECT(1, 1, 2, 2))
    device.SetRenderTarget(1, rt)
    assert device.GetViewport().Width == 3
    device.BeginStateBlock()
    device.SetRenderTarget(0, rt)
    sb = device.EndStateBlock()
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ) == (0, 0, 20, 10, 0.0, 1.0)
    r = device.GetScissorRect()
    assert (r.left, r.top, r.right, r.bottom) == (0, 0, 20, 10)
    assert sb._recording.values == {}
