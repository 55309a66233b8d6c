"""Texture coordinates of the fixed-function vertex side for all vertices of a draw
(pipeline contract §14), and D3DRS_WRAPn on all primitives at once.

`build_texcoords(plan)` is built once per pipeline from the key's texture-coordinate
sub-key (the draw's `texcoord_plan`, `pyd3d9.varyings`): it returns the function the
vertex stage calls with the decoded elements, the camera-space positions and normals,
giving each stage's varying as a float32 ``(n, components)`` array. Only the steps the plan
names exist in it; the texture matrices and NORMALIZENORMALS / LOCALVIEWER are read per draw.
The arithmetic is REF's (`pyd3d9.ref.texcoord`) on whole columns, in the same order.

`wrap_primitives` gives every primitive its own copy of its vertices with the wrapped
columns adjusted against vertex 0, before clipping (contract §14).
"""

from __future__ import annotations

import numpy as np

from ..constants import (D3DDECLUSAGE_TEXCOORD, D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS,
                         D3DTSS_TCI_CAMERASPACENORMAL, D3DTSS_TCI_CAMERASPACEPOSITION,
                         D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, D3DTSS_TCI_PASSTHRU,
                         D3DTSS_TCI_SPHEREMAP)
from .lighting import normalize_rows

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)
_HALF = np.float32(0.5)
_NEEDS_NORMAL = (D3DTSS_TCI_CAMERASPACENORMAL, D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR,
                 D3DTSS_TCI_SPHEREMAP)


def needs(plan: tuple) -> tuple:
    """(camera-space position needed, camera-space normal needed) for `plan`."""
    return (any(t.mode != D3DTSS_TCI_PASSTHRU for t in plan),
            any(t.mode in _NEEDS_NORMAL for t in plan))


def _extend(values: np.ndarray, k: int, n: int) -> list:
    """Columns of the source 4-vector of a k-float set: its k values, then 1, then 0s."""
    if values is None:
        return [np.zeros(n, np.float32)] * 4
    cols = [values[:, c] for c in range(min(k, 4))]
    if k < 4:
        cols.append(np.full(n, _F1))
        cols += [np.zeros(n, np.float32)] * (3 - k)
    return cols


def _reflection(nrm: tuple, eye: tuple) -> tuple:
    """`d = (Nx·Ex + Ny·Ey) + Nz·Ez`, `h = d + d`, `R_c = h·N_c − E_c` (column-wise)."""
    d = (nrm[0] * eye[0] + nrm[1] * eye[1]) + nrm[2] * eye[2]
    h = d + d
    return tuple(h * nrm[c] - eye[c] for c in range(3))


def _sphere_map(r: tuple, n: int) -> list:
    q = r[2] - _F1
    m = np.sqrt((r[0] * r[0] + r[1] * r[1]) + q * q) * np.float32(2.0)
    return [r[0] / m + _HALF, r[1] / m + _HALF, np.zeros(n, np.float32), np.full(n, _F1)]


def build_texcoords(plan: tuple):
    """The texture-coordinate step for `plan`: ``(snapshot, attrs, n, cam, n_cam) ->
    {stage: (n, components) float32}`` — `attrs` the decoded ``(n, 4)`` elements, `cam` the
    ``(n, 3)`` camera-space positions (None unless a stage generates), `n_cam` the
    ``(n, 3)`` camera-space normals as transformed (None without a NORMAL0)."""
    want_normal = needs(plan)[1]

    def texcoords(snapshot, attrs: dict, n: int, cam, n_cam) -> dict:
        rs = snapshot.rs
        with np.errstate(all="ignore"):
            nrm = eye = None
            if want_normal:
                if n_cam is None:
                    nrm = (np.zeros(n, np.float32),) * 3
                else:
                    rows = np.asarray(n_cam, dtype=np.float32)
                    if rs[D3DRS_NORMALIZENORMALS]:
                        rows = normalize_rows(rows)
                    nrm = tuple(rows[:, c] for c in range(3))
                if rs[D3DRS_LOCALVIEWER]:
                    e = normalize_rows(-np.asarray(cam, dtype=np.float32))
                    eye = tuple(e[:, c] for c in range(3))
                else:
                    eye = (_F0, _F0, np.float32(-1.0))
            out = {}
            for t in plan:
                if t.mode == D3DTSS_TCI_PASSTHRU and not t.count and t.components <= t.k:
                    values = attrs.get((D3DDECLUSAGE_TEXCOORD, t.set))     # the set as declared
                    out[t.stage] = np.zeros((n, t.components), np.float32) if values is None \
                        else values[:, :t.components]
                    continue
                if t.mode == D3DTSS_TCI_PASSTHRU:
                    src = _extend(attrs.get((D3DDECLUSAGE_TEXCOORD, t.set)), t.k, n)
                elif t.mode == D3DTSS_TCI_CAMERASPACEPOSITION:
                    src = [cam[:, 0], cam[:, 1], cam[:, 2], np.full(n, _F1)]
                elif t.mode == D3DTSS_TCI_CAMERASPACENORMAL:
                    src = list(nrm) + [np.full(n, _F1)]
                else:
                    r = _reflection(nrm, eye)
                    src = list(r) + [np.full(n, _F1)] \
                        if t.mode == D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR else _sphere_map(r, n)
                coords = np.empty((n, t.components), dtype=np.float32)
                if t.count:
                    m = np.asarray(snapshot.texture_transforms[t.stage], dtype=np.float32)
                    for c in range(t.count):
                        coords[:, c] = ((src[0] * m[0, c] + src[1] * m[1, c]) + src[2] * m[2, c]) \
                            + src[3] * m[3, c]
                else:
                    for c in range(t.components):
                        coords[:, c] = src[c]
                out[t.stage] = coords
        return out
    return texcoords


def wrap_primitives(table: np.ndarray, prims: np.ndarray, columns: tuple) -> tuple:
    """(table, prims) with one row per primitive vertex, the wrapped `columns` of vertices
    1… moved by whole units to within ½ of vertex 0 (contract §14: `d = a − a0`; finite
    `d > ½` subtracts `ceil(d − ½)`, finite `d < −½` subtracts `floor(d + ½)`)."""
    count, k = prims.shape
    if k < 2 or count == 0:
        return table, prims
    rows = table[prims.reshape(-1)].reshape(count, k, table.shape[1])
    cols = list(columns)
    with np.errstate(all="ignore"):
        ref = rows[:, 0:1, cols]
        a = rows[:, 1:, cols]
        d = a - ref
        finite = np.isfinite(d)
        a = np.where(finite & (d > _HALF), a - np.ceil(d - _HALF),
                     np.where(finite & (d < -_HALF), a - np.floor(d + _HALF), a))
    rows[:, 1:, cols] = a
    return rows.reshape(count * k, table.shape[1]), np.arange(count * k, dtype=np.int64).reshape(count, k)
