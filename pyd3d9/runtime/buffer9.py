"""IDirect3DVertexBuffer9 and IDirect3DIndexBuffer9: byte arrays with D3D9's lock rules.

``Lock(OffsetToLock, SizeToLock, Flags)`` returns a numpy ``uint8`` view (`LockedBytes`, which
copies assigned values like memcpy) aliasing the buffer bytes ``[OffsetToLock, OffsetToLock +
SizeToLock)`` (SizeToLock 0 = to the end); with D3DLOCK_READONLY the view is read-only. A range past the end of the buffer is INVALIDCALL.

Flags: DISCARD is meant for DYNAMIC buffers; the memory is kept as it is (D3D9 allows either
fresh or old contents, and keeping them needs no copy and cannot surprise the device). On a
static buffer DISCARD is ignored with a warning, as the retail runtime ignores it.
NOOVERWRITE is accepted on every buffer (it only promises not to touch data in use).

A second Lock while the buffer is locked, and Unlock without a Lock, are INVALIDCALL (spec
§3: the debug runtime's rule; some retail drivers let buffer locks nest, but a
port that relies on it is fragile). As with surfaces, numpy cannot revoke the view, so
writes after Unlock still reach the buffer.

``locked(OffsetToLock, SizeToLock, Flags)`` is Lock/Unlock as a context manager (a Python
convenience).

Creation (spec §3): Length ≥ 1, and an FVF buffer holds at least one vertex; pools DEFAULT,
MANAGED or SYSTEMMEM (SCRATCH → INVALIDCALL); MANAGED cannot be DYNAMIC; usage bits are the
buffer ones (WRITEONLY, SOFTWAREPROCESSING, DONOTCLIP, POINTS, RTPATCHES, NPATCHES, DYNAMIC);
index buffers are INDEX16 or INDEX32 (INDEX32 needs the caps' MaxVertexIndex > 0xFFFF).
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..constants import (D3DFMT_INDEX16, D3DFMT_INDEX32, D3DFMT_VERTEXDATA, D3DLOCK_READONLY,
                         D3DPOOL_MANAGED, D3DPOOL_SCRATCH, D3DRTYPE_INDEXBUFFER,
                         D3DRTYPE_VERTEXBUFFER, D3DUSAGE_DONOTCLIP, D3DUSAGE_DYNAMIC,
                         D3DUSAGE_NPATCHES, D3DUSAGE_POINTS, D3DUSAGE_RTPATCHES,
                         D3DUSAGE_SOFTWAREPROCESSING, D3DUSAGE_WRITEONLY)
from ..errors import InvalidCallError
from ..fvf import fvf_vertex_size, validate_fvf
from ..memory import BufferMemory, locked_bytes
from ..structs import D3DINDEXBUFFER_DESC, D3DVERTEXBUFFER_DESC, as_index
from .resource9 import IDirect3DResource9, check_extent, check_lock_flags, check_pool, check_uint, check_usage

__all__ = ["IDirect3DVertexBuffer9", "IDirect3DIndexBuffer9", "create_vertex_buffer",
           "create_index_buffer"]

BUFFER_USAGES = (D3DUSAGE_WRITEONLY | D3DUSAGE_SOFTWAREPROCESSING | D3DUSAGE_DONOTCLIP
                 | D3DUSAGE_POINTS | D3DUSAGE_RTPATCHES | D3DUSAGE_NPATCHES | D3DUSAGE_DYNAMIC)
_BUFFER_USAGE_NAMES = "WRITEONLY, SOFTWAREPROCESSING, DONOTCLIP, POINTS, RTPATCHES, NPATCHES, DYNAMIC"


class _Buffer(IDirect3DResource9):
    def __init__(self, device, length: int, usage: int, fmt: int, pool: int):
        super().__init__(device, pool, usage, fmt, length)
        self.memory = BufferMemory(length, np.zeros(length, dtype=np.uint8))

    def Lock(self, OffsetToLock, SizeToLock, Flags):
        """Lock a range of the buffer and return its memory.

        HRESULT Lock(UINT OffsetToLock, UINT SizeToLock, void** ppbData, DWORD Flags);

        Python: the out-parameter ppbData is the return value: a writable one-dimensional
        uint8 numpy view of the bytes [OffsetToLock, OffsetToLock + SizeToLock) (SizeToLock 0 =
        to the end of the buffer), read-only with D3DLOCK_READONLY. It is a `pyd3d9.memory.LockedBytes` and copies like memcpy:
        ``view[:] = data`` takes bytes, a bytearray or any numpy array (float32 vertices, a
        structured array, uint16 indices) of exactly the view's byte size and copies its
        bytes (another size is INVALIDCALL); ``view[a:b] = ...`` writes part of the range. Reading the view gives the raw
        bytes (``view.view(np.float32)`` reinterprets them).
        """
        where = f"{self._iface}.Lock"
        if self._locked:
            raise InvalidCallError(f"{where}: the buffer is already locked (Unlock it first)")
        flags = check_lock_flags(where, Flags, dynamic=self._dynamic, buffer=True)
        offset = check_uint(where, "OffsetToLock", OffsetToLock)
        size = check_uint(where, "SizeToLock", SizeToLock)
        total = self.memory.size
        if size == 0:
            size = total - offset if offset <= total else 0
        if offset + size > total or offset > total:
            raise InvalidCallError(f"{where}: OffsetToLock {offset} + SizeToLock {size} runs past "
                                   f"the end of the {total}-byte buffer")
        view = locked_bytes(self.memory.bits[offset:offset + size], bool(flags & D3DLOCK_READONLY),
                            self._lock_content)
        self._locked = True
        return view

    @contextlib.contextmanager
    def locked(self, OffsetToLock=0, SizeToLock=0, Flags=0):
        """``with vb.locked(offset, size, flags) as data:`` — Lock, then Unlock on exit."""
        data = self.Lock(OffsetToLock, SizeToLock, Flags)
        try:
            yield data
        finally:
            self.Unlock()

    def Unlock(self):
        """Unlock the buffer locked with Lock.

        HRESULT Unlock();

        Python: returns D3D_OK. The view from Lock is not revoked (numpy cannot), but writes
        through it after Unlock are outside the D3D9 contract.
        """
        if not self._locked:
            raise InvalidCallError(f"{self._iface}.Unlock: the buffer is not locked")
        self._locked = False
        return 0


class IDirect3DVertexBuffer9(_Buffer):
    _interfaces = ("IDirect3DVertexBuffer9",)
    _rtype = D3DRTYPE_VERTEXBUFFER
    _iface = "IDirect3DVertexBuffer9"
    #: What the Lock view checks numpy element types against (`memory.LockedBytes`).
    _lock_content = "vertex"

    def __init__(self, device, length: int, usage: int, fvf: int, pool: int):
        super().__init__(device, length, usage, D3DFMT_VERTEXDATA, pool)
        self._fvf = fvf

    def GetDesc(self):
        """Describe the vertex buffer: format, type, usage, pool, size and FVF.

        HRESULT GetDesc(D3DVERTEXBUFFER_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DVERTEXBUFFER_DESC).
        """
        return D3DVERTEXBUFFER_DESC(Format=D3DFMT_VERTEXDATA, Type=D3DRTYPE_VERTEXBUFFER,
                                    Usage=self._usage, Pool=self._pool, Size=self.memory.size,
                                    FVF=self._fvf)

    def _leak_detail(self) -> str:
        return f"{self.memory.size} bytes FVF 0x{self._fvf:X}"


class IDirect3DIndexBuffer9(_Buffer):
    _interfaces = ("IDirect3DIndexBuffer9",)
    _rtype = D3DRTYPE_INDEXBUFFER
    _iface = "IDirect3DIndexBuffer9"

    @property
    def _lock_content(self):
        """The index format, against which the Lock view checks numpy element types."""
        return self._format

    def GetDesc(self):
        """Describe the index buffer: format (INDEX16/INDEX32), type, usage, pool and size.

        HRESULT GetDesc(D3DINDEXBUFFER_DESC* pDesc);

        Python: the out-parameter pDesc is the return value (a D3DINDEXBUFFER_DESC).
        """
        return D3DINDEXBUFFER_DESC(Format=self._format, Type=D3DRTYPE_INDEXBUFFER, Usage=self._usage,
                                   Pool=self._pool, Size=self.memory.size)

    def _leak_detail(self) -> str:
        return f"{self.memory.size} bytes {self._format_label()}"


def _buffer_pool_usage(where: str, pool, usage) -> tuple[int, int]:
    pool = check_pool(where, pool)
    usage = check_usage(where, usage, BUFFER_USAGES, _BUFFER_USAGE_NAMES)
    if pool == D3DPOOL_SCRATCH:
        raise InvalidCallError(f"{where}: vertex and index buffers cannot be in D3DPOOL_SCRATCH")
    if pool == D3DPOOL_MANAGED and usage & D3DUSAGE_DYNAMIC:
        raise InvalidCallError(f"{where}: D3DPOOL_MANAGED buffers cannot be DYNAMIC")
    return pool, usage


def create_vertex_buffer(device, Length, Usage, FVF, Pool):
    """IDirect3DDevice9::CreateVertexBuffer."""
    where = "IDirect3DDevice9.CreateVertexBuffer"
    length = check_extent(where, "Length", Length, None)
    pool, usage = _buffer_pool_usage(where, Pool, Usage)
    try:
        fvf = validate_fvf(FVF)
    except InvalidCallError as e:
        raise InvalidCallError(f"{where}: {e.message}") from None
    if fvf and length < fvf_vertex_size(fvf):
        raise InvalidCallError(f"{where}: Length {length} is smaller than one vertex of FVF "
                               f"0x{fvf:X} ({fvf_vertex_size(fvf)} bytes)")
    return IDirect3DVertexBuffer9(device, length, usage, fvf, pool)


def create_index_buffer(device, Length, Usage, Format, Pool):
    """IDirect3DDevice9::CreateIndexBuffer."""
    where = "IDirect3DDevice9.CreateIndexBuffer"
    length = check_extent(where, "Length", Length, None)
    pool, usage = _buffer_pool_usage(where, Pool, Usage)
    if as_index(Format) not in (D3DFMT_INDEX16, D3DFMT_INDEX32):
        raise InvalidCallError(f"{where}: Format {Format!r} must be D3DFMT_INDEX16 or D3DFMT_INDEX32")
    if Format == D3DFMT_INDEX32 and device._caps.MaxVertexIndex <= 0xFFFF:
        raise InvalidCallError(f"{where}: the device has 16-bit indices only (caps MaxVertexIndex)")
    return IDirect3DIndexBuffer9(device, length, usage, int(Format), pool)
