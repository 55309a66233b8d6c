"""Textures (2D, cube, volume): creation rules, mip chains, levels, locks, LOD, autogen."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, E_NOINTERFACE, D3DError
from pyd3d9.runtime.texture9 import create_cube_texture, create_texture
from pyd3d9.runtime.volumetexture9 import create_volume_texture
from pyd3d9.structs import D3DBOX


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def test_full_chain_sizes_and_descs(dev):
    t = create_texture(dev, 256, 64, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert t.GetLevelCount() == 9
    sizes = [(t.GetLevelDesc(i).Width, t.GetLevelDesc(i).Height) for i in range(9)]
    assert sizes == [(256, 64), (128, 32), (64, 16), (32, 8), (16, 4), (8, 2), (4, 1), (2, 1), (1, 1)]
    d = t.GetLevelDesc(3)
    assert (d.Format, d.Type, d.Usage, d.Pool) == (D3DFMT_A8R8G8B8, D3DRTYPE_SURFACE, 0, D3DPOOL_MANAGED)
    assert t.GetType() == D3DRTYPE_TEXTURE
    assert t._nbytes == sum(w * h * 4 for w, h in sizes)
    assert t._describe_leak() == "IDirect3DTexture9 256x64 A8R8G8B8 9 levels (refcount 1)"
    assert hr(t.GetLevelDesc, 9) == D3DERR_INVALIDCALL
    assert create_texture(dev, 5, 3, 2, 0, D3DFMT_L8, D3DPOOL_SYSTEMMEM).GetLevelDesc(1).Width == 2


def test_level_objects_share_the_texture_count(dev):
    t = create_texture(dev, 16, 16, 3, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert dev.refcount == 2
    s1 = t.GetSurfaceLevel(1)
    assert t.refcount == 2 and s1.refcount == 2 and dev.refcount == 2
    assert t.GetSurfaceLevel(1) is s1 and t.refcount == 3
    assert s1.Release() == 2 and s1.Release() == 1
    assert s1.GetContainer("IID_IDirect3DTexture9") is t and t.refcount == 2
    assert s1.GetContainer("IDirect3DBaseTexture9") is t and t.refcount == 3
    t.Release(); t.Release()
    assert hr(s1.GetContainer, "IID_IDirect3DCubeTexture9") == E_NOINTERFACE
    assert s1.GetDevice() is dev and dev.refcount == 3
    dev.Release()
    assert t.Release() == 0 and dev.refcount == 1 and dev.children == []
    assert hr(s1.GetDesc) == D3DERR_INVALIDCALL          # the level died with its texture


def test_level_memory_is_the_texture_memory(dev):
    t = create_texture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    lr = t.LockRect(1, None, 0)
    assert (lr.Pitch, lr.pBits.shape) == (8, (2, 8))
    lr.pBits[1, 4:8] = [5, 6, 7, 8]
    t.UnlockRect(1)
    assert t.memory.levels[0][1].bits[1, 4:].tolist() == [5, 6, 7, 8]
    assert t.GetSurfaceLevel(1).memory is t.memory.levels[0][1]
    assert t.memory.kind == "2d" and len(t.memory.levels[0]) == 3


def test_texture_lock_state_and_unlock_rule(dev):
    t = create_texture(dev, 8, 8, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert t.UnlockRect(0) == 0                     # spec §12.17: OK for 2D texture levels
    assert t.GetSurfaceLevel(1).UnlockRect() == 0
    t.LockRect(0, None, 0)
    assert t._locked is True
    assert hr(t.LockRect, 0, None, 0) == D3DERR_INVALIDCALL
    t.LockRect(1, None, 0)                          # other levels lock independently
    t.UnlockRect(0)
    assert t._locked is True
    t.UnlockRect(1)
    assert t._locked is False


@pytest.mark.parametrize("args", [
    (0, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 0, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 5, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),            # 4 levels at most
    (8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM),
    (8, 8, 1, D3DUSAGE_DEPTHSTENCIL, D3DFMT_D24S8, D3DPOOL_DEFAULT),
    (8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_DXT1, D3DPOOL_DEFAULT),
    (8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_L8, D3DPOOL_DEFAULT),
    (8, 8, 1, D3DUSAGE_QUERY_FILTER, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 1, D3DUSAGE_DMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 2, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
    (8, 8, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM),
    (8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_P8, D3DPOOL_DEFAULT),
    (8, 8, 1, 0, D3DFMT_UYVY, D3DPOOL_MANAGED),
    (8, 8, 1, 0, D3DFMT_D16, D3DPOOL_MANAGED),
    (8, 8, 1, 0, 12345, D3DPOOL_MANAGED),
    (8, 8, 1, 0, D3DFMT_A8R8G8B8, 4),
    (8192 * 2, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED),
])
def test_create_texture_errors(dev, args):
    assert hr(create_texture, dev, *args) == D3DERR_INVALIDCALL
    assert dev.refcount == 1 and dev.children == []


def test_texture_size_limit_follows_caps(dev):
    limit = dev._caps.MaxTextureWidth
    create_texture(dev, limit, 1, 1, 0, D3DFMT_L8, D3DPOOL_SYSTEMMEM).Release()
    assert hr(create_texture, dev, limit + 1, 1, 1, 0, D3DFMT_L8, D3DPOOL_SYSTEMMEM) == D3DERR_INVALIDCALL
    # SCRATCH is not bound by the device limits or formats
    s = create_texture(dev, limit + 1, 1, 1, 0, D3DFMT_P8, D3DPOOL_SCRATCH)
    assert s.GetLevelDesc(0).Width == limit + 1


def test_pow2_caps_rule(dev):
    dev._caps.TextureCaps |= 0x2                        # POW2
    assert hr(create_texture, dev, 6, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    dev._caps.TextureCaps |= 0x100                      # + NONPOW2CONDITIONAL: one level is fine
    assert create_texture(dev, 6, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED).GetLevelCount() == 1
    assert hr(create_texture, dev, 6, 8, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL


def test_default_pool_dynamic_and_rendertarget_textures(dev):
    dyn = create_texture(dev, 8, 8, 1, D3DUSAGE_DYNAMIC, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    dyn.LockRect(0, None, 0)
    dyn.UnlockRect(0)
    rt = create_texture(dev, 8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A16B16G16R16F, D3DPOOL_DEFAULT)
    assert rt.GetSurfaceLevel(0).GetDesc().Usage == D3DUSAGE_RENDERTARGET
    assert hr(rt.LockRect, 0, None, 0) == D3DERR_INVALIDCALL


def test_lod_and_priority_only_for_managed(dev):
    m = create_texture(dev, 16, 16, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert m.SetLOD(3) == 0 and m.GetLOD() == 3 and m.memory.lod == 3
    assert m.SetLOD(99) == 3 and m.GetLOD() == 4          # clamped to the last level
    assert m.SetPriority(7) == 0 and m.SetPriority(9) == 7 and m.GetPriority() == 9
    s = create_texture(dev, 16, 16, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert s.SetLOD(2) == 0 and s.GetLOD() == 0
    assert s.SetPriority(5) == 0 and s.GetPriority() == 0
    assert m.PreLoad() is None
    assert m.GetAutoGenFilterType() == D3DTEXF_NONE          # not an autogen texture
    assert m.SetAutoGenFilterType(D3DTEXF_POINT) == 0 and m.GetAutoGenFilterType() == D3DTEXF_POINT


def test_autogen_hides_sublevels_and_regenerates(dev):
    t = create_texture(dev, 4, 2, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert t.GetLevelCount() == 1
    assert hr(t.GetSurfaceLevel, 1) == D3DERR_INVALIDCALL
    assert t.GetAutoGenFilterType() == D3DTEXF_LINEAR
    lr = t.LockRect(0, None, 0)
    lr.pBits[0] = [0, 0, 0, 0, 100, 0, 0, 0, 10, 0, 0, 0, 20, 0, 0, 0]
    lr.pBits[1] = [0, 0, 0, 0, 100, 0, 0, 0, 30, 0, 0, 0, 40, 0, 0, 0]
    t.UnlockRect(0)
    levels = t.memory.levels[0]
    assert len(levels) == 3
    assert levels[1].bits.tolist() == [[50, 0, 0, 0, 25, 0, 0, 0]]     # 2x2 box, rounded
    assert levels[2].bits.tolist() == [[38, 0, 0, 0]]                  # (50+25)/2 = 37.5 → 38
    assert t.SetAutoGenFilterType(D3DTEXF_POINT) == 0
    assert t.memory.levels[0][1].bits.tolist() == [[0, 0, 0, 0, 10, 0, 0, 0]]   # top-left texels
    t.SetAutoGenFilterType(D3DTEXF_LINEAR)
    t.GenerateMipSubLevels()
    assert levels[1].bits.tolist() == [[50, 0, 0, 0, 25, 0, 0, 0]]
    assert hr(t.SetAutoGenFilterType, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    # a write of level 0 (its generation moves, as after a lock or a draw) is picked up when
    # the samplers read memory
    top = t.GetSurfaceLevel(0).memory
    top.bits[:] = 200
    top.touch()
    assert t.memory.levels[0][2].bits.tolist() == [[200, 200, 200, 200]]


def test_cube_texture(dev):
    c = create_cube_texture(dev, 8, 0, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED)
    assert c.GetLevelCount() == 4 and c.GetType() == D3DRTYPE_CUBETEXTURE
    faces = [c.GetCubeMapSurface(f, 1) for f in range(6)]
    assert len({id(f) for f in faces}) == 6 and c.refcount == 7
    for f in faces:
        f.Release()
    lr = c.LockRect(D3DCUBEMAP_FACE_NEGATIVE_Y, 2, None, 0)
    assert (lr.Pitch, lr.pBits.shape) == (8, (2, 8))
    lr.pBits[0, 0] = 77
    assert c.memory.levels[3][2].bits[0, 0] == 77
    assert hr(c.LockRect, 3, 2, None, 0) == D3DERR_INVALIDCALL
    c.UnlockRect(3, 2)
    assert hr(c.UnlockRect, 3, 2) == D3DERR_INVALIDCALL          # spec §12.17: cube faces too
    assert hr(c.GetCubeMapSurface, 6, 0) == D3DERR_INVALIDCALL
    assert hr(c.GetCubeMapSurface, 0, 4) == D3DERR_INVALIDCALL
    assert c.GetCubeMapSurface(5, 0).GetContainer("IID_IDirect3DCubeTexture9") is c
    assert c._describe_leak() == "IDirect3DCubeTexture9 8x8 X8R8G8B8 4 levels (refcount 3)"
    assert c.AddDirtyRect(0, None) == 0
    assert hr(c.AddDirtyRect, 0, (0, 0, 9, 9)) == D3DERR_INVALIDCALL
    assert hr(create_cube_texture, dev, 0, 1, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    assert hr(create_cube_texture, dev, 8, 5, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL


def test_volume_texture(dev):
    v = create_volume_texture(dev, 8, 4, 2, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert v.GetLevelCount() == 4 and v.GetType() == D3DRTYPE_VOLUMETEXTURE
    sizes = [(d.Width, d.Height, d.Depth) for d in (v.GetLevelDesc(i) for i in range(4))]
    assert sizes == [(8, 4, 2), (4, 2, 1), (2, 1, 1), (1, 1, 1)]
    assert v.GetLevelDesc(0).Type == D3DRTYPE_VOLUME
    lb = v.LockBox(0, D3DBOX(Left=2, Top=1, Right=4, Bottom=3, Front=1, Back=2), 0)
    assert (lb.RowPitch, lb.SlicePitch, lb.pBits.shape) == (32, 128, (1, 2, 24))
    lb.pBits[0, 0, 0:4] = [1, 2, 3, 4]
    assert v.memory.levels[0][0].bits[1, 1, 8:12].tolist() == [1, 2, 3, 4]
    assert hr(v.LockBox, 0, None, 0) == D3DERR_INVALIDCALL
    v.UnlockBox(0)
    assert hr(v.UnlockBox, 0) == D3DERR_INVALIDCALL
    assert hr(v.LockBox, 0, (0, 0, 8, 4, 1, 3), 0) == D3DERR_INVALIDCALL
    vol = v.GetVolumeLevel(1)
    assert v.refcount == 2 and vol.GetContainer("IID_IDirect3DVolumeTexture9") is v
    assert vol.GetDesc().Depth == 1
    assert v._describe_leak() == "IDirect3DVolumeTexture9 8x4x2 A8R8G8B8 4 levels (refcount 3)"
    assert hr(create_volume_texture, dev, 8, 8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8,
              D3DPOOL_DEFAULT) == D3DERR_INVALIDCALL
    assert hr(create_volume_texture, dev, 8, 8, 8, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8,
              D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    limit = dev._caps.MaxVolumeExtent
    assert hr(create_volume_texture, dev, 1, 1, limit + 1, 1, 0, D3DFMT_L8, D3DPOOL_MANAGED) \
        == D3DERR_INVALIDCALL
    dxt = create_volume_texture(dev, 8, 8, 3, 1, 0, D3DFMT_DXT5, D3DPOOL_SYSTEMMEM)
    lb = dxt.LockBox(0, None, D3DLOCK_READONLY)
    assert (lb.RowPitch, lb.SlicePitch, lb.pBits.shape) == (32, 64, (3, 2, 32))
    assert not lb.pBits.flags.writeable
