"""IDirect3DResource9 private data, GetDevice, GetType."""

import uuid

import pytest

from pyd3d9.com import IUnknown
from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DERR_NOTFOUND, D3DError
from pyd3d9.runtime.buffer9 import create_vertex_buffer
from pyd3d9.runtime.texture9 import create_texture

GUID = uuid.UUID("12345678-1234-1234-1234-123456789abc")


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def test_bytes_private_data(dev):
    vb = create_vertex_buffer(dev, 16, 0, 0, D3DPOOL_MANAGED)
    assert hr(vb.GetPrivateData, GUID) == D3DERR_NOTFOUND
    assert vb.SetPrivateData(GUID, b"hello world", 5, 0) == 0
    assert vb.GetPrivateData(GUID) == b"hello"
    assert vb.GetPrivateData("{12345678-1234-1234-1234-123456789ABC}") == b"hello"  # same GUID
    vb.SetPrivateData(GUID, bytearray(b"xy"), 2, 0)
    assert vb.GetPrivateData(GUID) == b"xy"
    assert hr(vb.SetPrivateData, GUID, b"ab", 3, 0) == D3DERR_INVALIDCALL
    assert hr(vb.SetPrivateData, GUID, b"ab", 2, 2) == D3DERR_INVALIDCALL
    assert hr(vb.SetPrivateData, None, b"ab", 2, 0) == D3DERR_INVALIDCALL
    assert vb.GetPrivateData(GUID) == b"xy"              # failed calls change nothing
    assert vb.FreePrivateData(GUID) == 0
    assert hr(vb.FreePrivateData, GUID) == D3DERR_NOTFOUND


def test_iunknown_private_data_is_addrefed_and_released(dev):
    t = create_texture(dev, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    obj = IUnknown()
    t.SetPrivateData(GUID, obj, 8, D3DSPD_IUNKNOWN)
    assert obj.refcount == 2
    assert t.GetPrivateData(GUID) is obj and obj.refcount == 3
    obj.Release()
    t.SetPrivateData(GUID, b"x", 1, 0)                   # replacing releases it
    assert obj.refcount == 1
    t.SetPrivateData(GUID, obj, 8, D3DSPD_IUNKNOWN)
    assert hr(t.SetPrivateData, GUID, obj, 5, D3DSPD_IUNKNOWN) == D3DERR_INVALIDCALL
    assert hr(t.SetPrivateData, GUID, b"no", 8, D3DSPD_IUNKNOWN) == D3DERR_INVALIDCALL
    assert obj.refcount == 2
    t.Release()                                          # freeing the resource releases it
    assert obj.refcount == 1


def test_levels_have_their_own_store(dev):
    t = create_texture(dev, 4, 4, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    t.SetPrivateData(GUID, b"tex", 3, 0)
    level = t.GetSurfaceLevel(0)
    assert hr(level.GetPrivateData, GUID) == D3DERR_NOTFOUND
    level.SetPrivateData(GUID, b"lvl", 3, 0)
    assert (t.GetPrivateData(GUID), level.GetPrivateData(GUID)) == (b"tex", b"lvl")


def test_getdevice_and_type(dev):
    vb = create_vertex_buffer(dev, 16, 0, 0, D3DPOOL_MANAGED)
    assert dev.refcount == 2
    assert vb.GetDevice() is dev and dev.refcount == 3
    assert vb.GetType() == D3DRTYPE_VERTEXBUFFER
    assert vb.SetPriority(3) == 0 and vb.SetPriority(1) == 3
