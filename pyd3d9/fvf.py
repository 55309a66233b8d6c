"""Flexible vertex formats: validation, vertex size, and the equivalent declaration (spec §4).

An FVF code lays a vertex out in a fixed order: position, blend weights (and the optional
blend indices in the last "beta"), normal, point size, diffuse, specular, texture sets.
:func:`declaration_from_fvf` gives the vertex elements that layout means, so the devices
only ever read declarations:

==========================  ====================================================
FVF                         elements (stream 0, method DEFAULT)
==========================  ====================================================
XYZ                         POSITION0 FLOAT3
XYZRHW                      POSITIONT0 FLOAT4
XYZW                        POSITION0 FLOAT4
XYZBn (n betas)             POSITION0 FLOAT3, BLENDWEIGHT0 FLOATn; with LASTBETA_UBYTE4 /
                            LASTBETA_D3DCOLOR the last beta is BLENDINDICES0 UBYTE4 / D3DCOLOR
                            and n − 1 weights remain (none for XYZB1)
NORMAL                      NORMAL0 FLOAT3
PSIZE                       PSIZE0 FLOAT1
DIFFUSE, SPECULAR           COLOR0, COLOR1 D3DCOLOR
TEXn                        TEXCOORDi FLOATk, k from D3DFVF_TEXCOORDSIZEk(i) (default 2)
==========================  ====================================================

Rules checked by :func:`validate_fvf` (INVALIDCALL otherwise): only defined bits (the
reserved 0x1 and 0x2000 are not); a position of none, XYZ, XYZRHW, XYZB1–5 or XYZW; at most 8
texture sets; at most one LASTBETA flag, and only with XYZB1–5; XYZB5 only with a LASTBETA
flag (five blend weights do not exist). TEXCOORDSIZE bits of texture sets beyond the count
are ignored, as by D3D9.
"""

from __future__ import annotations

from .backend import DECLTYPE_SIZE, VertexElement
from .errors import InvalidCallError
from .structs import as_index

__all__ = ["validate_fvf", "fvf_vertex_size", "declaration_from_fvf"]

_POSITION_MASK = 0x400E
_XYZ, _XYZRHW, _XYZW = 0x2, 0x4, 0x4002
_BETA_POSITIONS = {0x6: 1, 0x8: 2, 0xA: 3, 0xC: 4, 0xE: 5}
_NORMAL, _PSIZE, _DIFFUSE, _SPECULAR = 0x10, 0x20, 0x40, 0x80
_LASTBETA_UBYTE4, _LASTBETA_D3DCOLOR = 0x1000, 0x8000
_DEFINED = (_POSITION_MASK | _NORMAL | _PSIZE | _DIFFUSE | _SPECULAR | 0xF00 | _LASTBETA_UBYTE4
            | _LASTBETA_D3DCOLOR | 0xFFFF0000)

# D3DDECLTYPE / D3DDECLUSAGE values used here.
_FLOAT1, _FLOAT3, _FLOAT4, _D3DCOLOR, _UBYTE4 = 0, 2, 3, 4, 5
_POSITION, _BLENDWEIGHT, _BLENDINDICES, _U_NORMAL, _U_PSIZE, _TEXCOORD, _POSITIONT, _COLOR = (
    0, 1, 2, 3, 4, 5, 9, 10)

#: TEXCOORDSIZE code -> number of floats (D3DFVF_TEXTUREFORMAT2 = 0, 3 → 1, 1 → 3, 2 → 4).
_TEXCOORD_FLOATS = {0: 2, 1: 3, 2: 4, 3: 1}


def validate_fvf(fvf) -> int:
    """`fvf` as an int if it is a valid FVF code; INVALIDCALL naming the broken rule otherwise."""
    index = as_index(fvf)
    if index is None:
        raise InvalidCallError(f"FVF must be an integer D3DFVF code, got {fvf!r}")
    fvf = index
    if not 0 <= fvf <= 0xFFFFFFFF:
        raise InvalidCallError(f"FVF 0x{fvf:X} is not a 32-bit value")
    if fvf & ~_DEFINED:
        raise InvalidCallError(f"FVF 0x{fvf:08X} has reserved bits set (0x{fvf & ~_DEFINED:X})")
    position = fvf & _POSITION_MASK
    if position not in (0, _XYZ, _XYZRHW, _XYZW) and position not in _BETA_POSITIONS:
        raise InvalidCallError(f"FVF 0x{fvf:08X}: position bits 0x{position:X} are not XYZ, XYZRHW, "
                               f"XYZB1-5 or XYZW")
    if (fvf >> 8) & 0xF > 8:
        raise InvalidCallError(f"FVF 0x{fvf:08X}: {(fvf >> 8) & 0xF} texture sets (at most 8)")
    lastbeta = fvf & (_LASTBETA_UBYTE4 | _LASTBETA_D3DCOLOR)
    if lastbeta == _LASTBETA_UBYTE4 | _LASTBETA_D3DCOLOR:
        raise InvalidCallError(f"FVF 0x{fvf:08X}: LASTBETA_UBYTE4 and LASTBETA_D3DCOLOR together")
    if lastbeta and position not in _BETA_POSITIONS:
        raise InvalidCallError(f"FVF 0x{fvf:08X}: a LASTBETA flag needs an XYZB1-5 position")
    if position == 0xE and not lastbeta:
        raise InvalidCallError(f"FVF 0x{fvf:08X}: XYZB5 needs a LASTBETA flag (at most 4 blend "
                               f"weights exist)")
    return fvf


def _texcoord_floats(fvf: int) -> list[int]:
    return [_TEXCOORD_FLOATS[(fvf >> (16 + 2 * i)) & 3] for i in range((fvf >> 8) & 0xF)]


def declaration_from_fvf(fvf) -> tuple[VertexElement, ...]:
    """The vertex elements (END excluded) that the FVF code stands for (see the module table)."""
    fvf = validate_fvf(fvf)
    elements: list[VertexElement] = []
    offset = 0

    def add(size: int, decltype: int, usage: int, index: int = 0) -> None:
        nonlocal offset
        elements.append(VertexElement(0, offset, decltype, 0, usage, index))
        offset += size

    position = fvf & _POSITION_MASK
    if position == _XYZRHW:
        add(16, _FLOAT4, _POSITIONT)
    elif position == _XYZW:
        add(16, _FLOAT4, _POSITION)
    elif position:
        add(12, _FLOAT3, _POSITION)
    betas = _BETA_POSITIONS.get(position, 0)
    if betas:
        lastbeta = fvf & (_LASTBETA_UBYTE4 | _LASTBETA_D3DCOLOR)
        weights = betas - 1 if lastbeta else betas
        if weights:
            add(4 * weights, _FLOAT1 + weights - 1, _BLENDWEIGHT)
        if lastbeta:
            add(4, _UBYTE4 if lastbeta == _LASTBETA_UBYTE4 else _D3DCOLOR, _BLENDINDICES)
    if fvf & _NORMAL:
        add(12, _FLOAT3, _U_NORMAL)
    if fvf & _PSIZE:
        add(4, _FLOAT1, _U_PSIZE)
    if fvf & _DIFFUSE:
        add(4, _D3DCOLOR, _COLOR, 0)
    if fvf & _SPECULAR:
        add(4, _D3DCOLOR, _COLOR, 1)
    for i, floats in enumerate(_texcoord_floats(fvf)):
        add(4 * floats, _FLOAT1 + floats - 1, _TEXCOORD, i)
    return tuple(elements)


def fvf_vertex_size(fvf) -> int:
    """Bytes per vertex of the FVF layout (D3DXGetFVFVertexSize's answer)."""
    return sum(DECLTYPE_SIZE[e.Type] for e in declaration_from_fvf(fvf))
