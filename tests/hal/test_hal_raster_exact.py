"""The rasterizer's row pass is exact in its fast number types (hal/raster.py): rows of small
triangles run in int32 with their edge quotients taken in float64, and must give the very
spans that Python integers give (the object path, exact by construction) — for arbitrary
16.8 positions, edges that are steep, flat or exactly on sample centres, and bboxes clamped
by the rect."""

import numpy as np
import pytest

from pyd3d9.hal.raster import (_INT32_EXTENT, _triangle_parameters, setup_triangles,
                               triangle_row_spans)


def _triangles(rng, n: int, extent: int, origin: tuple):
    """`n` triangles of snapped vertices within `extent` subpixels of a random corner."""
    x0 = rng.integers(origin[0] * 256, origin[0] * 256 + 24 * 256, (n, 1))
    y0 = rng.integers(origin[1] * 256, origin[1] * 256 + 24 * 256, (n, 1))
    xf = x0 + rng.integers(0, extent, (n, 3))
    yf = y0 + rng.integers(0, extent, (n, 3))
    xf[: n // 8, 1] = xf[: n // 8, 0]                       # vertical edges
    yf[n // 8: n // 4, 2] = yf[n // 8: n // 4, 1]           # horizontal edges
    xf[n // 4: n // 2] = xf[n // 4: n // 2] // 256 * 256    # vertices on sample centres
    return xf.astype(np.int64), yf.astype(np.int64)


@pytest.mark.parametrize("seed, extent, rect, rows", [
    (1, _INT32_EXTENT - 1, (0, 0, 64, 64), np.int32),      # the widest int32 triangles
    (2, 3 * 256, (5, 3, 29, 27), np.int32),                # tiny, bboxes clamped by the rect
    (3, 40 * 256, (0, 0, 80, 80), np.int64),               # too wide for int32
])
def test_row_spans_equal_python_integers(seed, extent, rect, rows):
    rng = np.random.default_rng(seed)
    xf, yf = _triangles(rng, 400, extent, rect[:2])
    ts, huge = setup_triangles(xf, yf, np.ones(xf.shape, bool), 1, rect)
    assert ts.keep.shape[0] > 200 and not huge.any()
    sx, sy = xf[ts.keep], yf[ts.keep]
    assert _triangle_parameters(sx, sy, ts.area, ts.bbox).dtype == rows
    fast = triangle_row_spans(sx, sy, ts.area.astype(np.int64), ts.bbox)
    exact = triangle_row_spans(sx.astype(object), sy.astype(object), ts.area.astype(object),
                               ts.bbox)
    assert fast[0].shape[0] > 150                   # many covered rows
    for got, want in zip(fast, exact):
        assert np.array_equal(got, np.asarray(want, dtype=np.int64))
