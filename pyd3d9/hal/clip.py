"""Clipping (contract §3): vectorized trivial accept/reject, Sutherland–Hodgman for the rest.

Almost every primitive of a real scene is either wholly inside all planes or wholly outside
one of them; those are decided for the whole draw with a few array comparisons.  Only the
primitives that cross a plane are clipped, all together: Sutherland–Hodgman runs over the
polygons' vertex slots (a loop of at most 15 steps per plane), each step vectorized over
every crossing polygon, with float32 arithmetic in the contract's order.  New vertices are
appended to the vertex table, so later stages treat clipped and unclipped vertices alike.

Decisions (reported to the lead):
  - A vertex is *inside* a plane when ``d >= 0`` (a NaN distance, possible only from
    infinite positions, is therefore outside); trivial rejection needs ``d < 0`` for all
    vertices of one plane, exactly as written.
  - User clip planes: the contract writes ``plane_world · inverse(World·View·Proj)ᵀ``, but a
    plane given in *world* space (as it says, and as D3D9 documents for the FFP) reaches clip
    space through View·Proj only — World maps object to world space.  HAL uses
    ``plane_world · inverse(View·Proj)ᵀ`` (float64, rounded to float32); the two agree
    whenever World is the identity.  A singular View·Proj leaves the planes unapplied.
  - Clipped fan pieces are later culled by their own snapped area (they keep the original
    winding by construction; only the sign of the area can tell a rasterizer the winding).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .vertex import W, X, Y, Z

_F32 = np.float32
RS_CLIPPLANEENABLE = 152


@dataclass
class ClipResult:
    """Primitives that survive clipping, in drawing order.

    `table` is the vertex table with clipped vertices appended; `prims` rows of it;
    `prim_id` the original primitive number (for flat-shading colours and ordering).
    """

    table: np.ndarray
    prims: np.ndarray
    prim_id: np.ndarray


def clip_planes(snapshot, width: int, height: int) -> list:
    """The enabled planes in contract order, each a function of a float32 ``(n, k)`` table."""
    gx = _F32(32768.0) / (_F32(width) * _F32(0.5))
    gy = _F32(32768.0) / (_F32(height) * _F32(0.5))
    planes = [
        lambda v: v[:, Z],
        lambda v: v[:, W] - v[:, Z],
        lambda v: gx * v[:, W] - v[:, X],
        lambda v: gx * v[:, W] + v[:, X],
        lambda v: gy * v[:, W] - v[:, Y],
        lambda v: gy * v[:, W] + v[:, Y],
    ]
    enabled = int(snapshot.rs[RS_CLIPPLANEENABLE]) & 0x3F
    if enabled:
        vp = snapshot.view.astype(np.float64) @ snapshot.projection.astype(np.float64)
        try:
            inv = np.linalg.inv(vp)
        except np.linalg.LinAlgError:
            return planes
        for i in range(6):
            if enabled >> i & 1:
                p = np.asarray(snapshot.clip_planes[i], dtype=np.float64)
                # plane · inverse(VP)ᵀ: component c = Σ_r p[r]·inv[c][r]
                a, b, c, d = (_F32(sum(p[r] * inv[col, r] for r in range(4))) for col in range(4))
                planes.append(lambda v, a=a, b=b, c=c, d=d:
                              ((a * v[:, X] + b * v[:, Y]) + c * v[:, Z]) + d * v[:, W])
    return planes


def _distances(planes: list, rows: np.ndarray) -> np.ndarray:
    return np.stack([p(rows) for p in planes], axis=1) if planes else np.zeros((rows.shape[0], 0), _F32)


def _intersect(vin: np.ndarray, vout: np.ndarray, din: np.ndarray, dout: np.ndarray) -> np.ndarray:
    """``in + t·(out − in)`` with ``t = d_in / (d_in − d_out)``, rows at a time (float32)."""
    t = din / (din - dout)
    return vin + t[:, None] * (vout - vin)


def _clip_polygons(poly: np.ndarray, count: np.ndarray, planes: list):
    """Sutherland–Hodgman for many convex polygons at once.

    `poly` is (n, slots, columns) with `count` valid vertices each.  Each plane walks the
    edges (v_k, v_k+1) cyclically from k = 0, emitting v_k when inside and the intersection
    when the edge crosses — the scalar algorithm of the contract, with the loop running over
    vertex *slots* (at most 3 + planes) instead of over polygons.
    """
    n = poly.shape[0]
    rows = np.arange(n)
    for plane in planes:
        slots = poly.shape[1]
        d = plane(poly.reshape(n * slots, -1)).reshape(n, slots)
        out = np.zeros((n, slots + 1, poly.shape[2]), dtype=poly.dtype)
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
        poly, count = out, fill
    return poly, count


def _clip_segments(a: np.ndarray, b: np.ndarray, planes: list):
    """Segments (n, columns) clipped plane by plane; returns (a, b, alive)."""
    alive = np.ones(a.shape[0], dtype=bool)
    for plane in planes:
        da, db = plane(a), plane(b)
        ina, inb = da >= 0, db >= 0
        alive &= ina | inb
        r = np.flatnonzero(alive & ina & ~inb)
        if r.size:
            b[r] = _intersect(a[r], b[r], da[r], db[r])
        r = np.flatnonzero(alive & inb & ~ina)
        if r.size:
            a[r] = _intersect(b[r], a[r], db[r], da[r])
    return a, b, alive


def clip(table: np.ndarray, prims: np.ndarray, prim_id: np.ndarray, planes: list) -> ClipResult:
    """Clip the primitives (rows of `table`, k = 1, 2 or 3 vertices each) by `planes`."""
    k = prims.shape[1]
    with np.errstate(all="ignore"):
        pos = table[:, 0:4]
        nan_vertex = np.isnan(pos[:, 0]) | np.isnan(pos[:, 1]) | np.isnan(pos[:, 2]) | np.isnan(pos[:, 3])
        d = _distances(planes, table)                       # (N, planes)
        # per vertex: inside every plane; bit p set when outside plane p
        all_in = (d >= 0).all(axis=1)
        if all_in.all() and not nan_vertex.any():           # the usual mesh in full view
            return ClipResult(table, prims, prim_id)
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
            return ClipResult(table, prims[accept], prim_id[accept])
        crossing = np.flatnonzero(~accept & ~reject)
        if crossing.size == 0:
            return ClipResult(table, prims[accept], prim_id[accept])
        base = table.shape[0]
        if k == 2:
            a, b, alive = _clip_segments(table[prims[crossing, 0]], table[prims[crossing, 1]], planes)
            m = int(alive.sum())
            new_rows = np.stack([a[alive], b[alive]], axis=1).reshape(2 * m, table.shape[1])
            new_prims = base + np.arange(2 * m, dtype=np.int64).reshape(m, 2)
            new_ids = prim_id[crossing[alive]]
            new_piece = np.zeros(m, np.int64)
        else:
            poly, count = _clip_polygons(table[prims[crossing]], np.full(crossing.size, 3), planes)
            count = np.where(count >= 3, count, 0)
            live = np.arange(poly.shape[1])[None, :] < count[:, None]
            new_rows = poly[live]                            # polygon by polygon, in order
            first = base + np.cumsum(count) - count          # row of u0 of each polygon
            pieces = np.maximum(count - 2, 0)
            owner = np.repeat(np.arange(crossing.size), pieces)
            piece = np.arange(owner.size, dtype=np.int64) - np.repeat(np.cumsum(pieces) - pieces, pieces)
            f = first[owner]
            new_prims = np.stack([f, f + piece + 1, f + piece + 2], axis=1)
            new_ids = prim_id[crossing[owner]]
            new_piece = piece
    if new_prims.shape[0] == 0:
        return ClipResult(table, prims[accept], prim_id[accept])
    table = np.concatenate([table, new_rows.astype(np.float32)])
    ids = np.concatenate([prim_id[accept], new_ids])
    piece = np.concatenate([np.zeros(int(accept.sum()), np.int64), new_piece])
    all_prims = np.concatenate([prims[accept], new_prims])
    order = np.lexsort((piece, ids))
    return ClipResult(table, all_prims[order], ids[order])


def drop_unclippable(table: np.ndarray, prims: np.ndarray, prim_id: np.ndarray) -> ClipResult:
    """CLIPPING FALSE: drop primitives with a vertex of w ≤ 0 or a non-finite position."""
    pos = table[:, 0:4]
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(pos).all(axis=1) | ~(pos[:, W] > 0)
    keep = ~bad[prims].any(axis=1)
    return ClipResult(table, prims[keep], prim_id[keep])
