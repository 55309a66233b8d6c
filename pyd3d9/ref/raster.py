"""Viewport transform, snapping, triangle setup and rasterization of triangles, lines and
points, one pixel at a time (spec §6; pipeline contract §4–§6).

Fixed point is Python ints (16.8, `SUBPIXEL_BITS` = 8): exact, so no edge function can
overflow. Float attribute math is np.float32 scalars in the contract's order. Every
covered pixel is handed, in scanline order, to `sink(px, py, z, w, attrs, ccw)` at once;
`ccw` says the primitive is a counter-clockwise triangle (two-sided stencil).

The bounding box of every primitive is clamped to the allowed rect before any loop, so a
huge primitive costs at most the rect, and one outside it costs nothing.
"""

from __future__ import annotations

import math

import numpy as np

from ..backend import SUBPIXEL_SCALE
from ._ids import D3DCULL_CCW, D3DCULL_CW, D3DFILL_POINT, D3DFILL_WIREFRAME
from .vertex import sat

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
_HALF = F32(0.5)
_MIN_DEPTH_RANGE = F32(0.001)
# Contract §4: pretransformed (and CLIPPING FALSE) positions with |xs| or |ys| above 2^24
# pixels drop their primitive (guard-band-clipped ones never get there). REF's fixed point
# is Python integers, so the edge products below that limit are exact.
MAX_UNCLIPPED_COORD = float(1 << 24)
S = SUBPIXEL_SCALE                      # 256: one pixel in fixed point
HALF_PIXEL = SUBPIXEL_SCALE // 2        # 128


def _finite(x) -> bool:
    return math.isfinite(float(x))


def snap(coord) -> int:
    """Contract §4: `floor(float64(c)·256 + 0.5)` as an integer (16.8 fixed point)."""
    return math.floor(float(coord) * 256.0 + 0.5)


def _ceil_div(a: int, b: int) -> int:
    return -((-a) // b)


class ScreenVertex:
    """A vertex after the viewport transform: fixed-point (xf, yf), float32 z and rhw."""

    __slots__ = ("xf", "yf", "z", "rhw", "attrs", "psize")

    def __init__(self, xf, yf, z, rhw, attrs, psize):
        self.xf, self.yf, self.z, self.rhw = xf, yf, z, rhw
        self.attrs, self.psize = attrs, psize


class ViewportTransform:
    """Contract §4: clip → screen, snapping, and the rules that drop a vertex."""

    def __init__(self, viewport):
        x, y, w, h, min_z, max_z = viewport
        self.x, self.y = F32(x), F32(y)
        self.half_w, self.half_h = F32(w) * _HALF, F32(h) * _HALF
        self.min_z = F32(min_z)
        max_z = F32(max_z)
        if max_z <= self.min_z:                 # spec §12.8
            max_z = self.min_z + _MIN_DEPTH_RANGE
        self.z_range = max_z - self.min_z

    def transformed(self, v, limit: bool):
        """A clip-space vertex to screen, or None (non-finite; or beyond 2^24 if `limit`).

        `rhw = 1/w; xs = (x·rhw + 1)·(W·0.5) + X; ys = (1 − y·rhw)·(H·0.5) + Y;
        zs = (z·rhw)·(MaxZ − MinZ) + MinZ`.
        """
        x, y, z, w = v.pos
        rhw = _ONE / w
        xs = (x * rhw + _ONE) * self.half_w + self.x
        ys = (_ONE - y * rhw) * self.half_h + self.y
        zs = (z * rhw) * self.z_range + self.min_z
        return self._snapped(xs, ys, zs, rhw, v, limit)

    def pretransformed(self, v):
        """POSITIONT (x, y, z, rhw) are already screen values (contract §2, §4)."""
        xs, ys, zs, rhw = v.pos
        return self._snapped(xs, ys, zs, rhw, v, True)

    @staticmethod
    def _snapped(xs, ys, zs, rhw, v, limit):
        if not (_finite(xs) and _finite(ys) and _finite(zs) and _finite(rhw)):
            return None
        if limit and (abs(float(xs)) > MAX_UNCLIPPED_COORD or abs(float(ys)) > MAX_UNCLIPPED_COORD):
            return None
        return ScreenVertex(snap(xs), snap(ys), zs, rhw, v.attrs, v.psize)


def perspective(ls, rhws, attr_lists, flat_colours):
    """Contract §5: `q_i = l_i·rhw_i`, `s = (q0 + q1) + q2`,
    `attr = ((q0·a0 + q1·a1) + q2·a2) / s`; linear weights when s is 0 or not finite.
    Works for 2 (lines) or 3 (triangles) vertices. Returns (attrs, s).
    With `flat_colours` (8 floats), attributes 0–7 are replaced by them (SHADEMODE FLAT).
    """
    qs = [l * r for l, r in zip(ls, rhws)]
    s = qs[0] + qs[1]
    if len(qs) == 3:
        s = s + qs[2]
    if s == _ZERO or not _finite(s):
        weights, div = ls, None
    else:
        weights, div = qs, s
    n = len(attr_lists[0])
    start = 8 if flat_colours is not None else 0
    out = list(flat_colours) if flat_colours is not None else []
    if len(weights) == 3:
        w0, w1, w2 = weights
        a0, a1, a2 = attr_lists
        for k in range(start, n):
            v = (w0 * a0[k] + w1 * a1[k]) + w2 * a2[k]
            out.append(v / div if div is not None else v)
    else:
        w0, w1 = weights
        a0, a1 = attr_lists
        for k in range(start, n):
            v = w0 * a0[k] + w1 * a1[k]
            out.append(v / div if div is not None else v)
    return out, s


class Rasterizer:
    """Per-draw raster state: the allowed rect and the states of contract §5–§6."""

    def __init__(self, rect, cull_mode, fill_mode, flat, last_pixel, depth_bias, slope_bias, sink):
        self.rect = rect                      # (x0, y0, x1, y1), half-open pixel rect
        self.cull_mode = cull_mode
        self.fill_mode = fill_mode
        self.flat = flat
        self.last_pixel = last_pixel
        self.depth_bias = depth_bias
        self.slope_bias = slope_bias
        self.sink = sink

    # ---- triangles -------------------------------------------------------------------

    def triangle(self, v0: ScreenVertex, v1: ScreenVertex, v2: ScreenVertex, flat_colours):
        """Setup (area, culling), then the fill mode (contract §5)."""
        area = (v1.xf - v0.xf) * (v2.yf - v0.yf) - (v2.xf - v0.xf) * (v1.yf - v0.yf)
        if area == 0:
            return
        if self.cull_mode == D3DCULL_CCW and area < 0:
            return
        if self.cull_mode == D3DCULL_CW and area > 0:
            return
        ccw = area < 0
        colours = flat_colours if self.flat else None
        if self.fill_mode == D3DFILL_POINT:
            for v in (v0, v1, v2):
                self._point(v, colours, ccw)
            return
        bias = self._depth_bias(v0, v1, v2)
        if self.fill_mode == D3DFILL_WIREFRAME:
            for a, b in ((v0, v1), (v1, v2), (v2, v0)):
                self._line(a, b, colours, bias, ccw)
            return
        self._fill(v0, v1, v2, area, colours, bias, ccw)

    def _depth_bias(self, v0, v1, v2):
        """Contract §5 depth bias: `DEPTHBIAS + SLOPESCALEDEPTHBIAS·max(|dzdx|, |dzdy|)`,
        with float32 pixel coordinates `X_i = xf_i / 256`.

        Returns None when both bias states are 0 (no bias term at all, so a degenerate
        float32 `a` cannot turn an unbiased depth into NaN), and skips the slope term when
        SLOPESCALEDEPTHBIAS is 0 (so `0·inf` never occurs). A NaN slope propagates
        (max keeps NaN) and the later `sat` makes z 0.
        """
        if self.depth_bias == _ZERO and self.slope_bias == _ZERO:
            return None
        if self.slope_bias == _ZERO:
            return self.depth_bias
        x0, y0 = F32(v0.xf / S), F32(v0.yf / S)
        x1, y1 = F32(v1.xf / S), F32(v1.yf / S)
        x2, y2 = F32(v2.xf / S), F32(v2.yf / S)
        z0, z1, z2 = v0.z, v1.z, v2.z
        a = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        dzdx = ((z1 - z0) * (y2 - y0) - (z2 - z0) * (y1 - y0)) / a
        dzdy = ((z2 - z0) * (x1 - x0) - (z1 - z0) * (x2 - x0)) / a
        slope = np.maximum(abs(dzdx), abs(dzdy))
        return self.depth_bias + self.slope_bias * slope

    def _fill(self, v0, v1, v2, area, colours, bias, ccw):
        """Solid fill: integer edge functions with the top-left rule (contract §5)."""
        verts = (v0, v1, v2)
        # e_i is E over the edge opposite vertex i, in the original order:
        # e0 = E(v1→v2), e1 = E(v2→v0), e2 = E(v0→v1).  For the coverage test each edge is
        # taken in the clockwise orientation: reversed (and the value negated) when A < 0.
        sign = 1 if area > 0 else -1
        edges = []
        for i in range(3):
            a, b = verts[(i + 1) % 3], verts[(i + 2) % 3]
            oa, ob = (a, b) if sign > 0 else (b, a)
            top = oa.yf == ob.yf and ob.xf > oa.xf
            left = ob.yf < oa.yf
            # E(a→b)(p) = (bx − ax)(py − ay) − (by − ay)(px − ax) = cx·px + cy·py + c0
            cx = -(b.yf - a.yf)
            cy = b.xf - a.xf
            c0 = -cy * a.yf - cx * a.xf
            threshold = 0 if (top or left) else 1    # oriented E > 0, or E == 0 on top/left
            edges.append((cx, cy, c0, threshold))
        x0, y0, x1, y1 = self.rect
        min_x = min(v.xf for v in verts)
        max_x = max(v.xf for v in verts)
        min_y = min(v.yf for v in verts)
        max_y = max(v.yf for v in verts)
        px_lo = max(x0, _ceil_div(min_x, S))
        px_hi = min(x1 - 1, max_x // S)
        py_lo = max(y0, _ceil_div(min_y, S))
        py_hi = min(y1 - 1, max_y // S)
        if px_lo > px_hi or py_lo > py_hi:
            return
        fa = float(area)
        rhws = (v0.rhw, v1.rhw, v2.rhw)
        zs = (v0.z, v1.z, v2.z)
        attr_lists = (v0.attrs, v1.attrs, v2.attrs)
        (cx0, cy0, c00, t0), (cx1, cy1, c01, t1), (cx2, cy2, c02, t2) = edges
        step0, step1, step2 = cx0 * S, cx1 * S, cx2 * S
        sink = self.sink
        for py in range(py_lo, py_hi + 1):
            sy = py * S
            sx = px_lo * S
            e0 = cx0 * sx + cy0 * sy + c00
            e1 = cx1 * sx + cy1 * sy + c01
            e2 = cx2 * sx + cy2 * sy + c02
            for px in range(px_lo, px_hi + 1):
                if sign * e0 >= t0 and sign * e1 >= t1 and sign * e2 >= t2:
                    l0 = F32(float(e0) / fa)
                    l1 = F32(float(e1) / fa)
                    l2 = F32(float(e2) / fa)
                    z = (l0 * zs[0] + l1 * zs[1]) + l2 * zs[2]
                    if bias is not None:
                        z = z + bias
                    attrs, s = perspective((l0, l1, l2), rhws, attr_lists, colours)
                    sink(px, py, sat(z), _ONE / s, attrs, ccw)
                e0 += step0
                e1 += step1
                e2 += step2

    # ---- lines -----------------------------------------------------------------------

    def line(self, v0: ScreenVertex, v1: ScreenVertex, flat_colours):
        """A LINELIST / LINESTRIP segment: never culled, no depth bias (contract §6)."""
        self._line(v0, v1, flat_colours if self.flat else None, None, False)

    def _line(self, v0, v1, colours, bias, ccw):
        """Contract §6 lines. x-major when |dx| ≥ |dy| (dx ≠ 0), else y-major; the minor
        coordinate of each column (row) is rounded exactly in integers.
        """
        dx, dy = v1.xf - v0.xf, v1.yf - v0.yf
        if dx == 0 and dy == 0:
            return
        x_major = abs(dx) >= abs(dy)
        if x_major:
            a0, a1, b0, d_major, d_minor = v0.xf, v1.xf, v0.yf, dx, dy
            lo_rect, hi_rect = self.rect[0], self.rect[2]
            minor_lo, minor_hi = self.rect[1], self.rect[3]
        else:
            a0, a1, b0, d_major, d_minor = v0.yf, v1.yf, v0.xf, dy, dx
            lo_rect, hi_rect = self.rect[1], self.rect[3]
            minor_lo, minor_hi = self.rect[0], self.rect[2]
        # Major-axis pixel range: a0 ≤ m·256 < a1 (≤ a1 with LASTPIXEL), mirrored for d < 0.
        if d_major > 0:
            m_lo = _ceil_div(a0, S)
            m_hi = a1 // S if self.last_pixel else _ceil_div(a1, S) - 1
        else:
            m_hi = a0 // S
            m_lo = _ceil_div(a1, S) if self.last_pixel else a1 // S + 1
        m_lo = max(m_lo, lo_rect)
        m_hi = min(m_hi, hi_rect - 1)
        if m_lo > m_hi:
            return
        num_sign = 1 if d_major > 0 else -1
        den = num_sign * S * d_major
        fd = float(d_major)
        rhws = (v0.rhw, v1.rhw)
        attr_lists = (v0.attrs, v1.attrs)
        z0, z1 = v0.z, v1.z
        sink = self.sink
        for m in range(m_lo, m_hi + 1):
            off = m * S - a0
            num = b0 * d_major + off * d_minor + HALF_PIXEL * d_major
            n = (num_sign * num) // den
            if n < minor_lo or n >= minor_hi:
                continue
            t = F32(float(off) / fd)
            l0, l1 = _ONE - t, t
            z = l0 * z0 + l1 * z1
            if bias is not None:
                z = z + bias
            attrs, s = perspective((l0, l1), rhws, attr_lists, colours)
            px, py = (m, n) if x_major else (n, m)
            sink(px, py, sat(z), _ONE / s, attrs, ccw)

    # ---- points ----------------------------------------------------------------------

    def point(self, v: ScreenVertex):
        """A POINTLIST point: never culled (contract §6)."""
        self._point(v, None, False)

    def _point(self, v, colours, ccw):
        """Contract §6: half side `h = floor(float64(S)·128 + 0.5)`; pixels with
        `xf − h ≤ px·256 < xf + h` (same in y); attributes and depth are the vertex's.
        Point fill of a FLAT-shaded triangle uses the triangle's provoking colours
        (`colours`), as its solid and wireframe fills do (REF/HAL choice)."""
        size = v.psize
        if not _finite(size):
            return
        h = math.floor(float(size) * 128.0 + 0.5)
        x0, y0, x1, y1 = self.rect
        px_lo = max(x0, _ceil_div(v.xf - h, S))
        px_hi = min(x1 - 1, _ceil_div(v.xf + h, S) - 1)
        py_lo = max(y0, _ceil_div(v.yf - h, S))
        py_hi = min(y1 - 1, _ceil_div(v.yf + h, S) - 1)
        if px_lo > px_hi or py_lo > py_hi:
            return
        z = sat(v.z)
        w = _ONE / v.rhw
        attrs = v.attrs if colours is None else list(colours) + v.attrs[8:]
        for py in range(py_lo, py_hi + 1):
            for px in range(px_lo, px_hi + 1):
                self.sink(px, py, z, w, list(attrs), ccw)
