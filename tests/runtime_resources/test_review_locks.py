"""The lock rules through the real devices: UnlockRect of a never-locked object
(spec §12.17), and failing locks that must leave the lock state and the bytes unchanged."""

import warnings

import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DError
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.structs import D3DBOX, D3DPRESENT_PARAMETERS, RECT


@pytest.fixture(params=[D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def device(request):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(BackBufferWidth=8, BackBufferHeight=4, BackBufferFormat=D3DFMT_X8R8G8B8,
                               SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1, EnableAutoDepthStencil=1,
                               AutoDepthStencilFormat=D3DFMT_D16_LOCKABLE,
                               Flags=D3DPRESENTFLAG_LOCKABLE_BACKBUFFER)
    dev = d3d.CreateDevice(0, request.param, None, D3DCREATE_HARDWARE_VERTEXPROCESSING, pp)
    yield dev
    dev.Release()


def _hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult, str(e.value)


def test_unlock_never_locked_is_ok_only_for_2d_texture_levels(device):
    tex = device.CreateTexture(8, 8, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    level = tex.GetSurfaceLevel(1)
    assert tex.UnlockRect(0) == D3D_OK
    assert tex.UnlockRect(1) == D3D_OK
    assert level.UnlockRect() == D3D_OK
    cube = device.CreateCubeTexture(4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vol = device.CreateVolumeTexture(4, 4, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    off = device.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    rt = device.CreateRenderTarget(4, 4, D3DFMT_A8R8G8B8, 0, 0, True)
    vb = device.CreateVertexBuffer(16, 0, 0, D3DPOOL_MANAGED)
    ib = device.CreateIndexBuffer(16, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    ds = device.GetDepthStencilSurface()
    face = cube.GetCubeMapSurface(D3DCUBEMAP_FACE_NEGATIVE_Y, 0)
    refused = [lambda: cube.UnlockRect(D3DCUBEMAP_FACE_POSITIVE_X, 0), face.UnlockRect,
               lambda: vol.UnlockBox(0), off.UnlockRect, rt.UnlockRect, vb.Unlock, ib.Unlock,
               bb.UnlockRect, ds.UnlockRect]
    for call in refused:
        hr, msg = _hr(call)
        assert hr == D3DERR_INVALIDCALL and "not locked" in msg
    # a second UnlockRect after a real lock of a texture level is again D3D_OK
    tex.LockRect(0, None, 0)
    assert tex.UnlockRect(0) == D3D_OK and tex.UnlockRect(0) == D3D_OK
    for obj in (level, face, bb, ds, tex, cube, vol, off, rt, vb, ib):
        obj.Release()


def test_failing_locks_leave_lock_state_and_bytes(device):
    off = device.CreateOffscreenPlainSurface(4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    lr = off.LockRect(None, 0)
    lr.pBits[:] = 0x5A
    off.UnlockRect()
    for args, words in (((RECT(0, 0, 5, 1), 0), "pRect"), ((RECT(3, 0, 1, 1), 0), "pRect"),
                        ((None, 0x7), "Flags"), ((None, D3DLOCK_NOOVERWRITE), "NOOVERWRITE"),
                        ((None, D3DLOCK_READONLY | D3DLOCK_DISCARD), "READONLY")):
        hr, msg = _hr(off.LockRect, *args)
        assert hr == D3DERR_INVALIDCALL and words in msg
        assert not off._locked
    held = off.LockRect(RECT(1, 1, 3, 3), D3DLOCK_READONLY)
    hr, msg = _hr(off.LockRect, None, 0)
    assert hr == D3DERR_INVALIDCALL and "already locked" in msg
    assert off._locked and held.Pitch == 16 and bytes(held.pBits[0, :8]) == b"\x5a" * 8
    assert off.UnlockRect() == D3D_OK and not off._locked
    assert bytes(off.memory.bits.tobytes()) == b"\x5a" * 64

    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_DXT1, D3DPOOL_MANAGED)
    hr, msg = _hr(tex.LockRect, 0, RECT(1, 0, 4, 4), 0)   # DXT rects are 4-aligned
    assert hr == D3DERR_INVALIDCALL and "pRect" in msg
    hr, _ = _hr(tex.LockRect, 1, None, 0)
    assert hr == D3DERR_INVALIDCALL
    assert not tex.GetSurfaceLevel(0)._locked
    tex.Release()                       # the level shares the count: one Release for both
    tex.Release()

    default = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    hr, msg = _hr(default.LockRect, 0, None, 0)
    assert hr == D3DERR_INVALIDCALL and not default.GetSurfaceLevel(0)._locked
    default.Release()
    default.Release()
    off.Release()


def test_failing_buffer_and_box_locks(device):
    vb = device.CreateVertexBuffer(64, D3DUSAGE_DYNAMIC | D3DUSAGE_WRITEONLY, 0, D3DPOOL_DEFAULT)
    for args in ((60, 8, 0), (0, 0, 0x3), (0, 0, D3DLOCK_READONLY | D3DLOCK_DISCARD), (65, 0, 0)):
        hr, _ = _hr(vb.Lock, *args)
        assert hr == D3DERR_INVALIDCALL and not vb._locked
    view = vb.Lock(0, 0, D3DLOCK_DISCARD)
    view[:] = 7
    hr, _ = _hr(vb.Lock, 0, 0, D3DLOCK_NOOVERWRITE)
    assert hr == D3DERR_INVALIDCALL and vb._locked
    vb.Unlock()
    assert vb.memory.bits.tobytes() == b"\x07" * 64
    vol = device.CreateVolumeTexture(4, 4, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    hr, msg = _hr(vol.LockBox, 0, D3DBOX(0, 0, 4, 4, 0, 3), 0)
    assert hr == D3DERR_INVALIDCALL and "pBox" in msg
    level = vol.GetVolumeLevel(0)
    assert not level._locked
    level.Release()
    for obj in (vb, vol):
        obj.Release()


def test_discard_on_a_static_buffer_warns_at_the_caller(device):
    vb = device.CreateVertexBuffer(16, 0, 0, D3DPOOL_MANAGED)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        vb.Lock(0, 0, D3DLOCK_DISCARD)
    vb.Unlock()
    assert len(caught) == 1 and caught[0].filename == __file__
    vb.Release()
