"""AUTOGENMIPMAP textures: one visible level, the chain below kept and rebuilt from level 0
(2×2 box of the level above, or its top-left texel with POINT; docs/pipeline-contract.md
§12.1), the filter type rules and D3DOK_NOAUTOGEN.

Expected mip values are hand-computed box averages of 8-bit red values: the mean of four
bytes, rounded to the nearest byte (no mean here lands on a half)."""

import numpy as np
import pytest

from pyd3d9.caps import device_caps
from pyd3d9.constants import *
from pyd3d9.errors import D3D_OK, D3DERR_INVALIDCALL, D3DOK_NOAUTOGEN, D3DError
from pyd3d9.format_support import check_device_format
from pyd3d9.runtime.blit import update_texture
from pyd3d9.runtime.texture9 import create_cube_texture, create_texture

AUTO = D3DUSAGE_AUTOGENMIPMAP

#: The red bytes of a 4×4 level 0 (rows top to bottom).
RED = [[0, 4, 8, 12],
       [4, 9, 12, 17],
       [1, 2, 3, 4],
       [2, 2, 5, 7]]
#: Its level 1: means 17/4 = 4.25, 49/4 = 12.25, 7/4 = 1.75, 19/4 = 4.75.
RED_1 = [[4, 12], [2, 5]]
#: Level 2 from level 1 as stored: (4 + 12 + 2 + 5)/4 = 5.75.
RED_2 = [[6]]


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def write_red(lock, red):
    """Fill a locked A8R8G8B8 level (bytes B, G, R, A) with these reds, alpha 255."""
    red = np.asarray(red, np.uint8)
    px = np.zeros(red.shape + (4,), np.uint8)
    px[..., 2] = red
    px[..., 3] = 255
    lock.pBits[:red.shape[0], :red.shape[1] * 4] = px.reshape(red.shape[0], -1)


def reds(mem) -> list:
    return mem.bits.reshape(mem.height, mem.width, 4)[..., 2].tolist()


def test_one_visible_level_and_the_hidden_chain(dev):
    t = create_texture(dev, 4, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert t.GetLevelCount() == 1 and len(t.memory.levels[0]) == 3
    for call in (t.GetSurfaceLevel, t.GetLevelDesc):
        assert hr(call, 1) == D3DERR_INVALIDCALL
    assert hr(t.LockRect, 1, None, 0) == D3DERR_INVALIDCALL
    assert t.GetLevelDesc(0).Usage == AUTO
    level = t.GetSurfaceLevel(0)                       # shares the texture's count
    assert t.refcount == 2 and level.GetContainer(IID_IDirect3DTexture9) is t and t.refcount == 3
    t.Release()
    level.Release()
    assert t.refcount == 1
    assert create_texture(dev, 4, 4, 1, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED).GetLevelCount() == 1
    assert hr(create_texture, dev, 4, 4, 3, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED) == \
        D3DERR_INVALIDCALL
    cube = create_cube_texture(dev, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    assert cube.GetLevelCount() == 1 and [len(f) for f in cube.memory.levels] == [3] * 6
    assert hr(cube.GetCubeMapSurface, 2, 1) == D3DERR_INVALIDCALL


def test_box_filter_values(dev):
    t = create_texture(dev, 4, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    with t.locked(0) as lr:
        write_red(lr, RED)
    levels = t.memory.levels[0]
    assert reds(levels[1]) == RED_1 and reds(levels[2]) == RED_2
    alpha = levels[1].bits.reshape(2, 2, 4)[..., 3]
    assert alpha.tolist() == [[255, 255], [255, 255]]


def test_odd_sizes_drop_the_last_column(dev):
    t = create_texture(dev, 3, 1, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    with t.locked(0) as lr:
        write_red(lr, [[10, 20, 200]])
    assert reds(t.memory.levels[0][1]) == [[15]]      # texels 0 and 1 (1×1 is mip size 3 >> 1)


def test_point_and_other_filters(dev):
    t = create_texture(dev, 4, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    with t.locked(0) as lr:
        write_red(lr, RED)
    assert t.GetAutoGenFilterType() == D3DTEXF_LINEAR
    assert t.SetAutoGenFilterType(D3DTEXF_POINT) == D3D_OK
    levels = t.memory.levels[0]                      # the filter change rebuilds the chain
    assert reds(levels[1]) == [[0, 8], [1, 3]] and reds(levels[2]) == [[0]]
    for filt in (D3DTEXF_ANISOTROPIC, D3DTEXF_PYRAMIDALQUAD, D3DTEXF_GAUSSIANQUAD):
        assert t.SetAutoGenFilterType(filt) == D3D_OK and t.GetAutoGenFilterType() == filt
        assert reds(t.memory.levels[0][1]) == RED_1      # box, as LINEAR
    assert hr(t.SetAutoGenFilterType, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(t.SetAutoGenFilterType, 99) == D3DERR_INVALIDCALL
    assert t.GetAutoGenFilterType() == D3DTEXF_GAUSSIANQUAD    # unchanged by a refusal


def test_sublevels_rebuild_lazily_after_level_0_changes(dev):
    t = create_texture(dev, 4, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    with t.locked(0) as lr:
        write_red(lr, RED)
    hidden = t._memory.levels[0]                     # the chain as stored, not brought up to date
    assert reds(hidden[1]) == [[0, 0], [0, 0]]       # nothing rebuilt at Unlock
    t.GenerateMipSubLevels()                         # at once
    assert reds(hidden[1]) == RED_1 and hidden[1].generation == 1
    t.memory
    assert hidden[1].generation == 1                 # level 0 unchanged: not rebuilt again
    t.LockRect(0, None, D3DLOCK_READONLY)            # a read-only lock writes nothing
    t.UnlockRect(0)
    t.memory
    assert hidden[1].generation == 1
    with t.locked(0, (0, 0, 2, 2)) as lr:
        write_red(lr, [[40, 40], [40, 40]])
    assert reds(t.memory.levels[0][1]) == [[40, 12], [2, 5]] and hidden[1].generation == 2


def test_cube_faces_are_generated_each_from_its_own_level_0(dev):
    c = create_cube_texture(dev, 2, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for face in range(6):
        with c.locked(face, 0) as lr:
            write_red(lr, [[face * 10, face * 10 + 2], [face * 10 + 4, face * 10 + 6]])
    assert [reds(f[1]) for f in c.memory.levels] == [[[f * 10 + 3]] for f in range(6)]


def test_update_texture_into_an_autogen_texture(dev):
    src = create_texture(dev, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = create_texture(dev, 4, 4, 0, AUTO, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    with src.locked(0) as lr:
        write_red(lr, RED)
    assert update_texture(src, dst) == D3D_OK
    assert reds(dst.memory.levels[0][0]) == RED and reds(dst.memory.levels[0][1]) == RED_1


def test_non_autogen_textures_keep_the_filter_and_ignore_generate(dev):
    t = create_texture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert t.GetAutoGenFilterType() == D3DTEXF_NONE
    assert t.SetAutoGenFilterType(D3DTEXF_POINT) == D3D_OK
    assert t.GetAutoGenFilterType() == D3DTEXF_POINT
    with t.locked(0) as lr:
        write_red(lr, RED)
    assert t.GenerateMipSubLevels() is None
    assert reds(t.memory.levels[0][1]) == [[0, 0], [0, 0]]   # its levels are the user's


def test_noautogen_formats_get_one_level(dev):
    for rtype in (D3DRTYPE_TEXTURE, D3DRTYPE_CUBETEXTURE):
        for fmt in (D3DFMT_P8, D3DFMT_A8P8):
            assert check_device_format(dev._devtype, D3DFMT_X8R8G8B8, AUTO, rtype, fmt) == \
                D3DOK_NOAUTOGEN
    assert check_device_format(dev._devtype, D3DFMT_X8R8G8B8, AUTO, D3DRTYPE_TEXTURE,
                               D3DFMT_DXT5) == D3D_OK
    t = create_texture(dev, 8, 8, 0, AUTO, D3DFMT_P8, D3DPOOL_MANAGED)
    assert t.GetLevelCount() == 1 and len(t.memory.levels[0]) == 1
    t.GenerateMipSubLevels()                                  # nothing to generate
    c = create_cube_texture(dev, 8, 0, AUTO, D3DFMT_A8P8, D3DPOOL_MANAGED)
    assert [len(f) for f in c.memory.levels] == [1] * 6


def test_caps_say_the_device_can_autogen():
    for devtype in (D3DDEVTYPE_REF, D3DDEVTYPE_HAL):
        assert device_caps(devtype).Caps2 & D3DCAPS2_CANAUTOGENMIPMAP
