"""REF == HAL, bit for bit, on lit, fogged and blended scenes (contract §11), each drawn
from the same DrawPacket state on both devices (`ffp_scenes.draw_both`), each checked to
draw a non-trivial picture; a hypothesis test draws random lighting states and lights."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from ffp_scenes import (CLEAR, DIRECTIONAL, POINT, SPOT, assert_same_and_drawn, draw_both, light,
                        material, mesh, perspective)
from hypothesis import given, settings
from hypothesis import strategies as st

from pyd3d9.backend import VertexElement
from pyd3d9.constants import (D3DFOG_EXP, D3DFOG_EXP2, D3DFOG_LINEAR, D3DFVF_DIFFUSE,
                              D3DFVF_LASTBETA_D3DCOLOR, D3DFVF_LASTBETA_UBYTE4, D3DFVF_NORMAL,
                              D3DFVF_SPECULAR, D3DFVF_XYZ, D3DFVF_XYZB1, D3DFVF_XYZB2,
                              D3DFVF_XYZB3, D3DFVF_XYZRHW, D3DRS_AMBIENT,
                              D3DRS_AMBIENTMATERIALSOURCE, D3DRS_COLORVERTEX, D3DRS_DEPTHBIAS,
                              D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE,
                              D3DRS_FOGCOLOR, D3DRS_FOGDENSITY, D3DRS_FOGENABLE, D3DRS_FOGEND,
                              D3DRS_FOGSTART, D3DRS_FOGTABLEMODE, D3DRS_FOGVERTEXMODE,
                              D3DRS_INDEXEDVERTEXBLENDENABLE, D3DRS_LIGHTING, D3DRS_LOCALVIEWER,
                              D3DRS_NORMALIZENORMALS, D3DRS_RANGEFOGENABLE,
                              D3DRS_SLOPESCALEDEPTHBIAS, D3DRS_SPECULARENABLE,
                              D3DRS_SPECULARMATERIALSOURCE, D3DRS_TWEENFACTOR,
                              D3DRS_VERTEXBLEND, D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS,
                              D3DVBF_3WEIGHTS, D3DVBF_TWEENING)

PROJ = perspective()
POS, NRM, DIF, SPE, TRIS = mesh(6)
LIT_FVF = D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_DIFFUSE | D3DFVF_SPECULAR
LIT_ROWS = [(*p, *n, d, s) for p, n, d, s in zip(POS, NRM, DIF, SPE)]
UNLIT_FVF = D3DFVF_XYZ | D3DFVF_DIFFUSE
UNLIT_ROWS = [(*p, d) for p, d in zip(POS, DIF)]
FOG = {D3DRS_FOGENABLE: 1, D3DRS_FOGCOLOR: 0xFF3366CC, D3DRS_FOGSTART: 2.5, D3DRS_FOGEND: 3.6,
       D3DRS_FOGDENSITY: 0.45}

LIGHTS = {
    "directional": [light(DIRECTIONAL, Diffuse=(0.9, 0.8, 0.7, 1), Specular=(1, 1, 1, 1),
                          Ambient=(0.1, 0.2, 0.1, 1), Direction=(0.3, -0.4, 0.8))],
    "point": [light(POINT, Diffuse=(1, 0.6, 0.3, 1), Specular=(0.8, 0.9, 1, 1),
                    Ambient=(0.2, 0.1, 0.1, 1), Position=(0.5, 0.5, 1.0), Range=4.0,
                    Attenuation0=0.4, Attenuation1=0.2, Attenuation2=0.05)],
    "spot": [light(SPOT, Diffuse=(0.7, 1, 0.5, 1), Specular=(1, 0.5, 0.5, 1),
                   Position=(-0.2, 0.1, 0.5), Direction=(0.1, -0.05, 1), Range=8.0,
                   Theta=0.25, Phi=0.6, Falloff=2.0)],
    "three": [light(DIRECTIONAL, Diffuse=(0.4, 0.4, 0.5, 1), Specular=(0.5, 0.5, 0.5, 1),
                    Direction=(-0.5, 0.2, 1), index=0),
              light(POINT, Diffuse=(0.6, 0.2, 0.2, 1), Specular=(1, 1, 1, 1),
                    Position=(1, -0.5, 1.5), Range=5.0, Attenuation1=0.3, index=1),
              light(SPOT, Diffuse=(0.2, 0.6, 0.2, 1), Position=(0, 0, 0), Direction=(0, 0, 1),
                    Theta=0.2, Phi=0.45, Falloff=0.5, index=2)],
}


def lit(rs=None, **more):
    return {D3DRS_LIGHTING: 1, **(rs or {}), **more}


@pytest.mark.parametrize("lights", sorted(LIGHTS))
@pytest.mark.parametrize("local_viewer", [0, 1])
def test_lights_with_specular(lights, local_viewer):
    ref, hal = draw_both(LIT_FVF, LIT_ROWS, lit({D3DRS_SPECULARENABLE: 1,
                                                   D3DRS_LOCALVIEWER: local_viewer,
                                                   D3DRS_AMBIENT: 0xFF202020}),
                         indices=TRIS, depth=True, proj=PROJ, lights=LIGHTS[lights],
                         material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("sources", [(1, 2, 0, 2), (2, 1, 1, 0), (0, 0, 2, 1)])
@pytest.mark.parametrize("colorvertex", [0, 1])
def test_material_sources(sources, colorvertex):
    d, a, s, e = sources
    ref, hal = draw_both(LIT_FVF, LIT_ROWS, lit({
        D3DRS_SPECULARENABLE: 1, D3DRS_COLORVERTEX: colorvertex, D3DRS_DIFFUSEMATERIALSOURCE: d,
        D3DRS_AMBIENTMATERIALSOURCE: a, D3DRS_SPECULARMATERIALSOURCE: s,
        D3DRS_EMISSIVEMATERIALSOURCE: e, D3DRS_AMBIENT: 0xFF404040}),
        indices=TRIS, proj=PROJ, lights=LIGHTS["three"], material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("normalize", [0, 1])
def test_normalize_normals_under_a_scaled_world(normalize):
    world = np.diag([0.5, 0.5, 0.5, 1]).astype(np.float32)
    world[3, 2] = 1.5
    ref, hal = draw_both(LIT_FVF, LIT_ROWS, lit({D3DRS_NORMALIZENORMALS: normalize,
                                                   D3DRS_SPECULARENABLE: 1}),
                         indices=TRIS, proj=PROJ, world=world, lights=LIGHTS["point"],
                         material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("mode", [D3DFOG_LINEAR, D3DFOG_EXP, D3DFOG_EXP2])
@pytest.mark.parametrize("range_fog", [0, 1])
def test_vertex_fog(mode, range_fog):
    ref, hal = draw_both(UNLIT_FVF, UNLIT_ROWS, {**FOG, D3DRS_FOGVERTEXMODE: mode,
                                                 D3DRS_RANGEFOGENABLE: range_fog},
                         indices=TRIS, depth=True, proj=PROJ)
    assert_same_and_drawn(ref, hal, 8)


def test_lit_and_vertex_fogged():
    ref, hal = draw_both(LIT_FVF, LIT_ROWS, lit({**FOG, D3DRS_FOGVERTEXMODE: D3DFOG_LINEAR,
                                                          D3DRS_SPECULARENABLE: 1}),
                         indices=TRIS, proj=PROJ, lights=LIGHTS["three"], material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("mode", [D3DFOG_LINEAR, D3DFOG_EXP, D3DFOG_EXP2])
@pytest.mark.parametrize("depth", [False, True])
def test_table_fog_w(mode, depth):
    ref, hal = draw_both(UNLIT_FVF, UNLIT_ROWS, {**FOG, D3DRS_FOGTABLEMODE: mode},
                         indices=TRIS, depth=depth, proj=PROJ)
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("bias", [(0.0, 0.0), (0.05, 0.0), (0.01, 1.5)])
@pytest.mark.parametrize("depth", [False, True])
def test_table_fog_z_with_depth_bias(bias, depth):
    """An affine projection: table fog reads the depth after bias (and `sat`)."""
    proj = np.diag([0.7, 0.7, 0.25, 1]).astype(np.float32)
    proj[3, 2] = -0.5
    ref, hal = draw_both(UNLIT_FVF, UNLIT_ROWS, {**FOG, D3DRS_FOGTABLEMODE: D3DFOG_LINEAR,
                                                 D3DRS_FOGSTART: 0.2, D3DRS_FOGEND: 0.35,
                                                 D3DRS_DEPTHBIAS: bias[0],
                                                 D3DRS_SLOPESCALEDEPTHBIAS: bias[1]},
                         indices=TRIS, depth=depth, proj=proj)
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("table", [0, D3DFOG_LINEAR])
def test_pretransformed_fog(table):
    """XYZRHW vertices: specular-alpha fog (no table mode) or table fog from z."""
    rows = []
    for j in range(5):
        for i in range(5):
            rows.append((i * 6.0 - 1, j * 6.0 - 1, 0.1 + 0.2 * i, 1.0 / (1 + j),
                         0xFF000000 | (50 * i) << 16 | (50 * j) << 8 | 0x80,
                         (40 + 50 * i) << 24 | 0x00102030))
    tris = []
    for j in range(4):
        for i in range(4):
            a = j * 5 + i
            tris += [(a, a + 1, a + 5), (a + 1, a + 6, a + 5)]
    ref, hal = draw_both(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR, rows,
                         {**FOG, D3DRS_FOGTABLEMODE: table, D3DRS_FOGVERTEXMODE: D3DFOG_EXP,
                          D3DRS_FOGSTART: 0.1, D3DRS_FOGEND: 0.9, D3DRS_SPECULARENABLE: 1},
                         indices=np.array(tris))
    assert_same_and_drawn(ref, hal, 8)


def _worlds():
    out = {}
    for k in range(4):
        c, s = np.cos(0.3 * k), np.sin(0.3 * k)
        m = np.array([[c, s, 0, 0], [-s, c, 0, 0], [0, 0, 1, 0], [0.1 * k, -0.05 * k, 0.1 * k, 1]],
                     np.float32)
        out[k] = m * np.array([[1.0 + 0.1 * k], [1], [1], [1]], np.float32)
    out[7] = np.diag([1.2, 0.8, 1, 1]).astype(np.float32)
    out[200] = np.eye(4, dtype=np.float32)
    out[200][3, :3] = (-0.3, 0.2, 0.4)
    return out


@pytest.mark.parametrize("weights", [1, 2, 3])
@pytest.mark.parametrize("lighting", [0, 1])
def test_vertex_blend(weights, lighting):
    fvf = {1: D3DFVF_XYZB1, 2: D3DFVF_XYZB2, 3: D3DFVF_XYZB3}[weights] | D3DFVF_NORMAL | D3DFVF_DIFFUSE
    rows = []
    for v, (p, n, d) in enumerate(zip(POS, NRM, DIF)):
        w = [((v * 7 + 3 * k) % 10) / 12.0 for k in range(weights)]
        rows.append((*p, *w, *n, d))
    mode = {1: D3DVBF_1WEIGHTS, 2: D3DVBF_2WEIGHTS, 3: D3DVBF_3WEIGHTS}[weights]
    ref, hal = draw_both(fvf, rows, {D3DRS_LIGHTING: lighting, D3DRS_VERTEXBLEND: mode,
                                     D3DRS_SPECULARENABLE: 1, **FOG,
                                     D3DRS_FOGVERTEXMODE: D3DFOG_EXP},
                         indices=TRIS, depth=True, proj=PROJ, world=_worlds(),
                         lights=LIGHTS["three"], material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("lastbeta", [D3DFVF_LASTBETA_UBYTE4, D3DFVF_LASTBETA_D3DCOLOR])
@pytest.mark.parametrize("mode", [0, D3DVBF_1WEIGHTS, D3DVBF_2WEIGHTS])
def test_indexed_vertex_blend(lastbeta, mode):
    fvf = D3DFVF_XYZB3 | lastbeta | D3DFVF_NORMAL | D3DFVF_DIFFUSE
    rows = []
    for v, (p, n, d) in enumerate(zip(POS, NRM, DIF)):
        idx = [(1, 7, 200)[v % 3], (v // 3) % 4, (7, 200, 0)[v % 3]]
        packed = idx[0] | idx[1] << 8 | idx[2] << 16 if lastbeta == D3DFVF_LASTBETA_UBYTE4 \
            else idx[0] << 16 | idx[1] << 8 | idx[2]          # D3DCOLOR: read R, G, B, A
        rows.append((*p, ((v * 5) % 9) / 10.0, ((v * 3) % 4) / 10.0, packed, *n, d))
    ref, hal = draw_both(fvf, rows, {D3DRS_LIGHTING: 1, D3DRS_VERTEXBLEND: mode,
                                     D3DRS_INDEXEDVERTEXBLENDENABLE: 1},
                         indices=TRIS, proj=PROJ, world=_worlds(),
                         lights=LIGHTS["three"], material=material())
    assert_same_and_drawn(ref, hal, 8)


@pytest.mark.parametrize("factor", [0.0, 0.35, 1.0])
def test_tweening(factor):
    decl = (VertexElement(0, 0, 2, 0, 0, 0), VertexElement(0, 12, 2, 0, 3, 0),
            VertexElement(0, 24, 2, 0, 0, 1), VertexElement(0, 36, 2, 0, 3, 1),
            VertexElement(0, 48, 4, 0, 10, 0))
    dtype = np.dtype([("p0", "<f4", 3), ("n0", "<f4", 3), ("p1", "<f4", 3), ("n1", "<f4", 3),
                      ("c", "<u4")])
    rows = [(tuple(p), tuple(n), (p[0] * 0.8, p[1] + 0.3, p[2] + 0.2), (n[1], n[0], n[2]), d)
            for p, n, d in zip(POS, NRM, DIF)]
    ref, hal = draw_both(decl, rows, {D3DRS_LIGHTING: 1, D3DRS_VERTEXBLEND: D3DVBF_TWEENING,
                                      D3DRS_TWEENFACTOR: factor, D3DRS_NORMALIZENORMALS: 1},
                         indices=TRIS, dtype=dtype, proj=PROJ, lights=LIGHTS["point"],
                         material=material())
    assert_same_and_drawn(ref, hal, 8)


# -- random lighting states -------------------------------------------------------------

SMALL_POS, SMALL_NRM, SMALL_DIF, SMALL_SPE, SMALL_TRIS = mesh(3)
SMALL_ROWS = [(*p, *n, d, s) for p, n, d, s in zip(SMALL_POS, SMALL_NRM, SMALL_DIF, SMALL_SPE)]
unit = st.floats(-0.5, 1.5, width=32)
colour = st.tuples(unit, unit, unit, unit)
vec = st.tuples(*(st.floats(-3, 3, width=32),) * 3)
a_light = st.builds(
    light, Type=st.sampled_from([POINT, SPOT, DIRECTIONAL]), Diffuse=colour, Specular=colour,
    Ambient=colour, Position=vec, Direction=vec, Range=st.floats(0.5, 20, width=32),
    Falloff=st.floats(0, 4, width=32), Attenuation0=st.floats(0, 2, width=32),
    Attenuation1=st.floats(0, 1, width=32), Attenuation2=st.floats(0, 1, width=32),
    Theta=st.floats(0, 1.5, width=32), Phi=st.floats(0, 3.0, width=32))


@settings(max_examples=40, deadline=None)
@given(lights=st.lists(a_light, min_size=1, max_size=4),
       mat=st.builds(material, colour, colour, colour, colour, st.floats(0, 40, width=32)),
       flags=st.tuples(*(st.integers(0, 1),) * 4), sources=st.tuples(*(st.integers(0, 2),) * 4),
       ambient=st.integers(0, 0xFFFFFFFF))
def test_random_lighting_states(lights, mat, flags, sources, ambient):
    lights = [dataclasses.replace(l, index=i) for i, l in enumerate(lights)]
    spec, local, norm, cv = flags
    rs = lit({D3DRS_SPECULARENABLE: spec, D3DRS_LOCALVIEWER: local, D3DRS_NORMALIZENORMALS: norm,
                D3DRS_COLORVERTEX: cv, D3DRS_DIFFUSEMATERIALSOURCE: sources[0],
                D3DRS_AMBIENTMATERIALSOURCE: sources[1], D3DRS_SPECULARMATERIALSOURCE: sources[2],
                D3DRS_EMISSIVEMATERIALSOURCE: sources[3], D3DRS_AMBIENT: ambient})
    ref, hal = draw_both(LIT_FVF, SMALL_ROWS, rs, indices=SMALL_TRIS, proj=PROJ,
                         lights=lights, material=mat)
    assert (ref != CLEAR).any()
    assert (ref == hal).all()
