"""Vertex blending and tweening for all vertices of a draw (pipeline contract §11.5).

`blend = vertex_blend_setup(snapshot)`, then
`eye (N,4), normals (N,3) or None = blend(positions (N,3), normals, weights, indices,
positions1, normals1)`. Blending is in world space, `Σ w_k·(p·World_k)`, then `·View`, so a
single weight-1 matrix is exactly contract §2's `(p·World)·View`; normals use each matrix's
own normal matrix (`lighting.normal_matrix(World_k, View)`). Indexed blending gathers one
matrix per vertex per weight; products are written out term by term, never ``@``.
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DRS_INDEXEDVERTEXBLENDENABLE, D3DRS_TWEENFACTOR, D3DRS_VERTEXBLEND,
                         D3DVBF_0WEIGHTS, D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS, D3DVBF_3WEIGHTS,
                         D3DVBF_TWEENING)
from ..state import StateSnapshot
from .lighting import normal_matrix

__all__ = ["blend_indices", "camera_position", "HalVertexBlend", "vertex_blend_setup"]

_F1 = np.float32(1.0)


def blend_indices(values: np.ndarray, d3dcolor: bool) -> np.ndarray:
    """``(N, 4)`` int matrix indices from decoded BLENDINDICES (contract §11.5): UBYTE4 values
    as they are, D3DCOLOR `trunc(c·255 + 0.5)`; NaN → 0; clamped to 0..255."""
    v = np.asarray(values, dtype=np.float32)
    if v.shape[1] < 4:
        v = np.concatenate([v, np.zeros((v.shape[0], 4 - v.shape[1]), np.float32)], axis=1)
    v = v[:, :4]
    with np.errstate(all="ignore"):
        if d3dcolor:
            v = v * np.float32(255) + np.float32(0.5)
        v = np.where(np.isnan(v), np.float32(0), v)
        v = np.clip(v, np.float32(-1), np.float32(256))
    return np.clip(np.trunc(v).astype(np.int64), 0, 255)


def _rows_times(p: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``(N, 4)`` rows times one ``(4, 4)`` matrix or ``(N, 4, 4)`` per-row matrices."""
    out = np.empty((p.shape[0], 4), dtype=np.float32)
    if m.ndim == 2:
        for c in range(4):
            out[:, c] = ((p[:, 0] * m[0, c] + p[:, 1] * m[1, c]) + p[:, 2] * m[2, c]) + p[:, 3] * m[3, c]
    else:
        for c in range(4):
            out[:, c] = (((p[:, 0] * m[:, 0, c] + p[:, 1] * m[:, 1, c]) + p[:, 2] * m[:, 2, c])
                         + p[:, 3] * m[:, 3, c])
    return out


def _normals_times(n: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``(N, 3)`` normals times a ``(3, 3)`` or per-row ``(N, 3, 3)`` normal matrix."""
    out = np.empty((n.shape[0], 3), dtype=np.float32)
    if m.ndim == 2:
        for c in range(3):
            out[:, c] = (n[:, 0] * m[0, c] + n[:, 1] * m[1, c]) + n[:, 2] * m[2, c]
    else:
        for c in range(3):
            out[:, c] = (n[:, 0] * m[:, 0, c] + n[:, 1] * m[:, 1, c]) + n[:, 2] * m[:, 2, c]
    return out


def camera_position(eye: np.ndarray) -> np.ndarray:
    """``(N, 3)`` camera-space positions for lighting and fog: eye x, y, z divided by eye w
    (contract §11.1; exact for affine matrices, where w = 1)."""
    eye = np.asarray(eye, dtype=np.float32)
    out = np.empty((eye.shape[0], 3), dtype=np.float32)
    with np.errstate(all="ignore"):
        for c in range(3):
            out[:, c] = eye[:, c] / eye[:, 3]
    return out


class HalVertexBlend:
    """Per-draw blending state; calling it transforms a whole column of vertices."""

    def __init__(self, state: StateSnapshot):
        rs = state.rs
        mode = int(rs[D3DRS_VERTEXBLEND])
        self.indexed = bool(rs[D3DRS_INDEXEDVERTEXBLENDENABLE])
        self.tween = mode == D3DVBF_TWEENING
        self.tween_factor = np.float32(state.rsf(D3DRS_TWEENFACTOR))
        self.count = mode if mode in (D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS, D3DVBF_3WEIGHTS) else 0
        self.index_single = self.indexed and mode == D3DVBF_0WEIGHTS
        self.worlds = np.asarray(state.world, dtype=np.float32)
        self.view = np.asarray(state.view, dtype=np.float32)
        self._nm = {}

    def _normal_matrix(self, i: int) -> np.ndarray:
        if i not in self._nm:
            self._nm[i] = normal_matrix(self.worlds[i], self.view)
        return self._nm[i]

    def _normal_matrices(self, idx: np.ndarray) -> np.ndarray:
        table = np.empty((256, 3, 3), dtype=np.float32)
        for i in np.unique(idx):
            table[int(i)] = self._normal_matrix(int(i))
        return table[idx]

    def __call__(self, position, normal=None, weights=None, indices=None, position1=None,
                 normal1=None) -> tuple:
        """Transform ``(N, 3)`` positions (and normals) to camera space; see the module doc.

        `weights` ``(N, ≥n)`` float32 or None (zeros), `indices` ``(N, 4)`` ints from
        `blend_indices` or None (0, 1, 2, 3), `position1` / `normal1` for tweening or None.
        """
        p3 = np.asarray(position, dtype=np.float32)[:, :3]
        n_rows = p3.shape[0]
        nrm = np.asarray(normal, dtype=np.float32)[:, :3] if normal is not None else None
        with np.errstate(all="ignore"):
            if self.tween:
                t = self.tween_factor
                u = _F1 - t
                if position1 is not None:
                    p3 = p3 * u + np.asarray(position1, dtype=np.float32)[:, :3] * t
                if nrm is not None and normal1 is not None:
                    nrm = nrm * u + np.asarray(normal1, dtype=np.float32)[:, :3] * t
            p = np.empty((n_rows, 4), dtype=np.float32)
            p[:, :3] = p3
            p[:, 3] = _F1
            k_count = self.count
            if k_count == 0:
                if self.index_single and indices is not None:
                    idx = np.asarray(indices)[:, 0]
                    world = _rows_times(p, self.worlds[idx])
                    eye_n = _normals_times(nrm, self._normal_matrices(idx)) if nrm is not None else None
                else:
                    world = _rows_times(p, self.worlds[0])
                    eye_n = _normals_times(nrm, self._normal_matrix(0)) if nrm is not None else None
            else:
                if weights is None:
                    w_in = np.zeros((n_rows, k_count), dtype=np.float32)
                else:
                    w_in = np.asarray(weights, dtype=np.float32)
                ws = [w_in[:, k] for k in range(k_count)]
                s = ws[0]
                for k in range(1, k_count):
                    s = s + ws[k]
                ws.append(_F1 - s)
                world = None
                eye_n = None
                for k in range(k_count + 1):
                    if self.indexed and indices is not None:
                        idx = np.asarray(indices)[:, k]
                        m = self.worlds[idx]
                        nm = self._normal_matrices(idx) if nrm is not None else None
                    else:
                        m = self.worlds[k]
                        nm = self._normal_matrix(k) if nrm is not None else None
                    term = _rows_times(p, m) * ws[k][:, None]
                    world = term if world is None else world + term
                    if nrm is not None:
                        nt = _normals_times(nrm, nm) * ws[k][:, None]
                        eye_n = nt if eye_n is None else eye_n + nt
            eye = _rows_times(world, self.view)
        return eye, eye_n


def vertex_blend_setup(state: StateSnapshot) -> HalVertexBlend:
    """The per-draw object-to-camera transform of `state` (see `HalVertexBlend`)."""
    return HalVertexBlend(state)
