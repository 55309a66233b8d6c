"""The fixed-function vertex stage without lighting, one vertex at a time (spec §5,
pipeline contract §2).

Output is a `Vertex`: a position (clip space, or screen space when pretransformed) and a
flat list of float32 attributes laid out as

    [0:4] diffuse RGBA   [4:8] specular RGBA   [8:] 4 floats per declared TEXCOORD set

so that clipping and interpolation treat every attribute alike.

Not done yet in this stage (later issues): lighting (the LIGHTING state is not read;
colours are the vertex colours, as with LIGHTING FALSE), vertex blending (world matrix 0
only), texture-coordinate generation and texture transforms, vertex fog.
"""

from __future__ import annotations

import numpy as np

from ..caps import device_caps
from ..constants import D3DDEVTYPE_REF
from ..state import StateSnapshot
from ._ids import (D3DDECLUSAGE_COLOR, D3DDECLUSAGE_POSITION, D3DDECLUSAGE_POSITIONT,
                   D3DDECLUSAGE_PSIZE, D3DDECLUSAGE_TEXCOORD, D3DRS_POINTSCALE_A,
                   D3DRS_POINTSCALE_B, D3DRS_POINTSCALE_C, D3DRS_POINTSCALEENABLE,
                   D3DRS_POINTSIZE, D3DRS_POINTSIZE_MAX, D3DRS_POINTSIZE_MIN)

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)
# REF's D3DCAPS9.MaxPointSize, read from the caps profile so the two cannot drift apart.
MAX_POINT_SIZE = F32(device_caps(D3DDEVTYPE_REF).MaxPointSize)
# Missing FFP colour inputs (contract §1, spec §11.4): white diffuse, black specular with alpha 1.
DEFAULT_DIFFUSE = (_ONE, _ONE, _ONE, _ONE)
DEFAULT_SPECULAR = (_ZERO, _ZERO, _ZERO, _ONE)
DEFAULT_POSITION = (_ZERO, _ZERO, _ZERO, _ONE)


def sat(x):
    """Contract `sat`: 0 for NaN, else clamp to [0, 1] (float32 in, float32 out).

    −0 becomes +0, as `pyd3d9.formats.saturate` defines it, so that a float render target
    never stores a negative zero from a saturated colour (REF/HAL choice, reported).
    """
    if x != x or x <= _ZERO:
        return _ZERO
    if x > _ONE:
        return _ONE
    return x


class Vertex:
    """One processed vertex.

    `pos`: clip (x, y, z, w) for transformed vertices, screen (x, y, z, rhw) for
    pretransformed ones. `attrs`: the attribute list described in the module docstring.
    `psize`: the clamped point side in pixels (contract §6), used only for points.
    """

    __slots__ = ("pos", "attrs", "psize")

    def __init__(self, pos, attrs, psize):
        self.pos = pos
        self.attrs = attrs
        self.psize = psize


def _as_rows(m) -> list:
    """A float32 (4, 4) matrix as nested lists of np.float32, for scalar arithmetic."""
    return [[F32(m[r][c]) for c in range(4)] for r in range(4)]


def row_times_matrix(p, m) -> tuple:
    """Contract §2: `out[c] = ((p0·M[0][c] + p1·M[1][c]) + p2·M[2][c]) + p3·M[3][c]`."""
    p0, p1, p2, p3 = p
    return tuple(((p0 * m[0][c] + p1 * m[1][c]) + p2 * m[2][c]) + p3 * m[3][c] for c in range(4))


class VertexStage:
    """Per-draw constants of the vertex stage, and `process(elements) -> Vertex`."""

    def __init__(self, state: StateSnapshot, pretransformed: bool, texcoord_sets: tuple):
        self.pretransformed = pretransformed
        self.texcoord_sets = texcoord_sets
        self.world = _as_rows(state.world[0])
        self.view = _as_rows(state.view)
        self.proj = _as_rows(state.projection)
        rs = state.rs
        self.point_size = F32(state.rsf(D3DRS_POINTSIZE))
        self.point_min = F32(state.rsf(D3DRS_POINTSIZE_MIN))
        self.point_max = min(F32(state.rsf(D3DRS_POINTSIZE_MAX)), MAX_POINT_SIZE)
        # Point scaling needs eye space, which pretransformed vertices do not have: it is
        # applied to transformed vertices only (documented REF/HAL choice).
        self.point_scale = bool(rs[D3DRS_POINTSCALEENABLE]) and not pretransformed
        self.scale_a = F32(state.rsf(D3DRS_POINTSCALE_A))
        self.scale_b = F32(state.rsf(D3DRS_POINTSCALE_B))
        self.scale_c = F32(state.rsf(D3DRS_POINTSCALE_C))
        self.viewport_height = F32(state.viewport[3])

    def process(self, el: dict) -> Vertex:
        """Spec §5 / contract §2 for one decoded vertex (`el` from the input assembler)."""
        if self.pretransformed:
            pos = el.get((D3DDECLUSAGE_POSITIONT, 0), DEFAULT_POSITION)
            eye = None
        else:
            x, y, z, _w = el.get((D3DDECLUSAGE_POSITION, 0), DEFAULT_POSITION)
            p = (x, y, z, _ONE)          # the position's w is ignored (spec §12.7)
            world = row_times_matrix(p, self.world)
            eye = row_times_matrix(world, self.view)
            pos = row_times_matrix(eye, self.proj)
        # Colour outputs are saturated (spec §12.13); the same holds for pretransformed
        # colours, since the FFP colour interpolators carry [0, 1] values (REF/HAL choice).
        diffuse = el.get((D3DDECLUSAGE_COLOR, 0), DEFAULT_DIFFUSE)
        specular = el.get((D3DDECLUSAGE_COLOR, 1), DEFAULT_SPECULAR)
        attrs = [sat(c) for c in diffuse] + [sat(c) for c in specular]
        for s in self.texcoord_sets:
            attrs.extend(el[(D3DDECLUSAGE_TEXCOORD, s)])
        psize_el = el.get((D3DDECLUSAGE_PSIZE, 0))
        return Vertex(pos, attrs, self._point_size(psize_el, eye))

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
