"""REF draws lit vertices: exact pixels of contract §11.2-11.3 scenes (spec §5, §12.2-12.5).

Points (POINTSIZE 1, one pixel each, attributes not interpolated) and a FLAT triangle carry
the vertex stage's lit colour to the target unchanged, so each pixel is `unorm8` of the
lighting formula evaluated by hand in float64.
"""

import math

import numpy as np
import pytest
from ffp_ref import (DIRECTIONAL, POINT, SIZE, SPOT, argb, centre, draw, light, material, norm,
                     pixels32)
from packets_ref import TRIANGLELIST

from pyd3d9.constants import (D3DFVF_DIFFUSE, D3DFVF_NORMAL, D3DFVF_SPECULAR, D3DFVF_XYZ,
                              D3DMCS_COLOR1, D3DMCS_COLOR2, D3DRS_AMBIENT,
                              D3DRS_AMBIENTMATERIALSOURCE, D3DRS_COLORVERTEX,
                              D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE,
                              D3DRS_LIGHTING, D3DRS_LOCALVIEWER, D3DRS_NORMALIZENORMALS,
                              D3DRS_SHADEMODE, D3DRS_SPECULARENABLE, D3DSHADE_FLAT)

LIT = {D3DRS_LIGHTING: 1}
XYZ_N = D3DFVF_XYZ | D3DFVF_NORMAL
FACING = (0.0, 0.0, -1.0)                   # a normal towards the camera (−z in view space)


def lit(more: dict) -> dict:
    return {**LIT, **more}


def test_flat_triangle_directional_light():
    """Every pixel of a screen-filling FLAT triangle is the directional-light formula:
    `diffuse = Cd·Ld·(N·L)`, L = −norm(d), alpha = Cd.a (contract §11.3)."""
    rows = [(-1, 1, 0.5, *FACING), (3, 1, 0.5, *FACING), (-1, -3, 0.5, *FACING)]
    lights = [light(DIRECTIONAL, Diffuse=(1, 0.5, 0.25, 1), Direction=(0.6, 0, 0.8))]
    mat = material(diffuse=(0.9, 0.7, 0.3, 0.6))
    rt = draw(XYZ_N, rows, TRIANGLELIST, rs=lit({D3DRS_SHADEMODE: D3DSHADE_FLAT}),
              lights=lights, material=mat)
    ndl = 0.8                                # N·L = (0, 0, −1)·(−0.6, 0, −0.8)
    expected = argb(0.9 * 1 * ndl, 0.7 * 0.5 * ndl, 0.3 * 0.25 * ndl, 0.6)
    assert expected == 0x99B8470F
    assert (pixels32(rt) == expected).all()
    # LIGHTING FALSE: the same draw shows the vertex colour, the default white diffuse.
    rt = draw(XYZ_N, rows, TRIANGLELIST, rs={D3DRS_SHADEMODE: D3DSHADE_FLAT},
              lights=lights, material=mat)
    assert (pixels32(rt) == 0xFFFFFFFF).all()


def test_point_light_attenuation_and_range():
    """`att = 1/((A0 + A1·d) + A2·d²)` scales ambient and diffuse; beyond Range the light
    adds nothing, not even its ambient (contract §11.3 step 1)."""
    a0, a1, a2, rng = 0.5, 0.25, 0.125, 2.2
    ld, la = (0.9, 0.6, 0.3), (0.2, 0.4, 0.6)
    cx, cy = centre(1, 1)
    lp = (cx, cy, -1.5)
    lights = [light(POINT, Diffuse=(*ld, 1), Ambient=(*la, 1), Position=lp, Range=rng,
                    Attenuation0=a0, Attenuation1=a1, Attenuation2=a2)]
    mat = material(diffuse=(1, 1, 1, 1), ambient=(0.5, 0.5, 0.5, 1))
    pixels = [(1, 1), (1, 2), (5, 1)]
    rows = [(*centre(px, py), 0.5, *FACING) for px, py in pixels]
    out = pixels32(draw(XYZ_N, rows, lights=lights, material=mat, rs=LIT))
    for (px, py), row in zip(pixels, rows):
        dv = (lp[0] - row[0], lp[1] - row[1], lp[2] - row[2])
        d = math.sqrt(sum(c * c for c in dv))
        if d > rng:
            expected = argb(0, 0, 0, 1)
        else:
            att = 1 / (a0 + a1 * d + a2 * d * d)
            ndl = -dv[2] / d                 # N = (0, 0, −1), L = dv / d
            expected = argb(*(0.5 * la[c] * att + ld[c] * ndl * att for c in range(3)), 1)
        assert out[py, px] == expected, (px, py)
    assert out[1, 1] == argb(1.0 / 1.5 * (0.1 + 0.9), 0.8 / 1.5, 0.6 / 1.5)   # d = 2 by hand
    assert out[1, 5] == 0xFF000000                                           # d = √5 > Range


def test_spot_light_cone_and_falloff():
    """Inside Theta/2 the spot factor is 1, between the cones `((rho − cP)/(cT − cP))^Falloff`,
    outside Phi/2 nothing (contract §11.3)."""
    theta, phi, falloff = 0.5, 1.2, 2.0
    cx, cy = centre(4, 3)
    lp = (cx, cy, -1.0)
    lights = [light(SPOT, Diffuse=(1, 1, 1, 1), Position=lp, Direction=(0, 0, 1), Range=100,
                    Attenuation0=1, Theta=theta, Phi=phi, Falloff=falloff)]
    mat = material(diffuse=(0.8, 0.6, 0.4, 1))
    pixels = [(4, 3), (5, 3), (6, 3), (7, 3)]
    rows = [(*centre(px, py), 0.0, *FACING) for px, py in pixels]
    out = pixels32(draw(XYZ_N, rows, lights=lights, material=mat, rs=LIT))
    ct, cp = math.cos(theta / 2), math.cos(phi / 2)
    spots = []
    for (px, py), row in zip(pixels, rows):
        dx = row[0] - cx
        rho = 1 / math.sqrt(1 + dx * dx)     # −L·dir with L = (−dx, 0, −1)/d; N·L is rho too
        if rho > ct:
            spot = 1.0
        elif rho <= cp:
            spot = 0.0
        else:
            spot = ((rho - cp) / (ct - cp)) ** falloff
        spots.append(spot)
        assert out[py, px] == argb(0.8 * rho * spot, 0.6 * rho * spot, 0.4 * rho * spot, 1), px
    assert spots[0] == spots[1] == 1.0 and 0 < spots[2] < 1 and spots[3] == 0.0


@pytest.mark.parametrize("local_viewer", [0, 1], ids=["nonlocal", "localviewer"])
def test_specular_local_viewer(local_viewer):
    """`S = Ls·pow(N·H, Power)`, `H = norm(L + E)` with E = (0, 0, −1), or `norm(−V)` under
    LOCALVIEWER (spec §11.1); the pixel adds the specular to the (black) diffuse."""
    n = (0.6, 0.0, -0.8)
    px, py = 6, 3
    v = (*centre(px, py), 0.5)
    lights = [light(DIRECTIONAL, Specular=(1, 1, 1, 1), Direction=(0, 0, 1))]
    mat = material(diffuse=(0, 0, 0, 1), specular=(1, 0.5, 0.25, 1), power=4)
    out = pixels32(draw(XYZ_N, [(*v, *n)], lights=lights, material=mat,
                        rs=lit({D3DRS_SPECULARENABLE: 1, D3DRS_LOCALVIEWER: local_viewer})))
    e = norm(tuple(-c for c in v)) if local_viewer else (0.0, 0.0, -1.0)
    h = norm((0 + e[0], 0 + e[1], -1 + e[2]))
    p = sum(a * b for a, b in zip(n, h)) ** 4
    assert out[py, px] == argb(p, 0.5 * p, 0.25 * p, 1)
    if not local_viewer:
        assert out[py, px] == argb(0.4096, 0.2048, 0.1024, 1)        # N·H = 0.8


VD = (0x40, 0x80, 0xC0, 0x99)               # vertex diffuse bytes R, G, B, A
VS = (0x30, 0x20, 0x10, 0x80)               # vertex specular


def _dword(c):
    return (c[3] << 24) | (c[0] << 16) | (c[1] << 8) | c[2]


@pytest.mark.parametrize("case", ["defaults", "vertex_sources", "colorvertex_false"])
def test_material_sources(case):
    """D/A/E MATERIALSOURCE pick the vertex diffuse (COLOR1), vertex specular (COLOR2) or
    the material; COLORVERTEX FALSE always the material (contract §11.2)."""
    m = material(diffuse=(0.2, 0.4, 0.6, 0.55), ambient=(0.6, 0.6, 0.6, 1),
                 emissive=(0.06, 0.1, 0.17, 0))
    lights = [light(DIRECTIONAL, Diffuse=(0.5, 0.5, 0.5, 1), Ambient=(0.25, 0.25, 0.25, 1),
                    Direction=(0, 0, 1))]
    rs = dict(LIT)
    vd = tuple(b / 255 for b in VD)
    vs = tuple(b / 255 for b in VS)
    if case == "defaults":                   # DIFFUSE = COLOR1, AMBIENT/EMISSIVE = MATERIAL
        cd, ca, ce = vd, m[1], m[3]
    elif case == "vertex_sources":
        rs.update({D3DRS_DIFFUSEMATERIALSOURCE: D3DMCS_COLOR2,
                   D3DRS_AMBIENTMATERIALSOURCE: D3DMCS_COLOR1,
                   D3DRS_EMISSIVEMATERIALSOURCE: D3DMCS_COLOR2})
        cd, ca, ce = vs, vd, vs
    else:
        rs[D3DRS_COLORVERTEX] = 0
        cd, ca, ce = m[0], m[1], m[3]
    px, py = 2, 5
    rows = [(*centre(px, py), 0.5, *FACING, _dword(VD), _dword(VS))]
    out = pixels32(draw(XYZ_N | D3DFVF_DIFFUSE | D3DFVF_SPECULAR, rows, lights=lights,
                        material=m, rs=rs))
    # Ambient sum A = Ga + La·1 = 0.25, diffuse sum D = Ld·(N·L) = 0.5.
    assert out[py, px] == argb(*(ca[c] * 0.25 + cd[c] * 0.5 + ce[c] for c in range(3)), cd[3])


@pytest.mark.parametrize("normalize", [0, 1])
def test_normalize_normals_scaled_world(normalize):
    """A world scaled by 2 makes the camera-space normal (inverse transpose) half long:
    N·L is 0.5 unless NORMALIZENORMALS restores the unit normal (spec §12.2)."""
    world = np.diag([2.0, 2.0, 2.0, 1.0]).astype(np.float32)
    px, py = 3, 4
    cx, cy = centre(px, py)
    rows = [(cx / 2, cy / 2, 0.25, *FACING)]
    out = pixels32(draw(XYZ_N, rows, world=world, material=material(diffuse=(1, 1, 1, 1)),
                        lights=[light(DIRECTIONAL, Diffuse=(0.8, 0.8, 0.8, 1))],
                        rs=lit({D3DRS_NORMALIZENORMALS: normalize})))
    ndl = 1.0 if normalize else 0.5
    assert out[py, px] == argb(0.8 * ndl, 0.8 * ndl, 0.8 * ndl, 1)
    assert np.count_nonzero(out) == 1


def test_global_ambient_and_emissive():
    """No lights: `diffuse = Ca·Ga + Ce`, Ga = D3DRS_AMBIENT bytes / 255 (contract §11.2-11.3)."""
    px, py = 0, 7
    rows = [(*centre(px, py), 0.5, *FACING)]
    m = material(diffuse=(0, 0, 0, 0.8), ambient=(1, 0.5, 0.25, 1), emissive=(0.12, 0.2, 0.31, 0))
    out = pixels32(draw(XYZ_N, rows, material=m, rs=lit({D3DRS_AMBIENT: 0x00402010})))
    assert out[py, px] == argb(64 / 255 + 0.12, 0.5 * 32 / 255 + 0.2, 0.25 * 16 / 255 + 0.31, 0.8)


def test_hundred_lights_only_eight_take_part():
    """100 enabled lights: the first MaxActiveLights (8) light the vertex, the rest are
    ignored without failing the draw (contract §11.1)."""
    lights = [light(DIRECTIONAL, Diffuse=(0.05, 0.05, 0.05, 1) if i < 8 else (1, 1, 1, 1),
                    index=i) for i in range(100)]
    px, py = 5, 5
    out = pixels32(draw(XYZ_N, [(*centre(px, py), 0.5, *FACING)], lights=lights,
                        material=material(diffuse=(1, 1, 1, 1)), rs=LIT))
    assert out[py, px] == argb(0.4, 0.4, 0.4, 1)


def test_lit_triangle_through_the_public_api(monkeypatch):
    """The runtime's packet for a lit draw gives REF's lit colour: a FLAT triangle drawn
    with SetLight / SetMaterial, the runtime's refusal of lighting lifted for this test."""
    import pyd3d9.runtime.device_draw as device_draw
    from pyd3d9.constants import (D3DCULL_NONE, D3DDEVTYPE_REF, D3DLIGHT_DIRECTIONAL,
                                  D3DPT_TRIANGLELIST, D3DRS_CULLMODE)
    from pyd3d9.structs import D3DCOLORVALUE, D3DLIGHT9, D3DMATERIAL9, D3DVECTOR
    from pyd3d9.testing import draw_up, vertices
    from pyd3d9.testing.harness import render_on

    monkeypatch.setattr(device_draw, "check_features", lambda *args: None)

    def scene(dev):
        dev.SetRenderState(D3DRS_LIGHTING, 1)
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetLight(3, D3DLIGHT9(Type=D3DLIGHT_DIRECTIONAL, Diffuse=D3DCOLORVALUE(1, 0.5, 0.25, 1),
                                  Direction=D3DVECTOR(0.6, 0, 0.8)))
        dev.LightEnable(3, True)
        dev.SetMaterial(D3DMATERIAL9(Diffuse=D3DCOLORVALUE(0.9, 0.7, 0.3, 0.6)))
        rows = [(-1, 1, 0.5, *FACING), (3, 1, 0.5, *FACING), (-1, -3, 0.5, *FACING)]
        draw_up(dev, D3DPT_TRIANGLELIST, vertices(XYZ_N, rows), XYZ_N)

    result = render_on(D3DDEVTYPE_REF, scene, width=SIZE, height=SIZE, clear=0)
    words = result.raw.view("<u4").reshape(SIZE, SIZE)
    assert (words == 0x99B8470F).all()
