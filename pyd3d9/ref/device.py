"""`D3DDEVTYPE_REF`: the strict scalar device (DESIGN.md §2; docs/pipeline-contract.md).

A draw walks the primitives in order and each primitive through every stage before the
next one starts: input assembly → vertex stage → clipping → viewport and snapping →
rasterization → pixel stage → output merger, one vertex and one pixel at a time. All float
warnings are silenced for the draw because the contract defines every such result (NaN and
infinite positions drop primitives, NaN colours saturate to 0, …).

Choices made here where the contract is silent (REF/HAL decisions, reported to the lead):
- If any vertex of a clipped polygon fails the viewport transform (non-finite, see
  raster.ViewportTransform), the whole original triangle is dropped, not only the fan
  pieces that use that vertex.
- Each fan piece of a clipped triangle is set up on its own snapped vertices (area, zero-area
  drop, culling, two-sided stencil face): the pieces keep the original vertex order, so they
  have the original winding wherever that is defined.
- With CLIPPING FALSE, transformed positions beyond 2^24 pixels are dropped as
  pretransformed ones are (contract §4: nothing else bounds them).
- The covered-pixel rect includes the depth-stencil surface when depth *or* stencil is
  active (both read that surface).
- The fragments of wireframe and point fill belong to their triangle: they take its FLAT
  colours and its face for two-sided stencil. FLAT lines take the first vertex's colours.
- Line and point depths are `sat`-ed like triangle depths.
- Not in this issue: lighting (LIGHTING is not read: colours are the vertex colours),
  vertex blending, fog, texturing, point sprites, shaders.
"""

from __future__ import annotations

import math

import numpy as np

from ..backend import DrawPacket
from ..errors import NotAvailableError
from ..memory import SurfaceMemory
from ._ids import (D3DDECLUSAGE_TEXCOORD, D3DPT_LINELIST, D3DPT_LINESTRIP, D3DPT_POINTLIST,
                   D3DRS_CLIPPING, D3DRS_CLIPPLANEENABLE, D3DRS_COLORWRITEENABLE,
                   D3DRS_CULLMODE, D3DRS_DEPTHBIAS, D3DRS_FILLMODE, D3DRS_LASTPIXEL,
                   D3DRS_SCISSORTESTENABLE, D3DRS_SHADEMODE, D3DRS_SLOPESCALEDEPTHBIAS,
                   D3DRS_SPECULARENABLE, D3DSHADE_FLAT)
from .clip import Clipper, user_planes_to_clip
from .input_assembler import VertexFetcher, primitives, vertex_index
from .output_merger import OutputMerger, clear
from .pixel import PixelStage
from .raster import Rasterizer, ViewportTransform
from .vertex import VertexStage

F32 = np.float32
_ZERO = F32(0.0)


def _unclipped_ok(v) -> bool:
    """CLIPPING FALSE (contract §3): a vertex with w ≤ 0 or a non-finite position drops its
    primitive."""
    return all(math.isfinite(float(c)) for c in v.pos) and v.pos[3] > _ZERO


def _intersect(a, b):
    return max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])


class _Draw:
    """One draw call: per-draw stage objects, then the primitive loop."""

    def __init__(self, packet: DrawPacket):
        self.packet = packet
        state = packet.state
        rs = state.rs
        self.pretransformed = packet.pretransformed
        texcoord_sets = tuple(sorted({e.UsageIndex for e in packet.elements
                                      if e.Usage == D3DDECLUSAGE_TEXCOORD and e.Type != 17}))
        self.fetcher = VertexFetcher(packet)
        self.vertex_stage = VertexStage(state, packet.pretransformed, texcoord_sets)
        self.clipping = bool(rs[D3DRS_CLIPPING]) and not packet.pretransformed
        self.clipper = None
        if self.clipping:
            planes = user_planes_to_clip(state.view, state.projection,
                                         state.clip_planes, int(rs[D3DRS_CLIPPLANEENABLE]))
            self.clipper = Clipper(state.viewport, planes)
        self.viewport = ViewportTransform(state.viewport)
        rt = packet.render_targets[0] if packet.render_targets else None
        self.om = OutputMerger(state, rt, packet.depth_stencil, int(rs[D3DRS_COLORWRITEENABLE]))
        self.pixel = PixelStage(bool(rs[D3DRS_SPECULARENABLE]))
        rect = self._rect(state, rt, packet.depth_stencil, self.om.uses_depth_surface)
        om_fragment, shade = self.om.fragment, self.pixel.shade

        def sink(px, py, z, w, attrs, ccw):
            om_fragment(px, py, z, w, shade(attrs), ccw)

        self.raster = Rasterizer(
            rect, int(rs[D3DRS_CULLMODE]), int(rs[D3DRS_FILLMODE]),
            int(rs[D3DRS_SHADEMODE]) == D3DSHADE_FLAT, bool(rs[D3DRS_LASTPIXEL]),
            F32(state.rsf(D3DRS_DEPTHBIAS)), F32(state.rsf(D3DRS_SLOPESCALEDEPTHBIAS)), sink)

    @staticmethod
    def _rect(state, rt: SurfaceMemory | None, ds: SurfaceMemory | None, uses_ds: bool):
        """Contract §5: viewport ∩ render target ∩ depth surface (if used) ∩ scissor (if on)."""
        x, y, w, h = (int(v) for v in state.viewport[:4])
        rect = (x, y, x + w, y + h)
        if rt is not None:
            rect = _intersect(rect, (0, 0, rt.width, rt.height))
        if ds is not None and uses_ds:
            rect = _intersect(rect, (0, 0, ds.width, ds.height))
        if state.rs[D3DRS_SCISSORTESTENABLE]:
            rect = _intersect(rect, tuple(int(v) for v in state.scissor))
        return rect

    def run(self) -> int:
        packet = self.packet
        instances = max(1, packet.instance_count) if self.fetcher.instanced else 1
        for instance in range(instances):
            cache = {}
            for _k, positions, provoking in primitives(packet.primitive_type, packet.primitive_count):
                verts = [self._vertex(j, instance, cache) for j in positions]
                flat = self._vertex(provoking, instance, cache).attrs[:8]
                if packet.primitive_type == D3DPT_POINTLIST:
                    self._point(verts[0])
                elif packet.primitive_type in (D3DPT_LINELIST, D3DPT_LINESTRIP):
                    self._line(verts[0], verts[1], flat)
                else:
                    self._triangle(verts, flat)
                # One batched pack per primitive (a primitive covers a pixel at most once in
                # the common case; overlaps within one are flushed pixel by pixel).
                self.om.finish()
        return self.om.count

    def _vertex(self, j: int, instance: int, cache: dict):
        index = vertex_index(self.packet, j)
        v = cache.get(index)
        if v is None:
            v = self.vertex_stage.process(self.fetcher.fetch(index, instance))
            cache[index] = v
        return v

    def _screen(self, v):
        if self.pretransformed:
            return self.viewport.pretransformed(v)
        return self.viewport.transformed(v, limit=not self.clipping)

    def _point(self, v):
        if self.clipping:
            if not self.clipper.point(v):
                return
        elif not self.pretransformed and not _unclipped_ok(v):
            return
        sv = self._screen(v)
        if sv is not None:
            self.raster.point(sv)

    def _line(self, v0, v1, flat):
        if self.clipping:
            seg = self.clipper.line(v0, v1)
            if seg is None:
                return
            v0, v1 = seg
        elif not self.pretransformed and not (_unclipped_ok(v0) and _unclipped_ok(v1)):
            return
        s0, s1 = self._screen(v0), self._screen(v1)
        if s0 is not None and s1 is not None:
            self.raster.line(s0, s1, flat)

    def _triangle(self, verts, flat):
        if self.clipping:
            poly = self.clipper.triangle(*verts)
            if poly is None:
                return
        else:
            if not self.pretransformed and not all(_unclipped_ok(v) for v in verts):
                return
            poly = verts
        screen = [self._screen(v) for v in poly]
        if any(sv is None for sv in screen):
            return
        for k in range(1, len(screen) - 1):
            self.raster.triangle(screen[0], screen[k], screen[k + 1], flat)


class RefDevice:
    """The `Backend` of D3DDEVTYPE_REF (pyd3d9.backend.Backend)."""

    def draw(self, packet: DrawPacket) -> int:
        """Draw `packet` into its render target 0 and depth-stencil surface; return the
        number of samples that passed the depth and stencil tests (contract §8.4).

        Shaders are not implemented in REF yet: a packet with a vertex or pixel shader
        raises D3DERR_NOTAVAILABLE instead of drawing something else.
        """
        if packet.state.vertex_shader is not None or packet.state.pixel_shader is not None:
            raise NotAvailableError("REF device: vertex and pixel shaders are not implemented yet")
        with np.errstate(all="ignore"):
            return _Draw(packet).run()

    def clear(self, rects: list, flags: int, color: int, z: float, stencil: int,
              render_targets: tuple, depth_stencil: SurfaceMemory | None) -> None:
        """Backend.clear: see `output_merger.clear`."""
        clear(rects, flags, color, z, stencil, render_targets, depth_stencil)
