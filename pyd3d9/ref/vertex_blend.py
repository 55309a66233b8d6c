"""Vertex blending and tweening: object space to camera space, one vertex at a time
(spec §5 "Vertex blending", D3D9 "Geometry Blending", "Indexed Vertex Blending" and
"Vertex Tweening"; pipeline contract §11.5).

`blend = vertex_blend_setup(snapshot)` once per draw, then per vertex

    eye, eye_normal = blend(position, normal, weights, indices, position1, normal1)

gives the camera-space position (x, y, z, w) — the vertex stage multiplies it by the
projection — and the camera-space normal (not normalised; lighting does that under
D3DRS_NORMALIZENORMALS), or None when `normal` is None.

Blending is done in world space, `p_world = Σ w_k·(p·World_k)`, then `p_world·View`, so a
single matrix of weight 1 is exactly the unblended transform `((p·World)·View)` of
contract §2; normals are blended with each matrix's own normal matrix,
`Σ w_k·(n·NM(World_k·View))` (contract §11.1's `normal_matrix`).
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DRS_INDEXEDVERTEXBLENDENABLE, D3DRS_TWEENFACTOR, D3DRS_VERTEXBLEND,
                         D3DVBF_0WEIGHTS, D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS, D3DVBF_3WEIGHTS,
                         D3DVBF_TWEENING)
from ..state import StateSnapshot
from .lighting import normal_matrix, transform_normal

__all__ = ["blend_indices", "camera_position", "VertexBlendSetup", "vertex_blend_setup"]

F32 = np.float32
_ONE = F32(1.0)


def _rows(m) -> list:
    return [[F32(m[r][c]) for c in range(4)] for r in range(4)]


def _row_times_matrix(p, m) -> tuple:
    """Contract §2: `out[c] = ((p0·M[0][c] + p1·M[1][c]) + p2·M[2][c]) + p3·M[3][c]`."""
    p0, p1, p2, p3 = p
    return tuple(((p0 * m[0][c] + p1 * m[1][c]) + p2 * m[2][c]) + p3 * m[3][c] for c in range(4))


def blend_indices(values, d3dcolor: bool) -> tuple:
    """Four matrix indices from a decoded BLENDINDICES element (contract §11.5).

    UBYTE4 decodes to the byte values themselves: index = the value. D3DCOLOR (and
    D3DFVF_LASTBETA_D3DCOLOR) decodes to bytes / 255 in (R, G, B, A) order: index =
    `trunc(c·255 + 0.5)` (float32). NaN gives 0; indices are clamped to 0..255.
    """
    out = []
    for c in values[:4]:
        c = F32(c)
        v = c * F32(255) + F32(0.5) if d3dcolor else c
        if v != v:
            v = F32(0.0)
        v = min(max(v, F32(-1.0)), F32(256.0))
        out.append(min(max(int(v), 0), 255))
    while len(out) < 4:
        out.append(0)
    return tuple(out)


def camera_position(eye) -> tuple:
    """The camera-space position lighting and vertex fog use: `(ex/ew, ey/ew, ez/ew)` of
    the eye 4-vector (contract §11.1; exact when ew = 1, the affine case). A zero w gives
    non-finite values, which lighting and fog turn into defined colours."""
    with np.errstate(all="ignore"):
        w = F32(eye[3])
        return (F32(eye[0]) / w, F32(eye[1]) / w, F32(eye[2]) / w)


class VertexBlendSetup:
    """Per-draw blending constants; calling it transforms one vertex (module docstring)."""

    def __init__(self, state: StateSnapshot):
        rs = state.rs
        mode = int(rs[D3DRS_VERTEXBLEND])
        self.indexed = bool(rs[D3DRS_INDEXEDVERTEXBLENDENABLE])
        self.tween = mode == D3DVBF_TWEENING
        self.tween_factor = F32(state.rsf(D3DRS_TWEENFACTOR))
        if mode in (D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS, D3DVBF_3WEIGHTS):
            self.weights = mode                     # n weights blend n + 1 matrices
        else:
            self.weights = 0                        # DISABLE, 0WEIGHTS, TWEENING, unknown
        # DISABLE (and unknown values, and tweening) use WORLDMATRIX(0) whatever the
        # indexed state says; 0WEIGHTS uses the vertex's first index when indexed.
        self.index_single = self.indexed and mode == D3DVBF_0WEIGHTS
        self.view = _rows(state.view)
        self._world = state.world
        self._view_raw = state.view
        self._rows = {}
        self._normal = {}

    def world(self, i: int) -> list:
        if i not in self._rows:
            self._rows[i] = _rows(self._world[i])
        return self._rows[i]

    def normal_matrix(self, i: int) -> list:
        if i not in self._normal:
            self._normal[i] = normal_matrix(self._world[i], self._view_raw)
        return self._normal[i]

    def matrices_and_weights(self, weights, indices) -> tuple:
        """(world matrix indices, float32 weights) for one vertex (contract §11.5)."""
        n = self.weights
        if n == 0:
            first = indices[0] if self.index_single and indices is not None else 0
            return (int(first),), None
        ws = [F32(weights[k]) if weights is not None else F32(0.0) for k in range(n)]
        s = ws[0]
        for k in range(1, n):
            s = s + ws[k]
        ws.append(_ONE - s)
        if self.indexed and indices is not None:
            mats = tuple(int(indices[k]) for k in range(n + 1))
        else:
            mats = tuple(range(n + 1))
        return mats, ws

    def __call__(self, position, normal=None, weights=None, indices=None, position1=None,
                 normal1=None) -> tuple:
        """`(position (3,), normal (3,) or None, weights (≥ n,) or None, indices (4,) ints
        or None, position1 (3,) or None, normal1 (3,) or None) -> (eye (4,), normal (3,) or None)`.

        `weights` are the decoded BLENDWEIGHT components (None reads as zeros, so the last
        weight is 1); `indices` come from `blend_indices` (None means 0, 1, 2, 3).
        `position1` / `normal1` are POSITION1 / NORMAL1 for tweening (None: no tween).
        """
        with np.errstate(all="ignore"):
            p = tuple(F32(c) for c in position[:3])
            n = tuple(F32(c) for c in normal[:3]) if normal is not None else None
            if self.tween:
                t = self.tween_factor
                u = _ONE - t
                if position1 is not None:
                    p = tuple(p[c] * u + F32(position1[c]) * t for c in range(3))
                if n is not None and normal1 is not None:
                    n = tuple(n[c] * u + F32(normal1[c]) * t for c in range(3))
            p4 = p + (_ONE,)
            mats, ws = self.matrices_and_weights(weights, indices)
            if ws is None:
                world = _row_times_matrix(p4, self.world(mats[0]))
                eye_n = transform_normal(n, self.normal_matrix(mats[0])) if n is not None else None
            else:
                world = None
                eye_n = None
                for m, w in zip(mats, ws):
                    q = _row_times_matrix(p4, self.world(m))
                    term = tuple(w * q[c] for c in range(4))
                    world = term if world is None else tuple(world[c] + term[c] for c in range(4))
                    if n is not None:
                        r = transform_normal(n, self.normal_matrix(m))
                        nt = tuple(w * r[c] for c in range(3))
                        eye_n = nt if eye_n is None else tuple(eye_n[c] + nt[c] for c in range(3))
            eye = _row_times_matrix(world, self.view)
        return eye, eye_n


def vertex_blend_setup(state: StateSnapshot) -> VertexBlendSetup:
    """The per-draw object-to-camera transform of `state` (see `VertexBlendSetup`)."""
    return VertexBlendSetup(state)
