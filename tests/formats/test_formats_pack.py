"""Colour pack/unpack: exact bytes per format, round trips, specials, sub-rectangles."""

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import (color_to_d3dcolor, d3dcolor_to_rgba, format_info, make_fourcc,
                            pack_d3dcolor_fill, pack_rect, pack_rgba, unpack_rect, unpack_rgba)

NAN, INF = float("nan"), float("inf")


def px(*rgba):
    return np.array([[rgba]], dtype=np.float32)


def packed(fmt, *rgba):
    return pack_rgba(fmt, px(*rgba)).ravel().tolist()


def unpacked(fmt, byte_list):
    mem = np.array([byte_list], dtype=np.uint8)
    return unpack_rgba(fmt, mem, 1, 1)[0, 0].tolist()


# --- exact bytes of known pixels --------------------------------------------------------------

@pytest.mark.parametrize("fmt,rgba,expected", [
    # A8R8G8B8 is bytes B, G, R, A: 0.25·255+0.5 = 64.25 → 64, 0.5·255+0.5 = 128.
    (21, (1, 0.5, 0.25, 1), [64, 128, 255, 255]),
    (22, (1, 0.5, 0.25, 0), [64, 128, 255, 255]),          # X written as ones
    (20, (1, 0.5, 0.25, 0), [64, 128, 255]),
    (32, (1, 0.5, 0.25, 0.5), [255, 128, 64, 128]),
    (33, (1, 0.5, 0.25, 0), [255, 128, 64, 255]),
    (23, (1, 0.5, 0.25, 1), [0x08, 0xFC]),                 # r31 g32 b8
    (24, (1, 0.5, 0.25, 0), [0x08, 0xFE]),                 # x1 r31 g16 b8
    (25, (1, 0.5, 0.25, 0.49), [0x08, 0x7E]),
    (25, (1, 0.5, 0.25, 0.5), [0x08, 0xFE]),
    (26, (1, 0.5, 0.25, 0.75), [0x84, 0xBF]),              # a11 r15 g8 b4
    (30, (1, 0.5, 0.25, 0), [0x84, 0xFF]),
    (27, (1, 0.5, 0.25, 1), [0xF1]),                       # r7 g4 b1
    (28, (0.3, 0.3, 0.3, 0.5), [128]),
    (29, (1, 0.5, 0.25, 0.5), [0xF1, 0x80]),
    (31, (1, 0.5, 0.25, 1 / 3), [0xFF, 0x03, 0x08, 0x50]),  # a1 b256 g512 r1023
    (35, (1, 0.5, 0.25, 1 / 3), [0x00, 0x01, 0xF8, 0x7F]),
    (34, (0.25, 0.5, 0, 0), [0x00, 0x40, 0x00, 0x80]),
    (36, (1, 0.5, 0.25, 0), [0xFF, 0xFF, 0x00, 0x80, 0x00, 0x40, 0x00, 0x00]),
    (50, (0.5, 0.5, 0.5, 0), [128]),
    (50, (1, 0, 0, 1), [54]),                              # luma 0.2125·255 + 0.5 = 54.69
    (51, (0.5, 0.5, 0.5, 1), [128, 255]),
    (52, (1, 1, 1, 0.5), [0x8F]),
    (81, (0.5, 0.5, 0.5, 1), [0x00, 0x80]),
    (60, (0.5, -0.5, 0, 0), [0x40, 0xC0]),                 # ±63.5 rounds away from zero
    (61, (1, -1, 0.5, 0), [0x2F, 0x82]),                   # l32 v-15 u15
    (62, (-1, 1, 1, 0), [0x81, 0x7F, 0xFF, 0xFF]),
    (63, (0.5, -0.5, 1, -1), [0x40, 0xC0, 0x7F, 0x81]),
    (64, (1, -1, 0, 0), [0xFF, 0x7F, 0x01, 0x80]),
    (67, (1, -1, 0, 1), [0xFF, 0x05, 0x08, 0xC0]),
    (110, (0.5, 0, -0.5, 1), [0x00, 0x40, 0x00, 0x00, 0x00, 0xC0, 0xFF, 0x7F]),
    (117, (1, -1, 0.3, 0.3), [0x7F, 0x81]),
    (111, (0.5, 9, 9, 9), [0x00, 0x38]),
    (112, (1, -2, 9, 9), [0x00, 0x3C, 0x00, 0xC0]),
    (113, (1, 2, -2, 0.5), [0x00, 0x3C, 0x00, 0x40, 0x00, 0xC0, 0x00, 0x38]),
    (114, (1.5, 9, 9, 9), [0x00, 0x00, 0xC0, 0x3F]),
    (115, (1.5, -2, 9, 9), [0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x00, 0xC0]),
])
def test_known_pixels(fmt, rgba, expected):
    assert packed(fmt, *rgba) == expected


@pytest.mark.parametrize("fmt,mem,expected", [
    (21, [64, 128, 255, 0], [1.0, 128 / 255, 64 / 255, 0.0]),
    (22, [64, 128, 255, 0], [1.0, 128 / 255, 64 / 255, 1.0]),  # X reads a = 1
    (23, [0x08, 0xFC], [1.0, 32 / 63, 8 / 31, 1.0]),
    (28, [51], [0.0, 0.0, 0.0, 0.2]),                          # A8 → (0, 0, 0, a)
    (50, [51], [0.2, 0.2, 0.2, 1.0]),
    (51, [51, 102], [0.2, 0.2, 0.2, 0.4]),
    (34, [0xFF, 0xFF, 0x00, 0x00], [1.0, 0.0, 1.0, 1.0]),      # G16R16 → (r, g, 1, 1)
    (111, [0x00, 0x38], [0.5, 1.0, 1.0, 1.0]),                 # R16F → (r, 1, 1, 1)
    (115, [0, 0, 0xC0, 0x3F, 0, 0, 0, 0xC0], [1.5, -2.0, 1.0, 1.0]),
    (60, [0x81, 0x7F], [-1.0, 1.0, 1.0, 1.0]),                 # V8U8: u low byte → r, v → g
    (60, [0x80, 0x40], [-1.0, 64 / 127, 1.0, 1.0]),            # −128 reads −1
    (61, [0x2F, 0x82], [1.0, -1.0, 32 / 63, 1.0]),
    (62, [0x7F, 0x81, 0x33, 0x00], [1.0, -1.0, 0.2, 1.0]),
    (63, [0x7F, 0x00, 0x81, 0x40], [1.0, 0.0, -1.0, 64 / 127]),
    (67, [0xFF, 0x05, 0x08, 0xC0], [1.0, -1.0, 0.0, 1.0]),
    (117, [0x00, 0x00], [0.0, 0.0, 1.0, 1.0]),                 # C = sqrt(1 − u² − v²)
    (117, [0x7F, 0x00], [1.0, 0.0, 0.0, 1.0]),
    (117, [0x7F, 0x7F], [1.0, 1.0, 0.0, 1.0]),                 # 1 − u² − v² < 0 → 0
])
def test_sampled_values(fmt, mem, expected):
    assert unpacked(fmt, mem) == np.float32(expected).tolist()


def test_cxv8u8_derived_channel():
    u, v = 76 / 127, 51 / 127
    got = unpacked(117, [76, 51])
    assert got[2] == np.float32(np.sqrt(1 - np.float64(np.float32(u)) ** 2 - np.float64(np.float32(v)) ** 2))


# --- specials --------------------------------------------------------------------------------

def test_nan_inf_and_out_of_range_unorm():
    assert packed(21, NAN, NAN, NAN, NAN) == [0, 0, 0, 0]
    assert packed(21, -1, 2, INF, -INF) == [255, 255, 0, 0]
    assert packed(21, -0.0, 1e-30, 1.0000001, 0.999) == [255, 0, 0, 255]
    assert packed(23, INF, NAN, -INF, 0) == [0x00, 0xF8]
    assert packed(31, 2, -2, NAN, 7) == [0xFF, 0x03, 0x00, 0xC0]


def test_nan_and_clamp_snorm():
    assert packed(60, NAN, -7, 0, 0) == [0x00, 0x81]
    assert packed(64, INF, -INF, 0, 0) == [0xFF, 0x7F, 0x01, 0x80]


def test_float_formats_keep_specials():
    out = pack_rgba(116, px(NAN, INF, -INF, -0.0)).view(np.float32).ravel()
    assert np.isnan(out[0]) and out[1] == INF and out[2] == -INF and np.signbit(out[3])
    half = pack_rgba(113, px(65520.0, -1e9, 1e-8, NAN)).view(np.uint16).ravel()
    assert half[:3].tolist() == [0x7C00, 0xFC00, 0x0000]
    assert (half[3] & 0x7C00) == 0x7C00 and (half[3] & 0x3FF) != 0
    back = unpack_rgba(113, pack_rgba(113, px(NAN, INF, 1, 2)), 1, 1)[0, 0]
    assert np.isnan(back[0]) and back[1] == INF and back[2:].tolist() == [1.0, 2.0]


def test_float64_input_is_rounded_to_float32_first():
    # 0.5 + 2^-30 is 0.5 in float32, so 8-bit it is 128 whatever float64 would say.
    rgba = np.array([[[0.5 + 2 ** -30, 0, 0, 0]]], dtype=np.float64)
    assert pack_rgba(21, rgba).ravel()[2] == 128


# --- round trips ------------------------------------------------------------------------------

def _all_codes(nbytes, count=None, seed=0):
    """Memory (1, n·nbytes) holding every 8/16-bit code, or `count` random wider codes."""
    if nbytes == 1:
        return np.arange(256, dtype=np.uint8)[None, :]
    if nbytes == 2:
        return np.arange(65536, dtype=np.uint16).view(np.uint8)[None, :]
    rng = np.random.default_rng(seed)
    return rng.integers(0, 256, size=(1, count * nbytes), dtype=np.uint8)


@pytest.mark.parametrize("fmt", [27, 28, 50, 52, 23, 25, 26, 29, 51, 81, 21, 32, 31, 35, 34, 36, 20])
def test_unorm_round_trip_every_code(fmt):
    """pack(unpack(x)) == x: all 256 / 65536 codes of 8- and 16-bit pixels, random wider ones."""
    info = format_info(fmt)
    mem = _all_codes(info.bytes_per_pixel, count=65536)
    n = mem.shape[1] // info.bytes_per_pixel
    again = pack_rgba(fmt, unpack_rgba(fmt, mem, n, 1))
    assert np.array_equal(again, mem)


def test_every_8bit_channel_value_round_trips():
    """Each of B, G, R, A takes all 256 values, in every 8-bit-channel RGB(A) format."""
    v = np.arange(256, dtype=np.uint8)
    mem = np.stack([v, v[::-1], np.roll(v, 77), np.roll(v, 3)], axis=-1).reshape(1, -1)
    for fmt in (21, 32):
        assert np.array_equal(pack_rgba(fmt, unpack_rgba(fmt, mem, 256, 1)), mem)
    rgba = unpack_rgba(21, mem, 256, 1)[0]
    assert np.array_equal(rgba[:, 0] * np.float32(255), np.roll(v, 77).astype(np.float32))


def test_x_formats_round_trip_when_x_is_set():
    for fmt, xmask in ((22, np.uint32(0xFF000000)), (33, np.uint32(0xFF000000))):
        words = np.random.default_rng(1).integers(0, 2 ** 32, 4096, dtype=np.uint64).astype(np.uint32) | xmask
        mem = words.view(np.uint8)[None, :]
        assert np.array_equal(pack_rgba(fmt, unpack_rgba(fmt, mem, 4096, 1)), mem)
    for fmt, xmask in ((24, 0x8000), (30, 0xF000)):
        mem = (np.arange(65536, dtype=np.uint16) | np.uint16(xmask)).view(np.uint8)[None, :]
        assert np.array_equal(pack_rgba(fmt, unpack_rgba(fmt, mem, 65536, 1)), mem)


def test_r5g6b5_all_65536_values_exact():
    words = np.arange(65536, dtype=np.uint16)
    rgba = unpack_rgba(23, words.view(np.uint8)[None, :], 65536, 1)[0]
    r, g, b = words >> 11, (words >> 5) & 63, words & 31
    assert np.array_equal(rgba[:, 0], (r / 31).astype(np.float32))
    assert np.array_equal(rgba[:, 1], (g / 63).astype(np.float32))
    assert np.array_equal(rgba[:, 2], (b / 31).astype(np.float32))
    assert (rgba[:, 3] == 1).all()


def test_every_5bit_value_round_trips():
    for k in range(32):
        for fmt in (23, 24, 25):
            v = np.float32(k / 31)
            mem = pack_rgba(fmt, px(v, 0, v, 1))
            assert unpacked(fmt, mem.ravel().tolist())[0] == v
            assert unpacked(fmt, mem.ravel().tolist())[2] == v


@pytest.mark.parametrize("fmt,bad_byte_fields", [
    (60, [(0, 8), (8, 8)]), (63, [(0, 8), (8, 8), (16, 8), (24, 8)]),
    (61, [(0, 5), (5, 5)]), (117, [(0, 8), (8, 8)]),
])
def test_snorm_round_trip_except_most_negative(fmt, bad_byte_fields):
    """Every code round-trips except −2ⁿ⁻¹, which reads −1 and writes back as −(2ⁿ⁻¹ − 1)."""
    info = format_info(fmt)
    mem = _all_codes(info.bytes_per_pixel, count=65536)
    n = mem.shape[1] // info.bytes_per_pixel
    word = np.zeros(n, dtype=np.uint64)
    for k in range(info.bytes_per_pixel):
        word |= mem[0, k::info.bytes_per_pixel].astype(np.uint64) << np.uint64(8 * k)
    ok = np.ones(n, dtype=bool)
    for shift, bits in bad_byte_fields:
        ok &= ((word >> np.uint64(shift)) & np.uint64((1 << bits) - 1)) != (1 << (bits - 1))
    again = pack_rgba(fmt, unpack_rgba(fmt, mem, n, 1))
    same = (again.reshape(n, -1) == mem.reshape(n, -1)).all(axis=1)
    assert same[ok].all() and not same[~ok].any()


def test_half_formats_round_trip_every_non_nan_code():
    codes = np.arange(65536, dtype=np.uint16)
    keep = ~(((codes & 0x7C00) == 0x7C00) & ((codes & 0x3FF) != 0))
    mem = codes[keep].view(np.uint8)[None, :]
    n = int(keep.sum())
    assert np.array_equal(pack_rgba(111, unpack_rgba(111, mem, n, 1)), mem)


# --- regions ----------------------------------------------------------------------------------

def test_unpack_accepts_a_slice_of_a_padded_surface():
    surface = np.arange(6 * 40, dtype=np.uint8).reshape(6, 40)   # pitch 40 > 8·4
    view = surface[2:5, 3 * 4:7 * 4]
    got = unpack_rgba(21, view, 4, 3)
    assert got.shape == (3, 4, 4)
    b, g, r, a = surface[2, 12:16]
    assert got[0, 0].tolist() == (np.float32([r, g, b, a]) / np.float32(255)).tolist()
    assert np.array_equal(unpack_rect(21, surface, 3, 2, 7, 5), got)


def test_pack_rect_writes_only_its_rect():
    surface = np.full((6, 8 * 4), 7, dtype=np.uint8)
    colour = np.broadcast_to(np.float32([1, 0.5, 0.25, 1]), (2, 3, 4))
    pack_rect(21, surface, 2, 1, colour)
    expected = np.full((6, 32), 7, dtype=np.uint8)
    expected[1:3, 8:20] = np.tile([64, 128, 255, 255], 3)
    assert np.array_equal(surface, expected)


def test_pack_rect_on_565_keeps_neighbours():
    surface = np.zeros((2, 8), dtype=np.uint8)
    pack_rect(23, surface, 1, 1, px(1, 1, 1, 1))
    assert surface.tolist() == [[0] * 8, [0, 0, 0xFF, 0xFF, 0, 0, 0, 0]]


def _read_only(m):
    m = m.copy()
    m.flags.writeable = False
    return m


@pytest.mark.parametrize("call", [
    lambda m: unpack_rect(21, m, 0, 0, 5, 1),            # past the right edge
    lambda m: unpack_rect(21, m, 2, 0, 2, 1),            # empty
    lambda m: pack_rect(21, m, 0, 3, px(1, 1, 1, 1)),    # below the bottom
    lambda m: unpack_rgba(21, m, 4, 4),                  # more rows than memory
    lambda m: unpack_rgba(21, m.astype(np.uint16), 1, 1),
    lambda m: unpack_rgba(21, m, 0, 1),
    lambda m: pack_rgba(21, np.zeros((2, 2, 3))),
    lambda m: pack_rgba(41, np.zeros((1, 1, 4))),        # palettized
    lambda m: unpack_rgba(make_fourcc("YUY2"), m, 2, 1),
    lambda m: pack_rgba(75, np.zeros((1, 1, 4))),        # depth
    lambda m: pack_rect(21, _read_only(m), 0, 0, px(1, 1, 1, 1)),
    lambda m: pack_rect(21, bytearray(16), 0, 0, px(1, 1, 1, 1)),
])
def test_bad_regions_and_formats_are_invalidcall(call):
    with pytest.raises(InvalidCallError):
        call(np.zeros((3, 16), dtype=np.uint8))


# --- D3DCOLOR -----------------------------------------------------------------------------------

def test_d3dcolor_conversions():
    assert d3dcolor_to_rgba(0x80FF4000).tolist() == np.float32([1.0, 64 / 255, 0.0, 128 / 255]).tolist()
    assert d3dcolor_to_rgba([0xFF000000, 0x000000FF]).shape == (2, 4)
    assert color_to_d3dcolor([1.0, 0.25, 0.0, 0.5]) == 0x80FF4000
    assert color_to_d3dcolor([NAN, 2.0, -1.0, 1.0]) == 0xFF00FF00
    every = np.arange(256, dtype=np.uint32) * np.uint32(0x01010101)
    assert np.array_equal(color_to_d3dcolor(d3dcolor_to_rgba(every)), every)


@pytest.mark.parametrize("fmt,colour,expected", [
    (21, 0x11223344, "44332211"),
    (22, 0x00112233, "332211ff"),
    (20, 0x00112233, "332211"),
    (32, 0x11223344, "22334411"),
    (23, 0xFF808080, "1084"),                 # 128/255·31 + 0.5 = 16.06 → 16; ·63 → 32
    (25, 0x7FFFFFFF, "ff7f"),                 # alpha 127/255 → 0
    (35, 0x80808080, "020a28a0"),             # 10-bit 514, 2-bit 2
    (28, 0x80FFFFFF, "80"),
    (114, 0x00800000, np.float32(128 / 255).tobytes().hex()),
    (111, 0x00FF0000, "003c"),
])
def test_fill_pixels(fmt, colour, expected):
    assert pack_d3dcolor_fill(fmt, colour).hex() == expected


def test_fill_is_exact_for_every_byte_and_unorm_rule_for_5_bits():
    for k in range(256):
        c = (k << 24) | (k << 16) | ((255 - k) << 8) | (k ^ 0x5A)
        assert pack_d3dcolor_fill(21, c) == bytes([k ^ 0x5A, 255 - k, k, k])
        word = int.from_bytes(pack_d3dcolor_fill(23, c), "little")
        assert word >> 11 == (62 * k + 255) // 510
        assert (word >> 5) & 63 == (126 * (255 - k) + 255) // 510


@pytest.mark.parametrize("fmt", [75, make_fourcc("DXT1"), 41, 60, 100])
def test_fill_of_non_colour_formats_is_invalidcall(fmt):
    with pytest.raises(InvalidCallError):
        pack_d3dcolor_fill(fmt, 0)


PACKABLE = [20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 50, 51, 52,
            60, 61, 62, 63, 64, 67, 81, 110, 111, 112, 113, 114, 115, 116, 117]


@pytest.mark.parametrize("fmt", PACKABLE)
def test_pack_is_idempotent_through_unpack(fmt):
    """Whatever is written (NaN and infinities included), reading it back and writing it again
    gives the same bytes."""
    rng = np.random.default_rng(fmt)
    rgba = rng.uniform(-1.5, 1.5, (7, 9, 4)).astype(np.float32)
    rgba[0, :4, 0] = [np.nan, np.inf, -np.inf, -0.0]
    mem = pack_rgba(fmt, rgba)
    assert mem.shape == (7, 9 * format_info(fmt).bytes_per_pixel)
    assert np.array_equal(pack_rgba(fmt, unpack_rgba(fmt, mem, 9, 7)), mem)
