"""Reading and writing the bit fields of pixels in place, for any layout in the table.

A pixel is a little-endian integer spread over ``bytes_per_pixel`` bytes; a field
(:class:`~pyd3d9.formats.descriptors.Channel`) may straddle bytes (R5G6B5's green) and be up to
32 bits wide, so a field touches at most five bytes.  Working byte by byte on a
``(height, width, bytes_per_pixel)`` view keeps one code path for 8- to 128-bit pixels and
lets writes go straight into the caller's memory (a locked rect, a render target).

Memory arguments are 2-D ``uint8`` arrays ``(rows, ≥ row_bytes)``: a whole surface, or a
caller's slice of one such as ``bits[y0:y1, x0*bpp:x1*bpp]``.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .descriptors import Channel, FormatInfo

__all__ = ["check_extent", "check_memory", "pixel_view", "read_field", "store_field"]


def check_extent(width, height) -> None:
    """INVALIDCALL unless `width` and `height` are positive integers."""
    for name, v in (("width", width), ("height", height)):
        if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v < 1:
            raise InvalidCallError(f"{name} must be a positive integer, got {v!r}")


def check_memory(bits, rows: int, row_bytes: int, *, writable: bool, what: str = "bits") -> np.ndarray:
    """`bits` as a 2-D uint8 array with at least `rows` × `row_bytes`; INVALIDCALL otherwise."""
    if not isinstance(bits, np.ndarray):
        if writable:
            raise InvalidCallError(f"{what} must be a writable numpy uint8 array, got {type(bits).__name__}")
        bits = np.asarray(bits)
    if bits.dtype != np.uint8 or bits.ndim != 2:
        raise InvalidCallError(f"{what} must be a 2-D uint8 array (rows, pitch), "
                               f"got {bits.dtype} with shape {bits.shape}")
    if bits.shape[0] < rows or bits.shape[1] < row_bytes:
        raise InvalidCallError(f"{what} of shape {bits.shape} is smaller than the "
                               f"{rows} rows × {row_bytes} bytes the region needs")
    if writable and not bits.flags.writeable:
        raise InvalidCallError(f"{what} is read-only")
    if writable and bits.strides[1] != 1:
        # Splitting a row into pixels must give a view, or the writes would land in a copy.
        raise InvalidCallError(f"{what} must have contiguous bytes within a row")
    return bits


def pixel_view(info: FormatInfo, bits: np.ndarray, width: int, height: int) -> np.ndarray:
    """The ``(height, width, bytes_per_pixel)`` view of the top-left pixels of `bits` (no copy)."""
    bpp = info.bytes_per_pixel
    return bits[:height, :width * bpp].reshape(height, width, bpp)


def _bytes_of(ch: Channel) -> range:
    return range(ch.shift // 8, (ch.shift + ch.bits - 1) // 8 + 1)


def read_field(px: np.ndarray, ch: Channel) -> np.ndarray:
    """The raw value of field `ch` of every pixel of `px`, as uint64 ``(h, w)``."""
    span = _bytes_of(ch)
    acc = np.zeros(px.shape[:2], dtype=np.uint64)
    for i, k in enumerate(span):
        acc |= px[..., k].astype(np.uint64) << np.uint64(8 * i)
    return (acc >> np.uint64(ch.shift % 8)) & np.uint64((1 << ch.bits) - 1)


def store_field(px: np.ndarray, ch: Channel, values, where=None) -> None:
    """Write `values` (broadcast to ``(h, w)``) into field `ch` of `px`, in place.

    The other bits of each byte are kept.  `where`, a boolean ``(h, w)`` array, limits the
    write to some pixels (the depth test's survivors).
    """
    field_mask = (1 << ch.bits) - 1
    low = ch.shift % 8
    word = np.uint32 if ch.bits + low <= 32 else np.uint64     # narrow words are faster
    values = np.asarray(values).astype(word, copy=False) & word(field_mask)
    shifted = np.broadcast_to(values << word(low) if low else values, px.shape[:2])
    for i, k in enumerate(_bytes_of(ch)):
        byte_mask = np.uint8(((field_mask << low) >> (8 * i)) & 0xFF)
        new = (shifted >> word(8 * i) if i else shifted).astype(np.uint8)
        merged = new if byte_mask == 0xFF else (px[..., k] & ~byte_mask) | new
        if where is None:
            px[..., k] = merged
        else:
            px[..., k] = np.where(where, merged, px[..., k])
