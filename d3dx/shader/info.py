"""D3DXGetShaderVersion, D3DXGetShaderSize, D3DXFindShaderComment and the semantics queries.

They read a token stream through pyd3d9's decoder, so a broken stream is the decoder's
D3DERR_INVALIDCALL. The semantics are what a program declares or writes:

- inputs: every dcl of an input register, with its usage (vertex shaders, ps_3_0); in
  ps_2_0 / ps_2_x a declared t# is TEXCOORD<n> and v# COLOR<n>; ps_1_x declares nothing,
  so the t# and v# it reads are TEXCOORD<n> and COLOR<n>;
- outputs: vs_3_0's dcl'd o# registers; before vs_3_0 the registers written (oPos
  POSITION0, oFog FOG0, oPts PSIZE0, oD# COLOR#, oT# TEXCOORD#); pixel shaders oC# COLOR#
  and oDepth DEPTH0 (r0 is COLOR0 in ps_1_x);

each (usage, index) once, in the order the program first declares or writes it.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from pyd3d9.errors import InvalidCallError
from pyd3d9.shader import decode_program
from pyd3d9.shader import registers as regs

__all__ = ["D3DXGetShaderVersion", "D3DXGetShaderSize", "D3DXFindShaderComment",
           "D3DXGetShaderInputSemantics", "D3DXGetShaderOutputSemantics", "D3DXSEMANTIC"]

_POSITION, _PSIZE, _TEXCOORD, _COLOR, _FOG, _DEPTH = 0, 4, 5, 10, 11, 12


@dataclass
class D3DXSEMANTIC:
    """A D3DDECLUSAGE and its index."""
    Usage: int = 0
    UsageIndex: int = 0


def _words(pFunction, where: str) -> list[int]:
    data = pFunction
    if hasattr(data, "GetBufferPointer"):
        data = data.GetBufferPointer()
    if isinstance(data, (bytes, bytearray, memoryview)):
        raw = bytes(data)
        return list(struct.unpack(f"<{len(raw) // 4}I", raw[:len(raw) // 4 * 4]))
    try:
        return [int(w) & 0xFFFFFFFF for w in data]
    except TypeError:
        raise InvalidCallError(f"{where}: pFunction must be bytes, an ID3DXBuffer or DWORDs, "
                               f"got {type(pFunction).__name__}") from None


def _program(pFunction, where: str):
    if pFunction is None:
        raise InvalidCallError(f"{where}: pFunction is NULL")
    return decode_program(_words(pFunction, where), None, where)


def D3DXGetShaderVersion(pFunction):
    """The shader's version token.

    DWORD D3DXGetShaderVersion(CONST DWORD* pFunction);

    Python: pFunction is the token stream (bytes, an ID3DXBuffer, DWORDs) or None (0).
    """
    if pFunction is None:
        return 0
    words = _words(pFunction, "D3DXGetShaderVersion")
    return words[0] if words else 0


def D3DXGetShaderSize(pFunction):
    """The size of the shader in bytes, version token to end token.

    UINT D3DXGetShaderSize(CONST DWORD* pFunction);

    Python: None gives 0.
    """
    if pFunction is None:
        return 0
    return len(_program(pFunction, "D3DXGetShaderSize").tokens)


def D3DXFindShaderComment(pFunction, FourCC):
    """The payload of the first comment block whose first DWORD is FourCC.

    HRESULT D3DXFindShaderComment(CONST DWORD* pFunction, DWORD FourCC, LPCVOID* ppData,
        UINT* pSizeInBytes);

    Python: returns the bytes after the FourCC (their len() is pSizeInBytes), or None where
    D3DX returns S_FALSE (no such comment).
    """
    program = _program(pFunction, "D3DXFindShaderComment")
    for comment in program.comments:
        if len(comment.data) >= 4 and struct.unpack_from("<I", comment.data)[0] == FourCC:
            return comment.data[4:]
    return None


def _ordered(pairs) -> list[D3DXSEMANTIC]:
    seen, out = set(), []
    for usage, index in pairs:
        if (usage, index) not in seen:
            seen.add((usage, index))
            out.append(D3DXSEMANTIC(usage, index))
    return out


def D3DXGetShaderInputSemantics(pFunction, pSemantics=None, pCount=None):
    """The semantics of the shader's inputs.

    HRESULT D3DXGetShaderInputSemantics(CONST DWORD* pFunction, D3DXSEMANTIC* pSemantics,
        UINT* pCount);

    Python: pSemantics and pCount may be omitted; returns the list of D3DXSEMANTIC (its len()
    is the count).
    """
    program = _program(pFunction, "D3DXGetShaderInputSemantics")
    pairs = []
    for ins in program.instructions:
        d = ins.dst
        if ins.opcode == 31 and d.type in (regs.INPUT, regs.TEXTURE):
            if ins.dcl.usage is not None:
                pairs.append((ins.dcl.usage, ins.dcl.usage_index))
            else:
                pairs.append((_TEXCOORD if d.type == regs.TEXTURE else _COLOR, d.index))
        elif program.kind == "ps" and program.version < (2, 0):
            used = list(ins.srcs) + ([d] if d is not None and d.type == regs.TEXTURE else [])
            for p in used:
                if p.type in (regs.INPUT, regs.TEXTURE):
                    pairs.append((_TEXCOORD if p.type == regs.TEXTURE else _COLOR, p.index))
    return _ordered(pairs)


def D3DXGetShaderOutputSemantics(pFunction, pSemantics=None, pCount=None):
    """The semantics of the shader's outputs.

    HRESULT D3DXGetShaderOutputSemantics(CONST DWORD* pFunction, D3DXSEMANTIC* pSemantics,
        UINT* pCount);

    Python: pSemantics and pCount may be omitted; returns the list of D3DXSEMANTIC.
    """
    program = _program(pFunction, "D3DXGetShaderOutputSemantics")
    vs, pairs = program.kind == "vs", []
    for ins in program.instructions:
        d = ins.dst
        if d is None or ins.opcode in (81, 48, 47):
            continue
        if ins.opcode == 31:
            if vs and d.type == regs.OUTPUT and program.version >= (3, 0):
                pairs.append((ins.dcl.usage, ins.dcl.usage_index))
            continue
        if vs and program.version < (3, 0):
            if d.type == regs.RASTOUT:
                pairs.append(((_POSITION, _FOG, _PSIZE)[d.index], 0))
            elif d.type == regs.ATTROUT:
                pairs.append((_COLOR, d.index))
            elif d.type == regs.TEXCRDOUT:
                pairs.append((_TEXCOORD, d.index))
        elif not vs:
            if d.type == regs.COLOROUT or (program.version < (2, 0) and d.type == regs.TEMP
                                           and d.index == 0):
                pairs.append((_COLOR, d.index))
            elif d.type == regs.DEPTHOUT:
                pairs.append((_DEPTH, 0))
    return _ordered(pairs)
