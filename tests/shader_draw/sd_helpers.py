"""Helpers of the shader-draw tests: assembled shaders, small REF scenes, pixel reads."""

from __future__ import annotations

import numpy as np

from d3dx import D3DXAssembleShader
from pyd3d9.constants import (D3DDEVTYPE_REF, D3DFMT_A8R8G8B8, D3DFMT_D24S8, D3DFVF_DIFFUSE, D3DFVF_TEX1,
                              D3DFVF_XYZ, D3DPT_TRIANGLESTRIP, D3DRS_CULLMODE,
                              D3DRS_LIGHTING, D3DCULL_NONE)
from pyd3d9.testing import HeadlessDevice, vertices

W = H = 8
#: The device `render` uses when its caller names none (conftest.py runs each test on both).
DEFAULT_DEVICE = D3DDEVTYPE_REF


def assemble(source: str) -> bytes:
    """The tokens of an asm program (D3DXAssembleShader)."""
    code, _errors = D3DXAssembleShader(source, None, None, 0)
    return code.GetBufferPointer()


def unorm8(x: float) -> int:
    """Contract §8's float → UNORM8: trunc(sat(x)·255 + 0.5) in float32."""
    x = np.float32(min(max(float(x), 0.0), 1.0))
    return int(np.float32(x * np.float32(255)) + np.float32(0.5))


def argb(r, g, b, a=1.0) -> int:
    """The A8R8G8B8 pixel of float RGBA as the output merger packs it."""
    return unorm8(a) << 24 | unorm8(r) << 16 | unorm8(g) << 8 | unorm8(b)


def clip_quad(fvf=D3DFVF_XYZ | D3DFVF_DIFFUSE, z=0.5, colours=(0xFFFF0000,) * 4, uv=None):
    """A strip covering clip space [-1, 1]² at depth z (positions used as clip x, y, z)."""
    corners = [(-1, 1), (1, 1), (-1, -1), (1, -1)]
    rows = []
    for k, (x, y) in enumerate(corners):
        row = [x, y, z]
        if fvf & D3DFVF_DIFFUSE:
            row.append(colours[k])
        if fvf & D3DFVF_TEX1:
            row.extend(uv[k] if uv is not None else ((x + 1) / 2, (1 - y) / 2))
        rows.append(tuple(row))
    return vertices(fvf, rows)


def render(scene, devtype=None, width=W, height=H, clear=0xFF000000,
           depth=D3DFMT_D24S8, fmt=D3DFMT_A8R8G8B8):
    """(A8R8G8B8 pixels as a (h, w) uint32 array, scene value) of `scene(device, keep)`
    drawn with culling and lighting off on a cleared target. Objects the scene appends to
    `keep` (shaders, textures: binding does not AddRef) are released after the scene."""
    keep = []
    with HeadlessDevice(DEFAULT_DEVICE if devtype is None else devtype, width, height, fmt,
                        depth) as target:
        target.clear(clear)
        dev = target.device
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetRenderState(D3DRS_LIGHTING, 0)
        try:
            value, _ = target.draw(lambda d: scene(d, keep))
            raw = target.read_raw()
        finally:
            dev.SetVertexShader(None)
            dev.SetPixelShader(None)
            for n in range(8):
                dev.SetTexture(n, None)
            for obj in keep:
                obj.Release()
    return raw.view("<u4").reshape(height, -1).copy(), value


def shaders(dev, keep, vs=None, ps=None):
    """Create and bind the shaders of asm sources `vs` / `ps` (None: fixed function)."""
    if vs is not None:
        shader = dev.CreateVertexShader(assemble(vs))
        keep.append(shader)
        dev.SetVertexShader(shader)
    if ps is not None:
        shader = dev.CreatePixelShader(assemble(ps))
        keep.append(shader)
        dev.SetPixelShader(shader)


def draw_strip(dev, data, fvf):
    """DrawPrimitiveUP of a 4-vertex strip in FVF `fvf`."""
    dev.SetFVF(fvf)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, data, data.dtype.itemsize)


def quad_pixels(vs, ps, setup=None, z=0.5, **render_kwargs):
    """The pixels of `clip_quad(z=z)` (XYZ | DIFFUSE, red) drawn with the asm shaders `vs`,
    `ps` (None: fixed function) after `setup(device)`, as `render` returns them."""
    def scene(dev, keep):
        shaders(dev, keep, vs, ps)
        if setup is not None:
            setup(dev)
        draw_strip(dev, clip_quad(z=z), D3DFVF_XYZ | D3DFVF_DIFFUSE)
    return render(scene, **render_kwargs)[0]


__all__ = ["assemble", "unorm8", "argb", "clip_quad", "render", "draw_strip", "shaders", "quad_pixels", "W", "H"]
