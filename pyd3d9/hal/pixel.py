"""The pixel stage for this issue (contract §7): interpolated diffuse (+ specular).

Shading is *lazy*: the output merger asks for the colours of exactly the fragments that
need them (those that survive the depth/stencil tests, or all of them when the alpha test
needs alpha first), so hidden fragments cost nothing here.

A `ShadingSource` holds what a fragment's colour is computed from: the owning primitive's
vertex colours and rhw (perspective-correct weights, contract §5), or the primitive's flat
colours, or (points) the vertex's own colours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .raster import owner_runs
from .vertex import COLOURS, saturate


@dataclass
class ShadingSource:
    """What the colours of a batch of fragments are computed from.

    Per fragment: `owner` (the primitive) and `bary` (k, F) weights (None for points).
    Per primitive: `rows` (P, k), its vertices' rows of the vertex `table` (whose colour
    columns are read), `rhw` (P, k), and `flat` (P, 8) colours replacing interpolation when
    SHADEMODE is FLAT.  Colours are gathered channel-major, ``(channels, fragments)``, so the
    interpolation runs on contiguous rows (about twice as fast as on (fragments, channels)).
    """

    owner: np.ndarray
    bary: np.ndarray | None
    table: np.ndarray
    rows: np.ndarray
    rhw: np.ndarray
    flat: np.ndarray | None

    def __post_init__(self):
        self._per_vertex = {}
        self.rhw_per_vertex = [np.ascontiguousarray(self.rhw[:, i]) for i in range(self.rows.shape[1])]

    def per_vertex(self, columns: int) -> list:
        """The first `columns` colours (diffuse rgba, specular rgba) of each of the k
        vertices, as contiguous ``(columns, P)`` arrays."""
        if columns not in self._per_vertex:
            self._per_vertex[columns] = [
                np.ascontiguousarray(self.table[self.rows[:, i], COLOURS.start:COLOURS.start + columns].T)
                for i in range(self.rows.shape[1])]
        return self._per_vertex[columns]


#: Fragments per run of one primitive from which colours are interpolated run by run, with
#: the primitive's vertex values broadcast rather than gathered for every fragment.
RUN_SHADING_MIN = 1024


def _columns(v: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Columns `idx` of a ``(c, n)`` value array, or the array itself when it is one column
    broadcast over all fragments."""
    return v if v.shape[1] == 1 else v[:, idx]


def interpolate(bary: np.ndarray, rhw: list, values: list) -> np.ndarray:
    """Perspective-correct ``((q0·a0 + q1·a1) + q2·a2) / s`` (contract §5), linear fallback.

    bary (k, n), rhw: k arrays (n,) or (1,), values: k arrays (c, n) or (c, 1) → (c, n);
    k is 2 or 3.  Broadcast operands give the same float32 results as gathered ones.
    """
    k = bary.shape[0]
    with np.errstate(all="ignore"):
        q = [bary[i] * rhw[i] for i in range(k)]
        s = q[0] + q[1]
        num = q[0] * values[0] + q[1] * values[1]
        if k == 3:
            s = s + q[2]
            num = num + q[2] * values[2]
        out = num / s
        bad = np.flatnonzero(~((s != 0) & np.isfinite(s)))
        if bad.size:
            lin = bary[0, bad] * _columns(values[0], bad) + bary[1, bad] * _columns(values[1], bad)
            if k == 3:
                lin = lin + bary[2, bad] * _columns(values[2], bad)
            out[:, bad] = lin
    return out


def fragment_colours(src: ShadingSource, sel, columns: int) -> np.ndarray:
    """The first `columns` of (diffuse rgba, specular rgba) of fragments `sel`, as (c, n)."""
    owner = src.owner[sel]                 # `sel` may be slice(None): then a free view
    if src.flat is not None:
        return np.ascontiguousarray(src.flat[owner, :columns].T)
    per_vertex = src.per_vertex(columns)
    if src.bary is None:
        return np.take(per_vertex[0], owner, axis=1)
    bary = src.bary[:, sel]
    plan = owner_runs(owner, RUN_SHADING_MIN)
    if plan is not None and plan[0] == "long":
        runs = plan[1]
        out = np.empty((columns, owner.shape[0]), dtype=np.float32)
        for a, b in zip(runs[:-1], runs[1:]):
            p = int(owner[a])
            out[:, a:b] = interpolate(bary[:, a:b], [r[p:p + 1] for r in src.rhw_per_vertex],
                                      [v[:, p:p + 1] for v in per_vertex])
        return out
    if plan is None:
        values = [np.take(v, owner, axis=1) for v in per_vertex]
        rhw = [r[owner] for r in src.rhw_per_vertex]
    else:
        _, first, length = plan
        values = [np.repeat(v[:, first], length, axis=1) for v in per_vertex]
        rhw = [np.repeat(r[first], length) for r in src.rhw_per_vertex]
    return interpolate(bary, rhw, values)


def shade(src: ShadingSource, sel, specular: bool) -> np.ndarray:
    """The pixel colour (n, 4) of fragments `sel`: diffuse, ``rgb = sat(rgb + spec.rgb)``.

    The result is the transposed view of a channel-major array (each channel contiguous).
    """
    c = fragment_colours(src, sel, 8 if specular else 4)
    rgba = c[0:4]
    if specular:
        with np.errstate(all="ignore"):
            rgba[0:3] = saturate(rgba[0:3] + c[4:7])
    return rgba.T
