"""The DDS container: header parsing and writing, and the order of its surfaces.

A DDS file is the magic ``"DDS "``, a 124-byte DDS_HEADER (with its 32-byte DDS_PIXELFORMAT)
and the surfaces' bytes, tightly packed (row pitch = width · bytes per pixel, or ⌈w/4⌉ blocks
for DXT): for a 2D texture its mip levels largest first; for a cube map the six faces in
the order +X, −X, +Y, −Y, +Z, −Z, each with all its mip levels; for a volume texture each
level's slices front to back.

A format is stored either as bit masks (RGB, luminance, alpha-only and bump formats, the
table :data:`MASK_FORMATS`) or as a FourCC holding the D3DFORMAT value itself (DXT1–DXT5,
YUY2/UYVY, and the float and 16-bit-per-channel formats, which D3DX writes as their numeric
D3DFORMAT value).  Any header this module cannot read raises D3DXERR_INVALIDDATA.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

import numpy as np

from pyd3d9.constants import (D3DFMT_A1R5G5B5, D3DFMT_A2B10G10R10, D3DFMT_A2R10G10B10,
                              D3DFMT_A4L4, D3DFMT_A4R4G4B4, D3DFMT_A8, D3DFMT_A8B8G8R8,
                              D3DFMT_A8L8, D3DFMT_A8R3G3B2, D3DFMT_A8R8G8B8, D3DFMT_G16R16,
                              D3DFMT_L16, D3DFMT_L8, D3DFMT_Q8W8V8U8, D3DFMT_R3G3B2,
                              D3DFMT_R5G6B5, D3DFMT_R8G8B8, D3DFMT_V16U16, D3DFMT_V8U8,
                              D3DFMT_X1R5G5B5, D3DFMT_X4R4G4B4, D3DFMT_X8B8G8R8, D3DFMT_X8R8G8B8,
                              D3DFMT_L6V5U5, D3DFMT_X8L8V8U8, D3DFMT_A2W10V10U10)
from pyd3d9.errors import InvalidDataError
from pyd3d9.formats import format_info, is_known_format, surface_nbytes, surface_shape
from pyd3d9.formats.descriptors import FormatKind

__all__ = ["DDS_MAGIC", "DdsImage", "parse_dds", "write_dds", "MASK_FORMATS",
           "DDSD_CAPS", "DDSD_HEIGHT", "DDSD_WIDTH", "DDSD_PITCH", "DDSD_PIXELFORMAT",
           "DDSD_MIPMAPCOUNT", "DDSD_LINEARSIZE", "DDSD_DEPTH", "DDPF_ALPHAPIXELS", "DDPF_ALPHA",
           "DDPF_FOURCC", "DDPF_RGB", "DDPF_LUMINANCE", "DDPF_BUMPDUDV", "DDSCAPS_COMPLEX",
           "DDSCAPS_TEXTURE", "DDSCAPS_MIPMAP", "DDSCAPS2_CUBEMAP", "DDSCAPS2_CUBEMAP_ALLFACES",
           "DDSCAPS2_VOLUME", "KIND_2D", "KIND_CUBE", "KIND_VOLUME"]

DDS_MAGIC = b"DDS "
HEADER_SIZE = 124
PIXELFORMAT_SIZE = 32

DDSD_CAPS = 0x1
DDSD_HEIGHT = 0x2
DDSD_WIDTH = 0x4
DDSD_PITCH = 0x8
DDSD_PIXELFORMAT = 0x1000
DDSD_MIPMAPCOUNT = 0x20000
DDSD_LINEARSIZE = 0x80000
DDSD_DEPTH = 0x800000

DDPF_ALPHAPIXELS = 0x1
DDPF_ALPHA = 0x2
DDPF_FOURCC = 0x4
DDPF_RGB = 0x40
DDPF_LUMINANCE = 0x20000
DDPF_BUMPDUDV = 0x80000

DDSCAPS_COMPLEX = 0x8
DDSCAPS_TEXTURE = 0x1000
DDSCAPS_MIPMAP = 0x400000
DDSCAPS2_CUBEMAP = 0x200
DDSCAPS2_CUBEMAP_ALLFACES = 0xFC00        # the six DDSCAPS2_CUBEMAP_POSITIVEX … NEGATIVEZ bits
DDSCAPS2_VOLUME = 0x200000

KIND_2D, KIND_CUBE, KIND_VOLUME = "2d", "cube", "volume"

#: D3DFORMAT -> (DDPF flags, bit count, R, G, B, A masks); the DDS programming guide's table.
MASK_FORMATS: dict[int, tuple[int, int, int, int, int, int]] = {
    D3DFMT_A8R8G8B8: (DDPF_RGB | DDPF_ALPHAPIXELS, 32, 0xFF0000, 0xFF00, 0xFF, 0xFF000000),
    D3DFMT_X8R8G8B8: (DDPF_RGB, 32, 0xFF0000, 0xFF00, 0xFF, 0),
    D3DFMT_A8B8G8R8: (DDPF_RGB | DDPF_ALPHAPIXELS, 32, 0xFF, 0xFF00, 0xFF0000, 0xFF000000),
    D3DFMT_X8B8G8R8: (DDPF_RGB, 32, 0xFF, 0xFF00, 0xFF0000, 0),
    D3DFMT_R8G8B8: (DDPF_RGB, 24, 0xFF0000, 0xFF00, 0xFF, 0),
    D3DFMT_R5G6B5: (DDPF_RGB, 16, 0xF800, 0x7E0, 0x1F, 0),
    D3DFMT_X1R5G5B5: (DDPF_RGB, 16, 0x7C00, 0x3E0, 0x1F, 0),
    D3DFMT_A1R5G5B5: (DDPF_RGB | DDPF_ALPHAPIXELS, 16, 0x7C00, 0x3E0, 0x1F, 0x8000),
    D3DFMT_A4R4G4B4: (DDPF_RGB | DDPF_ALPHAPIXELS, 16, 0xF00, 0xF0, 0xF, 0xF000),
    D3DFMT_X4R4G4B4: (DDPF_RGB, 16, 0xF00, 0xF0, 0xF, 0),
    D3DFMT_R3G3B2: (DDPF_RGB, 8, 0xE0, 0x1C, 0x3, 0),
    D3DFMT_A8R3G3B2: (DDPF_RGB | DDPF_ALPHAPIXELS, 16, 0xE0, 0x1C, 0x3, 0xFF00),
    D3DFMT_A2R10G10B10: (DDPF_RGB | DDPF_ALPHAPIXELS, 32, 0x3FF00000, 0xFFC00, 0x3FF, 0xC0000000),
    D3DFMT_A2B10G10R10: (DDPF_RGB | DDPF_ALPHAPIXELS, 32, 0x3FF, 0xFFC00, 0x3FF00000, 0xC0000000),
    D3DFMT_G16R16: (DDPF_RGB, 32, 0xFFFF, 0xFFFF0000, 0, 0),
    D3DFMT_A8: (DDPF_ALPHA, 8, 0, 0, 0, 0xFF),
    D3DFMT_L8: (DDPF_LUMINANCE, 8, 0xFF, 0, 0, 0),
    D3DFMT_L16: (DDPF_LUMINANCE, 16, 0xFFFF, 0, 0, 0),
    D3DFMT_A8L8: (DDPF_LUMINANCE | DDPF_ALPHAPIXELS, 16, 0xFF, 0, 0, 0xFF00),
    D3DFMT_A4L4: (DDPF_LUMINANCE | DDPF_ALPHAPIXELS, 8, 0xF, 0, 0, 0xF0),
    D3DFMT_V8U8: (DDPF_BUMPDUDV, 16, 0xFF, 0xFF00, 0, 0),
    D3DFMT_V16U16: (DDPF_BUMPDUDV, 32, 0xFFFF, 0xFFFF0000, 0, 0),
    D3DFMT_Q8W8V8U8: (DDPF_BUMPDUDV, 32, 0xFF, 0xFF00, 0xFF0000, 0xFF000000),
    D3DFMT_L6V5U5: (DDPF_BUMPDUDV | DDPF_LUMINANCE, 16, 0x1F, 0x3E0, 0xFC00, 0),
    D3DFMT_X8L8V8U8: (DDPF_BUMPDUDV | DDPF_LUMINANCE, 32, 0xFF, 0xFF00, 0xFF0000, 0),
    D3DFMT_A2W10V10U10: (DDPF_BUMPDUDV | DDPF_ALPHAPIXELS, 32, 0x3FF, 0xFFC00, 0x3FF00000,
                         0xC0000000),
}

_BY_MASKS = {v: k for k, v in MASK_FORMATS.items()}

_HEADER = struct.Struct("<7I44x")                 # dwSize … dwMipMapCount, dwReserved1[11]
_PIXELFORMAT = struct.Struct("<8I")
_CAPS = struct.Struct("<5I")                      # dwCaps, dwCaps2, dwCaps3, dwCaps4, dwReserved2


@dataclass
class DdsImage:
    """The contents of a DDS file.

    ``surfaces[face][level]`` is the raw memory of one surface, uint8 ``(rows, row bytes)``
    in the format's layout (a volume level is ``(depth, rows, row bytes)``); a 2D or volume
    texture has one face.
    """

    format: int
    width: int
    height: int
    depth: int
    levels: int
    kind: str
    surfaces: list = field(default_factory=list)

    @property
    def faces(self) -> int:
        return 6 if self.kind == KIND_CUBE else 1


def _level_dims(w: int, h: int, d: int, level: int) -> tuple[int, int, int]:
    return max(1, w >> level), max(1, h >> level), max(1, d >> level)


def _format_of(pf_flags, fourcc, bits, masks) -> int:
    if pf_flags & DDPF_FOURCC:
        if not is_known_format(fourcc):
            raise InvalidDataError(f"DDS: unknown FourCC 0x{fourcc:08X}")
        kind = format_info(fourcc).kind
        if kind in (FormatKind.DEPTH_STENCIL, FormatKind.INDEX, FormatKind.VERTEXDATA):
            raise InvalidDataError(f"DDS: {format_info(fourcc).name} is not a texture format")
        return fourcc
    key = (pf_flags & (DDPF_RGB | DDPF_ALPHA | DDPF_LUMINANCE | DDPF_BUMPDUDV | DDPF_ALPHAPIXELS),
           bits) + tuple(masks)
    fmt = _BY_MASKS.get(key)
    if fmt is None and pf_flags & DDPF_ALPHAPIXELS:
        # an alpha mask with the ALPHAPIXELS flag missing is how some writers store alpha
        fmt = _BY_MASKS.get((key[0] | DDPF_ALPHAPIXELS,) + key[1:])
    if fmt is None:
        raise InvalidDataError(f"DDS: no D3DFORMAT has pixel format flags 0x{pf_flags:X}, "
                               f"{bits} bits, masks " + ", ".join(f"0x{m:X}" for m in masks))
    return fmt


def parse_dds(data: bytes) -> DdsImage:
    """Read a whole DDS file (bytes); D3DXERR_INVALIDDATA when it is not one or is truncated."""
    if len(data) < 4 + HEADER_SIZE or data[:4] != DDS_MAGIC:
        raise InvalidDataError("DDS: the file is shorter than its header or lacks the 'DDS ' magic")
    size, flags, height, width, _pitch, depth, mips = _HEADER.unpack_from(data, 4)
    pf = _PIXELFORMAT.unpack_from(data, 4 + 72)
    caps, caps2 = _CAPS.unpack_from(data, 4 + 104)[:2]
    if size != HEADER_SIZE or pf[0] != PIXELFORMAT_SIZE:
        raise InvalidDataError(f"DDS: header size {size} / pixel format size {pf[0]} "
                               f"(must be 124 / 32)")
    if width == 0 or height == 0:
        raise InvalidDataError(f"DDS: zero size {width}x{height}")
    fmt = _format_of(pf[1], pf[2], pf[3], pf[4:8])
    if caps2 & DDSCAPS2_CUBEMAP:
        if caps2 & DDSCAPS2_CUBEMAP_ALLFACES != DDSCAPS2_CUBEMAP_ALLFACES:
            raise InvalidDataError("DDS: cube maps with missing faces are not supported")
        if width != height:
            raise InvalidDataError(f"DDS: cube map faces {width}x{height} are not square")
        kind, depth = KIND_CUBE, 1
    elif caps2 & DDSCAPS2_VOLUME:
        kind = KIND_VOLUME
        if depth == 0:
            raise InvalidDataError("DDS: volume texture of depth 0")
    else:
        kind, depth = KIND_2D, 1
    levels = mips if (flags & DDSD_MIPMAPCOUNT) and mips > 0 else 1
    max_levels = max(width, height, depth).bit_length()
    if levels > max_levels:
        raise InvalidDataError(f"DDS: {levels} mip levels for a {width}x{height}x{depth} image "
                               f"(at most {max_levels})")
    image = DdsImage(fmt, width, height, depth, levels, kind)
    offset = 4 + HEADER_SIZE
    for _face in range(image.faces):
        chain = []
        for level in range(levels):
            w, h, d = _level_dims(width, height, depth, level)
            rows, row_bytes = surface_shape(fmt, w, h)
            n = rows * row_bytes * d
            if offset + n > len(data):
                raise InvalidDataError(f"DDS: the file ends inside level {level} "
                                       f"({len(data)} bytes, {offset + n} needed)")
            level_bits = np.frombuffer(data, np.uint8, n, offset).copy()
            shape = (d, rows, row_bytes) if kind == KIND_VOLUME else (rows, row_bytes)
            chain.append(level_bits.reshape(shape))
            offset += n
        image.surfaces.append(chain)
    return image


def pixel_format_fields(fmt: int) -> tuple[int, int, int, int, int, int, int]:
    """(dwFlags, dwFourCC, dwRGBBitCount, R, G, B, A masks) of DDS_PIXELFORMAT for `fmt`."""
    if fmt in MASK_FORMATS:
        flags, bits, r, g, b, a = MASK_FORMATS[fmt]
        return flags, 0, bits, r, g, b, a
    info = format_info(fmt)
    if info.kind in (FormatKind.DEPTH_STENCIL, FormatKind.INDEX, FormatKind.VERTEXDATA,
                     FormatKind.PALETTIZED):
        raise InvalidDataError(f"DDS: {info.name} cannot be stored in a DDS file here")
    return DDPF_FOURCC, fmt, 0, 0, 0, 0, 0


def write_dds(image: DdsImage) -> bytes:
    """The bytes of a DDS file holding `image` (header fields as DirectX writes them).

    dwFlags: CAPS | HEIGHT | WIDTH | PIXELFORMAT, with PITCH (row bytes of the top level) for
    uncompressed formats or LINEARSIZE (bytes of the top level) for DXT, MIPMAPCOUNT when
    there is more than one level and DEPTH for volumes.  dwCaps: TEXTURE, with COMPLEX |
    MIPMAP for a mip chain and COMPLEX for a cube map or volume.
    """
    fmt, info = image.format, format_info(image.format)
    pf_flags, fourcc, bits, r, g, b, a = pixel_format_fields(fmt)
    flags = DDSD_CAPS | DDSD_HEIGHT | DDSD_WIDTH | DDSD_PIXELFORMAT
    if info.is_compressed:
        flags |= DDSD_LINEARSIZE
        pitch = surface_nbytes(fmt, image.width, image.height)
    else:
        flags |= DDSD_PITCH
        pitch = surface_shape(fmt, image.width, image.height)[1]
    caps, caps2 = DDSCAPS_TEXTURE, 0
    if image.levels > 1:
        flags |= DDSD_MIPMAPCOUNT
        caps |= DDSCAPS_COMPLEX | DDSCAPS_MIPMAP
    if image.kind == KIND_CUBE:
        caps |= DDSCAPS_COMPLEX
        caps2 = DDSCAPS2_CUBEMAP | DDSCAPS2_CUBEMAP_ALLFACES
    elif image.kind == KIND_VOLUME:
        flags |= DDSD_DEPTH
        caps |= DDSCAPS_COMPLEX
        caps2 = DDSCAPS2_VOLUME
    depth = image.depth if image.kind == KIND_VOLUME else 0
    mips = image.levels if image.levels > 1 else 0
    out = [DDS_MAGIC,
           _HEADER.pack(HEADER_SIZE, flags, image.height, image.width, pitch, depth, mips),
           _PIXELFORMAT.pack(PIXELFORMAT_SIZE, pf_flags, fourcc, bits, r, g, b, a),
           _CAPS.pack(caps, caps2, 0, 0, 0)]
    for chain in image.surfaces:
        for level, bits_ in enumerate(chain):
            out.append(np.ascontiguousarray(bits_, dtype=np.uint8).tobytes())
    return b"".join(out)
