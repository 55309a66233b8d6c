"""The constant table (CTAB comment) of a compiled shader, laid out as fxc lays it out.

Layout (offsets from the start of the table, after the `CTAB` FourCC), measured on fxc
9.29.952.3111 output: the 28-byte D3DXSHADER_CONSTANTTABLE header; one 20-byte
D3DXSHADER_CONSTANTINFO per constant, sorted by name; then per constant in that order its
name (NUL-terminated) and, when no earlier constant has the same type, its
D3DXSHADER_TYPEINFO (16 bytes, aligned to 4 with 0xAB filler; a struct's members come first, each
its name and type, then the (Name, TypeInfo) pairs), then its default value; the target
profile string; the creator string; 0xAB filler to a whole DWORD.  The header's Flags are the compile flags with D3DXSHADER_NO_PRESHADER (0x100).
:mod:`d3dx.shader.constant_table` reads it back.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from . import types as T

__all__ = ["CREATOR", "CtabEntry", "build_ctab"]

CREATOR = "Microsoft (R) HLSL Shader Compiler 9.29.952.3111"

REGSET = {"b": 0, "i": 1, "c": 2, "s": 3}
_CLASS_SCALAR, _CLASS_VECTOR, _CLASS_ROWS, _CLASS_COLUMNS, _CLASS_OBJECT, _CLASS_STRUCT = range(6)
_TYPES = {"void": 0, "bool": 1, "int": 2, "uint": 2, "half": 3, "float": 3, "double": 3,
          "string": 4, "texture": 5, "texture1d": 6, "texture2d": 7, "texture3d": 8,
          "texturecube": 9, "sampler": 10, "sampler1d": 11, "sampler2d": 12, "sampler3d": 13,
          "samplercube": 14}


@dataclass(frozen=True)
class CtabEntry:
    """One constant: its name, HLSL type, register set ('c', 'i', 'b', 's'), first register,
    register count and default value (bytes, or None)."""
    name: str
    type: T.Type
    regset: str
    index: int
    count: int
    default: bytes | None = None


class _Writer:
    def __init__(self, base: int):
        self.data = bytearray()
        self.base = base
        self.types: dict = {}

    @property
    def offset(self) -> int:
        return self.base + len(self.data)

    def string(self, s: str) -> int:
        at = self.offset
        self.data += s.encode("latin-1") + b"\0"
        return at

    def align(self) -> None:
        while len(self.data) % 4:
            self.data += b"\xab"

    def type(self, t: T.Type, shared: bool = True) -> int:
        """Write t's TYPEINFO (a constant's type is shared with an earlier constant of the
        same type; a struct member's is always written anew, as fxc does)."""
        key = _type_key(t)
        if shared and key in self.types:
            return self.types[key]
        members = []
        inner = t
        while isinstance(inner, T.ArrayType):
            inner = inner.element
        if isinstance(inner, T.StructType):
            for f in inner.fields:                  # each member's name, then its type
                name = self.string(f.name)
                members.append((name, self.type(f.type, shared=False)))
        self.align()
        cls, typ, rows, cols, elements = _describe(t)
        member_at = 0
        if members:
            member_at = self.offset
            for n, ti in members:
                self.data += struct.pack("<II", n, ti)
        at = self.offset
        self.data += struct.pack("<HHHHHHI", cls, typ, rows, cols, elements, len(members),
                                 member_at)
        if shared:
            self.types[key] = at
        return at


def _type_key(t):
    if isinstance(t, T.NumericType):
        return ("n", t.base if t.base not in ("half", "double") else "float", t.kind, t.rows,
                t.cols, t.majority if t.kind == "matrix" else None)
    if isinstance(t, T.ArrayType):
        return ("a", _type_key(t.element), t.length)
    if isinstance(t, T.StructType):
        return ("s", t.uid, t.tag, tuple(f.name for f in t.fields))
    return ("o", getattr(t, "kind", str(t)))


def _describe(t):
    """(class, type, rows, columns, elements) of a D3DXSHADER_TYPEINFO."""
    elements = 1
    while isinstance(t, T.ArrayType):
        elements *= t.length
        t = t.element
    if isinstance(t, T.StructType):
        n = sum(T.components(f.type) or 0 for f in t.fields)
        return _CLASS_STRUCT, 0, 1, n, elements
    if isinstance(t, T.ObjectType):         # a typed texture (Texture2D) holds float4s
        cols = 4 if t.kind in ("texture1d", "texture2d", "texture3d", "texturecube") else 1
        return _CLASS_OBJECT, _TYPES.get(t.kind, 10), 1, cols, elements
    base = _TYPES[t.base]
    if t.kind == "scalar":
        return _CLASS_SCALAR, base, 1, 1, elements
    if t.kind == "vector":
        return _CLASS_VECTOR, base, 1, t.cols, elements
    cls = _CLASS_ROWS if t.majority == "row_major" else _CLASS_COLUMNS
    return cls, base, t.rows, t.cols, elements


def build_ctab(entries: list, target: str, flags: int) -> bytes:
    """The CTAB comment's payload (with the FourCC), padded to whole DWORDs."""
    entries = sorted(entries, key=lambda e: e.name)
    header = 28
    infos = 20 * len(entries)
    w = _Writer(header + infos)
    records = []
    for e in entries:
        name = w.string(e.name)
        ti = w.type(e.type)
        default = 0
        if e.default is not None:
            w.align()
            default = w.offset
            w.data += e.default
        records.append((name, REGSET[e.regset], e.index, e.count, ti, default))
    target_at = w.string(target)
    creator_at = w.string(CREATOR)
    out = bytearray(struct.pack("<7I", header, creator_at, _version(target), len(entries),
                                header, flags | 0x100, target_at))
    for name, regset, index, count, ti, default in records:
        out += struct.pack("<IHHHHII", name, regset, index, count, 0, ti, default)
    out += w.data
    while len(out) % 4:
        out += b"\xab"
    return b"CTAB" + bytes(out)


def _version(target: str) -> int:
    kind, major, minor = target.split("_")
    token = 0xFFFE0000 if kind == "vs" else 0xFFFF0000
    return token | int(major) << 8 | (1 if minor in ("a", "b", "x", "sw") else int(minor))
