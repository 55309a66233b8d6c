"""Pixel shaders in REF draws (contract §17): inputs by register (ps_2_x) and usage
(ps_3_0), vPos, vFace, texture sampling through REF's sampler (unbound: (0, 0, 0, 1)),
texkill, oDepth, oC0/oC1 to two render targets. Expected pixels are hand-computed and
packed as contract §8 does (`sd_helpers.argb`)."""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DFMT_A8R8G8B8, D3DFVF_DIFFUSE, D3DFVF_TEX1, D3DFVF_TEX2,
                              D3DFVF_XYZ, D3DFVF_XYZRHW, D3DMULTISAMPLE_NONE, D3DPOOL_MANAGED,
                              D3DPT_TRIANGLELIST, D3DCLEAR_ZBUFFER)
from pyd3d9.testing import read_render_target, vertices
from sd_helpers import argb, clip_quad, draw_strip, render, shaders

BLACK = 0xFF000000
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
VS_POS = "vs_2_0\ndcl_position v0\nmov oPos, v0\n"
VS3_POS = "vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n"


def test_fixed_function_vertices_feed_t_n_from_stage_n():
    """XYZRHW | TEX2 with a ps_2_0 reading t1: stage 1's coordinate (0.25, 0.75), though
    stage 1's COLOROP is DISABLE, with z, w filled from (0, 0, 0, 1)."""
    rows = [(x, y, 0.5, 1.0, 0.0, 0.0, 0.25, 0.75)
            for x, y in ((-0.5, -0.5), (7.5, -0.5), (-0.5, 7.5), (7.5, 7.5))]
    data = vertices(D3DFVF_XYZRHW | D3DFVF_TEX2, rows)

    def scene(dev, keep):
        shaders(dev, keep, None, "ps_2_0\ndcl t1\nmov oC0, t1\n")
        draw_strip(dev, data, D3DFVF_XYZRHW | D3DFVF_TEX2)
    assert (render(scene)[0] == argb(0.25, 0.75, 0.0, 1.0)).all()


def test_ps_3_0_inputs_link_by_usage_and_unfed_ones_read_zero():
    vs = ("vs_3_0\ndef c1, 0.25, 0.5, 0.75, 1\ndcl_position v0\ndcl_position o0\n"
          "dcl_texcoord3 o5\nmov o0, v0\nmov o5, c1\n")
    ps = "ps_3_0\ndcl_texcoord3 v2\ndcl_texcoord5 v3\nadd oC0, v2, v3\n"

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    assert (render(scene)[0] == argb(0.25, 0.5, 0.75, 1.0)).all()


def test_vpos_is_the_integer_pixel_position():
    ps = ("ps_3_0\ndef c0, 0.125, 0.0625, 0, 1\ndcl vPos.xy\nmul r0.xy, vPos, c0\n"
          "mov r0.zw, c0\nmov oC0, r0\n")

    def scene(dev, keep):
        shaders(dev, keep, VS3_POS, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    px = render(scene)[0]
    expected = np.array([[argb(np.float32(x) * np.float32(0.125), np.float32(y) * np.float32(0.0625),
                               0.0, 1.0) for x in range(8)] for y in range(8)], np.uint32)
    np.testing.assert_array_equal(px, expected)


def test_vface_is_positive_for_clockwise_triangles():
    """Screen-space clockwise (D3D9's front) gives vFace ≥ 0 → red, counter-clockwise green."""
    ps = "ps_3_0\ndef c0, 1, 0, 0, 1\ndef c1, 0, 1, 0, 1\ndcl vFace\ncmp oC0, vFace, c0, c1\n"
    tris = [(-1, 1), (0, 1), (-1, -1),          # screen (0,0) (4,0) (0,8): clockwise
            (1, 1), (0, 1), (1, -1)]            # screen (8,0) (4,0) (8,8): counter-clockwise
    data = vertices(XYZ_DIFFUSE, [(x, y, 0.5, 0xFFFFFFFF) for x, y in tris])

    def scene(dev, keep):
        shaders(dev, keep, VS3_POS, ps)
        dev.SetFVF(XYZ_DIFFUSE)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, data, data.dtype.itemsize)
    px = render(scene)[0]
    assert px[1, 0] == 0xFFFF0000 and px[1, 7] == 0xFF00FF00


def _texture(dev, keep, texels):
    tex = dev.CreateTexture(2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    keep.append(tex)
    with tex.locked(0) as lr:
        lr.pBits[:2, :8] = np.array(texels, "<u4").view(np.uint8).reshape(2, 8)
    return tex


def test_texld_samples_through_refs_sampler():
    """A 2×2 point-sampled texture over the target (u = x/8 at pixel centres): each quadrant
    one texel; s1 has no texture and reads (0, 0, 0, 1), added to it."""
    ps = ("ps_2_0\ndcl t0\ndcl_2d s0\ndcl_2d s1\ntexld r0, t0, s0\ntexld r1, t0, s1\n"
          "add r0, r0, r1\nmov oC0, r0\n")
    vs = "vs_2_0\ndcl_position v0\ndcl_texcoord v1\nmov oPos, v0\nmov oT0, v1\n"
    texels = [[0x80FF0000, 0x8000FF00], [0x800000FF, 0x80FFFFFF]]

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        dev.SetTexture(0, _texture(dev, keep, texels))
        draw_strip(dev, clip_quad(D3DFVF_XYZ | D3DFVF_TEX1), D3DFVF_XYZ | D3DFVF_TEX1)
    px = render(scene)[0]
    # alpha: 128/255 + 1 (the unbound sampler's alpha) packs to 0xFF
    for (y, x), texel in (((1, 1), 0xFF0000), ((1, 6), 0x00FF00), ((6, 1), 0x0000FF),
                          ((6, 6), 0xFFFFFF)):
        assert px[y, x] == 0xFF000000 | texel, (y, x)


def test_texkill_leaves_the_pixel_unwritten():
    """t0 = (clip x, 1, 1, 1); texkill (t0 − (0.3, 0, 0, 0)) kills the pixels whose centre
    has clip x = x/4 − 1 < 0.3: columns 0..5; columns 6, 7 are written."""
    vs = ("vs_2_0\ndef c0, 1, 1, 1, 1\ndcl_position v0\nmov oPos, v0\nmov oT0, c0\n"
          "mov oT0.x, v0.x\n")
    ps = ("ps_2_0\ndef c0, 0.3, 0, 0, 0\ndef c1, 1, 1, 1, 1\ndcl t0\nsub r0, t0, c0\n"
          "texkill r0\nmov oC0, c1\n")

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    px = render(scene)[0]
    assert (px[:, 6:] == 0xFFFFFFFF).all() and (px[:, :6] == BLACK).all()


def test_odepth_replaces_the_depth_the_output_merger_tests():
    """Depth cleared to 0.5, ZFUNC LESSEQUAL: the quad at z 0.25 passes, but not with
    oDepth = 0.75; oDepth = 0.4 passes again."""
    def drawn(ps):
        def scene(dev, keep):
            dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.5, 0)
            shaders(dev, keep, VS_POS, ps)
            draw_strip(dev, clip_quad(z=0.25), XYZ_DIFFUSE)
        return render(scene)[0]
    white = "ps_2_0\ndef c1, 1, 1, 1, 1\n{}mov oC0, c1\n"
    assert (drawn(white.format("")) == 0xFFFFFFFF).all()
    assert (drawn(white.format("def c0, 0.75, 0, 0, 0\nmov oDepth, c0.x\n")) == BLACK).all()
    assert (drawn(white.format("def c0, 0.4, 0, 0, 0\nmov oDepth, c0.x\n")) == 0xFFFFFFFF).all()


def test_oC0_and_oC1_go_to_their_render_targets():
    ps = ("ps_2_0\ndef c0, 1, 0, 0, 1\ndef c1, 0, 0.5, 1, 0.25\nmov oC0, c0\nmov oC1, c1\n")

    def scene(dev, keep):
        rt1 = dev.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, True)
        keep.append(rt1)
        dev.SetRenderTarget(1, rt1)
        shaders(dev, keep, VS_POS, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
        second = read_render_target(dev, 1).raw.view("<u4").reshape(8, 8).copy()
        dev.SetRenderTarget(1, None)
        return second
    px, second = render(scene)
    assert (px == 0xFFFF0000).all()
    assert (second == argb(0.0, 0.5, 1.0, 0.25)).all()


def test_colour_inputs_of_ps_2_0_are_the_saturated_oD():
    """v0 of a ps_2_0 is oD0 after the vertex stage's saturation: 2 · sat(0.75) = 1.5 → 1,
    2 · sat(-1) = 0."""
    vs = "vs_2_0\ndef c0, 0.75, -1, 0.25, 1\ndcl_position v0\nmov oPos, v0\nmov oD0, c0\n"
    ps = "ps_2_0\ndcl v0\nadd r0, v0, v0\nmov oC0, r0\n"

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    assert (render(scene)[0] == argb(1.0, 0.0, 0.5, 1.0)).all()


def test_table_fog_blends_after_a_ps_2_0():
    """FOGTABLEMODE LINEAR, FOGSTART 0, FOGEND 1: at depth 0.25 f = (1 − 0.25) / 1 = 0.75, so
    white becomes 0.75·white + 0.25·blue = (0.75, 0.75, 1)."""
    from pyd3d9.constants import (D3DFOG_LINEAR, D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_FOGEND,
                                  D3DRS_FOGSTART, D3DRS_FOGTABLEMODE)

    def scene(dev, keep):
        shaders(dev, keep, VS_POS, "ps_2_0\ndef c0, 1, 1, 1, 1\nmov oC0, c0\n")
        dev.SetRenderState(D3DRS_FOGENABLE, 1)
        dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF0000FF)
        dev.SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_LINEAR)
        dev.SetRenderState(D3DRS_FOGSTART, np.float32(0.0).view(np.uint32).item())
        dev.SetRenderState(D3DRS_FOGEND, np.float32(1.0).view(np.uint32).item())
        draw_strip(dev, clip_quad(z=0.25), XYZ_DIFFUSE)
    assert (render(scene)[0] == argb(0.75, 0.75, 1.0, 1.0)).all()


def test_vs_3_0_texldl_reads_the_vertex_texture_sampler():
    """texldl from D3DVERTEXTEXTURESAMPLER0 (257) at lod 0: the 2×2 texture's texel (0, 0),
    passed to the pixel shader as a colour."""
    vs = ("vs_3_0\ndef c0, 0.25, 0.25, 0, 0\ndcl_position v0\ndcl_2d s0\ndcl_position o0\n"
          "dcl_color o1\nmov o0, v0\ntexldl o1, c0, s0\n")
    ps = "ps_3_0\ndcl_color v0\nmov oC0, v0\n"
    texels = [[0xFF336699, 0xFFFFFFFF], [0xFFFFFFFF, 0xFFFFFFFF]]

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        dev.SetTexture(257, _texture(dev, keep, texels))
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
        dev.SetTexture(257, None)
    assert (render(scene)[0] == 0xFF336699).all()
