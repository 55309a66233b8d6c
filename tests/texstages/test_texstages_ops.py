"""Every D3DTEXTUREOP as a colour and as an alpha op, and every D3DTA argument with its
modifiers, on both devices, against the float32 formulas of contract §13 written out here.

The scene is a flat-shaded pretransformed quad over a float target, so diffuse, specular,
TEXTUREFACTOR, CONSTANT and the point-sampled texel are exact `byte / 255` values and the
stored float32 is the stage's result itself.
"""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DRS_SHADEMODE, D3DRS_TEXTUREFACTOR,
                              D3DSHADE_FLAT, D3DTA_ALPHAREPLICATE, D3DTA_COMPLEMENT,
                              D3DTA_CONSTANT, D3DTA_CURRENT, D3DTA_DIFFUSE, D3DTA_SPECULAR,
                              D3DTA_TEMP, D3DTA_TEXTURE, D3DTA_TFACTOR, D3DTSS_ALPHAARG0,
                              D3DTSS_ALPHAARG1, D3DTSS_ALPHAARG2, D3DTSS_ALPHAOP,
                              D3DTSS_COLORARG0, D3DTSS_COLORARG1, D3DTSS_COLORARG2,
                              D3DTSS_COLOROP, D3DTSS_CONSTANT, D3DTSS_RESULTARG)
from ts_helpers import base_states, draw_quad, quad, render_floats, texture, unit

F = np.float32
DEVICES = [pytest.param(D3DDEVTYPE_REF, id="REF"), pytest.param(D3DDEVTYPE_HAL, id="HAL")]
TEXEL, DIFFUSE, FACTOR = 0x6040A0C0, 0x9020A070, 0x301050E0
SPECULAR, CONSTANT = 0x7088300C, 0xC0F01040
T, D, TF, S, K = unit(TEXEL), unit(DIFFUSE), unit(FACTOR), unit(SPECULAR), unit(CONSTANT)
H, ONE, TWO, FOUR = F(0.5), F(1), F(2), F(4)


def sat(x):
    x = F(x)
    return F(0) if not x > 0 else min(x, ONE)


# Each op as a formula of (A0, A1, A2, A1's alpha, α of the op) on float32 channels.
OPS = {
    2: lambda a0, a1, a2, a1a, al: a1,
    3: lambda a0, a1, a2, a1a, al: a2,
    4: lambda a0, a1, a2, a1a, al: a1 * a2,
    5: lambda a0, a1, a2, a1a, al: (a1 * a2) * TWO,
    6: lambda a0, a1, a2, a1a, al: (a1 * a2) * FOUR,
    7: lambda a0, a1, a2, a1a, al: a1 + a2,
    8: lambda a0, a1, a2, a1a, al: (a1 + a2) - H,
    9: lambda a0, a1, a2, a1a, al: ((a1 + a2) - H) * TWO,
    10: lambda a0, a1, a2, a1a, al: a1 - a2,
    11: lambda a0, a1, a2, a1a, al: a1 + a2 * (ONE - a1),
    12: lambda a0, a1, a2, a1a, al: a1 * al + a2 * (ONE - al),
    13: lambda a0, a1, a2, a1a, al: a1 * al + a2 * (ONE - al),
    14: lambda a0, a1, a2, a1a, al: a1 * al + a2 * (ONE - al),
    15: lambda a0, a1, a2, a1a, al: a1 + a2 * (ONE - al),
    16: lambda a0, a1, a2, a1a, al: a1 * al + a2 * (ONE - al),
    17: lambda a0, a1, a2, a1a, al: a1,
    18: lambda a0, a1, a2, a1a, al: a1 + a1a * a2,
    19: lambda a0, a1, a2, a1a, al: a1 * a2 + a1a,
    20: lambda a0, a1, a2, a1a, al: (ONE - a1a) * a2 + a1,
    21: lambda a0, a1, a2, a1a, al: (ONE - a1) * a2 + a1a,
    25: lambda a0, a1, a2, a1a, al: a0 + a1 * a2,
    26: lambda a0, a1, a2, a1a, al: a0 * a1 + (ONE - a0) * a2,
}
# α of the BLEND…ALPHA ops at stage 0 (CURRENT is the diffuse there).
ALPHA_OF = {12: D[3], 13: T[3], 14: TF[3], 15: T[3], 16: D[3]}


def scene(stage_states, samplers=(0,), texel=TEXEL, extra=None):
    """The quad with a 1×1 texture of `texel` bound to each of `samplers`; `extra(device)`
    sets more state before the draw."""
    def run(d):
        base_states(d)
        d.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
        d.SetRenderState(D3DRS_TEXTUREFACTOR, FACTOR)
        tex = texture(d, [[texel]])
        for s in samplers:
            d.SetTexture(s, tex)
        for stage, states in enumerate(stage_states):
            for state, value in states.items():
                d.SetTextureStageState(stage, state, value)
        if extra is not None:
            extra(d)
        draw_quad(d, quad(0, 0, 4, 4, diffuse=DIFFUSE, specular=SPECULAR))
        for s in samplers:
            d.SetTexture(s, None)
        tex.Release()
    return run


def one_pixel(devtype, *args, **kw):
    out = render_floats(devtype, scene(*args, **kw))
    assert (out == out[0, 0]).all(), "the flat quad is one colour"
    return tuple(F(c) for c in out[0, 0])


def assert_bits(got, want):
    assert np.array_equal(np.array(got, F).view(np.uint32), np.array(want, F).view(np.uint32)), (got, want)


COLOUR_ARGS = {D3DTSS_COLORARG0: D3DTA_TFACTOR, D3DTSS_COLORARG1: D3DTA_TEXTURE,
               D3DTSS_COLORARG2: D3DTA_DIFFUSE}


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("op", sorted(OPS))
def test_colour_op(devtype, op):
    states = {D3DTSS_COLOROP: op, **COLOUR_ARGS, D3DTSS_ALPHAOP: 2, D3DTSS_ALPHAARG1: D3DTA_DIFFUSE}
    want = tuple(sat(OPS[op](TF[c], T[c], D[c], T[3], ALPHA_OF.get(op))) for c in range(3)) + (D[3],)
    assert_bits(one_pixel(devtype, [states]), want)


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("op", sorted(set(OPS) - {18, 19, 20, 21}))
def test_alpha_op(devtype, op):
    states = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_DIFFUSE, D3DTSS_ALPHAOP: op,
              D3DTSS_ALPHAARG0: D3DTA_TFACTOR, D3DTSS_ALPHAARG1: D3DTA_TEXTURE,
              D3DTSS_ALPHAARG2: D3DTA_DIFFUSE}
    want = D[:3] + (sat(OPS[op](TF[3], T[3], D[3], T[3], ALPHA_OF.get(op))),)
    assert_bits(one_pixel(devtype, [states]), want)


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("op", [1, 18, 19, 20, 21, 22, 23, 0, 27, 99])
def test_disabled_colour_only_and_unknown_alpha_ops_pass_current_alpha(devtype, op):
    """Stage 0: CURRENT is the diffuse, so its alpha passes (spec §12.14)."""
    states = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_ALPHAOP: op,
              D3DTSS_ALPHAARG1: D3DTA_TEXTURE}
    assert_bits(one_pixel(devtype, [states]), T[:3] + (D[3],))


@pytest.mark.parametrize("devtype", DEVICES)
def test_dotproduct3_replicates_into_alpha(devtype):
    states = {D3DTSS_COLOROP: 24, D3DTSS_COLORARG1: D3DTA_TEXTURE,
              D3DTSS_COLORARG2: D3DTA_DIFFUSE, D3DTSS_ALPHAOP: 2, D3DTSS_ALPHAARG1: D3DTA_TFACTOR}
    t = [(T[c] - H) * (D[c] - H) for c in range(3)]
    d = sat(((t[0] + t[1]) + t[2]) * FOUR)
    assert F(0) < d < F(1)
    assert_bits(one_pixel(devtype, [states]), (d, d, d, d))


@pytest.mark.parametrize("devtype", DEVICES)
def test_dotproduct3_alpha_op(devtype):
    states = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_DIFFUSE, D3DTSS_ALPHAOP: 24,
              D3DTSS_ALPHAARG1: D3DTA_TEXTURE, D3DTSS_ALPHAARG2: D3DTA_TFACTOR}
    a = sat(((T[3] - H) * (TF[3] - H)) * FOUR)
    assert F(0) < a < F(1)
    assert_bits(one_pixel(devtype, [states]), D[:3] + (a,))


# ---- arguments and modifiers ---------------------------------------------------------------

SOURCES = {D3DTA_DIFFUSE: D, D3DTA_CURRENT: D, D3DTA_TEXTURE: T, D3DTA_TFACTOR: TF,
           D3DTA_SPECULAR: S, D3DTA_TEMP: (F(0),) * 4, D3DTA_CONSTANT: K, 7: (F(0),) * 4,
           15: (F(0),) * 4}


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("modifier", [0, D3DTA_COMPLEMENT, D3DTA_ALPHAREPLICATE,
                                      D3DTA_COMPLEMENT | D3DTA_ALPHAREPLICATE],
                         ids=["plain", "complement", "alphareplicate", "both"])
@pytest.mark.parametrize("source", sorted(SOURCES))
def test_argument(devtype, source, modifier):
    """SELECTARG1 of each source at stage 0 (CURRENT is the diffuse, TEMP starts at 0, an
    unknown source reads 0), for colour and alpha, with COMPLEMENT then ALPHAREPLICATE."""
    arg = source | modifier
    states = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: arg, D3DTSS_ALPHAOP: 2,
              D3DTSS_ALPHAARG1: arg, D3DTSS_CONSTANT: CONSTANT}
    x = SOURCES[source]
    if modifier & D3DTA_COMPLEMENT:
        x = tuple(ONE - c for c in x)
    rgb = (x[3],) * 3 if modifier & D3DTA_ALPHAREPLICATE else x[:3]
    assert_bits(one_pixel(devtype, [states]), rgb + (x[3],))


@pytest.mark.parametrize("devtype", DEVICES)
def test_modulatealpha_addcolor_reads_the_complemented_alpha(devtype):
    states = {D3DTSS_COLOROP: 18, D3DTSS_COLORARG1: D3DTA_TEXTURE | D3DTA_COMPLEMENT,
              D3DTSS_COLORARG2: D3DTA_DIFFUSE, D3DTSS_ALPHAOP: 1}
    want = tuple(sat((ONE - T[c]) + (ONE - T[3]) * D[c]) for c in range(3)) + (D[3],)
    assert_bits(one_pixel(devtype, [states]), want)


# ---- cascades, TEMP, RESULTARG, defaults ---------------------------------------------------

@pytest.mark.parametrize("devtype", DEVICES)
def test_three_stage_cascade_with_temp(devtype):
    """Stage 0 writes T·D to TEMP (CURRENT stays the diffuse), stage 1 modulates CURRENT by
    TFACTOR, stage 2 adds TEMP and CURRENT; the alpha follows its own ops."""
    stages = [
        {D3DTSS_COLOROP: 4, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_COLORARG2: D3DTA_DIFFUSE,
         D3DTSS_ALPHAOP: 2, D3DTSS_ALPHAARG1: D3DTA_TEXTURE, D3DTSS_RESULTARG: D3DTA_TEMP},
        {D3DTSS_COLOROP: 4, D3DTSS_COLORARG1: D3DTA_CURRENT, D3DTSS_COLORARG2: D3DTA_TFACTOR,
         D3DTSS_ALPHAOP: 3, D3DTSS_ALPHAARG2: D3DTA_CURRENT},
        {D3DTSS_COLOROP: 7, D3DTSS_COLORARG1: D3DTA_TEMP, D3DTSS_COLORARG2: D3DTA_CURRENT,
         D3DTSS_ALPHAOP: 4, D3DTSS_ALPHAARG1: D3DTA_TEMP, D3DTSS_ALPHAARG2: D3DTA_CURRENT},
    ]
    temp = tuple(sat(T[c] * D[c]) for c in range(3)) + (T[3],)
    cur1 = tuple(sat(D[c] * TF[c]) for c in range(3)) + (D[3],)
    want = tuple(sat(temp[c] + cur1[c]) for c in range(3)) + (sat(temp[3] * cur1[3]),)
    assert_bits(one_pixel(devtype, stages), want)


@pytest.mark.parametrize("devtype", DEVICES)
def test_last_stage_into_temp_leaves_current(devtype):
    stages = [{D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_ALPHAOP: 2,
               D3DTSS_ALPHAARG1: D3DTA_TFACTOR},
              {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_ALPHAOP: 2,
               D3DTSS_ALPHAARG1: D3DTA_TEXTURE, D3DTSS_RESULTARG: D3DTA_TEMP}]
    assert_bits(one_pixel(devtype, stages), TF)


@pytest.mark.parametrize("devtype", DEVICES)
def test_default_stage_0_modulates_texture_and_diffuse(devtype):
    """Spec §8.3: MODULATE(TEXTURE, CURRENT), alpha SELECTARG1(TEXTURE)."""
    want = tuple(sat(T[c] * D[c]) for c in range(3)) + (T[3],)
    assert_bits(one_pixel(devtype, [{}]), want)


@pytest.mark.parametrize("devtype", DEVICES)
def test_disabled_stage_ends_the_cascade(devtype):
    stages = [{D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TEXTURE},
              {D3DTSS_COLOROP: 1},
              {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_ALPHAOP: 2,
               D3DTSS_ALPHAARG1: D3DTA_TFACTOR}]
    assert_bits(one_pixel(devtype, stages), T)
    assert_bits(one_pixel(devtype, [{D3DTSS_COLOROP: 1}]), D)


@pytest.mark.parametrize("devtype", DEVICES)
def test_premodulate_multiplies_the_next_current_by_its_texel(devtype):
    """Stage 0 PREMODULATE selects TFACTOR; stage 1 (the same texture bound on sampler 1)
    reads CURRENT as CURRENT·T."""
    stages = [{D3DTSS_COLOROP: 17, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_ALPHAOP: 2,
               D3DTSS_ALPHAARG1: D3DTA_TFACTOR},
              {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_CURRENT, D3DTSS_ALPHAOP: 2,
               D3DTSS_ALPHAARG1: D3DTA_CURRENT}]
    want = tuple(sat(TF[c] * T[c]) for c in range(3)) + (TF[3],)
    assert_bits(one_pixel(devtype, stages, samplers=(0, 1)), want)
