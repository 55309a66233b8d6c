"""The function-like macros of the D3D9 headers, as functions.

Colours are D3DCOLOR DWORDs, 0xAARRGGBB.  Float render states travel as their
IEEE-754 bit pattern, hence F2DW/DW2F.
"""

from __future__ import annotations

import math
import struct

from .vertex import D3DDECLTYPE


def D3DCOLOR_ARGB(a, r, g, b) -> int:
    """Pack four 0-255 channels into a D3DCOLOR; each channel is masked to 8 bits as in C.

    #define D3DCOLOR_ARGB(a,r,g,b) ((D3DCOLOR)((((a)&0xff)<<24)|(((r)&0xff)<<16)|(((g)&0xff)<<8)|((b)&0xff)))

    Python: a function returning the DWORD as an int.
    """
    return ((int(a) & 0xFF) << 24) | ((int(r) & 0xFF) << 16) | ((int(g) & 0xFF) << 8) | (int(b) & 0xFF)


def D3DCOLOR_RGBA(r, g, b, a) -> int:
    """Pack four 0-255 channels, given in R, G, B, A order, into a D3DCOLOR (0xAARRGGBB).

    #define D3DCOLOR_RGBA(r,g,b,a) D3DCOLOR_ARGB(a,r,g,b)

    Python: a function returning the DWORD as an int.
    """
    return D3DCOLOR_ARGB(a, r, g, b)


def D3DCOLOR_XRGB(r, g, b) -> int:
    """Opaque colour: alpha 0xFF.

    #define D3DCOLOR_XRGB(r,g,b) D3DCOLOR_ARGB(0xff,r,g,b)

    Python: a function returning the DWORD as an int.
    """
    return D3DCOLOR_ARGB(0xFF, r, g, b)


def D3DCOLOR_XYUV(y, u, v) -> int:
    """Pack Y, U, V channels into a D3DCOLOR with alpha 0xFF.

    #define D3DCOLOR_XYUV(y,u,v) D3DCOLOR_ARGB(0xff,y,u,v)

    Python: a function returning the DWORD as an int.
    """
    return D3DCOLOR_ARGB(0xFF, y, u, v)


def D3DCOLOR_AYUV(a, y, u, v) -> int:
    """Pack A, Y, U, V channels into a D3DCOLOR.

    #define D3DCOLOR_AYUV(a,y,u,v) D3DCOLOR_ARGB(a,y,u,v)

    Python: a function returning the DWORD as an int.
    """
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
    """D3DCOLOR from 0.0-1.0 floats.  Truncates (0.5 -> 127), unlike D3DXCOLOR's rounding.

    #define D3DCOLOR_COLORVALUE(r,g,b,a) D3DCOLOR_RGBA((DWORD)((r)*255.f),(DWORD)((g)*255.f),(DWORD)((b)*255.f),(DWORD)((a)*255.f))

    Python: a function returning the DWORD as an int.
    """
    return D3DCOLOR_RGBA(_unit_to_byte(r), _unit_to_byte(g), _unit_to_byte(b), _unit_to_byte(a))


def D3DVS_VERSION(_Major: int, _Minor: int) -> int:
    """Vertex-shader version token: vs_3_0 is 0xFFFE0300.

    #define D3DVS_VERSION(_Major,_Minor) (0xFFFE0000|((_Major)<<8)|(_Minor))

    Python: a function returning the DWORD token as an int.
    """
    return 0xFFFE0000 | (_Major << 8) | _Minor


def D3DPS_VERSION(_Major: int, _Minor: int) -> int:
    """Pixel-shader version token: ps_3_0 is 0xFFFF0300.

    #define D3DPS_VERSION(_Major,_Minor) (0xFFFF0000|((_Major)<<8)|(_Minor))

    Python: a function returning the DWORD token as an int.
    """
    return 0xFFFF0000 | (_Major << 8) | _Minor


def D3DSHADER_VERSION_MAJOR(_Version: int) -> int:
    """The major version of a shader version token (3 for vs_3_0).

    #define D3DSHADER_VERSION_MAJOR(_Version) (((_Version)>>8)&0xFF)

    Python: a function returning an int.
    """
    return (_Version >> 8) & 0xFF


def D3DSHADER_VERSION_MINOR(_Version: int) -> int:
    """The minor version of a shader version token (0 for vs_3_0).

    #define D3DSHADER_VERSION_MINOR(_Version) (((_Version)>>0)&0xFF)

    Python: a function returning an int.
    """
    return _Version & 0xFF


def F2DW(f) -> int:
    """The float32 bit pattern of ``f`` as an unsigned 32-bit int (1.0 -> 0x3F800000).

    DWORD F2DW(FLOAT f);

    Python: the helper of the SDK samples (`*((DWORD*)&f)`), for float render states.

    Values beyond the float32 range become +/-infinity, as a C cast to float does.
    """
    try:
        return struct.unpack("<I", struct.pack("<f", f))[0]
    except OverflowError:
        return struct.unpack("<I", struct.pack("<f", math.copysign(math.inf, f)))[0]


def DW2F(dw: int) -> float:
    """The float32 whose bit pattern is the low 32 bits of ``dw``, as a Python float.

    FLOAT DW2F(DWORD dw);

    Python: the inverse of F2DW (`*((FLOAT*)&dw)`); returns a Python float holding the float32
    value.
    """
    return struct.unpack("<f", struct.pack("<I", int(dw) & 0xFFFFFFFF))[0]


def D3DDECL_END():
    """The element that terminates a vertex declaration: {0xFF, 0, UNUSED, 0, 0, 0}.

    #define D3DDECL_END() {0xFF,0,D3DDECLTYPE_UNUSED,0,0,0}

    Python: a function returning a new D3DVERTEXELEMENT9.
    """
    from ..structs import D3DVERTEXELEMENT9   # structs imports constants: bind late
    return D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE.UNUSED.value, 0, 0, 0)


__all__ = [
    "D3DCOLOR_ARGB", "D3DCOLOR_RGBA", "D3DCOLOR_XRGB", "D3DCOLOR_XYUV", "D3DCOLOR_AYUV",
    "D3DCOLOR_COLORVALUE", "D3DVS_VERSION", "D3DPS_VERSION", "D3DSHADER_VERSION_MAJOR",
    "D3DSHADER_VERSION_MINOR", "F2DW", "DW2F", "D3DDECL_END",
]
