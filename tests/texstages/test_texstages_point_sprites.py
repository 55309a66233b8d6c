"""Point sprites (contract §6 "Point sprites"): with D3DRS_POINTSPRITEENABLE a point list's
squares sample every texture stage at the sprite coordinate, (0, 0) at the square's top-left
edge to (1, 1) at its bottom-right edge, whatever texture coordinates the vertices carry (or
lack); the derivatives across the sprite pick the mip level."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFVF_DIFFUSE, D3DFVF_PSIZE,
                              D3DFVF_XYZRHW, D3DPT_POINTLIST, D3DRS_POINTSIZE,
                              D3DRS_POINTSPRITEENABLE, D3DSAMP_MAGFILTER, D3DSAMP_MINFILTER,
                              D3DSAMP_MIPFILTER, D3DTEXF_LINEAR, D3DTEXF_POINT)
from pyd3d9.testing import assert_devices_match, draw_up, vertices
from ts_helpers import base_states, fvf, render_rgba8, texture

DEVICES = pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
#: 4×4 texels, each a different colour: texel (i, j) is 0xFF000000 | 40i << 16 | 40j << 8 | 7.
TEXELS = np.array([[0xFF000000 | (40 * i) << 16 | (40 * j) << 8 | 7 for i in range(4)]
                   for j in range(4)], dtype=np.uint32)
SPRITE_FVF = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
LEVEL_COLOURS = [0xFF102030, 0xFF405060, 0xFF708090, 0xFFA0B0C0, 0xFFD0E0F0, 0xFF00FF00]
LEVELS = [np.full((32 >> k, 32 >> k), c, dtype=np.uint32) for k, c in enumerate(LEVEL_COLOURS)]


def rgba(c: int) -> tuple:
    return ((c >> 16) & 255, (c >> 8) & 255, c & 255, c >> 24)


def sprite_scene(rows, code=SPRITE_FVF, size=8.0, sprites=True, levels=None, filt=D3DTEXF_POINT,
                 mip=D3DTEXF_POINT):
    def run(d):
        base_states(d)
        tex = texture(d, TEXELS) if levels is None else texture(d, None, levels=levels)
        d.SetTexture(0, tex)
        d.SetSamplerState(0, D3DSAMP_MINFILTER, filt)
        d.SetSamplerState(0, D3DSAMP_MAGFILTER, filt)
        d.SetSamplerState(0, D3DSAMP_MIPFILTER, mip)
        d.SetRenderState(D3DRS_POINTSIZE, size)
        d.SetRenderState(D3DRS_POINTSPRITEENABLE, int(sprites))
        draw_up(d, D3DPT_POINTLIST, vertices(code, rows), code)
        d.SetRenderState(D3DRS_POINTSPRITEENABLE, 0)
        d.SetTexture(0, None)
        tex.Release()
    return run


@DEVICES
def test_a_sprite_without_texture_coordinates_shows_the_whole_texture(devtype):
    """Size 8 at (8, 8): h = 1024, pixels 4 … 11 on both axes, u = (px − 4)/8; POINT
    sampling of 4 texels reads texel floor(4u): each texel covers 2×2 pixels."""
    res = render_rgba8(devtype, sprite_scene([(8.0, 8.0, 0.5, 1.0, 0xFFFFFFFF)]), 16, 16)
    for py in range(16):
        for px in range(16):
            inside = 4 <= px <= 11 and 4 <= py <= 11
            want = rgba(int(TEXELS[(py - 4) // 2, (px - 4) // 2])) if inside else (0, 0, 0, 255)
            assert tuple(res.rgba[py, px]) == want, (px, py)


@DEVICES
def test_sprite_coordinates_replace_the_vertex_coordinates(devtype):
    """A vertex texture coordinate (0.9, 0.9) names texel (3, 3), but the sprite's top-left
    quarter still reads texel (0, 0) and its bottom-right quarter texel (3, 3)."""
    rows = [(8.0, 8.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.9, 0.9)]
    res = render_rgba8(devtype, sprite_scene(rows, code=fvf(1)), 16, 16)
    assert tuple(res.rgba[4, 4]) == rgba(int(TEXELS[0, 0]))
    assert tuple(res.rgba[11, 11]) == rgba(int(TEXELS[3, 3]))
    assert tuple(res.rgba[4, 11]) == rgba(int(TEXELS[0, 3]))


@DEVICES
def test_without_pointspriteenable_the_square_has_the_vertex_coordinate(devtype):
    rows = [(8.0, 8.0, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.9, 0.1)]
    res = render_rgba8(devtype, sprite_scene(rows, code=fvf(1), sprites=False), 16, 16)
    block = res.rgba[4:12, 4:12].reshape(-1, 4)
    assert (block == rgba(int(TEXELS[0, 3]))).all()


@DEVICES
def test_an_odd_sprite_off_the_pixel_grid(devtype):
    """Size 3 at (5.25, 2.5): h = 384, xf = 1344, yf = 640; columns px·256 in [960, 1728):
    4 … 6 with u = (256·px − 960)/768 = 0.083…, 0.416…, 0.75 → texels 0, 1, 3; rows in
    [256, 1024): 1 … 3 with v = 0, 1/3, 2/3 → texels 0, 1, 2."""
    res = render_rgba8(devtype, sprite_scene([(5.25, 2.5, 0.5, 1.0, 0xFFFFFFFF)], size=3.0), 8, 8)
    for py, tv in zip((1, 2, 3), (0, 1, 2)):
        for px, tu in zip((4, 5, 6), (0, 1, 3)):
            assert tuple(res.rgba[py, px]) == rgba(int(TEXELS[tv, tu])), (px, py)
    assert tuple(res.rgba[0, 5]) == (0, 0, 0, 255) and tuple(res.rgba[2, 7]) == (0, 0, 0, 255)


@DEVICES
def test_the_sprite_size_picks_the_mip_level(devtype):
    """ddx(u) = 256 / (2h) = 1/S per pixel: a 32-texel chain on a size-8 sprite has 4 texels
    per pixel, log2 4 = 2: level 2 (MIPFILTER POINT); size 32 reads level 0."""
    for size, level in ((8.0, 2), (32.0, 0), (2.0, 4)):
        res = render_rgba8(devtype, sprite_scene([(16.0, 16.0, 0.5, 1.0, 0xFFFFFFFF)], size=size,
                                                 levels=LEVELS), 32, 32)
        half = int(size) // 2
        block = res.rgba[16 - half:16 + half, 16 - half:16 + half].reshape(-1, 4)
        assert (block == rgba(LEVEL_COLOURS[level])).all(), (size, level)


def test_sprites_agree_on_both_devices():
    """Sprites of many sizes (per-vertex PSIZE) at random subpixel positions, LINEAR
    filtering with LINEAR mips: REF and HAL bit for bit."""
    rng = np.random.default_rng(7)
    code = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_PSIZE
    rows = [(float(rng.uniform(-4, 68)), float(rng.uniform(-4, 52)), 0.5, 1.0,
             float(rng.choice([1.0, 2.5, 5.0, 7.3, 12.0, 21.0])),
             int(rng.integers(0, 1 << 32)) | 0xFF000000) for _ in range(40)]
    levels = [((np.arange(32 >> k)[:, None] * 37 + np.arange(32 >> k)[None, :] * 91 + 40 * k)
               % 251 * 0x010203 | 0xFF000000).astype(np.uint32) for k in range(6)]
    cmp = assert_devices_match(sprite_scene(rows, code=code, levels=levels, filt=D3DTEXF_LINEAR,
                                            mip=D3DTEXF_LINEAR), width=64, height=48, depth=None)
    assert not cmp.blank
