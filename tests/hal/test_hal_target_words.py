"""`ColourTarget` widens 4- and 8-byte pixels to its words in one pass: the words must be
each pixel's bytes, little-endian and zero above, for every pixel size (the byte-copy path
of the other sizes included), and `write_back` must restore the surface bytes exactly."""

import numpy as np
import pytest
from packets_hal import surface

from pyd3d9.hal.target import ColourTarget


@pytest.mark.parametrize("fmt, bpp", [(21, 4), (113, 8), (116, 16), (23, 2), (20, 3)],
                         ids=["A8R8G8B8", "A16B16G16R16F", "A32B32G32R32F", "R5G6B5", "R8G8B8"])
def test_words_are_pixel_bytes(fmt, bpp):
    mem = surface(fmt, 13, 7)
    rng = np.random.default_rng(fmt)
    mem.bits[...] = rng.integers(0, 256, mem.bits.shape, dtype=np.uint8)
    before = mem.bits.copy()
    rect = (2, 1, 11, 6)
    target = ColourTarget(mem, rect)
    assert target.bpp == bpp
    region = before[1:6, 2 * bpp:11 * bpp].reshape(-1, bpp)
    expected = np.zeros((region.shape[0], target.nwords * 8), dtype=np.uint8)
    expected[:, :bpp] = region
    assert (target.words == expected.view("<u8")).all()
    target.words[::3] = 0                                   # changed pixels go back as bytes
    target.dirty = True
    target.write_back()
    expected[::3] = 0
    after = before.copy()
    after[1:6, 2 * bpp:11 * bpp] = expected[:, :bpp].reshape(5, 9 * bpp)
    assert (mem.bits == after).all()
