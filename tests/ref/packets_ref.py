"""Build DrawPackets and surfaces directly, without the runtime, for REF's tests.

`packet(...)` takes vertex bytes (or a numpy structured array) plus the declaration, and a
render-state override dict on top of `default_render_states(64.0, True)` with D3DRS_LIGHTING
FALSE (the state every unlit test means; lit tests pass `{D3DRS_LIGHTING: 1}`).
"""

from __future__ import annotations

import struct

import numpy as np

from pyd3d9.backend import DrawPacket, StreamBinding, VertexElement
from pyd3d9.formats import pitch_for, surface_rows
from pyd3d9.memory import SurfaceMemory
from pyd3d9.state import (MAX_CLIP_PLANES, StateSnapshot, default_render_states,
                          default_sampler_states, default_stage_states)
from pyd3d9.varyings import ffp_layout

A8R8G8B8, X8R8G8B8, D24S8, D16 = 21, 22, 75, 80
FLOAT1, FLOAT2, FLOAT3, FLOAT4, D3DCOLOR = 0, 1, 2, 3, 4
POSITION, PSIZE, TEXCOORD, POSITIONT, COLOR = 0, 4, 5, 9, 10
POINTLIST, LINELIST, LINESTRIP, TRIANGLELIST, TRIANGLESTRIP, TRIANGLEFAN = 1, 2, 3, 4, 5, 6

# XYZRHW + DIFFUSE: the classic pretransformed vertex.
TL_DECL = (VertexElement(0, 0, FLOAT4, 0, POSITIONT, 0), VertexElement(0, 16, D3DCOLOR, 0, COLOR, 0))
TL_STRIDE = 20
# XYZ + DIFFUSE.
XYZ_DECL = (VertexElement(0, 0, FLOAT3, 0, POSITION, 0), VertexElement(0, 12, D3DCOLOR, 0, COLOR, 0))
XYZ_STRIDE = 16


def f2dw(x: float) -> int:
    return struct.unpack("<I", struct.pack("<f", x))[0]


def surface(fmt: int, width: int, height: int) -> SurfaceMemory:
    return SurfaceMemory.allocate(fmt, width, height, pitch_for(fmt, width), surface_rows(fmt, height))


def tl_vertices(verts) -> bytes:
    """(x, y, z, rhw, D3DCOLOR) tuples → XYZRHW|DIFFUSE bytes."""
    return b"".join(struct.pack("<4fI", x, y, z, rhw, c & 0xFFFFFFFF) for x, y, z, rhw, c in verts)


def xyz_vertices(verts) -> bytes:
    """(x, y, z, D3DCOLOR) tuples → XYZ|DIFFUSE bytes."""
    return b"".join(struct.pack("<3fI", x, y, z, c & 0xFFFFFFFF) for x, y, z, c in verts)


def snapshot(width: int, height: int, rs: dict | None = None, *, world=None, view=None,
             projection=None, viewport=None, scissor=(0, 0, 0, 0), clip_planes=None,
             lights=(), material=None) -> StateSnapshot:
    """`world` is WORLDMATRIX(0) or a dict index -> matrix; `lights` the enabled
    LightSnapshots in index order; `material` ((D, A, S, E), Power) as D3DMATERIAL9."""
    table = default_render_states(64.0, True)
    table[137] = 0                                   # D3DRS_LIGHTING FALSE unless rs says
    for k, v in (rs or {}).items():
        table[k] = f2dw(v) if isinstance(v, float) else int(v) & 0xFFFFFFFF
    eye = np.eye(4, dtype=np.float32)
    worlds = np.tile(eye, (256, 1, 1))
    if isinstance(world, dict):
        for i, m in world.items():
            worlds[i] = m
    elif world is not None:
        worlds[0] = world
    planes = np.zeros((MAX_CLIP_PLANES, 4), np.float32)
    if clip_planes is not None:
        for i, p in clip_planes.items():
            planes[i] = p
    return StateSnapshot(
        rs=table, tss=default_stage_states(), ss=default_sampler_states(), world=worlds,
        view=eye if view is None else np.asarray(view, np.float32),
        projection=eye if projection is None else np.asarray(projection, np.float32),
        texture_transforms=np.tile(eye, (8, 1, 1)),
        viewport=viewport or (0, 0, width, height, 0.0, 1.0), scissor=scissor,
        clip_planes=planes, lights=tuple(lights),
        material=material if material is not None else ((0,) * 4, (0,) * 4, (0,) * 4, (0,) * 4, 0.0),
        textures={})


def packet(data, elements, stride: int, primitive_type: int, primitive_count: int, rt,
           state: StateSnapshot, *, ds=None, pretransformed=None, indices=None, start_vertex=0,
           base_vertex_index=0, instance_count=1, extra_streams=None, stream0_freq=1,
           stream0_offset=0) -> DrawPacket:
    """A DrawPacket drawing `data` (bytes) as stream 0 into `rt` (and `ds`)."""
    buf = np.frombuffer(bytes(data), dtype=np.uint8)
    streams = [None] * 16
    streams[0] = StreamBinding(buf, stream0_offset, stride, stream0_freq)
    for n, binding in (extra_streams or {}).items():
        streams[n] = binding
    if pretransformed is None:
        pretransformed = any(e.Usage == POSITIONT for e in elements)
    idx = None if indices is None else np.asarray(indices, dtype=np.int64)
    return DrawPacket(
        primitive_type=primitive_type, primitive_count=primitive_count, elements=tuple(elements),
        streams=tuple(streams), start_vertex=start_vertex, indices=idx,
        base_vertex_index=base_vertex_index, instance_count=instance_count,
        pretransformed=pretransformed, fvf=0, state=state,
        render_targets=(rt, None, None, None), depth_stencil=ds,
        varyings=ffp_layout(elements, primitive_type, state.rs, state.tss, pretransformed))


def pixels32(rt: SurfaceMemory) -> np.ndarray:
    """A8R8G8B8 / X8R8G8B8 memory as (h, w) uint32 D3DCOLOR values."""
    return rt.bits[:rt.height, :rt.width * 4].copy().view("<u4").reshape(rt.height, rt.width)


def covered(rt: SurfaceMemory) -> set:
    """The (x, y) of pixels whose 32-bit value is not 0."""
    ys, xs = np.nonzero(pixels32(rt))
    return {(int(x), int(y)) for x, y in zip(xs, ys)}
