"""ID3DXBuffer: the byte blob D3DX hands back (saved files, compiled code, error text).

The Python object holds immutable bytes; there is no reference count to get wrong, so
AddRef/Release only count for code that mirrors C's lifetime calls.
"""

from __future__ import annotations

from pyd3d9.errors import InvalidCallError

__all__ = ["ID3DXBuffer", "D3DXCreateBuffer"]


class ID3DXBuffer:
    """A block of bytes returned by D3DX functions."""

    def __init__(self, data: bytes) -> None:
        self._data = bytes(data)
        self._refs = 1

    def GetBufferPointer(self) -> bytes:
        """The buffer's bytes.

        LPVOID GetBufferPointer();

        Python: returns the contents as bytes (a copy cannot alias the buffer).
        """
        return self._data

    def GetBufferSize(self) -> int:
        """The buffer's size in bytes.

        DWORD GetBufferSize();
        """
        return len(self._data)

    def AddRef(self) -> int:
        """Add a reference.

        ULONG AddRef();

        Python: returns the new count.
        """
        self._refs += 1
        return self._refs

    def Release(self) -> int:
        """Drop a reference.

        ULONG Release();

        Python: returns the new count; releasing past zero is D3DERR_INVALIDCALL.
        """
        if self._refs == 0:
            raise InvalidCallError("ID3DXBuffer.Release: the buffer is already released")
        self._refs -= 1
        return self._refs

    def __bytes__(self) -> bytes:
        return self._data

    def __len__(self) -> int:
        return len(self._data)


def D3DXCreateBuffer(NumBytes):
    """Create a zero-filled buffer of NumBytes bytes.

    HRESULT D3DXCreateBuffer(DWORD NumBytes, LPD3DXBUFFER* ppBuffer);

    Python: the out-parameter ppBuffer is the return value.
    """
    if not isinstance(NumBytes, int) or NumBytes < 0:
        raise InvalidCallError(f"D3DXCreateBuffer: NumBytes must be a DWORD, got {NumBytes!r}")
    return ID3DXBuffer(bytes(NumBytes))
