"""HAL rasterization: fill rule, culling, primitive assembly, interpolation, lines, points."""

import numpy as np
import pytest
from packets_hal import TL_PSIZE, argb, draw, packet, pixels32, state, surface, vertex_bytes

RED, GREEN, BLUE, WHITE = argb(255, 255, 0, 0), argb(255, 0, 255, 0), argb(255, 0, 0, 255), 0xFFFFFFFF
NOZ = {7: 0}


def covered(rt):
    return (pixels32(rt) != 0).astype(int)


def v(x, y, c=WHITE, z=0.5, rhw=1.0):
    return (x, y, z, rhw, c)


def test_top_left_rule_square_is_15_plus_10():
    rt = surface(21, 8, 8)
    s = state(8, 8, NOZ)
    verts = [v(0, 0, RED), v(5, 0, RED), v(5, 5, RED), v(0, 5, GREEN), v(0, 0, GREEN), v(5, 5, GREEN)]
    assert draw(packet(4, 2, s, rt, verts=verts)) == 25
    p = pixels32(rt)
    assert (p == 0xFFFF0000).sum() == 15
    assert (p == 0xFF00FF00).sum() == 10
    assert (p[:5, :5] != 0).all() and (p[5:, :] == 0).all() and (p[:, 5:] == 0).all()


def test_shared_edge_covers_each_pixel_once():
    s = state(16, 16, {7: 0, 27: 1, 19: 2, 20: 2})   # additive: a doubly covered pixel shows
    rt = surface(21, 16, 16)
    c = argb(255, 100, 0, 0)
    verts = [v(1.3, 1.7, c), v(13.1, 2.2, c), v(6.6, 14.9, c), v(13.1, 2.2, c), v(14.8, 12.5, c), v(6.6, 14.9, c)]
    n = draw(packet(4, 2, s, rt, verts=verts))
    p = pixels32(rt)
    assert set(np.unique(p)) <= {0, 0xFF640000}
    assert n == (p != 0).sum()


@pytest.mark.parametrize("cull, drawn", [(1, (True, True)), (2, (False, True)), (3, (True, False))])
def test_culling(cull, drawn):
    s = state(8, 8, {7: 0, 22: cull})
    cw = [v(0, 0), v(4, 0), v(0, 4)]          # clockwise on screen (y down): area > 0
    ccw = [v(4, 4), v(8, 8), v(8, 4)]
    for tri, expect in zip((cw, ccw), drawn):
        rt = surface(21, 8, 8)
        assert (draw(packet(4, 1, s, rt, verts=tri)) > 0) == expect


def test_zero_area_triangle_draws_nothing():
    rt = surface(21, 8, 8)
    assert draw(packet(4, 1, state(8, 8, NOZ), rt, verts=[v(0, 0), v(4, 4), v(8, 8)])) == 0
    assert not pixels32(rt).any()


def test_strip_odd_triangle_keeps_winding():
    # A strip of two triangles; with CCW culling both are drawn because the odd one is (1, 0, 2).
    s = state(8, 8, {7: 0, 22: 3})
    rt = surface(21, 8, 8)
    verts = [v(0, 0), v(8, 0), v(0, 8), v(8, 8)]
    assert draw(packet(5, 2, s, rt, verts=verts)) == 64


def test_fan():
    s = state(8, 8, {7: 0, 22: 3})
    rt = surface(21, 8, 8)
    verts = [v(4, 4), v(0, 0), v(8, 0), v(8, 8), v(0, 8), v(0, 0)]
    assert draw(packet(6, 4, s, rt, verts=verts)) == 64


@pytest.mark.parametrize("prim, verts, colour_of_first_triangle", [
    (4, [v(0, 0, RED), v(8, 0, GREEN), v(0, 8, BLUE)], RED),                      # 3k
    (5, [v(0, 0, RED), v(8, 0, GREEN), v(0, 8, BLUE)], RED),                      # k
    (6, [v(0, 0, RED), v(8, 0, GREEN), v(0, 8, BLUE)], GREEN),                    # k + 1
])
def test_flat_provoking_vertex(prim, verts, colour_of_first_triangle):
    s = state(8, 8, {7: 0, 9: 1})
    rt = surface(21, 8, 8)
    draw(packet(prim, 1, s, rt, verts=verts))
    p = pixels32(rt)
    assert set(np.unique(p[p != 0])) == {colour_of_first_triangle}


def test_flat_strip_second_triangle_uses_vertex_k():
    s = state(8, 8, {7: 0, 9: 1})
    rt = surface(21, 8, 8)
    verts = [v(0, 0, RED), v(8, 0, GREEN), v(0, 8, BLUE), v(8, 8, WHITE)]
    draw(packet(5, 2, s, rt, verts=verts))
    p = pixels32(rt)
    assert p[0, 0] == RED and p[7, 7] == GREEN      # triangle 1 = (2, 1, 3): provoking vertex 1


def _expected_gouraud(px, py, verts):
    """Contract §5 for one pixel, in float32 scalars, then the UNORM-8 write."""
    f32 = np.float32
    xs = [int(np.floor(np.float64(x) * 256 + 0.5)) for x, *_ in verts]
    ys = [int(np.floor(np.float64(y) * 256 + 0.5)) for _, y, *_ in verts]
    P = (px * 256, py * 256)

    def E(a, b):
        return (xs[b] - xs[a]) * (P[1] - ys[a]) - (ys[b] - ys[a]) * (P[0] - xs[a])
    A = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0])
    l = [f32(np.float64(E(1, 2)) / A), f32(np.float64(E(2, 0)) / A), f32(np.float64(E(0, 1)) / A)]
    q = [l[i] * f32(verts[i][3]) for i in range(3)]
    s = (q[0] + q[1]) + q[2]
    out = []
    for ch in range(3):
        a = [f32(c) for c in (verts[i][4][ch] / f32(255) for i in range(3))]
        val = ((q[0] * a[0] + q[1] * a[1]) + q[2] * a[2]) / s
        out.append(int(np.floor(np.float64(val) * 255 + 0.5)))
    return out


def test_gouraud_perspective_exact_values():
    cols = [(255, 0, 0), (0, 255, 0), (0, 0, 255)]
    verts = [(0.5, 0.25, 0.5, 1.0, cols[0]), (15.0, 1.0, 0.5, 0.25, cols[1]), (2.0, 14.5, 0.5, 0.5, cols[2])]
    rows = [(x, y, z, w, argb(255, *c)) for x, y, z, w, c in verts]
    rt = surface(21, 16, 16)
    draw(packet(4, 1, state(16, 16, NOZ), rt, verts=rows))
    p = pixels32(rt)
    for px, py in [(3, 3), (8, 4), (2, 10), (6, 6), (11, 2)]:
        r, g, b = _expected_gouraud(px, py, verts)
        assert p[py, px] == argb(255, r, g, b), (px, py)


def test_specular_adds_and_saturates():
    from packets_hal import TL_SPEC
    s = state(4, 4, {7: 0, 29: 1})
    rt = surface(21, 4, 4)
    c, sp = argb(128, 200, 10, 0), argb(0, 100, 20, 0)
    verts = [(-1, -1, 0, 1, c, sp), (9, -1, 0, 1, c, sp), (-1, 9, 0, 1, c, sp)]
    draw(packet(4, 1, s, rt, verts=verts, layout="ffffcc", elements=TL_SPEC))
    assert pixels32(rt)[0, 0] == argb(128, 255, 30, 0)


@pytest.mark.parametrize("lastpixel, count", [(1, 9), (0, 8)])
def test_line_lastpixel(lastpixel, count):
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 16: lastpixel})
    n = draw(packet(2, 1, s, rt, verts=[v(1, 1), v(9, 4)]))
    assert n == count
    p = covered(rt)
    assert p[1, 1] == 1 and p[4, 9] == lastpixel


def test_line_rows_follow_exact_rounding():
    rt = surface(21, 16, 16)
    draw(packet(2, 1, state(16, 16, NOZ), rt, verts=[v(0, 0), v(8, 3)]))
    ys = [int(np.nonzero(covered(rt)[:, x])[0][0]) for x in range(9)]
    # y = 3x/8 rounded half up (floor(y + 0.5)): 0, .375, .75, 1.125, 1.5, 1.875, 2.25, 2.625, 3
    assert ys == [0, 0, 1, 1, 2, 2, 2, 3, 3]


def test_line_strip_and_y_major():
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 16: 0})
    assert draw(packet(3, 2, s, rt, verts=[v(2, 2), v(2, 10), v(12, 10)])) == 18
    p = covered(rt)
    assert p[2:10, 2].all() and p[10, 2:12].all()


def test_line_gouraud_midpoint():
    rt = surface(21, 16, 16)
    draw(packet(2, 1, state(16, 16, NOZ), rt, verts=[v(0, 0, argb(255, 0, 0, 0)), v(10, 0, argb(255, 250, 0, 0))]))
    assert pixels32(rt)[0, 5] == argb(255, 125, 0, 0)


def test_points_size_and_psize():
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 154: 3.0})
    assert draw(packet(1, 1, s, rt, verts=[v(5, 5)])) == 9
    assert covered(rt)[4:7, 4:7].all()
    rt = surface(21, 16, 16)
    data, stride = vertex_bytes([(8, 8, 0.5, 1, WHITE, 4.0)], "ffffcf")
    assert draw(packet(1, 1, s, rt, data=data, stride=stride, elements=TL_PSIZE)) == 16
    assert covered(rt)[6:10, 6:10].all()


def test_point_size_clamped_to_max():
    rt = surface(21, 32, 32)
    s = state(32, 32, {7: 0, 154: 20.0, 166: 4.0})
    assert draw(packet(1, 1, s, rt, verts=[v(16, 16)])) == 16


def test_wireframe_edges_and_point_fill():
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 8: 2, 16: 0})
    n = draw(packet(4, 1, s, rt, verts=[v(2, 2), v(12, 2), v(2, 12)]))
    p = covered(rt)
    assert p[2, 2:12].all() and p[2:12, 2].all() and p[7, 7] and not p[5, 5]
    assert n == 30
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 8: 1})
    assert draw(packet(4, 1, s, rt, verts=[v(2, 2), v(12, 2), v(2, 12)])) == 3


def test_sliver_without_covered_centre_still_draws_edges_and_points():
    """Contract §9: the sliver's bbox holds no pixel centre (y in 0.2–0.4), yet its edges
    (rows rounded to 0) and its vertices as points draw pixels."""
    sliver = [v(0.6, 0.2), v(3.4, 0.3), v(0.6, 0.4)]
    rt = surface(21, 8, 8)
    assert draw(packet(4, 1, state(8, 8, {7: 0, 8: 3}), rt, verts=sliver)) == 0
    assert draw(packet(4, 1, state(8, 8, {7: 0, 8: 2, 16: 0}), rt, verts=sliver)) == 6
    assert covered(rt)[0, 1:4].all() and covered(rt).sum() == 3
    rt = surface(21, 8, 8)
    assert draw(packet(4, 1, state(8, 8, {7: 0, 8: 1}), rt, verts=sliver)) == 3
    assert covered(rt)[0, 1] and covered(rt)[0, 3] and covered(rt).sum() == 2


def test_wireframe_is_culled_first():
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 8: 2, 22: 2})
    assert draw(packet(4, 1, s, rt, verts=[v(2, 2), v(12, 2), v(2, 12)])) == 0


def test_viewport_limits_coverage():
    rt = surface(21, 16, 16)
    s = state(16, 16, NOZ, viewport=(4, 4, 4, 4, 0.0, 1.0))
    assert draw(packet(4, 2, s, rt, verts=[v(-5, -5), v(30, -5), v(-5, 30), v(30, -5), v(30, 30), v(-5, 30)])) == 16
    assert covered(rt)[4:8, 4:8].all()


def test_scissor():
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 174: 1}, scissor=(2, 3, 7, 5))
    assert draw(packet(4, 2, s, rt, verts=[v(-5, -5), v(30, -5), v(-5, 30), v(30, -5), v(30, 30), v(-5, 30)])) == 10
    assert covered(rt)[3:5, 2:7].all()


def test_point_scale():
    from packets_hal import XYZ
    # eye distance De = 2 (z = 2 in view space), A = 0, B = 0, C = 1: Ss = Vh·Si·sqrt(1/4) = 16·1·0.5
    rt = surface(21, 16, 16)
    s = state(16, 16, {7: 0, 157: 1, 158: 0.0, 159: 0.0, 160: 1.0, 136: 0})
    n = draw(packet(1, 1, s, rt, verts=[(0.0, 0.0, 2.0, WHITE)], layout="fffc", elements=XYZ))
    assert n == 64


def _oracle_coverage(x, y, rect):
    """Contract §5 for one triangle, pixel by pixel in Python integers (the test oracle)."""
    A = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    if A == 0:
        return {}
    o = [0, 1, 2] if A > 0 else [0, 2, 1]

    def E(a, b, px, py):
        return (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
    out = {}
    for py in range(rect[1], rect[3]):
        for px in range(rect[0], rect[2]):
            P = (px * 256, py * 256)
            ok = True
            for k in range(3):
                a, b = o[k], o[(k + 1) % 3]
                e = E(a, b, *P)
                top_left = (y[a] == y[b] and x[b] > x[a]) or y[b] < y[a]
                ok &= e > 0 or (e == 0 and top_left)
            if ok:
                es = (E(1, 2, *P), E(2, 0, *P), E(0, 1, *P))
                out[(px, py)] = tuple(float(np.float32(np.float64(e) / np.float64(A))) for e in es)
    return out


def _fragments_by_triangle(fr, ts, rect):
    """{triangle: {(px, py): barycentrics}} of rasterizer output (pixels numbered in rect)."""
    width = rect[2] - rect[0]
    got = {}
    for t, p, b in zip(fr.owner, fr.pix, fr.bary.T):
        xy = (int(p) % width + rect[0], int(p) // width + rect[1])
        got.setdefault(int(ts.keep[t]), {})[xy] = tuple(float(v) for v in b)
    return got


@pytest.mark.parametrize("scale, rect", [(1, (0, 0, 12, 10)), (12, (3, 2, 15, 12))])
def test_span_rasterizer_equals_pixel_by_pixel_oracle(scale, rect):
    """scale 1: small triangles (int32 rows); scale 12: triangles up to ~190 pixels across,
    clamped to an offset rect (int64 rows)."""
    from pyd3d9.hal.raster import rasterize_triangles, setup_triangles
    rng = np.random.default_rng(2)
    # coordinates on a quarter-pixel grid, so many samples fall exactly on edges and vertices
    xf = (rng.integers(-2 * 4, 14 * 4, (300, 3)) * scale + rect[0] * 4) * 64
    yf = (rng.integers(-2 * 4, 12 * 4, (300, 3)) * scale + rect[1] * 4) * 64
    xf[:40, 1] = xf[:40, 0]                             # vertical edges
    yf[40:80, 2] = yf[40:80, 1]                         # horizontal edges
    ts, huge = setup_triangles(xf, yf, np.ones((300, 3), bool), 1, rect)
    fr = rasterize_triangles(xf, yf, ts, huge, rect)
    assert (np.diff(fr.owner) >= 0).all()
    got = _fragments_by_triangle(fr, ts, rect)
    for t in range(300):
        assert got.get(t, {}) == _oracle_coverage([int(v) for v in xf[t]], [int(v) for v in yf[t]], rect), t


def test_huge_triangles_use_exact_integers():
    from pyd3d9.hal.raster import rasterize_triangles, setup_triangles
    rng = np.random.default_rng(4)
    rect = (0, 0, 8, 8)
    xf = rng.integers(-16, 48, (60, 3)) * 64
    yf = rng.integers(-16, 48, (60, 3)) * 64
    xf[:, 2] = rng.choice([-1, 1], 60) * (2 ** 32 - rng.integers(0, 2 ** 20, 60))
    yf[:, 2] = rng.integers(-2 ** 31, 2 ** 31, 60)
    ts, huge = setup_triangles(xf, yf, np.ones((60, 3), bool), 1, rect)
    assert huge.all() and len(ts.keep) > 10
    fr = rasterize_triangles(xf, yf, ts, huge, rect)
    got = _fragments_by_triangle(fr, ts, rect)
    for t in range(60):
        assert got.get(t, {}) == _oracle_coverage([int(v) for v in xf[t]], [int(v) for v in yf[t]], rect), t


def _oracle_line(x0, y0, x1, y1, lastpixel, rect):
    """Contract §6 lines, one column (or row) at a time in Python integers."""
    dx, dy = x1 - x0, y1 - y0
    if dx == 0 and dy == 0:
        return {}
    xmajor = abs(dx) >= abs(dy) and dx != 0
    if not xmajor:                                      # mirror: walk y
        x0, y0, x1, y1, dx, dy = y0, x0, y1, x1, dy, dx
    out = {}
    lo, hi = (rect[0], rect[2]) if xmajor else (rect[1], rect[3])
    for p in range(lo - 2, hi + 2):
        P = p * 256
        inside = (x0 <= P < x1 or (lastpixel and P == x1)) if dx > 0 else \
                 (x1 < P <= x0 or (lastpixel and P == x1))
        if not inside:
            continue
        num, den = y0 * dx + (P - x0) * dy + 128 * dx, 256 * dx
        if dx < 0:
            num, den = -num, -den
        q = num // den
        px, py = (p, q) if xmajor else (q, p)
        if rect[0] <= px < rect[2] and rect[1] <= py < rect[3]:
            out[(px, py)] = float(np.float32(np.float64(P - x0) / np.float64(dx)))
    return out


@pytest.mark.parametrize("lastpixel", [False, True])
def test_lines_equal_column_by_column_oracle(lastpixel):
    from pyd3d9.hal.raster import rasterize_lines
    rng = np.random.default_rng(9)
    rect = (0, 0, 12, 10)
    pts = rng.integers(-3 * 4, 15 * 4, (400, 4)) * 64 + rng.integers(0, 3, (400, 4))
    pts[:30, 2:] = pts[:30, :2]                         # zero-length
    pts[30:60, 3] = pts[30:60, 1] + (pts[30:60, 2] - pts[30:60, 0])    # exact diagonals
    fr = rasterize_lines(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3], lastpixel, rect)
    got = {}
    for o, px, py, t in zip(fr.owner, fr.x, fr.y, fr.t):
        got.setdefault(int(o), {})[(int(px), int(py))] = float(t)
    for i, (x0, y0, x1, y1) in enumerate(pts.tolist()):
        assert got.get(i, {}) == _oracle_line(x0, y0, x1, y1, lastpixel, rect), i


def test_owner_runs_plans_broadcast_repeat_or_gather():
    from pyd3d9.hal.runs import REPEAT_RUN_MIN, owner_runs
    m = REPEAT_RUN_MIN
    owner = np.repeat([3, 0, 3, 7], [m, m + 3, m + 1, m - 2])       # average above m
    kind, first, length = owner_runs(owner, 1024)
    assert kind == "repeat" and first.tolist() == [3, 0, 3, 7]
    assert length.tolist() == [m, m + 3, m + 1, m - 2]
    v = np.arange(8, dtype=np.float32) * np.float32(0.1)
    assert np.array_equal(np.repeat(v[first], length), v[owner])
    assert owner_runs(owner, m) == ("long", [0, m, 2 * m + 3, 3 * m + 4, 4 * m + 2])
    assert owner_runs(np.repeat([0, 1, 2], [m, m, m - 1]), 1024) is None    # average under m
    assert owner_runs(np.full(m - 1, 5), 1) is None                         # fewer than m


def test_span_rasterizer_long_int32_spans_equal_oracle():
    """Triangles 20–31 pixels across: int32 rows with spans long enough to be spread by
    ``np.repeat`` and edge values computed in float64 (exact integers)."""
    from pyd3d9.hal.raster import rasterize_triangles, setup_triangles
    rng = np.random.default_rng(5)
    rect = (0, 0, 40, 36)
    n = 24
    x0, y0 = rng.integers(0, 10 * 256, (2, n))
    w, h = rng.integers(27 * 64, 31 * 64, (2, n)) * 4          # quarter pixels: samples on edges
    xf = np.stack([x0, x0 + w, x0 + rng.integers(0, 16, n) * 64], axis=1)
    yf = np.stack([y0, y0 + rng.integers(-2, 3, n) * 64, y0 + h], axis=1)
    xf[:6, 2] = xf[:6, 0]                               # vertical edges
    yf[6:, 1] = yf[6:, 0]                               # horizontal edges
    assert (np.ptp(xf, axis=1).max(), np.ptp(yf, axis=1).max()) < (1 << 13, 1 << 13)
    ts, huge = setup_triangles(xf, yf, np.ones((n, 3), bool), 1, rect)
    fr = rasterize_triangles(xf, yf, ts, huge, rect)
    rows = int((ts.bbox[:, 3] - ts.bbox[:, 1] + 1).sum())
    assert fr.owner.shape[0] >= 12 * rows               # spans average 12 samples or more
    got = _fragments_by_triangle(fr, ts, rect)
    for t in range(n):
        assert got.get(t, {}) == _oracle_coverage([int(v) for v in xf[t]], [int(v) for v in yf[t]], rect), t
