"""A buffer's Lock view knows what its bytes hold: numpy arrays whose element type says
something else are refused (INVALIDCALL), as Draw*UP refuses them, instead of being copied
as garbage — numpy's default float64 vertices and int64 indices are the usual mistake.
Raw bytes and arrays of the right element type are memcpy'd."""

import numpy as np
import pytest

from pyd3d9 import *
from pyd3d9.errors import InvalidCallError


@pytest.fixture
def dev(devtype):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS(Windowed=True, SwapEffect=D3DSWAPEFFECT_DISCARD,
                               BackBufferWidth=8, BackBufferHeight=8)
    device = d3d.CreateDevice(D3DADAPTER_DEFAULT, devtype, None,
                              D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    yield device
    device.Release()
    d3d.Release()


def test_float64_vertices_are_refused_and_nothing_is_written(dev):
    verts = np.array([[-1, -1, 0], [-1, 1, 0], [1, 1, 0], [1, -1, 0]]) * 1.0     # float64
    vb = dev.CreateVertexBuffer(verts.nbytes, 0, D3DFVF_XYZ, D3DPOOL_MANAGED, None)
    p = vb.Lock(0, 0, 0)
    with pytest.raises(InvalidCallError, match="float64.*not vertex types"):
        p[:] = verts
    assert not p.any()                                   # the buffer is untouched
    p[:] = verts.astype(np.float32).tobytes() + bytes(verts.nbytes // 2)   # raw bytes: memcpy
    vb.Unlock()
    vb.Release()


def test_float32_and_structured_vertices_are_copied(dev):
    vb = dev.CreateVertexBuffer(32, 0, D3DFVF_XYZ | D3DFVF_DIFFUSE, D3DPOOL_MANAGED, None)
    v = np.zeros(2, [("p", "<f4", 3), ("c", "<u4")])
    v["p"] = [(1, 2, 3), (4, 5, 6)]
    v["c"] = 0xFF00FF00
    p = vb.Lock(0, 0, 0)
    p[:] = v
    assert bytes(p) == v.tobytes()
    p[0:12] = np.array([7, 8, 9], np.float32)            # a slice keeps the rule and memcpy
    assert bytes(p[0:12]) == np.array([7, 8, 9], np.float32).tobytes()
    with pytest.raises(InvalidCallError, match="int64"):
        p[0:16] = np.array([1, 2], np.int64)
    vb.Unlock()
    vb.Release()


@pytest.mark.parametrize("fmt,good,bad", [(D3DFMT_INDEX16, np.uint16, np.int64),
                                          (D3DFMT_INDEX16, np.int16, np.uint32),
                                          (D3DFMT_INDEX32, np.uint32, np.uint16),
                                          (D3DFMT_INDEX32, np.int32, np.int64)])
def test_index_views_take_their_format_only(dev, fmt, good, bad):
    width = 2 if fmt == D3DFMT_INDEX16 else 4
    ib = dev.CreateIndexBuffer(6 * width, 0, fmt, D3DPOOL_MANAGED, None)
    p = ib.Lock(0, 0, 0)
    p[:] = np.arange(6, dtype=good)
    assert bytes(p) == np.arange(6, dtype=good).tobytes()
    wrong = np.arange(6 * width // np.dtype(bad).itemsize, dtype=bad)      # same byte size
    with pytest.raises(InvalidCallError, match="INDEX"):
        p[:] = wrong
    assert bytes(p) == np.arange(6, dtype=good).tobytes()                  # unchanged
    ib.Unlock()
    ib.Release()


def test_a_list_of_the_wrong_length_is_a_clear_error(dev):
    ib = dev.CreateIndexBuffer(12, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED, None)
    p = ib.Lock(0, 0, 0)
    with pytest.raises(InvalidCallError, match="list is written as byte values"):
        p[:] = [0, 1, 2, 0, 2, 3]
    ib.Unlock()
    ib.Release()
