"""Textured triangles through the sampler (contract §12, §13): mip-mapped, trilinear and
anisotropic sampling on a perspective quad, REF against HAL bit for bit (the LOD comes from
the 2×2 quad derivatives, contract §10), and point sampling against a picture worked out
by hand."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DPT_TRIANGLESTRIP,
                              D3DSAMP_ADDRESSV, D3DSAMP_MAGFILTER,
                              D3DSAMP_MAXANISOTROPY, D3DSAMP_MINFILTER, D3DSAMP_MIPFILTER,
                              D3DTADDRESS_MIRROR, D3DTEXF_ANISOTROPIC, D3DTEXF_LINEAR,
                              D3DTEXF_NONE, D3DTEXF_POINT)
from pyd3d9.hal.keys import make_key
from pyd3d9.testing import HeadlessDevice, assert_devices_match, draw_up, vertices
from ts_helpers import base_states, draw_quad, fvf, quad, render_rgba8, texture

RNG = np.random.default_rng(1234)
SIZE = 32
LEVELS = [RNG.integers(0, 2 ** 32, size=(SIZE >> k, SIZE >> k), dtype=np.uint64).astype(np.uint32)
          for k in range(6)]


def perspective_quad(width: int, height: int):
    """A pretransformed quad whose far edge (top) has rhw 1/8 of the near one: texture
    coordinates 0 … 4 stretch over it perspective-correct, so the LOD varies over the picture."""
    near, far = 1.0, 0.125
    rows = [(width * 0.4, 0.5, 0.5, far, 0xFFFFFFFF, 0xFF000000, 0.0, 0.0),
            (width * 0.6, 0.5, 0.5, far, 0xFFFFFFFF, 0xFF000000, 4.0, 0.0),
            (-0.5, height - 0.5, 0.5, near, 0xFFFFFFFF, 0xFF000000, 0.0, 4.0),
            (width - 0.5, height - 0.5, 0.5, near, 0xFFFFFFFF, 0xFF000000, 4.0, 4.0)]
    return vertices(fvf(1), rows)


def textured_scene(mag, min_, mip, aniso=1, width=32, height=32):
    def scene(d):
        base_states(d)
        tex = texture(d, None, levels=LEVELS)
        d.SetTexture(0, tex)
        d.SetSamplerState(0, D3DSAMP_MAGFILTER, mag)
        d.SetSamplerState(0, D3DSAMP_MINFILTER, min_)
        d.SetSamplerState(0, D3DSAMP_MIPFILTER, mip)
        d.SetSamplerState(0, D3DSAMP_MAXANISOTROPY, aniso)
        d.SetSamplerState(0, D3DSAMP_ADDRESSV, D3DTADDRESS_MIRROR)
        draw_up(d, D3DPT_TRIANGLESTRIP, perspective_quad(width, height), fvf(1))
        d.SetTexture(0, None)
        tex.Release()
    return scene


@pytest.mark.parametrize("mag, min_, mip, aniso", [
    (D3DTEXF_POINT, D3DTEXF_POINT, D3DTEXF_POINT, 1),
    (D3DTEXF_LINEAR, D3DTEXF_LINEAR, D3DTEXF_LINEAR, 1),
    (D3DTEXF_LINEAR, D3DTEXF_POINT, D3DTEXF_NONE, 1),
    (D3DTEXF_ANISOTROPIC, D3DTEXF_ANISOTROPIC, D3DTEXF_LINEAR, 4),
], ids=["mip-point", "trilinear", "min-differs", "anisotropic"])
def test_lod_sampled_triangles_match(mag, min_, mip, aniso):
    cmp = assert_devices_match(textured_scene(mag, min_, mip, aniso), width=32, height=32,
                               depth=None)
    if mip != D3DTEXF_NONE:
        # the LOD mattered: without a mip filter the picture is different
        flat = assert_devices_match(textured_scene(mag, min_, D3DTEXF_NONE, aniso), width=32,
                                    height=32, depth=None)
        assert not np.array_equal(cmp.ref.raw, flat.ref.raw)


def test_hal_draws_untextured_and_unfiltered_draws_without_quads():
    """The `derivatives` key bit is set only where a sampler needs a LOD (contract §13)."""
    with HeadlessDevice(D3DDEVTYPE_HAL, 8, 8, depth=None) as target:
        d = target.device
        seen = []
        backend = d._backend
        original = backend.draw

        def spy(packet, defer=False):
            seen.append(make_key(packet, 1).derivatives)
            return original(packet, defer=defer)
        backend.draw = spy
        base_states(d)
        d.BeginScene()
        draw_quad(d, quad(0, 0, 8, 8))                                  # no texture
        tex = texture(d, None, levels=LEVELS)
        d.SetTexture(0, tex)
        draw_quad(d, quad(0, 0, 8, 8))                                  # POINT, no mips
        d.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR)
        draw_quad(d, quad(0, 0, 8, 8))                                  # mip-mapped
        d.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_NONE)
        d.SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR)
        draw_quad(d, quad(0, 0, 8, 8))                                  # MIN ≠ MAG
        d.EndScene()
        d.SetTexture(0, None)
        tex.Release()
    assert seen == [False, False, True, True]


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_point_sampled_quad_is_the_texture_magnified(devtype):
    """A 4×4 texture over 8×8 pixels, POINT: pixel (x, y) at u = (x + 0.5)/8 reads texel
    (x // 2, y // 2), times the white diffuse."""
    words = np.array([[0xFF000000 | (40 * i) << 16 | (50 * j) << 8 | (20 * i + 10 * j)
                       for i in range(4)] for j in range(4)], dtype=np.uint32)

    def scene(d):
        base_states(d)
        tex = texture(d, words)
        d.SetTexture(0, tex)
        draw_quad(d, quad(0, 0, 8, 8))
        d.SetTexture(0, None)
        tex.Release()
    res = render_rgba8(devtype, scene)
    want = np.zeros((8, 8, 4), dtype=np.uint8)
    for y in range(8):
        for x in range(8):
            c = int(words[y // 2, x // 2])
            want[y, x] = ((c >> 16) & 255, (c >> 8) & 255, c & 255, c >> 24)
    assert np.array_equal(res.rgba, want)
