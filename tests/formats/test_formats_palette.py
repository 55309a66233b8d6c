"""P8 / A8P8 decoding through a palette, against an independent per-pixel oracle."""

from types import SimpleNamespace

import numpy as np
import pytest

from pyd3d9.errors import InvalidCallError
from pyd3d9.formats import palette_array, unpack_palettized


def _palette(seed):
    return np.random.default_rng(seed).integers(0, 256, (256, 4), dtype=np.uint8)


def test_p8_every_index():
    pal = _palette(1)
    bits = np.arange(256, dtype=np.uint8).reshape(8, 32)
    got = unpack_palettized(41, bits, 32, 8, pal)
    for y in range(8):
        for x in range(32):
            entry = pal[bits[y, x]]
            assert got[y, x].tolist() == [float(np.float32(int(c) / 255)) for c in entry]


def test_a8p8_every_pixel_alpha_from_the_texel():
    pal = _palette(2)
    v = np.arange(65536)
    bits = np.stack([v & 255, v >> 8], axis=-1).astype(np.uint8).reshape(256, 512)
    got = unpack_palettized(40, bits, 256, 256, pal)
    idx, alpha = v & 255, v >> 8
    expect = np.array([[pal[i, 0], pal[i, 1], pal[i, 2], a] for i, a in zip(idx, alpha)])
    assert np.array_equal(got.reshape(-1, 4), (expect / 255.0).astype(np.float32))


def test_palette_from_paletteentry_objects_and_a_region():
    pal = _palette(3)
    entries = [SimpleNamespace(peRed=int(r), peGreen=int(g), peBlue=int(b), peFlags=int(a))
               for r, g, b, a in pal]
    assert np.array_equal(palette_array(entries), pal)
    bits = np.array([[5, 6, 7], [8, 9, 10]], dtype=np.uint8)
    got = unpack_palettized(41, bits, 2, 1, entries)     # the top-left 2x1 pixels
    assert got.shape == (1, 2, 4)
    assert np.array_equal(got[0], (pal[[5, 6]] / 255.0).astype(np.float32))


@pytest.mark.parametrize("palette", [np.zeros((255, 4), np.uint8), np.zeros((256, 3), np.uint8),
                                     np.full((256, 4), 256), np.zeros((256, 4), np.float32)])
def test_bad_palettes_are_invalid_calls(palette):
    with pytest.raises(InvalidCallError, match="palette"):
        unpack_palettized(41, np.zeros((1, 1), np.uint8), 1, 1, palette)


def test_only_palettized_formats():
    with pytest.raises(InvalidCallError, match="not P8 or A8P8"):
        unpack_palettized(21, np.zeros((1, 4), np.uint8), 1, 1, _palette(0))
