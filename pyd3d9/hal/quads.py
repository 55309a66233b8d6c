"""Primitives rasterized in 2×2 quads with helper pixels, and coarse derivatives (contract §10).

The quad path runs when a pipeline's key asks for derivatives (`PipelineKey.derivatives`,
or `HalOptions.always_quads`); otherwise every primitive takes the span rasterizer alone
(`raster.py`), which produces exactly the covered pixels.  Here the covered pixels come
from that same rasterizer and each becomes part of a quad whose four pixels are all
evaluated; the pixels that are not fragments are helper pixels: they are shaded for
derivatives only and never reach the output merger.

- Triangles (`triangle_quads`): a triangle's quads are the distinct ``(px & ~1, py & ~1)``
  of its covered pixels, and every pixel of every quad is evaluated from exact int64 edge
  values (Python integers for huge triangles) at its centre: barycentrics ``l_i = e_i / A``,
  the coverage test of contract §5 (the same oriented top-left rule as the span
  rasterizer), and the allowed (covered-pixel) rect.  Quads come out by triangle, then
  (qy, qx).
- Lines (`line_quads`, also the edges of wireframe triangles): one quad per line pixel, in
  the line's pixel order, that pixel its only fragment (two line pixels in one quad make
  two quads); the other three pixels take the line's parameter ``t`` of their own
  major-axis coordinate, so an x-major line has ddy = 0 on every varying.
- Points (`point_quads`, also point-filled triangles): the quads of the point's square
  (clamped to the rect) by (qy, qx); its pixels are the fragments, every pixel carries the
  vertex's values, so derivatives are 0.

The four pixels of a quad are in the order (qx, qy), (qx+1, qy), (qx, qy+1), (qx+1, qy+1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..backend import SUBPIXEL_SCALE, QuadRecord
from .raster import LineFragments, _repeat_ranges, point_squares

_F32 = np.float32
#: Pixel offsets of a quad's four pixels, in QuadRecord order.
_DX = np.array([0, 1, 0, 1], dtype=np.int64)
_DY = np.array([0, 0, 1, 1], dtype=np.int64)


@dataclass
class Quads:
    """The quads of a set of primitives (numbered as the rasterizer's owners).

    Per quad: `owner`, `qx`, `qy`; per quad pixel (4 per quad, flattened quad-major):
    `px`, `py`, `covered` (a fragment: inside the primitive and the allowed rect) and
    `bary`, the interpolation weights (3, 4Q) of triangles, (2, 4Q) of lines, or None for
    points (every pixel has the vertex's values).
    """

    owner: np.ndarray
    qx: np.ndarray
    qy: np.ndarray
    px: np.ndarray
    py: np.ndarray
    covered: np.ndarray
    bary: np.ndarray | None

    @property
    def pixel_owner(self) -> np.ndarray:
        """The triangle of each quad pixel."""
        return np.repeat(self.owner, 4)


def triangle_quads(xf: np.ndarray, yf: np.ndarray, area: np.ndarray, owner: np.ndarray,
                   pix: np.ndarray, raster_rect: tuple, allowed: tuple) -> Quads:
    """The quads of the set-up triangles (snapped vertices ``(T, 3)``, exact areas `area`)
    holding the covered pixels (`owner`, `pix`: numbered row-major in `raster_rect`, in
    triangle order, as `raster.rasterize_triangles` gives them).  `allowed` is the
    covered-pixel rect of contract §5 (helper pixels outside it are never covered)."""
    width = raster_rect[2] - raster_rect[0]
    px = pix % width + raster_rect[0]
    py = pix // width + raster_rect[1]
    qx0, qy0 = raster_rect[0] & ~1, raster_rect[1] & ~1
    cols = (raster_rect[2] - qx0 + 1) // 2 + 1
    rows = (raster_rect[3] - qy0 + 1) // 2 + 1
    code = (owner * rows + (py - qy0) // 2) * cols + (px - qx0) // 2
    code = np.unique(code)                      # sorted: by triangle, then qy, then qx
    q_owner = code // (rows * cols)
    rest = code % (rows * cols)
    qy = (rest // cols) * 2 + qy0
    qx = (rest % cols) * 2 + qx0
    p_owner = np.repeat(q_owner, 4)
    ppx = (qx[:, None] + _DX[None, :]).reshape(-1)
    ppy = (qy[:, None] + _DY[None, :]).reshape(-1)
    huge = area.dtype == object
    sx, sy = xf[p_owner], yf[p_owner]
    if huge:
        sx, sy = sx.astype(object), sy.astype(object)
        cx, cy = ppx.astype(object) * SUBPIXEL_SCALE, ppy.astype(object) * SUBPIXEL_SCALE
    else:
        cx, cy = ppx * SUBPIXEL_SCALE, ppy * SUBPIXEL_SCALE
    a = area[p_owner]
    sign = np.where(a > 0, 1, -1)
    inside = np.ones(ppx.shape[0], dtype=bool)
    es = []
    for k in range(3):                          # e0 = E(v1→v2), e1 = E(v2→v0), e2 = E(v0→v1)
        i, j = (k + 1) % 3, (k + 2) % 3
        ax, ay = sx[:, i], sy[:, i]
        ex, ey = sx[:, j] - ax, sy[:, j] - ay
        e = ex * (cy - ay) - ey * (cx - ax)
        es.append(e)
        sex, sey = sign * ex, sign * ey           # the clockwise-oriented edge
        top_left = ((sey == 0) & (sex > 0)) | (sey < 0)
        c = sign * e
        inside &= np.asarray((c > 0) | ((c == 0) & top_left), dtype=bool)
    in_rect = (ppx >= allowed[0]) & (ppx < allowed[2]) & (ppy >= allowed[1]) & (ppy < allowed[3])
    af = np.asarray(a, dtype=np.float64)
    bary = np.empty((3, ppx.shape[0]), dtype=_F32)
    for c, e in enumerate(es):
        np.divide(np.asarray(e, dtype=np.float64), af, out=bary[c], casting="same_kind")
    return Quads(q_owner, qx, qy, ppx, ppy, inside & in_rect, bary)


def line_quads(x0: np.ndarray, y0: np.ndarray, x1: np.ndarray, y1: np.ndarray,
               fr: LineFragments) -> Quads:
    """One quad per line pixel of `fr` (`raster.rasterize_lines` of the snapped endpoints
    `x0, y0 → x1, y1`, per line), that pixel its only fragment.  Every quad pixel takes
    ``t = float32(float64(m·256 − a0) / float64(da))`` of its own major-axis coordinate m
    (x for an x-major line, y for a y-major one: contract §6), extrapolating beyond the
    endpoints where it must; the weights are ``(1 − t, t)``."""
    o = fr.owner
    dx, dy = (x1 - x0)[o], (y1 - y0)[o]
    x_major = (np.abs(dx) >= np.abs(dy)) & (dx != 0)
    a0 = np.where(x_major, x0[o], y0[o])
    da = np.where(x_major, dx, dy).astype(np.float64)
    qx, qy = fr.x & ~1, fr.y & ~1
    px = (qx[:, None] + _DX[None, :]).reshape(-1)
    py = (qy[:, None] + _DY[None, :]).reshape(-1)
    major = np.where(np.repeat(x_major, 4), px, py)
    t = ((major * SUBPIXEL_SCALE - np.repeat(a0, 4)).astype(np.float64)
         / np.repeat(da, 4)).astype(_F32)
    covered = (px == np.repeat(fr.x, 4)) & (py == np.repeat(fr.y, 4))
    return Quads(o, qx, qy, px, py, covered, np.stack([_F32(1.0) - t, t]))


def point_quads(xf: np.ndarray, yf: np.ndarray, size: np.ndarray, rect: tuple) -> Quads:
    """The quads of the points' squares (`raster.point_squares`, clamped to `rect`), point
    by point, each by (qy, qx); a quad pixel is a fragment iff it lies in the clamped
    square."""
    px0, py0, nx, ny = point_squares(xf, yf, size, rect)
    px1, py1 = px0 + nx - 1, py0 + ny - 1
    qx0, qy0 = px0 & ~1, py0 & ~1
    live = (nx > 0) & (ny > 0)
    cols = np.where(live, (px1 - qx0) // 2 + 1, 0)
    rows = np.where(live, (py1 - qy0) // 2 + 1, 0)
    owner, k = _repeat_ranges((cols * rows).astype(np.int64))
    c = cols[owner]
    qx = qx0[owner] + 2 * (k % np.maximum(c, 1))
    qy = qy0[owner] + 2 * (k // np.maximum(c, 1))
    px = (qx[:, None] + _DX[None, :]).reshape(-1)
    py = (qy[:, None] + _DY[None, :]).reshape(-1)
    o = np.repeat(owner, 4)
    covered = (px >= px0[o]) & (px <= px1[o]) & (py >= py0[o]) & (py <= py1[o])
    return Quads(owner, qx, qy, px, py, covered, None)


def quad_records(q: Quads, values: np.ndarray, primitive: np.ndarray, piece: np.ndarray) -> list:
    """`QuadRecord`s of `q`: `values` the (4Q, width) varyings of its pixels, `primitive`
    and `piece` the draw's primitive number and fan piece of each owner."""
    values = values.reshape(-1, 4, values.shape[1])
    covered = q.covered.reshape(-1, 4)
    return [QuadRecord(int(primitive[o]), int(piece[o]), int(x), int(y),
                       tuple(bool(c) for c in covered[i]), values[i])
            for i, (o, x, y) in enumerate(zip(q.owner.tolist(), q.qx.tolist(), q.qy.tolist()))]


def derivatives(values: np.ndarray) -> tuple:
    """Coarse derivatives (contract §10) of quad values ``(Q, 4, c)``: ``ddx = a(qx+1, qy) −
    a(qx, qy)`` and ``ddy = a(qx, qy+1) − a(qx, qy)``, each ``(Q, c)`` float32, the same for
    all four pixels of a quad."""
    with np.errstate(all="ignore"):
        return values[:, 1] - values[:, 0], values[:, 2] - values[:, 0]
