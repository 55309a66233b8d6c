"""LockRect / LockBox with a degenerate or out-of-range rect is D3DERR_INVALIDCALL and leaves
the resource unlocked, on every lockable kind (standalone surfaces, lockable render targets,
the back buffer, texture levels, cube faces, volumes) and on both devices, created through
the public API. The invalid rects are the list of Wine's d3d8 test_lockrect_invalid (run on
Windows), scaled to a 16×16 surface: zero width or height, left > right, top > bottom, sides
before the surface and beyond it."""

from __future__ import annotations

import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.structs import D3DBOX, D3DPRESENT_PARAMETERS, RECT

SIZE = 16
VALID = [(8, 8, 12, 12), (12, 8, 16, 12), (8, 12, 12, 16), (0, 0, 16, 16), (15, 15, 16, 16)]
INVALID = [
    (8, 8, 8, 12),       # zero width
    (8, 8, 12, 8),       # zero height
    (0, 0, 0, 0),        # empty at the origin
    (12, 8, 8, 12),      # left > right
    (8, 12, 12, 8),      # top > bottom
    (-4, 8, 0, 12),      # left before the surface
    (8, -4, 12, 0),      # top before the surface
    (-8, 8, -4, 12),     # right before the surface
    (8, -8, 12, -4),     # bottom before the surface
    (8, 8, 20, 12),      # right beyond the surface
    (8, 8, 12, 20),      # bottom beyond the surface
    (20, 8, 24, 12),     # left beyond the surface
    (8, 20, 12, 24),     # top beyond the surface
]


def hr(fn, *args):
    try:
        fn(*args)
    except D3DError as e:
        return e.hresult
    return D3D_OK


@pytest.fixture(params=[D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def device(request):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(BackBufferWidth=SIZE, BackBufferHeight=SIZE,
                               BackBufferFormat=D3DFMT_A8R8G8B8, BackBufferCount=1,
                               SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1,
                               Flags=D3DPRESENTFLAG_LOCKABLE_BACKBUFFER)
    return d3d.CreateDevice(0, request.param, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)


def _surfaces(device):
    """(name, lock(rect), unlock()) for each kind of 2D lock."""
    plain = device.CreateOffscreenPlainSurface(SIZE, SIZE, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    rt = device.CreateRenderTarget(SIZE, SIZE, D3DFMT_X8R8G8B8, D3DMULTISAMPLE_NONE, 0, True)
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    tex = device.CreateTexture(SIZE, SIZE, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    dyn = device.CreateTexture(SIZE, SIZE, 1, D3DUSAGE_DYNAMIC, D3DFMT_R5G6B5, D3DPOOL_DEFAULT)
    cube = device.CreateCubeTexture(SIZE, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    level = tex.GetSurfaceLevel(0)
    face = cube.GetCubeMapSurface(D3DCUBEMAP_FACE_NEGATIVE_Z, 0)
    return [
        ("offscreen plain", lambda r: plain.LockRect(r, 0), plain.UnlockRect),
        ("lockable render target", lambda r: rt.LockRect(r, 0), rt.UnlockRect),
        ("back buffer", lambda r: bb.LockRect(r, 0), bb.UnlockRect),
        ("texture level 0", lambda r: tex.LockRect(0, r, 0), lambda: tex.UnlockRect(0)),
        ("dynamic texture", lambda r: dyn.LockRect(0, r, D3DLOCK_DISCARD), lambda: dyn.UnlockRect(0)),
        ("texture level surface", lambda r: level.LockRect(r, 0), level.UnlockRect),
        ("cube face", lambda r: cube.LockRect(D3DCUBEMAP_FACE_POSITIVE_Y, 0, r, 0),
         lambda: cube.UnlockRect(D3DCUBEMAP_FACE_POSITIVE_Y, 0)),
        ("cube face surface", lambda r: face.LockRect(r, 0), face.UnlockRect),
    ]


def test_degenerate_and_out_of_range_rects_are_refused(device):
    for name, lock, unlock in _surfaces(device):
        for rect in INVALID:
            for form in (rect, RECT(*rect)):
                assert hr(lock, form) == D3DERR_INVALIDCALL, (name, rect)
                # still unlocked: a whole-surface lock works, and only once
                lr = lock(None)
                assert lr.Pitch >= SIZE * 2, name
                assert hr(lock, None) == D3DERR_INVALIDCALL, name
                assert unlock() == D3D_OK


def test_valid_rects_lock_at_their_first_byte(device):
    for name, lock, unlock in _surfaces(device):
        for left, top, right, bottom in VALID:
            lr = lock(RECT(left, top, right, bottom))
            assert lr.pBits.shape[0] == bottom - top, (name, left, top)
            assert unlock() == D3D_OK


def test_a_refused_lock_does_not_block_update_texture(device):
    """A refused LockRect leaves no lock behind: UpdateTexture, which refuses a locked
    source (INVALIDCALL), copies the texture after the refusal."""
    src = device.CreateTexture(SIZE, SIZE, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = device.CreateTexture(SIZE, SIZE, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    src.LockRect(0, None, 0)
    assert hr(device.UpdateTexture, src, dst) == D3DERR_INVALIDCALL
    src.UnlockRect(0)
    assert hr(src.LockRect, 0, RECT(4, 4, 4, 8), 0) == D3DERR_INVALIDCALL
    assert device.UpdateTexture(src, dst) == D3D_OK


INVALID_BOXES = [
    (2, 2, 2, 6, 0, 4),      # zero width
    (2, 2, 6, 2, 0, 4),      # zero height
    (2, 2, 6, 6, 3, 3),      # zero depth
    (6, 2, 2, 6, 0, 4),      # left > right
    (2, 6, 6, 2, 0, 4),      # top > bottom
    (2, 2, 6, 6, 3, 1),      # front > back
    (-2, 2, 2, 6, 0, 4),     # left before the volume
    (2, 2, 6, 6, -1, 2),     # front before the volume
    (2, 2, 10, 6, 0, 4),     # right beyond
    (2, 2, 6, 10, 0, 4),     # bottom beyond
    (2, 2, 6, 6, 0, 5),      # back beyond
]


def test_degenerate_boxes_are_refused(device):
    vt = device.CreateVolumeTexture(8, 8, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vol = vt.GetVolumeLevel(0)
    for lock, unlock in ((lambda b: vt.LockBox(0, b, 0), lambda: vt.UnlockBox(0)),
                         (lambda b: vol.LockBox(b, 0), vol.UnlockBox)):
        for box in INVALID_BOXES:
            for form in (box, D3DBOX(Left=box[0], Top=box[1], Right=box[2], Bottom=box[3],
                                     Front=box[4], Back=box[5])):
                assert hr(lock, form) == D3DERR_INVALIDCALL, box
                lb = lock(None)                          # not left locked
                assert (lb.RowPitch, lb.SlicePitch) == (32, 256)
                assert unlock() == D3D_OK
        lb = lock((2, 2, 6, 6, 1, 3))
        assert lb.pBits.shape[:2] == (2, 4)
        assert unlock() == D3D_OK
