"""The COM plumbing: the public `ComMeta`, the internal bind count (`_bind` /
`_unbind`) that keeps bound objects alive, and the device counts around it (spec §1, §12.16)."""

from __future__ import annotations

import warnings

import pytest

from pyd3d9 import com
from pyd3d9.com import ComMeta, DeviceChild, IUnknown, ReleasedObjectError
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError
from pyd3d9.runtime.device9 import D3DLeakWarning


class _Device(IUnknown):
    """The least a DeviceChild needs from a device."""

    def __init__(self):
        super().__init__(1)
        self.children = []

    def _register_child(self, obj):
        self.children.append(obj)

    def _unregister_child(self, obj):
        self.children.remove(obj)


class _Child(DeviceChild):
    freed = 0

    def Ping(self):
        return "pong"

    def _free(self):
        _Child.freed += 1
        super()._free()


def test_com_meta_is_public_and_guards_mixin_methods():
    assert "ComMeta" in com.__all__ and not hasattr(com, "_ComMeta")

    class Mixin(metaclass=ComMeta):
        def Hello(self):
            return 1

    class Thing(Mixin, IUnknown):
        pass

    t = Thing()
    assert t.Hello() == 1
    assert t.Release() == 0
    with pytest.raises(ReleasedObjectError):
        t.Hello()


def test_bind_count_keeps_object_alive_without_touching_refcount():
    dev = _Device()
    child = _Child(dev)
    assert (child.refcount, dev.refcount) == (1, 2)
    child._bind()
    child._bind()
    assert child.refcount == 1
    assert child.Release() == 0
    assert not child._freed and child.Ping() == "pong"
    assert dev.refcount == 1                 # the device reference went with the last public one
    child._unbind()
    assert not child._freed
    child._unbind()
    assert child._freed and dev.refcount == 1 and dev.children == []
    with pytest.raises(ReleasedObjectError):
        child.Ping()


def test_addref_from_zero_while_bound_takes_the_device_reference_back():
    dev = _Device()
    child = _Child(dev)
    child._bind()
    child.Release()
    assert dev.refcount == 1
    assert child.AddRef() == 1 and dev.refcount == 2
    child._unbind()
    assert not child._freed                  # public count 1 again: unbinding frees nothing
    assert child.Release() == 0 and child._freed and dev.refcount == 1


def test_unbind_without_bind_is_refused():
    child = _Child(_Device())
    with pytest.raises(InvalidCallError):
        child._unbind()


def test_device_released_before_a_bound_object(device, d3d):
    """The application releases the device first, then the texture still bound to it: the
    device must be destroyed then (it used to stay alive forever, holding its IDirect3D9)."""
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    device.SetTexture(0, tex)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert device.Release() == 1
    assert [w.category for w in caught] == [D3DLeakWarning]
    assert d3d.refcount == 2
    assert tex.Release() == 0
    assert device._freed and tex._freed
    assert d3d.refcount == 1


def test_bound_level_surface_keeps_its_texture(device):
    tex = device.CreateTexture(8, 8, 2, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT)
    level = tex.GetSurfaceLevel(0)
    device.SetRenderTarget(1, level)
    assert tex.refcount == 2 and device.refcount == 2
    level.Release()
    assert tex.Release() == 0
    assert not tex._freed and device.refcount == 1
    got = device.GetRenderTarget(1)
    assert got is level and tex.refcount == 1 and device.refcount == 2
    got.Release()
    device.SetRenderTarget(1, None)
    assert tex._freed and level._freed and device.refcount == 1


def test_implicit_surface_survives_being_unbound(device):
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    rt = device.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, 0, 0, False)
    device.SetRenderTarget(0, rt)              # the back buffer loses its binding
    assert bb.Release() == 0
    assert not bb._freed and device.refcount == 2
    device.SetRenderTarget(0, bb)
    device.SetRenderTarget(0, rt)
    assert not bb._freed
    device.SetRenderTarget(0, bb)
    assert rt.Release() == 0 and rt._freed and device.refcount == 1


def test_state_block_and_binding_hold_one_object_twice(device):
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    device.SetStreamSource(0, vb, 0, 12)
    sb = device.CreateStateBlock(D3DSBT_ALL)
    assert vb._bind_count == 2 and vb.refcount == 1 and device.refcount == 3
    vb.Release()
    assert device.refcount == 2
    device.SetStreamSource(0, None, 0, 0)
    assert not vb._freed and vb._bind_count == 1
    assert sb.Release() == 0
    assert vb._freed and device.refcount == 1


def test_reset_frees_objects_only_bindings_kept(device):
    from device_test_helpers import present_params
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_DEFAULT)
    device.SetStreamSource(0, vb, 0, 12)
    vb.Release()                               # bound, public count 0: does not block Reset
    assert device.Reset(present_params()) == D3D_OK
    assert vb._freed and device.refcount == 1


def test_bound_back_buffer_keeps_its_additional_swap_chain(device):
    from device_test_helpers import present_params
    chain = device.CreateAdditionalSwapChain(present_params(EnableAutoDepthStencil=0))
    bb = chain.GetBackBuffer(0, D3DBACKBUFFER_TYPE_MONO)
    assert device.refcount == 3
    device.SetRenderTarget(0, bb)
    assert bb.Release() == 0 and chain.Release() == 0
    assert not chain._freed and not bb._freed and device.refcount == 1
    assert device.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 1.0, 0) == D3D_OK
    assert bytes(bb.memory.bits[0, :4]) == b"\xff\x00\x00\xff"
    own = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    device.SetRenderTarget(0, own)
    assert chain._freed and bb._freed
    own.Release()
    assert device.refcount == 1


def test_back_buffer_outlives_its_released_swap_chain(device):
    from device_test_helpers import present_params
    chain = device.CreateAdditionalSwapChain(present_params(EnableAutoDepthStencil=0))
    bb = chain.GetBackBuffer(0, D3DBACKBUFFER_TYPE_MONO)
    assert chain.Release() == 0
    assert chain._freed and not bb._freed
    assert bb.refcount == 1 and device.refcount == 2
    assert bb.GetDesc().Width == 64
    assert bb.Release() == 0
    assert bb._freed and device.refcount == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert device.Release() == 0
