"""Vertex and index buffers: creation rules, Lock/Unlock, descriptions."""

import numpy as np
import pytest

from pyd3d9.constants import *
from pyd3d9.errors import D3DERR_INVALIDCALL, D3DError
from pyd3d9.runtime.buffer9 import create_index_buffer, create_vertex_buffer


def hr(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hresult


def test_vertex_buffer_lock_views_alias_memory(dev):
    vb = create_vertex_buffer(dev, 64, D3DUSAGE_WRITEONLY, D3DFVF_XYZ, D3DPOOL_MANAGED)
    view = vb.Lock(0, 0, 0)
    assert view.dtype == np.uint8 and view.shape == (64,)
    view[:12] = np.frombuffer(np.array([1, 2, 3], np.float32).tobytes(), np.uint8)
    vb.Unlock()
    assert vb.memory.bits[:12].view(np.float32).tolist() == [1.0, 2.0, 3.0]
    part = vb.Lock(16, 8, 0)
    assert part.shape == (8,)
    part[:] = 7
    vb.Unlock()
    assert vb.memory.bits[15:25].tolist() == [0] + [7] * 8 + [0]
    tail = vb.Lock(60, 0, D3DLOCK_READONLY)         # size 0: to the end
    assert tail.shape == (4,) and not tail.flags.writeable
    vb.Unlock()
    assert vb.Lock(64, 0, 0).shape == (0,)
    vb.Unlock()


def test_buffer_lock_rules(dev):
    vb = create_vertex_buffer(dev, 32, D3DUSAGE_DYNAMIC, 0, D3DPOOL_DEFAULT)
    assert hr(vb.Lock, 30, 4, 0) == D3DERR_INVALIDCALL
    assert hr(vb.Lock, 33, 0, 0) == D3DERR_INVALIDCALL
    assert hr(vb.Unlock) == D3DERR_INVALIDCALL
    vb.Lock(0, 0, D3DLOCK_DISCARD)
    assert vb._locked
    assert hr(vb.Lock, 8, 4, D3DLOCK_NOOVERWRITE) == D3DERR_INVALIDCALL   # double lock
    assert vb.Unlock() == 0 and not vb._locked
    inner = vb.Lock(8, 4, D3DLOCK_NOOVERWRITE)
    inner[:] = 3
    assert vb.Unlock() == 0 and not vb._locked
    assert hr(vb.Unlock) == D3DERR_INVALIDCALL
    assert vb.memory.bits[8:12].tolist() == [3, 3, 3, 3]
    assert hr(vb.Lock, 0, 0, 0x20000) == D3DERR_INVALIDCALL
    static = create_vertex_buffer(dev, 32, 0, 0, D3DPOOL_SYSTEMMEM)
    with pytest.warns(UserWarning, match="DISCARD"):
        static.Lock(0, 0, D3DLOCK_DISCARD)
    static.Unlock()


def test_vertex_buffer_desc_and_creation_rules(dev):
    fvf = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1
    vb = create_vertex_buffer(dev, 28 * 3, D3DUSAGE_WRITEONLY, fvf, D3DPOOL_DEFAULT)
    d = vb.GetDesc()
    assert (d.Format, d.Type, d.Usage, d.Pool, d.Size, d.FVF) == (
        D3DFMT_VERTEXDATA, D3DRTYPE_VERTEXBUFFER, D3DUSAGE_WRITEONLY, D3DPOOL_DEFAULT, 84, fvf)
    assert vb.GetType() == D3DRTYPE_VERTEXBUFFER
    assert vb._describe_leak() == "IDirect3DVertexBuffer9 84 bytes FVF 0x144 (refcount 1)"
    assert hr(create_vertex_buffer, dev, 27, 0, fvf, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    assert hr(create_vertex_buffer, dev, 0, 0, 0, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    assert hr(create_vertex_buffer, dev, 64, 0, 0, D3DPOOL_SCRATCH) == D3DERR_INVALIDCALL
    assert hr(create_vertex_buffer, dev, 64, D3DUSAGE_DYNAMIC, 0, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    assert hr(create_vertex_buffer, dev, 64, D3DUSAGE_RENDERTARGET, 0, D3DPOOL_DEFAULT) == D3DERR_INVALIDCALL
    assert hr(create_vertex_buffer, dev, 64, 0, 0x4004, D3DPOOL_DEFAULT) == D3DERR_INVALIDCALL
    assert dev.refcount == 2


def test_index_buffer(dev):
    ib = create_index_buffer(dev, 12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    d = ib.GetDesc()
    assert (d.Format, d.Type, d.Usage, d.Pool, d.Size) == (D3DFMT_INDEX16, D3DRTYPE_INDEXBUFFER, 0,
                                                           D3DPOOL_MANAGED, 12)
    assert ib._format == D3DFMT_INDEX16
    ib.Lock(0, 0, 0)[:] = np.frombuffer(np.arange(6, dtype=np.uint16).tobytes(), np.uint8)
    ib.Unlock()
    assert ib.memory.bits.view(np.uint16).tolist() == [0, 1, 2, 3, 4, 5]
    assert create_index_buffer(dev, 8, 0, D3DFMT_INDEX32, D3DPOOL_SYSTEMMEM)._format == D3DFMT_INDEX32
    assert hr(create_index_buffer, dev, 8, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    dev._caps.MaxVertexIndex = 0xFFFF
    assert hr(create_index_buffer, dev, 8, 0, D3DFMT_INDEX32, D3DPOOL_MANAGED) == D3DERR_INVALIDCALL
    assert ib._describe_leak() == "IDirect3DIndexBuffer9 12 bytes INDEX16 (refcount 1)"
    assert ib.Release() == 0 and dev.refcount == 2
