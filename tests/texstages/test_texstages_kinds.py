"""Cube and volume textures in a fixed-function stage (contract §13: a volume takes
(c0, c1, c2), a cube map the direction (c0, c1, c2) of a 3-float set), REF against HAL,
mip-mapped and filtered, plus a cube face picked by hand."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED,
                              D3DPT_TRIANGLESTRIP, D3DSAMP_MAGFILTER, D3DSAMP_MINFILTER,
                              D3DSAMP_MIPFILTER, D3DTEXF_LINEAR)
from pyd3d9.testing import assert_devices_match, draw_up, vertices
from ts_helpers import base_states, draw_quad, fvf, quad, render_rgba8



def cube(d, size=8, levels=3, solid=None):
    rng = np.random.default_rng(99)         # the same texels on both devices
    tex = d.CreateCubeTexture(size, levels, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for face in range(6):
        for lv in range(levels):
            n = size >> lv
            words = (np.full((n, n), solid[face], dtype=np.uint32) if solid is not None else
                     rng.integers(0, 2 ** 32, size=(n, n), dtype=np.uint64).astype(np.uint32))
            lr = tex.LockRect(face, lv, None, 0)
            lr.pBits[:n, :4 * n] = words.view(np.uint8).reshape(n, 4 * n)
            tex.UnlockRect(face, lv)
    return tex


def volume(d, size=8, levels=3):
    rng = np.random.default_rng(98)
    tex = d.CreateVolumeTexture(size, size, size, levels, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    for lv in range(levels):
        n = size >> lv
        words = rng.integers(0, 2 ** 32, size=(n, n, n), dtype=np.uint64).astype(np.uint32)
        lb = tex.LockBox(lv, None, 0)
        lb.pBits[:n, :n, :4 * n] = words.view(np.uint8).reshape(n, n, 4 * n)
        tex.UnlockBox(lv)
    return tex


def perspective_quad3(width, height):
    rows = [(width * 0.3, 0.5, 0.5, 0.25, 0xFFFFFFFF, 0xFF000000, -1.0, 0.4, 0.2),
            (width * 0.8, 1.5, 0.5, 0.5, 0xFFFFFFFF, 0xFF000000, 0.9, -0.6, 0.5),
            (-0.5, height - 0.5, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 0.3, 1.2, -0.8),
            (width - 0.5, height - 1.5, 0.5, 1.0, 0xFFFFFFFF, 0xFF000000, 1.5, 0.2, 1.1)]
    return vertices(fvf(1, 3), rows)


@pytest.mark.parametrize("make", [cube, volume], ids=["cube", "volume"])
def test_cube_and_volume_stages_match(make):
    def scene(d):
        base_states(d)
        tex = make(d)
        d.SetTexture(0, tex)
        for state in (D3DSAMP_MAGFILTER, D3DSAMP_MINFILTER, D3DSAMP_MIPFILTER):
            d.SetSamplerState(0, state, D3DTEXF_LINEAR)
        draw_up(d, D3DPT_TRIANGLESTRIP, perspective_quad3(16, 16), fvf(1, 3))
        d.SetTexture(0, None)
        tex.Release()
    assert_devices_match(scene, width=16, height=16, depth=None)


@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF, D3DDEVTYPE_HAL], ids=["REF", "HAL"])
def test_cube_direction_picks_the_face(devtype):
    """Direction (0.2, −0.9, 0.3): the major axis is −Y, face 3."""
    faces = [0xFF000000 | (0x20 * (f + 1)) << 16 | 0x40 << 8 | (0x10 * f) for f in range(6)]

    def scene(d):
        base_states(d)
        tex = cube(d, 4, 1, solid=faces)
        d.SetTexture(0, tex)
        draw_quad(d, quad(0, 0, 8, 8, uv=((0.2, -0.9), (0.2, -0.9)), extra=(0.3,)))
        d.SetTexture(0, None)
        tex.Release()
    res = render_rgba8(devtype, scene)
    c = faces[3]
    assert (res.rgba == ((c >> 16) & 255, (c >> 8) & 255, c & 255, 255)).all()
