"""Clipping (spec §6 "Clip volume", "User clip planes"; pipeline contract §3).

A vertex is the flat value list of the draw's varying layout (contract §2.1), position in
columns 0–3. Clipping walks planes over the position and, where an edge crosses a plane,
makes the new vertex by `in + t·(out − in)` on *every* column (float32, component-wise),
so every varying of the layout is carried without this module knowing what it holds.

Transformed vertices (`Clipper.transformed`) are clipped in clip space (x, y, z, w) against,
in order (each distance a float32 expression exactly as written):

1. near ``z``;  2. far ``w - z``;
3. guard band ``gx·w - x``, ``gx·w + x``, ``gy·w - y``, ``gy·w + y`` with
   ``gx = GuardBandRight / (Width·0.5)``, ``gy = GuardBandBottom / (Height·0.5)`` (the caps);
4. enabled user planes, ``((A·x + B·y) + C·z) + D·w`` with (A, B, C, D) moved to clip space.

Pretransformed vertices (`PretransformedClipper`, contract §3 "Pretransformed vertices")
are clipped against the near and far planes only, on their homogeneous form.

A vertex is inside a plane when its distance is ``>= 0``; a NaN distance is therefore
outside (this only matters for infinite positions: a NaN position drops the primitive
before any plane is tried).
"""

from __future__ import annotations

import math

import numpy as np

from ..caps import device_caps
from ..constants import D3DDEVTYPE_REF

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
_HALF = F32(0.5)
_CAPS = device_caps(D3DDEVTYPE_REF)
GUARD_BAND_X = F32(_CAPS.GuardBandRight)
GUARD_BAND_Y = F32(_CAPS.GuardBandBottom)


def _lerp(vin: list, vout: list, t) -> list:
    """`in + t·(out - in)` on every column of the vertex (float32)."""
    return [a + t * (b - a) for a, b in zip(vin, vout)]


def _has_nan(v) -> bool:
    return v[0] != v[0] or v[1] != v[1] or v[2] != v[2] or v[3] != v[3]


def _near(p):
    return p[2]


def _far(p):
    return p[3] - p[2]


def user_planes_to_clip(view, projection, planes, enable_mask: int) -> list:
    """User planes to clip space, for each plane i with bit i of CLIPPLANEENABLE, in order.

    Spec §6: for the FFP the plane is given in *world* space. A world-space point p_w
    reaches clip space as `p_w · View · Proj`, so the clip-space plane is
    `plane_world · inverse(View·Proj)ᵀ`, computed in float64 and rounded to float32
    (contract §3.4). World is deliberately not part of it: the plane stays fixed in the
    world when the object moves. A View·Proj that cannot be inverted (singular, or an
    inverse that is not finite) disables the user planes (contract §3.4).
    """
    enabled = [i for i in range(min(len(planes), _CAPS.MaxUserClipPlanes)) if enable_mask >> i & 1]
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
        p = [float(F32(x)) for x in planes[i]]
        # component c = ((p0·inv_t[0][c] + p1·inv_t[1][c]) + p2·inv_t[2][c]) + p3·inv_t[3][c]
        out.append(tuple(F32(((p[0] * inv_t[0, c] + p[1] * inv_t[1, c]) + p[2] * inv_t[2, c])
                             + p[3] * inv_t[3, c]) for c in range(4)))
    return out


class Clipper:
    """A plane list and the three clip operations (point, line, triangle) of contract §3.

    Inside vertices come out as the very objects that went in (identity kept), so a caller
    can tell original vertices from the ones clipping made.
    """

    def __init__(self, planes: list):
        self.planes = planes

    @classmethod
    def transformed(cls, viewport, user_planes: list) -> "Clipper":
        """Near, far, guard band, then the user planes (already in clip space)."""
        w, h = F32(viewport[2]), F32(viewport[3])
        with np.errstate(all="ignore"):
            gx = GUARD_BAND_X / (w * _HALF)
            gy = GUARD_BAND_Y / (h * _HALF)
        planes = [
            _near,
            _far,
            lambda p: gx * p[3] - p[0],          # guard band right
            lambda p: gx * p[3] + p[0],          # guard band left
            lambda p: gy * p[3] - p[1],          # guard band top
            lambda p: gy * p[3] + p[1],          # guard band bottom
        ]
        for a, b, c, d in user_planes:
            planes.append(lambda p, a=a, b=b, c=c, d=d: ((a * p[0] + b * p[1]) + c * p[2]) + d * p[3])
        return cls(planes)

    def _classify(self, verts) -> str:
        """'accept' (all inside all planes), 'reject' (all outside one plane) or 'clip'."""
        all_inside = True
        for plane in self.planes:
            ds = [plane(v) for v in verts]
            if all(d < 0 for d in ds):
                return "reject"
            if not all(d >= 0 for d in ds):
                all_inside = False
        return "accept" if all_inside else "clip"

    def point(self, v: list) -> bool:
        """A point is kept when its vertex is inside all planes (contract §3)."""
        return not _has_nan(v) and all(plane(v) >= 0 for plane in self.planes)

    def line(self, v0: list, v1: list):
        """The clipped segment (a, b) in the original direction, or None."""
        if _has_nan(v0) or _has_nan(v1):
            return None
        kind = self._classify((v0, v1))
        if kind == "reject":
            return None
        if kind == "accept":
            return v0, v1
        a, b = v0, v1
        for plane in self.planes:
            da, db = plane(a), plane(b)
            ina, inb = da >= 0, db >= 0
            if ina and inb:
                continue
            if not ina and not inb:
                return None
            if ina:
                b = _lerp(a, b, da / (da - db))
            else:
                a = _lerp(b, a, db / (db - da))
        return a, b

    def triangle(self, v0: list, v1: list, v2: list):
        """Sutherland–Hodgman (contract §3): the clipped polygon [u0 … un] (n ≥ 2) or None."""
        if _has_nan(v0) or _has_nan(v1) or _has_nan(v2):
            return None
        kind = self._classify((v0, v1, v2))
        if kind == "reject":
            return None
        poly = [v0, v1, v2]
        if kind == "accept":
            return poly
        for plane in self.planes:
            ds = [plane(v) for v in poly]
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
                        out.append(_lerp(cur, nxt, dc / (dc - dn)))
                    else:
                        out.append(_lerp(nxt, cur, dn / (dn - dc)))
            poly = out
            if len(poly) < 3:
                return None
        return poly


def _finite_position(v) -> bool:
    return all(math.isfinite(float(c)) for c in v[:4])


class PretransformedClipper:
    """z clipping of pretransformed vertices when D3DRS_CLIPPING is TRUE (contract §3,
    "Pretransformed vertices"; REF and HAL report D3DPMISCCAPS_CLIPTLVERTS).

    A vertex (xs, ys, zs, rhw) with a finite rhw > 0 has the homogeneous form
    `h = (xs·w, ys·w, zs·w, w)`, `w = 1/rhw`; the near (`h.z`) and far (`h.w − h.z`)
    planes are applied to it by `Clipper`. Each method returns screen-space vertices:
    the original ones bit for bit where they survive, and for a vertex made by clipping
    `rhw' = 1/h.w`, `(xs', ys', zs') = (h.x, h.y, h.z)·rhw'`. A primitive with a
    non-finite position value is dropped (None); one with a vertex whose rhw is ≤ 0 is
    returned unchanged (it has no homogeneous form, so it is not z-clipped).
    """

    def __init__(self):
        self.clipper = Clipper([_near, _far])

    @staticmethod
    def _homogeneous(v: list) -> list:
        xs, ys, zs, rhw = v[0], v[1], v[2], v[3]
        w = _ONE / rhw
        return [xs * w, ys * w, zs * w, w] + v[4:]

    @staticmethod
    def _screen(h: list) -> list:
        rhw = _ONE / h[3]
        return [h[0] * rhw, h[1] * rhw, h[2] * rhw, rhw] + h[4:]

    def _prepare(self, verts):
        """(homogeneous copies, originals by copy id), or None to drop, or 'as is'."""
        if not all(_finite_position(v) for v in verts):
            return None
        if any(v[3] <= _ZERO for v in verts):
            return "as is"
        hs = [self._homogeneous(v) for v in verts]
        return hs, {id(h): v for h, v in zip(hs, verts)}

    def _back(self, hs, originals) -> list:
        return [originals.get(id(h)) or self._screen(h) for h in hs]

    def point(self, v: list) -> bool:
        """A point is drawn iff it is inside both planes (or has rhw ≤ 0)."""
        prep = self._prepare([v])
        if prep is None or prep == "as is":
            return prep is not None
        return self.clipper.point(prep[0][0])

    def line(self, v0: list, v1: list):
        """The z-clipped segment in screen space, or None."""
        prep = self._prepare([v0, v1])
        if prep is None or prep == "as is":
            return None if prep is None else (v0, v1)
        (h0, h1), originals = prep
        seg = self.clipper.line(h0, h1)
        return None if seg is None else tuple(self._back(seg, originals))

    def triangle(self, v0: list, v1: list, v2: list):
        """The z-clipped polygon in screen space (drawn as a fan), or None."""
        prep = self._prepare([v0, v1, v2])
        if prep is None or prep == "as is":
            return None if prep is None else [v0, v1, v2]
        hs, originals = prep
        poly = self.clipper.triangle(*hs)
        return None if poly is None else self._back(poly, originals)
