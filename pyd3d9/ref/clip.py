"""Clipping of transformed primitives in clip space (spec §6 "Clip volume", "User clip
planes"; pipeline contract §3).

The planes, in the order they are applied (each distance a float32 expression exactly as
written, evaluated on the clip position (x, y, z, w)):

1. near ``z``;  2. far ``w - z``;
3. guard band ``gx·w - x``, ``gx·w + x``, ``gy·w - y``, ``gy·w + y`` with
   ``gx = 32768 / (Width·0.5)``, ``gy = 32768 / (Height·0.5)``;
4. enabled user planes, ``((A·x + B·y) + C·z) + D·w`` with (A, B, C, D) moved to clip space.

A vertex is inside a plane when its distance is ``>= 0``; a NaN distance is therefore
outside (this only matters for infinite positions: a NaN position drops the primitive
before any plane is tried).
"""

from __future__ import annotations

import numpy as np

from ..backend import GUARD_BAND
from .vertex import Vertex

F32 = np.float32
_HALF = F32(0.5)


def _lerp_vertex(vin: Vertex, vout: Vertex, t) -> Vertex:
    """`in + t·(out - in)` for the position, every attribute and the point size (float32)."""
    pos = tuple(a + t * (b - a) for a, b in zip(vin.pos, vout.pos))
    attrs = [a + t * (b - a) for a, b in zip(vin.attrs, vout.attrs)]
    psize = vin.psize + t * (vout.psize - vin.psize)
    return Vertex(pos, attrs, psize)


def _has_nan(pos) -> bool:
    return any(c != c for c in pos)


def user_planes_to_clip(view, projection, planes, enable_mask: int) -> list:
    """User planes to clip space, for each plane i with bit i of CLIPPLANEENABLE, in order.

    Spec §6: for the FFP the plane is given in *world* space. A world-space point p_w
    reaches clip space as `p_w · View · Proj`, so the clip-space plane is
    `plane_world · inverse(View·Proj)ᵀ`, computed in float64 and rounded to float32
    (contract §3.4). World is deliberately not part of it: the plane stays fixed in the
    world when the object moves.

    If View·Proj cannot be inverted (singular, or an inverse that is not finite), the user
    planes are not applied: every vertex of such a draw collapses onto a plane or line
    anyway, and D3D9 leaves the case undefined (REF/HAL decision).
    """
    enabled = [i for i in range(len(planes)) if enable_mask >> i & 1]
    if not enabled:
        return []
    vp = view.astype(np.float64) @ projection.astype(np.float64)
    try:
        with np.errstate(all="ignore"):
            inv_t = np.linalg.inv(vp).T
    except np.linalg.LinAlgError:
        return []
    if not np.all(np.isfinite(inv_t)):
        return []
    out = []
    for i in enabled:
        p = np.asarray(planes[i], dtype=np.float32).astype(np.float64) @ inv_t
        out.append(tuple(F32(c) for c in p))
    return out


class Clipper:
    """The per-draw plane list and the three clip operations (point, line, triangle)."""

    def __init__(self, viewport, user_planes: list):
        w, h = F32(viewport[2]), F32(viewport[3])
        with np.errstate(all="ignore"):
            gx = F32(GUARD_BAND) / (w * _HALF)
            gy = F32(GUARD_BAND) / (h * _HALF)
        planes = [
            lambda p: p[2],                      # near
            lambda p: p[3] - p[2],               # far
            lambda p: gx * p[3] - p[0],          # guard band right
            lambda p: gx * p[3] + p[0],          # guard band left
            lambda p: gy * p[3] - p[1],          # guard band top
            lambda p: gy * p[3] + p[1],          # guard band bottom
        ]
        for a, b, c, d in user_planes:
            planes.append(lambda p, a=a, b=b, c=c, d=d: ((a * p[0] + b * p[1]) + c * p[2]) + d * p[3])
        self.planes = planes

    def _classify(self, verts) -> str:
        """'accept' (all inside all planes), 'reject' (all outside one plane) or 'clip'."""
        all_inside = True
        for plane in self.planes:
            ds = [plane(v.pos) for v in verts]
            if all(d < 0 for d in ds):
                return "reject"
            if not all(d >= 0 for d in ds):
                all_inside = False
        return "accept" if all_inside else "clip"

    def point(self, v: Vertex) -> bool:
        """A point is kept when its vertex is inside all planes (contract §3)."""
        return not _has_nan(v.pos) and all(plane(v.pos) >= 0 for plane in self.planes)

    def line(self, v0: Vertex, v1: Vertex):
        """The clipped segment (a, b) in the original direction, or None."""
        if _has_nan(v0.pos) or _has_nan(v1.pos):
            return None
        kind = self._classify((v0, v1))
        if kind == "reject":
            return None
        if kind == "accept":
            return v0, v1
        a, b = v0, v1
        for plane in self.planes:
            da, db = plane(a.pos), plane(b.pos)
            ina, inb = da >= 0, db >= 0
            if ina and inb:
                continue
            if not ina and not inb:
                return None
            if ina:
                b = _lerp_vertex(a, b, da / (da - db))
            else:
                a = _lerp_vertex(b, a, db / (db - da))
        return a, b

    def triangle(self, v0: Vertex, v1: Vertex, v2: Vertex):
        """Sutherland–Hodgman (contract §3): the clipped polygon [u0 … un] (n ≥ 2) or None."""
        if _has_nan(v0.pos) or _has_nan(v1.pos) or _has_nan(v2.pos):
            return None
        kind = self._classify((v0, v1, v2))
        if kind == "reject":
            return None
        poly = [v0, v1, v2]
        if kind == "accept":
            return poly
        for plane in self.planes:
            ds = [plane(v.pos) for v in poly]
            out = []
            n = len(poly)
            for k in range(n):
                cur, nxt = poly[k], poly[(k + 1) % n]
                dc, dn = ds[k], ds[(k + 1) % n]
                cin, nin = dc >= 0, dn >= 0
                if cin:
                    out.append(cur)
                if cin != nin:
                    if cin:
                        out.append(_lerp_vertex(cur, nxt, dc / (dc - dn)))
                    else:
                        out.append(_lerp_vertex(nxt, cur, dn / (dn - dc)))
            poly = out
            if len(poly) < 3:
                return None
        return poly
