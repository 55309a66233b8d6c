"""Surface bytes ↔ float RGBA, vectorized, for every colour format in the table.

``unpack_rgba`` returns what a *sampler* sees (the descriptor's swizzle: missing channels 1,
X formats a = 1, A8 (0, 0, 0, a), L (l, l, l, a|1), G16R16 (r, g, 1, 1), R16F (r, 1, 1, 1), bump
formats (u, v, l|w|1, q|a|1) signed in [−1, 1], CxV8U8 (u, v, √(1 − u² − v²), 1)).
``pack_rgba`` writes float RGBA the way a render target write does:

* UNORM fields: the §11.10 rule, NaN → 0, clamp, × (2ⁿ − 1), + 0.5, truncate, exact on the
  float32 value (:mod:`.unorm`);
* SNORM (bump) fields: round half away from zero, clamp to [−1, 1] (:mod:`.unorm`);
* float16 fields: numpy's float32 → float16, nearest-even, overflow to ±inf, NaN kept;
  float32 fields: the value verbatim (NaN and inf kept);
* X fields are written as all ones, so memory read back as if it had alpha is opaque;
* luminance from colour (L8, A8L8, A4L4, L16): L = 0.2125·r + 0.7154·g + 0.0721·b (the
  weights D3DX uses), computed in float64 and rounded to float32 before quantizing, so grey
  (r = g = b) gives exactly L = r;
* the bump luminance of L6V5U5 / X8L8V8U8 comes from b, where the sampler returns it;
* DXT: quantize to 8 bits by the UNORM rule, then :func:`.dxt.encode_dxt`.

Inputs are rounded to float32 first (the pipeline's precision).  Depth formats go through
:mod:`.depth`; ``unpack_rgba`` of one gives (d, d, d, 1) for looking at it.  Palettized
(P8, A8P8: indices, read through a palette by :mod:`.palette`), YUV, index and vertex-data
formats have no colour conversion and raise D3DERR_INVALIDCALL.

Regions
-------
A memory argument is a 2-D ``uint8`` array ``(rows, ≥ row bytes)``; ``unpack_rgba`` reads its
top-left ``width × height`` pixels, so a caller can pass a whole surface or a slice
``bits[y0:y1, x0*bpp:x1*bpp]``.  :func:`unpack_rect` and :func:`pack_rect` take the whole
surface and pixel coordinates instead, and do the slicing (for DXT in block rows and block
columns: x0 and y0 must then be multiples of 4, and a rect that ends inside a block rewrites
that whole block, as a DXT lock of a 4-aligned rect would).
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .bitfields import check_extent, check_memory, pixel_view, read_field, store_field
from .depth import read_depth_stencil, uint_to_depth
from .descriptors import Channel, FormatInfo, FormatKind, format_info
from .dxt import decode_dxt, encode_dxt
from .half import float_to_half_bits, half_bits_to_float
from .unorm import float_to_snorm, float_to_unorm, snorm_to_float, unorm_to_float

__all__ = ["unpack_rgba", "pack_rgba", "unpack_rect", "pack_rect", "LUMA_WEIGHTS"]

#: Weights for luminance from colour (what D3DX uses when it converts RGB to L formats).
LUMA_WEIGHTS = (0.2125, 0.7154, 0.0721)

_NO_COLOUR = (FormatKind.PALETTIZED, FormatKind.VIDEO, FormatKind.INDEX, FormatKind.VERTEXDATA)


def _colour_info(fmt: int, action: str) -> FormatInfo:
    info = format_info(fmt)
    if info.kind in _NO_COLOUR:
        raise InvalidCallError(f"{info.name} ({info.kind.value}) has no colour to {action}")
    return info


def _decode_field(raw: np.ndarray, ch: Channel) -> np.ndarray:
    if ch.encoding == "unorm":
        return unorm_to_float(raw, ch.bits)
    if ch.encoding == "snorm":
        return snorm_to_float(raw, ch.bits)
    if ch.bits == 16:
        return half_bits_to_float(raw)
    return raw.astype(np.uint32).view(np.float32)


def _encode_field(value: np.ndarray, ch: Channel) -> np.ndarray:
    if ch.encoding == "unorm":
        return float_to_unorm(value, ch.bits)
    if ch.encoding == "snorm":
        return float_to_snorm(value, ch.bits)
    if ch.bits == 16:
        return float_to_half_bits(value)
    return np.asarray(value, dtype=np.float32).view(np.uint32)


def _assemble(info: FormatInfo, fields: dict[str, np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    """(h, w, 4) float32 from decoded fields, following the descriptor's swizzle."""
    out = np.empty(shape + (4,), dtype=np.float32)
    for i, src in enumerate(info.swizzle):
        if isinstance(src, float):
            out[..., i] = src
        elif src == "c":
            u, v = fields["u"].astype(np.float64), fields["v"].astype(np.float64)
            out[..., i] = np.sqrt(np.maximum(0.0, 1.0 - u * u - v * v))
        else:
            out[..., i] = fields[src]
    return out


def unpack_rgba(fmt: int, bits, width: int, height: int) -> np.ndarray:
    """The sampled float32 RGBA ``(height, width, 4)`` of the top-left pixels of `bits`."""
    info = _colour_info(fmt, "unpack")
    check_extent(width, height)
    if info.kind is FormatKind.COMPRESSED:
        return unorm_to_float(decode_dxt(fmt, bits, width, height), 8)
    if info.kind is FormatKind.DEPTH_STENCIL:
        depth, stencil = read_depth_stencil(fmt, bits, width, height)
        fields = {}
        if info.depth_bits:
            fields["d"] = uint_to_depth(fmt, depth)
        if info.stencil_bits:
            fields["s"] = unorm_to_float(stencil, info.stencil_bits)
        return _assemble(info, fields, (height, width))
    bits = check_memory(bits, height, width * info.bytes_per_pixel, writable=False)
    px = pixel_view(info, bits, width, height)
    fields = {ch.name: _decode_field(read_field(px, ch), ch)
              for ch in info.channels if ch.encoding != "raw"}
    return _assemble(info, fields, (height, width))


def _as_rgba(rgba) -> np.ndarray:
    try:
        rgba = np.asarray(rgba, dtype=np.float32)
    except (TypeError, ValueError) as exc:
        raise InvalidCallError(f"colours must be a (height, width, 4) float array: {exc}") from None
    if rgba.ndim != 3 or rgba.shape[2] != 4 or rgba.shape[0] < 1 or rgba.shape[1] < 1:
        raise InvalidCallError(f"colours must be a (height, width, 4) float array, got shape {rgba.shape}")
    return rgba


def _source(info: FormatInfo, ch: Channel, rgba: np.ndarray) -> np.ndarray:
    """The float32 value a field is written from: its sampled component, or luma."""
    comps = [i for i, s in enumerate(info.swizzle) if s == ch.name]
    if len(comps) == 1:
        return rgba[..., comps[0]]
    wr, wg, wb = LUMA_WEIGHTS
    c = rgba.astype(np.float64)
    return (wr * c[..., 0] + wg * c[..., 1] + wb * c[..., 2]).astype(np.float32)


def _pack_into(info: FormatInfo, px: np.ndarray, rgba: np.ndarray) -> None:
    for ch in info.channels:
        if ch.name == "x":
            store_field(px, ch, (1 << ch.bits) - 1)
        else:
            store_field(px, ch, _encode_field(_source(info, ch, rgba), ch))


def pack_rgba(fmt: int, rgba) -> np.ndarray:
    """Float RGBA ``(h, w, 4)`` → new uint8 memory ``(rows, row bytes)`` in format `fmt`.

    rows is h (⌈h/4⌉ for DXT); row bytes is w · bytes-per-pixel (⌈w/4⌉ · block size for DXT).
    """
    info = _colour_info(fmt, "pack")
    rgba = _as_rgba(rgba)
    if info.kind is FormatKind.DEPTH_STENCIL:
        raise InvalidCallError(f"{info.name} holds depth, not colour: use depth_to_uint and "
                               "write_depth_stencil")
    if info.kind is FormatKind.COMPRESSED:
        return encode_dxt(fmt, float_to_unorm(rgba, 8).astype(np.uint8))
    h, w = rgba.shape[:2]
    out = np.zeros((h, w * info.bytes_per_pixel), dtype=np.uint8)
    _pack_into(info, pixel_view(info, out, w, h), rgba)
    return out


def _region(info: FormatInfo, bits: np.ndarray, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
    """The slice of `bits` holding pixels [x0, x1) × [y0, y1) (whole blocks for DXT)."""
    for name, v in (("x0", x0), ("y0", y0), ("x1", x1), ("y1", y1)):
        if not isinstance(v, (int, np.integer)) or isinstance(v, bool):
            raise InvalidCallError(f"{name} must be an integer, got {v!r}")
    if not (0 <= x0 < x1 and 0 <= y0 < y1):
        raise InvalidCallError(f"rect ({x0}, {y0})-({x1}, {y1}) is empty or negative")
    bw, bh = info.block_width, info.block_height
    if x0 % bw or y0 % bh:
        raise InvalidCallError(f"{info.name} rects must start on a {bw}x{bh} block boundary, "
                               f"got ({x0}, {y0})")
    r0, r1 = y0 // bh, -(-y1 // bh)
    c0, c1 = x0 // bw * info.block_bytes, -(-x1 // bw) * info.block_bytes
    if bits.shape[0] < r1 or bits.shape[1] < c1:
        raise InvalidCallError(f"rect ({x0}, {y0})-({x1}, {y1}) lies outside memory of shape "
                               f"{bits.shape} ({info.name})")
    return bits[r0:r1, c0:c1]


def unpack_rect(fmt: int, bits, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
    """Sampled float32 RGBA of pixels [x0, x1) × [y0, y1) of the whole-surface memory `bits`."""
    info = _colour_info(fmt, "unpack")
    bits = check_memory(bits, 1, 1, writable=False)
    return unpack_rgba(fmt, _region(info, bits, x0, y0, x1, y1), x1 - x0, y1 - y0)


def pack_rect(fmt: int, bits, x0: int, y0: int, rgba) -> None:
    """Write float RGBA ``(h, w, 4)`` into `bits` (whole surface) at pixel (x0, y0), in place."""
    info = _colour_info(fmt, "pack")
    rgba = _as_rgba(rgba)
    bits = check_memory(bits, 1, 1, writable=True)
    h, w = rgba.shape[:2]
    view = _region(info, bits, x0, y0, x0 + w, y0 + h)
    if info.kind is FormatKind.DEPTH_STENCIL:
        raise InvalidCallError(f"{info.name} holds depth, not colour: use write_depth_stencil")
    if info.kind is FormatKind.COMPRESSED:
        view[...] = encode_dxt(fmt, float_to_unorm(rgba, 8).astype(np.uint8))
    else:
        _pack_into(info, pixel_view(info, view, w, h), rgba)
