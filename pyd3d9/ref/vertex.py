"""The fixed-function vertex stage, one vertex at a time (spec §5; pipeline contract §2).

A processed vertex is one flat list of float32 values laid out by the draw's
`VaryingLayout` (`pyd3d9.varyings`, contract §2.1): the position first (clip space, or
screen space for pretransformed vertices), then every other varying at its offset. This
stage is where the layout is filled; clipping and interpolation carry every column alike,
and the pixel stage reads what it needs by (semantic, index).

The stage implements contract §2 as it stands: lighting is not read (colours are the vertex
colours, as with LIGHTING FALSE), World matrix 0 only, texture coordinates pass through.
"""

from __future__ import annotations

import numpy as np

from ..caps import device_caps
from ..constants import (D3DDECLUSAGE_COLOR, D3DDECLUSAGE_POSITION, D3DDECLUSAGE_POSITIONT,
                         D3DDECLUSAGE_PSIZE, D3DDECLUSAGE_TEXCOORD, D3DDEVTYPE_REF,
                         D3DRS_POINTSCALE_A, D3DRS_POINTSCALE_B, D3DRS_POINTSCALE_C,
                         D3DRS_POINTSCALEENABLE, D3DRS_POINTSIZE, D3DRS_POINTSIZE_MAX,
                         D3DRS_POINTSIZE_MIN)
from ..state import StateSnapshot
from ..varyings import COLOR, POSITION, PSIZE, TEXCOORD, VaryingLayout

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
# REF's D3DCAPS9.MaxPointSize, read from the caps profile so the two cannot drift apart.
MAX_POINT_SIZE = F32(device_caps(D3DDEVTYPE_REF).MaxPointSize)
# Missing FFP inputs (contract §1, spec §11.4): white diffuse, black specular with alpha 1,
# texture coordinates 0.
DEFAULT_DIFFUSE = (_ONE, _ONE, _ONE, _ONE)
DEFAULT_SPECULAR = (_ZERO, _ZERO, _ZERO, _ONE)
DEFAULT_POSITION = (_ZERO, _ZERO, _ZERO, _ONE)
DEFAULT_TEXCOORD = (_ZERO, _ZERO, _ZERO, _ZERO)


def sat(x):
    """Contract `sat`: 0 for NaN, else clamp to [0, 1] (float32 in, float32 out).

    −0 becomes +0, as `pyd3d9.formats.saturate` defines it, so that a float render target
    never stores a negative zero from a saturated colour.
    """
    if x != x or x <= _ZERO:
        return _ZERO
    if x > _ONE:
        return _ONE
    return x


def _as_rows(m) -> list:
    """A float32 (4, 4) matrix as nested lists of np.float32, for scalar arithmetic."""
    return [[F32(m[r][c]) for c in range(4)] for r in range(4)]


def row_times_matrix(p, m) -> tuple:
    """Contract §2: `out[c] = ((p0·M[0][c] + p1·M[1][c]) + p2·M[2][c]) + p3·M[3][c]`."""
    p0, p1, p2, p3 = p
    return tuple(((p0 * m[0][c] + p1 * m[1][c]) + p2 * m[2][c]) + p3 * m[3][c] for c in range(4))


class VertexStage:
    """Per-draw constants of the vertex stage, and `process(elements) -> list`."""

    def __init__(self, state: StateSnapshot, pretransformed: bool, layout: VaryingLayout):
        self.pretransformed = pretransformed
        self.layout = layout
        for v in layout:
            if v.semantic not in (POSITION, COLOR, PSIZE, TEXCOORD) or (
                    v.semantic == COLOR and v.index > 1):
                raise ValueError(f"the fixed-function vertex stage produces no {v.semantic}{v.index}")
        self.world = _as_rows(state.world[0])
        self.view = _as_rows(state.view)
        self.proj = _as_rows(state.projection)
        rs = state.rs
        self.point_size = F32(state.rsf(D3DRS_POINTSIZE))
        self.point_min = F32(state.rsf(D3DRS_POINTSIZE_MIN))
        self.point_max = min(F32(state.rsf(D3DRS_POINTSIZE_MAX)), MAX_POINT_SIZE)
        # Point scaling needs eye space, which pretransformed vertices do not have: it is
        # applied to transformed vertices only (contract §9).
        self.point_scale = bool(rs[D3DRS_POINTSCALEENABLE]) and not pretransformed
        self.scale_a = F32(state.rsf(D3DRS_POINTSCALE_A))
        self.scale_b = F32(state.rsf(D3DRS_POINTSCALE_B))
        self.scale_c = F32(state.rsf(D3DRS_POINTSCALE_C))
        self.viewport_height = F32(state.viewport[3])

    def process(self, el: dict) -> list:
        """Spec §5 / contract §2 for one decoded vertex (`el` from the input assembler):
        the vertex's values in layout order."""
        if self.pretransformed:
            pos = el.get((D3DDECLUSAGE_POSITIONT, 0), DEFAULT_POSITION)
            eye = None
        else:
            x, y, z, _w = el.get((D3DDECLUSAGE_POSITION, 0), DEFAULT_POSITION)
            p = (x, y, z, _ONE)          # the position's w is ignored (spec §12.7)
            world = row_times_matrix(p, self.world)
            eye = row_times_matrix(world, self.view)
            pos = row_times_matrix(eye, self.proj)
        out = []
        for v in self.layout:
            if v.semantic == POSITION:
                out.extend(pos)
            elif v.semantic == COLOR:
                # Colour outputs are saturated (spec §12.13), pretransformed ones too
                # (contract §9: the FFP colour interpolators carry [0, 1] values).
                default = DEFAULT_DIFFUSE if v.index == 0 else DEFAULT_SPECULAR
                out.extend(sat(c) for c in el.get((D3DDECLUSAGE_COLOR, v.index), default))
            elif v.semantic == PSIZE:
                out.append(self._point_size(el.get((D3DDECLUSAGE_PSIZE, 0)), eye))
            else:                                            # TEXCOORD: passes through
                out.extend(el.get((D3DDECLUSAGE_TEXCOORD, v.index), DEFAULT_TEXCOORD)[:v.components])
        return out

    def _point_size(self, psize_el, eye):
        """Spec §5 "Point size": Si, optional distance scaling, then the clamp.

        Scaling: `De = sqrt((ex·ex + ey·ey) + ez·ez)`,
        `Ss = (Vh·Si) · sqrt(1 / ((A + B·De) + C·(De·De)))` (float32, this order).
        Clamp: `max(POINTSIZE_MIN, min(S, min(POINTSIZE_MAX, MaxPointSize)))`; a NaN size
        stays NaN and the rasterizer draws nothing for it.
        """
        size = psize_el[0] if psize_el is not None else self.point_size
        if self.point_scale:
            ex, ey, ez = eye[0], eye[1], eye[2]
            de = np.sqrt((ex * ex + ey * ey) + ez * ez)
            denom = (self.scale_a + self.scale_b * de) + self.scale_c * (de * de)
            size = (self.viewport_height * size) * np.sqrt(_ONE / denom)
        if size != size:
            return size
        if size > self.point_max:
            size = self.point_max
        if size < self.point_min:
            size = self.point_min
        return size
