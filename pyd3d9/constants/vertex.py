"""Vertex input and primitive assembly: primitive types, FVF codes, vertex-declaration
enums, stream frequencies and clip status (d3d9types.h)."""

from __future__ import annotations

from enum import IntEnum, IntFlag

from ._export import export


class D3DPRIMITIVETYPE(IntEnum):
    POINTLIST = 1
    LINELIST = 2
    LINESTRIP = 3
    TRIANGLELIST = 4
    TRIANGLESTRIP = 5
    TRIANGLEFAN = 6


class D3DFVF(IntFlag):
    """Flexible-vertex-format bits.  Position (POSITION_MASK) and texture count (TEXCOUNT_MASK)
    are fields, not single bits: XYZB3 is 0xA, TEX3 is 0x300."""
    RESERVED0 = 0x001
    XYZ = 0x002
    XYZRHW = 0x004
    XYZB1 = 0x006
    XYZB2 = 0x008
    XYZB3 = 0x00A
    XYZB4 = 0x00C
    XYZB5 = 0x00E
    XYZW = 0x4002
    POSITION_MASK = 0x400E
    NORMAL = 0x010
    PSIZE = 0x020
    DIFFUSE = 0x040
    SPECULAR = 0x080
    TEXCOUNT_MASK = 0xF00
    TEX0 = 0x000
    TEX1 = 0x100
    TEX2 = 0x200
    TEX3 = 0x300
    TEX4 = 0x400
    TEX5 = 0x500
    TEX6 = 0x600
    TEX7 = 0x700
    TEX8 = 0x800
    LASTBETA_UBYTE4 = 0x1000
    RESERVED2 = 0x6000
    LASTBETA_D3DCOLOR = 0x8000


D3DFVF_TEXCOUNT_SHIFT = 8

# The 2-bit texture-coordinate size codes that D3DFVF_TEXCOORDSIZEn() places at bit 16 + 2*set.
D3DFVF_TEXTUREFORMAT2 = 0
D3DFVF_TEXTUREFORMAT1 = 3
D3DFVF_TEXTUREFORMAT3 = 1
D3DFVF_TEXTUREFORMAT4 = 2


def D3DFVF_TEXCOORDSIZE1(CoordIndex: int) -> int:
    """FVF bits declaring texture set ``CoordIndex`` as one float.

    #define D3DFVF_TEXCOORDSIZE1(CoordIndex) (D3DFVF_TEXTUREFORMAT1 << (CoordIndex*2 + 16))

    Python: a function returning an int.
    """
    return D3DFVF_TEXTUREFORMAT1 << (CoordIndex * 2 + 16)


def D3DFVF_TEXCOORDSIZE2(CoordIndex: int) -> int:
    """FVF bits declaring texture set ``CoordIndex`` as two floats (the default, so 0).

    #define D3DFVF_TEXCOORDSIZE2(CoordIndex) (D3DFVF_TEXTUREFORMAT2)

    Python: a function returning an int.
    """
    return D3DFVF_TEXTUREFORMAT2


def D3DFVF_TEXCOORDSIZE3(CoordIndex: int) -> int:
    """FVF bits declaring texture set ``CoordIndex`` as three floats.

    #define D3DFVF_TEXCOORDSIZE3(CoordIndex) (D3DFVF_TEXTUREFORMAT3 << (CoordIndex*2 + 16))

    Python: a function returning an int.
    """
    return D3DFVF_TEXTUREFORMAT3 << (CoordIndex * 2 + 16)


def D3DFVF_TEXCOORDSIZE4(CoordIndex: int) -> int:
    """FVF bits declaring texture set ``CoordIndex`` as four floats.

    #define D3DFVF_TEXCOORDSIZE4(CoordIndex) (D3DFVF_TEXTUREFORMAT4 << (CoordIndex*2 + 16))

    Python: a function returning an int.
    """
    return D3DFVF_TEXTUREFORMAT4 << (CoordIndex * 2 + 16)


class D3DDECLTYPE(IntEnum):
    """Vertex-element data types."""
    FLOAT1 = 0
    FLOAT2 = 1
    FLOAT3 = 2
    FLOAT4 = 3
    D3DCOLOR = 4
    UBYTE4 = 5
    SHORT2 = 6
    SHORT4 = 7
    UBYTE4N = 8
    SHORT2N = 9
    SHORT4N = 10
    USHORT2N = 11
    USHORT4N = 12
    UDEC3 = 13
    DEC3N = 14
    FLOAT16_2 = 15
    FLOAT16_4 = 16
    UNUSED = 17


class D3DDECLMETHOD(IntEnum):
    """Tessellator processing methods; everything but DEFAULT is for patches."""
    DEFAULT = 0
    PARTIALU = 1
    PARTIALV = 2
    CROSSUV = 3
    UV = 4
    LOOKUP = 5
    LOOKUPPRESAMPLED = 6


class D3DDECLUSAGE(IntEnum):
    """Vertex-element semantics."""
    POSITION = 0
    BLENDWEIGHT = 1
    BLENDINDICES = 2
    NORMAL = 3
    PSIZE = 4
    TEXCOORD = 5
    TANGENT = 6
    BINORMAL = 7
    TESSFACTOR = 8
    POSITIONT = 9
    COLOR = 10
    FOG = 11
    DEPTH = 12
    SAMPLE = 13


MAXD3DDECLUSAGE = D3DDECLUSAGE.SAMPLE.value
MAXD3DDECLUSAGEINDEX = 15
MAXD3DDECLLENGTH = 64                   # not counting the D3DDECL_END() element
MAXD3DDECLMETHOD = D3DDECLMETHOD.LOOKUPPRESAMPLED.value
MAXD3DDECLTYPE = D3DDECLTYPE.UNUSED.value
D3DDP_MAXTEXCOORD = 8
# Not in the PC SDK headers (the name comes from the Xbox 360 SDK); D3D9 has 16 streams.
D3DMAXSTREAMS = 16
D3DPV_DONOTCOPYDATA = 1                 # ProcessVertices flag


class D3DSTREAMSOURCE(IntFlag):
    """SetStreamSourceFreq markers, OR'ed with the instance count or the divisor."""
    INDEXEDDATA = 1 << 30
    INSTANCEDATA = 2 << 30


class D3DCS(IntFlag):
    """Clip-status bits of D3DCLIPSTATUS9.ClipUnion / ClipIntersection."""
    LEFT = 0x1
    RIGHT = 0x2
    TOP = 0x4
    BOTTOM = 0x8
    FRONT = 0x10
    BACK = 0x20
    PLANE0 = 0x40
    PLANE1 = 0x80
    PLANE2 = 0x100
    PLANE3 = 0x200
    PLANE4 = 0x400
    PLANE5 = 0x800
    ALL = 0xFFF


class D3DCLIPPLANE(IntFlag):
    """D3DRS_CLIPPLANEENABLE bits (C names D3DCLIPPLANE0..5)."""
    _0 = 1 << 0
    _1 = 1 << 1
    _2 = 1 << 2
    _3 = 1 << 3
    _4 = 1 << 4
    _5 = 1 << 5


D3DMAXUSERCLIPPLANES = 32

__all__ = [
    "D3DFVF_TEXCOUNT_SHIFT", "D3DFVF_TEXTUREFORMAT1", "D3DFVF_TEXTUREFORMAT2",
    "D3DFVF_TEXTUREFORMAT3", "D3DFVF_TEXTUREFORMAT4", "D3DFVF_TEXCOORDSIZE1",
    "D3DFVF_TEXCOORDSIZE2", "D3DFVF_TEXCOORDSIZE3", "D3DFVF_TEXCOORDSIZE4",
    "MAXD3DDECLUSAGE", "MAXD3DDECLUSAGEINDEX", "MAXD3DDECLLENGTH", "MAXD3DDECLMETHOD",
    "MAXD3DDECLTYPE", "D3DDP_MAXTEXCOORD", "D3DMAXSTREAMS", "D3DPV_DONOTCOPYDATA",
    "D3DMAXUSERCLIPPLANES",
]
__all__ += export(globals(), D3DPRIMITIVETYPE, "D3DPT_")
__all__ += export(globals(), D3DFVF, "D3DFVF_")
__all__ += export(globals(), D3DDECLTYPE, "D3DDECLTYPE_")
__all__ += export(globals(), D3DDECLMETHOD, "D3DDECLMETHOD_")
__all__ += export(globals(), D3DDECLUSAGE, "D3DDECLUSAGE_")
__all__ += export(globals(), D3DSTREAMSOURCE, "D3DSTREAMSOURCE_")
__all__ += export(globals(), D3DCS, "D3DCS_")
__all__ += export(globals(), D3DCLIPPLANE, "D3DCLIPPLANE")
