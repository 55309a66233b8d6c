"""Decoded texels: what each format samples as (spec §3), sRGB, and the decode cache."""

import gc

import numpy as np
import pytest

from sampler_helpers import F, both, states
from pyd3d9.formats import make_fourcc
from pyd3d9.memory import SurfaceMemory, TextureMemory, VolumeMemory
from pyd3d9.texels import TexelCache, decode_levels


def surface(fmt, raw: np.ndarray, width: int) -> SurfaceMemory:
    raw = np.ascontiguousarray(raw, dtype=np.uint8)
    return SurfaceMemory(fmt, width, raw.shape[0], raw.shape[1], raw)


def decode_one(fmt, raw, width):
    tex = TextureMemory("2d", fmt, [[surface(fmt, raw, width)]])
    return decode_levels(tex).faces[0][0]


def all_bytes_16():
    v = np.arange(65536, dtype=np.uint32)
    return np.stack([v & 255, v >> 8], axis=-1).astype(np.uint8).reshape(256, 512)


def snorm8(b):
    s = b.astype(np.int64)
    s = np.where(s >= 128, s - 256, s)
    return np.maximum(s / 127.0, -1.0).astype(np.float32)


def test_l8_a8_a4l4_every_byte():
    b = np.arange(256, dtype=np.uint8).reshape(16, 16)
    u = (np.arange(256) / 255.0).astype(np.float32).reshape(16, 16)
    one, zero = np.ones_like(u), np.zeros_like(u)
    assert np.array_equal(decode_one(50, b, 16), np.stack([u, u, u, one], -1))           # L8
    assert np.array_equal(decode_one(28, b, 16), np.stack([zero, zero, zero, u], -1))    # A8
    lo = ((b & 15) / 15.0).astype(np.float32)
    hi = ((b >> 4) / 15.0).astype(np.float32)
    assert np.array_equal(decode_one(52, b, 16), np.stack([lo, lo, lo, hi], -1))         # A4L4


def test_a8l8_l16_v8u8_every_pixel():
    raw = all_bytes_16()
    low, high = raw[:, 0::2], raw[:, 1::2]
    l = (low / 255.0).astype(np.float32)
    a = (high / 255.0).astype(np.float32)
    one = np.ones_like(l)
    assert np.array_equal(decode_one(51, raw, 256), np.stack([l, l, l, a], -1))          # A8L8
    l16 = ((low.astype(np.int64) | (high.astype(np.int64) << 8)) / 65535.0).astype(np.float32)
    assert np.array_equal(decode_one(81, raw, 256), np.stack([l16, l16, l16, one], -1))  # L16
    u, v = snorm8(low), snorm8(high)
    assert np.array_equal(decode_one(60, raw, 256), np.stack([u, v, one, one], -1))      # V8U8


def test_q8w8v8u8_signed_four_channels():
    rng = np.random.default_rng(3)
    raw = rng.integers(0, 256, (8, 64), dtype=np.uint8)
    px = raw.reshape(8, 16, 4)
    expect = np.stack([snorm8(px[..., 0]), snorm8(px[..., 1]), snorm8(px[..., 2]),
                       snorm8(px[..., 3])], -1)
    assert np.array_equal(decode_one(63, raw, 16), expect)
    assert decode_one(63, np.array([[0x80, 0x81, 0x7F, 0x00]], np.uint8), 1).tolist() == \
        [[[-1.0, -1.0, 1.0, 0.0]]]


def test_dxt1_one_bit_alpha_block():
    # c0 = 0x0000 ≤ c1 = 0xFFFF: 3 colours + transparent black; indices 0, 1, 2, 3 repeated.
    block = np.array([[0x00, 0x00, 0xFF, 0xFF, 0xE4, 0xE4, 0xE4, 0xE4]], dtype=np.uint8)
    t = decode_one(make_fourcc("DXT1"), block, 4)
    half = F(128 / 255)
    assert t[0].tolist() == [[0, 0, 0, 1], [1, 1, 1, 1], [half, half, half, 1], [0, 0, 0, 0]]


def test_p8_and_a8p8_through_the_palette_every_index():
    rng = np.random.default_rng(5)
    pal = rng.integers(0, 256, (256, 4), dtype=np.uint8)
    idx = np.arange(256, dtype=np.uint8).reshape(16, 16)
    tex = TextureMemory("2d", 41, [[surface(41, idx, 16)]])
    got = decode_levels(tex, palette=pal).faces[0][0]
    assert np.array_equal(got, (pal[idx] / 255.0).astype(np.float32))
    raw = all_bytes_16()
    tex = TextureMemory("2d", 40, [[surface(40, raw, 256)]])
    got = decode_levels(tex, palette=pal).faces[0][0]
    expect = pal[raw[:, 0::2]].astype(np.float64)
    expect[..., 3] = raw[:, 1::2]
    assert np.array_equal(got, (expect / 255.0).astype(np.float32))


def test_p8_without_a_palette_is_refused():
    from pyd3d9.errors import InvalidCallError
    tex = TextureMemory("2d", 41, [[surface(41, np.zeros((1, 1), np.uint8), 1)]])
    with pytest.raises(InvalidCallError, match="palette"):
        decode_levels(tex)


def test_srgb_linearises_rgb_not_alpha_before_filtering():
    raw = np.array([[0, 0, 0, 255, 255, 255, 255, 128]], dtype=np.uint8)   # B,G,R,A ×2
    tex = TextureMemory("2d", 21, [[surface(21, raw, 2)]])
    lin = decode_levels(tex, srgb=True).faces[0][0]
    assert lin[0, 0].tolist() == [0.0, 0.0, 0.0, 1.0]
    assert lin[0, 1].tolist() == [1.0, 1.0, 1.0, float(F(128 / 255))]
    mid = np.array([[128, 128, 128, 255]], dtype=np.uint8)
    lin = decode_levels(TextureMemory("2d", 21, [[surface(21, mid, 1)]]), srgb=True).faces[0][0]
    c = float(F(128 / 255))        # the texel as float32, then the formula in float64
    assert lin[0, 0, 0] == np.float32(((c + 0.055) / 1.055) ** 2.4)
    # filtering then blends linear values: half way between black and white is 0.5 linear.
    img = decode_levels(tex, srgb=True)
    out = both(img, states(MAGFILTER=2, ADDRESSU=3, SRGBTEXTURE=1), [(0.5, 0.5)])
    assert out[0].tolist() == [0.5, 0.5, 0.5, float(F(1) + F(0.5) * (F(128 / 255) - F(1)))]


def test_volume_levels_decode_per_slice():
    raw = np.arange(2 * 2 * 8, dtype=np.uint8).reshape(2, 2, 8)
    vol = VolumeMemory(21, 2, 2, 2, 8, 16, raw)
    img = decode_levels(TextureMemory("volume", 21, [[vol]]))
    t = img.faces[0][0]
    assert t.shape == (2, 2, 2, 4)
    assert t[1, 1, 1].tolist() == [float(F(v / 255)) for v in (30, 29, 28, 31)]


def test_cache_decodes_once_per_generation():
    raw = np.zeros((2, 8), dtype=np.uint8)
    tex = TextureMemory("2d", 21, [[surface(21, raw, 2)]])
    cache = TexelCache()
    first = cache.get(tex)
    assert cache.get(tex) is first
    assert not first.faces[0][0].flags.writeable
    tex.levels[0][0].bits[0, 2] = 255          # red of texel (0, 0), not announced yet:
    assert cache.get(tex) is first              # the generation says nothing changed
    tex.levels[0][0].touch()
    second = cache.get(tex)
    assert second is not first and second.faces[0][0][0, 0, 0] == 1.0
    assert cache.get(tex, srgb=True) is not second       # SRGBTEXTURE is part of the key
    tex.lod = 3
    assert cache.get(tex).lod == 3 and cache.get(tex).faces is second.faces
    del tex, first, second
    gc.collect()
    assert len(cache) == 0


def test_cache_keys_the_palette_only_for_palettized_formats(monkeypatch):
    import pyd3d9.texels as texels
    decodes = []
    real = texels.decode_levels
    monkeypatch.setattr(texels, "decode_levels", lambda *a: decodes.append(a) or real(*a))
    pal_a = np.zeros((256, 4), np.uint8)
    pal_a[7] = (10, 20, 30, 255)
    pal_b = pal_a.copy()
    pal_b[7] = (40, 50, 60, 255)
    p8 = TextureMemory("2d", 41, [[surface(41, np.full((1, 1), 7, np.uint8), 1)]])
    argb = TextureMemory("2d", 21, [[surface(21, np.zeros((1, 4), np.uint8), 1)]])
    cache = TexelCache()
    assert cache.get(p8, palette=pal_a).faces[0][0][0, 0].tolist() == \
        [float(F(v / 255)) for v in (10, 20, 30, 255)]
    assert cache.get(p8, palette=pal_b).faces[0][0][0, 0, 0] == F(40 / 255)
    again = cache.get(p8, palette=pal_a.copy())       # pal_b replaced the entry: decoded anew
    assert cache.get(p8, palette=pal_a) is again       # equal bytes, the same entry
    first = cache.get(argb, palette=pal_a)
    assert cache.get(argb, palette=pal_b) is first and cache.get(argb) is first
    assert len(decodes) == 4 and len(cache) == 2       # p8 three times, argb once


def test_cache_for_sampler_reads_srgbtexture_from_the_state_row():
    mid = np.array([[128, 128, 128, 255]], dtype=np.uint8)
    tex = TextureMemory("2d", 21, [[surface(21, mid, 1)]])
    cache = TexelCache()
    plain = cache.for_sampler(tex, states())
    lin = cache.for_sampler(tex, states(SRGBTEXTURE=100))
    assert plain.faces[0][0][0, 0, 0] == F(128 / 255)
    assert lin.faces[0][0][0, 0, 0] < plain.faces[0][0][0, 0, 0]
    assert cache.for_sampler(tex, states(SRGBTEXTURE=1)) is lin
