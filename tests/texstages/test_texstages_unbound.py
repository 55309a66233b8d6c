"""Stages whose texture is not bound (contract §13 "Unbound textures", spec §12.4): an op
that reads the texel becomes SELECTARG1(CURRENT); one that does not read it runs as set."""

from __future__ import annotations

import pytest

from pyd3d9.constants import (D3DTA_CURRENT, D3DTA_DIFFUSE, D3DTA_TEXTURE, D3DTA_TFACTOR,
                              D3DTSS_ALPHAARG0, D3DTSS_ALPHAARG1, D3DTSS_ALPHAARG2,
                              D3DTSS_ALPHAOP, D3DTSS_COLORARG0, D3DTSS_COLORARG1,
                              D3DTSS_COLORARG2, D3DTSS_COLOROP)
from test_texstages_ops import D, DEVICES, T, TF, assert_bits, one_pixel, sat

SELECT_FACTOR = {D3DTSS_COLOROP: 2, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_ALPHAOP: 2,
                 D3DTSS_ALPHAARG1: D3DTA_TFACTOR}


@pytest.mark.parametrize("devtype", DEVICES)
def test_selectarg1_tfactor_without_a_texture_draws_the_factor(devtype):
    assert_bits(one_pixel(devtype, [SELECT_FACTOR], samplers=()), TF)


@pytest.mark.parametrize("devtype", DEVICES)
def test_default_stage_0_without_a_texture_draws_the_diffuse(devtype):
    assert_bits(one_pixel(devtype, [{}], samplers=()), D)


@pytest.mark.parametrize("devtype", DEVICES)
@pytest.mark.parametrize("states", [
    {D3DTSS_COLOROP: 4, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_COLORARG2: D3DTA_TEXTURE},
    {D3DTSS_COLOROP: 3, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_COLORARG2: D3DTA_TEXTURE},
    {D3DTSS_COLOROP: 13, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_COLORARG2: D3DTA_DIFFUSE},
    {D3DTSS_COLOROP: 15, D3DTSS_COLORARG1: D3DTA_TFACTOR, D3DTSS_COLORARG2: D3DTA_DIFFUSE},
    {D3DTSS_COLOROP: 26, D3DTSS_COLORARG0: D3DTA_TEXTURE, D3DTSS_COLORARG1: D3DTA_TFACTOR,
     D3DTSS_COLORARG2: D3DTA_TFACTOR},
    {D3DTSS_COLOROP: 22, D3DTSS_COLORARG1: D3DTA_TFACTOR},
], ids=["modulate", "selectarg2", "blendtexturealpha", "blendtexturealphapm", "lerp-arg0",
        "bumpenvmap"])
def test_ops_reading_the_texel_pass_current(devtype, states):
    """At stage 1 after a stage that selected TFACTOR: CURRENT (the factor) passes."""
    stage1 = {**states, D3DTSS_ALPHAOP: 4, D3DTSS_ALPHAARG1: D3DTA_TEXTURE,
              D3DTSS_ALPHAARG2: D3DTA_DIFFUSE}
    assert_bits(one_pixel(devtype, [SELECT_FACTOR, stage1], samplers=()), TF)


@pytest.mark.parametrize("devtype", DEVICES)
def test_ops_not_reading_the_texel_run(devtype):
    """SELECTARG2 ignores ARG1 = TEXTURE, SELECTARG1 ignores ARG2 = TEXTURE, MODULATE of
    non-texture arguments, MULTIPLYADD with the texture nowhere."""
    stage = {D3DTSS_COLOROP: 3, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_COLORARG2: D3DTA_TFACTOR,
             D3DTSS_ALPHAOP: 2, D3DTSS_ALPHAARG1: D3DTA_TFACTOR, D3DTSS_ALPHAARG2: D3DTA_TEXTURE}
    assert_bits(one_pixel(devtype, [stage], samplers=()), TF)
    stage = {D3DTSS_COLOROP: 25, D3DTSS_COLORARG0: D3DTA_DIFFUSE, D3DTSS_COLORARG1: D3DTA_TFACTOR,
             D3DTSS_COLORARG2: D3DTA_CURRENT, D3DTSS_ALPHAOP: 4, D3DTSS_ALPHAARG0: D3DTA_TEXTURE,
             D3DTSS_ALPHAARG1: D3DTA_TFACTOR, D3DTSS_ALPHAARG2: D3DTA_DIFFUSE}
    want = tuple(sat(D[c] + TF[c] * D[c]) for c in range(3)) + (sat(TF[3] * D[3]),)
    assert_bits(one_pixel(devtype, [stage], samplers=()), want)


@pytest.mark.parametrize("devtype", DEVICES)
def test_texture_on_another_sampler_is_not_this_stage_texture(devtype):
    """Stage 0 reads sampler 0 only: a texture on sampler 1 leaves stage 0 unbound, and
    stage 1 samples it."""
    stage1 = {D3DTSS_COLOROP: 4, D3DTSS_COLORARG1: D3DTA_TEXTURE, D3DTSS_COLORARG2: D3DTA_CURRENT,
              D3DTSS_ALPHAOP: 2, D3DTSS_ALPHAARG1: D3DTA_TEXTURE}
    want = tuple(sat(T[c] * D[c]) for c in range(3)) + (T[3],)
    assert_bits(one_pixel(devtype, [{}, stage1], samplers=(1,)), want)
