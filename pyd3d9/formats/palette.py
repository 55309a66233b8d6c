"""Palettized texels (P8, A8P8): the index looks up a 256-entry palette.

A D3D9 palette entry is PALETTEENTRY {peRed, peGreen, peBlue, peFlags}; for texture palettes
peFlags is the alpha (D3DPTEXTURECAPS_ALPHAPALETTE).  So a P8 texel samples as
``(peRed, peGreen, peBlue, peFlags) / 255`` of its entry; an A8P8 texel takes red, green and
blue from its entry and alpha from its own A8 byte (the high byte of the 16-bit pixel).
Each byte / 255 is rounded once to float32, as every UNORM read (:mod:`.unorm`).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .bitfields import check_extent, check_memory
from .unorm import unorm_to_float

__all__ = ["unpack_palettized", "palette_array"]

_P8, _A8P8 = 41, 40


def palette_array(entries) -> np.ndarray:
    """256 PALETTEENTRY values → uint8 ``(256, 4)`` (peRed, peGreen, peBlue, peFlags).

    `entries` is a ``(256, 4)`` array-like of bytes, or 256 objects with the PALETTEENTRY
    field names.
    """
    if len(entries) != 256:
        raise InvalidCallError(f"a palette has 256 entries, got {len(entries)}")
    first = entries[0]
    if hasattr(first, "peRed"):
        rows = [(e.peRed, e.peGreen, e.peBlue, e.peFlags) for e in entries]
    else:
        rows = entries
    arr = np.asarray(rows)
    if arr.shape != (256, 4) or not np.issubdtype(arr.dtype, np.integer) \
            or arr.min() < 0 or arr.max() > 255:
        raise InvalidCallError(f"palette entries must be 256 rows of 4 bytes, got {arr.dtype} "
                               f"{arr.shape}")
    return arr.astype(np.uint8)


def unpack_palettized(fmt: int, bits, width: int, height: int, palette) -> np.ndarray:
    """The sampled float32 RGBA ``(height, width, 4)`` of P8 or A8P8 memory through `palette`.

    `bits` is ``(rows, ≥ width · bytes per pixel)`` uint8 (its top-left pixels are read);
    `palette` is anything :func:`palette_array` accepts.
    """
    if fmt not in (_P8, _A8P8):
        raise InvalidCallError(f"format {fmt!r} is not P8 or A8P8")
    check_extent(width, height)
    bpp = 1 if fmt == _P8 else 2
    bits = check_memory(bits, height, width * bpp, writable=False)
    pal = palette_array(palette)
    px = bits[:height, :width * bpp].reshape(height, width, bpp)
    rgba = pal[px[..., 0]].copy()
    if fmt == _A8P8:
        rgba[..., 3] = px[..., 1]
    return unorm_to_float(rgba, 8)
