"""Shared helpers of the texture-stage tests: textures from float texels, pretransformed
quads with texture coordinates, and exact float32 colours read back from a float target."""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DFMT_A32B32G32R32F, D3DFMT_A8R8G8B8, D3DFVF_DIFFUSE,
                              D3DFVF_SPECULAR, D3DFVF_TEX1, D3DFVF_XYZRHW, D3DPOOL_MANAGED,
                              D3DPT_TRIANGLESTRIP, D3DRS_CULLMODE, D3DCULL_NONE,
                              D3DRS_LIGHTING, D3DRS_ZENABLE)
from pyd3d9.testing import draw_up, render_on, vertices

F = np.float32
FVF = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR | D3DFVF_TEX1
#: Float target: the stored float32 of each channel is the pixel stage's colour exactly.
FLOAT_TARGET = D3DFMT_A32B32G32R32F


def argb(c) -> int:
    """D3DCOLOR of float RGBA in [0, 1] (each channel a multiple of 1/255)."""
    r, g, b, a = (int(round(float(x) * 255)) for x in c)
    return (a << 24) | (r << 16) | (g << 8) | b


def unit(c: int) -> tuple:
    """float32 RGBA of a D3DCOLOR, `byte / 255` as contract §1 decodes it."""
    return tuple(F(v) / F(255) for v in ((c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255))


def texture(device, texels, fmt: int = D3DFMT_A8R8G8B8, levels=None):
    """A MANAGED 2D texture holding `texels` ((h, w) D3DCOLOR ints for A8R8G8B8; a list of
    them for several levels), filled through LockRect."""
    levels = levels if levels is not None else [texels]
    h, w = np.asarray(levels[0]).shape[:2]
    tex = device.CreateTexture(w, h, len(levels), 0, fmt, D3DPOOL_MANAGED)
    for i, lv in enumerate(levels):
        words = np.asarray(lv, dtype="<u4")
        with tex.locked(i) as lr:
            rows = lr.pBits
            lh, lw = words.shape
            rows[:lh, :lw * 4] = words.view(np.uint8).reshape(lh, lw * 4)
    return tex


def quad(x0, y0, x1, y1, diffuse=0xFFFFFFFF, specular=0xFF000000, uv=((0, 0), (1, 1))):
    """A pretransformed strip covering pixels [x0, x1) × [y0, y1), coordinates from uv[0]
    (top left) to uv[1] (bottom right) at the vertices."""
    (u0, v0), (u1, v1) = uv
    return vertices(FVF, [(x0 - .5, y0 - .5, 0.5, 1.0, diffuse, specular, u0, v0),
                          (x1 - .5, y0 - .5, 0.5, 1.0, diffuse, specular, u1, v0),
                          (x0 - .5, y1 - .5, 0.5, 1.0, diffuse, specular, u0, v1),
                          (x1 - .5, y1 - .5, 0.5, 1.0, diffuse, specular, u1, v1)])


def base_states(device):
    device.SetRenderState(D3DRS_LIGHTING, 0)
    device.SetRenderState(D3DRS_ZENABLE, 0)
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)


def draw_quad(device, verts, fvf: int = FVF):
    return draw_up(device, D3DPT_TRIANGLESTRIP, verts, fvf)


def render_floats(devtype: int, scene, width: int = 4, height: int = 4) -> np.ndarray:
    """The float32 RGBA (h, w, 4) the scene leaves in a float target cleared to 0."""
    res = render_on(devtype, scene, width, height, fmt=FLOAT_TARGET, depth=None, clear=0)
    return res.raw.view("<f4").reshape(height, width, 4)


def render_rgba8(devtype: int, scene, width: int = 8, height: int = 8):
    """The RenderResult of the scene on an A8R8G8B8 target cleared to opaque black."""
    return render_on(devtype, scene, width, height, depth=None)
