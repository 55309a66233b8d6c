"""Reset's failure rules, DEVICENOTRESET, state reset, and lost devices."""

from __future__ import annotations

import numpy as np
import pytest

from device_test_helpers import present_params
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import DeviceLostError, InvalidCallError, NotFoundError
from pyd3d9.structs import D3DPRESENT_PARAMETERS, D3DVIEWPORT9


def test_reset_recreates_and_resets_state(device):
    old_bb = device.GetBackBuffer(0, 0, 0)
    old_bb.Release()
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    device.SetViewport(D3DVIEWPORT9(1, 1, 5, 5, 0.0, 1.0))
    vs = device.CreateVertexShader(np.array([0xFFFE0200, 0x0000FFFF], np.uint32))
    device.SetVertexShader(vs)
    tex = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    device.SetTexture(0, tex)
    device.BeginStateBlock()
    device.BeginScene()
    pp = D3DPRESENT_PARAMETERS(Windowed=1, SwapEffect=D3DSWAPEFFECT_DISCARD, BackBufferWidth=32,
                               BackBufferHeight=16)
    assert device.Reset(pp) == D3D_OK
    assert (pp.BackBufferFormat, pp.BackBufferCount) == (D3DFMT_X8R8G8B8, 1)
    assert device.TestCooperativeLevel() == D3D_OK
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CCW
    assert device.GetRenderState(D3DRS_ZENABLE) == 0
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height) == (0, 0, 32, 16)
    assert device.GetVertexShader() is None and device.GetTexture(0) is None
    bb = device.GetBackBuffer(0, 0, 0)
    assert bb is not old_bb and old_bb._freed
    assert (bb.GetDesc().Width, bb.GetDesc().Format) == (32, D3DFMT_X8R8G8B8)
    bb.Release()
    with pytest.raises(NotFoundError):
        device.GetDepthStencilSurface()
    with pytest.raises(InvalidCallError):
        device.EndStateBlock()              # Reset ended the recording
    device.BeginScene()                     # and the scene
    device.EndScene()
    assert vs.GetFunction()                 # shaders survive Reset
    vs.Release()
    tex.Release()


@pytest.mark.parametrize("make", [
    lambda d: d.CreateTexture(4, 4, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT),
    lambda d: d.CreateVertexBuffer(64, 0, 0, D3DPOOL_DEFAULT),
    lambda d: d.CreateIndexBuffer(64, 0, D3DFMT_INDEX16, D3DPOOL_DEFAULT),
    lambda d: d.CreateRenderTarget(4, 4, D3DFMT_A8R8G8B8, 0, 0, False),
    lambda d: d.CreateDepthStencilSurface(4, 4, D3DFMT_D16, 0, 0, False),
    lambda d: d.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT),
    lambda d: d.GetBackBuffer(0, 0, 0),
    lambda d: d.GetDepthStencilSurface(),
    lambda d: d.GetSwapChain(0),
    lambda d: d.CreateAdditionalSwapChain(present_params()),
], ids=["texture", "vb", "ib", "rt", "ds", "offscreen", "backbuffer", "autodepth", "swapchain",
        "extra-swapchain"])
def test_reset_refused_while_default_resources_live(device, make):
    obj = make(device)
    with pytest.raises(InvalidCallError):
        device.Reset(present_params())
    assert device.TestCooperativeLevel() == D3DERR_DEVICENOTRESET
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0)     # does nothing, succeeds
    obj.Release()
    assert device.Reset(present_params()) == D3D_OK
    assert device.TestCooperativeLevel() == D3D_OK


@pytest.mark.parametrize("pool", [D3DPOOL_MANAGED, D3DPOOL_SYSTEMMEM, D3DPOOL_SCRATCH])
def test_reset_allowed_with_other_pools(device, pool):
    tex = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, pool)
    sb = device.CreateStateBlock(D3DSBT_ALL)
    assert device.Reset(present_params()) == D3D_OK
    tex.Release()
    sb.Release()


def test_reset_bad_parameters_leave_device_notreset(device):
    with pytest.raises(InvalidCallError):
        device.Reset(present_params(SwapEffect=7))
    assert device.TestCooperativeLevel() == D3DERR_DEVICENOTRESET
    with pytest.raises(DeviceLostError):
        device.Present(None, None, None, None)
    pp = present_params(EnableAutoDepthStencil=0)
    assert device.Reset(pp) == D3D_OK
    assert device.GetRenderState(D3DRS_ZENABLE) == 0


def test_lost_device_hook(device):
    device._test_set_lost(True)
    assert device.TestCooperativeLevel() == D3DERR_DEVICELOST
    with pytest.raises(DeviceLostError) as e:
        device.Present(None, None, None, None)
    assert e.value.hresult == D3DERR_DEVICELOST
    with pytest.raises(DeviceLostError):
        device.Reset(present_params())
    bb = device.GetBackBuffer(0, 0, 0)
    assert device.Clear(0, None, D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0) == D3D_OK
    lr = bb.LockRect(None, 0)
    assert not np.array(lr.pBits).any()
    bb.UnlockRect()
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CW
    assert device.AddRef() == 3 and device.Release() == 2
    device._test_set_lost(False)
    assert device.TestCooperativeLevel() == D3DERR_DEVICENOTRESET
    with pytest.raises(InvalidCallError):
        device.Reset(present_params())          # the back buffer reference is alive
    bb.Release()
    assert device.Reset(present_params()) == D3D_OK
    assert device.TestCooperativeLevel() == D3D_OK
    assert device.Present(None, None, None, None) == D3D_OK


def test_additional_swap_chain(device):
    pp = present_params(BackBufferWidth=0, BackBufferHeight=0, BackBufferFormat=D3DFMT_UNKNOWN,
                        EnableAutoDepthStencil=0)
    chain = device.CreateAdditionalSwapChain(pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat) == (640, 480, 22)
    assert chain.refcount == 1 and device.refcount == 2
    bb = chain.GetBackBuffer(0, 0)
    assert bb.GetDesc().Width == 640 and device.refcount == 3
    bb.Release()
    assert chain.Present(None, None, None, None, 0) == D3D_OK
    assert chain.Release() == 0 and device.refcount == 1
    with pytest.raises(InvalidCallError):
        device.CreateAdditionalSwapChain(present_params(Windowed=0, BackBufferWidth=640,
                                                        BackBufferHeight=480,
                                                        BackBufferFormat=D3DFMT_X8R8G8B8))
    assert device.GetNumberOfSwapChains() == 1
    with pytest.raises(InvalidCallError):
        device.GetSwapChain(1)
