"""REF against HAL on random texture-stage cascades (contract §13): random ops, arguments
with modifiers, result registers, stage counts, projective divides, bound or unbound
textures with random filters and mip chains, Gouraud colours and SPECULARENABLE, on a
perspective quad.

The target is cleared to a colour no cascade result is expected to equal everywhere, so
every example must have drawn something."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyd3d9.constants import (D3DPT_LINELIST, D3DPT_POINTLIST, D3DRS_SPECULARENABLE,
                              D3DRS_TEXTUREFACTOR, D3DSAMP_MAGFILTER, D3DSAMP_MINFILTER,
                              D3DSAMP_MIPFILTER, D3DTSS_ALPHAARG0, D3DTSS_ALPHAARG1,
                              D3DTSS_ALPHAARG2, D3DTSS_ALPHAOP, D3DTSS_BUMPENVMAT00,
                              D3DTSS_BUMPENVMAT11, D3DTSS_COLORARG0, D3DTSS_COLORARG1,
                              D3DTSS_COLORARG2, D3DTSS_COLOROP, D3DTSS_CONSTANT,
                              D3DTSS_RESULTARG, D3DTSS_TEXTURETRANSFORMFLAGS)
from pyd3d9.testing import assert_devices_match, draw_up, vertices
from ts_helpers import base_states, fvf, texture

EXAMPLES = settings(max_examples=30, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
CLEAR = 0x5A3C1E77
COLOUR = st.integers(0, 0xFFFFFFFF)
ARG = st.builds(lambda s, m: s | m, st.integers(0, 7), st.sampled_from([0, 0x10, 0x20, 0x30]))
STAGE = st.fixed_dictionaries({
    D3DTSS_COLOROP: st.integers(2, 26), D3DTSS_ALPHAOP: st.integers(1, 26),
    D3DTSS_COLORARG0: ARG, D3DTSS_COLORARG1: ARG, D3DTSS_COLORARG2: ARG,
    D3DTSS_ALPHAARG0: ARG, D3DTSS_ALPHAARG1: ARG, D3DTSS_ALPHAARG2: ARG,
    D3DTSS_RESULTARG: st.sampled_from([1, 1, 5]), D3DTSS_CONSTANT: COLOUR,
    D3DTSS_BUMPENVMAT00: st.sampled_from([0, 0x3F000000, 0xBE800000]),
    D3DTSS_BUMPENVMAT11: st.sampled_from([0, 0x3F000000, 0x3E800000]),
    # PROJECTED | COUNT2 divides by v; | COUNT3 by a component the 2-float set lacks (0)
    D3DTSS_TEXTURETRANSFORMFLAGS: st.sampled_from([0, 0, 0x102, 0x103]),
})
SAMPLER = st.tuples(st.integers(1, 3), st.integers(1, 3), st.integers(0, 2))   # mag, min, mip
PARAMS = st.fixed_dictionaries({
    "stages": st.lists(STAGE, min_size=1, max_size=3),
    "bound": st.lists(st.booleans(), min_size=3, max_size=3),
    "samplers": st.lists(SAMPLER, min_size=3, max_size=3),
    "seed": st.integers(0, 2 ** 16), "tfactor": COLOUR, "specular": st.booleans(),
    "colours": st.lists(COLOUR, min_size=8, max_size=8),
})


def _levels(rng):
    return [rng.integers(0, 2 ** 32, size=(8 >> k, 8 >> k), dtype=np.uint64).astype(np.uint32)
            for k in range(4)]


def _vertices(colours, width, height):
    rows = [(width * 0.3, 0.5, 0.5, 0.25, colours[0], colours[1], 0.0, 0.0, 0.1, 0.3, 0.2, 0.9),
            (width * 0.8, 1.5, 0.5, 0.5, colours[2], colours[3], 2.0, 0.0, 1.3, 0.2, 0.7, 0.1),
            (-0.5, height - 0.5, 0.5, 1.0, colours[4], colours[5], 0.0, 2.0, 0.4, 1.1, 0.3, 0.5),
            (width - 0.5, height - 1.5, 0.5, 1.0, colours[6], colours[7], 2.0, 2.0, 0.9, 0.8, 1.2, 1.4)]
    return vertices(fvf(3), rows)


def build(p, primitive=None, width=16, height=16):
    """The scene of parameters `p`; `primitive` None draws the quad as a strip."""
    def scene(d):
        base_states(d)
        rng = np.random.default_rng(p["seed"])
        d.SetRenderState(D3DRS_TEXTUREFACTOR, p["tfactor"])
        d.SetRenderState(D3DRS_SPECULARENABLE, int(p["specular"]))
        textures = []
        for s, (bound, (mag, min_, mip)) in enumerate(zip(p["bound"], p["samplers"])):
            if bound:
                tex = texture(d, None, levels=_levels(rng))
                textures.append(tex)
                d.SetTexture(s, tex)
                d.SetSamplerState(s, D3DSAMP_MAGFILTER, mag)
                d.SetSamplerState(s, D3DSAMP_MINFILTER, min_)
                d.SetSamplerState(s, D3DSAMP_MIPFILTER, mip)
        for s, states in enumerate(p["stages"]):
            for state, value in states.items():
                d.SetTextureStageState(s, state, value)
        verts = _vertices(p["colours"], width, height)
        if primitive is None:
            draw_up(d, 5, verts, fvf(3))
        else:
            draw_up(d, primitive, verts, fvf(3))
        for s in range(3):
            d.SetTexture(s, None)
        for tex in textures:
            tex.Release()
    return scene


@EXAMPLES
@given(p=PARAMS)
def test_random_cascades_match(p, tmp_path_factory):
    assert_devices_match(build(p), out_dir=tmp_path_factory.mktemp("cascade"), width=16,
                         height=16, depth=None, clear=CLEAR)


def _no_lod(p):
    """The same parameters with every sampler POINT/POINT/NONE or LINEAR/LINEAR/NONE: HAL
    lines and points have no quad derivatives yet, so they are compared without a LOD."""
    same = [(mag, mag, 0) for mag, _min, _mip in p["samplers"]]
    return {**p, "samplers": same}


@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(p=PARAMS, primitive=st.sampled_from([D3DPT_LINELIST, D3DPT_POINTLIST]))
def test_random_cascades_on_lines_and_points_match(p, primitive, tmp_path_factory):
    assert_devices_match(build(_no_lod(p), primitive), out_dir=tmp_path_factory.mktemp("lp"),
                         width=16, height=16, depth=None, clear=CLEAR)
