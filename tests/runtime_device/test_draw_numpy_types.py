"""numpy arrays given as vertex and index data must say what the call reads (pyd3d9.memory):
float64 / int64 arrays are INVALIDCALL naming the mismatch, raw bytes and fitting arrays are
copied byte for byte. Checked on the packets the runtime hands to the backend, and with one
real draw on each device."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError
from pyd3d9.testing.vertices import fvf_dtype, write_indices, write_vertices

FVF_TL = D3DFVF_XYZRHW | D3DFVF_DIFFUSE     # 20 bytes: 4 floats and a D3DCOLOR
ROWS = [(1.0, 1.0, 0.5, 1.0), (30.0, 1.0, 0.5, 1.0), (1.0, 30.0, 0.5, 1.0)]
COLOUR = 0xFF336699


class RecordingBackend:
    def __init__(self):
        self.packets = []

    def draw(self, packet, defer=False):
        self.packets.append(packet)
        return 0

    def flush(self):
        """Every draw is recorded when it is made: nothing is deferred."""


@pytest.fixture
def dev(device):
    device._backend_obj = RecordingBackend()
    device.BeginScene()
    device.SetFVF(FVF_TL)
    return device


def expected_bytes() -> bytes:
    """The three vertices as C would lay them out (struct, independent of numpy)."""
    return b"".join(struct.pack("<4fI", *row, COLOUR) for row in ROWS)


def structured() -> np.ndarray:
    v = np.zeros(3, fvf_dtype(FVF_TL))
    v["position"] = ROWS
    v["diffuse"] = COLOUR
    return v


def as_uint32_rows() -> np.ndarray:
    """The vertices as a (3, 5) uint32 array (the floats' bit patterns, then the colour)."""
    return np.frombuffer(expected_bytes(), "<u4").reshape(3, 5).copy()


def stream0_bytes(packet, count=3) -> bytes:
    s = packet.streams[0]
    return s.data[s.offset:s.offset + count * s.stride].tobytes()


@pytest.mark.parametrize("make", [
    lambda: expected_bytes(),
    lambda: bytearray(expected_bytes()),
    lambda: memoryview(expected_bytes()),
    lambda: np.frombuffer(expected_bytes(), np.uint8),
    lambda: structured(),
    lambda: as_uint32_rows(),                    # rows of 5 × 4 = 20 bytes
    lambda: as_uint32_rows().reshape(-1),        # 1-D, 60 bytes = 3 vertices
    lambda: as_uint32_rows().view(np.int32),
    lambda: as_uint32_rows().view(np.float32),
], ids=["bytes", "bytearray", "memoryview", "uint8", "structured", "uint32-rows", "uint32-flat",
        "int32-rows", "float32-rows"])
def test_vertex_data_that_fits_is_copied_byte_for_byte(dev, make):
    assert dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, make(), 20) == D3D_OK
    (packet,) = dev._backend.packets
    assert stream0_bytes(packet) == expected_bytes()


@pytest.mark.parametrize("data, words", [
    (np.array(ROWS, np.float64), ("float64", "astype(np.float32)")),
    (np.arange(15, dtype=np.int64), ("int64",)),
    (np.ones(60, bool), ("bool",)),
    (np.zeros(3, [("position", "<f4", 4)]), ("structured", "16-byte", "stride is 20")),
    (np.zeros((3, 4), np.float32), ("rows of 16 bytes", "stride is 20")),
    (np.zeros(16, np.float32), ("64 bytes", "20-byte")),
])
def test_vertex_arrays_that_do_not_fit_are_invalidcall(dev, data, words):
    with pytest.raises(InvalidCallError) as e:
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, data, 20)
    assert e.value.hresult == D3DERR_INVALIDCALL
    assert "pVertexStreamZeroData" in e.value.message
    for word in words:
        assert word in e.value.message
    with pytest.raises(InvalidCallError):
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, np.array([0, 1, 2], np.uint16),
                                   D3DFMT_INDEX16, data, 20)
    assert dev._backend.packets == []


@pytest.mark.parametrize("indices, fmt", [
    (np.array([2, 0, 1], np.uint16), D3DFMT_INDEX16),
    (np.array([2, 0, 1], np.int16), D3DFMT_INDEX16),
    (np.array([2, 0, 1], np.uint32), D3DFMT_INDEX32),
    (np.array([2, 0, 1], np.int32), D3DFMT_INDEX32),
    (struct.pack("<3H", 2, 0, 1), D3DFMT_INDEX16),
    (np.frombuffer(struct.pack("<3I", 2, 0, 1), np.uint8), D3DFMT_INDEX32),
    ([2, 0, 1], D3DFMT_INDEX32),
])
def test_index_data_of_the_format_is_read(dev, indices, fmt):
    assert dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, indices, fmt,
                                      expected_bytes(), 20) == D3D_OK
    (packet,) = dev._backend.packets
    assert packet.indices.tolist() == [2, 0, 1]


@pytest.mark.parametrize("indices, fmt, words", [
    (np.array([0, 1, 2]), D3DFMT_INDEX16, ("int64", "D3DFMT_INDEX16", "uint16 or int16")),
    (np.array([0, 1, 2], np.int64), D3DFMT_INDEX32, ("int64", "D3DFMT_INDEX32", "uint32 or int32")),
    (np.array([0, 1, 2], np.uint16), D3DFMT_INDEX32, ("uint16", "D3DFMT_INDEX32")),
    (np.array([0, 1, 2], np.uint32), D3DFMT_INDEX16, ("uint32", "D3DFMT_INDEX16")),
    (np.array([0.0, 1.0, 2.0], np.float32), D3DFMT_INDEX32, ("float32",)),
])
def test_index_arrays_of_another_type_are_invalidcall(dev, indices, fmt, words):
    """An int64 array (numpy's default) read as INDEX16 would be 0, 0, 0, 0, 1, 0 …"""
    with pytest.raises(InvalidCallError) as e:
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, indices, fmt, expected_bytes(), 20)
    assert e.value.hresult == D3DERR_INVALIDCALL and "pIndexData" in e.value.message
    for word in words:
        assert word in e.value.message
    assert dev._backend.packets == []


def test_helpers_write_buffers_with_the_same_rules(dev):
    vb = dev.CreateVertexBuffer(60, 0, FVF_TL, D3DPOOL_MANAGED)
    ib = dev.CreateIndexBuffer(6, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    assert write_vertices(vb, structured()) == 60
    assert vb.memory.bits.tobytes() == expected_bytes()
    vb.memory.bits[:] = 0
    assert write_vertices(vb, as_uint32_rows().view(np.float32), stride=20) == 60
    assert vb.memory.bits.tobytes() == expected_bytes()
    with pytest.raises(InvalidCallError, match="float64"):
        write_vertices(vb, np.array(ROWS), stride=20)
    assert write_indices(ib, np.array([2, 0, 1], np.uint16)) == 6
    assert ib.memory.bits.tobytes() == struct.pack("<3H", 2, 0, 1)
    assert write_indices(ib, [1, 2, 0]) == 6
    assert ib.memory.bits.tobytes() == struct.pack("<3H", 1, 2, 0)
    with pytest.raises(InvalidCallError, match="int64.*D3DFMT_INDEX16"):
        write_indices(ib, np.array([0, 1, 2]))
    assert not vb._locked and not ib._locked
    vb.Release()
    ib.Release()


def test_float32_rows_draw_the_same_triangle_as_the_struct(device):
    """A real draw on each device: XYZRHW vertices given as a (3, 4) float32 array (16-byte
    rows) cover the pixels below the diagonal with the default diffuse, white."""
    device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    device.BeginScene()
    device.SetFVF(D3DFVF_XYZRHW)
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    assert device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, np.array(ROWS, np.float32), 16) == D3D_OK
    device.EndScene()
    bb = device.GetBackBuffer(0, 0, 0)
    pixels = bb.memory.bits[:, :64 * 4].view("<u4")
    assert pixels[5, 5] == 0xFFFFFFFF and pixels[25, 25] == 0xFF000000
    assert pixels[40, 40] == 0xFF000000
    bb.Release()
