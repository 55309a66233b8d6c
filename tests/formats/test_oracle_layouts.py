"""Independent oracles for the depth codes and the UNORM colour layouts both devices share.

The bit layouts below are written from the D3DFORMAT definitions (the name lists the fields
from the most significant bit down; a pixel is a little-endian integer), not read from
`pyd3d9.formats.descriptors`.  The number rules are the binding ones:

* writing an n-bit UNORM field: NaN → 0, clamp to [0, 1], × (2ⁿ − 1), + 0.5, truncate
  (spec §11.10), exactly — for D32 with Python integers, the contract §8 rule;
* reading it: v / (2ⁿ − 1) rounded once to float32;
* X bits are written as ones in colour formats (pyd3d9.formats.pack) and as zeros in depth
  formats (pyd3d9.formats.depth); channels a format lacks read as 1, A8 reads (0, 0, 0, a).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from pyd3d9.formats import (depth_to_uint, pack_rgba, read_depth_stencil, uint_to_depth,
                            unpack_rgba, write_depth_stencil)

RNG_SEED = 97

# format id: (name, bits per pixel, [(field, shift, width), …])
COLOUR_LAYOUTS = {
    20: ("R8G8B8", 24, [("r", 16, 8), ("g", 8, 8), ("b", 0, 8)]),
    21: ("A8R8G8B8", 32, [("a", 24, 8), ("r", 16, 8), ("g", 8, 8), ("b", 0, 8)]),
    22: ("X8R8G8B8", 32, [("x", 24, 8), ("r", 16, 8), ("g", 8, 8), ("b", 0, 8)]),
    23: ("R5G6B5", 16, [("r", 11, 5), ("g", 5, 6), ("b", 0, 5)]),
    24: ("X1R5G5B5", 16, [("x", 15, 1), ("r", 10, 5), ("g", 5, 5), ("b", 0, 5)]),
    25: ("A1R5G5B5", 16, [("a", 15, 1), ("r", 10, 5), ("g", 5, 5), ("b", 0, 5)]),
    26: ("A4R4G4B4", 16, [("a", 12, 4), ("r", 8, 4), ("g", 4, 4), ("b", 0, 4)]),
    27: ("R3G3B2", 8, [("r", 5, 3), ("g", 2, 3), ("b", 0, 2)]),
    28: ("A8", 8, [("a", 0, 8)]),
    29: ("A8R3G3B2", 16, [("a", 8, 8), ("r", 5, 3), ("g", 2, 3), ("b", 0, 2)]),
    30: ("X4R4G4B4", 16, [("x", 12, 4), ("r", 8, 4), ("g", 4, 4), ("b", 0, 4)]),
    31: ("A2B10G10R10", 32, [("a", 30, 2), ("b", 20, 10), ("g", 10, 10), ("r", 0, 10)]),
    32: ("A8B8G8R8", 32, [("a", 24, 8), ("b", 16, 8), ("g", 8, 8), ("r", 0, 8)]),
    33: ("X8B8G8R8", 32, [("x", 24, 8), ("b", 16, 8), ("g", 8, 8), ("r", 0, 8)]),
    34: ("G16R16", 32, [("g", 16, 16), ("r", 0, 16)]),
    35: ("A2R10G10B10", 32, [("a", 30, 2), ("r", 20, 10), ("g", 10, 10), ("b", 0, 10)]),
    36: ("A16B16G16R16", 64, [("a", 48, 16), ("b", 32, 16), ("g", 16, 16), ("r", 0, 16)]),
    50: ("L8", 8, [("l", 0, 8)]),
    51: ("A8L8", 16, [("a", 8, 8), ("l", 0, 8)]),
    52: ("A4L4", 8, [("a", 4, 4), ("l", 0, 4)]),
    81: ("L16", 16, [("l", 0, 16)]),
}
LUMA = (0.2125, 0.7154, 0.0721)


def test_the_table_covers_every_unorm_and_luminance_format():
    from pyd3d9.formats import FormatKind, format_info, known_formats
    kinds = (FormatKind.UNORM, FormatKind.LUMINANCE)
    assert sorted(f for f in known_formats() if format_info(f).kind in kinds) == sorted(COLOUR_LAYOUTS)


def _unorm_write(x: np.ndarray, bits: int) -> np.ndarray:
    """The spec §11.10 rule on float32 inputs (exact in float64 for n ≤ 16)."""
    x = np.where(np.isnan(x), 0.0, np.clip(x.astype(np.float64), 0.0, 1.0))
    return np.floor(x * ((1 << bits) - 1) + 0.5).astype(np.uint64)


def _unorm_read(v: np.ndarray, bits: int) -> np.ndarray:
    return (v.astype(np.float64) / ((1 << bits) - 1)).astype(np.float32)


def _pixels_to_bytes(pixels: np.ndarray, bpp: int) -> np.ndarray:
    """(n,) integer pixels → (1, n·bytes) little-endian memory."""
    nbytes = bpp // 8
    out = np.zeros((pixels.size, nbytes), np.uint8)
    for k in range(nbytes):
        out[:, k] = (pixels >> np.uint64(8 * k)) & np.uint64(0xFF)
    return out.reshape(1, -1)


def _bytes_to_pixels(mem: np.ndarray, bpp: int) -> np.ndarray:
    nbytes = bpp // 8
    b = mem.reshape(-1, nbytes).astype(np.uint64)
    return sum(b[:, k] << np.uint64(8 * k) for k in range(nbytes))


def _pixel_sample(bpp: int) -> np.ndarray:
    """Every pixel value up to 16 bits; above that, every value of each byte with the others
    random, plus random pixels."""
    if bpp <= 16:
        return np.arange(1 << bpp, dtype=np.uint64)
    rng = np.random.default_rng(RNG_SEED + bpp)
    mask = np.uint64((1 << bpp) - 1)

    def random(n):
        return (rng.integers(0, 1 << 32, n, dtype=np.uint64) << np.uint64(32)
                | rng.integers(0, 1 << 32, n, dtype=np.uint64)) & mask

    parts = [random(1 << 15)]
    for k in range(bpp // 8):
        base = random(256) & ~np.uint64(0xFF << (8 * k))
        parts.append(base | (np.arange(256, dtype=np.uint64) << np.uint64(8 * k)))
    return np.concatenate(parts)


@pytest.mark.parametrize("fmt", sorted(COLOUR_LAYOUTS), ids=lambda f: COLOUR_LAYOUTS[f][0])
def test_unpack_reads_the_fields(fmt):
    name, bpp, fields = COLOUR_LAYOUTS[fmt]
    pixels = _pixel_sample(bpp)
    got = unpack_rgba(fmt, _pixels_to_bytes(pixels, bpp), pixels.size, 1)[0]
    value = {f: _unorm_read((pixels >> np.uint64(shift)) & np.uint64((1 << n) - 1), n)
             for f, shift, n in fields if f != "x"}
    one = np.ones(pixels.size, np.float32)
    if "l" in value:
        want = [value["l"], value["l"], value["l"], value.get("a", one)]
    elif name == "A8":
        want = [0 * one, 0 * one, 0 * one, value["a"]]
    else:
        want = [value.get(c, one) for c in "rgba"]
    np.testing.assert_array_equal(got, np.stack(want, axis=-1), err_msg=name)


def _colour_sample() -> np.ndarray:
    """float32 RGBA: every k/255, every k/1023 and k/65535 step and the midpoints between
    16-bit steps (and just beside them) on each channel, values out of range and NaN."""
    rng = np.random.default_rng(RNG_SEED)
    steps = np.concatenate([np.arange(256) / 255, np.arange(1024) / 1023, np.arange(65536) / 65535,
                            (np.arange(65535) + 0.5) / 65535, (np.arange(31) + 0.5) / 31,
                            (np.arange(63) + 0.5) / 63, (np.arange(15) + 0.5) / 15,
                            (np.arange(7) + 0.5) / 7, (np.arange(3) + 0.5) / 3]).astype(np.float32)
    steps = np.concatenate([steps, np.nextafter(steps, np.float32(-1)), np.nextafter(steps, np.float32(2)),
                            np.float32([np.nan, -1.0, -0.0, 1.5, np.inf, -np.inf])])
    return np.stack([rng.permutation(steps) for _ in range(4)], axis=-1)


@pytest.mark.parametrize("fmt", sorted(COLOUR_LAYOUTS), ids=lambda f: COLOUR_LAYOUTS[f][0])
def test_pack_writes_the_fields(fmt):
    name, bpp, fields = COLOUR_LAYOUTS[fmt]
    rgba = _colour_sample()
    got = _bytes_to_pixels(pack_rgba(fmt, rgba[None]), bpp)
    want = np.zeros(rgba.shape[0], np.uint64)
    for f, shift, n in fields:
        if f == "x":
            code = np.full(rgba.shape[0], (1 << n) - 1, np.uint64)
        elif f == "l":
            luma = (LUMA[0] * rgba[:, 0].astype(np.float64) + LUMA[1] * rgba[:, 1].astype(np.float64)
                    + LUMA[2] * rgba[:, 2].astype(np.float64)).astype(np.float32)
            code = _unorm_write(luma, n)
        else:
            code = _unorm_write(rgba[:, "rgba".index(f)], n)
        want |= code << np.uint64(shift)
    bad = np.nonzero(got != want)[0]
    assert bad.size == 0, (f"{name}: {bad.size} colours pack wrongly, e.g. {rgba[bad[:3]]!r} → "
                           f"{[hex(int(v)) for v in got[bad[:3]]]}, want {[hex(int(v)) for v in want[bad[:3]]]}")


@pytest.mark.parametrize("fmt", sorted(COLOUR_LAYOUTS), ids=lambda f: COLOUR_LAYOUTS[f][0])
def test_unpack_then_pack_returns_every_pixel(fmt):
    name, bpp, fields = COLOUR_LAYOUTS[fmt]
    pixels = _pixel_sample(bpp)
    x = sum(((1 << n) - 1) << s for f, s, n in fields if f == "x")
    pixels = pixels | np.uint64(x)                    # X bits come back as ones
    back = _bytes_to_pixels(pack_rgba(fmt, unpack_rgba(fmt, _pixels_to_bytes(pixels, bpp), pixels.size, 1)), bpp)
    np.testing.assert_array_equal(back, pixels, err_msg=name)


# --- depth ---------------------------------------------------------------------------------------
# format: (name, bytes per pixel, depth (shift, bits), stencil (shift, bits) or None, encoding)
DEPTH_LAYOUTS = {
    80: ("D16", 2, (0, 16), None, "unorm"),
    70: ("D16_LOCKABLE", 2, (0, 16), None, "unorm"),
    73: ("D15S1", 2, (1, 15), (0, 1), "unorm"),
    75: ("D24S8", 4, (8, 24), (0, 8), "unorm"),
    77: ("D24X8", 4, (8, 24), None, "unorm"),
    79: ("D24X4S4", 4, (8, 24), (0, 4), "unorm"),
    71: ("D32", 4, (0, 32), None, "unorm"),
    84: ("D32_LOCKABLE", 4, (0, 32), None, "unorm"),
    82: ("D32F_LOCKABLE", 4, (0, 32), None, "float"),
    83: ("D24FS8", 4, (8, 24), (0, 8), "float24"),
}
UNORM_DEPTHS = [f for f, v in DEPTH_LAYOUTS.items() if v[4] == "unorm"]


def _depth_codes_to_test(fmt: int, bits: int) -> np.ndarray:
    """Every code, except for the D24 formats that share D24S8's depth field (every 7th) and
    D32 (the 4096 codes at each end and random ones)."""
    if bits <= 24:
        return np.arange(0, 1 << bits, 7 if fmt in (77, 79) else 1, dtype=np.uint64)
    rng = np.random.default_rng(RNG_SEED)
    edges = np.concatenate([np.arange(4096), (1 << 32) - 1 - np.arange(4096)])
    return np.concatenate([edges, rng.integers(0, 1 << 32, 1 << 14)]).astype(np.uint64)


@pytest.mark.parametrize("fmt", UNORM_DEPTHS, ids=lambda f: DEPTH_LAYOUTS[f][0])
def test_unorm_depth_codes_read_and_write_back(fmt):
    bits = DEPTH_LAYOUTS[fmt][2][1]
    m = (1 << bits) - 1
    all_codes = _depth_codes_to_test(fmt, bits)
    for first in range(0, all_codes.size, 1 << 20):
        codes = all_codes[first:first + (1 << 20)]
        z = uint_to_depth(fmt, codes)
        if bits <= 24:
            want = (codes.astype(np.float64) / m).astype(np.float32)
        else:   # float64 of c / (2^32 − 1) is correctly rounded, then rounded to float32
            want = np.float32([float(Fraction(int(c), m)) for c in codes])
        np.testing.assert_array_equal(z, want)
        if bits <= 24:      # 24-bit codes are exactly the float32 values c / M rounded: all come back
            np.testing.assert_array_equal(depth_to_uint(fmt, z), codes)


def _exact_unorm(z32: np.ndarray, bits: int) -> list:
    """trunc(z · (2ⁿ − 1) + 1/2) with rational arithmetic, after NaN → 0 and clamping."""
    m = (1 << bits) - 1
    out = []
    for z in z32.tolist():
        z = 0.0 if z != z else min(max(z, 0.0), 1.0)
        out.append(int(Fraction(z) * m + Fraction(1, 2)))
    return out


@pytest.mark.parametrize("fmt", UNORM_DEPTHS, ids=lambda f: DEPTH_LAYOUTS[f][0])
def test_unorm_depth_rounding_at_the_half_steps(fmt):
    """Depths just below, at and above each point where the code changes ((c + ½) / M)."""
    bits = DEPTH_LAYOUTS[fmt][2][1]
    m = (1 << bits) - 1
    rng = np.random.default_rng(RNG_SEED + bits)
    codes = np.concatenate([np.arange(64), m - 1 - np.arange(64), rng.integers(0, m, 4000)])
    mids = ((codes + 0.5) / m).astype(np.float32)
    z = np.concatenate([mids, np.nextafter(mids, np.float32(0)), np.nextafter(mids, np.float32(2)),
                        np.float32([np.nan, -0.0, -1.0, 1.0, 2.0, np.inf, 2.0 ** -30, 1 - 2.0 ** -24])])
    assert depth_to_uint(fmt, z).tolist() == _exact_unorm(z, bits)


def test_d24_rounding_of_the_half_steps():
    """D24: every 5th point (c + ½) / (2²⁴ − 1) where the code changes, rounded to float32, and
    its float32 neighbours, against the exact rule (float64 is exact here: z·M < 2⁴⁸)."""
    m = (1 << 24) - 1
    mids = ((np.arange(0, m, 5, dtype=np.float64) + 0.5) / m).astype(np.float32)
    for z in (mids, np.nextafter(mids, np.float32(0)), np.nextafter(mids, np.float32(2))):
        want = np.floor(z.astype(np.float64) * m + 0.5).astype(np.uint32)
        np.testing.assert_array_equal(depth_to_uint(75, z), want)


def test_d32f_stores_the_clamped_float():
    rng = np.random.default_rng(RNG_SEED)
    z = rng.integers(0, 1 << 32, 1 << 16, dtype=np.uint64).astype(np.uint32).view(np.float32)
    z = np.concatenate([z, np.float32([np.nan, -0.0, 0.0, 1.0, -np.inf, np.inf, 1e-45])])
    clamped = np.clip(np.where(np.isnan(z), np.float32(0), z), np.float32(0), np.float32(1))
    want = clamped.view(np.uint32) & np.uint32(0x7FFFFFFF)           # −0 is stored as +0
    np.testing.assert_array_equal(depth_to_uint(82, z), want)
    np.testing.assert_array_equal(uint_to_depth(82, want).view(np.uint32), want)


@pytest.mark.parametrize("fmt", sorted(DEPTH_LAYOUTS), ids=lambda f: DEPTH_LAYOUTS[f][0])
def test_depth_stencil_bit_positions(fmt):
    """Codes and stencil values land in the fields the format's name gives (X bits 0), and
    read back from there."""
    name, nbytes, (dshift, dbits), stencil, _ = DEPTH_LAYOUTS[fmt]
    rng = np.random.default_rng(RNG_SEED + fmt)
    n = 4096
    depth = rng.integers(0, 1 << dbits, n, dtype=np.uint64)
    sbits = stencil[1] if stencil else 0
    st = rng.integers(0, 1 << sbits, n, dtype=np.uint64) if stencil else None
    mem = np.full((1, n * nbytes), 0xFF, np.uint8)
    write_depth_stencil(fmt, mem, n, 1, depth_stored=depth.astype(np.uint32),
                        stencil=None if st is None else st.astype(np.uint8))
    px = _bytes_to_pixels(mem, 8 * nbytes)
    want = depth << np.uint64(dshift)
    if stencil:
        want |= st << np.uint64(stencil[0])
    used = ((1 << dbits) - 1) << dshift | (((1 << sbits) - 1) << stencil[0] if stencil else 0)
    unused = ((1 << (8 * nbytes)) - 1) & ~used
    # The unused (X) bits are not this write's business: all kept or all cleared.
    np.testing.assert_array_equal(px & np.uint64(used), want, err_msg=name)
    assert np.all((px & np.uint64(unused)) == 0) or np.all((px & np.uint64(unused)) == np.uint64(unused))
    d, s = read_depth_stencil(fmt, mem, n, 1)
    np.testing.assert_array_equal(d[0], depth.astype(np.uint32))
    np.testing.assert_array_equal(s[0], st.astype(np.uint8) if stencil else np.zeros(n, np.uint8))
