"""Lock views copy like memcpy (pyd3d9.memory.LockedBytes): `view[...] = value` with bytes, a
bytearray, a memoryview or any numpy array of the region's size in bytes copies the value's
bytes; another size is INVALIDCALL naming both; reading and numpy operations stay ordinary.
Expected bytes come from `struct`, independent of numpy."""

from __future__ import annotations

import pydoc
import struct

import numpy as np
import pytest

from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import InvalidCallError
from pyd3d9.memory import LockedBytes
from pyd3d9.runtime.buffer9 import create_index_buffer, create_vertex_buffer
from pyd3d9.runtime.texture9 import create_texture
from pyd3d9.runtime.volumetexture9 import create_volume_texture
from pyd3d9.structs import D3DBOX, RECT

FLOATS = (1.5, -2.0, 0.25, 1e9)
FLOAT_BYTES = struct.pack("<4f", *FLOATS)


@pytest.fixture
def vb(dev):
    return create_vertex_buffer(dev, 32, 0, 0, D3DPOOL_MANAGED)


@pytest.mark.parametrize("value", [
    FLOAT_BYTES, bytearray(FLOAT_BYTES), memoryview(FLOAT_BYTES),
    np.array(FLOATS, np.float32), np.array(FLOATS, np.float32).reshape(2, 2),
    np.frombuffer(FLOAT_BYTES, "<u4"), np.frombuffer(FLOAT_BYTES, np.uint8).reshape(4, 4),
    np.frombuffer(FLOAT_BYTES, [("a", "<f4", 2), ("b", "<u4", 2)]),
], ids=["bytes", "bytearray", "memoryview", "float32", "float32-2d", "uint32", "uint8-4x4",
        "structured"])
def test_buffer_view_copies_the_bytes_of_a_same_size_value(vb, value):
    view = vb.Lock(0, 16, 0)
    assert isinstance(view, LockedBytes) and view.dtype == np.uint8 and view.shape == (16,)
    view[:] = value
    vb.Unlock()
    assert vb.memory.bits[:16].tobytes() == FLOAT_BYTES and not vb.memory.bits[16:].any()


def test_buffer_view_slices_copy_too(vb):
    with vb.locked(0, 0, 0) as view:
        view[8:24] = np.array(FLOATS, np.float32)
        view[4:8] = struct.pack("<I", 0xDEADBEEF)
        view[0] = 7                                   # a byte, as numpy sets it
        view[1:4] = [1, 2, 3]                         # byte values, as numpy sets them
    assert vb.memory.bits.tobytes() == (bytes([7, 1, 2, 3]) + struct.pack("<I", 0xDEADBEEF)
                                        + FLOAT_BYTES + bytes(8))


@pytest.mark.parametrize("value, given", [
    (bytes(15), 15), (np.zeros(8, np.float32), 32), (np.zeros(3, np.float32), 12),
    (np.zeros(17, np.uint8), 17),
])
def test_a_size_mismatch_is_invalidcall_naming_both_sizes(vb, value, given):
    view = vb.Lock(0, 16, 0)
    with pytest.raises(InvalidCallError) as e:
        view[:] = value
    assert e.value.hresult == D3DERR_INVALIDCALL
    assert f"holds {given} bytes" in e.value.message and "locked region 16" in e.value.message
    vb.Unlock()
    assert not vb.memory.bits.any()


def test_reading_and_numpy_operations_stay_ordinary(vb):
    vb.memory.bits[:16] = np.frombuffer(FLOAT_BYTES, np.uint8)
    view = vb.Lock(0, 0, D3DLOCK_READONLY)
    assert view[:16].view(np.float32).tolist() == list(np.float32(FLOATS))
    assert np.frombuffer(view, "<f4", 4).tolist() == list(np.float32(FLOATS))
    assert bytes(view[:16]) == FLOAT_BYTES and view.tobytes()[16:] == bytes(16)
    total = view.sum()
    assert int(total) == sum(FLOAT_BYTES) and type(view + 1) is np.ndarray
    with pytest.raises(ValueError):                   # READONLY: numpy refuses the write
        view[:] = bytes(32)
    vb.Unlock()


def test_a_float32_view_of_the_lock_writes_floats(vb):
    with vb.locked(0, 16, 0) as view:
        view.view(np.float32)[:] = FLOATS
        view.view(np.float32)[0] = 3.0
    assert vb.memory.bits[:16].tobytes() == struct.pack("<4f", 3.0, *FLOATS[1:])


def test_help_of_lock_says_what_it_returns(vb, dev):
    text = pydoc.render_doc(vb.Lock)
    assert "LockedBytes" in text and "memcpy" in text and "ppbData" in text
    ib = create_index_buffer(dev, 6, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    assert "LockedBytes" in pydoc.render_doc(ib.Lock)
    view = ib.Lock(0, 0, 0)
    view[:] = np.array([1, 2, 65535], np.uint16)
    ib.Unlock()
    assert ib.memory.bits.tobytes() == struct.pack("<3H", 1, 2, 65535)


def test_lockrect_rows_and_whole_array(dev):
    tex = create_texture(dev, 4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    pixels = np.arange(16, dtype="<u4") * 0x01020304
    lr = tex.LockRect(0, None, 0)
    assert isinstance(lr.pBits, LockedBytes) and lr.pBits.shape == (4, lr.Pitch)
    lr.pBits[:, :16] = pixels.reshape(4, 4)               # a D3DCOLOR array, row by row
    lr.pBits[2] = struct.pack("<4I", 1, 2, 3, 4)          # one whole row
    with pytest.raises(InvalidCallError, match="holds 8 bytes.*locked region 16"):
        lr.pBits[3] = np.zeros(2, np.float32)
    tex.UnlockRect(0)
    expected = [struct.pack("<4I", *[int(p) for p in pixels[4 * y:4 * y + 4]]) for y in range(4)]
    expected[2] = struct.pack("<4I", 1, 2, 3, 4)
    bits = tex.memory.levels[0][0].bits
    assert [bits[y, :16].tobytes() for y in range(4)] == expected
    lr = tex.LockRect(0, RECT(1, 1, 3, 3), 0)             # a sub-rect: 2 rows of 2 pixels
    lr.pBits[:, :8] = np.full((2, 2), 0xFFFFFFFF, "<u4")
    tex.UnlockRect(0)
    assert bits[1, 4:12].tobytes() == b"\xff" * 8 and bits[2, 4:12].tobytes() == b"\xff" * 8
    assert bits[1, :4].tobytes() == expected[1][:4] and bits[3, :16].tobytes() == expected[3]
    whole = tex.LockRect(0, None, 0).pBits
    whole[:] = bytes(range(64))
    tex.UnlockRect(0)
    assert bits.tobytes() == bytes(range(64))


def test_lockbox_copies_a_whole_box(dev):
    vol = create_volume_texture(dev, 2, 2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    box = vol.LockBox(0, None, 0)
    assert isinstance(box.pBits, LockedBytes) and box.pBits.shape == (2, 2, 8)
    box.pBits[:] = np.arange(8, dtype="<u4").reshape(2, 2, 2)
    box.pBits[1, 1] = struct.pack("<2I", 100, 200)
    with pytest.raises(InvalidCallError, match="holds 4 bytes.*locked region 8"):
        box.pBits[0, 0] = np.uint32(5)
    vol.UnlockBox(0)
    assert vol.memory.levels[0][0].bits.tobytes() == struct.pack("<8I", 0, 1, 2, 3, 4, 5, 100, 200)
    part = vol.LockBox(0, D3DBOX(1, 0, 2, 1, 0, 2), 0).pBits      # x 1, y 0, both slices
    part[:, :, :4] = struct.pack("<2I", 7, 8)
    vol.UnlockBox(0)
    assert vol.memory.levels[0][0].bits.view("<u4").reshape(-1).tolist() == [0, 7, 2, 3, 4, 8, 100, 200]
