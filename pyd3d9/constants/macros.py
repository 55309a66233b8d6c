"""The function-like macros of the D3D9 headers, as functions.

Colours are D3DCOLOR DWORDs, 0xAARRGGBB.  Float render states travel as their
IEEE-754 bit pattern, hence F2DW/DW2F.
"""

from __future__ import annotations

import math
import struct

from .vertex import D3DDECLTYPE


def D3DCOLOR_ARGB(a, r, g, b) -> int:
    """Pack four 0-255 channels into a D3DCOLOR; each channel is masked to 8 bits as in C."""
    return ((int(a) & 0xFF) << 24) | ((int(r) & 0xFF) << 16) | ((int(g) & 0xFF) << 8) | (int(b) & 0xFF)


def D3DCOLOR_RGBA(r, g, b, a) -> int:
    return D3DCOLOR_ARGB(a, r, g, b)


def D3DCOLOR_XRGB(r, g, b) -> int:
    """Opaque colour: alpha 0xFF."""
    return D3DCOLOR_ARGB(0xFF, r, g, b)


def D3DCOLOR_XYUV(y, u, v) -> int:
    return D3DCOLOR_ARGB(0xFF, y, u, v)


def D3DCOLOR_AYUV(a, y, u, v) -> int:
    return D3DCOLOR_ARGB(a, y, u, v)


def _unit_to_byte(x) -> int:
    """(DWORD)(x * 255.f): truncation toward zero, no rounding and no clamping.

    NaN and infinities give 0, the low byte of the x86 "integer indefinite"
    0x80000000 that the C cast produces for them.
    """
    v = float(x) * 255.0
    if not math.isfinite(v):
        return 0
    return int(v)


def D3DCOLOR_COLORVALUE(r, g, b, a) -> int:
    """D3DCOLOR from 0.0-1.0 floats.  Truncates (0.5 -> 127), unlike D3DXCOLOR's rounding."""
    return D3DCOLOR_RGBA(_unit_to_byte(r), _unit_to_byte(g), _unit_to_byte(b), _unit_to_byte(a))


def D3DVS_VERSION(_Major: int, _Minor: int) -> int:
    """Vertex-shader version token: vs_3_0 is 0xFFFE0300."""
    return 0xFFFE0000 | (_Major << 8) | _Minor


def D3DPS_VERSION(_Major: int, _Minor: int) -> int:
    """Pixel-shader version token: ps_3_0 is 0xFFFF0300."""
    return 0xFFFF0000 | (_Major << 8) | _Minor


def D3DSHADER_VERSION_MAJOR(_Version: int) -> int:
    return (_Version >> 8) & 0xFF


def D3DSHADER_VERSION_MINOR(_Version: int) -> int:
    return _Version & 0xFF


def F2DW(f) -> int:
    """The float32 bit pattern of ``f`` as an unsigned 32-bit int (1.0 -> 0x3F800000).

    Values beyond the float32 range become +/-infinity, as a C cast to float does.
    """
    try:
        return struct.unpack("<I", struct.pack("<f", f))[0]
    except OverflowError:
        return struct.unpack("<I", struct.pack("<f", math.copysign(math.inf, f)))[0]


def DW2F(dw: int) -> float:
    """The float32 whose bit pattern is the low 32 bits of ``dw``, as a Python float."""
    return struct.unpack("<f", struct.pack("<I", int(dw) & 0xFFFFFFFF))[0]


def D3DDECL_END():
    """The element that terminates a vertex declaration: {0xFF, 0, UNUSED, 0, 0, 0}."""
    from ..structs import D3DVERTEXELEMENT9   # structs imports constants: bind late
    return D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE.UNUSED.value, 0, 0, 0)


__all__ = [
    "D3DCOLOR_ARGB", "D3DCOLOR_RGBA", "D3DCOLOR_XRGB", "D3DCOLOR_XYUV", "D3DCOLOR_AYUV",
    "D3DCOLOR_COLORVALUE", "D3DVS_VERSION", "D3DPS_VERSION", "D3DSHADER_VERSION_MAJOR",
    "D3DSHADER_VERSION_MINOR", "F2DW", "DW2F", "D3DDECL_END",
]
