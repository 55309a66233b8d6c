"""DXT1–DXT5 (BC1–BC3) blocks: an exact integer decoder and a simple encoder.

Decoding (spec §3).  Each 4×4 block stores texel i = 4·y + x in the i-th index field counted
from the lowest bits.  Colours are R5G6B5 endpoints expanded to 8 bits by bit replication
(``r8 = r5 << 3 | r5 >> 2``, ``g8 = g6 << 2 | g6 >> 4``), then interpolated per channel in
integers, rounding to nearest:

* thirds: ``(2·c0 + c1 + 1) // 3`` and ``(c0 + 2·c1 + 1) // 3`` (a third is never a tie);
* DXT1's half when c0 ≤ c1: ``(c0 + c1 + 1) // 2`` (the one tie; it rounds up);
* DXT5 alpha sevenths ``((7−i)·a0 + i·a1 + 3) // 7`` and fifths ``((5−i)·a0 + i·a1 + 2) // 5``.

DXT1 compares c0 and c1 as 16-bit integers to pick 4-colour or 3-colour + transparent black;
DXT2–5 colour blocks always use the 4-colour mode.  DXT2/3 alpha is 4 bits × 17.  DXT2 and DXT4
are "premultiplied", which only describes the content: they decode exactly like DXT3 and DXT5.
Hardware decoders differ by a step of 1/255 in the interpolated colours; these roundings are
pyd3d9's choice, shared by both devices.

Encoding is a least-effort scheme: the colour endpoints are the two texels of the block that
lie farthest apart in RGB (so a block of two colours is exact when both are R5G6B5 colours),
quantized to R5G6B5 by the UNORM rule; alpha endpoints are the block's min and max alpha;
every texel takes the nearest palette entry (squared distance; ties to the lower index).  DXT1
switches to 3-colour mode when a texel's alpha is below 128, making those texels transparent
black.  Blocks at the right and bottom edge of an image whose size is not a multiple of 4 are
padded by repeating the last column and row.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .bitfields import check_extent
from .descriptors import format_info, make_fourcc

__all__ = ["decode_dxt", "encode_dxt", "DXT_FORMATS"]

DXT1, DXT2, DXT3, DXT4, DXT5 = (make_fourcc(f"DXT{n}") for n in range(1, 6))
DXT_FORMATS = (DXT1, DXT2, DXT3, DXT4, DXT5)


def _check(fmt: int):
    info = format_info(fmt)
    if info.id not in DXT_FORMATS:
        raise InvalidCallError(f"{info.name} is not a DXT format")
    return info


def _words(blocks: np.ndarray, start: int, count: int) -> np.ndarray:
    """Little-endian unsigned integer of bytes [start, start+count) of each block (uint64)."""
    acc = np.zeros(blocks.shape[:-1], dtype=np.uint64)
    for i in range(count):
        acc |= blocks[..., start + i].astype(np.uint64) << np.uint64(8 * i)
    return acc


def _expand565(c: np.ndarray) -> np.ndarray:
    """R5G6B5 words → (..., 3) int64 RGB expanded to 8 bits by bit replication."""
    c = c.astype(np.int64)
    r, g, b = (c >> 11) & 31, (c >> 5) & 63, c & 31
    return np.stack([(r << 3) | (r >> 2), (g << 2) | (g >> 4), (b << 3) | (b >> 2)], axis=-1)


def _colour_palette(c0w: np.ndarray, c1w: np.ndarray, allow_3colour: bool) -> np.ndarray:
    """(..., 4 entries, RGBA) int64 palettes for colour blocks with endpoint words c0w, c1w."""
    c0, c1 = _expand565(c0w), _expand565(c1w)
    four = np.stack([c0, c1, (2 * c0 + c1 + 1) // 3, (c0 + 2 * c1 + 1) // 3], axis=-2)
    opaque = np.full(four.shape[:-1] + (1,), 255, dtype=np.int64)
    palette = np.concatenate([four, opaque], axis=-1)
    if allow_3colour:
        three = np.stack([c0, c1, (c0 + c1 + 1) // 2, np.zeros_like(c0)], axis=-2)
        three = np.concatenate([three, opaque], axis=-1)
        three[..., 3, 3] = 0
        palette = np.where((c0w > c1w)[..., None, None], palette, three)
    return palette


def _alpha_palette(a0: np.ndarray, a1: np.ndarray) -> np.ndarray:
    """(..., 8) int64 DXT4/5 alpha palettes."""
    a0 = a0.astype(np.int64)[..., None]
    a1 = a1.astype(np.int64)[..., None]
    i7 = np.arange(1, 7)
    seven = ((7 - i7) * a0 + i7 * a1 + 3) // 7
    i5 = np.arange(1, 5)
    five = ((5 - i5) * a0 + i5 * a1 + 2) // 5
    eight = np.concatenate([a0, a1, seven], axis=-1)
    six = np.concatenate([a0, a1, five, np.zeros_like(a0), np.full_like(a0, 255)], axis=-1)
    return np.where(a0 > a1, eight, six)


def _texel_indices(word: np.ndarray, bits: int) -> np.ndarray:
    """(..., 16) indices: field i of `word` holds texel i, `bits` bits each."""
    shifts = np.arange(16, dtype=np.uint64) * np.uint64(bits)
    return ((word[..., None] >> shifts) & np.uint64((1 << bits) - 1)).astype(np.int64)


def decode_dxt(fmt: int, bits, width: int, height: int) -> np.ndarray:
    """Decode the top-left `width` × `height` texels: uint8 RGBA ``(height, width, 4)``.

    `bits` is ``(block rows, ≥ block columns · block size)`` uint8, as a DXT surface is stored.
    """
    info = _check(fmt)
    check_extent(width, height)
    bx, by = -(-width // 4), -(-height // 4)
    bits = np.asarray(bits)
    row_bytes = bx * info.block_bytes
    if bits.dtype != np.uint8 or bits.ndim != 2 or bits.shape[0] < by or bits.shape[1] < row_bytes:
        raise InvalidCallError(f"bits must be a uint8 array of at least {by} block rows × "
                               f"{row_bytes} bytes for {width}x{height} {info.name}, "
                               f"got {bits.dtype} {bits.shape}")
    blocks = bits[:by, :row_bytes].reshape(by, bx, info.block_bytes)
    colour = blocks[..., -8:]
    palette = _colour_palette(_words(colour, 0, 2), _words(colour, 2, 2), info.id == DXT1)
    idx = _texel_indices(_words(colour, 4, 4), 2)
    rgba = np.take_along_axis(palette, idx[..., None], axis=-2)          # (by, bx, 16, 4)
    if info.id in (DXT2, DXT3):
        rgba[..., 3] = _texel_indices(_words(blocks, 0, 8), 4) * 17
    elif info.id in (DXT4, DXT5):
        apal = _alpha_palette(blocks[..., 0], blocks[..., 1])
        rgba[..., 3] = np.take_along_axis(apal, _texel_indices(_words(blocks, 2, 6), 3), axis=-1)
    image = rgba.reshape(by, bx, 4, 4, 4).transpose(0, 2, 1, 3, 4).reshape(by * 4, bx * 4, 4)
    return image[:height, :width].astype(np.uint8)


def _to_565(rgb: np.ndarray) -> np.ndarray:
    """8-bit RGB → R5G6B5 word by the UNORM rule floor(v·(2ⁿ−1)/255 + 1/2), in integers."""
    rgb = rgb.astype(np.int64)
    r = (rgb[..., 0] * 62 + 255) // 510
    g = (rgb[..., 1] * 126 + 255) // 510
    b = (rgb[..., 2] * 62 + 255) // 510
    return (r << 11) | (g << 5) | b


def _nearest(values: np.ndarray, palette: np.ndarray) -> np.ndarray:
    """Index of the nearest palette entry for each texel: values (..., 16, C), palette (..., P, C)."""
    values, palette = values.astype(np.int32), palette.astype(np.int32)
    dist = np.zeros(values.shape[:-1] + palette.shape[-2:-1], dtype=np.int32)
    for c in range(values.shape[-1]):
        d = values[..., :, None, c] - palette[..., None, :, c]
        dist += d * d
    return np.argmin(dist, axis=-1)


def _pack_indices(idx: np.ndarray, bits: int, nbytes: int) -> np.ndarray:
    """(..., 16) indices → (..., nbytes) little-endian bytes, texel i in field i."""
    word = np.zeros(idx.shape[:-1], dtype=np.uint64)
    for i in range(16):
        word |= idx[..., i].astype(np.uint64) << np.uint64(bits * i)
    return np.stack([((word >> np.uint64(8 * k)) & np.uint64(0xFF)).astype(np.uint8)
                     for k in range(nbytes)], axis=-1)


def _u16_bytes(word: np.ndarray) -> np.ndarray:
    return np.stack([(word & 0xFF), (word >> 8) & 0xFF], axis=-1).astype(np.uint8)


def _encode_colour(texels: np.ndarray, dxt1: bool) -> np.ndarray:
    """(by, bx, 16, 4) uint8 RGBA → (by, bx, 8) colour blocks."""
    rgb = texels[..., :3].astype(np.int32)
    transparent = (texels[..., 3] < 128) if dxt1 else np.zeros(texels.shape[:-1], dtype=bool)
    # Endpoints: the two texels farthest apart (among those that keep their colour).
    dist = np.zeros(rgb.shape[:-1] + (16,), dtype=np.int32)             # (by, bx, 16, 16)
    for c in range(3):
        d = rgb[..., :, None, c] - rgb[..., None, :, c]
        dist += d * d
    excluded = transparent[..., :, None] | transparent[..., None, :]
    pair = np.argmax(np.where(excluded, -1, dist).reshape(dist.shape[:-2] + (256,)), axis=-1)
    end_a = np.take_along_axis(rgb, (pair // 16)[..., None, None], axis=-2)[..., 0, :]
    end_b = np.take_along_axis(rgb, (pair % 16)[..., None, None], axis=-2)[..., 0, :]
    wa, wb = _to_565(end_a), _to_565(end_b)
    none_opaque = transparent.all(axis=-1)
    wa, wb = np.where(none_opaque, 0, wa), np.where(none_opaque, 0, wb)
    hi, lo = np.maximum(wa, wb), np.minimum(wa, wb)
    three = transparent.any(axis=-1)
    # 4-colour mode needs c0 > c1; 3-colour mode (with transparent texels) c0 ≤ c1.
    c0 = np.where(three, lo, hi)
    c1 = np.where(three, hi, lo)
    entries = _colour_palette(c0, c1, dxt1)[..., :3]          # (by, bx, 4 entries, RGB)
    idx = _nearest(rgb, entries)
    if dxt1:
        # 3-colour blocks (c0 ≤ c1) keep entry 3 for the transparent texels.
        idx = np.where((c0 > c1)[..., None], idx, _nearest(rgb, entries[..., :3, :]))
        idx = np.where(transparent, 3, idx)
    return np.concatenate([_u16_bytes(c0), _u16_bytes(c1), _pack_indices(idx, 2, 4)], axis=-1)


def _encode_alpha_dxt5(alpha: np.ndarray) -> np.ndarray:
    """(by, bx, 16) uint8 alpha → (by, bx, 8) DXT5 alpha blocks (8-value mode, or all a0)."""
    a = alpha.astype(np.int64)
    a0, a1 = a.max(axis=-1), a.min(axis=-1)
    palette = _alpha_palette(a0, a1)
    idx = np.argmin(np.abs(a[..., :, None] - palette[..., None, :]), axis=-1)
    idx = np.where((a0 > a1)[..., None], idx, 0)
    return np.concatenate([a0[..., None].astype(np.uint8), a1[..., None].astype(np.uint8),
                           _pack_indices(idx, 3, 6)], axis=-1)


def encode_dxt(fmt: int, rgba8) -> np.ndarray:
    """Encode uint8 RGBA ``(h, w, 4)`` as DXT blocks: uint8 ``(ceil(h/4), ceil(w/4) · block size)``."""
    info = _check(fmt)
    rgba8 = np.asarray(rgba8)
    if rgba8.dtype != np.uint8 or rgba8.ndim != 3 or rgba8.shape[2] != 4 or 0 in rgba8.shape:
        raise InvalidCallError(f"pixels must be a uint8 (height, width, 4) array, got "
                               f"{rgba8.dtype} {rgba8.shape}")
    h, w = rgba8.shape[:2]
    by, bx = -(-h // 4), -(-w // 4)
    padded = np.pad(rgba8, ((0, by * 4 - h), (0, bx * 4 - w), (0, 0)), mode="edge")
    texels = padded.reshape(by, 4, bx, 4, 4).transpose(0, 2, 1, 3, 4).reshape(by, bx, 16, 4)
    colour = _encode_colour(texels, info.id == DXT1)
    if info.id == DXT1:
        blocks = colour
    elif info.id in (DXT2, DXT3):
        a4 = (texels[..., 3].astype(np.int64) * 30 + 255) // 510
        blocks = np.concatenate([_pack_indices(a4, 4, 8), colour], axis=-1)
    else:
        blocks = np.concatenate([_encode_alpha_dxt5(texels[..., 3]), colour], axis=-1)
    return blocks.reshape(by, bx * info.block_bytes)
