"""Numerical extremes on both devices (DESIGN §4).

Each scene has the result docs/pipeline-contract.md defines for it, asserted on REF and
HAL, and REF == HAL exactly; no exception and no warning (numpy RuntimeWarnings included:
warnings are errors while the devices draw).
"""

import warnings

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.structs import D3DVERTEXELEMENT9
from pyd3d9.testing import check_comparison, compare_devices, compare_results, draw_up, fvf_dtype, vertices
from pyd3d9.testing.matrices import perspective_fov_lh

RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
CLEAR = 0xFF102030
NAN, INF = float("nan"), float("inf")


def both(scene, tmp_path, allow_blank=False, **render_kwargs):
    """REF == HAL exactly, with every warning turned into an error while rendering; the scene
    must draw something unless `allow_blank` (a scene whose point is that nothing is drawn)."""
    render_kwargs.setdefault("width", 16)
    render_kwargs.setdefault("height", 16)
    render_kwargs.setdefault("clear", CLEAR)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cmp = compare_devices(scene, allow_blank=True, **render_kwargs)
    return check_comparison(cmp, out_dir=tmp_path, name=getattr(scene, "__name__", "scene"),
                            allow_blank=allow_blank)


def all_clear(result, colour=CLEAR):
    return all(result.pixel(x, y) == colour for y in range(result.height) for x in range(result.width))


def _identity_camera(dev, proj=None):
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    if proj is not None:
        dev.SetTransform(D3DTS_PROJECTION, proj)


def _xyz(rows):
    return vertices(XYZ_DIFFUSE, rows)


def _rhw(rows):
    return vertices(RHW_DIFFUSE, rows)


REFERENCE_TRI = _xyz([(-0.8, -0.7, 0.5, 0xFFFF0000), (0.9, -0.2, 0.5, 0xFF00FF00), (-0.1, 0.85, 0.5, 0xFF0000FF)])


def _reference(dev):
    _identity_camera(dev)
    draw_up(dev, D3DPT_TRIANGLELIST, REFERENCE_TRI, XYZ_DIFFUSE)


# --- w near 0 and negative ---------------------------------------------------------------

PERSPECTIVE = perspective_fov_lh(1.2, 1.0, 0.5, 10.0)


def test_triangle_behind_the_camera_is_clipped_away(tmp_path):
    def scene(dev):
        _identity_camera(dev, PERSPECTIVE)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1, -1, -2, 0xFFFFFFFF), (1, -1, -0.001, 0xFFFFFFFF),
                                                (0, 1, -1e-7, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path, count_samples=True, allow_blank=True)    # clipped away entirely
    assert all_clear(cmp.ref) and cmp.ref.samples == 0


def test_triangle_through_the_eye_plane(tmp_path):
    """Vertices with w = 1e-7, w = 0 and w < 0: near-plane clipping keeps the visible part."""
    def scene(dev):
        _identity_camera(dev, PERSPECTIVE)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1, -1, 1e-7, 0xFFFF0000), (1, -0.5, 0.0, 0xFF00FF00),
                                                (0, 1, -3, 0xFF0000FF), (-0.3, -0.2, 3, 0xFFFFFF00),
                                                (0.4, -0.3, -1e-30, 0xFFFFFF00), (0.1, 0.5, 4, 0xFFFFFF00)]),
                XYZ_DIFFUSE)
    cmp = both(scene, tmp_path)
    assert not all_clear(cmp.ref)


@pytest.mark.parametrize("rhw,steps", [(0.0, 0), (-1.0, 0), (1e-30, 1), (-1e-30, 1)],
                         ids=["0", "-1", "1e-30", "-1e-30"])
def test_pretransformed_rhw_extremes(tmp_path, rhw, steps):
    """Equal rhw on all three vertices gives the linear weights, so the image is rhw = 1's:
    exactly for rhw 0 (the perspective sum is 0, which falls back to linear, contract §5) and
    −1 (exact negation), within one 1/255 step of float32 rounding for ±1e-30."""
    rows = [(1.0, 1.0, 0.5, 1.0, 0xFFFF0000), (15.0, 3.0, 0.5, 1.0, 0xFF00FF00), (4.0, 15.0, 0.5, 1.0, 0xFF0000FF)]

    def scene(dev):
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw([(x, y, z, rhw, c) for x, y, z, _, c in rows]), RHW_DIFFUSE)

    def unit(dev):
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw(rows), RHW_DIFFUSE)
    against_unit = compare_results(both(unit, tmp_path).ref, both(scene, tmp_path).ref)
    assert against_unit.max_diff <= steps


# --- near planes close to 0, far/near ratios of 1e7 ---------------------------------------

def test_near_plane_1e_minus_6(tmp_path):
    proj = perspective_fov_lh(1.0, 1.0, 1e-6, 100.0)

    def scene(dev):
        _identity_camera(dev, proj)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1e-6, -1e-6, 2e-6, 0xFFFF0000), (1e-6, -1e-6, 2e-6, 0xFF00FF00),
                                                (0, 1e-6, 5e-7, 0xFF0000FF), (-3, -3, 5, 0xFFFFFFFF),
                                                (3, -3, 5, 0xFFFFFFFF), (0, 3, 50, 0xFF808080)]), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path)
    assert not all_clear(cmp.ref)


def test_far_near_ratio_1e7(tmp_path):
    """zn = 0.01, zf = 1e5: a red quad at distance 1 in front of a green one at distance 2
    still wins the D24 depth test."""
    proj = perspective_fov_lh(1.0, 1.0, 0.01, 1e5)

    def quad(z, colour):
        s = 0.4 * z
        return [(-s, -s, z, colour), (s, -s, z, colour), (-s, s, z, colour), (s, s, z, colour)]

    def scene(dev):
        _identity_camera(dev, proj)
        draw_up(dev, D3DPT_TRIANGLESTRIP, _xyz(quad(1.0, 0xFFFF0000)), XYZ_DIFFUSE)
        draw_up(dev, D3DPT_TRIANGLESTRIP, _xyz(quad(2.0, 0xFF00FF00)), XYZ_DIFFUSE)
        draw_up(dev, D3DPT_TRIANGLESTRIP, _xyz(quad(9e4, 0xFF0000FF)), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path)
    assert cmp.ref.pixel(8, 8) == 0xFFFF0000


# --- huge and tiny coordinates ------------------------------------------------------------

def test_coordinates_1e30_transformed(tmp_path):
    """A vertex at 1e30 is clipped by the guard band; what remains is drawn."""
    def scene(dev):
        _identity_camera(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-0.5, -0.5, 0.5, 0xFFFF0000), (1e30, -0.4, 0.5, 0xFF00FF00),
                                                (-0.4, 0.6, 0.5, 0xFF0000FF)]), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path)
    assert not all_clear(cmp.ref)


def test_coordinates_1e30_pretransformed_dropped(tmp_path):
    """Pre-transformed |x| above 2^24 drops the primitive (contract §4)."""
    def scene(dev):
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw([(1, 1, 0.5, 1, 0xFFFFFFFF), (1e30, 2, 0.5, 1, 0xFFFFFFFF),
                                                (3, 1e30, 0.5, 1, 0xFFFFFFFF)]), RHW_DIFFUSE)
    assert all_clear(both(scene, tmp_path, allow_blank=True).ref)      # the triangle is dropped


def test_coordinates_1e_minus_30_zero_area(tmp_path):
    """Vertices 1e-30 apart snap to one point: zero area, nothing drawn."""
    def scene(dev):
        _identity_camera(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(0, 0, 0.5, 0xFFFFFFFF), (1e-30, 0, 0.5, 0xFFFFFFFF),
                                                (0, 1e-30, 0.5, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    assert all_clear(both(scene, tmp_path, allow_blank=True).ref)      # zero area: nothing drawn


def test_far_outside_guard_band_rejected(tmp_path):
    def scene(dev):
        _identity_camera(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(5e4, 0, 0.5, 0xFFFFFFFF), (6e4, 1, 0.5, 0xFFFFFFFF),
                                                (5e4, 3e6, 0.5, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path, count_samples=True, allow_blank=True)  # wholly off-screen
    assert all_clear(cmp.ref) and cmp.ref.samples == 0


def test_huge_triangle_covering_viewport(tmp_path):
    """Corners far outside the guard band on every side: clipped to it, every pixel covered."""
    def scene(dev):
        _identity_camera(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1e7, -1e7, 0.5, 0xFF336699), (1e7, -1e7, 0.5, 0xFF336699),
                                                (0, 1e7, 0.5, 0xFF336699)]), XYZ_DIFFUSE)
    cmp = both(scene, tmp_path, count_samples=True)
    assert all_clear(cmp.ref, 0xFF336699) and cmp.ref.samples == 256


# --- slivers, zero area, sub-pixel triangles ------------------------------------------------

def test_slivers(tmp_path):
    """Slivers between pixel centres (nothing to cover), one whose long edge runs through the
    centre (8, 8), and a magenta one a single row of centres thick: at x its edges lie at
    y = 11.9 + 0.01·(x − 0.5) and 12.1 − 0.05·(x − 0.5)/15, so it covers (x, 12) exactly for
    x = 1 … 10."""
    magenta = 0xFFFF00FF

    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw([(0, 0.5, 0.5, 1, 0xFFFF0000), (16, 0.51, 0.5, 1, 0xFF00FF00),
                                                (8, 0.505, 0.5, 1, 0xFF0000FF),
                                                (0.1, 0, 0.5, 1, 0xFFFFFFFF), (0.2, 16, 0.5, 1, 0xFFFFFFFF),
                                                (0.102, 15.99, 0.5, 1, 0xFFFFFFFF),
                                                (2, 7.5, 0.5, 1, 0xFFFFFF00), (14, 8.5, 0.5, 1, 0xFFFFFF00),
                                                (2, 7.504, 0.5, 1, 0xFFFFFF00),
                                                (0.5, 11.9, 0.5, 1, magenta), (15.5, 12.05, 0.5, 1, magenta),
                                                (0.5, 12.1, 0.5, 1, magenta)]), RHW_DIFFUSE)
    ref = both(scene, tmp_path, count_samples=True).ref
    assert [x for x in range(16) if ref.pixel(x, 12) == magenta] == list(range(1, 11))
    assert all(ref.pixel(x, y) != magenta for y in (11, 13) for x in range(16))


def test_zero_area_triangles_drop(tmp_path):
    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw([(1, 1, 0.5, 1, 0xFFFFFFFF), (8, 8, 0.5, 1, 0xFFFFFFFF),
                                                (15, 15, 0.5, 1, 0xFFFFFFFF),
                                                (3, 3, 0.5, 1, 0xFFFFFFFF), (3, 3, 0.5, 1, 0xFFFFFFFF),
                                                (3, 3, 0.5, 1, 0xFFFFFFFF)]), RHW_DIFFUSE)
    cmp = both(scene, tmp_path, count_samples=True, allow_blank=True)  # zero area: nothing drawn
    assert all_clear(cmp.ref) and cmp.ref.samples == 0


def _subpixel_soup(n, seed, size):
    rng = np.random.default_rng(seed)
    verts = np.zeros(3 * n, fvf_dtype(RHW_DIFFUSE))
    centres = np.repeat(rng.uniform(0, size, (n, 2)), 3, axis=0)
    verts["position"][:, :2] = centres + rng.uniform(-0.3, 0.3, (3 * n, 2))
    verts["position"][:, 2] = np.repeat(rng.uniform(0, 1, n), 3)
    verts["position"][:, 3] = 1.0
    verts["diffuse"] = np.repeat(rng.integers(0, 2 ** 24, n).astype(np.uint32) | 0xFF000000, 3)
    return verts


def _soup_scene(verts):
    def scene(dev):
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        draw_up(dev, D3DPT_TRIANGLELIST, verts, RHW_DIFFUSE)
    return scene


def test_100k_subpixel_triangles(tmp_path):
    """100 000 triangles of about 0.3 px on a 32x32 target (REF takes ~5 s): REF == HAL, and
    every written pixel is one triangle's (flat) colour, each from at least one sample."""
    verts = _subpixel_soup(100_000, 2, 32)
    img = both(_soup_scene(verts), tmp_path, width=32, height=32, count_samples=True).ref
    written = [img.pixel(x, y) for y in range(32) for x in range(32) if img.pixel(x, y) != CLEAR]
    assert written and set(written) <= set(int(c) for c in verts["diffuse"])
    assert img.samples >= len(written)


# --- NaN and Inf -------------------------------------------------------------------------

@pytest.mark.parametrize("bad", [NAN, INF, -INF], ids=["nan", "inf", "-inf"])
def test_non_finite_pretransformed_position_dropped(tmp_path, bad):
    good = [(1, 1, 0.5, 1, 0xFFFF0000), (15, 2, 0.5, 1, 0xFF00FF00), (3, 15, 0.5, 1, 0xFF0000FF)]

    def scene(dev):
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw(good + [(bad, 4, 0.5, 1, 0xFFFFFFFF), (14, 14, 0.5, 1, 0xFFFFFFFF),
                                                      (2, 12, 0.5, 1, 0xFFFFFFFF)]), RHW_DIFFUSE)

    def only_good(dev):
        draw_up(dev, D3DPT_TRIANGLELIST, _rhw(good), RHW_DIFFUSE)
    assert np.array_equal(both(scene, tmp_path).ref.raw, both(only_good, tmp_path).ref.raw)


def test_nan_transformed_position_dropped(tmp_path):
    def scene(dev):
        _reference(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1, -1, 0.2, 0xFFFFFFFF), (NAN, 1, 0.2, 0xFFFFFFFF),
                                                (1, 1, 0.2, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    assert np.array_equal(both(scene, tmp_path).ref.raw, both(_reference, tmp_path).ref.raw)


@pytest.mark.parametrize("bad", [INF, -INF], ids=["inf", "-inf"])
def test_infinite_transformed_position(tmp_path, bad):
    """Defined only as: no crash, no warning, REF == HAL."""
    def scene(dev):
        _reference(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1, -1, 0.2, 0xFFFFFFFF), (bad, 0.5, 0.2, 0xFFFFFFFF),
                                                (0.5, bad, 0.2, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    both(scene, tmp_path)


def _float_colour_scene(colours, pretransformed, blend_op=None):
    """One triangle over the top-left half of the 16x16 target with FLOAT4 COLOR0 values."""
    usage = D3DDECLUSAGE_POSITIONT if pretransformed else D3DDECLUSAGE_POSITION
    pos = ([(-0.5, -0.5, 0.5, 1), (16.5, -0.5, 0.5, 1), (-0.5, 16.5, 0.5, 1)] if pretransformed
           else [(-1.1, 1.1, 0.5, 1), (1.1, 1.1, 0.5, 1), (-1.1, -1.1, 0.5, 1)])
    data = np.ascontiguousarray(np.concatenate([np.array(pos, np.float32), np.array(colours, np.float32)], axis=1))

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        if blend_op is not None:
            dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
            dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE)
            dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)
            dev.SetRenderState(D3DRS_BLENDOP, blend_op)
        decl = dev.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT4, 0, usage, 0),
                                            D3DVERTEXELEMENT9(0, 16, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_COLOR, 0),
                                            D3DVERTEXELEMENT9(0xFF, 0, D3DDECLTYPE_UNUSED, 0, 0, 0)])
        dev.SetVertexDeclaration(decl)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, data, 32)
        dev.SetVertexDeclaration(None)
        decl.Release()
    return scene


@pytest.mark.parametrize("pretransformed", [False, True], ids=["transformed", "pretransformed"])
def test_nan_and_inf_colours(tmp_path, pretransformed):
    """(NaN, 0.5, +Inf, -Inf) on every vertex: NaN → 0, Inf → 1, -Inf → 0 (sat / the UNORM
    rule): A 0, R 0, G 0x80, B 0xFF."""
    cmp = both(_float_colour_scene([(NAN, 0.5, INF, -INF)] * 3, pretransformed), tmp_path)
    assert cmp.ref.pixel(3, 3) == 0x000080FF


@pytest.mark.parametrize("pretransformed", [False, True], ids=["transformed", "pretransformed"])
def test_colours_outside_unit_range(tmp_path, pretransformed):
    """(2, -1, 0.5, 1.5) is written as (1, 0, 0.5, 1)."""
    cmp = both(_float_colour_scene([(2, -1, 0.5, 1.5)] * 3, pretransformed), tmp_path)
    assert cmp.ref.pixel(3, 3) == 0xFFFF0080


@pytest.mark.parametrize("pretransformed", [False, True], ids=["transformed", "pretransformed"])
@pytest.mark.parametrize("op", [D3DBLENDOP_ADD, D3DBLENDOP_SUBTRACT, D3DBLENDOP_REVSUBTRACT],
                         ids=["add", "subtract", "revsubtract"])
def test_unbounded_and_nan_colours_blended(tmp_path, pretransformed, op):
    """Out-of-range and NaN colours on single vertices, interpolated and blended: defined as
    REF == HAL with no warning."""
    colours = [(3.0, NAN, -2.0, 0.5), (-1e30, 0.25, 1e30, INF), (0.5, 0.5, NAN, -0.5)]
    both(_float_colour_scene(colours, pretransformed, op), tmp_path, clear=0x80808080)


# --- depth exactly 0 and 1 -----------------------------------------------------------------

def _depth_tri(z, colour=0xFFFFFFFF):
    return _rhw([(-0.5, -0.5, z, 1, colour), (16.5, -0.5, z, 1, colour), (-0.5, 16.5, z, 1, colour)])


# Pretransformed z outside [0, 1] saturates with CLIPPING FALSE; with CLIPPING TRUE it is
# z-clipped (contract §3, "Pretransformed vertices").


@pytest.mark.parametrize("z,clear_z,zfunc,clipping,drawn", [
    (1.0, 1.0, D3DCMP_LESS, 1, False), (1.0, 1.0, D3DCMP_LESSEQUAL, 1, True),
    (0.0, 0.0, D3DCMP_LESS, 1, False), (0.0, 0.0, D3DCMP_LESSEQUAL, 1, True),
    (0.0, 1.0, D3DCMP_LESS, 1, True), (1.5, 1.0, D3DCMP_EQUAL, 0, True),
    (-0.5, 0.0, D3DCMP_EQUAL, 0, True), (1.0, 0.0, D3DCMP_GREATER, 1, True),
    (1.5, 1.0, D3DCMP_ALWAYS, 1, False),
    (-0.5, 0.0, D3DCMP_ALWAYS, 1, False),
], ids=["1-less", "1-lessequal", "0-less", "0-lessequal", "0-vs-1", "1.5-sat", "-0.5-sat",
        "1-greater-0", "1.5-clipped", "-0.5-clipped"])
@pytest.mark.parametrize("depth", [D3DFMT_D24S8, D3DFMT_D16, D3DFMT_D32F_LOCKABLE], ids=["D24S8", "D16", "D32F"])
def test_depth_exactly_0_and_1(tmp_path, z, clear_z, zfunc, clipping, drawn, depth):
    def scene(dev):
        dev.SetRenderState(D3DRS_ZFUNC, zfunc)
        dev.SetRenderState(D3DRS_CLIPPING, clipping)
        draw_up(dev, D3DPT_TRIANGLELIST, _depth_tri(z), RHW_DIFFUSE)
    # Where the depth test fails everywhere the blank picture is the expected one.
    cmp = both(scene, tmp_path, clear_z=clear_z, depth=depth, allow_blank=not drawn, count_samples=True)
    assert cmp.ref.pixel(2, 2) == (0xFFFFFFFF if drawn else CLEAR)
    assert (cmp.ref.samples > 0) == drawn


@pytest.mark.parametrize("z", [1.5, -0.5], ids=["far", "near"])
def test_pretransformed_depth_beyond_is_clipped(tmp_path, z):
    """Contract §3, "Pretransformed vertices": CLIPPING TRUE rejects a pretransformed triangle wholly beyond
    z = 1 (or before z = 0)."""
    def scene(dev):
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
        draw_up(dev, D3DPT_TRIANGLELIST, _depth_tri(z), RHW_DIFFUSE)
    cmp = both(scene, tmp_path, allow_blank=True)    # clipped away: nothing drawn is the point
    assert cmp.ref.pixel(2, 2) == cmp.hal.pixel(2, 2) == CLEAR


@pytest.mark.parametrize("z", [0.0, 1.0], ids=["near", "far"])
def test_transformed_on_near_and_far_planes(tmp_path, z):
    """z = 0 and z = w lie on the clip volume's boundary: kept (distance ≥ 0)."""
    def scene(dev):
        _identity_camera(dev)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
        draw_up(dev, D3DPT_TRIANGLELIST, _xyz([(-1.1, 1.1, z, 0xFFFFFFFF), (1.1, 1.1, z, 0xFFFFFFFF),
                                                (-1.1, -1.1, z, 0xFFFFFFFF)]), XYZ_DIFFUSE)
    assert both(scene, tmp_path).ref.pixel(2, 2) == 0xFFFFFFFF
