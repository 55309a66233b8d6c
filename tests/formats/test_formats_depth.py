"""Depth codes and stencil bits of every depth format (spec §7)."""

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import (depth_to_uint, float24_to_float, float_to_float24,
                            read_depth_stencil, uint_to_depth, unpack_rgba, write_depth_stencil)

D16_LOCKABLE, D32, D15S1, D24S8, D24X8, D24X4S4, D16, D32F, D24FS8 = 70, 71, 73, 75, 77, 79, 80, 82, 83
Z = np.float32([0.0, 0.5, 1.0, np.nan, 2.0, -1.0, 0.25, 1 / 3])


@pytest.mark.parametrize("fmt,expected", [
    (D16, [0, 32768, 65535, 0, 65535, 0, 16384, 21845]),          # round(z·65535)
    (D16_LOCKABLE, [0, 32768, 65535, 0, 65535, 0, 16384, 21845]),
    (D15S1, [0, 16384, 32767, 0, 32767, 0, 8192, 10922]),
    (D24S8, [0, 8388608, 16777215, 0, 16777215, 0, 4194304, 5592405]),
    (D24X8, [0, 8388608, 16777215, 0, 16777215, 0, 4194304, 5592405]),
    # float32(1/3) = 0.333333343…, so D32 gets floor(0.333333343·(2^32−1) + 0.5), not 2^32/3.
    (D32, [0, 2147483648, 4294967295, 0, 4294967295, 0, 1073741824, 1431655808]),
    (D24FS8, [0, 0xE00000, 0xF00000, 0, 0xF00000, 0, 0xD00000, 0xD55555]),   # e = 15 + log2
    (D32F, np.float32([0, 0.5, 1, 0, 1, 0, 0.25, 1 / 3]).view(np.uint32).tolist()),
])
def test_depth_codes(fmt, expected):
    codes = depth_to_uint(fmt, Z)
    assert codes.dtype == np.uint32
    assert codes.tolist() == expected


def test_d32_is_exact_near_one():
    z = np.nextafter(np.float32(1), np.float32(0))          # 1 − 2^-24
    # (1 − 2^-24)(2^32 − 1) + 0.5 = 2^32 − 257 + 2^-24 + 0.5, which truncates to 2^32 − 257.
    assert int(depth_to_uint(D32, z)) == 2 ** 32 - 257


@pytest.mark.parametrize("fmt,bits", [(D16, 16), (D15S1, 15)])
def test_integer_depth_codes_round_trip(fmt, bits):
    codes = np.arange(1 << bits)
    assert np.array_equal(depth_to_uint(fmt, uint_to_depth(fmt, codes)), codes)


def test_d24_codes_round_trip_sample():
    codes = np.concatenate([np.arange(0, 1 << 24, 97), np.arange((1 << 24) - 300, 1 << 24)])
    assert np.array_equal(depth_to_uint(D24S8, uint_to_depth(D24S8, codes)), codes)


def test_float24_encoding():
    z = np.float32([1.0, 0.5, 2.0 ** -14, 2.0 ** -34, 2.0 ** -35, 3 * 2.0 ** -35,
                    1 + 0, 0.75, 2.0 ** -14 * (1 - 2.0 ** -20)])
    assert float_to_float24(z).tolist() == [0xF00000, 0xE00000, 0x100000, 1, 0, 2,
                                            0xF00000, 0xE80000, 0x0FFFFF]
    # rounding of the 3 dropped mantissa bits: nearest, ties to even
    base = np.float32(0.5).view(np.uint32)
    near = np.uint32([base + 3, base + 4, base + 5, base + 12]).view(np.float32)
    assert float_to_float24(near).tolist() == [0xE00000, 0xE00000, 0xE00001, 0xE00002]
    assert float24_to_float([0xF00000, 0xE00001, 1, 0xFFFFFF]).tolist() == [
        1.0, 0.5 + 2.0 ** -21, 2.0 ** -34, 2.0 - 2.0 ** -20]


def test_float24_round_trip_and_order():
    codes = np.concatenate([np.arange(0, 0xF00001, 61), np.arange(0xFFF00, 0x100100)])
    assert np.array_equal(float_to_float24(float24_to_float(codes)), codes)
    z = np.sort(np.random.default_rng(3).random(20000).astype(np.float32))
    assert np.all(np.diff(depth_to_uint(D24FS8, z).astype(np.int64)) >= 0)


def test_d32f_clamps_and_drops_negative_zero():
    codes = depth_to_uint(D32F, np.float32([-0.0, np.nan, np.inf, 0.3]))
    assert codes.tolist() == [0, 0, 0x3F800000, int(np.float32(0.3).view(np.uint32))]
    assert uint_to_depth(D32F, codes).tolist() == np.float32([0, 0, 1, 0.3]).tolist()


def test_d24s8_layout_and_write_with_mask_preserves_stencil():
    mem = np.zeros((2, 3 * 4), dtype=np.uint8)
    write_depth_stencil(D24S8, mem, 3, 2, depth_stored=depth_to_uint(D24S8, 1.0), stencil=0x5A)
    assert mem[0, :4].tolist() == [0x5A, 0xFF, 0xFF, 0xFF]      # S7–0 in the low byte
    mask = np.array([[True, False, True], [False, True, False]])
    write_depth_stencil(D24S8, mem, 3, 2, depth_stored=np.full((2, 3), 0x123456), mask=mask)
    depth, stencil = read_depth_stencil(D24S8, mem, 3, 2)
    assert depth.tolist() == [[0x123456, 0xFFFFFF, 0x123456], [0xFFFFFF, 0x123456, 0xFFFFFF]]
    assert (stencil == 0x5A).all()
    assert mem[0, :4].tolist() == [0x5A, 0x56, 0x34, 0x12]


def test_stencil_write_mask_and_depth_kept():
    mem = np.zeros((1, 8), dtype=np.uint8)
    write_depth_stencil(D24S8, mem, 2, 1, depth_stored=777, stencil=0b10101010)
    write_depth_stencil(D24S8, mem, 2, 1, stencil=np.array([[0b01010101, 0xFF]]),
                        stencil_write_mask=0x0F)
    depth, stencil = read_depth_stencil(D24S8, mem, 2, 1)
    assert stencil.tolist() == [[0b10100101, 0b10101111]] and depth.tolist() == [[777, 777]]


def test_small_stencil_formats():
    mem = np.zeros((1, 2), dtype=np.uint8)
    write_depth_stencil(D15S1, mem, 1, 1, depth_stored=0x7FFF, stencil=3)
    assert mem.tolist() == [[0xFF, 0xFF]]
    write_depth_stencil(D15S1, mem, 1, 1, stencil=0)
    assert mem.tolist() == [[0xFE, 0xFF]] and read_depth_stencil(D15S1, mem, 1, 1)[0].tolist() == [[0x7FFF]]
    mem4 = np.zeros((1, 4), dtype=np.uint8)
    write_depth_stencil(D24X4S4, mem4, 1, 1, depth_stored=0xABCDEF, stencil=0xFF)
    assert mem4.tolist() == [[0x0F, 0xEF, 0xCD, 0xAB]]           # X bits stay 0, S is 4 bits
    assert read_depth_stencil(D24X4S4, mem4, 1, 1)[1].tolist() == [[0x0F]]
    mem16 = np.zeros((1, 2), dtype=np.uint8)
    write_depth_stencil(D16, mem16, 1, 1, depth_stored=depth_to_uint(D16, 0.5))
    assert mem16.tolist() == [[0x00, 0x80]]


def test_read_of_formats_without_stencil_and_view():
    mem = np.zeros((2, 4), dtype=np.uint8)
    write_depth_stencil(D24X8, mem, 1, 2, depth_stored=np.array([[0xFFFFFF], [0]]))
    depth, stencil = read_depth_stencil(D24X8, mem, 1, 2)
    assert depth.tolist() == [[0xFFFFFF], [0]] and stencil.tolist() == [[0], [0]]
    assert unpack_rgba(D24X8, mem, 1, 2)[:, 0].tolist() == [[1, 1, 1, 1], [0, 0, 0, 1]]


@pytest.mark.parametrize("call", [
    lambda m: write_depth_stencil(D24X8, m, 1, 1, stencil=1),        # no stencil bits
    lambda m: write_depth_stencil(D24S8, m, 1, 1, depth_stored=1, mask=np.ones((2, 2), bool)),
    lambda m: read_depth_stencil(21, m, 1, 1),                        # not a depth format
    lambda m: depth_to_uint(21, 0.5),
    lambda m: read_depth_stencil(D24S8, m, 3, 1),                     # too small
    lambda m: depth_to_uint(85, 0.5),                                 # S8_LOCKABLE has no depth
    lambda m: write_depth_stencil(D24S8, m, 1, 1, depth_stored=0.5),  # floats, not codes
    lambda m: write_depth_stencil(D16, m[:, ::2], 1, 1, depth_stored=1),
])
def test_depth_errors(call):
    with pytest.raises(InvalidCallError):
        call(np.zeros((1, 8), dtype=np.uint8))
