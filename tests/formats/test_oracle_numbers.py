"""Independent oracles for the number conversions both devices share: sRGB, float16, float24.

REF and HAL call the same functions in `pyd3d9.formats`, so the differential tests cannot see
a mistake in them.  Here each conversion is held against a reference written from its
definition, not from the code under test:

* sRGB (spec §7): the formula evaluated in float64 and rounded once to float32;
* float16: the IEEE 754 binary16 fields (1 sign, 5 exponent bits biased by 15, 10 mantissa
  bits; exponent 0 subnormal, 31 inf/NaN), decoded exactly and encoded with
  round-to-nearest-even computed on the integer significand;
* float24 (D24FS8's depth, `pyd3d9.formats.depth`): no sign, 4 exponent bits biased by 15,
  20 mantissa bits, exponent 0 subnormal (m · 2⁻³⁴); every one of the 2²⁴ codes is decoded
  and every code of [0, 1] encoded back; the midpoints between neighbouring values (ties)
  and the float32 values just either side of them are encoded for every code near an
  exponent boundary and a regular sample of the others.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.formats import (float24_to_float, float_to_float24, float_to_half_bits,
                            half_bits_to_float, linear_to_srgb, srgb_to_linear)

RNG_SEED = 20261219


def _f32_bits(x) -> np.ndarray:
    return np.asarray(x, np.float32).view(np.uint32)


def _dense_unit_sample(n: int = 1 << 20) -> np.ndarray:
    """float32 values covering [0, 1]: random bit patterns below 1, every k/255 and k/65535,
    the sRGB branch points and their neighbours, and a few values outside the range."""
    rng = np.random.default_rng(RNG_SEED)
    random = rng.integers(0, 0x3F800001, n, dtype=np.uint32).view(np.float32)
    points = np.float32([0.04045, 0.0031308, 0.0, 1.0])
    near = np.concatenate([np.nextafter(points, np.float32(-1)), points,
                           np.nextafter(points, np.float32(2))])
    return np.concatenate([random, np.arange(256, dtype=np.float32) / np.float32(255),
                           (np.arange(65536) / 65535).astype(np.float32), near,
                           np.float32([-0.5, -1e-3, 1.5, 7.0])])


# --- sRGB --------------------------------------------------------------------------------------
def _srgb_to_linear_reference(c32: np.ndarray) -> np.ndarray:
    c = c32.astype(np.float64)
    out = np.empty_like(c)
    low = c <= 0.04045
    out[low] = c[low] / 12.92
    out[~low] = ((c[~low] + 0.055) / 1.055) ** 2.4
    return out.astype(np.float32)


def _linear_to_srgb_reference(c32: np.ndarray) -> np.ndarray:
    c = c32.astype(np.float64)
    out = np.empty_like(c)
    low = c <= 0.0031308
    out[low] = 12.92 * c[low]
    out[~low] = 1.055 * c[~low] ** (1 / 2.4) - 0.055
    return out.astype(np.float32)


def test_srgb_to_linear_matches_the_formula():
    c = _dense_unit_sample()
    np.testing.assert_array_equal(_f32_bits(srgb_to_linear(c)), _f32_bits(_srgb_to_linear_reference(c)))


def test_linear_to_srgb_matches_the_formula():
    c = _dense_unit_sample()
    np.testing.assert_array_equal(_f32_bits(linear_to_srgb(c)), _f32_bits(_linear_to_srgb_reference(c)))


def test_srgb_known_values():
    # Hand-computed: ((0.5 + 0.055) / 1.055)^2.4 = 0.21404114..., 1.055·0.5^(1/2.4) − 0.055 = 0.73535698...
    assert abs(float(srgb_to_linear(np.float32(0.5))) - 0.21404114048223255) < 1e-7
    assert abs(float(linear_to_srgb(np.float32(0.5))) - 0.7353569830524495) < 1e-7
    assert float(srgb_to_linear(np.float32(1.0))) == 1.0
    assert float(linear_to_srgb(np.float32(1.0))) == 1.0
    assert np.isnan(srgb_to_linear(np.float32(np.nan))) and np.isnan(linear_to_srgb(np.float32(np.nan)))


# --- float16 ---------------------------------------------------------------------------------
def _half_value_reference(codes: np.ndarray) -> np.ndarray:
    """float64 value of each binary16 code (NaN for the NaN codes)."""
    codes = codes.astype(np.int64)
    sign = np.where(codes >> 15, -1.0, 1.0)
    e = (codes >> 10) & 0x1F
    m = (codes & 0x3FF).astype(np.float64)
    value = np.where(e == 0, m * 2.0 ** -24, (1.0 + m / 1024.0) * np.exp2(e - 15.0))
    value = np.where(e == 31, np.where(m == 0, np.inf, np.nan), value)
    return sign * value


def _round_half_even(significand: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """significand / 2^shift rounded to nearest, ties to even (int64, shift ≥ 1)."""
    big = shift > 40                                  # the significand is < 2^25: rounds to 0
    s = np.where(big, 1, shift)
    q = significand >> s
    rem = significand & ((np.int64(1) << s) - 1)
    half = np.int64(1) << (s - 1)
    q = q + ((rem > half) | ((rem == half) & (q & 1 == 1))).astype(np.int64)
    return np.where(big, 0, q)


def _float32_fields(x32: np.ndarray):
    bits = x32.view(np.uint32).astype(np.int64)
    sign = bits >> 31
    e32 = (bits >> 23) & 0xFF
    m32 = bits & 0x7FFFFF
    significand = np.where(e32 > 0, m32 | 0x800000, m32)
    exponent = np.where(e32 > 0, e32 - 150, -149)      # value = significand · 2^exponent
    return sign, e32, m32, significand, exponent


def _half_code_reference(x32: np.ndarray) -> np.ndarray:
    """binary16 codes of float32 values, round to nearest even, overflow to inf."""
    sign, e32, m32, significand, exponent = _float32_fields(x32)
    unbiased = e32 - 127
    normal = unbiased >= -14
    quantum = np.where(normal, unbiased - 10, -24)     # the half's step at this magnitude
    q = _round_half_even(significand, quantum - exponent)
    code = np.where(normal, ((unbiased + 15) << 10) + q - 1024, q)
    code = np.where(normal & (unbiased > 15), 0x7C00, code)
    code = np.minimum(code, 0x7C00)                    # rounding past 65504 gives inf
    code = np.where(e32 == 255, np.where(m32 == 0, 0x7C00, 0x7E00), code)
    return (code | (sign << 15)).astype(np.uint16)


def test_half_decode_every_code():
    codes = np.arange(1 << 16, dtype=np.uint32)
    got = half_bits_to_float(codes)
    want = _half_value_reference(codes)
    nan = np.isnan(want)
    assert np.array_equal(np.isnan(got), nan)
    np.testing.assert_array_equal(_f32_bits(got)[~nan], _f32_bits(want[~nan].astype(np.float32)))


def _half_encode_inputs() -> np.ndarray:
    """Every half value, every midpoint between neighbours (ties) and the float32 values on
    either side of each midpoint, both signs, plus random float32 bit patterns."""
    positive = np.arange(0x7C00, dtype=np.uint32)      # 0 … 65504
    values = _half_value_reference(positive)
    mids = (values[:-1] + values[1:]) / 2              # exact in float64, and in float32
    top = np.float64([65504.0 + 16.0])                 # the midpoint towards 2^16 (→ inf)
    mids32 = np.concatenate([mids, top]).astype(np.float32)
    around = np.concatenate([mids32, np.nextafter(mids32, np.float32(0)),
                             np.nextafter(mids32, np.float32(np.inf)), values.astype(np.float32)])
    rng = np.random.default_rng(RNG_SEED)
    random = rng.integers(0, 1 << 32, 1 << 19, dtype=np.uint64).astype(np.uint32).view(np.float32)
    random = random[~np.isnan(random)]
    specials = np.float32([np.inf, 1e9, 65519.99, 65520.0, 1e-9, 2.0 ** -25, 2.0 ** -24 * 1.5])
    return np.concatenate([around, -around, random, specials, -specials])


def test_half_encode_rounds_to_nearest_even():
    x = _half_encode_inputs()
    got = float_to_half_bits(x)
    want = _half_code_reference(x)
    bad = np.nonzero(got != want)[0]
    assert bad.size == 0, (f"{bad.size} float32 values encode wrongly, e.g. {x[bad[:5]]!r}: "
                           f"got {got[bad[:5]]!r}, want {want[bad[:5]]!r}")


def test_half_encode_of_nan_is_nan():
    codes = float_to_half_bits(np.float32([np.nan, -np.nan]))
    assert all((c & 0x7C00) == 0x7C00 and (c & 0x3FF) for c in codes.tolist())


# --- float24 (D24FS8) ----------------------------------------------------------------------------
def _float24_value_reference(codes: np.ndarray) -> np.ndarray:
    codes = codes.astype(np.int64)
    e = codes >> 20
    m = (codes & 0xFFFFF).astype(np.float64)
    return np.where(e == 0, m * 2.0 ** -34, (1.0 + m / 2.0 ** 20) * np.exp2(e - 15.0))


def _float24_code_reference(z32: np.ndarray) -> np.ndarray:
    """The D24FS8 code of float32 depths: NaN → 0, clamp to [0, 1], nearest even."""
    z = np.where(np.isnan(z32), np.float32(0), z32)
    z = np.clip(z, np.float32(0), np.float32(1)) + np.float32(0)        # −0 → +0
    _, e32, _, significand, exponent = _float32_fields(z.astype(np.float32))
    unbiased = e32 - 127
    normal = unbiased >= -14
    quantum = np.where(normal, unbiased - 20, -34)
    q = _round_half_even(significand, quantum - exponent)
    return np.where(normal, ((unbiased + 15) << 20) + q - (1 << 20), q).astype(np.uint32)


CHUNK = 1 << 20
IN_RANGE = 0xF00001              # codes 0 … 0xF00000: the values 0 … 1 a depth can take


def _chunks(stop: int):
    for first in range(0, stop, CHUNK):
        yield np.arange(first, min(first + CHUNK, stop), dtype=np.uint32)


def test_float24_decode_every_code():
    for codes in _chunks(1 << 24):
        want = _float24_value_reference(codes).astype(np.float32)
        np.testing.assert_array_equal(_f32_bits(float24_to_float(codes)), _f32_bits(want))


def test_float24_encode_every_value_in_range():
    for codes in _chunks(IN_RANGE):
        values = _float24_value_reference(codes).astype(np.float32)
        np.testing.assert_array_equal(float_to_float24(values), codes)


def _check_encode(z: np.ndarray) -> None:
    got = float_to_float24(z)
    want = _float24_code_reference(z)
    bad = np.nonzero(got != want)[0]
    assert bad.size == 0, (f"{bad.size} depths encode wrongly, e.g. z = {z[bad[:3]]!r}: "
                           f"got {got[bad[:3]]!r}, want {want[bad[:3]]!r}")


def _structured_codes(stride: int) -> np.ndarray:
    """Every code whose mantissa lies within 8 of 0 or of 2^20 (the exponent boundaries, the
    subnormals' edges), and every `stride`-th other code, below 0xF00000."""
    c = np.arange(IN_RANGE - 1, dtype=np.uint32)
    m = c & 0xFFFFF
    return c[(m < 8) | (m > 0xFFFFF - 8) | (c % stride == 0)]


def test_float24_encode_midpoints_tie_to_even():
    """The midpoint between codes c and c + 1 (exact in float32) is a tie: it gives the even one."""
    c = _structured_codes(4)
    for first in range(0, c.size, CHUNK):
        part = c[first:first + CHUNK]
        mids = ((_float24_value_reference(part) + _float24_value_reference(part + 1)) / 2).astype(np.float32)
        np.testing.assert_array_equal(float_to_float24(mids), np.where(part & 1, part + 1, part))
        _check_encode(mids)


def test_float24_encode_just_beside_midpoints():
    """The float32 values just below and just above each midpoint round down and up."""
    c = _structured_codes(16)
    for first in range(0, c.size, CHUNK):
        part = c[first:first + CHUNK]
        mids = ((_float24_value_reference(part) + _float24_value_reference(part + 1)) / 2).astype(np.float32)
        below, above = np.nextafter(mids, np.float32(0)), np.nextafter(mids, np.float32(2))
        np.testing.assert_array_equal(float_to_float24(below), part)
        np.testing.assert_array_equal(float_to_float24(above), part + 1)
        _check_encode(below)
        _check_encode(above)


def test_float24_encode_clamps():
    z = np.float32([np.nan, -0.0, -1.0, -1e-30, 1.0, 1.5, np.inf, -np.inf])
    assert float_to_float24(z).tolist() == [0, 0, 0, 0, 0xF00000, 0xF00000, 0xF00000, 0]
