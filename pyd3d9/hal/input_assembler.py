"""Input assembly, vectorized: vertex streams → float32 attribute arrays, and primitives.

Every declared element is decoded for *all* vertices of the draw in one numpy pass: the
byte address of each vertex's element is computed as an array, the bytes are gathered into
an ``(n, size)`` uint8 block and reinterpreted by spec §4's table (contract §1).

Contract §1 and §9: an element whose bytes ``[addr, addr + size)`` are not all inside its
stream's buffer reads as zero bytes (decided per element, not per whole stride).
Instancing is active only for indexed draws whose stream 0 has INDEXEDDATA (spec §4); then
an INSTANCEDATA stream with divisor d reads element ``instance // d``.  Otherwise every
stream is indexed by the vertex number.

An indexed draw (without instancing) decodes each *referenced* vertex once, not once per
index: a closed mesh names every vertex about six times, and the vertex stage is a pure
function of the vertex, so its table rows are shared through the primitives' row numbers
(`HalOptions.deduplicate_indexed`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..backend import DECLTYPE_SIZE, DrawPacket, vertex_count
from ..constants import (D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_DEC3N, D3DDECLTYPE_FLOAT4,
                         D3DDECLTYPE_FLOAT16_2, D3DDECLTYPE_FLOAT16_4, D3DDECLTYPE_SHORT2,
                         D3DDECLTYPE_SHORT2N, D3DDECLTYPE_SHORT4, D3DDECLTYPE_SHORT4N,
                         D3DDECLTYPE_UBYTE4, D3DDECLTYPE_UBYTE4N, D3DDECLTYPE_UDEC3,
                         D3DDECLTYPE_USHORT2N, D3DDECLTYPE_USHORT4N, D3DPT_LINELIST,
                         D3DPT_LINESTRIP, D3DPT_POINTLIST, D3DPT_TRIANGLEFAN, D3DPT_TRIANGLELIST,
                         D3DPT_TRIANGLESTRIP, D3DSTREAMSOURCE_INDEXEDDATA,
                         D3DSTREAMSOURCE_INSTANCEDATA)
from ..formats.half import half_bits_to_float

INDEXEDDATA = int(D3DSTREAMSOURCE_INDEXEDDATA)
INSTANCEDATA = int(D3DSTREAMSOURCE_INSTANCEDATA)

_F32 = np.float32
#: Declaration types whose decoded components always lie in [0, 1] (no NaN): D3DCOLOR,
#: UBYTE4N, USHORT2N, USHORT4N; colours read from them need no saturation.
UNIT_RANGE_TYPES = frozenset((D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_UBYTE4N, D3DDECLTYPE_USHORT2N,
                              D3DDECLTYPE_USHORT4N))
_DEFAULT = np.array([0.0, 0.0, 0.0, 1.0], dtype=np.float32)


def referenced_vertices(local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(the distinct vertex numbers of `local`, ascending; each entry's position in them).

    Index ranges are small (16- or 32-bit indices into one buffer), so a mark table over
    ``[min, max]`` does it in linear time; a sparse range falls back to sorting.
    """
    lo, hi = int(local.min()), int(local.max())
    if hi - lo + 1 > 4 * local.shape[0] + 1024:
        return np.unique(local, return_inverse=True)
    offset = local - lo
    mark = np.zeros(hi - lo + 1, dtype=bool)
    mark[offset] = True
    row = np.cumsum(mark, dtype=np.int64) - 1
    return np.flatnonzero(mark) + lo, row[offset]


def _gather_bytes(data: np.ndarray, base: int, index: np.ndarray, stride: int, size: int) -> np.ndarray:
    """``(n, size)`` bytes at ``base + index·stride``; elements that would leave the buffer
    read zero.  The buffer is viewed as strided rows so the gather copies whole rows."""
    n = index.shape[0]
    out = np.zeros((n, size), dtype=np.uint8)
    room = data.shape[0] - base - size
    if base < 0 or room < 0:
        return out
    rows = 1 if stride == 0 else room // stride + 1
    # the strided rows over the buffer's own memory (the ndarray constructor is much
    # cheaper per call than as_strided, which matters for small draws)
    view = np.ndarray((rows, size), dtype=np.uint8, buffer=data, offset=base,
                      strides=(stride, 1))
    row = np.zeros_like(index) if stride == 0 else index
    if n and stride and int(row[0]) >= 0 and int(row[0]) + n <= rows \
            and not (row[1:] - row[:-1] != 1).any():
        return view[int(row[0]):int(row[0]) + n].copy()    # consecutive vertices: one slice
    ok = (row >= 0) & (row < rows)
    if ok.all():
        return view[row]
    out[ok] = view[row[ok]]
    return out


def _normalized(values: np.ndarray, scale: float) -> np.ndarray:
    """float32 division by `scale` (contract §1: `s / 32767`, `u / 65535`, `b / 255`)."""
    return values.astype(np.float32) / np.float32(scale)


def decode_element(raw: np.ndarray, decltype: int) -> np.ndarray:
    """Decode ``(n, size)`` bytes of one D3DDECLTYPE to float32 ``(n, 4)`` (spec §4)."""
    n = raw.shape[0]
    out = np.empty((n, 4), dtype=np.float32)     # filled with the (0, 0, 0, 1) default:
    out[:] = _DEFAULT                            # one broadcast, cheaper than np.tile
    raw = np.ascontiguousarray(raw)
    if decltype <= D3DDECLTYPE_FLOAT4:                 # FLOAT1-4
        k = decltype + 1
        out[:, :k] = raw.view("<f4").reshape(n, k)
    elif decltype == D3DDECLTYPE_D3DCOLOR:             # bytes B, G, R, A
        out[:] = _normalized(raw[:, [2, 1, 0, 3]], 255.0)
    elif decltype == D3DDECLTYPE_UBYTE4:
        out[:] = raw.astype(np.float32)
    elif decltype == D3DDECLTYPE_UBYTE4N:
        out[:] = _normalized(raw, 255.0)
    elif decltype in (D3DDECLTYPE_SHORT2, D3DDECLTYPE_SHORT4, D3DDECLTYPE_SHORT2N, D3DDECLTYPE_SHORT4N):
        k = 2 if decltype in (D3DDECLTYPE_SHORT2, D3DDECLTYPE_SHORT2N) else 4
        s = raw.view("<i2").reshape(n, k)
        out[:, :k] = _normalized(s, 32767.0) if decltype in (D3DDECLTYPE_SHORT2N, D3DDECLTYPE_SHORT4N) else s.astype(np.float32)
    elif decltype in (D3DDECLTYPE_USHORT2N, D3DDECLTYPE_USHORT4N):
        k = 2 if decltype == D3DDECLTYPE_USHORT2N else 4
        out[:, :k] = _normalized(raw.view("<u2").reshape(n, k), 65535.0)
    elif decltype in (D3DDECLTYPE_UDEC3, D3DDECLTYPE_DEC3N):
        word = raw.view("<u4").reshape(n).astype(np.int64)
        fields = np.stack([(word >> s) & 0x3FF for s in (0, 10, 20)], axis=1)
        if decltype == D3DDECLTYPE_UDEC3:
            out[:, :3] = fields.astype(np.float32)
        else:
            signed = np.where(fields >= 512, fields - 1024, fields)
            out[:, :3] = _normalized(signed, 511.0)
    elif decltype in (D3DDECLTYPE_FLOAT16_2, D3DDECLTYPE_FLOAT16_4):
        k = 2 if decltype == D3DDECLTYPE_FLOAT16_2 else 4
        out[:, :k] = half_bits_to_float(raw.view("<u2").reshape(n, k))
    return out


@dataclass
class Assembled:
    """The draw's vertices and primitives.

    `attrs` maps (usage, usage_index) → float32 ``(N, 4)`` for the N processed vertices
    (``instance_count × vertex_count``, instance-major); `prims` is int64 ``(P, k)`` of
    vertex rows (k = 1, 2 or 3), in drawing order; `provoking` the row of the vertex whose
    colours FLAT shading uses; `prim_id` the primitive's number across instances;
    `unit_range` the attrs keys whose values are known to lie in [0, 1] (decoded from
    `UNIT_RANGE_TYPES`, or zeros from an unbound stream).
    """

    attrs: dict
    prims: np.ndarray
    provoking: np.ndarray
    prim_id: np.ndarray
    n_vertices: int
    unit_range: frozenset = frozenset()


def primitive_vertices(primitive_type: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """(local vertex numbers ``(count, k)``, column of the provoking vertex) for one instance.

    Strips: odd triangle k is (k+1, k, k+2); fans: (0, k+1, k+2); the provoking vertex is
    3k / k / k+1 (spec §11.6), i.e. the first vertex of a strip triangle in stream order.
    """
    if primitive_type == D3DPT_TRIANGLELIST:       # the common list: a reshaped range
        return np.arange(3 * count, dtype=np.int64).reshape(count, 3), np.zeros(count, np.int64)
    k = np.arange(count, dtype=np.int64)
    if primitive_type == D3DPT_POINTLIST:
        return k[:, None], np.zeros(count, np.int64)
    if primitive_type == D3DPT_LINELIST:
        return np.stack([2 * k, 2 * k + 1], 1), np.zeros(count, np.int64)
    if primitive_type == D3DPT_LINESTRIP:
        return np.stack([k, k + 1], 1), np.zeros(count, np.int64)
    if primitive_type == D3DPT_TRIANGLESTRIP:
        odd = (k & 1) == 1
        tri = np.stack([np.where(odd, k + 1, k), np.where(odd, k, k + 1), k + 2], 1)
        return tri, np.where(odd, 1, 0).astype(np.int64)
    if primitive_type == D3DPT_TRIANGLEFAN:
        tri = np.stack([np.zeros_like(k), k + 1, k + 2], 1)
        return tri, np.ones(count, np.int64)
    raise ValueError(f"primitive type {primitive_type}")


def assemble(packet: DrawPacket, deduplicate: bool = True) -> Assembled:
    """Decode every element of every vertex of the packet and list its primitives; an
    indexed draw decodes each referenced vertex once when `deduplicate`."""
    nv = vertex_count(packet.primitive_type, packet.primitive_count)
    if packet.indices is not None:
        local = packet.base_vertex_index + np.asarray(packet.indices, dtype=np.int64)[:nv]
    else:
        local = packet.start_vertex + np.arange(nv, dtype=np.int64)
    s0 = packet.streams[0]
    instancing = (packet.indices is not None and s0 is not None
                  and (s0.frequency & INDEXEDDATA) != 0)
    n_inst = max(1, int(packet.instance_count)) if instancing else 1
    row_of = None                          # row of the table of each local vertex, if shared
    if packet.indices is not None and not instancing and deduplicate and local.shape[0]:
        local, row_of = referenced_vertices(local)
    if n_inst == 1:                        # no instancing: the table is the vertices, once
        vert, instance = local, np.zeros_like(local) if instancing else None
    else:
        vert = np.tile(local, n_inst)
        instance = np.repeat(np.arange(n_inst, dtype=np.int64), local.shape[0])
    attrs: dict = {}
    unit_range = set()
    for el in packet.elements:
        size = DECLTYPE_SIZE.get(el.Type, 0)
        if size == 0:
            continue
        stream = packet.streams[el.Stream] if el.Stream < len(packet.streams) else None
        if stream is None:                     # declared on an unbound stream: reads 0 (§12.5)
            attrs[(el.Usage, el.UsageIndex)] = np.zeros((vert.shape[0], 4), np.float32)
            unit_range.add((el.Usage, el.UsageIndex))
            continue
        if instancing and (stream.frequency & INSTANCEDATA):
            divisor = max(1, stream.frequency & 0x3FFFFFFF)
            index = instance // divisor
        else:
            index = vert
        data = np.asarray(stream.data).reshape(-1)
        raw = _gather_bytes(data, stream.offset + el.Offset, index, stream.stride, size)
        attrs[(el.Usage, el.UsageIndex)] = decode_element(raw, el.Type)
        if el.Type in UNIT_RANGE_TYPES:
            unit_range.add((el.Usage, el.UsageIndex))
        else:
            unit_range.discard((el.Usage, el.UsageIndex))
    local_prims, prov_col = primitive_vertices(packet.primitive_type, packet.primitive_count)
    if row_of is not None:
        local_prims = row_of[local_prims]
    if n_inst == 1:                        # one instance: rows as listed, no offsets
        provoking = local_prims[np.arange(local_prims.shape[0]), prov_col] \
            if prov_col.any() else local_prims[:, 0]
        prim_id = np.arange(local_prims.shape[0], dtype=np.int64)
        return Assembled(attrs, local_prims, provoking, prim_id, vert.shape[0],
                         frozenset(unit_range))
    offsets = (np.arange(n_inst, dtype=np.int64) * local.shape[0])[:, None, None]
    prims = (local_prims[None] + offsets).reshape(-1, local_prims.shape[1])
    prov_col = np.tile(prov_col, n_inst)
    provoking = prims[np.arange(prims.shape[0]), prov_col]
    prim_id = np.arange(prims.shape[0], dtype=np.int64)
    return Assembled(attrs, prims, provoking, prim_id, vert.shape[0], frozenset(unit_range))
