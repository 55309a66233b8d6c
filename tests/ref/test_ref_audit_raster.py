"""Audit of REF's rasterization against hand-computed values (spec §6; pipeline contract
§3–§6). Every expected number below is worked out in the comments from the rules, not by
running the code under test.

Conventions: pretransformed vertices (x, y, z, rhw, D3DCOLOR); fixed point 16.8, so a pixel
coordinate c snaps to c·256; pixel (px, py) is sampled at (px·256, py·256).
"""

import struct

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, D16, LINELIST, LINESTRIP, POINTLIST, PSIZE,
                         TL_DECL, TL_STRIDE, TRIANGLEFAN, TRIANGLELIST, TRIANGLESTRIP,
                         XYZ_DECL, XYZ_STRIDE, covered, packet, pixels32, snapshot, surface,
                         tl_vertices, xyz_vertices)
from pyd3d9.backend import VertexElement
from pyd3d9.ref.device import RefDevice

RS_ZENABLE, RS_FILLMODE, RS_SHADEMODE, RS_LASTPIXEL, RS_CULLMODE = 7, 8, 9, 16, 22
RS_CLIPPING, RS_CLIPPLANEENABLE = 136, 152
RS_POINTSIZE, RS_POINTSIZE_MIN, RS_POINTSCALEENABLE = 154, 155, 157
RS_POINTSCALE_A, RS_POINTSCALE_B, RS_POINTSCALE_C, RS_POINTSIZE_MAX = 158, 159, 160, 166
RED, GREEN, BLUE, WHITE = 0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF
DEV = RefDevice()


def tl(x, y, c=WHITE, z=0.5, rhw=1.0):
    return (x, y, z, rhw, c)


def draw_tl(verts, ptype, count, size=16, rs=None, ds=None):
    rt = surface(A8R8G8B8, size, size)
    state = snapshot(size, size, {RS_CULLMODE: 1, RS_ZENABLE: 0, **(rs or {})})
    n = DEV.draw(packet(tl_vertices(verts), TL_DECL, TL_STRIDE, ptype, count, rt, state, ds=ds))
    return rt, n


def box(x0, y0, x1, y1):
    return {(x, y) for x in range(x0, x1) for y in range(y0, y1)}


# ---- triangles: barycentrics, perspective, top-left ------------------------------------

def test_gouraud_pixel_from_barycentrics():
    # v0 (0,0) red, v1 (8,0) green, v2 (0,8) blue; snapped (0,0), (2048,0), (0,2048).
    # A = (2048−0)(2048−0) − (0−0)(0−0) = 4194304 (> 0: clockwise).
    # Pixel (2,1) samples p = (512, 256):
    #   e0 = E(v1→v2) = (0−2048)(256−0) − (2048−0)(512−2048) = −524288 + 3145728 = 2621440
    #   e1 = E(v2→v0) = (0−0)(256−2048) − (0−2048)(512−0) = 1048576
    #   e2 = E(v0→v1) = (2048−0)(256−0) − (0−0)(512−0) = 524288
    #   l = (0.625, 0.25, 0.125), all rhw 1 so s = 1 exactly.
    # R = 0.625·255 + 0.5 = 159.875 → 159; G = 0.25·255 + 0.5 = 64.25 → 64;
    # B = 0.125·255 + 0.5 = 32.375 → 32.
    rt, _ = draw_tl([tl(0, 0, RED), tl(8, 0, GREEN), tl(0, 8, BLUE)], TRIANGLELIST, 1)
    assert int(pixels32(rt)[1, 2]) == 0xFF9F4020


def test_perspective_correct_pixel():
    # Same triangle and pixel, rhw = (1, 0.5, 0.25):
    #   q = (0.625·1, 0.25·0.5, 0.125·0.25) = (0.625, 0.125, 0.03125), s = 0.78125
    #   R = 0.625/0.78125 = 0.8 → 0.8·255 + 0.5 = 204.5 → 204
    #   G = 0.125/0.78125 = 0.16 → 40.8 + 0.5 = 41.3 → 41
    #   B = 0.03125/0.78125 = 0.04 → 10.2 + 0.5 = 10.7 → 10
    # (Linear interpolation would give 159/64/32 as above.)
    rt, _ = draw_tl([tl(0, 0, RED, rhw=1.0), tl(8, 0, GREEN, rhw=0.5), tl(0, 8, BLUE, rhw=0.25)],
                    TRIANGLELIST, 1)
    assert int(pixels32(rt)[1, 2]) == 0xFFCC290A


def test_depth_is_linear_in_screen_space():
    # z = (0.25, 0.75, 0.5) at the same vertices, rhw as above: depth ignores rhw.
    # Pixel (2,1): z = (0.625·0.25 + 0.25·0.75) + 0.125·0.5 = (0.15625 + 0.1875) + 0.0625
    # = 0.40625 (exact in float32). D16: 0.40625·65535 = 26623.59375, + 0.5 → 26624.
    ds = surface(D16, 16, 16)
    rt, _ = draw_tl([(0, 0, 0.25, 1.0, RED), (8, 0, 0.75, 0.5, GREEN), (0, 8, 0.5, 0.25, BLUE)],
                    TRIANGLELIST, 1, rs={RS_ZENABLE: 1, 23: 8}, ds=ds)
    assert int(ds.bits[1, 4:6].view("<u2")[0]) == 26624


def test_top_left_rule_counter_clockwise_orientation():
    # (0,0), (0,5), (5,5) is counter-clockwise (A = 0·5 − 5·5 = −25·256²). Oriented
    # clockwise it is (0,0) → (5,5) → (0,5): the diagonal (going down-right) is neither top
    # nor left, the bottom edge y = 5 (going left) is not top, the edge x = 0 (going up) is
    # left. Covered: py < 5, px ≥ 0, px < py (centres on the diagonal excluded):
    # rows 1..4 give 1 + 2 + 3 + 4 = 10 pixels.
    rt, n = draw_tl([tl(0, 0), tl(0, 5), tl(5, 5)], TRIANGLELIST, 1)
    assert covered(rt) == {(x, y) for y in range(5) for x in range(y)} and n == 10


def test_top_left_rule_shared_vertical_and_horizontal_edges():
    # Two rectangles (pixels 0..4 and 4..8 on x) meeting at x = 4: the edge x = 4 is the
    # right edge of the first (excluded) and the left edge of the second (included), so
    # column 4 belongs to the second only. Rows: y = 1 is a top edge (included), y = 3 a
    # bottom edge (excluded): rows 1 and 2.
    a = [tl(0, 1, RED), tl(4, 1, RED), tl(4, 3, RED), tl(0, 1, RED), tl(4, 3, RED), tl(0, 3, RED)]
    b = [tl(4, 1, BLUE), tl(8, 1, BLUE), tl(8, 3, BLUE), tl(4, 1, BLUE), tl(8, 3, BLUE), tl(4, 3, BLUE)]
    rt, n = draw_tl(a + b, TRIANGLELIST, 4)
    p = pixels32(rt)
    assert n == 16 and covered(rt) == box(0, 1, 8, 3)
    assert {int(p[y, x]) for x, y in box(0, 1, 4, 3)} == {RED}
    assert {int(p[y, x]) for x, y in box(4, 1, 8, 3)} == {BLUE}


# ---- flat shading: provoking vertex (contract §5) --------------------------------------

def test_flat_strip_and_fan_second_triangles():
    # Strip v0 (0,0) R, v1 (0,4) G, v2 (4,0) B, v3 (4,4) W. Triangle 1 is (v2, v1, v3),
    # whose flat colour is stream position k = 1: GREEN. It covers the lower-right half.
    # Pixel (3,3) is inside triangle 1 only (x + y = 6 > 4); pixel (0,0) is triangle 0 (RED).
    strip = [tl(0, 0, RED), tl(0, 4, GREEN), tl(4, 0, BLUE), tl(4, 4, WHITE)]
    rt, _ = draw_tl(strip, TRIANGLESTRIP, 2, rs={RS_SHADEMODE: 1})
    p = pixels32(rt)
    assert int(p[0, 0]) == RED and int(p[3, 3]) == GREEN
    # Fan v0 (0,0) R, v1 (4,0) G, v2 (4,4) B, v3 (0,4) W: triangle 1 is (v0, v2, v3) with
    # provoking vertex k + 1 = 2 (BLUE); triangle 0 is (v0, v1, v2) with v1 (GREEN).
    fan = [tl(0, 0, RED), tl(4, 0, GREEN), tl(4, 4, BLUE), tl(0, 4, WHITE)]
    rt, _ = draw_tl(fan, TRIANGLEFAN, 2, rs={RS_SHADEMODE: 1})
    p = pixels32(rt)
    assert int(p[0, 3]) == GREEN and int(p[3, 0]) == BLUE


# ---- lines (contract §6) ----------------------------------------------------------------

@pytest.mark.parametrize("last, expected", [
    (1, {(1, 1), (2, 2), (3, 2), (4, 3), (5, 3)}),
    (0, {(1, 1), (2, 2), (3, 2), (4, 3)}),
])
def test_x_major_line_pixel_set(last, expected):
    # (1,1) → (5,3): x0 = 256, y0 = 256, dx = 1024, dy = 512. Columns 256 ≤ px·256 ≤ 1280
    # (< 1280 without LASTPIXEL). Row py = floor((256·1024 + (px·256 − 256)·512 + 128·1024)
    # / 262144): px=1 → 393216/262144 = 1.5 → 1; px=2 → 524288 → 2.0 → 2; px=3 → 655360
    # → 2.5 → 2; px=4 → 786432 → 3.0 → 3; px=5 → 917504 → 3.5 → 3.
    rt, n = draw_tl([tl(1, 1), tl(5, 3)], LINELIST, 1, rs={RS_LASTPIXEL: last})
    assert covered(rt) == expected and n == len(expected)


def test_reversed_x_major_line_pixel_set():
    # (5,3) → (1,1), LASTPIXEL TRUE: dx = −1024, dy = −512, columns 256 ≤ px·256 ≤ 1280.
    # Negated numerator / (256·1024): px=5: 768·1024 + 128·1024 = 917504 → 3;
    # px=4: 917504 − 131072 = 786432 → 3; px=3: 655360 → 2; px=2: 524288 → 2;
    # px=1: 393216 → 1. The same set as the forward line.
    rt, _ = draw_tl([tl(5, 3), tl(1, 1)], LINELIST, 1)
    assert covered(rt) == {(1, 1), (2, 2), (3, 2), (4, 3), (5, 3)}


def test_y_major_line_pixel_set():
    # (2,1) → (3,5): dy = 1024, dx = 256, rows 1..5. px = floor((512·1024 +
    # (py·256 − 256)·256 + 128·1024) / 262144): py=1 → 655360 → 2.5 → 2; py=2 → 720896
    # → 2.75 → 2; py=3 → 786432 → 3; py=4 → 851968 → 3.25 → 3; py=5 → 917504 → 3.5 → 3.
    rt, _ = draw_tl([tl(2, 1), tl(3, 5)], LINELIST, 1)
    assert covered(rt) == {(2, 1), (2, 2), (3, 3), (3, 4), (3, 5)}


def test_line_strip_colour_and_depth_at_a_pixel():
    # (0,0) black z 0 → (4,0) white z 1, then (4,0) → (4,4). On the first segment pixel
    # (1,0): t = 256/1024 = 0.25, colour 0.25·255 + 0.5 = 64.25 → 64 (0x40);
    # depth z = 0.75·0 + 0.25·1 = 0.25 → D16 0.25·65535 + 0.5 = 16384.25 → 16384.
    # The second segment starts at (4,0) (LASTPIXEL draws the shared pixel twice, the second
    # time with t = 0: white, z = 1; ZFUNC ALWAYS).
    ds = surface(D16, 16, 16)
    verts = [(0, 0, 0.0, 1.0, 0xFF000000), (4, 0, 1.0, 1.0, WHITE), (4, 4, 1.0, 1.0, WHITE)]
    rt, n = draw_tl(verts, LINESTRIP, 2, rs={RS_ZENABLE: 1, 23: 8}, ds=ds)
    p = pixels32(rt)
    assert int(p[0, 1]) == 0xFF404040 and int(ds.bits[0, 2:4].view("<u2")[0]) == 16384
    assert n == 10 and int(p[0, 4]) == WHITE and int(p[4, 4]) == WHITE


# ---- clipping (contract §3) --------------------------------------------------------------

def xyz_draw(verts, count, size=8, rs=None, world=None, view=None, clip_planes=None,
             ptype=TRIANGLELIST):
    rt = surface(A8R8G8B8, size, size)
    state = snapshot(size, size, {RS_CULLMODE: 1, RS_ZENABLE: 0, **(rs or {})}, world=world,
                     view=view, clip_planes=clip_planes)
    n = DEV.draw(packet(xyz_vertices(verts), XYZ_DECL, XYZ_STRIDE, ptype, count, rt, state))
    return rt, n


def test_near_plane_clipped_triangle_coverage():
    # Identity transforms, 8×8. Clip positions (−1, 1, 0.5, 1), (1, 1, 0.5, 1),
    # (−1, −1, −0.5, 1) → screen (0,0), (8,0), (0,8). Near distances d = z = 0.5, 0.5, −0.5.
    # Edge v1→v2: t = 0.5/(0.5 + 0.5) = 0.5 → (0, 0, 0, 1) → screen (4,4).
    # Edge v2→v0 (inside v0): t = 0.5 → (−1, 0, 0, 1) → screen (0,4).
    # Polygon (0,0), (8,0), (4,4), (0,4): rows 0..3 (y = 4 is a bottom edge), columns
    # 0 ≤ px < 8 − py (x = 8 − y is a right edge): 8 + 7 + 6 + 5 = 26 pixels.
    verts = [(-1, 1, 0.5, WHITE), (1, 1, 0.5, WHITE), (-1, -1, -0.5, WHITE)]
    rt, n = xyz_draw(verts, 1)
    assert covered(rt) == {(x, y) for y in range(4) for x in range(8 - y)} and n == 26
    # Without clipping (CLIPPING FALSE) the whole triangle x + y < 8 plus its left and top
    # edges minus the diagonal's centres (x + y = 8 excluded: the diagonal goes down-left,
    # not a left edge): 8 + 7 + ... + 1 = 36 pixels.
    rt, n = xyz_draw(verts, 1, rs={RS_CLIPPING: 0})
    assert n == 36


def test_clipped_triangle_gouraud_pixel():
    # The near-clipped triangle above with v0 red, v1 green, v2 blue. The intersections:
    #   I1 on v1→v2 at t = 0.5: (0, 0.5, 0.5) at screen (4, 4);
    #   I2 on v2→v0, inside endpoint v0, t = 0.5: v0 + 0.5·(v2 − v0) = (0.5, 0, 0.5) at (0, 4).
    # Pixel (2,3) is in the fan piece (v0, I1, I2) = (0,0), (4,4), (0,4), A = 4·4 − 0·4 = 16 px²:
    #   e0 = E(I1→I2) = (0−4)(3−4) − (4−4)(2−4) = 4 → l0 = 0.25 (v0)
    #   e1 = E(I2→v0) = (0−0)(3−4) − (0−4)(2−0) = 8 → l1 = 0.5  (I1)
    #   e2 = E(v0→I1) = (4−0)(3−0) − (4−0)(2−0) = 4 → l2 = 0.25 (I2)
    # R = 0.25·1 + 0.5·0 + 0.25·0.5 = 0.375 → 95.625 + 0.5 → 96; G = 0.5·0.5 = 0.25 → 64;
    # B = 0.5·0.5 + 0.25·0.5 = 0.375 → 96.
    verts = [(-1, 1, 0.5, RED), (1, 1, 0.5, GREEN), (-1, -1, -0.5, BLUE)]
    rt, _ = xyz_draw(verts, 1)
    assert int(pixels32(rt)[3, 2]) == 0xFF604060


def test_wireframe_pixels_and_depth_bias():
    # (0,0), (4,0), (0,4) in WIREFRAME, LASTPIXEL TRUE: edges v0→v1, v1→v2, v2→v0.
    #   v0→v1: columns 0..4 on row 0.
    #   v1→v2: dx = −1024, dy = 1024, x-major (|dx| ≥ |dy|), columns 0..4; row =
    #     floor(−((px·256 − 1024)·1024 − 128·1024) / 262144): px=4 → 0.5 → 0, px=3 → 1.5 → 1,
    #     px=2 → 2, px=1 → 3, px=0 → 4.
    #   v2→v0: y-major, rows 0..4 on column 0.
    # 15 fragments (the corners twice), 12 distinct pixels. DEPTHBIAS 0.25 applies to
    # wireframe: z = 0.25 + 0.25 = 0.5 → D16 32767.5 + 0.5 → 32768.
    ds = surface(D16, 16, 16)
    rt, n = draw_tl([(0, 0, 0.25, 1.0, WHITE), (4, 0, 0.25, 1.0, WHITE), (0, 4, 0.25, 1.0, WHITE)],
                    TRIANGLELIST, 1, rs={RS_FILLMODE: 2, RS_ZENABLE: 1, 23: 8, 195: 0.25}, ds=ds)
    expected = ({(x, 0) for x in range(5)} | {(3, 1), (2, 2), (1, 3)} | {(0, y) for y in range(5)})
    assert covered(rt) == expected and n == 15
    assert int(ds.bits[2, 4:6].view("<u2")[0]) == 32768 and int(ds.bits[1, 2:4].view("<u2")[0]) == 0


def test_viewport_offset_maps_clip_square():
    # Viewport (X, Y, W, H) = (4, 2, 8, 4) on a 16×16 target: clip x = −1 → (−1 + 1)·4 + 4 = 4,
    # x = 1 → 12; y = 1 → (1 − 1)·2 + 2 = 2, y = −1 → 6. A clip-space square covering
    # [−1, 1]² covers pixels 4..11 × 2..5 (right and bottom edges excluded): 32 pixels.
    quad = [(-1, 1, 0.5, WHITE), (1, 1, 0.5, WHITE), (1, -1, 0.5, WHITE),
            (-1, 1, 0.5, WHITE), (1, -1, 0.5, WHITE), (-1, -1, 0.5, WHITE)]
    rt = surface(A8R8G8B8, 16, 16)
    state = snapshot(16, 16, {RS_CULLMODE: 1, RS_ZENABLE: 0}, viewport=(4, 2, 8, 4, 0.0, 1.0))
    n = DEV.draw(packet(xyz_vertices(quad), XYZ_DECL, XYZ_STRIDE, TRIANGLELIST, 2, rt, state))
    assert covered(rt) == box(4, 2, 12, 6) and n == 32


def translate_x(t):
    m = np.eye(4, dtype=np.float32)
    m[3, 0] = t
    return m


def test_user_clip_plane_uses_view_projection_not_world():
    # A full-screen quad in object space x ∈ [−0.75, 1.25], World = translate(+0.5) puts it
    # at world x ∈ [−0.25, 1.75], View = translate(−0.75) at clip x ∈ [−1, 1].
    # Plane (1, 0, 0, 0) is world x ≥ 0 → object x ≥ −0.5 → clip x ≥ −0.75 → screen
    # x ≥ (−0.75 + 1)·4 = 1: columns 1..7 (the clipped edge at x = 1 is a left edge).
    # (inverse(World·View·Proj) would give screen x ≥ 3; no transform, x ≥ 4.)
    quad = [(-0.75, 1, 0.5, WHITE), (1.25, 1, 0.5, WHITE), (1.25, -1, 0.5, WHITE),
            (-0.75, 1, 0.5, WHITE), (1.25, -1, 0.5, WHITE), (-0.75, -1, 0.5, WHITE)]
    rt, n = xyz_draw(quad, 2, rs={RS_CLIPPLANEENABLE: 1}, world=translate_x(0.5),
                     view=translate_x(-0.75), clip_planes={0: (1, 0, 0, 0)})
    assert covered(rt) == box(1, 0, 8, 8) and n == 56
    # The same plane in slot 3, enabled by bit 3 only; bit 0 alone leaves it off.
    rt, n = xyz_draw(quad, 2, rs={RS_CLIPPLANEENABLE: 8}, world=translate_x(0.5),
                     view=translate_x(-0.75), clip_planes={3: (1, 0, 0, 0)})
    assert n == 56
    rt, n = xyz_draw(quad, 2, rs={RS_CLIPPLANEENABLE: 1}, world=translate_x(0.5),
                     view=translate_x(-0.75), clip_planes={3: (1, 0, 0, 0)})
    assert n == 64


def test_clipping_false_drops_w_not_positive():
    # CLIPPING FALSE: a vertex with w ≤ 0 drops its triangle (contract §3). A projection
    # with _34 = 1, _44 = 0 makes w = z; z = 0 at one vertex gives w = 0.
    proj = np.zeros((4, 4), np.float32)
    proj[0, 0] = proj[1, 1] = proj[2, 2] = proj[2, 3] = 1.0
    rt = surface(A8R8G8B8, 8, 8)
    state = snapshot(8, 8, {RS_CULLMODE: 1, RS_ZENABLE: 0, RS_CLIPPING: 0}, projection=proj)
    verts = [(-0.5, 0.5, 1, WHITE), (0.5, 0.5, 1, WHITE), (-0.5, -0.5, 0.0, WHITE)]
    assert DEV.draw(packet(xyz_vertices(verts), XYZ_DECL, XYZ_STRIDE, TRIANGLELIST, 1, rt, state)) == 0


# ---- points (spec §5 point size; contract §6) -------------------------------------------

PSIZE_DECL = XYZ_DECL + (VertexElement(0, 16, 0, 0, PSIZE, 0),)


def point_draw(x, y, z, psize, size=64, rs=None, viewport=None):
    data = struct.pack("<3fIf", x, y, z, WHITE, psize)
    rt = surface(A8R8G8B8, size, size)
    state = snapshot(size, size, {RS_ZENABLE: 0, **(rs or {})}, viewport=viewport)
    n = DEV.draw(packet(data, PSIZE_DECL, 20, POINTLIST, 1, rt, state))
    return rt, n


def test_point_scale_formula_uses_viewport_height():
    # Eye position (0, 0, 0.5) (identity matrices), De = 0.5. A = 0, B = 1, C = 2:
    # A + B·De + C·De² = 0 + 0.5 + 0.5 = 1, so Ss = Vh·Si·sqrt(1/1) = Vh·Si.
    # Viewport 64 wide, 32 high (Y = 0): Si = 0.125 → Ss = 32·0.125 = 4.
    # Screen centre (32, 16) → xf = 8192, yf = 4096; h = 4·128 = 512:
    # 7680 ≤ px·256 < 8704 → px 30..33; 3584 ≤ py·256 < 4608 → py 14..17.
    # (Swapping B and C would give denominator 1.25 and side 3.58; Vw instead of Vh, 8.)
    rt, n = point_draw(0, 0, 0.5, 0.125, rs={RS_POINTSCALEENABLE: 1, RS_POINTSCALE_A: 0.0,
                                             RS_POINTSCALE_B: 1.0, RS_POINTSCALE_C: 2.0},
                       viewport=(0, 0, 64, 32, 0.0, 1.0))
    assert covered(rt) == box(30, 14, 34, 18) and n == 16


def test_point_scale_constant_term():
    # A = 4, B = C = 0: Ss = Vh·Si·sqrt(1/4) = 64·0.125·0.5 = 4 → the same 4×4 square,
    # centred at (32, 32): px, py 30..33.
    rt, n = point_draw(0, 0, 0.5, 0.125, rs={RS_POINTSCALEENABLE: 1, RS_POINTSCALE_A: 4.0,
                                             RS_POINTSCALE_B: 0.0, RS_POINTSCALE_C: 0.0})
    assert covered(rt) == box(30, 30, 34, 34) and n == 16


def test_point_size_clamps():
    # POINTSIZE_MIN 3 lifts PSIZE 1 to 3: h = 384 around xf = yf = 8192 (centre 32):
    # 7808 ≤ px·256 < 8576 → px 31..33 → 9 pixels.
    rt, n = point_draw(0, 0, 0.5, 1.0, rs={RS_POINTSIZE_MIN: 3.0})
    assert covered(rt) == box(31, 31, 34, 34) and n == 9
    # PSIZE 80 with POINTSIZE_MAX 100 is clamped by REF's MaxPointSize 64 (caps): h = 8192,
    # 0 ≤ px·256 < 16384 → the whole 64×64 target.
    rt, n = point_draw(0, 0, 0.5, 80.0, rs={RS_POINTSIZE_MAX: 100.0})
    assert n == 64 * 64
    # POINTSIZE_MAX 2 cuts it to 2: px 31..32.
    rt, n = point_draw(0, 0, 0.5, 80.0, rs={RS_POINTSIZE_MAX: 2.0})
    assert covered(rt) == box(31, 31, 33, 33)


# ---- screen-coordinate limit (contract §4) ----------------------------------------------

def test_pretransformed_beyond_2_24_pixels_is_dropped():
    # |xs| ≤ 2^24 = 16777216 is drawn (the triangle covers the whole 16×16 target: 256);
    # a vertex at 2^24 + 2 (the next float32) drops the triangle.
    ok = [tl(-1.6e7, -1.6e7), tl(16777216.0, -1.6e7), tl(0, 1.6e7)]
    assert draw_tl(ok, TRIANGLELIST, 1)[1] == 256
    bad = [tl(-1.6e7, -1.6e7), tl(16777218.0, -1.6e7), tl(0, 1.6e7)]
    assert draw_tl(bad, TRIANGLELIST, 1)[1] == 0
