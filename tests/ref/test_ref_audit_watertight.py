"""Property audit of REF's fill and line rules (spec §6; pipeline contract §5, §6): meshes
that tile a region cover each pixel centre exactly once, whatever the sub-pixel positions,
and a line's pixels are the rounded minor coordinate at each major-axis pixel centre.

Independent of the code under test: the expected set is computed from the definition
"a pixel is covered by the convex quad when its centre is strictly inside, or on an edge that
the top-left rule gives to the quad", i.e. by sampling at the centre nudged by (+ε, +ε²)
(a nudge right then down lands inside exactly for left and top edges).
"""

import math
from fractions import Fraction

from hypothesis import assume, given, settings, strategies as st

from packets_ref import (A8R8G8B8, LINELIST, TL_DECL, TL_STRIDE, TRIANGLEFAN, TRIANGLELIST, packet,
                         pixels32, snapshot, surface, tl_vertices)
from pyd3d9.ref.device import RefDevice

SIZE = 12
DEV = RefDevice()
# Sub-pixel coordinates: multiples of 1/256, so snapping changes nothing.
coord = st.integers(min_value=-256, max_value=SIZE * 256 + 256).map(lambda v: v / 256)


def inside_nudged(poly, px, py):
    """Centre (px, py) + (ε, ε²) inside the clockwise convex polygon `poly` (exact)."""
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        ax, ay, bx, by = (Fraction(v) for v in (ax, ay, bx, by))
        e = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
        cx, cy = -(by - ay), bx - ax              # ∂E/∂x, ∂E/∂y
        if not (e > 0 or (e == 0 and (cx > 0 or (cx == 0 and cy > 0)))):
            return False
    return True


def area2(p):
    return sum(Fraction(a[0]) * Fraction(b[1]) - Fraction(b[0]) * Fraction(a[1])
               for a, b in zip(p, p[1:] + p[:1]))


def draw_count(verts, ptype, count):
    rt = surface(A8R8G8B8, SIZE, SIZE)
    state = snapshot(SIZE, SIZE, {7: 0, 22: 1, 27: 1, 19: 2, 20: 2})   # ONE/ONE: overlaps add
    data = tl_vertices([(x, y, 0.5, 1.0, 0xFF010101) for x, y in verts])
    n = DEV.draw(packet(data, TL_DECL, TL_STRIDE, ptype, count, rt, state))
    return n, pixels32(rt)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(coord, coord), min_size=4, max_size=4))
def test_convex_quad_split_either_way_covers_each_centre_once(pts):
    # Order the four points into a clockwise convex quad when they form one.
    cx = sum(Fraction(x) for x, _ in pts) / 4
    cy = sum(Fraction(y) for _, y in pts) / 4
    quad = sorted(pts, key=lambda p: math.atan2(float(p[1] - cy), float(p[0] - cx)))
    # atan2 with y down sorts clockwise on screen; keep strictly convex quads only.
    for i in range(4):
        a, b, c = quad[i], quad[(i + 1) % 4], quad[(i + 2) % 4]
        assume(area2([a, b, c]) > 0)
    expected = {(x, y) for x in range(SIZE) for y in range(SIZE) if inside_nudged(quad, x, y)}
    a, b, c, d = quad
    for split in ([a, b, c, a, c, d], [b, c, d, b, d, a]):
        n, p = draw_count(split, TRIANGLELIST, 2)
        got = {(x, y) for y in range(SIZE) for x in range(SIZE) if p[y, x]}
        assert got == expected
        assert n == len(expected)                       # no centre covered twice
        assert all(int(p[y, x]) == 0xFF010101 for x, y in got)


@settings(max_examples=30, deadline=None)
@given(coord, coord, st.integers(min_value=3, max_value=7), st.integers(0, 1000))
def test_fan_around_an_interior_point_covers_each_centre_once(cx, cy, n, seed):
    # A regular-ish polygon around (cx, cy), radius 5, vertices on the 1/256 grid, split as
    # a fan from its centre: the union is the polygon, each centre once.
    ring = []
    for k in range(n):
        ang = 2 * math.pi * (k + (seed % 97) / 97) / n
        ring.append((round((cx + 5 * math.cos(ang)) * 256) / 256, round((cy + 5 * math.sin(ang)) * 256) / 256))
    assume(all(area2([(cx, cy), ring[k], ring[(k + 1) % n]]) > 0 for k in range(n)))
    verts = [(cx, cy)] + ring + [ring[0]]
    count, p = draw_count(verts, TRIANGLEFAN, n)
    expected = {(x, y) for x in range(SIZE) for y in range(SIZE) if inside_nudged(ring, x, y)}
    got = {(x, y) for y in range(SIZE) for x in range(SIZE) if p[y, x]}
    assert got == expected and count == len(expected)


@settings(max_examples=60, deadline=None)
@given(coord, coord, coord, coord, st.booleans())
def test_line_pixels_are_the_rounded_minor_coordinate(x0, y0, x1, y1, last):
    # Contract §6 restated with exact rationals: along the major axis, pixel centres m with
    # a0 ≤ m < a1 (≤ with LASTPIXEL; mirrored when a1 < a0); the minor coordinate there,
    # b(m) = b0 + (m − a0)·db/da, rounds half up: floor(b(m) + 1/2).
    dx, dy = Fraction(x1) - Fraction(x0), Fraction(y1) - Fraction(y0)
    assume(dx != 0 or dy != 0)
    x_major = abs(dx) >= abs(dy)
    a0, a1, b0, da, db = ((x0, x1, y0, dx, dy) if x_major else (y0, y1, x0, dy, dx))
    a0, a1, b0 = Fraction(a0), Fraction(a1), Fraction(b0)
    expected = set()
    for m in range(-2, SIZE + 2):
        if da > 0:
            ok = a0 <= m < a1 or (last and m == a1)
        else:
            ok = a1 < m <= a0 or (last and m == a1)
        if not ok:
            continue
        n = math.floor(b0 + (m - a0) * db / da + Fraction(1, 2))
        px, py = (m, n) if x_major else (n, m)
        if 0 <= px < SIZE and 0 <= py < SIZE:
            expected.add((px, py))
    rt = surface(A8R8G8B8, SIZE, SIZE)
    state = snapshot(SIZE, SIZE, {7: 0, 16: int(last)})
    data = tl_vertices([(x0, y0, 0.5, 1.0, 0xFFFFFFFF), (x1, y1, 0.5, 1.0, 0xFFFFFFFF)])
    count = DEV.draw(packet(data, TL_DECL, TL_STRIDE, LINELIST, 1, rt, state))
    p = pixels32(rt)
    assert {(x, y) for y in range(SIZE) for x in range(SIZE) if p[y, x]} == expected
    assert count == len(expected)
