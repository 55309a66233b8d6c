"""Surfaces: memory layout, LockRect rules, descriptions, containers, implicit surfaces."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, E_NOINTERFACE, D3DError
from pyd3d9.runtime.surface9 import (create_depth_stencil_surface, create_implicit_surface,
                                     create_offscreen_plain_surface, create_render_target)
from pyd3d9.runtime.texture9 import create_texture
from pyd3d9.structs import RECT


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


@pytest.mark.parametrize("fmt,width,pitch,rows", [
    (D3DFMT_A8R8G8B8, 13, 52, 7), (D3DFMT_R8G8B8, 13, 39, 7), (D3DFMT_R5G6B5, 13, 26, 7),
    (D3DFMT_L8, 13, 13, 7), (D3DFMT_A16B16G16R16F, 13, 104, 7), (D3DFMT_A32B32G32R32F, 3, 48, 7),
    (D3DFMT_DXT1, 13, 32, 2), (D3DFMT_DXT5, 13, 64, 2), (D3DFMT_DXT3, 4, 16, 2),
])
def test_pitch_and_rows_per_format(dev, fmt, width, pitch, rows):
    s = create_offscreen_plain_surface(dev, width, 7, fmt, D3DPOOL_SCRATCH)
    lr = s.LockRect(None, 0)
    assert lr.Pitch == pitch
    assert lr.pBits.shape == (rows, pitch)
    assert lr.pBits.dtype == np.uint8
    s.UnlockRect()


def test_bytes_written_through_lock_read_back_and_alias_memory(dev):
    s = create_offscreen_plain_surface(dev, 4, 2, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    lr = s.LockRect(None, 0)
    lr.pBits[1, 4:8] = [1, 2, 3, 4]          # pixel (1, 1) = B, G, R, A
    s.UnlockRect()
    assert s.memory.bits[1, 4:8].tolist() == [1, 2, 3, 4]
    lr = s.LockRect(None, D3DLOCK_READONLY)
    assert lr.pBits[1, 4:8].tolist() == [1, 2, 3, 4]
    with pytest.raises(ValueError):
        lr.pBits[0, 0] = 9                   # READONLY gives a read-only view
    s.UnlockRect()
    rgba = s.to_rgba()
    assert rgba[1, 1].tolist() == pytest.approx([3 / 255, 2 / 255, 1 / 255, 4 / 255])


def test_sub_rect_lock_starts_at_the_rect(dev):
    s = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)
    lr = s.LockRect(RECT(left=2, top=3, right=5, bottom=7), 0)
    assert lr.Pitch == 32
    assert lr.pBits.shape == (4, 32 - 8)
    lr.pBits[0, 0:4] = [9, 8, 7, 6]
    s.UnlockRect()
    assert s.memory.bits[3, 8:12].tolist() == [9, 8, 7, 6]
    # a 4-tuple is accepted as well
    assert s.LockRect((0, 0, 8, 8), 0).pBits.shape == (8, 32)
    s.UnlockRect()


def test_dxt_rect_lock_is_in_blocks_and_4_aligned(dev):
    s = create_offscreen_plain_surface(dev, 16, 16, D3DFMT_DXT1, D3DPOOL_SYSTEMMEM)
    lr = s.LockRect((4, 8, 12, 16), 0)
    assert lr.Pitch == 32 and lr.pBits.shape == (2, 24)
    s.UnlockRect()
    assert hr(s.LockRect, (2, 0, 8, 8), 0) == D3DERR_INVALIDCALL
    assert hr(s.LockRect, (0, 0, 6, 8), 0) == D3DERR_INVALIDCALL
    assert not s._locked
    t = create_texture(dev, 6, 6, 1, 0, D3DFMT_DXT1, D3DPOOL_MANAGED)
    assert t.LockRect(0, (4, 4, 6, 6), 0).pBits.shape == (1, 8)   # the edge ends a block
    t.UnlockRect(0)


@pytest.mark.parametrize("rect", [(4, 0, 2, 4), (0, 4, 4, 2), (-1, 0, 4, 4), (0, -1, 4, 4),
                                  (0, 0, 9, 4), (0, 0, 4, 9), (9, 0, 10, 4), ("a", 0, 1, 1),
                                  (0, 0, 1)])
def test_bad_lock_rects(dev, rect):
    s = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(s.LockRect, rect, 0) == D3DERR_INVALIDCALL
    assert s._locked is False


def test_empty_rect_locks_are_refused(dev):
    s = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(s.LockRect, (3, 3, 3, 5), 0) == D3DERR_INVALIDCALL
    assert s._locked is False
    assert s.LockRect((3, 3, 4, 5), 0).pBits.shape == (2, 20)
    s.UnlockRect()


def test_double_lock_and_unlock_without_lock(dev):
    s = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(s.UnlockRect) == D3DERR_INVALIDCALL      # spec §12.17: not a texture level
    s.LockRect(None, 0)
    assert hr(s.LockRect, None, 0) == D3DERR_INVALIDCALL
    assert s.UnlockRect() == 0
    assert hr(s.UnlockRect) == D3DERR_INVALIDCALL


def test_lock_flags(dev):
    s = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(s.LockRect, None, D3DLOCK_NOOVERWRITE) == D3DERR_INVALIDCALL
    assert hr(s.LockRect, None, 0x1) == D3DERR_INVALIDCALL
    with pytest.warns(UserWarning, match="DISCARD"):
        s.LockRect(None, D3DLOCK_DISCARD)             # static surface: ignored, warned
    s.UnlockRect()
    s.LockRect(None, D3DLOCK_NOSYSLOCK | D3DLOCK_DONOTWAIT | D3DLOCK_NO_DIRTY_UPDATE)
    s.UnlockRect()
    t = create_texture(dev, 8, 8, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    t.LockRect(0, None, D3DLOCK_DISCARD)
    t.UnlockRect(0)
    assert hr(t.LockRect, 0, None, D3DLOCK_DISCARD | D3DLOCK_READONLY) == D3DERR_INVALIDCALL


def test_lockability_rules(dev):
    assert hr(create_render_target(dev, 8, 8, D3DFMT_A8R8G8B8, 0, 0, 0).LockRect, None, 0) \
        == D3DERR_INVALIDCALL
    rt = create_render_target(dev, 8, 8, D3DFMT_A8R8G8B8, 0, 0, 1)
    rt.LockRect(None, 0)
    rt.UnlockRect()
    for fmt, pitch in ((D3DFMT_D24S8, None), (D3DFMT_D16, None), (D3DFMT_D16_LOCKABLE, 16),
                       (D3DFMT_D32F_LOCKABLE, 32)):
        ds = create_depth_stencil_surface(dev, 8, 8, fmt, 0, 0, 0)
        if pitch:
            assert ds.LockRect(None, 0).Pitch == pitch
            ds.UnlockRect()
        else:
            with pytest.raises(D3DError, match="lockable depth"):
                ds.LockRect(None, 0)
    tex = create_texture(dev, 8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    with pytest.raises(D3DError, match="DYNAMIC"):
        tex.LockRect(0, None, 0)
    off = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    off.LockRect(None, 0)
    off.UnlockRect()


def test_desc_fields(dev):
    rt = create_render_target(dev, 20, 10, D3DFMT_X8R8G8B8, 0, 0, 0)
    d = rt.GetDesc()
    assert (d.Format, d.Type, d.Usage, d.Pool, d.MultiSampleType, d.MultiSampleQuality,
            d.Width, d.Height) == (D3DFMT_X8R8G8B8, D3DRTYPE_SURFACE, D3DUSAGE_RENDERTARGET,
                                   D3DPOOL_DEFAULT, 0, 0, 20, 10)
    ds = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D24S8, 0, 0, 1)
    assert (ds.GetDesc().Usage, ds.GetDesc().Format) == (D3DUSAGE_DEPTHSTENCIL, D3DFMT_D24S8)
    off = create_offscreen_plain_surface(dev, 3, 5, D3DFMT_L8, D3DPOOL_SCRATCH)
    assert (off.GetDesc().Pool, off.GetDesc().Usage, off.GetType()) == (D3DPOOL_SCRATCH, 0, D3DRTYPE_SURFACE)


def test_creation_errors(dev):
    assert hr(create_render_target, dev, 0, 8, D3DFMT_A8R8G8B8, 0, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_render_target, dev, 8, dev._caps.MaxTextureHeight + 1, D3DFMT_A8R8G8B8, 0, 0, 0) \
        == D3DERR_INVALIDCALL
    assert hr(create_render_target, dev, 8, 8, D3DFMT_DXT1, 0, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_render_target, dev, 8, 8, D3DFMT_D24S8, 0, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_render_target, dev, 8, 8, D3DFMT_A8R8G8B8, 4, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_render_target, dev, 8, 8, D3DFMT_A8R8G8B8, 0, 1, 0) == D3DERR_INVALIDCALL
    assert hr(create_depth_stencil_surface, dev, 8, 8, D3DFMT_A8R8G8B8, 0, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_depth_stencil_surface, dev, 8, 8, D3DFMT_D32_LOCKABLE, 0, 0, 0) == D3DERR_INVALIDCALL
    assert hr(create_offscreen_plain_surface, dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED) \
        == D3DERR_INVALIDCALL
    assert hr(create_offscreen_plain_surface, dev, 8, 8, D3DFMT_A8R8G8B8, 7) == D3DERR_INVALIDCALL
    assert hr(create_offscreen_plain_surface, dev, 6, 8, D3DFMT_DXT1, D3DPOOL_SYSTEMMEM) \
        == D3DERR_INVALIDCALL
    assert hr(create_offscreen_plain_surface, dev, 8, 8, D3DFMT_P8, D3DPOOL_SYSTEMMEM) \
        == D3DERR_INVALIDCALL
    # SCRATCH: any surface format and size
    assert create_offscreen_plain_surface(dev, 6, 8, D3DFMT_DXT1, D3DPOOL_SCRATCH).GetDesc().Width == 6
    assert create_offscreen_plain_surface(dev, 8, 8, D3DFMT_P8, D3DPOOL_SCRATCH).GetDesc().Format == D3DFMT_P8
    assert hr(create_offscreen_plain_surface, dev, 8, 8, D3DFMT_INDEX16, D3DPOOL_SCRATCH) \
        == D3DERR_INVALIDCALL
    assert dev.refcount == 3 and len(dev.children) == 2     # failures leave nothing behind


def test_refcounts_and_container_of_standalone_surface(dev):
    rt = create_render_target(dev, 8, 8, D3DFMT_A8R8G8B8, 0, 0, 0)
    assert (rt.refcount, dev.refcount) == (1, 2)
    assert rt.GetDevice() is dev and dev.refcount == 3
    dev.Release()
    assert rt.GetContainer("IID_IDirect3DDevice9") is dev and dev.refcount == 3
    dev.Release()
    assert hr(rt.GetContainer, "IID_IDirect3DTexture9") == E_NOINTERFACE
    assert rt.QueryInterface("IID_IDirect3DResource9") is rt and rt.refcount == 2
    assert rt.Release() == 1 and rt.Release() == 0
    assert dev.refcount == 1 and dev.children == []
    assert hr(rt.LockRect, None, 0) == D3DERR_INVALIDCALL      # released object


def test_implicit_surface_lends_its_count(dev):
    bb = create_implicit_surface(dev, 16, 8, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET)
    assert (bb.refcount, dev.refcount) == (0, 1)
    assert bb.AddRef() == 1 and dev.refcount == 2
    assert bb.Release() == 0 and dev.refcount == 1
    assert not bb._freed and bb.GetDesc().Width == 16            # not freed at 0
    with pytest.raises(D3DError, match="not created lockable"):
        bb.LockRect(None, 0)
    lockable = create_implicit_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DUSAGE_RENDERTARGET, lockable=True)
    lockable.LockRect(None, 0)
    lockable.UnlockRect()
    ds = create_implicit_surface(dev, 4, 4, D3DFMT_D16_LOCKABLE, D3DUSAGE_DEPTHSTENCIL)
    assert ds.LockRect(None, 0).Pitch == 8
    ds.UnlockRect()
    bb._destroy_implicit()
    assert bb not in dev.children


def test_getdc_round_trip(dev):
    s = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)
    dc = s.GetDC()
    assert hr(s.LockRect, None, 0) == D3DERR_INVALIDCALL
    dc.draw.point((1, 2), fill=(255, 0, 0))
    s.ReleaseDC(dc)
    assert s.memory.bits[2, 4:8].tolist() == [0, 0, 255, 255]
    assert hr(s.ReleaseDC, dc) == D3DERR_INVALIDCALL
    l8 = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_L8, D3DPOOL_SYSTEMMEM)
    assert hr(l8.GetDC) == D3DERR_INVALIDCALL


def test_save_png(dev, tmp_path):
    from PIL import Image
    s = create_offscreen_plain_surface(dev, 3, 2, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    s.memory.bits[0, 4:8] = [10, 20, 30, 40]
    s.save_png(tmp_path / "s.png")
    img = Image.open(tmp_path / "s.png")
    assert img.mode == "RGBA" and img.size == (3, 2)
    assert img.getpixel((1, 0)) == (30, 20, 10, 40)


def test_locked_context_managers(dev):
    from pyd3d9.runtime.buffer9 import create_vertex_buffer
    from pyd3d9.runtime.texture9 import create_cube_texture
    from pyd3d9.runtime.volumetexture9 import create_volume_texture
    s = create_offscreen_plain_surface(dev, 2, 2, D3DFMT_L8, D3DPOOL_SYSTEMMEM)
    with s.locked() as lr:
        lr.pBits[1, 1] = 5
        assert s._locked
    assert not s._locked and s.memory.bits[1, 1] == 5
    with pytest.raises(ZeroDivisionError):
        with s.locked((0, 0, 1, 1), 0):
            1 / 0
    assert not s._locked                                   # unlocked on the way out
    t = create_texture(dev, 4, 4, 0, 0, D3DFMT_L8, D3DPOOL_MANAGED)
    with t.locked(1) as lr:
        lr.pBits[0, 1] = 6
    assert t.memory.levels[0][1].bits[0, 1] == 6 and not t._locked
    c = create_cube_texture(dev, 2, 1, 0, D3DFMT_L8, D3DPOOL_MANAGED)
    with c.locked(4) as lr:
        lr.pBits[1, 0] = 7
    assert c.memory.levels[4][0].bits[1, 0] == 7
    v = create_volume_texture(dev, 2, 2, 2, 1, 0, D3DFMT_L8, D3DPOOL_MANAGED)
    with v.locked(0, (0, 0, 1, 1, 1, 2)) as lb:
        lb.pBits[0, 0, 0] = 8
    assert v.memory.levels[0][0].bits[1, 0, 0] == 8
    with v.GetVolumeLevel(0).locked() as lb:
        assert lb.pBits.shape == (2, 2, 2)
    vb = create_vertex_buffer(dev, 8, 0, 0, D3DPOOL_MANAGED)
    with vb.locked(4) as data:
        data[:] = 9
    assert vb.memory.bits.tolist() == [0] * 4 + [9] * 4 and not vb._locked
