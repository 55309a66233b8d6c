"""COM lifetime on the device side: Wine test_refcount style counts, implicit objects,
QueryInterface, released objects, leak warnings and objects kept alive by bindings."""

from __future__ import annotations

import warnings

import pytest

from pyd3d9.com import ReleasedObjectError
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import NoInterfaceError
from pyd3d9.runtime.device9 import D3DLeakWarning


def test_children_add_to_device_count(device):
    assert device.refcount == 1
    tex = device.CreateTexture(16, 16, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vb = device.CreateVertexBuffer(64, 0, 0, D3DPOOL_MANAGED)
    sb = device.CreateStateBlock(D3DSBT_ALL)
    q = device.CreateQuery(D3DQUERYTYPE_EVENT)
    assert device.refcount == 5
    assert tex.refcount == vb.refcount == sb.refcount == q.refcount == 1
    level = tex.GetSurfaceLevel(0)
    assert tex.refcount == 2 and device.refcount == 5
    level.Release()
    for obj, expected in ((q, 4), (sb, 3), (vb, 2), (tex, 1)):
        assert obj.Release() == 0
        assert device.refcount == expected


def test_implicit_objects(device):
    bb = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    assert bb.refcount == 1 and device.refcount == 2
    rt = device.GetRenderTarget(0)
    assert rt is bb and bb.refcount == 2 and device.refcount == 2
    assert rt.Release() == 1
    assert bb.Release() == 0
    assert device.refcount == 1
    assert not bb._freed
    desc = bb.GetDesc()
    assert (desc.Width, desc.Height, desc.Format) == (64, 48, D3DFMT_A8R8G8B8)
    ds = device.GetDepthStencilSurface()
    assert ds.refcount == 1 and device.refcount == 2
    chain = device.GetSwapChain(0)
    assert chain.refcount == 1 and device.refcount == 3
    bb2 = chain.GetBackBuffer(0, D3DBACKBUFFER_TYPE_MONO)
    assert bb2 is bb and device.refcount == 4
    container = bb2.GetContainer("IID_IDirect3DSwapChain9")
    assert container is chain and chain.refcount == 2
    for obj in (container, bb2, chain, ds):
        obj.Release()
    assert device.refcount == 1


def test_get_device_and_get_direct3d_addref(device, d3d):
    assert d3d.refcount == 2
    got = device.GetDirect3D()
    assert got is d3d and d3d.refcount == 3
    d3d.Release()
    tex = device.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    assert tex.GetDevice() is device and device.refcount == 3
    device.Release()
    tex.Release()


def test_query_interface(device):
    same = device.QueryInterface("IID_IDirect3DDevice9")
    assert same is device and device.refcount == 2
    device.Release()
    with pytest.raises(NoInterfaceError) as e:
        device.QueryInterface("IID_IDirect3DTexture9")
    assert e.value.hresult == E_NOINTERFACE
    assert device.refcount == 1


def test_released_object_raises(device, d3d):
    q = device.CreateQuery(D3DQUERYTYPE_EVENT)
    q.Release()
    with pytest.raises(ReleasedObjectError):
        q.Issue(D3DISSUE_END)
    assert device.Release() == 0
    with pytest.raises(ReleasedObjectError):
        device.Clear(0, None, D3DCLEAR_TARGET, 0, 1.0, 0)
    assert d3d.refcount == 1


def test_leak_warning_lists_children_once(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    bb = device.GetBackBuffer(0, 0, 0)
    with pytest.warns(D3DLeakWarning) as record:
        assert device.Release() == 2
    assert len(record) == 1
    text = str(record[0].message)
    assert "2 object(s)" in text and "IDirect3DTexture9" in text and "8x8" in text
    assert "IDirect3DSurface9" in text
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert bb.Release() == 0
        assert tex.Release() == 0
    assert device._freed


def test_no_warning_when_children_are_gone(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    tex.Release()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert device.Release() == 0


def test_binding_does_not_addref(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    ib = device.CreateIndexBuffer(12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    rt = device.CreateRenderTarget(8, 8, D3DFMT_A8R8G8B8, 0, 0, False)
    device.SetTexture(0, tex)
    device.SetStreamSource(0, vb, 0, 12)
    device.SetIndices(ib)
    device.SetRenderTarget(1, rt)
    assert (tex.refcount, vb.refcount, ib.refcount, rt.refcount) == (1, 1, 1, 1)
    assert device.refcount == 5
    got = device.GetTexture(0)
    assert got is tex and tex.refcount == 2
    got.Release()
    for obj in (tex, vb, ib, rt):
        obj.Release()
    device.SetRenderTarget(1, None)


def test_released_but_bound_object_stays_alive(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    device.SetTexture(3, tex)
    assert device.refcount == 2
    assert tex.Release() == 0
    assert tex.refcount == 0 and not tex._freed
    assert device.refcount == 1
    got = device.GetTexture(3)
    assert got is tex and tex.refcount == 1 and device.refcount == 2
    got.Release()
    device.SetTexture(3, None)
    assert tex._freed and device.refcount == 1


def test_bound_object_freed_with_device(device, d3d):
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    device.SetStreamSource(0, vb, 0, 12)
    vb.Release()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert device.Release() == 0
    assert vb._freed and d3d.refcount == 1


def test_state_block_keeps_objects(device):
    tex = device.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    device.SetTexture(0, tex)
    sb = device.CreateStateBlock(D3DSBT_ALL)
    device.SetTexture(0, None)
    tex.Release()
    assert not tex._freed
    sb.Apply()
    got = device.GetTexture(0)
    assert got is tex
    got.Release()
    sb.Release()
    assert not tex._freed
    device.SetTexture(0, None)
    assert tex._freed
