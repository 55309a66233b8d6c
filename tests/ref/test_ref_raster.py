"""REF rasterization: fill rule, culling, strips and fans, shading, lines, points, fill modes
(spec §6; pipeline contract §4–§6). Pretransformed vertices place pixels exactly."""

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, LINELIST, LINESTRIP, POINTLIST, TL_DECL, TL_STRIDE,
                         TRIANGLEFAN, TRIANGLELIST, TRIANGLESTRIP, covered, packet, pixels32,
                         snapshot, surface, tl_vertices)
from pyd3d9.ref.device import RefDevice

RS_FILLMODE, RS_SHADEMODE, RS_LASTPIXEL, RS_CULLMODE = 8, 9, 16, 22
RS_SCISSORTESTENABLE, RS_POINTSIZE = 174, 154
CULL_NONE, CULL_CW, CULL_CCW = 1, 2, 3
WHITE, RED, GREEN, BLUE = 0xFFFFFFFF, 0xFFFF0000, 0xFF00FF00, 0xFF0000FF


def draw(verts, ptype, count, size=16, rs=None, **kw):
    rt = surface(A8R8G8B8, size, size)
    state = snapshot(size, size, {RS_CULLMODE: CULL_NONE, **(rs or {})}, **kw)
    n = RefDevice().draw(packet(tl_vertices(verts), TL_DECL, TL_STRIDE, ptype, count, rt, state))
    return rt, n


def v(x, y, c=WHITE, z=0.0, rhw=1.0):
    return (x, y, z, rhw, c)


def rect_set(x0, y0, x1, y1):
    return {(x, y) for x in range(x0, x1) for y in range(y0, y1)}


def test_top_left_rule_square_is_15_plus_10():
    rt, n = draw([v(0, 0, RED), v(5, 0, RED), v(5, 5, RED),
                  v(0, 5, GREEN), v(0, 0, GREEN), v(5, 5, GREEN)], TRIANGLELIST, 2)
    p = pixels32(rt)
    assert n == 25
    assert covered(rt) == rect_set(0, 0, 5, 5)
    assert int((p == RED).sum()) == 15 and int((p == GREEN).sum()) == 10
    # The diagonal belongs to the upper-right (red) triangle, whose left edge it is.
    assert all(p[i, i] == RED for i in range(5))


def test_adjacent_quads_share_no_pixel():
    # Two quads meeting at x = 3.5 (between pixel centres) and at x = 3 (on centres).
    for split in (3.5, 3.0):
        rt, n = draw([v(0, 0), v(split, 0), v(split, 4), v(0, 0), v(split, 4), v(0, 4),
                      v(split, 0), v(8, 0), v(8, 4), v(split, 0), v(8, 4), v(split, 4)],
                     TRIANGLELIST, 4)
        assert n == 32 and covered(rt) == rect_set(0, 0, 8, 4)


@pytest.mark.parametrize("cull, drawn", [(CULL_NONE, {"cw", "ccw"}), (CULL_CW, {"ccw"}),
                                         (CULL_CCW, {"cw"})])
def test_culling_by_screen_winding(cull, drawn):
    cw = [v(0, 0, RED), v(8, 0, RED), v(0, 8, RED)]            # clockwise on screen (y down)
    ccw = [v(8, 8, GREEN), v(8, 0, GREEN), v(0, 8, GREEN)]     # counter-clockwise
    rt, _ = draw(cw + ccw, TRIANGLELIST, 2, rs={RS_CULLMODE: cull})
    p = pixels32(rt)
    assert (p[1, 1] == RED) == ("cw" in drawn)
    assert (p[6, 6] == GREEN) == ("ccw" in drawn)


def test_default_cull_mode_drops_counter_clockwise():
    rt = surface(A8R8G8B8, 16, 16)
    state = snapshot(16, 16)                     # CULLMODE = CCW by default
    data = tl_vertices([v(8, 8), v(8, 0), v(0, 8), v(0, 0), v(8, 0), v(0, 8)])
    n = RefDevice().draw(packet(data, TL_DECL, TL_STRIDE, TRIANGLELIST, 2, rt, state))
    assert n == 36 and covered(rt) == {(x, y) for x in range(8) for y in range(8) if x + y < 8}


def test_strip_odd_triangles_keep_the_winding():
    # A strip of 4 triangles down a 2-pixel band: with odd triangles reordered (k+1, k, k+2)
    # all four are clockwise, so CCW culling keeps them all and the band is covered once.
    verts = [v(0, 0), v(2, 0), v(0, 2), v(2, 2), v(0, 4), v(2, 4)]
    rt, n = draw(verts, TRIANGLESTRIP, 4, rs={RS_CULLMODE: CULL_CCW})
    assert n == 8 and covered(rt) == rect_set(0, 0, 2, 4)


def test_fan_covers_hexagon_once():
    centre = v(8, 8)
    ring = [v(8, 2), v(14, 8), v(8, 14), v(2, 8), v(8, 2)]
    rt, n = draw([centre] + ring, TRIANGLEFAN, 4, rs={RS_CULLMODE: CULL_CCW})
    # Inside the diamond |x-8| + |y-8| < 6, plus the centres on its two left edges (the
    # right edges, and so the top and bottom corners, are excluded by the top-left rule).
    expected = {(x, y) for x in range(16) for y in range(16)
                if abs(x - 8) + abs(y - 8) < 6 or (abs(x - 8) + abs(y - 8) == 6 and x < 8)}
    assert covered(rt) == expected and n == len(expected) == 72


def test_gouraud_exact_values():
    # Red at (0,0), black at (8,0) and (0,8): pixel (2,0) has l0 = 0.75, (4,2) has l0 = 0.25.
    rt, _ = draw([v(0, 0, RED), v(8, 0, 0xFF000000), v(0, 8, 0xFF000000)], TRIANGLELIST, 1)
    p = pixels32(rt)
    assert p[0, 0] == 0xFFFF0000
    assert p[0, 2] == 0xFFBF0000        # 0.75·255 = 191.25 → 191
    assert p[2, 4] == 0xFF400000        # 0.25·255 = 63.75 → 64
    assert p[4, 2] == 0xFF400000


def test_perspective_correct_interpolation():
    # rhw 1 at v0 (red), rhw 0.25 at v1, v2 (black). At l0 = 0.5 on the top edge:
    # attr = 0.5·1·1 / (0.5·1 + 0.5·0.25) = 0.8 → 204.
    rt, _ = draw([v(0, 0, RED, rhw=1.0), v(8, 0, 0xFF000000, rhw=0.25),
                  v(0, 8, 0xFF000000, rhw=0.25)], TRIANGLELIST, 1)
    assert pixels32(rt)[0, 4] == 0xFFCC0000


@pytest.mark.parametrize("ptype, verts, colour", [
    (TRIANGLELIST, [v(0, 0, RED), v(8, 0, GREEN), v(0, 8, BLUE)], RED),
    (TRIANGLEFAN, [v(0, 8, RED), v(0, 0, GREEN), v(8, 0, BLUE)], GREEN),
])
def test_flat_shading_provoking_vertex(ptype, verts, colour):
    rt, n = draw(verts, ptype, 1, rs={RS_SHADEMODE: 1})
    p = pixels32(rt)
    assert n == 36 and set(p[covered_mask(p)].tolist()) == {colour}


def test_flat_shading_strip_uses_first_vertex_in_stream_order():
    # Triangle 1 of the strip is (v2, v1, v3); its flat colour is v1's (stream position k).
    verts = [v(0, 0, RED), v(0, 4, GREEN), v(4, 0, BLUE), v(4, 4, WHITE)]
    rt, _ = draw(verts, TRIANGLESTRIP, 2, rs={RS_SHADEMODE: 1})
    p = pixels32(rt)
    assert p[0, 0] == RED and p[3, 3] == GREEN


def covered_mask(p):
    return p != 0


def test_scissor_and_viewport_limit_coverage():
    quad = [v(0, 0), v(16, 0), v(16, 16), v(0, 0), v(16, 16), v(0, 16)]
    rt, n = draw(quad, TRIANGLELIST, 2, rs={RS_SCISSORTESTENABLE: 1}, scissor=(2, 3, 7, 5))
    assert n == 10 and covered(rt) == rect_set(2, 3, 7, 5)
    rt, n = draw(quad, TRIANGLELIST, 2, viewport=(4, 4, 8, 2, 0.0, 1.0))
    assert covered(rt) == rect_set(4, 4, 12, 6)
    # Scissor off: the scissor rect is ignored.
    rt, n = draw(quad, TRIANGLELIST, 2, scissor=(2, 3, 7, 5))
    assert n == 256


def test_zero_area_and_sliver_triangles():
    rt, n = draw([v(1, 1), v(5, 5), v(9, 9)], TRIANGLELIST, 1)          # collinear
    assert n == 0
    rt, n = draw([v(1, 1), v(1, 1), v(9, 3)], TRIANGLELIST, 1)          # repeated vertex
    assert n == 0
    # A sliver 1/256 px tall straddling the row-2 centres covers no centre ...
    rt, n = draw([v(0, 2.003), v(16, 2.003), v(0, 2.006)], TRIANGLELIST, 1)
    assert n == 0
    # ... and one whose top edge lies exactly on row 2 covers that row (top edge).
    rt, n = draw([v(0, 2.0), v(16, 2.0), v(0, 2.004)], TRIANGLELIST, 1)
    assert covered(rt) == {(x, 2) for x in range(16)}


def test_subpixel_snapping_rounds_to_nearest_eighth_bit():
    # x = 2.0019 snaps to 512.49 → 512 (exactly pixel 2's centre, left edge: included);
    # x = 2.0021 snaps to 513: pixel 2's centre is outside.
    rt, _ = draw([v(2.0019, 0), v(6, 0), v(2.0019, 4)], TRIANGLELIST, 1)
    assert (2, 0) in covered(rt)
    rt, _ = draw([v(2.0021, 0), v(6, 0), v(2.0021, 4)], TRIANGLELIST, 1)
    assert (2, 0) not in covered(rt)


# ---- lines ---------------------------------------------------------------------------

@pytest.mark.parametrize("last, expected", [(1, {(x, 1) for x in range(6)}),
                                            (0, {(x, 1) for x in range(5)})])
def test_horizontal_line_and_lastpixel(last, expected):
    rt, n = draw([v(0, 1), v(5, 1)], LINELIST, 1, rs={RS_LASTPIXEL: last})
    assert covered(rt) == expected and n == len(expected)


def test_reversed_and_vertical_lines():
    rt, _ = draw([v(5, 1), v(0, 1)], LINELIST, 1, rs={RS_LASTPIXEL: 0})
    assert covered(rt) == {(x, 1) for x in range(1, 6)}
    rt, _ = draw([v(3, 2), v(3, 7)], LINELIST, 1, rs={RS_LASTPIXEL: 0})
    assert covered(rt) == {(3, y) for y in range(2, 7)}
    rt, _ = draw([v(3, 7), v(3, 2)], LINELIST, 1, rs={RS_LASTPIXEL: 0})
    assert covered(rt) == {(3, y) for y in range(3, 8)}


def test_diagonal_and_shallow_lines():
    rt, _ = draw([v(0, 0), v(4, 4)], LINELIST, 1)
    assert covered(rt) == {(i, i) for i in range(5)}
    # Slope 1/4 from (0, 0.5) to (8, 2.5): y at column x is 0.5 + x/4, rounded half up.
    rt, _ = draw([v(0, 0.5), v(8, 2.5)], LINELIST, 1, rs={RS_LASTPIXEL: 0})
    assert covered(rt) == {(0, 1), (1, 1), (2, 1), (3, 1), (4, 2), (5, 2), (6, 2), (7, 2)}


def test_line_strip_and_colour_interpolation():
    rt, n = draw([v(0, 0, RED), v(4, 0, 0xFF000000), v(4, 4, 0xFF000000)], LINESTRIP, 2,
                 rs={RS_LASTPIXEL: 0})
    p = pixels32(rt)
    assert n == 8
    assert p[0, 0] == RED and p[0, 2] == 0xFF800000          # t = 0.5 → 127.5 → 128
    assert covered(rt) == {(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (4, 1), (4, 2), (4, 3)}


def test_zero_length_line_draws_nothing():
    rt, n = draw([v(3, 3), v(3, 3)], LINELIST, 1)
    assert n == 0


# ---- points and fill modes -----------------------------------------------------------

def test_point_sizes():
    rt, n = draw([v(5, 5)], POINTLIST, 1)                         # size 1: one pixel
    assert covered(rt) == {(5, 5)}
    rt, n = draw([v(5, 5)], POINTLIST, 1, rs={RS_POINTSIZE: 2.0})
    assert covered(rt) == rect_set(4, 4, 6, 6)                    # [4, 6) on both axes
    rt, n = draw([v(5.5, 5.5)], POINTLIST, 1, rs={RS_POINTSIZE: 3.0})
    assert covered(rt) == rect_set(4, 4, 7, 7)
    rt, n = draw([v(5, 5)], POINTLIST, 1, rs={RS_POINTSIZE: 1000.0})
    assert n == 256                                               # clamped to 64, then the target


def test_wireframe_draws_edges():
    rt, n = draw([v(1, 1), v(6, 1), v(1, 6)], TRIANGLELIST, 1, rs={RS_FILLMODE: 2, RS_LASTPIXEL: 0})
    top = {(x, 1) for x in range(1, 6)}
    diagonal = {(6 - i, 1 + i) for i in range(5)}
    left = {(1, y) for y in range(2, 7)}
    assert covered(rt) == top | diagonal | left


def test_point_fill_draws_vertices():
    rt, n = draw([v(1, 1), v(6, 1), v(1, 6)], TRIANGLELIST, 1, rs={RS_FILLMODE: 1})
    assert covered(rt) == {(1, 1), (6, 1), (1, 6)} and n == 3


def test_point_fill_respects_culling():
    rt, n = draw([v(1, 6), v(6, 1), v(1, 1)], TRIANGLELIST, 1, rs={RS_FILLMODE: 1, RS_CULLMODE: CULL_CCW})
    assert n == 0


def test_counter_clockwise_triangle_interpolates_like_clockwise():
    cw, _ = draw([v(0, 0, RED), v(8, 0, 0xFF000000), v(0, 8, 0xFF00FF00)], TRIANGLELIST, 1)
    ccw, _ = draw([v(0, 0, RED), v(0, 8, 0xFF00FF00), v(8, 0, 0xFF000000)], TRIANGLELIST, 1)
    assert np.array_equal(pixels32(cw), pixels32(ccw))


def test_flat_shaded_lines_use_the_first_vertex():
    rt, _ = draw([v(0, 0, RED), v(5, 0, GREEN), v(0, 2, BLUE), v(5, 2, WHITE)], LINELIST, 2,
                 rs={RS_SHADEMODE: 1})
    p = pixels32(rt)
    assert set(p[0, :6].tolist()) == {RED} and set(p[2, :6].tolist()) == {BLUE}


def test_overlaps_inside_one_primitive_and_one_draw_blend_in_order():
    add = {27: 1, 19: 2, 20: 2}                       # ALPHABLENDENABLE, ONE + ONE
    grey = 0xFF404040
    # Wireframe: each corner pixel is drawn by two edges of the same triangle.
    rt, n = draw([v(1, 1, grey), v(6, 1, grey), v(1, 6, grey)], TRIANGLELIST, 1,
                 rs={RS_FILLMODE: 2, **add})
    p = pixels32(rt)
    assert p[1, 1] == p[1, 6] == p[6, 1] == 0xFF808080 and p[1, 3] == grey and n == 18
    # Two overlapping triangles in one draw equal two draws.
    tri = [v(0, 0, grey), v(8, 0, grey), v(0, 8, grey)]
    one, _ = draw(tri + tri, TRIANGLELIST, 2, rs=add)
    assert pixels32(one)[2, 2] == 0xFF808080
