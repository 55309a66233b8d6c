"""REF fogs: vertex, range, table (z and w) and specular-alpha fog on exact pixels
(contract §11.4, spec §7 "Fog", §12.6).

Pixel = `unorm8(f·c + (1 − f)·FOGCOLOR)` per rgb channel, alpha untouched, with f from the
float64 fog formula. Points (one pixel, attributes not interpolated) check per-vertex
factors exactly; triangles check the interpolated FOG varying and per-pixel table fog.
"""

import math

import numpy as np
import pytest
from ffp_ref import SIZE, argb, centre, draw, pixels32
from packets_ref import TRIANGLELIST

from pyd3d9.constants import (D3DFOG_EXP, D3DFOG_EXP2, D3DFOG_LINEAR, D3DFVF_DIFFUSE,
                              D3DFVF_SPECULAR, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DRS_DEPTHBIAS,
                              D3DRS_FOGCOLOR, D3DRS_FOGDENSITY, D3DRS_FOGENABLE, D3DRS_FOGEND,
                              D3DRS_FOGSTART, D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE,
                              D3DRS_RANGEFOGENABLE, D3DRS_SHADEMODE, D3DSHADE_FLAT)

XYZ_C = D3DFVF_XYZ | D3DFVF_DIFFUSE
FOG_RGB = (0xFF, 0x40, 0x00)
FOG_COLOUR = 0x00FF4000
GREY = 0xFF8A7A6A
# zn = 1, zf = 11 perspective (4th column (0, 0, 1, 0): w-fog, |Vz| vertex fog).
PERSPECTIVE = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1.1, 1], [0, 0, -1.1, 0]], np.float32)


def fogged(colour: int, f: float) -> int:
    """The stored pixel of D3DCOLOR `colour` fogged by factor f towards FOG_RGB."""
    a = (colour >> 24) & 255
    rgb = [(colour >> s) & 255 for s in (16, 8, 0)]
    return argb(*(f * c / 255 + (1 - f) * fc / 255 for c, fc in zip(rgb, FOG_RGB)), a / 255)


def linear(d, start, end):
    return min(max((end - d) / (end - start), 0.0), 1.0)


def fog_rs(states: dict | None = None) -> dict:
    rs = {D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR}
    rs.update(states or {})
    return rs


def _perspective_points(zs, **extra):
    """Points at eye depths `zs` in pixels (1, 1), (3, 1), …, projected to pixel centres."""
    pixels = [(1 + 2 * i, 1) for i in range(len(zs))]
    rows = []
    for (px, py), z in zip(pixels, zs):
        cx, cy = centre(px, py)
        rows.append((cx * z, cy * z, z, GREY))
    return pixels, rows


@pytest.mark.parametrize("mode", [D3DFOG_LINEAR, D3DFOG_EXP, D3DFOG_EXP2],
                         ids=["linear", "exp", "exp2"])
def test_vertex_fog_modes(mode):
    """Vertex fog of |Vz| under a perspective projection (spec §7 formulas)."""
    zs = (3.0, 4.0, 6.0, 9.0)
    start, end, density = 2.0, 10.3, 0.25
    pixels, rows = _perspective_points(zs)
    rs = {D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGVERTEXMODE: mode,
          D3DRS_FOGSTART: start, D3DRS_FOGEND: end, D3DRS_FOGDENSITY: density}
    out = pixels32(draw(XYZ_C, rows, rs=rs, projection=PERSPECTIVE))
    for (px, py), z in zip(pixels, zs):
        f = {D3DFOG_LINEAR: linear(z, start, end), D3DFOG_EXP: math.exp(-z * density),
             D3DFOG_EXP2: math.exp(-(z * density) ** 2)}[mode]
        assert out[py, px] == fogged(GREY, f), (mode, z)
    assert np.count_nonzero(out) == len(zs)


@pytest.mark.parametrize("range_fog", [0, 1], ids=["z", "range"])
def test_range_fog(range_fog):
    """RANGEFOGENABLE takes `sqrt(x² + y² + z²)` of the camera-space position, else |Vz|."""
    zs = (4.0, 5.0)
    pixels, rows = _perspective_points(zs)
    out = pixels32(draw(XYZ_C, rows, projection=PERSPECTIVE,
                        rs=fog_rs() | {D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR,
                                                 D3DRS_FOGSTART: 0.0, D3DRS_FOGEND: 10.3,
                                                 D3DRS_RANGEFOGENABLE: range_fog}))
    for (px, py), row in zip(pixels, rows):
        d = math.sqrt(sum(c * c for c in row[:3])) if range_fog else row[2]
        assert out[py, px] == fogged(GREY, linear(d, 0.0, 10.3))


def test_vertex_fog_orthographic_uses_clip_z():
    """With the projection's 4th column (0, 0, 0, 1) vertex fog takes the clip-space z
    (contract §11.4): a projection scaling z by 0.5 halves the fog distance."""
    proj = np.diag([1.0, 1.0, 0.5, 1.0]).astype(np.float32)
    pixels = [(2, 2), (4, 2)]
    zs = (0.3, 1.7)
    rows = [(*centre(px, py), z, GREY) for (px, py), z in zip(pixels, zs)]
    out = pixels32(draw(XYZ_C, rows, projection=proj,
                        rs={D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR,
                            D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR, D3DRS_FOGSTART: 0.0,
                            D3DRS_FOGEND: 1.0}))
    for (px, py), z in zip(pixels, zs):
        assert out[py, px] == fogged(GREY, linear(0.5 * z, 0.0, 1.0))


TRIANGLE = ((-1.0, 1.0), (3.0, 1.0), (-1.0, -3.0))       # covers the whole 8×8 target


@pytest.mark.parametrize("shade", [2, D3DSHADE_FLAT], ids=["gouraud", "flat"])
def test_vertex_fog_is_interpolated(shade):
    """The FOG varying is interpolated across a triangle (perspective-correct; w = 1 here,
    so linear in the screen barycentrics), also under SHADEMODE FLAT, which applies to
    colours only."""
    zs = (0.13, 0.71, 0.37)
    rows = [(x, y, z, 0xFFFFFFFF) for (x, y), z in zip(TRIANGLE, zs)]
    out = pixels32(draw(XYZ_C, rows, TRIANGLELIST, rs={
        D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR,
        D3DRS_FOGSTART: 0.0, D3DRS_FOGEND: 1.0, D3DRS_SHADEMODE: shade}))
    for py in range(SIZE):
        for px in range(SIZE):
            # Screen v0 (0, 0), v1 (16, 0), v2 (0, 16); pixel centres at integer coordinates.
            l1, l2 = px / 16, py / 16
            l0 = 1 - l1 - l2
            f = l0 * (1 - zs[0]) + l1 * (1 - zs[1]) + l2 * (1 - zs[2])
            assert out[py, px] == fogged(0xFFFFFFFF, f), (px, py)


@pytest.mark.parametrize("bias", [0.0, 0.3])
def test_table_fog_z_sees_depth_bias(bias):
    """Table fog with an orthographic (identity) projection is z-fog from the pixel's depth
    after DEPTHBIAS (spec §12.6)."""
    z = 0.3
    rows = [(x, y, z, GREY) for x, y in TRIANGLE]
    out = pixels32(draw(XYZ_C, rows, TRIANGLELIST, rs={
        D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR,
        D3DRS_FOGSTART: 0.0, D3DRS_FOGEND: 1.0, D3DRS_DEPTHBIAS: bias}))
    assert (out == fogged(GREY, 1.0 - (z + bias))).all()


def test_table_fog_w_with_perspective():
    """A perspective projection makes table fog w-fog: d = eye w (here 4 everywhere)."""
    z = 4.0
    rows = [(x * z, y * z, z, GREY) for x, y in TRIANGLE]
    out = pixels32(draw(XYZ_C, rows, TRIANGLELIST, projection=PERSPECTIVE, rs={
        D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGTABLEMODE: D3DFOG_EXP,
        D3DRS_FOGDENSITY: 0.25}))
    assert (out == fogged(GREY, math.exp(-1.0))).all()


@pytest.mark.parametrize("projection", ["identity", "perspective"])
def test_table_fog_pretransformed(projection):
    """XYZRHW vertices take table fog from z, or from w = 1/rhw when the projection is a
    perspective one (the projection still selects the depth, spec §12.6)."""
    zs, rhw = 0.3, 0.25
    rows = [(0, 0, zs, rhw, GREY), (16, 0, zs, rhw, GREY), (0, 16, zs, rhw, GREY)]
    proj = PERSPECTIVE if projection == "perspective" else None
    out = pixels32(draw(D3DFVF_XYZRHW | D3DFVF_DIFFUSE, rows, TRIANGLELIST, projection=proj, rs={
        D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR,
        D3DRS_FOGSTART: 2.0 if proj is not None else 0.0,
        D3DRS_FOGEND: 10.3 if proj is not None else 1.0}))
    f = linear(1 / rhw, 2.0, 10.3) if proj is not None else 1.0 - zs
    assert (out == fogged(GREY, f)).all()


@pytest.mark.parametrize("case", ["pretransformed", "transformed_modes_none", "no_specular"])
def test_specular_alpha_fog(case):
    """Pretransformed vertices fog by their specular alpha even with a vertex fog mode set;
    transformed ones do when both modes are NONE; a format without specular has alpha 1,
    no fog (spec §11.4, §12.6)."""
    spec = 0x40123456
    px, py = 3, 6
    rs = {D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR}
    if case == "pretransformed":
        rs[D3DRS_FOGVERTEXMODE] = D3DFOG_LINEAR
        fvf, rows = (D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR,
                     [(px + 0.5, py + 0.5, 0.5, 1.0, GREY, spec)])
    elif case == "transformed_modes_none":
        fvf, rows = XYZ_C | D3DFVF_SPECULAR, [(*centre(px, py), 0.5, GREY, spec)]
    else:
        fvf, rows = D3DFVF_XYZRHW | D3DFVF_DIFFUSE, [(px + 0.5, py + 0.5, 0.5, 1.0, GREY)]
    out = pixels32(draw(fvf, rows, rs=rs))
    f = 1.0 if case == "no_specular" else 0x40 / 255
    assert out[py, px] == fogged(GREY, f)
    if case == "no_specular":
        assert out[py, px] == GREY


def test_ffp_layout_carries_fog_when_fogging_per_vertex():
    """`FOG` (1 float, after the colours, not flat-shaded) is in the layout exactly when
    FOGENABLE is TRUE and FOGTABLEMODE is NONE; layouts stay interned (contract §2.1)."""
    from pyd3d9.state import default_render_states
    from pyd3d9.varyings import COLOR, FOG, POSITION, ffp_layout
    from packets_ref import XYZ_DECL

    def layout(**states):
        rs = default_render_states(64.0, True)
        for k, v in states.items():
            rs[{"enable": D3DRS_FOGENABLE, "table": D3DRS_FOGTABLEMODE,
                "vertex": D3DRS_FOGVERTEXMODE}[k]] = v
        return ffp_layout(XYZ_DECL, TRIANGLELIST, rs)

    plain = layout()
    vertex = layout(enable=1, vertex=D3DFOG_LINEAR)
    assert not plain.has(FOG) and not layout(vertex=D3DFOG_LINEAR).has(FOG)
    assert list(vertex) == [(POSITION, 0, 4), (COLOR, 0, 4), (COLOR, 1, 4), (FOG, 0, 1)]
    assert vertex.offset(FOG) == 12 and 12 not in vertex.flat_columns()
    assert layout(enable=1).has(FOG)                                    # specular-alpha fog
    assert not layout(enable=1, table=D3DFOG_EXP, vertex=D3DFOG_LINEAR).has(FOG)
    assert layout(enable=1, vertex=D3DFOG_LINEAR) is vertex


def test_fog_varying_is_clipped():
    """The near plane cuts a triangle whose vertex 0 lies behind it: the new vertices carry
    `in + t·(out − in)` of the FOG factor like every varying (contract §3), so with w = 1
    the visible part shows the same linear fog as the whole triangle would."""
    zs = (-0.5, 0.5, 0.5)                     # vertex fog factors 1 (saturated), 0.5, 0.5
    rows = [(x, y, z, 0xFFFFFFFF) for (x, y), z in zip(TRIANGLE, zs)]
    out = pixels32(draw(XYZ_C, rows, TRIANGLELIST, rs={
        D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR, D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR,
        D3DRS_FOGSTART: 0.0, D3DRS_FOGEND: 1.0}))
    for py in range(SIZE):
        for px in range(SIZE):
            l0 = 1 - px / 16 - py / 16        # z = 0.5 − l0 ≥ 0 where visible
            if px + py >= 9:
                assert out[py, px] == fogged(0xFFFFFFFF, l0 * 1.0 + (1 - l0) * 0.5), (px, py)
            elif px + py <= 7:
                assert out[py, px] == 0, (px, py)


def test_lit_specular_alpha_fogs():
    """Both fog modes NONE on a lit vertex: f is the lit specular alpha `sat(Cs.a·S.a)`
    (here 0.5·0.5; Power 0 gives pow = 1), applied after the specular add."""
    from ffp_ref import DIRECTIONAL, light, material
    from pyd3d9.constants import (D3DFVF_NORMAL, D3DRS_LIGHTING, D3DRS_LOCALVIEWER,
                                  D3DRS_SPECULARENABLE)
    px, py = 4, 1
    lights = [light(DIRECTIONAL, Diffuse=(0.7, 0.7, 0.7, 1), Specular=(0, 0, 0, 0.5))]
    mat = material(diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 0.5), power=0)
    out = pixels32(draw(D3DFVF_XYZ | D3DFVF_NORMAL, [(*centre(px, py), 0.5, 0, 0, -1)],
                        lights=lights, material=mat,
                        rs={D3DRS_LIGHTING: 1, D3DRS_SPECULARENABLE: 1, D3DRS_LOCALVIEWER: 0,
                            D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: FOG_COLOUR}))
    f = 0.25
    assert out[py, px] == argb(*(f * 0.7 + (1 - f) * c / 255 for c in FOG_RGB), 1)
