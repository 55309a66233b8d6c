"""Input assembly, one vertex at a time: fetch and decode every declared element (spec §4,
pipeline contract §1), and walk the primitive list / strip / fan (spec §4 "Primitive types").

A vertex is decoded into a dict ``{(Usage, UsageIndex): (x, y, z, w)}`` of four
``np.float32`` values; components a type does not carry come from (0, 0, 0, 1).
"""

from __future__ import annotations

import struct
from typing import Iterator

import numpy as np

from ..backend import DECLTYPE_SIZE, DrawPacket
from ..constants import (D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_DEC3N, D3DDECLTYPE_FLOAT1,
                         D3DDECLTYPE_FLOAT4, D3DDECLTYPE_FLOAT16_2, D3DDECLTYPE_FLOAT16_4,
                         D3DDECLTYPE_SHORT2, D3DDECLTYPE_SHORT2N, D3DDECLTYPE_SHORT4,
                         D3DDECLTYPE_SHORT4N, D3DDECLTYPE_UBYTE4, D3DDECLTYPE_UBYTE4N,
                         D3DDECLTYPE_UDEC3, D3DDECLTYPE_UNUSED, D3DDECLTYPE_USHORT2N,
                         D3DDECLTYPE_USHORT4N, D3DPT_LINELIST, D3DPT_LINESTRIP, D3DPT_POINTLIST,
                         D3DPT_TRIANGLEFAN, D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                         D3DSTREAMSOURCE_INDEXEDDATA, D3DSTREAMSOURCE_INSTANCEDATA)

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
_255 = F32(255.0)
_511 = F32(511.0)
_32767 = F32(32767.0)
_65535 = F32(65535.0)
_UNBOUND = (_ZERO, _ZERO, _ZERO, _ZERO)


def _fill(values) -> tuple:
    """Pad decoded components with (0, 0, 0, 1) (spec §4 table, FLOAT1-3)."""
    default = (_ZERO, _ZERO, _ZERO, _ONE)
    vals = tuple(F32(v) for v in values)
    return vals + default[len(vals):]


def decode_element(decl_type: int, raw) -> tuple:
    """Decode one element's bytes (`raw`, exactly DECLTYPE_SIZE bytes) into 4 float32.

    Spec §4 table, contract §1: D3DCOLOR bytes [B, G, R, A] become (R, G, B, A)/255;
    normalised types divide in float32 and SHORTnN / DEC3N do not clamp the most negative
    code (it reads slightly below -1). UDEC3 / DEC3N take 10-bit fields at bits 0, 10, 20
    and w = 1 (the top two bits are ignored).
    """
    t = decl_type
    if D3DDECLTYPE_FLOAT1 <= t <= D3DDECLTYPE_FLOAT4:
        return _fill(struct.unpack_from("<%df" % (t - D3DDECLTYPE_FLOAT1 + 1), raw))
    if t == D3DDECLTYPE_D3DCOLOR:
        b, g, r, a = raw[0], raw[1], raw[2], raw[3]
        return (F32(r) / _255, F32(g) / _255, F32(b) / _255, F32(a) / _255)
    if t == D3DDECLTYPE_UBYTE4:
        return tuple(F32(raw[i]) for i in range(4))
    if t == D3DDECLTYPE_SHORT2:
        return _fill(struct.unpack_from("<2h", raw))
    if t == D3DDECLTYPE_SHORT4:
        return _fill(struct.unpack_from("<4h", raw))
    if t == D3DDECLTYPE_UBYTE4N:
        return tuple(F32(raw[i]) / _255 for i in range(4))
    if t == D3DDECLTYPE_SHORT2N:
        return _fill([F32(s) / _32767 for s in struct.unpack_from("<2h", raw)])
    if t == D3DDECLTYPE_SHORT4N:
        return tuple(F32(s) / _32767 for s in struct.unpack_from("<4h", raw))
    if t == D3DDECLTYPE_USHORT2N:
        return _fill([F32(u) / _65535 for u in struct.unpack_from("<2H", raw)])
    if t == D3DDECLTYPE_USHORT4N:
        return tuple(F32(u) / _65535 for u in struct.unpack_from("<4H", raw))
    if t in (D3DDECLTYPE_UDEC3, D3DDECLTYPE_DEC3N):
        (word,) = struct.unpack_from("<I", raw)
        fields = [(word >> shift) & 0x3FF for shift in (0, 10, 20)]
        if t == D3DDECLTYPE_UDEC3:
            return (F32(fields[0]), F32(fields[1]), F32(fields[2]), _ONE)
        signed = [f - 1024 if f & 0x200 else f for f in fields]
        return (F32(signed[0]) / _511, F32(signed[1]) / _511, F32(signed[2]) / _511, _ONE)
    if t == D3DDECLTYPE_FLOAT16_2:
        return _fill(struct.unpack_from("<2e", raw))
    if t == D3DDECLTYPE_FLOAT16_4:
        return _fill(struct.unpack_from("<4e", raw))
    raise ValueError(f"D3DDECLTYPE {t} has no decoding")


class VertexFetcher:
    """Reads vertex `index` (of instance `instance`) from the packet's streams.

    Per spec §4 "Streams": element bytes are at ``offset + i·stride + element.Offset``,
    where i is the vertex index, or for an INSTANCEDATA stream of an instanced draw
    ``instance // divisor``. Stride 0 repeats vertex 0's bytes. An element whose bytes fall
    outside its buffer reads zero bytes (contract §1; decided per element, not per vertex);
    an element on an unbound stream reads (0, 0, 0, 0) (spec §12.5).
    """

    def __init__(self, packet: DrawPacket):
        self.elements = [e for e in packet.elements if e.Type != D3DDECLTYPE_UNUSED]
        self.streams = packet.streams
        self._views = {}
        for e in self.elements:
            binding = packet.streams[e.Stream] if e.Stream < len(packet.streams) else None
            if binding is not None and e.Stream not in self._views:
                self._views[e.Stream] = memoryview(np.ascontiguousarray(binding.data, dtype=np.uint8)).cast("B")
        s0 = packet.streams[0] if packet.streams else None
        # Instancing is on only for indexed draws with stream 0 marked INDEXEDDATA (spec §4).
        self.instanced = (packet.indices is not None and s0 is not None
                          and bool(s0.frequency & D3DSTREAMSOURCE_INDEXEDDATA))

    def fetch(self, index: int, instance: int) -> dict:
        """The decoded elements of one vertex: {(Usage, UsageIndex): 4 float32}."""
        out = {}
        for e in self.elements:
            key = (e.Usage, e.UsageIndex)
            binding = self.streams[e.Stream] if e.Stream < len(self.streams) else None
            if binding is None:
                out[key] = _UNBOUND
                continue
            element_index = index
            if self.instanced and binding.frequency & D3DSTREAMSOURCE_INSTANCEDATA:
                divisor = max(1, binding.frequency & 0x3FFFFFFF)
                element_index = instance // divisor
            size = DECLTYPE_SIZE[e.Type]
            view = self._views[e.Stream]
            start = binding.offset + element_index * binding.stride + e.Offset
            if start < 0 or start + size > len(view):
                raw = bytes(size)
            else:
                raw = view[start:start + size]
            out[key] = decode_element(e.Type, raw)
        return out


def vertex_index(packet: DrawPacket, j: int) -> int:
    """Vertex number of the j-th vertex of the primitive stream (contract §1)."""
    if packet.indices is None:
        return packet.start_vertex + j
    return packet.base_vertex_index + int(packet.indices[j])


def primitives(primitive_type: int, primitive_count: int) -> Iterator[tuple]:
    """Yield ``(k, positions, provoking)`` for each primitive k, in order.

    `positions` are stream positions j (before indexing) of the primitive's vertices, in the
    order the rasterizer uses them (spec §4: strip triangle k is (k, k+1, k+2) for even k and
    (k+1, k, k+2) for odd k; fan triangle k is (0, k+1, k+2)). `provoking` is the position
    whose colours FLAT shading uses (contract §5: 3k for lists, k for strips, k+1 for fans;
    for lines the first vertex of the line, for points the point).
    """
    n = primitive_count
    if primitive_type == D3DPT_POINTLIST:
        for k in range(n):
            yield k, (k,), k
    elif primitive_type == D3DPT_LINELIST:
        for k in range(n):
            yield k, (2 * k, 2 * k + 1), 2 * k
    elif primitive_type == D3DPT_LINESTRIP:
        for k in range(n):
            yield k, (k, k + 1), k
    elif primitive_type == D3DPT_TRIANGLELIST:
        for k in range(n):
            yield k, (3 * k, 3 * k + 1, 3 * k + 2), 3 * k
    elif primitive_type == D3DPT_TRIANGLESTRIP:
        for k in range(n):
            tri = (k, k + 1, k + 2) if k % 2 == 0 else (k + 1, k, k + 2)
            yield k, tri, k
    elif primitive_type == D3DPT_TRIANGLEFAN:
        for k in range(n):
            yield k, (0, k + 1, k + 2), k + 1
    else:
        raise ValueError(f"D3DPRIMITIVETYPE {primitive_type} is not a primitive type")
