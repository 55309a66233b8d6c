"""What the draw cache reuses between draws (runtime/draw_cache.py: StreamBinding records and
their tuple, the targets' memories, snapshot parts rebuilt one by one) never outlives the
Set* call that changes it: on REF and on HAL (which defers and coalesces the draws), a draw
made after SetStreamSource, SetRenderTarget, SetDepthStencilSurface or SetTransform reads
the new state, and the draws before it keep the old one. Expected pixels are hand-placed:
each quad is a flat colour, and only pixels well inside or well outside a quad are read."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import (D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCMP_LESS, D3DCULL_NONE,
                              D3DDEVTYPE_HAL, D3DDEVTYPE_REF, D3DFMT_A8R8G8B8, D3DFMT_D24S8,
                              D3DFVF_DIFFUSE, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DMULTISAMPLE_NONE,
                              D3DPOOL_MANAGED, D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                              D3DRS_CULLMODE, D3DRS_LIGHTING, D3DRS_ZENABLE, D3DRS_ZFUNC,
                              D3DTS_PROJECTION, D3DTS_VIEW, D3DTS_WORLD, D3DZB_TRUE)
from pyd3d9.testing import HeadlessDevice
from pyd3d9.testing.harness import read_surface
from pyd3d9.testing.vertices import vertices, write_indices, write_vertices

SIZE = 32
CLEAR = 0xFF000000
RED, GREEN, BLUE, WHITE = 0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF
TL = D3DFVF_XYZRHW | D3DFVF_DIFFUSE
XYZ = D3DFVF_XYZ | D3DFVF_DIFFUSE
DEVICES = [pytest.param(D3DDEVTYPE_REF, id="REF"), pytest.param(D3DDEVTYPE_HAL, id="HAL")]


def _tl_quad(x0: int, y0: int, x1: int, y1: int, colour: int, z: float = 0.5) -> list:
    """A strip of two pretransformed triangles covering pixels x0..x1-1, y0..y1-1 (D3D9 pixel
    centres lie on integer coordinates)."""
    a, b, c, d = x0 - 0.5, y0 - 0.5, x1 - 0.5, y1 - 0.5
    return [(a, b, z, 1.0, colour), (c, b, z, 1.0, colour), (a, d, z, 1.0, colour),
            (c, d, z, 1.0, colour)]


def _buffer(dev, fvf: int, rows: list, made: list):
    data = vertices(fvf, rows)
    vb = dev.CreateVertexBuffer(data.nbytes, 0, fvf, D3DPOOL_MANAGED)
    made.append(vb)
    write_vertices(vb, data)
    return vb, data.dtype.itemsize


def _pixel(words: np.ndarray, x: int, y: int) -> int:
    return int(words[y, x])


def _words(dev, surface) -> np.ndarray:
    return read_surface(dev, surface, SIZE, SIZE, D3DFMT_A8R8G8B8).view("<u4").reshape(SIZE, SIZE)


@pytest.mark.parametrize("devtype", DEVICES)
def test_a_new_stream_source_reaches_the_next_draw(devtype):
    """Draw from one buffer, then its second quad (same buffer, new offset), then from another
    buffer: each draw shows its own quad."""
    made: list = []
    with HeadlessDevice(devtype, SIZE, SIZE, D3DFMT_A8R8G8B8, None) as target:
        dev = target.device
        first, stride = _buffer(dev, TL, _tl_quad(2, 2, 8, 8, RED) + _tl_quad(2, 20, 8, 26, BLUE),
                                made)
        second, _ = _buffer(dev, TL, _tl_quad(20, 2, 26, 8, GREEN), made)
        target.clear(CLEAR)

        def scene(d):
            d.SetFVF(TL)
            d.SetStreamSource(0, first, 0, stride)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)                  # red
            d.SetStreamSource(0, first, 4 * stride, stride)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)                  # blue (second quad)
            d.SetStreamSource(0, second, 0, stride)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)                  # green
        target.draw(scene)
        words = target.read_raw().view("<u4").reshape(SIZE, SIZE)
        for vb in made:
            vb.Release()
    assert _pixel(words, 4, 4) == RED
    assert _pixel(words, 22, 4) == GREEN
    assert _pixel(words, 4, 22) == BLUE
    assert _pixel(words, 22, 22) == CLEAR and _pixel(words, 14, 14) == CLEAR


@pytest.mark.parametrize("devtype", DEVICES)
def test_a_new_render_target_reaches_the_next_draw(devtype):
    """A draw into the back buffer, SetRenderTarget to a second surface, a draw there, and
    back: each target holds exactly the quads drawn while it was bound."""
    made: list = []
    with HeadlessDevice(devtype, SIZE, SIZE, D3DFMT_A8R8G8B8, None) as target:
        dev = target.device
        back = target.render_target
        other = dev.CreateRenderTarget(SIZE, SIZE, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False,
                                       None)
        vb, stride = _buffer(dev, TL, _tl_quad(2, 2, 8, 8, RED) + _tl_quad(20, 2, 26, 8, GREEN)
                             + _tl_quad(2, 20, 8, 26, BLUE), made)
        dev.SetRenderTarget(0, other)
        dev.Clear(0, None, D3DCLEAR_TARGET, CLEAR, 1.0, 0)
        dev.SetRenderTarget(0, back)
        target.clear(CLEAR)

        def scene(d):
            d.SetFVF(TL)
            d.SetStreamSource(0, vb, 0, stride)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)                  # red into the back buffer
            d.SetRenderTarget(0, other)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 4, 2)                  # green into the other
            d.SetRenderTarget(0, back)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 8, 2)                  # blue into the back buffer
        target.draw(scene)
        on_back, on_other = _words(dev, back), _words(dev, other)
        other.Release()
        for buffer in made:
            buffer.Release()
    assert (_pixel(on_back, 4, 4), _pixel(on_back, 22, 4), _pixel(on_back, 4, 22)) == (RED, CLEAR, BLUE)
    assert (_pixel(on_other, 4, 4), _pixel(on_other, 22, 4), _pixel(on_other, 4, 22)) == (CLEAR, GREEN, CLEAR)


@pytest.mark.parametrize("devtype", DEVICES)
def test_a_new_depth_stencil_surface_reaches_the_next_draw(devtype):
    """With z test LESS, a quad at z 0.5 passes against a depth buffer cleared to 1.0 and
    fails against one cleared to 0.0: switching the buffers between draws shows which one
    each draw tested against."""
    made: list = []
    with HeadlessDevice(devtype, SIZE, SIZE, D3DFMT_A8R8G8B8, D3DFMT_D24S8) as target:
        dev = target.device
        far = dev.GetDepthStencilSurface()
        near = dev.CreateDepthStencilSurface(SIZE, SIZE, D3DFMT_D24S8, D3DMULTISAMPLE_NONE, 0, False,
                                             None)
        vb, stride = _buffer(dev, TL, _tl_quad(2, 2, 8, 8, RED) + _tl_quad(20, 2, 26, 8, GREEN)
                             + _tl_quad(2, 20, 8, 26, BLUE), made)
        dev.SetDepthStencilSurface(near)
        dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.0, 0)
        dev.SetDepthStencilSurface(far)
        target.clear(CLEAR, 1.0)

        def scene(d):
            d.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
            d.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
            d.SetFVF(TL)
            d.SetStreamSource(0, vb, 0, stride)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2)                  # passes: red
            d.SetDepthStencilSurface(near)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 4, 2)                  # fails: no green
            d.SetDepthStencilSurface(far)
            d.DrawPrimitive(D3DPT_TRIANGLESTRIP, 8, 2)                  # passes: blue
        target.draw(scene)
        words = target.read_raw().view("<u4").reshape(SIZE, SIZE)
        near.Release()
        far.Release()
        for buffer in made:
            buffer.Release()
    assert (_pixel(words, 4, 4), _pixel(words, 22, 4), _pixel(words, 4, 22)) == (RED, CLEAR, BLUE)


def _move(x: float, y: float) -> np.ndarray:
    m = np.eye(4, dtype=np.float32)
    m[3, :2] = (x, y)
    return m


@pytest.mark.parametrize("devtype", DEVICES)
def test_world_and_view_set_between_indexed_draws_reach_each_draw(devtype):
    """One indexed quad (±0.125 around the origin) drawn four times with identity projection:
    World moves it to each quadrant in turn, and a View change between the third and fourth
    draw moves the fourth by its own offset. Clip (x, y) maps to pixel ((x + 1)·16,
    (1 − y)·16), so a quad moved by (±0.5, ±0.5) is centred on pixel 8 or 24."""
    made: list = []
    with HeadlessDevice(devtype, SIZE, SIZE, D3DFMT_A8R8G8B8, None) as target:
        dev = target.device
        h = 0.125
        vb, stride = _buffer(dev, XYZ, [(-h, -h, 0.5, WHITE), (-h, h, 0.5, WHITE),
                                        (h, h, 0.5, WHITE), (h, -h, 0.5, WHITE)], made)
        ib = dev.CreateIndexBuffer(12, 0, 101, D3DPOOL_MANAGED)
        made.append(ib)
        write_indices(ib, np.array([0, 1, 2, 0, 2, 3], np.uint16))
        target.clear(CLEAR)

        def scene(d):
            d.SetRenderState(D3DRS_LIGHTING, 0)
            d.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
            d.SetTransform(D3DTS_VIEW, np.eye(4, dtype=np.float32))
            d.SetTransform(D3DTS_PROJECTION, np.eye(4, dtype=np.float32))
            d.SetFVF(XYZ)
            d.SetStreamSource(0, vb, 0, stride)
            d.SetIndices(ib)
            for x, y in ((-0.5, 0.5), (0.5, 0.5), (-0.5, -0.5)):
                d.SetTransform(D3DTS_WORLD, _move(x, y))
                d.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
            d.SetTransform(D3DTS_VIEW, _move(1.0, 0.0))                 # (-0.5, -0.5) -> (0.5, -0.5)
            d.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2)
        target.draw(scene)
        words = target.read_raw().view("<u4").reshape(SIZE, SIZE)
        for obj in made:
            obj.Release()
    assert (_pixel(words, 8, 8), _pixel(words, 24, 8)) == (WHITE, WHITE)
    assert (_pixel(words, 8, 24), _pixel(words, 24, 24)) == (WHITE, WHITE)
    assert (_pixel(words, 16, 16), _pixel(words, 2, 2), _pixel(words, 16, 8)) == (CLEAR, CLEAR, CLEAR)
