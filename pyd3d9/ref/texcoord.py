"""Texture coordinates of the fixed-function vertex side, one vertex at a time (pipeline
contract §14), and D3DRS_WRAPn on one primitive.

For each stage of the draw's `texcoord_plan` (`pyd3d9.varyings`) the vertex stage asks this
module for the floats of (`TEXCOORD`, stage): the stage's source 4-vector — the set
TEXCOORDINDEX names, extended with 1 then 0s, or a camera-space normal, position,
reflection vector or sphere-map coordinate — times the stage's texture matrix when its
TEXTURETRANSFORMFLAGS COUNT is 2 … 4, cut to the varying's component count. The
D3DTTFF_PROJECTED division is the pixel stage's (contract §13).

`wrap_primitive` is the cylindrical wrap of contract §14: a primitive's vertices are
adjusted against vertex 0 before clipping, so clip vertices and fan pieces interpolate the
shorter way round.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import (D3DDECLUSAGE_TEXCOORD, D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS,
                         D3DTSS_TCI_CAMERASPACENORMAL, D3DTSS_TCI_CAMERASPACEPOSITION,
                         D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, D3DTSS_TCI_PASSTHRU,
                         D3DTSS_TCI_SPHEREMAP)
from ..state import StateSnapshot
from .lighting import normalize3

F32 = np.float32
_ZERO = F32(0.0)
_HALF = F32(0.5)
_ONE = F32(1.0)
_TWO = F32(2.0)
_ZEROS = (_ZERO, _ZERO, _ZERO, _ZERO)
_NEEDS_NORMAL = (D3DTSS_TCI_CAMERASPACENORMAL, D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR,
                 D3DTSS_TCI_SPHEREMAP)


def _row_times_matrix(t, m) -> tuple:
    t0, t1, t2, t3 = t
    return tuple(((t0 * m[r0] + t1 * m[r1]) + t2 * m[r2]) + t3 * m[r3]
                 for r0, r1, r2, r3 in ((0, 4, 8, 12), (1, 5, 9, 13), (2, 6, 10, 14), (3, 7, 11, 15)))


def extend(values, k: int) -> tuple:
    """A set of k floats as the 4-vector the transform takes: the first k decoded values,
    then 1, then 0s (k = 4: the decoded vector as it is)."""
    if k >= 4:
        return tuple(F32(c) for c in values[:4])
    return tuple(F32(c) for c in values[:k]) + (_ONE,) + (_ZERO,) * (3 - k)


def reflection(n, e) -> tuple:
    """`R = 2(N·E)N − E`: `d = (Nx·Ex + Ny·Ey) + Nz·Ez`, `h = d + d`, `R_c = h·N_c − E_c`."""
    d = (n[0] * e[0] + n[1] * e[1]) + n[2] * e[2]
    h = d + d
    return tuple(h * n[c] - e[c] for c in range(3))


def sphere_map(r) -> tuple:
    """`m = sqrt((Rx·Rx + Ry·Ry) + q·q)·2` with `q = Rz − 1`; `(Rx/m + ½, Ry/m + ½, 0, 1)`."""
    q = r[2] - _ONE
    m = np.sqrt((r[0] * r[0] + r[1] * r[1]) + q * q) * _TWO
    return (r[0] / m + _HALF, r[1] / m + _HALF, _ZERO, _ONE)


class TexcoordStage:
    """Per-draw constants of the texture coordinates (`plan`: the draw's `TexcoordSource`s).

    `needs_eye` / `needs_normal` tell the vertex stage to compute the camera-space position
    and normal (contract §11) for texcoord generation even when nothing else needs them.
    """

    def __init__(self, state: StateSnapshot, plan: tuple):
        self.plan = plan
        self.needs_eye = any(t.mode != D3DTSS_TCI_PASSTHRU for t in plan)
        self.needs_normal = any(t.mode in _NEEDS_NORMAL for t in plan)
        rs = state.rs
        self.normalize = bool(rs[D3DRS_NORMALIZENORMALS])
        self.local_viewer = bool(rs[D3DRS_LOCALVIEWER])
        self.matrices = {t.stage: [F32(v) for v in np.asarray(state.texture_transforms[t.stage],
                                                               dtype=F32).reshape(16)]
                         for t in plan if t.count}

    def __call__(self, el: dict, cam, n_cam) -> dict:
        """{stage: its varying's floats} for one vertex: `el` the decoded elements, `cam`
        the camera-space position V (None unless `needs_eye`), `n_cam` the camera-space
        normal as transformed (None without a NORMAL0)."""
        with np.errstate(all="ignore"):
            return {t.stage: self._coordinate(t, el, cam, n_cam) for t in self.plan}

    def _coordinate(self, t, el, cam, n_cam) -> tuple:
        if t.mode == D3DTSS_TCI_PASSTHRU:
            src = extend(el.get((D3DDECLUSAGE_TEXCOORD, t.set), _ZEROS), t.k)
        elif t.mode == D3DTSS_TCI_CAMERASPACEPOSITION:
            src = (F32(cam[0]), F32(cam[1]), F32(cam[2]), _ONE)
        else:
            n = self._normal(n_cam)
            if t.mode == D3DTSS_TCI_CAMERASPACENORMAL:
                src = n + (_ONE,)
            else:
                v = tuple(F32(c) for c in cam)
                e = normalize3((-v[0], -v[1], -v[2])) if self.local_viewer \
                    else (_ZERO, _ZERO, F32(-1.0))
                r = reflection(n, e)
                src = r + (_ONE,) if t.mode == D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR \
                    else sphere_map(r)
        if t.count:
            return _row_times_matrix(src, self.matrices[t.stage])[:t.count]
        return src[:t.components]

    def _normal(self, n_cam) -> tuple:
        if n_cam is None:
            return (_ZERO, _ZERO, _ZERO)
        n = tuple(F32(c) for c in n_cam)
        return normalize3(n) if self.normalize else n


def _wrapped(a, a0):
    """Contract §14: `a` moved by whole units to within ½ of the reference `a0`."""
    d = a - a0
    if not math.isfinite(float(d)):
        return a
    if d > _HALF:
        return a - F32(math.ceil(float(d - _HALF)))
    if d < -_HALF:
        return a - F32(math.floor(float(d + _HALF)))
    return a


def wrap_primitive(verts: list, columns: tuple) -> list:
    """The primitive's vertices with the wrapped `columns` (`varyings.wrap_columns`)
    adjusted against vertex 0 (copies: the shared vertices stay as they are)."""
    first = verts[0]
    out = [first]
    for v in verts[1:]:
        v = list(v)
        for c in columns:
            v[c] = _wrapped(v[c], first[c])
        out.append(v)
    return out
