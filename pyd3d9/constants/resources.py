"""Formats, pools, usages, lock flags and resource types (d3d9types.h)."""

from __future__ import annotations

from enum import IntEnum, IntFlag

from ._export import export


def MAKEFOURCC(ch0, ch1, ch2, ch3) -> int:
    """The FOURCC code of four characters (str of length 1, or byte values), first in the low byte.

    #define MAKEFOURCC(ch0, ch1, ch2, ch3) ((DWORD)(BYTE)(ch0) | ((DWORD)(BYTE)(ch1) << 8) | ((DWORD)(BYTE)(ch2) << 16) | ((DWORD)(BYTE)(ch3) << 24))

    Python: a function returning the DWORD as an int.
    """
    def byte(ch) -> int:
        return (ord(ch) if isinstance(ch, str) else int(ch)) & 0xFF
    return byte(ch0) | byte(ch1) << 8 | byte(ch2) << 16 | byte(ch3) << 24


class D3DFORMAT(IntEnum):
    """Surface, texture, depth-stencil, vertex and index formats; channels named from the MSB down."""
    UNKNOWN = 0
    R8G8B8 = 20
    A8R8G8B8 = 21
    X8R8G8B8 = 22
    R5G6B5 = 23
    X1R5G5B5 = 24
    A1R5G5B5 = 25
    A4R4G4B4 = 26
    R3G3B2 = 27
    A8 = 28
    A8R3G3B2 = 29
    X4R4G4B4 = 30
    A2B10G10R10 = 31
    A8B8G8R8 = 32
    X8B8G8R8 = 33
    G16R16 = 34
    A2R10G10B10 = 35
    A16B16G16R16 = 36
    A8P8 = 40
    P8 = 41
    L8 = 50
    A8L8 = 51
    A4L4 = 52
    V8U8 = 60
    L6V5U5 = 61
    X8L8V8U8 = 62
    Q8W8V8U8 = 63
    V16U16 = 64
    A2W10V10U10 = 67
    UYVY = MAKEFOURCC("U", "Y", "V", "Y")
    R8G8_B8G8 = MAKEFOURCC("R", "G", "B", "G")
    YUY2 = MAKEFOURCC("Y", "U", "Y", "2")
    G8R8_G8B8 = MAKEFOURCC("G", "R", "G", "B")
    DXT1 = MAKEFOURCC("D", "X", "T", "1")
    DXT2 = MAKEFOURCC("D", "X", "T", "2")
    DXT3 = MAKEFOURCC("D", "X", "T", "3")
    DXT4 = MAKEFOURCC("D", "X", "T", "4")
    DXT5 = MAKEFOURCC("D", "X", "T", "5")
    D16_LOCKABLE = 70
    D32 = 71
    D15S1 = 73
    D24S8 = 75
    D24X8 = 77
    D24X4S4 = 79
    D16 = 80
    D32F_LOCKABLE = 82
    D24FS8 = 83
    D32_LOCKABLE = 84          # 9Ex
    S8_LOCKABLE = 85           # 9Ex
    L16 = 81
    VERTEXDATA = 100
    INDEX16 = 101
    INDEX32 = 102
    Q16W16V16U16 = 110
    MULTI2_ARGB8 = MAKEFOURCC("M", "E", "T", "1")
    R16F = 111
    G16R16F = 112
    A16B16G16R16F = 113
    R32F = 114
    G32R32F = 115
    A32B32G32R32F = 116
    CxV8U8 = 117
    A1 = 118                   # 9Ex
    A2B10G10R10_XR_BIAS = 119  # 9Ex
    BINARYBUFFER = 199         # 9Ex


class D3DPOOL(IntEnum):
    """Where a resource lives; decides lockability and whether Reset loses it."""
    DEFAULT = 0
    MANAGED = 1
    SYSTEMMEM = 2
    SCRATCH = 3


class D3DUSAGE(IntFlag):
    """Resource usage bits; the QUERY_ ones are only valid for CheckDeviceFormat."""
    RENDERTARGET = 0x1
    DEPTHSTENCIL = 0x2
    WRITEONLY = 0x8
    SOFTWAREPROCESSING = 0x10
    DONOTCLIP = 0x20
    POINTS = 0x40
    RTPATCHES = 0x80
    NPATCHES = 0x100
    DYNAMIC = 0x200
    AUTOGENMIPMAP = 0x400
    RESTRICTED_CONTENT = 0x800                   # 9Ex
    RESTRICT_SHARED_RESOURCE_DRIVER = 0x1000     # 9Ex
    RESTRICT_SHARED_RESOURCE = 0x2000            # 9Ex
    DMAP = 0x4000
    QUERY_LEGACYBUMPMAP = 0x8000
    QUERY_SRGBREAD = 0x10000
    QUERY_FILTER = 0x20000
    QUERY_SRGBWRITE = 0x40000
    QUERY_POSTPIXELSHADER_BLENDING = 0x80000
    QUERY_VERTEXTEXTURE = 0x100000
    QUERY_WRAPANDMIP = 0x200000
    NONSECURE = 0x800000                         # 9Ex
    TEXTAPI = 0x10000000                         # 9Ex


class D3DLOCK(IntFlag):
    """Lock/LockRect/LockBox flags."""
    READONLY = 0x10
    NOSYSLOCK = 0x800
    NOOVERWRITE = 0x1000
    DISCARD = 0x2000
    DONOTWAIT = 0x4000
    NO_DIRTY_UPDATE = 0x8000


class D3DRESOURCETYPE(IntEnum):
    """What IDirect3DResource9::GetType reports."""
    SURFACE = 1
    VOLUME = 2
    TEXTURE = 3
    VOLUMETEXTURE = 4
    CUBETEXTURE = 5
    VERTEXBUFFER = 6
    INDEXBUFFER = 7


class D3DMULTISAMPLE_TYPE(IntEnum):
    """Multisample modes; members whose C suffix starts with a digit carry a leading underscore."""
    NONE = 0
    NONMASKABLE = 1
    _2_SAMPLES = 2
    _3_SAMPLES = 3
    _4_SAMPLES = 4
    _5_SAMPLES = 5
    _6_SAMPLES = 6
    _7_SAMPLES = 7
    _8_SAMPLES = 8
    _9_SAMPLES = 9
    _10_SAMPLES = 10
    _11_SAMPLES = 11
    _12_SAMPLES = 12
    _13_SAMPLES = 13
    _14_SAMPLES = 14
    _15_SAMPLES = 15
    _16_SAMPLES = 16


class D3DCUBEMAP_FACES(IntEnum):
    """Cube texture faces, in the order of their surfaces."""
    POSITIVE_X = 0
    NEGATIVE_X = 1
    POSITIVE_Y = 2
    NEGATIVE_Y = 3
    POSITIVE_Z = 4
    NEGATIVE_Z = 5


D3DRTYPECOUNT = 8                      # D3DRTYPE_INDEXBUFFER + 1
MAX_DEVICE_IDENTIFIER_STRING = 512
D3D9_RESOURCE_PRIORITY_MINIMUM = 0x28000000
D3D9_RESOURCE_PRIORITY_LOW = 0x50000000
D3D9_RESOURCE_PRIORITY_NORMAL = 0x78000000
D3D9_RESOURCE_PRIORITY_HIGH = 0xA0000000
D3D9_RESOURCE_PRIORITY_MAXIMUM = 0xC8000000

__all__ = [
    "MAKEFOURCC", "D3DRTYPECOUNT", "MAX_DEVICE_IDENTIFIER_STRING",
    "D3D9_RESOURCE_PRIORITY_MINIMUM", "D3D9_RESOURCE_PRIORITY_LOW", "D3D9_RESOURCE_PRIORITY_NORMAL",
    "D3D9_RESOURCE_PRIORITY_HIGH", "D3D9_RESOURCE_PRIORITY_MAXIMUM",
]
__all__ += export(globals(), D3DFORMAT, "D3DFMT_")
__all__ += export(globals(), D3DPOOL, "D3DPOOL_")
__all__ += export(globals(), D3DUSAGE, "D3DUSAGE_")
__all__ += export(globals(), D3DLOCK, "D3DLOCK_")
__all__ += export(globals(), D3DRESOURCETYPE, "D3DRTYPE_")
__all__ += export(globals(), D3DMULTISAMPLE_TYPE, "D3DMULTISAMPLE_")
__all__ += export(globals(), D3DCUBEMAP_FACES, "D3DCUBEMAP_FACE_")
