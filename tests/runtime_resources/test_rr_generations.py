"""Memory generations: every write path of the runtime bumps the generation of the memory it
writes (pyd3d9.memory "Generations"), and nothing else does."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.runtime import blit
from pyd3d9.runtime.surface9 import (create_depth_stencil_surface, create_offscreen_plain_surface,
                                     create_render_target)
from pyd3d9.runtime.texture9 import create_cube_texture, create_texture
from pyd3d9.runtime.volumetexture9 import create_volume_texture


def gen(obj) -> int:
    return obj.memory.generation


def test_new_memory_starts_at_generation_zero(dev):
    s = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    t = create_texture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert gen(s) == 0
    assert [m.generation for m in t.memory.levels[0]] == [0, 0, 0]


def test_a_writable_lock_bumps_at_unlock_and_a_readonly_lock_never(dev):
    s = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    lr = s.LockRect(None, 0)
    lr.pBits[0, 0] = 9
    assert gen(s) == 0                    # not while locked: the bytes may still change
    s.UnlockRect()
    assert gen(s) == 1
    s.LockRect((1, 1, 2, 2), D3DLOCK_READONLY)
    s.UnlockRect()
    assert gen(s) == 1
    s.LockRect(None, D3DLOCK_NOSYSLOCK)             # a writable lock counts as a write
    s.UnlockRect()
    assert gen(s) == 2


def test_texture_cube_and_volume_level_locks_bump_only_their_level(dev):
    t = create_texture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    t.LockRect(1, None, 0)
    t.UnlockRect(1)
    assert [m.generation for m in t.memory.levels[0]] == [0, 1, 0]
    c = create_cube_texture(dev, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    c.LockRect(3, 0, None, 0)          # -Y
    c.UnlockRect(3, 0)
    assert [face[0].generation for face in c.memory.levels] == [0, 0, 0, 1, 0, 0]
    v = create_volume_texture(dev, 4, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    v.LockBox(0, None, D3DLOCK_READONLY)
    v.UnlockBox(0)
    v.LockBox(2, None, 0)
    v.UnlockBox(2)
    assert [m.generation for m in v.memory.levels[0]] == [0, 0, 1]


def test_release_dc_bumps(dev):
    s = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)
    dc = s.GetDC()
    assert gen(s) == 0
    s.ReleaseDC(dc)
    assert gen(s) == 1


def test_copies_and_fills_bump_their_destination_only(dev):
    src = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    rt = create_render_target(dev, 4, 4, D3DFMT_A8R8G8B8, 0, 0, 0)
    blit.update_surface(src, None, rt, None)
    assert (gen(src), gen(rt)) == (0, 1)
    blit.update_surface(src, (0, 0, 0, 0), rt, None)      # an empty rect copies nothing
    assert gen(rt) == 1
    blit.get_render_target_data(rt, src)
    assert (gen(src), gen(rt)) == (1, 1)
    plain = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    blit.stretch_rect(plain, None, rt, None, D3DTEXF_NONE)             # byte copy
    assert (gen(plain), gen(rt)) == (0, 2)
    blit.stretch_rect(plain, (0, 0, 2, 2), rt, None, D3DTEXF_LINEAR)   # resampled
    assert gen(rt) == 3
    blit.color_fill(rt, (1, 1, 3, 3), 0xFF00FF00)
    assert gen(rt) == 4
    ds_a = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D24S8, 0, 0, 0)
    ds_b = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D24S8, 0, 0, 0)
    blit.stretch_rect(ds_a, None, ds_b, None, D3DTEXF_NONE)
    assert (gen(ds_a), gen(ds_b)) == (0, 1)


def test_update_texture_bumps_every_destination_level(dev):
    src = create_texture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = create_texture(dev, 2, 2, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    blit.update_texture(src, dst)
    assert [m.generation for m in dst.memory.levels[0]] == [1, 1]
    assert [m.generation for m in src.memory.levels[0]] == [0, 0, 0]


def test_generate_mip_sub_levels_bumps_the_sub_levels(dev):
    t = create_texture(dev, 4, 4, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    t.GenerateMipSubLevels()
    assert [m.generation for m in t._memory.levels[0]] == [0, 1, 1]


def test_d3dx_writes_through_the_api_bump(dev):
    from d3dx import D3DX_FILTER_NONE, D3DXFillTexture, D3DXLoadSurfaceFromMemory
    t = create_texture(dev, 2, 2, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    D3DXFillTexture(t, lambda coord, size: (1.0, 0.0, 0.0, 1.0), None)
    assert [m.generation for m in t.memory.levels[0]] == [1, 1]
    level = t.GetSurfaceLevel(0)
    pixels = np.full((2, 8), 0x80, np.uint8)
    D3DXLoadSurfaceFromMemory(level, None, None, pixels, D3DFMT_A8R8G8B8, 8, None, (0, 0, 2, 2),
                              D3DX_FILTER_NONE, 0)
    assert gen(level) == 2 and level.memory.bits.tolist() == pixels.tolist()
    level.Release()
