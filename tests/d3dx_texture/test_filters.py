"""D3DXFilterTexture and D3DXLoadSurface filters on small images, values computed by hand."""

import numpy as np
import pytest

from pyd3d9 import *
from d3dx import *


def _l8_texture(dev, rows, levels=0):
    rows = np.array(rows, dtype=np.uint8)
    h, w = rows.shape
    tex = dev.CreateTexture(w, h, levels, 0, D3DFMT_L8, D3DPOOL_MANAGED, None)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[:h, :w] = rows
    tex.UnlockRect(0)
    return tex


def _level(tex, level):
    d = tex.GetLevelDesc(level)
    lr = tex.LockRect(level, None, D3DLOCK_READONLY)
    out = np.array(lr.pBits[:d.Height, :d.Width])
    tex.UnlockRect(level)
    return out.tolist()


IMAGE = [[0, 40, 80, 120],
         [10, 50, 90, 130],
         [200, 210, 220, 230],
         [250, 240, 230, 220]]


def test_box_halves_by_2x2_means(dev):
    tex = _l8_texture(dev, IMAGE)
    assert D3DXFilterTexture(tex, None, 0, D3DX_FILTER_BOX) == D3D_OK
    # (0+40+10+50)/4 = 25, (80+120+90+130)/4 = 105, (200+210+250+240)/4 = 225, 225
    assert _level(tex, 1) == [[25, 105], [225, 225]]
    # level 2 from stored level 1: (25+105+225+225)/4 = 145
    assert _level(tex, 2) == [[145]]
    tex.Release()


def test_point_takes_the_texel_at_each_centre(dev):
    tex = _l8_texture(dev, IMAGE)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_POINT)
    # centre of destination texel i is source position 2i + 1: texel floor(2i+1) = 1, 3
    assert _level(tex, 1) == [[50, 130], [240, 220]]
    assert _level(tex, 2) == [[220]]
    tex.Release()


def test_linear_halving_equals_box(dev):
    tex = _l8_texture(dev, IMAGE)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_LINEAR)
    assert _level(tex, 1) == [[25, 105], [225, 225]]
    tex.Release()


def test_triangle_weights_1_3_3_1_with_wrap(dev):
    tex = _l8_texture(dev, [[0, 80, 160, 240]], levels=2)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_TRIANGLE)
    # 4 -> 2 texels, tent radius 2 at centres 1 and 3: weights 1/8, 3/8, 3/8, 1/8 over texels
    # -1..2 and 1..4; -1 wraps to 3 and 4 to 0.
    # x0 = (240 + 3*0 + 3*80 + 160) / 8 = 80; x1 = (80 + 3*160 + 3*240 + 0) / 8 = 160
    # the one row is the same row wrapped vertically, so y changes nothing
    assert _level(tex, 1) == [[80, 160]]
    tex.Release()


def test_triangle_mirror_u(dev):
    tex = _l8_texture(dev, [[0, 80, 160, 240]], levels=2)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_TRIANGLE | D3DX_FILTER_MIRROR_U)
    # -1 mirrors to 0 and 4 to 3: (0 + 0 + 240 + 160)/8 = 50; (80 + 480 + 720 + 240)/8 = 190
    assert _level(tex, 1) == [[50, 190]]
    tex.Release()


def test_dither_flag_is_accepted(dev):
    tex = _l8_texture(dev, IMAGE)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_BOX | D3DX_FILTER_DITHER)
    assert _level(tex, 1) == [[25, 105], [225, 225]]
    tex.Release()


def test_box_rounds_half_up(dev):
    tex = _l8_texture(dev, [[0, 1], [0, 0]])
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_BOX)
    # 1/4 of a step rounds to 0; the UNORM rule rounds (x*255 + 0.5) down
    assert _level(tex, 1) == [[0]]
    tex.Release()
    tex = _l8_texture(dev, [[1, 1], [0, 0]])
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_BOX)
    assert _level(tex, 1) == [[1]]          # exactly 0.5 steps rounds up
    tex.Release()


def test_filter_texture_bad_arguments(dev):
    tex = _l8_texture(dev, IMAGE)
    for args in [(tex, None, 3, D3DX_FILTER_BOX), (tex, None, 0, 6), (tex, None, 0, 0),
                 (None, None, 0, D3DX_FILTER_BOX)]:
        with pytest.raises(InvalidCallError):
            D3DXFilterTexture(*args)
    tex.Release()


def test_filter_cube_and_volume(dev):
    cube = dev.CreateCubeTexture(2, 2, 0, D3DFMT_L8, D3DPOOL_MANAGED, None)
    for face in range(6):
        lr = cube.LockRect(face, 0, None, 0)
        lr.pBits[:2, :2] = [[face * 10, face * 10 + 4], [face * 10 + 8, face * 10 + 12]]
        cube.UnlockRect(face, 0)
    D3DXFilterTexture(cube, None, D3DX_DEFAULT, D3DX_DEFAULT)
    for face in range(6):
        lr = cube.LockRect(face, 1, None, D3DLOCK_READONLY)
        assert lr.pBits[0, 0] == face * 10 + 6
        cube.UnlockRect(face, 1)
    cube.Release()
    vol = dev.CreateVolumeTexture(2, 2, 2, 2, 0, D3DFMT_L8, D3DPOOL_MANAGED, None)
    box = vol.LockBox(0, None, 0)
    box.pBits[:2, :2, :2] = np.arange(0, 80, 10, dtype=np.uint8).reshape(2, 2, 2)
    vol.UnlockBox(0)
    D3DXFilterTexture(vol, None, 0, D3DX_FILTER_BOX)
    box = vol.LockBox(1, None, D3DLOCK_READONLY)
    assert box.pBits[0, 0, 0] == 35          # mean of 0, 10, …, 70
    vol.UnlockBox(1)
    vol.Release()


def _surface(dev, w, h, fmt=D3DFMT_A8R8G8B8):
    return dev.CreateOffscreenPlainSurface(w, h, fmt, D3DPOOL_SYSTEMMEM, None)


def _bytes(surf, rows, row_bytes):
    lr = surf.LockRect(None, D3DLOCK_READONLY)
    out = np.array(lr.pBits[:rows, :row_bytes])
    surf.UnlockRect()
    return out


def test_load_surface_none_filter_and_rects(dev):
    dst = _surface(dev, 4, 4)
    src = np.arange(1, 17, dtype=np.uint32).reshape(4, 4) | 0xFF000000
    # source rect (1,1)-(3,3) into dest rect (0,0)-(3,3): NONE copies 2x2, the rest black
    D3DXLoadSurfaceFromMemory(dst, None, RECT(0, 0, 3, 3), src.tobytes(), D3DFMT_A8R8G8B8, 16,
                              None, RECT(1, 1, 3, 3), D3DX_FILTER_NONE, 0)
    got = _bytes(dst, 4, 16).view(np.uint32)
    assert got.tolist() == [[src[1, 1], src[1, 2], 0, 0], [src[2, 1], src[2, 2], 0, 0],
                            [0, 0, 0, 0], [0, 0, 0, 0]]
    dst.Release()


def test_load_surface_point_upscale_and_format_conversion(dev):
    dst = _surface(dev, 4, 2, D3DFMT_R5G6B5)
    src = np.array([0xFFFF0000, 0xFF00FF00], dtype=np.uint32)   # red, green
    D3DXLoadSurfaceFromMemory(dst, None, None, src.tobytes(), D3DFMT_A8R8G8B8, 8, None,
                              RECT(0, 0, 2, 1), D3DX_FILTER_POINT, 0)
    got = _bytes(dst, 2, 8).view(np.uint16)
    assert got.tolist() == [[0xF800, 0xF800, 0x07E0, 0x07E0]] * 2
    dst.Release()


def test_load_surface_bad_arguments_raise_d3dx_codes(dev):
    dst = _surface(dev, 2, 2)
    data = bytes(16)
    with pytest.raises(InvalidCallError):   # pSrcRect NULL
        D3DXLoadSurfaceFromMemory(dst, None, None, data, D3DFMT_A8R8G8B8, 8, None, None,
                                  D3DX_FILTER_NONE, 0)
    with pytest.raises(InvalidCallError):   # filter 0
        D3DXLoadSurfaceFromMemory(dst, None, None, data, D3DFMT_A8R8G8B8, 8, None,
                                  RECT(0, 0, 2, 2), 0, 0)
    with pytest.raises(FailError):          # a format D3DX cannot read
        D3DXLoadSurfaceFromMemory(dst, None, None, data, D3DFMT_UNKNOWN, 8, None,
                                  RECT(0, 0, 2, 2), D3DX_FILTER_NONE, 0)
    with pytest.raises(InvalidCallError):   # too little memory for the rect
        D3DXLoadSurfaceFromMemory(dst, None, None, bytes(8), D3DFMT_A8R8G8B8, 8, None,
                                  RECT(0, 0, 2, 2), D3DX_FILTER_NONE, 0)
    dst.Release()


def test_load_surface_from_surface_into_dxt_rect(dev):
    src = _surface(dev, 2, 2)
    lr = src.LockRect(None, 0)
    lr.pBits[:2, :8] = np.array([[0xFFFFFFFF] * 2] * 2, dtype=np.uint32).view(np.uint8)
    src.UnlockRect()
    tex = dev.CreateTexture(4, 4, 1, 0, D3DFMT_DXT1, D3DPOOL_MANAGED, None)
    level = tex.GetSurfaceLevel(0)
    D3DXLoadSurfaceFromSurface(level, None, RECT(2, 2, 4, 4), src, None, None,
                               D3DX_FILTER_NONE, 0)
    from pyd3d9.formats import decode_dxt
    lr = tex.LockRect(0, None, D3DLOCK_READONLY)
    texels = decode_dxt(D3DFMT_DXT1, lr.pBits, 4, 4)
    tex.UnlockRect(0)
    # the zeroed block decodes to black; the rect's texels are now white
    assert (texels[2:, 2:] == 255).all() and (texels[:2, :, :3] == 0).all()
    level.Release()
    tex.Release()
    src.Release()


def test_filter_texture_on_an_unreadable_default_texture_is_ok(dev):
    # Windows returns D3D_OK (Wine's D3DXFilterTexture test); D3D9 gives no way to read it
    tex = dev.CreateTexture(4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT, None)
    assert D3DXFilterTexture(tex, None, 0, D3DX_FILTER_POINT) == D3D_OK
    tex.Release()


def test_filter_texture_on_a_dynamic_default_texture(dev):
    tex = dev.CreateTexture(2, 2, 2, D3DUSAGE_DYNAMIC, D3DFMT_L8, D3DPOOL_DEFAULT, None)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[:2, :2] = [[10, 20], [30, 40]]
    tex.UnlockRect(0)
    D3DXFilterTexture(tex, None, 0, D3DX_FILTER_BOX)
    assert _level(tex, 1) == [[25]]
    tex.Release()


def test_load_surface_rects_as_on_windows(dev):
    # Wine's surface tests on Windows: pitch 0 is accepted, empty rects load nothing (E_FAIL
    # with D3DX_DEFAULT), rects reaching outside or inverted are D3DERR_INVALIDCALL
    dst = _surface(dev, 4, 4)
    px = np.array([0xFF0000FF, 0xFF00FF00], dtype=np.uint32).tobytes()
    D3DXLoadSurfaceFromMemory(dst, None, None, px, D3DFMT_A8R8G8B8, 0, None, RECT(0, 0, 2, 2),
                              D3DX_FILTER_NONE, 0)
    got = _bytes(dst, 4, 16).view(np.uint32)
    assert got[:2, :2].tolist() == [[0xFF0000FF, 0xFF00FF00]] * 2   # row 0 read twice
    assert D3DXLoadSurfaceFromMemory(dst, None, RECT(1, 2, 1, 2), px, D3DFMT_A8R8G8B8, 8, None,
                                     RECT(0, 0, 1, 1), D3DX_FILTER_NONE, 0) == D3D_OK
    with pytest.raises(FailError):
        D3DXLoadSurfaceFromMemory(dst, None, None, px, D3DFMT_A8R8G8B8, 8, None,
                                  RECT(1, 1, 1, 1), D3DX_DEFAULT, 0)
    for dest in (RECT(-1, -1, 1, 1), RECT(3, 3, 5, 5), RECT(1, 1, 0, 0), RECT(5, 5, 5, 5)):
        with pytest.raises(InvalidCallError):
            D3DXLoadSurfaceFromMemory(dst, None, dest, px, D3DFMT_A8R8G8B8, 8, None,
                                      RECT(0, 0, 1, 1), D3DX_FILTER_NONE, 0)
    src = _surface(dev, 2, 2)
    with pytest.raises(InvalidCallError):
        D3DXLoadSurfaceFromSurface(dst, None, None, src, None, RECT(2, 2, 1, 1),
                                   D3DX_FILTER_NONE, 0)
    after = _bytes(dst, 4, 16).view(np.uint32)
    np.testing.assert_array_equal(after, got)          # the failed and empty loads wrote nothing
    src.Release()
    dst.Release()


def test_r5g6b5_to_a8r8g8b8_matches_windows(dev):
    # r 19, g 55, b 22 -> 19/31, 55/63, 22/31 of 255 rounded: 0x9C, 0xDF, 0xB5 (the value
    # Wine's surface test reads on Windows)
    dst = _surface(dev, 1, 1)
    D3DXLoadSurfaceFromMemory(dst, None, None, np.uint16((19 << 11) | (55 << 5) | 22).tobytes(),
                              D3DFMT_R5G6B5, 2, None, RECT(0, 0, 1, 1), D3DX_FILTER_NONE, 0)
    assert _bytes(dst, 1, 4).view(np.uint32)[0, 0] == 0xFF9CDFB5
    dst.Release()


def _srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def _linear_to_srgb(c):
    return c * 12.92 if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


@pytest.mark.parametrize("flag,convert", [(D3DX_FILTER_SRGB_IN, _srgb_to_linear),
                                          (D3DX_FILTER_SRGB_OUT, _linear_to_srgb)])
def test_srgb_flags_convert_colour_not_alpha(dev, flag, convert):
    dst = _surface(dev, 1, 1)
    src = np.array([[188, 100, 20, 188]], dtype=np.uint8)        # B, G, R, A
    D3DXLoadSurfaceFromMemory(dst, None, None, src.tobytes(), D3DFMT_A8R8G8B8, 4, None,
                              RECT(0, 0, 1, 1), D3DX_FILTER_NONE | flag, 0)
    expected = [int(convert(v / 255) * 255 + 0.5) for v in (188, 100, 20)] + [188]
    assert _bytes(dst, 1, 4)[0].tolist() == expected
    dst.Release()


@pytest.mark.parametrize("filter,expected", [
    # 3 -> 2 texels, s = 1.5: BOX covers [0, 1.5) and [1.5, 3): (0 + 50)/1.5, (50 + 200)/1.5
    (D3DX_FILTER_BOX, [33, 167]),
    # LINEAR samples at 0.25 and 1.75 (texel-centre coordinates): 25, 175
    (D3DX_FILTER_LINEAR, [25, 175]),
    # POINT takes texels floor(0.75) = 0 and floor(2.25) = 2
    (D3DX_FILTER_POINT, [0, 200]),
    # TRIANGLE: tent of radius 1.5 at 0.75 and 2.25; texel centres -0.5, 0.5, 1.5 weigh
    # 1/6, 5/6, 1/2 (texel -1 wraps to 2), centres 1.5, 2.5, 3.5 weigh 1/2, 5/6, 1/6 (3 wraps
    # to 0): (200/6 + 0 + 100/2) / 1.5 = 55.6; (100/2 + 200*5/6 + 0/6) / 1.5 = 144.4
    (D3DX_FILTER_TRIANGLE, [56, 144]),
])
def test_three_to_two_texels(dev, filter, expected):
    dst = _surface(dev, 2, 1, D3DFMT_L8)
    D3DXLoadSurfaceFromMemory(dst, None, None, bytes([0, 100, 200]), D3DFMT_L8, 3, None,
                              RECT(0, 0, 3, 1), filter, 0)
    assert _bytes(dst, 1, 2)[0].tolist() == expected
    dst.Release()
