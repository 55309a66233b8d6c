"""A small builder of `DrawPacket`s for the HAL tests: vertices in, packet out.

Tests describe vertices as tuples; the builder writes them into real vertex-buffer bytes
with a real declaration, so input assembly is exercised exactly as the runtime would feed it.
"""

from __future__ import annotations

import struct

import numpy as np

from pyd3d9 import state as st
from pyd3d9.backend import DrawPacket, StreamBinding, VertexElement
from pyd3d9.formats import format_info, pitch_for
from pyd3d9.hal.device import HalDevice
from pyd3d9.memory import SurfaceMemory
from pyd3d9.varyings import ffp_layout

D3DFMT_A8R8G8B8, D3DFMT_X8R8G8B8, D3DFMT_D24S8, D3DFMT_D16 = 21, 22, 75, 80

# Declarations: pretransformed (POSITIONT float4 + D3DCOLOR), transformed (POSITION float3 +
# D3DCOLOR), with specular (+ COLOR1) and with point size (+ PSIZE).
TL = (VertexElement(0, 0, 3, 0, 9, 0), VertexElement(0, 16, 4, 0, 10, 0))
XYZ = (VertexElement(0, 0, 2, 0, 0, 0), VertexElement(0, 12, 4, 0, 10, 0))
TL_SPEC = TL + (VertexElement(0, 20, 4, 0, 10, 1),)
TL_PSIZE = TL + (VertexElement(0, 20, 0, 0, 4, 0),)


def argb(a, r, g, b) -> int:
    return (a & 255) << 24 | (r & 255) << 16 | (g & 255) << 8 | (b & 255)


def surface(fmt: int, w: int, h: int) -> SurfaceMemory:
    return SurfaceMemory.allocate(fmt, w, h, pitch_for(fmt, w), h)


def state(w: int, h: int, rs: dict | None = None, *, world=None, view=None, proj=None,
          viewport=None, scissor=None, clip_planes=None, lights=(), material=None) -> st.StateSnapshot:
    """A snapshot with D3D9's defaults (auto depth on), CULLMODE NONE and LIGHTING FALSE
    unless `rs` says (lit tests pass ``{D3DRS_LIGHTING: 1}``). `world` is WORLDMATRIX(0) or
    a dict index -> matrix; `lights` the enabled LightSnapshots in index order; `material`
    ((D, A, S, E), Power) as D3DMATERIAL9."""
    r = st.default_render_states(256.0, True)
    r[22] = 1
    r[137] = 0                                       # D3DRS_LIGHTING
    for k, v in (rs or {}).items():
        r[k] = struct.unpack("<I", struct.pack("<f", v))[0] if isinstance(v, float) else int(v) & 0xFFFFFFFF
    eye = np.eye(4, dtype=np.float32)
    worlds = np.tile(eye, (st.WORLD_MATRIX_COUNT, 1, 1))
    if isinstance(world, dict):
        for i, m in world.items():
            worlds[i] = m
    elif world is not None:
        worlds[0] = world
    planes = np.zeros((st.MAX_CLIP_PLANES, 4), np.float32)
    if clip_planes is not None:
        planes[:len(clip_planes)] = clip_planes
    return st.StateSnapshot(
        rs=r, tss=st.default_stage_states(), ss=st.default_sampler_states(), world=worlds,
        view=eye if view is None else np.asarray(view, np.float32),
        projection=eye if proj is None else np.asarray(proj, np.float32),
        texture_transforms=np.tile(eye, (st.STAGE_COUNT, 1, 1)),
        viewport=viewport or (0, 0, w, h, 0.0, 1.0), scissor=scissor or (0, 0, w, h),
        clip_planes=planes, lights=tuple(lights),
        material=material if material is not None else ((0,) * 4, (0,) * 4, (0,) * 4, (0,) * 4, 0.0),
        textures={})


def vertex_bytes(rows, layout: str) -> tuple[np.ndarray, int]:
    """Pack vertex tuples; layout letters: f = float32, c = D3DCOLOR (uint32)."""
    fmt = "<" + "".join("f" if ch == "f" else "I" for ch in layout)
    data = b"".join(struct.pack(fmt, *row) for row in rows)
    return np.frombuffer(data, dtype=np.uint8).copy(), struct.calcsize(fmt)


def packet(prim: int, count: int, snapshot, rt, ds=None, *, verts=None, layout="ffffc",
           elements=TL, data=None, stride=None, indices=None, base_vertex=0, start_vertex=0,
           instance_count=1, streams=None, pretransformed=None, render_targets=None) -> DrawPacket:
    if streams is None:
        if data is None:
            data, stride = vertex_bytes(verts, layout)
        streams = (StreamBinding(data, 0, stride),) + (None,) * 15
    if pretransformed is None:
        pretransformed = any(e.Usage == 9 for e in elements)
    return DrawPacket(prim, count, tuple(elements), tuple(streams), start_vertex,
                      None if indices is None else np.asarray(indices, np.int64), base_vertex,
                      instance_count, pretransformed, 0, snapshot,
                      render_targets or (rt, None, None, None), ds,
                      ffp_layout(elements, prim, snapshot.rs, snapshot.tss, pretransformed))


def pixels32(mem: SurfaceMemory) -> np.ndarray:
    """A 32-bit target as uint32 (h, w) values (0xAARRGGBB for A8R8G8B8)."""
    bpp = format_info(mem.format).bytes_per_pixel
    return mem.bits[:, :mem.width * bpp].copy().view("<u4").reshape(mem.height, mem.width)


def draw(pkt: DrawPacket, device: HalDevice | None = None) -> int:
    return (device or HalDevice()).draw(pkt)
