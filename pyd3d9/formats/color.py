"""D3DCOLOR (0xAARRGGBB) ↔ float RGBA, and one pixel of a fill colour for Clear / ColorFill.

D3DCOLOR → float divides each byte by 255 (spec §3); float → D3DCOLOR is the UNORM rule
with n = 8 (the same as D3DXCOLOR's clamp-then-(DWORD)(x·255 + 0.5), plus NaN → 0).

A fill colour is converted to the target as D3D9 does: the colour becomes float c/255 and is
packed by :func:`pack_rgba`.  Because ``float_to_unorm(k/255, 8) == k`` for every byte, 8-bit
channels get the D3DCOLOR's byte exactly; narrower and wider UNORM channels get the UNORM rule
of c/255 (e.g. 0x80 → 16 in 5 bits, 514 in 10 bits); float formats get c/255 (then float16
rounding for the half formats); luminance targets get the luma of the colour.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .descriptors import FormatKind, format_info
from .pack import pack_rgba
from .unorm import float_to_unorm, unorm_to_float

__all__ = ["d3dcolor_to_rgba", "color_to_d3dcolor", "pack_d3dcolor_fill"]


def d3dcolor_to_rgba(color) -> np.ndarray:
    """D3DCOLOR value(s) → float32 ``(..., 4)`` (r, g, b, a), each byte / 255."""
    c = np.asarray(color, dtype=np.int64) & 0xFFFFFFFF
    channels = np.stack([(c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255], axis=-1)
    return unorm_to_float(channels, 8)


def color_to_d3dcolor(rgba):
    """Float (r, g, b, a) ``(..., 4)`` → D3DCOLOR by the UNORM rule: an int for one colour,
    else a uint32 array."""
    rgba = np.asarray(rgba, dtype=np.float32)
    if rgba.shape[-1:] != (4,):
        raise InvalidCallError(f"a colour needs 4 components (r, g, b, a), got shape {rgba.shape}")
    q = float_to_unorm(rgba, 8).astype(np.uint32)
    dword = (q[..., 3] << 24) | (q[..., 0] << 16) | (q[..., 1] << 8) | q[..., 2]
    return int(dword) if dword.ndim == 0 else dword


def pack_d3dcolor_fill(fmt: int, d3dcolor: int) -> bytes:
    """The bytes of one pixel of format `fmt` filled with D3DCOLOR `d3dcolor`.

    Only UNORM colour, luminance and float formats take a fill colour; compressed, bump,
    depth, palettized and the other formats → D3DERR_INVALIDCALL (Clear of depth goes through
    :mod:`.depth`).
    """
    info = format_info(fmt)
    if info.kind not in (FormatKind.UNORM, FormatKind.LUMINANCE, FormatKind.FLOAT):
        raise InvalidCallError(f"{info.name} ({info.kind.value}) cannot be filled with a colour "
                               "pixel by pixel")
    return pack_rgba(fmt, d3dcolor_to_rgba(d3dcolor)[None, None, :]).tobytes()
