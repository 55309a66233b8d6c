"""Implicit objects (the swap chain of GetSwapChain, the back buffer, the auto depth-stencil)
on both devices: Get* gives the object count 1 and the device +1; back at 0 the device drops
by one; a further Release returns 0 without destroying the object, raising, or touching the
device's count; a later Get* returns the same object and adds to the device again (spec §1,
§12.16; D3D9's implicit surfaces and swap chains answer a Release at 0 with 0)."""

from __future__ import annotations

import pytest

from pyd3d9.constants import *  # noqa: F403

# How to get each implicit object, and a call that only works on a live object.
IMPLICIT = {
    "swap chain": (lambda d: d.GetSwapChain(0), lambda o: o.GetPresentParameters().BackBufferWidth),
    "back buffer": (lambda d: d.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO),
                    lambda o: o.GetDesc().Width),
    "render target 0": (lambda d: d.GetRenderTarget(0), lambda o: o.GetDesc().Width),
    "auto depth-stencil": (lambda d: d.GetDepthStencilSurface(), lambda o: o.GetDesc().Width),
}


@pytest.mark.parametrize("kind", list(IMPLICIT))
def test_release_at_zero_returns_zero_and_keeps_the_object(device, kind):
    get, use = IMPLICIT[kind]
    obj = get(device)
    assert (obj.refcount, device.refcount) == (1, 2)
    assert obj.Release() == 0
    assert device.refcount == 1
    for _ in range(3):                         # one Release too many, several times
        assert obj.Release() == 0
        assert (obj.refcount, device.refcount) == (0, 1)
    assert use(obj) == 64                      # still alive: 64×48 back buffer and depth
    again = get(device)
    assert again is obj
    assert (obj.refcount, device.refcount) == (1, 2)
    assert obj.AddRef() == 2 and device.refcount == 2
    assert obj.Release() == 1 and obj.Release() == 0
    assert device.refcount == 1
    assert device.Release() == 0


def test_extra_release_does_not_free_the_device(device):
    """The device's count is only ever lent once per implicit object: extra Releases of the
    back buffer do not reach the device, whose own Release still destroys it cleanly."""
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    ds = device.GetDepthStencilSurface()
    chain = device.GetSwapChain(0)
    assert device.refcount == 4
    for obj in (bb, ds, chain):
        assert obj.Release() == 0
        assert obj.Release() == 0
    assert device.refcount == 1
    assert device.GetRenderTarget(0) is bb and device.refcount == 2
    assert bb.Release() == 0
    assert device.Release() == 0


def test_extra_release_of_an_additional_chains_back_buffer(device):
    """The back buffers of CreateAdditionalSwapChain are implicit too; the chain itself is an
    ordinary object at refcount 1."""
    from device_test_helpers import present_params
    chain = device.CreateAdditionalSwapChain(present_params(BackBufferWidth=32, BackBufferHeight=16))
    assert (chain.refcount, device.refcount) == (1, 2)
    bb = chain.GetBackBuffer(0, D3DBACKBUFFER_TYPE_MONO)
    assert (bb.refcount, device.refcount) == (1, 3)
    assert bb.Release() == 0 and bb.Release() == 0
    assert (chain.refcount, device.refcount) == (1, 2)
    assert bb.GetDesc().Width == 32
    assert chain.GetBackBuffer(0, D3DBACKBUFFER_TYPE_MONO) is bb and device.refcount == 3
    assert bb.Release() == 0
    assert chain.Release() == 0 and device.refcount == 1
