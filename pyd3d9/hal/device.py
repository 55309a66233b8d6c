"""`D3DDEVTYPE_HAL`: the vectorized numpy device (issue 4).

`HalDevice.draw` looks up the specialised pipeline of the packet's state key (see
`keys.py`, `cache.py`) and runs it; `clear` fills rects of the targets with whole-array
writes.  Both follow docs/pipeline-contract.md bit for bit, so REF and HAL draw the same
images; this device only gets there by batching: no Python loop per pixel, and none per
primitive on the hot path (only primitives that cross a clip plane are clipped one by one).
"""

from __future__ import annotations

import numpy as np

from ..backend import DrawPacket
from ..formats import depth_to_uint, format_info, pack_d3dcolor_fill, write_depth_stencil
from ..memory import SurfaceMemory
from .cache import PipelineCache
from .keys import make_key
from .target import merge_field, pixel_words

D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCLEAR_STENCIL = 1, 2, 4

#: The HAL caps' MaxPointSize (spec §2, HAL column).
HAL_MAX_POINT_SIZE = 256.0


class HalDevice:
    """The fast backend; one instance per device, holding its pipeline cache."""

    def __init__(self, max_point_size: float = HAL_MAX_POINT_SIZE):
        self.cache = PipelineCache(max_point_size)

    def draw(self, packet: DrawPacket) -> int:
        """Draw the packet into its targets; return the occlusion count."""
        return self.cache.get(make_key(packet)).draw(packet)

    def clear(self, rects: list, flags: int, color: int, z: float, stencil: int,
              render_targets: tuple, depth_stencil: SurfaceMemory | None) -> None:
        """Fill `rects` (half-open, already clipped) of the targets `flags` names."""
        for x1, y1, x2, y2 in rects:
            if flags & D3DCLEAR_TARGET:
                for mem in render_targets:
                    if mem is not None:
                        _fill_colour(mem, (x1, y1, x2, y2), color)
            if depth_stencil is not None and flags & (D3DCLEAR_ZBUFFER | D3DCLEAR_STENCIL):
                _fill_depth_stencil(depth_stencil, (x1, y1, x2, y2), flags, z, stencil)


def _clipped(mem: SurfaceMemory, rect: tuple):
    x1, y1, x2, y2 = max(rect[0], 0), max(rect[1], 0), min(rect[2], mem.width), min(rect[3], mem.height)
    return (x1, y1, x2, y2) if x1 < x2 and y1 < y2 else None


def _fill_colour(mem: SurfaceMemory, rect: tuple, color: int) -> None:
    r = _clipped(mem, rect)
    if r is None:
        return
    x1, y1, x2, y2 = r
    pixel = np.frombuffer(pack_d3dcolor_fill(mem.format, int(color) & 0xFFFFFFFF), dtype=np.uint8)
    bpp = pixel.shape[0]
    mem.bits[y1:y2, x1 * bpp:x2 * bpp] = np.tile(pixel, x2 - x1)[None, :]


def _fill_depth_stencil(mem: SurfaceMemory, rect: tuple, flags: int, z: float, stencil: int) -> None:
    r = _clipped(mem, rect)
    if r is None:
        return
    x1, y1, x2, y2 = r
    info = format_info(mem.format)
    region = mem.bits[y1:y2, x1 * info.bytes_per_pixel:x2 * info.bytes_per_pixel]
    depth = None
    if flags & D3DCLEAR_ZBUFFER and info.depth_bits:
        depth = int(depth_to_uint(mem.format, np.float32(z)))
    sten = None
    if flags & D3DCLEAR_STENCIL and info.stencil_bits:
        sten = int(stencil) & ((1 << info.stencil_bits) - 1)
    if depth is None and sten is None:
        return
    words = pixel_words(region, info.bytes_per_pixel)
    if words is None:
        write_depth_stencil(mem.format, region, x2 - x1, y2 - y1, depth_stored=depth,
                            stencil=sten, stencil_write_mask=0xFF)
        return
    new = words.astype(np.uint32)
    for ch, value in ((info.channel("d"), depth), (info.channel("s"), sten)):
        if value is not None:
            new = merge_field(new, ch.shift, ch.bits, value)
    words[...] = new
