"""REF == HAL, exactly: alpha test, blending (every factor and op, separate alpha,
BLENDFACTOR), colour write masks, scissor, sRGB write, every render-target format."""

import numpy as np
import pytest

import pyd3d9.constants
from pyd3d9.constants import *
from pyd3d9.structs import RECT
from pyd3d9.testing import draw_up, vertices

SIZE = dict(width=24, height=24)
RHW_DIFFUSE = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
RHW_DIFFUSE_SPECULAR = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR
CLEAR = 0x80406080

# Overlapping triangles whose colours and alphas vary across them.
SHAPES = vertices(RHW_DIFFUSE, [
    (0, 0, 0.5, 1, 0x00FF0000), (24, 0, 0.5, 1, 0xFFFF8000), (0, 24, 0.5, 1, 0x80FF00FF),
    (24, 24, 0.5, 1, 0x2000FF00), (24, 2, 0.5, 1, 0xC000FFFF), (2, 16, 0.5, 1, 0x60FFFFFF),
    (12, 1, 0.5, 1, 0xFF0000FF), (23, 23, 0.5, 1, 0x10102030), (1, 23, 0.5, 1, 0xE0F0F0F0),
])
BLENDS = ["ZERO", "ONE", "SRCCOLOR", "INVSRCCOLOR", "SRCALPHA", "INVSRCALPHA", "DESTALPHA", "INVDESTALPHA",
          "DESTCOLOR", "INVDESTCOLOR", "SRCALPHASAT", "BOTHSRCALPHA", "BOTHINVSRCALPHA", "BLENDFACTOR",
          "INVBLENDFACTOR"]
BLEND_CODE = dict(zip(BLENDS, range(1, 16)))


def _shapes(dev):
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    draw_up(dev, D3DPT_TRIANGLELIST, SHAPES, RHW_DIFFUSE)


def _blend(dev, src, dest, op=D3DBLENDOP_ADD):
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
    dev.SetRenderState(D3DRS_SRCBLEND, src)
    dev.SetRenderState(D3DRS_DESTBLEND, dest)
    dev.SetRenderState(D3DRS_BLENDOP, op)
    dev.SetRenderState(D3DRS_BLENDFACTOR, 0x9040C0FF)


@pytest.mark.parametrize("func", range(1, 9), ids=["never", "less", "equal", "lessequal", "greater",
                                                   "notequal", "greaterequal", "always"])
def test_alpha_test(d3d9_compare, func):
    def scene(dev):
        dev.SetRenderState(D3DRS_ALPHATESTENABLE, 1)
        dev.SetRenderState(D3DRS_ALPHAFUNC, func)
        dev.SetRenderState(D3DRS_ALPHAREF, 0x180)        # used as 0x80 (spec §12.10)
        _shapes(dev)
    # NEVER discards every fragment: the blank picture (and 0 samples) is what it must give.
    cmp = d3d9_compare(scene, clear=CLEAR, count_samples=True, allow_blank=func == D3DCMP_NEVER, **SIZE)
    assert (cmp.ref.samples == 0) == (func == D3DCMP_NEVER)


@pytest.mark.parametrize("src", BLENDS)
def test_src_blend(d3d9_compare, src):
    def scene(dev):
        _blend(dev, BLEND_CODE[src], D3DBLEND_INVSRCALPHA)
        _shapes(dev)
    d3d9_compare(scene, clear=CLEAR, **SIZE)


# D3D9 defines BOTHSRCALPHA / BOTHINVSRCALPHA only as SRCBLEND ("supported only for the
# D3DRS_SRCBLEND render state"); as DESTBLEND the pipeline contract (§9) gives them their
# destination half: BOTHSRCALPHA = 1 - As, BOTHINVSRCALPHA = As.
DEST_BLENDS = BLENDS


@pytest.mark.parametrize("dest", DEST_BLENDS)
def test_dest_blend(d3d9_compare, dest):
    def scene(dev):
        _blend(dev, D3DBLEND_SRCALPHA, BLEND_CODE[dest])
        _shapes(dev)
    d3d9_compare(scene, clear=CLEAR, **SIZE)


@pytest.mark.parametrize("op", range(1, 6), ids=["add", "subtract", "revsubtract", "min", "max"])
def test_blend_op(d3d9_compare, op):
    def scene(dev):
        _blend(dev, D3DBLEND_SRCCOLOR, D3DBLEND_DESTALPHA, op)
        _shapes(dev)
    d3d9_compare(scene, clear=CLEAR, **SIZE)


def test_separate_alpha_blend(d3d9_compare):
    def scene(dev):
        _blend(dev, D3DBLEND_SRCALPHA, D3DBLEND_INVSRCALPHA)
        dev.SetRenderState(D3DRS_SEPARATEALPHABLENDENABLE, 1)
        dev.SetRenderState(D3DRS_SRCBLENDALPHA, D3DBLEND_DESTCOLOR)
        dev.SetRenderState(D3DRS_DESTBLENDALPHA, D3DBLEND_ONE)
        dev.SetRenderState(D3DRS_BLENDOPALPHA, D3DBLENDOP_REVSUBTRACT)
        _shapes(dev)
    d3d9_compare(scene, clear=CLEAR, **SIZE)


def test_destalpha_without_alpha_channel(d3d9_compare):
    """X8R8G8B8 has no alpha: DESTALPHA reads 1, INVDESTALPHA 0 (spec §12.11). With
    src = DESTALPHA and dest = INVDESTALPHA the blend gives the source colour exactly, so the
    picture is the one drawn without blending; the reverse pair keeps the target unchanged
    (the scene still passes its fragments: the samples are counted)."""
    def scene(dev):
        _blend(dev, D3DBLEND_DESTALPHA, D3DBLEND_INVDESTALPHA)
        _shapes(dev)

    def unblended(dev):
        _shapes(dev)

    def reverse(dev):
        _blend(dev, D3DBLEND_INVDESTALPHA, D3DBLEND_DESTALPHA)
        _shapes(dev)
    cmp = d3d9_compare(scene, clear=CLEAR, fmt=D3DFMT_X8R8G8B8, **SIZE)
    plain = d3d9_compare(unblended, clear=CLEAR, fmt=D3DFMT_X8R8G8B8, **SIZE)
    assert np.array_equal(cmp.ref.raw, plain.ref.raw)
    # Blending the destination onto itself leaves every pixel as cleared: blank is the point.
    kept = d3d9_compare(reverse, clear=CLEAR, fmt=D3DFMT_X8R8G8B8, count_samples=True, allow_blank=True, **SIZE)
    assert kept.ref.pixel(20, 20) == 0xFF406080 and kept.ref.samples > 0


@pytest.mark.parametrize("mask", [0, 0x1, 0x6, 0x8, 0xF], ids=["none", "r", "gb", "a", "all"])
def test_color_write_enable(d3d9_compare, mask):
    def scene(dev):
        dev.SetRenderState(D3DRS_COLORWRITEENABLE, mask)
        _blend(dev, D3DBLEND_SRCALPHA, D3DBLEND_INVSRCALPHA)
        _shapes(dev)
    # An empty mask writes no channel, so the picture stays blank; the fragments still pass.
    cmp = d3d9_compare(scene, clear=CLEAR, count_samples=True, allow_blank=mask == 0, **SIZE)
    assert cmp.ref.samples > 0


def test_scissor(d3d9_compare):
    def scene(dev):
        dev.SetScissorRect(RECT(left=3, top=5, right=17, bottom=20))
        dev.SetRenderState(D3DRS_SCISSORTESTENABLE, 1)
        dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF204020, 1.0, 0)      # cleared inside the rect only
        _shapes(dev)
    cmp = d3d9_compare(scene, clear=CLEAR, **SIZE)
    assert cmp.ref.pixel(2, 10) == CLEAR and cmp.ref.pixel(16, 19) != CLEAR


@pytest.mark.parametrize("blend", [False, True], ids=["opaque", "blended"])
def test_srgb_write(d3d9_compare, blend):
    def scene(dev):
        dev.SetRenderState(D3DRS_SRGBWRITEENABLE, 1)
        if blend:
            _blend(dev, D3DBLEND_SRCALPHA, D3DBLEND_INVSRCALPHA)
        _shapes(dev)
    d3d9_compare(scene, clear=CLEAR, **SIZE)


def test_specular_add(d3d9_compare):
    tris = vertices(RHW_DIFFUSE_SPECULAR, [(0, 0, 0.5, 1, 0x80FF4000, 0xFF808080), (24, 0, 0.5, 1, 0x40102030, 0x00FFFFFF),
                                           (0, 24, 0.5, 1, 0xFF00FF00, 0x80400040)])

    def scene(dev):
        dev.SetRenderState(D3DRS_SPECULARENABLE, 1)
        draw_up(dev, D3DPT_TRIANGLELIST, tris, RHW_DIFFUSE_SPECULAR)
    d3d9_compare(scene, **SIZE)


RT_FORMATS = ["A8R8G8B8", "X8R8G8B8", "R5G6B5", "X1R5G5B5", "A1R5G5B5", "A4R4G4B4", "A2R10G10B10",
              "A16B16G16R16", "R16F", "G16R16F", "A16B16G16R16F", "R32F", "G32R32F", "A32B32G32R32F"]
RT_CODE = {name: getattr(pyd3d9.constants, "D3DFMT_" + name) for name in RT_FORMATS}


@pytest.mark.parametrize("fmt", RT_FORMATS)
def test_render_target_format(d3d9_compare, fmt):
    """Opaque and blended drawing into every render-target format (via CreateRenderTarget
    for the ones a back buffer cannot have)."""
    def scene(dev):
        _shapes(dev)
        _blend(dev, D3DBLEND_SRCALPHA, D3DBLEND_INVSRCALPHA)
        shifted = SHAPES.copy()
        shifted["position"][:, 1] = 23 - shifted["position"][:, 1]
        draw_up(dev, D3DPT_TRIANGLELIST, shifted, RHW_DIFFUSE)
    d3d9_compare(scene, clear=CLEAR, fmt=RT_CODE[fmt], **SIZE)
