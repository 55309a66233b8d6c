"""`output_merger.pack_words` packs 8-bit UNORM targets as bytes: the same words as the
field-by-field `ColourTarget.pack` (contract §8.6: NaN → 0, clamp, ·255 + 0.5, truncate)."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DFMT_A8B8G8R8, D3DFMT_A8R8G8B8, D3DFMT_R5G6B5, D3DFMT_X8B8G8R8,
                              D3DFMT_X8R8G8B8)
from pyd3d9.hal.output_merger import pack_words
from pyd3d9.hal.target import ColourTarget
from pyd3d9.memory import SurfaceMemory

F = np.float32


def target(fmt: int, bpp: int) -> ColourTarget:
    return ColourTarget(SurfaceMemory(fmt, 2, 2, 2 * bpp, np.zeros((2, 2 * bpp), np.uint8)), (0, 0, 2, 2))


def colours() -> np.ndarray:
    """Special values and every rounding boundary (k + 0.5)/255 with its neighbours."""
    k = np.arange(255, dtype=np.float64)
    edge = ((k + 0.5) / 255).astype(F)
    near = np.concatenate([edge, np.nextafter(edge, F(0)), np.nextafter(edge, F(1))])
    special = np.array([np.nan, -np.nan, np.inf, -np.inf, -0.0, 0.0, 1.0, -1.0, 2.0, 1e-45], F)
    values = np.concatenate([near, special])
    rng = np.random.default_rng(3)
    return np.stack([rng.permutation(values) for _ in range(4)], axis=1)


@pytest.mark.parametrize("fmt", [D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_A8B8G8R8, D3DFMT_X8B8G8R8])
def test_bytes_equal_the_field_packer(fmt):
    t = target(fmt, 4)
    rgba = colours()
    for layout in (rgba, np.ascontiguousarray(rgba.T).T):       # row- and channel-major
        assert np.array_equal(pack_words(t, layout), t.pack(layout))


def test_hand_values_on_a8r8g8b8():
    """0.5·255 + 0.5 = 128; NaN → 0; 1 → 255; −3 → 0; the word is A R G B from the top."""
    t = target(D3DFMT_A8R8G8B8, 4)
    rgba = np.array([[0.5, np.nan, 1.0, -3.0]], F)
    assert int(pack_words(t, rgba)[0, 0]) == 0x008000FF


def test_other_formats_take_the_field_packer():
    t = target(D3DFMT_R5G6B5, 2)
    rgba = colours()
    assert np.array_equal(pack_words(t, rgba), t.pack(rgba))
