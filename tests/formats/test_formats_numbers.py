"""The exact UNORM/SNORM rules, float16 patterns and sRGB curves."""

import math
from fractions import Fraction

import numpy as np
import pytest

from pyd3d9.formats import (float_to_half_bits, float_to_snorm, float_to_unorm,
                            half_bits_to_float, linear_to_srgb, snorm_to_float,
                            srgb_to_linear, unorm_to_float)


def _reference_unorm(x: float, bits: int) -> int:
    """The §11.10 rule with exact rationals."""
    if math.isnan(x):
        x = 0.0
    x = min(max(x, 0.0), 1.0)
    return math.floor(Fraction(x) * ((1 << bits) - 1) + Fraction(1, 2))


@pytest.mark.parametrize("bits", [1, 2, 3, 4, 5, 6, 8, 10, 15, 16, 24, 32])
def test_unorm_rule_is_exact(bits):
    rng = np.random.default_rng(bits)
    x = np.concatenate([
        rng.random(3000).astype(np.float32),
        # values right at and around the rounding boundaries (k + 0.5) / (2^n - 1)
        ((np.arange(0, 600) + 0.5) / ((1 << bits) - 1)).astype(np.float32),
        np.nextafter(((np.arange(0, 600) + 0.5) / ((1 << bits) - 1)).astype(np.float32), np.float32(0)),
        np.float32([0, 1, 0.5, 1e-30, 1e-45, -0.0, np.nan, np.inf, -np.inf, 2, -3, 0.99999994]),
    ])
    got = float_to_unorm(x, bits)
    assert got.dtype == np.uint32
    assert got.tolist() == [_reference_unorm(float(v), bits) for v in x]


@pytest.mark.parametrize("bits", [1, 2, 4, 5, 6, 8, 10, 16, 24])
def test_unorm_codes_round_trip(bits):
    codes = np.arange(min(1 << bits, 1 << 20), dtype=np.int64)
    if bits == 24:
        codes = np.concatenate([codes, np.arange((1 << 24) - 4096, 1 << 24)])
    assert np.array_equal(float_to_unorm(unorm_to_float(codes, bits), bits), codes)


def test_unorm_to_float_values():
    assert unorm_to_float([0, 128, 255], 8).tolist() == np.float32([0, 128 / 255, 1]).tolist()
    assert unorm_to_float([0xFFFFFFFF], 32).tolist() == [1.0]


def test_snorm_rule():
    assert float_to_snorm([1, -1, 0.5, -0.5, 0.0, -0.0, np.nan, 3, -3], 8).tolist() == [
        0x7F, 0x81, 0x40, 0xC0, 0, 0, 0, 0x7F, 0x81]
    assert float_to_snorm([-1, 1 / 15], 5).tolist() == [0b10001, 1]
    assert snorm_to_float([0x80, 0x81, 0x7F, 0xFF, 0], 8).tolist() == np.float32(
        [-1, -1, 1, -1 / 127, 0]).tolist()
    assert snorm_to_float([0x8000], 16).tolist() == [-1.0]


# --- float16 -------------------------------------------------------------------------------------

@pytest.mark.parametrize("value,bits", [
    (0.0, 0x0000), (-0.0, 0x8000), (1.0, 0x3C00), (-2.0, 0xC000), (0.5, 0x3800),
    (65504.0, 0x7BFF),            # largest finite half
    (65519.0, 0x7BFF),            # still rounds down
    (65520.0, 0x7C00),            # halfway to 65536: ties-to-even overflows to inf
    (1e9, 0x7C00), (-np.inf, 0xFC00), (np.inf, 0x7C00),
    (2.0 ** -24, 0x0001),         # smallest subnormal
    (2.0 ** -25, 0x0000),         # half of it: tie to even → 0
    (1.5 * 2.0 ** -25, 0x0001),
    (2.0 ** -14, 0x0400),         # smallest normal
    (1 + 2.0 ** -11, 0x3C00),     # tie between 1 and 1+2^-10 → even (1)
    (1 + 3 * 2.0 ** -11, 0x3C02),  # tie → even mantissa 2
])
def test_float_to_half(value, bits):
    assert int(float_to_half_bits(np.float32(value))) == bits


def test_half_nan_and_decode():
    nan_bits = int(float_to_half_bits(np.float32(np.nan)))
    assert nan_bits & 0x7C00 == 0x7C00 and nan_bits & 0x3FF
    decoded = half_bits_to_float([0x7C00, 0xFC00, 0x0001, 0x3555, 0x7BFF, 0x8000, 0x7E00])
    assert decoded.dtype == np.float32
    assert decoded[:6].tolist() == [np.inf, -np.inf, 2.0 ** -24, 0.333251953125, 65504.0, -0.0]
    assert np.signbit(decoded[5]) and np.isnan(decoded[6])


def test_half_round_trip_all_codes():
    codes = np.arange(65536, dtype=np.uint16)
    back = float_to_half_bits(half_bits_to_float(codes))
    nan = ((codes & 0x7C00) == 0x7C00) & ((codes & 0x3FF) != 0)
    assert np.array_equal(back[~nan], codes[~nan])


# --- sRGB ------------------------------------------------------------------------------------

def test_srgb_endpoints_and_mid_values():
    assert srgb_to_linear([0.0, 1.0]).tolist() == [0.0, 1.0]
    assert linear_to_srgb([0.0, 1.0]).tolist() == [0.0, 1.0]
    assert srgb_to_linear(0.5) == np.float32(((0.5 + 0.055) / 1.055) ** 2.4)
    assert linear_to_srgb(0.5) == np.float32(1.055 * 0.5 ** (1 / 2.4) - 0.055)
    assert abs(float(srgb_to_linear(0.5)) - 0.214041) < 1e-6
    assert abs(float(linear_to_srgb(0.5)) - 0.735357) < 1e-6
    # the linear segments
    assert srgb_to_linear(0.02) == np.float32(0.02 / 12.92)
    assert linear_to_srgb(0.002) == np.float32(12.92 * np.float64(np.float32(0.002)))
    assert srgb_to_linear(np.float32(0.5)).dtype == np.float32


def test_srgb_round_trip_of_8bit_values_and_specials():
    codes = np.arange(256)
    lin = srgb_to_linear(unorm_to_float(codes, 8))
    assert np.array_equal(float_to_unorm(linear_to_srgb(lin), 8), codes)
    assert np.all(np.diff(lin) > 0)
    assert np.isnan(linear_to_srgb(np.nan)) and np.isnan(srgb_to_linear(np.nan))
    assert linear_to_srgb(-1.0) == np.float32(-12.92)
