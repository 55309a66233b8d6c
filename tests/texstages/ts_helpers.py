"""Shared helpers of the texture-stage tests: textures from float texels, pretransformed
quads with texture coordinates, and exact float32 colours read back from a float target."""

from __future__ import annotations

import numpy as np

from pyd3d9.constants import (D3DFMT_A32B32G32R32F, D3DFMT_A8R8G8B8, D3DFVF_DIFFUSE,
                              D3DFVF_SPECULAR, D3DFVF_XYZRHW, D3DPOOL_MANAGED,
                              D3DPT_TRIANGLESTRIP, D3DRS_CULLMODE, D3DCULL_NONE,
                              D3DRS_LIGHTING, D3DRS_ZENABLE)
from pyd3d9.testing import draw_up, render_on, vertices

F = np.float32
#: Float target: the stored float32 of each channel is the pixel stage's colour exactly.
FLOAT_TARGET = D3DFMT_A32B32G32R32F


def argb(c) -> int:
    """D3DCOLOR of float RGBA in [0, 1] (each channel a multiple of 1/255)."""
    r, g, b, a = (int(round(float(x) * 255)) for x in c)
    return (a << 24) | (r << 16) | (g << 8) | b


def unit(c: int) -> tuple:
    """float32 RGBA of a D3DCOLOR, `byte / 255` as contract §1 decodes it."""
    return tuple(F(v) / F(255) for v in ((c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255))


def texture(device, texels, fmt: int = D3DFMT_A8R8G8B8, levels=None, dtype="<u4"):
    """A MANAGED 2D texture holding `texels` ((h, w) texel words of `dtype`, D3DCOLOR ints
    for A8R8G8B8; `levels`: a list of them for a mip chain), filled through LockRect."""
    levels = levels if levels is not None else [texels]
    h, w = np.asarray(levels[0]).shape[:2]
    tex = device.CreateTexture(w, h, len(levels), 0, fmt, D3DPOOL_MANAGED)
    for i, lv in enumerate(levels):
        words = np.asarray(lv, dtype=dtype)
        with tex.locked(i) as lr:
            lh, lw = words.shape
            row = lw * words.itemsize
            lr.pBits[:lh, :row] = words.view(np.uint8).reshape(lh, row)
    return tex


def fvf(sets: int = 1, size: int = 2) -> int:
    """XYZRHW | DIFFUSE | SPECULAR with `sets` texture coordinate sets of `size` floats."""
    code = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR | (sets << 8)
    if size != 2:
        code |= sum({1: 3, 3: 1, 4: 2}[size] << (16 + 2 * i) for i in range(sets))
    return code


def quad(x0, y0, x1, y1, diffuse=0xFFFFFFFF, specular=0xFF000000, uv=((0, 0), (1, 1)),
         sets: int = 1, extra=()):
    """A pretransformed strip covering pixels [x0, x1) × [y0, y1), coordinates from uv[0]
    (top left) to uv[1] (bottom right) at the vertices, the same in each of `sets` sets,
    each followed by the components `extra` (for 3- and 4-float sets)."""
    (u0, v0), (u1, v1) = uv
    corners = [(x0, y0, u0, v0), (x1, y0, u1, v0), (x0, y1, u0, v1), (x1, y1, u1, v1)]
    rows = [(x - .5, y - .5, 0.5, 1.0, diffuse, specular) + ((u, v) + tuple(extra)) * sets
            for x, y, u, v in corners]
    return vertices(fvf(sets, 2 + len(extra)), rows)


def base_states(device):
    device.SetRenderState(D3DRS_LIGHTING, 0)
    device.SetRenderState(D3DRS_ZENABLE, 0)
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)


def draw_quad(device, verts, code: int | None = None):
    """Draw `quad`'s strip with its FVF (`code`, default: one 2-float set per `sets`)."""
    if code is None:
        sets = len([n for n in verts.dtype.names if n.startswith("tex")])
        size = verts.dtype["tex0"].shape[0] if sets else 2
        code = fvf(sets, size)
    return draw_up(device, D3DPT_TRIANGLESTRIP, verts, code)


def render_floats(devtype: int, scene, width: int = 4, height: int = 4) -> np.ndarray:
    """The float32 RGBA (h, w, 4) the scene leaves in a float target cleared to 0."""
    res = render_on(devtype, scene, width, height, fmt=FLOAT_TARGET, depth=None, clear=0)
    return res.raw.view("<f4").reshape(height, width, 4)


def render_rgba8(devtype: int, scene, width: int = 8, height: int = 8):
    """The RenderResult of the scene on an A8R8G8B8 target cleared to opaque black."""
    return render_on(devtype, scene, width, height, depth=None)
