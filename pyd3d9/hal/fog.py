"""Fixed-function fog for whole columns of vertices or pixels (spec §5 "Vertex fog", §7
"Fog", §12.6; pipeline contract §11.4).

`fog_setup(snapshot, pretransformed)` returns a `HalFog` whose `kind` says where the factor
comes from (`"none"`, `"table"`, `"vertex"`, `"specular_alpha"`, as REF names them):
`vertex_factors(eye (N,3), clip_z (N,))` for the vertex stage, `table_factors(depth (N,))` for the pixel
stage (`table_uses_w`: depth is eye w, else device z), and `apply(rgba (N,4), f (N,))`.
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DFOG_EXP, D3DFOG_EXP2, D3DFOG_LINEAR, D3DFOG_NONE, D3DRS_FOGCOLOR,
                         D3DRS_FOGDENSITY, D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART,
                         D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE, D3DRS_RANGEFOGENABLE)
from ..state import StateSnapshot
from .arith import saturate

__all__ = ["fog_factors", "uses_w_fog", "HalFog", "fog_setup", "apply_fog"]

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)


def _exp_f32(x: np.ndarray) -> np.ndarray:
    return np.exp(np.ascontiguousarray(x, dtype=np.float64)).astype(np.float32)


def fog_factors(mode: int, d: np.ndarray, start, end, density) -> np.ndarray:
    """Saturated fog factors of the float32 distances `d` (contract §11.4 formulas)."""
    d = np.asarray(d, dtype=np.float32)
    start, end, density = np.float32(start), np.float32(end), np.float32(density)
    with np.errstate(all="ignore"):
        if mode == D3DFOG_LINEAR:
            if end == start:
                return np.zeros(d.shape, dtype=np.float32)
            return saturate((end - d) / (end - start))
        if mode == D3DFOG_EXP:
            return saturate(_exp_f32(-(d * density)))
        if mode == D3DFOG_EXP2:
            t = d * density
            return saturate(_exp_f32(-(t * t)))
    return np.ones(d.shape, dtype=np.float32)


def uses_w_fog(projection) -> bool:
    """W-fog unless the projection's 4th column is exactly (0, 0, 0, 1) (spec §12.6)."""
    col = np.asarray(projection, dtype=np.float32)[:, 3]
    return not (col[0] == 0 and col[1] == 0 and col[2] == 0 and col[3] == 1)


def apply_fog(rgba: np.ndarray, f: np.ndarray, colour: np.ndarray) -> np.ndarray:
    """Rows of `rgba` blended to `colour` by `f`: `sat(f·c + (1 − f)·fog)`; alpha kept."""
    rgba = np.asarray(rgba, dtype=np.float32)
    f = np.asarray(f, dtype=np.float32)
    g = _F1 - f
    out = rgba.copy()
    for c in range(3):
        out[:, c] = saturate(f * rgba[:, c] + g * colour[c])
    return out


class HalFog:
    """Per-draw fog constants and vectorised factor functions."""

    def __init__(self, state: StateSnapshot, pretransformed: bool):
        rs = state.rs
        self.table_mode = int(rs[D3DRS_FOGTABLEMODE])
        self.vertex_mode = int(rs[D3DRS_FOGVERTEXMODE])
        self.range_fog = bool(rs[D3DRS_RANGEFOGENABLE])
        self.start = np.float32(state.rsf(D3DRS_FOGSTART))
        self.end = np.float32(state.rsf(D3DRS_FOGEND))
        self.density = np.float32(state.rsf(D3DRS_FOGDENSITY))
        c = int(rs[D3DRS_FOGCOLOR])
        self.colour = np.array([(c >> 16) & 255, (c >> 8) & 255, c & 255],
                               dtype=np.float32) / np.float32(255)
        self.table_uses_w = uses_w_fog(state.projection)
        self.vertex_uses_clip_z = not self.table_uses_w and not self.range_fog
        if not rs[D3DRS_FOGENABLE]:
            self.kind = "none"
        elif self.table_mode != D3DFOG_NONE:
            self.kind = "table"
        elif self.vertex_mode != D3DFOG_NONE and not pretransformed:
            self.kind = "vertex"
        else:
            self.kind = "specular_alpha"

    def vertex_factors(self, eye: np.ndarray, clip_z: np.ndarray) -> np.ndarray:
        """Per-vertex fog from camera-space positions ``(N, 3)`` and clip z ``(N,)``: the
        range with RANGEFOGENABLE, else clip z for an orthographic projection, else |z|."""
        eye = np.asarray(eye, dtype=np.float32)
        with np.errstate(all="ignore"):
            if self.range_fog:
                x, y, z = eye[:, 0], eye[:, 1], eye[:, 2]
                d = np.sqrt((x * x + y * y) + z * z)
            elif self.vertex_uses_clip_z:
                d = np.asarray(clip_z, dtype=np.float32)
            else:
                d = np.abs(eye[:, 2])
        return fog_factors(self.vertex_mode, d, self.start, self.end, self.density)

    def table_factors(self, depth: np.ndarray) -> np.ndarray:
        """Per-pixel table fog from device z or eye w (``(N,)`` float32)."""
        return fog_factors(self.table_mode, depth, self.start, self.end, self.density)

    def apply(self, rgba: np.ndarray, f: np.ndarray) -> np.ndarray:
        """Blend pixel colours ``(N, 4)`` to FOGCOLOR by their factors ``(N,)``."""
        return apply_fog(rgba, f, self.colour)


def fog_setup(state: StateSnapshot, pretransformed: bool) -> HalFog:
    """The per-draw fog of `state` (see `HalFog`)."""
    return HalFog(state, pretransformed)
