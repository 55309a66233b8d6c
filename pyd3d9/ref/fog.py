"""Fixed-function fog, one vertex or one pixel at a time (spec §5 "Vertex fog", §7 "Fog",
§12.6; pipeline contract §11.4).

`FogSetup(snapshot, pretransformed)` reads the fog states once per draw and says where the
fog factor f of each pixel comes from (`kind`):

- `FOG_NONE`: FOGENABLE is FALSE; nothing is fogged.
- `FOG_TABLE`: FOGTABLEMODE ≠ NONE, per pixel from the depth: `table_factor(z_or_w)` with
  the device z (after depth bias) when `table_uses_w` is False, else the eye w = 1/rhw.
- `FOG_VERTEX`: FOGVERTEXMODE ≠ NONE on transformed vertices: the vertex stage computes
  `vertex_factor(eye_xyz, clip_z)` per vertex and the rasterizer interpolates it like a varying.
- `FOG_SPECULAR_ALPHA`: otherwise (both modes NONE, or pre-transformed vertices with only
  a vertex mode): f is the vertex stage's saturated specular alpha, interpolated.

The pixel stage then calls `apply(rgba, f)` after adding specular: `rgb = f·rgb + (1−f)·FOGCOLOR`.
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DFOG_EXP, D3DFOG_EXP2, D3DFOG_LINEAR, D3DFOG_NONE, D3DRS_FOGCOLOR,
                         D3DRS_FOGDENSITY, D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART,
                         D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE, D3DRS_RANGEFOGENABLE)
from ..state import StateSnapshot
from .arith import sat

__all__ = ["FOG_NONE", "FOG_TABLE", "FOG_VERTEX", "FOG_SPECULAR_ALPHA", "fog_factor", "fog_setup",
           "uses_w_fog", "FogSetup", "apply_fog"]

F32 = np.float32
_ZERO = F32(0.0)
_ONE = F32(1.0)

FOG_NONE = "none"
FOG_TABLE = "table"
FOG_VERTEX = "vertex"
FOG_SPECULAR_ALPHA = "specular_alpha"


def _exp_f32(x):
    """Contract §11.1: numpy's float64 exp on a one-element array, rounded to float32."""
    with np.errstate(all="ignore"):
        return F32(np.exp(np.array([x], dtype=np.float64))[0])


def fog_factor(mode: int, d, start, end, density):
    """The saturated fog factor of distance `d` (spec §7 formulas, contract §11.4).

    LINEAR `(end − d) / (end − start)`, but 0 (fully fogged) when end == start (spec §12.6);
    EXP `exp(−(d·density))`; EXP2 `exp(−((d·density)·(d·density)))`; the products are float32,
    exp is float64 rounded to float32. Any other mode value gives 1 (no fog).
    """
    d, start, end, density = F32(d), F32(start), F32(end), F32(density)
    with np.errstate(all="ignore"):
        if mode == D3DFOG_LINEAR:
            if end == start:
                return _ZERO
            return sat((end - d) / (end - start))
        if mode == D3DFOG_EXP:
            return sat(_exp_f32(-(d * density)))
        if mode == D3DFOG_EXP2:
            t = d * density
            return sat(_exp_f32(-(t * t)))
    return _ONE


def uses_w_fog(projection) -> bool:
    """Spec §12.6: table fog is w-based unless the projection's 4th column is (0, 0, 0, 1)."""
    col = [F32(projection[r][3]) for r in range(4)]
    return not (col[0] == _ZERO and col[1] == _ZERO and col[2] == _ZERO and col[3] == _ONE)


def apply_fog(rgba, f, colour) -> tuple:
    """`rgb_c = sat(f·rgb_c + (1 − f)·fog_c)`, alpha unchanged (contract §11.4)."""
    f = F32(f)
    g = _ONE - f
    out = tuple(sat(f * F32(rgba[c]) + g * colour[c]) for c in range(3))
    return out + (F32(rgba[3]),)


class FogSetup:
    """Per-draw fog constants and the factor functions (see the module docstring)."""

    def __init__(self, state: StateSnapshot, pretransformed: bool):
        rs = state.rs
        self.table_mode = int(rs[D3DRS_FOGTABLEMODE])
        self.vertex_mode = int(rs[D3DRS_FOGVERTEXMODE])
        self.range_fog = bool(rs[D3DRS_RANGEFOGENABLE])
        self.start = F32(state.rsf(D3DRS_FOGSTART))
        self.end = F32(state.rsf(D3DRS_FOGEND))
        self.density = F32(state.rsf(D3DRS_FOGDENSITY))
        c = int(rs[D3DRS_FOGCOLOR])
        self.colour = (F32((c >> 16) & 255) / F32(255), F32((c >> 8) & 255) / F32(255),
                       F32(c & 255) / F32(255))
        self.table_uses_w = uses_w_fog(state.projection)
        # Vertex fog with an orthographic projection (4th column (0, 0, 0, 1)) and no range
        # fog takes the projected z (contract §11.4, as Wine does and tests on Windows).
        self.vertex_uses_clip_z = not self.table_uses_w and not self.range_fog
        if not rs[D3DRS_FOGENABLE]:
            self.kind = FOG_NONE
        elif self.table_mode != D3DFOG_NONE:
            self.kind = FOG_TABLE
        elif self.vertex_mode != D3DFOG_NONE and not pretransformed:
            self.kind = FOG_VERTEX
        else:
            self.kind = FOG_SPECULAR_ALPHA

    def vertex_factor(self, eye, clip_z) -> np.float32:
        """Vertex fog of one transformed vertex from its camera-space (x, y, z) and its clip
        z: the distance is `sqrt((x·x + y·y) + z·z)` with RANGEFOGENABLE, else the clip z
        when the projection is orthographic (`vertex_uses_clip_z`), else `|z|`."""
        x, y, z = F32(eye[0]), F32(eye[1]), F32(eye[2])
        with np.errstate(all="ignore"):
            if self.range_fog:
                d = np.sqrt((x * x + y * y) + z * z)
            elif self.vertex_uses_clip_z:
                d = F32(clip_z)
            else:
                d = abs(z)
        return fog_factor(self.vertex_mode, d, self.start, self.end, self.density)

    def table_factor(self, depth) -> np.float32:
        """Table fog of one pixel: `depth` is the device z (z-fog) or eye w (w-fog)."""
        return fog_factor(self.table_mode, depth, self.start, self.end, self.density)

    def apply(self, rgba, f) -> tuple:
        """Blend one pixel colour towards FOGCOLOR by its fog factor `f`."""
        return apply_fog(rgba, f, self.colour)


def fog_setup(state: StateSnapshot, pretransformed: bool) -> FogSetup:
    """The per-draw fog of `state` (see `FogSetup`); the same call HAL's fog module has."""
    return FogSetup(state, pretransformed)
