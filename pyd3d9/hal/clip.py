"""Clipping (contract §3): vectorized trivial accept/reject, Sutherland–Hodgman for the rest.

Almost every primitive of a real scene is either wholly inside all planes or wholly outside
one of them; those are decided for the whole draw with a few array comparisons.  Only the
primitives that cross a plane are clipped, all together: Sutherland–Hodgman runs over the
polygons' vertex slots (a loop of at most 15 steps per plane), each step vectorized over
every crossing polygon, with float32 arithmetic in the contract's order.  New vertices are
appended to the vertex table (whole rows: every varying of the layout is interpolated), so
later stages treat clipped and unclipped vertices alike.

A vertex is *inside* a plane when ``d >= 0`` (a NaN distance, possible only from infinite
positions, is therefore outside); trivial rejection needs ``d < 0`` for all vertices of one
plane.  User planes reach clip space through ``inverse(View·Proj)ᵀ`` (contract §3).
Clipped fan pieces keep the original winding; each is culled by its own snapped area (§9).
Pretransformed vertices are clipped against 0 ≤ z ≤ 1 in homogeneous form when
D3DRS_CLIPPING is TRUE (`clip_pretransformed`, contract §3 "Pretransformed vertices").
"""

from __future__ import annotations

from dataclasses import dataclass

from functools import lru_cache

import numpy as np

from ..constants import D3DRS_CLIPPLANEENABLE
from ..state import MAX_CLIP_PLANES
from .vertex import W, X, Y, Z

_F32 = np.float32


@dataclass
class ClipResult:
    """Primitives that survive clipping, in drawing order.

    `table` is the vertex table with clipped vertices appended; `prims` rows of it;
    `prim_id` the original primitive number (for flat-shading colours and ordering);
    `piece` the fan-piece number within the primitive (0 for an unclipped one; None when
    nothing was clipped: all 0).  `setup`, when not None, is ``(TriangleSetup, huge)`` of
    exactly these triangles, every one kept, for the draw's rect (`Pipeline.draw` sets the
    triangles up once before cutting them into batches; `raster.setup_triangles`).
    """

    table: np.ndarray
    prims: np.ndarray
    prim_id: np.ndarray
    piece: np.ndarray | None = None
    setup: tuple | None = None

    def select(self, keep) -> ClipResult:
        """The primitives `keep` (an index array, mask or slice), in order."""
        setup = None
        if self.setup is not None:
            ts, huge = self.setup
            setup = (ts.subset(keep), huge[keep])
        return ClipResult(self.table, self.prims[keep], self.prim_id[keep],
                          None if self.piece is None else self.piece[keep], setup)

    def pieces(self) -> np.ndarray:
        """`piece` as an array."""
        return np.zeros(self.prims.shape[0], np.int64) if self.piece is None else self.piece


@lru_cache(maxsize=64)
def _view_planes(width: int, height: int) -> tuple:
    """The near, far and guard-band planes of a viewport size (made once per size)."""
    gx = _F32(32768.0) / (_F32(width) * _F32(0.5))
    gy = _F32(32768.0) / (_F32(height) * _F32(0.5))
    return (
        lambda v: v[:, Z],
        lambda v: v[:, W] - v[:, Z],
        lambda v: gx * v[:, W] - v[:, X],
        lambda v: gx * v[:, W] + v[:, X],
        lambda v: gy * v[:, W] - v[:, Y],
        lambda v: gy * v[:, W] + v[:, Y],
    )


def clip_planes(snapshot, width: int, height: int) -> list:
    """The enabled planes in contract order, each a function of a float32 ``(n, k)`` table."""
    planes = list(_view_planes(width, height))
    enabled = int(snapshot.rs[D3DRS_CLIPPLANEENABLE]) & ((1 << MAX_CLIP_PLANES) - 1)
    if enabled and snapshot.vertex_program is not None:
        # with a vertex shader the planes are in clip space already (contract §17)
        for i in range(MAX_CLIP_PLANES):
            if enabled >> i & 1:
                a, b, c, d = (_F32(x) for x in snapshot.clip_planes[i])
                planes.append(lambda v, a=a, b=b, c=c, d=d:
                              ((a * v[:, X] + b * v[:, Y]) + c * v[:, Z]) + d * v[:, W])
    elif enabled:
        with np.errstate(all="ignore"):             # infinite matrices give NaN (§3)
            vp = snapshot.view.astype(np.float64) @ snapshot.projection.astype(np.float64)
        try:
            with np.errstate(all="ignore"):
                inv = np.linalg.inv(vp)
        except np.linalg.LinAlgError:
            return planes
        if not np.all(np.isfinite(inv)):          # contract §3: disables the user planes
            return planes
        for i in range(MAX_CLIP_PLANES):
            if enabled >> i & 1:
                p = np.asarray(snapshot.clip_planes[i], dtype=np.float64)
                # plane · inverse(VP)ᵀ: component c = ((p0·inv[c][0] + p1·inv[c][1]) + …) in
                # float64, left to right (contract §3)
                with np.errstate(all="ignore"):     # an infinite plane gives NaN (§3)
                    a, b, c, d = (_F32(sum(p[r] * inv[col, r] for r in range(4)))
                                  for col in range(4))
                planes.append(lambda v, a=a, b=b, c=c, d=d:
                              ((a * v[:, X] + b * v[:, Y]) + c * v[:, Z]) + d * v[:, W])
    return planes


def _intersect(vin: np.ndarray, vout: np.ndarray, din: np.ndarray, dout: np.ndarray) -> np.ndarray:
    """``in + t·(out − in)`` with ``t = d_in / (d_in − d_out)``, rows at a time (float32)."""
    t = din / (din - dout)
    return vin + t[:, None] * (vout - vin)


def _clip_polygons(poly: np.ndarray, count: np.ndarray, planes: list, src: np.ndarray):
    """Sutherland–Hodgman for many convex polygons at once.

    `poly` is (n, slots, columns) with `count` valid vertices each.  Each plane walks the
    edges (v_k, v_k+1) cyclically from k = 0, emitting v_k when inside and the intersection
    when the edge crosses — the scalar algorithm of the contract, with the loop running over
    vertex *slots* (at most 3 + planes) instead of over polygons.  `src` (n, slots) holds
    the table row each slot's vertex was copied from (−1 for a vertex made by clipping).
    """
    n = poly.shape[0]
    rows = np.arange(n)
    for plane in planes:
        slots = poly.shape[1]
        d = plane(poly.reshape(n * slots, -1)).reshape(n, slots)
        out = np.zeros((n, slots + 1, poly.shape[2]), dtype=poly.dtype)
        out_src = np.full((n, slots + 1), -1, dtype=np.int64)
        fill = np.zeros(n, dtype=np.int64)
        for k in range(slots):
            live = k < count
            if not live.any():
                break
            j = np.where(k + 1 < count, k + 1, 0)
            dk, dj = d[:, k], d[rows, j]
            ink, inj = dk >= 0, dj >= 0
            keep = live & ink
            r = np.flatnonzero(keep)
            out[r, fill[r]] = poly[r, k]
            out_src[r, fill[r]] = src[r, k]
            fill += keep
            r = np.flatnonzero(live & (ink != inj))
            if r.size:
                vk, vj = poly[r, k], poly[r, j[r]]
                a_in = ink[r][:, None]
                vin, vout = np.where(a_in, vk, vj), np.where(a_in, vj, vk)
                din = np.where(ink[r], dk[r], dj[r])
                dout = np.where(ink[r], dj[r], dk[r])
                out[r, fill[r]] = _intersect(vin, vout, din, dout)
                fill[r] += 1
        poly, count, src = out, fill, out_src
    return poly, count, src


def _clip_segments(a: np.ndarray, b: np.ndarray, planes: list):
    """Segments (n, columns) clipped plane by plane; returns (a, b, alive, a_moved,
    b_moved), the last two saying which endpoints were replaced by an intersection."""
    alive = np.ones(a.shape[0], dtype=bool)
    a_moved = np.zeros(a.shape[0], dtype=bool)
    b_moved = np.zeros(a.shape[0], dtype=bool)
    for plane in planes:
        da, db = plane(a), plane(b)
        ina, inb = da >= 0, db >= 0
        alive &= ina | inb
        r = np.flatnonzero(alive & ina & ~inb)
        if r.size:
            b[r] = _intersect(a[r], b[r], da[r], db[r])
            b_moved[r] = True
        r = np.flatnonzero(alive & inb & ~ina)
        if r.size:
            a[r] = _intersect(b[r], a[r], db[r], da[r])
            a_moved[r] = True
    return a, b, alive, a_moved, b_moved


def clip(table: np.ndarray, prims: np.ndarray, prim_id: np.ndarray, planes: list):
    """Clip the primitives (rows of `table`, k = 1, 2 or 3 vertices each) by `planes`.

    Returns the `ClipResult` and, for the rows it appended, the table row each is a copy of
    (−1 for a vertex made by clipping), or None when nothing was appended.
    """
    k = prims.shape[1]
    with np.errstate(all="ignore"):
        pos = table[:, 0:4]
        nan_vertex = np.isnan(pos[:, 0]) | np.isnan(pos[:, 1]) | np.isnan(pos[:, 2]) | np.isnan(pos[:, 3])
        dists = [p(table) for p in planes]
        # per vertex: inside every plane (one comparison per plane, no (N, planes) array
        # for the usual mesh in full view)
        all_in = np.ones(table.shape[0], dtype=bool)
        for dp in dists:
            all_in &= dp >= 0
        if all_in.all() and not nan_vertex.any():           # the usual mesh in full view
            return ClipResult(table, prims, prim_id), None
        d = np.stack(dists, axis=1) if dists else np.zeros((table.shape[0], 0), _F32)
        # bit p of out_bits set when outside plane p
        out_bits = np.zeros(d.shape[0], dtype=np.int32)
        for p in range(d.shape[1]):                          # at most 12 planes
            out_bits |= (d[:, p] < 0).astype(np.int32) << p
        nan_prim = nan_vertex[prims[:, 0]]
        accept = all_in[prims[:, 0]]
        rejected_by = out_bits[prims[:, 0]]
        for c in range(1, k):
            nan_prim = nan_prim | nan_vertex[prims[:, c]]
            accept = accept & all_in[prims[:, c]]
            rejected_by = rejected_by & out_bits[prims[:, c]]
        accept &= ~nan_prim
        reject = (rejected_by != 0) | nan_prim
        if k == 1:                                          # points are kept or dropped
            return ClipResult(table, prims[accept], prim_id[accept]), None
        crossing = np.flatnonzero(~accept & ~reject)
        if crossing.size == 0:
            return ClipResult(table, prims[accept], prim_id[accept]), None
        base = table.shape[0]
        if k == 2:
            a, b, alive, a_moved, b_moved = _clip_segments(table[prims[crossing, 0]],
                                                           table[prims[crossing, 1]], planes)
            m = int(alive.sum())
            new_rows = np.stack([a[alive], b[alive]], axis=1).reshape(2 * m, table.shape[1])
            src_a = np.where(a_moved, -1, prims[crossing, 0])[alive]
            src_b = np.where(b_moved, -1, prims[crossing, 1])[alive]
            sources = np.stack([src_a, src_b], axis=1).reshape(2 * m)
            new_prims = base + np.arange(2 * m, dtype=np.int64).reshape(m, 2)
            new_ids = prim_id[crossing[alive]]
            new_piece = np.zeros(m, np.int64)
        else:
            poly, count, src = _clip_polygons(table[prims[crossing]], np.full(crossing.size, 3),
                                              planes, prims[crossing].copy())
            count = np.where(count >= 3, count, 0)
            live = np.arange(poly.shape[1])[None, :] < count[:, None]
            new_rows = poly[live]                            # polygon by polygon, in order
            sources = src[live]
            first = base + np.cumsum(count) - count          # row of u0 of each polygon
            pieces = np.maximum(count - 2, 0)
            owner = np.repeat(np.arange(crossing.size), pieces)
            piece = np.arange(owner.size, dtype=np.int64) - np.repeat(np.cumsum(pieces) - pieces, pieces)
            f = first[owner]
            new_prims = np.stack([f, f + piece + 1, f + piece + 2], axis=1)
            new_ids = prim_id[crossing[owner]]
            new_piece = piece
    if new_prims.shape[0] == 0:
        return ClipResult(table, prims[accept], prim_id[accept]), None
    table = np.concatenate([table, new_rows.astype(np.float32)])
    ids = np.concatenate([prim_id[accept], new_ids])
    piece = np.concatenate([np.zeros(int(accept.sum()), np.int64), new_piece])
    all_prims = np.concatenate([prims[accept], new_prims])
    order = np.lexsort((piece, ids))
    return ClipResult(table, all_prims[order], ids[order], piece[order]), sources


def drop_unclippable(table: np.ndarray, prims: np.ndarray, prim_id: np.ndarray) -> ClipResult:
    """CLIPPING FALSE: drop primitives with a vertex of w ≤ 0 or a non-finite position."""
    pos = table[:, 0:4]
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(pos).all(axis=1) | ~(pos[:, W] > 0)
    keep = ~bad[prims].any(axis=1)
    return ClipResult(table, prims[keep], prim_id[keep])


_TL_PLANES = [lambda v: v[:, Z], lambda v: v[:, W] - v[:, Z]]


def clip_pretransformed(table: np.ndarray, prims: np.ndarray, prim_id: np.ndarray) -> ClipResult:
    """Pretransformed vertices clipped against 0 ≤ z ≤ 1 (contract §3, "Pretransformed vertices").

    Each vertex with a finite rhw > 0 gets its homogeneous form ``h = (xs·w, ys·w, zs·w, w)``
    with ``w = 1/rhw``; the near (``h.z``) and far (``h.w − h.z``) planes clip the
    primitives as in contract §3.  A primitive with a vertex of finite rhw ≤ 0 is not
    z-clipped, nor is one with a non-finite position value (snapping drops it, §4): both
    pass as they are.  Kept original vertices keep their screen values bit for bit; a vertex
    made by clipping gets ``rhw' = 1/h.w`` and ``(xs', ys', zs') = h.xyz·rhw'``.
    """
    n = table.shape[0]
    with np.errstate(all="ignore"):
        pos = table[:, 0:4]
        finite = np.isfinite(pos).all(axis=1)
        rhw = pos[:, W]
        homogeneous = finite & (rhw > 0)
        if not homogeneous.any():
            return ClipResult(table, prims, prim_id)
        w = np.float32(1.0) / rhw
        h = table.copy()
        h[:, X], h[:, Y], h[:, Z], h[:, W] = pos[:, X] * w, pos[:, Y] * w, pos[:, Z] * w, w
        exempt = ~homogeneous[prims].all(axis=1)
        if exempt.any():
            keep = np.flatnonzero(~exempt)
            res, sources = clip(h, prims[keep], prim_id[keep], _TL_PLANES)
        else:
            res, sources = clip(h, prims, prim_id, _TL_PLANES)
        new = res.table[n:]
        if new.shape[0]:
            rhw_new = np.float32(1.0) / new[:, W]
            new = new.copy()
            new[:, X], new[:, Y], new[:, Z] = new[:, X] * rhw_new, new[:, Y] * rhw_new, new[:, Z] * rhw_new
            new[:, W] = rhw_new
            copied = sources >= 0
            new[copied] = table[sources[copied]]
        out_table = np.concatenate([table, new]) if new.shape[0] else table
    if not exempt.any():
        return ClipResult(out_table, res.prims, res.prim_id, res.piece)
    ids = np.concatenate([res.prim_id, prim_id[exempt]])
    piece = np.concatenate([res.pieces(), np.zeros(int(exempt.sum()), np.int64)])
    order = np.lexsort((piece, ids))
    return ClipResult(out_table, np.concatenate([res.prims, prims[exempt]])[order], ids[order],
                      piece[order])
