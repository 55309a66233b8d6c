"""The "bad input" rule: every invalid call raises the D3D9 HRESULT with a
message naming the argument, and afterwards the device keeps working and nothing changed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from device_test_helpers import present_params
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3DError, InvalidCallError, NotAvailableError
from pyd3d9.structs import (D3DCLIPSTATUS9, D3DLIGHT9, D3DMATERIAL9, D3DVERTEXELEMENT9,
                            D3DVIEWPORT9)


def _refused(call, *args, words=()):
    """Run a call that must fail with INVALIDCALL; the message must name `words`."""
    with pytest.raises(InvalidCallError) as e:
        call(*args)
    assert e.value.hresult == D3DERR_INVALIDCALL
    for w in words:
        assert w in str(e.value)


def _state_copy(device):
    s = device._state
    return (s.rs.copy(), s.tss.copy(), s.ss.copy(), s.viewport, s.scissor, s.world.copy(),
            s.view.copy(), s.clip_planes.copy(), s.vs_const_f.copy(), s.ps_const_i.copy(),
            dict(s.lights), list(s.streams), list(s.stream_freq), dict(s.textures))


def _same(a, b):
    for x, y in zip(a, b):
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y)
        else:
            assert x == y


def test_failing_state_calls_change_nothing(device):
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    device.SetStreamSource(0, vb, 0, 12)
    before = _state_copy(device)
    _refused(device.SetRenderState, D3DRS_CULLMODE, 1.5, words=("Value", "float"))
    _refused(device.SetRenderState, D3DRS_CULLMODE, 1 << 40, words=("Value", "DWORD"))
    _refused(device.SetRenderState, "ZENABLE", 1, words=("State",))
    _refused(device.SetTextureStageState, 8, D3DTSS_COLOROP, 1, words=("Stage 8",))
    _refused(device.SetSamplerState, 16, D3DSAMP_MINFILTER, 2, words=("Sampler 16",))
    _refused(device.SetViewport, D3DVIEWPORT9(0, 0, 8, 8, 0.0, 1.5), words=("MaxZ",))
    _refused(device.SetViewport, None, words=("pViewport",))
    _refused(device.SetTransform, 1, np.eye(4), words=("State 1",))
    _refused(device.SetTransform, D3DTS_WORLD, [1, 2, 3], words=("SetTransform", "pMatrix"))
    _refused(device.SetClipPlane, 8, [0, 0, 0, 0], words=("Index 8", "MaxUserClipPlanes"))
    _refused(device.SetLight, 7, D3DLIGHT9(Type=9), words=("pLight.Type",))
    _refused(device.SetLight, 7, D3DLIGHT9(Type=D3DLIGHT_POINT, Range=-1.0), words=("Range",))
    _refused(device.SetLight, 7, D3DLIGHT9(Type=D3DLIGHT_POINT, Diffuse=(1, 2)),
             words=("SetLight", "pLight.Diffuse"))
    _refused(device.SetMaterial, D3DMATERIAL9(Ambient="red"), words=("SetMaterial", "pMaterial.Ambient"))
    _refused(device.SetStreamSource, 0, vb, 0, 1000, words=("Stride", "MaxStreamStride"))
    _refused(device.SetStreamSource, 0, vb, 2, 12, words=("OffsetInBytes",))
    _refused(device.SetStreamSourceFreq, 0, 0, words=("Setting",))
    _refused(device.SetVertexShaderConstantF, 254, [1.0] * 16, 4, words=("254..257",))
    _refused(device.SetVertexShaderConstantF, 0, [1.0] * 3, 1, words=("pConstantData",))
    _refused(device.SetPixelShaderConstantI, 15, [1] * 8, 2, words=("15..16",))
    _refused(device.SetTexture, 0, vb, words=("pTexture", "IDirect3DBaseTexture9"))
    _same(before, _state_copy(device))
    assert 7 not in device._state.lights
    got, offset, stride = device.GetStreamSource(0)
    assert (got, offset, stride, vb.refcount) == (vb, 0, 12, 2)
    got.Release()
    vb.Release()
    # and the device keeps working
    assert device.Clear(0, None, D3DCLEAR_TARGET, 0xFF00FF00, 1.0, 0) == D3D_OK
    assert device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW) == D3D_OK
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CW


def test_failing_clear_clears_nothing(device):
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF102030, 1.0, 0)
    _refused(device.Clear, 2, [(0, 0, 4, 4), (1, 2, 3)], D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0,
             words=("pRects[1]",))
    _refused(device.Clear, 3, [(0, 0, 4, 4)], D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0,
             words=("Count is 3",))
    _refused(device.Clear, 0, None, 8, 0xFFFFFFFF, 1.0, 0, words=("Flags 0x8",))
    lr = bb.LockRect(None, D3DLOCK_READONLY)
    assert bytes(lr.pBits[0, :8]) == bytes([0x30, 0x20, 0x10, 0xFF] * 2)
    assert bytes(lr.pBits[47, 252:256]) == bytes([0x30, 0x20, 0x10, 0xFF])
    bb.UnlockRect()
    bb.Release()


def test_failing_create_device_leaks_nothing(d3d, devtype):
    bad = [
        (dict(SwapEffect=9), D3DCREATE_HARDWARE_VERTEXPROCESSING),
        (dict(AutoDepthStencilFormat=D3DFMT_A8R8G8B8), D3DCREATE_HARDWARE_VERTEXPROCESSING),
        (dict(BackBufferCount=4), D3DCREATE_HARDWARE_VERTEXPROCESSING),
        (dict(), D3DCREATE_HARDWARE_VERTEXPROCESSING | D3DCREATE_SOFTWARE_VERTEXPROCESSING),
        (dict(), 0),
    ]
    for overrides, flags in bad:
        pp = present_params(**overrides)
        snapshot = dataclasses.astuple(pp)
        with pytest.raises(InvalidCallError):
            d3d.CreateDevice(0, devtype, None, flags, pp)
        assert dataclasses.astuple(pp) == snapshot              # nothing written back
        assert d3d.refcount == 1                 # no device holds the IDirect3D9
    with pytest.raises(NotAvailableError):
        d3d.CreateDevice(0, D3DDEVTYPE_SW, None, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                         present_params())
    assert d3d.refcount == 1
    device = d3d.CreateDevice(0, devtype, None, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                              present_params())
    assert d3d.refcount == 2 and device.refcount == 1
    assert device.Release() == 0 and d3d.refcount == 1


def test_failing_creation_leaves_the_device_count(device):
    calls = [
        lambda: device.CreateTexture(0, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
        lambda: device.CreateTexture(4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
        lambda: device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, pSharedHandle=1),
        lambda: device.CreateVertexBuffer(0, 0, 0, D3DPOOL_MANAGED),
        lambda: device.CreateIndexBuffer(16, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
        lambda: device.CreateRenderTarget(4, 4, D3DFMT_D24S8, 0, 0, False),
        lambda: device.CreateVertexDeclaration(
            [D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0)]),
        lambda: device.CreateVertexShader(np.array([0xFFFF0200, 0x0000FFFF], np.uint32)),
        lambda: device.CreateStateBlock(4),
    ]
    for call in calls:
        with pytest.raises(D3DError) as e:
            call()
        assert e.value.hresult == D3DERR_INVALIDCALL
        assert device.refcount == 1 and len(device._children) == 3   # swap chain, back buffer, auto depth


def test_failing_reset_changes_no_state(device):
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)
    pp = present_params(BackBufferWidth=32, SwapEffect=7)
    _refused(device.Reset, pp, words=("SwapEffect 7",))
    assert pp.BackBufferWidth == 32 and pp.SwapEffect == 7
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CW
    assert device.GetViewport().Width == 64
    assert device.TestCooperativeLevel() == D3DERR_DEVICENOTRESET
    assert device.Reset(present_params()) == D3D_OK
    assert device.TestCooperativeLevel() == D3D_OK
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CCW


def test_failing_set_render_target_keeps_viewport(device):
    device.SetViewport(D3DVIEWPORT9(1, 2, 3, 4, 0.0, 1.0))
    ds = device.GetDepthStencilSurface()
    _refused(device.SetRenderTarget, 4, None, words=("RenderTargetIndex 4",))
    _refused(device.SetRenderTarget, 0, ds, words=("pRenderTarget", "D3DUSAGE_RENDERTARGET"))
    _refused(device.SetRenderTarget, 0, None, words=("render target 0",))
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height) == (1, 2, 3, 4)
    ds.Release()


def test_objects_of_another_device_are_refused(d3d, devtype, device):
    other = d3d.CreateDevice(0, devtype, None, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                             present_params())
    tex = other.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    mine = device.CreateTexture(4, 4, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    their_bb = other.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    rt = device.CreateRenderTarget(4, 4, D3DFMT_A8R8G8B8, 0, 0, True)
    sysmem = other.CreateOffscreenPlainSurface(64, 48, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    _refused(device.SetTexture, 0, tex, words=("pTexture", "another device"))
    _refused(device.SetRenderTarget, 0, their_bb, words=("pRenderTarget", "another device"))
    _refused(device.UpdateTexture, tex, mine, words=("pSourceTexture", "another device"))
    _refused(device.StretchRect, their_bb, None, rt, None, D3DTEXF_NONE,
             words=("pSourceSurface", "another device"))
    _refused(device.ColorFill, their_bb, None, 0, words=("pSurface", "another device"))
    _refused(device.GetRenderTargetData, their_bb, sysmem, words=("another device",))
    _refused(device.GetFrontBufferData, 0, sysmem, words=("pDestSurface", "another device"))
    for obj in (tex, mine, their_bb, rt, sysmem):
        obj.Release()
    assert other.Release() == 0


def test_pure_device_returns_no_state(d3d):
    device = d3d.CreateDevice(0, D3DDEVTYPE_HAL, None,
                              D3DCREATE_HARDWARE_VERTEXPROCESSING | D3DCREATE_PUREDEVICE,
                              present_params())
    assert device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW) == D3D_OK
    _refused(device.GetRenderState, D3DRS_CULLMODE, words=("GetRenderState", "PUREDEVICE"))
    _refused(device.GetTextureStageState, 0, D3DTSS_COLOROP, words=("PUREDEVICE",))
    _refused(device.GetSamplerState, 0, D3DSAMP_MINFILTER, words=("PUREDEVICE",))
    _refused(device.SetClipStatus, D3DCLIPSTATUS9(), words=("SetClipStatus",))
    _refused(device.GetClipStatus, words=("GetClipStatus",))
    assert device._state.rs[D3DRS_CULLMODE] == D3DCULL_CW      # the state was recorded
    assert device.GetViewport().Width == 64                     # the docs restrict only those
    device.Release()
