"""Triangles rasterized in 2×2 quads with helper pixels, and coarse derivatives (contract §10).

The quad path runs when a pipeline's key asks for derivatives (`PipelineKey.derivatives`,
or `HalOptions.always_quads`); otherwise triangles take the span rasterizer alone, which
produces exactly the covered pixels.  Here the covered pixels come from that same span
rasterizer; each triangle's quads are the distinct ``(px & ~1, py & ~1)`` of its covered
pixels, and every pixel of every quad is then evaluated from exact int64 edge values
(Python integers for huge triangles) at its centre: barycentrics ``l_i = e_i / A``, the
coverage test of contract §5 (the same oriented top-left rule as the span rasterizer), and
the allowed (covered-pixel) rect.  Uncovered quad pixels, and pixels outside that rect, are
helper pixels: they are shaded for derivatives only and never reach the output merger.

Quads come out in triangle order, then by (qy, qx); the four pixels of a quad in the order
(qx, qy), (qx+1, qy), (qx, qy+1), (qx+1, qy+1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..backend import SUBPIXEL_SCALE

_F32 = np.float32
#: Pixel offsets of a quad's four pixels, in QuadRecord order.
_DX = np.array([0, 1, 0, 1], dtype=np.int64)
_DY = np.array([0, 0, 1, 1], dtype=np.int64)


@dataclass
class Quads:
    """The quads of a set of triangles (triangles numbered as the setup's survivors).

    Per quad: `owner`, `qx`, `qy`; per quad pixel (4 per quad, flattened quad-major):
    `px`, `py`, `covered` (inside the triangle and the allowed rect) and `bary` (3, 4Q).
    """

    owner: np.ndarray
    qx: np.ndarray
    qy: np.ndarray
    px: np.ndarray
    py: np.ndarray
    covered: np.ndarray
    bary: np.ndarray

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


def quad_depth_and_w(q: Quads, zs: np.ndarray, rhw: np.ndarray) -> tuple:
    """Per quad pixel: depth ``(l0·z0 + l1·z1) + l2·z2`` (before bias and saturation) and
    ``w = 1 / ((l0·rhw0 + l1·rhw1) + l2·rhw2)`` (contract §5); `zs`, `rhw` are (T, 3)."""
    o = q.pixel_owner
    l0, l1, l2 = q.bary
    with np.errstate(all="ignore"):
        z = (l0 * zs[o, 0] + l1 * zs[o, 1]) + l2 * zs[o, 2]
        w = _F32(1.0) / ((l0 * rhw[o, 0] + l1 * rhw[o, 1]) + l2 * rhw[o, 2])
    return z, w


def derivatives(values: np.ndarray) -> tuple:
    """Coarse derivatives (contract §10) of quad values ``(Q, 4, c)``: ``ddx = a(qx+1, qy) −
    a(qx, qy)`` and ``ddy = a(qx, qy+1) − a(qx, qy)``, each ``(Q, c)`` float32, the same for
    all four pixels of a quad."""
    with np.errstate(all="ignore"):
        return values[:, 1] - values[:, 0], values[:, 2] - values[:, 0]
