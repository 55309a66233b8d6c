"""One specialised HAL pipeline: the stages a `PipelineKey` selects, composed once.

`Pipeline.draw` runs input assembly → vertex stage → clipping → viewport/snap → setup and
rasterization → depth → output merger for a whole draw, every stage vectorized over the
draw's vertices, primitives or fragments.  What the key switches off is never called (no
clipper for pretransformed input, no bias, no w, no stencil, no blender, no shading of
hidden fragments).  A draw runs in cache-sized batches of consecutive primitives; big
depth-tested triangles first drop the samples that already fail a monotone depth test
(`raster.early_depth_cull`), whole pieces of rows at a time where a coarse bound of the
stored depth allows, so hidden layers are not even enumerated, let alone interpolated.

Decisions (reported to the lead):
  - The allowed rect also includes the depth-stencil surface when only the stencil test is
    on (the stencil buffer has to exist under every pixel written).
  - LINES with SHADEMODE FLAT take the first vertex's colours; WIREFRAME and POINT fill of
    a FLAT triangle take the triangle's provoking colours, and two-sided stencil uses the
    triangle's winding for its edges and points too.
  - Wireframe of a clipped triangle draws the edges of each fan piece.
  - Depth of lines and points is `sat`-ed like triangle depth.
  - A sliver whose solid fill covers no sample still draws its wireframe edges and its
    point-fill vertices (contract §9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..backend import DrawPacket
from .clip import ClipResult, clip, clip_planes, drop_unclippable
from .input_assembler import assemble
from .keys import (DEPTHBIAS, LINES, POINTS, SCISSORTESTENABLE, SLOPESCALEDEPTHBIAS,
                   PipelineKey)
from .output_merger import OutputMerger, merge_values
from .pixel import RUN_SHADING_MIN, ShadingSource, shade
from .raster import (early_depth_cull, interpolate_depth, max_columns, min_columns,
                     rasterize_lines, rasterize_points, rasterize_triangles, setup_triangles,
                     to_screen, triangle_depth_bias)
from .target import ColourTarget, DepthStencilTarget
from .vertex import COLOURS, PSIZE, process_vertices

_F32 = np.float32
#: Upper bound (estimated from bounding boxes) of the fragments rasterized and merged at once.
#: Every stage is a chain of memory-bound numpy passes, so batches whose working arrays stay
#: in the CPU caches run faster per fragment (measured 1.3–1.7× against 4M-fragment batches
#: on the bench scenes, and the sphere scene ~10 % faster at 2¹⁷ than at 2¹⁸ with soup100k,
#: blend8 and depth50 unchanged), while the Python cost per batch stays small at this size.
FRAGMENT_BATCH = 1 << 17


@dataclass
class FragmentArrays:
    """What the output merger needs of every fragment (shading stays lazy): the pixel (index
    into the rect's working arrays), the primitive sequence number (non-decreasing: every
    rasterizer emits fragments in primitive order), quantized depth and facing."""

    pix: np.ndarray
    seq: np.ndarray
    zq: np.ndarray | None
    ccw: np.ndarray | None


def _intersect(a, b):
    return (max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3]))


def allowed_rect(packet: DrawPacket, key: PipelineKey):
    """Viewport ∩ render target ∩ depth surface (when tested) ∩ scissor (when enabled)."""
    st = packet.state
    vx, vy, vw, vh = (int(v) for v in st.viewport[:4])
    rect = (vx, vy, vx + vw, vy + vh)
    rt = packet.render_targets[0]
    ds = packet.depth_stencil
    if rt is not None:
        rect = _intersect(rect, (0, 0, rt.width, rt.height))
    if ds is not None and (key.depth is not None or key.stencil is not None or rt is None):
        rect = _intersect(rect, (0, 0, ds.width, ds.height))
    if rt is None and ds is None:
        return None
    if st.rs[SCISSORTESTENABLE]:
        rect = _intersect(rect, tuple(int(v) for v in st.scissor))
    if rect[0] >= rect[2] or rect[1] >= rect[3]:
        return None
    return rect


#: Mean clamped bbox (pixels) from which triangles are depth-culled before interpolation:
#: big triangles drawn over each other (depth complexity) lose most samples to the test,
#: while for small ones the extra test costs about what it saves (measured on the bench).
EARLY_CULL_MIN_AREA = 1024


#: Whether a triangle draw with back-face culling on drops the triangles setup rejects
#: (culled, degenerate, invalid, covering no pixel centre) before it is cut into batches (off
#: only to test that it changes nothing): a closed mesh loses half its triangles to culling,
#: and without them it needs fewer batches, each with fewer triangles to bound and set up
#: (the sphere scene: ~20 % faster).  With CULL_NONE few triangles go, and the extra setup
#: pass costs more than it saves (soup100k: ~8 % slower), so it is not done.
CULL_BEFORE_BATCHING = True
_CULL_NONE = 1


#: Whether the early depth cull first rejects whole row pieces against the draw's
#: `target.CoarseDepth` (off only to test that it changes nothing).
COARSE_DEPTH_CULL = True


def _big_triangles(bbox: np.ndarray) -> bool:
    """Whether the triangles' clamped bboxes average at least `EARLY_CULL_MIN_AREA` pixels."""
    if bbox.shape[0] == 0:
        return False
    area = (bbox[:, 2] - bbox[:, 0] + 1) * (bbox[:, 3] - bbox[:, 1] + 1)
    return float(area.mean()) >= EARLY_CULL_MIN_AREA


def touched_rect(res: ClipResult, scr, rect: tuple, points: bool):
    """`rect` cut to the pixels the draw's primitives can reach, or None if none.

    The working arrays (and their copy-out and write-back) then cover what a draw can touch,
    not the whole target: a small draw on a big target costs what it draws.  Samples of a
    triangle lie inside its vertices' box; a line's rounded minor coordinate can leave it by
    less than a pixel, a point by its half size — hence the margins.  Only vertices that
    can be drawn at all (finite, within range) count.
    """
    rows = res.prims.reshape(-1)
    ok = scr.valid[rows]
    if not ok.any():
        return None
    rows = rows[ok]
    xf, yf = scr.xf[rows], scr.yf[rows]
    margin = 1
    if points:
        with np.errstate(invalid="ignore"):
            size = res.table[rows, PSIZE]
            size = size[np.isfinite(size)]
        margin += int(np.ceil(float(np.abs(size).max(initial=0.0)) / 2.0)) + 1
    box = (int(xf.min()) // 256 - margin, int(yf.min()) // 256 - margin,
           int(xf.max()) // 256 + 1 + margin, int(yf.max()) // 256 + 1 + margin)
    out = _intersect(rect, box)
    return out if out[0] < out[2] and out[1] < out[3] else None


def drop_unusable_triangles(res: ClipResult, scr) -> ClipResult:
    """`res` without every triangle one of whose fan pieces has an unusable vertex (non-finite
    or out of range after the viewport transform): contract §4 drops the whole original
    triangle, all its pieces — a float32 intersection can cancel to w = 0 even when the
    inputs are fine.  An unclipped triangle is its own only piece."""
    if res.prims.shape[0] == 0:
        return res
    bad = ~scr.valid[res.prims].all(axis=1)
    if not bad.any():
        return res
    dropped = np.zeros(int(res.prim_id.max()) + 1, dtype=bool)
    dropped[res.prim_id[bad]] = True
    keep = ~dropped[res.prim_id]
    return ClipResult(res.table, res.prims[keep], res.prim_id[keep])


def _pixel_index(x: np.ndarray, y: np.ndarray, rect: tuple) -> np.ndarray:
    """Row-major index of pixels (x, y) inside `rect` (the working arrays' numbering)."""
    return (y - rect[1]) * (rect[2] - rect[0]) + (x - rect[0])


def w_buffer_far(projection: np.ndarray) -> np.float32:
    """``zfar = _43 / (1 − _33)`` in float64, then float32; 1 if not finite (contract §8.2)."""
    with np.errstate(all="ignore"):
        zfar = np.float64(projection[3, 2]) / (1.0 - np.float64(projection[2, 2]))
    return _F32(zfar) if np.isfinite(_F32(zfar)) else _F32(1.0)


class Pipeline:
    """The stages for one key; `draw` returns the occlusion count."""

    def __init__(self, key: PipelineKey, max_point_size: float):
        self.key = key
        self.max_point_size = max_point_size
        self.merger = OutputMerger(key)

    # -- geometry ---------------------------------------------------------------------
    def _geometry(self, packet: DrawPacket):
        key = self.key
        st = packet.state
        asm = assemble(packet)
        table = process_vertices(st, asm.attrs, asm.n_vertices, packet.pretransformed,
                                 self.max_point_size, asm.unit_range)
        if key.transform == "clip":
            res = clip(table, asm.prims, asm.prim_id,
                       clip_planes(st, int(st.viewport[2]), int(st.viewport[3])))
        elif key.transform == "noclip":
            res = drop_unclippable(table, asm.prims, asm.prim_id)
        else:
            res = ClipResult(table, asm.prims, asm.prim_id)
        flat = table[asm.provoking, COLOURS] if key.flat else None
        return res, flat

    # -- rasterization per primitive class ---------------------------------------------
    def _triangles(self, packet, res, scr, flat, rect, ds):
        key = self.key
        rows = res.prims
        ts, huge = setup_triangles(scr.xf[rows], scr.yf[rows], scr.valid[rows], key.cull, rect,
                                   solid=key.fill == 3)
        rows = rows[ts.keep]
        two_sided = key.stencil is not None and key.stencil[4] is not None
        ccw_tri = np.asarray(ts.area < 0, dtype=bool) if two_sided else None
        flat_tri = flat[res.prim_id[ts.keep]] if flat is not None else None
        zs = scr.zs[rows]
        z_k = [np.ascontiguousarray(zs[:, i]) for i in range(3)]
        bias = None
        if key.depth_bias and key.depth == "z":
            st = packet.state
            bias = triangle_depth_bias(scr.xf[rows], scr.yf[rows], zs, st.rsf(DEPTHBIAS),
                                       st.rsf(SLOPESCALEDEPTHBIAS))
        if key.fill == 3:
            cull = None
            if key.depth == "z" and key.stencil is None and _big_triangles(ts.bbox):
                coarse = ds.coarse_depth(largest=key.zfunc in (2, 4)) if COARSE_DEPTH_CULL else None
                cull = early_depth_cull(zs, bias, key.zfunc, ds.quantize, ds.depth, coarse)
            fr = rasterize_triangles(scr.xf[res.prims], scr.yf[res.prims], ts, huge, rect, cull)
            owner, l = fr.owner, fr.bary
            src = ShadingSource(owner, l, res.table, rows, scr.rhw[rows], flat_tri)
            z = None
            if key.depth == "z":
                z = interpolate_depth(l, z_k, owner, RUN_SHADING_MIN)
                if bias is not None:
                    with np.errstate(all="ignore"):
                        z = z + bias[owner]
            w = None
            if key.depth == "w":
                r0, r1, r2 = (r[owner] for r in src.rhw_per_vertex)
                with np.errstate(all="ignore"):
                    w = _F32(1.0) / ((l[0] * r0 + l[1] * r1) + l[2] * r2)
            return fr.pix, owner, z, w, src, ccw_tri[owner] if two_sided else None
        edges = np.stack([rows[:, [0, 1]], rows[:, [1, 2]], rows[:, [2, 0]]], axis=1).reshape(-1, 2)
        tri_of = np.repeat(np.arange(rows.shape[0], dtype=np.int64), 3)
        flat_e = flat_tri[tri_of] if flat_tri is not None else None
        if key.fill == 2:
            pix, owner, z, w, src = self._line_fragments(edges, scr, res.table, flat_e, rect)
            if z is not None and bias is not None:
                with np.errstate(all="ignore"):
                    z = z + bias[tri_of[owner]]
            return pix, owner, z, w, src, ccw_tri[tri_of[owner]] if two_sided else None
        verts = rows.reshape(-1, 1)
        pix, owner, z, w, src = self._point_fragments(verts, scr, res.table, flat_e, rect)
        return pix, owner, z, w, src, ccw_tri[tri_of[owner]] if two_sided else None

    def _line_fragments(self, rows, scr, table, flat, rect):
        key = self.key
        ok = scr.valid[rows].all(axis=1)[:, None]
        xf, yf = np.where(ok, scr.xf[rows], 0), np.where(ok, scr.yf[rows], 0)  # invalid: empty
        fr = rasterize_lines(xf[:, 0], yf[:, 0], xf[:, 1], yf[:, 1], key.lastpixel, rect)
        owner = fr.owner
        l = np.stack([_F32(1.0) - fr.t, fr.t])
        src = ShadingSource(owner, l, table, rows, scr.rhw[rows], flat)
        z = w = None
        if key.depth == "z":
            z0, z1 = scr.zs[rows[owner, 0]], scr.zs[rows[owner, 1]]
            with np.errstate(all="ignore"):
                z = l[0] * z0 + l[1] * z1
        elif key.depth == "w":
            r0, r1 = (r[owner] for r in src.rhw_per_vertex)
            with np.errstate(all="ignore"):
                w = _F32(1.0) / (l[0] * r0 + l[1] * r1)
        return _pixel_index(fr.x, fr.y, rect), owner, z, w, src

    def _point_fragments(self, rows, scr, table, flat, rect):
        key = self.key
        ok = scr.valid[rows[:, 0]]
        v = rows[:, 0]
        owner, x, y = rasterize_points(np.where(ok, scr.xf[v], 0), np.where(ok, scr.yf[v], 0),
                                       np.where(ok, table[v, PSIZE], np.nan), rect)
        src = ShadingSource(owner, None, table, rows, scr.rhw[rows], flat)
        z = scr.zs[v][owner] if key.depth == "z" else None
        w = None
        if key.depth == "w":
            with np.errstate(all="ignore"):
                w = _F32(1.0) / scr.rhw[v][owner]
        return _pixel_index(x, y, rect), owner, z, w, src

    # -- batching -----------------------------------------------------------------------
    def _batches(self, res: ClipResult, scr, rect):
        """Consecutive runs of primitives whose estimated fragment count (clamped bbox area)
        stays under `FRAGMENT_BATCH`, so memory stays bounded whatever the overdraw.  Runs are
        merged one after another into the same working arrays, which is the in-order result."""
        prims = res.prims
        n = prims.shape[0]
        if n == 0:
            return
        xf, yf = scr.xf[prims], scr.yf[prims]
        if prims.shape[1] == 1:
            size = res.table[prims[:, 0], PSIZE].astype(np.float64)
            size = np.where(np.isfinite(size), np.abs(size), 0)
            side = np.minimum(size + 2, max(rect[2] - rect[0], rect[3] - rect[1]))
            weight = side * side
        else:
            if prims.shape[1] == 3:
                xmin, xmax, ymin, ymax = min_columns(xf), max_columns(xf), min_columns(yf), max_columns(yf)
            else:
                xmin, xmax, ymin, ymax = xf.min(axis=1), xf.max(axis=1), yf.min(axis=1), yf.max(axis=1)
            x0 = np.clip(xmin // 256, rect[0], rect[2])
            x1 = np.clip(xmax // 256 + 1, rect[0], rect[2])
            y0 = np.clip(ymin // 256, rect[1], rect[3])
            y1 = np.clip(ymax // 256 + 1, rect[1], rect[3])
            if prims.shape[1] == 2:
                weight = np.maximum(x1 - x0, y1 - y0) + 1
            else:
                weight = (x1 - x0 + 1) * (y1 - y0 + 1)
        cum = np.cumsum(weight.astype(np.float64))
        if cum[-1] <= FRAGMENT_BATCH:
            yield res
            return
        cuts = np.unique(np.searchsorted(cum, np.arange(FRAGMENT_BATCH, cum[-1], FRAGMENT_BATCH)))
        edges = [0] + [int(c) for c in cuts if 0 < c < n] + [n]
        for a, b in zip(edges[:-1], edges[1:]):
            yield ClipResult(res.table, prims[a:b], res.prim_id[a:b])

    def _fragments(self, packet, res, scr, flat, rect, ds):
        key = self.key
        if key.primitive == POINTS:
            return self._point_fragments(res.prims, scr, res.table, None, rect) + (None,)
        if key.primitive == LINES:
            fl = flat[res.prim_id] if flat is not None else None
            return self._line_fragments(res.prims, scr, res.table, fl, rect) + (None,)
        return self._triangles(packet, res, scr, flat, rect, ds)

    # -- the draw ---------------------------------------------------------------------
    def draw(self, packet: DrawPacket) -> int:
        key = self.key
        rect = allowed_rect(packet, key)
        if rect is None or packet.primitive_count <= 0:
            return 0
        st = packet.state
        res, flat = self._geometry(packet)
        scr = to_screen(res.table, st.viewport, packet.pretransformed)
        if key.primitive not in (POINTS, LINES):
            res = drop_unusable_triangles(res, scr)
        rect = touched_rect(res, scr, rect, key.primitive == POINTS or key.fill == 1)
        if rect is None:
            return 0
        rt_mem = packet.render_targets[0]
        ds = DepthStencilTarget(packet.depth_stencil, rect) if (key.depth or key.stencil) else None
        colour = ColourTarget(rt_mem, rect) if (rt_mem is not None and key.colour_write) else None
        values = merge_values(st.rs)
        if CULL_BEFORE_BATCHING and key.primitive not in (POINTS, LINES) and key.cull != _CULL_NONE:
            rows = res.prims
            ts, _ = setup_triangles(scr.xf[rows], scr.yf[rows], scr.valid[rows], key.cull, rect,
                                    solid=key.fill == 3)
            if ts.keep.shape[0] < rows.shape[0]:
                res = ClipResult(res.table, rows[ts.keep], res.prim_id[ts.keep])
        zfar = w_buffer_far(st.projection) if key.depth == "w" else None
        count = 0
        for batch in self._batches(res, scr, rect):
            pix, owner, z, w, src, ccw = self._fragments(packet, batch, scr, flat, rect, ds)
            zq = None
            with np.errstate(all="ignore"):
                if key.depth == "z":               # quantize saturates (NaN → 0, clamp)
                    zq = ds.quantize(z)
                elif key.depth == "w":
                    zq = ds.quantize(w / zfar)
            frags = FragmentArrays(pix, owner, zq, ccw)
            count += self.merger.run(frags, lambda sel, src=src: shade(src, sel, key.specular),
                                     colour, ds, values)
        if colour is not None:
            colour.write_back()
        if ds is not None:
            ds.write_back()
        return count
