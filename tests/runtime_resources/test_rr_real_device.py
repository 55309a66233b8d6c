"""The resource calls through the real device (Direct3DCreate9 → CreateDevice) on REF and HAL."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3D_OK, D3DERR_INVALIDCALL, D3DERR_NOTAVAILABLE, E_NOINTERFACE, D3DError
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.structs import D3DPRESENT_PARAMETERS, D3DVERTEXELEMENT9


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


@pytest.fixture(params=[D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def env(request):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(BackBufferWidth=8, BackBufferHeight=4, BackBufferFormat=D3DFMT_X8R8G8B8,
                               SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1, EnableAutoDepthStencil=1,
                               AutoDepthStencilFormat=D3DFMT_D16_LOCKABLE)
    device = d3d.CreateDevice(0, request.param, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    yield d3d, device
    device.Release()
    d3d.Release()


def test_created_resources_count_on_the_device(env):
    _, dev = env
    base = dev.refcount
    t = dev.CreateTexture(16, 8, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vb = dev.CreateVertexBuffer(48, 0, D3DFVF_XYZ, D3DPOOL_MANAGED)
    assert dev.refcount == base + 2
    level = t.GetSurfaceLevel(2)
    assert (level.refcount, dev.refcount) == (2, base + 2)
    assert level.GetDesc().Width == 4 and t.GetLevelCount() == 5
    assert level.GetDevice() is dev
    dev.Release()
    level.Release()
    assert t.Release() == 0 and vb.Release() == 0 and dev.refcount == base


def test_lock_round_trip_and_errors_through_device(env):
    _, dev = env
    t = dev.CreateTexture(4, 4, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    lr = t.LockRect(0, None, D3DLOCK_DISCARD)
    lr.pBits[2, 8:12] = [1, 2, 3, 4]
    t.UnlockRect(0)
    assert t.memory.levels[0][0].bits[2, 8:12].tolist() == [1, 2, 3, 4]
    assert hr(dev.CreateTexture, 4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_DXT1, D3DPOOL_DEFAULT) \
        == D3DERR_INVALIDCALL
    t.Release()


def test_back_buffer_and_auto_depth(env):
    _, dev = env
    bb = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert hr(bb.LockRect, None, 0) == D3DERR_INVALIDCALL      # no LOCKABLE_BACKBUFFER
    assert hr(bb.UnlockRect) == D3DERR_INVALIDCALL
    ds = dev.GetDepthStencilSurface()
    assert ds.GetDesc().Format == D3DFMT_D16_LOCKABLE and ds.LockRect(None, 0).Pitch == 16
    ds.UnlockRect()
    ds.Release()
    chain = bb.GetContainer("IID_IDirect3DSwapChain9")
    assert chain is dev.GetSwapChain(0)
    chain.Release(); chain.Release()
    assert hr(bb.GetContainer, "IID_IDirect3DTexture9") == E_NOINTERFACE
    bb.Release()
    rt = dev.CreateRenderTarget(4, 4, D3DFMT_A8R8G8B8, 0, 0, False)
    assert rt.GetContainer("IID_IDirect3DDevice9") is dev
    dev.Release()
    assert rt.Release() == 0


def test_colorfill_getrendertargetdata_frontbuffer(env):
    _, dev = env
    bb = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert dev.ColorFill(bb, (2, 1, 4, 3), 0xFF102030) == D3D_OK
    sysmem = dev.CreateOffscreenPlainSurface(8, 4, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)
    dev.GetRenderTargetData(bb, sysmem)
    assert sysmem.memory.bits[1, 8:16].tolist() == [0x30, 0x20, 0x10, 0xFF] * 2
    assert sysmem.memory.bits[0].sum() == 0
    dev.Present(None, None, None, None)
    front = dev.CreateOffscreenPlainSurface(8, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dev.GetFrontBufferData(0, front)
    assert front.memory.bits[2, 12:16].tolist() == [0x30, 0x20, 0x10, 0xFF]
    assert hr(dev.GetFrontBufferData, 0, sysmem) == D3DERR_INVALIDCALL        # not A8R8G8B8
    for obj in (front, sysmem, bb):
        obj.Release()


def test_stretch_and_update_through_device(env):
    _, dev = env
    src = dev.CreateOffscreenPlainSurface(2, 1, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    src.LockRect(None, 0).pBits[0] = [0, 0, 0, 255, 255, 255, 255, 255]
    src.UnlockRect()
    plain = dev.CreateOffscreenPlainSurface(2, 1, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    dev.UpdateSurface(src, None, plain, None)
    rt = dev.CreateRenderTarget(4, 1, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, True)
    dev.StretchRect(plain, None, rt, None, D3DTEXF_LINEAR)
    assert rt.LockRect(None, D3DLOCK_READONLY).pBits[0, ::4].tolist() == [0, 64, 191, 255]
    rt.UnlockRect()
    stex = dev.CreateTexture(4, 4, 0, 0, D3DFMT_L8, D3DPOOL_SYSTEMMEM)
    stex.LockRect(2, None, 0).pBits[0, 0] = 42
    stex.UnlockRect(2)
    dtex = dev.CreateTexture(4, 4, 0, 0, D3DFMT_L8, D3DPOOL_DEFAULT)
    dev.UpdateTexture(stex, dtex)
    assert dtex.memory.levels[0][2].bits.tolist() == [[42]]
    a = dev.CreateDepthStencilSurface(8, 4, D3DFMT_D24S8, 0, 0, False)
    dev.BeginScene()
    assert hr(dev.StretchRect, a, None, a, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    dev.EndScene()
    for obj in (a, dtex, stex, rt, plain, src):
        obj.Release()


def test_declarations_shaders_and_check_format(env):
    d3d, dev = env
    decl = dev.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0,
                                                          D3DDECLUSAGE_POSITION, 0), D3DDECL_END()])
    assert len(decl.GetDeclaration()) == 2
    assert hr(dev.CreateVertexDeclaration, [(0, 1, 2, 0, 0, 0), D3DDECL_END()]) == D3DERR_INVALIDCALL
    vs = dev.CreateVertexShader([0xFFFE0300, 0x0000FFFF])
    assert vs.GetFunction() == bytes.fromhex("0003feffffff0000")
    assert hr(dev.CreatePixelShader, [0xFFFE0300, 0x0000FFFF]) == D3DERR_INVALIDCALL
    devtype = dev.GetDeviceCaps().DeviceType
    assert d3d.CheckDeviceFormat(0, devtype, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET, D3DRTYPE_TEXTURE,
                                 D3DFMT_A16B16G16R16F) == D3D_OK
    assert d3d.CheckDeviceFormat(0, devtype, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET, D3DRTYPE_TEXTURE,
                                 D3DFMT_DXT1) == D3DERR_NOTAVAILABLE
    for obj in (vs, decl):
        obj.Release()


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_leak_report_names_the_resources(devtype):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(BackBufferWidth=4, BackBufferHeight=4, BackBufferFormat=D3DFMT_X8R8G8B8,
                               SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1)
    dev = d3d.CreateDevice(0, devtype, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    tex = dev.CreateTexture(16, 16, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    ib = dev.CreateIndexBuffer(6, 0, D3DFMT_INDEX16, D3DPOOL_SYSTEMMEM)
    with pytest.warns(Warning, match="still alive") as record:
        assert dev.Release() == 2
    text = str(record[0].message)
    assert "IDirect3DTexture9 16x16 A8R8G8B8 5 levels (refcount 1)" in text
    assert "IDirect3DIndexBuffer9 6 bytes INDEX16 (refcount 1)" in text
    tex.Release()
    assert ib.Release() == 0
    d3d.Release()
