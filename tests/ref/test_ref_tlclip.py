"""z clipping of pretransformed vertices with CLIPPING TRUE (pipeline contract §3,
"Pretransformed vertices"), on REF, with hand-computed pixels.

The main triangle has (0,0) and (8,0) at z 0.5, rhw 1 and (0,8) at rhw 0.5 with z 1.25
(far case) or −0.25 (near case): h2 = (0, 16, 2.5 or −0.5, 2). Far: d = (0.5, 0.5, −0.5);
near: d = (0.5, 0.5, −0.5) too, so both cut the edges to v2 at t = 0.5:
h = (4, 8, 1.5 or 0, 1.5) and (0, 8, 1.5 or 0, 1.5), back in screen space rhw' = 1/1.5,
xs' = 4·rhw' = 2.6666667, ys' = 8·rhw' = 5.3333335 (snapped 683 and 1365, z' 1 or 0).
The polygon (0,0) (2048,0) (683,1365) (0,1365) has the right edge x = 2048 − y (fixed
point) and the bottom edge y = 1365: rows 0..5 hold 8, 7, 6, 5, 4, 3 pixels (33). The
unclipped triangle covers x + y < 8 (36 pixels).
"""

import numpy as np
import pytest

from packets_ref import (A8R8G8B8, D16, LINELIST, POINTLIST, TL_DECL, TL_STRIDE, TRIANGLELIST,
                         covered, packet, snapshot, surface, tl_vertices)
from pyd3d9.caps import device_caps
from pyd3d9.constants import (D3DCMP_ALWAYS, D3DDEVTYPE_REF, D3DPMISCCAPS_CLIPTLVERTS,
                              D3DRS_CLIPPING, D3DRS_CULLMODE, D3DRS_POINTSIZE, D3DRS_ZENABLE,
                              D3DRS_ZFUNC, D3DCULL_NONE)
from pyd3d9.ref.clip import PretransformedClipper
from pyd3d9.ref.device import RefDevice

WHITE = 0xFFFFFFFF
CLIPPED = {(x, y) for y in range(6) for x in range(8 - y)}
WHOLE = {(x, y) for y in range(8) for x in range(8 - y)}


def draw(verts, ptype=TRIANGLELIST, count=1, rs=None, ds=None):
    rt = surface(A8R8G8B8, 16, 16)
    state = snapshot(16, 16, {D3DRS_CULLMODE: D3DCULL_NONE, **(rs or {})})
    n = RefDevice().draw(packet(tl_vertices(verts), TL_DECL, TL_STRIDE, ptype, count, rt, state, ds=ds))
    return rt, n


def triangle(z2):
    return [(0, 0, 0.5, 1, WHITE), (8, 0, 0.5, 1, WHITE), (0, 8, z2, 0.5, WHITE)]


def test_ref_reports_cliptlverts():
    assert device_caps(D3DDEVTYPE_REF).PrimitiveMiscCaps & D3DPMISCCAPS_CLIPTLVERTS


@pytest.mark.parametrize("z2", [1.25, -0.25], ids=["far", "near"])
def test_straddling_triangle_is_cut_where_the_homogeneous_formula_puts_it(z2):
    assert np.float32(8) * (np.float32(1) / np.float32(1.5)) == np.float32(5.3333335)
    rt, n = draw(triangle(z2))
    assert covered(rt) == CLIPPED and n == 33


def test_clipping_false_draws_the_whole_triangle_with_depth_clamped():
    ds = surface(D16, 16, 16)
    rs = {D3DRS_CLIPPING: 0, D3DRS_ZENABLE: 1, D3DRS_ZFUNC: D3DCMP_ALWAYS}
    rt, n = draw(triangle(1.25), rs=rs, ds=ds)
    assert covered(rt) == WHOLE and n == 36
    depth = ds.bits[:16, :32].copy().view("<u2")
    # Depth is screen-linear: z = 0.5·(l0 + l1) + 1.25·l2 with l2 = y/8.
    # (0, 7): 0.0625 + 1.09375 = 1.15625, saturated → 0xFFFF.
    # (0, 2): 0.375 + 0.3125 = 0.6875 → trunc(0.6875·65535 + 0.5) = 45055.
    assert depth[7, 0] == 0xFFFF and depth[2, 0] == 45055


def test_trivially_accepted_and_rejected():
    inside = [(0, 0, 0.0, 1, WHITE), (8, 0, 1.0, 1, WHITE), (0, 8, 0.5, 1, WHITE)]
    assert covered(draw(inside)[0]) == WHOLE
    beyond = [(0, 0, 1.5, 1, WHITE), (8, 0, 1.01, 1, WHITE), (0, 8, 3.0, 2, WHITE)]
    assert draw(beyond)[1] == 0
    behind = [(0, 0, -0.5, 1, WHITE), (8, 0, -0.01, 1, WHITE), (0, 8, -3.0, 2, WHITE)]
    assert draw(behind)[1] == 0
    # One vertex beyond the far plane, another behind the near plane: both planes cut.
    both = [(0, 0, -1.0, 1, WHITE), (8, 0, 0.5, 1, WHITE), (0, 8, 2.0, 1, WHITE)]
    rt, n = draw(both)
    # z = 0.5·l1 − (1 − l1 − l2) + 2·l2 = −1 + 1.5·x/8 + 3·y/8 ∈ [0, 1]:
    # 8 ≤ 1.5x + 3y ≤ 16 and x + y < 8 (kept pixels on both cut lines).
    assert covered(rt) == {(x, y) for y in range(8) for x in range(8 - y) if 8 <= 1.5 * x + 3 * y <= 16}


def test_non_positive_rhw_is_not_z_clipped():
    verts = [(0, 0, 1.5, 1, WHITE), (8, 0, 1.5, 1, WHITE), (0, 8, 1.5, -1, WHITE)]
    rt, n = draw(verts)
    assert covered(rt) == WHOLE and n == 36
    assert draw([(0, 0, 1.5, 1, WHITE), (8, 0, 1.5, 1, WHITE), (0, 8, 1.5, 0.0, WHITE)])[1] == 36


def test_points_are_drawn_iff_inside_both_planes():
    rs = {D3DRS_POINTSIZE: 1.0}
    assert draw([(3, 3, 0.5, 1, WHITE)], POINTLIST, rs=rs)[1] == 1
    assert draw([(3, 3, 1.5, 1, WHITE)], POINTLIST, rs=rs)[1] == 0
    assert draw([(3, 3, -0.5, 1, WHITE)], POINTLIST, rs=rs)[1] == 0
    assert draw([(3, 3, 1.5, -1, WHITE)], POINTLIST, rs=rs)[1] == 1     # no homogeneous form
    assert draw([(3, 3, 1.5, 1, WHITE)], POINTLIST, rs={**rs, D3DRS_CLIPPING: 0})[1] == 1


def test_lines_clip_as_a_segment():
    # (0, 1, z 0.5) → (8, 1, z 1.5), rhw 1: cut at t = 0.5, the new end (4, 1) exactly;
    # LASTPIXEL TRUE draws columns 0..4. Unclipped: columns 0..8.
    line = [(0, 1, 0.5, 1, WHITE), (8, 1, 1.5, 1, WHITE)]
    rt, n = draw(line, LINELIST)
    assert covered(rt) == {(x, 1) for x in range(5)} and n == 5
    rt, n = draw(line, LINELIST, rs={D3DRS_CLIPPING: 0})
    assert covered(rt) == {(x, 1) for x in range(9)} and n == 9
    # Reversed: the original first vertex is the one cut away.
    rt, n = draw(line[::-1], LINELIST)
    assert covered(rt) == {(x, 1) for x in range(5)}


def test_kept_vertices_are_the_originals_and_new_ones_follow_the_screen_formula():
    # The clip stage on value lists (position, then diffuse): v0, v1 come back as the very
    # lists given; the two new vertices are rhw' = 1/1.5, (xs', ys', zs') = h·rhw', colour
    # lerped in the same float32 t = 0.5 as h.
    f = np.float32
    v0 = [f(0), f(0), f(0.5), f(1), f(1), f(0), f(0), f(1)]
    v1 = [f(8), f(0), f(0.5), f(1), f(0), f(1), f(0), f(1)]
    v2 = [f(0), f(8), f(1.25), f(0.5), f(0), f(0), f(1), f(1)]
    poly = PretransformedClipper().triangle(v0, v1, v2)
    assert len(poly) == 4 and poly[0] is v0 and poly[1] is v1
    rhw = f(1) / f(1.5)
    assert rhw == f(0.6666667)
    assert poly[2] == [f(4) * rhw, f(8) * rhw, f(1.5) * rhw, rhw, f(0), f(0.5), f(0.5), f(1)]
    assert poly[3] == [f(0), f(8) * rhw, f(1.5) * rhw, rhw, f(0.5), f(0), f(0.5), f(1)]
    assert poly[2][:3] == [f(2.6666667), f(5.3333335), f(1.0)]
    # A non-finite value drops the primitive; rhw ≤ 0 returns it untouched.
    assert PretransformedClipper().triangle(v0, v1, [f(0), f("nan"), f(2), f(1)] + v2[4:]) is None
    flat = [f(0), f(8), f(3), f(-1)] + v2[4:]
    assert PretransformedClipper().triangle(v0, v1, flat) == [v0, v1, flat]
