"""Vertex shaders in REF draws (contract §17): inputs by dcl usage, outputs into the
layout by register (SM2) or usage (SM3), oD# saturation before vs_3_0 only, the unwritten-oD0
rule, texture coordinates unclamped, oFog, oPts, clip-space user planes, POSITIONT skipping
the shader, FLAT shading of colours only. Expected pixels are hand-computed values packed
as contract §8 does (`sd_helpers.argb`)."""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DCLIPPLANE0, D3DFOG_LINEAR, D3DFOG_NONE,
                              D3DFVF_DIFFUSE, D3DFVF_TEX1, D3DFVF_XYZ, D3DFVF_XYZRHW,
                              D3DPT_POINTLIST, D3DRS_CLIPPLANEENABLE,
                              D3DRS_FOGCOLOR, D3DRS_FOGENABLE, D3DRS_FOGTABLEMODE,
                              D3DRS_FOGVERTEXMODE, D3DRS_POINTSIZE_MAX, D3DRS_SHADEMODE,
                              D3DSHADE_FLAT, D3DSHADE_GOURAUD, D3DTS_VIEW)
from pyd3d9.testing import vertices
from pyd3d9.testing.matrices import translation
from sd_helpers import argb, clip_quad, draw_strip, render, shaders

BLACK = 0xFF000000
XYZ_DIFFUSE = D3DFVF_XYZ | D3DFVF_DIFFUSE
PASS_COLOUR = "ps_2_0\ndcl v0\nmov oC0, v0\n"


def test_oD0_feeds_the_fixed_function_stages_saturated():
    """vs_2_0 + the fixed-function pixel stage: stage 0 (MODULATE with no texture) passes the
    diffuse, oD0 = c0 = (1.5, 0.5, -0.25, 0.75) saturated per component."""
    def scene(dev, keep):
        shaders(dev, keep, "vs_2_0\ndcl_position v0\nmov oPos, v0\nmov oD0, c0\n")
        dev.SetVertexShaderConstantF(0, [1.5, 0.5, -0.25, 0.75], 1)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    px, _ = render(scene)
    assert (px == argb(1.0, 0.5, 0.0, 0.75)).all()


def test_vs_3_0_colour_outputs_are_not_clamped():
    """The same colour through vs_3_0 / ps_3_0 reaches the pixel shader unclamped:
    (1.5, 0.5, -0.25, 0.75) · (0.5, 0.5, -1, 1) = (0.75, 0.25, 0.25, 0.75)."""
    vs = ("vs_3_0\ndcl_position v0\ndcl_position o0\ndcl_color o1\nmov o0, v0\nmov o1, c0\n")
    ps = "ps_3_0\ndef c0, 0.5, 0.5, -1, 1\ndcl_color v0\nmul oC0, v0, c0\n"

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        dev.SetVertexShaderConstantF(0, [1.5, 0.5, -0.25, 0.75], 1)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    px, _ = render(scene)
    assert (px == argb(0.75, 0.25, 0.25, 0.75)).all()


def test_unwritten_oD0_is_white_and_unwritten_oD1_is_zero():
    def ffp(dev, keep):
        shaders(dev, keep, "vs_2_0\ndcl_position v0\nmov oPos, v0\n")
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)

    def specular(dev, keep):
        shaders(dev, keep, "vs_2_0\ndcl_position v0\nmov oPos, v0\n",
                "ps_2_0\ndcl v1\nmov oC0, v1\n")
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    assert (render(ffp)[0] == 0xFFFFFFFF).all()
    assert (render(specular, clear=0xFF123456)[0] == 0x00000000).all()


def test_inputs_come_from_the_declaration_by_usage():
    """dcl_texcoord v7 reads the TEXCOORD0 element (u, v) = (0.25, 0.5) as (u, v, 0, 1);
    dcl_normal v1, which the FVF does not have, reads 0."""
    vs = ("vs_2_0\ndcl_position v3\ndcl_texcoord v7\ndcl_normal v1\nmov oPos, v3\n"
          "add oD0, v7, v1\n")

    def scene(dev, keep):
        shaders(dev, keep, vs, PASS_COLOUR)
        draw_strip(dev, clip_quad(D3DFVF_XYZ | D3DFVF_TEX1, uv=[(0.25, 0.5)] * 4),
                   D3DFVF_XYZ | D3DFVF_TEX1)
    assert (render(scene)[0] == argb(0.25, 0.5, 0.0, 1.0)).all()


def test_texture_coordinates_are_not_clamped():
    """oT0 = (2, -1, 0.5, 1) reaches t0 as it is: t0 · (0.25, -0.5, 1, 1) = (0.5, 0.5, 0.5, 1)."""
    vs = "vs_2_0\ndef c0, 2, -1, 0.5, 1\ndcl_position v0\nmov oPos, v0\nmov oT0, c0\n"
    ps = "ps_2_0\ndef c1, 0.25, -0.5, 1, 1\ndcl t0\nmul oC0, t0, c1\n"

    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    assert (render(scene)[0] == argb(0.5, 0.5, 0.5, 1.0)).all()


def test_positiont_skips_the_vertex_shader():
    """XYZRHW vertices are drawn by the fixed-function path: the vertex colour, not oD0."""
    data = vertices(D3DFVF_XYZRHW | D3DFVF_DIFFUSE,
                    [(-0.5, -0.5, 0.5, 1, 0xFF00FF00), (7.5, -0.5, 0.5, 1, 0xFF00FF00),
                     (-0.5, 7.5, 0.5, 1, 0xFF00FF00), (7.5, 7.5, 0.5, 1, 0xFF00FF00)])

    def scene(dev, keep):
        shaders(dev, keep, "vs_2_0\ndef c0, 1, 0, 0, 1\nmov oPos, c0\nmov oD0, c0\n")
        draw_strip(dev, data, D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    assert (render(scene)[0] == 0xFF00FF00).all()


def test_vertex_fog_comes_from_oFog():
    """FOGENABLE with a vertex mode and no table mode: f = oFog.x = 0.25 for every vertex,
    rgb = f·rgb + (1 − f)·FOGCOLOR = (0.25, 0.25, 1) for white on blue fog, with and without
    a ps_2_0; a ps_3_0 gets no fixed-function fog."""
    vs2 = "vs_2_0\ndef c0, 0.25, 1, 1, 1\ndcl_position v0\nmov oPos, v0\nmov oD0, c0.y\nmov oFog, c0.x\n"

    def fogged(vs, ps):
        def scene(dev, keep):
            shaders(dev, keep, vs, ps)
            dev.SetRenderState(D3DRS_FOGENABLE, 1)
            dev.SetRenderState(D3DRS_FOGCOLOR, 0xFF0000FF)
            dev.SetRenderState(D3DRS_FOGVERTEXMODE, D3DFOG_LINEAR)
            dev.SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_NONE)
            draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
        return render(scene)[0]
    expected = argb(0.25, 0.25, 1.0, 1.0)
    assert (fogged(vs2, None) == expected).all()
    assert (fogged(vs2, PASS_COLOUR) == expected).all()
    vs3 = ("vs_3_0\ndef c0, 0.25, 1, 1, 1\ndcl_position v0\ndcl_position o0\ndcl_fog o1\n"
           "mov o0, v0\nmov o1, c0.x\n")
    ps3 = "ps_3_0\ndef c0, 1, 1, 1, 1\nmov oC0, c0\n"
    assert (fogged(vs3, ps3) == 0xFFFFFFFF).all()


def _point_pixels(vs, max_size=None):
    def scene(dev, keep):
        shaders(dev, keep, vs, "ps_2_0\ndef c0, 1, 1, 1, 1\nmov oC0, c0\n")
        if max_size is not None:
            dev.SetRenderState(D3DRS_POINTSIZE_MAX, np.float32(max_size).view(np.uint32).item())
        data = vertices(XYZ_DIFFUSE, [(0.0, 0.0, 0.5, 0xFFFFFFFF)])
        dev.SetFVF(XYZ_DIFFUSE)
        dev.DrawPrimitiveUP(D3DPT_POINTLIST, 1, data, data.dtype.itemsize)
    px = render(scene)[0]
    return sorted(zip(*np.nonzero(px == 0xFFFFFFFF)))


def test_point_size_comes_from_oPts():
    """oPts.x = 3 at screen (4, 4): the square [2.5, 5.5)² covers pixels 3..5 (contract §6);
    without oPts it is D3DRS_POINTSIZE (1: pixel (4, 4)); POINTSIZE_MAX still clamps."""
    vs = "vs_2_0\ndef c0, 3, 0, 0, 0\ndcl_position v0\nmov oPos, v0\nmov oPts, c0.x\n"
    assert _point_pixels(vs) == [(y, x) for y in (3, 4, 5) for x in (3, 4, 5)]
    assert _point_pixels("vs_2_0\ndcl_position v0\nmov oPos, v0\n") == [(4, 4)]
    assert _point_pixels(vs, max_size=1.0) == [(4, 4)]


def test_user_clip_planes_are_in_clip_space_with_a_vertex_shader():
    """Plane (1, 0, 0, 0) keeps clip x ≥ 0: columns 4..7 (pixel 4's centre is on the clipped
    edge, a left edge). The view matrix, which moves a fixed-function (world-space) plane,
    does not move it."""
    def scene(dev, keep):
        shaders(dev, keep, "vs_2_0\ndcl_position v0\nmov oPos, v0\nmov oD0, v0.w\n")
        dev.SetTransform(D3DTS_VIEW, translation(0.5, 0.0, 0.0))
        dev.SetClipPlane(0, [1.0, 0.0, 0.0, 0.0])
        dev.SetRenderState(D3DRS_CLIPPLANEENABLE, D3DCLIPPLANE0)
        draw_strip(dev, clip_quad(), XYZ_DIFFUSE)
    px = render(scene)[0]
    assert (px[:, 4:] == 0xFFFFFFFF).all() and (px[:, :4] == BLACK).all()


def test_flat_shading_applies_to_colours_only():
    """SHADEMODE FLAT: oD0 comes from the provoking vertex (strip triangle 0: vertex 0 red;
    triangle 1: vertex 1 green); oT0 is still interpolated (the FLAT and GOURAUD pictures of
    t0 are the same and not uniform)."""
    colours = (0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF)
    vs = "vs_2_0\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmov oD0, v1\nmov oT0, v1\n"

    def picture(ps, mode):
        def scene(dev, keep):
            shaders(dev, keep, vs, ps)
            dev.SetRenderState(D3DRS_SHADEMODE, mode)
            draw_strip(dev, clip_quad(colours=colours), XYZ_DIFFUSE)
        return render(scene)[0]
    flat = picture(PASS_COLOUR, D3DSHADE_FLAT)
    assert flat[0, 0] == 0xFFFF0000 and flat[7, 7] == 0xFF00FF00
    assert set(np.unique(flat)) == {0xFFFF0000, 0xFF00FF00}
    texcoord_ps = "ps_2_0\ndcl t0\nmov oC0, t0\n"
    t_flat, t_smooth = picture(texcoord_ps, D3DSHADE_FLAT), picture(texcoord_ps, D3DSHADE_GOURAUD)
    assert (t_flat == t_smooth).all() and len(np.unique(t_flat)) > 8


def test_wrap_applies_to_shader_texture_coordinates_as_to_fixed_function_ones():
    """D3DRS_WRAP0 on u going 0.8 → 1.6 (wrapped: the short way, 0.8 → 0.6): a vs_2_0
    passing the coordinate to the fixed-function stages (stage 0, TEXCOORDINDEX 0) and to a
    ps_2_0's t0 draws what the fixed-function vertex stage draws with the same coordinates,
    and not the unwrapped picture."""
    from pyd3d9.constants import D3DRS_WRAP0, D3DWRAPCOORD_0
    uv = [(0.8, 0.0), (1.6, 0.0), (0.8, 1.0), (1.6, 1.0)]
    data = clip_quad(D3DFVF_XYZ | D3DFVF_TEX1, uv=uv)
    vs = "vs_2_0\ndcl_position v0\ndcl_texcoord v1\nmov oPos, v0\nmov oT0, v1\n"
    coordinate = "ps_2_0\ndcl t0\nfrc r0, t0\nmov oC0, r0\n"

    def picture(vs_source, ps_source, wrap):
        def scene(dev, keep):
            from pyd3d9.constants import (D3DTA_TEXTURE, D3DTOP_SELECTARG1, D3DTSS_COLORARG1,
                                          D3DTSS_COLOROP)
            shaders(dev, keep, vs_source, ps_source)
            dev.SetRenderState(D3DRS_WRAP0, D3DWRAPCOORD_0 if wrap else 0)
            dev.SetTexture(0, _ramp(dev, keep))
            dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
            dev.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE)
            draw_strip(dev, data, D3DFVF_XYZ | D3DFVF_TEX1)
        return render(scene)[0]
    ffp = picture(None, None, True)
    assert (picture(vs, None, True) == ffp).all()
    assert not (picture(vs, None, False) == ffp).all()
    assert (picture(vs, coordinate, True) == picture(None, coordinate, True)).all()
    assert not (picture(vs, coordinate, True) == picture(vs, coordinate, False)).all()


def _ramp(dev, keep):
    """An 8×1 texture of 8 grey levels: where a coordinate lands shows in the picture."""
    from pyd3d9.constants import D3DFMT_A8R8G8B8, D3DPOOL_MANAGED
    tex = dev.CreateTexture(8, 1, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    keep.append(tex)
    words = np.array([[0xFF000000 | (32 * k) * 0x010101 for k in range(8)]], "<u4")
    with tex.locked(0) as lr:
        lr.pBits[:1, :32] = words.view(np.uint8).reshape(1, 32)
    return tex
