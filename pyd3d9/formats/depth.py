"""Depth and stencil as stored in D3D9's depth formats.

The depth test compares in the *stored* precision: a device quantizes the incoming z with
:func:`depth_to_uint` and compares that integer with the stored one (spec §7: D16 stores
round(z·65535), D24 uses 2²⁴ − 1).  Every format's stored value is an unsigned integer code
whose order is the order of the depths it stands for, so one integer comparison serves all:

=====================  =======  =================================================================
format                 bits     code
=====================  =======  =================================================================
D16, D16_LOCKABLE      16       UNORM: the §11.10 rule, NaN → 0, clamp, × (2ⁿ − 1), + 0.5, truncate
D15S1                  15       UNORM (D in bits 15–1, stencil in bit 0)
D24S8, D24X8, D24X4S4  24       UNORM (D in bits 31–8; X bits are written 0)
D32, D32_LOCKABLE      32       UNORM, computed exactly in integers
D24FS8                 24       float24, below
D32F_LOCKABLE          32       the float32 bit pattern of z after NaN → 0 and clamp to [0, 1]
=====================  =======  =================================================================

**D24FS8's float24** has no sign bit, a 4-bit exponent e (bits 23–20 of the code) with
bias 15 and a 20-bit mantissa m: value = 2^(e−15) · (1 + m/2²⁰) for e ≥ 1, and m · 2⁻³⁴ for
e = 0 (subnormals, continuing the e = 1 spacing).  1.0 is code 0xF00000; depths are clamped to
[0, 1] first, so the codes above 0xF00000 (values in (1, 2)) are never written, though they
decode.  Writing rounds to nearest, ties to even, like float16.  For non-negative values the
code is monotonic, so integer comparison of codes is depth comparison.

Stencil writes follow spec §7: ``s = (s & ~writemask) | (new & writemask)``, with the write
mask cut to the format's stencil bits.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidCallError
from .bitfields import check_extent, check_memory, pixel_view, read_field, store_field
from .descriptors import FormatInfo, FormatKind, format_info
from .unorm import float_to_unorm, saturate, unorm_to_float

__all__ = ["depth_to_uint", "uint_to_depth", "float_to_float24", "float24_to_float",
           "read_depth_stencil", "write_depth_stencil", "depth_stencil_info"]


def depth_stencil_info(fmt: int) -> FormatInfo:
    """The descriptor of `fmt`, which must be a depth/stencil format (else INVALIDCALL)."""
    info = format_info(fmt)
    if info.kind is not FormatKind.DEPTH_STENCIL:
        raise InvalidCallError(f"{info.name} is not a depth/stencil format")
    return info


def _depth_channel(info: FormatInfo):
    ch = info.channel("d")
    if ch is None:
        raise InvalidCallError(f"{info.name} has no depth bits")
    return ch


def float_to_float24(z) -> np.ndarray:
    """D24FS8's 24-bit code of the depths `z` (NaN → 0, clamped to [0, 1], nearest-even)."""
    x = saturate(z)
    bits32 = x.view(np.uint32).astype(np.int64)
    # Normal float24 (x ≥ 2^-14): rebias the exponent (127 → 15) and round off 3 mantissa bits;
    # a carry out of the mantissa correctly bumps the exponent.
    rebased = bits32 - (112 << 23)
    normal = (rebased + 3 + ((rebased >> 3) & 1)) >> 3
    subnormal = np.rint(x.astype(np.float64) * 2.0 ** 34).astype(np.int64)
    return np.where(bits32 >= (113 << 23), normal, subnormal).astype(np.uint32)


def float24_to_float(code) -> np.ndarray:
    """The float32 depth of D24FS8 codes (exact: a float24 fits in a float32)."""
    code = np.asarray(code).astype(np.uint32) & np.uint32(0xFFFFFF)
    e = code >> np.uint32(20)
    m = code & np.uint32(0xFFFFF)
    normal = (((e + np.uint32(112)) << np.uint32(23)) | (m << np.uint32(3))).view(np.float32)
    subnormal = (m.astype(np.float64) * 2.0 ** -34).astype(np.float32)
    return np.where(e > 0, normal, subnormal)


def depth_to_uint(fmt: int, z) -> np.ndarray:
    """Quantize depths `z` to the code format `fmt` stores (uint32).  See the module table."""
    info = depth_stencil_info(fmt)
    ch = _depth_channel(info)
    if ch.encoding == "float24":
        return float_to_float24(z)
    if ch.encoding == "float":
        return saturate(z).view(np.uint32)
    return float_to_unorm(z, ch.bits)


def uint_to_depth(fmt: int, code) -> np.ndarray:
    """The float32 depth a stored code stands for (the inverse of :func:`depth_to_uint`)."""
    info = depth_stencil_info(fmt)
    ch = _depth_channel(info)
    if ch.encoding == "float24":
        return float24_to_float(code)
    if ch.encoding == "float":
        return np.asarray(code).astype(np.uint32).view(np.float32)
    return unorm_to_float(code, ch.bits)


def read_depth_stencil(fmt: int, bits, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """``(depth codes uint32 (h, w), stencil uint8 (h, w))`` of the top-left pixels of `bits`.

    A format without stencil reads stencil 0; S8_LOCKABLE reads depth code 0.
    """
    info = depth_stencil_info(fmt)
    check_extent(width, height)
    bits = check_memory(bits, height, width * info.bytes_per_pixel, writable=False)
    px = pixel_view(info, bits, width, height)
    d, s = info.channel("d"), info.channel("s")
    depth = read_field(px, d).astype(np.uint32) if d else np.zeros((height, width), np.uint32)
    stencil = read_field(px, s).astype(np.uint8) if s else np.zeros((height, width), np.uint8)
    return depth, stencil


def write_depth_stencil(fmt: int, bits, width: int, height: int, depth_stored=None, stencil=None,
                        mask=None, stencil_write_mask: int = 0xFF) -> None:
    """Write depth codes and/or stencil values into the top-left pixels of `bits`, in place.

    `depth_stored` (codes from :func:`depth_to_uint`) and `stencil` are scalars or ``(h, w)``
    arrays; ``None`` leaves that part untouched, so writing depth keeps the stencil bits and
    vice versa.  `mask` (boolean ``(h, w)``) limits the write to some pixels.  Stencil is
    written through `stencil_write_mask` (STENCILWRITEMASK, cut to the format's bits).
    """
    info = depth_stencil_info(fmt)
    check_extent(width, height)
    bits = check_memory(bits, height, width * info.bytes_per_pixel, writable=True)
    px = pixel_view(info, bits, width, height)
    if mask is not None:
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (height, width):
            raise InvalidCallError(f"mask has shape {mask.shape}, expected {(height, width)}")
    if depth_stored is not None:
        depth_stored = np.asarray(depth_stored)
        if depth_stored.dtype.kind not in "ui":
            raise InvalidCallError(f"depth_stored must hold integer codes from depth_to_uint, "
                                   f"got {depth_stored.dtype}")
        store_field(px, _depth_channel(info), depth_stored, mask)
    if stencil is not None:
        s = info.channel("s")
        if s is None:
            raise InvalidCallError(f"{info.name} has no stencil bits")
        wm = np.uint64(stencil_write_mask & ((1 << s.bits) - 1))
        new = np.asarray(stencil).astype(np.uint64)
        merged = (read_field(px, s) & ~wm) | (new & wm)
        store_field(px, s, merged, mask)
