"""UpdateSurface, UpdateTexture, GetRenderTargetData, GetFrontBufferData, StretchRect, ColorFill."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError
from pyd3d9.runtime import blit
from pyd3d9.runtime.surface9 import (create_depth_stencil_surface, create_implicit_surface,
                                     create_offscreen_plain_surface, create_render_target)
from pyd3d9.runtime.texture9 import create_cube_texture, create_texture
from pyd3d9.runtime.volumetexture9 import create_volume_texture


def hr(fn, *args, **kw):
    with pytest.raises(D3DError) as e:
        fn(*args, **kw)
    return e.value.hresult


def ramp(surface, seed=0):
    bits = surface.memory.bits
    bits[...] = (np.arange(bits.size, dtype=np.int64).reshape(bits.shape) * 7 + seed) % 251
    return bits.copy()


def test_update_surface_rect_and_point(dev):
    src = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = create_render_target(dev, 8, 8, D3DFMT_A8R8G8B8, 0, 0, 0)
    s = ramp(src)
    assert blit.update_surface(src, (1, 2, 4, 5), dst, (4, 0)) == 0
    d = dst.memory.bits
    assert (d[0:3, 16:28] == s[2:5, 4:16]).all()
    assert d[3:].sum() == 0 and d[:, :16].sum() == 0
    blit.update_surface(src, None, dst, None)
    assert (dst.memory.bits == s).all()


def test_update_surface_errors_leave_memory_alone(dev):
    src = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    dst = create_render_target(dev, 4, 4, D3DFMT_A8R8G8B8, 0, 0, 0)
    ramp(src)
    assert hr(blit.update_surface, src, None, dst, None) == D3DERR_INVALIDCALL     # does not fit
    assert hr(blit.update_surface, src, (0, 0, 2, 2), dst, (3, 3)) == D3DERR_INVALIDCALL
    assert hr(blit.update_surface, dst, None, src, None) == D3DERR_INVALIDCALL     # pools
    other = create_render_target(dev, 8, 8, D3DFMT_X8R8G8B8, 0, 0, 0)
    assert hr(blit.update_surface, src, None, other, None) == D3DERR_INVALIDCALL   # formats
    src.LockRect(None, 0)
    assert hr(blit.update_surface, src, (0, 0, 2, 2), dst, None) == D3DERR_INVALIDCALL
    src.UnlockRect()
    ds = create_depth_stencil_surface(dev, 8, 8, D3DFMT_D16, 0, 0, 0)
    assert hr(blit.update_surface, src, None, ds, None) == D3DERR_INVALIDCALL
    assert dst.memory.bits.sum() == 0 and other.memory.bits.sum() == 0


def test_update_surface_dxt_alignment(dev):
    src = create_offscreen_plain_surface(dev, 8, 8, D3DFMT_DXT1, D3DPOOL_SYSTEMMEM)
    dst = create_texture(dev, 8, 8, 1, 0, D3DFMT_DXT1, D3DPOOL_DEFAULT).GetSurfaceLevel(0)
    s = ramp(src)
    blit.update_surface(src, (4, 0, 8, 4), dst, (0, 4))
    assert (dst.memory.bits[1, 0:8] == s[0, 8:16]).all()
    assert hr(blit.update_surface, src, (0, 0, 4, 4), dst, (2, 0)) == D3DERR_INVALIDCALL


def test_update_texture_matching_levels(dev):
    src = create_texture(dev, 16, 16, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    for level in src._memory.levels[0]:
        level.bits[...] = level.width
    dst = create_texture(dev, 8, 8, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    assert blit.update_texture(src, dst) == 0
    assert [int(m.bits[0, 0]) for m in dst._memory.levels[0]] == [8, 4]
    too_deep = create_texture(dev, 2, 2, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    src2 = create_texture(dev, 16, 16, 4, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)   # down to 2x2
    assert hr(blit.update_texture, src2, too_deep) == D3DERR_INVALIDCALL            # 1x1 missing
    odd = create_texture(dev, 12, 12, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    assert hr(blit.update_texture, src, odd) == D3DERR_INVALIDCALL
    cube = create_cube_texture(dev, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    assert hr(blit.update_texture, src, cube) == D3DERR_INVALIDCALL
    fmt = create_texture(dev, 8, 8, 1, 0, D3DFMT_X8R8G8B8, D3DPOOL_DEFAULT)
    assert hr(blit.update_texture, src, fmt) == D3DERR_INVALIDCALL
    assert hr(blit.update_texture, dst, src) == D3DERR_INVALIDCALL


def test_update_texture_cube_volume_and_autogen(dev):
    src = create_cube_texture(dev, 4, 0, 0, D3DFMT_L8, D3DPOOL_SYSTEMMEM)
    for f, face in enumerate(src._memory.levels):
        for level in face:
            level.bits[...] = 10 * f + level.width
    dst = create_cube_texture(dev, 4, 0, 0, D3DFMT_L8, D3DPOOL_DEFAULT)
    blit.update_texture(src, dst)
    assert [[int(m.bits[0, 0]) for m in face] for face in dst._memory.levels] == \
        [[10 * f + 4, 10 * f + 2, 10 * f + 1] for f in range(6)]
    vs = create_volume_texture(dev, 4, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    vd = create_volume_texture(dev, 4, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    vs._memory.levels[0][2].bits[...] = 9
    blit.update_texture(vs, vd)
    assert vd._memory.levels[0][2].bits.tolist() == [[[9, 9, 9, 9]]]
    src2 = create_texture(dev, 2, 2, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    src2._memory.levels[0][0].bits[...] = 100
    auto = create_texture(dev, 2, 2, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    blit.update_texture(src2, auto)
    assert auto.memory.levels[0][1].bits.tolist() == [[100, 100, 100, 100]]


def test_get_render_target_data(dev):
    rt = create_render_target(dev, 4, 4, D3DFMT_R5G6B5, 0, 0, 0)
    s = ramp(rt)
    sysmem = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_R5G6B5, D3DPOOL_SYSTEMMEM)
    assert blit.get_render_target_data(rt, sysmem) == 0
    assert (sysmem.memory.bits == s).all()
    bb = create_implicit_surface(dev, 4, 4, D3DFMT_R5G6B5, D3DUSAGE_RENDERTARGET)
    blit.get_render_target_data(bb, sysmem)
    assert sysmem.memory.bits.sum() == 0
    level = create_texture(dev, 4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_R5G6B5, D3DPOOL_DEFAULT).GetSurfaceLevel(0)
    blit.get_render_target_data(level, sysmem)
    wrong = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(blit.get_render_target_data, rt, wrong) == D3DERR_INVALIDCALL
    small = create_offscreen_plain_surface(dev, 2, 4, D3DFMT_R5G6B5, D3DPOOL_SYSTEMMEM)
    assert hr(blit.get_render_target_data, rt, small) == D3DERR_INVALIDCALL
    assert hr(blit.get_render_target_data, sysmem, rt) == D3DERR_INVALIDCALL
    plain = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_R5G6B5, D3DPOOL_DEFAULT)
    assert hr(blit.get_render_target_data, plain, sysmem) == D3DERR_INVALIDCALL


def test_copy_front_buffer(dev):
    front = create_implicit_surface(dev, 2, 1, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET).memory
    front.bits[0] = [1, 2, 3, 0, 4, 5, 6, 77]
    dst = create_offscreen_plain_surface(dev, 2, 1, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert blit.copy_front_buffer(front, dst) == 0
    assert dst.memory.bits.tolist() == [[1, 2, 3, 255, 4, 5, 6, 255]]
    assert hr(blit.copy_front_buffer, front,
              create_offscreen_plain_surface(dev, 2, 1, D3DFMT_X8R8G8B8, D3DPOOL_SYSTEMMEM)) == D3DERR_INVALIDCALL
    assert hr(blit.copy_front_buffer, front,
              create_offscreen_plain_surface(dev, 2, 2, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)) == D3DERR_INVALIDCALL


def _l8(dev, w, h, values, usage_rt=False):
    s = (create_render_target(dev, w, h, D3DFMT_A8R8G8B8, 0, 0, 0) if usage_rt
         else create_offscreen_plain_surface(dev, w, h, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT))
    s.memory.bits[...] = np.repeat(np.asarray(values, np.uint8).reshape(h, w), 4, axis=1)
    return s


def test_stretch_point_exact(dev):
    src = _l8(dev, 4, 1, [0, 100, 200, 255])
    dst = create_render_target(dev, 8, 1, D3DFMT_A8R8G8B8, 0, 0, 0)
    assert blit.stretch_rect(src, None, dst, None, D3DTEXF_POINT) == 0
    assert dst.memory.bits[0, ::4].tolist() == [0, 0, 100, 100, 200, 200, 255, 255]
    small = create_render_target(dev, 3, 1, D3DFMT_A8R8G8B8, 0, 0, 0)
    blit.stretch_rect(src, None, small, None, D3DTEXF_NONE)
    # x -> floor((2x + 1) * 4 / 6): 0, 2, 3
    assert small.memory.bits[0, ::4].tolist() == [0, 200, 255]


def test_stretch_linear_exact(dev):
    src = _l8(dev, 2, 1, [0, 255])
    dst = create_render_target(dev, 4, 1, D3DFMT_A8R8G8B8, 0, 0, 0)
    blit.stretch_rect(src, None, dst, None, D3DTEXF_LINEAR)
    # u = (2x+1)*2/8 - 0.5 = -0.25, 0.25, 0.75, 1.25 -> 0, 0.25, 0.75, 1 of the way -> 0, 64, 191, 255
    assert dst.memory.bits[0, ::4].tolist() == [0, 64, 191, 255]
    src2 = _l8(dev, 2, 2, [0, 100, 200, 40])
    one = create_render_target(dev, 1, 1, D3DFMT_A8R8G8B8, 0, 0, 0)
    blit.stretch_rect(src2, None, one, None, D3DTEXF_LINEAR)
    assert one.memory.bits[0, 0] == 85                      # (50 + 120) / 2


def test_stretch_rects_and_conversion(dev):
    src = create_render_target(dev, 4, 4, D3DFMT_A8R8G8B8, 0, 0, 0)
    src.memory.bits[...] = 0
    src.memory.bits[1, 4:8] = [0, 0, 255, 255]             # pixel (1, 1) red
    dst = create_render_target(dev, 4, 4, D3DFMT_R5G6B5, 0, 0, 0)
    blit.stretch_rect(src, (1, 1, 2, 2), dst, (2, 2, 4, 4), D3DTEXF_POINT)
    px = dst.memory.bits.view("<u2")
    assert px.tolist() == [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0xF800, 0xF800], [0, 0, 0xF800, 0xF800]]
    f = create_render_target(dev, 1, 1, D3DFMT_A32B32G32R32F, 0, 0, 0)
    blit.stretch_rect(src, (1, 1, 2, 2), f, None, D3DTEXF_NONE)
    assert f.memory.bits.view("<f4").tolist() == [[1.0, 0.0, 0.0, 1.0]]


def test_stretch_same_format_same_size_is_a_byte_copy(dev):
    src = create_render_target(dev, 4, 4, D3DFMT_A32B32G32R32F, 0, 0, 0)
    s = ramp(src)
    dst = create_render_target(dev, 4, 4, D3DFMT_A32B32G32R32F, 0, 0, 0)
    blit.stretch_rect(src, None, dst, None, D3DTEXF_LINEAR)
    assert (dst.memory.bits == s).all()


def test_stretch_rules(dev):
    rt = create_render_target(dev, 4, 4, D3DFMT_A8R8G8B8, 0, 0, 0)
    plain = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    plain2 = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    sysmem = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    tex = create_texture(dev, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT).GetSurfaceLevel(0)
    s = ramp(plain)
    blit.stretch_rect(plain, None, plain2, None, D3DTEXF_NONE)          # plain -> plain, no stretch
    assert (plain2.memory.bits == s).all()
    blit.stretch_rect(tex, None, rt, None, D3DTEXF_NONE)                 # texture -> RT (caps)
    assert hr(blit.stretch_rect, tex, None, rt, None, D3DTEXF_NONE, can_stretch_from_textures=False) \
        == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, plain, (0, 0, 2, 2), plain2, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, rt, None, plain, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, rt, None, tex, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, sysmem, None, rt, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, plain, None, rt, None, D3DTEXF_ANISOTROPIC) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, rt, (0, 0, 3, 3), rt, (1, 1, 4, 4), D3DTEXF_NONE) == D3DERR_INVALIDCALL
    blit.stretch_rect(rt, (0, 0, 2, 2), rt, (2, 2, 4, 4), D3DTEXF_NONE)  # same surface, apart
    assert hr(blit.stretch_rect, plain, (0, 0, 0, 2), rt, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, plain, None, rt, (0, 0, 5, 4), D3DTEXF_NONE) == D3DERR_INVALIDCALL
    l16 = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_L16, D3DPOOL_DEFAULT)
    blit.stretch_rect(l16, None, rt, None, D3DTEXF_NONE)                 # colour -> RT converts


def test_stretch_depth_stencil(dev):
    a = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D24S8, 0, 0, 0)
    b = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D24S8, 0, 0, 0)
    s = ramp(a)
    assert blit.stretch_rect(a, None, b, None, D3DTEXF_NONE) == 0
    assert (b.memory.bits == s).all()
    c = create_depth_stencil_surface(dev, 8, 4, D3DFMT_D24S8, 0, 0, 0)
    d16 = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D16, 0, 0, 0)
    rt = create_render_target(dev, 4, 4, D3DFMT_A8R8G8B8, 0, 0, 0)
    assert hr(blit.stretch_rect, a, None, c, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, a, None, d16, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, a, (0, 0, 4, 4), b, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, a, None, b, None, D3DTEXF_POINT) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, a, None, rt, None, D3DTEXF_NONE) == D3DERR_INVALIDCALL
    assert hr(blit.stretch_rect, a, None, b, None, D3DTEXF_NONE, in_scene=True) == D3DERR_INVALIDCALL


@pytest.mark.parametrize("fmt,color,pixel", [
    (D3DFMT_A8R8G8B8, 0x80112233, [0x33, 0x22, 0x11, 0x80]),
    (D3DFMT_X8R8G8B8, 0x80112233, [0x33, 0x22, 0x11, 0xFF]),
    (D3DFMT_R5G6B5, 0xFFFF8000, [0x00, 0xFC]),                 # r 31, g 32, b 0
    (D3DFMT_A1R5G5B5, 0x7F0000FF, [0x1F, 0x00]),
    (D3DFMT_A16B16G16R16F, 0xFF00FF00, [0, 0, 0x00, 0x3C, 0, 0, 0x00, 0x3C]),
    (D3DFMT_R32F, 0x00800000, list(np.float32(128 / 255).tobytes())),
])
def test_color_fill_formats(dev, fmt, color, pixel):
    s = create_render_target(dev, 3, 2, fmt, 0, 0, 0)
    assert blit.color_fill(s, (1, 0, 3, 1), color) == 0
    bpp = len(pixel)
    assert s.memory.bits[0, bpp:].tolist() == pixel * 2
    assert s.memory.bits[0, :bpp].sum() == 0 and s.memory.bits[1].sum() == 0
    blit.color_fill(s, None, color)
    assert s.memory.bits[1].tolist() == pixel * 3


def test_color_fill_rules(dev):
    off = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    blit.color_fill(off, None, 0x01020304)
    assert off.memory.bits[3, 12:16].tolist() == [4, 3, 2, 1]
    sysmem = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert hr(blit.color_fill, sysmem, None, 0) == D3DERR_INVALIDCALL
    tex = create_texture(dev, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT).GetSurfaceLevel(0)
    assert hr(blit.color_fill, tex, None, 0) == D3DERR_INVALIDCALL
    rt_level = create_texture(dev, 4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8,
                              D3DPOOL_DEFAULT).GetSurfaceLevel(0)
    blit.color_fill(rt_level, None, 0xFFFFFFFF)
    assert rt_level.memory.bits.min() == 255
    ds = create_depth_stencil_surface(dev, 4, 4, D3DFMT_D16, 0, 0, 0)
    assert hr(blit.color_fill, ds, None, 0) == D3DERR_INVALIDCALL
    assert hr(blit.color_fill, off, (0, 0, 5, 1), 0) == D3DERR_INVALIDCALL
    dxt = create_offscreen_plain_surface(dev, 4, 4, D3DFMT_DXT1, D3DPOOL_DEFAULT)
    assert hr(blit.color_fill, dxt, None, 0) == D3DERR_INVALIDCALL
    off.LockRect(None, 0)
    assert hr(blit.color_fill, off, None, 0) == D3DERR_INVALIDCALL
    off.UnlockRect()
    assert off.memory.bits[0, 0:4].tolist() == [4, 3, 2, 1]


def test_copy_surface_memory(dev):
    a = create_implicit_surface(dev, 2, 2, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET)
    b = create_implicit_surface(dev, 2, 2, D3DFMT_X8R8G8B8, D3DUSAGE_RENDERTARGET)
    s = ramp(a)
    blit.copy_surface_memory(a.memory, b.memory)
    assert (b.memory.bits == s).all()
    c = create_implicit_surface(dev, 2, 2, D3DFMT_A8R8G8B8, D3DUSAGE_RENDERTARGET)
    assert hr(blit.copy_surface_memory, a.memory, c.memory) == D3DERR_INVALIDCALL


def test_stretch_from_an_unaligned_dxt_rect(dev):
    from pyd3d9.formats import pack_rgba
    src = create_offscreen_plain_surface(dev, 8, 4, D3DFMT_DXT1, D3DPOOL_DEFAULT)
    rgba = np.zeros((4, 8, 4), np.float32)
    rgba[..., 3] = 1
    rgba[:, 4:, 0] = 1                                     # right block red, left block black
    src.memory.bits[...] = pack_rgba(D3DFMT_DXT1, rgba)
    dst = create_render_target(dev, 2, 1, D3DFMT_A8R8G8B8, 0, 0, 0)
    blit.stretch_rect(src, (3, 1, 5, 2), dst, None, D3DTEXF_POINT)   # straddles the blocks
    assert dst.memory.bits.tolist() == [[0, 0, 0, 255, 0, 0, 255, 255]]
