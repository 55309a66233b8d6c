"""REF == HAL, exactly: depth (every ZFUNC, USEW, bias, every depth format) and stencil
(every op, masks, two-sided), plus occlusion counts."""

import pytest

from pyd3d9.constants import *
from pyd3d9.testing import draw_up, vertices
from pyd3d9.testing.matrices import perspective_fov_lh

SIZE = dict(width=24, height=24)
RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE

# Three overlapping triangles with sloped depth, and two crossing ones.
LAYERS = vertices(RHW_DIFFUSE, [
    (0, 0, 0.2, 1, 0xFFFF0000), (23, 2, 0.8, 1, 0xFFFF0000), (4, 23, 0.5, 1, 0xFFFF0000),
    (23, 23, 0.1, 1, 0xFF00FF00), (1, 12, 0.9, 1, 0xFF00FF00), (20, 0, 0.45, 1, 0xFF00FF00),
    (12, -1, 0.5, 1, 0xFF0000FF), (24, 12, 0.5, 1, 0xFF0000FF), (0, 24, 0.5, 1, 0xFF0000FF),
    (2, 4, 0.0, 1, 0xFFFFFF00), (22, 8, 1.0, 1, 0xFFFFFF00), (8, 22, 0.5, 1, 0xFFFFFF00),
])


def _layers(dev):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    draw_up(dev, D3DPT_TRIANGLELIST, LAYERS, RHW_DIFFUSE)


@pytest.mark.parametrize("zfunc", range(1, 9), ids=["never", "less", "equal", "lessequal", "greater",
                                                    "notequal", "greaterequal", "always"])
def test_zfunc(d3d9_compare, zfunc):
    def scene(dev):
        dev.SetRenderState(D3DRS_ZFUNC, zfunc)
        _layers(dev)
    # NEVER passes no fragment: the blank picture (and 0 samples) is what it must give.
    cmp = d3d9_compare(scene, clear_z=0.5, count_samples=True, allow_blank=zfunc == D3DCMP_NEVER, **SIZE)
    assert (cmp.ref.samples == 0) == (zfunc == D3DCMP_NEVER)


def test_zwrite_off(d3d9_compare):
    def scene(dev):
        dev.SetRenderState(D3DRS_ZWRITEENABLE, 0)
        _layers(dev)
    d3d9_compare(scene, clear_z=0.6, **SIZE)


@pytest.mark.parametrize("depth", [D3DFMT_D16, D3DFMT_D24S8, D3DFMT_D24X8, D3DFMT_D24FS8, D3DFMT_D32,
                                   D3DFMT_D32F_LOCKABLE, D3DFMT_D16_LOCKABLE],
                         ids=["D16", "D24S8", "D24X8", "D24FS8", "D32", "D32F_LOCKABLE", "D16_LOCKABLE"])
def test_depth_formats(d3d9_compare, depth):
    """Two nearly coplanar triangles: which one wins depends on the format's precision."""
    tris = vertices(RHW_DIFFUSE, [(0, 0, 0.5, 1, 0xFFFF0000), (24, 0, 0.5, 1, 0xFFFF0000), (0, 24, 0.5, 1, 0xFFFF0000),
                                  (0, 0, 0.49999, 1, 0xFF00FF00), (24, 0, 0.50001, 1, 0xFF00FF00),
                                  (0, 24, 0.500004, 1, 0xFF00FF00)])

    def scene(dev):
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        draw_up(dev, D3DPT_TRIANGLELIST, tris, RHW_DIFFUSE)
        _layers(dev)
    d3d9_compare(scene, depth=depth, **SIZE)


def test_zenable_usew(d3d9_compare):
    proj = perspective_fov_lh(1.0, 1.0, 1.0, 50.0)
    rows = []
    for k, (z0, z1, colour) in enumerate([(2, 40, 0xFFFF0000), (40, 2, 0xFF00FF00), (10, 11, 0xFF0000FF)]):
        x = -1.5 + k
        rows += [(x, -1.5, z0, colour), (x + 2, -1, z1, colour), (x, 1.5, z1, colour)]
    tris = vertices(XYZ_DIFFUSE, rows)

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_USEW)
        dev.SetTransform(D3DTS_PROJECTION, proj)
        draw_up(dev, D3DPT_TRIANGLELIST, tris, XYZ_DIFFUSE)
    d3d9_compare(scene, **SIZE)


@pytest.mark.parametrize("bias,slope", [(0.0, 0.0), (-1e-7, 0.0), (0.0, -0.01), (2e-3, -0.05)],
                         ids=["none", "constant", "slope", "both"])
@pytest.mark.parametrize("fill", [D3DFILL_SOLID, D3DFILL_WIREFRAME], ids=["solid", "wire"])
def test_depth_bias(d3d9_compare, bias, slope, fill):
    """A white decal over the layers at the same depths with ZFUNC LESS: without bias it
    loses everywhere; the bias decides pixel by pixel (at the D24 format's precision)."""
    def scene(dev):
        _layers(dev)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
        dev.SetRenderState(D3DRS_FILLMODE, fill)
        dev.SetRenderState(D3DRS_DEPTHBIAS, bias)
        dev.SetRenderState(D3DRS_SLOPESCALEDEPTHBIAS, slope)
        decal = LAYERS.copy()
        decal["diffuse"] = 0xFFFFFFFF
        draw_up(dev, D3DPT_TRIANGLELIST, decal, RHW_DIFFUSE)
    d3d9_compare(scene, count_samples=True, **SIZE)


STENCIL_OPS = {"KEEP": D3DSTENCILOP_KEEP, "ZERO": D3DSTENCILOP_ZERO, "REPLACE": D3DSTENCILOP_REPLACE,
               "INCRSAT": D3DSTENCILOP_INCRSAT, "DECRSAT": D3DSTENCILOP_DECRSAT, "INVERT": D3DSTENCILOP_INVERT,
               "INCR": D3DSTENCILOP_INCR, "DECR": D3DSTENCILOP_DECR}


def _stencil_visualise(dev):
    """Replace the picture by the stencil buffer, encoded exactly: one additive full-screen
    pass per stencil bit b (STENCILMASK = STENCILREF = 1 << b, EQUAL) adds that bit's weight,
    bits 0-2 to red, 3-5 to green, 6-7 to blue."""
    weights = [0xFF200000, 0xFF400000, 0xFF800000, 0xFF002000, 0xFF004000, 0xFF008000, 0xFF000040, 0xFF000080]
    full = vertices(RHW_DIFFUSE, [(-0.5, -0.5, 0, 1, 0), (23.5, -0.5, 0, 1, 0), (-0.5, 23.5, 0, 1, 0),
                                  (23.5, 23.5, 0, 1, 0)])
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, 0)
    dev.SetRenderState(D3DRS_STENCILENABLE, 1)
    dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_EQUAL)
    for state in (D3DRS_STENCILFAIL, D3DRS_STENCILZFAIL, D3DRS_STENCILPASS):
        dev.SetRenderState(state, D3DSTENCILOP_KEEP)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)
    for bit, weight in enumerate(weights):
        dev.SetRenderState(D3DRS_STENCILMASK, 1 << bit)
        dev.SetRenderState(D3DRS_STENCILREF, 1 << bit)
        full["diffuse"] = weight
        draw_up(dev, D3DPT_TRIANGLESTRIP, full, RHW_DIFFUSE)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 0)


def _stencil_value(result, x, y):
    """Decode _stencil_visualise's picture at (x, y)."""
    r, g, b, _ = (int(c) for c in result.rgba[y, x])
    return (r >> 5) | (g >> 5) << 3 | (b >> 6) << 6


@pytest.mark.parametrize("op", list(STENCIL_OPS))
def test_stencil_ops(d3d9_compare, op):
    code = STENCIL_OPS[op]

    def scene(dev):
        dev.SetRenderState(D3DRS_STENCILENABLE, 1)
        dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_ALWAYS)
        dev.SetRenderState(D3DRS_STENCILREF, 0x1C5)        # masked to 8 bits when used
        dev.SetRenderState(D3DRS_STENCILWRITEMASK, 0xF3)
        dev.SetRenderState(D3DRS_STENCILPASS, code)
        dev.SetRenderState(D3DRS_STENCILZFAIL, code)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
        _layers(dev)
        draw_up(dev, D3DPT_TRIANGLELIST, LAYERS[:6], RHW_DIFFUSE)
        _stencil_visualise(dev)
    cmp = d3d9_compare(scene, clear_stencil=2, **SIZE)
    # (23, 0) is covered by no triangle: the cleared stencil value stays.
    assert _stencil_value(cmp.ref, 23, 0) == 2


@pytest.mark.parametrize("func", range(1, 9))
def test_stencil_func_and_mask(d3d9_compare, func):
    def scene(dev):
        dev.SetRenderState(D3DRS_STENCILENABLE, 1)
        dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_ALWAYS)
        dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
        _layers(dev)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
        dev.SetRenderState(D3DRS_STENCILFUNC, func)
        dev.SetRenderState(D3DRS_STENCILREF, 0x102)
        dev.SetRenderState(D3DRS_STENCILMASK, 0x03)
        dev.SetRenderState(D3DRS_STENCILFAIL, D3DSTENCILOP_INVERT)
        dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_KEEP)
        moved = LAYERS.copy()
        moved["position"][:, 0] = 23 - moved["position"][:, 0]
        moved["diffuse"] = 0xFF808080
        draw_up(dev, D3DPT_TRIANGLELIST, moved, RHW_DIFFUSE)
        _stencil_visualise(dev)
    d3d9_compare(scene, count_samples=True, **SIZE)


def test_two_sided_stencil(d3d9_compare):
    """Clockwise triangles increment, counter-clockwise ones decrement (wrapping)."""
    def scene(dev):
        dev.SetRenderState(D3DRS_STENCILENABLE, 1)
        dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, 1)
        dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_ALWAYS)
        dev.SetRenderState(D3DRS_CCW_STENCILFUNC, D3DCMP_ALWAYS)
        dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
        dev.SetRenderState(D3DRS_CCW_STENCILPASS, D3DSTENCILOP_DECR)
        dev.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_REPLACE)
        dev.SetRenderState(D3DRS_CCW_STENCILZFAIL, D3DSTENCILOP_ZERO)
        dev.SetRenderState(D3DRS_STENCILREF, 7)
        dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
        _layers(dev)
        moved = LAYERS.copy()
        moved["position"][:, 1] = 23 - moved["position"][:, 1]      # mirrored: the windings flip
        draw_up(dev, D3DPT_TRIANGLELIST, moved, RHW_DIFFUSE)
        _stencil_visualise(dev)
    d3d9_compare(scene, clear_stencil=1, **SIZE)


def test_occlusion_query(d3d9_compare):
    """The scene's own query: equal counts on both devices, and a count that is exact."""
    def scene(dev):
        query = dev.CreateQuery(D3DQUERYTYPE_OCCLUSION)
        query.Issue(D3DISSUE_BEGIN)
        dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
        # A pixel-aligned 10 x 6 rectangle: exactly 60 samples.
        rect = vertices(RHW_DIFFUSE, [(2.5, 3.5, 0, 1, 0xFFFFFFFF), (12.5, 3.5, 0, 1, 0xFFFFFFFF),
                                      (2.5, 9.5, 0, 1, 0xFFFFFFFF), (12.5, 9.5, 0, 1, 0xFFFFFFFF)])
        draw_up(dev, D3DPT_TRIANGLESTRIP, rect, RHW_DIFFUSE)
        query.Issue(D3DISSUE_END)
        hr, count = query.GetData(4, D3DGETDATA_FLUSH)
        query.Release()
        return hr, count
    cmp = d3d9_compare(scene, **SIZE)
    assert cmp.ref.value == (D3D_OK, 60)
