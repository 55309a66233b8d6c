"""The one interface between the runtime and the two devices (REF and HAL).

The runtime validates a call, then hands a backend an immutable `DrawPacket`; the backend
draws it into the render-target memory and returns how many samples passed the depth and
stencil tests (what an occlusion query counts). A backend knows nothing of COM objects,
reference counts or locks; the runtime knows nothing of pixels.

The names here are the shared *data* of DESIGN.md §2: decisions both devices must make the
same way (spec §11) and the vertex-element table. The algorithms that use them live twice,
in `pyd3d9/ref/` and `pyd3d9/hal/`, in files named after the pipeline stage.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from .memory import SurfaceMemory
from .state import StateSnapshot
from .varyings import VaryingLayout

# Spec §11.10: vertices are snapped to 16.8 fixed point (8 fractional bits), held in 64-bit
# integers, before culling; edge functions are evaluated in integers.
SUBPIXEL_BITS = 8
SUBPIXEL_SCALE = 1 << SUBPIXEL_BITS
# Spec §11.7: the guard band both devices report and clip x/y against (screen pixels).
GUARD_BAND = 32768.0

# D3DDECLTYPE -> size in bytes (spec §4). UNUSED (17) takes no bytes.
DECLTYPE_SIZE = {
    0: 4, 1: 8, 2: 12, 3: 16,   # FLOAT1-4
    4: 4,                       # D3DCOLOR
    5: 4,                       # UBYTE4
    6: 4, 7: 8,                 # SHORT2, SHORT4
    8: 4,                       # UBYTE4N
    9: 4, 10: 8,                # SHORT2N, SHORT4N
    11: 4, 12: 8,               # USHORT2N, USHORT4N
    13: 4, 14: 4,               # UDEC3, DEC3N
    15: 4, 16: 8,               # FLOAT16_2, FLOAT16_4
    17: 0,                      # UNUSED
}


def vertex_count(primitive_type: int, primitive_count: int) -> int:
    """How many vertices (or indices) `primitive_count` primitives consume (spec §4)."""
    per, extra = _VERTICES_PER_PRIMITIVE[primitive_type]
    return per * primitive_count + extra


#: D3DPRIMITIVETYPE -> (vertices per primitive, extra vertices): POINTLIST n, LINELIST 2n,
#: LINESTRIP n + 1, TRIANGLELIST 3n, TRIANGLESTRIP and TRIANGLEFAN n + 2.
_VERTICES_PER_PRIMITIVE = {1: (1, 0), 2: (2, 0), 3: (1, 1), 4: (3, 0), 5: (1, 2), 6: (1, 2)}


class VertexElement(NamedTuple):
    """One D3DVERTEXELEMENT9 of the active declaration (D3DDECL_END excluded)."""

    Stream: int
    Offset: int
    Type: int
    Method: int
    Usage: int
    UsageIndex: int


@dataclass(frozen=True, eq=False)
class StreamBinding:
    """A bound vertex stream: vertex i of this stream starts at byte `offset + i*stride`.

    `data` is the whole buffer (read-only uint8 view); `frequency` is the raw
    SetStreamSourceFreq value (1, or D3DSTREAMSOURCE_INDEXEDDATA / INSTANCEDATA | n).
    `memory` is the vertex buffer's `BufferMemory` that `data` views (None for the private
    copy of an UP call): a backend that defers the draw watches it (`memory.pending_draws`).
    """

    data: np.ndarray
    offset: int
    stride: int
    frequency: int = 1
    memory: object = None


@dataclass(frozen=True, eq=False)
class DrawPacket:
    """Everything one Draw* call needs, already validated by the runtime.

    Vertex numbering:
      - non-indexed: vertex j of the primitive stream is `start_vertex + j`;
      - indexed: `indices` holds the `vertex_count(...)` index values read from the index
        buffer starting at StartIndex (int64), and vertex j is `base_vertex_index + indices[j]`.
    Instancing (spec §4): `instance_count` > 1 only for indexed draws with stream 0 marked
    INDEXEDDATA; the geometry is drawn once per instance, in instance order, and an
    INSTANCEDATA stream with divisor d supplies element `instance // d`.
    `pretransformed` is True when the declaration has POSITIONT (or the FVF is XYZRHW):
    positions are screen x, y, z and rhw and skip transform, clipping planes and viewport.
    `varyings` is the draw's varying layout (`pyd3d9.varyings`): what the vertex stage
    hands, through clipping and interpolation, to the pixel stage.
    """

    primitive_type: int
    primitive_count: int
    elements: tuple           # tuple[VertexElement, ...]
    streams: tuple            # 16 entries: StreamBinding or None
    start_vertex: int
    indices: np.ndarray | None
    base_vertex_index: int
    instance_count: int
    pretransformed: bool
    fvf: int                  # the FVF code when drawing through SetFVF, else 0
    state: StateSnapshot
    render_targets: tuple     # MAX_RENDER_TARGETS entries: SurfaceMemory or None
    depth_stencil: SurfaceMemory | None
    varyings: VaryingLayout


class QuadRecord(NamedTuple):
    """One 2×2 quad of one primitive, as the rasterizer hands it to the pixel stage
    (pipeline contract §10); what `Backend.quads` reports for inspection and tests.

    `primitive` is the primitive's index in the draw (a clipped triangle's fan pieces share
    it; `piece` numbers them from 0). `qx`, `qy` are the quad's top-left pixel (even). `mask`
    says which of the four pixels, in the order (qx, qy), (qx+1, qy), (qx, qy+1), (qx+1, qy+1),
    are covered; the others are helper pixels. `values` is a float32 array (4, layout.width):
    the varyings at the four pixel centres in the same order, the position columns holding
    (x, y, z, w) = (pixel x, pixel y, interpolated depth before bias and saturation,
    interpolated w).
    """

    primitive: int
    piece: int
    qx: int
    qy: int
    mask: tuple
    values: np.ndarray


class Backend(Protocol):
    """What `D3DDEVTYPE_REF` (pyd3d9.ref.device) and `D3DDEVTYPE_HAL` (pyd3d9.hal.device) implement."""

    def executes_shaders(self, program) -> bool:
        """Whether the device runs the decoded shader `program` (a `pyd3d9.shader.Program`)
        in draws. The runtime asks before it hands over a packet whose snapshot carries the
        program, and refuses the draw with E_NOTIMPL when the answer is False
        (docs/pipeline-contract.md §17)."""

    def draw(self, packet: DrawPacket, defer: bool = False) -> int:
        """Draw the packet; return the number of samples that passed depth/stencil.

        With `defer` the backend may queue the draw instead (and return 0: the runtime asks
        for it only while no occlusion query counts); it must then run the queue before
        anything can observe or change the memory the queued draws use, and at `flush`
        (docs/pipeline-contract.md "Deferred draws (HAL)")."""

    def flush(self) -> None:
        """Run every deferred draw now (the runtime calls it at EndScene, target changes,
        queries, Reset and destruction)."""

    def quads(self, packet: DrawPacket) -> list:
        """The `QuadRecord`s the packet's primitives rasterize to, without drawing anything:
        in primitive order, then fan-piece order, then in rasterizer order (contract §10:
        triangles and points by (qy, qx), lines in pixel order). Inspection only: both
        devices must report the same records for the same packet."""

    def clear(self, rects: list, flags: int, color: int, z: float, stencil: int,
              render_targets: tuple, depth_stencil: SurfaceMemory | None) -> None:
        """Fill `rects` (already clipped to viewport/scissor/target: (x1, y1, x2, y2),
        half-open) of the targets named by `flags` (D3DCLEAR_TARGET 1 | ZBUFFER 2 |
        STENCIL 4): every bound render target gets the D3DCOLOR `color` converted to its
        format, depth gets `z` (already clamped to [0, 1]), stencil the low bits of `stencil`."""
