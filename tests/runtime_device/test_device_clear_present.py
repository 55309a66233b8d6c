"""Clear (rects, viewport, scissor and the quirks of spec §12.9) and headless Present,
checked on the exact pixels of the back buffer on both devices."""

from __future__ import annotations

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError
from pyd3d9.structs import D3DRECT, D3DVIEWPORT9, RECT

RED, BLUE = 0xFFFF0000, 0xFF0000FF


def pixels(surface) -> np.ndarray:
    """The A8R8G8B8 surface as (h, w) uint32 0xAARRGGBB."""
    lr = surface.LockRect(None, D3DLOCK_READONLY)
    desc = surface.GetDesc()
    out = np.array(lr.pBits).reshape(desc.Height, -1)[:, :desc.Width * 4].copy().view("<u4")
    surface.UnlockRect()
    return out


def expected(fill, regions, h=48, w=64, base=0):
    img = np.full((h, w), base, np.uint32)
    for x1, y1, x2, y2 in regions:
        img[y1:y2, x1:x2] = fill
    return img


@pytest.fixture
def bb(device):
    surface = device.GetBackBuffer(0, 0, 0)
    yield surface
    surface.Release()


def test_clear_whole_target(device, bb):
    assert device.Clear(0, None, D3DCLEAR_TARGET, 0x80336699, 1.0, 0) == D3D_OK
    assert np.array_equal(pixels(bb), expected(0x80336699, [(0, 0, 64, 48)]))
    lr = bb.LockRect(None, D3DLOCK_READONLY)
    assert list(np.array(lr.pBits)[0, :4]) == [0x99, 0x66, 0x33, 0x80]
    bb.UnlockRect()


def test_clear_rects_skip_malformed_and_clip(device, bb):
    rects = [D3DRECT(2, 3, 10, 8), D3DRECT(20, 20, 10, 30), D3DRECT(60, 40, 100, 100)]
    device.Clear(3, rects, D3DCLEAR_TARGET, RED, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(RED, [(2, 3, 10, 8), (60, 40, 64, 48)]))


def test_clear_count_and_null_rects(device, bb):
    device.Clear(0, [D3DRECT(0, 0, 8, 8)], D3DCLEAR_TARGET, RED, 1.0, 0)
    assert not pixels(bb).any()
    device.Clear(2, None, D3DCLEAR_TARGET, BLUE, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(BLUE, [(0, 0, 64, 48)]))
    device.Clear(1, [D3DRECT(0, 0, 4, 4), D3DRECT(10, 10, 20, 20)], D3DCLEAR_TARGET, RED, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(RED, [(0, 0, 4, 4)], base=BLUE))


def test_clear_honours_viewport_and_scissor_not_write_mask(device, bb):
    device.SetViewport(D3DVIEWPORT9(10, 5, 30, 20, 0.0, 1.0))
    device.SetRenderState(D3DRS_COLORWRITEENABLE, 0)
    device.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(RED, [(10, 5, 40, 25)]))
    device.SetScissorRect(RECT(0, 0, 20, 10))
    device.Clear(0, None, D3DCLEAR_TARGET, BLUE, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(BLUE, [(10, 5, 40, 25)]))   # scissor test off
    device.SetRenderState(D3DRS_SCISSORTESTENABLE, True)
    device.Clear(1, [D3DRECT(0, 0, 64, 48)], D3DCLEAR_TARGET, RED, 1.0, 0)
    img = expected(BLUE, [(10, 5, 40, 25)])
    img[5:10, 10:20] = RED
    assert np.array_equal(pixels(bb), img)


def test_viewport_past_the_target_is_clipped(device, bb):
    device.SetViewport(D3DVIEWPORT9(50, 40, 100, 100, 0.0, 1.0))
    device.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(RED, [(50, 40, 64, 48)]))


def _depth_values(ds):
    lr = ds.LockRect(None, D3DLOCK_READONLY)
    desc = ds.GetDesc()
    out = np.array(lr.pBits).reshape(desc.Height, -1)[:, :desc.Width * 2].copy().view("<u2")
    ds.UnlockRect()
    return out


def test_clear_depth_clamped(make_device):
    dev = make_device(AutoDepthStencilFormat=D3DFMT_D16_LOCKABLE)
    ds = dev.GetDepthStencilSurface()
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 2.0, 0)
    assert (_depth_values(ds) == 0xFFFF).all()
    dev.Clear(1, [D3DRECT(0, 0, 5, 5)], D3DCLEAR_ZBUFFER, 0, -3.0, 0)
    z = _depth_values(ds)
    assert (z[:5, :5] == 0).all() and (z[5:, :] == 0xFFFF).all() and (z[:, 5:] == 0xFFFF).all()
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.5, 0)
    assert (_depth_values(ds) == 32768).all()
    with pytest.raises(InvalidCallError):
        dev.Clear(0, None, D3DCLEAR_STENCIL, 0, 1.0, 0)
    ds.Release()


def test_clear_needs_depth_surface(make_device):
    dev = make_device(EnableAutoDepthStencil=0)
    for flags in (D3DCLEAR_ZBUFFER, D3DCLEAR_STENCIL, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER):
        with pytest.raises(InvalidCallError):
            dev.Clear(0, None, flags, 0, 1.0, 0)
    with pytest.raises(InvalidCallError):
        dev.Clear(0, None, 0x8, 0, 1.0, 0)


def test_clear_works_outside_a_scene_and_on_render_targets(device):
    rt = device.CreateRenderTarget(16, 8, D3DFMT_A8R8G8B8, 0, 0, True)
    device.SetRenderTarget(0, rt)
    device.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    assert np.array_equal(pixels(rt), expected(RED, [(0, 0, 16, 8)], h=8, w=16))
    rt.Release()


def test_present_copies_to_front_buffer(device, bb):
    device.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    assert device.Present(None, None, None, None) == D3D_OK
    dst = device.CreateOffscreenPlainSurface(64, 48, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    device.GetFrontBufferData(0, dst)
    assert np.array_equal(pixels(dst), expected(RED, [(0, 0, 64, 48)]))
    with pytest.raises(InvalidCallError):
        device.Present(RECT(0, 0, 4, 4), None, None, None)
    dst.Release()


def test_present_rotates_flip_chain(make_device):
    dev = make_device(SwapEffect=D3DSWAPEFFECT_FLIP, BackBufferCount=2)
    b0, b1 = dev.GetBackBuffer(0, 0, 0), dev.GetBackBuffer(0, 1, 0)
    dev.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    dev.SetRenderTarget(0, b1)
    dev.Clear(0, None, D3DCLEAR_TARGET, BLUE, 1.0, 0)
    dev.Present(None, None, None, None)
    assert (pixels(b0) == BLUE).all() and (pixels(b1) == 0).all()
    front = dev._swapchains[0].front.bits.view("<u4")
    assert (front == RED).all()
    b0.Release()
    b1.Release()


def test_present_copy_with_rects(make_device):
    dev = make_device(SwapEffect=D3DSWAPEFFECT_COPY)
    dev.Clear(0, None, D3DCLEAR_TARGET, RED, 1.0, 0)
    dev.Present(RECT(0, 0, 4, 2), RECT(10, 20, 14, 22), None, None)
    front = dev._swapchains[0].front.bits.view("<u4")
    assert np.array_equal(front, expected(RED, [(10, 20, 14, 22)]))


def test_clear_reaches_every_bound_render_target(device, bb):
    rt1 = device.CreateRenderTarget(32, 16, D3DFMT_A8R8G8B8, 0, 0, True)
    device.SetRenderTarget(1, rt1)
    device.Clear(0, None, D3DCLEAR_TARGET, BLUE, 1.0, 0)
    assert np.array_equal(pixels(bb), expected(BLUE, [(0, 0, 32, 16)]))
    assert (pixels(rt1) == BLUE).all()
    device.SetRenderTarget(1, None)
    rt1.Release()
