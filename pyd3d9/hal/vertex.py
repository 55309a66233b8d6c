"""The fixed-function vertex stage without lighting, for all vertices at once (contract §2).

Output is one float32 table ``(N, VERTEX_COLUMNS)`` per draw, whose columns every later
stage (clipper, rasterizer, pixel stage) indexes by the names below.  Clipping interpolates
whole rows, so "every attribute" of contract §3 is simply every column.

Matrix products are written out column by column in the contract's order
``((p0·M0c + p1·M1c) + p2·M2c) + p3·M3c`` — never ``@``/``np.dot``, whose BLAS summation
order differs and would break bit-exact agreement with REF.

Decisions (reported to the lead):
  - LIGHTING is outside this issue: the vertex colours are used whatever D3DRS_LIGHTING says.
  - Colours are saturated for pretransformed vertices too (the FFP colour outputs are
    saturated, spec §12.13, and XYZRHW data still flows through the FFP colour path).
  - Point scale (spec §5) in float32: ``De = sqrt((ex·ex + ey·ey) + ez·ez)``,
    ``Ss = (Vh·Si)·sqrt(1 / ((A + B·De) + C·(De·De)))``; pretransformed points are never
    scaled (they have no eye space).  The clamp is ``min(max(S, MIN), min(MAX, caps))``.
"""

from __future__ import annotations

import numpy as np

from .. import state as st

X, Y, Z, W = 0, 1, 2, 3
DIFFUSE = slice(4, 8)
SPECULAR = slice(8, 12)
PSIZE = 12
VERTEX_COLUMNS = 13
COLOURS = slice(4, 12)

RS_POINTSIZE, RS_POINTSIZE_MIN, RS_POINTSCALEENABLE = 154, 155, 157
RS_POINTSCALE_A, RS_POINTSCALE_B, RS_POINTSCALE_C, RS_POINTSIZE_MAX = 158, 159, 160, 166

_F0 = np.float32(0.0)
_F1 = np.float32(1.0)


def row_times_matrix(v: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``v · M`` for float32 rows ``(n, 4)``, summed left to right as the contract writes it."""
    m = np.asarray(m, dtype=np.float32)
    out = np.empty_like(v)
    for c in range(4):
        out[:, c] = ((v[:, 0] * m[0, c] + v[:, 1] * m[1, c]) + v[:, 2] * m[2, c]) + v[:, 3] * m[3, c]
    return out


def saturate(x: np.ndarray) -> np.ndarray:
    """Contract `sat`: NaN → 0, else clamp to [0, 1] (float32)."""
    return np.where(np.isnan(x), _F0, np.minimum(np.maximum(x, _F0), _F1))


def _colour(attrs: dict, unit_range: frozenset, key: tuple, default: tuple) -> np.ndarray:
    """The saturated colour `key`: the default (already in range) when not declared, the
    decoded values as they are when their type cannot leave [0, 1], else `saturate`d."""
    if key not in attrs:
        return np.array(default, dtype=np.float32)
    return attrs[key] if key in unit_range else saturate(attrs[key])


def _point_size(snapshot: st.StateSnapshot, attrs: dict, eye: np.ndarray | None, n: int,
                max_point_size: float) -> np.ndarray:
    if (4, 0) in attrs:
        size = attrs[(4, 0)][:, 0].copy()
    else:
        size = np.full(n, snapshot.rsf(RS_POINTSIZE), dtype=np.float32)
    if eye is not None and snapshot.rs[RS_POINTSCALEENABLE]:
        a, b, c = (np.float32(snapshot.rsf(s)) for s in (RS_POINTSCALE_A, RS_POINTSCALE_B,
                                                         RS_POINTSCALE_C))
        de = np.sqrt((eye[:, 0] * eye[:, 0] + eye[:, 1] * eye[:, 1]) + eye[:, 2] * eye[:, 2])
        vh = np.float32(snapshot.viewport[3])
        size = (vh * size) * np.sqrt(_F1 / ((a + b * de) + c * (de * de)))
    lo = np.float32(snapshot.rsf(RS_POINTSIZE_MIN))
    hi = np.minimum(np.float32(snapshot.rsf(RS_POINTSIZE_MAX)), np.float32(max_point_size))
    # max(MIN, min(S, MAX')): when POINTSIZE_MIN exceeds the effective maximum, MIN wins
    # (contract §6 "Points").
    return np.maximum(np.minimum(size, hi), lo)


def process_vertices(snapshot: st.StateSnapshot, attrs: dict, n: int, pretransformed: bool,
                     max_point_size: float, unit_range: frozenset = frozenset()) -> np.ndarray:
    """The vertex table: clip position (or screen x, y, z, rhw), diffuse, specular, size."""
    out = np.zeros((n, VERTEX_COLUMNS), dtype=np.float32)
    with np.errstate(all="ignore"):
        eye = None
        if pretransformed:
            out[:, 0:4] = attrs.get((9, 0), np.zeros((n, 4), np.float32))
        else:
            p = attrs.get((0, 0), np.zeros((n, 4), np.float32)).copy()
            p[:, 3] = _F1                         # the position's w is ignored (spec §12.7)
            eye = row_times_matrix(row_times_matrix(p, snapshot.world[0]), snapshot.view)
            out[:, 0:4] = row_times_matrix(eye, snapshot.projection)
        out[:, DIFFUSE] = _colour(attrs, unit_range, (10, 0), (1.0, 1.0, 1.0, 1.0))
        out[:, SPECULAR] = _colour(attrs, unit_range, (10, 1), (0.0, 0.0, 0.0, 1.0))
        out[:, PSIZE] = _point_size(snapshot, attrs, eye, n, max_point_size)
    return out
