"""REF == HAL, exactly, on hypothesis-generated scenes that vary (nearly) every state the
two devices implement: primitive types and draw paths, depth and render-target formats,
depth/stencil/alpha/blend/write-mask/sRGB/scissor states, random transforms, clip planes
and viewports, fill and shade modes, FLOAT4 colours out of [0, 1] and NaN.

The scenes come from random_scenes.py (strategy and builder); each test narrows one aspect
so that its examples concentrate there, while everything else stays random. Examples are
few (≤ 25) and targets small so the file stays fast; the CI profile derandomizes them,
local runs keep exploring. Mismatches found this way are pinned below as `test_found_*`.
"""

import os
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, os.path.dirname(__file__))
import random_scenes as rs  # noqa: E402

from pyd3d9.constants import *  # noqa: E402
from pyd3d9.testing import assert_devices_match, draw_up, vertices  # noqa: E402
from pyd3d9.testing.matrices import perspective_fov_lh  # noqa: E402

EXAMPLES = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                           HealthCheck.data_too_large])


# Whether each random example drew anything. A random scene may rightly draw nothing (a NEVER
# depth, stencil or alpha function, an empty write mask, POINTSIZE 0, everything culled or
# clipped), so single examples may be blank; the generator as a whole must not be, which
# `test_random_scenes_mostly_draw_something` (last in this file) checks.
DREW = []


def _check(params, tmp_path, name):
    scene, kwargs = rs.build(params)
    cmp = assert_devices_match(scene, out_dir=tmp_path, name=name, allow_blank=True, **kwargs)
    DREW.append(not cmp.blank)


@EXAMPLES
@given(params=rs.scene_params())
def test_random_states_anything(params, tmp_path):
    """Everything random: any primitive, draw path, layout, formats and states."""
    _check(params, tmp_path, "anything")


@EXAMPLES
@given(params=rs.scene_params(transformed=st.just(False)).filter(lambda p: p["grid"] is not None))
def test_random_states_screen_grid(params, tmp_path):
    """Pretransformed vertices on a 1, 1/2 or 1/4 pixel grid: ties of the top-left, line and
    point rules, zero-area triangles, and (sometimes) huge, infinite and NaN coordinates."""
    _check(params, tmp_path, "screen-grid")


@EXAMPLES
@given(params=rs.scene_params(transformed=st.just(True)))
def test_random_states_transformed(params, tmp_path):
    """Random world/view/projection (near down to 1e-3, far/near up to 1e6), clip planes,
    CLIPPING on and off, viewports with offsets and MinZ/MaxZ, USEW."""
    _check(params, tmp_path, "transformed")


@EXAMPLES
@given(params=rs.scene_params(transformed=st.just(False)).map(
    lambda p: {**p, "transform": {**p["transform"], "clipping": True}}))
def test_random_states_pretransformed_z_clipped(params, tmp_path):
    """Pretransformed depths beyond [0, 1] with CLIPPING TRUE: z-clipped (contract §3,
    "Pretransformed vertices")."""
    _check(params, tmp_path, "tl-z-clipped")


@EXAMPLES
@given(params=rs.scene_params(primitives=st.sampled_from([D3DPT_POINTLIST, D3DPT_LINELIST, D3DPT_LINESTRIP])))
def test_random_states_points_and_lines(params, tmp_path):
    """Points of random POINTSIZE / PSIZE / POINTSCALEENABLE, lines with LASTPIXEL."""
    _check(params, tmp_path, "points-lines")


@EXAMPLES
@given(params=rs.scene_params(layouts=st.just("decl_float4"),
                              rt_formats=st.sampled_from([D3DFMT_A16B16G16R16F, D3DFMT_A32B32G32R32F,
                                                          D3DFMT_R32F, D3DFMT_G16R16F, D3DFMT_A8R8G8B8,
                                                          D3DFMT_A2R10G10B10])))
def test_random_states_float4_colours(params, tmp_path):
    """COLOR0 as FLOAT4 outside [0, 1] and sometimes NaN, into float and UNORM targets."""
    _check(params, tmp_path, "float4")


@EXAMPLES
@given(params=rs.scene_params(depth_formats=st.sampled_from([D3DFMT_D24S8, D3DFMT_D15S1, D3DFMT_D24X4S4,
                                                             D3DFMT_D24FS8, D3DFMT_D16, D3DFMT_D32,
                                                             D3DFMT_D32F_LOCKABLE])))
def test_random_states_depth_stencil(params, tmp_path):
    """Every depth format with random depth and stencil states, occlusion counts compared."""
    _check(params, tmp_path, "depth-stencil")


# -- mismatches found by the random scenes, pinned ----------------------------------------------

XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE


def test_found_line_clipped_away_by_two_planes(d3d9_compare):
    """A line that crosses two user clip planes (x ≥ 0, y ≥ 0, identity transforms) but lies
    wholly outside their intersection: neither trivially accepted nor rejected (contract §3),
    and Sutherland–Hodgman leaves nothing. REF draws nothing; HAL raised ValueError in
    hal/clip.py when no crossing segment survived (fixed there while this file was written;
    kept as the regression test)."""
    line = vertices(XYZ_DIFFUSE, [(-0.5, 0.4, 0.5, 0xFFFF0000), (0.4, -0.5, 0.5, 0xFF00FF00)])

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetClipPlane(0, [1.0, 0.0, 0.0, 0.0])
        dev.SetClipPlane(1, [0.0, 1.0, 0.0, 0.0])
        dev.SetRenderState(D3DRS_CLIPPLANEENABLE, 0b11)
        draw_up(dev, D3DPT_LINELIST, line, XYZ_DIFFUSE)
    # Nothing survives the clipping: the blank picture is the expected one.
    cmp = d3d9_compare(scene, width=16, height=16, clear=0xFF000000, count_samples=True, allow_blank=True)
    assert cmp.ref.samples == 0 and (cmp.ref.rgba == [0, 0, 0, 255]).all()


RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE


def test_found_point_size_min_above_max(d3d9_compare):
    """One pretransformed point of POINTSIZE 4 with POINTSIZE_MIN 3 and POINTSIZE_MAX 1: the
    clamp is max(MIN, min(S, MAX)) (contract §6 "Points": MIN wins), so the point is 3 pixels
    wide — 9 samples, pixel (7, 7) white — on both devices."""
    point = vertices(RHW_DIFFUSE, [(8, 8, 0.5, 1, 0xFFFFFFFF)])

    def scene(dev):
        dev.SetRenderState(D3DRS_POINTSIZE_MAX, 1.0)
        dev.SetRenderState(D3DRS_POINTSIZE_MIN, 3.0)
        dev.SetRenderState(D3DRS_POINTSIZE, 4.0)
        draw_up(dev, D3DPT_POINTLIST, point, RHW_DIFFUSE)
    cmp = d3d9_compare(scene, width=16, height=16, count_samples=True)
    assert cmp.ref.samples == 9 and tuple(cmp.ref.rgba[7, 7]) == (255, 255, 255, 255)


@pytest.mark.parametrize("fill", [D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT], ids=["solid", "wireframe", "point"])
def test_found_clipped_polygon_with_zero_w_vertex(d3d9_compare, fill):
    """A triangle from just before the near plane to far past the far plane (view-space
    z = 0.005, 0.02, 4e7; near 0.01, far 0.1). Clipping the edge v2→v0 at the near plane gives
    t = 1 in float32, and `v2 + 1·(v0 − v2)` cancels to (0, 0, 0, 0); that vertex is inside the
    far plane (d = 0), so the clipped polygon keeps a w = 0 vertex. Contract §4: "a clipped
    polygon with any non-finite vertex after the viewport transform drops the whole triangle"
    — REF draws nothing; HAL dropped only the fan pieces using that vertex and drew the rest
    (samples: solid 7, wireframe 15, point 3; first at (6, 3), (6, 3), (7, 2): REF 0xFF000000,
    HAL 0xFFFFFFFF). Wireframe and point fill (contract §9: every fan piece drawn in full) show
    the same."""
    tri = vertices(XYZ_DIFFUSE, [(0.0, 0.0, 0.005, 0xFFFFFFFF), (-0.01, 0.0, 0.02, 0xFFFFFFFF),
                                 (0.0, 2e7, 4e7, 0xFFFFFFFF)])

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
        dev.SetRenderState(D3DRS_FILLMODE, fill)
        dev.SetTransform(D3DTS_PROJECTION, perspective_fov_lh(1.0, 1.0, 0.01, 0.1))
        draw_up(dev, D3DPT_TRIANGLELIST, tri, XYZ_DIFFUSE)
    # The whole triangle is dropped: the blank picture is the expected one.
    cmp = d3d9_compare(scene, width=16, height=16, clear=0xFF000000, count_samples=True, allow_blank=True)
    assert cmp.ref.samples == 0


@pytest.mark.parametrize("size,centre,samples", [(float("inf"), 8.0, 0), (1e30, 8.0, 256),
                                                 (1e30, 1.6e7, 256), (1e30, -1.6e7, 256),
                                                 (3e38, 8.0, 256)])
def test_found_huge_point_size(d3d9_compare, size, centre, samples):
    """A finite but enormous POINTSIZE_MIN covers the whole target (also from a centre near
    the 2^24-pixel limit); an infinite one draws nothing (contract §6 "Points")."""
    point = vertices(RHW_DIFFUSE, [(centre, centre, 0.5, 1, 0xFFFFFFFF)])

    def scene(dev):
        dev.SetRenderState(D3DRS_POINTSIZE_MIN, size)
        draw_up(dev, D3DPT_POINTLIST, point, RHW_DIFFUSE)
    # An infinite size draws nothing (samples 0): blank is the expected picture there.
    cmp = d3d9_compare(scene, width=16, height=16, count_samples=True, allow_blank=samples == 0)
    assert cmp.ref.samples == samples


def test_random_scenes_mostly_draw_something():
    """Of the random examples run above (when enough of them ran in this session), at least
    an eighth drew something: a generator drifting towards empty pictures would make the
    comparisons above prove nothing. (Measured: 48 of the 150 derandomized examples of the
    CI profile draw something; the random states make most scenes blank, and an eighth
    leaves room for random runs.)"""
    if len(DREW) < 20:
        pytest.skip(f"only {len(DREW)} random examples ran in this session")
    assert sum(DREW) >= len(DREW) / 8, f"{sum(DREW)} of {len(DREW)} random scenes drew something"
