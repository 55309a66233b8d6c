"""What each D3DFORMAT is: its bits, its channels, and what sampling it returns.

Everything that touches surface memory (both devices, the runtime's Clear / ColorFill /
StretchRect / LockRect, D3DX file I/O) asks this table instead of knowing formats itself,
so that a layout is written down once (spec §3).

Formats are keyed by their integer D3DFORMAT value, not by an enum, so this module depends
on nothing but :mod:`pyd3d9.errors`.

Layout vocabulary
-----------------
A pixel is a little-endian integer of ``bits_per_pixel`` bits; channels are named from the
MSB down in the D3D name, so a :class:`Channel` records the bit offset of its least
significant bit (``shift``) and its width.  Channel names:

``r g b a``  colour and alpha        ``l``  luminance           ``x``  unused bits
``u v w q``  signed bump components  ``p``  palette index        ``d s`` depth, stencil

Encodings: ``unorm`` (v / (2^n - 1)), ``snorm`` (two's complement, v / (2^(n-1) - 1), -2^(n-1)
reads as -1), ``float`` (IEEE half or single by width), ``float24`` (the D24FS8 depth),
``raw`` (bits with no colour meaning: x, p, d, s of the integer depth formats).

``swizzle`` says what a sampler returns: for each of r, g, b, a either a channel name or a
constant.  Missing channels read 1 (spec §3), except A8 → (0, 0, 0, a).  ``"c"`` is the
CxV8U8 derived channel sqrt(1 - u² - v²).
"""

from __future__ import annotations

import enum
import operator
from dataclasses import dataclass
from typing import Union

from ..errors import InvalidCallError

__all__ = [
    "FormatKind", "Channel", "FormatInfo", "format_info", "is_known_format", "known_formats",
    "format_name", "make_fourcc", "pitch_for", "surface_rows", "surface_shape",
    "surface_nbytes", "mip_dimension", "mip_level_size", "full_mip_count",
]


class FormatKind(enum.Enum):
    """The families that behave differently when read, written or validated."""

    UNORM = "unorm colour"
    LUMINANCE = "luminance"
    SIGNED = "signed bump"
    FLOAT = "float"
    DEPTH_STENCIL = "depth/stencil"
    COMPRESSED = "compressed"
    PALETTIZED = "palettized"
    VIDEO = "video (YUV)"
    INDEX = "index"
    VERTEXDATA = "vertexdata"


@dataclass(frozen=True)
class Channel:
    """One bit field of a pixel: ``(pixel >> shift) & (2**bits - 1)``."""

    name: str
    shift: int
    bits: int
    encoding: str


Swizzle = tuple[Union[str, float], Union[str, float], Union[str, float], Union[str, float]]


@dataclass(frozen=True)
class FormatInfo:
    """The immutable description of one D3DFORMAT.

    For compressed and video formats memory is organised in blocks of
    ``block_width`` × ``block_height`` pixels taking ``block_bytes`` each; for every other
    format a block is one pixel and ``block_bytes == bytes_per_pixel``.
    ``bytes_per_pixel`` is 0 where a pixel has no whole byte size (DXT) or no size at all
    (VERTEXDATA).
    """

    id: int
    name: str
    kind: FormatKind
    bits_per_pixel: int
    block_width: int
    block_height: int
    block_bytes: int
    channels: tuple[Channel, ...]
    swizzle: Swizzle
    has_alpha: bool
    depth_bits: int = 0
    stencil_bits: int = 0
    is_lockable_depth: bool = False

    @property
    def bytes_per_pixel(self) -> int:
        if self.block_width == 1 and self.block_height == 1:
            return self.block_bytes
        if self.kind is FormatKind.VIDEO:
            return self.block_bytes // self.block_width
        return 0

    @property
    def is_float(self) -> bool:
        """True when the format stores IEEE floats (R16F … A32B32G32R32F, D32F_LOCKABLE, D24FS8)."""
        return any(c.encoding in ("float", "float24") for c in self.channels)

    @property
    def is_compressed(self) -> bool:
        return self.kind is FormatKind.COMPRESSED

    @property
    def is_depth_stencil(self) -> bool:
        return self.kind is FormatKind.DEPTH_STENCIL

    @property
    def is_block(self) -> bool:
        """True when memory holds blocks of several pixels (DXT, YUY2/UYVY)."""
        return self.block_width > 1 or self.block_height > 1

    def channel(self, name: str) -> Channel | None:
        """The channel called `name`, or None."""
        for c in self.channels:
            if c.name == name:
                return c
        return None


def make_fourcc(code: str) -> int:
    """MAKEFOURCC: the four characters as a little-endian DWORD ('DXT1' → 0x31545844)."""
    a, b, c, d = (ord(ch) for ch in code)
    return a | (b << 8) | (c << 16) | (d << 24)


# --- the table ----------------------------------------------------------------------------

_FORMATS: dict[int, FormatInfo] = {}

_RGB1: Swizzle = ("r", "g", "b", 1.0)
_RGBA: Swizzle = ("r", "g", "b", "a")
_NONE: Swizzle = (1.0, 1.0, 1.0, 1.0)


def _fields(spec: str, encoding: str = "unorm") -> tuple[Channel, ...]:
    """Channels from a D3D-style name, MSB first: ``"a8r8g8b8"`` or ``"x1r5g5b5"``.

    Every field gets `encoding`, except ``x`` and ``p`` which are always raw.
    """
    parts: list[tuple[str, int]] = []
    i = 0
    while i < len(spec):
        name = spec[i]
        j = i + 1
        while j < len(spec) and spec[j].isdigit():
            j += 1
        parts.append((name, int(spec[i + 1:j])))
        i = j
    channels = []
    shift = 0
    for name, bits in reversed(parts):
        enc = "raw" if name in "xp" else encoding
        channels.append(Channel(name, shift, bits, enc))
        shift += bits
    return tuple(reversed(channels))


def _add(fid: int, name: str, kind: FormatKind, bpp: int, channels: tuple[Channel, ...] = (),
         swizzle: Swizzle = _NONE, *, block: tuple[int, int, int] | None = None,
         depth_bits: int = 0, stencil_bits: int = 0, lockable: bool = False) -> None:
    bw, bh, bbytes = block if block else (1, 1, bpp // 8)
    has_alpha = any(c.name == "a" for c in channels) or kind is FormatKind.COMPRESSED
    _FORMATS[fid] = FormatInfo(fid, "D3DFMT_" + name, kind, bpp, bw, bh, bbytes, channels,
                               swizzle, has_alpha, depth_bits, stencil_bits, lockable)


def _colour(fid: int, name: str, swizzle: Swizzle = _RGBA) -> None:
    ch = _fields(name.lower())
    _add(fid, name, FormatKind.UNORM, sum(c.bits for c in ch), ch, swizzle)


_colour(20, "R8G8B8", _RGB1)
_colour(21, "A8R8G8B8")
_colour(22, "X8R8G8B8", _RGB1)
_colour(23, "R5G6B5", _RGB1)
_colour(24, "X1R5G5B5", _RGB1)
_colour(25, "A1R5G5B5")
_colour(26, "A4R4G4B4")
_colour(27, "R3G3B2", _RGB1)
_colour(28, "A8", (0.0, 0.0, 0.0, "a"))
_colour(29, "A8R3G3B2")
_colour(30, "X4R4G4B4", _RGB1)
_colour(31, "A2B10G10R10")
_colour(32, "A8B8G8R8")
_colour(33, "X8B8G8R8", _RGB1)
_colour(34, "G16R16", ("r", "g", 1.0, 1.0))
_colour(35, "A2R10G10B10")
_colour(36, "A16B16G16R16")

# Palettized pixels are indices: their colour comes from the device's palette (`.palette`).
_add(40, "A8P8", FormatKind.PALETTIZED, 16, _fields("a8p8"))
_add(41, "P8", FormatKind.PALETTIZED, 8, _fields("p8"))

for _fid, _name, _swz in ((50, "L8", ("l", "l", "l", 1.0)), (51, "A8L8", ("l", "l", "l", "a")),
                          (52, "A4L4", ("l", "l", "l", "a")), (81, "L16", ("l", "l", "l", 1.0))):
    _ch = _fields(_name.lower())
    _add(_fid, _name, FormatKind.LUMINANCE, sum(c.bits for c in _ch), _ch, _swz)


def _bump(fid: int, name: str, swizzle: Swizzle) -> None:
    """Signed u, v, w, q; a luminance or alpha field in a bump format stays unsigned."""
    ch = tuple(Channel(c.name, c.shift, c.bits, "unorm" if c.name in "la" else c.encoding)
               for c in _fields(name.lower(), "snorm"))
    _add(fid, name, FormatKind.SIGNED, sum(c.bits for c in ch), ch, swizzle)


_bump(60, "V8U8", ("u", "v", 1.0, 1.0))
_bump(61, "L6V5U5", ("u", "v", "l", 1.0))
_bump(62, "X8L8V8U8", ("u", "v", "l", 1.0))
_bump(63, "Q8W8V8U8", ("u", "v", "w", "q"))
_bump(64, "V16U16", ("u", "v", 1.0, 1.0))
_bump(67, "A2W10V10U10", ("u", "v", "w", "a"))
_bump(110, "Q16W16V16U16", ("u", "v", "w", "q"))
# CxV8U8 stores V8U8; "Cx" names the channel the sampler derives, so it is no bit field.
_add(117, "CxV8U8", FormatKind.SIGNED, 16, _fields("v8u8", "snorm"), ("u", "v", "c", 1.0))


def _float(fid: int, name: str, spec: str, swizzle: Swizzle) -> None:
    ch = _fields(spec, "float")
    _add(fid, name, FormatKind.FLOAT, sum(c.bits for c in ch), ch, swizzle)


_float(111, "R16F", "r16", ("r", 1.0, 1.0, 1.0))
_float(112, "G16R16F", "g16r16", ("r", "g", 1.0, 1.0))
_float(113, "A16B16G16R16F", "a16b16g16r16", _RGBA)
_float(114, "R32F", "r32", ("r", 1.0, 1.0, 1.0))
_float(115, "G32R32F", "g32r32", ("r", "g", 1.0, 1.0))
_float(116, "A32B32G32R32F", "a32b32g32r32", _RGBA)


def _depth(fid: int, name: str, spec: str, lockable: bool = False, depth_encoding: str = "raw") -> None:
    ch = tuple(Channel(c.name, c.shift, c.bits, depth_encoding if c.name == "d" else "raw")
               for c in _fields(spec))
    d = next((c.bits for c in ch if c.name == "d"), 0)
    s = next((c.bits for c in ch if c.name == "s"), 0)
    view = "d" if d else "s"      # what a debugging view (unpack_rgba, save_png) shows
    _add(fid, name, FormatKind.DEPTH_STENCIL, sum(c.bits for c in ch), ch, (view, view, view, 1.0),
         depth_bits=d, stencil_bits=s, lockable=lockable)


_depth(70, "D16_LOCKABLE", "d16", lockable=True)
_depth(71, "D32", "d32")
_depth(73, "D15S1", "d15s1")
_depth(75, "D24S8", "d24s8")
_depth(77, "D24X8", "d24x8")
_depth(79, "D24X4S4", "d24x4s4")
_depth(80, "D16", "d16")
_depth(82, "D32F_LOCKABLE", "d32", lockable=True, depth_encoding="float")
_depth(83, "D24FS8", "d24s8", depth_encoding="float24")
_depth(84, "D32_LOCKABLE", "d32", lockable=True)     # Direct3D 9Ex
_depth(85, "S8_LOCKABLE", "s8", lockable=True)       # Direct3D 9Ex

for _n, _bytes in ((1, 8), (2, 16), (3, 16), (4, 16), (5, 16)):
    _add(make_fourcc(f"DXT{_n}"), f"DXT{_n}", FormatKind.COMPRESSED, _bytes // 2, (), _RGBA,
         block=(4, 4, _bytes))
for _code in ("UYVY", "YUY2"):
    _add(make_fourcc(_code), _code, FormatKind.VIDEO, 16, (), _RGB1, block=(2, 1, 4))

_add(100, "VERTEXDATA", FormatKind.VERTEXDATA, 0, block=(1, 1, 0))
_add(101, "INDEX16", FormatKind.INDEX, 16)
_add(102, "INDEX32", FormatKind.INDEX, 32)
del _fid, _name, _swz, _ch, _n, _bytes, _code


# --- look-ups ------------------------------------------------------------------------------

def format_info(fmt: int) -> FormatInfo:
    """The descriptor of D3DFORMAT `fmt`; D3DERR_INVALIDCALL for an unknown value."""
    info = _FORMATS.get(_as_id(fmt))
    if info is None:
        raise InvalidCallError(f"Format {fmt!r} is not a D3DFORMAT pyd3d9 knows")
    return info


def _as_id(fmt) -> int | None:
    """`fmt` as an int if it is an integer (int, IntEnum, numpy integer), else None."""
    if isinstance(fmt, bool):
        return None
    try:
        return operator.index(fmt)
    except TypeError:
        return None


def is_known_format(fmt: int) -> bool:
    """True when `fmt` is in the table (D3DFMT_UNKNOWN, 0, is not)."""
    return _as_id(fmt) in _FORMATS


def known_formats() -> tuple[int, ...]:
    """Every format id in the table, in increasing order."""
    return tuple(sorted(_FORMATS))


def format_name(fmt: int) -> str:
    """``"D3DFMT_A8R8G8B8"`` for a known id, else the number, for messages."""
    info = _FORMATS.get(_as_id(fmt))
    return info.name if info else f"D3DFORMAT {fmt!r}"


def _check_size(name: str, value: int) -> int:
    v = _as_id(value)
    if v is None or v < 1:
        raise InvalidCallError(f"{name} must be a positive integer, got {value!r}")
    return v


def _sized(fmt: int) -> FormatInfo:
    info = format_info(fmt)
    if info.block_bytes == 0:
        raise InvalidCallError(f"{info.name} has no pixel size, so it has no pitch")
    return info


def pitch_for(fmt: int, width: int) -> int:
    """Bytes per row (per block row for DXT): ``ceil(width / block_width) · block_bytes``.

    No padding is added (spec §3 allows padding to 4 bytes; pyd3d9 never pads, so R8G8B8 rows
    are 3·w bytes).  DXT: ``max(1, (w+3)//4) · block size``.
    """
    info = _sized(fmt)
    width = _check_size("Width", width)
    return -(-width // info.block_width) * info.block_bytes


def surface_rows(fmt: int, height: int) -> int:
    """Rows of memory: `height`, or block rows ``ceil(height/4)`` for DXT."""
    info = _sized(fmt)
    height = _check_size("Height", height)
    return -(-height // info.block_height)


def surface_shape(fmt: int, width: int, height: int) -> tuple[int, int]:
    """``(rows, pitch)``: the shape of the ``uint8`` array that holds one surface."""
    return surface_rows(fmt, height), pitch_for(fmt, width)


def surface_nbytes(fmt: int, width: int, height: int) -> int:
    """Total bytes of one surface: rows · pitch."""
    rows, pitch = surface_shape(fmt, width, height)
    return rows * pitch


def mip_dimension(size: int, level: int) -> int:
    """One axis of mip `level`: ``max(1, size >> level)``."""
    size = _check_size("size", size)
    lv = _as_id(level)
    if lv is None or lv < 0:
        raise InvalidCallError(f"Level must be a non-negative integer, got {level!r}")
    return max(1, size >> lv)


def mip_level_size(width: int, height: int, level: int) -> tuple[int, int]:
    """``(max(1, w >> level), max(1, h >> level))``."""
    return mip_dimension(width, level), mip_dimension(height, level)


def full_mip_count(width: int, height: int, depth: int = 1) -> int:
    """Levels in a full chain: ``1 + floor(log2(max dimension))``."""
    return max(_check_size("Width", width), _check_size("Height", height),
               _check_size("Depth", depth)).bit_length()
